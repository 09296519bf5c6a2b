/* cl_program.c - teanoise's kernels on a caller's context, writing into the caller's buffers
 * (teanoise_cl.h). The same kernels and launch helpers as tn_cl_context's (cl_build.c,
 * cl_fill.c, cl_noise.c); no tn_cl_context is involved.
 *
 * A stream range is written in up to three parts, each a chain of launches (every launch waits
 * for the one before, the first for the caller's events, so *done is the last one's event; that
 * also keeps the sub-buffer and its parent from being written at the same time, which OpenCL
 * leaves undefined):
 *   head  bytes up to the first block whose buffer position is a multiple of the device's base
 *         address alignment, by tn_fill_range (exact bytes);
 *   body  whole work-groups of blocks from there, by the whole-block kernel (tn_fill or
 *         tn_fill_fixed, as tn_cl_bench measures it) into a sub-buffer at that position;
 *   tail  the rest, by tn_fill_range.
 * A range whose buffer bytes do not line up with the stream's blocks (buf_offset_bytes and
 * offset_bytes unequal modulo 8) cannot have a block-aligned sub-buffer: when they are 4 apart
 * (words from an odd index into a uint array) the body is tn_fill_words with a word offset,
 * otherwise tn_fill_range writes all of it. */
#include <stdlib.h>
#include <string.h>

#include "cl_dist_internal.h"
#include "cl_internal.h"
#include "noise_internal.h"

#include "teanoise_cl.h"

/* Most blocks (and noise samples) per launch: bounded launches whatever the buffer's size. */
#define TN_CL_LAUNCH_BLOCKS ((uint64_t)1 << 29) /* 4 GiB */
#define TN_CL_LAUNCH_SAMPLES ((uint64_t)1 << 24)

/* Options that change floating-point results, which the bits depend on
 * (-cl-single-precision-constant rounds the double constants of the f64 distributions). */
static const char *const bad_options[] = {
    "-cl-fast-relaxed-math",   "-cl-mad-enable",      "-cl-unsafe-math-optimizations",
    "-cl-finite-math-only",    "-cl-no-signed-zeros", "-cl-denorms-are-zero",
    "-cl-single-precision-constant",
};

static int options_ok(const char *options)
{
    size_t i;
    if (!options)
        return 1;
    /* The host's geometry follows TN_BPW and TN_NT: a redefinition would break it. */
    if (strstr(options, "TN_"))
        return 0;
    for (i = 0; i < sizeof bad_options / sizeof bad_options[0]; i++)
        if (strstr(options, bad_options[i]))
            return 0;
    return 1;
}

static tn_status create(tn_cl_program *p, cl_context context, const char *options)
{
    cl_device_type type = 0;
    cl_uint align = 0;
    cl_bool little = CL_TRUE;
    cl_int e;
    int is_cpu;
    cl_uint ndev = 0, i;
    cl_device_id *devs;
    int found = 0;
    TN_CL_TRY(&p->err, "clRetainContext", clRetainContext(context));
    p->context = context;
    TN_CL_TRY(&p->err, "clGetContextInfo",
              clGetContextInfo(context, CL_CONTEXT_NUM_DEVICES, sizeof ndev, &ndev, NULL));
    devs = malloc((ndev ? ndev : 1) * sizeof *devs);
    if (!devs)
        return TN_ERR_NOMEM;
    if ((e = clGetContextInfo(context, CL_CONTEXT_DEVICES, ndev * sizeof *devs, devs, NULL)) !=
        CL_SUCCESS) {
        free(devs);
        return tn__cl_fail(&p->err, "clGetContextInfo", e);
    }
    for (i = 0; i < ndev; i++)
        found |= devs[i] == p->k.id;
    free(devs);
    /* Drivers differ in how they refuse to build for a device outside the context. */
    if (!found)
        return TN_ERR_INVALID_ARGUMENT;
    TN_CL_TRY(&p->err, "clGetDeviceInfo",
              clGetDeviceInfo(p->k.id, CL_DEVICE_TYPE, sizeof type, &type, NULL));
    TN_CL_TRY(&p->err, "clGetDeviceInfo",
              clGetDeviceInfo(p->k.id, CL_DEVICE_MEM_BASE_ADDR_ALIGN, sizeof align, &align, NULL));
    TN_CL_TRY(&p->err, "clGetDeviceInfo",
              clGetDeviceInfo(p->k.id, CL_DEVICE_ENDIAN_LITTLE, sizeof little, &little, NULL));
    /* Stream bytes are little-endian words, as the kernels store them. */
    if (little != CL_TRUE)
        return TN_ERR_UNSUPPORTED;
    is_cpu = (type & CL_DEVICE_TYPE_CPU) != 0;
    p->k.base_align = align / 8 ? align / 8 : 1;
    p->k.bpw = is_cpu ? 64u : 2u; /* as tn_cl_context's defaults */
    /* No non-temporal stores: they need 64-byte aligned addresses, and a caller's buffer (one
     * made with CL_MEM_USE_HOST_PTR, say) need not be. */
    p->k.nt = 0;
    return tn__cl_kern_build(&p->err, &p->k, context, is_cpu, options, &p->log);
}

