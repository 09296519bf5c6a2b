/* cl_fill.c - stream bytes on the devices, in the canonical layout for any offset and length.
 *
 * Byte b of the stream is byte b % 8 of block counter + b / 8 (words x then y, little-endian).
 * A request [offset, offset + n) becomes whole blocks from block offset / 8 on, in chunks of CB
 * blocks; each chunk's kernel writes whole work-groups of blocks into a device buffer, and only
 * the requested bytes of it are read back, so odd offsets and sizes cost nothing extra.
 *
 * A request may end at byte 2^64 of the stream but not beyond (TN_ERR_OVERFLOW, as the core);
 * block counters wrap modulo 2^64 as in the core. */
#include <string.h>

#include "cl_internal.h"

/* Requests are run in pieces of at most this many bytes, so that no byte or block count inside a
 * piece (stream-relative, rounded up to chunks) can overflow 64 bits. */
#define TN_CL_PIECE ((uint64_t)1 << 62)

typedef struct stream_job {
    tn_stream s;
    uint64_t first_block; /* stream-relative block of the first requested byte */
    size_t skip;          /* requested bytes start this far into that block */
    uint64_t nbytes;
    uint64_t blocks;       /* blocks in all */
    uint64_t chunk_blocks; /* CB */
    int fixed;             /* the key is the fixed key: the kernel with it compiled in */
} stream_job;

static int little_endian_host(void)
{
    const uint32_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

int tn__cl_is_fixed(const tn_key *key)
{
    static const uint32_t fixed[4] = {TN_CORE_FIXED_K0, TN_CORE_FIXED_K1, TN_CORE_FIXED_K2,
                                      TN_CORE_FIXED_K3};
    return memcmp(key->k, fixed, sizeof fixed) == 0;
}

tn_status tn__cl_enqueue_blocks(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q,
                                tn__cl_kernel which, const tn_stream *s, uint64_t counter,
                                uint64_t nblocks, cl_mem buf, cl_uint nwait,
                                const cl_event *wait, cl_event *done)
{
    size_t unit = k->fill_local * k->bpw;
    size_t global = (size_t)((nblocks + unit - 1) / unit) * k->fill_local;
    cl_ulong c0 = counter;
    cl_uint rounds = s->rounds;
    cl_kernel kern = which == TN_CL_K_STORE ? k->k_store
                     : which == TN_CL_K_FIXED ? k->k_fill_fixed
                                              : k->k_fill;
    cl_uint arg = 0;
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(kern, arg++, sizeof c0, &c0));
    if (which == TN_CL_K_KEYED) {
        cl_uint4 key;
        memcpy(key.s, s->key.k, sizeof key.s);
        TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(kern, arg++, sizeof key, &key));
    }
    if (which != TN_CL_K_STORE)
        TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(kern, arg++, sizeof rounds, &rounds));
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(kern, arg++, sizeof buf, &buf));
    TN_CL_TRY(err, "clEnqueueNDRangeKernel",
              clEnqueueNDRangeKernel(q, kern, 1, NULL, &global, &k->fill_local, nwait, wait,
                                     done));
    k->launches++;
    k->blocks += (uint64_t)global * k->bpw;
    return TN_OK;
}

tn_status tn__cl_enqueue_words(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q,
                               const tn_stream *s, uint64_t counter, uint64_t nblocks, cl_mem buf,
                               uint64_t woff, cl_uint nwait, const cl_event *wait,
                               cl_event *done)
{
    size_t unit = k->fill_local * k->bpw;
    size_t global = (size_t)((nblocks + unit - 1) / unit) * k->fill_local;
    cl_ulong c0 = counter, cwoff = woff;
    cl_uint rounds = s->rounds;
    cl_uint4 key;
    memcpy(key.s, s->key.k, sizeof key.s);
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_words, 0, sizeof c0, &c0));
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_words, 1, sizeof key, &key));
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_words, 2, sizeof rounds, &rounds));
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_words, 3, sizeof cwoff, &cwoff));
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_words, 4, sizeof buf, &buf));
    TN_CL_TRY(err, "clEnqueueNDRangeKernel",
              clEnqueueNDRangeKernel(q, k->k_words, 1, NULL, &global, &k->fill_local, nwait, wait,
                                     done));
    k->launches++;
    k->words_launches++;
    k->blocks += (uint64_t)global * k->bpw;
    return TN_OK;
}

