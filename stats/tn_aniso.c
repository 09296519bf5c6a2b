/* tn_aniso - the anisotropy of every noise kind (issue 15's measure, st_anisotropy_of): an
 * N x N image at S lattice cells per pixel (default 4096, 1/16), its periodogram, the power in
 * 36 angle bins of 5 degrees at radii 0.5-2x the spectral peak, max / mean. Also each image's
 * range and standard deviation, and the classic (0.1) 2D gradient noise for comparison. 3D
 * gradient noise is also measured off the xy planes: an xz plane and a plane across the
 * lattice's diagonal (normal (1, 1, 1)), sampled point by point. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "opts.h"
#include "spectrum.h"
#include "teanoise_core.h"

typedef struct row {
    const char *name;
    tn_noise_kind kind;
    tn_fractal fractal;
    int dims;
    float z, w;
    int classic; /* the 0.1 gradient noise, from teanoise_core.h */
    int plane;   /* 0: the xy plane at (z, w); 1: the xz plane at y = z; 2: the plane through
                    (z, z, z) with normal (1, 1, 1) */
} row;

static const row rows[] = {
    {"white", TN_NOISE_WHITE, TN_FRACTAL_NONE, 2, 0, 0, 0, 0},
    {"value 2D", TN_NOISE_VALUE, TN_FRACTAL_NONE, 2, 0, 0, 0, 0},
    {"value 3D, z = 0.5", TN_NOISE_VALUE, TN_FRACTAL_NONE, 3, 0.5f, 0, 0, 0},
    {"gradient 2D", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 2, 0, 0, 0, 0},
    {"gradient 3D, z = 0", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.0f, 0, 0, 0},
    {"gradient 3D, z = 0.3", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.3f, 0, 0, 0},
    {"gradient 3D, z = 0.5", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.5f, 0, 0, 0},
    {"gradient 3D, xz plane, y = 0.3", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.3f, 0, 0, 1},
    {"gradient 3D, diagonal plane (normal 1,1,1)", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.3f,
     0, 0, 2},
    {"gradient 4D, z = w = 0", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 4, 0.0f, 0.0f, 0, 0},
    {"gradient 4D, z = 0.3, w = 0.6", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 4, 0.3f, 0.6f, 0, 0},
    {"gradient 2D fBm, 6 octaves", TN_NOISE_GRADIENT, TN_FRACTAL_FBM, 2, 0, 0, 0, 0},
    {"gradient 2D ridged, 6", TN_NOISE_GRADIENT, TN_FRACTAL_RIDGED, 2, 0, 0, 0, 0},
    {"classic 2D gradient (0.1)", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 2, 0, 0, 1, 0},
    {"simplex 2D", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 2, 0, 0, 0, 0},
    {"simplex 3D, z = 0.3", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 3, 0.3f, 0, 0, 0},
    {"simplex 4D, z = 0.3, w = 0.6", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 4, 0.3f, 0.6f, 0, 0},
    {"cellular 2D (F1, Euclidean)", TN_NOISE_CELLULAR, TN_FRACTAL_NONE, 2, 0, 0, 0, 0},
};

static void help(void)
{
    printf("usage: tn_aniso [--size N] [--scale S] [--md FILE]\n\n"
           "The anisotropy (max / mean of the power in 36 angle bins of 5 degrees at radii\n"
           "0.5-2x the spectral peak) of every noise kind, 4 rounds, the fixed key, on an N x N\n"
           "image (default 4096) at S lattice cells per pixel (default 1/16); 1.0 is isotropic\n"
           "(about 1.03 is the estimate's own noise at 4096). Simplex and cellular noise are\n"
           "measured where the library has them.\n\n"
           "exit status: 0 done, 1 runtime failure, 2 usage error\n");
}

