/* mpi_raw.c - teagen-mpi raw: one stream split over the ranks into one file (mode b), or the
 * paper's stream per rank (mode a, --per-rank). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mpi_util.h"
#include "teanoise_mpi.h"

static void help(void)
{
    printf("usage: mpirun [-n R] teagen-mpi raw --bytes N -o FILE [teagen raw's options]\n"
           "       mpirun [-n R] teagen-mpi raw --bytes N --per-rank PREFIX\n"
           "                                    [--identity index|host] [--seed S]\n"
           "                                    [--key derived|HEX]\n\n"
           "With -o, the N bytes of `teagen raw --bytes N` with the same options, byte for byte\n"
           "for any number of ranks: rank r computes its contiguous share of the blocks\n"
           "(tn_mpi_share) and writes it at its offset with MPI_File_write_at_all, into a\n"
           "temporary file beside FILE that rank 0 renames once every rank has closed it.\n\n"
           "  --rounds N, --key K, --seed S, --device D, --counter C   as for teagen raw\n"
           "  --bytes N       the file's size (K, M, G, T suffixes); needed\n"
           "  --threads T     threads per rank (default: this rank's share of the node's cores)\n"
           "  -o FILE         the file (a regular file, or a link to one); needed\n"
           "  --per-rank P    a stream per rank into P<rank>.bin, rank r's under the key\n"
           "                  derived from device index r and --seed: the file of\n"
           "                  `teagen raw --key derived --device r --seed S --bytes N`\n"
           "  --identity I    index (default): d0 = the rank, the same on any host; host:\n"
           "                  d0 = FNV-1a of \"host:HOSTNAME:#LOCALRANK\"\n"
           "  --stats         print the slowest rank's compute and write times\n"
           "  --backend B     cpu or auto (the ranks run the C core); --force is accepted\n");
}

enum { X_PER_RANK = CLI_EXTRA_FIRST, X_IDENTITY, X_STATS };

typedef struct raw_extra {
    const char *per_rank, *identity;
    int stats;
} raw_extra;

static int take(void *ctx, int val, const char *arg)
{
    raw_extra *x = ctx;
    switch (val) {
    case X_PER_RANK: x->per_rank = arg; return CLI_OK;
    case X_IDENTITY:
        if (strcmp(arg, "index") != 0 && strcmp(arg, "host") != 0)
            return cli_usage("--identity: expected index or host, got '%s'", arg);
        x->identity = arg;
        return CLI_OK;
    case X_STATS: x->stats = 1; return CLI_OK;
    }
    return CLI_USAGE;
}

/* A chunk of the stream. */
typedef struct raw_job {
    tn_stream s;
    unsigned threads;
} raw_job;

static int make_bytes(void *ctx, uint64_t first, size_t n, void *buf)
{
    raw_job *j = ctx;
    tn_status st = tn_fill_bytes(&j->s, first, buf, n, j->threads);
    return st == TN_OK ? CLI_OK : cli_status(st, "generating the stream");
}

/* Mode (b): bytes [0, bytes) of the stream into one file. */
static int one_file(mpi_ctx *m, const cli_raw_opts *ro, const raw_extra *x, int os_seed)
{
    raw_job j;
    uint64_t blocks = ro->bytes / 8 + (ro->bytes % 8 != 0), fb, cb, first, end;
    int rc;
    j.s = ro->s;
    j.threads = ro->threads ? ro->threads : m->threads;
    if ((rc = mpi_agree(m, cli_resolve_key(&ro->ko, &j.s.key))) != CLI_OK)
        return rc;
    /* Each rank whole blocks, so that each block is computed once. */
    tn_mpi_share(blocks, m->rank, m->size, &fb, &cb);
    first = fb * 8;
    end = (fb + cb) * 8 < ro->bytes ? (fb + cb) * 8 : ro->bytes;
    {
        const mpi_file_job fj = {
            .path = ro->out, .what = "raw", .ko = &ro->ko, .os_seed = os_seed, .stats = x->stats,
            .size = 1, .chunk = m->chunk, .first = first, .count = end > first ? end - first : 0,
            .total = ro->bytes, .make = make_bytes, .ctx = &j, .threads = j.threads};
        return mpi_write_file(m, &fj);
    }
}

