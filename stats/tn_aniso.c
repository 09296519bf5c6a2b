/* tn_aniso - the anisotropy of every noise kind (issue 15's measure, st_anisotropy_of): an
 * N x N image at S lattice cells per pixel (default 4096, 1/16), its periodogram, the power in
 * 36 angle bins of 5 degrees at radii 0.5-2x the spectral peak, max / mean. Also each image's
 * range and standard deviation, and the classic (0.1) 2D gradient noise for comparison. 3D
 * noise is also measured off the xy planes (xz, yz and a plane across the lattice's diagonal,
 * normal (1, 1, 1)), sampled point by point.
 *
 * The measure's own noise grows as the spectral peak moves in: the annulus holds fewer
 * frequencies, so each bin's mean is noisier and the largest of 36 is further above 1 (slices
 * of 3D and 4D noise peak at lower radii than 2D noise). Two columns tell that noise from a
 * real direction preference: the isotropic reference, the measure on periodograms drawn for a
 * field with the image's own radial profile and no preferred direction (each frequency's power
 * the profile at its radius times an Exp(1) variate, the same for k and -k: the periodogram of
 * an isotropic Gaussian field), averaged over draws; and with --keys K, the measure of the
 * 36 bins averaged over K images of K keys, whose bin noise is sqrt(K) times smaller. */
#include <errno.h>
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
    int src; /* FILL, or CLASSIC: the 0.1 gradient noise from teanoise_core.h, or XZ / YZ / DIAG:
              * point functions on the xz (yz) plane, z the fixed y (x), or on the plane through
              * (z, z, z) with normal (1, 1, 1) */
} row;

enum { FILL, CLASSIC, XZ, YZ, DIAG };

static const row rows[] = {
    {"white", TN_NOISE_WHITE, TN_FRACTAL_NONE, 2, 0, 0, 0},
    {"value 2D", TN_NOISE_VALUE, TN_FRACTAL_NONE, 2, 0, 0, 0},
    {"value 3D, z = 0.5", TN_NOISE_VALUE, TN_FRACTAL_NONE, 3, 0.5f, 0, 0},
    {"gradient 2D", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 2, 0, 0, 0},
    {"gradient 3D, z = 0", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.0f, 0, 0},
    {"gradient 3D, z = 0.3", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.3f, 0, 0},
    {"gradient 3D, z = 0.5", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.5f, 0, 0},
    {"gradient 3D, xz plane, y = 0.3", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.3f, 0, XZ},
    {"gradient 3D, diagonal plane (normal 1,1,1)", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0.3f, 0,
     DIAG},
    {"gradient 4D, z = w = 0", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 4, 0.0f, 0.0f, 0},
    {"gradient 4D, z = 0.3, w = 0.6", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 4, 0.3f, 0.6f, 0},
    {"gradient 2D fBm, 6 octaves", TN_NOISE_GRADIENT, TN_FRACTAL_FBM, 2, 0, 0, 0},
    {"gradient 2D ridged, 6", TN_NOISE_GRADIENT, TN_FRACTAL_RIDGED, 2, 0, 0, 0},
    {"classic 2D gradient (0.1)", TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 2, 0, 0, CLASSIC},
    {"simplex 2D", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 2, 0, 0, 0},
    {"simplex 3D, z = 0", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 3, 0.0f, 0, 0},
    {"simplex 3D, z = 0.3", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 3, 0.3f, 0, 0},
    {"simplex 3D, z = 1.7", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 3, 1.7f, 0, 0},
    {"simplex 3D, xz slice, y = 0.3", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 3, 0.3f, 0, XZ},
    {"simplex 3D, yz slice, x = 0.3", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 3, 0.3f, 0, YZ},
    {"simplex 4D, z = w = 0", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 4, 0.0f, 0.0f, 0},
    {"simplex 4D, z = 0.3, w = 0.6", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 4, 0.3f, 0.6f, 0},
    {"simplex 4D, z = 0.5, w = 0", TN_NOISE_SIMPLEX, TN_FRACTAL_NONE, 4, 0.5f, 0.0f, 0},
    {"cellular 2D (F1, Euclidean)", TN_NOISE_CELLULAR, TN_FRACTAL_NONE, 2, 0, 0, 0},
};

