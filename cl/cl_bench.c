/* cl_bench.c - kernel-only throughput, timed by profiling events: the stream kernels and the
 * store baseline, one big launch or many small ones queued without waiting, a launch per call
 * or several calls per launch of the batch kernel (tn_cl_batch's). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <time.h>

#include "cl_internal.h"

#define TN_CL_BENCH_QUEUES 8

typedef struct bench_dev {
    tn__cl_dev *d;
    cl_command_queue q[TN_CL_BENCH_QUEUES]; /* q[0] is the device's own kernel queue */
    cl_mem buf;
    cl_mem *region; /* sub-buffers, one per call region */
    size_t nregions;
    size_t ncalls;    /* calls on this device */
    size_t batch;     /* calls per launch */
    cl_uint *table;   /* batch mode: every call's request */
    cl_mem desc;      /* and on the device */
    cl_event up;      /* its upload in the timed run */
    cl_event *ev;     /* the timed launches' events */
    cl_ulong start, end; /* earliest START, latest END */
} bench_dev;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static size_t launches_of(const bench_dev *b)
{
    return (b->ncalls + b->batch - 1) / b->batch;
}

static tn_status setup(tn_cl_context *ctx, bench_dev *b, unsigned nq, size_t call_bytes)
{
    uint64_t fit = b->d->info.max_alloc;
    size_t i, calls = b->ncalls ? b->ncalls : 1;
    cl_int e;
    if (b->d->info.global_mem / 2 < fit)
        fit = b->d->info.global_mem / 2;
    b->nregions = (size_t)(fit / call_bytes);
    if (b->nregions == 0)
        return TN_ERR_OVERFLOW;
    if (b->nregions > calls)
        b->nregions = calls;
    if (b->batch > b->nregions)
        b->batch = b->nregions; /* a launch writes regions 0 .. batch - 1 */
    b->q[0] = b->d->qk;
    for (i = 1; i < nq; i++) {
        b->q[i] = clCreateCommandQueue(b->d->context, b->d->k.id, CL_QUEUE_PROFILING_ENABLE, &e);
        TN_CL_TRY(&ctx->err, "clCreateCommandQueue", e);
    }
    b->buf = clCreateBuffer(b->d->context, CL_MEM_READ_WRITE, b->nregions * call_bytes, NULL, &e);
    TN_CL_TRY(&ctx->err, "clCreateBuffer", e);
    b->region = calloc(b->nregions, sizeof *b->region);
    b->ev = calloc(calls, sizeof *b->ev);
    b->table = calloc(calls, TN_CL_REQ_WORDS * sizeof *b->table);
    if (!b->region || !b->ev || !b->table)
        return TN_ERR_NOMEM;
    for (i = 0; i < b->nregions; i++) {
        cl_buffer_region r;
        r.origin = i * call_bytes;
        r.size = call_bytes;
        b->region[i] = clCreateSubBuffer(b->buf, CL_MEM_READ_WRITE, CL_BUFFER_CREATE_TYPE_REGION,
                                         &r, &e);
        TN_CL_TRY(&ctx->err, "clCreateSubBuffer", e);
    }
    if (b->batch > 1) {
        b->desc = clCreateBuffer(b->d->context, CL_MEM_READ_ONLY,
                                 calls * TN_CL_REQ_WORDS * sizeof(cl_uint), NULL, &e);
        TN_CL_TRY(&ctx->err, "clCreateBuffer", e);
    }
    b->start = (cl_ulong)-1;
    b->end = 0;
    return TN_OK;
}

static void teardown(bench_dev *b, unsigned nq)
{
    size_t i;
    for (i = 0; i < nq; i++)
        if (b->q[i])
            clFinish(b->q[i]);
    for (i = 1; i < nq; i++)
        if (b->q[i])
            clReleaseCommandQueue(b->q[i]);
    if (b->region)
        for (i = 0; i < b->nregions; i++)
            if (b->region[i])
                clReleaseMemObject(b->region[i]);
    if (b->ev)
        for (i = 0; i < b->ncalls; i++)
            if (b->ev[i])
                clReleaseEvent(b->ev[i]);
    if (b->up)
        clReleaseEvent(b->up);
    if (b->desc)
        clReleaseMemObject(b->desc);
    if (b->buf)
        clReleaseMemObject(b->buf);
    free(b->region);
    free(b->ev);
    free(b->table);
}

