/* noise_fill.c - noise over whole grids: the hot path.
 *
 * The image is cut into tiles of TILE_W x TILE_H samples, dealt to threads. Within a tile each
 * octave hashes every lattice point it touches once: the per-column cell offsets and fades are
 * made once per tile, the corner hashes once per lattice row, and the per-sample work is a few
 * vectorisable multiply-adds. Every value is computed with the same operations, in the same
 * order, as the point functions of tn_core.h, so the batch equals them bit for bit; tiles that
 * do not fit the fast path (irregular grids, exotic wrap-around) use the point functions. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "noise_internal.h"

#define TILE_W 1024
#define TILE_H 32
/* Lattice columns a tile may span before it is cheaper to evaluate samples one by one. */
#define MAX_SPAN (4 * TILE_W + 8)
#define GRAD_PAD 32

#if defined(__GNUC__) && defined(__x86_64__) && !defined(TN_NO_CLONES)
#define TN_NOISE_AVX512 1
#include <immintrin.h>
#endif

typedef struct fill_job {
    tn_noise_kind kind;
    tn_grid g;
    tn_core_key key;
    tn_u32 rounds;
    tn_core_fbm fbm;
    float *out;
    size_t tiles_x, tiles_y;
    tn__prog *prog;
} fill_job;

/* Per-tile scratch: column data for one octave and the lattice-row caches. */
typedef struct scratch {
    float tx[TILE_W], u[TILE_W];
    int32_t slot[TILE_W];
    tn_u32 cellx[MAX_SPAN + 1]; /* wrapped lattice column of each slot */
    tn_u32 h[4][MAX_SPAN + 1];  /* corner hashes of the cached lattice row(s) */
    /* 2D: those hashes as gradients; GRAD_PAD spare entries let the vector code load 32 slots
     * from any valid start (what it loads past the span it never uses). */
    float gx[2][MAX_SPAN + 1 + GRAD_PAD], gy[2][MAX_SPAN + 1 + GRAD_PAD];
    float a00[TILE_W], a10[TILE_W], a01[TILE_W], a11[TILE_W];
    float g00[TILE_W], g10[TILE_W], g01[TILE_W], g11[TILE_W];
} scratch;

static float sample_x(const tn_grid *g, size_t i)
{
    return g->x0 + (float)i * g->dx;
}

static float sample_y(const tn_grid *g, size_t j)
{
    return g->y0 + (float)j * g->dy;
}

/* Point evaluation of one sample, exactly as the public point functions do it. */
static float point(const fill_job *j, float x, float y)
{
    int d3 = j->g.dims == 3;
    switch (j->kind) {
    case TN_NOISE_WHITE:
        return d3 ? tn_core_white3(x, y, j->g.z, j->key, j->rounds, j->fbm.period)
                  : tn_core_white2(x, y, j->key, j->rounds, j->fbm.period);
    case TN_NOISE_GRADIENT:
        return d3 ? tn_core_gradient3(x, y, j->g.z, j->key, j->rounds, j->fbm.period)
                  : tn_core_gradient2(x, y, j->key, j->rounds, j->fbm.period);
    case TN_NOISE_FBM:
        break;
    }
    return tn_core_fbm_eval(x, y, j->g.z, d3 ? 3u : 2u, j->key, j->rounds, j->fbm);
}

static void tile_points(const fill_job *j, size_t i0, size_t i1, size_t r0, size_t r1)
{
    size_t r, i;
    for (r = r0; r < r1; r++) {
        float *o = j->out + r * (size_t)j->g.width;
        float y = sample_y(&j->g, r);
        for (i = i0; i < i1; i++)
            o[i] = point(j, sample_x(&j->g, i), y);
    }
}

/* Column setup for one octave: offsets, fades and lattice slots. Returns the number of slots
 * (distinct lattice columns + 1 for the right neighbours), or 0 if the tile must use points. */
