/* test_render.c - the fog renderer: the marcher against the point noise, parameter checks,
 * determinism over thread counts, where fog changes the image, a camera inside the fog, and
 * teagen render's errors. Render tests use tiny images so that they stay fast under ASan. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fog/fog_internal.h"
#include "fog/fog_kern.h"
#include "teanoise.h"
#include "tn_test.h"
#if TN_WITH_EMBREE
#include "fog/trace.h"
#endif

/* ---- vector variants --------------------------------------------------------------------- */

/* The variants this build holds that this CPU runs, scalar first, into run[] (returns their
 * count); the ones it holds but cannot run into notrun[] (*nnot). */
static int fog_variants(tn__isa run[TN__ISA_COUNT], tn__isa notrun[TN__ISA_COUNT], int *nnot)
{
    int i, n = 0;
    *nnot = 0;
    for (i = 0; i < TN__ISA_COUNT; i++) {
        if (!tn__isa_built((tn__isa)i))
            continue;
        if (tn__isa_runs((tn__isa)i))
            run[n++] = (tn__isa)i;
        else
            notrun[(*nnot)++] = (tn__isa)i;
    }
    return n;
}

/* "fog variants compared: scalar baseline avx2 (not run: avx512)" on stdout. */
static void report_variants(const char *what)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, n = fog_variants(run, notrun, &nnot), i;
    printf("%s variants compared:", what);
    for (i = 0; i < n; i++)
        printf(" %s", tn__isa_name(run[i]));
    if (nnot > 0) {
        printf(" (not run:");
        for (i = 0; i < nnot; i++)
            printf(" %s", tn__isa_name(notrun[i]));
        printf(")");
    }
    printf("\n");
    fflush(stdout);
}

/* ---- the marcher ------------------------------------------------------------------------- */

/* A small deterministic generator for test inputs (xorshift32), independent of the library. */
static uint32_t rng = 2463534242u;
static float frand(float lo, float hi)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return lo + (hi - lo) * (float)(rng >> 8) * (1.0f / 16777216.0f);
}

static tn__seg random_seg(float dt)
{
    tn__seg s;
    float len = 0.0f;
    int a;
    s.o[0] = frand(-70.0f, 70.0f);
    s.o[1] = frand(0.0f, 2.0f);
    s.o[2] = frand(-70.0f, 70.0f);
    while (len < 1e-3f) {
        for (a = 0; a < 3; a++)
            s.d[a] = frand(-1.0f, 1.0f);
        len = sqrtf(s.d[0] * s.d[0] + s.d[1] * s.d[1] + s.d[2] * s.d[2]);
    }
    for (a = 0; a < 3; a++)
        s.d[a] /= len;
    if (rng & 1u) /* now and then a ray along an axis: constant coordinates */
        s.d[rng & 2u ? 0 : 2] = 0.0f;
    s.ta = frand(0.0f, 1.0f);
    s.tb = s.ta + frand(0.0f, 40.0f);
    s.dt = dt;
    s.jit = frand(0.0f, 1.0f);
    s.inv_dt = (rng & 4u) ? 1.0f / dt : 0.0f; /* given, or left to the marcher */
    return s;
}

/* The documented sample positions, computed here independently of the marcher. */
static void sample_xz(const tn__seg *s, float scale, uint32_t i, float *x, float *z)
{
    float t = s->ta + ((float)i + s->jit) * s->dt;
    *x = (s->o[0] + t * s->d[0]) * scale;
    *z = (s->o[2] + t * s->d[2]) * scale;
}

/* The fog's density noise: the classic (0.1) fBm that teanoise_core.h keeps for it. */
static float classic_fbm2(const tn_noise_params *np, float x, float z)
{
    tn_core_key k = tn_core_key_make(np->key.k[0], np->key.k[1], np->key.k[2], np->key.k[3]);
    return tn_core_fbm_eval(x, z, 0.0f, 2u, k, np->rounds,
                            tn_core_fbm_make(np->octaves, np->lacunarity, np->gain, 0u));
}

/* The portable path's noise (tn__fog_noise) against the classic fBm: the runs, the lane loop (large
 * steps, where cells change within a few samples) and hashing without tables. */
static void check_noise_exact(int use_lut)
{
    static const float steps[4] = {0.01f, 0.05f, 0.1f, 0.7f};
    tn_render_params *p;
    tn__fog_lut lut;
    unsigned octaves, k, si, bad = 0, total = 0;
    memset(&lut, 0, sizeof lut);
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    for (octaves = 1; octaves <= 7; octaves += 2) {
        tn__fog f;
        tn_noise_params np;
        ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_FBM, octaves), TN_OK);
        tn__fog_from_params(&f, p);
        if (use_lut) {
            ck_assert_int_eq(tn__fog_lut_update(&lut, &f), TN_OK);
            f.lut = &lut;
        }
        tn_noise_params_default(&np);
        np.key = tn_key_fixed;
        np.rounds = f.rounds;
        np.octaves = octaves;
        for (si = 0; si < 4; si++) {
            for (k = 0; k < 12; k++) {
                tn__seg s = random_seg(steps[si]);
                uint32_t n = tn__seg_count(&s), first = n > 300 ? n / 3 : 0, cnt, i;
                float got[256];
                cnt = n - first < 256 ? n - first : 256;
                tn__fog_noise(&f, &s, first, cnt, got);
                for (i = 0; i < cnt; i++) {
                    float x, z, want;
                    sample_xz(&s, f.scale, first + i, &x, &z);
                    want = classic_fbm2(&np, x, z);
                    total++;
                    if (memcmp(&want, &got[i], sizeof want) != 0 && bad++ < 5)
                        fprintf(stderr, "octaves %u step %g sample %u: %.9g, want %.9g\n",
                                octaves, (double)s.dt, first + i, (double)got[i], (double)want);
                }
            }
        }
    }
    ck_assert_msg(bad == 0, "%u of %u noise values differ from the classic fBm", bad, total);
    ck_assert_uint_gt(total, 5000);
    tn__fog_lut_free(&lut);
    tn_render_params_free(p);
}

START_TEST(marcher_noise_equals_point_noise)
{
    check_noise_exact(1);
}
END_TEST

START_TEST(marcher_noise_without_table)
{
    check_noise_exact(0);
}
END_TEST

/* The optical depth against a double-precision sum of the documented density over the same
 * samples (so the chunking, padding and lane sums are checked, not the noise again). */
