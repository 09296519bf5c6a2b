/* test_dist.c - distributions: the frozen values of the Python reference, every vector variant
 * against the scalar reference, offsets, splits and threads, ranges and bounds, argument
 * checks, accuracy of log, sqrt, sin and cos against libm, a quick goodness of fit, and
 * teagen sample end to end. */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dist_accuracy.h"
#include "dist_tests.h"
#include "pvalue.h"
#include "teanoise.h"
#include "teanoise_core.h"
#include "tn_test.h"

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    ck_assert_ptr_nonnull(p);
    return p;
}

static tn_stream make(unsigned rounds, uint64_t counter, int derived)
{
    tn_stream s;
    s.key = derived ? tn_device_key(3, 2010) : TN_KEY_FIXED;
    s.rounds = rounds;
    s.counter = counter;
    return s;
}

static double f64_of(uint64_t u)
{
    double f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* ---- frozen values ----------------------------------------------------------------------- */

/* One distribution line of tests/kat/vectors.txt: the stream, the index, the distribution and
 * the value's bits (integers: the value). Returns 1 if the line parsed. */
typedef struct kat {
    tn_stream s;
    uint64_t idx;
    tn_dist d;
    uint64_t want;
} kat;

static int parse_kat(const char *tag, const char *rest, kat *k)
{
    unsigned long long c, i, a = 0, b = 0, w = 0;
    long long lo, hi, v;
    int off = 0;
    if (sscanf(rest, "%u %x %x %x %x %llx %llx %n", &k->s.rounds, &k->s.key.k[0], &k->s.key.k[1],
               &k->s.key.k[2], &k->s.key.k[3], &c, &i, &off) != 7)
        return 0;
    k->s.counter = c;
    k->idx = i;
    rest += off;
    if (strncmp(tag, "integer_", 8) == 0) {
        if (sscanf(rest, "%lld %lld %lld", &lo, &hi, &v) != 3)
            return 0;
        k->d = tn_dist_make_integer(strcmp(tag, "integer_i32") == 0 ? TN_TYPE_I32 : TN_TYPE_I64, lo,
                                    hi);
        k->want = (uint64_t)v;
        return 1;
    }
    if (strncmp(tag, "exponential", 11) == 0) {
        if (sscanf(rest, "%llx %llx", &a, &w) != 2)
            return 0;
    } else if (sscanf(rest, "%llx %llx %llx", &a, &b, &w) != 3) {
        return 0;
    }
    k->want = w;
    {
        tn_dist_kind kind = tag[0] == 'n' ? TN_DIST_NORMAL
                            : tag[0] == 'u' ? TN_DIST_UNIFORM
                                            : TN_DIST_EXPONENTIAL;
        if (strstr(tag, "_f32"))
            k->d = tn_dist_make(kind, TN_TYPE_F32, tn_test_float((uint32_t)a),
                                tn_test_float((uint32_t)b));
        else
            k->d = tn_dist_make(kind, TN_TYPE_F64, f64_of(a), f64_of(b));
    }
    return 1;
}

/* The value's bits from a fill buffer (integers as their value). */
static uint64_t bits_at(const tn_dist *d, const void *buf, size_t i)
{
    if (d->type == TN_TYPE_F32 || d->type == TN_TYPE_I32) {
        uint32_t u;
        memcpy(&u, (const char *)buf + 4 * i, 4);
        return d->type == TN_TYPE_I32 ? (uint64_t)(int64_t)(int32_t)u : u;
    } else {
        uint64_t u;
        memcpy(&u, (const char *)buf + 8 * i, 8);
        return u;
    }
}

static const char *const tags[] = {"normal_f32",  "normal_f64",  "exponential_f32",
                                   "exponential_f64", "uniform_f32", "uniform_f64",
                                   "integer_i32", "integer_i64"};

/* Every frozen value, alone and inside windows of 1 to 9 values that put it at each position
 * (whole units go through the variant's kernel, partial ones through the scalar code), in every
 * variant this CPU runs. */
START_TEST(frozen_values)
{
    const char *run[8], *notrun[8];
    int nnot, nv = tn_test_variants(run, notrun, &nnot), v;
    size_t t, total = 0;
    for (v = 0; v < nv; v++) {
        ck_assert_int_eq(tn_isa_select(run[v]), TN_OK);
        for (t = 0; t < sizeof tags / sizeof tags[0]; t++) {
            FILE *f = tn_test_open_src("tests/kat/vectors.txt");
            char rest[512];
            int n = 0;
            ck_assert_ptr_nonnull(f);
            while (tn_test_kat_next(f, tags[t], rest, sizeof rest)) {
                kat k;
                uint64_t buf[16];
                size_t len, at;
                ck_assert_msg(parse_kat(tags[t], rest, &k), "bad vector line: %s %s", tags[t],
                              rest);
                for (len = 1; len <= 9; len += 4) {
                    for (at = 0; at < len; at++) {
                        uint64_t first;
                        if (k.idx < at || UINT64_MAX - (k.idx - at) < len - 1)
                            continue;
                        first = k.idx - at;
                        ck_assert_int_eq(tn_fill_dist(&k.s, &k.d, first, buf, len, 1), TN_OK);
                        ck_assert_msg(bits_at(&k.d, buf, at) == k.want,
                                      "%s %s (variant %s, window %zu at %zu): got %016llx",
                                      tags[t], rest, run[v], len, at,
                                      (unsigned long long)bits_at(&k.d, buf, at));
                    }
                }
                n++;
            }
            fclose(f);
            ck_assert_int_ge(n, 300);
            total += (size_t)n;
        }
    }
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    ck_assert_uint_ge(total, 2900);
}
END_TEST

/* ---- every variant against the scalar reference ----------------------------------------- */

typedef struct vcase {
    unsigned rounds;
    uint64_t counter, offset;
    size_t n;
} vcase;

static const vcase vcases[] = {
    {8, 0, 0, 200003},                      /* tiles and thread tasks */
    {8, 0, 1, 4097},                        /* odd start */
    {4, 0xFFFFFF00u, 3, 5001},              /* the counter's low word wraps inside a tile */
    {5, UINT64_MAX - 300, 0, 2000},         /* the 64-bit counter wraps */
    {8, 7, UINT64_MAX - 2999, 3000},        /* the index range ends at 2^64 */
    {1, 0x123456789ull, 12345, 777},
};

static tn_dist vdists(int i)
{
    switch (i) {
    case 0: return tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F32, 0.0, 1.0);
    case 1: return tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F64, -2.0, 0.5);
    case 2: return tn_dist_make(TN_DIST_EXPONENTIAL, TN_TYPE_F32, 2.5, 0.0);
    case 3: return tn_dist_make(TN_DIST_EXPONENTIAL, TN_TYPE_F64, 0.75, 0.0);
    case 4: return tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F32, -1.0, 3.0);
    case 5: return tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F64, 10.0, 10.5);
    case 6: return tn_dist_make_integer(TN_TYPE_I32, -7, 1000000);
    case 7: return tn_dist_make_integer(TN_TYPE_I64, 0, 6);
    default: return tn_dist_make_integer(TN_TYPE_I64, INT64_MIN, INT64_MAX);
    }
}

