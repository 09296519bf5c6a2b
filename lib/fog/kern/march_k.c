/* march_k.c - the fog marcher's kernels, compiled once per variant (lib/isa.h): 2D gradient
 * noise and fBm for blocks of 16 samples, each sample's cell corner codes from the lattice
 * tables, and the clip and step counts of 16 rays.
 *
 * A block is TN_FNB vectors (fog_simd.h); every lane does the operations of the portable path
 * (march.c) for its sample, in the same order, so the results equal it bit for bit: +, -, *
 * only, no contraction (-ffp-contract=off), and one fused multiply-add that is exact (see
 * dot). The kernels are bound by the number of vector operations, so what they save is
 * operations. The costliest step is fetching each sample's corner codes: along a ray the
 * lattice cells are monotonic, so a block's cells lie in a small window of the table (or of
 * its transpose) from its first sample's, whose size the segment's step and direction bound;
 * the window is loaded as one to four vectors and each lane picks its entry with a permute,
 * instead of a gather. */
#include "fog/fog_kern.h"
#include "fog/kern/fog_simd.h"

#define INLINE static inline __attribute__((always_inline))

/* ---- windows of the lattice tables -------------------------------------------------------- */

/* How blocks fetch an octave's corner codes (tn__fog_kseg.mode): GATHER, or the window shape s
 * (1 << lw columns by 1 << lr rows) of the table, or of its transpose (a run along z is a row
 * there): mode 1 + 2 s + transposed; plus UNIFORM where a vector in one cell is tried first. */
enum { GATHER = 0, UNIFORM = 0x100 };
#define NSHAPES 6
static const int shape_lw[NSHAPES] = {2, 3, 2, 4, 3, 4};
static const int shape_lr[NSHAPES] = {1, 1, 2, 1, 2, 2};

/* Whether this variant uses shape s: windows of one to four vectors, where permutes are cheap. */
static int shape_ok(int s)
{
    int k = 1 << (shape_lw[s] + shape_lr[s]);
    return TN_FOG_PERMUTES && k >= TN_VL && k <= 4 * TN_VL;
}

/* The shapes in order of cost: with 16 lanes a row of 16 is one load, and two rows one
 * two-source permute, while narrower rows cost an insert each; with fewer lanes the fewer
 * vectors a window fills the better. */
#if TN_VL >= 16
static const int shape_order[NSHAPES] = {3, 1, 4, 2, 5, 0};
#else
static const int shape_order[NSHAPES] = {0, 1, 2, 3, 4, 5};
#endif

/* The cheapest window that holds cells spanning cols x rows (rows x cols when transposed). */
static int window_mode(uint32_t sx, uint32_t sz)
{
    int i;
    for (i = 0; i < NSHAPES; i++) {
        const int s = shape_order[i];
        uint32_t w = 1u << shape_lw[s], r = 1u << shape_lr[s];
        if (!shape_ok(s))
            continue;
        if (sx + 1u <= w && sz + 1u <= r)
            return 1 + 2 * s;
        if (sz + 1u <= w && sx + 1u <= r)
            return 2 + 2 * s;
    }
    return GATHER;
}

/* The segment's plan: where its first and last samples lie (u0, u1: their offsets in steps
 * from ta, as its blocks compute them), whether it lies where every table holds every cell, and
 * per octave the window of its blocks. */
