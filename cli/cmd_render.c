/* cmd_render.c - teagen render: the paper's fog scene to PNG or EXR, one frame or a camera path. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "teanoise_render.h"

/* The defaults shown are the library's (tn_render_params_default), read from p. */
static void help(const tn_render_params *p)
{
    uint32_t w, h;
    float step, eye[3], at[3], fov;
    tn_noise_kind noise;
    unsigned octaves, rounds;
    tn_render_get_size(p, &w, &h);
    tn_render_get_fog(p, NULL, &step);
    tn_render_get_fog_noise(p, &noise, &octaves);
    tn_render_get_key(p, NULL, &rounds);
    tn_render_get_camera(p, eye, at, &fov);
    printf("usage: teagen render [--width W --height H] [--step S | --no-fog] [--rounds N]\n"
           "                   [--seed S] [--eye X,Y,Z --at X,Y,Z] [--fov DEG] [--frames N]\n"
           "                   [--spp N] [--noise gradient|fbm] [--octaves N] [--density D]\n"
           "                   [--no-jitter] [--fog-shadows] [--threads T] [--stats]\n"
           "                   [--format F] [--force] -o FILE.{png,exr,npy,raw}|-\n\n"
           "Ray traces Sebald's scene (floor, rusty mirror box, glass crystal, point light, sky)\n"
           "with Embree 3 and ray-marches TEA-noise fog over the floor. PNG is sRGB; EXR, NPY and\n"
           "RAW (float32 LE, RGB interleaved) are linear.\n\n"
           "  --width W, --height H  image size (default %ux%u; at most %u a side and\n"
           "                  2^26 pixels)\n"
           "  --step S        fog march step in world units, %g..%g (default %g; the\n"
           "                  paper used 0.1, 0.05 and 0.01)\n"
           "  --no-fog        render without fog\n"
           "  --noise K       fog density noise: fbm or gradient (default %s)\n"
           "  --octaves N     fBm octaves 1..16 (default %u)\n"
           "  --density D     fog extinction per unit at density 1 (default %g)\n"
           "  --no-jitter     sample fog mid-step instead of at TEA-jittered offsets\n"
           "  --fog-shadows   let shadow rays through the fog dim the light\n"
           "  --rounds N      TEA rounds of every hash, 1..64 (default %u)\n"
           "  --key K         fixed (default), derived, or 32 hex digits; --seed S and\n"
           "                  --device D derive a key (as for teagen noise)\n"
           "  --eye X,Y,Z     camera position (default %g,%g,%g); --at X,Y,Z target (%g,%g,%g);\n"
           "                  each coordinate within +-%.0f\n"
           "  --fov DEG       vertical field of view, 1..170 (default %g)\n"
           "  --frames N      N frames of a camera orbit about the target, written as\n"
           "                  FILE_0000.png, FILE_0001.png, ... (with -o -, one after another)\n"
           "  --spp N         samples per pixel, 1..%u (default %u)\n"
           "  --threads T     threads, 1..256 (default: every core)\n"
           "  --stats         print rays and fog steps per frame on stderr\n"
           "  --format F      png, exr, npy or raw, whatever the extension; needed for -o -\n"
           "  -o FILE|-       the image: written whole, then renamed (links followed); devices,\n"
           "                  FIFOs and /dev/stdout written in place; - is stdout\n"
           "  --force         write to stdout even when it is a terminal\n",
           (unsigned)w, (unsigned)h, TN_RENDER_MAX_SIDE, (double)TN_RENDER_STEP_MIN,
           (double)TN_RENDER_STEP_MAX, (double)step, noise == TN_NOISE_FBM ? "fbm" : "gradient",
           octaves, (double)tn_render_get_fog_density(p), rounds, (double)eye[0],
           (double)eye[1], (double)eye[2], (double)at[0], (double)at[1], (double)at[2],
           (double)TN_RENDER_COORD_MAX, (double)fov, TN_RENDER_MAX_SPP, tn_render_get_spp(p));
}

/* The file name of frame i: FILE_%04u with the extension kept. */
static char *frame_path(const char *path, unsigned i)
{
    const char *dot = strrchr(path, '.');
    size_t stem = dot ? (size_t)(dot - path) : strlen(path), n = strlen(path) + 16;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%.*s_%04u%s", (int)stem, path, i, dot ? dot : "");
    return s;
}