static tn_status field(const row *r, uint32_t n, float scale, float *out)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(n, n, scale);
    tn_noise_params_default(&p);
    if (r->classic) {
        tn_core_key k = tn_core_key_make(p.key.k[0], p.key.k[1], p.key.k[2], p.key.k[3]);
        uint32_t i, j;
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++)
                out[(size_t)j * n + i] =
                    tn_core_gradient2_classic((float)i * scale, (float)j * scale, k, 4u, 0u);
        return TN_OK;
    }
    p.fractal = r->fractal;
    p.rounds = r->kind == TN_NOISE_WHITE ? TN_ROUNDS_WHITE_DEFAULT : TN_ROUNDS_NOISE_DEFAULT;
    if (r->plane) {
        /* Unit vectors of the diagonal plane: (1, -1, 0) / sqrt 2 and (1, 1, -2) / sqrt 6. */
        const double e1 = 0.70710678118654752, e2 = 0.40824829046386302;
        uint32_t i, j;
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++) {
                double u = (double)i * scale, v = (double)j * scale;
                float x[4] = {(float)u, r->z, (float)v, 0.0f};
                if (r->plane == 2) {
                    x[0] = (float)(r->z + u * e1 + v * e2);
                    x[1] = (float)(r->z - u * e1 + v * e2);
                    x[2] = (float)(r->z - 2.0 * v * e2);
                }
                out[(size_t)j * n + i] = tn_noise_point(&p, r->kind, 3, x, NULL);
            }
        return TN_OK;
    }
    g.dims = r->dims;
    g.z = r->z;
    g.w = r->w;
    if (r->kind == TN_NOISE_WHITE)
        g.dx = g.dy = 1.0f;
    return tn_noise_fill(&p, r->kind, &g, out, 0);
}

int main(int argc, char **argv)
{
    static const struct option lo[] = {{"size", required_argument, NULL, 'n'},
                                       {"scale", required_argument, NULL, 's'},
                                       {"md", required_argument, NULL, 'm'},
                                       {"help", no_argument, NULL, 'h'},
                                       {NULL, 0, NULL, 0}};
    long size = 4096;
    double scale = 1.0 / 16;
    const char *md = NULL;
    FILE *out = stdout;
    float *f;
    size_t r;
    int c;
    while ((c = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
        char *end;
        switch (c) {
        case 'n':
            size = strtol(optarg, &end, 10);
            if (*end || size < 64 || size > 8192 || size % 2)
                return st_usage("--size must be even, 64..8192, not '%s'", optarg);
            break;
        case 's':
            scale = strtod(optarg, &end);
            if (*end || !(scale > 0.0) || scale > 1.0)
                return st_usage("--scale must be in (0, 1], not '%s'", optarg);
            break;
        case 'm': md = optarg; break;
        case 'h': help(); return 0;
        default: return 2;
        }
    }
    if (optind < argc)
        return st_usage("unexpected argument '%s'", argv[optind]);
    f = malloc((size_t)size * size * sizeof *f);
    if (!f)
        return st_fail("out of memory");
    if (md && !(out = fopen(md, "w"))) {
        free(f);
        return st_fail("cannot write %s", md);
    }
    fprintf(out, "| noise (%ldx%ld, scale %g, 4 rounds) | anisotropy | peak (bins) | min | max | "
                 "std |\n|---|---|---|---|---|---|\n",
            size, size, scale);
    for (r = 0; r < sizeof rows / sizeof rows[0]; r++) {
        st_spectrum s;
        st_anisotropy a;
        double lo = 1e9, hi = -1e9, m = 0.0, v = 0.0;
        size_t i, cnt = (size_t)size * size;
        tn_status st = field(&rows[r], (uint32_t)size, (float)scale, f);
        if (st != TN_OK) {
            fprintf(out, "| %s | (not in this build: %s) | | | | |\n", rows[r].name,
                    tn_strerror(st));
            continue;
        }
        for (i = 0; i < cnt; i++) {
            lo = f[i] < lo ? f[i] : lo;
            hi = f[i] > hi ? f[i] : hi;
            m += f[i];
        }
        m /= (double)cnt;
        for (i = 0; i < cnt; i++)
            v += (f[i] - m) * (f[i] - m);
        if ((st = st_spectrum_compute(f, (uint32_t)size, &s)) != TN_OK) {
            free(f);
            return st_fail("spectrum: %s", tn_strerror(st));
        }
        st_anisotropy_of(&s, &a);
        st_spectrum_free(&s);
        fprintf(out, "| %s | %.3f | %u | %.3f | %.3f | %.3f |\n", rows[r].name, a.ratio, a.peak,
                lo, hi, sqrt(v / (double)cnt));
        fflush(out);
    }
    if (out != stdout && fclose(out) != 0) {
        free(f);
        return st_fail("cannot write %s", md);
    }
    free(f);
    return 0;
}
