/* test_io.c - image and data writers: every format is written from a known float image and read
 * back by an independent reader (libpng's reading API, OpenEXR core's decoder, byte parsing for
 * PGM, NPY and RAW); failures must leave no file behind and never replace a device node. */
#define _POSIX_C_SOURCE 200809L
#include "tn_test.h"

#include "teanoise.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__GNUC__) /* OpenEXR's headers use C11 anonymous unions */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#endif
#include <openexr.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#define W 37u
#define H 23u

/* Known answers: float bits -> 8-bit and 16-bit quantisation, computed exactly on rationals by
 * this Python (floor(v*m + 1/2); NaN and v <= 0 give 0, v >= 1 gives m). The pairs after the NaNs
 * are the floats just below and just above (k + 1/2) / m:
 *   def q(v, m): return 0 if isnan(v) or v <= 0 else m if v >= 1 else
 *                       floor(Fraction(v) * m + Fraction(1, 2))              */
static const struct {
    uint32_t bits;
    unsigned q8, q16;
} kat[] = {
    {0x3F000000u, 128u, 32768u}, /* 0.5: exactly half a step at both depths, rounds up */
    {0x3F800000u, 255u, 65535u}, /* 1.0 */
    {0x40000000u, 255u, 65535u}, /* 2.0 */
    {0xBF800000u, 0u, 0u},       /* -1.0 */
    {0x3E800000u, 64u, 16384u},  /* 0.25 */
    {0x3F400000u, 191u, 49151u}, /* 0.75 */
    {0x3DCCCCCDu, 26u, 6554u},   /* 0.1 */
    {0x3EAAAAABu, 85u, 21845u},  /* 1/3 */
    {0x80000000u, 0u, 0u},       /* -0.0 */
    {0x7F800000u, 255u, 65535u}, /* +inf */
    {0xFF800000u, 0u, 0u},       /* -inf */
    {0x000116C2u, 0u, 0u},       /* 1e-40, subnormal */
    {0x3F7FFFFFu, 255u, 65535u}, /* largest float below 1 */
    {0x7FC00000u, 0u, 0u},       /* NaN */
    {0xFFC00001u, 0u, 0u},       /* negative NaN with a payload */
    {0x3B008080u, 0u, 128u},     /* just below 0.5/255 */
    {0x3B008081u, 1u, 129u},     /* just above 0.5/255 */
    {0x3EFFFFFFu, 127u, 32767u}, /* just below 127.5/255 = 0.5 */
    {0x3F000001u, 128u, 32768u}, /* just above 0.5 */
    {0x3F7F7F7Fu, 254u, 65406u}, /* just below 254.5/255 */
    {0x3F7F7F80u, 255u, 65407u}, /* just above 254.5/255 */
    {0x37000080u, 0u, 0u},       /* just below 0.5/65535 */
    {0x37000081u, 0u, 1u},       /* just above 0.5/65535 */
    {0x3C7A20FAu, 4u, 1000u},    /* just below 1000.5/65535 */
    {0x3C7A20FBu, 4u, 1001u},    /* just above 1000.5/65535 */
    {0x3F7FFF7Fu, 255u, 65534u}, /* just below 65534.5/65535 */
    {0x3F7FFF80u, 255u, 65535u}, /* just above 65534.5/65535 */
};
#define NKAT (sizeof kat / sizeof kat[0])
#define KAT_STRIDE 31u /* sample index of known answer i: spread over rows and channels */

/* Reference quantisation in exact integer arithmetic (independent of the library's double
 * formula): v = M * 2^-s with integer M < 2^24, so floor(v*m + 1/2) = (M*m + 2^(s-1)) >> s. */
static unsigned ref_quant(float v, unsigned m)
{
    int e, s;
    uint64_t mant;
    if (v != v || v <= 0.0f)
        return 0;
    if (v >= 1.0f)
        return m;
    mant = (uint64_t)ldexpf(frexpf(v, &e), 24); /* v = mant * 2^(e - 24), exact */
    s = 24 - e;
    if (s >= 42) /* mant * m < 2^40 < 2^(s-1): below half a step */
        return 0;
    return (unsigned)((mant * m + ((uint64_t)1 << (s - 1))) >> s);
}

/* A W x H image: a ramp over [-0.25, 1.25] with the known answers planted in it. */
static float *make_data(unsigned channels)
{
    size_t n = (size_t)W * H * channels, i;
    float *v = malloc(n * sizeof *v);
    ck_assert_ptr_nonnull(v);
    for (i = 0; i < n; ++i)
        v[i] = -0.25f + 1.5f * (float)((i * 7919u) % 1000u) / 999.0f;
    for (i = 0; i < NKAT; ++i)
        v[i * KAT_STRIDE] = tn_test_float(kat[i].bits);
    return v;
}

static tn_image image_of(const float *data, unsigned channels)
{
    tn_image img;
    img.width = W;
    img.height = H;
    img.channels = channels;
    img.data = data;
    return img;
}

static char *join(const char *dir, const char *name)
{
    char *p = malloc(strlen(dir) + strlen(name) + 2);
    ck_assert_ptr_nonnull(p);
    sprintf(p, "%s/%s", dir, name);
    return p;
}


static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void check_kat_table(void)
{
    size_t i;
    for (i = 0; i < NKAT; ++i) {
        ck_assert_uint_eq(ref_quant(tn_test_float(kat[i].bits), 255), kat[i].q8);
        ck_assert_uint_eq(ref_quant(tn_test_float(kat[i].bits), 65535), kat[i].q16);
    }
}

/* ---- PNG, read back through libpng ------------------------------------------------------- */

typedef struct png_back {
    uint32_t w, h;
    int depth, ctype, interlace;
    size_t rowbytes;
    unsigned char *px;
} png_back;

static void png_rd_err(png_structp png, png_const_charp msg)
{
    (void)msg;
    png_longjmp(png, 1);
}

static void png_rd_warn(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

static void png_rd_body(png_structp png, png_infop info, FILE *f, png_back *r)
{
    uint32_t y;
    png_init_io(png, f);
    png_read_info(png, info);
    r->w = png_get_image_width(png, info);
    r->h = png_get_image_height(png, info);
    r->depth = png_get_bit_depth(png, info);
    r->ctype = png_get_color_type(png, info);
    r->interlace = png_get_interlace_type(png, info);
    r->rowbytes = png_get_rowbytes(png, info);
    r->px = malloc(r->rowbytes * r->h);
    if (!r->px)
        png_error(png, "out of memory");
    for (y = 0; y < r->h; ++y)
        png_read_row(png, r->px + y * r->rowbytes, NULL);
    png_read_end(png, NULL); /* reads to IEND, checking every CRC on the way */
}

static int png_read_back(const char *path, png_back *r)
{
    FILE *f = fopen(path, "rb");
    png_structp png;
    png_infop info = NULL;
    volatile int ok = 0;
    memset(r, 0, sizeof *r);
    if (!f)
        return 0;
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, png_rd_err, png_rd_warn);
    if (png)
        info = png_create_info_struct(png);
    if (png && info && setjmp(png_jmpbuf(png)) == 0) {
        png_rd_body(png, info, f, r);
        ok = 1;
    }
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    return ok;
}

