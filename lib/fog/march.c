/* march.c - the fog ray marcher: optical depth along a segment through the noise fog.
 *
 * The marcher is the renderer's hot loop (about 370 M samples a frame at step 0.01). Samples are
 * processed in chunks. The vector variants' kernels (fog_kern.h, lib/fog/kern/march_k.c) take
 * every block of 16 samples whose cells the lattice tables hold; this file is the portable path,
 * the scalar variant and the reference they equal: for each fBm octave the chunk is walked cell
 * by cell: since the lattice cell is monotonic along a ray, each cell's run of samples is found
 * from a linear estimate checked against the samples themselves, its four gradients come from a
 * table of the whole fog box's lattice (or from the hash, outside it), and the run is evaluated
 * in fixed-width masked blocks. The per-sample operations are exactly those of
 * tn_core_gradient2_mix() and tn_core_fbm_eval(), so every noise value equals the classic tn_core_fbm_eval() bit for
 * bit, whatever the vector width. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fog/fog_internal.h"
#include "fog/fog_kern.h"

#define CHUNK 256
/* Samples per block of the noise loops (a multiple of every vector width in use). */
#define BLOCK 16
/* Densities are summed in this many interleaved partial sums (a fixed order, any ISA); as many
 * as a block, so that the sum is one vector chain. */
#define LANES BLOCK
/* Above about this many cell changes per sample the portable lane loop beats runs of samples
 * (measured). */
#define LANE_CROSSINGS (1.0f / 24.0f)
/* Lattice margin of the tables beyond the fog box, in cells (float rounding at its faces). */
#define LUT_MARGIN 2

#if defined(__GNUC__)
#define HOT_INLINE static inline __attribute__((always_inline))
#else
#define HOT_INLINE static inline
#endif

void tn__fog_from_params(tn__fog *f, const struct tn_render_params *p)
{
    tn_noise_params np;
    unsigned octaves = p->noise == TN_NOISE_FBM ? p->octaves : 1u;
    tn_noise_params_default(&np);
    f->key = tn__ckey(&p->key);
    f->rounds = p->rounds;
    /* As the core makes it, so that the sum matches the classic tn_core_fbm_eval() with these
     * octaves. */
    f->fbm = tn_core_fbm_make(octaves, np.lacunarity, np.gain, 0u);
    f->scale = 0.25f;
    f->sigma = p->density;
    /* Patchy fog: clear where the noise is low, thick where it is high. */
    f->bias = 0.45f;
    f->contrast = 1.6f;
    f->lut = NULL;
    f->kern = NULL;
    f->ops = tn__march_ops_for(tn__fog_isa());
}

#ifndef TN_WITH_VECTORS
#define TN_WITH_VECTORS 0
#endif

const tn__march_ops *tn__march_ops_for(tn__isa isa)
{
    if (!tn__fog_isa_runs(isa))
        return NULL;
    switch (isa) {
#if TN_WITH_VECTORS && defined(__x86_64__)
    case TN__ISA_BASELINE: return &tn__march_ops_baseline;
    case TN__ISA_AVX2: return &tn__march_ops_avx2;
    case TN__ISA_AVX512: return &tn__march_ops_avx512;
#endif
#if TN_WITH_VECTORS && defined(__aarch64__)
    case TN__ISA_NEON: return &tn__march_ops_neon;
#endif
    default: return NULL;
    }
}

/* ---- the lattice table -------------------------------------------------------------------- */

void tn__fog_lut_free(tn__fog_lut *l)
{
    unsigned o;
    for (o = 0; o < TN__LUT_OCTAVES; o++) {
        free(l->code_mem[o]);
        free(l->codet_mem[o]);
        l->code_mem[o] = l->codet_mem[o] = NULL;
        l->code[o] = l->codet[o] = NULL;
    }
    l->octaves = 0;
}

static int lut_matches(const tn__fog_lut *l, const tn__fog *f)
{
    unsigned want = f->fbm.octaves < TN__LUT_OCTAVES ? f->fbm.octaves : TN__LUT_OCTAVES;
    return l->octaves >= want && l->rounds == f->rounds && l->scale == f->scale &&
           l->key.k0 == f->key.k0 && l->key.k1 == f->key.k1 && l->key.k2 == f->key.k2 &&
           l->key.k3 == f->key.k3;
}

