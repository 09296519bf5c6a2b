/* cmd_raw.c - teagen raw: a counter-mode stream as raw little-endian bytes. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "backend.h"
#include "cli_opts.h"

static void help(void)
{
    printf("usage: teagen raw [--rounds N] [--key fixed|derived|HEX] [--seed S] [--device D]\n"
           "                  [--counter C] [--bytes N] [--threads T] [-o FILE|-]\n"
           "                  [--backend cpu|opencl|auto] [--devices all|LIST] [--force]\n"
           "       teagen raw --per-device PREFIX --bytes N [--seed S] [--key HEX] [--rounds N]\n"
           "                  [--counter C] [--devices all|LIST]\n\n"
           "Write the TEA counter-mode stream: block c = TEA((c mod 2^32, c div 2^32), key) gives\n"
           "two little-endian 32-bit words. Without --bytes it streams until the reader stops,\n"
           "e.g. teagen raw | dieharder -g 200 -a; a reader that stops ends it with status 0.\n\n"
           "  --rounds N     TEA rounds 1..64 (default 8: counter-mode TEA passes TestU01 Crush\n"
           "                 from 6 rounds and fails it at 5, so 8 keeps a margin; noise uses 4,\n"
           "                 where only the look matters)\n"
           "  --key K        fixed (Zafar et al.'s key, default), derived, or 32 hex digits\n"
           "  --seed S       32-bit seed of the derived key (default: one from the OS, printed)\n"
           "  --device D     device identifier of the derived key (default 0)\n"
           "  --counter C    first block counter (default 0)\n"
           "  --bytes N      stop after N bytes; K, M, G, T suffixes (powers of 2)\n"
           "  --threads T    C core threads (default: all cores)\n"
           "  -o FILE        output file (written whole, then renamed; links are followed;\n"
           "                 devices, FIFOs and /dev/stdout are written in place); default -:\n"
           "                 stdout, which must not be a terminal unless --force\n"
           "  --backend B    cpu, opencl or auto (default auto)\n"
           "  --devices L    OpenCL devices: all or indices like 0,1 (see teagen devices)\n"
           "  --per-device P one stream per OpenCL device into P<index>.bin, each under the key\n"
           "                 derived from that device's identifier and --seed (needs --bytes)\n"
           "  --force        write to stdout even when it is a terminal\n");
}

/* Where the stream goes: the output file, or standard output; what went wrong writing. */
typedef struct raw_sink {
    tn_output *file; /* NULL: standard output */
    tn_status file_st;
    int err;     /* errno of a failed write to standard output */
    int stopped; /* the reader went away (EPIPE): a quiet end */
    cli_progress *prog; /* bytes written, of total (NULL: none) */
    uint64_t done, total;
} raw_sink;

static int write_all(int fd, const unsigned char *buf, size_t n);

static tn_status raw_write(void *user, const void *data, size_t n)
{
    raw_sink *o = user;
    if (o->file) {
        o->file_st = tn_output_write(o->file, data, n);
        if (o->file_st == TN_ERR_NO_READER) /* a FIFO's reader stopped, as head does */
            o->stopped = 1;
        if (o->file_st == TN_OK && o->prog) {
            o->done += n;
            cli_progress_report(o->prog, o->done, o->total);
        }
        return o->file_st;
    }
    o->err = write_all(STDOUT_FILENO, data, n);
    if (o->err == EPIPE)
        o->stopped = 1;
    return o->err ? TN_ERR_IO : TN_OK;
}

/* Write all of buf to fd; returns 0, or errno. */
static int write_all(int fd, const unsigned char *buf, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, buf, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return errno;
        }
        buf += w;
        n -= (size_t)w;
    }
    return 0;
}

int cmd_raw(int argc, char **argv)
{
    cli_raw_opts ro;
    tn_stream s;
    uint64_t bytes;
    int have_bytes, rc = CLI_OK;
    const char *out;
    cli_gen *gen = NULL;
    tn_output *file = NULL;
    raw_sink sink = {NULL, TN_OK, 0, 0, NULL, 0, 0};
    cli_progress prog;
    tn_status st;
    int to_file;

    rc = cli_raw_parse(argc, argv, &ro, NULL);
    if (rc == CLI_HELP)
        help();
    if (rc != CLI_OK)
        return rc == CLI_HELP ? CLI_OK : rc;
    rc = CLI_OK;
    s = ro.s;
    out = ro.out;
    bytes = ro.bytes;
    have_bytes = ro.have_bytes;
    to_file = out && strcmp(out, "-") != 0;
    if (ro.per_device) { /* its own files, not stdout */
        if (out)
            return cli_usage("--per-device names its own files; drop -o");
        return cli_raw_per_device(ro.per_device, ro.backend, ro.devices, &ro.ko, &s, bytes);
    }
    if (!have_bytes) {
        /* An endless stream into a regular file would only stop when the disk is full. */
        struct stat st;
        int regular = to_file ? (stat(out, &st) != 0 || S_ISREG(st.st_mode))
                              : (fstat(STDOUT_FILENO, &st) == 0 && S_ISREG(st.st_mode));
        if (regular)
            return cli_usage("raw: an endless stream cannot go to a regular file; give --bytes");
    }
    if (!to_file && (rc = cli_refuse_terminal(ro.force)) != CLI_OK)
        return rc;
    if ((rc = cli_resolve_key(&ro.ko, &s.key)) != CLI_OK)
        return rc;
    /* The target before the devices, so that a wrong path fails at once. */
    if (to_file && (st = cli_output_open(&file, out)) != TN_OK)
        return cli_output_fail(out, st);
    if ((rc = cli_gen_open(&gen, ro.backend, ro.devices, ro.threads)) != CLI_OK) {
        cli_output_abort(file);
        return rc;
    }
    if (to_file) {
        sink.file = file;
        if (have_bytes) {
            cli_progress_begin(&prog, "raw");
            sink.prog = &prog;
            sink.total = bytes;
        }
    }
    cli_announce();
    /* Without --bytes (0): endless, until the reader stops. The OpenCL devices compute the next
     * chunks while one is written. A reader that stops (head, dieharder) ends the run quietly:
     * SIGPIPE is ignored, so that shows as EPIPE. */
    st = cli_gen_stream(gen, &s, 0, have_bytes ? bytes : 0, raw_write, &sink);
    if (sink.prog)
        cli_progress_end(sink.prog);
    if (st != TN_OK && !sink.stopped) {
        if (sink.file_st != TN_OK)
            rc = cli_output_fail(out, sink.file_st);
        else if (sink.err)
            rc = cli_fail("standard output: %s", cli_strerror(sink.err));
        else
            rc = cli_status(st, "generating the stream");
    }
    if (to_file) {
        if (rc == CLI_OK && !sink.stopped) {
            st = cli_output_commit(file);
            if (st != TN_OK && st != TN_ERR_NO_READER)
                rc = cli_output_fail(out, st);
        } else {
            cli_output_abort(file);
        }
    }
    cli_gen_close(gen);
    return rc;
}