static void plan_segment(const tn__fog_kern *k, float o0, float o2, float d0, float d2, float ta,
                         float dt, float u0, float u1, int *mode, int32_t *offx, int32_t *offz)
{
    int inside = 1, i;
    unsigned o;
    for (i = 0; i < 2 && inside; i++) {
        float t = ta + (i ? u1 : u0) * dt;
        float ex = (o0 + t * d0) * k->scale, ez = (o2 + t * d2) * k->scale;
        inside = ex >= k->safe_lo && ex <= k->safe_hi && ez >= k->safe_lo && ez <= k->safe_hi;
    }
    for (o = 0; o < k->octaves; o++) {
        /* A block spans at most 16 steps; its cells along an axis at most this many more than
         * its first (a cell of slack for rounding). */
        float len = dt == k->dt ? k->len[o] : 16.0f * dt * k->scale * k->freq[o] * 1.0001f;
        float fx = len * fabsf(d0), fz = len * fabsf(d2);
        uint32_t sx = fx < 64.0f ? (uint32_t)fx + 1u : 64u, sz = fz < 64.0f ? (uint32_t)fz + 1u : 64u;
        mode[o] = inside ? window_mode(sx, sz) : GATHER;
        /* Without permutes, where a vector's samples mostly share one cell, try that first: a
         * right guess saves the lane-by-lane fetch and decoding, a wrong one costs a
         * mispredicted branch. (With permutes the guess did not pay, measured.) */
        if (!TN_FOG_PERMUTES && inside && fx + fz < 1.0f)
            mode[o] |= UNIFORM;
        /* the first sample has the highest cell along an axis the ray runs down */
        offx[o] = d0 < 0.0f ? (int32_t)sx : 0;
        offz[o] = d2 < 0.0f ? (int32_t)sz : 0;
    }
}

/* Sample g's offset from ta in steps: the rest's sample (index nfull) has its own. */
static float sample_u(uint32_t g, uint32_t nfull, float jit, float urest)
{
    return g >= nfull ? urest : (float)(int32_t)g + jit;
}

static void TN_V(prepare)(const tn__fog_kern *k, tn__fog_kseg *a, uint32_t total)
{
    float urest = (float)(int32_t)a->nfull + a->jrest;
    if (total == 0) {
        unsigned o;
        for (o = 0; o < k->octaves; o++)
            a->mode[o] = GATHER, a->offx[o] = a->offz[o] = 0;
        return;
    }
    plan_segment(k, a->o[0], a->o[2], a->d[0], a->d[2], a->ta, a->dt,
                 sample_u(0, a->nfull, a->jit, urest), sample_u(total - 1u, a->nfull, a->jit, urest),
                 a->mode, a->offx, a->offz);
}

#if TN_VL == 8
typedef uint32_t tn_fu_half __attribute__((vector_size(16)));
#elif TN_VL == 16
typedef uint32_t tn_fu_quarter __attribute__((vector_size(16)));
typedef uint32_t tn_fu_half __attribute__((vector_size(32)));
#endif

