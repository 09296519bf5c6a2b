/* cl_throughput.c - OpenCL stream throughput, for docs/BENCHMARKS.md.
 *
 *   cl_throughput [--device I|gpu] [--bpw B] [--reps R] [--rounds LIST]
 *                 [--compare MIB] [--big MIB]
 *                 [--calls N --call-kib K --queues LIST --batch LIST] [--host-calls N]
 *                 [--verify MIB] [--user-buffer MIB]
 *
 * --compare: the C core (tn_fill_bytes, all cores) against the device filling host memory
 *   (tn_cl_fill_bytes) and against its kernel alone, in the same run (the PoCL comparison).
 * --big: one launch of MIB MiB, kernel time from profiling events, as a ratio to the store-only
 *   kernel timed in the same run, for the fixed key (compiled in) and a derived key.
 * --calls: N launches of K KiB each, enqueued without waiting (the paper's 2048 x 1 MB), over
 *   each number of queues in LIST; throughput over the device timeline (first START to last END).
 *   --batch: also with B calls per launch of the batch kernel (tn_cl_batch's), for each B.
 * --host-calls: the user's view of N calls of K KiB into host memory, read back included: N
 *   tn_cl_fill_bytes calls one after the other, against one tn_cl_batch of the N requests; both
 *   checked against the C core byte for byte.
 * --verify: MIB MiB from the device at an odd offset against the C core, byte for byte.
 * --user-buffer: teanoise_cl.h's tn_cl_enqueue_stream filling MIB MiB of a buffer of the
 *   program's own cl_context on the same device (nothing read back), timed by profiling events,
 *   against the store kernel and the stream kernel (tn_cl_bench, one launch of MIB MiB) in the
 *   same run; at offset 0 (one launch of the whole-block kernel), at lined-up odd offsets (head,
 *   body and tail: timed from a marker before the call to the end of its event), 4 bytes off
 *   the blocks (tn_fill_words) and 1 byte off (the exact-bytes kernel throughout). Each fill is
 *   checked against the C core byte for byte.
 * Every figure is the best of R repetitions. GB/s are 10^9 bytes written per second. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CL_TARGET_OPENCL_VERSION 120
#include "teanoise_cl.h"

#define MAX_ROUNDS 16

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int fail(const char *what, tn_status st, const tn_cl_context *ctx)
{
    const char *call = "";
    int code = tn_cl_last_error(ctx, &call);
    fprintf(stderr, "cl_throughput: %s: %s%s%s%s\n", what, tn_strerror(st), code ? " (" : "",
            code ? call : "", code ? ")" : "");
    if (code)
        fprintf(stderr, "  %s\n", tn_cl_error_name(code));
    if (st == TN_ERR_CL_BUILD)
        fprintf(stderr, "%s\n", tn_cl_build_log(ctx));
    return 1;
}

static unsigned parse_list(const char *s, unsigned *out, unsigned cap)
{
    unsigned n = 0;
    char *end;
    while (*s && n < cap) {
        out[n++] = (unsigned)strtoul(s, &end, 10);
        s = *end == ',' ? end + 1 : end;
        if (end == s && *s)
            break;
    }
    return n;
}

static tn_stream stream_of(unsigned rounds, int derived, uint32_t d0)
{
    tn_stream s;
    s.key = derived ? tn_device_key(d0, 20240601u) : TN_KEY_FIXED;
    s.rounds = rounds;
    s.counter = 0;
    return s;
}

/* Best (shortest) kernel-only time of one configuration: field 0 sum, 1 span. */
static tn_status best(tn_cl_context *ctx, const tn_cl_bench_params *bp, unsigned reps,
                      double out[2], uint64_t *bytes)
{
    unsigned r;
    out[0] = out[1] = 1e30;
    for (r = 0; r < reps; r++) {
        tn_cl_bench_result res;
        tn_status st = tn_cl_bench(ctx, 0, bp, &res);
        if (st != TN_OK)
            return st;
        if (res.kernel_s < out[0])
            out[0] = res.kernel_s;
        if (res.span_s < out[1])
            out[1] = res.span_s;
        *bytes = res.bytes;
    }
    return TN_OK;
}