static void help(void)
{
    printf("usage: tn_aniso [--size N] [--scale S] [--keys K] [--draws D] [--only TEXT]\n"
           "                [--md FILE]\n\n"
           "The anisotropy (max / mean of the power in 36 angle bins of 5 degrees at radii\n"
           "0.5-2x the spectral peak) of every noise kind, 4 rounds, the fixed key, on an N x N\n"
           "image (default 4096) at S lattice cells per pixel (default 1/16); 1.0 is isotropic.\n"
           "The measure has noise of its own, larger where the spectral peak is at a lower\n"
           "radius: 'isotropic ref.' is the mean measure of D (default 4, 0: none) periodograms\n"
           "drawn for an isotropic field with the image's radial profile, and --keys K (default\n"
           "1, up to 64) adds the measure of the bins averaged over K images of K keys (key word\n"
           "3 plus 0..K-1). --only measures the rows whose name contains TEXT. Simplex and\n"
           "cellular noise are measured where the library has them.\n\n"
           "exit status: 0 done, 1 runtime failure, 2 usage error\n");
}

/* Row r's image under the default key with key_add added to word 3. */
static tn_status field(const row *r, uint32_t n, float scale, uint32_t key_add, float *out)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(n, n, scale);
    tn_noise_params_default(&p);
    p.key.k[3] += key_add;
    if (r->src == CLASSIC) {
        tn_core_key k = tn_core_key_make(p.key.k[0], p.key.k[1], p.key.k[2], p.key.k[3]);
        uint32_t i, j;
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++)
                out[(size_t)j * n + i] =
                    tn_core_gradient2_classic((float)i * scale, (float)j * scale, k, 4u, 0u);
        return TN_OK;
    }
    p.rounds = r->kind == TN_NOISE_WHITE ? TN_ROUNDS_WHITE_DEFAULT : TN_ROUNDS_NOISE_DEFAULT;
    if (r->src == XZ || r->src == YZ || r->src == DIAG) {
        /* The diagonal plane's unit vectors: (1, -1, 0) / sqrt 2 and (1, 1, -2) / sqrt 6. */
        const double e1 = 0.70710678118654752, e2 = 0.40824829046386302;
        uint32_t i, j;
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++) {
                double u = (double)i * scale, v = (double)j * scale;
                float x[4] = {(float)u, r->z, (float)v, 0.0f};
                if (r->src == YZ) {
                    x[0] = r->z;
                    x[1] = (float)u;
                } else if (r->src == DIAG) {
                    x[0] = (float)(r->z + u * e1 + v * e2);
                    x[1] = (float)(r->z - u * e1 + v * e2);
                    x[2] = (float)(r->z - 2.0 * v * e2);
                }
                out[(size_t)j * n + i] = tn_noise_point(&p, r->kind, 3, x, NULL);
            }
        return TN_OK;
    }
    p.fractal = r->fractal;
    g.dims = r->dims;
    g.z = r->z;
    g.w = r->w;
    if (r->kind == TN_NOISE_WHITE)
        g.dx = g.dy = 1.0f;
    return tn_noise_fill(&p, r->kind, &g, out, 0);
}

/* The isotropic reference: s's power replaced, draws times, by its radial profile (the mean
 * over each ring of rounded radius; 0 beyond n/2) times Exp(1) variates, one per conjugate
 * pair {k, -k} (index v * n + u and its mirror ((n - v) % n) * n + (n - u) % n; the lower of
 * the two draws it, from stream position draw * n * n + its index); the mean of the measure
 * around the image's own peak (a flat spectrum's peak is wherever its noise put it, and a
 * redrawn one would move it). s's power is overwritten. */
