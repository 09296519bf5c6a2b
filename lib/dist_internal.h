/* dist_internal.h - a distribution request reduced to what every backend computes: which
 * transform of teanoise_core.h, its host-computed constants, and how values map to blocks. */
#ifndef TN_DIST_INTERNAL_H
#define TN_DIST_INTERNAL_H

#include "internal.h"

/* The transforms. A unit is what one call of the transform makes: 1 or 2 values from 1 or 2
 * consecutive blocks (tn__dist_vpu, tn__dist_bpu). */
typedef enum tn__dist_op {
    TN__D_UNIFORM_F32 = 0, /* a word a value: 2 values a block */
    TN__D_NORMAL_F32 = 1,  /* a block a pair */
    TN__D_EXP_F32 = 2,     /* a word a value */
    TN__D_INT32_W = 3,     /* int32 out, a word a value (range < 2^32) */
    TN__D_INT64_W = 4,     /* int64 out, a word a value (range < 2^32) */
    TN__D_UNIFORM_F64 = 5, /* a block a value */
    TN__D_EXP_F64 = 6,     /* a block a value */
    TN__D_INT64_B = 7,     /* int64 out, a block a value (range >= 2^32) */
    TN__D_NORMAL_F64 = 8   /* two blocks a pair */
} tn__dist_op;

typedef struct tn__dist {
    tn__dist_op op;
    /* f32 ops: uniform (lo, scale, top), normal (mean, sd), exponential (1/rate); f64 alike. */
    float f[3];
    double d[3];
    int64_t lo;     /* integers: the lowest value */
    uint64_t range; /* integers: high - low, >= 1 */
} tn__dist;

/* Values per unit (1 or 2) and blocks per unit (1 or 2). */
static inline unsigned tn__dist_vpu(const tn__dist *d)
{
    return d->op <= TN__D_INT64_W || d->op == TN__D_NORMAL_F64 ? 2u : 1u;
}

static inline unsigned tn__dist_bpu(const tn__dist *d)
{
    return d->op == TN__D_NORMAL_F64 ? 2u : 1u;
}

/* Bytes per value. */
static inline size_t tn__dist_size(const tn__dist *d)
{
    return d->op <= TN__D_INT32_W ? 4u : 8u;
}

/* int64 from its two's complement bits, without implementation-defined conversions. */
static inline int64_t tn__i64_of(uint64_t u)
{
    return u <= (uint64_t)INT64_MAX ? (int64_t)u : -(int64_t)(UINT64_MAX - u) - 1;
}

/* Check a public descriptor and reduce it (the host constants: 1 / rate, high - low, the
 * largest value below high). TN_ERR_INVALID_ARGUMENT for NULL, an unknown kind or type, or
 * parameters out of their documented ranges. */
tn_status tn__dist_make(const tn_dist *d, tn__dist *out);

/* The request checks of tn_fill_dist in order, with its statuses: stream, distribution, range
 * (offset + n beyond 2^64 values), output (NULL or misaligned when n > 0). Shared by every
 * backend. */
tn_status tn__dist_request_check(const tn_stream *s, const tn_dist *d, uint64_t offset,
                                 const void *out, size_t n, tn__dist *dd);

/* Unit u's values (tn__dist_vpu of them) into out, from the blocks counter + u * bpu on: the
 * scalar reference, straight from teanoise_core.h. */
void tn__dist_unit(const tn__dist *d, tn_core_key k, unsigned rounds, uint64_t counter,
                   uint64_t u, void *out);

#endif
