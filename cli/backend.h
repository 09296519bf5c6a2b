/* backend.h - the generator behind `teagen raw` and `teagen noise`: the C core or OpenCL
 * devices, chosen by --backend cpu|opencl|auto and --devices all|LIST. The subcommands see only
 * this interface; backend.c holds the dispatch. */
#ifndef TN_CLI_BACKEND_H
#define TN_CLI_BACKEND_H

#include "teanoise.h"

typedef struct cli_gen cli_gen;

/* Bytes the C core computes per call, and the buffer of a stream on the C core (4 MiB). */
#define CLI_CHUNK ((size_t)4 << 20)

/* Open a generator. backend: "cpu", "opencl" or "auto"; devices: "all" (the default) or a
 * comma-separated list of device indices as `teagen devices` lists them, each at most once.
 * opencl uses the listed devices, or every device for "all". auto uses exactly the listed
 * devices (failing as opencl does when one is missing), or for "all" the GPUs and accelerators
 * when there are any, else the C core. A list with --backend cpu is a usage error. threads: C
 * core threads (0 = all cores). Returns 0, or an exit code after printing the reason in one
 * line (2 for bad option values, 1 for runtime failures). */
int cli_gen_open(cli_gen **out, const char *backend, const char *devices, unsigned threads);

/* Name of the backend in use, for messages ("cpu" or "opencl"). */
const char *cli_gen_name(const cli_gen *g);

/* Bytes [offset, offset + nbytes) of the stream (the canonical layout; identical for every
 * backend and device count) handed to sink in order, a piece at a time; nbytes 0 is endless: up
 * to the stream's last byte (2^64 - 1), so in practice until sink fails. OpenCL: through
 * tn_cl_generate over every opened device (mode b), so the devices compute the next chunks
 * while sink writes one; the C core: tn_fill_bytes in CLI_CHUNK pieces. A status other than
 * TN_OK from sink stops the stream and is returned. */
tn_status cli_gen_stream(cli_gen *g, const tn_stream *s, uint64_t offset, uint64_t nbytes,
                         tn_cl_sink sink, void *user);

/* A noise image, identical to tn_noise_fill(); the C core reports its progress (in samples) to
 * progress, which may be NULL. */
tn_status cli_gen_noise(cli_gen *g, const tn_noise_params *p, tn_noise_kind kind,
                        const tn_grid *grid, float *out, const tn_progress *progress);

/* Mode (a), OpenCL only (TN_ERR_UNSUPPORTED on the C core): the opened devices, device i's
 * description, and a stream from device i alone, as cli_gen_stream. */
unsigned cli_gen_devices(const cli_gen *g);
tn_status cli_gen_device_info(const cli_gen *g, unsigned i, tn_cl_device_info *info);
tn_status cli_gen_device_stream(cli_gen *g, unsigned i, const tn_stream *s, uint64_t offset,
                                uint64_t nbytes, tn_cl_sink sink, void *user);

/* The OpenCL context in use, NULL on the C core (for tests that check which devices ran). */
tn_cl_context *cli_gen_context(const cli_gen *g);

/* teagen raw --per-device PREFIX (cmd_raw_devices.c): one file per device, PREFIX<index>.bin
 * with the device's list index, each the stream under tn_generate_key(ik, d0, seed) of that
 * device; ik is the fixed key or --key HEX. bytes > 0. Returns the exit code. */
struct cli_keyopt;
int cli_raw_per_device(const char *prefix, const char *backend, const char *devices,
                       const struct cli_keyopt *ko, const tn_stream *s, uint64_t bytes);

void cli_gen_close(cli_gen *g);

#endif
