/* cl_dist_internal.h - the distributions' kernels on one device, for cl_dist.c's pipeline,
 * tn_cl_enqueue_dist (cl_program.c) and the throughput benchmark (bench/cl_dist_bench.c); not
 * installed. */
#ifndef TN_CL_DIST_INTERNAL_H
#define TN_CL_DIST_INTERNAL_H

#include "cl_internal.h"
#include "dist_internal.h"

/* The kernel of tn_dist.cl that computes dd in program k (created here; the caller releases it)
 * and its work-group size. TN_ERR_UNSUPPORTED: a double type on a device without cl_khr_fp64. */
tn_status tn__cl_dist_kernel(tn__cl_err *err, tn__cl_kern *k, const tn__dist *dd,
                             cl_kernel *kern, size_t *local);

/* Enqueue values first .. first + n - 1 of dd over s on q, written as values from value out0 of
 * buf on; kern from tn__cl_dist_kernel. The event in *done (may be NULL). */
tn_status tn__cl_dist_enqueue(tn__cl_err *err, tn__cl_kern *k, cl_kernel kern, size_t local,
                              cl_command_queue q, const tn__dist *dd, const tn_stream *s,
                              uint64_t first, uint64_t n, cl_mem buf, uint64_t out0,
                              cl_uint nwait, const cl_event *wait, cl_event *done);

#endif
