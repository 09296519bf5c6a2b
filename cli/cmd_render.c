/* cmd_render.c - teagen render: the paper's fog scene to PNG or EXR, one frame or a camera path. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli_opts.h"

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
           "                   [--key fixed|derived|HEX] [--seed S] [--device D]\n"
           "                   [--eye X,Y,Z --at X,Y,Z] [--fov DEG] [--frames N]\n"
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
           "                  FILE_0000.png, FILE_0001.png, ... (with -o -, a device or a\n"
           "                  FIFO, one after another)\n"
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

static double now(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cmd_render(int argc, char **argv)
{
    cli_render_opts o;
    tn_key key;
    tn_render_params *p = NULL;
    tn_render_scene *sc = NULL;
    tn_output *out = NULL;
    tn_status st;
    float *rgb = NULL, *tmp = NULL;
    size_t n;
    unsigned f, frames;
    int rc, to_stdout, in_place;
    char *path = NULL, label[96];
    cli_progress prog;
    tn_progress pr;

    /* The options start from the library's defaults (p's), and so does the help. */
    if ((st = tn_render_params_create(&p)) != TN_OK)
        return cli_status(st, "render");
    rc = cli_render_parse(argc, argv, &o, NULL, p);
    if (rc == CLI_HELP) {
        help(p);
        rc = CLI_OK;
        goto done;
    }
    if (rc != CLI_OK)
        goto done;
    to_stdout = strcmp(o.out, "-") == 0;
    if (to_stdout && (rc = cli_refuse_terminal(o.force)) != CLI_OK)
        goto done;
    if ((rc = cli_resolve_key(&o.ko, &key)) != CLI_OK ||
        (rc = cli_render_params(&o, &key, p)) != CLI_OK)
        goto done;
    n = (size_t)o.w * o.h * 3u;
    rgb = malloc(n * sizeof *rgb);
    tmp = o.format == TN_FORMAT_PNG ? malloc(n * sizeof *tmp) : NULL;
    if (!rgb || (o.format == TN_FORMAT_PNG && !tmp)) {
        rc = cli_fail("out of memory for a %ux%u image", (unsigned)o.w, (unsigned)o.h);
        goto done;
    }
    /* Frames go one after another into a target written in place (-o -, a device, a FIFO,
     * /dev/stdout): FILE_0000 beside /dev/null would be a new file in /dev, and a FIFO's
     * reader would see the end of its input after the first frame. Such a target is opened
     * once, for all frames; for any other the trial output is thrown away unwritten. */
    in_place = to_stdout;
    if (o.frames && !to_stdout) {
        st = cli_output_open(&out, o.out);
        if (st == TN_OK && tn_output_temp_path(out)) {
            cli_output_abort(out);
            out = NULL;
        } else if (st == TN_OK) {
            in_place = 1;
        } else if (st != TN_ERR_IS_DIRECTORY) { /* a folder FILE.png still takes FILE_0000.png */
            rc = cli_output_fail(o.out, st);
            goto done;
        }
    }
    cli_progress_begin(&prog, "render");
    pr = cli_progress_fn(&prog);
    frames = o.frames ? o.frames : 1;
    for (f = 0; f < frames; f++) {
        tn_render_stats stats;
        const char *target = o.out;
        double t1 = now();
        if (o.frames && !in_place) {
            free(path);
            if (!(path = cli_frame_path(o.out, f))) {
                rc = cli_fail("out of memory");
                goto done;
            }
            target = path;
        }
        /* The target before the work, so that a wrong path fails at once; its temporary file
         * is removed if a signal stops the frame. */
        if (!out && (st = cli_output_open(&out, target)) != TN_OK) {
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
            st = cli_render_write(out, o.format, rgb, tmp, o.w, o.h, o.stats ? NULL : &pr);
        /* Standard output is opened again for each frame (a duplicate of it), another target
         * written in place only once. */
        if (st == TN_OK && (to_stdout || !in_place || f + 1 == frames)) {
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