static void check_png(unsigned channels, unsigned bits)
{
    char *dir = tn_test_tmpdir(), *path;
    float *data = make_data(channels);
    tn_image img = image_of(data, channels);
    png_back r;
    size_t i, n = (size_t)W * H * channels;
    unsigned m = bits == 16 ? 65535u : 255u;
    ck_assert_ptr_nonnull(dir);
    path = join(dir, "img.png");
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PNG, &img, bits), TN_OK);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    ck_assert_msg(png_read_back(path, &r), "libpng could not read %s", path);
    ck_assert_uint_eq(r.w, W);
    ck_assert_uint_eq(r.h, H);
    ck_assert_int_eq(r.depth, (int)bits);
    ck_assert_int_eq(r.ctype, channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY);
    ck_assert_int_eq(r.interlace, PNG_INTERLACE_NONE);
    ck_assert_uint_eq(r.rowbytes, (size_t)W * channels * (bits / 8));
    for (i = 0; i < n; ++i) {
        const unsigned char *p = r.px + i * (bits / 8); /* rows are packed: rowbytes checked */
        unsigned got = bits == 16 ? (unsigned)p[0] << 8 | p[1] : p[0];
        ck_assert_msg(got == ref_quant(data[i], m), "sample %zu (%a): got %u, want %u", i,
                      (double)data[i], got, ref_quant(data[i], m));
    }
    for (i = 0; i < NKAT; ++i) {
        const unsigned char *p = r.px + i * KAT_STRIDE * (bits / 8);
        unsigned got = bits == 16 ? (unsigned)p[0] << 8 | p[1] : p[0];
        ck_assert_uint_eq(got, bits == 16 ? kat[i].q16 : kat[i].q8);
    }
    free(r.px);
    free(path);
    free(data);
    tn_test_rmdir(dir);
}

START_TEST(test_kat_table)
{
    check_kat_table();
}
END_TEST

START_TEST(test_png_grey8)
{
    check_png(1, 8);
}
END_TEST

START_TEST(test_png_grey16)
{
    check_png(1, 16);
}
END_TEST

START_TEST(test_png_rgb8)
{
    check_png(3, 8);
}
END_TEST

/* ---- EXR, read back through OpenEXR core ------------------------------------------------- */

static void exr_quiet(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    (void)ctxt;
    (void)code;
    (void)msg;
}

static size_t exr_slot(const char *name, unsigned channels)
{
    if (channels == 1)
        return 0;
    return strcmp(name, "R") == 0 ? 0 : strcmp(name, "G") == 0 ? 1 : 2;
}

static void check_exr(unsigned channels)
{
    static const char *const sorted_rgb[3] = {"B", "G", "R"}; /* EXR stores names sorted */
    char *dir = tn_test_tmpdir(), *path;
    float *data = make_data(channels), *got;
    tn_image img = image_of(data, channels);
    size_t i, n = (size_t)W * H * channels;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx;
    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    const exr_attr_chlist_t *chl;
    exr_attr_box2i_t dw;
    exr_compression_t comp;
    exr_storage_t storage;
    int count, started = 0;
    int32_t lines, y;
    ck_assert_ptr_nonnull(dir);
    path = join(dir, "img.exr");
    got = calloc(n, sizeof *got);
    ck_assert_ptr_nonnull(got);
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_EXR, &img, 0), TN_OK);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);

    init.error_handler_fn = exr_quiet;
    ck_assert_int_eq(exr_start_read(&ctx, path, &init), EXR_ERR_SUCCESS);
    ck_assert_int_eq(exr_get_count(ctx, &count), EXR_ERR_SUCCESS);
    ck_assert_int_eq(count, 1);
    ck_assert_int_eq(exr_get_storage(ctx, 0, &storage), EXR_ERR_SUCCESS);
    ck_assert_int_eq(storage, EXR_STORAGE_SCANLINE);
    ck_assert_int_eq(exr_get_compression(ctx, 0, &comp), EXR_ERR_SUCCESS);
    ck_assert_int_eq(comp, EXR_COMPRESSION_ZIP);
    ck_assert_int_eq(exr_get_data_window(ctx, 0, &dw), EXR_ERR_SUCCESS);
    ck_assert_int_eq(dw.min.x, 0);
    ck_assert_int_eq(dw.min.y, 0);
    ck_assert_int_eq(dw.max.x, (int)W - 1);
    ck_assert_int_eq(dw.max.y, (int)H - 1);
    ck_assert_int_eq(exr_get_channels(ctx, 0, &chl), EXR_ERR_SUCCESS);
    ck_assert_int_eq(chl->num_channels, (int)channels);
    for (i = 0; i < channels; ++i) {
        ck_assert_str_eq(chl->entries[i].name.str, channels == 1 ? "Y" : sorted_rgb[i]);
        ck_assert_int_eq(chl->entries[i].pixel_type, EXR_PIXEL_FLOAT);
        ck_assert_int_eq(chl->entries[i].x_sampling, 1);
        ck_assert_int_eq(chl->entries[i].y_sampling, 1);
    }
    ck_assert_int_eq(exr_get_scanlines_per_chunk(ctx, 0, &lines), EXR_ERR_SUCCESS);
    ck_assert_int_eq(lines, 16); /* ZIP packs 16 lines per chunk */
    for (y = 0; y < (int32_t)H; y += lines) {
        exr_chunk_info_t ci;
        int k;
        ck_assert_int_eq(exr_read_scanline_chunk_info(ctx, 0, y, &ci), EXR_ERR_SUCCESS);
        ck_assert_int_eq(ci.start_y, y);
        if (!started)
            ck_assert_int_eq(exr_decoding_initialize(ctx, 0, &ci, &dec), EXR_ERR_SUCCESS);
        else
            ck_assert_int_eq(exr_decoding_update(ctx, 0, &ci, &dec), EXR_ERR_SUCCESS);
        for (k = 0; k < dec.channel_count; ++k) {
            exr_coding_channel_info_t *ch = &dec.channels[k];
            size_t first = (size_t)ci.start_y * W * channels + exr_slot(ch->channel_name, channels);
            ch->user_bytes_per_element = 4;
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_pixel_stride = (int32_t)(channels * sizeof(float));
            ch->user_line_stride = (int32_t)(W * channels * sizeof(float));
            ch->decode_to_ptr = (uint8_t *)(got + first);
        }
        if (!started) {
            ck_assert_int_eq(exr_decoding_choose_default_routines(ctx, 0, &dec), EXR_ERR_SUCCESS);
            started = 1;
        }
        ck_assert_int_eq(exr_decoding_run(ctx, 0, &dec), EXR_ERR_SUCCESS);
    }
    ck_assert_int_eq(exr_decoding_destroy(ctx, &dec), EXR_ERR_SUCCESS);
    ck_assert_int_eq(exr_finish(&ctx), EXR_ERR_SUCCESS);
    for (i = 0; i < n; ++i) /* bit for bit, NaN payloads and -0 included */
        ck_assert_msg(tn_test_bits(got[i]) == tn_test_bits(data[i]),
                      "sample %zu: got %08x, want %08x", i, (unsigned)tn_test_bits(got[i]),
                      (unsigned)tn_test_bits(data[i]));
    free(got);
    free(path);
    free(data);
    tn_test_rmdir(dir);
}

