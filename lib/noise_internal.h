/* noise_internal.h - noise helpers shared by the point and batch code (and the OpenCL host). */
#ifndef TN_NOISE_INTERNAL_H
#define TN_NOISE_INTERNAL_H

#include "internal.h"

/* The fBm block of teanoise_core.h for these parameters (norm computed here, once, on the host). */
tn_core_fbm tn__fbm_of(const tn_noise_params *p);

/* The checks of a noise fill request, in order, with their statuses; shared by every backend so
 * that all of them reject the same requests the same way. */
tn_status tn__noise_request_check(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                                  const float *out);

/* Rounds clamped into 1..64. */
unsigned tn__noise_rounds(const tn_noise_params *p);

#endif
