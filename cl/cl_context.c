/* cl_context.c - contexts: opening devices, building the program once per device (cl_build.c),
 * errors. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cl_internal.h"

static void release_dev(tn__cl_dev *d)
{
    unsigned i;
    for (i = 0; i < TN_CL_SLOTS; i++)
        if (d->buf[i])
            clReleaseMemObject(d->buf[i]);
    if (d->desc)
        clReleaseMemObject(d->desc);
    tn__cl_kern_release(&d->k);
    if (d->qk)
        clReleaseCommandQueue(d->qk);
    if (d->qr)
        clReleaseCommandQueue(d->qr);
    if (d->context)
        clReleaseContext(d->context);
}

void tn_cl_context_free(tn_cl_context *ctx)
{
    unsigned i;
    if (!ctx)
        return;
    for (i = 0; i < ctx->ndev; i++) {
        /* Nothing may still write into the caller's memory or our buffers. */
        if (ctx->dev[i].qk)
            clFinish(ctx->dev[i].qk);
        if (ctx->dev[i].qr)
            clFinish(ctx->dev[i].qr);
        release_dev(&ctx->dev[i]);
    }
    free(ctx->dev);
    free(ctx->build_log);
    free(ctx);
}

static tn_status open_dev(tn_cl_context *ctx, tn__cl_dev *d, const tn__cl_ref *r,
                          unsigned index, tn_cl_id_mode mode, unsigned bpw)
{
    cl_context_properties props[3];
    cl_uint align = 0;
    cl_int e = CL_SUCCESS;
    const char *call = NULL;
    tn_status st = tn__cl_describe(r, index, mode, &d->info, &e, &call);
    if (st != TN_OK) {
        if (call)
            tn__cl_fail(&ctx->err, call, e);
        return st;
    }
    d->platform = r->platform;
    d->k.id = r->device;
    props[0] = CL_CONTEXT_PLATFORM;
    props[1] = (cl_context_properties)r->platform;
    props[2] = 0;
    d->context = clCreateContext(props, 1, &d->k.id, NULL, NULL, &e);
    TN_CL_TRY(&ctx->err, "clCreateContext", e);
    d->qk = clCreateCommandQueue(d->context, d->k.id, CL_QUEUE_PROFILING_ENABLE, &e);
    TN_CL_TRY(&ctx->err, "clCreateCommandQueue", e);
    d->qr = clCreateCommandQueue(d->context, d->k.id, CL_QUEUE_PROFILING_ENABLE, &e);
    TN_CL_TRY(&ctx->err, "clCreateCommandQueue", e);
    TN_CL_TRY(&ctx->err, "clGetDeviceInfo",
              clGetDeviceInfo(d->k.id, CL_DEVICE_MEM_BASE_ADDR_ALIGN, sizeof align, &align, NULL));
    d->k.base_align = align / 8 ? align / 8 : 1;
    /* CPUs (PoCL) want many blocks in vector lanes per work-item; GPUs want coalesced stores. */
    d->k.bpw = bpw ? bpw : (d->info.is_cpu ? 64u : 2u);
    /* Non-temporal stores (clang's builtin) where the compiler is known to be PoCL's. */
    d->k.nt = d->k.bpw >= 16 && strstr(d->info.platform, "Portable Computing Language") != NULL;
    return TN_OK;
}

tn_status tn_cl_context_create(tn_cl_context **out, const tn_cl_params *params)
{
    tn_cl_params p;
    tn__cl_ref *refs = NULL;
    unsigned n = 0, i, j;
    cl_int err = CL_SUCCESS;
    const char *call = NULL;
    tn_cl_context *ctx;
    tn_status st;

    if (!out)
        return TN_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (params)
        p = *params;
    else
        tn_cl_params_default(&p);
    if (p.ndevices == 0)
        p.devices = NULL; /* every device */
    if ((p.ndevices > 0 && !p.devices) ||
        (p.id_mode != TN_CL_IDS_AUTO && p.id_mode != TN_CL_IDS_INDEX))
        return TN_ERR_INVALID_ARGUMENT;
    switch (p.blocks_per_item) {
    case 0: case 1: case 2: case 4: case 8: case 16: case 32: case 64: break;
    default: return TN_ERR_INVALID_ARGUMENT;
    }
    if (p.devices)
        for (i = 0; i < p.ndevices; i++)
            for (j = 0; j < i; j++)
                if (p.devices[i] == p.devices[j])
                    return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__cl_enumerate(&refs, &n, &err, &call));
    if (n == 0)
        return TN_ERR_NO_DEVICE;
    if (p.devices)
        for (i = 0; i < p.ndevices; i++)
            if (p.devices[i] >= n) {
                free(refs);
                return TN_ERR_NO_DEVICE;
            }
    ctx = calloc(1, sizeof *ctx);
    if (!ctx) {
        free(refs);
        return TN_ERR_NOMEM;
    }
    ctx->ndev = p.devices ? p.ndevices : n;
    if (p.chunk_bytes == 0) {
        tn_cl_params defaults;
        tn_cl_params_default(&defaults);
        p.chunk_bytes = defaults.chunk_bytes;
    }
    ctx->chunk_bytes = p.chunk_bytes;
    ctx->dev = calloc(ctx->ndev, sizeof *ctx->dev);
    if (!ctx->dev) {
        free(refs);
        tn_cl_context_free(ctx);
        return TN_ERR_NOMEM;
    }
    for (i = 0; i < ctx->ndev; i++) {
        unsigned idx = p.devices ? p.devices[i] : i;
        st = open_dev(ctx, &ctx->dev[i], &refs[idx], idx, p.id_mode, p.blocks_per_item);
        if (st != TN_OK) {
            free(refs);
            tn_cl_context_free(ctx);
            return st;
        }
    }
    free(refs);
    *out = ctx;
    return TN_OK;
}