static double now(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct opts {
    uint32_t w, h;
    int have_step, no_fog, jitter, fog_shadows, stats, force;
    tn_format format;
    float step, fov, density, eye[3], at[3];
    unsigned rounds, frames, spp, threads, octaves;
    tn_noise_kind noise;
    cli_keyopt ko;
    const char *out;
} opts;

static int parse(int argc, char **argv, opts *o, const tn_render_params *p)
{
    enum { O_W = 256, O_H, O_STEP, O_NOFOG, O_ROUNDS, O_KEY, O_SEED, O_DEVICE, O_EYE, O_AT,
           O_FOV, O_FRAMES, O_SPP, O_NOISE, O_OCT, O_DENS, O_NOJIT, O_FSH, O_THREADS, O_STATS,
           O_FORMAT, O_FORCE };
    static const struct option lopts[] = {
        {"width", required_argument, 0, O_W},       {"height", required_argument, 0, O_H},
        {"step", required_argument, 0, O_STEP},     {"no-fog", no_argument, 0, O_NOFOG},
        {"rounds", required_argument, 0, O_ROUNDS}, {"key", required_argument, 0, O_KEY},
        {"seed", required_argument, 0, O_SEED},     {"device", required_argument, 0, O_DEVICE},
        {"eye", required_argument, 0, O_EYE},       {"at", required_argument, 0, O_AT},
        {"fov", required_argument, 0, O_FOV},       {"frames", required_argument, 0, O_FRAMES},
        {"spp", required_argument, 0, O_SPP},       {"noise", required_argument, 0, O_NOISE},
        {"octaves", required_argument, 0, O_OCT},   {"density", required_argument, 0, O_DENS},
        {"no-jitter", no_argument, 0, O_NOJIT},     {"fog-shadows", no_argument, 0, O_FSH},
        {"threads", required_argument, 0, O_THREADS}, {"stats", no_argument, 0, O_STATS},
        {"output", required_argument, 0, 'o'},      {"help", no_argument, 0, 'h'},
        {"format", required_argument, 0, O_FORMAT}, {"force", no_argument, 0, O_FORCE},
        {0, 0, 0, 0}};
    int c, i;
    optind = 1;
    while ((c = cli_getopt(argc, argv, "o:h", lopts)) != -1) {
        switch (c) {
        case O_W:
        case O_H: {
            uint32_t *v = c == O_W ? &o->w : &o->h;
            if (cli_parse_u32(optarg, v) || *v == 0 || *v > TN_RENDER_MAX_SIDE)
                return cli_usage("--%s: expected 1..%u pixels, got '%s'",
                                 c == O_W ? "width" : "height", TN_RENDER_MAX_SIDE, optarg);
            break;
        }
        case O_STEP:
            if (cli_parse_float(optarg, &o->step) || !(o->step > 0.0f))
                return cli_usage("--step: expected a positive number, got '%s'", optarg);
            if (o->step < TN_RENDER_STEP_MIN || o->step > TN_RENDER_STEP_MAX)
                return cli_usage("--step: %s is outside 0.0001..100", optarg);
            o->have_step = 1;
            break;
        case O_NOFOG: o->no_fog = 1; break;
        case O_ROUNDS:
            if (cli_parse_rounds(optarg, &o->rounds) != CLI_OK)
                return CLI_USAGE;
            break;
        case O_KEY: o->ko.key = optarg; break;
        case O_SEED:
            if (cli_keyopt_seed(&o->ko, optarg) != CLI_OK)
                return CLI_USAGE;
            break;
        case O_DEVICE:
            if (cli_keyopt_device(&o->ko, optarg) != CLI_OK)
                return CLI_USAGE;
            break;
        case O_EYE:
        case O_AT:
            if (cli_parse_vec3(optarg, c == O_EYE ? o->eye : o->at))
                return cli_usage("--%s: expected X,Y,Z, got '%s'", c == O_EYE ? "eye" : "at",
                                 optarg);
            for (i = 0; i < 3; i++)
                if (fabsf((c == O_EYE ? o->eye : o->at)[i]) > TN_RENDER_COORD_MAX)
                    return cli_usage("--%s: each coordinate must lie within +-%.0f, got '%s'",
                                     c == O_EYE ? "eye" : "at", (double)TN_RENDER_COORD_MAX,
                                     optarg);
            break;
        case O_FOV:
            if (cli_parse_float(optarg, &o->fov) || !(o->fov >= 1.0f && o->fov <= 170.0f))
                return cli_usage("--fov: expected 1..170 degrees, got '%s'", optarg);
            break;
        case O_FRAMES:
            if (cli_parse_uint(optarg, 1, 100000, &o->frames))
                return cli_usage("--frames: expected 1..100000, got '%s'", optarg);
            break;
        case O_SPP:
            if (cli_parse_uint(optarg, 1, TN_RENDER_MAX_SPP, &o->spp))
                return cli_usage("--spp: expected 1..%u, got '%s'", TN_RENDER_MAX_SPP, optarg);
            break;
        case O_NOISE:
            if (strcmp(optarg, "fbm") == 0)
                o->noise = TN_NOISE_FBM;
            else if (strcmp(optarg, "gradient") == 0)
                o->noise = TN_NOISE_GRADIENT;
            else
                return cli_usage("--noise: expected fbm or gradient, got '%s'", optarg);
            break;
        case O_OCT:
            if (cli_parse_uint(optarg, 1, 16, &o->octaves))
                return cli_usage("--octaves: expected 1..16, got '%s'", optarg);
            break;
        case O_DENS:
            if (cli_parse_float(optarg, &o->density) || !(o->density > 0.0f) ||
                o->density > 1000.0f)
                return cli_usage("--density: expected a number in (0, 1000], got '%s'", optarg);
            break;
        case O_NOJIT: o->jitter = 0; break;
        case O_FSH: o->fog_shadows = 1; break;
        case O_THREADS:
            if (cli_parse_uint(optarg, 1, 256, &o->threads))
                return cli_usage("--threads: expected 1..256, got '%s'", optarg);
            break;
        case O_STATS: o->stats = 1; break;
        case O_FORMAT:
            if (cli_parse_format(optarg, &o->format))
                return cli_usage("--format: expected png, exr, npy or raw, got '%s'", optarg);
            break;
        case O_FORCE: o->force = 1; break;
        case 'o': o->out = optarg; break;
        case 'h': help(p); return -1;
        default: return CLI_USAGE;
        }
    }
    if (optind < argc)
        return cli_usage("render: unexpected argument '%s'", argv[optind]);
    if (o->no_fog && o->have_step)
        return cli_usage("render: --step and --no-fog exclude each other");
    if (!o->out || !*o->out)
        return cli_usage("render: give the output file with -o FILE.png or -o FILE.exr");
    if (strcmp(o->out, "-") == 0 && o->format == TN_FORMAT_NONE)
        return cli_usage("render: -o - (stdout) needs --format png|exr|npy|raw");
    if (o->format == TN_FORMAT_NONE)
        o->format = tn_format_from_path(o->out);
    if (o->format == TN_FORMAT_PGM || o->format == TN_FORMAT_NONE)
        return cli_usage("%s: render writes RGB as .png, .exr, .npy or .raw (or --format)",
                         o->out);
    return CLI_OK;
}

/* Fill the library's parameters from the options; 0 or an exit code. */
static int to_params(const opts *o, tn_render_params *p)
{
    tn_key key;
    tn_status st;
    int rc;
    if ((rc = cli_resolve_key(&o->ko, &key)) != CLI_OK)
        return rc;
    if ((st = tn_render_set_size(p, o->w, o->h)) != TN_OK)
        return cli_usage("render: %ux%u is too large (at most %u pixels in all)",
                         (unsigned)o->w, (unsigned)o->h, TN_RENDER_MAX_PIXELS);
    if (tn_render_set_camera(p, o->eye, o->at, o->fov) != TN_OK) /* coordinates were checked */
        return cli_usage("render: --eye and --at must differ horizontally (the camera's up is +y)");
    if ((st = tn_render_set_fog(p, !o->no_fog, o->step)) != TN_OK ||
        (st = tn_render_set_fog_noise(p, o->noise, o->octaves)) != TN_OK ||
        (st = tn_render_set_fog_density(p, o->density)) != TN_OK ||
        (st = tn_render_set_jitter(p, o->jitter)) != TN_OK ||
        (st = tn_render_set_fog_shadows(p, o->fog_shadows)) != TN_OK ||
        (st = tn_render_set_key(p, &key, o->rounds)) != TN_OK ||
        (st = tn_render_set_spp(p, o->spp)) != TN_OK ||
        (st = tn_render_set_threads(p, o->threads)) != TN_OK)
        return cli_status(st, "render parameters");
    return CLI_OK;
}

static tn_status write_frame(tn_output *out, tn_format fmt, float *rgb, float *tmp,
                             uint32_t w, uint32_t h, const tn_progress *pr)
{
    tn_image img;
    size_t n = (size_t)w * h * 3u;
    img.width = w;
    img.height = h;
    img.channels = 3;
    img.data = rgb;
    if (fmt == TN_FORMAT_PNG) {
        memcpy(tmp, rgb, n * sizeof *tmp);
        tn_render_encode_srgb(tmp, n);
        img.data = tmp;
    }
    return tn_output_write_image(out, fmt, &img, 8, pr);
}

int cmd_render(int argc, char **argv)
{
    opts o;
    tn_render_params *p = NULL;
    tn_render_scene *sc = NULL;
    tn_output *out = NULL;
    tn_status st;
    float *rgb = NULL, *tmp = NULL;
    size_t n;
    unsigned f, frames;
    int rc, to_stdout;
    char *path = NULL, label[96];
    cli_progress prog;
    tn_progress pr;

    /* The options start from the library's defaults. */
    if ((st = tn_render_params_create(&p)) != TN_OK)
        return cli_status(st, "render");
    memset(&o, 0, sizeof o);
    tn_render_get_size(p, &o.w, &o.h);
    tn_render_get_fog(p, &rc, &o.step);
    o.no_fog = !rc;
    tn_render_get_camera(p, o.eye, o.at, &o.fov);
    tn_render_get_fog_noise(p, &o.noise, &o.octaves);
    o.density = tn_render_get_fog_density(p);
    o.jitter = tn_render_get_jitter(p);
    o.fog_shadows = tn_render_get_fog_shadows(p);
    tn_render_get_key(p, NULL, &o.rounds);
    o.spp = tn_render_get_spp(p);
    o.threads = tn_render_get_threads(p);
    rc = parse(argc, argv, &o, p);
    if (rc != CLI_OK) {
        rc = rc < 0 ? CLI_OK : rc;
        goto done;
    }
    to_stdout = strcmp(o.out, "-") == 0;
    if (to_stdout && (rc = cli_refuse_terminal(o.force)) != CLI_OK)
        goto done;
    if ((rc = to_params(&o, p)) != CLI_OK)
        goto done;
    n = (size_t)o.w * o.h * 3u;
    rgb = malloc(n * sizeof *rgb);
    tmp = o.format == TN_FORMAT_PNG ? malloc(n * sizeof *tmp) : NULL;
    if (!rgb || (o.format == TN_FORMAT_PNG && !tmp)) {
        rc = cli_fail("out of memory for a %ux%u image", (unsigned)o.w, (unsigned)o.h);
        goto done;
    }
    cli_progress_begin(&prog, "render");
    pr = cli_progress_fn(&prog);
    frames = o.frames ? o.frames : 1;
    for (f = 0; f < frames; f++) {
        tn_render_stats stats;
        const char *target = o.out;
        double t1 = now();
        if (o.frames && !to_stdout) {
            free(path);
            if (!(path = frame_path(o.out, f))) {
                rc = cli_fail("out of memory");
                goto done;
            }
            target = path;
        }
        /* The target before the work, so that a wrong path fails at once; its temporary file
         * is removed if a signal stops the frame. */
        if ((st = cli_output_open(&out, target)) != TN_OK) {
            rc = cli_output_fail(target, st);
            goto done;
        }
        if (!sc && (st = tn_render_scene_create(&sc, p)) != TN_OK) {
            rc = cli_status(st, "render: building the scene");
            goto done;
        }
        if (f == 0)
            cli_announce();
        snprintf(label, sizeof label, o.frames ? "render: frame %u/%u" : "render", f + 1, frames);
        cli_progress_label(&prog, label);
        if ((st = tn_render_set_path(p, f, o.frames)) == TN_OK &&
            (st = tn_render_set_progress(p, o.stats ? NULL : &pr)) == TN_OK)
            st = tn_render_frame(sc, p, rgb, n, &stats);
        if (st == TN_OK)
            st = write_frame(out, o.format, rgb, tmp, o.w, o.h, o.stats ? NULL : &pr);
        if (st == TN_OK) {
            st = cli_output_commit(out);
            out = NULL;
        }
        cli_progress_end(&prog);
        if (st == TN_ERR_NO_READER) { /* the pipe's or FIFO's reader stopped: a quiet end */
            rc = CLI_OK;
            goto done;
        }
        if (st != TN_OK) {
            rc = cli_output_fail(target, st);
            goto done;
        }
        if (o.stats)
            cli_note("%s: %.3f s, %llu rays, %llu fog steps", to_stdout ? "frame" : target,
                     now() - t1, (unsigned long long)stats.rays,
                     (unsigned long long)stats.fog_steps);
    }
    rc = CLI_OK;
done:
    cli_output_abort(out);
    tn_render_scene_free(sc);
    tn_render_params_free(p);
    free(path);
    free(rgb);
    free(tmp);
    return rc;
}
