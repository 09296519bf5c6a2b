/* cl_pipeline.c - output larger than device memory, in chunks with double buffering.
 *
 * Each device has two buffers. Chunk c runs on device first + c % count, in the buffer that
 * chunk c - 2 * count of the same device used; its kernel goes to the device's kernel queue and
 * the map that brings its bytes to the host to the transfer queue, so while one buffer is read
 * the next kernel fills the other. The host takes the chunks in order: waits for chunk c's map,
 * copies the bytes to the caller's memory (direct mode) or hands them to the sink, unmaps, and
 * only then enqueues chunk c + 2 * count into the freed slot; so the caller's copy or write of
 * chunk c overlaps the devices' work on the chunks after it. Mapping rather than reading keeps
 * the copy in the host's memcpy (any alignment, and none at all on CPU devices' buffers). */
#include <stdlib.h>
#include <string.h>

#include "cl_internal.h"

typedef struct slot {
    tn__cl_dev *dev;
    cl_mem buf;
    cl_event kernel;  /* the chunk's kernel */
    cl_event read;    /* its map */
    cl_event release; /* its unmap: the buffer is free after it */
    void *map;        /* the mapped bytes */
    size_t len, dst;
} slot;

static void drop(cl_event *e)
{
    if (*e)
        clReleaseEvent(*e);
    *e = NULL;
}

static tn_status issue(tn_cl_context *ctx, const tn__cl_job *job, slot *sl, size_t c)
{
    size_t src, len, dst;
    cl_event wait = sl->release;
    cl_int e = CL_SUCCESS;
    tn__cl_dev *d = sl->dev;
    tn_status st;

    job->span(job, c, &src, &len, &dst);
    st = job->launch(ctx, d, job, c, sl->buf, wait ? 1u : 0u, wait ? &wait : NULL, &sl->kernel);
    drop(&sl->release);
    if (st != TN_OK)
        return st;
    sl->len = len;
    sl->dst = dst;
    sl->map = clEnqueueMapBuffer(d->qr, sl->buf, CL_FALSE, CL_MAP_READ, src, len, 1, &sl->kernel,
                                 &sl->read, &e);
    TN_CL_TRY(&ctx->err, "clEnqueueMapBuffer", e);
    /* Submit now: some drivers hold commands back until a flush. */
    TN_CL_TRY(&ctx->err, "clFlush", clFlush(d->qk));
    TN_CL_TRY(&ctx->err, "clFlush", clFlush(d->qr));
    return TN_OK;
}

/* Chunk done: wait for its bytes, hand them on, let its buffer go. */
static tn_status complete(tn_cl_context *ctx, const tn__cl_job *job, slot *sl)
{
    tn_status st = TN_OK;
    TN_CL_TRY(&ctx->err, "clWaitForEvents", clWaitForEvents(1, &sl->read));
    if (job->sink)
        st = job->sink(job->user, sl->map, sl->len);
    else
        memcpy(job->out + sl->dst, sl->map, sl->len);
    TN_CL_TRY(&ctx->err, "clEnqueueUnmapMemObject",
              clEnqueueUnmapMemObject(sl->dev->qr, sl->buf, sl->map, 0, NULL, &sl->release));
    sl->map = NULL;
    TN_CL_TRY(&ctx->err, "clFlush", clFlush(sl->dev->qr));
    drop(&sl->kernel);
    drop(&sl->read);
    return st;
}

tn_status tn__cl_run(tn_cl_context *ctx, const tn__cl_job *job)
{
    size_t nslots = (size_t)TN_CL_SLOTS * job->count, issued = 0, c, i;
    slot *slots;
    tn_status st = TN_OK;

    if (job->nchunks == 0)
        return TN_OK;
    for (i = 0; i < job->count; i++)
        TN_TRY(tn__cl_buffers(ctx, &ctx->dev[job->first + i], job->buf_bytes));
    slots = calloc(nslots, sizeof *slots);
    if (!slots)
        return TN_ERR_NOMEM;
    for (i = 0; i < nslots; i++) {
        slots[i].dev = &ctx->dev[job->first + i % job->count];
        slots[i].buf = slots[i].dev->buf[i / job->count];
    }
    for (c = 0; c < job->nchunks && st == TN_OK; c++) {
        while (st == TN_OK && issued < job->nchunks && issued < c + nslots) {
            st = issue(ctx, job, &slots[issued % nslots], issued);
            issued++;
        }
        if (st == TN_OK)
            st = complete(ctx, job, &slots[c % nslots]);
    }
    /* Drain: after a failure nothing may still be in flight or mapped when we return. */
    for (i = 0; i < job->count; i++) {
        tn__cl_dev *d = &ctx->dev[job->first + i];
        cl_int e1 = clFinish(d->qk), e2 = clFinish(d->qr);
        if (st == TN_OK && e1 != CL_SUCCESS)
            st = tn__cl_fail(&ctx->err, "clFinish", e1);
        if (st == TN_OK && e2 != CL_SUCCESS)
            st = tn__cl_fail(&ctx->err, "clFinish", e2);
    }
    for (i = 0; i < nslots; i++) {
        slot *sl = &slots[i];
        if (sl->map && sl->read && clWaitForEvents(1, &sl->read) == CL_SUCCESS) {
            cl_event ev = NULL;
            if (clEnqueueUnmapMemObject(sl->dev->qr, sl->buf, sl->map, 0, NULL, &ev) ==
                CL_SUCCESS) {
                clWaitForEvents(1, &ev);
                clReleaseEvent(ev);
            }
        }
        drop(&sl->kernel);
        drop(&sl->read);
        drop(&sl->release);
    }
    free(slots);
    return st;
}
