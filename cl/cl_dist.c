/* cl_dist.c - distributions on OpenCL devices (cl/tn_dist.cl) into host memory, in chunks
 * through the double-buffered pipeline: tn_fill_dist() bit for bit; the kernel helpers that
 * tn_cl_enqueue_dist (cl_program.c, a caller's cl_mem) shares. Built without OpenCL, both calls
 * say TN_ERR_UNSUPPORTED. */
#include <stdlib.h>
#include <string.h>

#include "dist_internal.h"

#if TN_WITH_OPENCL
#include "cl_dist_internal.h"

typedef struct dist_job {
    tn__dist d;
    tn_stream s;
    uint64_t offset; /* index of the request's first value */
    size_t n, per;   /* values in all, values per chunk */
    size_t size;     /* bytes per value */
    cl_kernel *k;    /* per context device (NULL outside the range) */
    size_t *local;   /* work-group size per context device */
} dist_job;

static const char *kernel_name(const tn__dist *d)
{
    switch (d->op) {
    case TN__D_UNIFORM_F32:
    case TN__D_NORMAL_F32:
    case TN__D_EXP_F32:
    case TN__D_INT32_W: return "tn_dist32";
    case TN__D_INT64_W:
    case TN__D_INT64_B: return "tn_dist_i64";
    default: return "tn_dist_f64";
    }
}

tn_status tn__cl_dist_enqueue(tn__cl_err *err, tn__cl_kern *k, cl_kernel kern, size_t local,
                              cl_command_queue q, const tn__dist *dd, const tn_stream *s,
                              uint64_t first64, uint64_t n64, cl_mem buf, uint64_t out064,
                              cl_uint nwait, const cl_event *wait, cl_event *done)
{
    size_t global, items;
    cl_ulong counter = s->counter, first = first64, n = n64, out0 = out064;
    cl_uint op = (cl_uint)dd->op, rounds = s->rounds, a = 0;
    cl_uint4 key;
    memcpy(key.s, s->key.k, sizeof key.s);
    /* work-items: the units touching the range */
    items = tn__dist_vpu(dd) == 2 ? (size_t)((n + (first & 1u) + 1u) / 2u) : (size_t)n;
    global = tn__cl_round_up(items, local);
    if (global == 0)
        return TN_ERR_OVERFLOW;
#define TN_CL_ARG(v) TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(kern, a++, sizeof(v), &(v)))
    TN_CL_ARG(op);
    TN_CL_ARG(counter);
    TN_CL_ARG(first);
    TN_CL_ARG(n);
    TN_CL_ARG(key);
    TN_CL_ARG(rounds);
    if (dd->op <= TN__D_INT32_W) {
        cl_float fa = dd->f[0], fb = dd->f[1], fc = dd->f[2];
        cl_uint lo = (cl_uint)(uint64_t)dd->lo, range = (cl_uint)dd->range;
        TN_CL_ARG(fa);
        TN_CL_ARG(fb);
        TN_CL_ARG(fc);
        TN_CL_ARG(lo);
        TN_CL_ARG(range);
    } else if (dd->op == TN__D_INT64_W || dd->op == TN__D_INT64_B) {
        cl_ulong lo = (cl_ulong)(uint64_t)dd->lo, range = dd->range;
        TN_CL_ARG(lo);
        TN_CL_ARG(range);
    } else {
        cl_double da = dd->d[0], db = dd->d[1], dc = dd->d[2];
        TN_CL_ARG(da);
        TN_CL_ARG(db);
        TN_CL_ARG(dc);
    }
    TN_CL_ARG(out0);
    TN_CL_ARG(buf);
#undef TN_CL_ARG
    TN_CL_TRY(err, "clEnqueueNDRangeKernel",
              clEnqueueNDRangeKernel(q, kern, 1, NULL, &global, &local, nwait, wait, done));
    k->launches++;
    return TN_OK;
}

static tn_status launch(tn_cl_context *ctx, tn__cl_dev *d, const tn__cl_job *job, size_t c,
                        cl_mem buf, cl_uint nwait, const cl_event *wait, cl_event *done)
{
    const dist_job *j = job->data;
    size_t di = (size_t)(d - ctx->dev);
    size_t n = c + 1 == job->nchunks ? j->n - c * j->per : j->per;
    return tn__cl_dist_enqueue(&ctx->err, &d->k, j->k[di], j->local[di], d->qk, &j->d, &j->s,
                               j->offset + (uint64_t)c * j->per, n, buf, 0, nwait, wait, done);
}

static void span(const tn__cl_job *job, size_t c, size_t *src, size_t *len, size_t *dst)
{
    const dist_job *j = job->data;
    size_t n = c + 1 == job->nchunks ? j->n - c * j->per : j->per;
    *src = 0;
    *len = n * j->size;
    *dst = c * j->per * j->size;
}

