/* mpi_sample.c - teagen-mpi sample: a distribution's values split over the ranks, one .npy or
 * .raw file equal to teagen sample's. */
#include <stdio.h>
#include <string.h>

#include "mpi_util.h"
#include "teanoise_mpi.h"

static void help(void)
{
    printf("usage: mpirun [-n R] teagen-mpi sample normal|exponential|uniform|integer --count N\n"
           "                     -o FILE.npy|FILE.raw [teagen sample's options] [--stats]\n\n"
           "The values of `teagen sample` with the same options, byte for byte: rank r computes\n"
           "its contiguous share (tn_mpi_share) and writes it at its offset with\n"
           "MPI_File_write_at_all; rank 0 writes the .npy header once.\n\n"
           MPI_RANK_OPTIONS_HELP);
}

typedef struct sample_job {
    const cli_sample_opts *o;
    unsigned threads;
} sample_job;

static int make_values(void *ctx, uint64_t first, size_t n, void *buf)
{
    const sample_job *j = ctx;
    tn_status st = tn_fill_dist(&j->o->s, &j->o->d, j->o->offset + first, buf, n, j->threads);
    if (st != TN_OK)
        return cli_status(st, "generating the values");
    cli_to_le(buf, n, tn_dist_type_size(j->o->d.type));
    return CLI_OK;
}

int mpi_cmd_sample(mpi_ctx *m, int argc, char **argv)
{
    static const char *const descr[] = {"<f4", "<f8", "<i4", "<i8"};
    cli_sample_opts o;
    cli_extra extra;
    sample_job j;
    unsigned char head[TN_NPY_HEADER_MAX];
    tn_status st;
    uint64_t first, n;
    size_t hl = 0, size;
    int rc, stats = 0, os_seed = 0;
    extra = mpi_stats_extra(&stats);
    rc = cli_sample_parse(argc, argv, &o, &extra);
    if (rc == CLI_HELP) {
        if (m->rank == 0)
            help();
        return CLI_OK;
    }
    if (rc == CLI_OK)
        rc = mpi_cpu_only(o.backend, o.devices);
    if (rc == CLI_OK && o.to_stdout)
        rc = cli_usage("sample: the ranks write one file, not stdout: -o FILE.npy or FILE.raw");
    size = rc == CLI_OK ? tn_dist_type_size(o.d.type) : 1;
    if (rc == CLI_OK && o.count > ((uint64_t)INT64_MAX - MPI_CHUNK_MAX) / size)
        rc = cli_usage("--count: too many values for one file");
    if ((rc = mpi_agree(m, rc)) != CLI_OK || (rc = mpi_seed(m, &o.ko, 0, &os_seed)) != CLI_OK ||
        (rc = mpi_agree(m, cli_resolve_key(&o.ko, &o.s.key))) != CLI_OK)
        return rc;
    if (o.kind == CLI_OUT_NPY &&
        (st = tn_npy_header(descr[o.d.type], &o.count, 1, head, &hl)) != TN_OK)
        return cli_status(st, "the .npy header");
    tn_mpi_share(o.count, m->rank, m->size, &first, &n);
    j.o = &o;
    j.threads = o.threads ? o.threads : m->threads;
    {
        const mpi_file_job fj = {
            .path = o.out, .what = "sample", .ko = &o.ko, .os_seed = os_seed, .stats = stats,
            .head = head, .hl = hl, .size = size, .chunk = m->chunk / size, .first = first,
            .count = n, .total = hl + o.count * size, .make = make_values, .ctx = &j,
            .threads = j.threads};
        return mpi_write_file(m, &fj);
    }
}
