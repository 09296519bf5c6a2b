/* test_noise_sc.c - simplex and cellular noise: frozen vectors, 3D simplex's gradient balance,
 * 4D simplex's slices alike, ranges, derivatives against finite differences, continuity, tiling,
 * batch == point on every vector variant. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "teanoise.h"
#include "teanoise_core.h"
#include "tn_test.h"

/* Simplex noise's derivatives through the library's derivative point function. */
static tn_noise_deriv sderiv(const tn_noise_params *p, int dims, float x, float y, float z)
{
    float c[3];
    tn_noise_deriv d;
    c[0] = x;
    c[1] = y;
    c[2] = z;
    ck_assert_int_eq(tn_noise_deriv_point(p, TN_NOISE_SIMPLEX, dims, c, &d), TN_OK);
    return d;
}

static const char *const returns[] = {"f1", "f2", "f2-f1", "value"};
static const char *const metrics[] = {"euclidean", "manhattan", "chebyshev"};

static int index_of(const char *const *names, int n, const char *s)
{
    int i;
    for (i = 0; i < n; i++)
        if (strcmp(names[i], s) == 0)
            return i;
    return -1;
}

/* A 1x1 grid at (x, y, z): the batch path at one point. */
static float fill_one(const tn_noise_params *p, tn_noise_kind kind, int dims, float x, float y,
                      float z)
{
    tn_grid g = tn_grid_make(1, 1, 1.0f);
    float v = NAN;
    g.x0 = x;
    g.y0 = y;
    g.z = z;
    g.dims = dims;
    ck_assert_int_eq(tn_noise_fill(p, kind, &g, &v, 1), TN_OK);
    return v;
}

START_TEST(frozen_simplex)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "simplex", rest, sizeof rest)) {
        tn_noise_params p;
        unsigned dims;
        uint32_t x, y, z, w, want;
        float got;
        tn_noise_params_default(&p);
        ck_assert_int_eq(sscanf(rest, "%u %u %x %x %x %x %x %x %x %x %x", &dims, &p.rounds,
                                &p.key.k[0], &p.key.k[1], &p.key.k[2], &p.key.k[3], &x, &y, &z,
                                &w, &want),
                         11);
        got = dims == 2   ? tn_simplex2(&p, tn_test_float(x), tn_test_float(y))
              : dims == 3 ? tn_simplex3(&p, tn_test_float(x), tn_test_float(y), tn_test_float(z))
                          : tn_simplex4(&p, tn_test_float(x), tn_test_float(y), tn_test_float(z),
                                        tn_test_float(w));
        ck_assert_msg(tn_test_bits(got) == want, "simplex %uD at (%g, %g, %g, %g): %.9g != %.9g",
                      dims, tn_test_float(x), tn_test_float(y), tn_test_float(z), tn_test_float(w),
                      got, tn_test_float(want));
        if (dims < 4)
            ck_assert_uint_eq(
                tn_test_bits(fill_one(&p, TN_NOISE_SIMPLEX, (int)dims, tn_test_float(x),
                                      tn_test_float(y), tn_test_float(z))),
                want);
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 90);
}
END_TEST

START_TEST(frozen_simplex_deriv)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "simplex_deriv", rest, sizeof rest)) {
        tn_noise_params p;
        unsigned dims;
        uint32_t x, y, z, want[4];
        tn_noise_deriv d;
        tn_noise_params_default(&p);
        ck_assert_int_eq(sscanf(rest, "%u %u %x %x %x %x %x %x %x %x %x %x %x", &dims,
                                &p.rounds, &p.key.k[0], &p.key.k[1], &p.key.k[2], &p.key.k[3],
                                &x, &y, &z, &want[0], &want[1], &want[2], &want[3]),
                         13);
        d = sderiv(&p, (int)dims, tn_test_float(x), tn_test_float(y), tn_test_float(z));
        ck_assert_msg(tn_test_bits(d.v) == want[0] && tn_test_bits(d.dx) == want[1] &&
                          tn_test_bits(d.dy) == want[2] && tn_test_bits(d.dz) == want[3],
                      "simplex_deriv %uD at (%g, %g, %g): (%.9g %.9g %.9g %.9g)", dims,
                      tn_test_float(x), tn_test_float(y), tn_test_float(z), d.v, d.dx, d.dy, d.dz);
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 60);
}
END_TEST