START_TEST(marcher_depth_matches_density_sum)
{
    tn_render_params *p;
    tn__fog f;
    tn__fog_lut lut;
    tn_noise_params np;
    unsigned k;
    memset(&lut, 0, sizeof lut);
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    tn__fog_from_params(&f, p);
    ck_assert_int_eq(tn__fog_lut_update(&lut, &f), TN_OK);
    f.lut = &lut;
    tn_noise_params_default(&np);
    np.octaves = f.fbm.octaves;
    for (k = 0; k < 40; k++) {
        tn__seg s = random_seg(k % 2 ? 0.05f : 0.013f);
        uint32_t n = tn__seg_count(&s), i;
        uint64_t steps = 0;
        double want = 0.0;
        float got;
        float rest = tn__seg_rest(&s, n);
        /* The full steps end inside the segment, the next would not; the rest is what is left. */
        ck_assert(s.ta + (float)n * s.dt <= s.tb && !(s.ta + (float)(n + 1) * s.dt <= s.tb));
        ck_assert(fabs((double)s.ta + ((double)n + rest) * s.dt - s.tb) < 1e-4 * (s.tb + 1.0));
        for (i = 0; i <= n; i++) {
            float x, z, t, y, jit = i < n ? s.jit : s.jit * rest;
            double d, w, wt = i < n ? 1.0 : (double)rest;
            if (i == n && rest == 0.0f)
                break;
            t = s.ta + ((float)i + jit) * s.dt;
            y = s.o[1] + t * s.d[1];
            x = (s.o[0] + t * s.d[0]) * f.scale;
            z = (s.o[2] + t * s.d[2]) * f.scale;
            w = 1.0 - (double)y / 2.0;
            d = (double)f.bias + (double)f.contrast * (double)classic_fbm2(&np, x, z);
            want += wt * (d > 0.0 ? d : 0.0) * (w > 0.0 ? w : 0.0);
        }
        want *= (double)f.sigma * (double)s.dt;
        f.ops = NULL;
        got = tn__fog_depth(&f, &s, INFINITY, &steps);
        ck_assert_uint_eq(steps, n + (rest > 0.0f));
        {
            /* Every path (each variant's kernels, portable lanes and runs, hashing) sums the
             * same. */
            tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
            int nnot, nv = fog_variants(run, notrun, &nnot), v;
            float other;
            for (v = 0; v < nv; v++) {
                f.ops = tn__march_ops_for(run[v]);
                other = tn__fog_depth(&f, &s, INFINITY, &steps);
                ck_assert_msg(memcmp(&got, &other, sizeof got) == 0,
                              "%s: segment %u: depth %.9g, scalar %.9g", tn__isa_name(run[v]), k,
                              (double)other, (double)got);
            }
            f.ops = NULL;
            f.lut = NULL;
            other = tn__fog_depth(&f, &s, INFINITY, &steps);
            f.lut = &lut;
            ck_assert_msg(memcmp(&got, &other, sizeof got) == 0,
                          "segment %u: depth %.9g, hashed %.9g", k, (double)got, (double)other);
        }
        ck_assert_msg(fabs((double)got - want) <= 1e-4 * want + 1e-5,
                      "segment %u: depth %.7g, want %.7g", k, (double)got, want);
    }
    tn__fog_lut_free(&lut);
    tn_render_params_free(p);
}
END_TEST

/* The vector kernels fetch corner codes in several ways, chosen per segment and octave from the
 * step and the direction (windows of the table or of its transpose, 2 or 4 rows of 4 to 16
 * cells, or a gather; the portable path near the tables' edges): over many segments, steps and
 * octave counts, every variant gives the portable path's depth bit for bit. */
START_TEST(marcher_kernel_paths_agree)
{
    static const float steps[7] = {0.01f, 0.03f, 0.05f, 0.1f, 0.25f, 0.7f, 2.0f};
    static const unsigned octaves[4] = {1, 3, 4, 6};
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v;
    tn_render_params *p;
    tn__fog_lut lut;
    unsigned oi, si, k, bad = 0;
    memset(&lut, 0, sizeof lut);
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    for (oi = 0; oi < 4; oi++) {
        tn__fog f;
        ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_FBM, octaves[oi]), TN_OK);
        tn__fog_from_params(&f, p);
        ck_assert_int_eq(tn__fog_lut_update(&lut, &f), TN_OK);
        f.lut = &lut;
        for (si = 0; si < 7; si++)
            for (k = 0; k < 60; k++) {
                tn__seg s = random_seg(steps[si]);
                uint64_t steps_a = 0, steps_b = 0;
                float a, b;
                if (k % 3 == 0) /* mostly inside the tables, where the windows are used */
                    s.o[0] *= 0.5f, s.o[2] *= 0.5f;
                if (k % 5 == 1) /* long, mostly along one axis: wide windows of few rows */
                    s.d[k % 2 ? 0 : 2] *= 0.05f, s.tb += 30.0f;
                f.ops = NULL;
                b = tn__fog_depth(&f, &s, INFINITY, &steps_b);
                for (v = 0; v < nv; v++) {
                    f.ops = tn__march_ops_for(run[v]);
                    steps_a = 0;
                    a = tn__fog_depth(&f, &s, INFINITY, &steps_a);
                    if ((memcmp(&a, &b, sizeof a) != 0 || steps_a != steps_b) && bad++ < 5)
                        fprintf(stderr, "%s: octaves %u step %g segment %u: %.9g, scalar %.9g\n",
                                tn__isa_name(run[v]), octaves[oi], (double)steps[si], k, (double)a,
                                (double)b);
                }
            }
    }
    ck_assert_msg(bad == 0, "%u segments differ", bad);
    report_variants("marcher");
    tn__fog_lut_free(&lut);
    tn_render_params_free(p);
}
END_TEST

/* Camera rays' segments are marched 16 at a time as one stream (tn__fog_depth16): each depth
 * and the sample count equal marching them one by one, for batches of every size, segments
 * short and long (these march alone), empty, and partly outside the tables. */
START_TEST(marcher_batches_agree)
{
    static const float steps[3] = {0.1f, 0.05f, 0.01f};
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v;
    tn_render_params *p;
    tn__fog f;
    tn__fog_lut lut;
    tn__fog_kern kern;
    unsigned si, k, i, bad = 0;
    memset(&lut, 0, sizeof lut);
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    tn__fog_from_params(&f, p);
    ck_assert_int_eq(tn__fog_lut_update(&lut, &f), TN_OK);
    f.lut = &lut;
    for (si = 0; si < 3; si++) {
        for (k = 0; k < 40; k++) {
            tn__seg s[16];
            float got[16], one[16];
            unsigned n = 1 + k % 16;
            uint64_t st_batch, st_one = 0;
            for (i = 0; i < n; i++) {
                s[i] = random_seg(steps[si]);
                s[i].inv_dt = 1.0f / steps[si];
                if (i % 4 != 3) /* most inside the tables, some shorter than a block */
                    s[i].o[0] *= 0.5f, s[i].o[2] *= 0.5f, s[i].tb = s[i].ta + (s[i].tb - s[i].ta) * 0.2f;
                if (i % 7 == 5)
                    s[i].tb = s[i].ta; /* empty */
            }
            f.ops = NULL; /* the scalar reference, one by one */
            f.kern = NULL;
            for (i = 0; i < n; i++)
                one[i] = tn__fog_depth(&f, &s[i], 6.9f, &st_one);
            for (v = 0; v < nv; v++) {
                f.ops = tn__march_ops_for(run[v]);
                f.kern = tn__fog_kern_init(&kern, &f, steps[si]) ? &kern : NULL;
                st_batch = 0;
                tn__fog_depth16(&f, s, n, 6.9f, got, &st_batch);
                for (i = 0; i < n; i++)
                    if (memcmp(&one[i], &got[i], sizeof one[i]) != 0 && bad++ < 5)
                        fprintf(stderr, "%s: step %g batch %u segment %u: %.9g, alone %.9g\n",
                                tn__isa_name(run[v]), (double)steps[si], k, i, (double)got[i],
                                (double)one[i]);
                ck_assert_uint_eq(st_batch, st_one);
            }
        }
    }
    ck_assert_msg(bad == 0, "%u depths differ", bad);
    tn__fog_lut_free(&lut);
    tn_render_params_free(p);
}
END_TEST

