/* dist_accuracy.c - teanoise_core.h's log, sqrt, sin/cos and normals against libm, in ulps.
 *
 * The references: float results against the double functions (their error is far below a
 * float ulp), double results against the long double ones (x87: 64-bit significand). Angles are
 * reduced exactly (octant and fraction are integer bits), so sin and cos are compared at the
 * reduced argument pi/4 h, where long double loses nothing; the octant's swap and signs are
 * exact in both. */
#define _POSIX_C_SOURCE 200809L
#include "dist_accuracy.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>

#include "teanoise.h"
#include "teanoise_core.h"

static const char *const names[ST_ACC_COUNT] = {
    "log f32", "sqrt f32", "sin f32", "cos f32", "normal f32",
    "log f64", "sqrt f64", "sin f64", "cos f64", "normal f64"};

const char *st_acc_name(st_acc_fn f)
{
    return (unsigned)f < ST_ACC_COUNT ? names[f] : "unknown";
}

#define PI4L 0.785398163397448309615660845819875721L

/* The spacing of floats (doubles) at the magnitude of r. */
static double ulp_f32(double r)
{
    int e;
    if (r == 0.0)
        return ldexp(1.0, -149);
    e = ilogb(r);
    return ldexp(1.0, (e < -126 ? -126 : e) - 23);
}

static long double ulp_f64(long double r)
{
    int e;
    if (r == 0.0L)
        return ldexpl(1.0L, -1074);
    e = ilogbl(r);
    return ldexpl(1.0L, (e < -1022 ? -1022 : e) - 52);
}

static void note(st_acc *a, double err, uint64_t at)
{
    if (err > a->max_ulp || a->count == 0) {
        a->max_ulp = err;
        a->at = at;
    }
    a->count++;
}

static double err32(float got, double ref)
{
    return fabs((double)got - ref) / ulp_f32(ref);
}

static double err64(double got, long double ref)
{
    return (double)(fabsl((long double)got - ref) / ulp_f64(ref));
}

/* sin and cos of the angle whose octant is o and whose reduced argument is h (in [0, 1]),
 * with the octant's swap and signs (as teanoise_core.h, exactly). */
static void ref_sincos(unsigned o, long double h, long double *c, long double *s)
{
    long double sh = sinl(PI4L * h), ch = cosl(PI4L * h);
    int swap = ((o + 1u) & 2u) != 0;
    *c = swap ? sh : ch;
    *s = swap ? ch : sh;
    if ((o + 2u) & 4u)
        *c = -*c;
    if (o & 4u)
        *s = -*s;
}

/* Two sample words for input i. */
static tn_core_pair sample(const st_acc_opts *o, uint64_t i)
{
    tn_core_key fixed = tn_core_key_make(TN_CORE_FIXED_K0, TN_CORE_FIXED_K1, TN_CORE_FIXED_K2,
                                         TN_CORE_FIXED_K3);
    return tn_core_block(i, tn_core_generate_key(fixed, 0x5EEDu, o->seed), 8u);
}

static float f32_of(uint32_t u)
{
    return tn_core_f32_of(u);
}