static int compare(tn_cl_context *ctx, size_t mib, const unsigned *rl, unsigned nr,
                   unsigned reps, uint32_t d0)
{
    size_t n = mib << 20;
    unsigned char *a = malloc(n), *b = malloc(n);
    unsigned i, r;
    if (!a || !b)
        return fprintf(stderr, "cl_throughput: out of memory\n"), 1;
    memset(a, 1, n);
    memset(b, 1, n);
    printf("\n## C core vs OpenCL, %zu MiB into host memory (best of %u), GB/s\n\n", mib, reps);
    printf("| rounds | C core | OpenCL fill | OpenCL kernel | store kernel | fill / core |"
           " kernel / core |\n|---|---|---|---|---|---|---|\n");
    for (i = 0; i < nr; i++) {
        tn_stream s = stream_of(rl[i], 1, d0);
        tn_cl_bench_params bp;
        double tc = 1e30, tf = 1e30, tk[2], ts[2];
        uint64_t kb = 0, sb = 0;
        tn_status st;
        for (r = 0; r < reps; r++) {
            double t = now();
            if ((st = tn_fill_bytes(&s, 0, a, n, 0)) != TN_OK)
                return fail("tn_fill_bytes", st, ctx);
            t = now() - t;
            tc = t < tc ? t : tc;
            t = now();
            if ((st = tn_cl_fill_bytes(ctx, TN_CL_ALL, &s, 0, b, n)) != TN_OK)
                return fail("tn_cl_fill_bytes", st, ctx);
            t = now() - t;
            tf = t < tf ? t : tf;
        }
        if (memcmp(a, b, n) != 0)
            return fprintf(stderr, "cl_throughput: OpenCL and C core differ!\n"), 1;
        memset(&bp, 0, sizeof bp);
        bp.stream = s;
        bp.bytes_per_call = n;
        bp.calls = 1;
        bp.queues = 1;
        if ((st = best(ctx, &bp, reps, tk, &kb)) != TN_OK)
            return fail("tn_cl_bench", st, ctx);
        bp.kernel = TN_CL_BENCH_STORE;
        if ((st = best(ctx, &bp, reps, ts, &sb)) != TN_OK)
            return fail("tn_cl_bench", st, ctx);
        printf("| %u | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", rl[i], n / tc / 1e9,
               n / tf / 1e9, kb / tk[0] / 1e9, sb / ts[0] / 1e9, tc / tf, tc / (tk[0] * n / kb));
        fflush(stdout);
    }
    free(a);
    free(b);
    return 0;
}

static int big(tn_cl_context *ctx, size_t mib, const unsigned *rl, unsigned nr, unsigned reps,
               uint32_t d0)
{
    tn_cl_bench_params bp;
    double ts[2];
    uint64_t bytes = 0;
    unsigned i, k;
    tn_status st;
    memset(&bp, 0, sizeof bp);
    bp.stream = stream_of(8, 0, d0);
    bp.bytes_per_call = (uint64_t)mib << 20;
    bp.calls = 1;
    bp.queues = 1;
    bp.kernel = TN_CL_BENCH_STORE;
    if ((st = best(ctx, &bp, reps, ts, &bytes)) != TN_OK)
        return fail("tn_cl_bench store", st, ctx);
    printf("\n## One launch of %zu MiB, kernel time from profiling events (best of %u)\n\n",
           mib, reps);
    printf("store kernel: %.3f ms, %.1f GB/s\n\n", ts[0] * 1e3, bytes / ts[0] / 1e9);
    printf("| rounds | key | kernel ms | GB/s | vs store |\n|---|---|---|---|---|\n");
    for (i = 0; i < nr; i++)
        for (k = 0; k < 2; k++) {
            double tk[2], ts2[2];
            uint64_t kb = 0;
            bp.kernel = TN_CL_BENCH_STREAM;
            bp.stream = stream_of(rl[i], (int)k, d0);
            if ((st = best(ctx, &bp, reps, tk, &kb)) != TN_OK)
                return fail("tn_cl_bench", st, ctx);
            /* The store baseline again, next to this row, against drift (clocks, heat). */
            bp.kernel = TN_CL_BENCH_STORE;
            if ((st = best(ctx, &bp, reps, ts2, &bytes)) != TN_OK)
                return fail("tn_cl_bench store", st, ctx);
            if (ts2[0] < ts[0])
                ts[0] = ts2[0];
            printf("| %u | %s | %.3f | %.1f | %.1f%% |\n", rl[i], k ? "derived" : "fixed",
                   tk[0] * 1e3, kb / tk[0] / 1e9, 100.0 * ts2[0] / tk[0]);
            fflush(stdout);
        }
    printf("\nbest store kernel over the run: %.3f ms, %.1f GB/s\n", ts[0] * 1e3,
           bytes / ts[0] / 1e9);
    return 0;
}

