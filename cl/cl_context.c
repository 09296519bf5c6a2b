/* cl_context.c - contexts: opening devices, building the program once per device, errors. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cl_internal.h"

tn_status tn__cl_fail(tn_cl_context *ctx, const char *call, cl_int err)
{
    if (ctx) {
        ctx->last_err = err;
        ctx->last_call = call;
    }
    switch (err) {
    case CL_BUILD_PROGRAM_FAILURE: return TN_ERR_CL_BUILD;
    case CL_DEVICE_NOT_FOUND:
    case CL_DEVICE_NOT_AVAILABLE: return TN_ERR_NO_DEVICE;
    default: return TN_ERR_OPENCL;
    }
}

static void release_dev(tn__cl_dev *d)
{
    unsigned i;
    for (i = 0; i < TN_CL_SLOTS; i++)
        if (d->buf[i])
            clReleaseMemObject(d->buf[i]);
    if (d->desc)
        clReleaseMemObject(d->desc);
    if (d->k_batch)
        clReleaseKernel(d->k_batch);
    if (d->k_fill)
        clReleaseKernel(d->k_fill);
    if (d->k_fill_fixed)
        clReleaseKernel(d->k_fill_fixed);
    if (d->k_store)
        clReleaseKernel(d->k_store);
    if (d->k_noise)
        clReleaseKernel(d->k_noise);
    if (d->program)
        clReleaseProgram(d->program);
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
            tn__cl_fail(ctx, call, e);
        return st;
    }
    d->platform = r->platform;
    d->id = r->device;
    props[0] = CL_CONTEXT_PLATFORM;
    props[1] = (cl_context_properties)r->platform;
    props[2] = 0;
    d->context = clCreateContext(props, 1, &d->id, NULL, NULL, &e);
    TN_CL_TRY(ctx, "clCreateContext", e);
    d->qk = clCreateCommandQueue(d->context, d->id, CL_QUEUE_PROFILING_ENABLE, &e);
    TN_CL_TRY(ctx, "clCreateCommandQueue", e);
    d->qr = clCreateCommandQueue(d->context, d->id, CL_QUEUE_PROFILING_ENABLE, &e);
    TN_CL_TRY(ctx, "clCreateCommandQueue", e);
    TN_CL_TRY(ctx, "clGetDeviceInfo",
              clGetDeviceInfo(d->id, CL_DEVICE_MEM_BASE_ADDR_ALIGN, sizeof align, &align, NULL));
    d->base_align = align / 8 ? align / 8 : 1;
    /* CPUs (PoCL) want many blocks in vector lanes per work-item; GPUs want coalesced stores. */
    d->bpw = bpw ? bpw : (d->info.is_cpu ? 64u : 2u);
    /* Non-temporal stores (clang's builtin) where the compiler is known to be PoCL's. */
    d->nt = d->bpw >= 16 && strstr(d->info.platform, "Portable Computing Language") != NULL;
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

/* ---- program sources and builds --------------------------------------------------------- */

/* The whole file dir/name, or NULL when it cannot be read. */
static char *read_file(const char *dir, const char *name)
{
    char path[4096];
    FILE *f;
    char *buf = NULL;
    size_t len = 0, cap = 0, got;
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, name) >= sizeof path)
        return NULL;
    f = fopen(path, "rb");
    if (!f)
        return NULL;
    do {
        if (cap - len < 4096) {
            char *g = realloc(buf, cap + 65536);
            if (!g) {
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = g;
            cap += 65536;
        }
        got = fread(buf + len, 1, cap - len - 1, f);
        len += got;
    } while (got > 0);
    if (ferror(f)) {
        free(buf);
        fclose(f);
        return NULL;
    }
    fclose(f);
    buf[len] = '\0';
    return buf;
}

/* The program as a list of strings: every embedded line, or a whole file from
 * $TEANOISE_CL_DIR where the folder has one of that name. *owned[k] are to be freed. */
static tn_status sources(const char ***strs, cl_uint *nstr, char **owned)
{
    const char *dir = getenv("TEANOISE_CL_DIR");
    size_t total = 0, k = 0;
    unsigned f;
    const char **s;
    for (f = 0; f < tn__cl_nsrcs; f++) {
        const char *const *l = tn__cl_srcs[f].lines;
        owned[f] = dir && *dir ? read_file(dir, tn__cl_srcs[f].name) : NULL;
        if (owned[f])
            total++;
        else
            while (*l++)
                total++;
    }
    s = malloc((total ? total : 1) * sizeof *s);
    if (!s)
        return TN_ERR_NOMEM;
    for (f = 0; f < tn__cl_nsrcs; f++) {
        const char *const *l = tn__cl_srcs[f].lines;
        if (owned[f])
            s[k++] = owned[f];
        else
            while (*l)
                s[k++] = *l++;
    }
    *strs = s;
    *nstr = (cl_uint)total;
    return TN_OK;
}