tn_status tn__fog_lut_update(tn__fog_lut *l, const tn__fog *f)
{
    unsigned want = f->fbm.octaves < TN__LUT_OCTAVES ? f->fbm.octaves : TN__LUT_OCTAVES, o;
    double cells = TN__FLOOR_HALF * (double)f->scale; /* half extent of octave 0, in cells */
    if (lut_matches(l, f))
        return TN_OK;
    tn__fog_lut_free(l);
    if (f->fbm.lacunarity != 2.0f)
        return TN_OK; /* tables assume the default lacunarity; hashing still works */
    for (o = 0; o < want; o++, cells *= 2.0) {
        int32_t lo = -(int32_t)ceil(cells) - LUT_MARGIN;
        uint32_t n = (uint32_t)(2 * (int32_t)ceil(cells) + 2 * LUT_MARGIN), i, j;
        tn_core_key ko = tn_core_octave_key(f->key, o);
        int shift = 0;
        size_t entries;
        uint8_t *pt;
        uint32_t *c, *ct;
        while ((1u << shift) < n)
            shift++;
        /* padding rows before and after, and 16 entries before the first row and after the
         * last (see tn__fog_lut) */
        entries = ((size_t)(n + 2 * TN__LUT_PAD_ROWS) << shift) + 32u;
        pt = malloc((size_t)(n + 1) * (n + 1));
        l->code_mem[o] = calloc(entries, sizeof *c);
        l->codet_mem[o] = calloc(entries, sizeof *ct);
        if (!pt || !l->code_mem[o] || !l->codet_mem[o]) {
            free(pt);
            tn__fog_lut_free(l);
            return TN_ERR_NOMEM;
        }
        c = l->code_mem[o] + ((size_t)TN__LUT_PAD_ROWS << shift) + 16u;
        ct = l->codet_mem[o] + ((size_t)TN__LUT_PAD_ROWS << shift) + 16u;
        for (j = 0; j <= n; j++)
            for (i = 0; i <= n; i++)
                pt[(size_t)j * (n + 1) + i] =
                    (uint8_t)(tn_core_hash2((tn_u32)(lo + (int32_t)i), (tn_u32)(lo + (int32_t)j),
                                            ko, f->rounds) >> 29);
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++) {
                const uint8_t *r0 = pt + (size_t)j * (n + 1) + i, *r1 = r0 + (n + 1);
                uint32_t v = (uint32_t)r0[0] | (uint32_t)r0[1] << 3 | (uint32_t)r1[0] << 6 |
                             (uint32_t)r1[1] << 9;
                c[((size_t)j << shift) + i] = v;
                ct[((size_t)i << shift) + j] = v;
            }
        free(pt);
        l->lo[o] = lo;
        l->n[o] = n;
        l->shift[o] = shift;
        l->code[o] = c;
        l->codet[o] = ct;
    }
    /* a cell of slack at each end (LUT_MARGIN >= 1), octave by octave */
    l->safe_lo = -INFINITY;
    l->safe_hi = INFINITY;
    for (o = 0; o < want; o++) {
        float f = (float)(1u << o);
        float a = (float)(l->lo[o] + 1) / f, b = (float)(l->lo[o] + (int32_t)l->n[o] - 1) / f;
        l->safe_lo = a > l->safe_lo ? a : l->safe_lo;
        l->safe_hi = b < l->safe_hi ? b : l->safe_hi;
    }
    for (o = 0; o < 16; o++) {
        l->gx16[o] = tn_core_grad2_x((tn_u32)(o & 7u) << 29);
        l->gz16[o] = tn_core_grad2_y((tn_u32)(o & 7u) << 29);
    }
    l->octaves = want;
    l->key = f->key;
    l->rounds = f->rounds;
    l->scale = f->scale;
    return TN_OK;
}

/* ---- segments ----------------------------------------------------------------------------- */

/* Where full step n ends. */
static float step_end(const tn__seg *s, uint32_t n)
{
    return s->ta + (float)n * s->dt;
}

/* 1 / dt; the renderer passes it in, since a division per segment shows in the profile. */
HOT_INLINE float seg_inv_dt(const tn__seg *s)
{
    return s->inv_dt > 0.0f ? s->inv_dt : 1.0f / s->dt;
}

HOT_INLINE uint32_t seg_count(const tn__seg *s)
{
    float est;
    uint32_t n;
    if (!(s->tb > s->ta) || !(s->dt > 0.0f))
        return 0;
    est = floorf((s->tb - s->ta) * seg_inv_dt(s));
    if (!(est > 0.0f))
        est = 0.0f;
    if (est > 16777215.0f) /* beyond float-exact sample indices; never met with valid steps */
        est = 16777215.0f;
    n = (uint32_t)est;
    /* The estimate is off by at most a rounding; settle it on the steps' own ends. */
    while (n > 0 && !(step_end(s, n) <= s->tb))
        n--;
    while (n < 16777215u && step_end(s, n + 1) <= s->tb)
        n++;
    return n;
}