static int calls(tn_cl_context *ctx, unsigned ncalls, size_t kib, const unsigned *ql,
                 unsigned nq, const unsigned *bl, unsigned nb, const unsigned *rl, unsigned nr,
                 unsigned reps, uint32_t d0)
{
    tn_cl_bench_params bp;
    unsigned q, i, k, bi;
    tn_status st;
    printf("\n## %u calls of %zu KiB, enqueued without waiting (best of %u)\n\n", ncalls, kib,
           reps);
    printf("GB/s over the device timeline (first START to last END, table uploads included); in"
           " brackets, bytes over the sum of kernel times, and over the host clock. batch: calls"
           " per launch (1: a launch per call; B > 1: tn_cl_batch's kernel, B calls a launch)\n\n");
    printf("| batch | queues | kernel | rounds | key | timeline GB/s | (kernel sum) | (host) |\n"
           "|---|---|---|---|---|---|---|---|\n");
    memset(&bp, 0, sizeof bp);
    bp.bytes_per_call = (uint64_t)kib << 10;
    bp.calls = ncalls;
    for (bi = 0; bi < nb; bi++)
        for (q = 0; q < nq; q++) {
            bp.queues = ql[q];
            bp.batch = bl[bi];
            for (i = 0; i <= nr; i++)
                for (k = 0; k < (i < nr ? 2u : 1u); k++) {
                    tn_cl_bench_result res, bestr = {0, 0.0, 0.0, 0.0};
                    unsigned r;
                    bp.kernel = i < nr ? TN_CL_BENCH_STREAM : TN_CL_BENCH_STORE;
                    bp.stream = stream_of(i < nr ? rl[i] : 8, (int)k, d0);
                    bestr.span_s = 1e30;
                    for (r = 0; r < reps; r++) {
                        if ((st = tn_cl_bench(ctx, 0, &bp, &res)) != TN_OK)
                            return fail("tn_cl_bench", st, ctx);
                        if (res.span_s < bestr.span_s)
                            bestr = res;
                    }
                    printf("| %u | %u |", bl[bi] > 1 ? bl[bi] : 1, ql[q]);
                    if (i < nr)
                        printf(" stream | %u | %s |", rl[i], k ? "derived" : "fixed");
                    else
                        printf(" store | - | - |");
                    printf(" %.1f | (%.1f) | (%.1f) |\n", bestr.bytes / bestr.span_s / 1e9,
                           bestr.bytes / bestr.kernel_s / 1e9, bestr.bytes / bestr.host_s / 1e9);
                    fflush(stdout);
                }
        }
    return 0;
}

/* N calls of K KiB into host memory: one tn_cl_fill_bytes after another, then one batch. */
static int host_calls(tn_cl_context *ctx, unsigned n, size_t kib, const unsigned *rl,
                      unsigned nr, unsigned reps, uint32_t d0)
{
    size_t call = kib << 10, total = (size_t)n * call, i;
    unsigned char *want = malloc(total), *got = malloc(total);
    unsigned ri, r, k;
    tn_status st;
    if (!want || !got)
        return fprintf(stderr, "cl_throughput: out of memory\n"), 1;
    printf("\n## %u calls of %zu KiB into host memory, read-back included (best of %u)\n\n", n,
           kib, reps);
    printf("| rounds | key | separate calls GB/s | one batch GB/s | batch / separate | bytes |\n"
           "|---|---|---|---|---|---|\n");
    memset(want, 0, total); /* page the buffers in before timing */
    for (ri = 0; ri < nr; ri++)
        for (k = 0; k < 2; k++) {
            tn_stream s = stream_of(rl[ri], (int)k, d0);
            double best[2] = {1e30, 1e30};
            int same = 1;
            if ((st = tn_fill_bytes(&s, 0, want, total, 0)) != TN_OK)
                return fail("tn_fill_bytes", st, ctx);
            for (r = 0; r < reps; r++) {
                tn_cl_batch *b = NULL;
                double t;
                memset(got, 0, total);
                t = now();
                for (i = 0; i < n; i++)
                    if ((st = tn_cl_fill_bytes(ctx, 0, &s, i * call, got + i * call, call)) !=
                        TN_OK)
                        return fail("tn_cl_fill_bytes", st, ctx);
                t = now() - t;
                best[0] = t < best[0] ? t : best[0];
                same = same && memcmp(got, want, total) == 0;
                memset(got, 0, total);
                t = now();
                if ((st = tn_cl_batch_create(ctx, 0, &b)) != TN_OK)
                    return fail("tn_cl_batch_create", st, ctx);
                for (i = 0; i < n && st == TN_OK; i++)
                    st = tn_cl_batch_add(b, &s, i * call, got + i * call, call);
                if (st == TN_OK)
                    st = tn_cl_batch_run(b);
                tn_cl_batch_free(b);
                if (st != TN_OK)
                    return fail("tn_cl_batch", st, ctx);
                t = now() - t;
                best[1] = t < best[1] ? t : best[1];
                same = same && memcmp(got, want, total) == 0;
            }
            printf("| %u | %s | %.2f | %.2f | %.2fx | %s |\n", rl[ri], k ? "derived" : "fixed",
                   total / best[0] / 1e9, total / best[1] / 1e9, best[0] / best[1],
                   same ? "= C core" : "DIFFERENT");
            fflush(stdout);
            if (!same)
                return 1;
        }
    free(want);
    free(got);
    return 0;
}