START_TEST(variants_equal_scalar)
{
    const char *run[8], *notrun[8];
    int nnot, nv = tn_test_variants(run, notrun, &nnot), v, di;
    const vcase *c = &vcases[_i];
    size_t bytes = c->n * 8 + 16;
    unsigned char *ref = xmalloc(bytes), *got = xmalloc(bytes);
    tn_stream s = make(c->rounds, c->counter, _i & 1);
    ck_assert_str_eq(run[0], "scalar");
    for (di = 0; di < 9; di++) {
        tn_dist d = vdists(di);
        ck_assert_int_eq(tn_isa_select("scalar"), TN_OK);
        memset(ref, 0xA5, bytes);
        ck_assert_int_eq(tn_fill_dist(&s, &d, c->offset, ref, c->n, 0), TN_OK);
        for (v = 1; v < nv; v++) {
            ck_assert_int_eq(tn_isa_select(run[v]), TN_OK);
            memset(got, 0x5A, bytes);
            ck_assert_int_eq(tn_fill_dist(&s, &d, c->offset, got, c->n, 0), TN_OK);
            ck_assert_msg(memcmp(ref, got, c->n * tn_dist_type_size(d.type)) == 0,
                          "variant %s differs from scalar (case %d, distribution %d)", run[v], _i,
                          di);
            /* nothing past the end */
            ck_assert_uint_eq(got[c->n * tn_dist_type_size(d.type)], 0x5A);
        }
    }
    for (v = 0; v < nnot; v++)
        ck_assert_int_eq(tn_isa_select(notrun[v]), TN_ERR_UNSUPPORTED);
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    free(ref);
    free(got);
}
END_TEST

START_TEST(variants_reported)
{
    tn_test_report_variants("dist");
}
END_TEST

/* ---- offsets, splits, threads ------------------------------------------------------------ */

START_TEST(splits_and_threads)
{
    const size_t n = 300001;
    tn_dist d = vdists(_i);
    size_t sz = tn_dist_type_size(d.type), k;
    unsigned char *ref = xmalloc(n * sz), *got = xmalloc(n * sz);
    tn_stream s = make(8, 99, 1);
    uint64_t seed = 777;
    unsigned t;
    ck_assert_int_eq(tn_fill_dist(&s, &d, 5, ref, n, 1), TN_OK);
    for (t = 0; t <= 5; t++) {
        memset(got, 0, n * sz);
        ck_assert_int_eq(tn_fill_dist(&s, &d, 5, got, n, t), TN_OK);
        ck_assert_mem_eq(ref, got, n * sz);
    }
    for (k = 0; k < 12; k++) {
        size_t cut;
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        cut = (size_t)(seed >> 33) % n;
        memset(got, 0, n * sz);
        ck_assert_int_eq(tn_fill_dist(&s, &d, 5, got, cut, 2), TN_OK);
        ck_assert_int_eq(tn_fill_dist(&s, &d, 5 + cut, got + cut * sz, n - cut, 1), TN_OK);
        ck_assert_mem_eq(ref, got, n * sz);
    }
    /* The mapping itself: value i of the draw at offset 0 is value i - 5 here. */
    ck_assert_int_eq(tn_fill_dist(&s, &d, 0, got, 8, 1), TN_OK);
    ck_assert_mem_eq(got + 5 * sz, ref, 3 * sz);
    free(ref);
    free(got);
}
END_TEST

/* Which words a value uses, as documented: changing the stream's counter by one block shifts
 * word-based draws by two values and block-based ones by one (normal f64 pairs by two). */