static tn_status iso_reference(st_spectrum *s, uint32_t peak, unsigned draws, double *ratio)
{
    uint32_t n = s->n, u, v;
    double *mean = malloc(n / 2 * sizeof *mean), *e = malloc(n * sizeof *e), sum = 0.0;
    size_t *count = malloc(n / 2 * sizeof *count);
    tn_stream st;
    tn_status rc = TN_OK;
    unsigned d;
    if (!mean || !e || !count) {
        rc = TN_ERR_NOMEM;
        goto done;
    }
    st_radial_profile(s, mean, count);
    memset(&st, 0, sizeof st);
    st.key.k[0] = 0x15u; /* any fixed key: the draws only need to be independent of the image */
    st.rounds = 8;
    for (d = 0; d < draws; d++) {
        st_anisotropy a;
        for (v = 0; v < n; v++) {
            uint64_t at = ((uint64_t)d * n + v) * n;
            if ((rc = tn_fill_exponential_f64(&st, at, e, n, 1.0, 0)) != TN_OK)
                goto done;
            for (u = 0; u < n; u++) {
                size_t i = (size_t)v * n + u, m = (size_t)((n - v) % n) * n + (n - u) % n;
                double fu = (double)u - n / 2, fv = (double)v - n / 2;
                size_t r = (size_t)floor(sqrt(fu * fu + fv * fv) + 0.5);
                if (i > m)
                    continue;
                s->power[i] = s->power[m] = (r < n / 2 ? mean[r] : 0.0) * e[u];
            }
        }
        st_anisotropy_at(s, peak, &a);
        sum += a.ratio;
    }
    *ratio = draws ? sum / draws : NAN;
done:
    free(mean);
    free(e);
    free(count);
    return rc;
}

/* Row r's measure over `keys` images: the first image's (issue 15's measure), that of the bins
 * averaged over all images, the first image's isotropic reference, peak, range and std. */
typedef struct result {
    double ratio, ratio_keys, iso, lo, hi, sd;
    uint32_t peak;
} result;

static tn_status measure(const row *r, uint32_t n, float scale, unsigned keys, unsigned draws,
                         float *f, result *res)
{
    double bins[36] = {0}, sum = 0.0, top = 0.0;
    unsigned kk;
    int b;
    for (kk = 0; kk < keys; kk++) {
        st_spectrum s;
        st_anisotropy a;
        size_t i, cnt = (size_t)n * n;
        tn_status st = field(r, n, scale, kk, f);
        if (st != TN_OK)
            return st;
        if (kk == 0) {
            double m = 0.0, v = 0.0;
            res->lo = 1e9;
            res->hi = -1e9;
            for (i = 0; i < cnt; i++) {
                res->lo = f[i] < res->lo ? f[i] : res->lo;
                res->hi = f[i] > res->hi ? f[i] : res->hi;
                m += f[i];
            }
            m /= (double)cnt;
            for (i = 0; i < cnt; i++)
                v += (f[i] - m) * (f[i] - m);
            res->sd = sqrt(v / (double)cnt);
        }
        if ((st = st_spectrum_compute(f, n, &s)) != TN_OK)
            return st;
        st_anisotropy_of(&s, &a);
        for (b = 0; b < 36; b++)
            bins[b] += a.bins[b];
        if (kk == 0) {
            res->ratio = a.ratio;
            res->peak = a.peak;
            res->iso = NAN;
            if (draws && (st = iso_reference(&s, a.peak, draws, &res->iso)) != TN_OK) {
                st_spectrum_free(&s);
                return st;
            }
        }
        st_spectrum_free(&s);
    }
    for (b = 0; b < 36; b++) {
        sum += bins[b];
        top = bins[b] > top ? bins[b] : top;
    }
    res->ratio_keys = top / (sum / 36.0);
    return TN_OK;
}

