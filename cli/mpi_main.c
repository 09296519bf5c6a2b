/* mpi_main.c - teagen-mpi: teagen's raw, noise, render and sample over MPI ranks, one result
 * for any rank count. */
#include "mpi_util.h"

typedef struct command {
    cli_cmd_info c;
    int (*run)(mpi_ctx *m, int argc, char **argv);
} command;

static const command commands[] = {
    {{"raw", "one stream split over the ranks into one file, or a stream per rank"}, mpi_cmd_raw},
    {{"noise", "a noise image's rows split over the ranks (npy, raw)"}, mpi_cmd_noise},
#if TN_WITH_EMBREE
    {{"render", "the fog scene's frames spread over the ranks"}, mpi_cmd_render},
#endif
    {{"sample", "distribution values split over the ranks (npy, raw)"}, mpi_cmd_sample},
};

static int run(mpi_ctx *m, int argc, char **argv)
{
    const cli_cmd_table table = {
        "usage: mpirun [-n RANKS] teagen-mpi COMMAND [OPTIONS]   (COMMAND --help)\n\n"
        "teagen's commands over MPI ranks: the files equal teagen's for any number of\n"
        "ranks, written once through MPI-IO. Each rank runs its share of the node's\n"
        "cores; without --seed, rank 0 draws a derived key's seed.\n\n",
        "exit status (every rank): 0 success, 1 runtime failure, 2 usage error", &commands[0].c,
        sizeof commands[0], sizeof commands / sizeof commands[0], m->rank == 0};
    int rc, i;
    if (cli_main_option(&table, argc, argv, &rc))
        return rc;
    if (m->chunk == 0)
        return cli_usage("TEAGEN_MPI_CHUNK: expected a size from 64K to 1G");
    if ((rc = cli_check_isa()) != CLI_OK)
        return rc;
    if ((i = cli_main_command(&table, argv[1], &rc)) < 0)
        return rc;
    return commands[i].run(m, argc - 1, argv + 1);
}

int main(int argc, char **argv)
{
    mpi_ctx m;
    int rc;
    cli_process_init();
    if ((rc = mpi_start(&m, &argc, &argv)) != CLI_OK)
        return rc;
    rc = mpi_agree(&m, run(&m, argc, argv));
    return cli_exit(mpi_finish(&m, rc));
}