START_TEST(index_to_blocks)
{
    tn_stream s = make(8, 1000, 0), t = make(8, 1001, 0);
    float a[8], b[6];
    double c[8], e[6];
    int32_t i[8];
    int64_t k[8];
    uint32_t w[16];
    int q;
    ck_assert_int_eq(tn_fill_normal_f32(&s, 2, a, 8, 0.0f, 1.0f, 1), TN_OK);
    ck_assert_int_eq(tn_fill_normal_f32(&t, 0, b, 6, 0.0f, 1.0f, 1), TN_OK);
    ck_assert_mem_eq(a, b, sizeof b);
    ck_assert_int_eq(tn_fill_exponential_f64(&s, 1, c, 6, 1.0, 1), TN_OK);
    ck_assert_int_eq(tn_fill_exponential_f64(&t, 0, e, 6, 1.0, 1), TN_OK);
    ck_assert_mem_eq(c, e, sizeof e);
    t.counter = 1002;
    ck_assert_int_eq(tn_fill_normal_f64(&s, 2, c, 6, 0.0, 1.0, 1), TN_OK);
    ck_assert_int_eq(tn_fill_normal_f64(&t, 0, e, 6, 0.0, 1.0, 1), TN_OK);
    ck_assert_mem_eq(c, e, sizeof e);
    /* integers: a word a value below 2^32, equal in both types; a block a value above */
    ck_assert_int_eq(tn_fill_u32(&s, 0, w, 16, 1), TN_OK);
    ck_assert_int_eq(tn_fill_integers_i32(&s, 0, i, 8, -3, 1000, 1), TN_OK);
    ck_assert_int_eq(tn_fill_integers_i64(&s, 0, k, 8, -3, 1000, 1), TN_OK);
    for (q = 0; q < 8; q++) {
        ck_assert_int_eq(i[q], -3 + (int32_t)(((uint64_t)w[q] * 1003u) >> 32));
        ck_assert_int_eq(k[q], i[q]);
    }
    ck_assert_int_eq(tn_fill_integers_i64(&s, 0, k, 6, 0, (int64_t)1 << 40, 1), TN_OK);
    for (q = 0; q < 6; q++)
        ck_assert_uint_eq((uint64_t)k[q], tn_core_mulhi64(((uint64_t)w[2 * q + 1] << 32) | w[2 * q],
                                                          (uint64_t)1 << 40));
}
END_TEST

/* ---- ranges, bounds, the integer mapping -------------------------------------------------- */

START_TEST(uniform_stays_below_high)
{
    /* One float above low: every value is low. A width of three floats: rounding would reach
     * high for the largest words, which become the float below it. */
    const size_t n = 100000;
    float *f = xmalloc(n * sizeof *f);
    double *d = xmalloc(n * sizeof *d);
    tn_stream s = make(8, 0, 1);
    float lo = 1.0f, hi = nextafterf(1.0f, 2.0f), hi3 = 1.0f + 3.0f * FLT_EPSILON;
    size_t i;
    ck_assert_int_eq(tn_fill_uniform_f32(&s, 0, f, n, lo, hi, 0), TN_OK);
    for (i = 0; i < n; i++)
        ck_assert(f[i] == lo);
    ck_assert(tn_core_uniform_f32(0xFFFFFFFFu, lo, hi3 - lo, nextafterf(hi3, 0.0f)) ==
              nextafterf(hi3, 0.0f));
    ck_assert_int_eq(tn_fill_uniform_f32(&s, 0, f, n, lo, hi3, 0), TN_OK);
    for (i = 0; i < n; i++)
        ck_assert(f[i] >= lo && f[i] < hi3);
    ck_assert_int_eq(tn_fill_uniform_f32(&s, 0, f, n, -1.0f, 0.0f, 0), TN_OK);
    for (i = 0; i < n; i++)
        ck_assert(f[i] >= -1.0f && f[i] < 0.0f);
    ck_assert_int_eq(tn_fill_uniform_f64(&s, 0, d, n, -DBL_MAX / 2, DBL_MAX / 2, 0), TN_OK);
    for (i = 0; i < n; i++)
        ck_assert(d[i] >= -DBL_MAX / 2 && d[i] < DBL_MAX / 2);
    ck_assert(tn_core_uniform_f64(0xFFFFFFFFu, 0xFFFFFFFFu, 1.0, 2.0 * DBL_EPSILON,
                                  1.0 + DBL_EPSILON) == 1.0 + DBL_EPSILON);
    ck_assert_int_eq(tn_fill_uniform_f64(&s, 0, d, n, 0.0, 1.0, 0), TN_OK);
    for (i = 0; i < n; i++)
        ck_assert(d[i] >= 0.0 && d[i] < 1.0);
    free(f);
    free(d);
}
END_TEST

/* The documented extremes: |z| and the exponential's largest value, reached by the smallest u
 * (word 0, block 0). */
