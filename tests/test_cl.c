/* test_cl.c - the OpenCL backend against the C core and the frozen vectors, bit for bit.
 *
 * PoCL gives two identical CPU devices with POCL_DEVICES="pthread pthread" (set here unless the
 * caller chose). PoCL compiles kernels slowly, so the tests share two contexts (every device,
 * and the first alone) built once, and run without forking (Check's CK_NOFORK). Without OpenCL
 * (built without it, or no platform) the suite says what it skipped and passes. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if TN_WITH_OPENCL
#include "cl_internal.h" /* the embedded sources, per-device work counters */
#endif
#include "backend.h" /* teagen's generator layer, driven in-process */
#include "teanoise.h"
#include "tn_test.h"

static tn_cl_context *all_ctx; /* every device */
static tn_cl_context *one_ctx; /* device 0 alone */
static unsigned ndev;

/* FNV-1a, 32 bits, written again here so the identifiers are checked independently. */
static uint32_t fnv(const char *s)
{
    uint32_t h = 0x811c9dc5u;
    while (*s)
        h = (h ^ (unsigned char)*s++) * 0x01000193u;
    return h;
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    ck_assert_ptr_nonnull(p);
    return p;
}

#if TN_WITH_OPENCL
/* The embedded kernel sources are the files of the tree, byte for byte. */
START_TEST(embedded_sources_match_files)
{
    unsigned f;
    ck_assert_uint_eq(tn__cl_nsrcs, 4);
    ck_assert_str_eq(tn__cl_srcs[0].name, "teanoise_core.h");
    for (f = 0; f < tn__cl_nsrcs; f++) {
        char rel[256], *want;
        const char *const *l;
        size_t n = 0, got = 0;
        FILE *fp;
        snprintf(rel, sizeof rel, "%s/%s", f == 0 ? "include" : "cl", tn__cl_srcs[f].name);
        fp = tn_test_open_src(rel);
        ck_assert_msg(fp != NULL, "cannot open %s", rel);
        want = xmalloc(1 << 20);
        n = fread(want, 1, (1 << 20) - 1, fp);
        fclose(fp);
        for (l = tn__cl_srcs[f].lines; *l; l++) {
            size_t len = strlen(*l);
            ck_assert_msg(got + len <= n && memcmp(want + got, *l, len) == 0,
                          "%s differs near byte %zu", rel, got);
            got += len;
        }
        ck_assert_uint_eq(got, n);
        free(want);
    }
}
END_TEST
#endif

/* Identity and d0 as documented; distinct devices get distinct identifiers and keys. */
START_TEST(device_identity)
{
    tn_cl_device_info info[16], idx[16];
    unsigned n = 0, m = 0, i, j;
    ck_assert_int_eq(tn_cl_list_devices(TN_CL_IDS_AUTO, info, 16, &n), TN_OK);
    ck_assert_int_eq(tn_cl_list_devices(TN_CL_IDS_INDEX, idx, 16, &m), TN_OK);
    ck_assert_uint_eq(n, m);
    ck_assert_uint_ge(n, ndev);
    for (i = 0; i < n && i < 16; i++) {
        const char *want = info[i].has_uuid  ? "uuid:"
                           : info[i].has_pci ? "pci:"
                                             : "name:";
        ck_assert_uint_eq(info[i].index, i);
        ck_assert_msg(strncmp(info[i].identity, want, strlen(want)) == 0, "identity %s",
                      info[i].identity);
        ck_assert_uint_eq(info[i].d0, fnv(info[i].identity));
        ck_assert_int_eq(idx[i].id_source, TN_CL_ID_INDEX);
        ck_assert_uint_eq(idx[i].d0, i);
        ck_assert_str_eq(info[i].name, idx[i].name);
        if (info[i].id_source == TN_CL_ID_NAME) {
            char text[512];
            snprintf(text, sizeof text, "name:%04x:%s:#%u", (unsigned)info[i].vendor_id,
                     info[i].name, i);
            ck_assert_str_eq(info[i].identity, text);
        }
        for (j = 0; j < i; j++) {
            tn_key a = tn_device_key(info[i].d0, 42), b = tn_device_key(info[j].d0, 42);
            ck_assert_str_ne(info[i].identity, info[j].identity);
            ck_assert_uint_ne(info[i].d0, info[j].d0);
            ck_assert(memcmp(&a, &b, sizeof a) != 0);
        }
    }
}
END_TEST

/* Every frozen stream word of the independent reference, from every device and split. */
START_TEST(frozen_stream_words)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "stream", rest, sizeof rest)) {
        tn_stream s;
        uint64_t idx;
        uint32_t want;
        unsigned char got[4];
        ck_assert_msg(tn_test_kat_stream(rest, &s, &idx, &want), "bad vector line: %s", rest);
        ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, (unsigned)n % (ndev + 1) == ndev
                                                       ? TN_CL_ALL
                                                       : (unsigned)n % (ndev + 1),
                                          &s, idx * 4, got, 4),
                         TN_OK);
        ck_assert_uint_eq((uint32_t)got[0] | (uint32_t)got[1] << 8 | (uint32_t)got[2] << 16 |
                              (uint32_t)got[3] << 24,
                          want);
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 1000);
}
END_TEST

/* Streams equal tn_fill_bytes at odd offsets and sizes, counters above 2^32 and at the 2^64
 * wrap, for rounds 1..32 and fixed and derived keys, on each device and split over all. */
static const unsigned rounds_list[] = {1, 2, 4, 8, 16, 32};

START_TEST(stream_matches_core)
{
    static const struct {
        uint64_t counter, offset;
        size_t n;
    } cases[] = {
        {0, 0, 1},
        {0, 5, 1},
        {0, 3, 4095},
        {0x100000000ull - 3, 0, 4095},
        {0x123456789ull, 13, ((size_t)1 << 20) + 3},
        {0xFFFFFFFFFFFFFF00ull, 7, 8195},
    };
    unsigned r = rounds_list[_i / 2], k, c, dv;
    size_t max = ((size_t)1 << 20) + 3;
    unsigned char *want = xmalloc(max), *got = xmalloc(max + 1);
    tn_cl_device_info d;
    ck_assert_int_eq(tn_cl_device(all_ctx, 0, &d), TN_OK);
    for (k = 0; k < 2; k++) {
        tn_stream s;
        s.key = (_i % 2) ? tn_device_key(d.d0, 20101 + k) : TN_KEY_FIXED;
        s.rounds = r;
        for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            s.counter = cases[c].counter;
            ck_assert_int_eq(tn_fill_bytes(&s, cases[c].offset, want, cases[c].n, 0), TN_OK);
            for (dv = 0; dv <= ndev; dv++) {
                unsigned device = dv == ndev ? TN_CL_ALL : dv;
                memset(got, 0xA5, max + 1);
                ck_assert_int_eq(
                    tn_cl_fill_bytes(all_ctx, device, &s, cases[c].offset, got, cases[c].n),
                    TN_OK);
                ck_assert_msg(memcmp(got, want, cases[c].n) == 0,
                              "rounds %u case %u device %u differs", r, c, dv);
                ck_assert_uint_eq(got[cases[c].n], 0xA5); /* nothing written past the end */
            }
        }
    }
    free(want);
    free(got);
}
END_TEST

/* The sink's collector, and one that fails on its third call. */
typedef struct collect {
    unsigned char *buf;
    size_t len, cap, calls, fail_at;
} collect;

static tn_status collect_sink(void *user, const void *data, size_t n)
{
    collect *c = user;
    c->calls++;
    if (c->fail_at && c->calls == c->fail_at)
        return TN_ERR_IO;
    if (c->len + n > c->cap)
        return TN_ERR_OVERFLOW;
    memcpy(c->buf + c->len, data, n);
    c->len += n;
    return TN_OK;
}

/* Small chunks: many launches through both buffers of every device, read back into memory
 * that is not word-aligned, or handed to a sink in order. */