tn_status tn__cl_dist_kernel(tn__cl_err *err, tn__cl_kern *k, const tn__dist *dd,
                             cl_kernel *kern, size_t *local)
{
    size_t kmax = 0, want = k->fill_local; /* the stream kernels' choice for this device */
    cl_int e;
    *kern = clCreateKernel(k->program, kernel_name(dd), &e);
    if (e == CL_INVALID_KERNEL_NAME) {
        *kern = NULL;
        return TN_ERR_UNSUPPORTED;
    }
    TN_CL_TRY(err, "clCreateKernel", e);
    TN_CL_TRY(err, "clGetKernelWorkGroupInfo",
              clGetKernelWorkGroupInfo(*kern, k->id, CL_KERNEL_WORK_GROUP_SIZE, sizeof kmax, &kmax,
                                       NULL));
    while (want > 1 && want > kmax)
        want /= 2;
    *local = want ? want : 1;
    return TN_OK;
}

tn_status tn_cl_fill_dist(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                          const tn_dist *d, uint64_t offset, void *out, size_t n)
{
    dist_job j;
    tn__cl_job job;
    unsigned first, count, i;
    size_t limit, share;
    tn_status st;
    if (!ctx)
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__dist_request_check(s, d, offset, out, n, &j.d));
    TN_TRY(tn__cl_range(ctx, device, &first, &count));
    if (n == 0)
        return TN_OK;
    TN_TRY(tn__cl_ready(ctx));
    j.s = *s;
    j.offset = offset;
    j.n = n;
    j.size = tn__dist_size(&j.d);
    /* Chunks of whole units (an even number of values), at most an equal share per device. */
    limit = tn__cl_chunk_limit(ctx, first, count) / j.size;
    share = (n + count - 1) / count;
    j.per = (limit < share ? limit : share) & ~(size_t)1;
    if (j.per == 0)
        j.per = 2;
    j.k = calloc(ctx->ndev, sizeof *j.k);
    j.local = calloc(ctx->ndev, sizeof *j.local);
    if (!j.k || !j.local) {
        free(j.k);
        free(j.local);
        return TN_ERR_NOMEM;
    }
    for (i = first, st = TN_OK; i < first + count && st == TN_OK; i++)
        st = tn__cl_dist_kernel(&ctx->err, &ctx->dev[i].k, &j.d, &j.k[i], &j.local[i]);
    if (st == TN_OK) {
        memset(&job, 0, sizeof job);
        job.nchunks = (n + j.per - 1) / j.per;
        job.buf_bytes = j.per * j.size;
        job.launch = launch;
        job.span = span;
        job.data = &j;
        job.out = out;
        job.first = first;
        job.count = count;
        st = tn__cl_run(ctx, &job);
    }
    for (i = 0; i < ctx->ndev; i++)
        if (j.k[i])
            clReleaseKernel(j.k[i]);
    free(j.k);
    free(j.local);
    return st;
}

#else

/* No context can exist in this build: every call is unsupported, as in cl_disabled.c. */
tn_status tn_cl_fill_dist(struct tn_cl_context *ctx, unsigned device, const tn_stream *s,
                          const tn_dist *d, uint64_t offset, void *out, size_t n)
{
    (void)ctx;
    (void)device;
    (void)s;
    (void)d;
    (void)offset;
    (void)out;
    (void)n;
    return TN_ERR_UNSUPPORTED;
}

/* teanoise_cl.h's, with the handles declared as the Khronos headers declare them (this build may
 * have no OpenCL headers), as cl_disabled.c does for the others. */
typedef struct _cl_command_queue *tn__cl_command_queue;
typedef struct _cl_mem *tn__cl_mem;
typedef struct _cl_event *tn__cl_event;
typedef struct tn_cl_program tn_cl_program;
TN_API tn_status tn_cl_enqueue_dist(tn_cl_program *p, tn__cl_command_queue queue, tn__cl_mem buf,
                                    size_t buf_offset_bytes, const tn_stream *s,
                                    const tn_dist *d, uint64_t offset, size_t n, uint32_t nwait,
                                    const tn__cl_event *wait, tn__cl_event *done);

tn_status tn_cl_enqueue_dist(tn_cl_program *p, tn__cl_command_queue queue, tn__cl_mem buf,
                             size_t buf_offset_bytes, const tn_stream *s, const tn_dist *d,
                             uint64_t offset, size_t n, uint32_t nwait, const tn__cl_event *wait,
                             tn__cl_event *done)
{
    (void)p;
    (void)queue;
    (void)buf;
    (void)buf_offset_bytes;
    (void)s;
    (void)d;
    (void)offset;
    (void)n;
    (void)nwait;
    (void)wait;
    if (done)
        *done = NULL;
    return TN_ERR_UNSUPPORTED;
}

#endif
