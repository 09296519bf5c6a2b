/* dist.c - distributions over a stream (tn_fill_dist and its typed forms): the request checks,
 * the host constants, and the fill on all cores through the active vector variant's kernel
 * (lib/kern/dist_k.c), with teanoise_core.h's scalar transforms as the reference and for the
 * partial units at a range's ends. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "dist_internal.h"
#include "isa.h"

/* Each thread task covers this many values: big enough to amortise, small enough to balance. */
#define TN_DIST_TASK ((size_t)1 << 16)

tn_dist tn_dist_make(tn_dist_kind kind, tn_dist_type type, double p0, double p1)
{
    tn_dist d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.type = type;
    d.p0 = p0;
    d.p1 = p1;
    return d;
}

tn_dist tn_dist_make_integer(tn_dist_type type, int64_t low, int64_t high)
{
    tn_dist d = tn_dist_make(TN_DIST_INTEGER, type, 0.0, 0.0);
    d.low = low;
    d.high = high;
    return d;
}

size_t tn_dist_type_size(tn_dist_type type)
{
    switch (type) {
    case TN_TYPE_F32:
    case TN_TYPE_I32: return 4;
    case TN_TYPE_F64:
    case TN_TYPE_I64: return 8;
    }
    return 0;
}

/* One definition of the per-precision helpers, instantiated for float and double below. The
 * checks and constants are computed in the output's own precision, so a width or a rate that
 * overflows that precision is refused.
 *
 * below: the largest value below a finite h, by its bits (the value after -0 is the negative
 * smallest subnormal). make: the reduced form of a real distribution with parameters a, b. */
#define TN__DIST_REAL(T, U, SFX, FIELD, OP_UNIFORM, OP_NORMAL, OP_EXP)                        \
    static T below_##SFX(T h)                                                                \
    {                                                                                        \
        U bits;                                                                              \
        memcpy(&bits, &h, sizeof bits);                                                      \
        if (h > (T)0)                                                                        \
            bits--;                                                                          \
        else if (h < (T)0)                                                                   \
            bits++;                                                                          \
        else                                                                                 \
            bits = ((U)1 << (sizeof(U) * 8 - 1)) | 1u;                                       \
        memcpy(&h, &bits, sizeof h);                                                         \
        return h;                                                                            \
    }                                                                                        \
                                                                                             \
    static tn_status make_##SFX(tn_dist_kind kind, T a, T b, tn__dist *o)                    \
    {                                                                                        \
        switch (kind) {                                                                      \
        case TN_DIST_UNIFORM:                                                                \
            /* low < high (false for NaN), and a finite width */                             \
            if (!(a < b) || !isfinite(a) || !isfinite(b) || !isfinite(b - a))                \
                return TN_ERR_INVALID_ARGUMENT;                                              \
            o->op = OP_UNIFORM;                                                              \
            o->FIELD[0] = a;                                                                 \
            o->FIELD[1] = b - a;                                                             \
            o->FIELD[2] = below_##SFX(b);                                                    \
            return TN_OK;                                                                    \
        case TN_DIST_NORMAL:                                                                 \
            if (!isfinite(a) || !(b > (T)0) || !isfinite(b))                                 \
                return TN_ERR_INVALID_ARGUMENT;                                              \
            o->op = OP_NORMAL;                                                               \
            o->FIELD[0] = a;                                                                 \
            o->FIELD[1] = b;                                                                 \
            return TN_OK;                                                                    \
        case TN_DIST_EXPONENTIAL:                                                            \
            if (!(a > (T)0) || !isfinite(a) || !isfinite((T)1 / a))                          \
                return TN_ERR_INVALID_ARGUMENT;                                              \
            o->op = OP_EXP;                                                                  \
            o->FIELD[0] = (T)1 / a;                                                          \
            return TN_OK;                                                                    \
        case TN_DIST_INTEGER: break;                                                         \
        }                                                                                    \
        return TN_ERR_INVALID_ARGUMENT;                                                      \
    }

TN__DIST_REAL(float, uint32_t, f32, f, TN__D_UNIFORM_F32, TN__D_NORMAL_F32, TN__D_EXP_F32)
TN__DIST_REAL(double, uint64_t, f64, d, TN__D_UNIFORM_F64, TN__D_NORMAL_F64, TN__D_EXP_F64)
#undef TN__DIST_REAL

/* A double parameter as a float, or a failure when it does not fit (NaN passes through, to be
 * refused by make_f32's checks). */
static int to_f32(double v, float *out)
{
    if (v > FLT_MAX || v < -FLT_MAX)
        return 0;
    *out = (float)v;
    return 1;
}

