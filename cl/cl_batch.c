/* cl_batch.c - many stream requests in few launches (tn_cl_batch_*).
 *
 * A launch of many small kernels is bound by the launches, not the work: on an H100 a 1 MiB
 * stream kernel runs for about 6 us but launches follow each other only every 12 us or so. A
 * batch packs its requests into one device buffer per launch, each request in whole work-groups
 * of its own (so a request's bytes sit exactly as tn_fill would write them), and one kernel,
 * tn_fill_batch, computes them all from a table of (counter, key, rounds, first work-group).
 * The whole run is planned first, so each device gets its table in one upload. Launches
 * alternate between each device's two buffers: launch k's read-back (on the transfer queue)
 * overlaps launch k + 1's kernel, and launch k + 2 waits for a marker after the read-back of
 * launch k before it reuses the buffer. Devices whose memory is host memory take the requests
 * one by one, in place (tn_cl_fill_bytes). */
#include <stdlib.h>
#include <string.h>

#include "cl_internal.h"

typedef struct breq {
    tn_stream s;
    uint64_t offset;
    unsigned char *out;
    size_t n;
} breq;

struct tn_cl_batch {
    tn_cl_context *ctx;
    unsigned first, count;
    breq *r;
    size_t n, cap;
};

/* Where one request's (or request piece's) bytes land: from buf offset src, len bytes to dst. */
typedef struct bread {
    size_t src, len;
    unsigned char *dst;
} bread;

void tn__cl_set_req(cl_uint *req, size_t i, uint64_t counter, const tn_key *key, unsigned rounds,
                    cl_uint group)
{
    cl_uint *q = req + i * TN_CL_REQ_WORDS;
    q[0] = (cl_uint)counter;
    q[1] = (cl_uint)(counter >> 32);
    memcpy(q + 2, key->k, 4 * sizeof(cl_uint));
    q[6] = rounds;
    q[7] = group;
}

/* Room for item n of an array of `size`-byte items at p with *cap of them: p, or a larger copy
 * (doubling), or NULL when memory runs out (p is then still valid). */
static void *grow(void *p, size_t *cap, size_t n, size_t size)
{
    size_t c = *cap ? 2 * *cap : 64;
    void *q;
    if (n < *cap)
        return p;
    if (c < *cap || c > (size_t)-1 / size || !(q = realloc(p, c * size)))
        return NULL;
    *cap = c;
    return q;
}

tn_status tn__cl_enqueue_batch(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q, cl_mem desc,
                               cl_uint r0, cl_uint n, size_t groups, cl_mem buf, cl_uint nwait,
                               const cl_event *wait, cl_event *done)
{
    size_t global = groups * k->fill_local;
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_batch, 0, sizeof desc, &desc));
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_batch, 1, sizeof r0, &r0));
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_batch, 2, sizeof n, &n));
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_batch, 3, sizeof buf, &buf));
    TN_CL_TRY(err, "clEnqueueNDRangeKernel",
              clEnqueueNDRangeKernel(q, k->k_batch, 1, NULL, &global, &k->fill_local, nwait, wait,
                                     done));
    k->launches++;
    k->blocks += (uint64_t)global * k->bpw;
    return TN_OK;
}

tn_status tn_cl_batch_create(tn_cl_context *ctx, unsigned device, tn_cl_batch **out)
{
    tn_cl_batch *b;
    unsigned first, count;
    if (!out)
        return TN_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (!ctx)
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__cl_range(ctx, device, &first, &count));
    b = calloc(1, sizeof *b);
    if (!b)
        return TN_ERR_NOMEM;
    b->ctx = ctx;
    b->first = first;
    b->count = count;
    *out = b;
    return TN_OK;
}

void tn_cl_batch_free(tn_cl_batch *b)
{
    if (!b)
        return;
    free(b->r);
    free(b);
}