uint32_t tn__seg_count(const tn__seg *s)
{
    return seg_count(s);
}

HOT_INLINE float seg_rest(const tn__seg *s, uint32_t n)
{
    float r;
    if (!(s->tb > s->ta) || !(s->dt > 0.0f))
        return 0.0f;
    r = (s->tb - step_end(s, n)) * seg_inv_dt(s);
    return r > 0.0f ? (r < 1.0f ? r : 1.0f) : 0.0f;
}

float tn__seg_rest(const tn__seg *s, uint32_t n)
{
    return seg_rest(s, n);
}

int tn__fog_clip(const float o[3], const float d[3], float t0, float t1, float *ta, float *tb)
{
    static const float lo[3] = {-TN__FLOOR_HALF, 0.0f, -TN__FLOOR_HALF};
    static const float hi[3] = {TN__FLOOR_HALF, TN__FOG_TOP, TN__FLOOR_HALF};
    int a;
    for (a = 0; a < 3; a++) {
        if (d[a] == 0.0f) {
            if (o[a] < lo[a] || o[a] > hi[a])
                return 0;
        } else {
            float inv = 1.0f / d[a];
            float n = (lo[a] - o[a]) * inv, f = (hi[a] - o[a]) * inv;
            if (n > f) {
                float t = n;
                n = f;
                f = t;
            }
            if (n > t0)
                t0 = n;
            if (f < t1)
                t1 = f;
        }
    }
    *ta = t0;
    *tb = t1;
    return t0 < t1;
}

/* ---- the noise along a chunk -------------------------------------------------------------- */

/* Gradient components of a 3-bit code, as tn_core_grad2_x/y(code << 29) give them, in integer
 * arithmetic without branches or selects, so that the lane loop vectorises. */
HOT_INLINE float code_gx(uint32_t g)
{
    int32_t keep = (int32_t)(g < 6u);
    return (float)((1 - 2 * (int32_t)(g & 1u)) * keep);
}

HOT_INLINE float code_gz(uint32_t g)
{
    int32_t hi = (int32_t)(g >= 6u);
    int32_t neg = hi * (int32_t)(g & 1u) + (1 - hi) * (int32_t)((g >> 1) & 1u);
    int32_t keep = 1 - (int32_t)((g >> 1) == 2u);
    return (float)((1 - 2 * neg) * keep);
}

/* The lattice cell last used by one octave: its corner codes and gradients. */
typedef struct cell_cache {
    int valid;
    tn_u32 cx, cz;
    unsigned code[4]; /* corners (cx + a, cz + b) at index a + 2 b: hash >> 29 */
    float g[8];       /* their gradients: x, z of corner 0, then corner 1, ... */
} cell_cache;

HOT_INLINE void cell_set(cell_cache *c, const tn__fog *f, unsigned o, tn_core_key ko, float fx,
                         float fz)
{
    tn_u32 cx = tn_core_cell(fx), cz = tn_core_cell(fz);
    const tn__fog_lut *l = f->lut;
    unsigned code[4], i;
    if (c->valid && c->cx == cx && c->cz == cz)
        return;
    if (l && o < l->octaves && (uint32_t)((int32_t)cx - l->lo[o]) < l->n[o] &&
        (uint32_t)((int32_t)cz - l->lo[o]) < l->n[o]) {
        uint32_t v = l->code[o][((size_t)(uint32_t)((int32_t)cz - l->lo[o]) << l->shift[o]) +
                                (uint32_t)((int32_t)cx - l->lo[o])];
        for (i = 0; i < 4; i++)
            code[i] = (v >> (3 * i)) & 7u;
    } else {
        for (i = 0; i < 4; i++) {
            tn_u32 x = cx + (i & 1u), z = cz + (i >> 1);
            tn_u32 ox = x - c->cx, oz = z - c->cz; /* wrapping, as the lattice does */
            if (c->valid && ox <= 1u && oz <= 1u)
                code[i] = c->code[ox + 2u * oz];
            else
                code[i] = tn_core_hash2(x, z, ko, f->rounds) >> 29;
        }
    }
    for (i = 0; i < 4; i++) {
        c->code[i] = code[i];
        c->g[2 * i] = code_gx(code[i]);
        c->g[2 * i + 1] = code_gz(code[i]);
    }
    c->cx = cx;
    c->cz = cz;
    c->valid = 1;
}