START_TEST(test_exr_grey)
{
    check_exr(1);
}
END_TEST

START_TEST(test_exr_rgb)
{
    check_exr(3);
}
END_TEST

/* ---- PGM, NPY, RAW, parsed byte by byte -------------------------------------------------- */

static void check_pgm(unsigned bits)
{
    char *dir = tn_test_tmpdir(), *path;
    float *data = make_data(1);
    tn_image img = image_of(data, 1);
    const char *want_head = bits == 16 ? "P5\n37 23\n65535\n" : "P5\n37 23\n255\n";
    size_t hl = strlen(want_head), len, i, n = (size_t)W * H;
    unsigned char *buf;
    ck_assert_ptr_nonnull(dir);
    path = join(dir, "img.pgm");
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PGM, &img, bits), TN_OK);
    buf = tn_test_slurp(path, &len);
    ck_assert_uint_eq(len, hl + n * (bits / 8));
    ck_assert(memcmp(buf, want_head, hl) == 0);
    for (i = 0; i < n; ++i) {
        const unsigned char *p = buf + hl + i * (bits / 8);
        unsigned got = bits == 16 ? (unsigned)p[0] << 8 | p[1] : p[0]; /* big-endian */
        ck_assert_uint_eq(got, ref_quant(data[i], bits == 16 ? 65535u : 255u));
    }
    for (i = 0; i < NKAT; ++i) {
        const unsigned char *p = buf + hl + i * KAT_STRIDE * (bits / 8);
        unsigned got = bits == 16 ? (unsigned)p[0] << 8 | p[1] : p[0];
        ck_assert_uint_eq(got, bits == 16 ? kat[i].q16 : kat[i].q8);
    }
    free(buf);
    free(path);
    free(data);
    tn_test_rmdir(dir);
}

START_TEST(test_pgm8)
{
    check_pgm(8);
}
END_TEST

START_TEST(test_pgm16)
{
    check_pgm(16);
}
END_TEST

static void check_floats_le(const unsigned char *p, const float *data, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i)
        ck_assert_msg(le32(p + 4 * i) == tn_test_bits(data[i]), "sample %zu differs", i);
}

static void check_npy(unsigned channels)
{
    char *dir = tn_test_tmpdir(), *path;
    float *data = make_data(channels);
    tn_image img = image_of(data, channels);
    const char *want = channels == 3
                           ? "{'descr': '<f4', 'fortran_order': False, 'shape': (23, 37, 3), }"
                           : "{'descr': '<f4', 'fortran_order': False, 'shape': (23, 37), }";
    size_t len, hlen, i, dl = strlen(want), n = (size_t)W * H * channels;
    unsigned char *buf;
    ck_assert_ptr_nonnull(dir);
    path = join(dir, "img.npy");
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_NPY, &img, 0), TN_OK);
    buf = tn_test_slurp(path, &len);
    ck_assert_uint_ge(len, 10);
    ck_assert(memcmp(buf, "\x93NUMPY", 6) == 0);
    ck_assert_uint_eq(buf[6], 1); /* version 1.0 */
    ck_assert_uint_eq(buf[7], 0);
    hlen = (size_t)buf[8] | (size_t)buf[9] << 8;
    ck_assert_uint_eq((10 + hlen) % 64, 0);
    ck_assert_uint_eq(len, 10 + hlen + n * 4);
    ck_assert_uint_ge(hlen, dl + 1);
    ck_assert(memcmp(buf + 10, want, dl) == 0);
    for (i = 10 + dl; i < 10 + hlen - 1; ++i)
        ck_assert_uint_eq(buf[i], ' ');
    ck_assert_uint_eq(buf[10 + hlen - 1], '\n');
    ck_assert_uint_lt(hlen - dl - 1, 64); /* minimal padding */
    check_floats_le(buf + 10 + hlen, data, n);
    free(buf);
    free(path);
    free(data);
    tn_test_rmdir(dir);
}

START_TEST(test_npy_grey)
{
    check_npy(1);
}
END_TEST

START_TEST(test_npy_rgb)
{
    check_npy(3);
}
END_TEST

/* tn_npy_header's framing of 1- to 3-D shapes, up to the extremes (the largest sizes and descr
 * take the 192-byte header), and its refusals. */
START_TEST(test_npy_header)
{
    static const struct {
        const char *descr;
        unsigned ndims;
        uint64_t shape[3];
        const char *dict;
        size_t len;
    } cases[] = {
        {"<i8", 1, {7}, "{'descr': '<i8', 'fortran_order': False, 'shape': (7,), }", 128},
        {"<f8", 2, {0, 5}, "{'descr': '<f8', 'fortran_order': False, 'shape': (0, 5), }", 128},
        {"0123456789abcdef", 3, {UINT64_MAX, 1, UINT64_MAX},
         "{'descr': '0123456789abcdef', 'fortran_order': False, 'shape': (18446744073709551615, "
         "1, 18446744073709551615), }",
         128},
        {"0123456789abcdef", 3, {UINT64_MAX, UINT64_MAX, UINT64_MAX},
         "{'descr': '0123456789abcdef', 'fortran_order': False, 'shape': (18446744073709551615, "
         "18446744073709551615, 18446744073709551615), }",
         192}};
    static const uint64_t one[1] = {1};
    unsigned char head[TN_NPY_HEADER_MAX];
    size_t c, i, len, dl;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        dl = strlen(cases[c].dict);
        memset(head, 0xAA, sizeof head);
        ck_assert_int_eq(tn_npy_header(cases[c].descr, cases[c].shape, cases[c].ndims, head, &len),
                         TN_OK);
        ck_assert_uint_eq(len, cases[c].len);
        ck_assert(memcmp(head, "\x93NUMPY\x01\x00", 8) == 0);
        ck_assert_uint_eq((size_t)head[8] | (size_t)head[9] << 8, len - 10);
        ck_assert(memcmp(head + 10, cases[c].dict, dl) == 0);
        for (i = 10 + dl; i < len - 1; i++)
            ck_assert_uint_eq(head[i], ' ');
        ck_assert_uint_eq(head[len - 1], '\n');
    }
    ck_assert_int_eq(tn_npy_header(NULL, one, 1, head, &len), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("<f4", NULL, 1, head, &len), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("<f4", one, 1, NULL, &len), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("<f4", one, 1, head, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("<f4", one, 0, head, &len), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("<f4", cases[3].shape, 4, head, &len),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("", one, 1, head, &len), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("0123456789abcdefg", one, 1, head, &len),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("<f4'", one, 1, head, &len), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_npy_header("<f4\\", one, 1, head, &len), TN_ERR_INVALID_ARGUMENT);
}
END_TEST