START_TEST(chunked_pipeline)
{
    const size_t n = ((size_t)1 << 20) + 3;
    unsigned char *want = xmalloc(n), *raw = xmalloc(n + 1);
    collect col;
    tn_stream s;
    s.key = tn_device_key(7, 99);
    s.rounds = 8;
    s.counter = 0xFFFFFFFFull - 1000;
    ck_assert_int_eq(tn_fill_bytes(&s, 11, want, n, 0), TN_OK);
    ck_assert_int_eq(tn_cl_set_chunk_bytes(all_ctx, 4096), TN_OK);
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, TN_CL_ALL, &s, 11, raw + 1, n), TN_OK);
    ck_assert(memcmp(raw + 1, want, n) == 0);
    memset(&col, 0, sizeof col);
    col.buf = raw;
    col.cap = n;
    ck_assert_int_eq(tn_cl_generate(all_ctx, TN_CL_ALL, &s, 11, n, collect_sink, &col), TN_OK);
    ck_assert_uint_eq(col.len, n);
    ck_assert_uint_gt(col.calls, 2 * ndev);
    ck_assert(memcmp(raw, want, n) == 0);
    /* A failing sink stops the run with its status. */
    memset(&col, 0, sizeof col);
    col.buf = raw;
    col.cap = n;
    col.fail_at = 3;
    ck_assert_int_eq(tn_cl_generate(all_ctx, TN_CL_ALL, &s, 11, n, collect_sink, &col),
                     TN_ERR_IO);
    ck_assert_uint_eq(col.calls, 3);
    ck_assert_int_eq(tn_cl_set_chunk_bytes(all_ctx, (size_t)64 << 20), TN_OK);
    /* And the context still works afterwards. */
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, TN_CL_ALL, &s, 11, raw, n), TN_OK);
    ck_assert(memcmp(raw, want, n) == 0);
    free(want);
    free(raw);
}
END_TEST

/* Mode (a): each device's own stream under its own key equals the core's under that key, and
 * the devices' streams differ. Mode (b): one stream split over one or all devices. */
START_TEST(multi_device_modes)
{
    const size_t n = 300007;
    unsigned char *want = xmalloc(n), *got = xmalloc(n), *first = xmalloc(n);
    unsigned i;
    tn_stream s;
    for (i = 0; i < ndev; i++) {
        tn_cl_device_info d;
        ck_assert_int_eq(tn_cl_device(all_ctx, i, &d), TN_OK);
        s.key = tn_device_key(d.d0, 1234);
        s.rounds = 8;
        s.counter = 0;
        ck_assert_int_eq(tn_fill_bytes(&s, 0, want, n, 1), TN_OK);
        ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, i, &s, 0, got, n), TN_OK);
        ck_assert(memcmp(got, want, n) == 0);
        if (i == 0)
            memcpy(first, got, n);
        else
            ck_assert(memcmp(got, first, n) != 0);
    }
    s.key = TN_KEY_FIXED;
    s.rounds = 6;
    s.counter = 0x1FFFFFFFFull;
    ck_assert_int_eq(tn_fill_bytes(&s, 3, want, n, 0), TN_OK);
    ck_assert_int_eq(tn_cl_fill_bytes(one_ctx, TN_CL_ALL, &s, 3, got, n), TN_OK);
    ck_assert(memcmp(got, want, n) == 0);
    /* Small chunks, so every device really gets a share. */
    ck_assert_int_eq(tn_cl_set_chunk_bytes(all_ctx, 16384), TN_OK);
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, TN_CL_ALL, &s, 3, got, n), TN_OK);
    ck_assert_int_eq(tn_cl_set_chunk_bytes(all_ctx, (size_t)64 << 20), TN_OK);
    ck_assert(memcmp(got, want, n) == 0);
    free(want);
    free(got);
    free(first);
}
END_TEST

#if TN_WITH_OPENCL
/* Launches and blocks each device of ctx has run so far (the library's internal counters). */
static void work_of(const tn_cl_context *ctx, uint64_t *launches, uint64_t *blocks)
{
    unsigned i;
    for (i = 0; i < ctx->ndev; i++) {
        launches[i] = ctx->dev[i].k.launches;
        blocks[i] = ctx->dev[i].k.blocks;
    }
}

/* Since `before`, every device ran at least one launch and at least a quarter of an equal share
 * of `need` blocks. */
static void assert_every_device(const tn_cl_context *ctx, const uint64_t *l0, const uint64_t *b0,
                                uint64_t need, const char *what)
{
    unsigned i;
    for (i = 0; i < ctx->ndev; i++) {
        ck_assert_msg(ctx->dev[i].k.launches > l0[i], "%s: device %u ran nothing", what, i);
        ck_assert_msg(ctx->dev[i].k.blocks - b0[i] >= need / ctx->ndev / 4,
                      "%s: device %u ran %llu of %llu blocks", what, i,
                      (unsigned long long)(ctx->dev[i].k.blocks - b0[i]), (unsigned long long)need);
    }
}

/* Requests for a batch: odd sizes and offsets (1 byte, 4095, 1 MiB + 3, the end
 * of the stream at 2^64), counters above 2^32 and at the wrap, fixed and
 * derived keys, rounds 1..32. */
typedef struct batch_case {
    tn_stream s;
    uint64_t offset;
    size_t n;
} batch_case;

static size_t batch_cases(batch_case *c, size_t cap)
{
    static const size_t sizes[] = {1, 4095, 8, 13, 65536, ((size_t)1 << 20) + 3, 777, 100003};
    size_t i;
    for (i = 0; i < cap; i++) {
        c[i].s.key = i % 3 ? tn_device_key((uint32_t)i, 99) : TN_KEY_FIXED;
        c[i].s.rounds = rounds_list[i % (sizeof rounds_list / sizeof rounds_list[0])];
        c[i].s.counter = i % 2 ? 0x1FFFFFFF0ull + i : UINT64_MAX - i;
        c[i].n = sizes[i % (sizeof sizes / sizeof sizes[0])];
        c[i].offset = i % 5 == 4 ? UINT64_MAX - (c[i].n - 1) : (uint64_t)i * 4093;
    }
    return cap;
}

/* A batch of requests equals tn_fill_bytes for each, whatever the chunk (so one
 * launch or many, requests split across launches), on one device and over all;
 * it takes far fewer launches than requests; guard bytes stay; the batch is
 * empty after a run and can be reused. */
static void check_batch(tn_cl_context *ctx, unsigned device, size_t chunk, size_t nreq)
{
    batch_case c[64];
    unsigned char *want[64], *got[64];
    uint64_t l0[16], b0[16], total = 0;
    int unified[16];
    tn_cl_batch *b = NULL;
    size_t i;
    unsigned d, rep;
    ck_assert_uint_le(nreq, 64);
    ck_assert_uint_le(ctx->ndev, 16);
    batch_cases(c, nreq);
    for (d = 0; d < ctx->ndev; d++)
        unified[d] = ctx->dev[d].info.host_unified;
    for (i = 0; i < nreq; i++) {
        want[i] = xmalloc(c[i].n);
        got[i] = xmalloc(c[i].n + 1);
        ck_assert_int_eq(tn_fill_bytes(&c[i].s, c[i].offset, want[i], c[i].n, 0), TN_OK);
        total += c[i].n;
    }
    ck_assert_int_eq(tn_cl_set_chunk_bytes(ctx, chunk), TN_OK);
    ck_assert_int_eq(tn_cl_batch_create(ctx, device, &b), TN_OK);
    /* Pass 0 as the devices are (CPUs: each request in place), pass 1 as if their memory were
     * not the host's (GPUs: packed launches of the batch kernel). */
    for (rep = 0; rep < 2; rep++) {
        for (d = 0; d < ctx->ndev; d++)
            ctx->dev[d].info.host_unified = rep == 0 ? unified[d] : 0;
        work_of(ctx, l0, b0);
        for (i = 0; i < nreq; i++) {
            memset(got[i], 0xA5, c[i].n + 1);
            ck_assert_int_eq(tn_cl_batch_add(b, &c[i].s, c[i].offset, got[i], c[i].n), TN_OK);
        }
        ck_assert_int_eq(tn_cl_batch_run(b), TN_OK);
        for (i = 0; i < nreq; i++) {
            ck_assert_msg(memcmp(got[i], want[i], c[i].n) == 0,
                          "batch device %u chunk %zu request %zu differs", device, chunk, i);
            ck_assert_uint_eq(got[i][c[i].n], 0xA5);
        }
        if (rep == 1 && chunk >= ((size_t)8 << 20)) {
            /* One launch per device; where devices' work-groups differ in size (a GPU beside
             * PoCL), the shares are estimates and may take one more each. */
            uint64_t launches = 0, most = ctx->ndev;
            for (d = 0; d < ctx->ndev; d++) {
                launches += ctx->dev[d].k.launches - l0[d];
                if (ctx->dev[d].k.fill_local * ctx->dev[d].k.bpw !=
                    ctx->dev[0].k.fill_local * ctx->dev[0].k.bpw)
                    most = 2 * ctx->ndev;
            }
            ck_assert_msg(launches <= most, "%zu requests took %llu launches", nreq,
                          (unsigned long long)launches);
        }
        if (device == TN_CL_ALL)
            assert_every_device(ctx, l0, b0, total / 8, "batch");
    }
    for (d = 0; d < ctx->ndev; d++)
        ctx->dev[d].info.host_unified = unified[d];
    ck_assert_int_eq(tn_cl_batch_run(b), TN_OK); /* empty now */
    tn_cl_batch_free(b);
    ck_assert_int_eq(tn_cl_set_chunk_bytes(ctx, (size_t)64 << 20), TN_OK);
    for (i = 0; i < nreq; i++) {
        free(want[i]);
        free(got[i]);
    }
}

