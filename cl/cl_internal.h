/* cl_internal.h - the OpenCL backend's private types and helpers; not installed. */
#ifndef TN_CL_INTERNAL_H
#define TN_CL_INTERNAL_H

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>
#include <CL/cl_ext.h>

#include "internal.h"

/* The kernel sources, embedded by cl/embed.sh in program order: teanoise_core.h first. */
typedef struct tn__cl_src {
    const char *name;
    const char *const *lines; /* NULL-terminated */
} tn__cl_src;
extern const tn__cl_src tn__cl_srcs[];
extern const unsigned tn__cl_nsrcs;

/* Device buffers per device: one is written by a kernel while the other is read back. */
#define TN_CL_SLOTS 2

/* The last failed OpenCL call of a context or program: its code and name. */
typedef struct tn__cl_err {
    cl_int code;
    const char *call;
} tn__cl_err;

/* Record a failed OpenCL call in err (may be NULL) and map its code to a status. */
tn_status tn__cl_fail(tn__cl_err *err, const char *call, cl_int code);

#define TN_CL_TRY(err, call, expr)                                                            \
    do {                                                                                      \
        cl_int tn_cl_e_ = (expr);                                                             \
        if (tn_cl_e_ != CL_SUCCESS)                                                           \
            return tn__cl_fail((err), (call), tn_cl_e_);                                      \
    } while (0)

/* Our program built for one device of one cl_context, its kernels and the geometry they were
 * built for: what every launch helper needs, whether the context is a tn_cl_context's own or a
 * caller's (tn_cl_program). */
typedef struct tn__cl_kern {
    cl_device_id id;
    cl_program program;
    cl_kernel k_fill, k_fill_fixed, k_store, k_noise, k_batch, k_range, k_words;
    unsigned bpw;       /* stream blocks per work-item (the program's TN_BPW) */
    int nt;             /* the program's TN_NT: stream kernels need 64-byte aligned output */
    size_t fill_local;  /* work-group size of the stream kernels */
    size_t noise_local; /* work-group width of the noise kernel */
    size_t range_local; /* work-group size of tn_fill_range */
    size_t base_align;  /* CL_DEVICE_MEM_BASE_ADDR_ALIGN, in bytes */
    /* Work enqueued since the build, so tests can tell which kernels and paths a call used:
     * launches of every kind, stream blocks the whole-block kernels compute, and launches of
     * tn_fill_range and of tn_fill_words. */
    uint64_t launches, blocks, range_launches, words_launches;
} tn__cl_kern;

/* Build our program for k->id in `context`: the sources embedded by cl/embed.sh (or from
 * $TEANOISE_CL_DIR), -DTN_BPW=k->bpw -DTN_NT=k->nt, then `options` (may be NULL); create the
 * kernels and pick their work-group sizes (is_cpu: the sizes for CPUs). On failure k holds what
 * was made (tn__cl_kern_release frees it). *log (may be NULL) gets the build log, malloc'd, or
 * NULL when there is none. */
tn_status tn__cl_kern_build(tn__cl_err *err, tn__cl_kern *k, cl_context context, int is_cpu,
                            const char *options, char **log);
void tn__cl_kern_release(tn__cl_kern *k);

typedef struct tn__cl_dev {
    tn_cl_device_info info;
    cl_platform_id platform;
    cl_context context;
    cl_command_queue qk; /* kernels */
    cl_command_queue qr; /* maps for read-back, a queue of its own to overlap the next kernel */
    tn__cl_kern k;       /* k.id is the device */
    cl_mem buf[TN_CL_SLOTS];
    size_t buf_bytes;         /* size of each buf; 0 before the first use */
    cl_mem desc;              /* batch launches' request table */
    size_t desc_reqs;         /* requests desc holds; 0 before the first batch */
    uint64_t in_place;        /* launches that wrote straight into the caller's memory */
} tn__cl_dev;

struct tn_cl_context {
    tn__cl_dev *dev;
    unsigned ndev;
    size_t chunk_bytes;
    int built; /* 0 not yet, 1 built, -1 failed (build_status says how) */
    tn_status build_status;
    char *build_log;
    tn__cl_err err;
};

/* A caller's program (teanoise_cl.h). */
struct tn_cl_program {
    tn__cl_kern k;       /* k.id is the caller's device */
    cl_context context;  /* the caller's, retained */
    tn_status status;    /* TN_OK, or why the creation failed (every enqueue returns it) */
    char *log;           /* the build log, or NULL */
    tn__cl_err err;
    uint64_t launch_blocks;  /* most stream blocks per launch (tests lower it) */
    uint64_t launch_samples; /* most noise samples per launch */
};

/* Every device of every platform, in list order (free with free()). No platform: n = 0. On a
 * failure *err and *call say which call failed. */
typedef struct tn__cl_ref {
    cl_platform_id platform;
    cl_device_id device;
    unsigned platform_index;
} tn__cl_ref;
tn_status tn__cl_enumerate(tn__cl_ref **refs, unsigned *n, cl_int *err, const char **call);

/* Fill info for device `index` of the list. */
tn_status tn__cl_describe(const tn__cl_ref *r, unsigned index, tn_cl_id_mode mode,
                          tn_cl_device_info *info, cl_int *err, const char **call);

