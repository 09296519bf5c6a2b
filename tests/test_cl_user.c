/* test_cl_user.c - what a user's own OpenCL code sees, against the C core bit for bit:
 *   - teanoise_cl.h on this test's own cl_context and queues: streams (bytes, u32) and noise
 *     written into its buffers, read back with clEnqueueReadBuffer, at every alignment, with
 *     the bytes around the range untouched; argument errors; events and queues honoured;
 *   - teanoise_core.h included by this test's own kernel, built with "-I DIR", DIR the source
 *     tree's include/ or $TN_CORE_INCLUDE (an installed include folder).
 * The device is the first GPU, else list device 0, or list device $TN_CL_USER_DEVICE. PoCL
 * builds slowly, so the program is built once and shared, and the tests do not fork.
 * CK_RUN_CASE=core_header runs the header test alone. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "teanoise.h"
#include "tn_test.h"

#if TN_WITH_OPENCL
#include "cl_internal.h" /* per-program work counters and launch limits */
#include "noise_internal.h"
#include "teanoise_cl.h"

static cl_device_id dev, dev_other; /* dev_other: another device of ctx, or NULL */
static cl_context ctx, ctx2;        /* ctx2: a second context on dev */
static cl_command_queue q, q_side, q_ooo, q2, q_other; /* q_ooo may be NULL */
static tn_cl_program *prog;
static size_t unit_bytes; /* the program's work-group unit of whole blocks, in bytes */

#define CL_OK(expr) ck_assert_int_eq((int)(expr), CL_SUCCESS)

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    ck_assert_ptr_nonnull(p);
    return p;
}

static cl_mem new_buf(cl_context c, cl_mem_flags flags, size_t n)
{
    cl_int e;
    cl_mem b = clCreateBuffer(c, flags, n, NULL, &e);
    CL_OK(e);
    return b;
}

/* Every byte of b (n bytes) set to v, on queue qq, blocking. */
static void set_bytes(cl_command_queue qq, cl_mem b, size_t n, unsigned char v)
{
    unsigned char *h = xmalloc(n);
    memset(h, v, n);
    CL_OK(clEnqueueWriteBuffer(qq, b, CL_TRUE, 0, n, h, 0, NULL, NULL));
    free(h);
}

/* The n bytes of b, read on queue qq (blocking, after the events in wait). */
static unsigned char *get_bytes(cl_command_queue qq, cl_mem b, size_t n, cl_uint nwait,
                                const cl_event *wait)
{
    unsigned char *h = xmalloc(n);
    CL_OK(clEnqueueReadBuffer(qq, b, CL_TRUE, 0, n, h, nwait, wait, NULL));
    return h;
}

/* Bytes [0, off) and [off + n, size) of h are all v. */
static void assert_untouched(const unsigned char *h, size_t size, size_t off, size_t n,
                             unsigned char v, const char *what)
{
    size_t i;
    for (i = 0; i < size; i++)
        if (i < off || i >= off + n)
            ck_assert_msg(h[i] == v, "%s: byte %zu outside [%zu, %zu) written", what, i, off,
                          off + n);
}

/* ---- the program ------------------------------------------------------------------------- */

