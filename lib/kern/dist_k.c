/* dist_k.c - the distributions' kernel: a tile of blocks from this variant's stream kernel into
 * a buffer that stays in L1, then loops of teanoise_core.h's scalar transform over it (for the
 * double log, sqrt, sin and cos, one loop per step of the header's function).
 *
 * The loops are plain C over the header's own functions, so every lane computes what the scalar
 * reference does, operation for operation; the compiler vectorises them for the variant's
 * -march (the header's transforms are branch-free: selects, no calls, no division). Checked with
 * -fopt-info-vec and by the benchmarks (docs/BENCHMARKS.md). */
#include "dist_internal.h"
#include "simd.h"

/* Blocks per tile: 4 KiB of words, at most 4 KiB of values. */
#define TILE 512

unsigned TN_V(tn__stream_step_blocks)(void);
void TN_V(tn__stream_steps)(uint32_t *out, uint32_t lo, uint32_t hi, size_t steps,
                            tn_core_key k, unsigned rounds, int nt);

/* nb blocks from counter c into w: the stream kernel in whole steps that keep the counter's low
 * word from wrapping inside a step, the blocks up to such a wrap and the rest one by one. */
static void gen(uint32_t *w, uint64_t c, size_t nb, tn_core_key k, unsigned rounds)
{
    const size_t sb = TN_V(tn__stream_step_blocks)();
    size_t i = 0;
    while (nb - i >= sb) {
        uint64_t cc = c + i;
        uint32_t lo = (uint32_t)cc;
        uint64_t room = ((uint64_t)UINT32_MAX - lo + 1) / sb;
        size_t steps = (nb - i) / sb;
        if (room == 0) {
            size_t head = (size_t)((uint64_t)UINT32_MAX - lo + 1), q;
            for (q = 0; q < head; q++) {
                tn_core_pair p = tn_core_block(cc + q, k, rounds);
                w[2 * (i + q)] = p.x;
                w[2 * (i + q) + 1] = p.y;
            }
            i += head;
            continue;
        }
        if (steps > room)
            steps = (size_t)room;
        TN_V(tn__stream_steps)(w + 2 * i, lo, (uint32_t)(cc >> 32), steps, k, rounds, 0);
        i += steps * sb;
    }
    for (; i < nb; i++) {
        tn_core_pair p = tn_core_block(c + i, k, rounds);
        w[2 * i] = p.x;
        w[2 * i + 1] = p.y;
    }
}

/* ---- the transforms over a tile (n values, or np pairs) ------------------------------------ */

static void uniform_f32(float *restrict o, const uint32_t *restrict w, size_t n, float lo,
                        float scale, float top)
{
    size_t i;
    for (i = 0; i < n; i++)
        o[i] = tn_core_uniform_f32(w[i], lo, scale, top);
}

/* The normals in three passes over the tile (the radii, the angles, the products): a short
 * loop body lets the processor overlap the long dependency chains of log and sqrt of several
 * iterations, which one pass over the whole transform would serialise. The values are the
 * header's tn_core_normal_f32, step for step. */
static void normal_f32(float *restrict o, const uint32_t *restrict w, size_t np, float mean,
                       float sd)
{
    float r[TILE];
    size_t i;
    for (i = 0; i < np; i++)
        r[i] = tn_core_neglog01_f32(w[2 * i]) * 2.0f;
    for (i = 0; i < np; i++)
        r[i] = tn_core_sqrt_f32(r[i]);
    for (i = 0; i < np; i++) {
        tn_core_f32x2 z = tn_core_polar_f32(r[i], tn_core_sincos_turn_f32(w[2 * i + 1]), mean, sd);
        o[2 * i] = z.x;
        o[2 * i + 1] = z.y;
    }
}

static void exp_f32(float *restrict o, const uint32_t *restrict w, size_t n, float inv)
{
    size_t i;
    for (i = 0; i < n; i++)
        o[i] = tn_core_exponential_f32(w[i], inv);
}

/* Integers are stored as their two's complement bits (int32_t and int64_t have no other
 * representation), so lo + offset needs no signed arithmetic. */
static void int32_w(uint32_t *restrict o, const uint32_t *restrict w, size_t n, uint32_t lo,
                    uint32_t range)
{
    size_t i;
    for (i = 0; i < n; i++)
        o[i] = lo + tn_core_below_u32(w[i], range);
}

static void int64_w(uint64_t *restrict o, const uint32_t *restrict w, size_t n, uint64_t lo,
                    uint32_t range)
{
    size_t i;
    for (i = 0; i < n; i++)
        o[i] = lo + tn_core_below_u32(w[i], range);
}

static void int64_b(uint64_t *restrict o, const uint32_t *restrict w, size_t n, uint64_t lo,
                    uint64_t range)
{
    size_t i;
    for (i = 0; i < n; i++)
        o[i] = lo + tn_core_below_u64(w[2 * i], w[2 * i + 1], range);
}

/* Block j of the tile as the 64-bit number (y << 32) | x: on little-endian hosts the bytes of
 * its two words as they lie, one 64-bit load (the vectoriser then needs no 32-bit shuffles). */