tn_status tn_cl_batch_add(tn_cl_batch *b, const tn_stream *s, uint64_t offset, void *out,
                          size_t nbytes)
{
    unsigned first, count;
    breq *r;
    if (!b)
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__cl_prepare(b->ctx, b->first, s, offset, nbytes, &first, &count));
    if (nbytes == 0)
        return TN_OK;
    if (!out)
        return TN_ERR_INVALID_ARGUMENT;
    if (!(r = grow(b->r, &b->cap, b->n, sizeof *b->r)))
        return TN_ERR_NOMEM;
    b->r = r;
    b->r[b->n].s = *s;
    b->r[b->n].offset = offset;
    b->r[b->n].out = out;
    b->r[b->n].n = nbytes;
    b->n++;
    return TN_OK;
}

/* A device's request table holds at least n requests. */
static tn_status table_room(tn_cl_context *ctx, tn__cl_dev *d, size_t n)
{
    cl_int e;
    if (d->desc_reqs >= n)
        return TN_OK;
    if (d->desc)
        clReleaseMemObject(d->desc);
    d->desc = NULL;
    d->desc_reqs = 0;
    if (n > (size_t)-1 / (TN_CL_REQ_WORDS * sizeof(cl_uint)))
        return TN_ERR_NOMEM;
    d->desc = clCreateBuffer(d->context, CL_MEM_READ_ONLY, n * TN_CL_REQ_WORDS * sizeof(cl_uint),
                             NULL, &e);
    TN_CL_TRY(&ctx->err, "clCreateBuffer", e);
    d->desc_reqs = n;
    return TN_OK;
}

/* One launch of the plan: requests r0 .. r0 + n - 1 of its device's table, reads[k0 ..]. */
typedef struct blaunch {
    size_t r0, n, groups, k0;
} blaunch;

/* A device's part of the plan: its request table. */
typedef struct bdev {
    cl_uint *req;
    size_t n, cap;
} bdev;

/* The plan of one run: launch L on device L % count, in slot L / count % TN_CL_SLOTS. */
typedef struct plan {
    size_t buf_bytes; /* each device buffer; a multiple of every device's work-group unit */
    bdev *dev;
    blaunch *l;
    size_t nl, lcap;
    bread *reads;
    size_t nreads, rcap;
} plan;

/* Pack the requests into launches, in order: a launch takes requests until its buffer is full,
 * cutting the request that does not fit where the buffer ends. */
static tn_status make_plan(const tn_cl_batch *b, plan *pl)
{
    blaunch *cur = NULL;
    size_t ri;
    void *t;
    for (ri = 0; ri < b->n; ri++) {
        const breq *q = &b->r[ri];
        size_t done = 0;
        while (done < q->n) {
            uint64_t off = q->offset + done; /* wraps to 0 only at a request's very end */
            unsigned di;
            const tn__cl_dev *d;
            bdev *bd;
            size_t unit, left, fit, len, skip;
            if (!cur) { /* a new launch, on the next device in turn */
                if (!(t = grow(pl->l, &pl->lcap, pl->nl, sizeof *pl->l)))
                    return TN_ERR_NOMEM;
                pl->l = t;
                cur = &pl->l[pl->nl++];
                cur->r0 = pl->dev[(pl->nl - 1) % b->count].n;
                cur->n = cur->groups = 0;
                cur->k0 = pl->nreads;
            }
            di = (unsigned)((pl->nl - 1) % b->count);
            d = &b->ctx->dev[b->first + di];
            bd = &pl->dev[di];
            unit = d->k.fill_local * d->k.bpw;
            left = pl->buf_bytes / 8 / unit - cur->groups;
            /* Bytes that fit the groups left, from any byte of a block. */
            fit = left ? left * unit * 8 - 8 : 0;
            if (fit == 0 || cur->n == UINT32_MAX) {
                cur = NULL; /* full */
                continue;
            }
            if (!(t = grow(bd->req, &bd->cap, bd->n, TN_CL_REQ_WORDS * sizeof *bd->req)))
                return TN_ERR_NOMEM;
            bd->req = t;
            if (!(t = grow(pl->reads, &pl->rcap, pl->nreads, sizeof *pl->reads)))
                return TN_ERR_NOMEM;
            pl->reads = t;
            len = q->n - done < fit ? q->n - done : fit;
            skip = (size_t)(off & 7);
            /* The counter wraps modulo 2^64, as in the core. */
            tn__cl_set_req(bd->req, bd->n++, q->s.counter + (off >> 3), &q->s.key, q->s.rounds,
                           (cl_uint)cur->groups);
            pl->reads[pl->nreads].src = cur->groups * unit * 8 + skip;
            pl->reads[pl->nreads].len = len;
            pl->reads[pl->nreads].dst = q->out + done;
            pl->nreads++;
            cur->groups += ((skip + len + 7) / 8 + unit - 1) / unit;
            cur->n++;
            done += len;
        }
    }
    return TN_OK;
}

