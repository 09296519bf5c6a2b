/* test_noise.c - noise: frozen vectors, batch == point, threads, ranges, continuity, tiling. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "teanoise.h"
#include "teanoise_core.h"
#include "tn_test.h"

static float point(const tn_noise_params *p, tn_noise_kind k, int dims, float x, float y, float z)
{
    if (k == TN_NOISE_VALUE) {
        float xs[4];
        xs[0] = x;
        xs[1] = y;
        xs[2] = z;
        xs[3] = 0.0f;
        return tn_noise_point(p, k, dims, xs, NULL);
    }
    if (k == TN_NOISE_WHITE)
        return dims == 3 ? tn_white3(p, x, y, z) : tn_white2(p, x, y);
    if (k == TN_NOISE_GRADIENT)
        return dims == 3 ? tn_gradient3(p, x, y, z) : tn_gradient2(p, x, y);
    return dims == 3 ? tn_fbm3(p, x, y, z) : tn_fbm2(p, x, y);
}

START_TEST(frozen_points)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "noise", rest, sizeof rest)) {
        tn_test_noise_kat v;
        float got, one;
        ck_assert_msg(tn_test_kat_noise(rest, &v), "bad vector line: %s", rest);
        got = point(&v.p, v.kind, v.g.dims, v.g.x0, v.g.y0, v.g.z);
        ck_assert_msg(tn_test_bits(got) == v.want, "%s %dD at (%g, %g, %g): %.9g != %.9g", v.name,
                      v.g.dims, v.g.x0, v.g.y0, v.g.z, got, tn_test_float(v.want));
        /* The batch path agrees: a 1x1 grid at that point. */
        ck_assert_int_eq(tn_noise_fill(&v.p, v.kind, &v.g, &one, 1), TN_OK);
        ck_assert_uint_eq(tn_test_bits(one), v.want);
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 200);
}
END_TEST

/* The extended vectors: every kind, fractal, dims, per-axis period, cell offset, warp and
 * derivative, through tn_noise_point and a 1 x 1 fill. */
START_TEST(frozen_points_extended)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "noisex", rest, sizeof rest)) {
        tn_test_noise_kat v;
        float got, one, xs[4];
        ck_assert_msg(tn_test_kat_noisex(rest, &v), "bad vector line: %s", rest);
        xs[0] = v.g.x0;
        xs[1] = v.g.y0;
        xs[2] = v.g.z;
        xs[3] = v.g.w;
        got = tn_noise_point(&v.p, v.kind, v.g.dims, xs, v.g.cell);
        ck_assert_msg(tn_test_bits(got) == v.want, "%s: %.9g != %.9g", rest, got,
                      tn_test_float(v.want));
        ck_assert_int_eq(tn_noise_fill(&v.p, v.kind, &v.g, &one, 1), TN_OK);
        ck_assert_uint_eq(tn_test_bits(one), v.want);
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 100);
}
END_TEST

/* Grids of several shapes: scales, offsets, negative steps, tiling, 2D and 3D, every kind. */
typedef struct grid_case {
    uint32_t w, h;
    float x0, y0, dx, dy;
    int dims;
    float z;
    uint32_t period;
    float w4;              /* dims 4 */
    int64_t cx, cy, cz;    /* grid cell offsets */
    uint32_t px, py, pz;   /* per-axis periods */
} grid_case;