/* First index e in (k, n] such that sample e (if e < n) has left lattice line fl along one
 * axis: v are that axis' coordinates, vk = v[k] * freq, dv the per-sample increment. The
 * estimate is then corrected on the samples themselves, so it is exact. */
HOT_INLINE uint32_t axis_end(const float *v, uint32_t k, uint32_t n, float freq, float fl,
                             float vk, float dv)
{
    float q;
    uint32_t e;
    if (dv > 0.0f)
        q = ceilf((fl + 1.0f - vk) / dv);
    else if (dv < 0.0f)
        q = floorf((vk - fl) / -dv) + 1.0f;
    else
        q = (float)(n - k);
    if (!(q >= 1.0f))
        q = 1.0f;
    e = q < (float)(n - k) ? k + (uint32_t)q : n;
    while (e > k + 1 && floorf(v[e - 1] * freq) != fl)
        e--;
    while (e < n && floorf(v[e] * freq) == fl)
        e++;
    return e;
}

/* nsum[l] += amp * gradient noise of one cell for the lanes a <= l < e of a block:
 * tn_core_gradient2_mix() with the cell's gradients hoisted. The fixed trip count lets the
 * compiler keep whole vectors; lanes outside [a, e) keep their sum. */
HOT_INLINE void mix_block(const float *restrict xs, const float *restrict zs,
                          float *restrict nsum, uint32_t a, uint32_t e, float freq, float amp,
                          float fx, float fz, const float *g)
{
    const float g0x = g[0], g0z = g[1], g1x = g[2], g1z = g[3];
    const float g2x = g[4], g2z = g[5], g3x = g[6], g3z = g[7];
    uint32_t l;
    for (l = 0; l < BLOCK; l++) {
        float tx = xs[l] * freq - fx, tz = zs[l] * freq - fz;
        float u = tn_core_fade(tx), v = tn_core_fade(tz);
        float n00 = g0x * tx + g0z * tz;
        float n10 = g1x * (tx - 1.0f) + g1z * tz;
        float n01 = g2x * tx + g2z * (tz - 1.0f);
        float n11 = g3x * (tx - 1.0f) + g3z * (tz - 1.0f);
        float n = amp * tn_core_lerp(tn_core_lerp(n00, n10, u), tn_core_lerp(n01, n11, u), v);
        nsum[l] = (l >= a && l < e) ? nsum[l] + n : nsum[l];
    }
}

/* Samples k0 .. k1-1 of one octave, run by run: each lattice cell's gradients once. */
HOT_INLINE void octave_runs(const tn__fog *f, unsigned o, tn_core_key ko, float freq, float amp,
                            const float *restrict xs, const float *restrict zs,
                            float *restrict nsum, uint32_t k0, uint32_t k1, float dx, float dz,
                            cell_cache *c)
{
    uint32_t k = k0;
    while (k < k1) {
        float xk = xs[k] * freq, zk = zs[k] * freq, fx = floorf(xk), fz = floorf(zk);
        uint32_t ex = axis_end(xs, k, k1, freq, fx, xk, dx * freq);
        uint32_t ez = axis_end(zs, k, k1, freq, fz, zk, dz * freq);
        uint32_t e = ex < ez ? ex : ez, b;
        cell_set(c, f, o, ko, fx, fz);
        for (b = k - k % BLOCK; b < e; b += BLOCK)
            mix_block(xs + b, zs + b, nsum + b, k > b ? k - b : 0, e - b < BLOCK ? e - b : BLOCK,
                      freq, amp, fx, fz, c->g);
        k = e;
    }
}

/* One block of one octave, lane by lane: each sample looks its cell up in the table (cells
 * change too often along the ray for runs to pay). The caller checked that the block's cells
 * lie in the table. */