/* Input i of f: returns the error and its input's bits in *at. count is the set's size. */
static double one(st_acc_fn f, const st_acc_opts *o, uint64_t i, uint64_t *at)
{
    switch (f) {
    case ST_ACC_LOG_F32: {
        uint32_t lo = o->used_range ? 0x2F000000u : 0x00800000u;   /* 2^-33 or 2^-126 */
        uint32_t hi = o->used_range ? 0x3F800001u : 0x7F800000u;   /* to 1 or FLT_MAX */
        uint32_t b = o->exhaustive ? lo + (uint32_t)i : lo + sample(o, i).x % (hi - lo);
        float x = f32_of(b);
        *at = b;
        return err32(tn_core_log_f32(x), log((double)x));
    }
    case ST_ACC_SQRT_F32: {
        /* 0 and every positive normal float */
        uint32_t b = o->exhaustive ? (i == 0 ? 0u : 0x00800000u + (uint32_t)(i - 1))
                                   : (i == 0 ? 0u : 0x00800000u + sample(o, i).x % 0x7F000000u);
        float a = f32_of(b);
        *at = b;
        return err32(tn_core_sqrt_f32(a), sqrt((double)a));
    }
    case ST_ACC_SIN_F32:
    case ST_ACC_COS_F32: {
        uint32_t k = o->exhaustive ? (uint32_t)i : sample(o, i).x >> 5, w = k << 5;
        unsigned oc = k >> 24;
        uint32_t g = k & 0xFFFFFFu;
        long double c, s;
        tn_core_f32x2 r = tn_core_sincos_turn_f32(w);
        ref_sincos(oc, (long double)((oc & 1u) ? 0x1000000u - g : g) / 16777216.0L, &c, &s);
        *at = w;
        return f == ST_ACC_SIN_F32 ? err32(r.y, (double)s) : err32(r.x, (double)c);
    }
    case ST_ACC_NORMAL_F32: {
        tn_core_pair p = i < 4 ? tn_core_block(0, tn_core_key_make(0, 0, 0, 0), 1u) : sample(o, i);
        uint32_t k;
        unsigned oc;
        long double c, s, r;
        tn_core_f32x2 z;
        double e0, e1;
        if (i < 4) { /* the ends: the smallest and largest u, octant edges */
            p.x = i & 1 ? 0xFFFFFFFFu : 0u;
            p.y = i & 2 ? 0xFFFFFFFFu : 0x20000000u;
        }
        z = tn_core_normal_f32(p.x, p.y, 0.0f, 1.0f);
        k = p.y >> 5;
        oc = k >> 24;
        ref_sincos(oc, (long double)((oc & 1u) ? 0x1000000u - (k & 0xFFFFFFu) : (k & 0xFFFFFFu)) /
                           16777216.0L,
                   &c, &s);
        r = sqrtl(-2.0L * logl((long double)tn_core_open01_f32(p.x)));
        e0 = err32(z.x, (double)(r * c));
        e1 = err32(z.y, (double)(r * s));
        *at = ((uint64_t)p.y << 32) | p.x;
        return e0 > e1 ? e0 : e1;
    }
    case ST_ACC_LOG_F64: {
        tn_core_pair p = sample(o, i);
        uint64_t m = ((uint64_t)(p.y & 0xFFFFFu) << 32) | p.x, b;
        /* exponents 2^-65 .. 2^0 or every normal one, mantissas at random; 1 itself too */
        unsigned e = o->used_range ? 1023u - 65u + (p.y >> 20) % 65u : 1u + (p.y >> 20) % 2046u;
        double x;
        b = ((uint64_t)e << 52) | m;
        if (i == 0)
            b = (uint64_t)1023u << 52;
        x = tn_core_f64_of(b);
        *at = b;
        return err64(tn_core_log_f64(x), logl((long double)x));
    }
    case ST_ACC_SQRT_F64: {
        tn_core_pair p = sample(o, i);
        uint64_t b = ((uint64_t)(1u + (p.y >> 20) % 2046u) << 52) |
                     ((uint64_t)(p.y & 0xFFFFFu) << 32) | p.x;
        double a;
        if (i == 0)
            b = 0;
        a = tn_core_f64_of(b);
        *at = b;
        return err64(tn_core_sqrt_f64(a), sqrtl((long double)a));
    }
    case ST_ACC_SIN_F64:
    case ST_ACC_COS_F64: {
        tn_core_pair p = sample(o, i);
        unsigned oc = p.y >> 29;
        uint64_t g = ((uint64_t)(p.y & 0x1FFFFFFFu) << 24) | (p.x >> 8);
        long double c, s;
        tn_core_f64x2 r = tn_core_sincos_turn_f64(p.x, p.y);
        ref_sincos(oc, ldexpl((long double)((oc & 1u) ? ((uint64_t)1 << 53) - g : g), -53), &c, &s);
        *at = ((uint64_t)p.y << 32) | p.x;
        return f == ST_ACC_SIN_F64 ? err64(r.y, s) : err64(r.x, c);
    }
    case ST_ACC_NORMAL_F64: {
        tn_core_pair a = sample(o, 2 * i), b = sample(o, 2 * i + 1);
        unsigned oc;
        uint64_t g;
        long double c, s, r;
        tn_core_f64x2 z;
        double e0, e1;
        if (i < 2) {
            a.x = a.y = i ? 0xFFFFFFFFu : 0u;
        }
        z = tn_core_normal_f64(a.x, a.y, b.x, b.y, 0.0, 1.0);
        oc = b.y >> 29;
        g = ((uint64_t)(b.y & 0x1FFFFFFFu) << 24) | (b.x >> 8);
        ref_sincos(oc, ldexpl((long double)((oc & 1u) ? ((uint64_t)1 << 53) - g : g), -53), &c, &s);
        r = sqrtl(-2.0L * logl((long double)tn_core_open01_f64(a.x, a.y)));
        e0 = err64(z.x, r * c);
        e1 = err64(z.y, r * s);
        *at = ((uint64_t)a.y << 32) | a.x;
        return e0 > e1 ? e0 : e1;
    }
    case ST_ACC_COUNT: break;
    }
    *at = 0;
    return 0.0;
}

