/* noise_internal.h - noise helpers shared by the point and batch code (and the OpenCL host). */
#ifndef TN_NOISE_INTERNAL_H
#define TN_NOISE_INTERNAL_H

#include "internal.h"

/* The classic fBm block of teanoise_core.h (the fog's; norm computed here, once, on the host). */
tn_core_fbm tn__fbm_of(const tn_noise_params *p);

/* The checks of a noise fill request, in order, with their statuses; shared by every backend so
 * that all of them reject the same requests the same way. */
tn_status tn__noise_request_check(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                                  const float *out);

/* Kind, dims and derivative request usable together (the part of the request check that point
 * functions share). */
tn_status tn__noise_kind_check(const tn_noise_params *p, tn_noise_kind kind, int dims);

/* Cellular noise's parameters (lib/noise_sc.c): their check, and into a base block. */
tn_status tn__cellular_check(const tn_noise_params *p);
void tn__cellular_put(tn_core_base *b, const tn_noise_params *p);

/* The base block of the per-kind point functions: key, rounds, periods, no offsets. */
tn_core_base tn__plain_base(const tn_noise_params *p);

/* Rounds clamped into 1..64. */
unsigned tn__noise_rounds(const tn_noise_params *p);

/* A request in the core's terms: the base kind (TN_CORE_KIND_*), its base block (key, rounds,
 * periods, the grid's cell offsets reduced as tn_core_lcell wants them), the fractal (FBM for
 * TN_NOISE_FBM without a fractal) and the warp. */
typedef struct tn__noise_req {
    tn_u32 kind, dims;
    tn_core_base base;
    tn_core_fractal fractal;
    tn_core_warp warp;
    unsigned derivative; /* 0 value, 1..3 d/dx, d/dy, d/dz */
} tn__noise_req;

/* cell: the grid's offsets (NULL: none). p must pass tn_noise_params_check. */
tn__noise_req tn__noise_req_of(const tn_noise_params *p, tn_noise_kind kind, int dims,
                               const int64_t cell[4]);

/* The sample of a request at (x, y, z, w): value or derivative, exactly as every backend. */
float tn__noise_req_point(const tn__noise_req *r, float x, float y, float z, float w);

#endif
