/* test_march.c - the fog marcher, which needs no Embree: its noise against the point noise, its
 * vector kernels against its portable path bit for bit on every variant, optical depths, clipping,
 * and the render parameters (checks, defaults, getters) and sRGB encoding. Also cross-built for
 * AArch64 (tests/check_arm64.sh), where it compares the NEON kernels. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fog/fog_internal.h"
#include "fog/fog_kern.h"
#include "fog_test.h"
#include "teanoise_render.h"
#include "tn_test.h"

/* ---- the marcher ------------------------------------------------------------------------- */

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
    {
        const float below[3] = {5.0f, -3.0f, -5.0f}, on[3] = {5.0f, TN_RENDER_FLOOR_Y, -5.0f};
        ck_assert_int_eq(tn_render_set_camera(p, below, at2, 60.0f), TN_ERR_INVALID_ARGUMENT);
        ck_assert_int_eq(tn_render_set_camera(p, on, at2, 60.0f), TN_ERR_INVALID_ARGUMENT);
    }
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
    /* past 2^24 - 1 a frame would reuse frame 0's jitter */
    ck_assert_int_eq(tn_render_set_path(p, TN_RENDER_MAX_FRAME + 1, 0), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_path(p, TN_RENDER_MAX_FRAME + 1, UINT32_MAX),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_threads(p, 257), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_set_size(NULL, 10, 10), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_params_create(NULL), TN_ERR_INVALID_ARGUMENT);
    /* Failed setters leave the parameters as they were: still the defaults. */
    ck_assert_int_eq(memcmp(p, q, sizeof *p), 0);
    tn_render_get_size(p, &w, &h);
    ck_assert_uint_eq(w, 1080);
    ck_assert_uint_eq(h, 720);
    ck_assert_int_eq(tn_render_set_size(p, 16384, 4096), TN_OK);
    ck_assert_int_eq(tn_render_set_path(p, TN_RENDER_MAX_FRAME, 0), TN_OK);
    ck_assert_int_eq(tn_render_set_path(p, TN_RENDER_MAX_FRAME, TN_RENDER_MAX_FRAME + 1), TN_OK);
    tn_render_params_free(p);
    tn_render_params_free(q);
}
END_TEST

/* The documented defaults, read back through the getters, and every setter's value through its
 * getter; a NULL block reads as zeros. */
