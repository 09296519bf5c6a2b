/* cl_build.c - our program for one device of one cl_context: its sources, the build, the
 * kernels and their work-group sizes. Shared by tn_cl_context (its own contexts) and
 * tn_cl_program (a caller's context), so both run the very same kernels. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cl_internal.h"

tn_status tn__cl_fail(tn__cl_err *err, const char *call, cl_int code)
{
    if (err) {
        err->code = code;
        err->call = call;
    }
    switch (code) {
    case CL_BUILD_PROGRAM_FAILURE: return TN_ERR_CL_BUILD;
    case CL_DEVICE_NOT_FOUND:
    case CL_DEVICE_NOT_AVAILABLE: return TN_ERR_NO_DEVICE;
    default: return TN_ERR_OPENCL;
    }
}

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

#define TN_CL_MAX_SRCS 16

/* The program as a list of strings: every embedded line, or a whole file from
 * $TEANOISE_CL_DIR where the folder has one of that name. *owned[k] are to be freed. */
static tn_status sources(const char ***strs, cl_uint *nstr, char **owned)
{
    const char *dir = getenv("TEANOISE_CL_DIR");
    size_t total = 0, k = 0;
    unsigned f;
    const char **s;
    if (tn__cl_nsrcs > TN_CL_MAX_SRCS)
        return TN_ERR_INVALID_ARGUMENT;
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

/* The build log of k's program, malloc'd; NULL when empty or unavailable. */
static char *build_log(const tn__cl_kern *k)
{
    size_t len = 0;
    char *log;
    if (clGetProgramBuildInfo(k->program, k->id, CL_PROGRAM_BUILD_LOG, 0, NULL, &len) !=
            CL_SUCCESS ||
        len <= 1)
        return NULL;
    log = malloc(len + 1);
    if (!log)
        return NULL;
    if (clGetProgramBuildInfo(k->program, k->id, CL_PROGRAM_BUILD_LOG, len, log, NULL) !=
        CL_SUCCESS) {
        free(log);
        return NULL;
    }
    log[len] = '\0';
    return log;
}

static tn_status kernel(tn__cl_err *err, tn__cl_kern *k, const char *name, cl_kernel *out)
{
    cl_int e;
    *out = clCreateKernel(k->program, name, &e);
    TN_CL_TRY(err, "clCreateKernel", e);
    return TN_OK;
}

/* The work-group size: `want`, within what the kernel and device allow. */
static tn_status local_size(tn__cl_err *err, const tn__cl_kern *k, cl_kernel kern, size_t want,
                            size_t *out)
{
    size_t kmax = 0;
    TN_CL_TRY(err, "clGetKernelWorkGroupInfo",
              clGetKernelWorkGroupInfo(kern, k->id, CL_KERNEL_WORK_GROUP_SIZE, sizeof kmax, &kmax,
                                       NULL));
    while (want > 1 && want > kmax)
        want /= 2;
    *out = want;
    return TN_OK;
}

static tn_status build(tn__cl_err *err, tn__cl_kern *k, cl_context context, int is_cpu,
                       const char *options, char **log, const char **strs, cl_uint nstr)
{
    size_t olen = options ? strlen(options) : 0;
    char *opts = malloc(olen + 64);
    cl_int e;
    if (!opts)
        return TN_ERR_NOMEM;
    snprintf(opts, olen + 64, "-DTN_BPW=%u -DTN_NT=%d%s%s", k->bpw, k->nt, olen ? " " : "",
             olen ? options : "");
    k->program = clCreateProgramWithSource(context, nstr, strs, NULL, &e);
    if (e != CL_SUCCESS) {
        free(opts);
        return tn__cl_fail(err, "clCreateProgramWithSource", e);
    }
    /* No fast-math options: teanoise_core.h's FP_CONTRACT OFF and exact operations make the
     * bits. */
    e = clBuildProgram(k->program, 1, &k->id, opts, NULL, NULL);
    free(opts);
    if (log)
        *log = build_log(k);
    if (e != CL_SUCCESS)
        return tn__cl_fail(err, "clBuildProgram", e);
    TN_TRY(kernel(err, k, "tn_fill", &k->k_fill));
    TN_TRY(kernel(err, k, "tn_fill_fixed", &k->k_fill_fixed));
    TN_TRY(kernel(err, k, "tn_store", &k->k_store));
    TN_TRY(kernel(err, k, "tn_noise", &k->k_noise));
    TN_TRY(kernel(err, k, "tn_fill_batch", &k->k_batch));
    TN_TRY(kernel(err, k, "tn_fill_range", &k->k_range));
    TN_TRY(kernel(err, k, "tn_fill_words", &k->k_words));
    TN_TRY(local_size(err, k, k->k_fill, is_cpu ? 64 : 256, &k->fill_local));
    /* Batch launches share the stream kernels' work-groups (and so their output layout). */
    TN_TRY(local_size(err, k, k->k_batch, k->fill_local, &k->fill_local));
    TN_TRY(local_size(err, k, k->k_words, k->fill_local, &k->fill_local));
    TN_TRY(local_size(err, k, k->k_range, is_cpu ? 64 : 256, &k->range_local));
    return local_size(err, k, k->k_noise, is_cpu ? 16 : 128, &k->noise_local);
}

tn_status tn__cl_kern_build(tn__cl_err *err, tn__cl_kern *k, cl_context context, int is_cpu,
                            const char *options, char **log)
{
    char *owned[TN_CL_MAX_SRCS] = {0};
    const char **strs = NULL;
    cl_uint nstr = 0;
    unsigned i;
    tn_status st;
    if (log)
        *log = NULL;
    st = sources(&strs, &nstr, owned);
    if (st == TN_OK)
        st = build(err, k, context, is_cpu, options, log, strs, nstr);
    free(strs);
    for (i = 0; i < TN_CL_MAX_SRCS; i++)
        free(owned[i]);
    return st;
}

void tn__cl_kern_release(tn__cl_kern *k)
{
    cl_kernel *ks[7];
    unsigned i;
    ks[0] = &k->k_fill;
    ks[1] = &k->k_fill_fixed;
    ks[2] = &k->k_store;
    ks[3] = &k->k_noise;
    ks[4] = &k->k_batch;
    ks[5] = &k->k_range;
    ks[6] = &k->k_words;
    for (i = 0; i < 7; i++) {
        if (*ks[i])
            clReleaseKernel(*ks[i]);
        *ks[i] = NULL;
    }
    if (k->program)
        clReleaseProgram(k->program);
    k->program = NULL;
}
