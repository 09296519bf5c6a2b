/* cl_dist_bench - the distribution kernels on one OpenCL device against the store kernel (the
 * same bytes written, no TEA) and the TEA stream kernel, timed by profiling events in the same
 * run; each kernel's whole output is then read back and compared with the C core.
 *
 *   cl_dist_bench [--device gpu|I] [--mib M] [--reps R] [--rounds N]
 *
 * One launch of M MiB (default 1024) per kernel, best of R (default 5). GB/s are 10^9 bytes
 * written per second. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cl_dist_internal.h"

static int fail(const char *what, tn_status st, const tn_cl_context *ctx)
{
    const char *call = "";
    int code = tn_cl_last_error(ctx, &call);
    fprintf(stderr, "cl_dist_bench: %s: %s%s%s%s\n", what, tn_strerror(st), code ? " (" : "",
            code ? call : "", code ? ")" : "");
    if (st == TN_ERR_CL_BUILD)
        fprintf(stderr, "%s\n", tn_cl_build_log(ctx));
    return 1;
}

/* The best kernel time of one of tn_cl_bench's kernels over `bytes`. */
static tn_status bench_builtin(tn_cl_context *ctx, tn_cl_bench_kernel which, const tn_stream *s,
                               uint64_t bytes, unsigned reps, double *best)
{
    tn_cl_bench_params p;
    unsigned r;
    memset(&p, 0, sizeof p);
    p.kernel = which;
    p.stream = *s;
    p.bytes_per_call = bytes;
    p.calls = 1;
    p.queues = 1;
    *best = 1e30;
    for (r = 0; r < reps; r++) {
        tn_cl_bench_result res;
        TN_TRY(tn_cl_bench(ctx, 0, &p, &res));
        if (res.kernel_s < *best)
            *best = res.kernel_s;
    }
    return TN_OK;
}

typedef struct row {
    const char *name;
    tn_dist d;
} row;

/* Time one distribution kernel (best of reps) over n values into buf, then check buf against
 * the C core; *same is 1 when every byte agrees. */
static tn_status bench_dist(tn_cl_context *ctx, const tn_dist *pub, const tn_stream *s,
                            size_t n, cl_mem buf, unsigned reps, double *best, int *same)
{
    tn__cl_dev *d = &ctx->dev[0];
    tn__dist dd;
    cl_kernel k = NULL;
    size_t local, size, r;
    unsigned char *got, *want;
    tn_status st;
    TN_TRY(tn__dist_make(pub, &dd));
    size = tn__dist_size(&dd);
    TN_TRY(tn__cl_dist_kernel(&ctx->err, &d->k, &dd, &k, &local));
    *best = 1e30;
    for (r = 0; r < reps; r++) {
        cl_event ev;
        cl_ulong t0 = 0, t1 = 0;
        st = tn__cl_dist_enqueue(&ctx->err, &d->k, k, local, d->qk, &dd, s, 0, n, buf, 0, 0,
                                 NULL, &ev);
        if (st != TN_OK) {
            clReleaseKernel(k);
            return st;
        }
        clWaitForEvents(1, &ev);
        clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_START, sizeof t0, &t0, NULL);
        clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_END, sizeof t1, &t1, NULL);
        clReleaseEvent(ev);
        if ((double)(t1 - t0) * 1e-9 < *best)
            *best = (double)(t1 - t0) * 1e-9;
    }
    clReleaseKernel(k);
    got = malloc(n * size);
    want = malloc(n * size);
    if (!got || !want) {
        free(got);
        free(want);
        return TN_ERR_NOMEM;
    }
    st = clEnqueueReadBuffer(d->qk, buf, CL_TRUE, 0, n * size, got, 0, NULL, NULL) == CL_SUCCESS
             ? tn_fill_dist(s, pub, 0, want, n, 0)
             : TN_ERR_OPENCL;
    *same = st == TN_OK && memcmp(got, want, n * size) == 0;
    free(got);
    free(want);
    return st;
}

