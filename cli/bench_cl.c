/* bench_cl.c - the OpenCL tables of teagen bench: per device, kernels only, timed by OpenCL
 * profiling events, each against a plain store kernel timed in the same run. */
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "cli.h"

static int cl_error(tn_cl_context *ctx, tn_status st, const char *what)
{
    const char *call = NULL;
    int code = ctx ? tn_cl_last_error(ctx, &call) : 0;
    if (st == TN_ERR_CL_BUILD)
        return cli_fail("bench: %s: OpenCL build failed:\n%s", what, tn_cl_build_log(ctx));
    if (code)
        return cli_fail("bench: %s: %s failed: %s", what, call, tn_cl_error_name(code));
    return cli_status(st, what);
}

/* Best device-timeline seconds of `reps` runs of p on device d. */
static tn_status timed(tn_cl_context *ctx, unsigned d, const tn_cl_bench_params *p, int reps,
                       double *best)
{
    int i;
    *best = 1e300;
    for (i = 0; i < reps; i++) {
        tn_cl_bench_result r;
        tn_status st = tn_cl_bench(ctx, d, p, &r);
        if (st != TN_OK)
            return st;
        if (r.span_s < *best)
            *best = r.span_s;
    }
    return TN_OK;
}

/* Calls per launch in the batched rows, as tn_cl_batch packs 1 MB requests into chunks of
 * 256 MiB (tn_cl_set_chunk_bytes): on an H100 64 a launch gave 0.95 to 1.0 TB/s, 256 1.1 to
 * 1.6, 2048 1.4 to 1.5 (docs/BENCHMARKS.md). */
#define TABLE2_BATCH 256u

static tn_status table2(bench_ctx *b, tn_cl_context *ctx, unsigned d, const char *name)
{
    tn_cl_bench_params p;
    double t[2][2];
    int k, m;
    unsigned calls = b->quick ? 256 : 2048;
    memset(&p, 0, sizeof p);
    p.kernel = TN_CL_BENCH_STREAM;
    p.stream.rounds = TN_ROUNDS_STREAM_DEFAULT;
    p.bytes_per_call = (uint64_t)1 << 20;
    p.calls = calls;
    p.queues = 1;
    /* m = 0: a launch per call; m = 1: the calls batched, TABLE2_BATCH a launch. The keys'
     * repetitions alternate, so both see the same machine (best of each). */
    for (m = 0; m < 2; m++) {
        int rep;
        t[m][0] = t[m][1] = 1e300;
        p.batch = m ? TABLE2_BATCH : 1;
        for (rep = 0; rep < (b->quick ? 2 : 5); rep++)
            for (k = 0; k < 2; k++) {
                tn_status st;
                double one;
                p.stream.key = k ? tn_device_key(0, 2010) : TN_KEY_FIXED;
                if ((st = timed(ctx, d, &p, 1, &one)) != TN_OK)
                    return st;
                if (one < t[m][k])
                    t[m][k] = one;
            }
    }
    for (m = 0; m < 2; m++) {
        if (m == 0)
            printf("  Table 2, %u calls of 1 MB queued back to back, a launch each, TEA-8"
                   " (device timeline):\n",
                   calls);
        else
            printf("  Table 2 batched: the same calls through tn_cl_batch's kernel, %u a launch:\n",
                   TABLE2_BATCH);
        for (k = 0; k < 2; k++) {
            printf("    %-12s %12.0f us %12.2f MB/s\n", k ? "derived key" : "fixed key",
                   t[m][k] * 1e6, calls / t[m][k]);
            bench_row(b, m ? "table2_batched" : "table2", k ? "derived" : "fixed", name,
                      calls / t[m][k], "MB/s", t[m][0] / t[m][k], "fixed");
        }
        printf("    derived/fixed speed %.3f", t[m][0] / t[m][1]);
        if (m == 0)
            printf("; paper (GT 330M): %.2f and %.2f MB/s, %.3f\n", BENCH_PAPER_FIXED_MBS,
                   BENCH_PAPER_DERIVED_MBS, BENCH_PAPER_DERIVED_MBS / BENCH_PAPER_FIXED_MBS);
        else
            printf("; batched/one launch each %.2fx (fixed)\n", t[0][0] / t[1][0]);
    }
    return TN_OK;
}