/* tn__fog_rays16 (the vector clip and step counts of 16 camera rays) equals clipping each ray
 * with tn__fog_clip and marching it alone: origins inside and outside the fog, rays along an
 * axis (a zero direction component), rays that miss, end early, or run far (> one chunk). */
START_TEST(marcher_rays16_agree)
{
    static const float steps[3] = {0.1f, 0.05f, 0.01f};
    static const float eyes[3][3] = {{7.0f, 9.2f, -6.0f}, {3.0f, 1.2f, 2.0f}, {-70.0f, 1.0f, 0.5f}};
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v;
    tn_render_params *p;
    tn__fog f;
    tn__fog_lut lut;
    tn__fog_kern kern;
    unsigned si, k, i, bad = 0;
    uint32_t h = 12345u;
    memset(&lut, 0, sizeof lut);
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    tn__fog_from_params(&f, p);
    ck_assert_int_eq(tn__fog_lut_update(&lut, &f), TN_OK);
    f.lut = &lut;
    for (si = 0; si < 3; si++) {
        for (k = 0; k < 30; k++) {
            const float *o = eyes[k % 3];
            float o0[16], o1[16], o2[16], d0[16], d1[16], d2[16], th[16], jit[16], got[16];
            float one[16];
            unsigned valid = 0xFFFFu & ~(1u << (k % 16));
            uint64_t st_batch, st_one = 0;
            for (i = 0; i < 16; i++) {
                float x, y, z, l;
                h = h * 1664525u + 1013904223u;
                x = (float)(h >> 8) / 16777216.0f - 0.5f;
                h = h * 1664525u + 1013904223u;
                y = -(float)(h >> 8) / 16777216.0f * (k % 2 ? 0.3f : 1.0f);
                h = h * 1664525u + 1013904223u;
                z = (float)(h >> 8) / 16777216.0f - 0.5f;
                if (i == 3)
                    x = 0.0f; /* along planes and axes */
                if (i == 4)
                    y = 0.0f;
                if (i == 5)
                    x = z = 0.0f;
                if (i == 6)
                    y = 0.4f; /* up, away from the fog */
                l = sqrtf(x * x + y * y + z * z);
                d0[i] = l > 0.0f ? x / l : 0.0f;
                d1[i] = l > 0.0f ? y / l : -1.0f;
                d2[i] = l > 0.0f ? z / l : 0.0f;
                h = h * 1664525u + 1013904223u;
                th[i] = i % 5 == 1 ? INFINITY : (float)(h >> 8) / 16777216.0f * 40.0f;
                jit[i] = (float)(i * 37 % 16) / 16.0f;
            }
            for (i = 0; i < 16; i++) /* one origin, as for camera rays, or one per ray */
                o0[i] = o[0] + (k % 4 == 1 ? (float)i * 0.25f : 0.0f), o1[i] = o[1], o2[i] = o[2];
            f.ops = NULL; /* the scalar reference, ray by ray */
            f.kern = NULL;
            for (i = 0; i < 16; i++) {
                tn__seg s;
                one[i] = 0.0f;
                s.o[0] = o0[i], s.o[1] = o1[i], s.o[2] = o2[i];
                s.d[0] = d0[i], s.d[1] = d1[i], s.d[2] = d2[i];
                s.dt = steps[si];
                s.inv_dt = 1.0f / steps[si];
                s.jit = jit[i];
                if ((valid >> i & 1u) && tn__fog_clip(s.o, s.d, 0.0f, th[i], &s.ta, &s.tb))
                    one[i] = tn__fog_depth(&f, &s, 6.9f, &st_one);
            }
            for (v = 0; v < nv; v++) {
                f.ops = tn__march_ops_for(run[v]);
                f.kern = tn__fog_kern_init(&kern, &f, steps[si]) ? &kern : NULL;
                st_batch = 0;
                tn__fog_rays16(&f, o0, o1, o2, d0, d1, d2, th, valid, jit, steps[si],
                               1.0f / steps[si], 6.9f, got, &st_batch);
                for (i = 0; i < 16; i++)
                    if (memcmp(&one[i], &got[i], sizeof one[i]) != 0 && bad++ < 5)
                        fprintf(stderr, "%s: step %g batch %u ray %u: %.9g, alone %.9g\n",
                                tn__isa_name(run[v]), (double)steps[si], k, i, (double)got[i],
                                (double)one[i]);
                ck_assert_uint_eq(st_batch, st_one);
            }
        }
    }
    ck_assert_msg(bad == 0, "%u depths differ", bad);
    tn__fog_lut_free(&lut);
    tn_render_params_free(p);
}
END_TEST

START_TEST(marcher_counts_and_stops)
{
    tn_render_params *p;
    tn__fog f;
    tn__seg s = {{0.0f, 0.5f, 0.0f}, {1.0f, 0.0f, 0.0f}, 0.0f, 10.0f, 0.1f, 0.5f, 0.0f};
    uint64_t steps = 0;
    float tau;
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    tn__fog_from_params(&f, p);
    /* 100 full steps of 0.1 in [0, 10] and nothing left; jitter moves samples, not steps */
    ck_assert_uint_eq(tn__seg_count(&s), 100);
    ck_assert(tn__seg_rest(&s, 100) == 0.0f);
    s.jit = 0.0f;
    ck_assert_uint_eq(tn__seg_count(&s), 100);
    s.tb = 10.05f; /* half a step more */
    ck_assert_uint_eq(tn__seg_count(&s), 100);
    ck_assert(fabsf(tn__seg_rest(&s, 100) - 0.5f) < 1e-3f);
    s.tb = 0.07f; /* less than one step: only the rest */
    ck_assert_uint_eq(tn__seg_count(&s), 0);
    ck_assert(fabsf(tn__seg_rest(&s, 0) - 0.7f) < 1e-5f);
    s.tb = 0.0f;
    ck_assert_uint_eq(tn__seg_count(&s), 0);
    ck_assert(tn__seg_rest(&s, 0) == 0.0f);
    /* A long, dense path stops early once the depth passes the limit. */
    ck_assert_int_eq(tn_render_set_fog_density(p, 50.0f), TN_OK);
    tn__fog_from_params(&f, p);
    s.tb = 60.0f;
    s.dt = 0.01f;
    tau = tn__fog_depth(&f, &s, 5.0f, &steps);
    ck_assert(tau >= 5.0f);
    ck_assert_uint_lt(steps, tn__seg_count(&s));
    tn_render_params_free(p);
}
END_TEST