TN_HOT static int columns(scratch *s, const tn_grid *g, size_t i0, size_t n, float freq,
                          tn_u32 period)
{
    tn_u32 cell[TILE_W];
    int32_t dmin = 0, dmax = 0;
    size_t i;
    int span, k;
    if (n == 0)
        return 0;
    for (i = 0; i < n; i++) {
        float x = sample_x(g, i0 + i) * freq;
        float fx = tn_core_floorf(x);
        s->tx[i] = tn_core_frac(x, fx);
        s->u[i] = tn_core_fade(s->tx[i]);
        cell[i] = tn_core_cell(fx);
    }
    for (i = 0; i < n; i++) {
        int32_t d = (int32_t)(cell[i] - cell[0]);
        if (d < dmin)
            dmin = d;
        if (d > dmax)
            dmax = d;
    }
    if ((int64_t)dmax - dmin + 2 > MAX_SPAN)
        return 0;
    span = dmax - dmin + 2;
    for (i = 0; i < n; i++)
        s->slot[i] = (int32_t)(cell[i] - cell[0]) - dmin;
    for (k = 0; k < span; k++)
        s->cellx[k] = tn_core_wrap(cell[0] + (tn_u32)(dmin + k), period);
    /* The point code takes a cell's right neighbour as next(wrap(c)); the slots must agree. */
    for (k = 0; k + 1 < span; k++)
        if (s->cellx[k + 1] != tn_core_next(s->cellx[k], period))
            return 0;
    return span;
}

/* out[q] = tn_core_hash2(cellx[q], y, k, rounds) for every slot, HASH_LANES slots at a time
 * so that the rounds run across vector lanes (the same arithmetic as tn_core_tea). */
#define HASH_LANES 64
TN_HOT static void hash_row(tn_u32 *restrict out, const tn_u32 *restrict cellx, int span,
                            tn_u32 y, tn_core_key k, tn_u32 rounds)
{
    int q0;
    for (q0 = 0; q0 < span; q0 += HASH_LANES) {
        tn_u32 a[HASH_LANES], b[HASH_LANES], sum = 0, r;
        int m = span - q0 < HASH_LANES ? span - q0 : HASH_LANES, q;
        for (q = 0; q < HASH_LANES; q++) {
            a[q] = cellx[q0 + (q < m ? q : 0)];
            b[q] = y;
        }
        for (r = 0; r < rounds; r++) {
            sum += TN_CORE_DELTA;
            for (q = 0; q < HASH_LANES; q++) {
                a[q] += ((b[q] << 4) + k.k0) ^ (b[q] + sum) ^ ((b[q] >> 5) + k.k1);
                b[q] += ((a[q] << 4) + k.k2) ^ (a[q] + sum) ^ ((a[q] >> 5) + k.k3);
            }
        }
        for (q = 0; q < m; q++)
            out[q0 + q] = b[q];
    }
}

/* A row of hashes decoded once per lattice point into 2D gradients. */
TN_HOT static void decode_row2(float *restrict gx, float *restrict gy, const tn_u32 *h, int span)
{
    int q;
    for (q = 0; q < span; q++) {
        gx[q] = tn_core_grad2_x(h[q]);
        gy[q] = tn_core_grad2_y(h[q]);
    }
}

/* How a computed sample lands in the output: stored (gradient), or as fBm's running sum
 * sum += amp * n, where the first octave starts from 0.0f exactly as tn_core_fbm_eval does. */
enum { PUT_STORE = 0, PUT_FIRST = 1, PUT_ADD = 2 };

static inline void put(float *o, float v, float amp, int mode)
{
    if (mode == PUT_STORE)
        *o = v;
    else if (mode == PUT_FIRST)
        *o = 0.0f + amp * v;
    else
        *o += amp * v;
}

/* Corner coefficients of every column from the gradient rows of lattice rows y0 (0) and y1 (1):
 * the x terms of tn_core_dot2 and the y gradients. */
TN_HOT static void coeffs2(size_t n, const int32_t *restrict slot, const float *restrict txs,
                           const float *restrict gx0, const float *restrict gy0,
                           const float *restrict gx1, const float *restrict gy1,
                           float *restrict a00, float *restrict a10, float *restrict a01,
                           float *restrict a11, float *restrict g00, float *restrict g10,
                           float *restrict g01, float *restrict g11)
{
    size_t i;
    for (i = 0; i < n; i++) {
        int32_t q = slot[i];
        float tx = txs[i], sx = tx - 1.0f;
        a00[i] = gx0[q] * tx;
        a10[i] = gx0[q + 1] * sx;
        a01[i] = gx1[q] * tx;
        a11[i] = gx1[q + 1] * sx;
        g00[i] = gy0[q];
        g10[i] = gy0[q + 1];
        g01[i] = gy1[q];
        g11[i] = gy1[q + 1];
    }
}