START_TEST(test_raw)
{
    unsigned channels = _i ? 3u : 1u; /* loop test over grey and RGB */
    char *dir = tn_test_tmpdir(), *path;
    float *data = make_data(channels);
    tn_image img = image_of(data, channels);
    size_t len, n = (size_t)W * H * channels;
    unsigned char *buf;
    ck_assert_ptr_nonnull(dir);
    path = join(dir, "img.raw");
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_RAW, &img, 0), TN_OK);
    buf = tn_test_slurp(path, &len);
    ck_assert_uint_eq(len, n * 4);
    check_floats_le(buf, data, n);
    free(buf);
    free(path);
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

/* ---- names, arguments ------------------------------------------------------------------- */

START_TEST(test_format_from_path)
{
    ck_assert_int_eq(tn_format_from_path("a.png"), TN_FORMAT_PNG);
    ck_assert_int_eq(tn_format_from_path("dir/A.PNG"), TN_FORMAT_PNG);
    ck_assert_int_eq(tn_format_from_path("x.Exr"), TN_FORMAT_EXR);
    ck_assert_int_eq(tn_format_from_path("/tmp/x.pgm"), TN_FORMAT_PGM);
    ck_assert_int_eq(tn_format_from_path("x.y.npy"), TN_FORMAT_NPY);
    ck_assert_int_eq(tn_format_from_path("x.RaW"), TN_FORMAT_RAW);
    ck_assert_int_eq(tn_format_from_path(".png"), TN_FORMAT_PNG);
    ck_assert_int_eq(tn_format_from_path("x.txt"), TN_FORMAT_NONE);
    ck_assert_int_eq(tn_format_from_path("x.png.bak"), TN_FORMAT_NONE);
    ck_assert_int_eq(tn_format_from_path("x.pngx"), TN_FORMAT_NONE);
    ck_assert_int_eq(tn_format_from_path("x.pn"), TN_FORMAT_NONE);
    ck_assert_int_eq(tn_format_from_path("x."), TN_FORMAT_NONE);
    ck_assert_int_eq(tn_format_from_path("png"), TN_FORMAT_NONE);
    ck_assert_int_eq(tn_format_from_path("dir.png/file"), TN_FORMAT_NONE);
    ck_assert_int_eq(tn_format_from_path(""), TN_FORMAT_NONE);
    ck_assert_int_eq(tn_format_from_path(NULL), TN_FORMAT_NONE);
}
END_TEST

START_TEST(test_bad_arguments)
{
    char *dir = tn_test_tmpdir(), *path, *txt;
    float *data = make_data(3);
    tn_image img = image_of(data, 1), bad;
    unsigned char *buf;
    size_t len;
    ck_assert_ptr_nonnull(dir);
    path = join(dir, "img.png");
    txt = join(dir, "img.txt");
    ck_assert_int_eq(tn_write_image(NULL, TN_FORMAT_PNG, &img, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_write_image("", TN_FORMAT_PNG, &img, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PNG, NULL, 8), TN_ERR_INVALID_ARGUMENT);
    bad = img;
    bad.data = NULL;
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_EXR, &bad, 8), TN_ERR_INVALID_ARGUMENT);
    bad = img;
    bad.width = 0;
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_RAW, &bad, 8), TN_ERR_INVALID_ARGUMENT);
    bad = img;
    bad.height = 0;
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_NPY, &bad, 8), TN_ERR_INVALID_ARGUMENT);
    bad = img;
    bad.channels = 2;
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_EXR, &bad, 8), TN_ERR_INVALID_ARGUMENT);
    bad.channels = 4;
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_RAW, &bad, 8), TN_ERR_INVALID_ARGUMENT);
    bad.channels = 0;
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_NPY, &bad, 8), TN_ERR_INVALID_ARGUMENT);
    /* bits: 8 or 16 for grey PNG and PGM, only 8 for RGB PNG; PGM has no RGB */
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PNG, &img, 0), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PNG, &img, 12), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PGM, &img, 32), TN_ERR_INVALID_ARGUMENT);
    bad = image_of(data, 3);
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PNG, &bad, 16), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PGM, &bad, 8), TN_ERR_INVALID_ARGUMENT);
    /* unknown formats */
    ck_assert_int_eq(tn_write_image(txt, TN_FORMAT_NONE, &img, 8), TN_ERR_FORMAT);
    ck_assert_int_eq(tn_write_image(path, (tn_format)42, &img, 8), TN_ERR_FORMAT);
    /* sizes whose byte count overflows; the data is never read */
    bad = image_of(data, 3);
    bad.width = bad.height = 0xFFFFFFFFu;
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_RAW, &bad, 8), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_PNG, &bad, 8), TN_ERR_OVERFLOW);
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_EXR, &bad, 8), TN_ERR_OVERFLOW);
    /* EXR sizes are int32 */
    bad = image_of(data, 1);
    bad.width = 0x80000000u;
    bad.height = 1;
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_EXR, &bad, 8), TN_ERR_OVERFLOW);
    /* bad arguments touch nothing */
    ck_assert_int_eq(tn_test_count_entries(dir), 0);
    /* TN_FORMAT_NONE takes the format from the extension */
    ck_assert_int_eq(tn_write_image(path, TN_FORMAT_NONE, &img, 8), TN_OK);
    buf = tn_test_slurp(path, &len);
    ck_assert_uint_ge(len, 8);
    ck_assert(memcmp(buf, "\x89PNG\r\n\x1a\n", 8) == 0);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    free(buf);
    free(txt);
    free(path);
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

/* ---- failures leave nothing behind ------------------------------------------------------- */

static const struct {
    tn_format format;
    unsigned channels, bits;
    const char *name;
} every[] = {
    {TN_FORMAT_PNG, 1, 8, "a.png"},  {TN_FORMAT_PNG, 1, 16, "b.png"},
    {TN_FORMAT_PNG, 3, 8, "c.png"},  {TN_FORMAT_EXR, 1, 0, "d.exr"},
    {TN_FORMAT_EXR, 3, 0, "e.exr"},  {TN_FORMAT_PGM, 1, 8, "f.pgm"},
    {TN_FORMAT_PGM, 1, 16, "g.pgm"}, {TN_FORMAT_NPY, 3, 0, "h.npy"},
    {TN_FORMAT_RAW, 1, 0, "i.raw"},
};
#define NEVERY (sizeof every / sizeof every[0])