START_TEST(frozen_cellular)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "cellular", rest, sizeof rest)) {
        tn_noise_params p;
        unsigned dims, px, py, pz;
        char ret[16], met[16];
        uint32_t jit, x, y, z, want;
        float got;
        tn_noise_params_default(&p);
        ck_assert_int_eq(sscanf(rest, "%u %u %x %x %x %x %u %u %u %15s %15s %x %x %x %x %x",
                                &dims, &p.rounds, &p.key.k[0], &p.key.k[1], &p.key.k[2],
                                &p.key.k[3], &px, &py, &pz, ret, met, &jit, &x, &y, &z, &want),
                         16);
        ck_assert_int_ge(index_of(returns, 4, ret), 0);
        ck_assert_int_ge(index_of(metrics, 3, met), 0);
        p.cell_return = (tn_cell_return)index_of(returns, 4, ret);
        p.distance = (tn_distance)index_of(metrics, 3, met);
        p.jitter = tn_test_float(jit);
        p.periods[0] = px;
        p.periods[1] = py;
        p.periods[2] = pz;
        got = dims == 2 ? tn_cellular2(&p, tn_test_float(x), tn_test_float(y))
                        : tn_cellular3(&p, tn_test_float(x), tn_test_float(y), tn_test_float(z));
        ck_assert_msg(tn_test_bits(got) == want,
                      "cellular %uD %s %s j=%g P=%u at (%g, %g, %g): %.9g != %.9g", dims, ret, met,
                      p.jitter, px, tn_test_float(x), tn_test_float(y), tn_test_float(z), got,
                      tn_test_float(want));
        ck_assert_uint_eq(tn_test_bits(fill_one(&p, TN_NOISE_CELLULAR, (int)dims, tn_test_float(x),
                                           tn_test_float(y), tn_test_float(z))),
                          want);
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 600);
}
END_TEST

/* A reproducible coordinate in [-r, r). */
static float coord(uint32_t *s, float r)
{
    *s = *s * 1664525u + 1013904223u;
    return ((float)(*s >> 8) * (1.0f / 16777216.0f) * 2.0f - 1.0f) * r;
}

/* Simplex noise stays in [-1, 1] and reaches beyond +-0.85 both ways (not washed out). */
/* 3D simplex's gradients: over every value of the hash's top 16 bits (all that picks one), the
 * twelve cube edges, each 5461 or 5462 times, so their covariance is a multiple of the identity
 * (the isotropy of every slice's spectrum rests on it) and their mean is 0, to a few counts in
 * 65536. */
START_TEST(simplex3_gradients_balanced)
{
    long sum[3] = {0, 0, 0}, cov[3][3] = {{0}};
    int count[27] = {0}, t, a, b, edges = 0;
    for (t = 0; t < 65536; t++) {
        tn_u32 h = (tn_u32)t << 16;
        int g[3];
        g[0] = (int)tn_core_sdot3(h, 1.0f, 0.0f, 0.0f);
        g[1] = (int)tn_core_sdot3(h, 0.0f, 1.0f, 0.0f);
        g[2] = (int)tn_core_sdot3(h, 0.0f, 0.0f, 1.0f);
        ck_assert_int_eq(abs(g[0]) + abs(g[1]) + abs(g[2]), 2);
        /* the low 16 bits do not matter */
        ck_assert(tn_core_sdot3(h | 0xFFFFu, 0.25f, 0.5f, 1.0f) ==
                  tn_core_sdot3(h, 0.25f, 0.5f, 1.0f));
        count[(g[0] + 1) * 9 + (g[1] + 1) * 3 + (g[2] + 1)]++;
        for (a = 0; a < 3; a++) {
            sum[a] += g[a];
            for (b = 0; b < 3; b++)
                cov[a][b] += g[a] * g[b];
        }
    }
    for (t = 0; t < 27; t++)
        if (count[t]) {
            edges++;
            ck_assert_msg(count[t] == 5461 || count[t] == 5462, "edge %d: %d", t, count[t]);
        }
    ck_assert_int_eq(edges, 12);
    for (a = 0; a < 3; a++) {
        ck_assert_msg(labs(sum[a]) <= 8, "mean %d: %ld", a, sum[a]);
        ck_assert_msg(labs(cov[a][a] - 65536L * 2 / 3) <= 8, "var %d: %ld", a, cov[a][a]);
        for (b = 0; b < 3; b++)
            if (a != b)
                ck_assert_msg(labs(cov[a][b]) <= 8, "cov %d %d: %ld", a, b, cov[a][b]);
    }
}
END_TEST

