/* test_dist_cl.c - distributions on OpenCL devices against the C core and the frozen values,
 * bit for bit, and teagen sample --backend opencl against --backend cpu.
 *
 * PoCL gives two identical CPU devices with POCL_DEVICES="pthread pthread" (set here unless the
 * caller chose); one context over both, built once, shared by the tests (run without forking).
 * Without OpenCL (built without it, or no platform) the suite says what it skipped and passes. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if TN_WITH_OPENCL
#include "cl_internal.h" /* per-device work counters */
#include "teanoise_cl.h"
#endif
#include "teanoise.h"
#include "tn_test.h"

static tn_cl_context *ctx;
static unsigned ndev;

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    ck_assert_ptr_nonnull(p);
    return p;
}

static tn_dist dists(int i)
{
    switch (i) {
    case 0: return tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F32, 1.0, 2.0);
    case 1: return tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F64, 0.0, 1.0);
    case 2: return tn_dist_make(TN_DIST_EXPONENTIAL, TN_TYPE_F32, 1.0, 0.0);
    case 3: return tn_dist_make(TN_DIST_EXPONENTIAL, TN_TYPE_F64, 3.5, 0.0);
    case 4: return tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F32, 0.0, 1.0);
    case 5: return tn_dist_make(TN_DIST_UNIFORM, TN_TYPE_F64, -1e10, 1e10);
    case 6: return tn_dist_make_integer(TN_TYPE_I32, INT32_MIN, INT32_MAX);
    case 7: return tn_dist_make_integer(TN_TYPE_I64, -3, 3);
    default: return tn_dist_make_integer(TN_TYPE_I64, INT64_MIN + 5, INT64_MAX);
    }
}

typedef struct ccase {
    unsigned rounds;
    uint64_t counter, offset;
    size_t n;
    size_t chunk; /* bytes per launch, 0 = the default */
} ccase;

static const ccase ccases[] = {
    {8, 0, 0, 100003, 0},
    {8, 0, 1, 100003, 65536},               /* many chunks over both devices, odd start */
    {4, 0xFFFFFFF0u, 3, 777, 0},            /* low counter word wraps */
    {2, UINT64_MAX - 20, 0, 101, 1024},     /* 64-bit counter wraps, small chunks */
    {8, 5, UINT64_MAX - 4000, 4001, 4096},  /* the range ends at 2^64 */
};

/* Every distribution, every case, on all devices and on device 0: the C core's bytes, nothing
 * written past the end. */
START_TEST(matches_core)
{
    const ccase *c = &ccases[_i];
    tn_stream s;
    size_t bytes = c->n * 8 + 8;
    unsigned char *ref = xmalloc(bytes), *got = xmalloc(bytes);
    int di;
    unsigned dev;
    s.key = _i & 1 ? tn_device_key(4, 99) : TN_KEY_FIXED;
    s.rounds = c->rounds;
    s.counter = c->counter;
    if (c->chunk)
        ck_assert_int_eq(tn_cl_set_chunk_bytes(ctx, c->chunk), TN_OK);
    for (di = 0; di < 9; di++) {
        tn_dist d = dists(di);
        size_t len = c->n * tn_dist_type_size(d.type);
        ck_assert_int_eq(tn_fill_dist(&s, &d, c->offset, ref, c->n, 0), TN_OK);
        for (dev = 0; dev < 2; dev++) {
            memset(got, 0x5A, bytes);
            ck_assert_int_eq(
                tn_cl_fill_dist(ctx, dev ? 0u : TN_CL_ALL, &s, &d, c->offset, got, c->n), TN_OK);
            ck_assert_msg(memcmp(ref, got, len) == 0, "case %d distribution %d device %s differs",
                          _i, di, dev ? "0" : "all");
            ck_assert_uint_eq(got[len], 0x5A);
        }
    }
    ck_assert_int_eq(tn_cl_set_chunk_bytes(ctx, (size_t)64 << 20), TN_OK);
    free(ref);
    free(got);
}
END_TEST