static tn_status call_size(tn_cl_context *ctx, const tn__cl_dev *d, uint64_t want, size_t *out)
{
    cl_uint align_bits = 0;
    size_t m = d->k.fill_local * d->k.bpw * 8, align;
    TN_CL_TRY(&ctx->err, "clGetDeviceInfo",
              clGetDeviceInfo(d->k.id, CL_DEVICE_MEM_BASE_ADDR_ALIGN, sizeof align_bits,
                              &align_bits, NULL));
    align = align_bits / 8 ? align_bits / 8 : 1;
    while (m % align != 0)
        m *= 2; /* both are powers of two */
    if (want > SIZE_MAX - m)
        return TN_ERR_OVERFLOW;
    *out = tn__cl_round_up((size_t)want, m);
    return TN_OK;
}

/* Batch mode: every call's request (call k of this device, number di of count, is call
 * k * count + di of the run, whose blocks follow the previous call's; it starts at work-group
 * k % B times a call's of its launch), uploaded: blocking for the warm-up, else with its event
 * in b->up, timed. */
static tn_status upload(tn_cl_context *ctx, bench_dev *b, unsigned di, unsigned count,
                        const tn_cl_bench_params *p, size_t call_bytes, int timed)
{
    uint64_t blocks = call_bytes / 8, groups = blocks / (b->d->k.fill_local * b->d->k.bpw);
    size_t k;
    if (b->batch <= 1 || b->ncalls == 0)
        return TN_OK;
    for (k = 0; k < b->ncalls; k++)
        tn__cl_set_req(b->table, k, p->stream.counter + (k * count + di) * blocks,
                       &p->stream.key, p->stream.rounds, (cl_uint)(k % b->batch * groups));
    TN_CL_TRY(&ctx->err, "clEnqueueWriteBuffer",
              clEnqueueWriteBuffer(b->q[0], b->desc, timed ? CL_FALSE : CL_TRUE, 0,
                                   b->ncalls * TN_CL_REQ_WORDS * sizeof(cl_uint), b->table, 0,
                                   NULL, timed ? &b->up : NULL));
    return TN_OK;
}

/* Launch j of device b (number di of count): its calls j * B .. j * B + n - 1. */
static tn_status launch(tn_cl_context *ctx, bench_dev *b, unsigned di, unsigned count,
                        cl_command_queue q, const tn_cl_bench_params *p, tn__cl_kernel which,
                        size_t call_bytes, size_t j, cl_event *done)
{
    size_t k0 = j * b->batch, n = b->ncalls - k0 < b->batch ? b->ncalls - k0 : b->batch;
    uint64_t blocks = call_bytes / 8, groups = blocks / (b->d->k.fill_local * b->d->k.bpw);
    if (b->batch <= 1)
        return tn__cl_enqueue_blocks(&ctx->err, &b->d->k, q, which, &p->stream,
                                     p->stream.counter + (k0 * count + di) * blocks, blocks,
                                     b->region[k0 % b->nregions], 0, NULL, done);
    if (which == TN_CL_K_STORE) /* the baseline's stores, as one launch over the regions */
        return tn__cl_enqueue_blocks(&ctx->err, &b->d->k, q, which, &p->stream, p->stream.counter,
                                     n * blocks, b->buf, 0, NULL, done);
    /* Queues other than the upload's wait for the table. */
    return tn__cl_enqueue_batch(&ctx->err, &b->d->k, q, b->desc, (cl_uint)k0, (cl_uint)n,
                                (size_t)(n * groups), b->buf, b->up ? 1u : 0u,
                                b->up ? &b->up : NULL, done);
}

static tn_status times(tn_cl_context *ctx, cl_event ev, cl_ulong *s, cl_ulong *e)
{
    TN_CL_TRY(&ctx->err, "clGetEventProfilingInfo",
              clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_START, sizeof *s, s, NULL));
    TN_CL_TRY(&ctx->err, "clGetEventProfilingInfo",
              clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_END, sizeof *e, e, NULL));
    return TN_OK;
}

