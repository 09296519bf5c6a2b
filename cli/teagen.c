/* teagen.c - entry point: dispatch to a subcommand. */
#include "cli.h"

typedef struct command {
    cli_cmd_info c;
    int (*run)(int argc, char **argv);
} command;

static const command commands[] = {
    {{"raw", "write a raw counter-mode stream (pipe into dieharder -g 200)"}, cmd_raw},
    {{"key", "print a derived key"}, cmd_key},
    {{"noise", "write a noise image (png, exr, pgm, npy, raw)"}, cmd_noise},
    {{"devices", "list OpenCL devices with their identities and derived keys"}, cmd_devices},
    {{"bench", "run the speed tables (make bench)"}, cmd_bench},
#if TN_WITH_EMBREE
    {{"render", "ray trace the paper's fog scene (png, exr, npy, raw)"}, cmd_render},
#endif
    {{"sample", "write normal, exponential, uniform or integer variates (npy, raw)"}, cmd_sample},
};

static int run(int argc, char **argv)
{
    static const cli_cmd_table table = {
        "usage: teagen COMMAND [OPTIONS]   (teagen COMMAND --help for its options)\n\n"
        "TEA-based random streams and procedural noise, identical on CPU and OpenCL.\n"
        "TEANOISE_ISA=scalar|baseline|avx2|avx512|neon forces a vector variant the CPU runs.\n\n",
        "exit status: 0 success, 1 runtime failure, 2 usage error", &commands[0].c,
        sizeof commands[0], sizeof commands / sizeof commands[0], 1};
    int rc, i;
    if (cli_main_option(&table, argc, argv, &rc))
        return rc;
    if ((rc = cli_check_isa()) != CLI_OK || (i = cli_main_command(&table, argv[1], &rc)) < 0)
        return rc;
    return commands[i].run(argc - 1, argv + 1);
}

int main(int argc, char **argv)
{
    cli_process_init();
    return cli_exit(run(argc, argv));
}