/* Mode (a): this rank's own stream into PREFIX<rank>.bin. */
static int per_rank(mpi_ctx *m, const cli_raw_opts *ro, const raw_extra *x, int os_seed)
{
    raw_job j;
    tn_key ik = TN_KEY_FIXED;
    tn_output *o = NULL;
    char path[4096], id[512], host[256];
    uint64_t done = 0;
    unsigned char *buf = NULL;
    uint32_t d0 = (uint32_t)m->rank;
    tn_status st;
    int rc = CLI_OK;
    if (ro->ko.key && strcmp(ro->ko.key, "derived") != 0 && tn_key_parse(ro->ko.key, &ik) != TN_OK)
        rc = cli_usage("--key: expected derived or 32 hex digits, got '%s'", ro->ko.key);
    if (rc == CLI_OK && x->identity && strcmp(x->identity, "host") == 0) {
        if (gethostname(host, sizeof host) != 0)
            rc = cli_fail("gethostname failed");
        host[sizeof host - 1] = '\0';
        snprintf(id, sizeof id, "host:%s:#%d", host, m->local_rank);
        d0 = tn_device_id(id);
    }
    if (rc == CLI_OK &&
        (size_t)snprintf(path, sizeof path, "%s%d.bin", x->per_rank, m->rank) >= sizeof path)
        rc = cli_usage("--per-rank: prefix too long");
    if ((rc = mpi_agree(m, rc)) != CLI_OK)
        return rc;
    j.s = ro->s;
    j.s.key = tn_generate_key(ik, d0, ro->ko.seed);
    j.threads = ro->threads ? ro->threads : m->threads;
    if ((st = cli_output_open(&o, path)) != TN_OK)
        rc = cli_output_fail(path, st);
    else if (!(buf = malloc(m->chunk)))
        rc = cli_fail("out of memory");
    if ((rc = mpi_agree(m, rc)) == CLI_OK) {
        if (os_seed && m->rank == 0)
            cli_note("per-rank keys: seed %lu (from the OS; repeat with --seed %lu)",
                     (unsigned long)ro->ko.seed, (unsigned long)ro->ko.seed);
        while (rc == CLI_OK && done < ro->bytes) {
            size_t n = ro->bytes - done < m->chunk ? (size_t)(ro->bytes - done) : m->chunk;
            if ((rc = make_bytes(&j, done, n, buf)) == CLI_OK &&
                (st = tn_output_write(o, buf, n)) != TN_OK)
                rc = cli_output_fail(path, st);
            done += n;
        }
        /* Every file or none: a rank commits only when every rank has its data. */
        rc = mpi_agree(m, rc);
    }
    if (rc == CLI_OK) {
        if ((st = cli_output_commit(o)) != TN_OK)
            rc = cli_output_fail(path, st);
        rc = mpi_agree(m, rc);
    } else {
        cli_output_abort(o);
    }
    free(buf);
    return rc;
}

int mpi_cmd_raw(mpi_ctx *m, int argc, char **argv)
{
    static const struct option extra_opts[] = {
        {"per-rank", required_argument, 0, X_PER_RANK},
        {"identity", required_argument, 0, X_IDENTITY},
        {"stats", no_argument, 0, X_STATS},
        {0, 0, 0, 0}};
    raw_extra x = {NULL, NULL, 0};
    cli_extra extra;
    cli_raw_opts ro;
    int rc, os_seed = 0;
    extra.opts = extra_opts;
    extra.take = take;
    extra.ctx = &x;
    rc = cli_raw_parse(argc, argv, &ro, &extra);
    if (rc == CLI_HELP) {
        if (m->rank == 0)
            help();
        return CLI_OK;
    }
    if (rc == CLI_OK && ro.per_device)
        rc = cli_usage("--per-device: the ranks are the devices here; use --per-rank PREFIX");
    if (rc == CLI_OK)
        rc = mpi_cpu_only(ro.backend, ro.devices);
    if (rc == CLI_OK && !ro.have_bytes)
        rc = cli_usage("raw: give the size with --bytes N (files only, no endless stream)");
    if (rc == CLI_OK && ro.bytes > (uint64_t)INT64_MAX - MPI_CHUNK_MAX)
        rc = cli_usage("--bytes: at most 2^63 - 2^30 bytes in one file");
    if (rc == CLI_OK && x.identity && !x.per_rank)
        rc = cli_usage("--identity applies to --per-rank");
    if (rc == CLI_OK && x.per_rank) {
        if (!*x.per_rank)
            rc = cli_usage("--per-rank: empty prefix");
        else if (ro.out)
            rc = cli_usage("--per-rank names its own files; drop -o");
        else if (ro.ko.have_device)
            rc = cli_usage("--per-rank: each rank's device index is its rank; drop --device");
        else if (ro.ko.key && strcmp(ro.ko.key, "fixed") == 0)
            rc = cli_usage("--per-rank derives a key per rank: use --key derived (the default)"
                           " or --key HEX for the input key");
    }
    if (rc == CLI_OK && !x.per_rank && (!ro.out || strcmp(ro.out, "-") == 0))
        rc = cli_usage("raw: give the file with -o FILE (the ranks write one file, not stdout)");
    if ((rc = mpi_agree(m, rc)) != CLI_OK)
        return rc;
    if ((rc = mpi_seed(m, &ro.ko, x.per_rank != NULL, &os_seed)) != CLI_OK)
        return rc;
    return x.per_rank ? per_rank(m, &ro, &x, os_seed) : one_file(m, &ro, &x, os_seed);
}