int main(int argc, char **argv)
{
    static const struct option lo[] = {{"size", required_argument, NULL, 'n'},
                                       {"scale", required_argument, NULL, 's'},
                                       {"keys", required_argument, NULL, 'k'},
                                       {"draws", required_argument, NULL, 'd'},
                                       {"md", required_argument, NULL, 'm'},
                                       {"only", required_argument, NULL, 'o'},
                                       {"help", no_argument, NULL, 'h'},
                                       {NULL, 0, NULL, 0}};
    long size = 4096, keys = 1, draws = 4;
    double scale = 1.0 / 16;
    const char *md = NULL, *only = NULL;
    st_out o;
    FILE *out = stdout;
    float *f;
    size_t r;
    int c, rc = ST_EXIT_OK;
    st_prog = "tn_aniso";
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
        case 'k':
            keys = strtol(optarg, &end, 10);
            if (*end || end == optarg || keys < 1 || keys > 64)
                return st_usage("--keys must be 1..64, not '%s'", optarg);
            break;
        case 'd':
            draws = strtol(optarg, &end, 10);
            if (*end || end == optarg || draws < 0 || draws > 64)
                return st_usage("--draws must be 0..64, not '%s'", optarg);
            break;
        case 'm': md = optarg; break;
        case 'o': only = optarg; break;
        case 'h': help(); return 0;
        default: return ST_EXIT_USAGE;
        }
    }
    if (optind < argc)
        return st_usage("unexpected argument '%s'", argv[optind]);
    if (only) {
        for (r = 0; r < sizeof rows / sizeof rows[0] && !strstr(rows[r].name, only); r++)
            ;
        if (r == sizeof rows / sizeof rows[0])
            return st_usage("--only: no row's name contains '%s'", only);
    }
    f = malloc((size_t)size * size * sizeof *f);
    if (!f)
        return st_fail("out of memory");
    /* The table goes through st_out: every write is checked and a failed run leaves no file. */
    if (md && !(out = st_out_open(&o, md))) {
        free(f);
        return st_fail("cannot create %s: %s", md, st_out_why(&o));
    }
    fprintf(out, "| noise (%ldx%ld, scale %g, 4 rounds) | anisotropy | isotropic ref. (%ld draws) ",
            size, size, scale, draws);
    if (keys > 1)
        fprintf(out, "| %ld keys ", keys);
    fprintf(out, "| peak (bins) | min | max | std |\n|---|---|---|%s---|---|---|---|\n",
            keys > 1 ? "---|" : "");
    for (r = 0; r < sizeof rows / sizeof rows[0]; r++) {
        result res;
        tn_status st;
        if (only && !strstr(rows[r].name, only))
            continue;
        st = measure(&rows[r], (uint32_t)size, (float)scale, (unsigned)keys,
                               (unsigned)draws, f, &res);
        if (st == TN_ERR_UNSUPPORTED) {
            fprintf(out, "| %s | (not in this build: %s) | |%s | | | |\n", rows[r].name,
                    tn_strerror(st), keys > 1 ? " |" : "");
            continue;
        }
        if (st != TN_OK) {
            /* The spectrum is normalised by the variance: a constant image (gradient noise
             * sampled on its lattice points only, --scale 1) has none. */
            rc = st_fail("%s: %s%s", rows[r].name, tn_strerror(st),
                         st == TN_ERR_INVALID_ARGUMENT ? " (constant field?)" : "");
            break;
        }
        fprintf(out, "| %s | %.3f | ", rows[r].name, res.ratio);
        if (draws)
            fprintf(out, "%.3f ", res.iso);
        if (keys > 1)
            fprintf(out, "| %.3f ", res.ratio_keys);
        fprintf(out, "| %u | %.3f | %.3f | %.3f |\n", res.peak, res.lo, res.hi, res.sd);
        /* Row by row, so that a long run shows its progress and a full disk stops it. */
        if (fflush(out) != 0) {
            rc = st_fail("writing %s: %s", md ? md : "standard output", strerror(errno));
            break;
        }
    }
    free(f);
    if (md && st_out_close(&o, rc == ST_EXIT_OK) != 0 && rc == ST_EXIT_OK)
        rc = st_fail("writing %s: %s", md, st_out_why(&o));
    /* The rows were flushed one by one, so a failed write shows in the error flag. */
    if (!md && (fflush(stdout) != 0 || ferror(stdout)) && rc == ST_EXIT_OK)
        rc = st_fail("writing standard output: %s", strerror(errno));
    return rc;
}