/* One vector of TN_VL / w rows of w < TN_VL entries each, rows `row` apart. */
INLINE tn_vu rows_vec(const uint32_t *r, size_t row, int w)
{
#if TN_VL == 8
    tn_fu_half a, b;
    (void)w; /* 4 */
    memcpy(&a, r, sizeof a);
    memcpy(&b, r + row, sizeof b);
    return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
#elif TN_VL == 16
    if (w == 8) {
        tn_fu_half a, b;
        memcpy(&a, r, sizeof a);
        memcpy(&b, r + row, sizeof b);
        return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    } else {
        tn_fu_quarter a, b, c, d;
        tn_fu_half ab, cd;
        memcpy(&a, r, sizeof a);
        memcpy(&b, r + row, sizeof b);
        memcpy(&c, r + 2 * row, sizeof c);
        memcpy(&d, r + 3 * row, sizeof d);
        ab = __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
        cd = __builtin_shufflevector(c, d, 0, 1, 2, 3, 4, 5, 6, 7);
        return __builtin_shufflevector(ab, cd, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    }
#else
    (void)row, (void)w;
    return tn_ldu(r); /* not reached: every window row is at least a vector */
#endif
}

/* The corner codes of window shape (lw, lr) from r (rows `row` apart) for lanes idx = column
 * + (row << lw): entry e of the window is lane e % TN_VL of vector e / TN_VL. */
INLINE tn_vu window_pick(const uint32_t *r, size_t row, const int lw, const int lr, tn_vi idx)
{
    const int w = 1 << lw, rows = 1 << lr, nv = w * rows / TN_VL;
    tn_vu v[4];
    int i, j;
    if (nv < 1 || nv > 4) /* a shape this variant does not use (window_mode) */
        return (tn_vu){0};
    if (w >= TN_VL) {
        for (i = 0; i < rows; i++)
            for (j = 0; j < w / TN_VL; j++)
                v[i * (w / TN_VL) + j] = tn_ldu(r + (size_t)i * row + (size_t)j * TN_VL);
    } else {
        for (i = 0; i < nv; i++)
            v[i] = rows_vec(r + (size_t)i * (size_t)(TN_VL / w) * row, row, w);
    }
    if (nv == 1)
        return __builtin_shuffle(v[0], idx);
    if (nv == 2)
        return __builtin_shuffle(v[0], v[1], idx);
    return (tn_vu)tn_seli((idx & (2 * TN_VL)) != 0, (tn_vi)__builtin_shuffle(v[2], v[3], idx),
                           (tn_vi)__builtin_shuffle(v[0], v[1], idx));
}

/* A block's windows, octave by octave: where each starts (the table entry, and its column and
 * row), found by the block's first vector and used by the others, whose samples the same
 * 16-sample bound covers. */
typedef struct windows {
    const uint32_t *r[16];
    int32_t bc[16], br[16];
} windows;

/* The corner codes of octave o's cells (ix, iz) for one vector of a block's samples; 0 when a
 * cell lies outside the table (GATHER mode only: prepare chose a window only for segments
 * inside the tables). The block's first vector (first set) places the window from its first
 * lane's cell and notes it in w; the others take it from there. The tables have rows and
 * entries of padding before their first cell too, so a window may start up to 15 cells and 3
 * rows before it. */
INLINE int codes(const tn__fog_kern *k, unsigned o, int mode, int32_t offx, int32_t offz,
                 tn_vi ix, tn_vi iz, tn_vu *c, windows *w, int first)
{
    const int32_t lo = k->lo[o];
    const int shift = k->shift[o];
    mode &= 0xFF;
    if (TN_FOG_PERMUTES && mode != GATHER) {
        const int s = (mode - 1) >> 1, tr = (mode - 1) & 1;
        const uint32_t *r;
        tn_vi col = tr ? iz : ix, row = tr ? ix : iz;
        int32_t bc, br;
        if (first) {
            /* lane 0's cell, less the span where the ray runs down */
            int32_t bx = ix[0] - offx, bz = iz[0] - offz;
            bc = tr ? bz : bx;
            br = tr ? bx : bz;
            r = (tr ? k->tabt[o] : k->tab[o]) + ((ptrdiff_t)br - lo) * ((ptrdiff_t)1 << shift) +
                (bc - lo);
            w->r[o] = r, w->bc[o] = bc, w->br[o] = br;
        } else {
            r = w->r[o], bc = w->bc[o], br = w->br[o];
        }
        /* the window index column + (row << lw), relative to the window's corner */
#define PICK(lw, lr)                                                                          \
    *c = window_pick(r, (size_t)1 << shift, lw, lr,                                           \
                     (tn_vi)(((tn_vu)col + ((tn_vu)row << (lw))) -                            \
                             ((uint32_t)bc + ((uint32_t)br << (lw)))))
        if (s == 0) { /* the usual one at small steps */
            PICK(2, 1);
        } else {
            switch (s) {
            case 1: PICK(3, 1); break;
            case 2: PICK(2, 2); break;
            case 3: PICK(4, 1); break;
            case 4: PICK(3, 2); break;
            default: PICK(4, 2); break;
            }
        }
#undef PICK
        return 1;
    }
    {
        const tn_vu n = (tn_vu){0} + (uint32_t)k->n[o];
        tn_vu jx = (tn_vu)(ix - lo), jz = (tn_vu)(iz - lo);
        /* out-of-range conversions (0x80000000) fail this test too */
        if (tn_fbits((jx < n) & (jz < n)) != (1u << TN_VL) - 1u) {
            *c = (tn_vu){0};
            return 0;
        }
        *c = tn_fgather(k->tab[o], (tn_vi)((jz << shift) + jx));
        return 1;
    }
}

/* ---- the noise of one lattice cell per lane ---------------------------------------------- */

/* t * t * t * (t * (t * 6 - 15) + 10), in tn_core_fade()'s order */
INLINE tn_vf fade(tn_vf t)
{
    return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

INLINE tn_vf lerp(tn_vf a, tn_vf b, tn_vf t)
{
    return a + t * (b - a);
}

/* g_x * dx + g_z * dz for the corner whose code sits in the low three bits of c (higher bits
 * are ignored). With 8 lanes both components come from one permute of tn__fog_kern.gxz16 (the
 * tables hold the eight codes twice, so that a 16-lane permute may read the fourth bit
 * unmasked). g_x * dx is the multiplier of a
 * fused multiply-add: it is exact (g_x is -1, 0 or 1), so one rounding gives what rounding the
 * product and the sum does. */
INLINE tn_vf dot(const tn__fog_kern *k, tn_vu c, tn_vf dx, tn_vf dz)
{
    tn_vu g;
#if TN_VL == 16
    /* one-uop permutes here: two of them beat one and the unpacking */
    (void)g;
    return tn_fmadd_exact(__builtin_shuffle(tn_ldf(k->gx16), (tn_vi)c), dx,
                          __builtin_shuffle(tn_ldf(k->gz16), (tn_vi)c) * dz);
#elif TN_VL == 8
    g = __builtin_shuffle(tn_ldu(k->gxz16), (tn_vu)c);
#elif TN_FOG_PERMUTES
    g = __builtin_shuffle(tn_ldu(k->gxz16), tn_ldu(k->gxz16 + 4), (tn_vu)c);
#else
    int i;
    for (i = 0; i < TN_VL; i++)
        g[i] = k->gxz16[c[i] & 15u];
#endif
    return tn_fmadd_exact((tn_vf)(g & 0xFFFF0000u), dx, (tn_vf)(g << 16) * dz);
}

/* tn_core_gradient2_mix() from the corner codes and the offsets. */
INLINE tn_vf mix(const tn__fog_kern *k, tn_vu c, tn_vf tx, tn_vf tz)
{
    tn_vf sx = tx - 1.0f, sz = tz - 1.0f, u = fade(tx), v = fade(tz);
    tn_vf a = lerp(dot(k, c, tx, tz), dot(k, c >> 3, sx, tz), u);
    tn_vf b = lerp(dot(k, c >> 6, tx, sz), dot(k, c >> 9, sx, sz), u);
    return lerp(a, b, v);
}

/* mix() for lanes that all lie in one cell, of corner codes `code`: the gradients are the same
 * numbers in every lane, broadcast from the tables instead of permuted. */
INLINE tn_vf mix_uniform(const tn__fog_kern *k, uint32_t code, tn_vf tx, tn_vf tz)
{
    tn_vf sx = tx - 1.0f, sz = tz - 1.0f, u = fade(tx), v = fade(tz);
#define UDOT(q, dx, dz)                                                                       \
    tn_fmadd_exact(tn_splatf(k->gx16[(code >> (3 * (q))) & 7u]), dx,                          \
                   tn_splatf(k->gz16[(code >> (3 * (q))) & 7u]) * (dz))
    tn_vf a = lerp(UDOT(0, tx, tz), UDOT(1, sx, tz), u);
    tn_vf b = lerp(UDOT(2, tx, sz), UDOT(3, sx, sz), u);
#undef UDOT
    return lerp(a, b, v);
}

/* density * weight from a noise sum */
INLINE tn_vf density(const tn__fog_kern *k, tn_vf nsum, tn_vf w)
{
    tn_vf d = k->bias + k->contrast * (nsum * k->norm);
    return tn_self(d > 0.0f, d, tn_splatf(0.0f)) * w;
}

/* The noise sum over the octaves of one vector of samples (mode, offx, offz: the segment's plan,
 * per octave); 0 when a cell is outside a table. */
INLINE int vec_noise(const tn__fog_kern *k, const int *mode, const int32_t *offx,
                     const int32_t *offz, tn_vf x, tn_vf z, const unsigned octaves, tn_vf *s,
                     windows *w, int first, const int cmode)
{
    unsigned o0, o;
    int ok = 1;
    *s = tn_splatf(0.0f);
    /* four octaves at a time: first their cells and codes, whose fetch is the longest chain of
     * dependent operations, then the arithmetic, so that the core overlaps the fetches */
    for (o0 = 0; o0 < octaves && o0 < 16; o0 += 4) {
        tn_vf tx[4], tz[4];
        tn_vu c[4];
        uint32_t ucode[4];
        int uni[4];
        for (o = 0; o < 4; o++) {
            tx[o] = tz[o] = tn_splatf(0.0f);
            c[o] = (tn_vu){0};
            ucode[o] = 0;
            uni[o] = 0;
        }
#pragma GCC unroll 4
        for (o = 0; o < 4; o++) {
            const unsigned oo = o0 + o;
            tn_vf xo, zo, fx, fz;
            tn_vi ix, iz;
            if (oo >= octaves)
                break;
            xo = oo > 0 ? x * k->freq[oo] : x, zo = oo > 0 ? z * k->freq[oo] : z;
            fx = tn_ffloor(xo), fz = tn_ffloor(zo);
            ix = tn_cvti(fx), iz = tn_cvti(fz);
            tx[o] = xo - fx;
            tz[o] = zo - fz;
            if (!TN_FOG_PERMUTES && (mode[oo] & UNIFORM) && ix[0] == ix[TN_VL - 1] &&
                iz[0] == iz[TN_VL - 1]) {
                /* one cell for every lane (cells are monotonic along the ray) */
                ucode[o] = k->tab[oo][((size_t)(uint32_t)(iz[0] - k->lo[oo]) << k->shift[oo]) +
                                      (uint32_t)(ix[0] - k->lo[oo])];
                uni[o] = 1;
                continue;
            }
            ok &= codes(k, oo, cmode >= 0 ? cmode : mode[oo], offx[oo], offz[oo], ix, iz, &c[o], w,
                        first);
        }
#pragma GCC unroll 4
        for (o = 0; o < 4; o++) {
            tn_vf m;
            if (o0 + o >= octaves)
                break;
            m = !TN_FOG_PERMUTES && uni[o] ? mix_uniform(k, ucode[o], tx[o], tz[o])
                                            : mix(k, c[o], tx[o], tz[o]);
            *s = *s + (o0 + o > 0 ? k->amp[o0 + o] * m : m);
        }
    }
    return ok;
}

/* ---- one segment -------------------------------------------------------------------------- */

/* A block's samples: x and z in cells of octave 0, the falloff weight w (times the rest's
 * weight for its sample, 0 for padding and samples above the fog). */
typedef struct blk {
    tn_vf x[TN_FNB], z[TN_FNB], w[TN_FNB];
} blk;

INLINE blk block_pos(const tn__fog_kern *k, const tn__fog_kseg *a, uint32_t first,
                     uint32_t count, uint32_t b)
{
    const tn_vi last = tn_splati((int32_t)count - 1), nf = tn_splati((int32_t)a->nfull);
    const tn_vf urest = tn_splatf((float)(int32_t)a->nfull + a->jrest);
    blk r;
    int h;
    for (h = 0; h < TN_FNB; h++) {
        /* sample q = b + lane, padding repeating the last one, as the portable path does */
        tn_vi q = tn_splati((int32_t)b + h * TN_VL) + tn_iotai();
        tn_vi g = tn_seli(q < last, q, last) + (int32_t)first;
        tn_vi rest = g >= nf;
        tn_vf u = tn_self(rest, urest, tn_cvtf(g) + a->jit);
        tn_vf t = a->ta + u * a->dt;
        tn_vf y = a->o[1] + t * a->d[1];
        tn_vf w = 1.0f - y * k->inv_top;
        tn_vi live = (q < (int32_t)count) & (w > 0.0f);
        r.x[h] = (a->o[0] + t * a->d[0]) * k->scale;
        r.z[h] = (a->o[2] + t * a->d[2]) * k->scale;
        r.w[h] = tn_self(live, w * tn_self(rest, tn_splatf(a->rest), tn_splatf(1.0f)),
                          tn_splatf(0.0f));
    }
    return r;
}

/* The block loop, inlined with a constant octave count for the usual 4 octaves, so that the
 * octave loop unrolls and its values stay in registers. Each vector of a block goes through the
 * octaves on its own (its dependent chain is long, and the core overlaps consecutive ones);
 * with 16 lanes to a vector two blocks go together. A block's sums are added once all its
 * vectors found their cells in the tables. */
INLINE uint32_t blocks16(const tn__fog_kern *k, const tn__fog_kseg *a, uint32_t first,
                         uint32_t count, uint32_t b, float acc[16], const unsigned octaves,
                         const int cmode)
{
    const uint32_t npad = (count + 15u) / 16u * 16u;
    tn_vf vacc[TN_FNB];
    windows w;
    int h;
    memset(&w, 0, sizeof w); /* each block's first vector sets it */
    for (h = 0; h < TN_FNB; h++)
        vacc[h] = tn_ldf(acc + h * TN_VL);
#if TN_FNB == 1
    for (; b + 16u < npad; b += 32) {
        blk p0 = block_pos(k, a, first, count, b), p1 = block_pos(k, a, first, count, b + 16u);
        tn_vf s0, s1;
        int ok = vec_noise(k, a->mode, a->offx, a->offz, p0.x[0], p0.z[0], octaves, &s0, &w, 1,
                           cmode);
        ok &= vec_noise(k, a->mode, a->offx, a->offz, p1.x[0], p1.z[0], octaves, &s1, &w, 1,
                        cmode);
        if (!ok)
            break; /* the single-block loop below finds the block to hand back */
        vacc[0] = vacc[0] + density(k, s0, p0.w[0]);
        vacc[0] = vacc[0] + density(k, s1, p1.w[0]);
    }
#endif
    for (; b < npad; b += 16) {
        blk p = block_pos(k, a, first, count, b);
        tn_vf s[TN_FNB];
        int ok = 1;
        for (h = 0; h < TN_FNB; h++)
            ok &= vec_noise(k, a->mode, a->offx, a->offz, p.x[h], p.z[h], octaves, &s[h], &w,
                            h == 0, cmode);
        if (!ok)
            break;
        for (h = 0; h < TN_FNB; h++)
            vacc[h] = vacc[h] + density(k, s[h], p.w[h]);
    }
    for (h = 0; h < TN_FNB; h++)
        tn_stf(acc + h * TN_VL, vacc[h]);
    return b < npad ? b : npad;
}

static uint32_t TN_V(blocks16)(const tn__fog_kern *k, const tn__fog_kseg *a, uint32_t first,
                               uint32_t count, uint32_t b, float acc[16])
{
    unsigned o;
    int same = 1;
    for (o = 0; o < k->octaves; o++)
        same &= a->mode[o] == a->mode[0];
    /* the usual case, 4 octaves that all use the smallest window, with no choice left */
    if (k->octaves == 4 && same && a->mode[0] == 1)
        return blocks16(k, a, first, count, b, acc, 4, 1);
    if (k->octaves == 4)
        return blocks16(k, a, first, count, b, acc, 4, -1);
    return blocks16(k, a, first, count, b, acc, k->octaves, -1);
}

/* ---- sixteen segments as one stream ------------------------------------------------------ */

/* The samples of several segments as one stream, 16 stream samples to a block. Segments start
 * at multiples of a vector (tn__fog_pack), so each vector of a block belongs to one segment and
 * fetches its codes by that segment's plan, as blocks16 does. A sample's lane sum is its index
 * within its segment modulo 16, so each segment sums its lanes rotated by its start and turns
 * them back at the end; every lane of a segment still adds its samples in their order, and its
 * padding adds +0 (the single-segment kernel's padding does the same), which changes no sum. */
typedef struct pblk {
    tn_vf x[TN_FNB], z[TN_FNB], w[TN_FNB];
    unsigned seg[TN_FNB]; /* each vector's segment */
} pblk;

/* Positions of the stream's block from q0 (block_pos with each vector's segment); *sa: the
 * segment of the previous vector. */
INLINE pblk pack_pos(const tn__fog_kern *k, const tn__fog_pack *p, uint32_t q0, unsigned *sa)
{
    pblk r;
    int h;
    for (h = 0; h < TN_FNB; h++) {
        const uint32_t qv = q0 + (uint32_t)h * TN_VL;
        unsigned a;
        tn_vi q, g, rest;
        tn_vf u, t, y, w;
        while (*sa + 1 < p->nseg && p->start[*sa + 1] <= qv)
            ++*sa;
        a = *sa;
        r.seg[h] = a;
        /* sample q of the segment; padding repeats its last one, with weight 0 */
        q = tn_splati((int32_t)(qv - p->start[a])) + tn_iotai();
        g = tn_seli(q < p->count[a], q, tn_splati(p->count[a] - 1));
        rest = g >= p->nfull[a];
        u = tn_self(rest, tn_splatf(p->urest[a]), tn_cvtf(g) + p->jit[a]);
        t = p->ta[a] + u * p->dt;
        y = p->o1[a] + t * p->d1[a];
        w = 1.0f - y * k->inv_top;
        r.x[h] = (p->o0[a] + t * p->d0[a]) * k->scale;
        r.z[h] = (p->o2[a] + t * p->d2[a]) * k->scale;
        r.w[h] = tn_self((q < p->count[a]) & (w > 0.0f),
                          w * tn_self(rest, tn_splatf(p->rest[a]), tn_splatf(1.0f)),
                          tn_splatf(0.0f));
    }
    return r;
}

/* How each segment's blocks fetch corner codes, octave by octave. */
typedef struct pack_plan {
    int mode[16][16]; /* [segment][octave] */
    int32_t offx[16][16], offz[16][16];
    unsigned small; /* bit s: segment s uses the smallest window at every octave */
} pack_plan;

static void pack_prepare(const tn__fog_kern *k, const tn__fog_pack *p, pack_plan *pl)
{
    unsigned s, o;
    pl->small = 0;
    for (s = 0; s < p->nseg; s++) {
        uint32_t last = (uint32_t)p->count[s] - 1u, nf = (uint32_t)p->nfull[s];
        int small = 1;
        plan_segment(k, p->o0[s], p->o2[s], p->d0[s], p->d2[s], p->ta[s], p->dt,
                     sample_u(0, nf, p->jit[s], p->urest[s]),
                     sample_u(last, nf, p->jit[s], p->urest[s]), pl->mode[s], pl->offx[s],
                     pl->offz[s]);
        for (o = 0; o < k->octaves; o++)
            small &= pl->mode[s][o] == 1;
        pl->small |= (unsigned)small << s;
    }
}

INLINE int pack16(const tn__fog_kern *k, const tn__fog_pack *p, float acc[16][16],
                  const unsigned octaves)
{
    const uint32_t len = p->start[p->nseg];
    tn_vf rot[16][TN_FNB];
    pack_plan pl;
    windows w;
    unsigned s, sa = 0;
    uint32_t q0;
    int h, l;
    memset(&w, 0, sizeof w); /* each segment's first vector sets it */
    pack_prepare(k, p, &pl);
    for (s = 0; s < p->nseg; s++)
        for (h = 0; h < TN_FNB; h++)
            rot[s][h] = tn_splatf(0.0f);
    for (q0 = 0; q0 < len; q0 += 16) {
        pblk b = pack_pos(k, p, q0, &sa);
        tn_vf sum[TN_FNB];
        int ok = 1, small = octaves == 4;
        for (h = 0; h < TN_FNB; h++)
            small &= (int)(pl.small >> b.seg[h]) & 1;
        /* the usual case at small steps with no choice left, as in blocks16 */
        if (small)
            for (h = 0; h < TN_FNB; h++) {
                const unsigned a = b.seg[h];
                ok &= vec_noise(k, pl.mode[a], pl.offx[a], pl.offz[a], b.x[h], b.z[h], 4,
                                &sum[h], &w, h == 0 || a != b.seg[h - 1], 1);
            }
        else
            for (h = 0; h < TN_FNB; h++) {
                const unsigned a = b.seg[h];
                ok &= vec_noise(k, pl.mode[a], pl.offx[a], pl.offz[a], b.x[h], b.z[h], octaves,
                                &sum[h], &w, h == 0 || a != b.seg[h - 1], -1);
            }
        if (!ok)
            return 0;
        for (h = 0; h < TN_FNB; h++)
            rot[b.seg[h]][h] = rot[b.seg[h]][h] + density(k, sum[h], b.w[h]);
    }
    for (s = 0; s < p->nseg; s++) {
        float r[16];
        for (h = 0; h < TN_FNB; h++)
            tn_stf(r + h * TN_VL, rot[s][h]);
        for (l = 0; l < 16; l++) /* lane l of the segment is stream lane (l + start) % 16 */
            acc[s][l] = r[(l + (int)p->start[s]) & 15];
    }
    return 1;
}

static int TN_V(pack16)(const tn__fog_kern *k, const tn__fog_pack *p, float acc[16][16])
{
    if (k->octaves == 4)
        return pack16(k, p, acc, 4);
    return pack16(k, p, acc, k->octaves);
}

/* ---- the clip and step counts of 16 rays ------------------------------------------------- */

/* tn__fog_clip over [0, th] and then seg_count and seg_rest (march.c), for 16 rays, with the
 * same operations lane by lane (the division too), so the same results. */
static unsigned TN_V(plan16)(const float *o0, const float *o1, const float *o2, const float lo[3],
                             const float hi[3], const float *d0, const float *d1, const float *d2,
                             const float *th, unsigned valid, const float *jit, float dt,
                             float inv_dt, tn__fog_plan16_out *out)
{
    const float *dv[3], *ov[3];
    unsigned hit = 0;
    int h, a;
    dv[0] = d0, dv[1] = d1, dv[2] = d2;
    ov[0] = o0, ov[1] = o1, ov[2] = o2;
    for (h = 0; h < TN_FNB; h++) {
        const int at = h * TN_VL;
        const tn_vi ione = tn_splati(1), zero_i = tn_splati(0), max = tn_splati(16777215);
        tn_vf t0 = tn_splatf(0.0f), t1 = tn_ldf(th + at), est, r;
        tn_vi bit = tn_splati(1) << tn_iotai(), n, m;
        tn_vi on = (tn_splati((int32_t)(valid >> at)) & bit) != 0;
        for (a = 0; a < 3; a++) {
            const tn_vf d = tn_ldf(dv[a] + at), o = tn_ldf(ov[a] + at);
            const tn_vi flat = d == 0.0f;
            tn_vf inv = 1.0f / d;
            tn_vf nn = (lo[a] - o) * inv, ff = (hi[a] - o) * inv;
            tn_vi sw = nn > ff;
            tn_vf lo_t = tn_self(sw, ff, nn), hi_t = tn_self(sw, nn, ff);
            /* parallel to this axis: a miss unless o lies within the slab */
            on &= ~(flat & ((o < lo[a]) | (o > hi[a])));
            t0 = tn_self(~flat & (lo_t > t0), lo_t, t0);
            t1 = tn_self(~flat & (hi_t < t1), hi_t, t1);
        }
        on &= t0 < t1;
        /* seg_count: the estimate, settled on the steps' own ends (hit lanes have tb > ta) */
        est = tn_ffloor((t1 - t0) * inv_dt);
        est = tn_self(est > 0.0f, est, tn_splatf(0.0f));
        est = tn_self(est > 16777215.0f, tn_splatf(16777215.0f), est);
        n = on & tn_cvti(est);
        while (tn_fbits(m = on & (n > zero_i) & ~(t0 + tn_cvtf(n) * dt <= t1)) != 0)
            n = n + m; /* true is -1 */
        while (tn_fbits(m = on & (n < max) & (t0 + tn_cvtf(n + ione) * dt <= t1)) != 0)
            n = n - m;
        /* seg_rest */
        r = (t1 - (t0 + tn_cvtf(n) * dt)) * inv_dt;
        r = tn_self(on & (r > 0.0f), tn_self(r < 1.0f, r, tn_splatf(1.0f)), tn_splatf(0.0f));
        tn_stf(out->ta + at, t0);
        tn_stf(out->tb + at, t1);
        tn_stf(out->rest + at, r);
        tn_stf(out->jrest + at, tn_ldf(jit + at) * r);
        tn_sti(out->nfull + at, n);
        tn_sti(out->total + at, n - (r > 0.0f));
        hit |= tn_fbits(on) << at;
    }
    return hit;
}

const tn__march_ops TN_V(tn__march_ops) = {
    TN_VARIANT_ISA, TN_VL, TN_V(prepare), TN_V(blocks16), TN_V(pack16), TN_V(plan16),
};