START_TEST(batch_matches_core)
{
    unsigned d;
    for (d = 0; d <= ndev; d++) {
        unsigned device = d == ndev ? TN_CL_ALL : d;
        check_batch(all_ctx, device, (size_t)64 << 20, 40);
        check_batch(all_ctx, device, 4096, 40);   /* below one work-group unit */
        check_batch(all_ctx, device, 300000, 16); /* requests split over launches */
    }
    check_batch(one_ctx, TN_CL_ALL, (size_t)64 << 20, 24);
}
END_TEST

START_TEST(batch_bad_arguments)
{
    tn_cl_batch *b = NULL;
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    unsigned char x[8];
    ck_assert_int_eq(tn_cl_batch_create(all_ctx, ndev, &b), TN_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_null(b);
    ck_assert_int_eq(tn_cl_batch_create(NULL, 0, &b), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_batch_create(all_ctx, 0, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_batch_add(NULL, &s, 0, x, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_batch_run(NULL), TN_ERR_INVALID_ARGUMENT);
    tn_cl_batch_free(NULL);
    ck_assert_int_eq(tn_cl_batch_create(all_ctx, 0, &b), TN_OK);
    ck_assert_int_eq(tn_cl_batch_add(b, NULL, 0, x, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_batch_add(b, &s, 0, NULL, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_batch_add(b, &s, 0, NULL, 0), TN_OK);
    ck_assert_int_eq(tn_cl_batch_add(b, &s, UINT64_MAX, x, 2), TN_ERR_OVERFLOW);
    s.rounds = 0;
    ck_assert_int_eq(tn_cl_batch_add(b, &s, 0, x, 8), TN_ERR_ROUNDS);
    s.rounds = 65;
    ck_assert_int_eq(tn_cl_batch_add(b, &s, 0, x, 8), TN_ERR_ROUNDS);
    /* Nothing was queued by the refused requests. */
    memset(x, 0xA5, sizeof x);
    ck_assert_int_eq(tn_cl_batch_run(b), TN_OK);
    ck_assert_uint_eq(x[0], 0xA5);
    ck_assert_uint_eq(x[7], 0xA5);
    tn_cl_batch_free(b);
}
END_TEST
/* Mode (b) spreads even a request below one chunk per device over every device: through
 * tn_cl_generate, through tn_cl_fill_bytes on devices that do not share host memory (as GPUs;
 * forced here), and through teagen's generator (cli_gen_stream), at the default 64 MiB chunk.
 * The bytes stay the C core's. */
START_TEST(mode_b_reaches_every_device)
{
    const size_t n = ((size_t)4 << 20) + 5; /* what teagen raw used to ask for per call */
    const uint64_t need = (n + 7) / 8;
    unsigned char *want = xmalloc(n), *got = xmalloc(n);
    uint64_t l0[16], b0[16];
    unsigned i;
    collect col;
    cli_gen *g = NULL;
    tn_stream s;
    ck_assert_uint_le(ndev, 16);
    s.key = tn_device_key(11, 12);
    s.rounds = 4;
    s.counter = 0xFFFFFFFFull - 77;
    ck_assert_int_eq(tn_fill_bytes(&s, 3, want, n, 0), TN_OK);

    work_of(all_ctx, l0, b0);
    memset(&col, 0, sizeof col);
    col.buf = got;
    col.cap = n;
    ck_assert_int_eq(tn_cl_generate(all_ctx, TN_CL_ALL, &s, 3, n, collect_sink, &col), TN_OK);
    ck_assert_uint_eq(col.len, n);
    ck_assert(memcmp(got, want, n) == 0);
    if (ndev >= 2)
        assert_every_device(all_ctx, l0, b0, need, "tn_cl_generate");

    for (i = 0; i < ndev; i++)
        all_ctx->dev[i].info.host_unified = 0;
    work_of(all_ctx, l0, b0);
    memset(got, 0, n);
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, TN_CL_ALL, &s, 3, got, n), TN_OK);
    for (i = 0; i < ndev; i++)
        all_ctx->dev[i].info.host_unified = 1;
    ck_assert(memcmp(got, want, n) == 0);
    if (ndev >= 2)
        assert_every_device(all_ctx, l0, b0, need, "tn_cl_fill_bytes without host memory");

    ck_assert_int_eq(cli_gen_open(&g, "opencl", "all", 0), 0);
    ck_assert_ptr_nonnull(cli_gen_context(g));
    work_of(cli_gen_context(g), l0, b0);
    memset(&col, 0, sizeof col);
    col.buf = got;
    col.cap = n;
    ck_assert_int_eq(cli_gen_stream(g, &s, 3, n, collect_sink, &col), TN_OK);
    ck_assert_uint_eq(col.len, n);
    ck_assert(memcmp(got, want, n) == 0);
    if (ndev >= 2)
        assert_every_device(cli_gen_context(g), l0, b0, need, "cli_gen_stream");
    cli_gen_close(g);
    free(want);
    free(got);
}
END_TEST

/* teagen's generator, both backends: a bounded stream, an endless one (nbytes 0) that stops at
 * the stream's last byte 2^64 - 1, a request past it refused before any byte, a failing sink. */
START_TEST(cli_gen_stream_ends)
{
    const size_t n = 100003;
    unsigned char *want = xmalloc(n), *got = xmalloc(n + 16);
    const char *backend[2] = {"cpu", "opencl"};
    int b;
    tn_stream s;
    s.key = TN_KEY_FIXED;
    s.rounds = 8;
    s.counter = 0xE000000000000005ull; /* block counters wrap on the way to the end */
    ck_assert_int_eq(tn_fill_bytes(&s, UINT64_MAX - (n - 1), want, n, 0), TN_OK);
    for (b = 0; b < 2; b++) {
        cli_gen *g = NULL;
        collect col;
        ck_assert_int_eq(cli_gen_open(&g, backend[b], "all", 0), 0);
        ck_assert_str_eq(cli_gen_name(g), backend[b]);
        memset(&col, 0, sizeof col);
        col.buf = got;
        col.cap = n + 16;
        ck_assert_int_eq(cli_gen_stream(g, &s, UINT64_MAX - (n - 1), 0, collect_sink, &col),
                         TN_OK);
        ck_assert_uint_eq(col.len, n);
        ck_assert_msg(memcmp(got, want, n) == 0, "%s: endless stream's end differs", backend[b]);
        memset(&col, 0, sizeof col);
        col.buf = got;
        col.cap = n;
        ck_assert_int_eq(cli_gen_stream(g, &s, UINT64_MAX - (n - 1), n, collect_sink, &col),
                         TN_OK);
        ck_assert(memcmp(got, want, n) == 0);
        memset(&col, 0, sizeof col);
        col.buf = got;
        col.cap = n + 16;
        ck_assert_int_eq(cli_gen_stream(g, &s, UINT64_MAX - (n - 1), n + 1, collect_sink, &col),
                         TN_ERR_OVERFLOW);
        ck_assert_uint_eq(col.calls, 0);
        /* A sink that fails stops an endless stream with its status. */
        memset(&col, 0, sizeof col);
        col.buf = got;
        col.cap = n;
        col.fail_at = 1;
        ck_assert_int_eq(cli_gen_stream(g, &s, 0, 0, collect_sink, &col), TN_ERR_IO);
        ck_assert_uint_eq(col.calls, 1);
        cli_gen_close(g);
    }
    free(want);
    free(got);
}
END_TEST

/* Where out must be for tn_cl_fill_bytes(offset) to write in place from the first whole block
 * on: that block at a page boundary, beyond any device's base alignment (base is page
 * aligned). */
#define PAGE 4096
static unsigned char *in_place_spot(unsigned char *base, uint64_t offset)
{
    size_t head = (size_t)((8 - (offset & 7)) & 7);
    return base + ((PAGE - head) & (PAGE - 1));
}

static unsigned char *align_page(unsigned char *p)
{
    return p + ((PAGE - ((uintptr_t)p & (PAGE - 1))) & (PAGE - 1));
}

/* When [offset, offset + n) holds a work-group unit of whole blocks for every device of the
 * range, each of them wrote some of it in place since `before`. */
static void assert_in_place(const tn_cl_context *ctx, unsigned device, const uint64_t *before,
                            uint64_t offset, size_t n, const char *what)
{
    unsigned first = device == TN_CL_ALL ? 0 : device;
    unsigned count = device == TN_CL_ALL ? ctx->ndev : 1, i;
    size_t head = (size_t)((8 - (offset & 7)) & 7), unit = 1;
    for (i = first; i < first + count; i++)
        if (ctx->dev[i].k.fill_local * ctx->dev[i].k.bpw > unit)
            unit = ctx->dev[i].k.fill_local * ctx->dev[i].k.bpw;
    if (n <= head || (n - head) / 8 < (size_t)count * unit)
        return;
    /* In place only where every device of the call has host memory (a GPU beside PoCL: none). */
    for (i = first; i < first + count; i++)
        if (!ctx->dev[i].info.host_unified)
            return;
    for (i = first; i < first + count; i++)
        ck_assert_msg(ctx->dev[i].in_place > before[i], "%s: device %u wrote nothing in place",
                      what, i);
}

/* The last bytes of the stream, up to byte 2^64 exactly, equal the core's on every path (in
 * place, through the buffers, through a sink; each device and split); one byte more is
 * TN_ERR_OVERFLOW, as in the core, with nothing written or handed on. */
START_TEST(stream_range_end)
{
    static const size_t lens[] = {1, 2, 3, 5, 7, 8, 9, 16, 4095, 100003};
    static const uint64_t counters[] = {0, 0xE000000000000005ull};
    const size_t max = 100003;
    unsigned char *want = xmalloc(max), *mem = xmalloc(max + 2 * PAGE), *base = align_page(mem);
    unsigned l, c, dv;
    collect col;
    tn_stream s;
    s.key = tn_device_key(5, 6);
    s.rounds = 5;
    for (c = 0; c < 2; c++)
        for (l = 0; l < sizeof lens / sizeof lens[0]; l++) {
            size_t n = lens[l];
            uint64_t off = UINT64_MAX - (n - 1); /* the last byte is byte 2^64 - 1 */
            s.counter = counters[c];
            ck_assert_int_eq(tn_fill_bytes(&s, off, want, n, 0), TN_OK);
            for (dv = 0; dv <= ndev; dv++) {
                unsigned device = dv == ndev ? TN_CL_ALL : dv;
                unsigned a;
                for (a = 0; a < 2; a++) { /* in place where possible, and one byte off */
                    unsigned char *dst = in_place_spot(base, off) + a;
                    uint64_t before[16];
                    unsigned i;
                    for (i = 0; i < ndev && i < 16; i++)
                        before[i] = all_ctx->dev[i].in_place;
                    memset(mem, 0xA5, max + 2 * PAGE);
                    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, device, &s, off, dst, n), TN_OK);
                    ck_assert_msg(memcmp(dst, want, n) == 0,
                                  "length %zu counter %u device %u +%u differs", n, c, dv, a);
                    ck_assert_uint_eq(dst[n], 0xA5);
                    ck_assert_uint_eq(dst[-1], 0xA5);
                    if (a == 0)
                        assert_in_place(all_ctx, device, before, off, n, "range end");
                    memset(mem, 0xA5, max + 2 * PAGE);
                    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, device, &s, off, dst, n + 1),
                                     TN_ERR_OVERFLOW);
                    ck_assert_uint_eq(dst[0], 0xA5);
                }
                memset(&col, 0, sizeof col);
                col.buf = mem;
                col.cap = n;
                ck_assert_int_eq(tn_cl_generate(all_ctx, device, &s, off, n, collect_sink, &col),
                                 TN_OK);
                ck_assert_uint_eq(col.len, n);
                ck_assert(memcmp(mem, want, n) == 0);
                memset(&col, 0, sizeof col);
                ck_assert_int_eq(
                    tn_cl_generate(all_ctx, device, &s, off, n + 1, collect_sink, &col),
                    TN_ERR_OVERFLOW);
                ck_assert_uint_eq(col.calls, 0);
            }
        }
    /* The largest requests: the status comes before any work. */
    memset(&col, 0, sizeof col);
    ck_assert_int_eq(tn_cl_generate(all_ctx, TN_CL_ALL, &s, 2, UINT64_MAX, collect_sink, &col),
                     TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_cl_generate(all_ctx, 0, &s, UINT64_MAX, 2, collect_sink, &col),
                     TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, 0, &s, UINT64_MAX, mem, 2), TN_ERR_OVERFLOW);
    ck_assert_uint_eq(col.calls, 0);
    free(want);
    free(mem);
}
END_TEST