START_TEST(program_create_arguments)
{
    tn_cl_program *p = (tn_cl_program *)&p; /* any non-NULL value: create must clear it */
    ck_assert_int_eq(tn_cl_program_create(NULL, ctx, dev, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_program_create(&p, NULL, dev, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_null(p);
    ck_assert_int_eq(tn_cl_program_create(&p, ctx, NULL, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_null(p);
    /* Options that change the floats, or teanoise's own macros: refused before any build. */
    ck_assert_int_eq(tn_cl_program_create(&p, ctx, dev, "-cl-fast-relaxed-math"),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_program_create(&p, ctx, dev, "-w -cl-mad-enable"),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_program_create(&p, ctx, dev, "-cl-denorms-are-zero"),
                     TN_ERR_INVALID_ARGUMENT);
    /* Built with it, PoCL's normal f64 values all differ from the C core's. */
    ck_assert_int_eq(tn_cl_program_create(&p, ctx, dev, "-cl-single-precision-constant"),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_program_create(&p, ctx, dev, "-DTN_BPW=4"), TN_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_null(p);
    tn_cl_program_free(NULL);
    ck_assert_str_eq(tn_cl_program_build_log(NULL), "");
    {
        const char *call = NULL;
        ck_assert_int_eq(tn_cl_program_last_error(NULL, &call), 0);
        ck_assert_str_eq(call, "");
        ck_assert_int_eq(tn_cl_program_last_error(prog, &call), 0);
    }
}
END_TEST

/* A broken kernel from $TEANOISE_CL_DIR: TN_ERR_CL_BUILD, a program that reports why (the
 * compiler's log, the failed call) and refuses to enqueue. */
START_TEST(program_build_failure)
{
    char *dir = tn_test_tmpdir();
    char path[4200];
    const char *call = NULL;
    tn_cl_program *p = NULL;
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    cl_mem b = new_buf(ctx, CL_MEM_READ_WRITE, 64);
    cl_event done = NULL;
    FILE *f;
    ck_assert_ptr_nonnull(dir);
    snprintf(path, sizeof path, "%s/tn_noise.cl", dir);
    f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs("__kernel void tn_noise(__global float *o) { o[0] = user_typo; }\n", f);
    ck_assert_int_eq(fclose(f), 0);
    ck_assert_int_eq(setenv("TEANOISE_CL_DIR", dir, 1), 0);
    printf("test_cl_user: building a deliberately broken kernel (compiler messages are "
           "expected)\n");
    fflush(stdout);
    ck_assert_int_eq(tn_cl_program_create(&p, ctx, dev, NULL), TN_ERR_CL_BUILD);
    ck_assert_int_eq(unsetenv("TEANOISE_CL_DIR"), 0);
    ck_assert_ptr_nonnull(p);
    ck_assert_msg(strstr(tn_cl_program_build_log(p), "user_typo") != NULL, "log: %s",
                  tn_cl_program_build_log(p));
    ck_assert_int_eq(tn_cl_program_last_error(p, &call), CL_BUILD_PROGRAM_FAILURE);
    ck_assert_str_eq(call, "clBuildProgram");
    ck_assert_int_eq(tn_cl_enqueue_stream(p, q, b, 0, &s, 0, 8, 0, NULL, &done),
                     TN_ERR_CL_BUILD);
    ck_assert_ptr_null(done);
    tn_cl_program_free(p);
    clReleaseMemObject(b);
    tn_test_rmdir(dir);
}
END_TEST

/* A device that is not in the context: refused (drivers disagree on how they would refuse the
 * build), by a program that makes every enqueue say so. */
START_TEST(program_device_not_in_context)
{
    tn_cl_program *p = NULL;
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    cl_mem b;
    cl_int e;
    cl_context only_other;
    if (!dev_other) {
        printf("test_cl_user: one device only: device-not-in-context check not run\n");
        return;
    }
    only_other = clCreateContext(NULL, 1, &dev_other, NULL, NULL, &e);
    CL_OK(e);
    b = new_buf(only_other, CL_MEM_READ_WRITE, 8);
    ck_assert_int_eq(tn_cl_program_create(&p, only_other, dev, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(p);
    ck_assert_int_eq(tn_cl_enqueue_stream(p, q_other, b, 0, &s, 0, 8, 0, NULL, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    tn_cl_program_free(p);
    clReleaseMemObject(b);
    clReleaseContext(only_other);
}
END_TEST

/* ---- streams ----------------------------------------------------------------------------- */

typedef struct range_case {
    uint64_t counter, offset;
    size_t n, buf_off;
} range_case;

/* Write case c of stream s through tn_cl_enqueue_stream into a guarded buffer, compare with
 * tn_fill_bytes; *body, *words and *range say whether the whole-block kernel (on a sub-buffer),
 * tn_fill_words and the exact-byte kernel ran. */
static void check_range(const tn_stream *s0, const range_case *c, int *body, int *words,
                        int *range)
{
    tn_stream s = *s0;
    size_t size = c->buf_off + c->n + 77;
    cl_mem b = new_buf(ctx, CL_MEM_READ_WRITE, size);
    unsigned char *want = xmalloc(c->n), *got;
    uint64_t blocks0 = prog->k.blocks, ranges0 = prog->k.range_launches;
    uint64_t words0 = prog->k.words_launches;
    cl_event done = NULL;
    cl_int status = 0;
    s.counter = c->counter;
    ck_assert_int_eq(tn_fill_bytes(&s, c->offset, want, c->n, 0), TN_OK);
    set_bytes(q, b, size, 0xA5);
    ck_assert_int_eq(
        tn_cl_enqueue_stream(prog, q, b, c->buf_off, &s, c->offset, c->n, 0, NULL, &done), TN_OK);
    ck_assert_ptr_nonnull(done);
    CL_OK(clWaitForEvents(1, &done));
    CL_OK(clGetEventInfo(done, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof status, &status, NULL));
    ck_assert_int_eq(status, CL_COMPLETE);
    clReleaseEvent(done);
    got = get_bytes(q, b, size, 0, NULL);
    ck_assert_msg(memcmp(got + c->buf_off, want, c->n) == 0,
                  "counter %llx offset %llu n %zu buf_off %zu rounds %u differs",
                  (unsigned long long)c->counter, (unsigned long long)c->offset, c->n, c->buf_off,
                  s.rounds);
    assert_untouched(got, size, c->buf_off, c->n, 0xA5, "stream");
    *words = prog->k.words_launches > words0;
    *body = prog->k.blocks > blocks0 && !*words;
    *range = prog->k.range_launches > ranges0;
    free(want);
    free(got);
    clReleaseMemObject(b);
}

static const unsigned rounds_list[] = {1, 2, 4, 8, 16, 32};

/* Every alignment of buffer and stream offsets, sizes from 1 byte to several work-group units,
 * counters across 2^32 and the 2^64 wrap, the last bytes of the stream; in default launches and
 * in many small ones; with the kernels each case must use. */
START_TEST(stream_matches_core)
{
    const size_t u = unit_bytes, align = prog->k.base_align < 8 ? 8 : prog->k.base_align;
    const range_case cases[] = {
        /* lined up (buf_off = offset mod 8): whole blocks where they fit */
        {0, 0, 1, 0},
        {0, 0, u, 0},                              /* exactly the unit: body alone */
        {0, 0, 4 * u, align},                      /* body alone, at an aligned offset */
        {0x100000000ull - 3, 3, 3 * u + 5, 3},     /* head, body, tail */
        {0x123456789ull, 13, 2 * u + align + 9, 5},
        {0xFFFFFFFFFFFFFF00ull, 7, 2 * u + 8195, align + 7}, /* counter wraps */
        {5, 0, u - 8, 0},                          /* short of a unit: exact bytes only */
        {0, 8, 4095, 0},
        /* not lined up: 4 bytes off (tn_fill_words), or exact bytes throughout */
        {0x123456789ull, 13, 2 * u + 3, 0},
        {0, 4, 2 * u, 0},
        {0x1FFFFFFFFull, 6, 3 * u + 100003, 2},
        {0, 12, 5 * u + 3, 16}, /* u32 from an odd index into a uint array */
        {0xFFFFFFFFull, 1, u + 1, 0},
        {0, 0, 3 * u + 1, 1},
        /* the last bytes of the stream's 2^64 */
        {0, UINT64_MAX - (u + 99), u + 100, (size_t)((UINT64_MAX - (u + 99)) % 8)},
        {0xFFFFFFFFFFFFFFFFull, UINT64_MAX - 9, 10, 0},
    };
    const size_t ncases = sizeof cases / sizeof cases[0];
    unsigned r = rounds_list[_i / 2], k, c, small;
    for (small = 0; small < 2; small++) {
        /* small: at most one unit and 3 blocks a launch, so every part is a chain. */
        prog->launch_blocks = small ? u / 8 + 3 : (uint64_t)1 << 29;
        for (k = 0; k < 2; k++) {
            tn_stream s;
            s.key = (_i % 2) ? tn_device_key(0x5eed + k, 77) : TN_KEY_FIXED;
            s.rounds = r;
            s.counter = 0;
            for (c = 0; c < ncases; c++) {
                int body = 0, words = 0, range = 0;
                unsigned rel = (unsigned)((cases[c].buf_off - cases[c].offset) % 8);
                uint64_t l0 = prog->k.launches;
                check_range(&s, &cases[c], &body, &words, &range);
                /* Lined-up ranges with a unit of blocks past the aligned start use the
                 * whole-block kernel, ranges 4 bytes off tn_fill_words, others neither. */
                if (rel == 0 && cases[c].n >= align + 8 + u + 8)
                    ck_assert_msg(body, "case %u: whole-block kernel not used", c);
                if (rel == 4 && cases[c].n >= 8 + u + 8)
                    ck_assert_msg(words, "case %u: tn_fill_words not used", c);
                if (rel != 0)
                    ck_assert_msg(!body, "case %u: whole-block kernel used", c);
                if (rel != 0 && rel != 4)
                    ck_assert_msg(!words && range, "case %u: not exact bytes", c);
                if (small && cases[c].n > u + 24)
                    ck_assert_msg(prog->k.launches - l0 >= 2, "case %u: one launch", c);
            }
        }
    }
    prog->launch_blocks = (uint64_t)1 << 29;
}
END_TEST

/* A range of whole units at offset 0 is one launch of the whole-block kernel, nothing else. */
START_TEST(stream_aligned_is_one_launch)
{
    tn_stream s = {TN_KEY_FIXED_INIT, 4, 0};
    range_case c = {0, 0, 0, 0};
    uint64_t l0 = prog->k.launches;
    int body = 0, words = 0, range = 0;
    c.n = 8 * unit_bytes;
    check_range(&s, &c, &body, &words, &range);
    ck_assert(body && !words && !range);
    ck_assert_uint_eq(prog->k.launches - l0, 1);
}
END_TEST

/* A sub-buffer of the caller's: bytes land relative to it, the parent's other bytes stay. */
START_TEST(stream_into_sub_buffer)
{
    const size_t origin = prog->k.base_align * 3, size = 3 * unit_bytes + 100, total =
                                                                              origin + size + 64;
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0x7777};
    cl_mem parent = new_buf(ctx, CL_MEM_READ_WRITE, total), sub;
    cl_buffer_region reg;
    unsigned char *want = xmalloc(size), *got;
    cl_int e;
    size_t n = size - 21;
    reg.origin = origin;
    reg.size = size;
    sub = clCreateSubBuffer(parent, CL_MEM_WRITE_ONLY, CL_BUFFER_CREATE_TYPE_REGION, &reg, &e);
    CL_OK(e);
    set_bytes(q, parent, total, 0x5A);
    ck_assert_int_eq(tn_fill_bytes(&s, 11, want, n, 0), TN_OK);
    ck_assert_int_eq(tn_cl_enqueue_stream(prog, q, sub, 19, &s, 11, n, 0, NULL, NULL), TN_OK);
    /* And the sub-buffer's end is its end, not the parent's. */
    ck_assert_int_eq(tn_cl_enqueue_stream(prog, q, sub, 19, &s, 11, n + 3, 0, NULL, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    CL_OK(clFinish(q));
    got = get_bytes(q, parent, total, 0, NULL);
    ck_assert(memcmp(got + origin + 19, want, n) == 0);
    assert_untouched(got, total, origin + 19, n, 0x5A, "sub-buffer");
    free(want);
    free(got);
    clReleaseMemObject(sub);
    clReleaseMemObject(parent);
}
END_TEST

/* Words from any index, into any byte offset: tn_fill_u32's words, little-endian. */
START_TEST(u32_matches_core)
{
    static const struct {
        uint64_t index;
        size_t n, buf_off;
    } cases[] = {
        {0, 1, 0}, {1, 1, 4}, {3, 1000, 0}, {4, 5000, 8}, {7, 4097, 2}, {0x1FFFFFFFFull, 9999, 12},
        {UINT64_MAX - 99, 100, 4}, /* the last words of the index range */
        {UINT64_MAX, 1, 0},
    };
    unsigned c;
    tn_stream s;
    s.key = tn_device_key(12, 34);
    s.rounds = 8;
    s.counter = 0xFFFFFFFFFFFFF000ull;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        size_t n = cases[c].n, off = cases[c].buf_off, size = off + 4 * n + 16, i;
        uint32_t *want = xmalloc(n * sizeof *want);
        cl_mem b = new_buf(ctx, CL_MEM_READ_WRITE, size);
        unsigned char *got;
        ck_assert_int_eq(tn_fill_u32(&s, cases[c].index, want, n, 0), TN_OK);
        set_bytes(q, b, size, 0xC3);
        ck_assert_int_eq(tn_cl_enqueue_u32(prog, q, b, off, &s, cases[c].index, n, 0, NULL, NULL),
                         TN_OK);
        got = get_bytes(q, b, size, 0, NULL);
        for (i = 0; i < n; i++) {
            const unsigned char *w = got + off + 4 * i;
            uint32_t v = (uint32_t)w[0] | (uint32_t)w[1] << 8 | (uint32_t)w[2] << 16 |
                         (uint32_t)w[3] << 24;
            ck_assert_msg(v == want[i], "case %u word %zu: %08x, want %08x", c, i, v, want[i]);
        }
        assert_untouched(got, size, off, 4 * n, 0xC3, "u32");
        free(want);
        free(got);
        clReleaseMemObject(b);
    }
}
END_TEST

/* ---- noise ------------------------------------------------------------------------------- */

/* Images equal tn_noise_fill: every kind, 2D and 3D, an offset odd grid, tiling, at a buffer
 * offset, in one launch and in bands of rows. */
START_TEST(noise_matches_core)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(67, 45, 0.173f);
    size_t n = (size_t)g.width * g.height, off = 4 * 13, size = off + n * 4 + 40;
    float *want = xmalloc(n * sizeof *want);
    cl_mem b = new_buf(ctx, CL_MEM_READ_WRITE, size);
    int kind, dims;
    unsigned bands;
    tn_test_cl_noise_case(_i, &p, &g);
    for (bands = 0; bands < 2; bands++) {
        prog->launch_samples = bands ? 3 * g.width + 5 : (uint64_t)1 << 24; /* 3 rows a band */
        for (kind = 0; kind < 3; kind++)
            for (dims = 2; dims <= 3; dims++) {
                unsigned char *got;
                uint64_t l0 = prog->k.launches;
                cl_event done = NULL;
                g.dims = dims;
                ck_assert_int_eq(tn_noise_fill(&p, (tn_noise_kind)kind, &g, want, 0), TN_OK);
                set_bytes(q, b, size, 0xEE);
                ck_assert_int_eq(tn_cl_enqueue_noise(prog, q, b, off, &p, (tn_noise_kind)kind, &g,
                                                     0, NULL, &done),
                                 TN_OK);
                got = get_bytes(q, b, size, 1, &done);
                clReleaseEvent(done);
                ck_assert_msg(memcmp(got + off, want, n * sizeof *want) == 0,
                              "kind %d dims %d bands %u differs", kind, dims, bands);
                assert_untouched(got, size, off, n * sizeof *want, 0xEE, "noise");
                ck_assert_uint_eq(prog->k.launches - l0, bands ? 15 : 1);
                free(got);
            }
    }
    prog->launch_samples = (uint64_t)1 << 24;
    free(want);
    clReleaseMemObject(b);
}
END_TEST

/* The independent reference's noise values, one 1 x 1 image each. */
START_TEST(frozen_noise_values)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    cl_mem b = new_buf(ctx, CL_MEM_READ_WRITE, 4);
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "noise", rest, sizeof rest)) {
        tn_test_noise_kat v;
        uint32_t bits;
        ck_assert_msg(tn_test_kat_noise(rest, &v), "bad vector line: %s", rest);
        ck_assert_int_eq(tn_cl_enqueue_noise(prog, q, b, 0, &v.p, v.kind, &v.g, 0, NULL, NULL),
                         TN_OK);
        CL_OK(clEnqueueReadBuffer(q, b, CL_TRUE, 0, 4, &bits, 0, NULL, NULL));
        ck_assert_msg(bits == v.want, "%s line %d: %08x, want %08x", v.name, n, bits, v.want);
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 100);
    clReleaseMemObject(b);
}
END_TEST

/* ---- arguments --------------------------------------------------------------------------- */

/* A live event that stands in *done before a call that must fail, which must clear it. */
static cl_event stand_in;

/* tn_cl_enqueue_stream (u32 = 0) or tn_cl_enqueue_u32 (u32 = 1, offset and n in words) with no
 * wait list: its status; *done NULL unless it succeeded. */
static tn_status try_stream(int u32, tn_cl_program *p, cl_command_queue qq, cl_mem b, size_t off,
                            const tn_stream *s, uint64_t offset, size_t n)
{
    cl_event d = stand_in;
    tn_status st = u32 ? tn_cl_enqueue_u32(p, qq, b, off, s, offset, n, 0, NULL, &d)
                       : tn_cl_enqueue_stream(p, qq, b, off, s, offset, n, 0, NULL, &d);
    if (st != TN_OK)
        ck_assert_ptr_null(d);
    else if (d)
        clReleaseEvent(d);
    return st;
}

/* The same with a wait list, as given. */
static tn_status try_wait(cl_mem b, const tn_stream *s, size_t n, cl_uint nwait,
                          const cl_event *wait)
{
    cl_event d = stand_in;
    tn_status st = tn_cl_enqueue_stream(prog, q, b, 0, s, 0, n, nwait, wait, &d);
    if (st != TN_OK)
        ck_assert_ptr_null(d);
    return st;
}

START_TEST(stream_bad_arguments)
{
    const size_t size = 256;
    const tn_status INVAL = TN_ERR_INVALID_ARGUMENT;
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    cl_mem b = new_buf(ctx, CL_MEM_READ_WRITE, size), ro = new_buf(ctx, CL_MEM_READ_ONLY, size);
    cl_mem foreign = new_buf(ctx2, CL_MEM_READ_WRITE, size);
    cl_event ev = NULL;
    unsigned char *got;
    const char *call = NULL;
    cl_int e;
    stand_in = clCreateUserEvent(ctx, &e);
    CL_OK(e);
    set_bytes(q, b, size, 0x11);
    ck_assert_int_eq(try_stream(0, NULL, q, b, 0, &s, 0, 8), INVAL);
    ck_assert_int_eq(try_stream(0, prog, NULL, b, 0, &s, 0, 8), INVAL);
    ck_assert_int_eq(try_stream(0, prog, q, b, 0, NULL, 0, 8), INVAL);
    ck_assert_int_eq(try_stream(1, prog, q, b, 0, NULL, 0, 2), INVAL);
    ck_assert_int_eq(try_wait(b, &s, 8, 1, NULL), INVAL);
    ck_assert_int_eq(try_wait(b, &s, 8, 0, &stand_in), INVAL);
    s.rounds = 0;
    ck_assert_int_eq(try_stream(0, prog, q, b, 0, &s, 0, 8), TN_ERR_ROUNDS);
    s.rounds = 65;
    ck_assert_int_eq(try_stream(1, prog, q, b, 0, &s, 0, 2), TN_ERR_ROUNDS);
    s.rounds = 8;
    /* Past byte 2^64 (ending exactly there is fine), word 2^64, or 4n beyond size_t. */
    ck_assert_int_eq(try_stream(0, prog, q, b, 0, &s, UINT64_MAX - 6, 8), TN_ERR_OVERFLOW);
    ck_assert_int_eq(try_stream(0, prog, q, b, 0, &s, UINT64_MAX - 7, 8), TN_OK);
    ck_assert_int_eq(try_stream(1, prog, q, b, 0, &s, UINT64_MAX, 2), TN_ERR_OVERFLOW);
    ck_assert_int_eq(try_stream(1, prog, q, b, 0, &s, 0, SIZE_MAX / 4 + 1), TN_ERR_OVERFLOW);
    /* Queues and buffers of another context or device, read-only, none. */
    ck_assert_int_eq(try_stream(0, prog, q2, b, 0, &s, 0, 8), INVAL);
    if (q_other)
        ck_assert_int_eq(try_stream(0, prog, q_other, b, 0, &s, 0, 8), INVAL);
    ck_assert_int_eq(try_stream(0, prog, q, foreign, 0, &s, 0, 8), INVAL);
    ck_assert_int_eq(try_stream(0, prog, q, ro, 0, &s, 0, 8), INVAL);
    ck_assert_int_eq(try_stream(0, prog, q, NULL, 0, &s, 0, 8), INVAL);
    /* The buffer's end. */
    ck_assert_int_eq(try_stream(0, prog, q, b, 1, &s, 0, size), INVAL);
    ck_assert_int_eq(try_stream(0, prog, q, b, size, &s, 0, 1), INVAL);
    ck_assert_int_eq(try_stream(0, prog, q, b, SIZE_MAX, &s, 0, 2), INVAL);
    ck_assert_int_eq(try_stream(1, prog, q, b, 4, &s, 0, size / 4), INVAL);
    /* OpenCL's own refusal, recorded: an event of another context in the wait list of the
     * marker that an empty request enqueues for *done (PoCL checks that for markers, not for
     * kernels). Completed before anything is asserted, so nothing can stay blocked. */
    {
        cl_event alien = clCreateUserEvent(ctx2, &e), d_ = stand_in;
        tn_status got_st;
        CL_OK(e);
        got_st = tn_cl_enqueue_stream(prog, q, b, 0, &s, 0, 0, 1, &alien, &d_);
        CL_OK(clSetUserEventStatus(alien, CL_COMPLETE));
        clReleaseEvent(alien);
        ck_assert_int_eq(got_st, TN_ERR_OPENCL);
        ck_assert_ptr_null(d_);
        ck_assert_int_eq(tn_cl_program_last_error(prog, &call), CL_INVALID_CONTEXT);
        ck_assert_str_eq(call, "clEnqueueMarkerWithWaitList");
    }
    CL_OK(clFinish(q));
    got = get_bytes(q, b, size, 0, NULL);
    {
        /* Only the one good call wrote (its 8 bytes at 0). */
        unsigned char want[8];
        ck_assert_int_eq(tn_fill_bytes(&s, UINT64_MAX - 7, want, 8, 1), TN_OK);
        ck_assert(memcmp(got, want, 8) == 0);
        assert_untouched(got, size, 0, 8, 0x11, "bad arguments");
    }
    free(got);
    /* Nothing to write: no buffer needed, and *done still follows the wait list. */
    ck_assert_int_eq(tn_cl_enqueue_stream(prog, q, NULL, 0, &s, 0, 0, 0, NULL, NULL), TN_OK);
    ck_assert_int_eq(tn_cl_enqueue_u32(prog, q, NULL, 0, &s, UINT64_MAX, 0, 1, &stand_in, &ev),
                     TN_OK);
    ck_assert_ptr_nonnull(ev);
    {
        cl_int st = 0;
        CL_OK(clFlush(q));
        CL_OK(clGetEventInfo(ev, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof st, &st, NULL));
        ck_assert_int_ne(st, CL_COMPLETE);
        CL_OK(clSetUserEventStatus(stand_in, CL_COMPLETE));
        CL_OK(clWaitForEvents(1, &ev));
    }
    clReleaseEvent(ev);
    clReleaseEvent(stand_in);
    clReleaseMemObject(b);
    clReleaseMemObject(ro);
    clReleaseMemObject(foreign);
}
END_TEST

/* Noise: tn_noise_fill's statuses for the same requests (and the stated ones), then the
 * buffer's. */
/* tn_cl_enqueue_noise: its status; *done NULL unless it succeeded. */
static tn_status try_noise(tn_cl_program *p, cl_command_queue qq, cl_mem b, size_t off,
                           const tn_noise_params *np, tn_noise_kind kind, const tn_grid *g,
                           cl_uint nwait, const cl_event *wait)
{
    cl_event d = stand_in;
    tn_status st = tn_cl_enqueue_noise(p, qq, b, off, np, kind, g, nwait, wait, &d);
    if (st != TN_OK)
        ck_assert_ptr_null(d);
    else if (d)
        clReleaseEvent(d);
    return st;
}

START_TEST(noise_bad_arguments)
{
    enum { P_NULL = 1, G_NULL = 2, BUF_NULL = 4 };
    static const struct {
        int nulls, kind, dims;
        uint32_t w, h;
        unsigned rounds, octaves, period;
        float lac;
        tn_status want;
    } cases[] = {
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, 2.0f, TN_OK},
        {0, TN_NOISE_FBM, 2, 0, 3, 4, 4, 0, 2.0f, TN_ERR_INVALID_ARGUMENT},
        {P_NULL, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, 2.0f, TN_ERR_INVALID_ARGUMENT},
        {G_NULL, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, 2.0f, TN_ERR_INVALID_ARGUMENT},
        {BUF_NULL, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, 2.0f, TN_ERR_INVALID_ARGUMENT},
        {0, 7, 2, 5, 3, 4, 4, 0, 2.0f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_WHITE, 5, 5, 3, 4, 4, 0, 2.0f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 2, (1u << 24) + 1, 1, 4, 4, 0, 2.0f, TN_ERR_OVERFLOW},
        {BUF_NULL, TN_NOISE_FBM, 2, 5, 3, 0, 4, 0, 2.0f, TN_ERR_ROUNDS},
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 33, 0, 2.0f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 4, 8, 2.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 32, 1u << 30, 2.0f, TN_ERR_OVERFLOW},
    };
    const size_t size = 5 * 3 * 4 + 8;
    cl_mem b = new_buf(ctx, CL_MEM_READ_WRITE, size);
    unsigned char *got;
    float out[16];
    unsigned c;
    cl_int e;
    stand_in = clCreateUserEvent(ctx, &e);
    CL_OK(e);
    set_bytes(q, b, size, 0x22);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        tn_noise_params p;
        tn_grid g = tn_grid_make(cases[c].w, cases[c].h, 0.5f);
        const tn_noise_params *pp = cases[c].nulls & P_NULL ? NULL : &p;
        const tn_grid *gp = cases[c].nulls & G_NULL ? NULL : &g;
        tn_status core;
        tn_noise_params_default(&p);
        p.rounds = cases[c].rounds;
        p.octaves = cases[c].octaves;
        p.period = cases[c].period;
        p.lacunarity = cases[c].lac;
        g.dims = cases[c].dims;
        core = tn_noise_fill(pp, (tn_noise_kind)cases[c].kind, gp,
                             cases[c].nulls & BUF_NULL ? NULL : out, 1);
        ck_assert_msg(core == cases[c].want, "case %u: core %d, want %d", c, core, cases[c].want);
        if (core == TN_OK)
            continue;
        ck_assert_int_eq(try_noise(prog, q, cases[c].nulls & BUF_NULL ? NULL : b, 0, pp,
                                   (tn_noise_kind)cases[c].kind, gp, 0, NULL),
                         core);
    }
    {
        tn_noise_params p;
        tn_grid g = tn_grid_make(5, 3, 0.5f);
        const tn_status INVAL = TN_ERR_INVALID_ARGUMENT;
        tn_noise_params_default(&p);
        ck_assert_int_eq(try_noise(NULL, q, b, 0, &p, TN_NOISE_FBM, &g, 0, NULL), INVAL);
        ck_assert_int_eq(try_noise(prog, q, b, 0, &p, TN_NOISE_FBM, &g, 2, NULL), INVAL);
        ck_assert_int_eq(try_noise(prog, q2, b, 0, &p, TN_NOISE_FBM, &g, 0, NULL), INVAL);
        /* An offset not a multiple of 4; 60 bytes that do not fit from byte 12 on. */
        ck_assert_int_eq(try_noise(prog, q, b, 2, &p, TN_NOISE_FBM, &g, 0, NULL), INVAL);
        ck_assert_int_eq(try_noise(prog, q, b, 12, &p, TN_NOISE_FBM, &g, 0, NULL), INVAL);
        ck_assert_int_eq(tn_cl_enqueue_noise(prog, q, b, 8, &p, TN_NOISE_FBM, &g, 0, NULL, NULL),
                         TN_OK);
    }
    CL_OK(clFinish(q));
    got = get_bytes(q, b, size, 0, NULL);
    assert_untouched(got, size, 8, 60, 0x22, "noise bad arguments");
    free(got);
    CL_OK(clSetUserEventStatus(stand_in, CL_COMPLETE));
    clReleaseEvent(stand_in);
    clReleaseMemObject(b);
}
END_TEST

/* ---- events and queues ------------------------------------------------------------------- */

/* Nothing runs before the wait list completes; *done completes only when every part of a
 * request (head, body, tail, each a chain) has been written: a read on another queue that waits
 * for *done alone sees all of it; profiling works. Also on an out-of-order queue. */
START_TEST(events_honoured)
{
    const size_t n = 3 * unit_bytes + 13, off = 5, size = off + n + 8;
    tn_stream s;
    cl_mem b = new_buf(ctx, CL_MEM_READ_WRITE, size);
    unsigned char *want = xmalloc(n), *got;
    cl_event gate, done = NULL;
    cl_int e, st = 0;
    cl_ulong t0 = 0, t1 = 0;
    unsigned pass;
    struct timespec ts = {0, 50000000};
    s.key = tn_device_key(1, 2);
    s.rounds = 4;
    s.counter = 99;
    ck_assert_int_eq(tn_fill_bytes(&s, 5 + 8 * 1000, want, n, 0), TN_OK);
    for (pass = 0; pass < 2; pass++) {
        cl_command_queue qq = pass ? q_ooo : q;
        uint64_t l0 = prog->k.launches;
        if (!qq) {
            printf("test_cl_user: no out-of-order queue on this device: not checked there\n");
            continue;
        }
        set_bytes(q_side, b, size, 0x33);
        gate = clCreateUserEvent(ctx, &e);
        CL_OK(e);
        /* Small launches: a chain of several in every part. */
        prog->launch_blocks = unit_bytes / 8;
        ck_assert_int_eq(tn_cl_enqueue_stream(prog, qq, b, off, &s, 5 + 8 * 1000, n, 1, &gate,
                                              &done),
                         TN_OK);
        prog->launch_blocks = (uint64_t)1 << 29;
        ck_assert_uint_ge(prog->k.launches - l0, 4);
        CL_OK(clFlush(qq));
        nanosleep(&ts, NULL);
        CL_OK(clGetEventInfo(done, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof st, &st, NULL));
        ck_assert_int_ne(st, CL_COMPLETE);
        got = get_bytes(q_side, b, size, 0, NULL); /* nothing may have run */
        assert_untouched(got, size, 0, 0, 0x33, "before the wait list");
        free(got);
        CL_OK(clSetUserEventStatus(gate, CL_COMPLETE));
        got = get_bytes(q_side, b, size, 1, &done);
        ck_assert(memcmp(got + off, want, n) == 0);
        assert_untouched(got, size, off, n, 0x33, "events");
        free(got);
        CL_OK(clGetEventProfilingInfo(done, CL_PROFILING_COMMAND_START, sizeof t0, &t0, NULL));
        CL_OK(clGetEventProfilingInfo(done, CL_PROFILING_COMMAND_END, sizeof t1, &t1, NULL));
        ck_assert_uint_ge(t1, t0);
        clReleaseEvent(done);
        clReleaseEvent(gate);
    }
    /* Noise in bands: one event for the whole image. */
    {
        tn_noise_params p;
        tn_grid g = tn_grid_make(40, 30, 0.37f);
        float *nw = xmalloc(40 * 30 * sizeof *nw);
        cl_mem nb = new_buf(ctx, CL_MEM_READ_WRITE, 40 * 30 * 4);
        tn_noise_params_default(&p);
        ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_GRADIENT, &g, nw, 1), TN_OK);
        set_bytes(q_side, nb, 40 * 30 * 4, 0);
        gate = clCreateUserEvent(ctx, &e);
        CL_OK(e);
        prog->launch_samples = 40 * 7;
        ck_assert_int_eq(tn_cl_enqueue_noise(prog, q_ooo ? q_ooo : q, nb, 0, &p,
                                             TN_NOISE_GRADIENT, &g, 1, &gate, &done),
                         TN_OK);
        prog->launch_samples = (uint64_t)1 << 24;
        CL_OK(clSetUserEventStatus(gate, CL_COMPLETE));
        got = get_bytes(q_side, nb, 40 * 30 * 4, 1, &done);
        ck_assert(memcmp(got, nw, 40 * 30 * 4) == 0);
        free(got);
        free(nw);
        clReleaseEvent(done);
        clReleaseEvent(gate);
        clReleaseMemObject(nb);
    }
    free(want);
    clReleaseMemObject(b);
}
END_TEST

/* ---- teanoise_core.h in the user's own kernel --------------------------------------------- */

static const char user_kernels[] =
    "#include <teanoise_core.h>\n"
    "__kernel void words(ulong c0, uint4 key, uint rounds, __global uint *out)\n"
    "{\n"
    "    size_t i = get_global_id(0);\n"
    "    tn_core_key k = tn_core_key_make(key.s0, key.s1, key.s2, key.s3);\n"
    "    tn_core_pair p = tn_core_block(c0 + (ulong)i * 7919u, k, rounds);\n"
    "    tn_core_key g = tn_core_generate_key(k, (uint)i, rounds);\n"
    "    out[6 * i] = p.x;\n"
    "    out[6 * i + 1] = p.y;\n"
    "    out[6 * i + 2] = g.k0;\n"
    "    out[6 * i + 3] = g.k1;\n"
    "    out[6 * i + 4] = g.k2;\n"
    "    out[6 * i + 5] = g.k3;\n"
    "}\n"
    "__kernel void noise(__global const float *pts, uint4 key, uint rounds, uint octaves,\n"
    "                    float lacunarity, float gain, float norm, uint period,\n"
    "                    __global float *out)\n"
    "{\n"
    "    size_t i = get_global_id(0);\n"
    "    float x = pts[3 * i], y = pts[3 * i + 1], z = pts[3 * i + 2];\n"
    "    tn_core_key k = tn_core_key_make(key.s0, key.s1, key.s2, key.s3);\n"
    "    tn_core_fractal f;\n"
    "    tn_core_base b = tn_core_base_make(k, rounds, period);\n"
    "    f.type = TN_CORE_FRACTAL_FBM;\n"
    "    f.octaves = octaves;\n"
    "    f.lacunarity = lacunarity;\n"
    "    f.gain = gain;\n"
    "    f.weighted = 0.0f;\n"
    "    f.pingpong = 2.0f;\n"
    "    f.norm = norm;\n"
    "    f.mul = (lacunarity >= 1.0f && lacunarity == floor(lacunarity)) ? (uint)lacunarity : 1u;\n"
    "    out[7 * i] = tn_core_white2(x, y, k, rounds, period);\n"
    "    out[7 * i + 1] = tn_core_white3(x, y, z, k, rounds, period);\n"
    "    out[7 * i + 2] = tn_core_gradient2(x, y, k, rounds, period);\n"
    "    out[7 * i + 3] = tn_core_gradient3(x, y, z, k, rounds, period);\n"
    "    out[7 * i + 4] = tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, 2u, x, y, z, 0.0f, b, f);\n"
    "    out[7 * i + 5] = tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, 3u, x, y, z, 0.0f, b, f);\n"
    "    out[7 * i + 6] = tn_core_u32_to_f32(tn_core_hash2((uint)i, (uint)x, k, rounds));\n"
    "}\n";

/* The include folder the user kernel is built against. */
static const char *core_include(char *buf, size_t cap)
{
    const char *dir = getenv("TN_CORE_INCLUDE");
    const char *src = getenv("TN_SRCDIR");
    if (dir && *dir)
        return dir;
    snprintf(buf, cap, "%s/include", src && *src ? src : ".");
    return buf;
}

/* Points: a spread over [-300, 300), lattice points and cell edges, large and non-finite. */
static size_t user_points(float *pts, size_t cap)
{
    static const float special[][3] = {
        {0.0f, 0.0f, 0.0f},       {1.0f, 2.0f, 3.0f},        {-1.0f, -0.5f, 0.25f},
        {0.999999f, 1e-7f, -1e-7f}, {-2.5e-39f, 1e-38f, 3.0f}, {1048575.75f, -1048576.5f, 7.0f},
        {1e9f, -3e10f, 2e12f},    {5e18f, -7e18f, 1e30f},    {0.0f, 0.0f, 0.0f},
        {0.0f, 0.0f, 0.0f},
    };
    uint32_t r = 12345u;
    size_t i, ns = sizeof special / sizeof special[0];
    float inf = 1e30f * 1e30f;
    for (i = 0; i < cap; i++) {
        unsigned a;
        for (a = 0; a < 3; a++) {
            r = r * 1664525u + 1013904223u;
            pts[3 * i + a] =
                i < ns ? special[i][a] : (float)(r >> 8) * (600.0f / 16777216.0f) - 300.0f;
        }
    }
    pts[3 * 8] = inf; /* non-finite coordinates sample cell 0 */
    pts[3 * 8 + 1] = -inf;
    pts[3 * 9] = inf - inf; /* NaN */
    pts[3 * 9 + 2] = inf - inf;
    return cap;
}

START_TEST(user_kernel_includes_core_header)
{
    enum { NW = 4096, NP = 4096 };
    char inc[4200], opts[4300];
    const char *src = user_kernels, *dir = core_include(inc, sizeof inc);
    cl_int e;
    cl_program up;
    cl_kernel kw, kn;
    cl_mem bw, bp, bn;
    uint32_t *words = xmalloc(6 * NW * sizeof *words);
    float *pts = xmalloc(3 * NP * sizeof *pts), *vals = xmalloc(7 * NP * sizeof *vals);
    size_t gw = NW, gp = NP, i, checked = 0;
    unsigned set;
    ck_assert_msg(strchr(dir, ' ') == NULL, "include folder with a space: %s", dir);
    /* -Werror: the header compiles without a warning in OpenCL C, too. */
    snprintf(opts, sizeof opts, "-I %s -Werror", dir);
    up = clCreateProgramWithSource(ctx, 1, &src, NULL, &e);
    CL_OK(e);
    e = clBuildProgram(up, 1, &dev, opts, NULL, NULL);
    if (e != CL_SUCCESS) {
        char log[16384] = "";
        clGetProgramBuildInfo(up, dev, CL_PROGRAM_BUILD_LOG, sizeof log - 1, log, NULL);
        ck_abort_msg("user kernel with %s: build failed (%d):\n%s", opts, (int)e, log);
    }
    printf("test_cl_user: user kernel built with %s\n", opts);
    kw = clCreateKernel(up, "words", &e);
    CL_OK(e);
    kn = clCreateKernel(up, "noise", &e);
    CL_OK(e);
    bw = new_buf(ctx, CL_MEM_WRITE_ONLY, 6 * NW * sizeof *words);
    bn = new_buf(ctx, CL_MEM_WRITE_ONLY, 7 * NP * sizeof *vals);
    user_points(pts, NP);
    bp = new_buf(ctx, CL_MEM_READ_ONLY, 3 * NP * sizeof *pts);
    CL_OK(clEnqueueWriteBuffer(q, bp, CL_TRUE, 0, 3 * NP * sizeof *pts, pts, 0, NULL, NULL));
    for (set = 0; set < 3; set++) {
        /* Parameter sets: the defaults; tiling with a derived key; odd lacunarity, 32 rounds. */
        tn_noise_params np;
        tn_stream s;
        cl_uint4 key;
        cl_ulong c0 = set == 0 ? 0 : set == 1 ? 0xFFFFFFFFull - 5000 : 0xFFFFFFFFFFFF0000ull;
        cl_uint rounds, oct, period;
        cl_float lac, gain, norm, total = 0.0f, amp = 1.0f;
        tn_noise_params_default(&np);
        if (set == 1) {
            np.key = tn_device_key(7, 8);
            np.rounds = 7;
            np.octaves = 4;
            np.period = 16;
        } else if (set == 2) {
            np.rounds = 32;
            np.octaves = 3;
            np.lacunarity = 2.7f;
            np.gain = 0.45f;
        }
        /* fBm's norm as teanoise computes it (docs/OPENCL.md): the amplitudes summed in float,
         * one float division, on the host. */
        for (i = 0; i < np.octaves; i++) {
            total += amp;
            amp *= np.gain;
        }
        norm = 1.0f / total;
        memcpy(key.s, np.key.k, sizeof key.s);
        rounds = np.rounds;
        oct = np.octaves;
        lac = np.lacunarity;
        gain = np.gain;
        period = np.period;
        CL_OK(clSetKernelArg(kw, 0, sizeof c0, &c0));
        CL_OK(clSetKernelArg(kw, 1, sizeof key, &key));
        CL_OK(clSetKernelArg(kw, 2, sizeof rounds, &rounds));
        CL_OK(clSetKernelArg(kw, 3, sizeof bw, &bw));
        CL_OK(clEnqueueNDRangeKernel(q, kw, 1, NULL, &gw, NULL, 0, NULL, NULL));
        CL_OK(clSetKernelArg(kn, 0, sizeof bp, &bp));
        CL_OK(clSetKernelArg(kn, 1, sizeof key, &key));
        CL_OK(clSetKernelArg(kn, 2, sizeof rounds, &rounds));
        CL_OK(clSetKernelArg(kn, 3, sizeof oct, &oct));
        CL_OK(clSetKernelArg(kn, 4, sizeof lac, &lac));
        CL_OK(clSetKernelArg(kn, 5, sizeof gain, &gain));
        CL_OK(clSetKernelArg(kn, 6, sizeof norm, &norm));
        CL_OK(clSetKernelArg(kn, 7, sizeof period, &period));
        CL_OK(clSetKernelArg(kn, 8, sizeof bn, &bn));
        CL_OK(clEnqueueNDRangeKernel(q, kn, 1, NULL, &gp, NULL, 0, NULL, NULL));
        CL_OK(clEnqueueReadBuffer(q, bw, CL_TRUE, 0, 6 * NW * sizeof *words, words, 0, NULL, NULL));
        CL_OK(clEnqueueReadBuffer(q, bn, CL_TRUE, 0, 7 * NP * sizeof *vals, vals, 0, NULL, NULL));
        s.key = np.key;
        s.rounds = rounds;
        s.counter = c0;
        for (i = 0; i < NW; i++) {
            uint64_t w = 2 * (uint64_t)i * 7919u;
            tn_key g = tn_generate_key(np.key, (uint32_t)i, rounds);
            ck_assert_uint_eq(words[6 * i], tn_stream_word(&s, w));
            ck_assert_uint_eq(words[6 * i + 1], tn_stream_word(&s, w + 1));
            ck_assert(memcmp(&words[6 * i + 2], g.k, sizeof g.k) == 0);
        }
        for (i = 0; i < NP; i++) {
            float x = pts[3 * i], y = pts[3 * i + 1], z = pts[3 * i + 2], want[7];
            unsigned a, nv = 6;
            want[0] = tn_white2(&np, x, y);
            want[1] = tn_white3(&np, x, y, z);
            want[2] = tn_gradient2(&np, x, y);
            want[3] = tn_gradient3(&np, x, y, z);
            want[4] = tn_fbm2(&np, x, y);
            want[5] = tn_fbm3(&np, x, y, z);
            /* The hash lane's (uint)x is defined for x in [0, 2^32) only. */
            if (x >= 0.0f && x < 4294967296.0f) {
                uint32_t in[2], o[2];
                in[0] = (uint32_t)i;
                in[1] = (uint32_t)x;
                ck_assert_int_eq(tn_tea(in, o, &np.key, rounds), TN_OK);
                want[6] = tn_u32_to_float(o[1]);
                nv = 7;
                checked++;
            }
            for (a = 0; a < nv; a++)
                ck_assert_msg(memcmp(&vals[7 * i + a], &want[a], 4) == 0,
                              "set %u point %zu (%g, %g, %g) value %u: %a, want %a", set, i,
                              (double)x, (double)y, (double)z, a, (double)vals[7 * i + a],
                              (double)want[a]);
        }
    }
    ck_assert_uint_gt(checked, NP); /* the hash lane ran on about half the points, per set */
    clReleaseMemObject(bw);
    clReleaseMemObject(bn);
    clReleaseMemObject(bp);
    clReleaseKernel(kw);
    clReleaseKernel(kn);
    clReleaseProgram(up);
    free(words);
    free(pts);
    free(vals);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("opencl-user");
    TCase *t = tcase_create("user");
    tcase_set_timeout(t, 300);
    tcase_add_test(t, program_create_arguments);
    tcase_add_loop_test(t, stream_matches_core, 0,
                        2 * (int)(sizeof rounds_list / sizeof rounds_list[0]));
    tcase_add_test(t, stream_aligned_is_one_launch);
    tcase_add_test(t, stream_into_sub_buffer);
    tcase_add_test(t, u32_matches_core);
    tcase_add_loop_test(t, noise_matches_core, 0, 3);
    tcase_add_test(t, frozen_noise_values);
    tcase_add_test(t, stream_bad_arguments);
    tcase_add_test(t, noise_bad_arguments);
    tcase_add_test(t, events_honoured);
    tcase_add_test(t, program_build_failure);
    tcase_add_test(t, program_device_not_in_context);
    suite_add_tcase(s, t);
    /* A case of its own, so CK_RUN_CASE=core_header runs it alone (against an install). */
    t = tcase_create("core_header");
    tcase_set_timeout(t, 300);
    tcase_add_test(t, user_kernel_includes_core_header);
    suite_add_tcase(s, t);
    return s;
}

/* The test's device (see the top) and, when the list has one, another device of its platform. */
static int pick_devices(void)
{
    tn__cl_ref *refs = NULL;
    tn_cl_device_info info;
    unsigned n = 0, i, pick = 0, have = 0;
    cl_int err = CL_SUCCESS;
    const char *call = NULL, *env = getenv("TN_CL_USER_DEVICE");
    if (tn__cl_enumerate(&refs, &n, &err, &call) != TN_OK || n == 0)
        return 0;
    if (env && *env) {
        pick = (unsigned)atoi(env);
        have = pick < n;
    }
    for (i = 0; !have && i < n; i++)
        if (tn__cl_describe(&refs[i], i, TN_CL_IDS_INDEX, &info, &err, &call) == TN_OK &&
            info.is_gpu) {
            pick = i;
            have = 1;
        }
    if (!have)
        pick = 0;
    dev = refs[pick].device;
    for (i = 0; i < n; i++)
        if (i != pick && refs[i].platform == refs[pick].platform)
            dev_other = dev_other ? dev_other : refs[i].device;
    if (tn__cl_describe(&refs[pick], pick, TN_CL_IDS_INDEX, &info, &err, &call) == TN_OK)
        printf("test_cl_user: device %u: %s (%s)\n", pick, info.name, info.platform);
    free(refs);
    return 1;
}

int main(void)
{
    cl_device_id both[2];
    cl_command_queue_properties props = 0;
    cl_int e;
    tn_status st;
    SRunner *sr;
    int failed;
    if (!tn_cl_available()) {
        printf("SKIPPED: built without OpenCL (WITH_OPENCL=0): all user-buffer and user-kernel "
               "tests\n");
        return EXIT_SUCCESS;
    }
    setenv("POCL_DEVICES", "pthread pthread", 0);
    if (!pick_devices()) {
        printf("SKIPPED: no OpenCL platform: all user-buffer and user-kernel tests\n");
        return EXIT_SUCCESS;
    }
    /* The test's context holds its device and, where there is one, another, so a queue of
     * another device of the same context can be tried. */
    both[0] = dev;
    both[1] = dev_other;
    ctx = clCreateContext(NULL, dev_other ? 2 : 1, both, NULL, NULL, &e);
    if (e == CL_SUCCESS)
        ctx2 = clCreateContext(NULL, 1, &dev, NULL, NULL, &e);
    if (e == CL_SUCCESS)
        q = clCreateCommandQueue(ctx, dev, CL_QUEUE_PROFILING_ENABLE, &e);
    if (e == CL_SUCCESS)
        q_side = clCreateCommandQueue(ctx, dev, 0, &e);
    if (e == CL_SUCCESS)
        q2 = clCreateCommandQueue(ctx2, dev, 0, &e);
    if (e == CL_SUCCESS && dev_other)
        q_other = clCreateCommandQueue(ctx, dev_other, 0, &e);
    if (e != CL_SUCCESS) {
        printf("test_cl_user: OpenCL set-up failed: %s\n", tn_cl_error_name(e));
        return EXIT_FAILURE;
    }
    if (clGetDeviceInfo(dev, CL_DEVICE_QUEUE_PROPERTIES, sizeof props, &props, NULL) ==
            CL_SUCCESS &&
        (props & CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE)) {
        q_ooo = clCreateCommandQueue(
            ctx, dev, CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE | CL_QUEUE_PROFILING_ENABLE, &e);
        if (e != CL_SUCCESS)
            q_ooo = NULL;
    }
    /* An option of the caller's goes through (and is harmless). */
    st = tn_cl_program_create(&prog, ctx, dev, "-DTEST_CL_USER=1");
    if (st != TN_OK) {
        const char *call;
        int code = tn_cl_program_last_error(prog, &call);
        printf("test_cl_user: tn_cl_program_create: %s (%s: %s)\n%s\n", tn_strerror(st), call,
               tn_cl_error_name(code), tn_cl_program_build_log(prog));
        return EXIT_FAILURE;
    }
    unit_bytes = prog->k.fill_local * prog->k.bpw * 8;
    printf("test_cl_user: work-group unit %zu bytes, base alignment %zu bytes%s\n", unit_bytes,
           prog->k.base_align, q_ooo ? ", out-of-order queue" : "");
    sr = srunner_create(suite());
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    tn_cl_program_free(prog);
    if (q_ooo)
        clReleaseCommandQueue(q_ooo);
    if (q_other)
        clReleaseCommandQueue(q_other);
    clReleaseCommandQueue(q2);
    clReleaseCommandQueue(q_side);
    clReleaseCommandQueue(q);
    clReleaseContext(ctx2);
    clReleaseContext(ctx);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

#else /* !TN_WITH_OPENCL */

int main(void)
{
    printf("SKIPPED: built without OpenCL (WITH_OPENCL=0): all user-buffer and user-kernel "
           "tests\n");
    return tn_cl_available() ? EXIT_FAILURE : EXIT_SUCCESS;
}

#endif