/* 4D simplex's xy slices are alike wherever they cut (z, w): in the lattice's own axes the
 * slice at z - w = 1/2 had 0.57 times the standard deviation of the one at z = w. */
START_TEST(simplex4_slices_alike)
{
    static const float zw[4][2] = {{0.0f, 0.0f}, {0.5f, 0.0f}, {0.25f, 0.75f}, {1.3f, 0.2f}};
    tn_noise_params p;
    double sd[4], lo = 1e9, hi = 0.0;
    int q, i, j, n = 256;
    tn_noise_params_default(&p);
    for (q = 0; q < 4; q++) {
        double m = 0.0, v = 0.0;
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++) {
                double f = tn_simplex4(&p, (float)i * 0.125f, (float)j * 0.125f, zw[q][0],
                                       zw[q][1]);
                m += f;
                v += f * f;
            }
        m /= (double)n * n;
        sd[q] = sqrt(v / ((double)n * n) - m * m);
        lo = sd[q] < lo ? sd[q] : lo;
        hi = sd[q] > hi ? sd[q] : hi;
    }
    ck_assert_msg(hi / lo < 1.1, "std %.3f %.3f %.3f %.3f", sd[0], sd[1], sd[2], sd[3]);
}
END_TEST

START_TEST(simplex_range)
{
    tn_noise_params p;
    uint32_t s = 12345;
    int dims = _i + 2, i;
    float lo = 0.0f, hi = 0.0f;
    tn_noise_params_default(&p);
    for (i = 0; i < 600000; i++) {
        float x = coord(&s, 300.0f), y = coord(&s, 300.0f), z = coord(&s, 300.0f);
        float w = coord(&s, 300.0f);
        float v = dims == 2 ? tn_simplex2(&p, x, y)
                  : dims == 3 ? tn_simplex3(&p, x, y, z) : tn_simplex4(&p, x, y, z, w);
        ck_assert_msg(v >= -1.0f && v <= 1.0f, "%dD (%g %g %g %g): %g", dims, x, y, z, w, v);
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
    }
    ck_assert_msg(lo < -0.85f && hi > 0.85f, "%dD range [%g, %g]", dims, lo, hi);
}
END_TEST

/* Every cellular return and distance stays in [-1, 1] and spans most of it. */
START_TEST(cellular_range)
{
    tn_noise_params p;
    uint32_t s = 777;
    int dims = _i / 12 + 2, ret = (_i / 3) % 4, met = _i % 3, i;
    float lo = 1.0f, hi = -1.0f;
    tn_noise_params_default(&p);
    p.cell_return = (tn_cell_return)ret;
    p.distance = (tn_distance)met;
    for (i = 0; i < 60000; i++) {
        float x = coord(&s, 100.0f), y = coord(&s, 100.0f), z = coord(&s, 100.0f);
        float v;
        p.jitter = (float)(i % 5) * 0.25f;
        v = dims == 2 ? tn_cellular2(&p, x, y) : tn_cellular3(&p, x, y, z);
        ck_assert_msg(v >= -1.0f && v <= 1.0f, "%dD %s %s: %g", dims, returns[ret],
                      metrics[met], v);
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
    }
    /* F2 is never 0: its low end is higher */
    ck_assert_msg(lo < (ret == 1 ? -0.6f : -0.9f) && hi > 0.5f, "%dD %s %s range [%g, %g]",
                  dims, returns[ret],
                  metrics[met], lo, hi);
}
END_TEST