tn_status tn__dist_make(const tn_dist *d, tn__dist *o)
{
    if (!d)
        return TN_ERR_INVALID_ARGUMENT;
    memset(o, 0, sizeof *o);
    if (d->kind == TN_DIST_INTEGER) {
        if (d->type != TN_TYPE_I32 && d->type != TN_TYPE_I64)
            return TN_ERR_INVALID_ARGUMENT;
        if (!(d->low < d->high))
            return TN_ERR_INVALID_ARGUMENT;
        if (d->type == TN_TYPE_I32 && (d->low < INT32_MIN || d->high > INT32_MAX))
            return TN_ERR_INVALID_ARGUMENT;
        o->lo = d->low;
        o->range = (uint64_t)d->high - (uint64_t)d->low; /* modulo 2^64: exact, high > low */
        if (d->type == TN_TYPE_I32)
            o->op = TN__D_INT32_W;
        else
            o->op = o->range <= UINT32_MAX ? TN__D_INT64_W : TN__D_INT64_B;
        return TN_OK;
    }
    if (d->kind != TN_DIST_UNIFORM && d->kind != TN_DIST_NORMAL && d->kind != TN_DIST_EXPONENTIAL)
        return TN_ERR_INVALID_ARGUMENT;
    if (d->type == TN_TYPE_F32) {
        float a, b;
        if (!to_f32(d->p0, &a) || !to_f32(d->p1, &b))
            return TN_ERR_INVALID_ARGUMENT;
        return make_f32(d->kind, a, b, o);
    }
    if (d->type == TN_TYPE_F64)
        return make_f64(d->kind, d->p0, d->p1, o);
    return TN_ERR_INVALID_ARGUMENT;
}

tn_status tn_dist_check(const tn_dist *d)
{
    tn__dist dd;
    return tn__dist_make(d, &dd);
}

tn_status tn__dist_request_check(const tn_stream *s, const tn_dist *d, uint64_t offset,
                                 const void *out, size_t n, tn__dist *dd)
{
    if (!s)
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(s->rounds))
        return TN_ERR_ROUNDS;
    TN_TRY(tn__dist_make(d, dd));
    if (!tn__range_fits(offset, n, tn__dist_size(dd)))
        return TN_ERR_OVERFLOW;
    if (n > 0 && (!out || (uintptr_t)out % tn__dist_size(dd) != 0))
        return TN_ERR_INVALID_ARGUMENT;
    return TN_OK;
}

void tn__dist_unit(const tn__dist *d, tn_core_key k, unsigned rounds, uint64_t counter,
                   uint64_t u, void *out)
{
    uint64_t b = counter + u * tn__dist_bpu(d); /* modulo 2^64 */
    tn_core_pair p = tn_core_block(b, k, rounds);
    switch (d->op) {
    case TN__D_UNIFORM_F32:
        ((float *)out)[0] = tn_core_uniform_f32(p.x, d->f[0], d->f[1], d->f[2]);
        ((float *)out)[1] = tn_core_uniform_f32(p.y, d->f[0], d->f[1], d->f[2]);
        break;
    case TN__D_NORMAL_F32: {
        tn_core_f32x2 z = tn_core_normal_f32(p.x, p.y, d->f[0], d->f[1]);
        ((float *)out)[0] = z.x;
        ((float *)out)[1] = z.y;
        break;
    }
    case TN__D_EXP_F32:
        ((float *)out)[0] = tn_core_exponential_f32(p.x, d->f[0]);
        ((float *)out)[1] = tn_core_exponential_f32(p.y, d->f[0]);
        break;
    case TN__D_INT32_W:
        ((int32_t *)out)[0] = (int32_t)(d->lo + tn_core_below_u32(p.x, (tn_u32)d->range));
        ((int32_t *)out)[1] = (int32_t)(d->lo + tn_core_below_u32(p.y, (tn_u32)d->range));
        break;
    case TN__D_INT64_W:
        ((int64_t *)out)[0] = d->lo + tn_core_below_u32(p.x, (tn_u32)d->range);
        ((int64_t *)out)[1] = d->lo + tn_core_below_u32(p.y, (tn_u32)d->range);
        break;
    case TN__D_UNIFORM_F64:
        ((double *)out)[0] = tn_core_uniform_f64(p.x, p.y, d->d[0], d->d[1], d->d[2]);
        break;
    case TN__D_EXP_F64: ((double *)out)[0] = tn_core_exponential_f64(p.x, p.y, d->d[0]); break;
    case TN__D_INT64_B:
        ((int64_t *)out)[0] =
            tn__i64_of((uint64_t)d->lo + tn_core_below_u64(p.x, p.y, d->range));
        break;
    case TN__D_NORMAL_F64: {
        tn_core_pair q = tn_core_block(b + 1, k, rounds);
        tn_core_f64x2 z = tn_core_normal_f64(p.x, p.y, q.x, q.y, d->d[0], d->d[1]);
        ((double *)out)[0] = z.x;
        ((double *)out)[1] = z.y;
        break;
    }
    }
}

typedef struct dist_job {
    tn__dist d;
    tn_core_key key;
    unsigned rounds;
    uint64_t counter, offset;
    unsigned char *out;
    size_t n, size;
    const tn__kern *kv;
} dist_job;

/* Values [first, first + n) of the request into out: a partial unit at either end through a
 * unit buffer, the whole units in between by the variant's kernel (or the scalar reference). */
