/* test_stream.c - counter streams: frozen vectors, offsets, splits, threads, conversions. */
#include <stdlib.h>
#include <string.h>

#include "teanoise.h"
#include "tn_test.h"

static tn_stream make(unsigned rounds, uint64_t counter, int derived)
{
    tn_stream s;
    s.key = derived ? tn_device_key(1, 1234567) : TN_KEY_FIXED;
    s.rounds = rounds;
    s.counter = counter;
    return s;
}

START_TEST(frozen_words)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "stream", rest, sizeof rest)) {
        tn_stream s;
        uint64_t idx;
        uint32_t want, got[3];
        ck_assert_msg(tn_test_kat_stream(rest, &s, &idx, &want), "bad vector line: %s", rest);
        ck_assert_uint_eq(tn_stream_word(&s, idx), want);
        /* The same word from the bulk fill, as the first, middle and last of a window. */
        ck_assert_int_eq(tn_fill_u32(&s, idx, got, 1, 1), TN_OK);
        ck_assert_uint_eq(got[0], want);
        if (idx >= 1) {
            ck_assert_int_eq(tn_fill_u32(&s, idx - 1, got, 3, 2), TN_OK);
            ck_assert_uint_eq(got[1], want);
        }
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 1000);
}
END_TEST

/* Long fills equal word-by-word evaluation, across tile and task boundaries, at any start. */
START_TEST(fill_matches_words)
{
    static const uint64_t offsets[] = {0, 1, 63, 64, 127, 12345, 65535, 65536, 131071};
    const size_t n = 200003;
    uint32_t *buf = malloc(n * sizeof *buf);
    size_t o, i;
    tn_stream s = make(8, 0xFFFFFF00u, _i);
    ck_assert_ptr_nonnull(buf);
    for (o = 0; o < sizeof offsets / sizeof offsets[0]; o++) {
        ck_assert_int_eq(tn_fill_u32(&s, offsets[o], buf, n, 0), TN_OK);
        for (i = 0; i < n; i += 97)
            ck_assert_uint_eq(buf[i], tn_stream_word(&s, offsets[o] + i));
        ck_assert_uint_eq(buf[n - 1], tn_stream_word(&s, offsets[o] + n - 1));
    }
    free(buf);
}
END_TEST

/* Fills past the cache-bypass size take the streaming-store path; spot-check it, including its
 * first and last words and a low-word wrap inside it. */
START_TEST(large_fill)
{
    const size_t n = ((size_t)1 << 24) + 4099;
    uint32_t *buf = malloc(n * sizeof *buf);
    tn_stream s = make(8, 0xFFFFFFFFull - 1000000, 1);
    size_t i;
    ck_assert_ptr_nonnull(buf);
    ck_assert_int_eq(tn_fill_u32(&s, 3, buf, n, 0), TN_OK);
    for (i = 0; i < n; i += 4093)
        ck_assert_uint_eq(buf[i], tn_stream_word(&s, 3 + i));
    for (i = 1999990; i < 2000010; i++)
        ck_assert_uint_eq(buf[i], tn_stream_word(&s, 3 + i));
    ck_assert_uint_eq(buf[0], tn_stream_word(&s, 3));
    ck_assert_uint_eq(buf[n - 1], tn_stream_word(&s, 3 + n - 1));
    free(buf);
}
END_TEST

/* Outputs at every alignment (4-byte steps) give the same words, and the 4-mod-8 case that
 * cannot reach streaming alignment is not left to a block-at-a-time loop (checked for values;
 * its speed is a benchmark matter). */
START_TEST(any_alignment)
{
    const size_t n = (1u << 20) + 17;
    uint32_t *buf = malloc((n + 16) * sizeof *buf), *ref = malloc(n * sizeof *ref);
    tn_stream s = make(8, 5, 0);
    size_t a;
    ck_assert_ptr_nonnull(buf);
    ck_assert_ptr_nonnull(ref);
    ck_assert_int_eq(tn_fill_u32(&s, 1, ref, n, 1), TN_OK);
    for (a = 0; a < 16; a++) {
        ck_assert_int_eq(tn_fill_u32(&s, 1, buf + a, n, 2), TN_OK);
        ck_assert_mem_eq(buf + a, ref, n * sizeof *ref);
    }
    free(buf);
    free(ref);
}
END_TEST