/* Every kernel geometry (blocks per work-item) against the core, on every device and split:
 * fixed key (constants compiled in) and derived key, a low counter word wrapping inside a
 * work-item, the 2^64 counter wrap, the last bytes of the range; in place, through the buffers
 * and in small chunks through a sink. The default (64 on CPUs) is the shared contexts'. */
static const unsigned bpw_list[] = {1, 2, 4, 8, 16, 32};

START_TEST(blocks_per_item_match_core)
{
    static const struct {
        uint64_t counter, offset;
        size_t n;
    } cases[] = {
        {0xFFFFFFFFull - 3, 5, 100003},
        {0xFFFFFFFFFFFFFF00ull, 7, 8195},
        {0x123456789ull, UINT64_MAX - 40002, 40003},
    };
    const size_t max = 100003;
    unsigned bpw = bpw_list[_i];
    unsigned char *want = xmalloc(max), *mem = xmalloc(max + 2 * PAGE), *base = align_page(mem);
    tn_cl_context *ctx = NULL;
    tn_cl_params p;
    unsigned k, c, dv, a, nd;
    tn_cl_params_default(&p);
    p.blocks_per_item = bpw;
    ck_assert_int_eq(tn_cl_context_create(&ctx, &p), TN_OK);
    ck_assert_int_eq(tn_cl_build(ctx), TN_OK);
    nd = tn_cl_device_count(ctx);
    ck_assert_uint_le(nd, 16);
    for (k = 0; k < 2; k++)
        for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            tn_stream s;
            size_t n = cases[c].n;
            s.key = k ? tn_device_key(0xbeef, bpw) : TN_KEY_FIXED;
            s.rounds = k ? 3 : 8;
            s.counter = cases[c].counter;
            ck_assert_int_eq(tn_fill_bytes(&s, cases[c].offset, want, n, 0), TN_OK);
            for (dv = 0; dv <= nd; dv++) {
                unsigned device = dv == nd ? TN_CL_ALL : dv;
                collect col;
                for (a = 0; a < 2; a++) {
                    unsigned char *dst = in_place_spot(base, cases[c].offset) + a;
                    uint64_t before[16];
                    unsigned i;
                    for (i = 0; i < nd; i++)
                        before[i] = ctx->dev[i].in_place;
                    memset(mem, 0xA5, max + 2 * PAGE);
                    ck_assert_int_eq(tn_cl_fill_bytes(ctx, device, &s, cases[c].offset, dst, n),
                                     TN_OK);
                    ck_assert_msg(memcmp(dst, want, n) == 0,
                                  "bpw %u key %u case %u device %u +%u differs", bpw, k, c, dv,
                                  a);
                    ck_assert_uint_eq(dst[n], 0xA5);
                    if (a == 0)
                        assert_in_place(ctx, device, before, cases[c].offset, n, "bpw");
                }
                ck_assert_int_eq(tn_cl_set_chunk_bytes(ctx, 4096), TN_OK);
                memset(&col, 0, sizeof col);
                col.buf = mem;
                col.cap = n;
                ck_assert_int_eq(
                    tn_cl_generate(ctx, device, &s, cases[c].offset, n, collect_sink, &col),
                    TN_OK);
                ck_assert_int_eq(tn_cl_set_chunk_bytes(ctx, (size_t)64 << 20), TN_OK);
                ck_assert_uint_eq(col.len, n);
                ck_assert_msg(memcmp(mem, want, n) == 0,
                              "bpw %u key %u case %u device %u sink differs", bpw, k, c, dv);
            }
        }
    /* The batch kernel at this width too, one launch and many. */
    check_batch(ctx, TN_CL_ALL, (size_t)64 << 20, 12);
    check_batch(ctx, 0, 8192, 12);
    tn_cl_context_free(ctx);
    free(want);
    free(mem);
}
END_TEST
#endif