static void octave_lanes(const float *restrict xs, const float *restrict zs,
                             float *restrict nsum, float freq, float amp,
                             const uint32_t *restrict tab, int32_t lo, int shift)
{
    uint32_t l;
    for (l = 0; l < BLOCK; l++) {
        float x = xs[l] * freq, z = zs[l] * freq, fx = floorf(x), fz = floorf(z);
        float tx = x - fx, tz = z - fz;
        float u = tn_core_fade(tx), v = tn_core_fade(tz);
        uint32_t c = tab[(((int32_t)fz - lo) << shift) + ((int32_t)fx - lo)];
        float n00 = code_gx(c & 7u) * tx + code_gz(c & 7u) * tz;
        float n10 = code_gx((c >> 3) & 7u) * (tx - 1.0f) + code_gz((c >> 3) & 7u) * tz;
        float n01 = code_gx((c >> 6) & 7u) * tx + code_gz((c >> 6) & 7u) * (tz - 1.0f);
        float n11 =
            code_gx((c >> 9) & 7u) * (tx - 1.0f) + code_gz((c >> 9) & 7u) * (tz - 1.0f);
        nsum[l] += amp * tn_core_lerp(tn_core_lerp(n00, n10, u), tn_core_lerp(n01, n11, u), v);
    }
}

/* Whether a block's samples (monotonic, so its ends suffice) lie in an octave's table. */
HOT_INLINE int block_in_table(const float *xs, const float *zs, float freq, float lo, float hi)
{
    float x0 = floorf(xs[0] * freq), x1 = floorf(xs[BLOCK - 1] * freq);
    float z0 = floorf(zs[0] * freq), z1 = floorf(zs[BLOCK - 1] * freq);
    return x0 >= lo && x0 <= hi && x1 >= lo && x1 <= hi && z0 >= lo && z0 <= hi && z1 >= lo &&
           z1 <= hi;
}

/* One octave over samples 0 .. n-1 (padded to npad) of a chunk: runs where a cell holds many
 * samples and the lane loop where cells change within a few. Both compute the same operations
 * on the same gradients. */
HOT_INLINE void octave_chunk(const tn__fog *f, unsigned o, float freq, float amp,
                             const float *restrict xs, const float *restrict zs,
                             float *restrict nsum, uint32_t n, uint32_t npad, float dx, float dz,
                             cell_cache *c)
{
    const tn__fog_lut *l = f->lut;
    tn_core_key ko = tn_core_octave_key(f->key, o);
    uint32_t b;
    float crossings = (fabsf(dx) + fabsf(dz)) * freq; /* cell changes per sample, about */
    if (l && o < l->octaves && crossings > LANE_CROSSINGS) {
        const float lo = (float)l->lo[o], hi = (float)(l->lo[o] + (int32_t)l->n[o] - 1);
        for (b = 0; b < npad; b += BLOCK) {
            if (block_in_table(xs + b, zs + b, freq, lo, hi))
                octave_lanes(xs + b, zs + b, nsum + b, freq, amp, l->code[o], l->lo[o],
                             l->shift[o]);
            else
                octave_runs(f, o, ko, freq, amp, xs, zs, nsum, b, b + BLOCK < n ? b + BLOCK : n,
                            dx, dz, c);
        }
        return;
    }
    octave_runs(f, o, ko, freq, amp, xs, zs, nsum, 0, n, dx, dz, c);
}

/* A segment's samples: nfull full steps, then (when rest > 0) the rest's one, whose offset in
 * its step is jrest = jit * rest and whose weight is rest. */
typedef struct seg_plan {
    uint32_t nfull, total;
    float rest, jrest;
} seg_plan;

HOT_INLINE seg_plan plan_of(const tn__seg *s)
{
    seg_plan p;
    p.nfull = seg_count(s);
    p.rest = seg_rest(s, p.nfull);
    p.jrest = s->jit * p.rest;
    p.total = p.nfull + (p.rest > 0.0f);
    return p;
}

/* Noise coordinates, falloff weights and un-normalised fBm sums of samples first .. first+n-1
 * (0 < n <= CHUNK). The arrays are padded to whole blocks with weight 0. */