/* Keep the build log of a failed device build, with the device it came from. */
static void keep_log(tn_cl_context *ctx, const tn__cl_dev *d)
{
    size_t len = 0, head;
    char *log;
    char title[TN_CL_TEXT_MAX + 64];
    if (ctx->build_log)
        return;
    if (clGetProgramBuildInfo(d->program, d->id, CL_PROGRAM_BUILD_LOG, 0, NULL, &len) !=
        CL_SUCCESS)
        len = 0;
    snprintf(title, sizeof title, "device %u (%s):\n", d->info.index, d->info.name);
    head = strlen(title);
    log = malloc(head + len + 1);
    if (!log)
        return;
    memcpy(log, title, head);
    if (len == 0 || clGetProgramBuildInfo(d->program, d->id, CL_PROGRAM_BUILD_LOG, len,
                                          log + head, NULL) != CL_SUCCESS)
        len = 0;
    log[head + len] = '\0';
    ctx->build_log = log;
}

static tn_status kernel(tn_cl_context *ctx, tn__cl_dev *d, const char *name, cl_kernel *k)
{
    cl_int e;
    *k = clCreateKernel(d->program, name, &e);
    TN_CL_TRY(ctx, "clCreateKernel", e);
    return TN_OK;
}

/* The work-group size: `want`, within what the kernel and device allow. */
static tn_status local_size(tn_cl_context *ctx, tn__cl_dev *d, cl_kernel k, size_t want,
                            size_t *out)
{
    size_t kmax = 0;
    TN_CL_TRY(ctx, "clGetKernelWorkGroupInfo",
              clGetKernelWorkGroupInfo(k, d->id, CL_KERNEL_WORK_GROUP_SIZE, sizeof kmax, &kmax,
                                       NULL));
    while (want > 1 && want > kmax)
        want /= 2;
    *out = want;
    return TN_OK;
}

static tn_status build_dev(tn_cl_context *ctx, tn__cl_dev *d, const char **strs, cl_uint nstr)
{
    char opts[64];
    cl_int e;
    snprintf(opts, sizeof opts, "-DTN_BPW=%u -DTN_NT=%d", d->bpw, d->nt);
    d->program = clCreateProgramWithSource(d->context, nstr, strs, NULL, &e);
    TN_CL_TRY(ctx, "clCreateProgramWithSource", e);
    /* No fast-math options: teanoise_core.h's FP_CONTRACT OFF and exact operations make the bits. */
    e = clBuildProgram(d->program, 1, &d->id, opts, NULL, NULL);
    if (e != CL_SUCCESS) {
        keep_log(ctx, d);
        return tn__cl_fail(ctx, "clBuildProgram", e);
    }
    TN_TRY(kernel(ctx, d, "tn_fill", &d->k_fill));
    TN_TRY(kernel(ctx, d, "tn_fill_fixed", &d->k_fill_fixed));
    TN_TRY(kernel(ctx, d, "tn_store", &d->k_store));
    TN_TRY(kernel(ctx, d, "tn_noise", &d->k_noise));
    TN_TRY(kernel(ctx, d, "tn_fill_batch", &d->k_batch));
    TN_TRY(local_size(ctx, d, d->k_fill, d->info.is_cpu ? 64 : 256, &d->fill_local));
    /* Batch launches share the stream kernels' work-groups (and so their output layout). */
    TN_TRY(local_size(ctx, d, d->k_batch, d->fill_local, &d->fill_local));
    return local_size(ctx, d, d->k_noise, d->info.is_cpu ? 16 : 128, &d->noise_local);
}

tn_status tn__cl_ready(tn_cl_context *ctx)
{
    char *owned[16] = {0};
    const char **strs = NULL;
    cl_uint nstr = 0;
    unsigned i;
    tn_status st;
    if (ctx->built == 1)
        return TN_OK;
    if (ctx->built == -1)
        return ctx->build_status;
    if (tn__cl_nsrcs > sizeof owned / sizeof owned[0])
        return TN_ERR_INVALID_ARGUMENT;
    st = sources(&strs, &nstr, owned);
    for (i = 0; st == TN_OK && i < ctx->ndev; i++)
        st = build_dev(ctx, &ctx->dev[i], strs, nstr);
    free(strs);
    for (i = 0; i < tn__cl_nsrcs; i++)
        free(owned[i]);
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
        *call = ctx && ctx->last_call ? ctx->last_call : "";
    return ctx ? (int)ctx->last_err : 0;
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
        TN_CL_TRY(ctx, "clCreateBuffer", e);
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
