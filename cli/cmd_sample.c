/* cmd_sample.c - teagen sample: normal, exponential, uniform or integer variates as .npy, .raw
 * or raw on standard output, the same bits on the C core and on OpenCL devices. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "cli_opts.h"

/* Values generated and written per step: the file is written as it is made, so any count runs
 * in a few tens of MiB. */
#define SAMPLE_CHUNK ((size_t)1 << 21)

static void help(void)
{
    printf("usage: teagen sample normal|exponential|uniform|integer --count N -o FILE|-\n"
           "                  [--type f32|f64|i32|i64] [--mean M] [--sd S] [--lambda L]\n"
           "                  [--low A] [--high B] [--offset I] [--rounds N]\n"
           "                  [--key fixed|derived|HEX] [--seed S] [--device D] [--counter C]\n"
           "                  [--threads T] [--backend cpu|opencl|auto] [--devices all|LIST]\n"
           "                  [--format npy|raw] [--force]\n\n"
           "Values offset .. offset + N - 1 of a distribution over the TEA counter stream;\n"
           "value i depends only on (key, rounds, counter, i), so every backend, device count\n"
           "and split gives the same bits (include/teanoise.h says exactly how).\n\n"
           "  normal         --mean M (default 0), --sd S (> 0, default 1); Box-Muller\n"
           "  exponential    --lambda L (rate, > 0, default 1)\n"
           "  uniform        [--low, --high) (default [0, 1))\n"
           "  integer        --low <= v < --high (default low 0; --high is needed)\n"
           "  --type T       f32 or f64 (default f64); integers i32 or i64 (default i64)\n"
           "  --count N      values, K/M/G/T suffixes (powers of 2)\n"
           "  --offset I     index of the first value (default 0)\n"
           "  --rounds N     TEA rounds 1..64 (default 8, as for streams)\n"
           "  --key K        fixed (default), derived, or 32 hex digits; --seed, --device\n"
           "  --counter C    the stream's first block counter (default 0)\n"
           "  -o FILE        .npy (shape (N,), the type's dtype) or .raw (little-endian values)\n"
           "                 written whole, then renamed; - for standard output (raw)\n"
           "  --format F     npy or raw, whatever the name says (for -o -, /dev/stdout, FIFOs)\n"
           "  --backend B    cpu, opencl or auto (default auto); --devices as for raw\n"
           "  --force        write to stdout even when it is a terminal\n");
}

/* ---- output: the one place that writes (teagen's guarded outputs over tn_output: a temporary
 * file renamed when complete, "-" standard output) ----------------------------------------- */

typedef struct sample_out {
    tn_output *o;
    const char *path;
    cli_progress prog;
} sample_out;

static tn_status out_open(sample_out *so, const char *path)
{
    so->path = path;
    so->o = NULL;
    return cli_output_open(&so->o, path);
}

static tn_status out_write(sample_out *so, const void *data, size_t n)
{
    return tn_output_write(so->o, data, n);
}

/* Commit when ok, else abort; the exit code. A reader that went away is a quiet end. */
static int out_close(sample_out *so, int rc)
{
    tn_status st = TN_OK;
    if (rc == CLI_OK)
        st = cli_output_commit(so->o);
    else
        cli_output_abort(so->o);
    so->o = NULL;
    if (rc == CLI_OK && st != TN_OK && st != TN_ERR_NO_READER)
        rc = cli_output_fail(so->path, st);
    return rc;
}

/* ---- the command ------------------------------------------------------------------------- */

/* Values [offset, offset + count) into o, a chunk at a time, from the C core or OpenCL. */
static int generate(cli_gen *gen, unsigned threads, const tn_stream *s, const tn_dist *d,
                    uint64_t offset, uint64_t count, sample_out *o)
{
    const size_t size = tn_dist_type_size(d->type);
    size_t chunk = count < SAMPLE_CHUNK ? (size_t)count : SAMPLE_CHUNK;
    void *buf = malloc(chunk * size);
    tn_cl_context *cl = cli_gen_context(gen);
    uint64_t done = 0, total = count;
    int rc = CLI_OK;
    if (!buf)
        return cli_fail("out of memory for %lu values", (unsigned long)chunk);
    cli_progress_begin(&o->prog, "sample");
    while (count > 0 && rc == CLI_OK) {
        size_t n = count < chunk ? (size_t)count : chunk;
        tn_status st = cl ? tn_cl_fill_dist(cl, TN_CL_ALL, s, d, offset, buf, n)
                          : tn_fill_dist(s, d, offset, buf, n, threads);
        if (st != TN_OK) {
            rc = cli_status(st, "generating the values");
            break;
        }
        cli_to_le(buf, n, size);
        st = out_write(o, buf, n * size);
        if (st == TN_ERR_NO_READER)
            break; /* the reader stopped (head): a quiet end, committed as raw does */
        if (st != TN_OK)
            rc = cli_output_fail(o->path, st);
        offset += n; /* wraps to 0 only after the last value of the stream */
        count -= n;
        done += n;
        cli_progress_report(&o->prog, done, total);
    }
    cli_progress_end(&o->prog);
    free(buf);
    return rc;
}

int cmd_sample(int argc, char **argv)
{
    cli_sample_opts so;
    tn_stream s;
    const char *out;
    cli_gen *gen = NULL;
    sample_out o;
    tn_status st;
    int rc;

    rc = cli_sample_parse(argc, argv, &so, NULL);
    if (rc == CLI_HELP)
        help();
    if (rc != CLI_OK)
        return rc == CLI_HELP ? CLI_OK : rc;
    s = so.s;
    out = so.out;
    if (so.to_stdout && (rc = cli_refuse_terminal(so.force)) != CLI_OK)
        return rc;
    if ((rc = cli_resolve_key(&so.ko, &s.key)) != CLI_OK)
        return rc;
    /* The target before the devices, so that a wrong path fails at once. */
    if ((st = out_open(&o, out)) != TN_OK)
        return cli_output_fail(out, st);
    if ((rc = cli_gen_open(&gen, so.backend, so.devices, so.threads)) != CLI_OK) {
        out_close(&o, rc);
        return rc;
    }
    cli_announce();
    if (so.kind == CLI_OUT_NPY) {
        static const char *const descr[] = {"<f4", "<f8", "<i4", "<i8"};
        unsigned char head[TN_NPY_HEADER_MAX];
        size_t hl;
        if ((st = tn_npy_header(descr[so.d.type], &so.count, 1, head, &hl)) != TN_OK)
            rc = cli_status(st, "the .npy header");
        else if ((st = out_write(&o, head, hl)) != TN_OK)
            rc = cli_output_fail(out, st);
    }
    if (rc == CLI_OK)
        rc = generate(gen, so.threads, &s, &so.d, so.offset, so.count, &o);
    cli_gen_close(gen);
    return out_close(&o, rc);
}