HOT_INLINE void chunk_noise(const tn__fog *f, const tn__seg *s, const seg_plan *p,
                            uint32_t first, uint32_t n, float *restrict xs, float *restrict zs,
                            float *restrict ws, float *restrict nsum, cell_cache *cc)
{
    const float scale = f->scale, inv_top = 1.0f / TN__FOG_TOP;
    const float dx = s->dt * s->d[0] * scale, dz = s->dt * s->d[2] * scale; /* estimates */
    float amp = 1.0f, freq = 1.0f;
    uint32_t b, l, o, npad = (n + BLOCK - 1) / BLOCK * BLOCK;
    /* Whole blocks, so that the loop has no scalar remainder: padding repeats the last sample
     * (its cell is one the chunk uses anyway) with weight 0. */
    for (b = 0; b < npad; b += BLOCK) {
        for (l = 0; l < BLOCK; l++) {
            uint32_t k = b + l;
            int32_t g = (int32_t)first + (int32_t)(k < n ? k : n - 1);
            int rest = g >= (int32_t)p->nfull; /* the step the segment's end cuts short */
            float u = rest ? (float)(int32_t)p->nfull + p->jrest : (float)g + s->jit;
            float t = s->ta + u * s->dt;
            float y = s->o[1] + t * s->d[1];
            float w = 1.0f - y * inv_top;
            xs[k] = (s->o[0] + t * s->d[0]) * scale;
            zs[k] = (s->o[2] + t * s->d[2]) * scale;
            ws[k] = (w > 0.0f && k < n) ? w * (rest ? p->rest : 1.0f) : 0.0f;
            nsum[k] = 0.0f;
        }
    }
    for (o = 0; o < f->fbm.octaves; o++) {
        octave_chunk(f, o, freq, amp, xs, zs, nsum, n, npad, dx, dz, &cc[o]);
        amp *= f->fbm.gain;
        freq *= f->fbm.lacunarity;
    }
}

int tn__fog_kern_init(tn__fog_kern *k, const tn__fog *f, float dt)
{
    const tn__fog_lut *l = f->lut;
    float amp = 1.0f, freq = 1.0f;
    unsigned o;
    if (!f->ops || !l || f->fbm.octaves > l->octaves)
        return 0;
    k->octaves = f->fbm.octaves;
    k->scale = f->scale;
    k->inv_top = 1.0f / TN__FOG_TOP;
    k->dt = dt;
    for (o = 0; o < f->fbm.octaves; o++) {
        k->freq[o] = freq;
        k->amp[o] = amp;
        k->tab[o] = l->code[o];
        k->tabt[o] = l->codet[o];
        k->lo[o] = l->lo[o];
        k->n[o] = (int32_t)l->n[o];
        k->shift[o] = l->shift[o];
        k->len[o] = 16.0f * dt * f->scale * freq * 1.0001f;
        amp *= f->fbm.gain;
        freq *= f->fbm.lacunarity;
    }
    k->gx16 = l->gx16;
    k->gz16 = l->gz16;
    for (o = 0; o < 16; o++) {
        uint32_t gx, gz;
        memcpy(&gx, &l->gx16[o], sizeof gx);
        memcpy(&gz, &l->gz16[o], sizeof gz);
        k->gxz16[o] = (gx & 0xFFFF0000u) | gz >> 16;
    }
    k->norm = f->fbm.norm;
    k->bias = f->bias;
    k->contrast = f->contrast;
    k->safe_lo = l->safe_lo;
    k->safe_hi = l->safe_hi;
    return 1;
}

/* The kernel's arguments for one segment. */
HOT_INLINE void kseg_of(const tn__fog *f, const tn__fog_kern *k, const tn__seg *s,
                        const seg_plan *p, tn__fog_kseg *a)
{
    a->o[0] = s->o[0];
    a->o[1] = s->o[1];
    a->o[2] = s->o[2];
    a->d[0] = s->d[0];
    a->d[1] = s->d[1];
    a->d[2] = s->d[2];
    a->ta = s->ta;
    a->jit = s->jit;
    a->dt = s->dt;
    a->nfull = p->nfull;
    a->rest = p->rest;
    a->jrest = p->jrest;
    f->ops->prepare(k, a, p->total);
}

/* The lane sums added pairwise, in a fixed order. */
static float pairwise(const float *acc)
{
    float h[LANES / 2];
    unsigned l;
    for (l = 0; l < LANES / 2; l++)
        h[l] = acc[l] + acc[l + LANES / 2];
    return ((h[0] + h[4]) + (h[1] + h[5])) + ((h[2] + h[6]) + (h[3] + h[7]));
}