#if TN_WITH_OPENCL
/* With small chunks a draw over every device runs on each of them. */
START_TEST(every_device_takes_part)
{
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    tn_dist d = dists(0);
    const size_t n = 1 << 16;
    float *out = xmalloc(n * sizeof *out);
    uint64_t before[16];
    unsigned i;
    ck_assert_uint_le(ndev, 16);
    for (i = 0; i < ndev; i++)
        before[i] = ctx->dev[i].k.launches;
    ck_assert_int_eq(tn_cl_set_chunk_bytes(ctx, 16384), TN_OK);
    ck_assert_int_eq(tn_cl_fill_dist(ctx, TN_CL_ALL, &s, &d, 0, out, n), TN_OK);
    for (i = 0; i < ndev; i++)
        ck_assert_msg(ctx->dev[i].k.launches > before[i], "device %u did not take part", i);
    ck_assert_int_eq(tn_cl_set_chunk_bytes(ctx, (size_t)64 << 20), TN_OK);
    free(out);
}
END_TEST
#endif

#if TN_WITH_OPENCL
/* teanoise_cl.h: into a buffer of the test's own context, at a byte offset, nothing else of the
 * buffer written; the argument checks. */
START_TEST(into_callers_buffer)
{
    cl_platform_id plat;
    cl_device_id dev;
    cl_context c;
    cl_command_queue q;
    cl_mem buf;
    cl_int e;
    cl_event ev = NULL;
    tn_cl_program *tp = NULL;
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 77};
    const size_t n = 10007, off = 16, bytes = n * 8 + 64;
    unsigned char *got = xmalloc(bytes), *want = xmalloc(n * 8);
    int di;
    size_t i;
    ck_assert_int_eq(clGetPlatformIDs(1, &plat, NULL), CL_SUCCESS);
    ck_assert_int_eq(clGetDeviceIDs(plat, CL_DEVICE_TYPE_ALL, 1, &dev, NULL), CL_SUCCESS);
    c = clCreateContext(NULL, 1, &dev, NULL, NULL, &e);
    ck_assert_int_eq(e, CL_SUCCESS);
    q = clCreateCommandQueue(c, dev, 0, &e);
    ck_assert_int_eq(e, CL_SUCCESS);
    buf = clCreateBuffer(c, CL_MEM_READ_WRITE, bytes, NULL, &e);
    ck_assert_int_eq(e, CL_SUCCESS);
    ck_assert_int_eq(tn_cl_program_create(&tp, c, dev, NULL), TN_OK);
    for (di = 0; di < 9; di++) {
        tn_dist d = dists(di);
        size_t sz = tn_dist_type_size(d.type);
        memset(got, 0xA5, bytes);
        ck_assert_int_eq(clEnqueueWriteBuffer(q, buf, CL_TRUE, 0, bytes, got, 0, NULL, NULL),
                         CL_SUCCESS);
        ck_assert_int_eq(tn_cl_enqueue_dist(tp, q, buf, off, &s, &d, 3, n, 0, NULL, &ev), TN_OK);
        ck_assert_ptr_nonnull(ev);
        ck_assert_int_eq(clEnqueueReadBuffer(q, buf, CL_TRUE, 0, bytes, got, 1, &ev, NULL),
                         CL_SUCCESS);
        clReleaseEvent(ev);
        ck_assert_int_eq(tn_fill_dist(&s, &d, 3, want, n, 0), TN_OK);
        ck_assert_msg(memcmp(got + off, want, n * sz) == 0, "distribution %d differs", di);
        for (i = 0; i < off; i++)
            ck_assert_uint_eq(got[i], 0xA5);
        for (i = off + n * sz; i < bytes; i++)
            ck_assert_uint_eq(got[i], 0xA5);
    }
    {
        tn_dist d = dists(1), bad = tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F64, 0.0, -1.0);
        ck_assert_int_eq(tn_cl_enqueue_dist(NULL, q, buf, 0, &s, &d, 0, 4, 0, NULL, NULL),
                         TN_ERR_INVALID_ARGUMENT);
        ck_assert_int_eq(tn_cl_enqueue_dist(tp, q, buf, 0, &s, &bad, 0, 4, 0, NULL, NULL),
                         TN_ERR_INVALID_ARGUMENT);
        ck_assert_int_eq(tn_cl_enqueue_dist(tp, q, buf, 4, &s, &d, 0, 4, 0, NULL, NULL),
                         TN_ERR_INVALID_ARGUMENT); /* not a multiple of 8 */
        ck_assert_int_eq(tn_cl_enqueue_dist(tp, q, buf, 8, &s, &d, 0, bytes / 8, 0, NULL, NULL),
                         TN_ERR_INVALID_ARGUMENT); /* past the end */
        ck_assert_int_eq(tn_cl_enqueue_dist(tp, q, NULL, 0, &s, &d, 0, 4, 0, NULL, NULL),
                         TN_ERR_INVALID_ARGUMENT);
        ck_assert_int_eq(tn_cl_enqueue_dist(tp, q, buf, 0, &s, &d, UINT64_MAX, 2, 0, NULL, NULL),
                         TN_ERR_OVERFLOW);
        ck_assert_int_eq(tn_cl_enqueue_dist(tp, q, NULL, 0, &s, &d, 0, 0, 0, NULL, &ev), TN_OK);
        ck_assert_ptr_nonnull(ev); /* a marker */
        ck_assert_int_eq(clWaitForEvents(1, &ev), CL_SUCCESS);
        clReleaseEvent(ev);
    }
    tn_cl_program_free(tp);
    clReleaseMemObject(buf);
    clReleaseCommandQueue(q);
    clReleaseContext(c);
    free(got);
    free(want);
}
END_TEST
#endif