tn_status tn_cl_program_create(tn_cl_program **out, cl_context context, cl_device_id device,
                               const char *options)
{
    tn_cl_program *p;
    if (!out)
        return TN_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (!context || !device || !options_ok(options))
        return TN_ERR_INVALID_ARGUMENT;
    p = calloc(1, sizeof *p);
    if (!p)
        return TN_ERR_NOMEM;
    p->k.id = device;
    p->launch_blocks = TN_CL_LAUNCH_BLOCKS;
    p->launch_samples = TN_CL_LAUNCH_SAMPLES;
    *out = p;
    p->status = create(p, context, options);
    return p->status;
}

void tn_cl_program_free(tn_cl_program *p)
{
    if (!p)
        return;
    tn__cl_kern_release(&p->k);
    if (p->context)
        clReleaseContext(p->context);
    free(p->log);
    free(p);
}

const char *tn_cl_program_build_log(const tn_cl_program *p)
{
    return p && p->log ? p->log : "";
}

int tn_cl_program_last_error(const tn_cl_program *p, const char **call)
{
    if (call)
        *call = p && p->err.call ? p->err.call : "";
    return p ? (int)p->err.code : 0;
}

/* ---- checks ------------------------------------------------------------------------------ */

/* The arguments every enqueue takes; *done is NULL until the call has enqueued its last part. */
static tn_status check_call(const tn_cl_program *p, cl_command_queue queue, cl_uint nwait,
                            const cl_event *wait, cl_event *done)
{
    if (done)
        *done = NULL;
    if (!p || !queue || (nwait > 0) != (wait != NULL))
        return TN_ERR_INVALID_ARGUMENT;
    return TN_OK;
}

/* check_call's, and a stream s with a valid number of rounds. */
static tn_status check_stream_call(const tn_cl_program *p, cl_command_queue queue, cl_uint nwait,
                                   const cl_event *wait, cl_event *done, const tn_stream *s)
{
    TN_TRY(check_call(p, queue, nwait, wait, done));
    if (!s)
        return TN_ERR_INVALID_ARGUMENT;
    return tn__rounds_ok(s->rounds) ? TN_OK : TN_ERR_ROUNDS;
}

/* The program is usable and the queue is one of its context and device. */
static tn_status check_queue(tn_cl_program *p, cl_command_queue queue)
{
    cl_context c = NULL;
    cl_device_id d = NULL;
    if (p->status != TN_OK)
        return p->status;
    TN_CL_TRY(&p->err, "clGetCommandQueueInfo",
              clGetCommandQueueInfo(queue, CL_QUEUE_CONTEXT, sizeof c, &c, NULL));
    TN_CL_TRY(&p->err, "clGetCommandQueueInfo",
              clGetCommandQueueInfo(queue, CL_QUEUE_DEVICE, sizeof d, &d, NULL));
    return c == p->context && d == p->k.id ? TN_OK : TN_ERR_INVALID_ARGUMENT;
}