static int is_char_device(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISCHR(st.st_mode);
}

/* Entries of /dev whose name starts with prefix (a temporary file would be ".full.tmp."). */
static int count_prefixed(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d)) != NULL)
        if (strncmp(e->d_name, prefix, strlen(prefix)) == 0)
            n++;
    closedir(d);
    return n;
}

START_TEST(test_dev_full)
{
    float *data = make_data(3);
    size_t i;
    if (!is_char_device("/dev/full")) {
        fprintf(stderr, "test_io: /dev/full is missing: test_dev_full skipped\n");
        free(data);
        return;
    }
    for (i = 0; i < NEVERY; ++i) {
        tn_image img = image_of(data, every[i].channels);
        ck_assert_msg(tn_write_image("/dev/full", every[i].format, &img, every[i].bits) ==
                          TN_ERR_DISK_FULL,
                      "format %d (%u channels) to /dev/full", (int)every[i].format,
                      every[i].channels);
        ck_assert_msg(is_char_device("/dev/full"), "/dev/full was replaced");
        if (is_char_device("/dev/null")) /* the same path without the error succeeds */
            ck_assert_int_eq(tn_write_image("/dev/null", every[i].format, &img, every[i].bits),
                             TN_OK);
    }
    ck_assert(is_char_device("/dev/null"));
    ck_assert_int_eq(count_prefixed("/dev", ".full"), 0);
    ck_assert_int_eq(count_prefixed("/dev", ".null"), 0);
    free(data);
}
END_TEST

START_TEST(test_missing_folder)
{
    char *dir = tn_test_tmpdir(), *file, *p;
    float *data = make_data(3);
    size_t i;
    FILE *f;
    ck_assert_ptr_nonnull(dir);
    file = join(dir, "plain");
    f = fopen(file, "w");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fclose(f), 0);
    for (i = 0; i < NEVERY; ++i) {
        tn_image img = image_of(data, every[i].channels);
        char sub[64];
        snprintf(sub, sizeof sub, "missing/%s", every[i].name);
        p = join(dir, sub);
        ck_assert_int_eq(tn_write_image(p, every[i].format, &img, every[i].bits),
                         TN_ERR_NOT_FOUND);
        free(p);
        snprintf(sub, sizeof sub, "plain/%s", every[i].name); /* a file as the folder */
        p = join(dir, sub);
        ck_assert_int_eq(tn_write_image(p, every[i].format, &img, every[i].bits),
                         TN_ERR_NOT_DIRECTORY);
        free(p);
        p = join(dir, "."); /* the target is a folder */
        ck_assert_int_eq(tn_write_image(p, every[i].format, &img, every[i].bits),
                         TN_ERR_IS_DIRECTORY);
        free(p);
        p = join(dir, "sub/"); /* a name ending in '/' names no file */
        ck_assert_int_eq(tn_write_image(p, every[i].format, &img, every[i].bits),
                         TN_ERR_IS_DIRECTORY);
        free(p);
    }
    ck_assert_int_eq(tn_test_count_entries(dir), 1); /* only "plain" */
    free(file);
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

/* Writing into a folder without write permission. Root ignores permissions, so as root the
 * writes run in a child that drops to uid/gid 65534 (nobody). */
START_TEST(test_unwritable_folder)
{
    char *dir = tn_test_tmpdir(), *ro;
    float *data = make_data(3);
    size_t i;
    int as_root = geteuid() == 0;
    ck_assert_ptr_nonnull(dir);
    ro = join(dir, "ro");
    ck_assert_int_eq(mkdir(ro, 0555), 0);
    ck_assert_int_eq(chmod(ro, 0555), 0);
    ck_assert_int_eq(chmod(dir, 0755), 0); /* nobody must reach ro */
    for (i = 0; i < NEVERY; ++i) {
        tn_image img = image_of(data, every[i].channels);
        char *p = join(ro, every[i].name);
        if (as_root) {
            int status;
            pid_t pid = fork();
            ck_assert_int_ge(pid, 0);
            if (pid == 0) {
                if (setgid(65534) != 0 || setuid(65534) != 0)
                    _exit(100);
                _exit((int)tn_write_image(p, every[i].format, &img, every[i].bits));
            }
            ck_assert_int_eq(waitpid(pid, &status, 0), pid);
            ck_assert(WIFEXITED(status));
            if (WEXITSTATUS(status) == 100) {
                fprintf(stderr, "test_io: cannot drop root: test_unwritable_folder skipped\n");
                free(p);
                break;
            }
            ck_assert_int_eq(WEXITSTATUS(status), TN_ERR_PERMISSION);
        } else {
            ck_assert_int_eq(tn_write_image(p, every[i].format, &img, every[i].bits),
                             TN_ERR_PERMISSION);
        }
        ck_assert_int_eq(tn_test_count_entries(ro), 0);
        free(p);
    }
    ck_assert_int_eq(chmod(ro, 0755), 0);
    free(ro);
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

/* A write that fails half way (file size limit: EFBIG) removes the temporary file and leaves the
 * old target untouched. */
START_TEST(test_failure_keeps_old_file)
{
    enum { N = 64 * 64 * 3 };
    char *dir = tn_test_tmpdir();
    float *data = malloc(N * sizeof *data);
    struct rlimit old, lim;
    tn_status s;
    size_t i;
    ck_assert_ptr_nonnull(dir);
    ck_assert_ptr_nonnull(data);
    uint32_t x = 2463534242u;
    for (i = 0; i < N; ++i) { /* xorshift32: incompressible, every format needs > 1000 bytes */
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        data[i] = (float)(x >> 8) / 16777216.0f;
    }
    ck_assert(signal(SIGXFSZ, SIG_IGN) != SIG_ERR);
    ck_assert_int_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
    for (i = 0; i < NEVERY; ++i) {
        tn_image img = {64, 64, every[i].channels, data};
        char *p = join(dir, every[i].name);
        unsigned char *buf;
        size_t len;
        FILE *f = fopen(p, "w");
        ck_assert_ptr_nonnull(f);
        ck_assert_int_eq(fputs("old", f) >= 0, 1);
        ck_assert_int_eq(fclose(f), 0);
        lim = old;
        lim.rlim_cur = 1000;
        ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
        s = tn_write_image(p, every[i].format, &img, every[i].bits);
        ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &old), 0);
        ck_assert_msg(s == TN_ERR_FILE_TOO_LARGE, "%s: status %d", every[i].name, (int)s);
        ck_assert_int_eq(tn_test_count_entries(dir), (int)i + 1); /* no temporary file */
        buf = tn_test_slurp(p, &len);
        ck_assert_uint_eq(len, 3);
        ck_assert(memcmp(buf, "old", 3) == 0);
        free(buf);
        free(p);
    }
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