START_TEST(fog_box_clip)
{
    const float inside[3] = {0.0f, 1.0f, 0.0f}, above[3] = {3.0f, 5.0f, -2.0f};
    const float px[3] = {1.0f, 0.0f, 0.0f}, down[3] = {0.0f, -1.0f, 0.0f}, up[3] = {0, 1, 0};
    float ta, tb;
    /* A ray that starts in the fog marches from its origin. */
    ck_assert(tn__fog_clip(inside, px, 0.0f, INFINITY, &ta, &tb));
    ck_assert(ta == 0.0f && tb == 64.0f);
    ck_assert(tn__fog_clip(inside, px, 0.0f, 3.0f, &ta, &tb));
    ck_assert(ta == 0.0f && tb == 3.0f);
    ck_assert(tn__fog_clip(above, down, 0.0f, INFINITY, &ta, &tb));
    ck_assert(ta == 3.0f && tb == 5.0f);
    ck_assert(!tn__fog_clip(above, up, 0.0f, INFINITY, &ta, &tb));
    ck_assert(!tn__fog_clip(above, down, 0.0f, 2.5f, &ta, &tb)); /* hits something first */
}
END_TEST

/* ---- parameters -------------------------------------------------------------------------- */

START_TEST(params_reject_bad_values)
{
    tn_render_params *p, *q;
    const float eye[3] = {1, 2, 3}, at[3] = {1, 9, 3}, at2[3] = {0, 4, 0};
    const float nan3[3] = {NAN, 0, 0};
    tn_key k = TN_KEY_FIXED;
    uint32_t w, h;
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    ck_assert_int_eq(tn_render_params_create(&q), TN_OK);
    ck_assert_int_eq(tn_render_set_size(p, 0, 10), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_size(p, 10, 0), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_size(p, 16385, 10), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_render_set_size(p, 16384, 16384), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.0f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog(p, 1, -0.1f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog(p, 1, NAN), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.0f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 1e-5f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog(p, 1, INFINITY), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_camera(p, eye, eye, 60.0f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_camera(p, eye, at, 60.0f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_camera(p, nan3, at2, 60.0f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_camera(p, eye, at2, 0.5f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_camera(p, eye, at2, 180.0f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_WHITE, 4), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_FBM, 0), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_FBM, 17), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog_density(p, 0.0f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_fog_density(p, 1001.0f), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_key(p, &k, 0), TN_ERR_ROUNDS);
    ck_assert_int_eq(tn_render_set_key(p, &k, 65), TN_ERR_ROUNDS);
    ck_assert_int_eq(tn_render_set_key(p, NULL, 4), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_spp(p, 0), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_spp(p, TN_RENDER_MAX_SPP + 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_path(p, 5, 5), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_threads(p, 257), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_size(NULL, 10, 10), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_params_create(NULL), TN_ERR_INVALID_ARGUMENT);
    /* Failed setters leave the parameters as they were: still the defaults. */
    ck_assert_int_eq(memcmp(p, q, sizeof *p), 0);
    tn_render_get_size(p, &w, &h);
    ck_assert_uint_eq(w, 1080);
    ck_assert_uint_eq(h, 720);
    ck_assert_int_eq(tn_render_set_size(p, 16384, 4096), TN_OK);
    tn_render_params_free(p);
    tn_render_params_free(q);
}
END_TEST

START_TEST(srgb_encoding)
{
    /* Expected values from the sRGB definition (IEC 61966-2-1), computed by hand. */
    float v[7] = {0.0f, 1.0f, 0.5f, 0.002f, 2.0f, -1.0f, NAN};
    const float want[6] = {0.0f, 1.0f, 0.735356983f, 0.02584f, 1.0f, 0.0f};
    int i;
    tn_render_encode_srgb(v, 7);
    for (i = 0; i < 6; i++)
        ck_assert_msg(fabsf(v[i] - want[i]) < 1e-5f, "srgb %d: %.7g, want %.7g", i, (double)v[i],
                      (double)want[i]);
    ck_assert(v[6] == 0.0f);
}
END_TEST

/* ---- renders ----------------------------------------------------------------------------- */

#define W 48
#define H 32
#define N (W * H * 3)

static tn_render_params *small_params(void)
{
    tn_render_params *p;
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    ck_assert_int_eq(tn_render_set_size(p, W, H), TN_OK);
    return p;
}

#if TN_WITH_EMBREE

static void render(tn_render_scene *s, const tn_render_params *p, float *out,
                   tn_render_stats *st)
{
    tn_status r = tn_render_frame(s, p, out, N, st);
    ck_assert_msg(r == TN_OK, "render: %s", tn_strerror(r));
}

START_TEST(render_same_bits_for_any_thread_count)
{
    static float a[N], b[N];
    static const unsigned threads[4] = {2, 3, 7, 0};
    tn_render_params *p = small_params();
    tn_render_scene *s;
    tn_render_stats sa, sb;
    int i;
    ck_assert_int_eq(tn_render_set_spp(p, 2), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.1f), TN_OK);
    ck_assert_int_eq(tn_render_set_threads(p, 1), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, a, &sa);
    ck_assert_uint_gt(sa.fog_steps, 0);
    ck_assert_uint_ge(sa.rays, 2 * W * H);
    for (i = 0; i < 4; i++) {
        ck_assert_int_eq(tn_render_set_threads(p, threads[i]), TN_OK);
        render(s, p, b, &sb);
        ck_assert_msg(memcmp(a, b, sizeof a) == 0, "%u threads changed the image", threads[i]);
        ck_assert_uint_eq(sa.rays, sb.rays);
        ck_assert_uint_eq(sa.fog_steps, sb.fog_steps);
    }
    /* A fresh scene gives the same bits too. */
    tn_render_scene_free(s);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, b, NULL);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    for (i = 0; i < N; i++)
        ck_assert(isfinite(a[i]) && a[i] >= 0.0f);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

typedef struct pixels_seen {
    uint64_t calls, last, total;
    int backwards;
} pixels_seen;

static void on_pixels(void *ctx, uint64_t done, uint64_t total)
{
    pixels_seen *r = ctx;
    if (done < r->last || done > total)
        r->backwards = 1;
    r->calls++;
    r->last = done;
    r->total = total;
}

/* Progress in pixels as tiles finish, ending at width * height, on any thread count; reporting
 * changes no bit of the image. */
START_TEST(render_reports_progress)
{
    static float a[N], b[N];
    tn_render_params *p = small_params();
    tn_render_scene *s;
    pixels_seen seen;
    tn_progress pr;
    unsigned t;
    pr.fn = on_pixels;
    pr.ctx = &seen;
    ck_assert_int_eq(tn_render_set_progress(NULL, &pr), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, a, NULL);
    for (t = 1; t <= 3; t += 2) {
        memset(&seen, 0, sizeof seen);
        ck_assert_int_eq(tn_render_set_threads(p, t), TN_OK);
        ck_assert_int_eq(tn_render_set_progress(p, &pr), TN_OK);
        render(s, p, b, NULL);
        ck_assert(memcmp(a, b, sizeof a) == 0);
        ck_assert(!seen.backwards);
        ck_assert_uint_ge(seen.calls, 2); /* more than one tile */
        ck_assert_uint_eq(seen.last, (uint64_t)W * H);
        ck_assert_uint_eq(seen.total, (uint64_t)W * H);
    }
    memset(&seen, 0, sizeof seen);
    ck_assert_int_eq(tn_render_set_progress(p, NULL), TN_OK); /* off again */
    render(s, p, b, NULL);
    ck_assert_uint_eq(seen.calls, 0);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

static double row_diff(const float *a, const float *b, int row)
{
    double d = 0.0;
    int i;
    for (i = 0; i < W * 3; i++)
        d += fabs((double)a[row * W * 3 + i] - (double)b[row * W * 3 + i]);
    return d / (W * 3);
}

/* Fog changes what is seen through it and nothing that is seen above it. */
static void fog_on_off(const float eye[3], const float at[3])
{
    static float on[N], off[N];
    tn_render_params *p = small_params();
    tn_render_scene *s;
    int r;
    ck_assert_int_eq(tn_render_set_camera(p, eye, at, 60.0f), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.05f), TN_OK);
    render(s, p, on, NULL);
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.05f), TN_OK);
    render(s, p, off, NULL);
    /* The top rows look up into the sky from above the fog: unchanged, bit for bit. */
    for (r = 0; r < 3; r++)
        ck_assert_msg(memcmp(on + r * W * 3, off + r * W * 3, sizeof(float) * W * 3) == 0,
                      "row %d above the fog changed", r);
    /* The bottom rows look down at the floor through the fog. */
    for (r = H - 3; r < H; r++)
        ck_assert_msg(row_diff(on, off, r) > 0.02, "row %d: fog changed only %g", r,
                      row_diff(on, off, r));
    tn_render_scene_free(s);
    tn_render_params_free(p);
}

START_TEST(fog_changes_only_what_is_behind_it)
{
    const float eye[3] = {7.0f, 9.2f, -6.0f}, at[3] = {0.0f, 4.0f, 0.0f}; /* the paper's */
    const float eye2[3] = {-30.0f, 4.0f, -30.0f}, at2[3] = {-60.0f, 4.0f, -61.0f};
    fog_on_off(eye, at);
    fog_on_off(eye2, at2);
}
END_TEST

START_TEST(camera_inside_the_fog)
{
    static float img[N];
    const float eye[3] = {6.0f, 0.6f, -9.0f}, at[3] = {0.0f, 1.5f, 0.0f};
    tn_render_params *p = small_params();
    tn_render_scene *s;
    tn_render_stats st;
    double mean = 0.0, lo = 1e9, hi = -1e9;
    int i;
    ck_assert_int_eq(tn_render_set_camera(p, eye, at, 60.0f), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.05f), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, img, &st);
    for (i = 0; i < N; i++) {
        ck_assert_msg(isfinite(img[i]), "pixel value %d is not finite", i);
        mean += img[i];
        lo = img[i] < lo ? img[i] : lo;
        hi = img[i] > hi ? img[i] : hi;
    }
    mean /= N;
    ck_assert_msg(mean > 0.2, "inside the fog the image is dark: mean %g", mean);
    ck_assert_msg(hi - lo > 0.05, "inside the fog the image is flat: %g..%g", lo, hi);
    /* Every camera ray starts in the fog, so every pixel marched some. */
    ck_assert_uint_ge(st.fog_steps, (uint64_t)W * H * 10);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

START_TEST(step_scales_the_work_and_key_changes_the_fog)
{
    static float a[N], b[N];
    tn_render_params *p = small_params();
    tn_render_scene *s;
    tn_render_stats s1, s2;
    tn_key k2 = tn_device_key(0, 1234);
    double ratio;
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.1f), TN_OK);
    render(s, p, a, &s1);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.05f), TN_OK);
    render(s, p, b, &s2);
    ratio = (double)s2.fog_steps / (double)s1.fog_steps;
    ck_assert_msg(ratio > 1.7 && ratio < 2.3, "halving the step did %g times the work", ratio);
    /* No fog: the step does not matter. */
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.1f), TN_OK);
    render(s, p, a, &s1);
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.01f), TN_OK);
    render(s, p, b, &s2);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    ck_assert_uint_eq(s1.fog_steps, 0);
    /* Another key is other fog and textures; back to the first key, the first image. */
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.1f), TN_OK);
    render(s, p, a, NULL);
    ck_assert_int_eq(tn_render_set_key(p, &k2, 4), TN_OK);
    render(s, p, b, NULL);
    ck_assert(memcmp(a, b, sizeof a) != 0);
    ck_assert_int_eq(tn_render_set_key(p, &tn_key_fixed, 4), TN_OK);
    render(s, p, b, NULL);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    ck_assert_int_eq(tn_render_frame(s, p, a, N - 1, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_frame(s, p, NULL, N, NULL), TN_ERR_INVALID_ARGUMENT);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

/* ---- every variant against the scalar one --------------------------------------------- */

/* The settings the variant tests run: fog off and on at several steps, samples per pixel, a
 * camera in the fog and one low over it, fog in the shadow rays, other noise, another key. */
#define NSETTINGS 9
static tn_render_params *setting_params(int c, uint32_t w, uint32_t h)
{
    const float eye_in[3] = {6.0f, 0.6f, -9.0f}, at_in[3] = {0.0f, 1.5f, 0.0f};
    const float eye_low[3] = {-20.0f, 3.0f, 12.0f}, at_low[3] = {0.0f, 2.0f, 0.0f};
    tn_key k2 = tn_device_key(3, 99);
    tn_render_params *p;
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    ck_assert_int_eq(tn_render_set_size(p, w, h), TN_OK);
    switch (c) {
    case 0: ck_assert_int_eq(tn_render_set_fog(p, 0, 0.05f), TN_OK); break;
    case 1: ck_assert_int_eq(tn_render_set_fog(p, 1, 0.1f), TN_OK); break;
    case 2:
        ck_assert_int_eq(tn_render_set_fog(p, 1, 0.01f), TN_OK);
        ck_assert_int_eq(tn_render_set_spp(p, 2), TN_OK);
        break;
    case 3:
        ck_assert_int_eq(tn_render_set_camera(p, eye_in, at_in, 60.0f), TN_OK);
        break;
    case 4:
        ck_assert_int_eq(tn_render_set_camera(p, eye_low, at_low, 75.0f), TN_OK);
        ck_assert_int_eq(tn_render_set_fog(p, 1, 0.3f), TN_OK);
        break;
    case 5: ck_assert_int_eq(tn_render_set_fog_shadows(p, 1), TN_OK); break;
    case 6: ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_FBM, 7), TN_OK); break;
    case 7:
        ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_GRADIENT, 1), TN_OK);
        ck_assert_int_eq(tn_render_set_jitter(p, 0), TN_OK);
        break;
    default:
        ck_assert_int_eq(tn_render_set_key(p, &k2, 8), TN_OK);
        ck_assert_int_eq(tn_render_set_fog(p, 1, 0.07f), TN_OK);
        ck_assert_int_eq(tn_render_set_path(p, 17, 24), TN_OK);
        break;
    }
    return p;
}