static int verify(tn_cl_context *ctx, size_t mib, uint32_t d0)
{
    size_t n = (mib << 20) + 5;
    unsigned char *a = malloc(n), *b = malloc(n);
    unsigned rounds[3] = {3, 8, 32}, i;
    if (!a || !b)
        return fprintf(stderr, "cl_throughput: out of memory\n"), 1;
    printf("\n## Verify: %zu bytes at byte offset 0x2fffffffb, counter 2^32 - 7\n\n", n);
    for (i = 0; i < 3; i++) {
        tn_stream s = stream_of(rounds[i], i != 1, d0);
        tn_status st;
        double t;
        s.counter = 0xFFFFFFF9u;
        if ((st = tn_fill_bytes(&s, 0x2fffffffbull, a, n, 0)) != TN_OK)
            return fail("tn_fill_bytes", st, ctx);
        memset(b, 0, n);
        t = now();
        if ((st = tn_cl_fill_bytes(ctx, TN_CL_ALL, &s, 0x2fffffffbull, b, n)) != TN_OK)
            return fail("tn_cl_fill_bytes", st, ctx);
        t = now() - t;
        printf("rounds %u, %s key: %s (fill with read-back %.2f GB/s)\n", rounds[i],
               i != 1 ? "derived" : "fixed", memcmp(a, b, n) == 0 ? "identical" : "DIFFERENT",
               n / t / 1e9);
        if (memcmp(a, b, n) != 0)
            return 1;
    }
    free(a);
    free(b);
    return 0;
}

/* ---- --user-buffer ------------------------------------------------------------------------ */

/* The cl_device_id of list index `index` (tn_cl_list_devices' order: platforms in the loader's
 * order, each platform's devices), or NULL. */
static cl_device_id device_of_index(unsigned index)
{
    cl_platform_id plats[16];
    cl_uint np = 0, p, nd;
    unsigned at = 0;
    if (clGetPlatformIDs(16, plats, &np) != CL_SUCCESS)
        return NULL;
    for (p = 0; p < np && p < 16; p++) {
        cl_device_id devs[64];
        if (clGetDeviceIDs(plats[p], CL_DEVICE_TYPE_ALL, 64, devs, &nd) != CL_SUCCESS)
            continue;
        if (index < at + nd)
            return devs[index - at];
        at += nd;
    }
    return NULL;
}

static int cl_fail(const char *what, cl_int e)
{
    fprintf(stderr, "cl_throughput: %s: %s\n", what, tn_cl_error_name(e));
    return 1;
}

static int prog_fail(const char *what, tn_status st, const tn_cl_program *tp)
{
    const char *call = "";
    int code = tn_cl_program_last_error(tp, &call);
    fprintf(stderr, "cl_throughput: %s: %s%s%s%s %s\n%s", what, tn_strerror(st),
            code ? " (" : "", code ? call : "", code ? ")" : "", code ? tn_cl_error_name(code) : "",
            tn_cl_program_build_log(tp));
    return 1;
}