tn_status tn__cl_enqueue_range(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q,
                               const tn_stream *s, uint64_t counter, unsigned skip, uint64_t n,
                               cl_mem buf, size_t off, cl_uint nwait, const cl_event *wait,
                               cl_event *done)
{
    uint64_t nblocks = (skip + n + 7) / 8;
    size_t global = (size_t)((nblocks + k->range_local - 1) / k->range_local) * k->range_local;
    cl_ulong c0 = counter, cskip = skip, cn = n, coff = off;
    cl_uint rounds = s->rounds, words = (off - skip) % 4 == 0;
    cl_uint4 key;
    cl_uint a = 0;
    memcpy(key.s, s->key.k, sizeof key.s);
#define TN_CL_ARG(v)                                                                          \
    TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(k->k_range, a++, sizeof(v), &(v)))
    TN_CL_ARG(c0);
    TN_CL_ARG(key);
    TN_CL_ARG(rounds);
    TN_CL_ARG(cskip);
    TN_CL_ARG(cn);
    TN_CL_ARG(words);
    TN_CL_ARG(coff);
    TN_CL_ARG(buf);
#undef TN_CL_ARG
    TN_CL_TRY(err, "clEnqueueNDRangeKernel",
              clEnqueueNDRangeKernel(q, k->k_range, 1, NULL, &global, &k->range_local, nwait,
                                     wait, done));
    k->launches++;
    k->range_launches++;
    return TN_OK;
}

static tn_status launch(tn_cl_context *ctx, tn__cl_dev *d, const tn__cl_job *job, size_t c,
                        cl_mem buf, cl_uint nwait, const cl_event *wait, cl_event *done)
{
    const stream_job *j = job->data;
    uint64_t b0 = (uint64_t)c * j->chunk_blocks;
    uint64_t nb = j->blocks - b0 < j->chunk_blocks ? j->blocks - b0 : j->chunk_blocks;
    /* The counter wraps modulo 2^64, as in the core. */
    return tn__cl_enqueue_blocks(&ctx->err, &d->k, d->qk, j->fixed ? TN_CL_K_FIXED : TN_CL_K_KEYED,
                                 &j->s, j->s.counter + j->first_block + b0, nb, buf, nwait, wait,
                                 done);
}

/* Chunk c covers stream-relative bytes [c * CB * 8, (c + 1) * CB * 8) of the block range. */
static void span(const tn__cl_job *job, size_t c, size_t *src, size_t *len, size_t *dst)
{
    const stream_job *j = job->data;
    uint64_t lo = (uint64_t)c * j->chunk_blocks * 8, hi = lo + j->chunk_blocks * 8;
    uint64_t want_lo = j->skip, want_hi = j->skip + j->nbytes;
    uint64_t a = lo > want_lo ? lo : want_lo, b = hi < want_hi ? hi : want_hi;
    *src = (size_t)(a - lo);
    *len = (size_t)(b - a);
    *dst = (size_t)(a - want_lo);
}

/* Largest work-group unit (blocks) of the devices in the job's range. */
static size_t max_unit(const tn_cl_context *ctx, unsigned first, unsigned count)
{
    size_t u = 1;
    unsigned i;
    for (i = first; i < first + count; i++) {
        size_t ui = ctx->dev[i].k.fill_local * ctx->dev[i].k.bpw;
        if (ui > u)
            u = ui;
    }
    return u;
}

/* Through the pipeline: device buffers, read back or handed to the sink. offset + nbytes <=
 * 2^64 and nbytes <= TN_CL_PIECE. */
static tn_status pipelined(tn_cl_context *ctx, unsigned first, unsigned count, const tn_stream *s,
                           uint64_t offset, uint64_t nbytes, void *out, tn_cl_sink sink,
                           void *user)
{
    stream_job j;
    tn__cl_job job;
    uint64_t cb;
    size_t unit = max_unit(ctx, first, count), limit = tn__cl_chunk_limit(ctx, first, count);

    if (nbytes == 0)
        return TN_OK;
    j.s = *s;
    j.first_block = offset >> 3;
    j.skip = (size_t)(offset & 7);
    j.nbytes = nbytes;
    /* From the first byte's block to the last byte's (no sum that could pass 2^64). */
    j.blocks = ((offset + (nbytes - 1)) >> 3) - j.first_block + 1;
    j.fixed = tn__cl_is_fixed(&s->key);
    /* CB, the chunk in blocks: whole work-groups of the widest device (units are powers of two,
     * so every device's work-groups tile it). */
    cb = limit / 8 / unit * unit;
    if (cb == 0)
        cb = unit;
    /* Several devices (mode b): at most an equal share each, so a request smaller than
     * count chunks still reaches every device rather than all landing on the first. */
    if (count > 1) {
        uint64_t share = (j.blocks + count - 1) / count;
        share = (share + unit - 1) / unit * unit;
        if (cb > share)
            cb = share;
    }
    if (cb > j.blocks)
        cb = (j.blocks + unit - 1) / unit * unit;
    j.chunk_blocks = cb;

    memset(&job, 0, sizeof job);
    job.nchunks = (size_t)((j.blocks + cb - 1) / cb);
    job.buf_bytes = (size_t)cb * 8;
    job.launch = launch;
    job.span = span;
    job.data = &j;
    job.out = out;
    job.sink = sink;
    job.user = user;
    job.first = first;
    job.count = count;
    return tn__cl_run(ctx, &job);
}

