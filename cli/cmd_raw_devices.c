/* cmd_raw_devices.c - teagen raw --per-device: the paper's mode, one stream per device, each
 * under the key derived from that device's identifier, into PREFIX<index>.bin. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "cli.h"

/* The input key of the derivation, and the seed. Returns 0 or an exit code. */
static int resolve(const cli_keyopt *ko, tn_key *ik, uint32_t *seed)
{
    if (ko->have_device)
        return cli_usage("--per-device: each device's identifier is its own; drop --device");
    if (!ko->key || strcmp(ko->key, "derived") == 0)
        *ik = TN_KEY_FIXED;
    else if (strcmp(ko->key, "fixed") == 0)
        return cli_usage("--per-device derives a key per device: use --key derived (the default)"
                         " or --key HEX for the input key");
    else if (tn_key_parse(ko->key, ik) != TN_OK)
        return cli_usage("--key: expected fixed, derived or 32 hex digits, got '%s'", ko->key);
    if (ko->have_seed) {
        *seed = ko->seed;
        return CLI_OK;
    }
    return cli_os_seed(seed);
}

/* The sink of a device's stream: its output file; a write error is kept to be reported. */
typedef struct file_sink {
    tn_output *out;
    tn_status write_st;
} file_sink;

static tn_status to_file(void *user, const void *data, size_t n)
{
    file_sink *f = user;
    f->write_st = tn_output_write(f->out, data, n);
    return f->write_st;
}

/* Device i's stream into its file, written whole and renamed, or nothing. The device computes
 * the next chunks while one is written. */
static int one_device(cli_gen *g, unsigned i, const char *prefix, const tn_key *ik,
                      uint32_t seed, const tn_stream *base, uint64_t bytes)
{
    tn_cl_device_info info;
    tn_stream s = *base;
    tn_output *out = NULL;
    file_sink f;
    char path[4096], hex[33];
    tn_status st = cli_gen_device_info(g, i, &info);
    if (st != TN_OK)
        return cli_status(st, "OpenCL device");
    if ((size_t)snprintf(path, sizeof path, "%s%u.bin", prefix, info.index) >= sizeof path)
        return cli_usage("--per-device: prefix too long");
    s.key = tn_generate_key(*ik, info.d0, seed);
    tn_key_format(&s.key, hex);
    if ((st = cli_output_open(&out, path)) != TN_OK)
        return cli_output_fail(path, st);
    f.out = out;
    f.write_st = TN_OK;
    st = cli_gen_device_stream(g, i, &s, 0, bytes, to_file, &f);
    if (st != TN_OK) {
        cli_output_abort(out);
        if (f.write_st != TN_OK)
            return cli_output_fail(path, f.write_st);
        return cli_status(st, "generating the stream");
    }
    if ((st = cli_output_commit(out)) != TN_OK)
        return cli_output_fail(path, st);
    cli_note("%s: device %u (%s), d0 0x%08lx, key %s", path, info.index, info.identity,
             (unsigned long)info.d0, hex);
    return CLI_OK;
}

int cli_raw_per_device(const char *prefix, const char *backend, const char *devices,
                       const cli_keyopt *ko, const tn_stream *s, uint64_t bytes)
{
    cli_gen *g = NULL;
    tn_key ik;
    uint32_t seed = 0;
    unsigned i, n;
    int rc;
    if (!*prefix)
        return cli_usage("--per-device: empty prefix");
    if (bytes == 0)
        return cli_usage("--per-device writes files: give --bytes");
    if (backend && strcmp(backend, "cpu") == 0)
        return cli_usage("--per-device runs on OpenCL devices, not --backend cpu");
    if ((rc = resolve(ko, &ik, &seed)) != CLI_OK)
        return rc;
    /* Every named (or every) OpenCL device, whatever auto would pick for one stream. */
    if ((rc = cli_gen_open(&g, "opencl", devices, 0)) != CLI_OK)
        return rc;
    /* Said only once the devices are open, so a failed set-up stays one line. */
    if (!ko->have_seed)
        cli_note("per-device keys: seed %lu (from the OS; repeat with --seed %lu)",
                 (unsigned long)seed, (unsigned long)seed);
    n = cli_gen_devices(g);
    for (i = 0; i < n && rc == CLI_OK; i++)
        rc = one_device(g, i, prefix, &ik, seed, s, bytes);
    cli_gen_close(g);
    return rc;
}