/* One timed fill into buf: bytes [offset, offset + n) of s from buf byte off. *kernel_s is the
 * done event's START to END (the kernel itself when the fill is one launch), *span_s a marker's
 * END just before to done's END (every launch of the fill); -1 where the driver gave no times. */
static int timed_fill(tn_cl_program *tp, cl_command_queue q, cl_mem buf, size_t off,
                      const tn_stream *s, uint64_t offset, size_t n, double *kernel_s,
                      double *span_s)
{
    cl_event m = NULL, done = NULL;
    cl_ulong m_end = 0, start = 0, end = 0;
    cl_int e;
    tn_status st;
    int rc = 0;
    *kernel_s = *span_s = -1.0;
    if ((e = clEnqueueMarkerWithWaitList(q, 0, NULL, &m)) != CL_SUCCESS)
        return cl_fail("clEnqueueMarkerWithWaitList", e);
    if ((st = tn_cl_enqueue_stream(tp, q, buf, off, s, offset, n, 0, NULL, &done)) != TN_OK)
        rc = prog_fail("tn_cl_enqueue_stream", st, tp);
    else if ((e = clFinish(q)) != CL_SUCCESS)
        rc = cl_fail("clFinish", e);
    else if (clGetEventProfilingInfo(done, CL_PROFILING_COMMAND_START, sizeof start, &start,
                                     NULL) == CL_SUCCESS &&
             clGetEventProfilingInfo(done, CL_PROFILING_COMMAND_END, sizeof end, &end, NULL) ==
                 CL_SUCCESS &&
             end >= start) {
        *kernel_s = (double)(end - start) * 1e-9;
        if (clGetEventProfilingInfo(m, CL_PROFILING_COMMAND_END, sizeof m_end, &m_end, NULL) ==
                CL_SUCCESS &&
            m_end > 0 && end >= m_end)
            *span_s = (double)(end - m_end) * 1e-9;
    }
    clReleaseEvent(m);
    if (done)
        clReleaseEvent(done);
    return rc;
}

/* 0 when the fill of buf [off, off + n) equals the C core's bytes [offset, offset + n), 1 when
 * it differs, -1 (after a message) when either could not be read. */
static int user_check(cl_command_queue q, cl_mem buf, size_t off, const tn_stream *s,
                      uint64_t offset, size_t n, unsigned char *want, unsigned char *got)
{
    cl_int e;
    tn_status st;
    if ((st = tn_fill_bytes(s, offset, want, n, 0)) != TN_OK)
        return -fail("tn_fill_bytes", st, NULL);
    if ((e = clEnqueueReadBuffer(q, buf, CL_TRUE, off, n, got, 0, NULL, NULL)) != CL_SUCCESS)
        return -cl_fail("clEnqueueReadBuffer", e);
    return memcmp(want, got, n) != 0;
}