static void dist_range(const dist_job *j, uint64_t first, unsigned char *out, size_t n)
{
    const unsigned vpu = tn__dist_vpu(&j->d);
    unsigned char unit[16];
    uint64_t u = first / vpu;
    size_t skip = (size_t)(first % vpu), whole, i;
    if (n == 0)
        return;
    if (skip) {
        size_t take = vpu - skip < n ? vpu - skip : n;
        tn__dist_unit(&j->d, j->key, j->rounds, j->counter, u, unit);
        memcpy(out, unit + skip * j->size, take * j->size);
        out += take * j->size;
        n -= take;
        u++;
    }
    whole = n / vpu;
    if (whole > 0) {
        if (j->kv && j->kv->dist_units) {
            j->kv->dist_units(&j->d, out, j->counter + u * tn__dist_bpu(&j->d), whole, j->key,
                              j->rounds);
        } else {
            for (i = 0; i < whole; i++)
                tn__dist_unit(&j->d, j->key, j->rounds, j->counter, u + i,
                              out + i * vpu * j->size);
        }
        out += whole * vpu * j->size;
        u += whole;
        n -= whole * vpu;
    }
    if (n > 0) {
        tn__dist_unit(&j->d, j->key, j->rounds, j->counter, u, unit);
        memcpy(out, unit, n * j->size);
    }
}

static void dist_task(void *ctx, size_t task)
{
    const dist_job *j = ctx;
    size_t begin = task * TN_DIST_TASK;
    size_t len = j->n - begin < TN_DIST_TASK ? j->n - begin : TN_DIST_TASK;
    dist_range(j, j->offset + begin, j->out + begin * j->size, len);
}

tn_status tn_fill_dist(const tn_stream *s, const tn_dist *d, uint64_t offset, void *out,
                       size_t n, unsigned threads)
{
    dist_job j;
    TN_TRY(tn__dist_request_check(s, d, offset, out, n, &j.d));
    if (n == 0)
        return TN_OK;
    j.key = tn__ckey(&s->key);
    j.rounds = s->rounds;
    j.counter = s->counter;
    j.offset = offset;
    j.out = out;
    j.n = n;
    j.size = tn__dist_size(&j.d);
    j.kv = tn__kern_active();
    tn__parallel(threads, (n + TN_DIST_TASK - 1) / TN_DIST_TASK, dist_task, &j);
    return TN_OK;
}

/* ---- typed forms ------------------------------------------------------------------------- */

static tn_status fill_real(const tn_stream *s, tn_dist_kind kind, tn_dist_type type, double p0,
                           double p1, uint64_t offset, void *out, size_t n, unsigned threads)
{
    tn_dist d = tn_dist_make(kind, type, p0, p1);
    return tn_fill_dist(s, &d, offset, out, n, threads);
}

static tn_status fill_int(const tn_stream *s, tn_dist_type type, int64_t low, int64_t high,
                          uint64_t offset, void *out, size_t n, unsigned threads)
{
    tn_dist d = tn_dist_make_integer(type, low, high);
    return tn_fill_dist(s, &d, offset, out, n, threads);
}

tn_status tn_fill_uniform_f32(const tn_stream *s, uint64_t offset, float *out, size_t n,
                              float low, float high, unsigned threads)
{
    return fill_real(s, TN_DIST_UNIFORM, TN_TYPE_F32, low, high, offset, out, n, threads);
}

tn_status tn_fill_uniform_f64(const tn_stream *s, uint64_t offset, double *out, size_t n,
                              double low, double high, unsigned threads)
{
    return fill_real(s, TN_DIST_UNIFORM, TN_TYPE_F64, low, high, offset, out, n, threads);
}

tn_status tn_fill_normal_f32(const tn_stream *s, uint64_t offset, float *out, size_t n,
                             float mean, float sd, unsigned threads)
{
    return fill_real(s, TN_DIST_NORMAL, TN_TYPE_F32, mean, sd, offset, out, n, threads);
}

tn_status tn_fill_normal_f64(const tn_stream *s, uint64_t offset, double *out, size_t n,
                             double mean, double sd, unsigned threads)
{
    return fill_real(s, TN_DIST_NORMAL, TN_TYPE_F64, mean, sd, offset, out, n, threads);
}

tn_status tn_fill_exponential_f32(const tn_stream *s, uint64_t offset, float *out, size_t n,
                                  float lambda, unsigned threads)
{
    return fill_real(s, TN_DIST_EXPONENTIAL, TN_TYPE_F32, lambda, 0.0, offset, out, n, threads);
}

tn_status tn_fill_exponential_f64(const tn_stream *s, uint64_t offset, double *out, size_t n,
                                  double lambda, unsigned threads)
{
    return fill_real(s, TN_DIST_EXPONENTIAL, TN_TYPE_F64, lambda, 0.0, offset, out, n, threads);
}

tn_status tn_fill_integers_i32(const tn_stream *s, uint64_t offset, int32_t *out, size_t n,
                               int32_t low, int32_t high, unsigned threads)
{
    return fill_int(s, TN_TYPE_I32, low, high, offset, out, n, threads);
}

tn_status tn_fill_integers_i64(const tn_stream *s, uint64_t offset, int64_t *out, size_t n,
                               int64_t low, int64_t high, unsigned threads)
{
    return fill_int(s, TN_TYPE_I64, low, high, offset, out, n, threads);
}