static const grid_case cases[] = {
    {257, 67, 0.0f, 0.0f, 1.0f / 32, 1.0f / 32, 2, 0.0f, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    {1100, 40, -3.3f, 7.1f, 0.013f, 0.021f, 2, 0.0f, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    {300, 70, 5.0f, -2.0f, -0.07f, 0.05f, 2, 0.0f, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    {64, 64, 0.0f, 0.0f, 0.25f, 0.25f, 2, 0.0f, 4, 0.0f, 0, 0, 0, 0, 0, 0},
    {129, 33, -10.0f, -10.0f, 1.7f, 2.3f, 2, 0.0f, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    {200, 50, 0.1f, 0.2f, 0.04f, 0.03f, 3, 2.6f, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    {96, 40, 0.0f, 0.0f, 1.0f / 16, 1.0f / 16, 3, -1.25f, 3, 0.0f, 0, 0, 0, 0, 0, 0},
    /* sparse: point fallback */
    {80, 20, 0.0f, 0.0f, 600.0f, 0.5f, 2, 0.0f, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    /* beyond 2^31 cells */
    {40, 12, 3.0e9f, -3.0e9f, 1000.0f, 7.0f, 2, 0.0f, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    /* non-finite coordinates */
    {7, 5, INFINITY, 0.5f, 1.0f, 0.25f, 2, 0.0f, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    {7, 5, 0.5f, NAN, 0.25f, 1.0f, 3, NAN, 5, 0.0f, 0, 0, 0, 0, 0, 0},
    {9, 4, -1.0f, 0.0f, INFINITY, 0.3f, 3, INFINITY, 0, 0.0f, 0, 0, 0, 0, 0, 0},
    {70, 30, 2.5f, 1.0f, 0.031f, -0.07f, 3, 0.77f, 0, 0.0f, 0, 0, 0, 0, 0, 0}, /* 3D, negative dy */
    {150, 40, 0.25f, 0.5f, 1.0f / 8, 1.0f / 8, 2, 0.0f, 0, 0.0f, 0, 0, 0, 8, 4, 0}, /* 8x4 */
    {90, 35, 0.0f, 0.0f, 0.1f, 0.1f, 3, 0.4f, 0, 0.0f, 0, 0, 0, 4, 6, 2},           /* 4x6x2 */
    {300, 40, 0.3f, 0.7f, 0.02f, 0.03f, 2, 0.0f, 0, 0.0f, 4000000, -77, 0, 0, 0, 0}, /* far */
    {200, 20, 0.1f, 0.2f, 0.05f, 0.05f, 3, 0.6f, 0, 0.0f, -300000, 12, 5, 0, 0, 0},
    {60, 20, 0.1f, 0.2f, 0.05f, 0.07f, 4, 0.6f, 0, 1.3f, 0, 0, 0, 0, 0, 0}, /* 4D: points */
    /* offsets, tiling */
    {60, 20, 0.0f, 0.0f, 0.125f, 0.125f, 2, 0.0f, 6, 0.0f, 13, 25, 0, 0, 0, 0},
};

/* The flavours every kind is filled with: fractal, weighted strength, ping-pong, warp. */
typedef struct flavour {
    tn_fractal fractal;
    float weighted, pingpong, warp;
} flavour;

static const flavour flavours[] = {
    {TN_FRACTAL_NONE, 0.0f, 2.0f, 0.0f},     {TN_FRACTAL_FBM, 0.0f, 2.0f, 0.0f},
    {TN_FRACTAL_RIDGED, 0.5f, 2.0f, 0.0f},   {TN_FRACTAL_BILLOW, 0.0f, 2.0f, 0.0f},
    {TN_FRACTAL_PINGPONG, 1.0f, 1.5f, 0.0f}, {TN_FRACTAL_FBM, 0.3f, 2.0f, 0.0f},
    {TN_FRACTAL_NONE, 0.0f, 2.0f, 0.75f},
};

static const tn_noise_kind kinds[] = {TN_NOISE_WHITE, TN_NOISE_GRADIENT, TN_NOISE_FBM,
                                      TN_NOISE_VALUE};

/* Every variant this CPU runs equals the point functions (the scalar reference) bit for bit. */
START_TEST(batch_equals_points)
{
    const grid_case *c = &cases[_i];
    const char *run[8], *notrun[8];
    int nnot, nv = tn_test_variants(run, notrun, &nnot), v;
    tn_noise_params p;
    tn_grid g;
    float *out;
    size_t i, j, ki, fi;
    tn_noise_params_default(&p);
    p.period = c->period;
    p.periods[0] = c->px;
    p.periods[1] = c->py;
    p.periods[2] = c->pz;
    p.octaves = 5;
    if (_i % 2) { /* odd cases: a lacunarity other than 2 (integer when tiling) */
        p.lacunarity = (c->period || c->px) ? 3.0f : 1.93f;
        p.gain = 0.61f;
        p.octaves = 3;
    }
    g = tn_grid_make(c->w, c->h, c->dx);
    g.dy = c->dy;
    g.x0 = c->x0;
    g.y0 = c->y0;
    g.dims = c->dims;
    g.z = c->z;
    g.w = c->w4;
    g.cell[0] = c->cx;
    g.cell[1] = c->cy;
    g.cell[2] = c->cz;
    out = malloc((size_t)c->w * c->h * sizeof *out);
    ck_assert_ptr_nonnull(out);
    for (v = 0; v < nv; v++) {
        ck_assert_int_eq(tn_isa_select(run[v]), TN_OK);
        for (ki = 0; ki < sizeof kinds / sizeof kinds[0]; ki++)
            for (fi = 0; fi < sizeof flavours / sizeof flavours[0]; fi++) {
                tn_noise_kind kind = kinds[ki];
                p.fractal = flavours[fi].fractal;
                p.weighted = flavours[fi].weighted;
                p.pingpong = flavours[fi].pingpong;
                p.warp_amp = flavours[fi].warp;
                p.warp_freq = (c->period || c->px) ? 2.0f : 0.7f;
                /* Warp and white noise go sample by sample on every variant: once is enough;
                 * the fractals beyond fBm take turns over the cases (time). */
                if ((p.warp_amp != 0.0f || kind == TN_NOISE_WHITE) && v > 0)
                    continue;
                if (fi >= 2 && (size_t)_i % 3 != fi % 3)
                    continue;
                ck_assert_int_eq(tn_noise_fill(&p, kind, &g, out, 0), TN_OK);
                for (j = 0; j < c->h; j++)
                    for (i = 0; i < c->w; i++) {
                        float xs[4], want, got = out[j * c->w + i];
                        xs[0] = g.x0 + (float)i * g.dx;
                        xs[1] = g.y0 + (float)j * g.dy;
                        xs[2] = g.z;
                        xs[3] = g.w;
                        want = tn_noise_point(&p, kind, c->dims, xs, g.cell);
                        ck_assert_msg(tn_test_bits(got) == tn_test_bits(want),
                                      "%s: case %d kind %d flavour %zu at (%zu, %zu): %.9g != "
                                      "%.9g",
                                      run[v], _i, (int)kind, fi, i, j, got, want);
                        /* Every value is in range, whatever the coordinates (inf, NaN too). */
                        ck_assert_msg(got >= -1.0f && got <= 1.0f, "case %d kind %d: %g", _i,
                                      (int)kind, got);
                    }
                /* The old point functions are the same noise (no fractal, warp). */
                if (fi == 0 && c->dims <= 3 && !c->cx && !c->cy && !c->cz && !c->px) {
                    float x = g.x0 + 3.0f * g.dx, y = g.y0;
                    float want = point(&p, kind, c->dims, x, y, g.z);
                    if (c->w > 3)
                        ck_assert_uint_eq(tn_test_bits(out[3]), tn_test_bits(want));
                }
            }
    }
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    if (_i == 0)
        tn_test_report_variants("noise");
    free(out);
}
END_TEST

START_TEST(threads_do_not_matter)
{
    const uint32_t w = 2500, h = 130;
    float *a = malloc((size_t)w * h * 4), *b = malloc((size_t)w * h * 4);
    tn_noise_params p;
    tn_grid g = tn_grid_make(w, h, 1.0f / 40);
    unsigned t;
    int kind;
    tn_noise_params_default(&p);
    p.key = tn_device_key(3, 9);
    ck_assert_ptr_nonnull(a);
    ck_assert_ptr_nonnull(b);
    for (kind = 0; kind < 4; kind++) {
        p.fractal = kind == 3 ? TN_FRACTAL_RIDGED : TN_FRACTAL_NONE;
        ck_assert_int_eq(tn_noise_fill(&p, (tn_noise_kind)kind, &g, a, 1), TN_OK);
        for (t = 2; t <= 5; t++) {
            ck_assert_int_eq(tn_noise_fill(&p, (tn_noise_kind)kind, &g, b, t), TN_OK);
            ck_assert_mem_eq(a, b, (size_t)w * h * 4);
        }
    }
    free(a);
    free(b);
}
END_TEST

/* Rows computed apart, split anywhere (inside a tile, across tiles, one row at a time), are the
 * rows of the whole fill, in 2D and 3D, for every kind, with y0 and dy such that a shifted grid
 * (y0 + row0 * dy) would round differently. */
START_TEST(rows_equal_whole)
{
    const uint32_t w = 1100, h = 70;
    static const uint32_t cuts[][2] = {{0, 70}, {0, 1}, {1, 31}, {31, 3}, {33, 37}, {69, 1}};
    float *all = malloc((size_t)w * h * 4), *part = malloc((size_t)w * h * 4);
    tn_noise_params p;
    tn_grid g = tn_grid_make(w, h, 0.0337f);
    size_t c;
    int kind, d3;
    tn_noise_params_default(&p);
    p.key = tn_device_key(5, 11);
    g.y0 = -3.3f;
    ck_assert_ptr_nonnull(all);
    ck_assert_ptr_nonnull(part);
    for (d3 = 0; d3 < 2; d3++) {
        g.dims = d3 ? 3 : 2;
        g.z = 1.7f;
        for (kind = 0; kind < 3; kind++) {
            ck_assert_int_eq(tn_noise_fill(&p, (tn_noise_kind)kind, &g, all, 2), TN_OK);
            for (c = 0; c < sizeof cuts / sizeof cuts[0]; c++) {
                ck_assert_int_eq(tn_noise_fill_rows(&p, (tn_noise_kind)kind, &g, cuts[c][0],
                                                    cuts[c][1], part, 2, NULL),
                                 TN_OK);
                ck_assert_mem_eq(all + (size_t)cuts[c][0] * w, part, (size_t)cuts[c][1] * w * 4);
            }
        }
    }
    ck_assert_int_eq(tn_noise_fill_rows(&p, TN_NOISE_FBM, &g, 0, 0, part, 1, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_noise_fill_rows(&p, TN_NOISE_FBM, &g, 69, 2, part, 1, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_noise_fill_rows(&p, TN_NOISE_FBM, &g, 71, 1, part, 1, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    free(all);
    free(part);
}
END_TEST

/* A small deterministic generator for test coordinates (independent of the library). */
static float coord(uint64_t *s, float span)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return ((float)(*s >> 40) / 16777216.0f - 0.5f) * span;
}

START_TEST(ranges)
{
    tn_noise_params p;
    uint64_t s = 1;
    float lo[6] = {1, 1, 1, 1, 1, 1}, hi[6] = {-1, -1, -1, -1, -1, -1};
    int i, k;
    tn_noise_params_default(&p);
    for (i = 0; i < 400000; i++) {
        float x = coord(&s, 2000.0f), y = coord(&s, 2000.0f), z = coord(&s, 2000.0f);
        float v[6];
        v[0] = tn_white2(&p, x, y);
        v[1] = tn_gradient2(&p, x, y);
        v[2] = tn_gradient3(&p, x, y, z);
        v[3] = tn_fbm2(&p, x, y);
        v[4] = tn_fbm3(&p, x, y, z);
        v[5] = tn_white3(&p, x, y, z);
        for (k = 0; k < 6; k++) {
            ck_assert_msg(v[k] >= -1.0f && v[k] <= 1.0f, "kind %d out of range: %g", k, v[k]);
            if (v[k] < lo[k])
                lo[k] = v[k];
            if (v[k] > hi[k])
                hi[k] = v[k];
        }
        ck_assert(v[0] < 1.0f && v[5] < 1.0f); /* white noise is in [-1, 1) */
    }
    /* The ranges are used, not just respected: a flat or tiny output would fail here. */
    for (k = 0; k < 6; k++) {
        /* fBm averages octaves, so it reaches less far than one octave does. */
        float need = (k == 3 || k == 4) ? 0.3f : 0.45f;
        ck_assert_msg(lo[k] < -need && hi[k] > need, "kind %d spans only [%g, %g]", k, lo[k],
                      hi[k]);
    }
    ck_assert(lo[0] < -0.99f && hi[0] > 0.99f);
}
END_TEST

/* The 3D and 4D gradient scales are 1 / the exact largest magnitude: over a fine grid of the
 * cell, every corner's best aligned gradient (|g . d| = the sum of the two, in 4D three, largest
 * |d| components) weighted by the corner's window W, summed, times the scale, stays <= 1 and
 * reaches 0.9999 (a loose scale would waste range, a small one overflow it). */
static float best_dot(const float *d, int dims)
{
    float a[4], s = 0.0f;
    int i, j;
    for (i = 0; i < dims; i++)
        a[i] = fabsf(d[i]);
    for (i = 0; i < dims; i++) /* sort descending */
        for (j = i + 1; j < dims; j++)
            if (a[j] > a[i]) {
                float t = a[i];
                a[i] = a[j];
                a[j] = t;
            }
    for (i = 0; i < dims - 1; i++)
        s += a[i];
    return s;
}

static float bound_at(const float *t, int dims)
{
    float sum = 0.0f;
    int c, a;
    for (c = 0; c < (1 << dims); c++) {
        float d[4], w = 1.0f;
        for (a = 0; a < dims; a++) {
            d[a] = (c >> a & 1) ? t[a] - 1.0f : t[a];
            w *= tn_core_win(d[a] * d[a]);
        }
        sum += w * best_dot(d, dims);
    }
    return sum;
}

START_TEST(gradient_scales_are_exact)
{
    int dims;
    for (dims = 3; dims <= 4; dims++) {
        int n = dims == 3 ? 60 : 24, idx[4] = {0, 0, 0, 0}, a;
        float scale = dims == 3 ? TN_CORE_GRAD3_SCALE : TN_CORE_GRAD4_SCALE, worst = 0.0f;
        for (;;) {
            float t[4], b;
            for (a = 0; a < dims; a++)
                t[a] = (float)idx[a] / (float)n;
            b = bound_at(t, dims) * scale;
            worst = b > worst ? b : worst;
            for (a = 0; a < dims && ++idx[a] > n; a++)
                idx[a] = 0;
            if (a == dims)
                break;
        }
        ck_assert_msg(worst <= 1.0f, "%dD: bound %.7f > 1", dims, worst);
        {
            /* the maxima found numerically (teanoise_core.h) */
            float m3[3] = {0.0f, 0.29915f, 0.29915f}, m4[4] = {0.0f, 0.24034f, 0.24034f, 0.24034f};
            float peak = bound_at(dims == 3 ? m3 : m4, dims) * scale;
            ck_assert_msg(peak <= 1.0f && peak > 0.9999f, "%dD: peak %.7f", dims, peak);
            ck_assert(worst <= peak);
        }
    }
}
END_TEST

START_TEST(zero_on_lattice)
{
    tn_noise_params p;
    int x, y;
    tn_noise_params_default(&p);
    for (x = -20; x <= 20; x += 3)
        for (y = -20; y <= 20; y += 7) {
            ck_assert(tn_gradient2(&p, (float)x, (float)y) == 0.0f);
            ck_assert(tn_gradient3(&p, (float)x, (float)y, (float)(x + y)) == 0.0f);
        }
}
END_TEST

START_TEST(continuity)
{
    /* Gradient noise is Lipschitz: |g . d| terms have slope <= 2 per axis, the quintic fade's
     * slope is <= 1.875, so a step of e moves 2D noise by well under 8e; check it, including
     * steps across cell boundaries, and that the noise is not constant. */
    tn_noise_params p;
    uint64_t s = 7;
    const float e = 1.0f / 1024;
    float maxd = 0.0f;
    int i;
    tn_noise_params_default(&p);
    for (i = 0; i < 200000; i++) {
        float x = coord(&s, 200.0f), y = coord(&s, 200.0f), z = coord(&s, 200.0f);
        float d2 = fabsf(tn_gradient2(&p, x + e, y) - tn_gradient2(&p, x, y));
        float d3 = fabsf(tn_gradient3(&p, x, y + e, z) - tn_gradient3(&p, x, y, z));
        ck_assert_msg(d2 <= 8.0f * e && d3 <= 8.0f * e, "jump %g/%g at (%g, %g, %g)", d2, d3, x,
                      y, z);
        if (d2 > maxd)
            maxd = d2;
    }
    ck_assert(maxd > 0.5f * e);
    /* Across an integer cell edge, from both sides. */
    ck_assert(fabsf(tn_gradient2(&p, 5.0f - e, 3.3f) - tn_gradient2(&p, 5.0f, 3.3f)) <= 8.0f * e);
}
END_TEST

START_TEST(tiling)
{
    tn_noise_params p;
    int i, j;
    tn_noise_params_default(&p);
    p.period = 8;
    for (i = 0; i < 64; i++)
        for (j = 0; j < 64; j++) {
            /* Multiples of 1/8 keep x and x + 8 exactly representable with equal fractions. */
            float x = (float)i / 8.0f, y = (float)j / 8.0f;
            ck_assert(tn_gradient2(&p, x, y) == tn_gradient2(&p, x + 8.0f, y));
            ck_assert(tn_gradient2(&p, x, y) == tn_gradient2(&p, x, y - 16.0f));
            ck_assert(tn_gradient3(&p, x, y, 0.5f) == tn_gradient3(&p, x - 8.0f, y, 8.5f));
            /* fBm: octave o tiles with 8 * 2^o, so the whole sum tiles with 8. */
            ck_assert(tn_fbm2(&p, x, y) == tn_fbm2(&p, x + 8.0f, y + 8.0f));
        }
    /* Without tiling the same shift gives different values. */
    p.period = 0;
    ck_assert(tn_gradient2(&p, 0.5f, 0.5f) != tn_gradient2(&p, 8.5f, 0.5f));
}
END_TEST

/* Every kind, fractal, dims 2..4, warp: in [-1, 1] (white and value in [-1, 1)), and using
 * most of it. */
START_TEST(ranges_every_kind)
{
    static const struct {
        tn_noise_kind kind;
        tn_fractal fr;
        int dims;
        float weighted, warp, need;
    } rs[] = {
        {TN_NOISE_VALUE, TN_FRACTAL_NONE, 2, 0, 0, 0.95f},
        {TN_NOISE_VALUE, TN_FRACTAL_NONE, 3, 0, 0, 0.9f},
        {TN_NOISE_VALUE, TN_FRACTAL_NONE, 4, 0, 0, 0.8f},
        {TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 2, 0, 0, 0.9f},
        {TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 3, 0, 0, 0.7f},
        {TN_NOISE_GRADIENT, TN_FRACTAL_NONE, 4, 0, 0, 0.6f},
        {TN_NOISE_WHITE, TN_FRACTAL_NONE, 4, 0, 0, 0.99f},
        {TN_NOISE_GRADIENT, TN_FRACTAL_RIDGED, 2, 0, 0, 0.5f},
        {TN_NOISE_VALUE, TN_FRACTAL_BILLOW, 3, 0.5f, 0, 0.4f},
        {TN_NOISE_GRADIENT, TN_FRACTAL_PINGPONG, 2, 1.0f, 0, 0.5f},
        {TN_NOISE_WHITE, TN_FRACTAL_FBM, 2, 0.7f, 0, 0.3f},
        {TN_NOISE_GRADIENT, TN_FRACTAL_FBM, 3, 0, 1.5f, 0.4f},
    };
    size_t r;
    for (r = 0; r < sizeof rs / sizeof rs[0]; r++) {
        tn_noise_params p;
        uint64_t s = 11 + r;
        float lo = 1.0f, hi = -1.0f;
        int i, a, n = rs[r].warp != 0.0f ? 20000 : 100000;
        tn_noise_params_default(&p);
        p.fractal = rs[r].fr;
        p.weighted = rs[r].weighted;
        p.warp_amp = rs[r].warp;
        p.rounds = rs[r].kind == TN_NOISE_WHITE ? 6 : 4;
        for (i = 0; i < n; i++) {
            float xs[4], v;
            for (a = 0; a < 4; a++)
                xs[a] = coord(&s, 500.0f);
            v = tn_noise_point(&p, rs[r].kind, rs[r].dims, xs, NULL);
            ck_assert_msg(v >= -1.0f && v <= 1.0f, "row %zu: %g", r, v);
            if (rs[r].kind != TN_NOISE_GRADIENT && rs[r].fr == TN_FRACTAL_NONE)
                ck_assert_msg(v < 1.0f, "row %zu: %g", r, v);
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
        ck_assert_msg(lo < -rs[r].need && hi > rs[r].need, "row %zu spans only [%g, %g]", r, lo,
                      hi);
    }
}
END_TEST

/* Analytic derivatives against central differences (in double, of the float noise), 2D and
 * 3D, one octave and fBm; the value is tn_noise_point's. */
START_TEST(derivatives_match_differences)
{
    static const struct {
        tn_noise_kind kind;
        int dims;
        unsigned octaves;
    } ds[] = {{TN_NOISE_GRADIENT, 2, 1}, {TN_NOISE_GRADIENT, 3, 1}, {TN_NOISE_FBM, 2, 4},
              {TN_NOISE_FBM, 3, 3}};
    const float h = 1.0f / 4096;
    size_t d;
    for (d = 0; d < sizeof ds / sizeof ds[0]; d++) {
        tn_noise_params p;
        uint64_t s = 5 + d;
        double worst = 0.0, maxd = 0.0;
        int i, a;
        tn_noise_params_default(&p);
        p.octaves = ds[d].octaves;
        for (i = 0; i < 20000; i++) {
            float xs[4] = {0, 0, 0, 0};
            tn_noise_deriv nd;
            float der[3];
            for (a = 0; a < ds[d].dims; a++)
                xs[a] = coord(&s, 100.0f);
            ck_assert_int_eq(tn_noise_deriv_point(&p, ds[d].kind, ds[d].dims, xs, &nd), TN_OK);
            ck_assert_uint_eq(tn_test_bits(nd.v),
                              tn_test_bits(tn_noise_point(&p, ds[d].kind, ds[d].dims, xs, NULL)));
            der[0] = nd.dx;
            der[1] = nd.dy;
            der[2] = nd.dz;
            if (ds[d].dims == 2)
                ck_assert(nd.dz == 0.0f);
            for (a = 0; a < ds[d].dims; a++) {
                float up[4], dn[4];
                double fd, err;
                memcpy(up, xs, sizeof up);
                memcpy(dn, xs, sizeof dn);
                up[a] = xs[a] + h;
                dn[a] = xs[a] - h;
                fd = ((double)tn_noise_point(&p, ds[d].kind, ds[d].dims, up, NULL) -
                      tn_noise_point(&p, ds[d].kind, ds[d].dims, dn, NULL)) /
                     ((double)up[a] - dn[a]);
                err = fabs(fd - der[a]);
                worst = err > worst ? err : worst;
                maxd = fabs(der[a]) > maxd ? fabs(der[a]) : maxd;
                /* the difference's own error: float rounding of the values (6e-8 / 2h = 2e-4)
                 * plus the second-order term, h^2 / 6 times the third derivative; the worst
                 * measured is 1e-3 */
                ck_assert_msg(err < 0.005,
                              "case %zu axis %d at (%g, %g, %g): %g vs %g", d, a, xs[0], xs[1],
                              xs[2], der[a], fd);
            }
            /* The fill's derivative images are the same values. */
            if (i < 50) {
                tn_grid g = tn_grid_make(1, 1, 1.0f);
                float one;
                g.dims = ds[d].dims;
                g.x0 = xs[0];
                g.y0 = xs[1];
                g.z = xs[2];
                for (a = 0; a < ds[d].dims; a++) {
                    p.derivative = (unsigned)a + 1;
                    ck_assert_int_eq(tn_noise_fill(&p, ds[d].kind, &g, &one, 1), TN_OK);
                    ck_assert_uint_eq(tn_test_bits(one), tn_test_bits(der[a]));
                }
                p.derivative = 0;
            }
        }
        ck_assert_msg(maxd > 1.0, "case %zu: derivatives never exceed %g", d, maxd);
        printf("derivatives case %zu: worst |analytic - difference| %.3g (max |d| %.3g)\n", d,
               worst, maxd);
    }
}
END_TEST

/* Derivatives only where they exist. */
START_TEST(derivative_requests)
{
    tn_noise_params p;
    tn_noise_deriv d;
    const float xs[4] = {0.3f, 0.4f, 0.5f, 0.6f};
    tn_grid g = tn_grid_make(2, 2, 0.5f);
    float out[4];
    tn_noise_params_default(&p);
    ck_assert_int_eq(tn_noise_deriv_point(&p, TN_NOISE_VALUE, 2, xs, &d), TN_ERR_UNSUPPORTED);
    ck_assert_int_eq(tn_noise_deriv_point(&p, TN_NOISE_GRADIENT, 4, xs, &d), TN_ERR_UNSUPPORTED);
    ck_assert_int_eq(tn_noise_deriv_point(&p, TN_NOISE_GRADIENT, 1, xs, &d),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_noise_deriv_point(&p, TN_NOISE_GRADIENT, 2, xs, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    p.fractal = TN_FRACTAL_RIDGED;
    ck_assert_int_eq(tn_noise_deriv_point(&p, TN_NOISE_GRADIENT, 2, xs, &d), TN_ERR_UNSUPPORTED);
    p.fractal = TN_FRACTAL_FBM;
    p.weighted = 0.5f;
    ck_assert_int_eq(tn_noise_deriv_point(&p, TN_NOISE_GRADIENT, 2, xs, &d), TN_ERR_UNSUPPORTED);
    p.weighted = 0.0f;
    p.warp_amp = 1.0f;
    ck_assert_int_eq(tn_noise_deriv_point(&p, TN_NOISE_GRADIENT, 2, xs, &d), TN_ERR_UNSUPPORTED);
    tn_noise_params_default(&p);
    p.derivative = 3; /* d/dz of 2D noise */
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_GRADIENT, &g, out, 1), TN_ERR_INVALID_ARGUMENT);
    p.derivative = 4;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.derivative = 1;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_WHITE, &g, out, 1), TN_ERR_UNSUPPORTED);
    ck_assert(isnan(tn_noise_point(&p, TN_NOISE_VALUE, 2, xs, NULL)));
    /* No parameters: NaN from every point function, as from tn_noise_point (they crashed). */
    ck_assert(isnan(tn_noise_point(NULL, TN_NOISE_GRADIENT, 2, xs, NULL)));
    ck_assert(isnan(tn_white2(NULL, 0.5f, 0.5f)) && isnan(tn_white3(NULL, 0.5f, 0.5f, 0.5f)));
    ck_assert(isnan(tn_gradient2(NULL, 0.5f, 0.5f)));
    ck_assert(isnan(tn_gradient3(NULL, 0.5f, 0.5f, 0.5f)));
    ck_assert(isnan(tn_fbm2(NULL, 0.5f, 0.5f)) && isnan(tn_fbm3(NULL, 0.5f, 0.5f, 0.5f)));
    ck_assert(isnan(tn_simplex2(NULL, 0.5f, 0.5f)));
    ck_assert(isnan(tn_simplex3(NULL, 0.5f, 0.5f, 0.5f)));
    ck_assert(isnan(tn_simplex4(NULL, 0.5f, 0.5f, 0.5f, 0.5f)));
    ck_assert(isnan(tn_cellular2(NULL, 0.5f, 0.5f)));
    ck_assert(isnan(tn_cellular3(NULL, 0.5f, 0.5f, 0.5f)));
    /* Simplex has derivatives (2D, 3D), cellular none (tests/test_noise_sc.c has the rest). */
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_SIMPLEX, &g, out, 1), TN_OK);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_CELLULAR, &g, out, 1), TN_ERR_UNSUPPORTED);
}
END_TEST

/* Per-axis tiling: every kind that tiles, with fractals and warp, repeats with its periods. */
START_TEST(tiling_per_axis)
{
    static const tn_noise_kind tk[] = {TN_NOISE_WHITE, TN_NOISE_VALUE, TN_NOISE_GRADIENT,
                                       TN_NOISE_FBM};
    tn_noise_params p;
    size_t k;
    int i, j, dims;
    for (k = 0; k < sizeof tk / sizeof tk[0]; k++)
        for (dims = 2; dims <= 4; dims++) {
            tn_noise_params_default(&p);
            p.periods[0] = 8;
            p.periods[1] = 4;
            p.periods[2] = 2;
            p.periods[3] = 3;
            p.fractal = tk[k] == TN_NOISE_VALUE ? TN_FRACTAL_RIDGED : TN_FRACTAL_NONE;
            p.octaves = 3;
            p.warp_amp = tk[k] == TN_NOISE_FBM ? 0.5f : 0.0f;
            p.warp_freq = 2.0f;
            for (i = 0; i < 40; i++)
                for (j = 0; j < 20; j++) {
                    /* multiples of 1/8: x and x + period are exact, with equal fractions */
                    float a[4] = {(float)i / 8.0f, (float)j / 8.0f, 0.375f, 1.25f}, b[4];
                    float va = tn_noise_point(&p, tk[k], dims, a, NULL);
                    /* Warped points are rounded after the shift: equal up to that rounding. */
                    float tol = p.warp_amp != 0.0f ? 1e-5f : 0.0f;
                    memcpy(b, a, sizeof b);
                    b[0] += 8.0f;
                    ck_assert(fabsf(va - tn_noise_point(&p, tk[k], dims, b, NULL)) <= tol);
                    b[1] -= 4.0f;
                    ck_assert(fabsf(va - tn_noise_point(&p, tk[k], dims, b, NULL)) <= tol);
                    b[2] += 2.0f;
                    ck_assert(fabsf(va - tn_noise_point(&p, tk[k], dims, b, NULL)) <= tol);
                    b[3] += 3.0f;
                    ck_assert(fabsf(va - tn_noise_point(&p, tk[k], dims, b, NULL)) <= tol);
                    /* the lattice cell offset wraps as the coordinate does */
                    {
                        int64_t cell[4] = {8 * 5, -4 * 7, 2, 3};
                        ck_assert(va == tn_noise_point(&p, tk[k], dims, a, cell));
                    }
                }
            {
                /* (off the cell centre, where 4D gradient noise is 0) */
                float a[4] = {0.3f, 0.6f, 0.7f, 0.2f}, b[4] = {4.3f, 0.6f, 0.7f, 0.2f};
                ck_assert(tn_noise_point(&p, tk[k], dims, a, NULL) !=
                          tn_noise_point(&p, tk[k], dims, b, NULL));
            }
        }
}
END_TEST

/* A grid far from the origin: the cell offset keeps full resolution (smooth, not blocky), and
 * a cell offset equals the same shift in the coordinates where those are exact. */
START_TEST(far_origin)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(256, 1, 1.0f / 64);
    float img[256];
    int64_t cell[4] = {4000000, 0, 0, 0}, c1[4] = {3999999, 0, 0, 0};
    size_t i;
    int distinct = 0;
    tn_noise_params_default(&p);
    ck_assert_int_eq(tn_grid_origin(&g, 4000000.25, 0.5, 0.0, 0.0), TN_OK);
    ck_assert(g.cell[0] == 4000000 && g.x0 == 0.25f && g.y0 == 0.5f && g.cell[1] == 0);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, img, 1), TN_OK);
    for (i = 1; i < 256; i++) {
        ck_assert_msg(fabsf(img[i] - img[i - 1]) < 0.2f, "jump at %zu", i);
        distinct += img[i] != img[i - 1];
    }
    ck_assert_int_eq(distinct, 255); /* at float x = 4e6 all 256 samples would be 4 values */
    {
        float a[4] = {0.25f, 0.5f, 0, 0}, b[4] = {1.25f, 0.5f, 0, 0};
        ck_assert(tn_noise_point(&p, TN_NOISE_GRADIENT, 2, a, cell) ==
                  tn_noise_point(&p, TN_NOISE_GRADIENT, 2, b, c1));
    }
    ck_assert_int_eq(tn_grid_origin(&g, INFINITY, 0.0, 0.0, 0.0), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_grid_origin(&g, 0.0, 0.0, 3e9, 0.0), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_grid_origin(NULL, 0.0, 0.0, 0.0, 0.0), TN_ERR_INVALID_ARGUMENT);
    g.cell[1] = (int64_t)1 << 31;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, img, 1), TN_ERR_INVALID_ARGUMENT);
}
END_TEST

/* A looping animation: 4D noise on a circle in (z, w) returns to its first frame. */
START_TEST(loop_in_4d)
{
    tn_noise_params p;
    float a[4] = {1.3f, 2.7f, 0.0f, 0.0f}, b[4];
    tn_noise_params_default(&p);
    a[2] = 2.0f * (float)cos(0.0);
    a[3] = 2.0f * (float)sin(0.0);
    memcpy(b, a, sizeof b);
    b[2] = 2.0f * (float)cos(2.0 * 3.14159265358979 * 64 / 64);
    b[3] = 2.0f * (float)sin(2.0 * 3.14159265358979 * 64 / 64);
    /* the same point up to the angle's rounding: the same value up to a tiny step */
    ck_assert(fabsf(tn_noise_point(&p, TN_NOISE_GRADIENT, 4, a, NULL) -
                    tn_noise_point(&p, TN_NOISE_GRADIENT, 4, b, NULL)) < 1e-5f);
    /* and it does move along the circle */
    b[2] = 2.0f * (float)cos(1.0);
    b[3] = 2.0f * (float)sin(1.0);
    ck_assert(tn_noise_point(&p, TN_NOISE_GRADIENT, 4, a, NULL) !=
              tn_noise_point(&p, TN_NOISE_GRADIENT, 4, b, NULL));
}
END_TEST

START_TEST(keys_and_rounds_matter)
{
    tn_noise_params a, b;
    tn_noise_params_default(&a);
    b = a;
    b.key = tn_device_key(0, 1);
    ck_assert(tn_gradient2(&a, 0.3f, 0.6f) != tn_gradient2(&b, 0.3f, 0.6f));
    b = a;
    b.rounds = 5;
    ck_assert(tn_gradient2(&a, 0.3f, 0.6f) != tn_gradient2(&b, 0.3f, 0.6f));
}
END_TEST

START_TEST(bad_parameters)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(4, 4, 0.5f);
    float out[16];
    tn_noise_params_default(&p);
    ck_assert_int_eq(tn_noise_params_check(&p), TN_OK);
    p.rounds = 0;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_GRADIENT, &g, out, 1), TN_ERR_ROUNDS);
    p.rounds = 65;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_ROUNDS);
    tn_noise_params_default(&p);
    p.octaves = 0;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.octaves = 33;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    tn_noise_params_default(&p);
    p.gain = -1.0f;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.gain = NAN;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    tn_noise_params_default(&p);
    p.period = 4;
    p.lacunarity = 2.5f; /* tiling needs an integer lacunarity */
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.lacunarity = 2.0f;
    p.period = 1u << 30;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_OVERFLOW);
    tn_noise_params_default(&p);
    /* Parameters that would overflow amplitudes or frequencies into inf and NaN. */
    p.gain = 1e20f;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.octaves = 1; /* one octave never uses the gain */
    ck_assert_int_eq(tn_noise_params_check(&p), TN_OK);
    tn_noise_params_default(&p);
    p.lacunarity = 1e20f;
    p.octaves = 4;
    ck_assert_int_eq(tn_noise_params_check(&p), TN_ERR_INVALID_ARGUMENT);
    p.gain = 1e-30f;
    p.lacunarity = 2.0f;
    p.octaves = 32; /* tiny gains underflow to 0: still finite and fine */
    ck_assert_int_eq(tn_noise_params_check(&p), TN_OK);
    tn_noise_params_default(&p);
    ck_assert_int_eq(tn_noise_fill(&p, (tn_noise_kind)7, &g, out, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, NULL, out, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, NULL, 1), TN_ERR_INVALID_ARGUMENT);
    g.width = 0;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, out, 1), TN_ERR_INVALID_ARGUMENT);
    g = tn_grid_make(1u << 25, 1, 1.0f);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, out, 1), TN_ERR_OVERFLOW);
    g = tn_grid_make(1u << 20, 1u << 20, 1.0f);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, out, 1), TN_ERR_OVERFLOW);
    g = tn_grid_make(4, 4, 1.0f);
    g.dims = 5;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, out, 1), TN_ERR_INVALID_ARGUMENT);
    g.dims = 1;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, out, 1), TN_ERR_INVALID_ARGUMENT);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("noise");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, frozen_points);
    tcase_add_test(tc, frozen_points_extended);
    tcase_add_loop_test(tc, batch_equals_points, 0, (int)(sizeof cases / sizeof cases[0]));
    tcase_add_test(tc, threads_do_not_matter);
    tcase_add_test(tc, rows_equal_whole);
    tcase_add_test(tc, ranges);
    tcase_add_test(tc, zero_on_lattice);
    tcase_add_test(tc, gradient_scales_are_exact);
    tcase_add_test(tc, continuity);
    tcase_add_test(tc, tiling);
    tcase_add_test(tc, keys_and_rounds_matter);
    tcase_add_test(tc, ranges_every_kind);
    tcase_add_test(tc, derivatives_match_differences);
    tcase_add_test(tc, derivative_requests);
    tcase_add_test(tc, tiling_per_axis);
    tcase_add_test(tc, far_origin);
    tcase_add_test(tc, loop_in_4d);
    tcase_add_test(tc, bad_parameters);
    suite_add_tcase(s, tc);
    return tn_test_run(s);
}