START_TEST(extremes)
{
    tn_core_f32x2 z = tn_core_normal_f32(0u, 0u, 0.0f, 1.0f);
    tn_core_f64x2 y = tn_core_normal_f64(0u, 0u, 0u, 0u, 0.0, 1.0);
    ck_assert(z.x > 6.7637f && z.x < 6.7638f);
    ck_assert(y.x > 9.4925 && y.x < 9.4926);
    ck_assert(tn_core_exponential_f32(0u, 1.0f) > 22.87f &&
              tn_core_exponential_f32(0u, 1.0f) < 22.88f);
    ck_assert(tn_core_exponential_f64(0u, 0u, 1.0) > 45.05 &&
              tn_core_exponential_f64(0u, 0u, 1.0) < 45.06);
    /* u = 1: the radius and the exponential are +0 */
    ck_assert(tn_core_exponential_f32(0xFFFFFFFFu, 1.0f) == 0.0f &&
              !signbit(tn_core_exponential_f32(0xFFFFFFFFu, 1.0f)));
    ck_assert(tn_core_open01_f32(0u) == 0x1p-33f && tn_core_open01_f32(0xFFFFFFFFu) == 1.0f);
    ck_assert(tn_core_open01_f64(0u, 0u) == 0x1p-65 && tn_core_open01_f64(~0u, ~0u) == 1.0);
    /* the angle's octant edges: 0, pi/2, pi, 3pi/2 are exact */
    ck_assert(tn_core_sincos_turn_f32(0u).x == 1.0f && tn_core_sincos_turn_f32(0u).y == 0.0f);
    ck_assert(tn_core_sincos_turn_f32(0x40000000u).x == 0.0f &&
              tn_core_sincos_turn_f32(0x40000000u).y == 1.0f);
    ck_assert(tn_core_sincos_turn_f32(0x80000000u).x == -1.0f);
    ck_assert(tn_core_sincos_turn_f64(0u, 0xC0000000u).y == -1.0);
    ck_assert(tn_core_sqrt_f32(0.0f) == 0.0f && tn_core_sqrt_f64(0.0) == 0.0);
    ck_assert(tn_core_log_f32(1.0f) == 0.0f && tn_core_log_f64(1.0) == 0.0);
    ck_assert(tn_core_sqrt_f32(4.0f) == 2.0f && tn_core_sqrt_f64(2.25) == 1.5);
}
END_TEST