/* Where bytes [off, off + n) of the caller's buffer are: buf itself, and the same bytes as an
 * offset into the buffer it is a sub-buffer of (or buf), for sub-buffers of our own. */
typedef struct target {
    cl_mem buf;
    size_t off;
    cl_mem root;
    size_t root_off;
} target;

static tn_status target_of(tn_cl_program *p, cl_mem buf, size_t off, size_t n, target *t)
{
    cl_mem_object_type type = 0;
    cl_context c = NULL;
    cl_mem_flags flags = 0;
    size_t size = 0, origin = 0;
    cl_mem parent = NULL;
    if (!buf)
        return TN_ERR_INVALID_ARGUMENT;
#define TN_CL_MEM(what, v)                                                                    \
    TN_CL_TRY(&p->err, "clGetMemObjectInfo", clGetMemObjectInfo(buf, what, sizeof(v), &(v), NULL))
    TN_CL_MEM(CL_MEM_TYPE, type);
    TN_CL_MEM(CL_MEM_CONTEXT, c);
    TN_CL_MEM(CL_MEM_FLAGS, flags);
    TN_CL_MEM(CL_MEM_SIZE, size);
    TN_CL_MEM(CL_MEM_ASSOCIATED_MEMOBJECT, parent);
    TN_CL_MEM(CL_MEM_OFFSET, origin);
#undef TN_CL_MEM
    if (type != CL_MEM_OBJECT_BUFFER || c != p->context || (flags & CL_MEM_READ_ONLY) ||
        off > size || n > size - off)
        return TN_ERR_INVALID_ARGUMENT;
    t->buf = buf;
    t->off = off;
    t->root = parent ? parent : buf;
    t->root_off = parent ? origin + off : off;
    return TN_OK;
}

/* ---- launch chains ----------------------------------------------------------------------- */

/* Launches in a chain: the first waits for the caller's events, each later one for the one
 * before; `last` is the newest launch's event. */
typedef struct chain {
    cl_uint nwait;
    const cl_event *wait;
    cl_event last;
} chain;

static cl_uint chain_nwait(const chain *ch)
{
    return ch->last ? 1u : ch->nwait;
}

static const cl_event *chain_wait(const chain *ch)
{
    return ch->last ? &ch->last : ch->wait;
}

/* The launch that just waited on ch now heads it, with event ev. */
static void chain_push(chain *ch, cl_event ev)
{
    if (ch->last)
        clReleaseEvent(ch->last);
    ch->last = ev;
}

/* End the chain: its last event to *done (when wanted), else released. After a failure *done is
 * NULL. */
static tn_status chain_end(chain *ch, tn_status st, cl_event *done)
{
    if (st == TN_OK && done) {
        *done = ch->last;
        ch->last = NULL;
    }
    if (ch->last)
        clReleaseEvent(ch->last);
    ch->last = NULL;
    return st;
}

/* Stream bytes [skip, skip + n) counted from byte 0 of block c, to buf from byte off on, by
 * tn_fill_range, in launches of at most p->launch_blocks blocks. */
static tn_status range_part(tn_cl_program *p, cl_command_queue q, chain *ch, const tn_stream *s,
                            uint64_t c, unsigned skip, uint64_t n, cl_mem buf, size_t off)
{
    uint64_t max = p->launch_blocks * 8;
    while (n > 0) {
        uint64_t len = n < max - skip ? n : max - skip;
        cl_event ev = NULL;
        TN_TRY(tn__cl_enqueue_range(&p->err, &p->k, q, s, c, skip, len, buf, off, chain_nwait(ch),
                                    chain_wait(ch), &ev));
        chain_push(ch, ev);
        c += (skip + len) / 8; /* whole blocks: every piece but the last ends on a block */
        off += (size_t)len;
        n -= len;
        skip = 0;
    }
    return TN_OK;
}

