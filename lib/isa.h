/* isa.h - vector variants of the hot kernels and the one run-time choice between them.
 *
 * Every kernel source under lib/kern/ is written once in GCC vector extensions (simd.h) and
 * compiled once per variant the build targets; each compilation defines one tn__kern table.
 * The scalar variant is the reference: the plain teanoise_core.h functions, no table. */
#ifndef TN_ISA_H
#define TN_ISA_H

#include <stddef.h>
#include <stdint.h>

#include "teanoise_core.h"

typedef enum tn__isa {
    TN__ISA_SCALAR = 0,
    TN__ISA_BASELINE = 1, /* x86-64 baseline (SSE2) */
    TN__ISA_AVX2 = 2,     /* x86-64-v3 */
    TN__ISA_AVX512 = 3,   /* x86-64-v4 */
    TN__ISA_NEON = 4,     /* AArch64 Advanced SIMD */
    TN__ISA_COUNT = 5
} tn__isa;

/* What a noise row kernel reads: per sample i < n its slot (lattice column, counted from the
 * row data's first entry), its offset in the cell, its fade and squares; per slot the lattice
 * data of the row(s). Slot arrays hold at least 2 * 16 entries past the last slot used. mono:
 * the slots never decrease or never increase along the row, so a block's first and last sample
 * bound it. */
typedef struct tn__row {
    size_t n;
    const int32_t *slot;
    const float *tx, *u;
    const float *tx2, *sx2; /* tx * tx and (tx - 1) * (tx - 1) */
    int mono;
} tn__row;

/* How a value lands in the output: stored, or as fBm's running sum sum += amp * v, where the
 * first octave starts from 0.0f exactly as tn_core_fbm_eval does. */
enum { TN__PUT_STORE = 0, TN__PUT_FIRST = 1, TN__PUT_ADD = 2 };

struct tn__dist;

/* Simplex noise's lattice box for a tile: lattice point (i, j[, l]) at index (i - imin) +
 * (j - jmin) w + (l - lmin) w h holds its lattice hash m (tn_core_lhash) and, in 2D, its
 * gradient gx, gy (tn_core_sgrad2_x/y of m); key and rounds for the samples the kernels leave
 * to teanoise_core.h. */
typedef struct tn__sbox {
    const tn_u32 *m;
    const float *gx, *gy;
    int32_t imin, jmin, lmin, w, h;
    tn_core_key key;
    tn_u32 rounds;
} tn__sbox;

/* Cellular noise along one pixel row: per sample i < n its slot (the column of its cell in the
 * row arrays, >= 1, with a column on either side) and offset tx; per lattice row r < nrows
 * (3 in 2D, 9 in 3D, in the candidates' order: dz outer, dy inner) and column the feature
 * point's x offset ox (0.5 + jitter (u - 0.5)), the rest of the distance (the y [and z]
 * terms, joined) and the cell's value hash. mono as in tn__row; scale is
 * tn_core_cellular_scale. Row arrays have 2 * 16 entries past the last column. */
typedef struct tn__crow {
    size_t n;
    const int32_t *slot;
    const float *tx;
    int mono, nrows;
    const float *ox[9], *rest[9];
    const tn_u32 *val[9];
    tn_u32 metric, ret, dims;
    float scale;
    tn_core_cellular cell;
} tn__crow;