static int same_v3(v3 a, v3 b)
{
    return memcmp(&a.x, &b.x, sizeof a.x) == 0 && memcmp(&a.y, &b.y, sizeof a.y) == 0 &&
           memcmp(&a.z, &b.z, sizeof a.z) == 0;
}

static int same_f(float a, float b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* A tracer of the frame p asks for, with the kernels of variant isa (scalar: none). */
static void tracer_for(tn_render_scene *s, const tn_render_params *p, tn__isa isa,
                       tn__camera *cam, tn__tracer *t, tn__fog_kern *kern)
{
    ck_assert_int_eq(tn__frame_setup(s, p, cam, t, kern), TN_OK);
    t->shade = tn__shade_ops_for(isa);
    t->fog.ops = tn__march_ops_for(isa);
    t->fog.kern = p->fog && tn__fog_kern_init(kern, &t->fog, p->step) ? kern : NULL;
    rtcInitIntersectContext(&t->ictx);
    t->tiles.valid = 0;
}

/* Lanes shaded by the packet kernels, over all settings and variants (each must be > 0 for a
 * vector variant, so that the comparisons below compare something). */
typedef struct lane_counts {
    unsigned camera, floor, box, sky, lit;
} lane_counts;

/* The packet paths of one frame's setting for variant isa, packet by packet, lane by lane,
 * against the ray-by-ray reference: the camera set-up (tn__camera16 against tn__camera_ray),
 * the light at the hits (tn__prelight16 against light_at's own shadow rays), the fog
 * (tn__fog16 against the marcher ray by ray) and the floor, box and sky kernels (tn__floor16,
 * tn__box16, tn__sky16 against tn__trace_hit). */
static void packets_agree(int c, tn__isa isa, lane_counts *n)
{
    const uint32_t w = 40, h = 28;
    tn_render_params *p = setting_params(c, w, h);
    tn_render_scene *s;
    tn__camera cam;
    tn__tracer t, ref;
    tn__fog_kern kern, kref;
    uint32_t bx, by, k, i;
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    tracer_for(s, p, isa, &cam, &t, &kern);
    tracer_for(s, p, TN__ISA_SCALAR, &cam, &ref, &kref);
    for (by = 0; by < h; by += 4)
        for (bx = 0; bx < w; bx += 4)
            for (k = 0; k < p->spp; k++) {
                const int need_jit = p->fog && p->jitter;
                RTC_ALIGN(64) int valid[16];
                struct RTCRayHit16 rh;
                float jit[16], tau[16], fr[16], fg[16], fb[16], sr[16], sg[16], sb[16];
                v3 dirs[16], box[16];
                tn__prelit pre[16];
                unsigned on_floor, on_box, on_sky;
                tn__camera16(t.shade, &cam, bx, by, k, need_jit, jit, dirs, &rh);
                for (i = 0; i < 16; i++) {
                    float j1;
                    v3 d1;
                    tn__camera_ray(&cam, bx + (i & 3u), by + (i >> 2), k, need_jit, &j1, &d1);
                    ck_assert_msg(same_f(j1, jit[i]) && same_v3(d1, dirs[i]) &&
                                      same_f(d1.x, rh.ray.dir_x[i]) &&
                                      same_f(d1.y, rh.ray.dir_y[i]) &&
                                      same_f(d1.z, rh.ray.dir_z[i]) &&
                                      same_f(cam.eye.x, rh.ray.org_x[i]) &&
                                      rh.ray.tnear[i] == 0.0f && rh.ray.tfar[i] == INFINITY &&
                                      rh.ray.mask[i] == 0xFFFFFFFFu &&
                                      rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID,
                                  "%s: setting %d: camera ray %u of (%u, %u) differs",
                                  tn__isa_name(isa), c, i, bx, by);
                    valid[i] = -1;
                    n->camera++;
                }
                rtcIntersect16(valid, s->all, &t.ictx, &rh);
                tn__prelight16(&t, cam.eye, dirs, &rh, valid, pre);
                if (p->fog)
                    tn__fog16(&t, cam.eye, &rh, valid, jit, tau);
                on_floor = tn__floor16(&t, cam.eye, &rh, valid, pre, tau, fr, fg, fb);
                on_box = tn__box16(&t, cam.eye, &rh, valid, jit, pre, tau, box);
                on_sky = tn__sky16(&t, &rh, valid, tau, sr, sg, sb);
                for (i = 0; i < 16; i++) {
                    const unsigned g = rh.hit.geomID[i], pr = rh.hit.primID[i];
                    const float th = rh.ray.tfar[i];
                    /* the reference: the marcher, the shadow rays and the shading ray by ray */
                    v3 want = tn__trace_hit(&ref, cam.eye, dirs[i], jit[i], g, pr, th, NULL, NULL);
                    v3 with_pre = tn__trace_hit(&ref, cam.eye, dirs[i], jit[i], g, pr, th, &pre[i],
                                                p->fog ? &tau[i] : NULL);
                    v3 got = on_floor >> i & 1u ? v3_make(fr[i], fg[i], fb[i])
                             : on_sky >> i & 1u ? v3_make(sr[i], sg[i], sb[i])
                             : on_box >> i & 1u ? box[i]
                                                : with_pre;
                    ck_assert_msg(same_v3(want, with_pre),
                                  "%s: setting %d: packet light or fog of ray %u of (%u, %u) "
                                  "changed it: %.9g %.9g %.9g, ray by ray %.9g %.9g %.9g",
                                  tn__isa_name(isa), c, i, bx, by, (double)with_pre.x,
                                  (double)with_pre.y, (double)with_pre.z, (double)want.x,
                                  (double)want.y, (double)want.z);
                    ck_assert_msg(same_v3(want, got),
                                  "%s: setting %d: ray %u of (%u, %u) (floor %u box %u sky %u): "
                                  "%.9g %.9g %.9g, ray by ray %.9g %.9g %.9g",
                                  tn__isa_name(isa), c, i, bx, by, on_floor >> i & 1u,
                                  on_box >> i & 1u, on_sky >> i & 1u, (double)got.x,
                                  (double)got.y, (double)got.z, (double)want.x, (double)want.y,
                                  (double)want.z);
                    n->lit += pre[i].valid != 0;
                }
                for (i = 0; i < 16; i++) {
                    n->floor += on_floor >> i & 1u;
                    n->box += on_box >> i & 1u;
                    n->sky += on_sky >> i & 1u;
                }
            }
    tn_render_scene_free(s);
    tn_render_params_free(p);
}

START_TEST(packets_equal_ray_by_ray)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v, c;
    for (v = 0; v < nv; v++) {
        lane_counts n;
        memset(&n, 0, sizeof n);
        for (c = 0; c < NSETTINGS; c++)
            packets_agree(c, run[v], &n);
        ck_assert_uint_gt(n.camera, 0);
        ck_assert_uint_gt(n.lit, 0);
        if (run[v] == TN__ISA_SCALAR) {
            /* no packet kernels: every floor and sky ray is shaded ray by ray */
            ck_assert_uint_eq(n.floor + n.sky, 0);
        } else {
            ck_assert_msg(n.floor > 1000 && n.box > 100 && n.sky > 100,
                          "%s: too few lanes compared: floor %u box %u sky %u",
                          tn__isa_name(run[v]), n.floor, n.box, n.sky);
        }
    }
    report_variants("packet shading");
}
END_TEST