/* Analytic derivatives agree with central differences in double steps of the float noise. */
START_TEST(simplex_derivatives)
{
    tn_noise_params p;
    uint32_t s = 99;
    int dims = _i + 2, i, checked = 0;
    const float h = 1.0f / 1024;
    tn_noise_params_default(&p);
    p.key = tn_device_key(1, 2);
    for (i = 0; i < 20000; i++) {
        /* near the origin, where float steps of the skewed coordinates are fine enough for
         * differences over 2^-9 */
        float x = coord(&s, 4.0f), y = coord(&s, 4.0f), z = coord(&s, 4.0f);
        tn_noise_deriv d = sderiv(&p, dims, x, y, z);
        float fd[3];
        int a;
        ck_assert_uint_eq(tn_test_bits(d.v), tn_test_bits(dims == 2 ? tn_simplex2(&p, x, y)
                                                          : tn_simplex3(&p, x, y, z)));
        if (dims == 2) {
            fd[0] = (tn_simplex2(&p, x + h, y) - tn_simplex2(&p, x - h, y)) / (2 * h);
            fd[1] = (tn_simplex2(&p, x, y + h) - tn_simplex2(&p, x, y - h)) / (2 * h);
            fd[2] = 0.0f;
            ck_assert(d.dz == 0.0f);
        } else {
            fd[0] = (tn_simplex3(&p, x + h, y, z) - tn_simplex3(&p, x - h, y, z)) / (2 * h);
            fd[1] = (tn_simplex3(&p, x, y + h, z) - tn_simplex3(&p, x, y - h, z)) / (2 * h);
            fd[2] = (tn_simplex3(&p, x, y, z + h) - tn_simplex3(&p, x, y, z - h)) / (2 * h);
        }
        for (a = 0; a < dims; a++) {
            float an = a == 0 ? d.dx : a == 1 ? d.dy : d.dz;
            /* truncation O(h^2 f''') and float rounding of about 1e-6 / h */
            ck_assert_msg(fabsf(an - fd[a]) < 0.02f + 0.002f * fabsf(an),
                          "%dD axis %d at (%g, %g, %g): %g vs %g", dims, a, x, y, z, an, fd[a]);
        }
        checked++;
    }
    ck_assert_int_eq(checked, 20000);
}
END_TEST

/* Small steps give small changes: no seams at simplex or cell boundaries (F1 and the returns
 * built on distances are continuous; cell value is not, by design). */
START_TEST(continuity)
{
    tn_noise_params p;
    uint32_t s = 4242;
    int i;
    const float e = 1.0f / 4096;
    tn_noise_params_default(&p);
    for (i = 0; i < 60000; i++) {
        float x = coord(&s, 20.0f), y = coord(&s, 20.0f), z = coord(&s, 20.0f);
        float w = coord(&s, 20.0f);
        ck_assert(fabsf(tn_simplex2(&p, x + e, y) - tn_simplex2(&p, x, y)) < 0.01f);
        ck_assert(fabsf(tn_simplex3(&p, x, y + e, z) - tn_simplex3(&p, x, y, z)) < 0.01f);
        ck_assert(fabsf(tn_simplex4(&p, x, y, z, w + e) - tn_simplex4(&p, x, y, z, w)) < 0.01f);
        p.cell_return = TN_CELL_F1;
        ck_assert(fabsf(tn_cellular2(&p, x + e, y) - tn_cellular2(&p, x, y)) < 0.01f);
        ck_assert(fabsf(tn_cellular3(&p, x, y, z + e) - tn_cellular3(&p, x, y, z)) < 0.01f);
    }
}
END_TEST

/* Cellular noise tiles: a shift by the period gives the same bits. */
START_TEST(cellular_tiles)
{
    tn_noise_params p;
    int ret, i;
    tn_noise_params_default(&p);
    p.period = 5;
    for (ret = 0; ret < 4; ret++) {
        p.cell_return = (tn_cell_return)ret;
        p.distance = (tn_distance)(ret % 3);
        for (i = 0; i < 4000; i++) {
            float x = (float)(i % 320) / 64.0f, y = (float)(i / 320) / 16.0f, z = 0.375f;
            float a = tn_cellular2(&p, x, y);
            ck_assert_uint_eq(tn_test_bits(a), tn_test_bits(tn_cellular2(&p, x + 5.0f, y)));
            ck_assert_uint_eq(tn_test_bits(a), tn_test_bits(tn_cellular2(&p, x - 10.0f, y + 5.0f)));
            a = tn_cellular3(&p, x, y, z);
            ck_assert_uint_eq(tn_test_bits(a),
                              tn_test_bits(tn_cellular3(&p, x + 5.0f, y, z - 5.0f)));
        }
    }
}
END_TEST