/* The most blocks of one whole-block launch: launch_blocks in whole work-group units. */
static uint64_t most_blocks(const tn_cl_program *p)
{
    uint64_t unit = (uint64_t)p->k.fill_local * p->k.bpw, most = p->launch_blocks / unit * unit;
    return most ? most : unit;
}

/* nblocks whole blocks from block c (a multiple of the work-group unit) to bytes from root_off
 * of root (aligned to the device's base alignment), by the whole-block kernel on sub-buffers. */
static tn_status body_part(tn_cl_program *p, cl_command_queue q, chain *ch, const tn_stream *s,
                           uint64_t c, uint64_t nblocks, cl_mem root, size_t root_off)
{
    uint64_t most = most_blocks(p);
    tn__cl_kernel which = tn__cl_is_fixed(&s->key) ? TN_CL_K_FIXED : TN_CL_K_KEYED;
    while (nblocks > 0) {
        uint64_t nb = nblocks < most ? nblocks : most;
        cl_buffer_region r;
        cl_event ev = NULL;
        cl_int e;
        cl_mem sub;
        tn_status st;
        r.origin = root_off;
        r.size = (size_t)nb * 8;
        /* Flags 0: the sub-buffer inherits the buffer's. */
        sub = clCreateSubBuffer(root, 0, CL_BUFFER_CREATE_TYPE_REGION, &r, &e);
        TN_CL_TRY(&p->err, "clCreateSubBuffer", e);
        st = tn__cl_enqueue_blocks(&p->err, &p->k, q, which, s, c, nb, sub, chain_nwait(ch),
                                   chain_wait(ch), &ev);
        clReleaseMemObject(sub); /* freed once the launch is done with it */
        TN_TRY(st);
        chain_push(ch, ev);
        c += nb;
        root_off += (size_t)nb * 8;
        nblocks -= nb;
    }
    return TN_OK;
}

/* The same blocks to buf from its word woff on, where blocks sit 4 bytes off 8-byte boundaries:
 * tn_fill_words, whose stores need only word alignment. */
static tn_status words_part(tn_cl_program *p, cl_command_queue q, chain *ch, const tn_stream *s,
                            uint64_t c, uint64_t nblocks, cl_mem buf, uint64_t woff)
{
    uint64_t most = most_blocks(p);
    while (nblocks > 0) {
        uint64_t nb = nblocks < most ? nblocks : most;
        cl_event ev = NULL;
        TN_TRY(tn__cl_enqueue_words(&p->err, &p->k, q, s, c, nb, buf, woff, chain_nwait(ch),
                                    chain_wait(ch), &ev));
        chain_push(ch, ev);
        c += nb;
        woff += 2 * nb;
        nblocks -= nb;
    }
    return TN_OK;
}

/* Head (exact bytes), body (whole blocks) and tail (exact bytes) of a request. The body is
 * written by the whole-block kernel into a sub-buffer when the buffer's bytes line up with the
 * blocks (from the first block at an aligned position), by tn_fill_words when they are 4 bytes
 * off, and not at all otherwise (exact bytes throughout). */