float tn__fog_depth(const tn__fog *f, const tn__seg *s, float tau_stop, uint64_t *steps)
{
    float xs[CHUNK], zs[CHUNK], ws[CHUNK], nsum[CHUNK];
    float acc[LANES] = {0};
    cell_cache cc[32];
    const float norm = f->fbm.norm, bias = f->bias, contrast = f->contrast;
    const float scale_tau = f->sigma * s->dt;
    const seg_plan p = plan_of(s);
    uint32_t first, k, l, o;
    float tau = 0.0f;
    tn__fog_kern kl;
    tn__fog_kseg ka;
    const tn__fog_kern *kern = f->kern ? f->kern : tn__fog_kern_init(&kl, f, s->dt) ? &kl : NULL;
    if (kern)
        kseg_of(f, kern, s, &p, &ka);
    for (o = 0; o < f->fbm.octaves; o++)
        cc[o].valid = 0;
    for (first = 0; first < p.total; first += CHUNK) {
        uint32_t n = p.total - first < CHUNK ? p.total - first : CHUNK;
        uint32_t npad = (n + BLOCK - 1) / BLOCK * BLOCK, b = 0;
        if (kern) {
            /* The fused kernel, and the portable path in its place for any block it leaves. */
            while ((b = f->ops->blocks16(kern, &ka, first, n, b, acc)) < npad) {
                chunk_noise(f, s, &p, first + b, n - b < BLOCK ? n - b : BLOCK, xs, zs, ws, nsum,
                            cc);
                for (l = 0; l < LANES; l++) {
                    float d = bias + contrast * (nsum[l] * norm);
                    acc[l] += (d > 0.0f ? d : 0.0f) * ws[l];
                }
                b += BLOCK;
            }
        } else {
            chunk_noise(f, s, &p, first, n, xs, zs, ws, nsum, cc);
            for (k = 0; k < npad; k += LANES) {
                for (l = 0; l < LANES; l++) {
                    float d = bias + contrast * (nsum[k + l] * norm);
                    acc[l] += (d > 0.0f ? d : 0.0f) * ws[k + l];
                }
            }
        }
        *steps += n;
        tau = scale_tau * pairwise(acc);
        if (tau >= tau_stop)
            break;
    }
    return tau;
}

/* Entry m of a pack: segment s with its plan, at the stream's end *len moved on to a multiple
 * of the kernel's vector (so that no vector holds two segments). */
static void pack_put(const tn__fog *f, tn__fog_pack *pk, unsigned m, const tn__seg *s,
                     const seg_plan *p, uint32_t *len)
{
    const uint32_t a = f->ops->lanes;
    *len = (*len + a - 1u) / a * a;
    pk->start[m] = *len;
    pk->count[m] = (int32_t)p->total;
    pk->ta[m] = s->ta;
    pk->jit[m] = s->jit;
    pk->o0[m] = s->o[0];
    pk->o1[m] = s->o[1];
    pk->o2[m] = s->o[2];
    pk->d0[m] = s->d[0];
    pk->d1[m] = s->d[1];
    pk->d2[m] = s->d[2];
    pk->nfull[m] = (int32_t)p->nfull;
    pk->rest[m] = p->rest;
    pk->jrest[m] = p->jrest;
    pk->urest[m] = (float)(int32_t)p->nfull + p->jrest; /* as the kernel's block_pos adds them */
    *len += p->total;
}

/* March the m segments s[0 .. m-1] of a pack (1 <= m <= 16) of stream length len: depths into
 * tau[idx[i]]. */
static void pack_run(const tn__fog *f, tn__fog_pack *pk, unsigned m, uint32_t len,
                     const tn__seg *s, const unsigned *idx, float tau_stop, float *tau,
                     uint64_t *steps)
{
    const uint32_t a = f->ops->lanes;
    float acc[16][16];
    unsigned i;
    uint64_t samples = 0;
    len = (len + a - 1u) / a * a;
    for (i = m; i < 16; i++) { /* unused entries: the kernel's vector loads read them */
        pk->ta[i] = pk->jit[i] = pk->o0[i] = pk->o1[i] = pk->o2[i] = 0.0f;
        pk->d0[i] = pk->d1[i] = pk->d2[i] = pk->rest[i] = pk->jrest[i] = pk->urest[i] = 0.0f;
        pk->nfull[i] = pk->count[i] = 0;
        pk->start[i] = len;
    }
    pk->start[16] = len;
    pk->nseg = m;
    pk->dt = f->kern->dt;
    if (!f->ops->pack16(f->kern, pk, acc)) {
        for (i = 0; i < m; i++) /* a cell outside the tables: one by one, with the checks */
            tau[idx[i]] = tn__fog_depth(f, &s[i], tau_stop, steps);
        return;
    }
    for (i = 0; i < m; i++) {
        tau[idx[i]] = f->sigma * s[i].dt * pairwise(acc[i]);
        samples += (uint64_t)pk->count[i];
    }
    *steps += samples;
}