/* tn__tile_albedo16 against tn__tile_albedo point by point: footprints from none (the sharp
 * grout test) to many tiles, points on and near tile edges and far out. */
START_TEST(tile_albedo16_equals_points)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v;
    tn_key key = TN_KEY_FIXED;
    tn_core_key k = tn__sub_key(&key, TN__KEY_TILES);
    unsigned rep, i, rounds;
    for (v = 0; v < nv; v++) {
        const tn__shade_ops *ops = tn__shade_ops_for(run[v]);
        for (rounds = 1; rounds <= 8; rounds *= 2)
            for (rep = 0; rep < 200; rep++) {
                float x[16], z[16], foot[16], r[16], g[16], b[16];
                for (i = 0; i < 16; i++) {
                    float span = rep % 4 == 0 ? 1e6f : rep % 4 == 1 ? 70.0f : 4.0f;
                    x[i] = frand(-span, span);
                    z[i] = frand(-span, span);
                    if (i % 5 == 2) /* on a tile's edge and its grout */
                        x[i] = 2.0f * floorf(x[i] / 2.0f) - 0.03f;
                    foot[i] = i % 4 == 0 ? 0.0f : i % 4 == 1 ? frand(0.0f, 2e-4f)
                              : i % 4 == 2 ? frand(0.0f, 3.0f) : frand(0.0f, 80.0f);
                }
                tn__tile_albedo16(ops, k, rounds, x, z, foot, r, g, b);
                for (i = 0; i < 16; i++) {
                    tn__tile_cache none;
                    v3 want;
                    none.valid = 0;
                    want = tn__tile_albedo(k, rounds, x[i], z[i], foot[i], &none);
                    ck_assert_msg(same_v3(want, v3_make(r[i], g[i], b[i])),
                                  "%s: tile at (%.9g, %.9g) footprint %.9g: %.9g %.9g %.9g, "
                                  "want %.9g %.9g %.9g", tn__isa_name(run[v]), (double)x[i],
                                  (double)z[i], (double)foot[i], (double)r[i], (double)g[i],
                                  (double)b[i], (double)want.x, (double)want.y, (double)want.z);
                }
            }
    }
}
END_TEST