/* Whole blocks straight into the caller's memory, for devices whose memory is host memory
 * (CPUs): a buffer over the caller's bytes (CL_MEM_USE_HOST_PTR) per chunk, so nothing is
 * copied. nblocks is a multiple of every device's work-group unit, so no work-item writes past
 * the end. */
static tn_status in_place_body(tn_cl_context *ctx, unsigned first, unsigned count,
                               const tn_stream *s, uint64_t counter, unsigned char *p,
                               uint64_t nblocks, uint64_t cb)
{
    tn__cl_kernel which = tn__cl_is_fixed(&s->key) ? TN_CL_K_FIXED : TN_CL_K_KEYED;
    tn_status st = TN_OK;
    uint64_t done;
    unsigned i, c = 0;
    for (done = 0; st == TN_OK && done < nblocks; done += cb, c++) {
        tn__cl_dev *d = &ctx->dev[first + c % count];
        uint64_t nb = nblocks - done < cb ? nblocks - done : cb;
        size_t bytes = (size_t)nb * 8;
        cl_int e;
        void *map;
        cl_mem m = clCreateBuffer(d->context, CL_MEM_USE_HOST_PTR | CL_MEM_WRITE_ONLY, bytes,
                                  p + done * 8, &e);
        if (e != CL_SUCCESS) {
            st = tn__cl_fail(&ctx->err, "clCreateBuffer", e);
            break;
        }
        st = tn__cl_enqueue_blocks(&ctx->err, &d->k, d->qk, which, s, counter + done, nb, m, 0,
                                   NULL, NULL);
        if (st == TN_OK)
            d->in_place++;
        /* Mapping is what makes the bytes the caller's again (free on a CPU device). */
        if (st == TN_OK) {
            map = clEnqueueMapBuffer(d->qk, m, CL_FALSE, CL_MAP_READ, 0, bytes, 0, NULL, NULL, &e);
            if (e != CL_SUCCESS)
                st = tn__cl_fail(&ctx->err, "clEnqueueMapBuffer", e);
            else if ((e = clEnqueueUnmapMemObject(d->qk, m, map, 0, NULL, NULL)) != CL_SUCCESS)
                st = tn__cl_fail(&ctx->err, "clEnqueueUnmapMemObject", e);
        }
        clReleaseMemObject(m); /* freed once its commands are done */
        if (st == TN_OK && (e = clFlush(d->qk)) != CL_SUCCESS)
            st = tn__cl_fail(&ctx->err, "clFlush", e);
    }
    for (i = first; i < first + count; i++) {
        cl_int e = clFinish(ctx->dev[i].qk);
        if (st == TN_OK && e != CL_SUCCESS)
            st = tn__cl_fail(&ctx->err, "clFinish", e);
    }
    return st;
}

static int all_host_unified(const tn_cl_context *ctx, unsigned first, unsigned count)
{
    unsigned i;
    for (i = first; i < first + count; i++)
        if (!ctx->dev[i].info.host_unified)
            return 0;
    return 1;
}

/* Into memory: on host-memory devices the bulk in place, head and tail (and output that cannot
 * be aligned as the devices want) through the pipeline. */
