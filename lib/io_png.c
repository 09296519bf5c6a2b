/* io_png.c - PNG encoder through libpng: 8/16-bit grey, 8-bit RGB, quantised by tn__quantise.
 * libpng reports errors by calling an error function that must not return; ours records the
 * status, prints nothing and longjmps back to png_run(). */
#include "io_internal.h"

#include <png.h>
#include <setjmp.h>
#include <stdlib.h>

typedef struct png_ctx {
    tn__out *out;
    tn__rows *rows;
    tn_status err; /* first failure; written by the callbacks, so it lives outside png_run */
} png_ctx;

static void png_fail(png_structp png, png_const_charp msg)
{
    png_ctx *c = (png_ctx *)png_get_error_ptr(png);
    (void)msg;
    if (c->err == TN_OK)
        c->err = TN_ERR_LIBPNG;
    png_longjmp(png, 1);
}

static void png_warn(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

static void png_write_cb(png_structp png, png_bytep data, size_t n)
{
    png_ctx *c = (png_ctx *)png_get_io_ptr(png);
    tn_status s = tn__out_write(c->out, data, n);
    if (s != TN_OK) {
        c->err = s; /* kept: png_fail only fills an empty status */
        png_error(png, "write failed");
    }
}

/* libpng calls this after each row it has written (row: rows done). */
static void png_row_cb(png_structp png, png_uint_32 row, int pass)
{
    png_ctx *c = (png_ctx *)png_get_io_ptr(png);
    (void)pass;
    tn__rows_at(c->rows, row);
}

/* tn__out_commit flushes and syncs once at the end. */
static void png_flush_cb(png_structp png)
{
    (void)png;
}

static void quantise_row(const tn_image *img, uint32_t y, unsigned bits, png_bytep row)
{
    size_t n = (size_t)img->width * img->channels;
    const float *v = img->data + (size_t)y * n;
    size_t i;
    if (bits == 8) {
        for (i = 0; i < n; ++i)
            row[i] = (png_byte)tn__quantise(v[i], 255);
    } else {
        for (i = 0; i < n; ++i) { /* PNG samples are big-endian */
            unsigned q = tn__quantise(v[i], 65535);
            row[2 * i] = (png_byte)(q >> 8);
            row[2 * i + 1] = (png_byte)(q & 0xFF);
        }
    }
}

/* Nothing local to this function changes after setjmp, so nothing here needs volatile. */
static void png_run(png_ctx *c, png_structp png, png_infop info, const tn_image *img,
                    unsigned bits, png_bytep row)
{
    uint32_t y;
    if (setjmp(png_jmpbuf(png)) != 0)
        return;
    png_set_write_fn(png, c, png_write_cb, png_flush_cb);
    png_set_write_status_fn(png, png_row_cb);
    /* The default limit is 10^6 pixels a side; PNG itself allows 2^31 - 1. */
    png_set_user_limits(png, 0x7FFFFFFFu, 0x7FFFFFFFu);
    png_set_IHDR(png, info, img->width, img->height, (int)bits,
                 img->channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < img->height; ++y) {
        quantise_row(img, y, bits, row);
        png_write_row(png, row);
    }
    png_write_end(png, info);
}

tn_status tn__write_png(tn__out *o, const tn_image *img, unsigned bits, tn__rows *r)
{
    png_ctx c;
    png_structp png;
    png_infop info;
    png_bytep row;
    size_t per_pixel = (size_t)img->channels * (bits / 8);
    if (img->width > 0x7FFFFFFFu || img->height > 0x7FFFFFFFu)
        return TN_ERR_OVERFLOW;
    if (img->width > SIZE_MAX / per_pixel)
        return TN_ERR_OVERFLOW;
    row = (png_bytep)malloc((size_t)img->width * per_pixel);
    if (!row)
        return TN_ERR_NOMEM;
    c.out = o;
    c.rows = r;
    c.err = TN_OK;
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &c, png_fail, png_warn);
    if (!png) {
        free(row);
        return TN_ERR_LIBPNG;
    }
    info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        free(row);
        return TN_ERR_NOMEM;
    }
    png_run(&c, png, info, img, bits, row);
    png_destroy_write_struct(&png, &info);
    free(row);
    return c.err;
}