/* Enqueue the plan: each device's table, then the launches and their read-backs. */
static tn_status issue(tn_cl_context *ctx, const tn_cl_batch *b, const plan *pl, cl_event *fr)
{
    size_t L, k;
    unsigned di;
    for (di = 0; di < b->count; di++) {
        tn__cl_dev *d = &ctx->dev[b->first + di];
        if (pl->dev[di].n == 0)
            continue;
        TN_TRY(table_room(ctx, d, pl->dev[di].n));
        TN_CL_TRY(&ctx->err, "clEnqueueWriteBuffer",
                  clEnqueueWriteBuffer(d->qk, d->desc, CL_FALSE, 0,
                                       pl->dev[di].n * TN_CL_REQ_WORDS * sizeof(cl_uint),
                                       pl->dev[di].req, 0, NULL, NULL));
    }
    for (L = 0; L < pl->nl; L++) {
        const blaunch *l = &pl->l[L];
        tn__cl_dev *d = &ctx->dev[b->first + L % b->count];
        unsigned slot = (unsigned)(L / b->count % TN_CL_SLOTS);
        cl_event *f = &fr[L % b->count * TN_CL_SLOTS + slot], kev = NULL;
        cl_int e = CL_SUCCESS;
        tn_status st;
        if (l->n == 0)
            continue;
        /* The slot's buffer is free once the last read-back from it is done; the in-order
         * kernel queue has the table by then. */
        st = tn__cl_enqueue_batch(&ctx->err, &d->k, d->qk, d->desc, (cl_uint)l->r0, (cl_uint)l->n,
                                  l->groups, d->buf[slot], *f ? 1u : 0u, *f ? f : NULL, &kev);
        if (*f)
            clReleaseEvent(*f);
        *f = NULL;
        if (st != TN_OK)
            return st;
        for (k = l->k0; k < l->k0 + l->n && e == CL_SUCCESS; k++)
            e = clEnqueueReadBuffer(d->qr, d->buf[slot], CL_FALSE, pl->reads[k].src,
                                    pl->reads[k].len, pl->reads[k].dst, 1, &kev, NULL);
        clReleaseEvent(kev);
        TN_CL_TRY(&ctx->err, "clEnqueueReadBuffer", e);
        TN_CL_TRY(&ctx->err, "clEnqueueMarkerWithWaitList",
                  clEnqueueMarkerWithWaitList(d->qr, 0, NULL, f));
        /* Submit now: some drivers hold commands back until a flush. */
        TN_CL_TRY(&ctx->err, "clFlush", clFlush(d->qk));
        TN_CL_TRY(&ctx->err, "clFlush", clFlush(d->qr));
    }
    return TN_OK;
}