int main(int argc, char **argv)
{
    const char *want_dev = "gpu";
    unsigned mib = 1024, reps = 5, rounds = 8, idx = 0, n = 0, i;
    tn_cl_device_info info[64];
    tn_cl_params p;
    tn_cl_context *ctx = NULL;
    tn_status st;
    tn_stream s;
    uint64_t bytes;
    double t_store, t_stream;
    cl_mem buf;
    cl_int e;
    row rows[] = {
        {"normal f32", tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F32, 0.0, 1.0)},
        {"exponential f32", tn_dist_make(TN_DIST_EXPONENTIAL, TN_TYPE_F32, 1.0, 0.0)},
        {"uniform f32", tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F32, 0.0, 1.0)},
        {"integers [0, 6) i32", tn_dist_make_integer(TN_TYPE_I32, 0, 6)},
        {"normal f64", tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F64, 0.0, 1.0)},
        {"exponential f64", tn_dist_make(TN_DIST_EXPONENTIAL, TN_TYPE_F64, 1.0, 0.0)},
        {"uniform f64", tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F64, 0.0, 1.0)},
        {"integers [0, 6) i64", tn_dist_make_integer(TN_TYPE_I64, 0, 6)},
    };
    for (i = 1; i + 1 < (unsigned)argc; i += 2) {
        if (strcmp(argv[i], "--device") == 0)
            want_dev = argv[i + 1];
        else if (strcmp(argv[i], "--mib") == 0)
            mib = (unsigned)strtoul(argv[i + 1], NULL, 10);
        else if (strcmp(argv[i], "--reps") == 0)
            reps = (unsigned)strtoul(argv[i + 1], NULL, 10);
        else if (strcmp(argv[i], "--rounds") == 0)
            rounds = (unsigned)strtoul(argv[i + 1], NULL, 10);
        else
            break;
    }
    if (i < (unsigned)argc || mib == 0 || reps == 0 || rounds < 1 || rounds > 64) {
        fprintf(stderr,
                "usage: cl_dist_bench [--device gpu|I] [--mib M] [--reps R] [--rounds N]\n");
        return 2;
    }
    if ((st = tn_cl_list_devices(TN_CL_IDS_AUTO, info, 64, &n)) != TN_OK || n == 0)
        return fail("listing devices", st == TN_OK ? TN_ERR_NO_DEVICE : st, NULL);
    if (strcmp(want_dev, "gpu") == 0) {
        for (i = 0; i < n && i < 64 && !info[i].is_gpu; i++)
            ;
        idx = i < n && i < 64 ? i : 0; /* no GPU: the first device */
    } else {
        idx = (unsigned)strtoul(want_dev, NULL, 10);
        if (idx >= n)
            return fail("--device", TN_ERR_NO_DEVICE, NULL);
    }
    tn_cl_params_default(&p);
    p.devices = &idx;
    p.ndevices = 1;
    if ((st = tn_cl_context_create(&ctx, &p)) != TN_OK || (st = tn_cl_build(ctx)) != TN_OK) {
        fail("opening the device", st, ctx);
        tn_cl_context_free(ctx);
        return 1;
    }
    s.key = tn_device_key(1, 2010);
    s.rounds = rounds;
    s.counter = 0;
    bytes = (uint64_t)mib << 20;
    if ((st = bench_builtin(ctx, TN_CL_BENCH_STORE, &s, bytes, reps, &t_store)) != TN_OK ||
        (st = bench_builtin(ctx, TN_CL_BENCH_STREAM, &s, bytes, reps, &t_stream)) != TN_OK) {
        fail("store and stream kernels", st, ctx);
        tn_cl_context_free(ctx);
        return 1;
    }
    buf = clCreateBuffer(ctx->dev[0].context, CL_MEM_READ_WRITE, (size_t)bytes, NULL, &e);
    if (e != CL_SUCCESS) {
        fprintf(stderr, "cl_dist_bench: clCreateBuffer of %u MiB: %s\n", mib, tn_cl_error_name(e));
        tn_cl_context_free(ctx);
        return 1;
    }
    printf("Device %u: %s (%s), one launch of %u MiB per kernel, TEA-%u, derived key, best of %u, "
           "kernel time from profiling events.\n\n",
           idx, info[idx].name, info[idx].platform, mib, rounds, reps);
    printf("| kernel | GB/s | share of the store kernel | G values/s | equal to the C core |\n"
           "|---|---|---|---|---|\n");
    printf("| store (no TEA) | %.1f | 100%% | | |\n", (double)bytes / t_store / 1e9);
    printf("| stream (tn_fill) | %.1f | %.1f%% | %.2f words | |\n", (double)bytes / t_stream / 1e9,
           100.0 * t_store / t_stream, (double)bytes / 4 / t_stream / 1e9);
    for (i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        size_t sz = tn_dist_type_size(rows[i].d.type), nv = (size_t)(bytes / sz);
        double t;
        int same = 0;
        st = bench_dist(ctx, &rows[i].d, &s, nv, buf, reps, &t, &same);
        if (st == TN_ERR_UNSUPPORTED) {
            printf("| %s | no cl_khr_fp64 on this device | | | |\n", rows[i].name);
            continue;
        }
        if (st != TN_OK) {
            fail(rows[i].name, st, ctx);
            break;
        }
        printf("| %s | %.1f | %.1f%% | %.2f | %s |\n", rows[i].name, (double)bytes / t / 1e9,
               100.0 * t_store / t, (double)nv / t / 1e9, same ? "yes, every byte" : "NO");
        fflush(stdout);
    }
    clReleaseMemObject(buf);
    tn_cl_context_free(ctx);
    return st == TN_OK || st == TN_ERR_UNSUPPORTED ? 0 : 1;
}
