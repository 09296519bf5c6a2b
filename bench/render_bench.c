/* render_bench.c - the paper's Table 1 for the fog renderer: average FPS over a moving camera
 * path with no fog and fog steps 0.1, 0.05, 0.01, and each step's RMSE against a fine-step
 * reference, with and without jitter. Prints a Markdown table on stdout.
 *
 *   render_bench [--width W] [--height H] [--frames N] [--rmse-frames K] [--ref-step S]
 *                [--threads T] [--noise fbm|gradient] [--quick] [--fps-only] [--only 0|1|2|3]
 *
 * FPS counts tn_render_frame() only (the scene is built once, nothing is written). RMSE is over
 * every channel of the sRGB-encoded image, in 8-bit levels (0..255), averaged over K frames
 * spread along the path; the reference marches at --ref-step (default 0.001) without jitter.
 *
 * With the no-fog setting, two Embree probes follow each frame: the same camera rays and the
 * shadow rays of their hits on the same threads, and nothing else (tn__render_probe), once in
 * the frame's packets of 16 and once each ray its own query. The no-fog frame's time over a
 * probe's is what the shading, the mirror and crystal rays cost on top of Embree's share (goal:
 * at most 1.5). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fog/trace.h"
#include "teanoise_render.h"

typedef struct bench {
    uint32_t w, h;
    unsigned frames, rmse_frames, threads;
    float ref_step, step0; /* step0: the default step, kept when the fog is off */
    tn_render_scene *sc;
    tn_render_params *p;
    float *img, *ref;
    size_t n;
} bench;

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double now(void)
{
    return clock_s(CLOCK_MONOTONIC);
}

/* CPU time of all threads: on a shared machine it shows the work a frame takes even when
 * other jobs take cores away (the FPS column is wall-clock). */
static double cpu_now(void)
{
    return clock_s(CLOCK_PROCESS_CPUTIME_ID);
}

static int check(tn_status st, const char *what)
{
    if (st != TN_OK) {
        fprintf(stderr, "render_bench: %s: %s\n", what, tn_strerror(st));
        return -1;
    }
    return 0;
}

/* Configure the parameters for one setting: step 0 means no fog. */
static int setting(bench *b, float step, int jitter, uint32_t frame)
{
    if (check(tn_render_set_fog(b->p, step > 0.0f, step > 0.0f ? step : b->step0), "fog") ||
        check(tn_render_set_jitter(b->p, jitter), "jitter") ||
        check(tn_render_set_path(b->p, frame, b->frames), "path"))
        return -1;
    return 0;
}

/* Average FPS over the path; also the fog steps of an average frame. With probe, the two
 * probes after each frame, packets (kind 0) then single rays (kind 1): kind k's average time to
 * probe[k][0], its CPU time to probe[k][1] and its rays per frame to probe_rays[k]. */
static int fps_of(bench *b, float step, double *fps, double *cpu, double *steps_avg,
                  double *rays_avg, double (*probe)[2], double *probe_rays)
{
    double total = 0.0, steps = 0.0, rays = 0.0, c0 = cpu_now(), pc_all = 0.0;
    double ptotal[2] = {0.0, 0.0}, pc[2] = {0.0, 0.0}, prays[2] = {0.0, 0.0};
    unsigned f;
    int k;
    for (f = 0; f < b->frames; f++) {
        tn_render_stats st;
        double t0;
        if (setting(b, step, 1, f))
            return -1;
        t0 = now();
        if (check(tn_render_frame(b->sc, b->p, b->img, b->n, &st), "render"))
            return -1;
        total += now() - t0;
        steps += (double)st.fog_steps;
        rays += (double)st.rays;
        for (k = 0; probe && k < 2; k++) {
            double p0 = cpu_now();
            t0 = now();
            if (check(tn__render_probe(b->sc, b->p, k, &st), "probe"))
                return -1;
            ptotal[k] += now() - t0;
            pc[k] += cpu_now() - p0;
            prays[k] += (double)st.rays;
        }
    }
    for (k = 0; probe && k < 2; k++) {
        probe[k][0] = ptotal[k] / b->frames;
        probe[k][1] = pc[k] / b->frames;
        probe_rays[k] = prays[k] / b->frames;
        pc_all += pc[k];
    }
    c0 += pc_all; /* the frames' CPU time alone */
    *fps = (double)b->frames / total;
    *cpu = (cpu_now() - c0) / b->frames;
    *steps_avg = steps / b->frames;
    *rays_avg = rays / b->frames;
    return 0;
}

static double rmse8(const float *a, const float *ref, size_t n)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        double d = 255.0 * ((double)a[i] - (double)ref[i]);
        s += d * d;
    }
    return sqrt(s / (double)n);
}