/* The rust each variant bakes (its kernel's rows) equals the scalar bake texel for texel. */
START_TEST(rust_bake_equal_across_variants)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v, f;
    tn_render_params *p = small_params();
    tn_render_scene *ref, *s;
    ck_assert_int_eq(tn_isa_select("scalar"), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&ref, p), TN_OK);
    for (v = 0; v < nv; v++) {
        ck_assert_int_eq(tn_isa_select(tn__isa_name(run[v])), TN_OK);
        ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
        for (f = 0; f < RUST_FACES; f++) {
            const tn__tex *a = &ref->rust[f], *b = &s->rust[f];
            ck_assert(a->w == b->w && a->h == b->h);
            ck_assert_msg(memcmp(a->v, b->v, sizeof(float) * (size_t)a->w * (size_t)a->h) == 0,
                          "%s: face %d's rust differs", tn__isa_name(run[v]), f);
        }
        tn_render_scene_free(s);
    }
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    tn_render_scene_free(ref);
    tn_render_params_free(p);
}
END_TEST

/* Whole frames: every variant, on 1, 2 and 3 threads, renders the scalar variant's frame on one
 * thread, bit for bit, with the same ray and fog sample counts. */
START_TEST(frames_equal_across_variants_and_threads)
{
    static const unsigned threads[3] = {1, 2, 3};
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v, c, ti;
    const uint32_t w = 72, h = 44;
    const size_t n = (size_t)w * h * 3;
    float *a = malloc(sizeof(float) * n), *b = malloc(sizeof(float) * n);
    ck_assert(a && b);
    for (c = 0; c < NSETTINGS; c++) {
        tn_render_params *p = setting_params(c, w, h);
        tn_render_scene *s;
        tn_render_stats sa, sb;
        ck_assert_int_eq(tn_isa_select("scalar"), TN_OK);
        ck_assert_int_eq(tn_render_set_threads(p, 1), TN_OK);
        ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
        ck_assert_int_eq(tn_render_frame(s, p, a, n, &sa), TN_OK);
        for (v = 0; v < nv; v++)
            for (ti = 0; ti < 3; ti++) {
                ck_assert_int_eq(tn_isa_select(tn__isa_name(run[v])), TN_OK);
                ck_assert_int_eq(tn_render_set_threads(p, threads[ti]), TN_OK);
                ck_assert_int_eq(tn_render_frame(s, p, b, n, &sb), TN_OK);
                ck_assert_msg(memcmp(a, b, sizeof(float) * n) == 0,
                              "%s on %u threads: setting %d's frame differs from scalar's",
                              tn__isa_name(run[v]), threads[ti], c);
                ck_assert_uint_eq(sa.rays, sb.rays);
                ck_assert_uint_eq(sa.fog_steps, sb.fog_steps);
            }
        tn_render_scene_free(s);
        tn_render_params_free(p);
    }
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    free(a);
    free(b);
    report_variants("fog");
}
END_TEST

#else

START_TEST(render_unsupported_without_embree)
{
    tn_render_params *p = small_params();
    tn_render_scene *s = (tn_render_scene *)p;
    fprintf(stderr, "test_render: built without Embree (WITH_EMBREE=0): skipped the render tests "
                    "(thread-count determinism, fog on/off, camera in the fog, step and key, packet "
                    "shading and whole frames across variants); checked that rendering reports "
                    "TN_ERR_UNSUPPORTED\n");
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_ERR_UNSUPPORTED);
    ck_assert_ptr_null(s);
    tn_render_params_free(p);
}
END_TEST

#endif

/* ---- teagen render ----------------------------------------------------------------------- */

static char *dir;
static char err[4096];

static int teagen(const char *args)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "cd '%s' && %s render %s", dir, tn_test_teagen(), args);
    return tn_test_sh(cmd, err, sizeof err);
}

static void expect_usage(const char *args, const char *needle)
{
    int rc = teagen(args), lines = 0;
    const char *c;
    for (c = err; *c; c++)
        lines += *c == '\n';
    ck_assert_msg(rc == 2, "'%s' exited %d, not 2 (stderr: %s)", args, rc, err);
    ck_assert_msg(lines == 1 && strncmp(err, "teagen: ", 8) == 0, "'%s' printed: %s", args, err);
    ck_assert_msg(strstr(err, needle) != NULL, "'%s': '%s' not in: %s", args, needle, err);
    ck_assert_msg(tn_test_count_entries(dir) == 0, "'%s' left a file", args);
}

