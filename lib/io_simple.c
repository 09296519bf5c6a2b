/* io_simple.c - the header-light formats: PGM (binary P5), NumPy .npy v1.0 float32 and raw
 * float32, and the NPY header (also for programs' own arrays). Bytes are assembled explicitly,
 * so the files are the same on any host byte order. */
#include "io_internal.h"

#include <stdio.h>
#include <string.h>

#define TN_IO_BLOCK 4096 /* samples converted per write */

static size_t sample_count(const tn_image *img)
{
    return (size_t)img->width * img->height * img->channels;
}

/* Rows complete once `left` of the image's samples remain to be written. */
static void rows_done(tn__rows *r, const tn_image *img, size_t left)
{
    size_t per_row = (size_t)img->width * img->channels;
    tn__rows_at(r, (sample_count(img) - left) / per_row);
}

/* The image's samples as little-endian IEEE binary32. */
static tn_status write_f32le(tn__out *o, const tn_image *img, tn__rows *r)
{
    unsigned char buf[TN_IO_BLOCK * 4];
    const float *v = img->data;
    size_t n = sample_count(img);
    while (n > 0) {
        size_t k = n < TN_IO_BLOCK ? n : TN_IO_BLOCK, i;
        for (i = 0; i < k; ++i) {
            uint32_t u;
            memcpy(&u, &v[i], sizeof u);
            buf[4 * i] = (unsigned char)(u & 0xFF);
            buf[4 * i + 1] = (unsigned char)((u >> 8) & 0xFF);
            buf[4 * i + 2] = (unsigned char)((u >> 16) & 0xFF);
            buf[4 * i + 3] = (unsigned char)(u >> 24);
        }
        TN_TRY(tn__out_write(o, buf, 4 * k));
        v += k;
        n -= k;
        rows_done(r, img, n);
    }
    return TN_OK;
}

tn_status tn__write_raw(tn__out *o, const tn_image *img, tn__rows *r)
{
    return write_f32le(o, img, r);
}

tn_status tn_npy_header(const char *descr, const uint64_t *shape, unsigned ndims,
                        unsigned char head[TN_NPY_HEADER_MAX], size_t *len)
{
    /* The dict of the longest descr and three 20-digit sizes, with its terminating NUL. */
    char dict[136];
    size_t dl, total, i;
    int at;
    if (!descr || !shape || !head || !len || ndims < 1 || ndims > 3)
        return TN_ERR_INVALID_ARGUMENT;
    dl = strlen(descr);
    if (dl < 1 || dl > 16 || strpbrk(descr, "'\\"))
        return TN_ERR_INVALID_ARGUMENT;
    at = snprintf(dict, sizeof dict, "{'descr': '%s', 'fortran_order': False, 'shape': (", descr);
    /* A 1-tuple is written "(n,)", a longer one "(a, b)". */
    for (i = 0; i < ndims && at > 0 && (size_t)at < sizeof dict; i++)
        at += snprintf(dict + at, sizeof dict - (size_t)at, i == 0 ? "%llu" : ", %llu",
                       (unsigned long long)shape[i]);
    if (at > 0 && (size_t)at < sizeof dict)
        at += snprintf(dict + at, sizeof dict - (size_t)at, "%s", ndims == 1 ? ",), }" : "), }");
    if (at < 0 || (size_t)at >= sizeof dict)
        return TN_ERR_OVERFLOW; /* not reached: dict holds the longest */
    total = 10 + (size_t)at + 1;
    total += (64 - total % 64) % 64;
    memcpy(head, "\x93NUMPY\x01\x00", 8);
    head[8] = (unsigned char)((total - 10) & 0xFF);
    head[9] = (unsigned char)((total - 10) >> 8);
    memcpy(head + 10, dict, (size_t)at);
    memset(head + 10 + at, ' ', total - 11 - (size_t)at);
    head[total - 1] = '\n';
    *len = total;
    return TN_OK;
}

/* The image as NPY float32, shape (height, width) or (height, width, 3). */
tn_status tn__write_npy(tn__out *o, const tn_image *img, tn__rows *r)
{
    unsigned char head[TN_NPY_HEADER_MAX];
    uint64_t shape[3];
    size_t len;
    shape[0] = img->height;
    shape[1] = img->width;
    shape[2] = 3;
    TN_TRY(tn_npy_header("<f4", shape, img->channels == 3 ? 3u : 2u, head, &len));
    TN_TRY(tn__out_write(o, head, len));
    return write_f32le(o, img, r);
}

/* Binary PGM: "P5 width height maxval", then samples, 16-bit ones most significant byte first. */
tn_status tn__write_pgm(tn__out *o, const tn_image *img, unsigned bits, tn__rows *r)
{
    unsigned char buf[TN_IO_BLOCK * 2];
    char head[64];
    unsigned maxval = bits == 16 ? 65535u : 255u;
    size_t n = sample_count(img);
    const float *v = img->data;
    int len = snprintf(head, sizeof head, "P5\n%lu %lu\n%u\n", (unsigned long)img->width,
                       (unsigned long)img->height, maxval);
    if (len < 0 || (size_t)len >= sizeof head)
        return TN_ERR_OVERFLOW;
    TN_TRY(tn__out_write(o, head, (size_t)len));
    while (n > 0) {
        size_t k = n < TN_IO_BLOCK ? n : TN_IO_BLOCK, i;
        if (bits == 16) {
            for (i = 0; i < k; ++i) {
                unsigned q = tn__quantise(v[i], 65535);
                buf[2 * i] = (unsigned char)(q >> 8);
                buf[2 * i + 1] = (unsigned char)(q & 0xFF);
            }
            TN_TRY(tn__out_write(o, buf, 2 * k));
        } else {
            for (i = 0; i < k; ++i)
                buf[i] = (unsigned char)tn__quantise(v[i], 255);
            TN_TRY(tn__out_write(o, buf, k));
        }
        v += k;
        n -= k;
        rows_done(r, img, n);
    }
    return TN_OK;
}