void tn__fog_depth16(const tn__fog *f, const tn__seg *s, unsigned n, float tau_stop, float *tau,
                     uint64_t *steps)
{
    tn__fog_pack pk;
    tn__seg ps[16];
    unsigned idx[16], i, m = 0;
    uint32_t len = 0;
    if (n > 16)
        n = 16;
    for (i = 0; i < n; i++) {
        const seg_plan p = plan_of(&s[i]);
        tau[i] = 0.0f;
        /* longer ones may stop early, chunk by chunk: those march on their own */
        if (!f->kern || p.total > CHUNK || s[i].dt != f->kern->dt) {
            tau[i] = tn__fog_depth(f, &s[i], tau_stop, steps);
            continue;
        }
        if (p.total == 0)
            continue;
        pack_put(f, &pk, m, &s[i], &p, &len);
        ps[m] = s[i];
        idx[m++] = i;
    }
    if (m > 0)
        pack_run(f, &pk, m, len, ps, idx, tau_stop, tau, steps);
}

void tn__fog_rays16(const tn__fog *f, const float *o0, const float *o1, const float *o2,
                    const float *d0, const float *d1, const float *d2, const float *th,
                    unsigned valid, const float *jit, float dt, float inv_dt, float tau_stop,
                    float *tau, uint64_t *steps)
{
    static const float lo[3] = {-TN__FLOOR_HALF, 0.0f, -TN__FLOOR_HALF};
    static const float hi[3] = {TN__FLOOR_HALF, TN__FOG_TOP, TN__FLOOR_HALF};
    tn__seg s[16];
    unsigned idx[16], i, m = 0, hit;
    uint32_t len = 0;
    tn__fog_plan16_out pl;
    tn__fog_pack pk;
    for (i = 0; i < 16; i++)
        tau[i] = 0.0f;
    if (!f->kern || dt != f->kern->dt || !(dt > 0.0f) || !(inv_dt > 0.0f)) {
        /* segment by segment, as tn__fog_clip and tn__fog_depth16 make them */
        for (i = 0; i < 16; i++) {
            s[m].o[0] = o0[i], s[m].o[1] = o1[i], s[m].o[2] = o2[i];
            s[m].d[0] = d0[i], s[m].d[1] = d1[i], s[m].d[2] = d2[i];
            if (!(valid >> i & 1u) || !tn__fog_clip(s[m].o, s[m].d, 0.0f, th[i], &s[m].ta, &s[m].tb))
                continue;
            s[m].dt = dt;
            s[m].inv_dt = inv_dt;
            s[m].jit = jit[i];
            idx[m++] = i;
        }
        {
            float got[16];
            tn__fog_depth16(f, s, m, tau_stop, got, steps);
            for (i = 0; i < m; i++)
                tau[idx[i]] = got[i];
        }
        return;
    }
    /* the clip and the plans of all 16 with vector operations */
    hit = f->ops->plan16(o0, o1, o2, lo, hi, d0, d1, d2, th, valid, jit, dt, inv_dt, &pl);
    for (i = 0; i < 16; i++) {
        seg_plan p;
        tn__seg *q = &s[m];
        if (!(hit >> i & 1u) || pl.total[i] == 0)
            continue;
        q->o[0] = o0[i], q->o[1] = o1[i], q->o[2] = o2[i];
        q->d[0] = d0[i], q->d[1] = d1[i], q->d[2] = d2[i];
        q->ta = pl.ta[i];
        q->tb = pl.tb[i];
        q->dt = dt;
        q->inv_dt = inv_dt;
        q->jit = jit[i];
        if (pl.total[i] > CHUNK) { /* may stop early, chunk by chunk: on its own */
            tau[i] = tn__fog_depth(f, q, tau_stop, steps);
            continue;
        }
        p.nfull = pl.nfull[i];
        p.total = pl.total[i];
        p.rest = pl.rest[i];
        p.jrest = pl.jrest[i];
        pack_put(f, &pk, m, q, &p, &len);
        idx[m++] = i;
    }
    if (m > 0)
        pack_run(f, &pk, m, len, s, idx, tau_stop, tau, steps);
}

void tn__fog_noise(const tn__fog *f, const tn__seg *s, uint32_t first, uint32_t count, float *n)
{
    float xs[CHUNK], zs[CHUNK], ws[CHUNK], nsum[CHUNK];
    cell_cache cc[32];
    uint32_t k, o;
    if (count > CHUNK)
        count = CHUNK;
    if (count == 0)
        return;
    for (o = 0; o < f->fbm.octaves; o++)
        cc[o].valid = 0;
    {
        seg_plan p = plan_of(s);
        chunk_noise(f, s, &p, first, count, xs, zs, ws, nsum, cc);
    }
    for (k = 0; k < count; k++)
        n[k] = nsum[k] * f->fbm.norm;
}
