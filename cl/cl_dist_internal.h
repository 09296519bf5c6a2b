/* cl_dist_internal.h - the distributions' kernels on one device, for cl_dist.c's pipeline and
 * the throughput benchmark (bench/cl_dist_bench.c); not installed. */
#ifndef TN_CL_DIST_INTERNAL_H
#define TN_CL_DIST_INTERNAL_H

#include "cl_internal.h"
#include "dist_internal.h"

/* The kernel of tn_dist.cl that computes dd on d (created here; the caller releases it) and its
 * work-group size. TN_ERR_UNSUPPORTED: a double type on a device without cl_khr_fp64. */
tn_status tn__cl_dist_kernel(tn_cl_context *ctx, tn__cl_dev *d, const tn__dist *dd,
                             cl_kernel *k, size_t *local);

/* Enqueue values first .. first + n - 1 of dd over s into buf (from its start) on d's kernel
 * queue, k from tn__cl_dist_kernel; the event in *done (may be NULL). */
tn_status tn__cl_dist_enqueue(tn_cl_context *ctx, tn__cl_dev *d, cl_kernel k, size_t local,
                              const tn__dist *dd, const tn_stream *s, uint64_t first,
                              uint64_t n, cl_mem buf, cl_uint nwait, const cl_event *wait,
                              cl_event *done);

#endif