/* The size of f's input set. */
static uint64_t set_size(st_acc_fn f, const st_acc_opts *o)
{
    int dbl = f >= ST_ACC_LOG_F64 || f == ST_ACC_NORMAL_F32;
    if (!o->exhaustive || dbl)
        return o->samples;
    switch (f) {
    case ST_ACC_LOG_F32:
        return o->used_range ? 0x3F800001u - 0x2F000000u : 0x7F800000u - 0x00800000u;
    case ST_ACC_SQRT_F32: return 1u + (0x7F800000u - 0x00800000u);
    default: return (uint64_t)1 << 27;
    }
}

typedef struct part {
    st_acc_fn f;
    const st_acc_opts *o;
    uint64_t from, to;
    st_acc acc;
} part;

static void *run_part(void *arg)
{
    part *p = arg;
    uint64_t i, at;
    for (i = p->from; i < p->to; i++) {
        double e = one(p->f, p->o, i, &at);
        note(&p->acc, e, at);
    }
    return NULL;
}

void st_acc_run(st_acc_fn f, const st_acc_opts *o, st_acc *out)
{
    part parts[64];
    pthread_t tid[64];
    int started[64] = {0};
    unsigned t, n = o->threads ? o->threads : tn_default_threads();
    uint64_t total = set_size(f, o);
    if (n > 64)
        n = 64;
    for (t = 0; t < n; t++) {
        parts[t].f = f;
        parts[t].o = o;
        parts[t].from = total / n * t;
        parts[t].to = t + 1 == n ? total : total / n * (t + 1);
        parts[t].acc.max_ulp = 0.0;
        parts[t].acc.at = 0;
        parts[t].acc.count = 0;
    }
    for (t = 1; t < n; t++)
        started[t] = pthread_create(&tid[t], NULL, run_part, &parts[t]) == 0;
    run_part(&parts[0]);
    *out = parts[0].acc;
    for (t = 1; t < n; t++) {
        /* A part whose thread did not start runs here. */
        if (started[t])
            pthread_join(tid[t], NULL);
        else
            run_part(&parts[t]);
        if (parts[t].acc.max_ulp > out->max_ulp) {
            out->max_ulp = parts[t].acc.max_ulp;
            out->at = parts[t].acc.at;
        }
        out->count += parts[t].acc.count;
    }
}