static tn_status run(tn_cl_batch *b)
{
    tn_cl_context *ctx = b->ctx;
    plan pl;
    cl_event *fr;
    size_t unit = 1, umin = (size_t)-1, cap, i;
    unsigned di;
    tn_status st = TN_OK;

    memset(&pl, 0, sizeof pl);
    for (di = b->first; di < b->first + b->count; di++) {
        size_t u = ctx->dev[di].k.fill_local * ctx->dev[di].k.bpw * 8;
        if (u > unit)
            unit = u; /* powers of two: a multiple of every device's unit */
        if (u < umin)
            umin = u;
    }
    /* Several devices: launches of an equal share, so every device takes part. The share is
     * of what the requests need in whole work-groups of the narrowest device (exact where all
     * devices have one width; wider ones fit a little less), rounded up to the widest, plus
     * one for the cut at each launch's end. */
    cap = tn__cl_chunk_limit(ctx, b->first, b->count);
    if (b->count > 1) {
        size_t room = 0, share;
        for (i = 0; i < b->n; i++) {
            size_t r = b->r[i].n >= cap ? b->r[i].n : (b->r[i].n + 7 + umin - 1) / umin * umin;
            room = r > (size_t)-1 - room ? (size_t)-1 : room + r;
        }
        share = (room / b->count + unit - 1) / unit * unit + unit;
        if (share < cap)
            cap = share;
    }
    pl.buf_bytes = cap / unit * unit;
    if (pl.buf_bytes < unit)
        pl.buf_bytes = unit;
    pl.dev = calloc(b->count, sizeof *pl.dev);
    fr = calloc((size_t)b->count * TN_CL_SLOTS, sizeof *fr);
    st = pl.dev && fr ? make_plan(b, &pl) : TN_ERR_NOMEM;
    for (di = b->first; st == TN_OK && di < b->first + b->count; di++)
        st = tn__cl_buffers(ctx, &ctx->dev[di], pl.buf_bytes);
    if (st == TN_OK)
        st = issue(ctx, b, &pl, fr);
    /* Drain even after a failure: nothing may still write to the callers' memory, and the
     * tables' uploads read the plan. */
    for (di = b->first; di < b->first + b->count; di++) {
        cl_int e1 = clFinish(ctx->dev[di].qk), e2 = clFinish(ctx->dev[di].qr);
        if (st == TN_OK && e1 != CL_SUCCESS)
            st = tn__cl_fail(&ctx->err, "clFinish", e1);
        if (st == TN_OK && e2 != CL_SUCCESS)
            st = tn__cl_fail(&ctx->err, "clFinish", e2);
    }
    for (i = 0; fr && i < (size_t)b->count * TN_CL_SLOTS; i++)
        if (fr[i])
            clReleaseEvent(fr[i]);
    for (i = 0; pl.dev && i < b->count; i++)
        free(pl.dev[i].req);
    free(pl.dev);
    free(pl.l);
    free(pl.reads);
    free(fr);
    return st;
}

/* Devices whose memory is host memory (CPUs) write each request in place instead: a launch
 * costs them little, and packing would cost a copy of every byte. */
static int all_host_unified(const tn_cl_batch *b)
{
    unsigned i;
    for (i = b->first; i < b->first + b->count; i++)
        if (!b->ctx->dev[i].info.host_unified)
            return 0;
    return 1;
}

tn_status tn_cl_batch_run(tn_cl_batch *b)
{
    tn_status st;
    size_t i;
    if (!b)
        return TN_ERR_INVALID_ARGUMENT;
    if (b->n == 0)
        return TN_OK;
    st = tn__cl_ready(b->ctx);
    if (st == TN_OK && all_host_unified(b))
        for (i = 0; st == TN_OK && i < b->n; i++)
            st = tn_cl_fill_bytes(b->ctx, b->count > 1 ? TN_CL_ALL : b->first, &b->r[i].s,
                                  b->r[i].offset, b->r[i].out, b->r[i].n);
    else if (st == TN_OK)
        st = run(b);
    b->n = 0;
    return st;
}
