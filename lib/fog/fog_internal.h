/* fog_internal.h - the fog renderer's internal interfaces; not installed.
 *
 * Units are world units (the scene is the OptiX SDK tutorial's). The fog fills the floor's XZ
 * extent from y = 0 to y = TN__FOG_TOP; its extinction at a point is
 *     sigma * max(0, bias + contrast * n(s x, s z)) * max(0, 1 - y / TN__FOG_TOP)
 * with n the library's 2D gradient noise or fBm (bit-identical to the classic fBm,
 * tn_core_fbm_eval, which teanoise_core.h keeps for the fog). */
#ifndef TN_FOG_INTERNAL_H
#define TN_FOG_INTERNAL_H

#include <stdint.h>

#include "internal.h"
#include "isa.h"
#include "teanoise_render.h"

#define TN__FOG_TOP 2.0f
#define TN__FLOOR_HALF 64.0f /* the floor and the fog span x, z in [-64, 64] */

/* Everything stored in a tn_render_params (opaque in the public header). */
struct tn_render_params {
    uint32_t width, height;
    float eye[3], at[3], vfov;
    int fog, jitter, fog_shadows;
    float step;
    tn_noise_kind noise;
    unsigned octaves;
    float density;
    tn_key key;
    unsigned rounds;
    unsigned spp;
    uint32_t frame, frames; /* camera path position (frames 0: no path) */
    unsigned threads;
    tn_progress progress; /* fn NULL: none */
};

/* Octaves whose lattice gradients over the whole fog box are tabulated (at most 1028^2 cells). */
#define TN__LUT_OCTAVES 6
#define TN__LUT_PAD_ROWS 3

/* The gradient codes (hash >> 29) of every lattice cell over the fog box, per octave: entry
 * (j << shift) + i, i, j < n, holds the codes of corners (lo+i, lo+j), (lo+i+1, lo+j),
 * (lo+i, lo+j+1) and (lo+i+1, lo+j+1) in bits 0-2, 3-5, 6-8, 9-11 (rows 2^shift >= n apart, so
 * that an index is a shift away). A cache of exactly what the hash would give, so that
 * marching costs table loads instead of TEA encryptions. codet is the same table transposed
 * (entry (i << shift) + j), so that a run of cells along z is also one row. Both have
 * TN__LUT_PAD_ROWS zeroed rows and 16 entries before the first row and after the last: the
 * vector kernels load windows of up to 16 entries of up to four rows, which may start up to 15
 * cells and 3 rows before a block's cells and reach as far past them (what lies outside the n
 * cells is never used). */
typedef struct tn__fog_lut {
    unsigned octaves; /* octaves 0 .. octaves-1 have a table */
    int32_t lo[TN__LUT_OCTAVES];
    uint32_t n[TN__LUT_OCTAVES];
    int shift[TN__LUT_OCTAVES];
    uint32_t *code[TN__LUT_OCTAVES];
    uint32_t *codet[TN__LUT_OCTAVES];
    uint32_t *code_mem[TN__LUT_OCTAVES], *codet_mem[TN__LUT_OCTAVES]; /* with the padding */
    float gx16[16], gz16[16]; /* gradient of code c & 7 at index c, c < 16 */
    float safe_lo, safe_hi;   /* x and z (cells of octave 0) whose cells every table holds */
    tn_core_key key; /* what it was built for */
    tn_u32 rounds;
    float scale;
} tn__fog_lut;

/* The fog field, as the marcher reads it. */
typedef struct tn__fog {
    tn_core_key key;
    tn_u32 rounds;
    tn_core_fbm fbm; /* octaves 1 is plain gradient noise: fBm of one octave equals it */
    float scale;     /* lattice cells per world unit */
    float sigma;     /* extinction (per unit) at density 1 */
    float bias, contrast;
    const tn__fog_lut *lut; /* NULL: hash every cell */
    const struct tn__fog_kern *kern; /* the vector kernels' fixed arguments, or NULL */
    const struct tn__march_ops *ops; /* the variant's kernels; NULL: the portable path alone */
} tn__fog;