START_TEST(rejects)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(4, 4, 0.1f);
    float out[16];
    tn_noise_params_default(&p);
    p.period = 8; /* simplex cannot tile */
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_SIMPLEX, &g, out, 1), TN_ERR_UNSUPPORTED);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_CELLULAR, &g, out, 1), TN_OK);
    p.period = 0;
    p.periods[1] = 3;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_SIMPLEX, &g, out, 1), TN_ERR_UNSUPPORTED);
    p.periods[1] = 0;
    g.cell[0] = 5; /* nor take a cell offset */
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_SIMPLEX, &g, out, 1), TN_ERR_UNSUPPORTED);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_CELLULAR, &g, out, 1), TN_OK);
    g.cell[0] = 0;
    g.dims = 4; /* cellular is 2D and 3D */
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_CELLULAR, &g, out, 1), TN_ERR_UNSUPPORTED);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_SIMPLEX, &g, out, 1), TN_OK);
    g.dims = 2;
    p.derivative = 1; /* cellular has no derivatives */
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_CELLULAR, &g, out, 1), TN_ERR_UNSUPPORTED);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_SIMPLEX, &g, out, 1), TN_OK);
    p.derivative = 0;
    p.jitter = 1.5f;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.jitter = NAN;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.jitter = -0.01f;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.jitter = 0.0f;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_OK);
    p.distance = (tn_distance)3;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.distance = TN_DISTANCE_CHEBYSHEV;
    p.cell_return = (tn_cell_return)4;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_CELLULAR, &g, out, 1), TN_ERR_INVALID_ARGUMENT);
}
END_TEST

typedef struct grid_case {
    uint32_t w, h;
    float x0, y0, dx, dy;
    int dims;
    float z;
    uint32_t period;
} grid_case;

static const grid_case cases[] = {
    {257, 67, 0.0f, 0.0f, 1.0f / 37, 1.0f / 37, 2, 0.0f, 0},
    {1100, 40, -3.3f, 7.1f, 0.013f, 0.021f, 2, 0.0f, 0},
    {300, 70, 5.0f, -2.0f, -0.07f, 0.05f, 2, 0.0f, 0},
    {64, 64, 0.0f, 0.0f, 0.25f, 0.25f, 2, 0.0f, 4},
    {129, 33, -10.0f, -10.0f, 1.7f, 2.3f, 2, 0.0f, 0},
    {200, 50, 0.1f, 0.2f, 0.04f, 0.03f, 3, 2.6f, 0},
    {96, 40, 0.0f, 0.0f, 1.0f / 16, 1.0f / 16, 3, -1.25f, 3},
    {80, 20, 0.0f, 0.0f, 600.0f, 0.5f, 2, 0.0f, 0},
    {40, 12, 3.0e9f, -3.0e9f, 1000.0f, 7.0f, 2, 0.0f, 0},
    {7, 5, INFINITY, 0.5f, 1.0f, 0.25f, 2, 0.0f, 0},
    {7, 5, 0.5f, NAN, 0.25f, 1.0f, 3, NAN, 5},
    {70, 30, 2.5f, 1.0f, 0.031f, -0.07f, 3, 0.77f, 0},
    {2100, 9, 0.0f, 0.0f, 1.0f / 37, 1.0f / 37, 3, 0.3f, 0},
};

/* The library's point function at a grid sample (every field of p and the grid honoured). */
static float point(const tn_noise_params *p, tn_noise_kind k, const tn_grid *g, float x, float y)
{
    float c[4];
    c[0] = x;
    c[1] = y;
    c[2] = g->z;
    c[3] = g->w;
    return tn_noise_point(p, k, g->dims, c, g->cell);
}

/* Every variant this CPU runs equals the point functions bit for bit, for simplex and for
 * every cellular return and distance. */