static tn_status sweep(bench_ctx *b, tn_cl_context *ctx, unsigned d, const char *name,
                       const tn_cl_device_info *info)
{
    static const unsigned rounds[] = {1, 2, 4, 8, 16, 32};
    tn_cl_bench_params p;
    double store, t;
    uint64_t bytes = (b->quick ? (uint64_t)256 : (uint64_t)2048) << 20;
    size_t r;
    tn_status st;
    if (info->max_alloc && bytes > info->max_alloc)
        bytes = info->max_alloc & ~(uint64_t)((1 << 20) - 1);
    memset(&p, 0, sizeof p);
    p.bytes_per_call = bytes;
    p.calls = 1;
    p.queues = 1;
    p.stream.key = TN_KEY_FIXED;
    p.stream.rounds = 1;
    p.kernel = TN_CL_BENCH_STORE;
    if ((st = timed(ctx, d, &p, 3, &store)) != TN_OK)
        return st;
    printf("  %llu MiB in one launch, against a plain store kernel (%.2f GB/s):\n",
           (unsigned long long)(bytes >> 20), bytes / store / 1e9);
    p.kernel = TN_CL_BENCH_STREAM;
    for (r = 0; r < sizeof rounds / sizeof rounds[0]; r++) {
        int k;
        for (k = 0; k < 2; k++) {
            char row[32];
            p.stream.rounds = rounds[r];
            p.stream.key = k ? tn_device_key(0, 2010) : TN_KEY_FIXED;
            if ((st = timed(ctx, d, &p, 3, &t)) != TN_OK)
                return st;
            printf("    TEA-%-3u %-8s %9.2f GB/s %8.3fx store\n", rounds[r], k ? "derived" : "fixed",
                   bytes / t / 1e9, store / t);
            snprintf(row, sizeof row, "tea%u_%s", rounds[r], k ? "derived" : "fixed");
            bench_row(b, "stream_sweep", row, name, bytes / t / 1e9, "GB/s", store / t,
                      "store_kernel");
        }
    }
    return TN_OK;
}

static tn_status noise(bench_ctx *b, tn_cl_context *ctx, unsigned d, const char *name)
{
    uint32_t side = b->quick ? 512 : 2048;
    float *img = malloc((size_t)side * side * sizeof *img);
    tn_noise_params p;
    int dims, oct;
    if (!img)
        return TN_ERR_NOMEM;
    tn_noise_params_default(&p);
    printf("  noise %ux%u, 4 rounds, scale 1/37, including read-back (M samples/s):\n", side,
           side);
    for (dims = 2; dims <= 3; dims++)
        for (oct = 1; oct <= 6; oct += 5) {
            tn_grid g = tn_grid_make(side, side, 1.0f / 37);
            double best = 1e300;
            int i;
            char row[48];
            g.dims = dims;
            g.z = 0.3f;
            p.octaves = (unsigned)oct;
            for (i = 0; i < 3; i++) { /* the first run also builds nothing: tn_cl_build did */
                double t0 = bench_now(), t;
                tn_status st = tn_cl_noise_fill(ctx, d, &p,
                                                oct == 1 ? TN_NOISE_GRADIENT : TN_NOISE_FBM, &g,
                                                img);
                if (st != TN_OK) {
                    free(img);
                    return st;
                }
                t = bench_now() - t0;
                if (t < best)
                    best = t;
            }
            printf("    %dD gradient, %d octave%s %10.1f\n", dims, oct, oct > 1 ? "s:" : ": ",
                   (double)side * side / best / 1e6);
            snprintf(row, sizeof row, "gradient%dd_%doct", dims, oct);
            bench_row(b, "noise", row, name, (double)side * side / best / 1e6, "Msamples/s", 0,
                      "");
        }
    free(img);
    return TN_OK;
}

int bench_opencl(bench_ctx *b)
{
    tn_cl_context *ctx = NULL;
    tn_status st;
    unsigned n, d;
    if (!tn_cl_available()) {
        printf("\nOpenCL: skipped, this teagen was built without OpenCL.\n");
        return CLI_OK;
    }
    st = tn_cl_context_create(&ctx, NULL);
    if (st == TN_ERR_NO_DEVICE) {
        printf("\nOpenCL: skipped, no OpenCL platform or device found.\n");
        return CLI_OK;
    }
    if (st == TN_OK)
        st = tn_cl_build(ctx);
    if (st != TN_OK) {
        int rc = cl_error(ctx, st, "OpenCL");
        tn_cl_context_free(ctx);
        return rc;
    }
    n = tn_cl_device_count(ctx);
    for (d = 0; d < n && st == TN_OK; d++) {
        tn_cl_device_info info;
        char name[64];
        if ((st = tn_cl_device(ctx, d, &info)) != TN_OK)
            break;
        snprintf(name, sizeof name, "opencl%u", info.index);
        printf("\nOpenCL device %u: %s (%s, %s)\n", info.index, info.name, info.platform,
               info.version);
        if ((st = table2(b, ctx, d, name)) == TN_OK && (st = sweep(b, ctx, d, name, &info)) == TN_OK)
            st = noise(b, ctx, d, name);
    }
    if (st != TN_OK) {
        int rc = cl_error(ctx, st, "OpenCL benchmark");
        tn_cl_context_free(ctx);
        return rc;
    }
    tn_cl_context_free(ctx);
    return CLI_OK;
}
