/*
 * teanoise_cl.h - teanoise's streams and noise written straight into your own OpenCL buffers, on
 * your own cl_context, device and command queue. Nothing is copied to or from the host, and the
 * bytes and floats are those of the host functions (tn_fill_bytes, tn_fill_u32, tn_noise_fill),
 * bit for bit.
 *
 *     tn_cl_program *tp = NULL;
 *     tn_status st = tn_cl_program_create(&tp, context, device, NULL);   build once
 *     if (st != TN_OK)
 *         fprintf(stderr, "%s\n%s\n", tn_strerror(st), tn_cl_program_build_log(tp));
 *     else
 *         st = tn_cl_enqueue_stream(tp, queue, buf, 0, &stream, 0, nbytes, 0, NULL, &ev);
 *     ...                                    your kernels wait for ev, read buf, ...
 *     tn_cl_program_free(tp);                   in every case
 *
 * A tn_cl_program is teanoise's OpenCL program (the kernels that tn_cl_context uses) built for
 * one device of your context. The enqueue functions set the kernels' arguments and enqueue them
 * on your queue; they do not wait for them, flush or finish the queue. They wait for the events
 * in wait[0 .. nwait) and, when done is not NULL, return in *done one event (yours to release)
 * that completes when every byte is written; that holds for in-order and out-of-order queues.
 * Profiling works as usual when the queue has CL_QUEUE_PROFILING_ENABLE.
 *
 * Speed: the bulk of a stream is written by the whole-block kernel (the one tn_cl_bench measures)
 * when the destination lines up with the stream's 8-byte blocks: buf_offset_bytes and
 * offset_bytes equal modulo 8 (both 0 is the usual case). Other byte ranges, and the partial
 * blocks and short runs at the ends of any range, are written by a kernel that stores exactly
 * the requested bytes (slower per byte on GPUs: up to a few thousand bytes at each end, or the
 * whole range when it does not line up). Noise is computed one sample per work-item, as
 * tn_cl_noise_fill does.
 *
 * Thread safety: a program may be used by one thread at a time (OpenCL kernel arguments are
 * shared state); use one program per thread, or a lock. Several programs may share a context.
 * This header needs the OpenCL headers (define CL_TARGET_OPENCL_VERSION as you would for them);
 * programs that include only teanoise.h do not. A library built without OpenCL has these
 * functions too: they return TN_ERR_UNSUPPORTED.
 */
#ifndef TEANOISE_CL_H
#define TEANOISE_CL_H

#ifdef __APPLE__
#include <OpenCL/cl.h>
#else
#include <CL/cl.h>
#endif

#include "teanoise.h"