/* The frozen values of the Python reference, through the devices. */
START_TEST(frozen_values)
{
    static const char *const tags[] = {"normal_f32", "normal_f64", "exponential_f32",
                                       "exponential_f64", "uniform_f32", "uniform_f64",
                                       "integer_i32", "integer_i64"};
    size_t t, total = 0;
    for (t = 0; t < sizeof tags / sizeof tags[0]; t++) {
        FILE *f = tn_test_open_src("tests/kat/vectors.txt");
        char rest[512];
        ck_assert_ptr_nonnull(f);
        while (tn_test_kat_next(f, tags[t], rest, sizeof rest)) {
            tn_stream s;
            unsigned long long c, i, a = 0, b = 0, w = 0;
            long long lo, hi, v;
            int off = 0;
            tn_dist d;
            uint64_t got[3], want;
            size_t sz;
            ck_assert_int_eq(sscanf(rest, "%u %x %x %x %x %llx %llx %n", &s.rounds, &s.key.k[0],
                                    &s.key.k[1], &s.key.k[2], &s.key.k[3], &c, &i, &off),
                             7);
            s.counter = c;
            if (t >= 6) {
                ck_assert_int_eq(sscanf(rest + off, "%lld %lld %lld", &lo, &hi, &v), 3);
                d = tn_dist_make_integer(t == 6 ? TN_TYPE_I32 : TN_TYPE_I64, lo, hi);
                want = (uint64_t)v;
            } else {
                float fa, fb;
                double da, db;
                uint32_t ua, ub;
                if (t == 2 || t == 3)
                    ck_assert_int_eq(sscanf(rest + off, "%llx %llx", &a, &w), 2);
                else
                    ck_assert_int_eq(sscanf(rest + off, "%llx %llx %llx", &a, &b, &w), 3);
                ua = (uint32_t)a;
                ub = (uint32_t)b;
                memcpy(&fa, &ua, 4);
                memcpy(&fb, &ub, 4);
                memcpy(&da, &a, 8);
                memcpy(&db, &b, 8);
                d = tn_dist_make(t < 2 ? TN_DIST_NORMAL : t < 4 ? TN_DIST_EXPONENTIAL : TN_DIST_UNIFORM,
                         t % 2 ? TN_TYPE_F64 : TN_TYPE_F32, t % 2 ? da : fa, t % 2 ? db : fb);
                want = w;
            }
            sz = tn_dist_type_size(d.type);
            /* the value with its neighbours where the range allows */
            {
                uint64_t first = i > 0 ? i - 1 : 0;
                size_t n = i == UINT64_MAX ? 2 : 3, at = (size_t)(i - first);
                uint64_t bits = 0;
                ck_assert_int_eq(tn_cl_fill_dist(ctx, TN_CL_ALL, &s, &d, first, got, n), TN_OK);
                memcpy(&bits, (char *)got + at * sz, sz);
                if (d.type == TN_TYPE_I32)
                    bits = (uint64_t)(int64_t)(int32_t)(uint32_t)bits;
                ck_assert_msg(bits == want, "%s %s: got %016llx", tags[t], rest,
                              (unsigned long long)bits);
            }
            total++;
        }
        fclose(f);
    }
    ck_assert_uint_ge(total, 2900);
}
END_TEST