START_TEST(counter_wraps)
{
    /* Low counter word wrapping inside a tile, and the 64-bit counter wrapping to 0. */
    uint32_t a[300], b[300];
    tn_stream s = make(4, 0xFFFFFFFFFFFFFFF0ull, 0);
    tn_stream z = make(4, 0, 0);
    size_t i;
    ck_assert_int_eq(tn_fill_u32(&s, 0, a, 300, 1), TN_OK);
    for (i = 0; i < 300; i++)
        ck_assert_uint_eq(a[i], tn_stream_word(&s, i));
    ck_assert_int_eq(tn_fill_u32(&z, 0, b, 300 - 32, 1), TN_OK);
    ck_assert_mem_eq(a + 32, b, (300 - 32) * sizeof(uint32_t));
    s.counter = 0xFFFFFFF0u;
    ck_assert_int_eq(tn_fill_u32(&s, 0, a, 300, 1), TN_OK);
    for (i = 0; i < 300; i++)
        ck_assert_uint_eq(a[i], tn_stream_word(&s, i));
}
END_TEST

START_TEST(threads_do_not_matter)
{
    const size_t n = (1u << 20) + 3;
    uint32_t *ref = malloc(n * 4), *got = malloc(n * 4);
    unsigned t;
    tn_stream s = make(2, 77, 1);
    ck_assert_ptr_nonnull(ref);
    ck_assert_ptr_nonnull(got);
    ck_assert_int_eq(tn_fill_u32(&s, 5, ref, n, 1), TN_OK);
    for (t = 0; t <= 7; t++) {
        memset(got, 0, n * 4);
        ck_assert_int_eq(tn_fill_u32(&s, 5, got, n, t), TN_OK);
        ck_assert_mem_eq(ref, got, n * 4);
    }
    free(ref);
    free(got);
}
END_TEST

START_TEST(splits_do_not_matter)
{
    const size_t n = 300007;
    unsigned char *ref = malloc(n), *got = malloc(n + 1);
    tn_stream s = make(8, 1ull << 33, 1);
    size_t cut, k;
    uint64_t seed = 12345;
    ck_assert_ptr_nonnull(ref);
    ck_assert_int_eq(tn_fill_bytes(&s, 0, ref, n, 0), TN_OK);
    for (k = 0; k < 40; k++) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        cut = (size_t)(seed >> 33) % n;
        memset(got, 0xAA, n + 1);
        /* Byte-granular pieces, the second written to a misaligned address when cut is odd. */
        ck_assert_int_eq(tn_fill_bytes(&s, 0, got, cut, 1), TN_OK);
        ck_assert_int_eq(tn_fill_bytes(&s, cut, got + cut, n - cut, 2), TN_OK);
        ck_assert_mem_eq(ref, got, n);
        ck_assert_uint_eq(got[n], 0xAA); /* nothing written past the end */
    }
    free(ref);
    free(got);
}
END_TEST

START_TEST(bytes_are_little_endian_words)
{
    uint32_t w[9];
    unsigned char b[36], c[13];
    size_t i;
    tn_stream s = make(16, 3, 0);
    ck_assert_int_eq(tn_fill_u32(&s, 0, w, 9, 1), TN_OK);
    ck_assert_int_eq(tn_fill_bytes(&s, 0, b, 36, 1), TN_OK);
    for (i = 0; i < 36; i++)
        ck_assert_uint_eq(b[i], (w[i / 4] >> (8 * (i % 4))) & 0xFF);
    /* Odd offsets and lengths: 1 byte, and 13 bytes from byte 5. */
    ck_assert_int_eq(tn_fill_bytes(&s, 7, c, 1, 1), TN_OK);
    ck_assert_uint_eq(c[0], b[7]);
    ck_assert_int_eq(tn_fill_bytes(&s, 5, c, 13, 1), TN_OK);
    ck_assert_mem_eq(c, b + 5, 13);
}
END_TEST

START_TEST(floats_and_doubles)
{
    enum { N = 70000 }; /* more than one 32768-value task */
    static float f[N];
    static double d[N];
    static uint32_t w[2 * N];
    size_t i;
    tn_stream s = make(8, 42, 1);
    ck_assert_int_eq(tn_fill_u32(&s, 0, w, 2 * N, 1), TN_OK);
    ck_assert_int_eq(tn_fill_float(&s, 3, f, N, 2), TN_OK);
    ck_assert_int_eq(tn_fill_double(&s, 1, d, N - 1, 2), TN_OK);
    for (i = 0; i < N; i++) {
        /* (w >> 8) / 2^24, computed here in double: exact either way. */
        double want = (double)(w[3 + i] >> 8) / 16777216.0;
        ck_assert((double)f[i] == want);
        ck_assert(f[i] >= 0.0f && f[i] < 1.0f);
    }
    for (i = 0; i + 1 < N; i++) {
        uint64_t v = ((uint64_t)w[2 * (i + 1) + 1] << 32) | w[2 * (i + 1)];
        double want = (double)(v >> 11) / 9007199254740992.0;
        ck_assert(d[i] == want);
        ck_assert(d[i] >= 0.0 && d[i] < 1.0);
    }
    ck_assert(tn_u32_to_float(0xFFFFFFFFu) < 1.0f);
    ck_assert(tn_u32_to_float(0xFFFFFFFFu) == 1.0f - 0x1p-24f);
    ck_assert(tn_u32_to_float(0) == 0.0f);
    ck_assert(tn_u64_to_double(UINT64_MAX) == 1.0 - 0x1p-53);
}
END_TEST

