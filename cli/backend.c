/* backend.c - the generator behind raw and noise: dispatch between the C core and OpenCL. */
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "cli.h"

#define CLI_MAX_DEVICES 64

/* An endless stream is generated in spans this long (1 TiB): each is one generating call, so
 * the devices' pipeline drains and refills only once per span. */
#define CLI_SPAN ((uint64_t)1 << 40)

struct cli_gen {
    unsigned threads;
    tn_cl_context *cl;  /* NULL: the C core */
    unsigned char *buf; /* the C core's CLI_CHUNK buffer, made on first use */
};

/* --devices: "all" (n = 0) or comma-separated list indices, each once. Returns 0 or an exit
 * code. */
static int parse_devices(const char *text, unsigned *idx, unsigned *n)
{
    const char *p = text;
    unsigned i;
    *n = 0;
    if (!text || strcmp(text, "all") == 0)
        return CLI_OK;
    if (!*text) /* not "all": an empty list is a mistake, e.g. an unset shell variable */
        return cli_usage("--devices: expected all or indices like 0,1, got ''");
    while (*p) {
        char item[16];
        size_t len = strcspn(p, ",");
        if (len == 0 || len >= sizeof item || *n == CLI_MAX_DEVICES)
            return cli_usage("--devices: expected all or indices like 0,1, got '%s'", text);
        memcpy(item, p, len);
        item[len] = '\0';
        if (cli_parse_uint(item, 0, 65535, &idx[*n]))
            return cli_usage("--devices: expected all or indices like 0,1, got '%s'", text);
        for (i = 0; i < *n; i++)
            if (idx[i] == idx[*n])
                return cli_usage("--devices: device %u listed twice", idx[*n]);
        (*n)++;
        p += len;
        if (*p == ',' && *++p == '\0')
            return cli_usage("--devices: expected all or indices like 0,1, got '%s'", text);
    }
    return CLI_OK;
}

/* The GPUs and accelerators: what auto uses (a CPU device runs on the cores the C core uses
 * already, and pays a kernel build on every run). */
static unsigned accelerators(unsigned *idx)
{
    tn_cl_device_info info[CLI_MAX_DEVICES];
    unsigned n = 0, i, k = 0;
    if (tn_cl_list_devices(TN_CL_IDS_AUTO, info, CLI_MAX_DEVICES, &n) != TN_OK)
        return 0;
    for (i = 0; i < n && i < CLI_MAX_DEVICES; i++)
        if (!info[i].is_cpu)
            idx[k++] = i;
    return k;
}

/* Named devices must all be in the list: a usage error naming the first that is not. */
static int check_named(const unsigned *idx, unsigned n)
{
    unsigned count = 0, i;
    tn_status st = tn_cl_list_devices(TN_CL_IDS_AUTO, NULL, 0, &count);
    if (st == TN_ERR_UNSUPPORTED)
        return cli_fail("--devices: this teagen was built without OpenCL");
    if (st != TN_OK)
        return cli_status(st, "listing OpenCL devices");
    for (i = 0; i < n; i++) {
        if (idx[i] >= count && count == 0)
            return cli_usage("--devices: no OpenCL device %u (no OpenCL platform or device found)",
                             idx[i]);
        if (idx[i] >= count)
            return cli_usage("--devices: no OpenCL device %u (there are %u; teagen devices lists "
                             "them)",
                             idx[i], count);
    }
    return CLI_OK;
}

/* Open and build the OpenCL devices; with `quiet`, report nothing and return -1 when OpenCL is
 * simply not there (auto falls back to the C core). */
static int open_cl(cli_gen *g, const unsigned *idx, unsigned n, int quiet)
{
    tn_cl_params p;
    tn_status st;
    int rc;
    if (n > 0 && !quiet && (rc = check_named(idx, n)) != CLI_OK)
        return rc;
    tn_cl_params_default(&p);
    p.devices = n ? idx : NULL;
    p.ndevices = n;
    st = tn_cl_context_create(&g->cl, &p);
    if (st == TN_OK)
        st = tn_cl_build(g->cl);
    if (st == TN_OK)
        return CLI_OK;
    if (quiet && (st == TN_ERR_NO_DEVICE || st == TN_ERR_UNSUPPORTED)) {
        tn_cl_context_free(g->cl);
        g->cl = NULL;
        return -1;
    }
    {
        const char *call;
        int code = tn_cl_last_error(g->cl, &call);
        if (st == TN_ERR_UNSUPPORTED)
            rc = cli_fail("--backend opencl: this teagen was built without OpenCL");
        else if (st == TN_ERR_NO_DEVICE && n > 0)
            rc = cli_fail("--devices: an OpenCL device named is not available");
        else if (st == TN_ERR_NO_DEVICE)
            rc = cli_fail("--backend opencl: no OpenCL platform or device found");
        else if (st == TN_ERR_CL_BUILD) {
            /* The log is what the user needs, after the one-line error. */
            rc = cli_fail("OpenCL kernel build failed; the compiler's log follows");
            fprintf(stderr, "%s\n", tn_cl_build_log(g->cl));
        } else if (code)
            rc = cli_fail("OpenCL: %s failed: %s", call, tn_cl_error_name(code));
        else
            rc = cli_status(st, "OpenCL");
        tn_cl_context_free(g->cl);
        g->cl = NULL;
        return rc;
    }
}

