/* mpi_main.c - teagen-mpi: teagen's raw, noise, render and sample over MPI ranks, one result
 * for any rank count. */
#include <stdio.h>
#include <string.h>

#include "mpi_util.h"

typedef struct command {
    const char *name;
    int (*run)(mpi_ctx *m, int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"raw", mpi_cmd_raw, "one stream split over the ranks into one file, or a stream per rank"},
    {"noise", mpi_cmd_noise, "a noise image's rows split over the ranks (npy, raw)"},
#if TN_WITH_EMBREE
    {"render", mpi_cmd_render, "the fog scene's frames spread over the ranks"},
#endif
    {"sample", mpi_cmd_sample, "distribution values split over the ranks (npy, raw)"},
};

static void usage(FILE *f)
{
    size_t i;
    fprintf(f, "usage: mpirun [-n RANKS] teagen-mpi COMMAND [OPTIONS]   (COMMAND --help)\n\n"
               "teagen's commands over MPI ranks: the files equal teagen's for any number of\n"
               "ranks, written once through MPI-IO. Each rank runs its share of the node's\n"
               "cores; without --seed, rank 0 draws a derived key's seed.\n\n"
               "commands:\n");
    for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-8s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\n  --help     this text\n  --version  print the version\n"
               "\nexit status (every rank): 0 success, 1 runtime failure, 2 usage error\n");
}

static int run(mpi_ctx *m, int argc, char **argv)
{
    size_t i;
    if (argc < 2)
        return cli_usage("missing command");
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        if (m->rank == 0)
            usage(stdout);
        return CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0) {
        if (m->rank == 0)
            printf("teagen-mpi %s\n", tn_version_string());
        return CLI_OK;
    }
    if (m->chunk == 0)
        return cli_usage("TEAGEN_MPI_CHUNK: expected a size from 64K to 1G");
    for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0) {
            cli_command = commands[i].name;
            return commands[i].run(m, argc - 1, argv + 1);
        }
#if !TN_WITH_EMBREE
    if (strcmp(argv[1], "render") == 0)
        return cli_usage("render is not available: this teagen-mpi was built without Embree "
                         "(WITH_EMBREE=0)");
#endif
    if (argv[1][0] == '-')
        return cli_usage("unknown option '%s'", argv[1]);
    return cli_usage("unknown command '%s'", argv[1]);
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
