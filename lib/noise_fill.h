/* noise_fill.h - the batch fill's per-kind interface: what a kind's tile kernel gets and does.
 *
 * tn_noise_fill cuts the image into tiles (TN__TILE_W x TN__TILE_H samples) dealt to threads.
 * A kind with a fast path supplies one function, its octave kernel, in the table of
 * lib/noise_fill.c (tn__octave_kernels[kind]); it computes ONE octave of the base kind over a
 * tile, for any base block (key, periods, cell offsets) and frequency, so the fill drives every
 * fractal over it: fBm straight into the output (TN__PUT_FIRST, then TN__PUT_ADD with the
 * octave's amplitude), other fractals through a per-tile buffer (TN__PUT_STORE) combined as
 * tn_core_fractal_eval does. Kinds without a kernel (NULL), domain warp and derivatives are
 * computed sample by sample with teanoise_core.h's functions. Whatever a kernel writes must
 * equal teanoise_core.h's base function bit for bit on every vector variant (tests/test_noise).
 */
#ifndef TN_NOISE_FILL_H
#define TN_NOISE_FILL_H

#include "isa.h"
#include "noise_internal.h"

#define TN__TILE_W 1024
#define TN__TILE_H 32
/* Scratch memory each tile kernel call may use (one block per tile, 64-byte aligned). */
#define TN__TILE_SCRATCH ((size_t)640 * 1024)

typedef struct tn__tile {
    const tn_grid *g;      /* the grid: sample (i, j) at x0 + (float)i * dx, y0 + (float)j * dy */
    tn_u32 dims;           /* 2, 3 or 4 (z, w from the grid) */
    const tn__kern *kv;    /* the vector variant's kernels (never NULL here) */
    size_t i0, n, r0, r1;  /* columns i0 .. i0 + n - 1, rows r0 .. r1 - 1 */
    float *out;            /* sample (i, r) of the tile at out[(r - r0) * stride + (i - i0)] */
    size_t stride;
    void *scratch;         /* TN__TILE_SCRATCH bytes */
} tn__tile;

/* One octave of a base kind over the tile: the base function at (x, y, z, w) * freq under base
 * b, landing as `mode` says (TN__PUT_STORE: v; TN__PUT_FIRST: 0.0f + amp * v; TN__PUT_ADD:
 * out + amp * v). Returns 0, having written nothing, if this tile does not suit the kernel
 * (irregular grids, exotic wrap-around); the fill then computes it sample by sample. */
typedef int (*tn__octave_fn)(const tn__tile *t, tn_core_base b, float freq, float amp,
                             int mode);

/* ---- lattice columns, shared by the lattice kinds' kernels (lib/noise_fill_cols.c) ---- */

/* Lattice columns a tile may span before it is cheaper to evaluate samples one by one. */
#define TN__MAX_SPAN (4 * TN__TILE_W + 8)
/* Row arrays have this many spare entries, so a kernel may load two vectors of 16 lanes from
 * any slot of the span (what it loads past the span it never uses). */
#define TN__PAD 32
#define TN__SPAN_CAP (TN__MAX_SPAN + 1 + TN__PAD)

/* The column data of one octave: per sample its offset, fade, squares and slot; per slot the
 * lattice column (cell offset and wrap applied). */
typedef struct tn__cols {
    float tx[TN__TILE_W], u[TN__TILE_W], tx2[TN__TILE_W], sx2[TN__TILE_W];
    int32_t slot[TN__TILE_W];
    tn_u32 cellx[TN__SPAN_CAP];
} tn__cols;

/* Set up the columns of the tile's samples at x * freq on an axis with cell offset `off` and
 * tiling `period`, and the row descriptor that points at them. Returns the number of slots
 * (distinct lattice columns + 1 for the right neighbours), or 0 if the tile must use points. */
int tn__lattice_cols(tn__cols *c, tn__row *row, const tn__tile *t, float freq, tn_u32 off,
                     tn_u32 period);

/* Row j's lattice axis at y * freq: cells y0, y1 and offset ty. */
tn_core_axis tn__lattice_row(const tn__tile *t, size_t j, float freq, tn_u32 off, tn_u32 period);

/* The kinds' kernels (lib/noise_fill_<kind>.c). */
int tn__octave_gradient(const tn__tile *t, tn_core_base b, float freq, float amp, int mode);
int tn__octave_value(const tn__tile *t, tn_core_base b, float freq, float amp, int mode);
int tn__octave_simplex(const tn__tile *t, tn_core_base b, float freq, float amp, int mode);
int tn__octave_cellular(const tn__tile *t, tn_core_base b, float freq, float amp, int mode);

#endif