/* The kernels of one variant. */
typedef struct tn__kern {
    tn__isa isa;
    /* Blocks per stream step. */
    unsigned (*stream_step_blocks)(void);
    /* steps * stream_step_blocks() blocks of counters (lo + i, hi), into out (2 words a block);
     * lo + steps * stream_step_blocks() must not wrap. nt: streaming stores (out 64-byte
     * aligned). */
    void (*stream_steps)(uint32_t *out, uint32_t lo, uint32_t hi, size_t steps, tn_core_key k,
                         unsigned rounds, int nt);
    /* ---- noise (lib/kern/noise_k.c; driven by lib/noise_fill_<kind>.c) ---- */
    /* out[q] = the lattice hash tn_core_lmix(tn_core_tea(cellx[q], y, k, rounds).y) for q < n
     * (z and w already folded into k, as tn_core_lhash does). */
    void (*hash_row)(tn_u32 *out, const tn_u32 *cellx, int n, tn_u32 y, tn_core_key k,
                     tn_u32 rounds);
    /* gx[q], gy[q] = tn_core_igrad2_x/y(h[q]); v[q] = tn_core_hash_value(h[q]). */
    void (*grad2_decode)(float *gx, float *gy, const tn_u32 *h, int n);
    void (*value_decode)(float *v, const tn_u32 *h, int n);
    /* Per sample the terms of 2D gradient noise that do not depend on the pixel row: c[0..3] =
     * gx * (tx or tx - 1) of corners 00 10 01 11, c[4..7] their y gradients, from the gradient
     * rows g[0] = gx0, g[1] = gy0 (lower lattice row), g[2] = gx1, g[3] = gy1. */
    void (*grad2_cols)(const tn__row *r, const float *const g[4], float *const c[8]);
    /* A row of 2D gradient noise (tn_core_gradient2_sum) at row offset ty from those terms,
     * or straight from the gradient rows. */
    void (*grad2_rowc)(const tn__row *r, float *out, const float *const c[8], float ty,
                       float amp, int mode);
    void (*grad2_row)(const tn__row *r, float *out, const float *const g[4], float ty,
                      float amp, int mode);
    /* A row of 3D gradient noise (tn_core_gradient3_wsum, scaled) from the hash rows h[0]
     * (y0, z0), h[1] (y1, z0), h[2] (y0, z1), h[3] (y1, z1). */
    void (*grad3_row)(const tn__row *r, float *out, const tn_u32 *const h[4], float ty,
                      float tz, float amp, int mode);
    /* a[i] = lerp(v[slot], v[slot + 1], u[i]) of one value row. */
    void (*value_cols)(const tn__row *r, const float *v, float *a);
    /* Value noise from x-lerped rows: lerp(a0, a1, fy), or with a[2] non-NULL (3D)
     * lerp(lerp(a0, a1, fy), lerp(a2, a3, fy), fz). */
    void (*value_rowc)(size_t n, float *out, const float *const a[4], float fy, float fz,
                       float amp, int mode);
    /* Simplex (lib/kern/noise_sc_k.c): out[i] = tn_core_simplex2(xs[i], y) for i < n (3D:
     * tn_core_simplex3(xs[i], y, z)), the corners' data from box b. */
    void (*simplex2_row)(float *out, const float *xs, size_t n, float y, const tn__sbox *b);
    void (*simplex3_row)(float *out, const float *xs, size_t n, float y, float z,
                         const tn__sbox *b);
    /* Cellular: out[i] = the cellular noise of sample i of row c. */
    void (*cellular_row)(float *out, const tn__crow *c);

    /* ---- distributions (lib/kern/dist_k.c) ---- */
    /* nunits whole units of d (dist_internal.h) from block b on (modulo 2^64), their values
     * into out: what tn__dist_unit gives unit by unit. */
    void (*dist_units)(const struct tn__dist *d, void *out, uint64_t b, size_t nunits,
                       tn_core_key k, unsigned rounds);
} tn__kern;

extern const tn__kern tn__kern_baseline, tn__kern_avx2, tn__kern_avx512, tn__kern_neon;

const char *tn__isa_name(tn__isa isa);
/* Compiled into this library. */
int tn__isa_built(tn__isa isa);
/* Compiled in and runnable on this CPU. */
int tn__isa_runs(tn__isa isa);
/* The variant in use: TEANOISE_ISA when set (and runnable), else the best runnable one. */
tn__isa tn__isa_active(void);
/* The active variant's kernels; NULL for scalar. */
const tn__kern *tn__kern_active(void);

#endif