#ifdef TN_NOISE_AVX512
/* The same two loops for 16 pixels at a time with AVX-512. The 16 pixels' slots (and their right
 * neighbours) usually lie within 32 consecutive entries: two loads and a two-source permute
 * replace sixteen scattered loads. Blocks that spread wider take the scalar path. The
 * arithmetic is the scalar code's, operation for operation (separate multiplies and adds, never
 * fused), so the results are the same bits. */
typedef struct lanes2 {
    __m512 gx00, gx10, gx01, gx11, gy00, gy10, gy01, gy11;
} lanes2;

__attribute__((target("avx512f"))) static int pick2(const int32_t *slot, const float *gx0,
                                                    const float *gy0, const float *gx1,
                                                    const float *gy1, lanes2 *l)
{
    __m512i q = _mm512_loadu_si512((const void *)slot);
    int32_t qmin = _mm512_reduce_min_epi32(q), qmax = _mm512_reduce_max_epi32(q);
    __m512i r0, r1;
    if (qmax + 1 - qmin > 31)
        return 0;
    r0 = _mm512_sub_epi32(q, _mm512_set1_epi32(qmin));
    r1 = _mm512_add_epi32(r0, _mm512_set1_epi32(1));
#define TN_PICK(dst0, dst1, arr)                                                              \
    do {                                                                                      \
        __m512 lo_ = _mm512_loadu_ps(arr + qmin), hi_ = _mm512_loadu_ps(arr + qmin + 16);    \
        dst0 = _mm512_permutex2var_ps(lo_, r0, hi_);                                          \
        dst1 = _mm512_permutex2var_ps(lo_, r1, hi_);                                          \
    } while (0)
    TN_PICK(l->gx00, l->gx10, gx0);
    TN_PICK(l->gy00, l->gy10, gy0);
    TN_PICK(l->gx01, l->gx11, gx1);
    TN_PICK(l->gy01, l->gy11, gy1);
#undef TN_PICK
    return 1;
}

__attribute__((target("avx512f"))) static size_t coeffs2_512(
    size_t n, const int32_t *slot, const float *txs, const float *gx0, const float *gy0,
    const float *gx1, const float *gy1, float *a00, float *a10, float *a01, float *a11,
    float *g00, float *g10, float *g01, float *g11)
{
    const __m512 one = _mm512_set1_ps(1.0f);
    size_t i;
    for (i = 0; i + 16 <= n; i += 16) {
        lanes2 l;
        __m512 tx, sx;
        if (!pick2(slot + i, gx0, gy0, gx1, gy1, &l))
            break;
        tx = _mm512_loadu_ps(txs + i);
        sx = _mm512_sub_ps(tx, one);
        _mm512_storeu_ps(a00 + i, _mm512_mul_ps(l.gx00, tx));
        _mm512_storeu_ps(a10 + i, _mm512_mul_ps(l.gx10, sx));
        _mm512_storeu_ps(a01 + i, _mm512_mul_ps(l.gx01, tx));
        _mm512_storeu_ps(a11 + i, _mm512_mul_ps(l.gx11, sx));
        _mm512_storeu_ps(g00 + i, l.gy00);
        _mm512_storeu_ps(g10 + i, l.gy10);
        _mm512_storeu_ps(g01 + i, l.gy01);
        _mm512_storeu_ps(g11 + i, l.gy11);
    }
    return i;
}

__attribute__((target("avx512f"))) static inline __m512 lerp512(__m512 a, __m512 b, __m512 t)
{
    return _mm512_add_ps(a, _mm512_mul_ps(t, _mm512_sub_ps(b, a)));
}