static int user_buffer(tn_cl_context *ctx, unsigned device, size_t mib, const unsigned *rl,
                       unsigned nr, unsigned reps, uint32_t d0)
{
    /* Fills: offset 0; lined-up odd offsets (3 and 3: head, body, tail); 4 bytes off the
     * blocks (u32 from an odd index: tn_fill_words); 1 byte off (exact bytes throughout). */
    static const struct {
        const char *name;
        size_t off, less;
        uint64_t offset;
    } fills[] = {
        {"offset 0", 0, 0, 0},
        {"odd, lined up", 3, 11, 8 * 1000 + 3},
        {"4 bytes off", 0, 4, 4},
        {"1 byte off", 0, 1, 1},
    };
    size_t n = mib << 20, i;
    cl_device_id dev = device_of_index(device);
    cl_context c = NULL;
    cl_command_queue q = NULL;
    cl_mem buf = NULL;
    cl_int e;
    tn_cl_program *tp = NULL;
    tn_status st;
    unsigned char *want = malloc(n), *got = malloc(n);
    unsigned ri, k, r;
    int rc = 0;
    if (!want || !got) {
        rc = 1;
        fprintf(stderr, "cl_throughput: out of memory\n");
        goto done;
    }
    if (!dev) {
        rc = 1;
        fprintf(stderr, "cl_throughput: no device %u\n", device);
        goto done;
    }
    c = clCreateContext(NULL, 1, &dev, NULL, NULL, &e);
    if (e != CL_SUCCESS) {
        c = NULL;
        rc = cl_fail("clCreateContext", e);
        goto done;
    }
    q = clCreateCommandQueue(c, dev, CL_QUEUE_PROFILING_ENABLE, &e);
    if (e != CL_SUCCESS) {
        q = NULL;
        rc = cl_fail("clCreateCommandQueue", e);
        goto done;
    }
    buf = clCreateBuffer(c, CL_MEM_READ_WRITE, n, NULL, &e);
    if (e != CL_SUCCESS) {
        buf = NULL;
        rc = cl_fail("clCreateBuffer", e);
        goto done;
    }
    if ((st = tn_cl_program_create(&tp, c, dev, NULL)) != TN_OK) {
        rc = prog_fail("tn_cl_program_create", st, tp);
        goto done;
    }
    printf("\n## Into a user buffer: %zu MiB with tn_cl_enqueue_stream on the caller's context"
           " and queue (best of %u)\n\n",
           mib, reps);
    printf("Store and stream kernel: tn_cl_bench, one launch of %zu MiB (the context's geometry;"
           " the program uses the default). user: the done event's START to END (one launch at"
           " offset 0); span: a marker's END before the call to the done event's END (every"
           " launch). GB/s of the requested bytes.\n\n",
           mib);
    printf("| rounds | key | store GB/s | stream kernel GB/s | fill | user GB/s | span GB/s |"
           " user / store | span / store | = C core |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n");
    for (ri = 0; ri < nr && !rc; ri++)
        for (k = 0; k < 2 && !rc; k++) {
            tn_stream s = stream_of(rl[ri], (int)k, d0);
            tn_cl_bench_params bp;
            double ts[2], tk[2];
            uint64_t sb = 0, kb = 0;
            memset(&bp, 0, sizeof bp);
            bp.stream = s;
            bp.bytes_per_call = n;
            bp.calls = 1;
            bp.queues = 1;
            bp.kernel = TN_CL_BENCH_STORE;
            if ((st = best(ctx, &bp, reps, ts, &sb)) != TN_OK) {
                rc = fail("tn_cl_bench store", st, ctx);
                break;
            }
            bp.kernel = TN_CL_BENCH_STREAM;
            if ((st = best(ctx, &bp, reps, tk, &kb)) != TN_OK) {
                rc = fail("tn_cl_bench", st, ctx);
                break;
            }
            for (i = 0; i < sizeof fills / sizeof fills[0] && !rc; i++) {
                size_t len = n - fills[i].less;
                double bk = 1e30, bs = 1e30, tkr, tsr;
                int same;
                /* Warm-up: the first launch pays for lazy set-up. */
                rc = timed_fill(tp, q, buf, fills[i].off, &s, fills[i].offset, len, &tkr, &tsr);
                for (r = 0; r < reps && !rc; r++) {
                    rc = timed_fill(tp, q, buf, fills[i].off, &s, fills[i].offset, len, &tkr,
                                    &tsr);
                    if (tkr >= 0 && tkr < bk)
                        bk = tkr;
                    if (tsr >= 0 && tsr < bs)
                        bs = tsr;
                }
                if (rc)
                    break;
                same = user_check(q, buf, fills[i].off, &s, fills[i].offset, len, want, got);
                if (same < 0) {
                    rc = 1;
                    break;
                }
                same = !same;
                printf("| %u | %s | %.1f | %.1f | %s |", rl[ri], k ? "derived" : "fixed",
                       sb / ts[0] / 1e9, kb / tk[0] / 1e9, fills[i].name);
                if (i == 0 && bk < 1e30)
                    printf(" %.1f |", len / bk / 1e9);
                else
                    printf(" - |");
                if (bs < 1e30)
                    printf(" %.1f |", len / bs / 1e9);
                else
                    printf(" n/a |");
                if (i == 0 && bk < 1e30)
                    printf(" %.1f%% |", 100.0 * (len / bk) / (sb / ts[0]));
                else
                    printf(" - |");
                if (bs < 1e30)
                    printf(" %.1f%% |", 100.0 * (len / bs) / (sb / ts[0]));
                else
                    printf(" n/a |");
                printf(" %s |\n", same ? "yes" : "DIFFERENT");
                fflush(stdout);
                if (!same)
                    rc = 1;
            }
        }
done:
    tn_cl_program_free(tp);
    if (buf)
        clReleaseMemObject(buf);
    if (q)
        clReleaseCommandQueue(q);
    if (c)
        clReleaseContext(c);
    free(want);
    free(got);
    return rc;
}