int cli_gen_open(cli_gen **out, const char *backend, const char *devices, unsigned threads)
{
    cli_gen *g;
    const char *b = backend ? backend : "auto";
    unsigned idx[CLI_MAX_DEVICES], n = 0;
    int rc = CLI_OK;
    *out = NULL;
    if (strcmp(b, "cpu") != 0 && strcmp(b, "opencl") != 0 && strcmp(b, "auto") != 0)
        return cli_usage("--backend: expected cpu, opencl or auto, got '%s'", b);
    if ((rc = parse_devices(devices, idx, &n)) != CLI_OK)
        return rc;
    if (n > 0 && strcmp(b, "cpu") == 0)
        return cli_usage("--devices names OpenCL devices; it does not apply to --backend cpu");
    g = calloc(1, sizeof *g);
    if (!g)
        return cli_fail("out of memory");
    g->threads = threads;
    if (strcmp(b, "opencl") == 0 || (strcmp(b, "auto") == 0 && n > 0)) {
        /* Named devices are used as named, or the run fails. */
        rc = open_cl(g, idx, n, 0);
    } else if (strcmp(b, "auto") == 0) {
        n = accelerators(idx);
        rc = n ? open_cl(g, idx, n, 1) : CLI_OK;
        if (rc == -1)
            rc = CLI_OK;
    }
    if (rc != CLI_OK) {
        free(g);
        return rc;
    }
    *out = g;
    return CLI_OK;
}

const char *cli_gen_name(const cli_gen *g)
{
    return g->cl ? "opencl" : "cpu";
}

/* One bounded span: on OpenCL a single generating call (device, or TN_CL_ALL); on the C core
 * CLI_CHUNK pieces. */
static tn_status span(cli_gen *g, unsigned device, const tn_stream *s, uint64_t offset,
                      uint64_t nbytes, tn_cl_sink sink, void *user)
{
    if (g->cl)
        return tn_cl_generate(g->cl, device, s, offset, nbytes, sink, user);
    if (device != TN_CL_ALL)
        return TN_ERR_UNSUPPORTED;
    if (!g->buf && !(g->buf = malloc(CLI_CHUNK)))
        return TN_ERR_NOMEM;
    while (nbytes > 0) {
        size_t n = nbytes < CLI_CHUNK ? (size_t)nbytes : CLI_CHUNK;
        tn_status st = tn_fill_bytes(s, offset, g->buf, n, g->threads);
        if (st == TN_OK)
            st = sink(user, g->buf, n);
        if (st != TN_OK)
            return st;
        offset += n; /* wraps to 0 only after the stream's last byte */
        nbytes -= n;
    }
    return TN_OK;
}

static tn_status stream(cli_gen *g, unsigned device, const tn_stream *s, uint64_t offset,
                        uint64_t nbytes, tn_cl_sink sink, void *user)
{
    if (!s || !sink)
        return TN_ERR_INVALID_ARGUMENT;
    if (nbytes > 0) {
        /* Past byte 2^64: refused before anything is written, on either backend. */
        if (offset > UINT64_MAX - (nbytes - 1))
            return TN_ERR_OVERFLOW;
        return span(g, device, s, offset, nbytes, sink, user);
    }
    for (;;) {
        uint64_t after = UINT64_MAX - offset; /* bytes after the one at offset */
        uint64_t n = after >= CLI_SPAN - 1 ? CLI_SPAN : after + 1;
        tn_status st = span(g, device, s, offset, n, sink, user);
        if (st != TN_OK)
            return st;
        if (n == after + 1)
            return TN_OK; /* the stream's last byte went out */
        offset += n;
    }
}

tn_status cli_gen_stream(cli_gen *g, const tn_stream *s, uint64_t offset, uint64_t nbytes,
                         tn_cl_sink sink, void *user)
{
    return stream(g, TN_CL_ALL, s, offset, nbytes, sink, user);
}

tn_status cli_gen_noise(cli_gen *g, const tn_noise_params *p, tn_noise_kind kind,
                        const tn_grid *grid, float *out, const tn_progress *progress)
{
    if (g->cl)
        return tn_cl_noise_fill(g->cl, TN_CL_ALL, p, kind, grid, out);
    return tn_noise_fill_progress(p, kind, grid, out, g->threads, progress);
}

unsigned cli_gen_devices(const cli_gen *g)
{
    return g->cl ? tn_cl_device_count(g->cl) : 0;
}

tn_status cli_gen_device_info(const cli_gen *g, unsigned i, tn_cl_device_info *info)
{
    return g->cl ? tn_cl_device(g->cl, i, info) : TN_ERR_UNSUPPORTED;
}

tn_status cli_gen_device_stream(cli_gen *g, unsigned i, const tn_stream *s, uint64_t offset,
                                uint64_t nbytes, tn_cl_sink sink, void *user)
{
    if (!g->cl || i == TN_CL_ALL)
        return TN_ERR_UNSUPPORTED;
    return stream(g, i, s, offset, nbytes, sink, user);
}

tn_cl_context *cli_gen_context(const cli_gen *g)
{
    return g->cl;
}

void cli_gen_close(cli_gen *g)
{
    if (!g)
        return;
    tn_cl_context_free(g->cl);
    free(g->buf);
    free(g);
}