START_TEST(bad_arguments)
{
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    tn_dist d = dists(1), bad = tn_dist_make(TN_DIST_NORMAL, TN_TYPE_F64, 0.0, 0.0);
    double out[4];
    ck_assert_int_eq(tn_cl_fill_dist(NULL, TN_CL_ALL, &s, &d, 0, out, 4), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_fill_dist(ctx, TN_CL_ALL, NULL, &d, 0, out, 4), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_fill_dist(ctx, TN_CL_ALL, &s, &bad, 0, out, 4), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_fill_dist(ctx, TN_CL_ALL, &s, &d, UINT64_MAX, out, 2), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_cl_fill_dist(ctx, TN_CL_ALL, &s, &d, 0, NULL, 2), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_fill_dist(ctx, ndev, &s, &d, 0, out, 2), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_fill_dist(ctx, TN_CL_ALL, &s, &d, 0, NULL, 0), TN_OK);
    s.rounds = 65;
    ck_assert_int_eq(tn_cl_fill_dist(ctx, TN_CL_ALL, &s, &d, 0, out, 4), TN_ERR_ROUNDS);
}
END_TEST

/* teagen sample: the same file from --backend opencl (every device) and --backend cpu. */
START_TEST(teagen_backends_agree)
{
    static const char *const args[] = {
        "normal --count 100001 --offset 3",
        "normal --type f32 --mean 2 --sd 3 --count 4097 --key derived --seed 9",
        "exponential --type f32 --lambda 0.5 --count 5000 --rounds 4",
        "exponential --count 5000 --counter 4294967290",
        "uniform --low -3 --high 3 --count 1000",
        "uniform --type f32 --count 1000 --offset 18446744073709550615",
        "integer --high 6 --count 9999",
        "integer --type i32 --low -100 --high 100 --count 333 --offset 1",
        "integer --low -9223372036854775808 --high 9223372036854775807 --count 1000"};
    char *dir = tn_test_tmpdir();
    char cmd[8192], err[4096];
    size_t i;
    ck_assert_ptr_nonnull(dir);
    for (i = 0; i < sizeof args / sizeof args[0]; i++) {
        snprintf(cmd, sizeof cmd,
                 "set -e; cd '%s'; T='%s'; $T sample %s --backend cpu -o c.npy; "
                 "$T sample %s --backend opencl -o g.npy; $T sample %s --backend opencl "
                 "--devices 0 -o - > g0.raw; cmp c.npy g.npy; tail -c $(stat -c %%s g0.raw) c.npy "
                 "| cmp - g0.raw",
                 dir, tn_test_teagen(), args[i], args[i], args[i]);
        ck_assert_msg(tn_test_sh(cmd, err, sizeof err) == 0, "sample %s: %s", args[i], err);
    }
    tn_test_rmdir(dir);
}
END_TEST

int main(void)
{
    Suite *s;
    TCase *t;
    SRunner *sr;
    unsigned n = 0;
    tn_status st;
    int failed;
    if (!tn_cl_available()) {
        printf("SKIPPED: built without OpenCL (WITH_OPENCL=0): distributions on OpenCL\n");
        return EXIT_SUCCESS;
    }
    setenv("POCL_DEVICES", "pthread pthread", 0);
    st = tn_cl_list_devices(TN_CL_IDS_AUTO, NULL, 0, &n);
    if (st != TN_OK) {
        printf("test_dist_cl: listing OpenCL devices failed: %s\n", tn_strerror(st));
        return EXIT_FAILURE;
    }
    if (n == 0) {
        printf("SKIPPED: no OpenCL platform: distributions on OpenCL\n");
        return EXIT_SUCCESS;
    }
    st = tn_cl_context_create(&ctx, NULL);
    if (st == TN_OK)
        st = tn_cl_build(ctx);
    if (st != TN_OK) {
        printf("test_dist_cl: opening the OpenCL devices failed: %s\n%s\n", tn_strerror(st),
               tn_cl_build_log(ctx));
        tn_cl_context_free(ctx);
        return EXIT_FAILURE;
    }
    ndev = tn_cl_device_count(ctx);
    printf("test_dist_cl: %u OpenCL device(s)\n", ndev);
    s = suite_create("dist_cl");
    t = tcase_create("opencl");
    tcase_set_timeout(t, 300);
    tcase_add_loop_test(t, matches_core, 0, (int)(sizeof ccases / sizeof ccases[0]));
#if TN_WITH_OPENCL
    tcase_add_test(t, every_device_takes_part);
    tcase_add_test(t, into_callers_buffer);
#endif
    tcase_add_test(t, frozen_values);
    tcase_add_test(t, bad_arguments);
    tcase_add_test(t, teagen_backends_agree);
    suite_add_tcase(s, t);
    sr = srunner_create(s);
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    tn_cl_context_free(ctx);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