/* ---- builds ------------------------------------------------------------------------------ */

/* Keep the log of the first failed device build, headed by the device it came from. */
static void keep_log(tn_cl_context *ctx, const tn__cl_dev *d, const char *log)
{
    char title[TN_CL_TEXT_MAX + 64];
    size_t head, len = log ? strlen(log) : 0;
    char *all;
    if (ctx->build_log)
        return;
    snprintf(title, sizeof title, "device %u (%s):\n", d->info.index, d->info.name);
    head = strlen(title);
    all = malloc(head + len + 1);
    if (!all)
        return;
    memcpy(all, title, head);
    if (len)
        memcpy(all + head, log, len);
    all[head + len] = '\0';
    ctx->build_log = all;
}

tn_status tn__cl_ready(tn_cl_context *ctx)
{
    unsigned i;
    tn_status st = TN_OK;
    if (ctx->built == 1)
        return TN_OK;
    if (ctx->built == -1)
        return ctx->build_status;
    for (i = 0; st == TN_OK && i < ctx->ndev; i++) {
        tn__cl_dev *d = &ctx->dev[i];
        char *log = NULL;
        st = tn__cl_kern_build(&ctx->err, &d->k, d->context, d->info.is_cpu, NULL, &log);
        if (st == TN_ERR_CL_BUILD)
            keep_log(ctx, d, log);
        free(log);
    }
    ctx->built = st == TN_OK ? 1 : -1;
    ctx->build_status = st;
    return st;
}

tn_status tn_cl_build(tn_cl_context *ctx)
{
    if (!ctx)
        return TN_ERR_INVALID_ARGUMENT;
    return tn__cl_ready(ctx);
}

const char *tn_cl_build_log(const tn_cl_context *ctx)
{
    return ctx && ctx->build_log ? ctx->build_log : "";
}

int tn_cl_last_error(const tn_cl_context *ctx, const char **call)
{
    if (call)
        *call = ctx && ctx->err.call ? ctx->err.call : "";
    return ctx ? (int)ctx->err.code : 0;
}

unsigned tn_cl_device_count(const tn_cl_context *ctx)
{
    return ctx ? ctx->ndev : 0;
}

tn_status tn_cl_device(const tn_cl_context *ctx, unsigned i, tn_cl_device_info *info)
{
    if (!ctx || !info || i >= ctx->ndev)
        return TN_ERR_INVALID_ARGUMENT;
    *info = ctx->dev[i].info;
    return TN_OK;
}

tn_status tn_cl_set_chunk_bytes(tn_cl_context *ctx, size_t bytes)
{
    if (!ctx || bytes == 0)
        return TN_ERR_INVALID_ARGUMENT;
    ctx->chunk_bytes = bytes;
    return TN_OK;
}

/* ---- shared helpers for the generating calls -------------------------------------------- */

tn_status tn__cl_buffers(tn_cl_context *ctx, tn__cl_dev *d, size_t bytes)
{
    unsigned i;
    cl_int e;
    if (d->buf_bytes >= bytes)
        return TN_OK;
    for (i = 0; i < TN_CL_SLOTS; i++) {
        if (d->buf[i])
            clReleaseMemObject(d->buf[i]);
        d->buf[i] = NULL;
    }
    d->buf_bytes = 0;
    for (i = 0; i < TN_CL_SLOTS; i++) {
        d->buf[i] = clCreateBuffer(d->context, CL_MEM_READ_WRITE, bytes, NULL, &e);
        TN_CL_TRY(&ctx->err, "clCreateBuffer", e);
    }
    d->buf_bytes = bytes;
    return TN_OK;
}

tn_status tn__cl_range(const tn_cl_context *ctx, unsigned device, unsigned *first,
                       unsigned *count)
{
    if (device == TN_CL_ALL) {
        *first = 0;
        *count = ctx->ndev;
        return TN_OK;
    }
    if (device >= ctx->ndev)
        return TN_ERR_INVALID_ARGUMENT;
    *first = device;
    *count = 1;
    return TN_OK;
}

size_t tn__cl_chunk_limit(const tn_cl_context *ctx, unsigned first, unsigned count)
{
    size_t lim = ctx->chunk_bytes;
    unsigned i;
    for (i = first; i < first + count; i++) {
        const tn_cl_device_info *inf = &ctx->dev[i].info;
        /* Two buffers per device, and room left for other users of the device. */
        uint64_t dev_lim = inf->global_mem / 4 < inf->max_alloc ? inf->global_mem / 4
                                                                 : inf->max_alloc;
        if (dev_lim < lim)
            lim = (size_t)dev_lim;
    }
    return lim;
}
