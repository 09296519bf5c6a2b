/* stream.c - counter-mode streams: words, bytes, floats and doubles, on all cores. */
#include <string.h>

#include "internal.h"
#include "isa.h"

/* Small conversions go through a buffer of this many blocks. */
#define TN_TILE 64
/* Each thread task covers this many words (256 KiB): big enough to amortise, small enough to
 * balance two to hundreds of threads. */
#define TN_TASK_WORDS ((size_t)1 << 16)
/* Fills from this size (64 MiB) on bypass the caches: they would only evict useful data. */
#define TN_NT_WORDS ((size_t)1 << 24)

float tn_u32_to_float(uint32_t w)
{
    return tn_core_u32_to_f32(w);
}

double tn_u64_to_double(uint64_t w)
{
    return (double)(w >> 11) * 0x1p-53;
}

uint32_t tn_stream_word(const tn_stream *s, uint64_t index)
{
    /* No status to return here: rounds out of 1..64 are clamped, as the noise point functions
     * do, and a NULL stream gives 0. */
    unsigned r;
    if (!s)
        return 0;
    r = s->rounds < TN_ROUNDS_MIN ? TN_ROUNDS_MIN
                 : s->rounds > TN_ROUNDS_MAX ? TN_ROUNDS_MAX
                                             : s->rounds;
    tn_core_pair p = tn_core_block(s->counter + (index >> 1), tn__ckey(&s->key), r);
    return (index & 1) ? p.y : p.x;
}

static void scalar_blocks(uint32_t *out, uint64_t c, size_t nb, tn_core_key k, unsigned rounds)
{
    size_t i;
    for (i = 0; i < nb; i++) {
        tn_core_pair p = tn_core_block(c + i, k, rounds);
        out[2 * i] = p.x;
        out[2 * i + 1] = p.y;
    }
}

/* nb whole blocks starting at counter c into out (2 * nb words), by the active variant's kernel
 * in whole steps that keep the low counter word from wrapping, the rest one block at a time.
 * nt: the output is too large for the caches, so write around them where the processor allows
 * (streaming stores need 64-byte alignment: reached with single blocks when out is
 * block-aligned, else the stores go through the caches). */
static void blocks(uint32_t *out, uint64_t c, size_t nb, tn_core_key k, unsigned rounds, int nt)
{
    const tn__kern *kv = tn__kern_active();
    size_t sb = kv ? kv->stream_step_blocks() : 0;
    if (((uintptr_t)out & 7) != 0)
        nt = 0;
    while (kv && nb >= sb) {
        uint32_t lo = (uint32_t)c;
        uint64_t room = ((uint64_t)UINT32_MAX - lo + 1) / sb;
        size_t steps = nb / sb < room ? nb / sb : (size_t)room, head;
        if (nt && ((uintptr_t)out & 63) != 0) {
            head = (64 - ((uintptr_t)out & 63)) / 8;
            scalar_blocks(out, c, head, k, rounds);
        } else if (steps == 0) {
            /* Up to the wrap of the low word, then steps again. */
            head = (size_t)((uint64_t)UINT32_MAX - lo + 1);
            if (head > nb)
                head = nb;
            scalar_blocks(out, c, head, k, rounds);
        } else {
            kv->stream_steps(out, lo, (uint32_t)(c >> 32), steps, k, rounds, nt);
            head = steps * sb;
        }
        out += 2 * head;
        c += head;
        nb -= head;
    }
    scalar_blocks(out, c, nb, k, rounds);
}

/* Words [w, w + n) of the stream starting at block c0, single-threaded. */
static void words(uint32_t *out, uint64_t c0, uint64_t w, size_t n, tn_core_key k,
                  unsigned rounds, int nt)
{
    if (n == 0)
        return;
    if (w & 1) { /* odd start: the second word of a block */
        out[0] = tn_core_block(c0 + (w >> 1), k, rounds).y;
        out++;
        w++;
        n--;
    }
    blocks(out, c0 + (w >> 1), n >> 1, k, rounds, nt);
    if (n & 1)
        out[n - 1] = tn_core_block(c0 + ((w + n - 1) >> 1), k, rounds).x;
}

/* A request over items [offset, offset + n) of a stream, for the threads' tasks: tn_fill_u32's
 * words (nt: with non-temporal stores). */
typedef struct range_job {
    tn_core_key key;
    unsigned rounds;
    uint64_t c0, offset;
    void *out;
    size_t n;
    int nt;
} range_job;

static range_job range_job_of(const tn_stream *s, uint64_t offset, void *out, size_t n)
{
    range_job j;
    j.key = tn__ckey(&s->key);
    j.rounds = s->rounds;
    j.c0 = s->counter;
    j.offset = offset;
    j.out = out;
    j.n = n;
    j.nt = 0;
    return j;
}

static void fill_task(void *ctx, size_t task)
{
    const range_job *j = ctx;
    size_t begin = task * TN_TASK_WORDS;
    size_t len = j->n - begin < TN_TASK_WORDS ? j->n - begin : TN_TASK_WORDS;
    words((uint32_t *)j->out + begin, j->c0, j->offset + begin, len, j->key, j->rounds, j->nt);
}