/* A numeric option: its range, whether it is a whole number, and the value given. */
typedef struct num_opt {
    const char *name;
    double lo, hi;
    int whole, given;
    double v;
} num_opt;

/* The whole text v as a number in [lo, hi] (whole if asked) into *out; 0 when it is not one. */
static int number(const char *opt, const char *v, double lo, double hi, int whole, double *out)
{
    char *end;
    double x = strtod(v, &end);
    if (end == v || *end || !(x >= lo && x <= hi) || (whole && x != floor(x))) {
        fprintf(stderr, "render_bench: %s: expected a%s number in [%g, %g], got '%s'\n", opt,
                whole ? " whole" : "", lo, hi, v);
        return 0;
    }
    *out = x;
    return 1;
}

int main(int argc, char **argv)
{
    static const float steps[3] = {0.1f, 0.05f, 0.01f};
    static const char *probe_name[2] = {"packets", "single rays"};
    bench b;
    double fps[4], cpu[4], fsteps[4], frays[4], err[3][2], probe[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    double probe_rays[2] = {0.0, 0.0};
    unsigned i, k;
    int quick = 0, fps_only = 0, only = -1;
    /* --only: one setting, for profiling (0 = no fog); --threads 0 = every core. */
    num_opt nums[] = {{"--width", 1, 16384, 1, 0, 0},   {"--height", 1, 16384, 1, 0, 0},
                      {"--frames", 1, 1e6, 1, 0, 0},    {"--rmse-frames", 0, 1e6, 1, 0, 0},
                      {"--ref-step", 1e-4, 1, 0, 0, 0}, {"--only", 0, 3, 1, 0, 0},
                      {"--threads", 0, 256, 1, 0, 0}};
    tn_noise_kind noise;
    unsigned octaves;
    char fog[32];
    memset(&b, 0, sizeof b);
    /* The library's defaults, but for what the table varies. */
    if (check(tn_render_params_create(&b.p), "params"))
        return 1;
    tn_render_get_size(b.p, &b.w, &b.h);
    tn_render_get_fog(b.p, NULL, &b.step0);
    tn_render_get_fog_noise(b.p, &noise, &octaves);
    b.threads = tn_render_get_threads(b.p);
    b.frames = 24;
    b.rmse_frames = 3;
    b.ref_step = 0.001f;
    for (i = 1; i < (unsigned)argc; i++) {
        const char *a = argv[i], *v = i + 1 < (unsigned)argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--quick") == 0 || strcmp(a, "--fps-only") == 0) {
            *(a[2] == 'q' ? &quick : &fps_only) = 1;
            continue;
        }
        if (!v) {
            fprintf(stderr, "render_bench: %s needs a value (see the header of render_bench.c)\n", a);
            return 2;
        }
        i++;
        for (k = 0; k < sizeof nums / sizeof nums[0]; k++)
            if (strcmp(a, nums[k].name) == 0)
                break;
        if (k < sizeof nums / sizeof nums[0]) {
            if (!number(a, v, nums[k].lo, nums[k].hi, nums[k].whole, &nums[k].v))
                return 2;
            nums[k].given = 1;
        }
        else if (strcmp(a, "--noise") == 0 && (!strcmp(v, "fbm") || !strcmp(v, "gradient")))
            noise = strcmp(v, "fbm") == 0 ? TN_NOISE_FBM : TN_NOISE_GRADIENT;
        else {
            fprintf(stderr, "render_bench: unknown option %s\n", a);
            return 2;
        }
    }
    if (quick) {
        b.frames = 4;
        b.rmse_frames = 1;
        b.ref_step = 0.0025f;
    }
    /* Given options win over --quick's. */
    if (nums[0].given)
        b.w = (uint32_t)nums[0].v;
    if (nums[1].given)
        b.h = (uint32_t)nums[1].v;
    if (nums[2].given)
        b.frames = (unsigned)nums[2].v;
    if (nums[3].given)
        b.rmse_frames = (unsigned)nums[3].v;
    if (nums[4].given)
        b.ref_step = (float)nums[4].v;
    if (nums[5].given)
        only = (int)nums[5].v;
    if (nums[6].given)
        b.threads = (unsigned)nums[6].v;
    if (fps_only || only >= 0)
        b.rmse_frames = 1;
    if (b.frames < 1 || b.rmse_frames < 1 || b.rmse_frames > b.frames) {
        fprintf(stderr, "render_bench: need 1 <= --rmse-frames <= --frames\n");
        return 2;
    }
    if (check(tn_render_set_size(b.p, b.w, b.h), "size") ||
        check(tn_render_set_threads(b.p, b.threads), "threads") ||
        check(tn_render_set_fog_noise(b.p, noise, octaves), "noise") ||
        check(tn_render_scene_create(&b.sc, b.p), "scene"))
        return 1;
    b.n = (size_t)b.w * b.h * 3u;
    b.img = malloc(b.n * sizeof *b.img);
    b.ref = malloc(b.n * sizeof *b.ref);
    if (!b.img || !b.ref) {
        fprintf(stderr, "render_bench: out of memory\n");
        return 1;
    }
    memset(fps, 0, sizeof fps);
    memset(cpu, 0, sizeof cpu);
    memset(fsteps, 0, sizeof fsteps);
    memset(frays, 0, sizeof frays);
    for (i = 0; i < 4; i++) {
        if (only >= 0 && (int)i != only)
            continue;
        if (fps_of(&b, i == 0 ? 0.0f : steps[i - 1], &fps[i], &cpu[i], &fsteps[i], &frays[i],
                   i == 0 ? probe : NULL, probe_rays))
            return 1;
        fprintf(stderr, "render_bench: %s: %.2f FPS, %.3f CPU s/frame\n",
                i == 0 ? "no fog" : "fog", fps[i], cpu[i]);
        for (k = 0; i == 0 && k < 2; k++)
            fprintf(stderr, "render_bench: Embree probe, %s: %.1f ms/frame, %.3f CPU s/frame; "
                    "no-fog frame / probe = %.2f (CPU time: %.2f)\n", probe_name[k],
                    1e3 * probe[k][0], probe[k][1], 1.0 / fps[0] / probe[k][0],
                    cpu[0] / probe[k][1]);
    }
    memset(err, 0, sizeof err);
    for (k = 0; k < (fps_only || only >= 0 ? 0 : b.rmse_frames); k++) {
        uint32_t frame = (uint32_t)(k * b.frames / b.rmse_frames);
        if (setting(&b, b.ref_step, 0, frame) ||
            check(tn_render_frame(b.sc, b.p, b.ref, b.n, NULL), "reference"))
            return 1;
        tn_render_encode_srgb(b.ref, b.n);
        for (i = 0; i < 3; i++) {
            int jit;
            for (jit = 0; jit < 2; jit++) {
                if (setting(&b, steps[i], jit, frame) ||
                    check(tn_render_frame(b.sc, b.p, b.img, b.n, NULL), "render"))
                    return 1;
                tn_render_encode_srgb(b.img, b.n);
                err[i][jit] += rmse8(b.img, b.ref, b.n) / b.rmse_frames;
            }
        }
    }
    if (noise == TN_NOISE_FBM)
        snprintf(fog, sizeof fog, "%u-octave fBm", octaves);
    else
        snprintf(fog, sizeof fog, "gradient noise");
    printf("Fog renderer, %ux%u, %u threads (0 = all cores), fog of %s, camera orbit of %u "
           "frames;\nRMSE in 8-bit sRGB levels against step %g without jitter, over %u "
           "frame(s).\n\n",
           (unsigned)b.w, (unsigned)b.h, b.threads, fog, b.frames,
           (double)b.ref_step, b.rmse_frames);
    printf("| setting | FPS | paper FPS | goal (2x) | CPU s/frame | fog samples/frame | rays/frame |"
           " RMSE jitter | RMSE no jitter |\n|---|---|---|---|---|---|---|---|---|\n");
    {
        static const double paper[4] = {8.63, 3.33, 2.07, 0.557};
        static const char *names[4] = {"no fog", "step 0.1", "step 0.05", "step 0.01"};
        for (i = 0; i < 4; i++) {
            printf("| %s | %.2f | %.3g | %.3g | %.3f | %.0f | %.0f |", names[i], fps[i], paper[i],
                   2.0 * paper[i], cpu[i], fsteps[i], frays[i]);
            if (i == 0)
                printf(" - | - |\n");
            else
                printf(" %.3f | %.3f |\n", err[i - 1][1], err[i - 1][0]);
        }
    }
    if (probe[0][0] > 0.0 && probe[1][0] > 0.0)
        printf("\nEmbree probe (the frame's camera rays and the shadow rays of their hits, %.0f "
               "rays, same threads), no-fog frame / probe (goal: at most 1.5):\n"
               "- in the frame's packets of 16: %.1f ms a frame (%.3f CPU s); the frame takes "
               "%.2f times that (%.2f in CPU time);\n"
               "- each ray its own query (rtcIntersect1, rtcOccluded1; %.0f rays): %.1f ms a "
               "frame (%.3f CPU s); the frame takes %.2f times that (%.2f in CPU time).\n",
               probe_rays[0], 1e3 * probe[0][0], probe[0][1], 1.0 / fps[0] / probe[0][0],
               cpu[0] / probe[0][1], probe_rays[1], 1e3 * probe[1][0], probe[1][1],
               1.0 / fps[0] / probe[1][0], cpu[0] / probe[1][1]);
    tn_render_scene_free(b.sc);
    tn_render_params_free(b.p);
    free(b.img);
    free(b.ref);
    return 0;
}