static tn_status run(tn_cl_context *ctx, bench_dev *bd, unsigned count, unsigned nq,
                     const tn_cl_bench_params *p, tn__cl_kernel which, const size_t *call_bytes,
                     tn_cl_bench_result *r)
{
    unsigned i, q;
    size_t j, k, most = 0;
    double t0;
    /* Warm-up, untimed: first launches pay for lazy driver set-up, and first writes to a
     * CPU device's buffer for page faults, so every region is written once, then one launch
     * of the timed kind. */
    for (i = 0; i < count; i++) {
        for (k = 0; k < bd[i].nregions; k++)
            TN_TRY(tn__cl_enqueue_blocks(&ctx->err, &bd[i].d->k, bd[i].q[0], which, &p->stream,
                                         p->stream.counter, call_bytes[i] / 8, bd[i].region[k],
                                         0, NULL, NULL));
        TN_TRY(upload(ctx, &bd[i], i, count, p, call_bytes[i], 0));
        if (bd[i].ncalls > 0)
            TN_TRY(launch(ctx, &bd[i], i, count, bd[i].q[0], p, which, call_bytes[i], 0, NULL));
        TN_CL_TRY(&ctx->err, "clFinish", clFinish(bd[i].q[0]));
        if (launches_of(&bd[i]) > most)
            most = launches_of(&bd[i]);
    }
    /* Launches dealt to the devices in turn, as the calls are, and to each device's queues. */
    t0 = now();
    for (i = 0; i < count; i++)
        TN_TRY(upload(ctx, &bd[i], i, count, p, call_bytes[i], 1));
    for (j = 0; j < most; j++)
        for (i = 0; i < count; i++) {
            bench_dev *b = &bd[i];
            if (j >= launches_of(b))
                continue;
            TN_TRY(launch(ctx, b, i, count, b->q[j % nq], p, which, call_bytes[i], j, &b->ev[j]));
            k = b->ncalls - j * b->batch;
            r->bytes += (uint64_t)call_bytes[i] * (k < b->batch ? k : b->batch);
        }
    for (i = 0; i < count; i++)
        for (q = 0; q < nq; q++)
            TN_CL_TRY(&ctx->err, "clFlush", clFlush(bd[i].q[q]));
    for (i = 0; i < count; i++)
        for (q = 0; q < nq; q++)
            TN_CL_TRY(&ctx->err, "clFinish", clFinish(bd[i].q[q]));
    r->host_s = now() - t0;
    for (i = 0; i < count; i++) {
        bench_dev *b = &bd[i];
        cl_ulong s, e;
        for (j = 0; j < launches_of(b); j++) {
            TN_TRY(times(ctx, b->ev[j], &s, &e));
            r->kernel_s += (double)(e - s) * 1e-9;
            if (s < b->start)
                b->start = s;
            if (e > b->end)
                b->end = e;
        }
        if (b->up) { /* the table's upload is part of the batched calls */
            TN_TRY(times(ctx, b->up, &s, &e));
            if (s < b->start)
                b->start = s;
        }
        /* Device clocks differ between devices: each device's span on its own clock. */
        if (b->end > b->start && (double)(b->end - b->start) * 1e-9 > r->span_s)
            r->span_s = (double)(b->end - b->start) * 1e-9;
    }
    return TN_OK;
}

tn_status tn_cl_bench(tn_cl_context *ctx, unsigned device, const tn_cl_bench_params *p,
                      tn_cl_bench_result *r)
{
    unsigned first, count, i, nq;
    bench_dev *bd = NULL;
    size_t *call_bytes = NULL;
    tn__cl_kernel which;
    tn_status st = TN_OK;

    if (!ctx || !p || !r || p->calls == 0 || p->bytes_per_call == 0 || p->queues == 0 ||
        p->queues > TN_CL_BENCH_QUEUES ||
        (p->kernel != TN_CL_BENCH_STREAM && p->kernel != TN_CL_BENCH_STORE))
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(p->stream.rounds))
        return TN_ERR_ROUNDS;
    r->bytes = 0;
    r->kernel_s = r->span_s = r->host_s = 0.0;
    TN_TRY(tn__cl_range(ctx, device, &first, &count));
    TN_TRY(tn__cl_ready(ctx));
    nq = p->queues;
    which = p->kernel == TN_CL_BENCH_STORE ? TN_CL_K_STORE
            : tn__cl_is_fixed(&p->stream.key) ? TN_CL_K_FIXED
                                               : TN_CL_K_KEYED;
    bd = calloc(count, sizeof *bd);
    call_bytes = calloc(count, sizeof *call_bytes);
    if (!bd || !call_bytes)
        st = TN_ERR_NOMEM;
    for (i = 0; st == TN_OK && i < count; i++) {
        bd[i].d = &ctx->dev[first + i];
        bd[i].ncalls = p->calls / count + (i < p->calls % count ? 1u : 0u);
        bd[i].batch = p->batch > 1 ? p->batch : 1;
        st = call_size(ctx, bd[i].d, p->bytes_per_call, &call_bytes[i]);
        if (st == TN_OK)
            st = setup(ctx, &bd[i], nq, call_bytes[i]);
    }
    if (st == TN_OK)
        st = run(ctx, bd, count, nq, p, which, call_bytes, r);
    for (i = 0; bd && i < count; i++)
        if (bd[i].d)
            teardown(&bd[i], nq);
    free(call_bytes);
    free(bd);
    return st;
}