/* Overwriting replaces the file by rename: a reader holding the old file keeps its bytes, the
 * new file is a new inode with the new content. A new file gets a plain file's mode (0666 &
 * ~umask); a replaced one keeps its own permission bits, whatever the umask now. */
START_TEST(test_overwrite)
{
    char *dir = tn_test_tmpdir(), *p;
    float *a = make_data(1), *b = make_data(1);
    tn_image ia = image_of(a, 1), ib = image_of(b, 1);
    struct stat st1, st2;
    unsigned char *old, *now, first[64];
    size_t oldlen, nowlen, i;
    int fd;
    ck_assert_ptr_nonnull(dir);
    for (i = 0; i < (size_t)W * H; ++i)
        b[i] = 1.0f - b[i];
    p = join(dir, "img.raw");
    umask(027);
    ck_assert_int_eq(tn_write_image(p, TN_FORMAT_RAW, &ia, 0), TN_OK);
    old = tn_test_slurp(p, &oldlen);
    fd = open(p, O_RDONLY);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(stat(p, &st1), 0);
    ck_assert_uint_eq(st1.st_mode & 0777, 0640);
    umask(022);
    ck_assert_int_eq(tn_write_image(p, TN_FORMAT_RAW, &ib, 0), TN_OK);
    ck_assert_int_eq(stat(p, &st2), 0);
    ck_assert(st1.st_ino != st2.st_ino);
    ck_assert_uint_eq(st2.st_mode & 0777, 0640);
    ck_assert(S_ISREG(st2.st_mode));
    now = tn_test_slurp(p, &nowlen);
    ck_assert_uint_eq(nowlen, (size_t)W * H * 4);
    check_floats_le(now, b, (size_t)W * H);
    ck_assert(memcmp(old, now, nowlen) != 0);
    ck_assert_int_eq((int)read(fd, first, sizeof first), (int)sizeof first);
    ck_assert(memcmp(first, old, sizeof first) == 0); /* the old inode is intact */
    close(fd);
    ck_assert_int_eq(chmod(p, 0604), 0); /* unusual bits survive too */
    ck_assert_int_eq(tn_write_image(p, TN_FORMAT_RAW, &ia, 0), TN_OK);
    ck_assert_int_eq(stat(p, &st2), 0);
    ck_assert_uint_eq(st2.st_mode & 0777, 0604);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    free(old);
    free(now);
    free(p);
    free(a);
    free(b);
    tn_test_rmdir(dir);
}
END_TEST