/* The variant the core library runs (tn_isa_name()) as an isa.h value, and whether a variant is
 * built into the core and runnable here (tn_isa_available()); the render library's kernels of
 * that variant then run, where it holds them. */
tn__isa tn__fog_isa(void);
int tn__fog_isa_runs(tn__isa isa);

/* f for p, with the active variant's kernels (tn__fog_isa()). */
void tn__fog_from_params(tn__fog *f, const struct tn_render_params *p);

/* Build (or keep, when it already matches f) the lattice table for f; l starts zeroed. */
tn_status tn__fog_lut_update(tn__fog_lut *l, const tn__fog *f);
void tn__fog_lut_free(tn__fog_lut *l);

/* The vector kernels' fixed arguments for f (its lut set) at step dt; 0 when they cannot run (the
 * scalar variant, or an octave without a table). A frame makes them once and points f->kern at
 * them; without, the marcher makes them per segment. */
struct tn__fog_kern;
int tn__fog_kern_init(struct tn__fog_kern *k, const tn__fog *f, float dt);

/* A fog segment from ta to tb cut into full steps of dt and the rest. Full step i holds one
 * sample at t_i = ta + ((float)i + jit) * dt; the rest r * dt (0 <= r < 1), if any, holds one
 * at ta + ((float)n + jit * r) * dt, weighted r. Position p = o + t * d (each operation rounded
 * to float, in that order), noise coordinates (p.x * scale, p.z * scale). */
typedef struct tn__seg {
    float o[3], d[3];
    float ta, tb, dt, jit;
    float inv_dt; /* 1 / dt, or 0 to have it computed */
} tn__seg;

/* The number n of full steps: those that end at or before tb. */
uint32_t tn__seg_count(const tn__seg *s);
/* The rest r = (tb - (ta + n * dt)) * inv_dt after n full steps, in steps (0 <= r <= 1). */
float tn__seg_rest(const tn__seg *s, uint32_t n);

/* Optical depth of a segment: sigma * dt * (the samples' densities, each times its weight),
 * summed in a fixed order (16 interleaved partial sums, then pairwise). Marching stops after
 * the chunk in which the depth reaches tau_stop (transmittance is then negligible). Adds the
 * samples taken to *steps. */
float tn__fog_depth(const tn__fog *f, const tn__seg *s, float tau_stop, uint64_t *steps);

/* tau[i] = tn__fog_depth(f, &s[i], tau_stop, steps) for i < n <= 16, bit for bit: segments of
 * one chunk or less at the frame's step go through the vector kernel together. */
void tn__fog_depth16(const tn__fog *f, const tn__seg *s, unsigned n, float tau_stop, float *tau,
                     uint64_t *steps);

/* The optical depth along 16 rays from (o0[i], o1[i], o2[i]) in directions (d0[i], d1[i],
 * d2[i]) over t in [0, th[i]] at step dt (inv_dt = 1 / dt), jitter jit[i]: tau[i] is what
 * tn__fog_clip and then tn__fog_depth give, bit for bit, for the lanes of `valid` (bit i: lane
 * i); 0 elsewhere. The clip and the step counts of all 16 are vector operations where the
 * kernel runs. */
void tn__fog_rays16(const tn__fog *f, const float *o0, const float *o1, const float *o2,
                    const float *d0, const float *d1, const float *d2, const float *th,
                    unsigned valid, const float *jit, float dt, float inv_dt, float tau_stop,
                    float *tau, uint64_t *steps);

/* The noise value n of samples first .. first + count - 1 of a segment (count <= 256), by the
 * marcher's cached evaluation: for the tests, which compare it with the classic fBm (tn_core_fbm_eval). */
void tn__fog_noise(const tn__fog *f, const tn__seg *s, uint32_t first, uint32_t count, float *n);

/* Clip the ray o + t d, t in [t0, t1], to the fog box; returns 0 when it misses it. */
int tn__fog_clip(const float o[3], const float d[3], float t0, float t1, float *ta, float *tb);

/* The camera path: frame i of n orbits the eye about the vertical axis through at. */
void tn__path_eye(const float eye[3], const float at[3], uint32_t frame, uint32_t frames,
                  float out[3]);

#endif