/* The first word w with (w * range) >> 32 >= v, found by bisection on the code's own mapping. */
static uint64_t first_word(uint32_t range, uint32_t v)
{
    uint64_t lo = 0, hi = (uint64_t)1 << 32;
    while (lo < hi) {
        uint64_t mid = (lo + hi) / 2;
        if (tn_core_below_u32((uint32_t)mid, range) >= v)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* Each value of a range below 2^32 takes floor or ceil of 2^32 / range words, so its
 * probability is within 2^-32 of 1 / range (the documented bias bound); the largest word maps
 * to range - 1. The 64-bit path's product is the exact high half. */
START_TEST(integer_mapping)
{
    static const uint32_t ranges[] = {1, 2, 3, 6, 1000, 1000003, 0x80000001u, 0xFFFFFFFFu};
    size_t r;
    for (r = 0; r < sizeof ranges / sizeof ranges[0]; r++) {
        uint32_t rg = ranges[r], v, step = rg > 4096 ? rg / 4093 : 1;
        uint64_t lo = ((uint64_t)1 << 32) / rg;
        ck_assert_uint_eq(tn_core_below_u32(0xFFFFFFFFu, rg), rg - 1);
        ck_assert_uint_eq(tn_core_below_u32(0u, rg), 0);
        for (v = 0; v < rg && v < rg - step; v += step) {
            uint64_t cnt = first_word(rg, v + 1) - first_word(rg, v);
            ck_assert_msg(cnt == lo || cnt == lo + 1, "range %u value %u: %llu words", rg, v,
                          (unsigned long long)cnt);
        }
    }
    ck_assert_uint_eq(tn_core_below_u64(~0u, ~0u, UINT64_MAX), UINT64_MAX - 1);
    ck_assert_uint_eq(tn_core_below_u64(0u, 0x80000000u, 6), 3);
#if defined(__SIZEOF_INT128__)
    {
        __extension__ typedef unsigned __int128 u128;
        uint64_t a = 0x9E3779B97F4A7C15ull, b = 0xD1B54A32D192ED03ull;
        int i;
        for (i = 0; i < 100000; i++) {
            a = a * 6364136223846793005ull + 1442695040888963407ull;
            b ^= b << 13;
            b ^= b >> 7;
            b ^= b << 17;
            ck_assert_uint_eq(tn_core_mulhi64(a, b), (uint64_t)(((u128)a * b) >> 64));
        }
    }
#endif
}
END_TEST

START_TEST(integer_extremes)
{
    const size_t n = 50000;
    int64_t *v = xmalloc(n * sizeof *v);
    int32_t *w = xmalloc(n * sizeof *w);
    tn_stream s = make(8, 5, 1);
    size_t i;
    int saw_neg = 0, saw_pos = 0;
    ck_assert_int_eq(tn_fill_integers_i64(&s, 0, v, n, INT64_MIN, INT64_MAX, 0), TN_OK);
    for (i = 0; i < n; i++) {
        ck_assert(v[i] < INT64_MAX);
        saw_neg |= v[i] < 0;
        saw_pos |= v[i] > 0;
    }
    ck_assert(saw_neg && saw_pos);
    ck_assert_int_eq(tn_fill_integers_i32(&s, 0, w, n, INT32_MIN, INT32_MAX, 0), TN_OK);
    for (i = 0; i < n; i++)
        ck_assert(w[i] < INT32_MAX);
    ck_assert_int_eq(tn_fill_integers_i64(&s, 0, v, n, 41, 42, 0), TN_OK);
    for (i = 0; i < n; i++)
        ck_assert_int_eq(v[i], 41);
    ck_assert_int_eq(tn_fill_integers_i32(&s, 0, w, n, -1, 1, 0), TN_OK);
    for (i = 0; i < n; i++)
        ck_assert(w[i] == -1 || w[i] == 0);
    free(v);
    free(w);
}
END_TEST

/* ---- argument checks --------------------------------------------------------------------- */

START_TEST(bad_arguments)
{
    tn_stream s = make(8, 0, 0);
    double buf[4] = {7, 7, 7, 7};
    tn_dist d = tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F64, 0.0, 1.0);
    static const double bad_sd[] = {0.0, -1.0, NAN, INFINITY};
    size_t i;
    for (i = 0; i < sizeof bad_sd / sizeof bad_sd[0]; i++) {
        d.p1 = bad_sd[i];
        ck_assert_int_eq(tn_fill_dist(&s, &d, 0, buf, 4, 1), TN_ERR_INVALID_ARGUMENT);
        ck_assert_int_eq(tn_dist_check(&d), TN_ERR_INVALID_ARGUMENT);
    }
    ck_assert(buf[0] == 7.0 && buf[3] == 7.0);
    ck_assert_int_eq(tn_fill_normal_f64(&s, 0, buf, 4, NAN, 1.0, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_normal_f32(&s, 0, (float *)(void *)buf, 4, 0.0f, -0.0f, 1),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_exponential_f64(&s, 0, buf, 4, 0.0, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_exponential_f64(&s, 0, buf, 4, -2.0, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_exponential_f64(&s, 0, buf, 4, 1e-320, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_exponential_f32(&s, 0, (float *)(void *)buf, 4, 1e-45f, 1),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_uniform_f64(&s, 0, buf, 4, 1.0, 1.0, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_uniform_f64(&s, 0, buf, 4, 2.0, 1.0, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_uniform_f64(&s, 0, buf, 4, -DBL_MAX, DBL_MAX, 1),
                     TN_ERR_INVALID_ARGUMENT); /* the width overflows */
    ck_assert_int_eq(tn_fill_uniform_f32(&s, 0, (float *)(void *)buf, 4, 0.0f, INFINITY, 1),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_integers_i64(&s, 0, (int64_t *)(void *)buf, 4, 5, 5, 1),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_integers_i32(&s, 0, (int32_t *)(void *)buf, 4, 6, -6, 1),
                     TN_ERR_INVALID_ARGUMENT);
    /* the descriptor: kinds and types that do not go together, out-of-range values */
    d = tn_dist_make(TN_DIST_NORMAL, TN_TYPE_I32, 0.0, 1.0);
    ck_assert_int_eq(tn_dist_check(&d), TN_ERR_INVALID_ARGUMENT);
    d = tn_dist_make((tn_dist_kind)9, TN_TYPE_F64, 0.0, 1.0);
    ck_assert_int_eq(tn_dist_check(&d), TN_ERR_INVALID_ARGUMENT);
    d = tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F32, 0.0, 1e300); /* does not fit a float */
    ck_assert_int_eq(tn_dist_check(&d), TN_ERR_INVALID_ARGUMENT);
    d = tn_dist_make_integer(TN_TYPE_F64, 0, 6);
    ck_assert_int_eq(tn_dist_check(&d), TN_ERR_INVALID_ARGUMENT);
    d = tn_dist_make_integer(TN_TYPE_I32, 0, (int64_t)INT32_MAX + 1);
    ck_assert_int_eq(tn_dist_check(&d), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_dist_check(NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_uint_eq(tn_dist_type_size(TN_TYPE_I32), 4);
    ck_assert_uint_eq(tn_dist_type_size((tn_dist_type)7), 0);
    /* the order: stream, rounds, distribution, range, output */
    d = tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F64, 0.0, 1.0);
    ck_assert_int_eq(tn_fill_dist(NULL, &d, 0, buf, 4, 1), TN_ERR_INVALID_ARGUMENT);
    s.rounds = 0;
    ck_assert_int_eq(tn_fill_dist(&s, NULL, UINT64_MAX, NULL, 4, 1), TN_ERR_ROUNDS);
    s.rounds = 65;
    ck_assert_int_eq(tn_fill_dist(&s, &d, 0, buf, 4, 1), TN_ERR_ROUNDS);
    s.rounds = 8;
    ck_assert_int_eq(tn_fill_dist(&s, NULL, 0, buf, 4, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_dist(&s, &d, UINT64_MAX - 2, NULL, 4, 1), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_fill_dist(&s, &d, UINT64_MAX - 3, buf, 4, 1), TN_OK);
    ck_assert_int_eq(tn_fill_dist(&s, &d, 0, NULL, 4, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_dist(&s, &d, 0, NULL, 0, 1), TN_OK);
    ck_assert_int_eq(tn_fill_dist(&s, &d, 0, (char *)buf + 4, 2, 1), TN_ERR_INVALID_ARGUMENT);
    /* more values than memory holds (SIZE_MAX floats once wrapped the task count to TN_OK) */
    ck_assert_int_eq(tn_fill_dist(&s, &d, 0, buf, SIZE_MAX / 8 + 1, 1), TN_ERR_OVERFLOW);
    d = tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F32, 0.0, 1.0);
    ck_assert_int_eq(tn_fill_dist(&s, &d, 0, buf, SIZE_MAX, 0), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_fill_normal_f32(&s, 0, (float *)(void *)buf, SIZE_MAX / 4 + 1, 0.0f,
                                        1.0f, 1), TN_ERR_OVERFLOW);
}
END_TEST

/* ---- accuracy ------------------------------------------------------------------------------
 * Sampled here (tn_dist_accuracy runs every float input and 10^8 doubles: docs/QUALITY.md);
 * the bounds are the documented ones. */

START_TEST(accuracy_against_libm)
{
    static const double bound[ST_ACC_COUNT] = {0.97, 0.86, 1.28, 1.28, 3.13,
                                               0.93, 0.86, 1.31, 1.30, 3.18};
    st_acc_opts o = {0, 0, 1u << 17, 7u, 0};
    int f;
    for (f = 0; f < ST_ACC_COUNT; f++) {
        st_acc a;
        st_acc_run((st_acc_fn)f, &o, &a);
        ck_assert_uint_eq(a.count, o.samples);
        ck_assert_msg(a.max_ulp <= bound[f], "%s: %.3f ulp at %llx (bound %.2f)",
                      st_acc_name((st_acc_fn)f), a.max_ulp, (unsigned long long)a.at, bound[f]);
    }
}
END_TEST

/* ---- goodness of fit ----------------------------------------------------------------------
 * 10^6 values under a fixed key: deterministic, so this either always passes or never does
 * (tn_dist_stats runs 10^8 values for rounds 4 to 8 and derived keys). */

/* The stats' radix sorts put every value, signs, zeros and infinities included, in numeric
 * order, and keep the multiset (checked against qsort). */
static int cmp_f64(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

START_TEST(radix_sorts)
{
    enum { N = 5003 };
    static float f[N];
    static double d[N], fq[N], dq[N];
    uint32_t r = 7u;
    size_t i;
    for (i = 0; i < N; i++) {
        r = r * 1664525u + 1013904223u;
        d[i] = ((double)(r >> 4) - 134217728.0) * (i % 7u == 0u ? 1e-30 : 1e3);
        if (i % 101u == 0u)
            d[i] = (i % 2u) ? INFINITY : -INFINITY;
        if (i % 211u == 0u)
            d[i] = (i % 2u) ? 0.0 : -0.0;
        f[i] = (float)d[i];
        fq[i] = (double)f[i];
        dq[i] = d[i];
    }
    ck_assert_int_eq(st_sort_f32(f, N), 0);
    ck_assert_int_eq(st_sort_f64(d, N), 0);
    qsort(fq, N, sizeof *fq, cmp_f64);
    qsort(dq, N, sizeof *dq, cmp_f64);
    for (i = 0; i < N; i++) {
        ck_assert_msg((double)f[i] == fq[i], "f32 %zu: %g, qsort %g", i, (double)f[i], fq[i]);
        ck_assert_msg(d[i] == dq[i], "f64 %zu: %g, qsort %g", i, d[i], dq[i]);
    }
}
END_TEST

START_TEST(quick_fit)
{
    const size_t n = 1000000;
    float *f = xmalloc(n * sizeof *f);
    double *d = xmalloc(n * sizeof *d);
    int64_t *v = xmalloc(n * sizeof *v);
    tn_stream s = make(8, 0, 0);
    st_gof g;
    st_moments m;
    double p;
    int k;
    for (k = 0; k < 4; k++) {
        st_law law = k < 2 ? ST_LAW_NORMAL : ST_LAW_EXPONENTIAL;
        if (k == 0)
            ck_assert_int_eq(tn_fill_normal_f32(&s, 0, f, n, 0.0f, 1.0f, 0), TN_OK);
        else if (k == 1)
            ck_assert_int_eq(tn_fill_normal_f64(&s, 0, d, n, 0.0, 1.0, 0), TN_OK);
        else if (k == 2)
            ck_assert_int_eq(tn_fill_exponential_f32(&s, 0, f, n, 1.0f, 0), TN_OK);
        else
            ck_assert_int_eq(tn_fill_exponential_f64(&s, 0, d, n, 1.0, 0), TN_OK);
        if (k % 2 == 0) {
            st_moments_f32(f, n, law, &m);
            ck_assert_int_eq(st_sort_f32(f, n), 0);
            st_gof_sorted_f32(f, n, law, 0, &g);
        } else {
            st_moments_f64(d, n, law, &m);
            ck_assert_int_eq(st_sort_f64(d, n), 0);
            st_gof_sorted_f64(d, n, law, 0, &g);
        }
        ck_assert_msg(g.ks_p > 1e-3 && g.ad_p > 1e-3, "case %d: KS p %g, AD p %g", k, g.ks_p,
                      g.ad_p);
        ck_assert_msg(fabs(m.z_mean) < 4.0 && fabs(m.z_var) < 4.0, "case %d: z mean %g var %g",
                      k, m.z_mean, m.z_var);
        ck_assert_msg(m.tail_p[0] > 1e-3, "case %d: %llu beyond %g, %g expected", k,
                      (unsigned long long)m.tail[0], m.tail_at[0], m.tail_expect[0]);
    }
    /* A shifted law must fail: the tests can tell. */
    ck_assert_int_eq(tn_fill_normal_f64(&s, 0, d, n, 0.01, 1.0, 0), TN_OK);
    ck_assert_int_eq(st_sort_f64(d, n), 0);
    st_gof_sorted_f64(d, n, ST_LAW_NORMAL, 0, &g);
    ck_assert_msg(g.ks_p < 1e-3 && g.ad_p < 1e-3, "mean 0.01: KS p %g, AD p %g", g.ks_p, g.ad_p);
    ck_assert_int_eq(tn_fill_integers_i64(&s, 0, v, n, 0, 6, 0), TN_OK);
    p = st_chi2_int64(v, n, 0, 6, 6, NULL);
    ck_assert_msg(p > 1e-3, "integers [0, 6): chi-square p %g", p);
    ck_assert_int_eq(tn_fill_integers_i64(&s, 0, v, n, INT64_MIN, INT64_MAX, 0), TN_OK);
    p = st_chi2_int64(v, n, INT64_MIN, INT64_MAX, 1024, NULL);
    ck_assert_msg(p > 1e-3, "integers, the full range: chi-square p %g", p);
    free(f);
    free(d);
    free(v);
}
END_TEST

/* ---- teagen sample ---------------------------------------------------------------------- */

static char err[4096];

static int teagen(const char *args)
{
    char cmd[16384];
    snprintf(cmd, sizeof cmd, "cd '%s' && %s %s", tn_test_dir, tn_test_teagen(), args);
    return tn_test_sh(cmd, err, sizeof err);
}

static void expect_usage(const char *args, const char *needle)
{
    int rc = teagen(args);
    tn_test_assert_rejected(args, rc, 2, err, needle, tn_test_dir);
}

/* The whole file name of the test's folder into a new buffer; its size in *n. */
static unsigned char *slurp(const char *name, size_t *n)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", tn_test_dir, name);
    return tn_test_slurp(path, n);
}


/* A .npy file: the header names the dtype and shape (count,), the data equals the library's. */
static void check_npy(const char *name, const char *descr, const tn_dist *d, const tn_stream *s,
                      uint64_t offset, size_t count)
{
    size_t n, hlen, sz = tn_dist_type_size(d->type);
    unsigned char *b = slurp(name, &n), *want = xmalloc(count * sz);
    char shape[64], head[256];
    ck_assert_uint_ge(n, 10);
    ck_assert_mem_eq(b, "\x93NUMPY\x01\x00", 8);
    hlen = b[8] | ((size_t)b[9] << 8);
    ck_assert_uint_eq((10 + hlen) % 64, 0);
    ck_assert_uint_lt(hlen, sizeof head);
    memcpy(head, b + 10, hlen);
    head[hlen] = '\0';
    ck_assert_msg(strstr(head, descr) != NULL, "%s: header %s", name, head);
    snprintf(shape, sizeof shape, "'shape': (%zu,)", count);
    ck_assert_msg(strstr(head, shape) != NULL, "%s: header %s", name, head);
    ck_assert_uint_eq(head[hlen - 1], '\n');
    ck_assert_uint_eq(n, 10 + hlen + count * sz);
    ck_assert_int_eq(tn_fill_dist(s, d, offset, want, count, 0), TN_OK);
    ck_assert_msg(memcmp(b + 10 + hlen, want, count * sz) == 0, "%s: values differ", name);
    free(b);
    free(want);
}

START_TEST(cli_sample_files)
{
    tn_stream s = make(8, 0, 0);
    tn_dist d = tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F64, 0.0, 1.0);
    size_t n;
    unsigned char *a, *b;
    ck_assert_int_eq(teagen("sample normal --count 1000 -o n.npy"), 0);
    check_npy("n.npy", "'descr': '<f8'", &d, &s, 0, 1000);
    d = tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F32, 3.0, 0.5);
    s.rounds = 6;
    ck_assert_int_eq(teagen("sample normal --type f32 --mean 3 --sd 0.5 --rounds 6 --offset 7 "
                            "--count 333 -o m.npy"),
                     0);
    check_npy("m.npy", "'descr': '<f4'", &d, &s, 7, 333);
    s.rounds = 8;
    d = tn_dist_make(TN_DIST_EXPONENTIAL, TN_TYPE_F64, 2.5, 0.0);
    ck_assert_int_eq(teagen("sample exponential --lambda 2.5 --count 65537 -o e.npy"), 0);
    check_npy("e.npy", "'descr': '<f8'", &d, &s, 0, 65537);
    d = tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F32, -1.0, 1.0);
    ck_assert_int_eq(teagen("sample uniform --type f32 --low -1 --high 1 --count 10 -o u.npy"),
                     0);
    check_npy("u.npy", "'descr': '<f4'", &d, &s, 0, 10);
    d = tn_dist_make_integer(TN_TYPE_I64, 0, 6);
    ck_assert_int_eq(teagen("sample integer --low 0 --high 6 --count 5000 -o i.npy"), 0);
    check_npy("i.npy", "'descr': '<i8'", &d, &s, 0, 5000);
    s.key = tn_device_key(2, 77);
    s.counter = 1000;
    d = tn_dist_make_integer(TN_TYPE_I32, -5, 5);
    ck_assert_int_eq(teagen("sample integer --type i32 --low -5 --high 5 --seed 77 --device 2 "
                            "--counter 1000 --count 100 -o j.npy"),
                     0);
    check_npy("j.npy", "'descr': '<i4'", &d, &s, 0, 100);
    /* .raw and standard output hold the same bytes as the .npy's data */
    ck_assert_int_eq(teagen("sample integer --type i32 --low -5 --high 5 --seed 77 --device 2 "
                            "--counter 1000 --count 100 -o j.raw"),
                     0);
    ck_assert_int_eq(teagen("sample integer --type i32 --low -5 --high 5 --seed 77 --device 2 "
                            "--counter 1000 --count 100 -o - > j.out"),
                     0);
    a = slurp("j.raw", &n);
    ck_assert_uint_eq(n, 400);
    b = slurp("j.out", &n);
    ck_assert_uint_eq(n, 400);
    ck_assert_mem_eq(a, b, 400);
    free(b);
    b = slurp("j.npy", &n);
    ck_assert_mem_eq(a, b + n - 400, 400);
    free(b);
    /* --format whatever the name says: a .npy stream on stdout, raw into a name without the
     * extension and through /dev/stdout */
#define J "sample integer --type i32 --low -5 --high 5 --seed 77 --device 2 --counter 1000 " \
          "--count 100 "
    ck_assert_int_eq(teagen(J "--format npy -o - > k.out"), 0);
    ck_assert_int_eq(teagen(J "--format raw -o noext"), 0);
    ck_assert_int_eq(teagen(J "--format raw -o /dev/stdout > l.out"), 0);
    ck_assert_int_eq(teagen(J "--format raw -o m.npy"), 0);
#undef J
    check_npy("k.out", "'descr': '<i4'", &d, &s, 0, 100);
    b = slurp("noext", &n);
    ck_assert_uint_eq(n, 400);
    ck_assert_mem_eq(a, b, 400);
    free(b);
    b = slurp("l.out", &n);
    ck_assert_uint_eq(n, 400);
    ck_assert_mem_eq(a, b, 400);
    free(b);
    b = slurp("m.npy", &n);
    ck_assert_uint_eq(n, 400);
    ck_assert_mem_eq(a, b, 400);
    free(a);
    free(b);
    /* more than one write chunk */
    s = make(8, 0, 0);
    d = tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F64, 0.0, 1.0);
    ck_assert_int_eq(teagen("sample uniform --count 5000001 -o big.npy --backend cpu"), 0);
    check_npy("big.npy", "'descr': '<f8'", &d, &s, 0, 5000001);
    ck_assert_int_eq(teagen("sample normal --help > /dev/null"), 0);
}
END_TEST

START_TEST(cli_sample_rejects)
{
    expect_usage("sample normal --sd 0 --count 10 -o x.npy", "--sd");
    expect_usage("sample normal --sd -1 --count 10 -o x.npy", "--sd");
    expect_usage("sample normal --sd nan --count 10 -o x.npy", "--sd");
    expect_usage("sample exponential --lambda 0 --count 10 -o x.npy", "--lambda");
    expect_usage("sample exponential --lambda -3 --count 10 -o x.npy", "--lambda");
    expect_usage("sample uniform --low 1 --high 1 --count 10 -o x.npy", "--low");
    expect_usage("sample uniform --low 2 --high 1 --count 10 -o x.npy", "--low");
    expect_usage("sample integer --low 5 --high 5 --count 10 -o x.npy", "--low");
    expect_usage("sample integer --type i32 --low 0 --high 3000000000 --count 10 -o x.npy",
                 "i32");
    expect_usage("sample integer --low 0.5 --high 3 --count 10 -o x.npy", "--low");
    expect_usage("sample normal --count 0 -o x.npy", "--count");
    expect_usage("sample normal -o x.npy", "--count");
    expect_usage("sample normal --count 2 --offset 18446744073709551615 -o x.npy", "end");
    expect_usage("sample normal --count 10", "-o");
    expect_usage("sample gamma --count 10 -o x.npy", "gamma");
    expect_usage("sample --count 10 -o x.npy", NULL);
    expect_usage("sample normal --type i32 --count 10 -o x.npy", "--type");
    expect_usage("sample integer --type f64 --count 10 -o x.npy", "--type");
    expect_usage("sample normal --type f16 --count 10 -o x.npy", "--type");
    expect_usage("sample normal --count 10 -o x.png", "extension");
    expect_usage("sample normal --count 10 -o /dev/stdout", "--format");
    expect_usage("sample normal --count 10 -o x.npy --format png", "--format");
    expect_usage("sample normal --count 10 -o x.npy --format", "--format");
    expect_usage("sample normal --rounds 0 --count 10 -o x.npy", "--rounds");
    expect_usage("sample normal --lambda 2 --count 10 -o x.npy", "--lambda");
    expect_usage("sample exponential --mean 2 --count 10 -o x.npy", "--mean");
    /* leading white space of any kind is refused, as by every other number option */
    expect_usage("sample normal --mean '\t1' --count 10 -o x.npy", "--mean");
    expect_usage("sample normal --sd '\n2' --count 10 -o x.npy", "--sd");
    expect_usage("sample normal --backend gpu --count 10 -o x.npy", "--backend");
    expect_usage("sample normal --count 10 -o x.npy extra", "extra");
    /* a count the stream has room for but no memory would: refused by size before writing */
    expect_usage("sample normal --count 18446744073709551615 -o x.npy", "--count");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("dist");
    TCase *tc = tcase_create("core"), *cli = tcase_create("teagen");
    tcase_set_timeout(tc, 240);
    tcase_add_test(tc, frozen_values);
    tcase_add_loop_test(tc, variants_equal_scalar, 0, (int)(sizeof vcases / sizeof vcases[0]));
    tcase_add_test(tc, variants_reported);
    tcase_add_loop_test(tc, splits_and_threads, 0, 9);
    tcase_add_test(tc, index_to_blocks);
    tcase_add_test(tc, uniform_stays_below_high);
    tcase_add_test(tc, extremes);
    tcase_add_test(tc, integer_mapping);
    tcase_add_test(tc, integer_extremes);
    tcase_add_test(tc, bad_arguments);
    tcase_add_test(tc, accuracy_against_libm);
    tcase_add_test(tc, quick_fit);
    tcase_add_test(tc, radix_sorts);
    suite_add_tcase(s, tc);
    tcase_set_timeout(cli, 120);
    tcase_add_checked_fixture(cli, tn_test_dir_setup, tn_test_dir_teardown);
    tcase_add_test(cli, cli_sample_files);
    tcase_add_test(cli, cli_sample_rejects);
    suite_add_tcase(s, cli);
    return tn_test_run(s);
}