__attribute__((target("avx512f"))) static size_t mix2_direct_512(
    size_t n, float *out, const int32_t *slot, const float *txs, const float *us,
    const float *gx0, const float *gy0, const float *gx1, const float *gy1, float ty, float v,
    float amp, int mode)
{
    const __m512 one = _mm512_set1_ps(1.0f), vty = _mm512_set1_ps(ty);
    const __m512 vsy = _mm512_set1_ps(ty - 1.0f), vv = _mm512_set1_ps(v);
    const __m512 vamp = _mm512_set1_ps(amp);
    size_t i;
    for (i = 0; i + 16 <= n; i += 16) {
        lanes2 l;
        __m512 tx, sx, u, n00, n10, n01, n11, r;
        if (!pick2(slot + i, gx0, gy0, gx1, gy1, &l))
            break;
        tx = _mm512_loadu_ps(txs + i);
        sx = _mm512_sub_ps(tx, one);
        u = _mm512_loadu_ps(us + i);
        n00 = _mm512_add_ps(_mm512_mul_ps(l.gx00, tx), _mm512_mul_ps(l.gy00, vty));
        n10 = _mm512_add_ps(_mm512_mul_ps(l.gx10, sx), _mm512_mul_ps(l.gy10, vty));
        n01 = _mm512_add_ps(_mm512_mul_ps(l.gx01, tx), _mm512_mul_ps(l.gy01, vsy));
        n11 = _mm512_add_ps(_mm512_mul_ps(l.gx11, sx), _mm512_mul_ps(l.gy11, vsy));
        r = lerp512(lerp512(n00, n10, u), lerp512(n01, n11, u), vv);
        if (mode == PUT_FIRST)
            r = _mm512_add_ps(_mm512_setzero_ps(), _mm512_mul_ps(vamp, r));
        else if (mode == PUT_ADD)
            r = _mm512_add_ps(_mm512_loadu_ps(out + i), _mm512_mul_ps(vamp, r));
        _mm512_storeu_ps(out + i, r);
    }
    return i;
}

static int have_avx512(void)
{
    return __builtin_cpu_supports("avx512f") != 0;
}
#endif

static void row_coeffs2(scratch *s, size_t n, int lo, int hi)
{
    size_t done = 0;
#ifdef TN_NOISE_AVX512
    if (have_avx512())
        done = coeffs2_512(n, s->slot, s->tx, s->gx[lo], s->gy[lo], s->gx[hi], s->gy[hi],
                           s->a00, s->a10, s->a01, s->a11, s->g00, s->g10, s->g01, s->g11);
#endif
    coeffs2(n - done, s->slot + done, s->tx + done, s->gx[lo], s->gy[lo], s->gx[hi], s->gy[hi],
            s->a00 + done, s->a10 + done, s->a01 + done, s->a11 + done, s->g00 + done,
            s->g10 + done, s->g01 + done, s->g11 + done);
}


/* One row of 2D gradient noise from the cached coefficients: tn_core_gradient2_mix, unrolled. */
TN_HOT static void mix2(size_t n, float *restrict out, const float *restrict a00,
                        const float *restrict a10, const float *restrict a01,
                        const float *restrict a11, const float *restrict g00,
                        const float *restrict g10, const float *restrict g01,
                        const float *restrict g11, const float *restrict us, float ty, float v,
                        float amp, int mode)
{
    float sy = ty - 1.0f;
    size_t i;
    for (i = 0; i < n; i++) {
        float n00 = a00[i] + g00[i] * ty;
        float n10 = a10[i] + g10[i] * ty;
        float n01 = a01[i] + g01[i] * sy;
        float n11 = a11[i] + g11[i] * sy;
        float u = us[i];
        put(&out[i], tn_core_lerp(tn_core_lerp(n00, n10, u), tn_core_lerp(n01, n11, u), v), amp,
            mode);
    }
}

static void row_mix2(const scratch *s, float *out, size_t n, float ty, float v, float amp,
                     int mode)
{
    mix2(n, out, s->a00, s->a10, s->a01, s->a11, s->g00, s->g10, s->g01, s->g11, s->u, ty, v, amp,
         mode);
}

/* The same row straight from the gradient rows, for octaves whose lattice row changes about
 * every pixel row, where building the coefficients first would not pay. */
TN_HOT static void mix2_direct(size_t n, float *restrict out, const int32_t *restrict slot,
                               const float *restrict txs, const float *restrict us,
                               const float *restrict gx0, const float *restrict gy0,
                               const float *restrict gx1, const float *restrict gy1, float ty,
                               float v, float amp, int mode)
{
    float sy = ty - 1.0f;
    size_t i;
    for (i = 0; i < n; i++) {
        int32_t q = slot[i];
        float tx = txs[i], sx = tx - 1.0f, u = us[i];
        float n00 = gx0[q] * tx + gy0[q] * ty;
        float n10 = gx0[q + 1] * sx + gy0[q + 1] * ty;
        float n01 = gx1[q] * tx + gy1[q] * sy;
        float n11 = gx1[q + 1] * sx + gy1[q + 1] * sy;
        put(&out[i], tn_core_lerp(tn_core_lerp(n00, n10, u), tn_core_lerp(n01, n11, u), v), amp,
            mode);
    }
}