/* Every variant this CPU runs gives the scalar reference's words, bytes, floats and doubles:
 * short and long fills, odd offsets and outputs, low-word wraps, the 2^64 end, every rounds
 * count class, the streaming-store path. */
typedef struct vcase {
    unsigned rounds;
    uint64_t counter, offset;
    size_t n;
    size_t misalign; /* bytes the output is shifted by */
} vcase;

static const vcase vcases[] = {
    {8, 0, 0, 0, 0},
    {1, 0, 0, 1, 0},
    {2, 7, 3, 31, 4},
    {4, 0, 1, 33, 0},
    {8, 0xFFFFFFF0u, 0, 4099, 4},
    {8, 0xFFFFFFFFu - 40, 5, 200003, 0},
    {16, 3, 64, 65537, 8},
    {32, 0x123456789ull, 1, 1000, 12},
    {64, 1, 0, 777, 0},
    {3, UINT64_MAX - 100, 0, 150, 0},
    {8, 0x7FFFFFFFFFFFull, 2, (1u << 24) + 129, 0}, /* streaming stores */
    {5, 11, 9, (1u << 24) + 7, 4},                   /* streaming stores, unaligned output */
};

static void fill_all(const vcase *c, unsigned char *buf, size_t bytes, int what)
{
    tn_stream s = make(c->rounds, c->counter, c->rounds & 1);
    unsigned char *o = buf + c->misalign;
    memset(buf, 0xA5, bytes);
    switch (what) {
    case 0: ck_assert_int_eq(tn_fill_u32(&s, c->offset, (uint32_t *)(void *)o, c->n, 0), TN_OK); break;
    case 1: ck_assert_int_eq(tn_fill_bytes(&s, c->offset * 4 + 1, o + 1, c->n * 4 - 1, 2), TN_OK); break;
    case 2: ck_assert_int_eq(tn_fill_float(&s, c->offset, (float *)(void *)o, c->n, 2), TN_OK); break;
    default:
        if ((c->misalign & 7) != 0)
            o = buf; /* doubles stay 8-byte aligned */
        ck_assert_int_eq(tn_fill_double(&s, c->offset, (double *)(void *)o, c->n / 2, 0), TN_OK);
        break;
    }
}

START_TEST(variants_equal_scalar)
{
    const vcase *c = &vcases[_i];
    const char *run[8], *notrun[8];
    int nnot, n = tn_test_variants(run, notrun, &nnot), v, what;
    size_t bytes = c->n * 4 + 16;
    unsigned char *ref = malloc(bytes), *got = malloc(bytes);
    ck_assert_ptr_nonnull(ref);
    ck_assert_ptr_nonnull(got);
    ck_assert_str_eq(run[0], "scalar");
    for (what = 0; what < 4; what++) {
        if (what > 0 && (c->n == 0 || c->n > 300000))
            break; /* the large cases are about the word kernel's streaming stores */
        ck_assert_int_eq(tn_isa_select("scalar"), TN_OK);
        fill_all(c, ref, bytes, what);
        for (v = 1; v < n; v++) {
            ck_assert_int_eq(tn_isa_select(run[v]), TN_OK);
            ck_assert_str_eq(tn_isa_name(), run[v]);
            fill_all(c, got, bytes, what);
            ck_assert_msg(memcmp(ref, got, bytes) == 0, "variant %s differs from scalar (case %d, %s)",
                          run[v], _i, what == 0 ? "u32" : what == 1 ? "bytes" : what == 2 ? "float" : "double");
        }
    }
    for (v = 0; v < nnot; v++)
        ck_assert_int_eq(tn_isa_select(notrun[v]), TN_ERR_UNSUPPORTED);
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    free(ref);
    free(got);
}
END_TEST