/* Noise images equal tn_noise_fill: every kind, 2D and 3D, an offset and odd grid, tiling. */
START_TEST(noise_matches_core)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(67, 45, 0.173f);
    size_t n = (size_t)g.width * g.height;
    float *want = xmalloc(n * sizeof *want), *got = xmalloc(n * sizeof *got);
    int kind, dims;
    tn_test_cl_noise_case(_i, &p, &g);
    g.w = -1.25f;
    if (_i == 1) { /* per-axis periods and cell offsets */
        p.periods[0] = 4;
        p.periods[2] = 2;
        g.cell[0] = 3;
        g.cell[1] = -11;
    } else if (_i == 2) {
        g.cell[0] = 4000000;
        g.cell[2] = -5;
    }
    for (kind = 0; kind < 4 * 4; kind++)
        for (dims = 2; dims <= 4; dims++) {
            unsigned dv;
            /* kinds 0..3, each plain, ridged with weighted strength, ping-pong with warp, and
             * (gradient) its derivative */
            int flav = kind / 4;
            p.fractal = flav == 1 ? TN_FRACTAL_RIDGED : flav == 2 ? TN_FRACTAL_PINGPONG
                                                                  : TN_FRACTAL_NONE;
            p.weighted = flav == 1 ? 0.6f : 0.0f;
            p.warp_amp = flav == 2 ? 0.8f : 0.0f;
            p.warp_freq = 2.0f;
            p.warp_octaves = 2;
            p.derivative = flav == 3 ? (unsigned)(dims == 3 ? 3 : 1) : 0u;
            if (flav == 3 && ((kind % 4) != TN_NOISE_GRADIENT && (kind % 4) != TN_NOISE_FBM))
                continue;
            if (flav == 3 && dims == 4)
                continue;
            g.dims = dims;
            if (kind % 4 == TN_NOISE_FBM && flav != 3)
                p.fractal = flav == 1 ? TN_FRACTAL_BILLOW : TN_FRACTAL_NONE;
            ck_assert_int_eq(tn_noise_fill(&p, (tn_noise_kind)(kind % 4), &g, want, 0), TN_OK);
            for (dv = 0; dv <= ndev; dv++) {
#if TN_WITH_OPENCL
                uint64_t before[16];
                unsigned i;
                for (i = 0; i < ndev && i < 16; i++)
                    before[i] = all_ctx->dev[i].k.launches;
#endif
                memset(got, 0xFF, n * sizeof *got);
                ck_assert_int_eq(tn_cl_noise_fill(all_ctx, dv == ndev ? TN_CL_ALL : dv, &p,
                                                  (tn_noise_kind)(kind % 4), &g, got),
                                 TN_OK);
                ck_assert_msg(memcmp(got, want, n * sizeof *got) == 0,
                              "kind %d dims %d device %u differs", kind, dims, dv);
#if TN_WITH_OPENCL
                /* Split (mode b): every device drew some of the rows. */
                for (i = 0; dv == ndev && i < ndev && i < 16; i++)
                    ck_assert_msg(all_ctx->dev[i].k.launches > before[i],
                                  "noise split: device %u drew nothing", i);
#endif
            }
        }
    /* Bands of a few rows each, dealt to every device. */
    p.fractal = TN_FRACTAL_NONE;
    p.weighted = 0.0f;
    p.warp_amp = 0.0f;
    p.derivative = 0;
    g.dims = 3;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, want, 0), TN_OK);
    ck_assert_int_eq(tn_cl_set_chunk_bytes(all_ctx, 3 * g.width * sizeof(float)), TN_OK);
    ck_assert_int_eq(tn_cl_noise_fill(all_ctx, TN_CL_ALL, &p, TN_NOISE_FBM, &g, got), TN_OK);
    ck_assert_int_eq(tn_cl_set_chunk_bytes(all_ctx, (size_t)64 << 20), TN_OK);
    ck_assert(memcmp(got, want, n * sizeof *got) == 0);
    free(want);
    free(got);
}
END_TEST

/* Simplex and cellular images equal tn_noise_fill (and so the point functions) bit for bit:
 * simplex 2D..4D, cellular 2D and 3D with every return and distance, jitter, per-axis tiling
 * and cell offsets, a fractal over each. */
START_TEST(simplex_cellular_match_core)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(61, 37, 0.093f);
    size_t n = (size_t)g.width * g.height;
    float *want = xmalloc(n * sizeof *want), *got = xmalloc(n * sizeof *got);
    int mode, dims;
    tn_noise_params_default(&p);
    g.x0 = -2.3f;
    g.y0 = 4.9f;
    g.z = 1.7f;
    g.w = -0.6f;
    for (mode = 0; mode < 14; mode++)
        for (dims = 2; dims <= 4; dims++) {
            tn_noise_kind kind = mode == 0 || mode == 13 ? TN_NOISE_SIMPLEX : TN_NOISE_CELLULAR;
            int simplex = kind == TN_NOISE_SIMPLEX;
            if (dims == 4 && !simplex)
                continue;
            g.dims = dims;
            g.cell[0] = simplex ? 0 : 4000000 * (mode % 2);
            p.fractal = mode == 13 || mode == 12 ? TN_FRACTAL_RIDGED : TN_FRACTAL_NONE;
            p.octaves = 3;
            p.cell_return = (tn_cell_return)((mode + 3) % 4);
            p.distance = (tn_distance)((mode + 2) / 4 % 3);
            p.jitter = mode % 2 ? 1.0f : 0.4375f;
            p.period = mode > 6 && !simplex ? 3 : 0;
            p.periods[2] = mode > 9 && !simplex ? 2 : 0;
            p.rounds = mode % 3 ? 4 : 6;
            ck_assert_int_eq(tn_noise_fill(&p, kind, &g, want, 0), TN_OK);
            memset(got, 0xFF, n * sizeof *got);
            ck_assert_int_eq(tn_cl_noise_fill(all_ctx, (unsigned)mode % ndev, &p, kind, &g, got),
                             TN_OK);
            ck_assert_msg(memcmp(got, want, n * sizeof *got) == 0, "mode %d dims %d differs",
                          mode, dims);
        }
    free(want);
    free(got);
}
END_TEST

/* The independent reference's noise values, one 1 x 1 grid per point. */
START_TEST(frozen_noise_values)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "noise", rest, sizeof rest)) {
        tn_test_noise_kat v;
        float got;
        uint32_t bits;
        ck_assert_msg(tn_test_kat_noise(rest, &v), "bad vector line: %s", rest);
        ck_assert_int_eq(tn_cl_noise_fill(all_ctx, (unsigned)n % ndev, &v.p, v.kind, &v.g, &got),
                         TN_OK);
        memcpy(&bits, &got, 4);
        ck_assert_msg(bits == v.want, "%s line %d: %08x, want %08x", v.name, n, bits, v.want);
        n++;
    }
    /* The extended lines: every kind, fractal, dims, period, cell offset, warp, derivative. */
    rewind(f);
    while (tn_test_kat_next(f, "noisex", rest, sizeof rest)) {
        tn_test_noise_kat v;
        float got;
        uint32_t bits;
        ck_assert_msg(tn_test_kat_noisex(rest, &v), "bad vector line: %s", rest);
        ck_assert_int_eq(tn_cl_noise_fill(all_ctx, (unsigned)n % ndev, &v.p, v.kind, &v.g, &got),
                         TN_OK);
        memcpy(&bits, &got, 4);
        ck_assert_msg(bits == v.want, "noisex %s: %08x, want %08x", rest, bits, v.want);
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 300);
}
END_TEST

