/* mpi_noise.c - teagen-mpi noise: an image's rows split over the ranks, one .npy or .raw file
 * equal to teagen noise's. */
#include <stdio.h>
#include <string.h>

#include "mpi_util.h"
#include "teanoise_mpi.h"

static void help(void)
{
    printf("usage: mpirun [-n R] teagen-mpi noise KIND -o FILE.npy|FILE.raw\n"
           "                                      [teagen noise's options] [--stats]\n\n"
           "The image of `teagen noise` with the same options, byte for byte: rank r computes\n"
           "its contiguous share of the rows (tn_mpi_share, tn_noise_fill_rows) and writes them\n"
           "at their offset with MPI_File_write_at_all; rank 0 writes the .npy header once.\n"
           "Only the float32 formats (npy, raw) are split; teagen noise writes the others.\n\n"
           MPI_RANK_OPTIONS_HELP);
}

typedef struct noise_job {
    const cli_noise_opts *o;
    unsigned threads;
} noise_job;

/* Whole rows: the units are samples, and every chunk is a number of rows. */
static int make_rows(void *ctx, uint64_t first, size_t n, void *buf)
{
    const noise_job *j = ctx;
    uint32_t w = j->o->g.width;
    tn_status st = tn_noise_fill_rows(&j->o->p, j->o->kind, &j->o->g, (uint32_t)(first / w),
                                      (uint32_t)(n / w), buf, j->threads, NULL);
    if (st != TN_OK)
        return cli_status(st, "generating noise");
    cli_to_le(buf, n, sizeof(float));
    return CLI_OK;
}

int mpi_cmd_noise(mpi_ctx *m, int argc, char **argv)
{
    cli_noise_opts o;
    cli_extra extra;
    noise_job j;
    unsigned char head[TN_NPY_HEADER_MAX];
    tn_status st;
    uint64_t shape[2], r0, nr, w, rows_per_chunk;
    size_t hl = 0;
    int rc, stats = 0, os_seed = 0;
    extra = mpi_stats_extra(&stats);
    rc = cli_noise_parse(argc, argv, &o, &extra);
    if (rc == CLI_HELP) {
        if (m->rank == 0)
            help();
        return CLI_OK;
    }
    if (rc == CLI_OK)
        rc = mpi_cpu_only(o.backend, o.devices);
    if (rc == CLI_OK && strcmp(o.out, "-") == 0)
        rc = cli_usage("noise: the ranks write one file, not stdout: -o FILE.npy or FILE.raw");
    if (rc == CLI_OK && o.normalize)
        rc = cli_usage("noise: --normalize needs the whole image at once: use teagen noise");
    if (rc == CLI_OK && o.fmt != TN_FORMAT_NPY && o.fmt != TN_FORMAT_RAW)
        rc = cli_usage("noise: teagen-mpi writes .npy or .raw (float32 rows); teagen noise "
                       "writes png, exr and pgm");
    if ((rc = mpi_agree(m, rc)) != CLI_OK || (rc = mpi_seed(m, &o.ko, 0, &os_seed)) != CLI_OK ||
        (rc = mpi_agree(m, cli_resolve_key(&o.ko, &o.p.key))) != CLI_OK)
        return rc;
    w = o.g.width;
    shape[0] = o.g.height;
    shape[1] = w;
    if (o.fmt == TN_FORMAT_NPY && (st = tn_npy_header("<f4", shape, 2, head, &hl)) != TN_OK)
        return cli_status(st, "the .npy header");
    tn_mpi_share(o.g.height, m->rank, m->size, &r0, &nr);
    rows_per_chunk = m->chunk / sizeof(float) / w;
    if (rows_per_chunk == 0)
        rows_per_chunk = 1;
    j.o = &o;
    j.threads = o.threads ? o.threads : m->threads;
    {
        const mpi_file_job fj = {
            .path = o.out, .what = "noise", .ko = &o.ko, .os_seed = os_seed, .stats = stats,
            .head = head, .hl = hl, .size = sizeof(float), .chunk = (size_t)(rows_per_chunk * w),
            .first = r0 * w, .count = nr * w, .total = hl + shape[0] * w * sizeof(float),
            .make = make_rows, .ctx = &j, .threads = j.threads};
        return mpi_write_file(m, &fj);
    }
}