static void cli_setup(void)
{
    dir = tn_test_tmpdir();
    ck_assert_ptr_nonnull(dir);
}

static void cli_teardown(void)
{
    tn_test_rmdir(dir);
    dir = NULL;
}

START_TEST(cli_rejects_bad_parameters)
{
    expect_usage("--step 0 -o a.png", "--step");
    expect_usage("--step -0.1 -o a.png", "--step");
    expect_usage("--step 1e-9 -o a.png", "--step");
    expect_usage("--step x -o a.png", "--step");
    expect_usage("--width 0 -o a.png", "--width");
    expect_usage("--height 100000 -o a.png", "--height");
    expect_usage("--width 16384 --height 16384 -o a.png", "too large");
    expect_usage("-o a.xyz", "a.xyz");
    expect_usage("-o a.pgm", "RGB as .png, .exr, .npy or .raw");
    expect_usage("-o noext", "RGB as .png, .exr, .npy or .raw");
    expect_usage("-o -", "-o - (stdout) needs --format");
    expect_usage("--format pgm -o a.png", "--format");
    expect_usage("--eye 2000000,1,1 -o a.png", "--eye: each coordinate must lie within +-1000000");
    expect_usage("--at 0,-1e7,3 -o a.png", "--at: each coordinate");
    expect_usage("--width 8 --height 8", "-o");
    expect_usage("--no-fog --step 0.1 -o a.png", "exclude");
    expect_usage("--frames 0 -o a.png", "--frames");
    expect_usage("--spp 0 -o a.png", "--spp");
    expect_usage("--rounds 65 -o a.png", "--rounds");
    expect_usage("--eye 1,2 -o a.png", "--eye");
    expect_usage("--eye 0,5,0 --at 0,1,0 -o a.png", "--eye");
    expect_usage("--fov 0 -o a.png", "--fov");
    expect_usage("--noise white -o a.png", "--noise");
    expect_usage("--density 0 -o a.png", "--density");
    expect_usage("--frobnicate -o a.png", "frobnicate");
    expect_usage("-o a.png extra", "extra");
}
END_TEST

#if TN_WITH_EMBREE
static int file_starts_with(const char *path, const char *magic, size_t n)
{
    char buf[16];
    FILE *f = fopen(path, "rb");
    size_t got;
    if (!f)
        return 0;
    got = fread(buf, 1, n, f);
    fclose(f);
    return got == n && memcmp(buf, magic, n) == 0;
}
#endif

START_TEST(cli_writes_images)
{
    char path[4200];
    int rc;
    ck_assert_int_eq(teagen("--help >/dev/null"), 0);
    rc = teagen("--width 24 --height 16 --step 0.1 -o a.png");
#if TN_WITH_EMBREE
    ck_assert_msg(rc == 0, "render failed: %s", err);
    ck_assert_msg(err[0] == '\0', "stderr is no terminal, yet: %s", err);
    snprintf(path, sizeof path, "%s/a.png", dir);
    ck_assert(file_starts_with(path, "\x89PNG", 4));
    rc = teagen("--width 24 --height 16 --no-fog --frames 2 --stats -o f.exr");
    ck_assert_msg(rc == 0, "frames failed: %s", err);
    ck_assert(strstr(err, "fog steps") != NULL);
    snprintf(path, sizeof path, "%s/f_0000.exr", dir);
    ck_assert(file_starts_with(path, "\x76\x2f\x31\x01", 4));
    snprintf(path, sizeof path, "%s/f_0001.exr", dir);
    ck_assert(file_starts_with(path, "\x76\x2f\x31\x01", 4));
    ck_assert_int_eq(tn_test_count_entries(dir), 3);
    /* A folder that does not exist: a runtime error naming the cause, nothing written. */
    rc = teagen("--width 8 --height 8 -o nowhere/a.png");
    ck_assert_msg(rc == 1, "missing folder exited %d: %s", rc, err);
    ck_assert_str_eq(err, "teagen: nowhere/a.png: no such file or directory\n");
    ck_assert_int_eq(tn_test_count_entries(dir), 3);
    /* To stdout with --format; an extension-less file with --format. */
    rc = teagen("--width 24 --height 16 --no-fog --format png -o - > s.png");
    ck_assert_msg(rc == 0 && err[0] == '\0', "-o - failed: %s", err);
    snprintf(path, sizeof path, "%s/s.png", dir);
    ck_assert(file_starts_with(path, "\x89PNG", 4));
    rc = teagen("--width 24 --height 16 --no-fog --format exr -o image");
    ck_assert_msg(rc == 0, "--format exr failed: %s", err);
    snprintf(path, sizeof path, "%s/image", dir);
    ck_assert(file_starts_with(path, "\x76\x2f\x31\x01", 4));
    ck_assert_int_eq(tn_test_count_entries(dir), 5);
#else
    (void)path;
    fprintf(stderr, "test_render: built without Embree: skipped teagen render's image output; "
                    "checked that it fails with exit 1 and writes nothing\n");
    ck_assert_msg(rc == 1 && strstr(err, "Embree") != NULL, "exit %d: %s", rc, err);
    ck_assert_int_eq(tn_test_count_entries(dir), 0);
#endif
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("render");
    TCase *m = tcase_create("marcher"), *r = tcase_create("render"), *c = tcase_create("cli");
    tcase_set_timeout(m, 120);
    tcase_set_timeout(r, 300);
    tcase_set_timeout(c, 300);
    tcase_add_test(m, marcher_noise_equals_point_noise);
    tcase_add_test(m, marcher_noise_without_table);
    tcase_add_test(m, marcher_depth_matches_density_sum);
    tcase_add_test(m, marcher_kernel_paths_agree);
    tcase_add_test(m, marcher_batches_agree);
    tcase_add_test(m, marcher_rays16_agree);
    tcase_add_test(m, marcher_counts_and_stops);
    tcase_add_test(m, fog_box_clip);
    tcase_add_test(m, params_reject_bad_values);
    tcase_add_test(m, srgb_encoding);
#if TN_WITH_EMBREE
    tcase_add_test(r, render_same_bits_for_any_thread_count);
    tcase_add_test(r, fog_changes_only_what_is_behind_it);
    tcase_add_test(r, camera_inside_the_fog);
    tcase_add_test(r, step_scales_the_work_and_key_changes_the_fog);
    tcase_add_test(r, render_reports_progress);
    tcase_add_test(r, packets_equal_ray_by_ray);
    tcase_add_test(r, tile_albedo16_equals_points);
    tcase_add_test(r, rust_bake_equal_across_variants);
    tcase_add_test(r, frames_equal_across_variants_and_threads);
#else
    tcase_add_test(r, render_unsupported_without_embree);
#endif
    tcase_add_checked_fixture(c, cli_setup, cli_teardown);
    tcase_add_test(c, cli_rejects_bad_parameters);
    tcase_add_test(c, cli_writes_images);
    suite_add_tcase(s, m);
    suite_add_tcase(s, r);
    suite_add_tcase(s, c);
    return s;
}

int main(void)
{
    return tn_test_run(suite());
}
