/* opt_render.c - the options of `teagen render` (and teagen-mpi render), the library's
 * parameters they make and the frames' file names. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_opts.h"

int cli_render_parse(int argc, char **argv, cli_render_opts *o, const cli_extra *extra,
                     const tn_render_params *defaults)
{
    enum { O_W = CLI_O_OWN, O_H, O_STEP, O_NOFOG, O_EYE, O_AT, O_FOV, O_FRAMES, O_SPP, O_NOISE,
           O_OCT, O_DENS, O_NOJIT, O_FSH, O_STATS, O_FORMAT };
    static const struct option lopts[] = {
        {"width", required_argument, 0, O_W}, {"height", required_argument, 0, O_H},
        {"step", required_argument, 0, O_STEP}, {"no-fog", no_argument, 0, O_NOFOG},
        {"eye", required_argument, 0, O_EYE}, {"at", required_argument, 0, O_AT},
        {"fov", required_argument, 0, O_FOV}, {"frames", required_argument, 0, O_FRAMES},
        {"spp", required_argument, 0, O_SPP}, {"noise", required_argument, 0, O_NOISE},
        {"octaves", required_argument, 0, O_OCT}, {"density", required_argument, 0, O_DENS},
        {"no-jitter", no_argument, 0, O_NOJIT}, {"fog-shadows", no_argument, 0, O_FSH},
        {"stats", no_argument, 0, O_STATS}, {"format", required_argument, 0, O_FORMAT},
        {0, 0, 0, 0}};
    cli_common cm = {.rounds = &o->rounds, .ko = &o->ko, .threads = &o->threads,
                     .out = &o->out, .force = &o->force};
    int c, i, rc;
    memset(o, 0, sizeof *o);
    tn_render_get_size(defaults, &o->w, &o->h);
    tn_render_get_fog(defaults, &rc, &o->step);
    o->no_fog = !rc;
    tn_render_get_camera(defaults, o->eye, o->at, &o->fov);
    tn_render_get_fog_noise(defaults, &o->noise, &o->octaves);
    o->density = tn_render_get_fog_density(defaults);
    o->jitter = tn_render_get_jitter(defaults);
    o->fog_shadows = tn_render_get_fog_shadows(defaults);
    tn_render_get_key(defaults, NULL, &o->rounds);
    o->spp = tn_render_get_spp(defaults);
    o->threads = tn_render_get_threads(defaults);
    optind = 1;
    while ((c = cli_getopt_x(argc, argv, "o:h", lopts, &cm, extra)) != -1) {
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
            if (cli_parse_float(optarg, &o->step) ||
                !(o->step >= TN_RENDER_STEP_MIN && o->step <= TN_RENDER_STEP_MAX))
                return cli_usage("--step: expected a number in [0.0001, 100], got '%s'", optarg);
            o->have_step = 1;
            break;
        case O_NOFOG: o->no_fog = 1; break;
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
        case O_STATS: o->stats = 1; break;
        case O_FORMAT:
            if (cli_parse_format(optarg, &o->format))
                return cli_usage("--format: expected png, exr, npy or raw, got '%s'", optarg);
            break;
        default:
            if ((rc = cli_option_take(&cm, extra, c, optarg)) != CLI_OK)
                return rc;
        }
    }
    if (optind < argc)
        return cli_usage("render: unexpected argument '%s'", argv[optind]);
    if (o->no_fog && o->have_step)
        return cli_usage("render: --step and --no-fog exclude each other");
    if (!o->out || !*o->out)
        return cli_usage("render: give the output file with -o FILE.{png,exr,npy,raw}");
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
int cli_render_params(const cli_render_opts *o, const tn_key *key, tn_render_params *p)
{
    tn_status st;
    if ((st = tn_render_set_size(p, o->w, o->h)) != TN_OK)
        return cli_usage("render: %ux%u is too large (at most %u pixels in all)",
                         (unsigned)o->w, (unsigned)o->h, TN_RENDER_MAX_PIXELS);
    if (!(o->eye[1] > TN_RENDER_FLOOR_Y))
        return cli_usage("render: --eye must lie above the floor (y > %g)",
                         (double)TN_RENDER_FLOOR_Y);
    if (tn_render_set_camera(p, o->eye, o->at, o->fov) != TN_OK) /* coordinates were checked */
        return cli_usage("render: --eye and --at must differ horizontally (the camera's up is +y)");
    if ((st = tn_render_set_fog(p, !o->no_fog, o->step)) != TN_OK ||
        (st = tn_render_set_fog_noise(p, o->noise, o->octaves)) != TN_OK ||
        (st = tn_render_set_fog_density(p, o->density)) != TN_OK ||
        (st = tn_render_set_jitter(p, o->jitter)) != TN_OK ||
        (st = tn_render_set_fog_shadows(p, o->fog_shadows)) != TN_OK ||
        (st = tn_render_set_key(p, key, o->rounds)) != TN_OK ||
        (st = tn_render_set_spp(p, o->spp)) != TN_OK ||
        (st = tn_render_set_threads(p, o->threads)) != TN_OK)
        return cli_status(st, "render parameters");
    return CLI_OK;
}

char *cli_frame_path(const char *path, unsigned i)
{
    /* The extension as tn_format_from_path sees it: a dot in the last component only, so
     * that out.d/frame becomes out.d/frame_0000, not out_0000.d/frame. */
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    size_t stem, n = strlen(path) + 16;
    char *s;
    if (dot && slash && dot < slash)
        dot = NULL;
    stem = dot ? (size_t)(dot - path) : strlen(path);
    s = malloc(n);
    if (s)
        snprintf(s, n, "%.*s_%04u%s", (int)stem, path, i, dot ? dot : "");
    return s;
}

tn_status cli_render_write(tn_output *out, tn_format fmt, float *rgb, float *tmp,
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
