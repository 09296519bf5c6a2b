/* io_exr.c - OpenEXR encoder through the OpenEXR core C library: one scanline part, 32-bit
 * FLOAT channels "Y" or "R", "G", "B", ZIP compression.
 *
 * The core library writes with pwrite-like offsets (it fills the chunk offset table last), which
 * a device or FIFO target cannot take, so the file is assembled in memory by a custom write
 * function and then handed to tn__out in one piece. Its error messages are swallowed: the
 * library never prints. */
#include "io_internal.h"

/* OpenEXR's headers use C11 anonymous unions, which GCC accepts in C99 as an extension. */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#endif
#include <openexr.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#include <stdlib.h>
#include <string.h>

typedef struct exr_mem {
    unsigned char *p;
    size_t size, cap;
    tn_status err; /* set when growing the buffer fails */
} exr_mem;

static void exr_quiet(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    (void)ctxt;
    (void)code;
    (void)msg;
}

static int64_t exr_mem_write(exr_const_context_t ctxt, void *userdata, const void *buffer,
                             uint64_t sz, uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    exr_mem *m = (exr_mem *)userdata;
    size_t end;
    if (offset > SIZE_MAX || sz > SIZE_MAX - offset || sz > (uint64_t)INT64_MAX) {
        m->err = TN_ERR_OVERFLOW;
        error_cb(ctxt, EXR_ERR_WRITE_IO, "size too large");
        return -1;
    }
    end = (size_t)(offset + sz);
    if (end > m->cap) {
        size_t cap = m->cap ? m->cap : 65536;
        unsigned char *p;
        while (cap < end)
            cap = cap > SIZE_MAX / 2 ? end : cap * 2;
        p = (unsigned char *)realloc(m->p, cap);
        if (!p) {
            m->err = TN_ERR_NOMEM;
            error_cb(ctxt, EXR_ERR_OUT_OF_MEMORY, "out of memory");
            return -1;
        }
        m->p = p;
        m->cap = cap;
    }
    if (offset > m->size) /* a hole (never expected) must not leak uninitialised memory */
        memset(m->p + m->size, 0, (size_t)offset - m->size);
    if (sz)
        memcpy(m->p + offset, buffer, (size_t)sz);
    if (end > m->size)
        m->size = end;
    return (int64_t)sz;
}

/* Interleaved offset of a channel by name; the library hands channels back sorted (B, G, R). */
static size_t channel_offset(const char *name, unsigned channels)
{
    if (channels == 1)
        return 0;
    return name[0] == 'R' ? 0 : name[0] == 'G' ? 1 : 2;
}

static exr_result_t exr_encode(exr_context_t ctx, const tn_image *img, tn__rows *rows)
{
    static const char *const grey[1] = {"Y"};
    static const char *const rgb[3] = {"R", "G", "B"};
    const char *const *names = img->channels == 3 ? rgb : grey;
    size_t line = (size_t)img->width * img->channels; /* floats per image row */
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int part, started = 0;
    int32_t lines;
    int64_t y;
    unsigned c;
    exr_result_t r;

    r = exr_add_part(ctx, NULL, EXR_STORAGE_SCANLINE, &part);
    if (r == EXR_ERR_SUCCESS)
        r = exr_initialize_required_attr_simple(ctx, part, (int32_t)img->width,
                                                (int32_t)img->height, EXR_COMPRESSION_ZIP);
    for (c = 0; c < img->channels && r == EXR_ERR_SUCCESS; ++c)
        r = exr_add_channel(ctx, part, names[c], EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LOGARITHMIC,
                            1, 1);
    if (r == EXR_ERR_SUCCESS)
        r = exr_write_header(ctx);
    if (r == EXR_ERR_SUCCESS)
        r = exr_get_scanlines_per_chunk(ctx, part, &lines);
    if (r == EXR_ERR_SUCCESS && lines < 1)
        r = EXR_ERR_INVALID_ARGUMENT;
    for (y = 0; y < (int64_t)img->height && r == EXR_ERR_SUCCESS; y += lines) {
        exr_chunk_info_t ci;
        int k;
        r = exr_write_scanline_chunk_info(ctx, part, (int)y, &ci);
        if (r != EXR_ERR_SUCCESS)
            break;
        r = started ? exr_encoding_update(ctx, part, &ci, &enc)
                    : exr_encoding_initialize(ctx, part, &ci, &enc);
        if (r != EXR_ERR_SUCCESS)
            break;
        for (k = 0; k < enc.channel_count; ++k) {
            exr_coding_channel_info_t *ch = &enc.channels[k];
            size_t first = (size_t)ci.start_y * line + channel_offset(ch->channel_name,
                                                                      img->channels);
            ch->user_bytes_per_element = 4;
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_pixel_stride = (int32_t)(img->channels * sizeof(float));
            ch->user_line_stride = (int32_t)(line * sizeof(float));
            ch->encode_from_ptr = (const uint8_t *)(img->data + first);
        }
        if (!started) {
            started = 1;
            r = exr_encoding_choose_default_routines(ctx, part, &enc);
        }
        if (r == EXR_ERR_SUCCESS)
            r = exr_encoding_run(ctx, part, &enc);
        /* Rows are compressed here; the file is written in one piece at the end. */
        if (r == EXR_ERR_SUCCESS)
            tn__rows_at(rows, (uint64_t)(y + lines));
    }
    if (started) {
        exr_result_t d = exr_encoding_destroy(ctx, &enc);
        if (r == EXR_ERR_SUCCESS)
            r = d;
    }
    return r;
}

tn_status tn__write_exr(tn__out *o, const tn_image *img, tn__rows *rows)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx = NULL;
    exr_mem m = {NULL, 0, 0, TN_OK};
    exr_result_t r, f;
    tn_status s;
    /* Sizes are int32 in EXR, and so is the line stride in bytes. */
    if (img->width > (uint32_t)INT32_MAX / (img->channels * sizeof(float)) ||
        img->height > (uint32_t)INT32_MAX)
        return TN_ERR_OVERFLOW;
    init.error_handler_fn = exr_quiet;
    init.user_data = &m;
    init.write_fn = exr_mem_write;
    /* The name is only for the library's messages: the bytes go to exr_mem_write. */
    r = exr_start_write(&ctx, *o->path ? o->path : "-", EXR_WRITE_FILE_DIRECTLY, &init);
    if (r == EXR_ERR_SUCCESS)
        r = exr_encode(ctx, img, rows);
    /* exr_finish writes the chunk offset table, so its result counts too. */
    f = ctx ? exr_finish(&ctx) : EXR_ERR_SUCCESS;
    if (r == EXR_ERR_SUCCESS)
        r = f;
    if (m.err != TN_OK)
        s = m.err;
    else if (r == EXR_ERR_OUT_OF_MEMORY)
        s = TN_ERR_NOMEM;
    else if (r != EXR_ERR_SUCCESS)
        s = TN_ERR_OPENEXR;
    else
        s = tn__out_write(o, m.p, m.size);
    free(m.p);
    return s;
}