START_TEST(params_defaults_and_getters)
{
    tn_render_params *p;
    const float eye2[3] = {1.5f, 2.0f, -3.0f}, at2[3] = {0.25f, 1.0f, 4.0f};
    float eye[3], at[3], fov, step;
    tn_key k = {{1u, 2u, 3u, 4u}}, kk;
    tn_noise_kind kind;
    unsigned octaves, rounds;
    uint32_t w, h, frame, frames;
    int fog;
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    tn_render_get_size(p, &w, &h);
    ck_assert(w == 1080 && h == 720);
    tn_render_get_camera(p, eye, at, &fov);
    ck_assert(eye[0] == 7.0f && eye[1] == 9.2f && eye[2] == -6.0f);
    ck_assert(at[0] == 0.0f && at[1] == 4.0f && at[2] == 0.0f && fov == 60.0f);
    tn_render_get_fog(p, &fog, &step);
    ck_assert(fog == 1 && step == 0.05f);
    tn_render_get_fog_noise(p, &kind, &octaves);
    ck_assert(kind == TN_NOISE_FBM && octaves == 4);
    ck_assert(tn_render_get_fog_density(p) == 0.6f);
    ck_assert_int_eq(tn_render_get_jitter(p), 1);
    ck_assert_int_eq(tn_render_get_fog_shadows(p), 0);
    tn_render_get_key(p, &kk, &rounds);
    ck_assert(memcmp(&kk, &tn_key_fixed, sizeof kk) == 0 && rounds == TN_ROUNDS_NOISE_DEFAULT);
    ck_assert_uint_eq(tn_render_get_spp(p), 1);
    tn_render_get_path(p, &frame, &frames);
    ck_assert(frame == 0 && frames == 0);
    ck_assert_uint_eq(tn_render_get_threads(p), 0);

    ck_assert_int_eq(tn_render_set_size(p, 33, 17), TN_OK);
    ck_assert_int_eq(tn_render_set_camera(p, eye2, at2, 42.5f), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.125f), TN_OK);
    ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_FBM, 9), TN_OK);
    ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_GRADIENT, 0), TN_OK);
    ck_assert_int_eq(tn_render_set_fog_density(p, 3.5f), TN_OK);
    ck_assert_int_eq(tn_render_set_jitter(p, 0), TN_OK);
    ck_assert_int_eq(tn_render_set_fog_shadows(p, 7), TN_OK);
    ck_assert_int_eq(tn_render_set_key(p, &k, 13), TN_OK);
    ck_assert_int_eq(tn_render_set_spp(p, 5), TN_OK);
    ck_assert_int_eq(tn_render_set_path(p, 3, 8), TN_OK);
    ck_assert_int_eq(tn_render_set_threads(p, 6), TN_OK);
    tn_render_get_size(p, &w, &h);
    ck_assert(w == 33 && h == 17);
    tn_render_get_camera(p, eye, at, &fov);
    ck_assert(memcmp(eye, eye2, sizeof eye) == 0 && memcmp(at, at2, sizeof at) == 0);
    ck_assert(fov == 42.5f);
    tn_render_get_fog(p, &fog, &step);
    ck_assert(fog == 0 && step == 0.125f);
    tn_render_get_fog_noise(p, &kind, &octaves);
    ck_assert(kind == TN_NOISE_GRADIENT && octaves == 9); /* gradient keeps the octaves */
    ck_assert(tn_render_get_fog_density(p) == 3.5f);
    ck_assert_int_eq(tn_render_get_jitter(p), 0);
    ck_assert_int_eq(tn_render_get_fog_shadows(p), 1);
    tn_render_get_key(p, &kk, &rounds);
    ck_assert(memcmp(&kk, &k, sizeof kk) == 0 && rounds == 13);
    ck_assert_uint_eq(tn_render_get_spp(p), 5);
    tn_render_get_path(p, &frame, &frames);
    ck_assert(frame == 3 && frames == 8);
    ck_assert_uint_eq(tn_render_get_threads(p), 6);
    /* Outputs may be NULL; a NULL block reads as zeros. */
    tn_render_get_camera(p, NULL, NULL, NULL);
    tn_render_get_key(NULL, &kk, &rounds);
    ck_assert(kk.k[0] == 0 && kk.k[3] == 0 && rounds == 0);
    tn_render_get_fog(NULL, &fog, &step);
    ck_assert(fog == 0 && step == 0.0f);
    ck_assert_uint_eq(tn_render_get_spp(NULL), 0);
    /* The defaults come back whole. */
    tn_render_params_default(p);
    tn_render_get_size(p, &w, &h);
    tn_render_get_fog_noise(p, &kind, &octaves);
    ck_assert(w == 1080 && h == 720 && kind == TN_NOISE_FBM && octaves == 4);
    tn_render_params_free(p);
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

static Suite *suite(void)
{
    Suite *s = suite_create("march");
    TCase *m = tcase_create("marcher"), *q = tcase_create("params");
    tcase_set_timeout(m, 120);
    tcase_add_test(m, marcher_noise_equals_point_noise);
    tcase_add_test(m, marcher_noise_without_table);
    tcase_add_test(m, marcher_depth_matches_density_sum);
    tcase_add_test(m, marcher_kernel_paths_agree);
    tcase_add_test(m, marcher_batches_agree);
    tcase_add_test(m, marcher_rays16_agree);
    tcase_add_test(m, marcher_counts_and_stops);
    tcase_add_test(m, fog_box_clip);
    tcase_add_test(q, params_reject_bad_values);
    tcase_add_test(q, params_defaults_and_getters);
    tcase_add_test(q, srgb_encoding);
    suite_add_tcase(s, m);
    suite_add_tcase(s, q);
    return s;
}

int main(void)
{
    return tn_test_run(suite());
}