static inline uint64_t block(const uint32_t *w, size_t j)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uint64_t b;
    memcpy(&b, w + 2 * j, sizeof b);
    return b;
#else
    return (uint64_t)w[2 * j + 1] << 32 | w[2 * j];
#endif
}

static void uniform_f64(double *restrict o, const uint32_t *restrict w, size_t n, double lo,
                        double scale, double top)
{
    size_t i;
    for (i = 0; i < n; i++)
        o[i] = tn_core_uniform_f64_b(block(w, i), lo, scale, top);
}

/* l[i] = tn_core_neglog01_f64 of block step * i, i < n, in the three steps of tn_core_log_f64,
 * one pass each (k and t kept in k[], t[]). */
static inline void neglog01_f64(double *restrict l, double *restrict k, double *restrict t,
                                const uint32_t *restrict w, size_t n, size_t step)
{
    size_t i;
    for (i = 0; i < n; i++) {
        tn_core_f64x2 kt = tn_core_log_reduce_f64(tn_core_open01_f64_b(block(w, step * i)));
        k[i] = kt.x;
        t[i] = kt.y;
    }
    for (i = 0; i < n; i++)
        l[i] = tn_core_log_series_f64(t[i]);
    for (i = 0; i < n; i++)
        l[i] = 0.0 - tn_core_log_join_f64(k[i], t[i], l[i]);
}

static void exp_f64(double *restrict o, const uint32_t *restrict w, size_t n, double inv)
{
    double k[TILE], t[TILE];
    size_t i;
    neglog01_f64(o, k, t, w, n, 1);
    for (i = 0; i < n; i++)
        o[i] = o[i] * inv;
}

/* tn_core_normal_f64 in passes with short dependency chains, the header's steps of its log,
 * sqrt, sin and cos: the processor overlaps many iterations of each. */
static void normal_f64(double *restrict o, const uint32_t *restrict w, size_t np, double mean,
                       double sd)
{
    double r[TILE / 2], k[TILE / 2], t[TILE / 2], u[TILE / 2];
    size_t i;
    neglog01_f64(r, k, t, w, np, 2);
    for (i = 0; i < np; i++) {
        r[i] = r[i] * 2.0;
        k[i] = tn_core_sqrt_seed_f64(r[i]);
    }
    for (i = 0; i < np; i++)
        r[i] = tn_core_sqrt_finish_f64(r[i], k[i]);
    for (i = 0; i < np; i++)
        t[i] = tn_core_turn_fold_f64_b(block(w, 2 * i + 1));
    for (i = 0; i < np; i++) {
        tn_core_f64x2 sc = tn_core_sincos_fold_f64(t[i]);
        k[i] = sc.x;
        u[i] = sc.y;
    }
    for (i = 0; i < np; i++) {
        tn_core_f64x2 sc, z;
        sc.x = k[i];
        sc.y = u[i];
        z = tn_core_polar_f64(r[i], tn_core_sincos_place_f64_b(block(w, 2 * i + 1), sc), mean, sd);
        o[2 * i] = z.x;
        o[2 * i + 1] = z.y;
    }
}

/* nu units of d from the words of their blocks. */
static void transform(const tn__dist *d, void *out, const uint32_t *w, size_t nu)
{
    switch (d->op) {
    case TN__D_UNIFORM_F32: uniform_f32(out, w, 2 * nu, d->f[0], d->f[1], d->f[2]); break;
    case TN__D_NORMAL_F32: normal_f32(out, w, nu, d->f[0], d->f[1]); break;
    case TN__D_EXP_F32: exp_f32(out, w, 2 * nu, d->f[0]); break;
    case TN__D_INT32_W: int32_w(out, w, 2 * nu, (uint32_t)d->lo, (uint32_t)d->range); break;
    case TN__D_INT64_W: int64_w(out, w, 2 * nu, (uint64_t)d->lo, (uint32_t)d->range); break;
    case TN__D_UNIFORM_F64: uniform_f64(out, w, nu, d->d[0], d->d[1], d->d[2]); break;
    case TN__D_EXP_F64: exp_f64(out, w, nu, d->d[0]); break;
    case TN__D_INT64_B: int64_b(out, w, nu, (uint64_t)d->lo, d->range); break;
    case TN__D_NORMAL_F64: normal_f64(out, w, nu, d->d[0], d->d[1]); break;
    }
}

void TN_V(tn__dist_units)(const struct tn__dist *d, void *out, uint64_t b, size_t nunits,
                          tn_core_key k, unsigned rounds)
{
    uint32_t w[2 * TILE];
    const size_t bpu = tn__dist_bpu(d), step = tn__dist_vpu(d) * tn__dist_size(d);
    unsigned char *o = out;
    while (nunits > 0) {
        size_t nu = nunits < TILE / bpu ? nunits : TILE / bpu;
        gen(w, b, nu * bpu, k, rounds);
        transform(d, o, w, nu);
        o += nu * step;
        b += nu * bpu;
        nunits -= nu;
    }
}
