/* noise_internal.h - noise helpers shared by the point and batch code (and the OpenCL host). */
#ifndef TN_NOISE_INTERNAL_H
#define TN_NOISE_INTERNAL_H

#include "internal.h"

/* The fBm block of teanoise_core.h for these parameters (norm computed here, once, on the host). */
tn_core_fbm tn__fbm_of(const tn_noise_params *p);

/* Grid limits of tn_noise_fill (and of every backend's noise fill). */
#define TN_GRID_SIDE_MAX ((uint32_t)1 << 24)
#define TN_GRID_SAMPLES_MAX ((uint64_t)1 << 34)

/* The checks of a noise fill request, in order, with their statuses; shared by every backend so
 * that all of them reject the same requests the same way. */
tn_status tn__noise_request_check(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                                  const float *out);

/* The cellular block of teanoise_core.h, and the check of its parameters (lib/noise_sc.c). */
tn_core_cellular tn__cellular_of(const tn_noise_params *p);
tn_status tn__cellular_check(const tn_noise_params *p);

/* One tile of simplex or cellular noise through the vector kernels kv (lib/noise_fill_sc.c):
 * columns i0..i0 + n (n <= 1024), rows r0..r1 of g into out. 0: the tile must use the point
 * functions (nothing written). */
struct tn__kern;
int tn__sc_tile(const struct tn__kern *kv, tn_noise_kind kind, const tn_grid *g,
                tn_core_key key, tn_u32 rounds, tn_u32 period, tn_core_cellular c, float *out,
                size_t i0, size_t n, size_t r0, size_t r1);

/* Rounds clamped into 1..64. */
unsigned tn__noise_rounds(const tn_noise_params *p);

#endif