static void row_mix2_direct(const scratch *s, float *out, size_t n, int lo, int hi, float ty,
                            float v, float amp, int mode)
{
    size_t done = 0;
#ifdef TN_NOISE_AVX512
    if (have_avx512())
        done = mix2_direct_512(n, out, s->slot, s->tx, s->u, s->gx[lo], s->gy[lo], s->gx[hi],
                               s->gy[hi], ty, v, amp, mode);
#endif
    mix2_direct(n - done, out + done, s->slot + done, s->tx + done, s->u + done, s->gx[lo],
                s->gy[lo], s->gx[hi], s->gy[hi], ty, v, amp, mode);
}

/* One row of 3D gradient noise at slice offset tz from the cached hash rows. */
TN_HOT static void row_mix3(const scratch *s, const tn_u32 *const h[4], float *restrict out,
                            size_t n, float ty, float tz, float v, float w, float amp, int mode)
{
    size_t i;
    for (i = 0; i < n; i++) {
        int32_t q = s->slot[i];
        put(&out[i],
            tn_core_gradient3_mix(h[0][q], h[0][q + 1], h[1][q], h[1][q + 1], h[2][q],
                                  h[2][q + 1], h[3][q], h[3][q + 1], s->tx[i], ty, tz, s->u[i],
                                  v, w),
            amp, mode);
    }
}

/* One octave of gradient noise over rows r0..r1 of the tile, landing in the output as `mode`
 * says (see put). Returns 0 if the tile must be done point by point. */
static int octave(const fill_job *j, scratch *s, size_t i0, size_t n, size_t r0, size_t r1,
                  tn_core_key k, float freq, tn_u32 period, float amp, int mode)
{
    const tn_grid *g = &j->g;
    int span = columns(s, g, i0, n, freq, period);
    int have = 0, d3 = g->dims == 3;
    int lo = 0, hi = 1, lo3 = 2, hi3 = 3; /* which hash rows hold y0, y1 (and at z1) */
    /* Coefficients pay off when several pixel rows share a lattice row. */
    int direct = !(fabsf(g->dy * freq) < 0.5f);
    tn_u32 cy0 = 0, cy1 = 0, cz0 = 0, cz1 = 0;
    tn_core_key kz1 = k;
    float tz = 0.0f, w = 0.0f;
    size_t r;
    if (span == 0)
        return 0;
    if (d3) {
        float z = g->z * freq;
        float fz = tn_core_floorf(z);
        tz = tn_core_frac(z, fz);
        w = tn_core_fade(tz);
        cz0 = tn_core_wrap(tn_core_cell(fz), period);
        cz1 = tn_core_next(cz0, period);
        /* tn_core_hash3 adds z to the key's third word: fold it in once per slice. */
        kz1.k2 += cz1;
        k.k2 += cz0;
    }
    for (r = r0; r < r1; r++) {
        float y = sample_y(g, r) * freq;
        float fy = tn_core_floorf(y);
        float ty = tn_core_frac(y, fy);
        tn_u32 y0 = tn_core_wrap(tn_core_cell(fy), period), y1 = tn_core_next(y0, period);
        float *o = j->out + r * (size_t)g->width + i0;
        float *dst = o;
        if (!have || y0 != cy0 || y1 != cy1) {
            /* Moving down one lattice row reuses the old lower row as the new upper one. */
            int step = have && y0 == cy1;
            if (step) {
                int t = lo;
                lo = hi;
                hi = t;
                if (d3) {
                    t = lo3;
                    lo3 = hi3;
                    hi3 = t;
                }
            } else {
                hash_row(s->h[lo], s->cellx, span, y0, k, j->rounds);
                if (d3)
                    hash_row(s->h[lo3], s->cellx, span, y0, kz1, j->rounds);
                else
                    decode_row2(s->gx[lo], s->gy[lo], s->h[lo], span);
            }
            hash_row(s->h[hi], s->cellx, span, y1, k, j->rounds);
            if (d3) {
                hash_row(s->h[hi3], s->cellx, span, y1, kz1, j->rounds);
            } else {
                decode_row2(s->gx[hi], s->gy[hi], s->h[hi], span);
                if (!direct)
                    row_coeffs2(s, n, lo, hi);
            }
            cy0 = y0;
            cy1 = y1;
            have = 1;
        }
        if (d3) {
            const tn_u32 *h[4];
            h[0] = s->h[lo];
            h[1] = s->h[hi];
            h[2] = s->h[lo3];
            h[3] = s->h[hi3];
            row_mix3(s, h, dst, n, ty, tz, tn_core_fade(ty), w, amp, mode);
        } else {
            if (direct)
                row_mix2_direct(s, dst, n, lo, hi, ty, tn_core_fade(ty), amp, mode);
            else
                row_mix2(s, dst, n, ty, tn_core_fade(ty), amp, mode);
        }
    }
    return 1;
}