static tn_status stream_parts(tn_cl_program *p, cl_command_queue q, chain *ch, const target *t,
                              const tn_stream *s, uint64_t offset, size_t nbytes)
{
    uint64_t c = s->counter + (offset >> 3); /* wraps modulo 2^64, as in the core */
    unsigned skip = (unsigned)(offset & 7);
    size_t head = (8 - skip) & 7, align = p->k.base_align < 8 ? 8 : p->k.base_align;
    uint64_t unit = (uint64_t)p->k.fill_local * p->k.bpw, nb = 0, cb;
    int words = 0;
    if (head > nbytes)
        head = nbytes;
    if ((t->root_off + head) % 8 == 0) {
        while ((t->root_off + head) % align != 0 && nbytes - head >= 8)
            head += 8;
        if ((t->root_off + head) % align == 0)
            nb = (nbytes - head) / 8 / unit * unit;
    } else if ((t->root_off + head) % 4 == 0) {
        words = 1;
        nb = (nbytes - head) / 8 / unit * unit;
    }
    if (nb == 0)
        return range_part(p, q, ch, s, c, skip, nbytes, t->buf, t->off);
    cb = c + (skip + head) / 8; /* the block at stream byte offset + head */
    TN_TRY(range_part(p, q, ch, s, c, skip, head, t->buf, t->off));
    if (words)
        TN_TRY(words_part(p, q, ch, s, cb, nb, t->buf, (t->off + head) / 4));
    else
        TN_TRY(body_part(p, q, ch, s, cb, nb, t->root, t->root_off + head));
    return range_part(p, q, ch, s, cb + nb, 0, nbytes - head - (size_t)nb * 8, t->buf,
                      t->off + head + (size_t)nb * 8);
}

/* Nothing to write: a marker for *done, so the caller's event still follows the wait list. */
static tn_status no_work(tn_cl_program *p, cl_command_queue q, cl_uint nwait,
                         const cl_event *wait, cl_event *done)
{
    if (!done)
        return TN_OK;
    TN_CL_TRY(&p->err, "clEnqueueMarkerWithWaitList",
              clEnqueueMarkerWithWaitList(q, nwait, wait, done));
    return TN_OK;
}

tn_status tn_cl_enqueue_stream(tn_cl_program *p, cl_command_queue queue, cl_mem buf,
                               size_t buf_offset_bytes, const tn_stream *s,
                               uint64_t offset_bytes, size_t nbytes, cl_uint nwait,
                               const cl_event *wait, cl_event *done)
{
    chain ch;
    target t;
    TN_TRY(check_stream_call(p, queue, nwait, wait, done, s));
    /* Bytes [offset, offset + n) of a stream of 2^64 bytes: the end may be 2^64. */
    if (nbytes > 0 && offset_bytes > UINT64_MAX - (nbytes - 1))
        return TN_ERR_OVERFLOW;
    TN_TRY(check_queue(p, queue));
    if (nbytes == 0)
        return no_work(p, queue, nwait, wait, done);
    TN_TRY(target_of(p, buf, buf_offset_bytes, nbytes, &t));
    ch.nwait = nwait;
    ch.wait = wait;
    ch.last = NULL;
    return chain_end(&ch, stream_parts(p, queue, &ch, &t, s, offset_bytes, nbytes), done);
}

tn_status tn_cl_enqueue_u32(tn_cl_program *p, cl_command_queue queue, cl_mem buf,
                            size_t buf_offset_bytes, const tn_stream *s, uint64_t index, size_t n,
                            cl_uint nwait, const cl_event *wait, cl_event *done)
{
    tn_stream at;
    TN_TRY(check_stream_call(p, queue, nwait, wait, done, s));
    /* tn_fill_u32's range: words index .. index + n - 1, the end may be 2^64. */
    if (!tn__range_fits(index, n, 4))
        return TN_ERR_OVERFLOW;
    /* Word index is word index & 1 of block counter + index / 2: the same stream from that
     * block on, from its byte 0 or 4. */
    at = *s;
    at.counter += index >> 1;
    return tn_cl_enqueue_stream(p, queue, buf, buf_offset_bytes, &at, (index & 1) * 4, n * 4,
                                nwait, wait, done);
}