/* The build's variants are what the build says, and a vector build compares more than scalar. */
START_TEST(variants_reported)
{
    const char *run[8], *notrun[8];
    int nnot, n = tn_test_variants(run, notrun, &nnot);
    ck_assert_int_ge(n, 1);
    ck_assert_int_eq(tn_isa_available("scalar"), 1);
    ck_assert_int_eq(tn_isa_available("sse9"), -1);
    ck_assert_int_eq(tn_isa_select("sse9"), TN_ERR_INVALID_ARGUMENT);
    if (tn_isa_variant(1) || tn_isa_variant(4))
        ck_assert_int_ge(n, 2);
    tn_test_report_variants("stream");
}
END_TEST

START_TEST(bad_arguments)
{
    uint32_t w[4] = {9, 9, 9, 9};
    tn_stream s = make(0, 0, 0);
    ck_assert_int_eq(tn_fill_u32(&s, 0, w, 4, 1), TN_ERR_ROUNDS);
    s.rounds = 65;
    ck_assert_int_eq(tn_fill_bytes(&s, 0, w, 4, 1), TN_ERR_ROUNDS);
    ck_assert_int_eq(tn_fill_float(&s, 0, (float *)(void *)w, 4, 1), TN_ERR_ROUNDS);
    ck_assert_uint_eq(w[0], 9);
    s.rounds = 8;
    ck_assert_uint_eq(tn_stream_word(NULL, 3), 0); /* no status to give: 0, no crash */
    ck_assert_int_eq(tn_fill_u32(NULL, 0, w, 4, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_u32(&s, 0, NULL, 4, 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_fill_u32(&s, 0, NULL, 0, 1), TN_OK); /* nothing to do */
    ck_assert_int_eq(tn_fill_double(&s, 0, NULL, 3, 1), TN_ERR_INVALID_ARGUMENT);
    /* Ranges ending exactly at 2^64 are fine; one item further is not. */
    ck_assert_int_eq(tn_fill_u32(&s, UINT64_MAX - 3, w, 4, 1), TN_OK);
    ck_assert_uint_eq(w[3], tn_stream_word(&s, UINT64_MAX));
    ck_assert_int_eq(tn_fill_u32(&s, UINT64_MAX - 2, w, 4, 1), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_fill_bytes(&s, UINT64_MAX, w, 1, 1), TN_OK);
    ck_assert_int_eq(tn_fill_bytes(&s, UINT64_MAX - 1, w, 3, 1), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_fill_double(&s, UINT64_MAX - 1, (double *)(void *)w, 2, 1), TN_OK);
    ck_assert_int_eq(tn_fill_float(&s, UINT64_MAX, (float *)(void *)w, 2, 1), TN_ERR_OVERFLOW);
    /* Counts of more bytes than memory holds: no buffer is that large (SIZE_MAX words once
     * wrapped the task count and returned TN_OK with nothing written). */
    w[0] = 9;
    ck_assert_int_eq(tn_fill_u32(&s, 0, w, SIZE_MAX, 1), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_fill_u32(&s, 0, w, SIZE_MAX / 4 + 1, 0), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_fill_float(&s, 0, (float *)(void *)w, SIZE_MAX / 4 + 1, 1),
                     TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_fill_double(&s, 0, (double *)(void *)w, SIZE_MAX / 8 + 1, 1),
                     TN_ERR_OVERFLOW);
    ck_assert_uint_eq(w[0], 9);
}
END_TEST

START_TEST(rounds_change_the_stream)
{
    uint32_t a[64], b[64];
    tn_stream s = make(7, 0, 0);
    ck_assert_int_eq(tn_fill_u32(&s, 0, a, 64, 1), TN_OK);
    s.rounds = 8;
    ck_assert_int_eq(tn_fill_u32(&s, 0, b, 64, 1), TN_OK);
    ck_assert(memcmp(a, b, sizeof a) != 0);
    s.key = tn_device_key(0, 1);
    ck_assert_int_eq(tn_fill_u32(&s, 0, a, 64, 1), TN_OK);
    ck_assert(memcmp(a, b, sizeof a) != 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("stream");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, frozen_words);
    tcase_add_loop_test(tc, fill_matches_words, 0, 2);
    tcase_add_test(tc, large_fill);
    tcase_add_test(tc, any_alignment);
    tcase_add_test(tc, counter_wraps);
    tcase_add_test(tc, threads_do_not_matter);
    tcase_add_test(tc, splits_do_not_matter);
    tcase_add_test(tc, bytes_are_little_endian_words);
    tcase_add_test(tc, floats_and_doubles);
    tcase_add_test(tc, bad_arguments);
    tcase_add_loop_test(tc, variants_equal_scalar, 0, (int)(sizeof vcases / sizeof vcases[0]));
    tcase_add_test(tc, variants_reported);
    tcase_add_test(tc, rounds_change_the_stream);
    suite_add_tcase(s, tc);
    return tn_test_run(s);
}