/* Every argument check of tn_cl_noise_fill gives tn_noise_fill's status (and the status stated
 * here, so the two cannot drift together), problems combined included; nothing is written. */
START_TEST(noise_arguments_match_core)
{
    enum { P_NULL = 1, G_NULL = 2, OUT_NULL = 4 };
    static const struct {
        int nulls;
        int kind, dims;
        uint32_t w, h;
        unsigned rounds, octaves, period;
        float lac, gain;
        tn_status want;
    } cases[] = {
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, 2.0f, 0.5f, TN_OK},
        {0, TN_NOISE_FBM, 2, 0, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_WHITE, 3, 5, 0, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_GRADIENT, 2, 0, 0, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {P_NULL, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {G_NULL, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {OUT_NULL, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {OUT_NULL, TN_NOISE_FBM, 2, 0, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, 7, 2, 5, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 5, 5, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_SIMPLEX + 2, 2, 5, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 1, 0, 3, 4, 4, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 2, (1u << 24) + 1, 1, 4, 4, 0, 2.0f, 0.5f, TN_ERR_OVERFLOW},
        {0, TN_NOISE_FBM, 2, 1, (1u << 24) + 1, 4, 4, 0, 2.0f, 0.5f, TN_ERR_OVERFLOW},
        {0, TN_NOISE_FBM, 2, 1u << 24, 1025, 4, 4, 0, 2.0f, 0.5f, TN_ERR_OVERFLOW},
        {0, TN_NOISE_FBM, 2, 5, 3, 0, 4, 0, 2.0f, 0.5f, TN_ERR_ROUNDS},
        {G_NULL, TN_NOISE_FBM, 2, 5, 3, 65, 4, 0, 2.0f, 0.5f, TN_ERR_ROUNDS},
        {0, TN_NOISE_FBM, 2, 0, 3, 0, 4, 0, 2.0f, 0.5f, TN_ERR_ROUNDS},
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 0, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 33, 0, 2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 4, 0, -2.0f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 4, 8, 2.5f, 0.5f, TN_ERR_INVALID_ARGUMENT},
        {0, TN_NOISE_FBM, 2, 5, 3, 4, 32, 1u << 30, 2.0f, 0.5f, TN_ERR_OVERFLOW},
        {0, TN_NOISE_FBM, 2, 0, 3, 4, 32, 1u << 30, 2.0f, 0.5f, TN_ERR_OVERFLOW},
    };
    float out[16];
    unsigned c;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        tn_noise_params p;
        tn_grid g = tn_grid_make(cases[c].w, cases[c].h, 0.5f);
        const tn_noise_params *pp = cases[c].nulls & P_NULL ? NULL : &p;
        const tn_grid *gp = cases[c].nulls & G_NULL ? NULL : &g;
        float *op = cases[c].nulls & OUT_NULL ? NULL : out;
        tn_status core, cl;
        unsigned i;
        tn_noise_params_default(&p);
        p.rounds = cases[c].rounds;
        p.octaves = cases[c].octaves;
        p.period = cases[c].period;
        p.lacunarity = cases[c].lac;
        p.gain = cases[c].gain;
        g.dims = cases[c].dims;
        for (i = 0; i < 16; i++)
            out[i] = -7.0f;
        core = tn_noise_fill(pp, (tn_noise_kind)cases[c].kind, gp, op, 1);
        ck_assert_msg(core == cases[c].want, "case %u: core %d, want %d", c, core, cases[c].want);
        for (i = 0; core != TN_OK && i < 16; i++)
            out[i] = -7.0f;
        cl = tn_cl_noise_fill(all_ctx, 0, pp, (tn_noise_kind)cases[c].kind, gp, op);
        ck_assert_msg(cl == core, "case %u: OpenCL %d, core %d", c, cl, core);
        for (i = 0; cl != TN_OK && i < 16; i++)
            ck_assert(out[i] == -7.0f);
    }
    /* The context and the device come first and last. */
    ck_assert_int_eq(tn_cl_noise_fill(NULL, 0, NULL, TN_NOISE_FBM, NULL, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    {
        tn_noise_params p;
        tn_grid g = tn_grid_make(2, 2, 1.0f);
        tn_noise_params_default(&p);
        ck_assert_int_eq(tn_cl_noise_fill(all_ctx, ndev, &p, TN_NOISE_FBM, &g, out),
                         TN_ERR_INVALID_ARGUMENT);
        g.width = 0;
        ck_assert_int_eq(tn_cl_noise_fill(all_ctx, TN_CL_ALL, &p, TN_NOISE_FBM, &g, out),
                         TN_ERR_INVALID_ARGUMENT);
    }
}
END_TEST

/* A broken kernel from $TEANOISE_CL_DIR: the build fails and its log comes back. */
START_TEST(build_failure_returns_log)
{
    char *dir = tn_test_tmpdir();
    char path[4200];
    FILE *f;
    tn_cl_context *ctx = NULL;
    tn_cl_params p;
    unsigned dev0 = 0;
    const char *call = NULL;
    unsigned char b;
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    ck_assert_ptr_nonnull(dir);
    snprintf(path, sizeof path, "%s/tn_stream.cl", dir);
    f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs("__kernel void tn_fill(__global uint *o) { o[0] = no_such_thing; }\n", f);
    ck_assert_int_eq(fclose(f), 0);
    ck_assert_int_eq(setenv("TEANOISE_CL_DIR", dir, 1), 0);
    tn_cl_params_default(&p);
    p.devices = &dev0;
    p.ndevices = 1;
    ck_assert_int_eq(tn_cl_context_create(&ctx, &p), TN_OK);
    printf("test_cl: building a deliberately broken kernel (compiler messages are expected)\n");
    fflush(stdout);
    ck_assert_int_eq(tn_cl_build(ctx), TN_ERR_CL_BUILD);
    ck_assert_int_eq(tn_cl_last_error(ctx, &call), -11);
    ck_assert_str_eq(call, "clBuildProgram");
    ck_assert_str_eq(tn_cl_error_name(-11), "CL_BUILD_PROGRAM_FAILURE");
    ck_assert_msg(strstr(tn_cl_build_log(ctx), "device 0 (") != NULL, "log: %s",
                  tn_cl_build_log(ctx));
    ck_assert_msg(strstr(tn_cl_build_log(ctx), "no_such_thing") != NULL, "log: %s",
                  tn_cl_build_log(ctx));
    /* The failure sticks: generating calls say so rather than rebuilding. */
    ck_assert_int_eq(tn_cl_fill_bytes(ctx, 0, &s, 0, &b, 1), TN_ERR_CL_BUILD);
    tn_cl_context_free(ctx);
    ck_assert_int_eq(unsetenv("TEANOISE_CL_DIR"), 0);
    tn_test_rmdir(dir);
}
END_TEST

START_TEST(bad_arguments)
{
    tn_cl_context *ctx = NULL;
    tn_cl_params p;
    unsigned twice[2] = {0, 0}, far = 1000;
    unsigned char b[8];
    float fv;
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    tn_noise_params np;
    tn_grid g = tn_grid_make(1, 1, 1.0f);
    tn_cl_bench_params bp;
    tn_cl_bench_result br;
    tn_cl_params_default(&p);
    p.devices = twice;
    p.ndevices = 2;
    ck_assert_int_eq(tn_cl_context_create(&ctx, &p), TN_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_null(ctx);
    p.devices = &far;
    p.ndevices = 1;
    ck_assert_int_eq(tn_cl_context_create(&ctx, &p), TN_ERR_NO_DEVICE);
    p.devices = NULL;
    p.ndevices = 0;
    p.blocks_per_item = 3;
    ck_assert_int_eq(tn_cl_context_create(&ctx, &p), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_context_create(NULL, NULL), TN_ERR_INVALID_ARGUMENT);
    tn_cl_context_free(NULL);
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, ndev, &s, 0, b, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, 0, NULL, 0, b, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, 0, &s, 0, NULL, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, 0, &s, 0, NULL, 0), TN_OK);
    s.rounds = 0;
    ck_assert_int_eq(tn_cl_fill_bytes(all_ctx, 0, &s, 0, b, 8), TN_ERR_ROUNDS);
    s.rounds = 65;
    ck_assert_int_eq(tn_cl_generate(all_ctx, 0, &s, 0, 8, collect_sink, NULL), TN_ERR_ROUNDS);
    s.rounds = 8;
    ck_assert_int_eq(tn_cl_generate(all_ctx, 0, &s, 0, 8, NULL, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_cl_set_chunk_bytes(all_ctx, 0), TN_ERR_INVALID_ARGUMENT);
    tn_noise_params_default(&np);
    np.octaves = 0;
    ck_assert_int_eq(tn_cl_noise_fill(all_ctx, 0, &np, TN_NOISE_FBM, &g, &fv),
                     TN_ERR_INVALID_ARGUMENT);
    tn_noise_params_default(&np);
    g.dims = 5;
    ck_assert_int_eq(tn_cl_noise_fill(all_ctx, 0, &np, TN_NOISE_FBM, &g, &fv),
                     TN_ERR_INVALID_ARGUMENT);
    g.dims = 2;
    g.width = (1u << 24) + 1;
    ck_assert_int_eq(tn_cl_noise_fill(all_ctx, 0, &np, TN_NOISE_FBM, &g, &fv), TN_ERR_OVERFLOW);
    memset(&bp, 0, sizeof bp);
    bp.stream = s;
    bp.bytes_per_call = 4096;
    bp.calls = 1;
    bp.queues = 9;
    ck_assert_int_eq(tn_cl_bench(all_ctx, 0, &bp, &br), TN_ERR_INVALID_ARGUMENT);
    ck_assert_str_eq(tn_cl_error_name(-5), "CL_OUT_OF_RESOURCES");
    ck_assert_str_eq(tn_cl_error_name(12345), "unknown OpenCL error");
}
END_TEST

/* The benchmark call's bookkeeping, on a tiny size (no timing is judged here). */
START_TEST(bench_accounting)
{
    tn_cl_bench_params bp;
    tn_cl_bench_result br;
    int kernel;
    memset(&bp, 0, sizeof bp);
    bp.stream.key = TN_KEY_FIXED;
    bp.stream.rounds = 4;
    bp.bytes_per_call = 100000;
    bp.calls = 6;
    bp.queues = 2;
    for (kernel = 0; kernel < 6; kernel++) {
        bp.kernel = (tn_cl_bench_kernel)(kernel % 2);
        bp.batch = kernel < 2 ? 0 : kernel < 4 ? 2 : 7; /* 7: more than the calls */
        ck_assert_int_eq(tn_cl_bench(all_ctx, TN_CL_ALL, &bp, &br), TN_OK);
        /* Each call rounds up to whole work-groups of its device (a few KiB at most). */
        ck_assert_uint_ge(br.bytes, 6 * 100000);
        ck_assert_uint_le(br.bytes, 6 * (100000 + 65536));
        ck_assert(br.kernel_s > 0.0 && br.span_s > 0.0 && br.host_s > 0.0);
    }
}
END_TEST

/* ---- teagen ---------------------------------------------------------------------------- */

static int sh(const char *fmt, const char *a, const char *b)
{
    char cmd[8192], err[2048];
    int rc;
    snprintf(cmd, sizeof cmd, fmt, a, b, a, b);
    rc = tn_test_sh(cmd, err, sizeof err);
    if (rc != 0 && err[0])
        fprintf(stderr, "[%s] -> %d: %s", cmd, rc, err);
    return rc;
}

START_TEST(teagen_backends_agree)
{
    char *dir = tn_test_tmpdir();
    const char *tg = tn_test_teagen();
    ck_assert_ptr_nonnull(dir);
    ck_assert_int_eq(sh("cd %2$s && %1$s raw --backend opencl --rounds 5 --counter 0xFFFFFFF0 "
                        "--bytes 1000003 -o cl.bin && %1$s raw --backend cpu --rounds 5 "
                        "--counter 0xFFFFFFF0 --bytes 1000003 -o cpu.bin && cmp cl.bin cpu.bin",
                        tg, dir),
                     0);
    ck_assert_int_eq(sh("cd %2$s && %1$s raw --backend opencl --devices 0 --key derived --seed 9 "
                        "--bytes 77777 -o a.bin && %1$s raw --backend cpu --key derived --seed 9 "
                        "--bytes 77777 -o b.bin && cmp a.bin b.bin",
                        tg, dir),
                     0);
    /* Endless (no --bytes) over every device, until the reader stops: quiet, exit status 0. */
    ck_assert_int_eq(sh("cd %2$s && { %1$s raw --backend opencl --rounds 3 --counter 0x7FFFFFFFF; "
                        "echo $? > rc; } | head -c 150000001 > cl.bin && test \"$(cat rc)\" = 0 "
                        "&& %1$s raw --backend cpu --rounds 3 --counter 0x7FFFFFFFF "
                        "--bytes 150000001 -o cpu.bin && cmp cl.bin cpu.bin",
                        tg, dir),
                     0);
    /* auto with named devices uses exactly those, CPU devices included. */
    ck_assert_int_eq(sh("cd %2$s && %1$s raw --devices 0 --rounds 9 --bytes 70001 -o a.bin && "
                        "%1$s raw --backend cpu --rounds 9 --bytes 70001 -o b.bin && "
                        "cmp a.bin b.bin",
                        tg, dir),
                     0);
    ck_assert_int_eq(sh("cd %2$s && %1$s noise fbm --backend opencl --size 97x41 --x0 -3.25 "
                        "-o cl.npy && %1$s noise fbm --backend cpu --size 97x41 --x0 -3.25 "
                        "-o cpu.npy && cmp cl.npy cpu.npy",
                        tg, dir),
                     0);
    ck_assert_int_eq(sh("cd %2$s && %1$s noise gradient --backend opencl --devices 0 --z 1.5 "
                        "--size 33x17 -o cl.npy && %1$s noise gradient --backend cpu --z 1.5 "
                        "--size 33x17 -o cpu.npy && cmp cl.npy cpu.npy",
                        tg, dir),
                     0);
    tn_test_rmdir(dir);
}
END_TEST

/* teagen devices lists every device with its identity and the key tn_device_key gives; the
 * per-device files are those devices' streams. */
START_TEST(teagen_devices_and_per_device)
{
    char *dir = tn_test_tmpdir();
    char cmd[8192], line[1024], path[4200];
    const char *tg = tn_test_teagen();
    unsigned i;
    FILE *f;
    ck_assert_ptr_nonnull(dir);
    snprintf(cmd, sizeof cmd, "%s devices --seed 77 > %s/devices.txt", tg, dir);
    ck_assert_int_eq(tn_test_sh(cmd, NULL, 0), 0);
    snprintf(path, sizeof path, "%s/devices.txt", dir);
    for (i = 0; i < ndev; i++) {
        tn_cl_device_info d;
        tn_key k;
        char hex[33];
        int found_id = 0, found_key = 0;
        ck_assert_int_eq(tn_cl_device(all_ctx, i, &d), TN_OK);
        k = tn_device_key(d.d0, 77);
        tn_key_format(&k, hex);
        f = fopen(path, "r");
        ck_assert_ptr_nonnull(f);
        while (fgets(line, sizeof line, f)) {
            found_id |= strstr(line, d.identity) != NULL;
            found_key |= strstr(line, hex) != NULL;
        }
        fclose(f);
        ck_assert_msg(found_id && found_key, "device %u: %s / %s not listed", i, d.identity, hex);
        /* Mode (a) files: PREFIX<i>.bin is device i's stream under its key. */
        if (i == 0) {
            snprintf(cmd, sizeof cmd, "cd %s && %s raw --per-device dev --seed 77 --bytes 65541",
                     dir, tg);
            ck_assert_int_eq(tn_test_sh(cmd, NULL, 0), 0);
        }
        snprintf(cmd, sizeof cmd,
                 "cd %s && %s raw --backend cpu --key %s --bytes 65541 -o want%u.bin && "
                 "cmp dev%u.bin want%u.bin",
                 dir, tg, hex, i, i, i);
        ck_assert_int_eq(tn_test_sh(cmd, NULL, 0), 0);
    }
    if (ndev >= 2) {
        snprintf(cmd, sizeof cmd, "cd %s && ! cmp -s dev0.bin dev1.bin", dir);
        ck_assert_int_eq(tn_test_sh(cmd, NULL, 0), 0);
    }
    tn_test_rmdir(dir);
}
END_TEST

/* Bad --devices: one line on stderr, exit status 2, no output file. */
START_TEST(teagen_device_options)
{
    static const struct {
        const char *args, *msg;
    } cases[] = {
        {"--devices 7", "no OpenCL device 7"}, /* auto, a device that is not there */
        {"--backend opencl --devices 0,7", "no OpenCL device 7"},
        {"--backend cpu --devices 1", "does not apply to --backend cpu"},
        {"--backend cpu --devices 0", "does not apply to --backend cpu"},
        {"--devices 0,0", "device 0 listed twice"},
        {"--backend opencl --devices 1,0,1", "device 1 listed twice"},
        {"--devices 0,", "expected all or indices"},
        {"--per-device p --devices 7", "no OpenCL device 7"},
    };
    char *dir = tn_test_tmpdir();
    char cmd[8192], err[2048];
    const char *tg = tn_test_teagen();
    unsigned c;
    ck_assert_ptr_nonnull(dir);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int per = strncmp(cases[c].args, "--per-device", 12) == 0;
        snprintf(cmd, sizeof cmd, "cd %s && %s raw %s --bytes 16%s", dir, tg, cases[c].args,
                 per ? "" : " -o x.bin");
        ck_assert_msg(tn_test_sh(cmd, err, sizeof err) == 2, "%s: not exit 2", cases[c].args);
        ck_assert_msg(strstr(err, cases[c].msg) != NULL &&
                          strchr(err, '\n') == err + strlen(err) - 1,
                      "%s: stderr: %s", cases[c].args, err);
        ck_assert_int_eq(tn_test_count_entries(dir), 0);
    }
    tn_test_rmdir(dir);
}
END_TEST

/* No OpenCL platform (an empty vendor folder for the ICD loader): opencl fails in one clear
 * line, auto uses the C core, and auto with named devices fails as opencl does. */
START_TEST(teagen_without_platform)
{
    char *dir = tn_test_tmpdir();
    char cmd[8192], err[2048];
    const char *tg = tn_test_teagen();
    ck_assert_ptr_nonnull(dir);
    snprintf(cmd, sizeof cmd,
             "cd %s && OCL_ICD_VENDORS=%s/none OCL_ICD_FILENAMES= %s raw --backend opencl "
             "--bytes 16 -o x.bin",
             dir, dir, tg);
    ck_assert_int_eq(tn_test_sh(cmd, err, sizeof err), 1);
    ck_assert_msg(strstr(err, "OpenCL") != NULL && strchr(err, '\n') == strrchr(err, '\n'),
                  "stderr: %s", err);
    snprintf(cmd, sizeof cmd,
             "cd %s && OCL_ICD_VENDORS=%s/none OCL_ICD_FILENAMES= %s raw --bytes 4099 -o a.bin && "
             "%s raw --backend cpu --bytes 4099 -o b.bin && cmp a.bin b.bin && test ! -e x.bin",
             dir, dir, tg, tg);
    ck_assert_int_eq(tn_test_sh(cmd, NULL, 0), 0);
    snprintf(cmd, sizeof cmd,
             "cd %s && OCL_ICD_VENDORS=%s/none OCL_ICD_FILENAMES= %s raw --devices 0 --bytes 16 "
             "-o y.bin",
             dir, dir, tg);
    ck_assert_int_eq(tn_test_sh(cmd, err, sizeof err), 2);
    ck_assert_msg(strstr(err, "no OpenCL device 0") != NULL &&
                      strchr(err, '\n') == strrchr(err, '\n'),
                  "stderr: %s", err);
    snprintf(cmd, sizeof cmd, "test ! -e %s/y.bin", dir);
    ck_assert_int_eq(tn_test_sh(cmd, NULL, 0), 0);
    snprintf(cmd, sizeof cmd, "OCL_ICD_VENDORS=%s/none OCL_ICD_FILENAMES= %s devices", dir, tg);
    ck_assert_int_eq(tn_test_sh(cmd, err, sizeof err), 0);
    tn_test_rmdir(dir);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("opencl");
    TCase *t = tcase_create("backend");
    tcase_set_timeout(t, 300);
#if TN_WITH_OPENCL
    tcase_add_test(t, embedded_sources_match_files);
#endif
    tcase_add_test(t, device_identity);
    tcase_add_test(t, frozen_stream_words);
    tcase_add_loop_test(t, stream_matches_core, 0, 2 * (int)(sizeof rounds_list / sizeof(unsigned)));
    tcase_add_test(t, chunked_pipeline);
    tcase_add_test(t, multi_device_modes);
#if TN_WITH_OPENCL
    tcase_add_test(t, mode_b_reaches_every_device);
    tcase_add_test(t, batch_matches_core);
    tcase_add_test(t, batch_bad_arguments);
    tcase_add_test(t, cli_gen_stream_ends);
    tcase_add_test(t, stream_range_end);
    tcase_add_loop_test(t, blocks_per_item_match_core, 0,
                        (int)(sizeof bpw_list / sizeof bpw_list[0]));
#endif
    tcase_add_test(t, noise_arguments_match_core);
    tcase_add_loop_test(t, noise_matches_core, 0, 3);
    tcase_add_test(t, simplex_cellular_match_core);
    tcase_add_test(t, frozen_noise_values);
    tcase_add_test(t, build_failure_returns_log);
    tcase_add_test(t, bad_arguments);
    tcase_add_test(t, bench_accounting);
    tcase_add_test(t, teagen_backends_agree);
    tcase_add_test(t, teagen_devices_and_per_device);
    tcase_add_test(t, teagen_device_options);
    tcase_add_test(t, teagen_without_platform);
    suite_add_tcase(s, t);
    return s;
}

int main(void)
{
    SRunner *sr;
    tn_cl_params p;
    unsigned dev0 = 0, n = 0;
    tn_status st;
    int failed;
    if (!tn_cl_available()) {
        printf("SKIPPED: built without OpenCL (WITH_OPENCL=0): all OpenCL backend tests\n");
        return EXIT_SUCCESS;
    }
    /* Two identical PoCL devices, unless the caller chose otherwise. */
    setenv("POCL_DEVICES", "pthread pthread", 0);
    st = tn_cl_list_devices(TN_CL_IDS_AUTO, NULL, 0, &n);
    if (st != TN_OK) {
        printf("test_cl: listing OpenCL devices failed: %s\n", tn_strerror(st));
        return EXIT_FAILURE;
    }
    if (n == 0) {
        printf("SKIPPED: no OpenCL platform: all OpenCL backend tests (streams, noise, "
               "devices, build log, teagen --backend opencl)\n");
        return EXIT_SUCCESS;
    }
    st = tn_cl_context_create(&all_ctx, NULL);
    if (st == TN_OK)
        st = tn_cl_build(all_ctx);
    tn_cl_params_default(&p);
    p.devices = &dev0;
    p.ndevices = 1;
    if (st == TN_OK)
        st = tn_cl_context_create(&one_ctx, &p);
    if (st == TN_OK)
        st = tn_cl_build(one_ctx);
    if (st != TN_OK) {
        const char *call;
        int code = tn_cl_last_error(all_ctx, &call);
        printf("test_cl: opening the OpenCL devices failed: %s (%s: %s)\n%s\n", tn_strerror(st),
               call, tn_cl_error_name(code), tn_cl_build_log(all_ctx));
        tn_cl_context_free(all_ctx);
        return EXIT_FAILURE;
    }
    ndev = tn_cl_device_count(all_ctx);
    printf("test_cl: %u OpenCL device(s)\n", ndev);
    sr = srunner_create(suite());
    /* Shared contexts: a forked child must not inherit OpenCL runtime threads. */
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    tn_cl_context_free(one_ctx);
    tn_cl_context_free(all_ctx);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