#ifdef __cplusplus
extern "C" {
#endif

/* teanoise's kernels built for one device of a caller's context (opaque). */
typedef struct tn_cl_program tn_cl_program;

/* Build teanoise's program for `device` of `context` (the context is retained until
 * tn_cl_program_free). options (may be NULL) are appended to the build options: anything your
 * platform takes, except options that change floating-point results (-cl-fast-relaxed-math,
 * -cl-mad-enable, -cl-unsafe-math-optimizations, -cl-finite-math-only, -cl-no-signed-zeros,
 * -cl-denorms-are-zero, -cl-single-precision-constant) and anything naming teanoise's own
 * macros (TN_...).
 * Returns TN_ERR_INVALID_ARGUMENT with *out NULL for a NULL out, context or device or refused
 * options. Otherwise *out is set (NULL only when it could not be allocated: TN_ERR_NOMEM), and
 * the status is TN_OK or why the program cannot be used: TN_ERR_INVALID_ARGUMENT (the device is
 * not one of the context's), TN_ERR_CL_BUILD (the compiler's log in tn_cl_program_build_log),
 * TN_ERR_OPENCL (the failed call in tn_cl_program_last_error), TN_ERR_UNSUPPORTED (a big-endian
 * device), TN_ERR_NOMEM. Such a program only reports: every enqueue on it returns that status.
 * Free *out in every case. A build takes from milliseconds (GPU drivers cache it) to seconds
 * (PoCL): create a program once and reuse it. */
TN_API tn_status tn_cl_program_create(tn_cl_program **out, cl_context context, cl_device_id device,
                               const char *options);

/* Release the program and the context reference it holds; accepts NULL. Commands already
 * enqueued still complete. */
TN_API void tn_cl_program_free(tn_cl_program *p);

/* The compiler's log of the program's build (warnings too, when the compiler gave any); "" when
 * there is none or p is NULL. Owned by p. */
TN_API const char *tn_cl_program_build_log(const tn_cl_program *p);

/* The last failed OpenCL call made for p: its OpenCL error code (0 if none) and, when call is not
 * NULL, its name ("clEnqueueNDRangeKernel", ...; "" if none). tn_cl_error_name() names the code. */
TN_API int tn_cl_program_last_error(const tn_cl_program *p, const char **call);

/* Enqueue the writing of bytes [offset_bytes, offset_bytes + nbytes) of stream s (the bytes
 * tn_fill_bytes() gives) into buf, from byte buf_offset_bytes of buf on; no other byte of buf is
 * written. buf may be a sub-buffer; it must be a buffer of p's context that kernels may write
 * (not CL_MEM_READ_ONLY), and queue a queue of p's context and device. Statuses, checked in this
 * order before anything is enqueued: TN_ERR_INVALID_ARGUMENT for a NULL p, queue or s or an
 * inconsistent wait list (nwait > 0 with wait NULL, or nwait 0 with wait not NULL);
 * TN_ERR_ROUNDS; TN_ERR_OVERFLOW when offset_bytes + nbytes is above 2^64 (block counters wrap
 * as in the core); p's creation status; TN_ERR_INVALID_ARGUMENT for a queue of another context
 * or device; then, unless nbytes is 0, TN_ERR_INVALID_ARGUMENT for a NULL buf, a memory object
 * that is not a buffer, of another context or read-only, or a range past the buffer's end, and
 * TN_ERR_OPENCL when OpenCL refuses a query or an enqueue (tn_cl_program_last_error says which;
 * launches enqueued before such a failure still run). nbytes 0 enqueues nothing, except a marker
 * for *done when done is not NULL. *done is NULL after any failure. */
TN_API tn_status tn_cl_enqueue_stream(tn_cl_program *p, cl_command_queue queue, cl_mem buf,
                               size_t buf_offset_bytes, const tn_stream *s,
                               uint64_t offset_bytes, size_t nbytes, cl_uint nwait,
                               const cl_event *wait, cl_event *done);

/* Words index .. index + n - 1 of stream s (the words tn_fill_u32() gives, native little-endian
 * uint32 in buf) from byte buf_offset_bytes of buf on (any offset; multiples of 4 are the usual
 * uint array). As tn_cl_enqueue_stream, with TN_ERR_OVERFLOW when index + n is above 2^64 or
 * 4 * n does not fit a size_t. */
TN_API tn_status tn_cl_enqueue_u32(tn_cl_program *p, cl_command_queue queue, cl_mem buf,
                            size_t buf_offset_bytes, const tn_stream *s, uint64_t index, size_t n,
                            cl_uint nwait, const cl_event *wait, cl_event *done);

/* A noise image equal to tn_noise_fill(), bit for bit: the float of grid sample (i, j) at float
 * j * g->width + i of the image, which starts at byte buf_offset_bytes of buf, g->width *
 * g->height floats in all; nothing else of buf is written. Every kind, 2D and 3D, tiling.
 * Statuses, in this order: TN_ERR_INVALID_ARGUMENT for a NULL p or queue or an inconsistent wait
 * list; tn_noise_fill()'s checks of np, kind and g, in its order and with its statuses (a NULL
 * buf stands where its NULL out would); p's creation status; TN_ERR_INVALID_ARGUMENT for a queue
 * of another context or device, for buf_offset_bytes not a multiple of 4, and for buf as in
 * tn_cl_enqueue_stream; TN_ERR_OPENCL. */
TN_API tn_status tn_cl_enqueue_noise(tn_cl_program *p, cl_command_queue queue, cl_mem buf,
                              size_t buf_offset_bytes, const tn_noise_params *np,
                              tn_noise_kind kind, const tn_grid *g, cl_uint nwait,
                              const cl_event *wait, cl_event *done);

/* Distributions (teanoise.h's tn_dist): values offset .. offset + n - 1 of d over s, the values
 * tn_fill_dist() gives, as n values of d's type (native little-endian) from byte
 * buf_offset_bytes of buf on, which must be a multiple of the type's size; nothing else of buf is
 * written. Statuses, in this order: TN_ERR_INVALID_ARGUMENT for a NULL p or queue or an
 * inconsistent wait list; tn_fill_dist()'s checks of s, d and the range, in its order and with
 * its statuses (a NULL buf stands where its NULL out would); p's creation status;
 * TN_ERR_INVALID_ARGUMENT for a queue of another context or device; TN_ERR_OVERFLOW when n
 * values do not fit a size_t; TN_ERR_INVALID_ARGUMENT for a misaligned buf_offset_bytes and for
 * buf as in tn_cl_enqueue_stream; TN_ERR_UNSUPPORTED for a double type on a device without
 * cl_khr_fp64; TN_ERR_OPENCL. n 0 enqueues nothing but a marker for *done. */
TN_API tn_status tn_cl_enqueue_dist(tn_cl_program *p, cl_command_queue queue, cl_mem buf,
                                    size_t buf_offset_bytes, const tn_stream *s,
                                    const tn_dist *d, uint64_t offset, size_t n, cl_uint nwait,
                                    const cl_event *wait, cl_event *done);

#ifdef __cplusplus
}
#endif

#endif /* TEANOISE_CL_H */