/* The list index of the first GPU (0 when there is none). */
static unsigned first_gpu(void)
{
    tn_cl_device_info info[16];
    unsigned n = 0, i;
    if (tn_cl_list_devices(TN_CL_IDS_AUTO, info, 16, &n) != TN_OK)
        return 0;
    for (i = 0; i < n && i < 16; i++)
        if (info[i].is_gpu)
            return i;
    return 0;
}

int main(int argc, char **argv)
{
    unsigned rl[MAX_ROUNDS] = {2, 4, 8, 16}, nr = 4, ql[8] = {1}, nq = 1, reps = 5;
    unsigned bl[8] = {1}, nb = 1, device = 0, ncalls = 0, nhost = 0, i;
    size_t cmp_mib = 0, big_mib = 0, call_kib = 1024, verify_mib = 0, user_mib = 0;
    tn_cl_params p;
    tn_cl_context *ctx = NULL;
    tn_cl_device_info info;
    tn_status st;
    int rc = 0;
    tn_cl_params_default(&p);
    for (i = 1; i < (unsigned)argc; i++) {
        const char *a = argv[i], *v = i + 1 < (unsigned)argc ? argv[i + 1] : NULL;
        if (!v) {
            fprintf(stderr, "cl_throughput: %s needs a value (see the top of cl_throughput.c)\n",
                    a);
            return 2;
        }
        if (strcmp(a, "--device") == 0)
            device = strcmp(v, "gpu") == 0 ? first_gpu() : (unsigned)atoi(v);
        else if (strcmp(a, "--bpw") == 0)
            p.blocks_per_item = (unsigned)atoi(v);
        else if (strcmp(a, "--reps") == 0)
            reps = (unsigned)atoi(v) ? (unsigned)atoi(v) : 1;
        else if (strcmp(a, "--rounds") == 0)
            nr = parse_list(v, rl, MAX_ROUNDS);
        else if (strcmp(a, "--compare") == 0)
            cmp_mib = (size_t)atoi(v);
        else if (strcmp(a, "--big") == 0)
            big_mib = (size_t)atoi(v);
        else if (strcmp(a, "--calls") == 0)
            ncalls = (unsigned)atoi(v);
        else if (strcmp(a, "--call-kib") == 0)
            call_kib = (size_t)atoi(v);
        else if (strcmp(a, "--queues") == 0)
            nq = parse_list(v, ql, 8);
        else if (strcmp(a, "--batch") == 0)
            nb = parse_list(v, bl, 8);
        else if (strcmp(a, "--host-calls") == 0)
            nhost = (unsigned)atoi(v);
        else if (strcmp(a, "--verify") == 0)
            verify_mib = (size_t)atoi(v);
        else if (strcmp(a, "--user-buffer") == 0)
            user_mib = (size_t)atoi(v);
        else {
            fprintf(stderr, "cl_throughput: unknown option %s\n", a);
            return 2;
        }
        i++;
    }
    p.devices = &device;
    p.ndevices = 1;
    if ((st = tn_cl_context_create(&ctx, &p)) != TN_OK)
        return fail("opening the device", st, ctx);
    if ((st = tn_cl_build(ctx)) != TN_OK || (st = tn_cl_device(ctx, 0, &info)) != TN_OK) {
        rc = fail("building", st, ctx);
        tn_cl_context_free(ctx);
        return rc;
    }
    printf("# device %u: %s (%s; %s)\n", device, info.name, info.platform, info.driver);
    if (p.blocks_per_item)
        printf("# blocks per work-item: %u\n", p.blocks_per_item);
    else
        printf("# blocks per work-item: the default (64 on CPUs, 2 on GPUs)\n");
    if (verify_mib && !rc)
        rc = verify(ctx, verify_mib, info.d0);
    if (cmp_mib && !rc)
        rc = compare(ctx, cmp_mib, rl, nr, reps, info.d0);
    if (big_mib && !rc)
        rc = big(ctx, big_mib, rl, nr, reps, info.d0);
    if (ncalls && !rc)
        rc = calls(ctx, ncalls, call_kib, ql, nq, bl, nb, rl, nr, reps, info.d0);
    if (nhost && !rc)
        rc = host_calls(ctx, nhost, call_kib, rl, nr, reps, info.d0);
    if (user_mib && !rc)
        rc = user_buffer(ctx, device, user_mib, rl, nr, reps, info.d0);
    tn_cl_context_free(ctx);
    return rc;
}