static void tile_task(void *ctx, size_t task)
{
    const fill_job *j = ctx;
    size_t tx = task % j->tiles_x, ty = task / j->tiles_x;
    size_t i0 = tx * TILE_W, r0 = ty * TILE_H;
    size_t i1 = i0 + TILE_W < j->g.width ? i0 + TILE_W : j->g.width;
    size_t r1 = r0 + TILE_H < j->g.height ? r0 + TILE_H : j->g.height;
    size_t n = i1 - i0, r, i;
    scratch *s;

    if (j->kind == TN_NOISE_WHITE) {
        tile_points(j, i0, i1, r0, r1);
        tn__prog_add(j->prog, (uint64_t)n * (r1 - r0));
        return;
    }
    /* Without scratch memory the tile is still computed, only more slowly. */
    s = malloc(sizeof *s);
    if (!s) {
        tile_points(j, i0, i1, r0, r1);
        tn__prog_add(j->prog, (uint64_t)n * (r1 - r0));
        return;
    }
    if (j->kind == TN_NOISE_GRADIENT) {
        if (!octave(j, s, i0, n, r0, r1, j->key, 1.0f, j->fbm.period, 1.0f, PUT_STORE))
            tile_points(j, i0, i1, r0, r1);
    } else {
        float amp = 1.0f, freq = 1.0f;
        tn_u32 period = j->fbm.period, o;
        int ok = 1;
        for (o = 0; o < j->fbm.octaves && ok; o++) {
            ok = octave(j, s, i0, n, r0, r1, tn_core_octave_key(j->key, o), freq, period, amp,
                        o == 0 ? PUT_FIRST : PUT_ADD);
            amp *= j->fbm.gain;
            freq *= j->fbm.lacunarity;
            period *= j->fbm.period_mul;
        }
        if (ok) {
            for (r = r0; r < r1; r++) {
                float *o2 = j->out + r * (size_t)j->g.width + i0;
                for (i = 0; i < n; i++)
                    o2[i] *= j->fbm.norm;
            }
        } else {
            tile_points(j, i0, i1, r0, r1);
        }
    }
    free(s);
    tn__prog_add(j->prog, (uint64_t)n * (r1 - r0));
}

tn_status tn_noise_fill(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                        float *out, unsigned threads)
{
    return tn_noise_fill_progress(p, kind, g, out, threads, 0);
}

tn_status tn_noise_fill_progress(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                                 float *out, unsigned threads, const tn_progress *progress)
{
    fill_job j;
    tn__prog prog;
    TN_TRY(tn__noise_request_check(p, kind, g, out));
    j.kind = kind;
    j.g = *g;
    j.key = tn__ckey(&p->key);
    j.rounds = p->rounds;
    j.fbm = tn__fbm_of(p);
    j.out = out;
    j.tiles_x = (g->width + TILE_W - 1) / TILE_W;
    j.tiles_y = (g->height + TILE_H - 1) / TILE_H;
    tn__prog_init(&prog, progress, (uint64_t)g->width * g->height);
    j.prog = &prog;
    tn__parallel(threads, j.tiles_x * j.tiles_y, tile_task, &j);
    tn__prog_end(&prog);
    return TN_OK;
}