/* A request for items [offset, offset + n) of a stream of 2^64 items (words, bytes or doubles)
 * of `size` bytes each into out (tn__range_fits); out may be NULL only when n is 0. */
static tn_status check_request(const tn_stream *s, uint64_t offset, size_t n, size_t size,
                               const void *out)
{
    if (!s)
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(s->rounds))
        return TN_ERR_ROUNDS;
    if (!tn__range_fits(offset, n, size))
        return TN_ERR_OVERFLOW;
    return n > 0 && !out ? TN_ERR_INVALID_ARGUMENT : TN_OK;
}

tn_status tn_fill_u32(const tn_stream *s, uint64_t offset, uint32_t *out, size_t n,
                      unsigned threads)
{
    range_job j;
    TN_TRY(check_request(s, offset, n, sizeof(uint32_t), out));
    if (n == 0)
        return TN_OK;
    j = range_job_of(s, offset, out, n);
    j.nt = n >= TN_NT_WORDS;
    tn__parallel(threads, (n + TN_TASK_WORDS - 1) / TN_TASK_WORDS, fill_task, &j);
    return TN_OK;
}

static int little_endian(void)
{
    const uint32_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

static void to_le(uint32_t *w, size_t n)
{
    size_t i;
    if (little_endian())
        return;
    for (i = 0; i < n; i++) {
        uint32_t x = w[i];
        unsigned char b[4];
        b[0] = (unsigned char)x;
        b[1] = (unsigned char)(x >> 8);
        b[2] = (unsigned char)(x >> 16);
        b[3] = (unsigned char)(x >> 24);
        memcpy(&w[i], b, 4);
    }
}

/* Bytes [from, from + len) of the stream, from the words that cover them, via a small buffer. */
static void bytes_small(const tn_stream *s, uint64_t from, unsigned char *out, size_t len)
{
    uint32_t tmp[2 * TN_TILE];
    while (len > 0) {
        uint64_t w = from >> 2;
        size_t skip = (size_t)(from & 3);
        size_t nw = (skip + len + 3) / 4;
        size_t take;
        if (nw > 2 * TN_TILE)
            nw = 2 * TN_TILE;
        take = nw * 4 - skip;
        if (take > len)
            take = len;
        words(tmp, s->counter, w, nw, tn__ckey(&s->key), s->rounds, 0);
        to_le(tmp, nw);
        memcpy(out, (unsigned char *)tmp + skip, take);
        out += take;
        from += take;
        len -= take;
    }
}

tn_status tn_fill_bytes(const tn_stream *s, uint64_t offset, void *out, size_t nbytes,
                        unsigned threads)
{
    unsigned char *o = out;
    size_t head, mid;
    TN_TRY(check_request(s, offset, nbytes, 1, out));
    if (nbytes == 0)
        return TN_OK;
    /* Head bytes up to a word boundary of the stream. */
    head = (size_t)((4 - (offset & 3)) & 3);
    if (head > nbytes)
        head = nbytes;
    bytes_small(s, offset, o, head);
    o += head;
    offset += head;
    nbytes -= head;
    mid = nbytes / 4;
    if (mid > 0) {
        if (((uintptr_t)o & 3) == 0) {
            TN_TRY(tn_fill_u32(s, offset >> 2, (uint32_t *)(void *)o, mid, threads));
            to_le((uint32_t *)(void *)o, mid);
        } else {
            bytes_small(s, offset, o, mid * 4);
        }
        o += mid * 4;
        offset += (uint64_t)mid * 4;
        nbytes -= mid * 4;
    }
    bytes_small(s, offset, o, nbytes);
    return TN_OK;
}

/* Floats and doubles are the uniform distribution on [0, 1) of tn_fill_dist, bit for bit:
 * 0 + u * 1 is u, and u never exceeds the largest value below 1 that caps it; so they take the
 * distributions' vector kernel, which converts a tile of blocks while it is in L1. */
static tn_status convert(const tn_stream *s, uint64_t offset, void *out, size_t n,
                         unsigned threads, int dbl)
{
    tn_dist d;
    TN_TRY(check_request(s, offset, n, dbl ? sizeof(double) : sizeof(float), out));
    if (n == 0)
        return TN_OK;
    d = tn_dist_make(TN_DIST_UNIFORM, dbl ? TN_TYPE_F64 : TN_TYPE_F32, 0.0, 1.0);
    return tn_fill_dist(s, &d, offset, out, n, threads);
}

tn_status tn_fill_float(const tn_stream *s, uint64_t offset, float *out, size_t n,
                        unsigned threads)
{
    return convert(s, offset, out, n, threads, 0);
}

tn_status tn_fill_double(const tn_stream *s, uint64_t offset, double *out, size_t n,
                         unsigned threads)
{
    return convert(s, offset, out, n, threads, 1);
}
