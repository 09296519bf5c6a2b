/* cl_disabled.c - the OpenCL API of a library built without OpenCL (WITH_OPENCL=0): every call
 * says TN_ERR_UNSUPPORTED, so programs link and can fall back to the C core. */
#include <stddef.h>

#include "teanoise.h"

int tn_cl_available(void)
{
    return 0;
}

tn_status tn_cl_list_devices(tn_cl_id_mode mode, tn_cl_device_info *out, unsigned cap,
                             unsigned *count)
{
    (void)mode;
    (void)out;
    (void)cap;
    if (count)
        *count = 0;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_context_create(tn_cl_context **out, const tn_cl_params *p)
{
    (void)p;
    if (out)
        *out = NULL;
    return TN_ERR_UNSUPPORTED;
}

/* No context can exist, so the calls below only ever see NULL or a caller's mistake. */
void tn_cl_context_free(tn_cl_context *ctx)
{
    (void)ctx;
}

tn_status tn_cl_build(tn_cl_context *ctx)
{
    (void)ctx;
    return TN_ERR_UNSUPPORTED;
}

const char *tn_cl_build_log(const tn_cl_context *ctx)
{
    (void)ctx;
    return "";
}

int tn_cl_last_error(const tn_cl_context *ctx, const char **call)
{
    (void)ctx;
    if (call)
        *call = "";
    return 0;
}

unsigned tn_cl_device_count(const tn_cl_context *ctx)
{
    (void)ctx;
    return 0;
}

tn_status tn_cl_device(const tn_cl_context *ctx, unsigned i, tn_cl_device_info *info)
{
    (void)ctx;
    (void)i;
    (void)info;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_set_chunk_bytes(tn_cl_context *ctx, size_t bytes)
{
    (void)ctx;
    (void)bytes;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_fill_bytes(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                           uint64_t offset, void *out, size_t nbytes)
{
    (void)ctx;
    (void)device;
    (void)s;
    (void)offset;
    (void)out;
    (void)nbytes;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_generate(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                         uint64_t offset, uint64_t nbytes, tn_cl_sink sink, void *user)
{
    (void)ctx;
    (void)device;
    (void)s;
    (void)offset;
    (void)nbytes;
    (void)sink;
    (void)user;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_noise_fill(tn_cl_context *ctx, unsigned device, const tn_noise_params *p,
                           tn_noise_kind kind, const tn_grid *g, float *out)
{
    (void)ctx;
    (void)device;
    (void)p;
    (void)kind;
    (void)g;
    (void)out;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_bench(tn_cl_context *ctx, unsigned device, const tn_cl_bench_params *p,
                      tn_cl_bench_result *r)
{
    (void)ctx;
    (void)device;
    (void)p;
    (void)r;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_batch_create(tn_cl_context *ctx, unsigned device, tn_cl_batch **out)
{
    (void)ctx;
    (void)device;
    if (out)
        *out = NULL;
    return TN_ERR_UNSUPPORTED;
}

void tn_cl_batch_free(tn_cl_batch *b)
{
    (void)b;
}

tn_status tn_cl_batch_add(tn_cl_batch *b, const tn_stream *s, uint64_t offset, void *out,
                          size_t nbytes)
{
    (void)b;
    (void)s;
    (void)offset;
    (void)out;
    (void)nbytes;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_batch_run(tn_cl_batch *b)
{
    (void)b;
    return TN_ERR_UNSUPPORTED;
}

/* teanoise_cl.h's functions, so the library exports the same API with OpenCL off. That header
 * needs the OpenCL headers, which such a build may lack: the handles are declared here as the
 * Khronos headers declare them (pointers to incomplete structs), so the symbols match. */
typedef struct _cl_context *tn__cl_context;
typedef struct _cl_device_id *tn__cl_device_id;
typedef struct _cl_command_queue *tn__cl_command_queue;
typedef struct _cl_mem *tn__cl_mem;
typedef struct _cl_event *tn__cl_event;
typedef struct tn_cl_program tn_cl_program;

TN_API tn_status tn_cl_program_create(tn_cl_program **out, tn__cl_context context,
                               tn__cl_device_id device, const char *options);
TN_API void tn_cl_program_free(tn_cl_program *p);
TN_API const char *tn_cl_program_build_log(const tn_cl_program *p);
TN_API int tn_cl_program_last_error(const tn_cl_program *p, const char **call);
TN_API tn_status tn_cl_enqueue_stream(tn_cl_program *p, tn__cl_command_queue queue, tn__cl_mem buf,
                               size_t buf_offset_bytes, const tn_stream *s,
                               uint64_t offset_bytes, size_t nbytes, uint32_t nwait,
                               const tn__cl_event *wait, tn__cl_event *done);
TN_API tn_status tn_cl_enqueue_u32(tn_cl_program *p, tn__cl_command_queue queue, tn__cl_mem buf,
                            size_t buf_offset_bytes, const tn_stream *s, uint64_t index, size_t n,
                            uint32_t nwait, const tn__cl_event *wait, tn__cl_event *done);
TN_API tn_status tn_cl_enqueue_noise(tn_cl_program *p, tn__cl_command_queue queue, tn__cl_mem buf,
                              size_t buf_offset_bytes, const tn_noise_params *np,
                              tn_noise_kind kind, const tn_grid *g, uint32_t nwait,
                              const tn__cl_event *wait, tn__cl_event *done);

tn_status tn_cl_program_create(tn_cl_program **out, tn__cl_context context,
                               tn__cl_device_id device, const char *options)
{
    (void)context;
    (void)device;
    (void)options;
    if (out)
        *out = NULL;
    return TN_ERR_UNSUPPORTED;
}

void tn_cl_program_free(tn_cl_program *p)
{
    (void)p;
}

const char *tn_cl_program_build_log(const tn_cl_program *p)
{
    (void)p;
    return "";
}

int tn_cl_program_last_error(const tn_cl_program *p, const char **call)
{
    (void)p;
    if (call)
        *call = "";
    return 0;
}

tn_status tn_cl_enqueue_stream(tn_cl_program *p, tn__cl_command_queue queue, tn__cl_mem buf,
                               size_t buf_offset_bytes, const tn_stream *s,
                               uint64_t offset_bytes, size_t nbytes, uint32_t nwait,
                               const tn__cl_event *wait, tn__cl_event *done)
{
    (void)p;
    (void)queue;
    (void)buf;
    (void)buf_offset_bytes;
    (void)s;
    (void)offset_bytes;
    (void)nbytes;
    (void)nwait;
    (void)wait;
    if (done)
        *done = NULL;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_enqueue_u32(tn_cl_program *p, tn__cl_command_queue queue, tn__cl_mem buf,
                            size_t buf_offset_bytes, const tn_stream *s, uint64_t index, size_t n,
                            uint32_t nwait, const tn__cl_event *wait, tn__cl_event *done)
{
    (void)p;
    (void)queue;
    (void)buf;
    (void)buf_offset_bytes;
    (void)s;
    (void)index;
    (void)n;
    (void)nwait;
    (void)wait;
    if (done)
        *done = NULL;
    return TN_ERR_UNSUPPORTED;
}

tn_status tn_cl_enqueue_noise(tn_cl_program *p, tn__cl_command_queue queue, tn__cl_mem buf,
                              size_t buf_offset_bytes, const tn_noise_params *np,
                              tn_noise_kind kind, const tn_grid *g, uint32_t nwait,
                              const tn__cl_event *wait, tn__cl_event *done)
{
    (void)p;
    (void)queue;
    (void)buf;
    (void)buf_offset_bytes;
    (void)np;
    (void)kind;
    (void)g;
    (void)nwait;
    (void)wait;
    if (done)
        *done = NULL;
    return TN_ERR_UNSUPPORTED;
}