START_TEST(batch_equals_points)
{
    const grid_case *c = &cases[_i];
    const char *run[8], *notrun[8];
    int nnot, nv = tn_test_variants(run, notrun, &nnot), v, mode;
    tn_noise_params p;
    tn_grid g = tn_grid_make(c->w, c->h, c->dx);
    float *out = malloc((size_t)c->w * c->h * sizeof *out);
    size_t i, j;
    ck_assert_ptr_nonnull(out);
    tn_noise_params_default(&p);
    g.dy = c->dy;
    g.x0 = c->x0;
    g.y0 = c->y0;
    g.dims = c->dims;
    g.z = c->z;
    for (v = 0; v < nv; v++) {
        ck_assert_int_eq(tn_isa_select(run[v]), TN_OK);
        for (mode = 0; mode < 16; mode++) {
            tn_noise_kind kind = mode == 0 || mode >= 13 ? TN_NOISE_SIMPLEX : TN_NOISE_CELLULAR;
            int simplex = kind == TN_NOISE_SIMPLEX;
            p.period = simplex ? 0 : c->period;
            p.periods[1] = simplex || !c->period ? 0 : c->period + 1; /* per axis */
            /* fractals over the kinds: plain fBm (summed in place) and ridged (buffered) */
            p.fractal = mode == 13 || mode == 5 ? TN_FRACTAL_FBM
                                                : (mode == 14 || mode == 6 ? TN_FRACTAL_RIDGED
                                                                          : TN_FRACTAL_NONE);
            p.octaves = 3;
            p.lacunarity = 2.0f;
            g.cell[0] = simplex ? 0 : (mode % 3) * 1000;
            g.cell[1] = simplex ? 0 : -(mode % 2) * 77;
            p.cell_return = (tn_cell_return)((mode + 3) % 4);
            p.distance = (tn_distance)((mode + 2) / 4 % 3);
            p.jitter = mode % 2 ? 1.0f : 0.6875f;
            ck_assert_int_eq(tn_noise_fill(&p, kind, &g, out, 0), TN_OK);
            for (j = 0; j < c->h; j++)
                for (i = 0; i < c->w; i++) {
                    float x = g.x0 + (float)i * g.dx, y = g.y0 + (float)j * g.dy;
                    float want = point(&p, kind, &g, x, y);
                    float got = out[j * c->w + i];
                    ck_assert_msg(tn_test_bits(got) == tn_test_bits(want),
                                  "%s: case %d mode %d at (%zu, %zu): %.9g != %.9g", run[v], _i,
                                  mode, i, j, got, want);
                }
        }
    }
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    if (_i == 0)
        tn_test_report_variants("simplex, cellular");
    free(out);
}
END_TEST

START_TEST(threads_do_not_matter)
{
    const uint32_t w = 1500, h = 100;
    float *a = malloc((size_t)w * h * 4), *b = malloc((size_t)w * h * 4);
    tn_noise_params p;
    tn_grid g = tn_grid_make(w, h, 1.0f / 40);
    unsigned t;
    int k;
    tn_noise_params_default(&p);
    ck_assert_ptr_nonnull(a);
    ck_assert_ptr_nonnull(b);
    for (k = 0; k < 2; k++) {
        tn_noise_kind kind = k ? TN_NOISE_CELLULAR : TN_NOISE_SIMPLEX;
        ck_assert_int_eq(tn_noise_fill(&p, kind, &g, a, 1), TN_OK);
        for (t = 2; t <= 4; t++) {
            ck_assert_int_eq(tn_noise_fill(&p, kind, &g, b, t), TN_OK);
            ck_assert_mem_eq(a, b, (size_t)w * h * 4);
        }
    }
    free(a);
    free(b);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("noise_sc");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, frozen_simplex);
    tcase_add_test(tc, frozen_simplex_deriv);
    tcase_add_test(tc, frozen_cellular);
    tcase_add_test(tc, simplex3_gradients_balanced);
    tcase_add_test(tc, simplex4_slices_alike);
    tcase_add_loop_test(tc, simplex_range, 0, 3);
    tcase_add_loop_test(tc, cellular_range, 0, 24);
    tcase_add_loop_test(tc, simplex_derivatives, 0, 2);
    tcase_add_test(tc, continuity);
    tcase_add_test(tc, cellular_tiles);
    tcase_add_test(tc, rejects);
    tcase_add_loop_test(tc, batch_equals_points, 0, (int)(sizeof cases / sizeof cases[0]));
    tcase_add_test(tc, threads_do_not_matter);
    suite_add_tcase(s, tc);
    return tn_test_run(s);
}
