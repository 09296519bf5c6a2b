/* fog_kern.h - the marcher's vector kernels (lib/fog/kern/march_k.c, written once in GCC vector
 * extensions and compiled per variant, lib/isa.h) and what they read. The scalar variant has no
 * kernels: the marcher's portable path (march.c) is the reference they equal bit for bit. */
#ifndef TN_FOG_FOG_KERN_H
#define TN_FOG_FOG_KERN_H

#include <stdint.h>

#include "isa.h"

/* What the fused block kernel needs of the fog field: fixed for a frame. */
typedef struct tn__fog_kern {
    unsigned octaves;              /* at most 16, every one with a table */
    float freq[16], amp[16];       /* per octave, as the fBm loop makes them */
    const uint32_t *tab[16];       /* per octave: the lattice table, its first cell, its side */
    const uint32_t *tabt[16];      /* and the transposed table (tn__fog_lut's codet) */
    int32_t lo[16], n[16], shift[16];
    const float *gx16, *gz16;
    /* both components of code c & 7's gradient at index c < 16: x's float encoding in the upper
     * half, z's upper half in the lower (components are -1, 0 or 1, whose lower halves are 0) */
    uint32_t gxz16[16];
    float norm, bias, contrast;
    float scale, inv_top;   /* noise cells per unit, 1 / fog height */
    float safe_lo, safe_hi; /* x and z (in cells of octave 0) that every table covers */
    float dt, len[16];      /* a step, and 16 of them in cells of each octave (with slack) */
} tn__fog_kern;

/* What it needs of one segment (tn__seg and its plan). */
typedef struct tn__fog_kseg {
    float o[3], d[3], ta, jit, dt;
    uint32_t nfull;    /* full steps; sample nfull is the rest's */
    float rest, jrest; /* the rest's weight and its offset in its step */
    /* set by the kernels' prepare: per octave, how blocks fetch corner codes, and how far below
     * a block's first cell its cells may reach along x and z */
    int mode[16];
    int32_t offx[16], offz[16];
} tn__fog_kseg;

/* Up to 16 segments of one step dt whose samples go through the kernel as one stream, one
 * after another, so that few lanes are padding and the set-up is shared: segment s holds stream
 * samples start[s] .. start[s] + count[s] - 1 (at most 256 of them, one chunk), then padding up
 * to start[s + 1], a multiple of the kernel's vector (tn__march_ops.lanes), so that no vector
 * holds two segments. The fields are the segments' tn__fog_kseg ones side by side; entries nseg
 * .. 15 are zero (vector loads read them). */
typedef struct tn__fog_pack {
    unsigned nseg;      /* 1 .. 16 */
    uint32_t start[17]; /* start[nseg]: the stream's length */
    int32_t count[16];
    float dt;
    float ta[16], jit[16], o0[16], o1[16], o2[16], d0[16], d1[16], d2[16], rest[16], jrest[16];
    int32_t nfull[16];
    float urest[16]; /* (float)nfull + jrest: where the rest's sample lies, in steps */
} tn__fog_pack;

/* Per lane of 16 rays, what tn__fog_clip, tn__seg_count and tn__seg_rest give. */
typedef struct tn__fog_plan16_out {
    float ta[16], tb[16], rest[16], jrest[16];
    uint32_t nfull[16], total[16]; /* total: nfull, plus one when rest > 0 */
} tn__fog_plan16_out;

/* One variant's marcher kernels. */
typedef struct tn__march_ops {
    tn__isa isa;
    unsigned lanes; /* of a vector: where the segments of a tn__fog_pack start */
    /* Plan the block kernel for a segment of `total` samples, once the fields of a above mode
     * are set. */
    void (*prepare)(const tn__fog_kern *k, tn__fog_kseg *a, uint32_t total);
    /* The whole per-sample pipeline for blocks b, b+16, ... of a chunk of samples first ..
     * first + count - 1 (b a multiple of 16, below the padded count): positions, every octave
     * of the noise, the density, and acc[l] += density * falloff for lane l, block after block,
     * with the operations of the portable path. Stops at the first block with a cell outside a
     * table and returns its start (the padded count when all were done); that block is then the
     * caller's, which keeps the order of the sums. */
    uint32_t (*blocks16)(const tn__fog_kern *k, const tn__fog_kseg *a, uint32_t first,
                         uint32_t count, uint32_t b, float acc[16]);
    /* acc[s]: segment s's 16 lane sums, equal to what blocks16 leaves for it; 0 when a cell
     * lies outside a table (acc is then of no use). */
    int (*pack16)(const tn__fog_kern *k, const tn__fog_pack *p, float acc[16][16]);
    /* Sixteen rays from o0/o1/o2[i], clipped to the box lo..hi over t in [0, th[i]] and cut
     * into steps of dt > 0 (inv_dt = 1 / dt) with jitter jit[i]: per lane what tn__fog_clip,
     * tn__seg_count and tn__seg_rest give, bit for bit. Returns the lanes of `valid` (bit i:
     * lane i) that meet the box; the other lanes' plans are of no use. */
    unsigned (*plan16)(const float *o0, const float *o1, const float *o2, const float lo[3],
                       const float hi[3], const float *d0, const float *d1, const float *d2,
                       const float *th, unsigned valid, const float *jit, float dt,
                       float inv_dt, tn__fog_plan16_out *out);
} tn__march_ops;

extern const tn__march_ops tn__march_ops_baseline, tn__march_ops_avx2, tn__march_ops_avx512,
    tn__march_ops_neon;

/* A variant's kernels: NULL for scalar, and for variants not built in or that this CPU cannot
 * run. */
const tn__march_ops *tn__march_ops_for(tn__isa isa);

#endif