/* Build every device's program on first use (or return the first build's failure). */
tn_status tn__cl_ready(tn_cl_context *ctx);

/* Make sure both device buffers of d hold at least `bytes`. */
tn_status tn__cl_buffers(tn_cl_context *ctx, tn__cl_dev *d, size_t bytes);

/* `device` of a generating call as the range of context devices it names. */
tn_status tn__cl_range(const tn_cl_context *ctx, unsigned device, unsigned *first,
                       unsigned *count);

/* The largest chunk every device in the range can take (<= ctx->chunk_bytes). */
size_t tn__cl_chunk_limit(const tn_cl_context *ctx, unsigned first, unsigned count);

/* The chunked, double-buffered pipeline. Chunk c runs on device first + c % count into one of
 * its two buffers; its bytes [src, src + len) are then mapped and copied to out + dst (direct
 * mode) or handed to sink (sink mode), in chunk order. */
typedef struct tn__cl_job tn__cl_job;
struct tn__cl_job {
    size_t nchunks;
    size_t buf_bytes; /* device buffer size every chunk fits in */
    /* Enqueue chunk c's kernel on d->qk into buf, after the events in wait; event in *done. */
    tn_status (*launch)(tn_cl_context *ctx, tn__cl_dev *d, const tn__cl_job *job, size_t c,
                        cl_mem buf, cl_uint nwait, const cl_event *wait, cl_event *done);
    void (*span)(const tn__cl_job *job, size_t c, size_t *src, size_t *len, size_t *dst);
    const void *data; /* what launch and span need */
    unsigned char *out;
    tn_cl_sink sink;
    void *user;
    unsigned first, count;
};
tn_status tn__cl_run(tn_cl_context *ctx, const tn__cl_job *job);

/* The argument checks of the stream requests (tn_cl_fill_bytes, tn_cl_generate, batches), in
 * tn_fill_bytes()'s order and with its statuses (stream, rounds, byte range), then the device;
 * the range of devices in *first, *count. */
tn_status tn__cl_prepare(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                         uint64_t offset, uint64_t nbytes, unsigned *first, unsigned *count);

/* Stream kernels: under the stream's key, under the fixed key compiled in, or the store-only
 * baseline. */
typedef enum tn__cl_kernel { TN_CL_K_KEYED, TN_CL_K_FIXED, TN_CL_K_STORE } tn__cl_kernel;

int tn__cl_is_fixed(const tn_key *key);

/* Enqueue blocks counter .. counter + nblocks - 1 (rounded up to whole work-groups) of s into
 * buf (from its byte 0) on queue q. */
tn_status tn__cl_enqueue_blocks(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q,
                                tn__cl_kernel which, const tn_stream *s, uint64_t counter,
                                uint64_t nblocks, cl_mem buf, cl_uint nwait,
                                const cl_event *wait, cl_event *done);

/* Enqueue tn_fill_words: as tn__cl_enqueue_blocks (keyed), into buf from its word woff on. */
tn_status tn__cl_enqueue_words(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q,
                               const tn_stream *s, uint64_t counter, uint64_t nblocks, cl_mem buf,
                               uint64_t woff, cl_uint nwait, const cl_event *wait,
                               cl_event *done);

/* Enqueue tn_fill_range: stream bytes [skip, skip + n) counted from byte 0 of block `counter`
 * (skip < 8) of s's key and rounds, into buf from byte `off` on, and nothing else of buf. */
tn_status tn__cl_enqueue_range(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q,
                               const tn_stream *s, uint64_t counter, unsigned skip, uint64_t n,
                               cl_mem buf, size_t off, cl_uint nwait, const cl_event *wait,
                               cl_event *done);

/* Enqueue the noise kernel for rows row0 .. row0 + rows - 1 of grid g, written as floats from
 * float out0 of buf on (row-major, g->width a row). p has passed the checks of tn_noise_fill. */
tn_status tn__cl_enqueue_noise(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q,
                               const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                               uint32_t row0, uint32_t rows, cl_mem buf, uint64_t out0,
                               cl_uint nwait, const cl_event *wait, cl_event *done);

/* Batches (cl_batch.c). A request of a batch launch as tn_fill_batch reads it: counter (lo, hi),
 * key, rounds, first work-group. */
#define TN_CL_REQ_WORDS 8

/* Enqueue one batch launch on q: requests r0 .. r0 + n - 1 of the table in desc (already
 * uploaded, or uploading on q), one kernel of `groups` work-groups writing them into buf. */
tn_status tn__cl_enqueue_batch(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q, cl_mem desc,
                               cl_uint r0, cl_uint n, size_t groups, cl_mem buf, cl_uint nwait,
                               const cl_event *wait, cl_event *done);

/* Set request i of a table: blocks from `counter` of key/rounds, from work-group `group` on. */
void tn__cl_set_req(cl_uint *req, size_t i, uint64_t counter, const tn_key *key,
                    unsigned rounds, cl_uint group);

/* Round n up to a multiple of m (m > 0); 0 when that overflows. */
static inline size_t tn__cl_round_up(size_t n, size_t m)
{
    size_t r = n % m;
    if (r == 0)
        return n;
    return n > (size_t)-1 - (m - r) ? 0 : n + (m - r);
}

#endif