tn_status tn_cl_enqueue_noise(tn_cl_program *p, cl_command_queue queue, cl_mem buf,
                              size_t buf_offset_bytes, const tn_noise_params *np,
                              tn_noise_kind kind, const tn_grid *g, cl_uint nwait,
                              const cl_event *wait, cl_event *done)
{
    static const float stand_in = 0.0f; /* tn_noise_fill's out, for its NULL check */
    uint64_t rows_per, row0;
    chain ch;
    target t;
    tn_status st = TN_OK;
    TN_TRY(check_call(p, queue, nwait, wait, done));
    TN_TRY(tn__noise_request_check(np, kind, g, buf ? &stand_in : NULL));
    TN_TRY(check_queue(p, queue));
    if (buf_offset_bytes % sizeof(float) != 0)
        return TN_ERR_INVALID_ARGUMENT;
    /* The checks above bound width * height * 4 by SIZE_MAX. */
    TN_TRY(target_of(p, buf, buf_offset_bytes, (size_t)g->width * g->height * sizeof(float), &t));
    rows_per = p->launch_samples / g->width;
    if (rows_per == 0)
        rows_per = 1;
    ch.nwait = nwait;
    ch.wait = wait;
    ch.last = NULL;
    for (row0 = 0; st == TN_OK && row0 < g->height; row0 += rows_per) {
        uint64_t rows = g->height - row0 < rows_per ? g->height - row0 : rows_per;
        cl_event ev = NULL;
        st = tn__cl_enqueue_noise(&p->err, &p->k, queue, np, kind, g, (uint32_t)row0,
                                  (uint32_t)rows, t.buf, buf_offset_bytes / 4 + row0 * g->width,
                                  chain_nwait(&ch), chain_wait(&ch), &ev);
        if (st == TN_OK)
            chain_push(&ch, ev);
    }
    return chain_end(&ch, st, done);
}

/* ---- distributions (the kernels of cl/tn_dist.cl, cl_dist.c's launch helper) ------------- */

/* Values per launch: bounded launches whatever the count. */
#define TN_CL_LAUNCH_VALUES ((uint64_t)1 << 28)

tn_status tn_cl_enqueue_dist(tn_cl_program *p, cl_command_queue queue, cl_mem buf,
                             size_t buf_offset_bytes, const tn_stream *s, const tn_dist *d,
                             uint64_t offset, size_t n, cl_uint nwait, const cl_event *wait,
                             cl_event *done)
{
    static const double stand_in = 0.0; /* tn_fill_dist's out, for its NULL check */
    tn__dist dd;
    cl_kernel kern = NULL;
    size_t local = 1, size;
    uint64_t at = 0;
    chain ch;
    target t;
    tn_status st;
    TN_TRY(check_call(p, queue, nwait, wait, done));
    TN_TRY(tn__dist_request_check(s, d, offset, buf ? &stand_in : NULL, n, &dd));
    TN_TRY(check_queue(p, queue));
    size = tn__dist_size(&dd); /* n values of it fit SIZE_MAX bytes: tn__dist_request_check */
    if (buf_offset_bytes % size != 0)
        return TN_ERR_INVALID_ARGUMENT;
    if (n == 0)
        return no_work(p, queue, nwait, wait, done);
    TN_TRY(target_of(p, buf, buf_offset_bytes, n * size, &t));
    TN_TRY(tn__cl_dist_kernel(&p->err, &p->k, &dd, &kern, &local));
    ch.nwait = nwait;
    ch.wait = wait;
    ch.last = NULL;
    for (st = TN_OK; st == TN_OK && at < n; at += TN_CL_LAUNCH_VALUES) {
        uint64_t len = n - at < TN_CL_LAUNCH_VALUES ? n - at : TN_CL_LAUNCH_VALUES;
        cl_event ev = NULL;
        st = tn__cl_dist_enqueue(&p->err, &p->k, kern, local, queue, &dd, s, offset + at, len,
                                 t.buf, buf_offset_bytes / size + at, chain_nwait(&ch),
                                 chain_wait(&ch), &ev);
        if (st == TN_OK)
            chain_push(&ch, ev);
    }
    /* The enqueued launches keep the kernel alive until they have run. */
    clReleaseKernel(kern);
    return chain_end(&ch, st, done);
}