/* A name near NAME_MAX (255) still works: the temporary name shortens it. */
START_TEST(test_long_name)
{
    char *dir = tn_test_tmpdir(), *p, name[256];
    float *data = make_data(1);
    tn_image img = image_of(data, 1);
    ck_assert_ptr_nonnull(dir);
    memset(name, 'n', 250);
    strcpy(name + 250, ".pgm");
    p = join(dir, name);
    ck_assert_int_eq(tn_write_image(p, TN_FORMAT_NONE, &img, 8), TN_OK);
    ck_assert_int_eq(access(p, F_OK), 0);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    free(p);
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

/* A FIFO is written in place; one without a reader fails at once instead of hanging. */
START_TEST(test_fifo)
{
    char *dir = tn_test_tmpdir(), *p;
    float *data = make_data(1);
    tn_image img = image_of(data, 1);
    unsigned char buf[W * H * 4 + 16];
    struct stat st;
    size_t got = 0;
    ssize_t k;
    int fd;
    ck_assert_ptr_nonnull(dir);
    p = join(dir, "pipe.raw");
    ck_assert_int_eq(mkfifo(p, 0600), 0);
    ck_assert_int_eq(tn_write_image(p, TN_FORMAT_RAW, &img, 0), TN_ERR_NO_READER);
    fd = open(p, O_RDONLY | O_NONBLOCK); /* the whole file fits the pipe buffer */
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(tn_write_image(p, TN_FORMAT_RAW, &img, 0), TN_OK);
    while ((k = read(fd, buf + got, sizeof buf - got)) > 0)
        got += (size_t)k;
    close(fd);
    ck_assert_uint_eq(got, (size_t)W * H * 4);
    check_floats_le(buf, data, (size_t)W * H);
    ck_assert_int_eq(stat(p, &st), 0);
    ck_assert(S_ISFIFO(st.st_mode));
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    free(p);
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

/* The public output API: sticky errors, abort removes the file, NULL handling. */
START_TEST(test_output_api)
{
    char *dir = tn_test_tmpdir(), *p;
    tn_output *o = NULL;
    const char *tmp;
    ck_assert_ptr_nonnull(dir);
    p = join(dir, "x.bin");
    ck_assert_int_eq(tn_output_open(&o, p), TN_OK);
    ck_assert_int_eq(tn_output_write(o, "hello", 5), TN_OK);
    tmp = tn_output_temp_path(o);
    ck_assert_ptr_nonnull(tmp);
    ck_assert_int_eq(strncmp(tmp, dir, strlen(dir)), 0); /* beside the target */
    ck_assert_ptr_nonnull(strstr(tmp, "/.x.bin.tmp."));
    ck_assert_int_eq(access(tmp, F_OK), 0);
    ck_assert_int_eq(tn_test_count_entries(dir), 1); /* the temporary file */
    ck_assert_int_eq(access(p, F_OK), -1);           /* nothing at the target yet */
    tn_output_abort(o);
    tn_output_abort(NULL); /* accepted */
    ck_assert_int_eq(tn_test_count_entries(dir), 0);
    ck_assert_int_eq(tn_output_open(&o, p), TN_OK);
    ck_assert_int_eq(tn_output_write(o, "hello", 5), TN_OK);
    ck_assert_int_eq(tn_output_commit(o), TN_OK);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    ck_assert_int_eq(access(p, F_OK), 0);
    o = (tn_output *)1;
    ck_assert_int_eq(tn_output_open(&o, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_null(o);
    ck_assert_int_eq(tn_output_open(&o, ""), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_output_open(NULL, p), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_output_commit(NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_output_write(NULL, "x", 1), TN_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_null(tn_output_temp_path(NULL));
    if (is_char_device("/dev/full")) {
        static char big[1 << 16];
        ck_assert_int_eq(tn_output_open(&o, "/dev/full"), TN_OK);
        ck_assert_ptr_null(tn_output_temp_path(o)); /* in place */
        ck_assert_int_eq(tn_output_write(o, big, sizeof big), TN_ERR_DISK_FULL);
        ck_assert_int_eq(tn_output_write(o, "x", 1), TN_ERR_DISK_FULL); /* sticky */
        ck_assert_int_eq(tn_output_commit(o), TN_ERR_DISK_FULL);
        ck_assert_int_eq(tn_output_open(&o, "/dev/full"), TN_OK);
        ck_assert_int_eq(tn_output_write(o, "x", 1), TN_OK); /* buffered */
        ck_assert_int_eq(tn_output_commit(o), TN_ERR_DISK_FULL);
        ck_assert(is_char_device("/dev/full"));
    }
    free(p);
    tn_test_rmdir(dir);
}
END_TEST

/* Images into an open output; the format from the path it was opened with; a failed encode
 * makes the commit fail and leaves nothing. */
START_TEST(test_output_image)
{
    char *dir = tn_test_tmpdir(), *p;
    float *data = make_data(1);
    tn_image img = image_of(data, 1), bad = img;
    tn_output *o;
    unsigned char *buf;
    size_t len;
    ck_assert_ptr_nonnull(dir);
    p = join(dir, "a.pgm");
    ck_assert_int_eq(tn_output_open(&o, p), TN_OK);
    ck_assert_int_eq(tn_output_write_image(o, TN_FORMAT_NONE, &img, 8, NULL), TN_OK);
    ck_assert_int_eq(tn_output_commit(o), TN_OK);
    buf = tn_test_slurp(p, &len);
    ck_assert_uint_eq(len, strlen("P5\n37 23\n255\n") + (size_t)W * H);
    ck_assert(memcmp(buf, "P5\n", 3) == 0);
    free(buf);
    /* bad arguments fail the output: the old file stays */
    ck_assert_int_eq(tn_output_open(&o, p), TN_OK);
    bad.channels = 2;
    ck_assert_int_eq(tn_output_write_image(o, TN_FORMAT_PGM, &bad, 8, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_output_commit(o), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    buf = tn_test_slurp(p, &len);
    ck_assert_uint_eq(len, strlen("P5\n37 23\n255\n") + (size_t)W * H);
    free(buf);
    /* a descriptor has no extension to take the format from */
    ck_assert_int_eq(tn_output_open_fd(&o, STDERR_FILENO), TN_OK);
    ck_assert_int_eq(tn_output_write_image(o, TN_FORMAT_NONE, &img, 8, NULL), TN_ERR_FORMAT);
    tn_output_abort(o);
    ck_assert_int_eq(tn_output_write_image(NULL, TN_FORMAT_PGM, &img, 8, NULL),
                     TN_ERR_INVALID_ARGUMENT);
    free(p);
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

static char *read_text(const char *path)
{
    size_t len;
    unsigned char *b = tn_test_slurp(path, &len);
    char *s = malloc(len + 1);
    ck_assert_ptr_nonnull(s);
    memcpy(s, b, len);
    s[len] = '\0';
    free(b);
    return s;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    ck_assert(fputs(text, f) >= 0);
    ck_assert_int_eq(fclose(f), 0);
}

static void put(const char *path, const char *text, tn_status want)
{
    tn_output *o;
    tn_status s = tn_output_open(&o, path);
    if (s == TN_OK) {
        s = tn_output_write(o, text, strlen(text));
        if (s == TN_OK)
            s = tn_output_commit(o);
        else
            tn_output_abort(o);
    }
    ck_assert_msg(s == want, "%s: status %d (%s), want %d", path, (int)s, tn_strerror(s),
                  (int)want);
}

static void assert_link(const char *path, const char *target)
{
    char buf[4096];
    struct stat st;
    ssize_t n;
    ck_assert_int_eq(lstat(path, &st), 0);
    ck_assert_msg(S_ISLNK(st.st_mode), "%s is no longer a link", path);
    n = readlink(path, buf, sizeof buf - 1);
    ck_assert_int_ge(n, 0);
    buf[n] = '\0';
    ck_assert_str_eq(buf, target);
}

/* A link is written through: the file it leads to is replaced (keeping its mode), the link
 * stays; the temporary file goes beside the resolved file, not beside the link. */
START_TEST(test_symlink)
{
    char *dir = tn_test_tmpdir(), *real, *link, *link2, *sub, *sublink, *real2, *loop_a,
        *loop_b, *dirlink, *txt;
    struct stat st;
    tn_output *o;
    ck_assert_ptr_nonnull(dir);
    real = join(dir, "real.bin");
    link = join(dir, "link.bin");
    link2 = join(dir, "link2.bin");
    sub = join(dir, "sub");
    sublink = join(dir, "sub/rel.bin");
    real2 = join(dir, "real2.bin");
    loop_a = join(dir, "a");
    loop_b = join(dir, "b");
    dirlink = join(dir, "dirlink");
    write_text(real, "old");
    ck_assert_int_eq(chmod(real, 0640), 0);
    ck_assert_int_eq(symlink("real.bin", link), 0);
    ck_assert_int_eq(symlink(link, link2), 0); /* absolute, to a link */
    ck_assert_int_eq(mkdir(sub, 0755), 0);
    ck_assert_int_eq(symlink("../real2.bin", sublink), 0); /* dangling, relative */

    put(link, "new", TN_OK);
    assert_link(link, "real.bin");
    txt = read_text(real);
    ck_assert_str_eq(txt, "new");
    free(txt);
    ck_assert_int_eq(stat(real, &st), 0);
    ck_assert_uint_eq(st.st_mode & 0777, 0640);

    put(link2, "newer", TN_OK); /* two links deep */
    assert_link(link2, link);
    assert_link(link, "real.bin");
    txt = read_text(real);
    ck_assert_str_eq(txt, "newer");
    free(txt);

    ck_assert_int_eq(tn_output_open(&o, sublink), TN_OK); /* the temp is beside real2.bin */
    ck_assert_ptr_nonnull(tn_output_temp_path(o));
    ck_assert_int_eq(strncmp(tn_output_temp_path(o), dir, strlen(dir)), 0);
    ck_assert_ptr_nonnull(strstr(tn_output_temp_path(o), "sub/../.real2.bin.tmp."));
    ck_assert_int_eq(tn_output_write(o, "made", 4), TN_OK);
    ck_assert_int_eq(tn_output_commit(o), TN_OK);
    assert_link(sublink, "../real2.bin");
    txt = read_text(real2);
    ck_assert_str_eq(txt, "made");
    free(txt);
    ck_assert_int_eq(tn_test_count_entries(sub), 1); /* only the link */

    ck_assert_int_eq(symlink("b", loop_a), 0);
    ck_assert_int_eq(symlink("a", loop_b), 0);
    put(loop_a, "x", TN_ERR_SYMLINK_LOOP);
    ck_assert_int_eq(symlink("sub", dirlink), 0);
    put(dirlink, "x", TN_ERR_IS_DIRECTORY);
    assert_link(dirlink, "sub");
    /* real, link, link2, sub, real2, a, b, dirlink: no temporary file anywhere */
    ck_assert_int_eq(tn_test_count_entries(dir), 8);
    free(real);
    free(link);
    free(link2);
    free(sub);
    free(sublink);
    free(real2);
    free(loop_a);
    free(loop_b);
    free(dirlink);
    tn_test_rmdir(dir);
}
END_TEST

/* Descriptor names write to this process's descriptor in place, at its offset (appending when
 * it was opened to append), and leave it open; a read-only or closed one is refused. */
START_TEST(test_descriptor_names)
{
    char *dir = tn_test_tmpdir(), *p, name[64], *txt;
    tn_output *o;
    int fd, ro;
    ck_assert_ptr_nonnull(dir);
    p = join(dir, "f.txt");
    write_text(p, "old;");
    fd = open(p, O_WRONLY | O_APPEND);
    ck_assert_int_ge(fd, 0);
    snprintf(name, sizeof name, "/dev/fd/%d", fd);
    put(name, "fd;", TN_OK);
    snprintf(name, sizeof name, "/proc/self/fd/%d", fd);
    put(name, "proc;", TN_OK);
    ck_assert_int_eq(tn_output_open_fd(&o, fd), TN_OK);
    ck_assert_ptr_null(tn_output_temp_path(o));
    ck_assert_int_eq(tn_output_write(o, "open_fd", 7), TN_OK);
    ck_assert_int_eq(tn_output_commit(o), TN_OK);
    ck_assert_int_ge(fcntl(fd, F_GETFD), 0); /* still open */
    ck_assert_int_eq(close(fd), 0);
    txt = read_text(p);
    ck_assert_str_eq(txt, "old;fd;proc;open_fd");
    free(txt);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    ro = open(p, O_RDONLY);
    ck_assert_int_ge(ro, 0);
    snprintf(name, sizeof name, "/dev/fd/%d", ro);
    put(name, "x", TN_ERR_BAD_DESCRIPTOR);
    ck_assert_int_eq(tn_output_open_fd(&o, ro), TN_ERR_BAD_DESCRIPTOR);
    ck_assert_int_eq(close(ro), 0);
    put(name, "x", TN_ERR_BAD_DESCRIPTOR); /* now closed */
    ck_assert_int_eq(tn_output_open_fd(&o, -1), TN_ERR_BAD_DESCRIPTOR);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    free(p);
    tn_test_rmdir(dir);
}
END_TEST

/* A FIFO's reader that goes away mid-write: TN_ERR_NO_READER, not a signal. */
START_TEST(test_fifo_reader_leaves)
{
    char *dir = tn_test_tmpdir(), *p;
    static char big[1 << 20];
    tn_output *o;
    void (*old)(int);
    int fd;
    ck_assert_ptr_nonnull(dir);
    p = join(dir, "pipe");
    ck_assert_int_eq(mkfifo(p, 0600), 0);
    fd = open(p, O_RDONLY | O_NONBLOCK);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(tn_output_open(&o, p), TN_OK);
    ck_assert_int_eq(close(fd), 0);
    old = signal(SIGPIPE, SIG_IGN);
    ck_assert_int_eq(tn_output_write(o, big, sizeof big), TN_ERR_NO_READER);
    ck_assert_int_eq(tn_output_commit(o), TN_ERR_NO_READER);
    signal(SIGPIPE, old);
    free(p);
    tn_test_rmdir(dir);
}
END_TEST

typedef struct rows_seen {
    uint64_t calls, last, total;
    int backwards;
} rows_seen;

static void on_rows(void *ctx, uint64_t done, uint64_t total)
{
    rows_seen *r = ctx;
    if (done < r->last || done > total)
        r->backwards = 1;
    r->calls++;
    r->last = done;
    r->total = total;
}

/* Every format reports rows, in order, ending at the image's height. */
START_TEST(test_write_progress)
{
    char *dir = tn_test_tmpdir();
    float *data = make_data(3);
    size_t i;
    ck_assert_ptr_nonnull(dir);
    for (i = 0; i < NEVERY; ++i) {
        tn_image img = image_of(data, every[i].channels);
        rows_seen r = {0, 0, 0, 0};
        tn_progress pr;
        char *p = join(dir, every[i].name);
        pr.fn = on_rows;
        pr.ctx = &r;
        ck_assert_int_eq(tn_write_image_progress(p, every[i].format, &img, every[i].bits, &pr),
                         TN_OK);
        ck_assert_msg(r.calls >= 1 && !r.backwards, "%s: %llu calls", every[i].name,
                      (unsigned long long)r.calls);
        ck_assert_uint_eq(r.last, H);
        ck_assert_uint_eq(r.total, H);
        if (every[i].format == TN_FORMAT_PNG) /* one report per row */
            ck_assert_uint_eq(r.calls, H);
        free(p);
    }
    /* NULL progress and a NULL callback report nothing and still write */
    {
        tn_image img = image_of(data, 1);
        tn_progress none = {NULL, NULL};
        char *p = join(dir, "q.png");
        ck_assert_int_eq(tn_write_image_progress(p, TN_FORMAT_PNG, &img, 8, NULL), TN_OK);
        ck_assert_int_eq(tn_write_image_progress(p, TN_FORMAT_PNG, &img, 8, &none), TN_OK);
        free(p);
    }
    free(data);
    tn_test_rmdir(dir);
}
END_TEST

static Suite *io_suite(void)
{
    Suite *s = suite_create("io");
    TCase *tc = tcase_create("io");
    tcase_add_test(tc, test_kat_table);
    tcase_add_test(tc, test_png_grey8);
    tcase_add_test(tc, test_png_grey16);
    tcase_add_test(tc, test_png_rgb8);
    tcase_add_test(tc, test_exr_grey);
    tcase_add_test(tc, test_exr_rgb);
    tcase_add_test(tc, test_pgm8);
    tcase_add_test(tc, test_pgm16);
    tcase_add_test(tc, test_npy_grey);
    tcase_add_test(tc, test_npy_rgb);
    tcase_add_test(tc, test_npy_header);
    tcase_add_loop_test(tc, test_raw, 0, 2);
    tcase_add_test(tc, test_format_from_path);
    tcase_add_test(tc, test_bad_arguments);
    tcase_add_test(tc, test_dev_full);
    tcase_add_test(tc, test_missing_folder);
    tcase_add_test(tc, test_unwritable_folder);
    tcase_add_test(tc, test_failure_keeps_old_file);
    tcase_add_test(tc, test_overwrite);
    tcase_add_test(tc, test_long_name);
    tcase_add_test(tc, test_fifo);
    tcase_add_test(tc, test_output_api);
    tcase_add_test(tc, test_output_image);
    tcase_add_test(tc, test_symlink);
    tcase_add_test(tc, test_descriptor_names);
    tcase_add_test(tc, test_fifo_reader_leaves);
    tcase_add_test(tc, test_write_progress);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return tn_test_run(io_suite());
}