static tn_status fill(tn_cl_context *ctx, unsigned first, unsigned count, const tn_stream *s,
                      uint64_t offset, unsigned char *out, size_t nbytes)
{
    size_t unit = max_unit(ctx, first, count), head = (size_t)((8 - (offset & 7)) & 7), align = 1;
    uint64_t nblocks, cb;
    unsigned i;
    if (!all_host_unified(ctx, first, count) || head > nbytes ||
        ((uintptr_t)(out + head) & 3) != 0)
        return pipelined(ctx, first, count, s, offset, nbytes, out, NULL, NULL);
    for (i = first; i < first + count; i++) {
        if (ctx->dev[i].k.base_align > align)
            align = ctx->dev[i].k.base_align;
        if (ctx->dev[i].k.nt && align < 64)
            align = 64; /* non-temporal vector stores */
    }
    /* Start the body at the devices' base alignment when block boundaries allow it, so the
     * driver can use the memory as it is (and the kernels' aligned stores can). */
    if (((uintptr_t)(out + head) & 7) == 0 && align <= 4096)
        while (((uintptr_t)(out + head) & (align - 1)) != 0 && head + 8 <= nbytes)
            head += 8;
    if (((uintptr_t)(out + head) & (align - 1)) != 0)
        return pipelined(ctx, first, count, s, offset, nbytes, out, NULL, NULL);
    nblocks = (nbytes - head) / 8 / unit * unit;
    if (nblocks == 0)
        return pipelined(ctx, first, count, s, offset, nbytes, out, NULL, NULL);
    /* Host memory needs no chunks for room: one launch per device allocation limit. */
    cb = UINT64_MAX;
    for (i = first; i < first + count; i++)
        if (ctx->dev[i].info.max_alloc / 8 / unit * unit < cb)
            cb = ctx->dev[i].info.max_alloc / 8 / unit * unit;
    if (count > 1 && cb > (nblocks / count + unit - 1) / unit * unit)
        cb = (nblocks / count + unit - 1) / unit * unit; /* a share for every device */
    if (cb == 0)
        cb = unit;
    /* The head and tail (less than one work-group unit each) come from the C core on the host,
     * which is the device's own processor here: the same bits without two more launches and
     * waits, which cost PoCL more than the bytes are worth. */
    TN_TRY(tn_fill_bytes(s, offset, out, head, 1));
    TN_TRY(in_place_body(ctx, first, count, s, s->counter + ((offset + head) >> 3), out + head,
                         nblocks, cb));
    return tn_fill_bytes(s, offset + head + nblocks * 8, out + head + nblocks * 8,
                         nbytes - head - (size_t)nblocks * 8, 1);
}

tn_status tn__cl_prepare(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                         uint64_t offset, uint64_t nbytes, unsigned *first, unsigned *count)
{
    if (!ctx || !s)
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(s->rounds))
        return TN_ERR_ROUNDS;
    /* Bytes [offset, offset + nbytes) of a stream of 2^64 bytes: the end may be 2^64. */
    if (nbytes > 0 && offset > UINT64_MAX - (nbytes - 1))
        return TN_ERR_OVERFLOW;
    TN_TRY(tn__cl_range(ctx, device, first, count));
    /* Devices store words little-endian; a big-endian host would need swaps. */
    if (!little_endian_host())
        return TN_ERR_UNSUPPORTED;
    return TN_OK;
}

tn_status tn_cl_fill_bytes(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                           uint64_t offset, void *out, size_t nbytes)
{
    unsigned char *o = out;
    unsigned first, count;
    TN_TRY(tn__cl_prepare(ctx, device, s, offset, nbytes, &first, &count));
    if (nbytes == 0)
        return TN_OK;
    if (!out)
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__cl_ready(ctx));
    while (nbytes > 0) {
        size_t n = (uint64_t)nbytes > TN_CL_PIECE ? (size_t)TN_CL_PIECE : nbytes;
        TN_TRY(fill(ctx, first, count, s, offset, o, n));
        o += n;
        offset += n; /* wraps to 0 only after the last piece */
        nbytes -= n;
    }
    return TN_OK;
}

tn_status tn_cl_generate(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                         uint64_t offset, uint64_t nbytes, tn_cl_sink sink, void *user)
{
    unsigned first, count;
    if (!sink)
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__cl_prepare(ctx, device, s, offset, nbytes, &first, &count));
    if (nbytes == 0)
        return TN_OK;
    TN_TRY(tn__cl_ready(ctx));
    while (nbytes > 0) {
        uint64_t n = nbytes > TN_CL_PIECE ? TN_CL_PIECE : nbytes;
        TN_TRY(pipelined(ctx, first, count, s, offset, n, NULL, sink, user));
        offset += n;
        nbytes -= n;
    }
    return TN_OK;
}
