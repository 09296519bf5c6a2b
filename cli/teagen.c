/* teagen.c - entry point: dispatch to a subcommand. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"raw", cmd_raw, "write a raw counter-mode stream (pipe into dieharder -g 200)"},
    {"key", cmd_key, "print a derived key"},
    {"noise", cmd_noise, "write a noise image (png, exr, pgm, npy, raw)"},
    {"devices", cmd_devices, "list OpenCL devices with their identities and derived keys"},
    {"bench", cmd_bench, "run the speed tables (make bench)"},
#if TN_WITH_EMBREE
    {"render", cmd_render, "ray trace the paper's fog scene (png, exr, npy, raw)"},
#endif
    {"sample", cmd_sample, "write normal, exponential, uniform or integer variates (npy, raw)"},
};

static void usage(FILE *f)
{
    size_t i;
    fprintf(f, "usage: teagen COMMAND [OPTIONS]   (teagen COMMAND --help for its options)\n\n"
               "TEA-based random streams and procedural noise, identical on CPU and OpenCL.\n\n"
               "commands:\n");
    for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-8s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\n  --help     this text\n  --version  print the version\n"
               "\nexit status: 0 success, 1 runtime failure, 2 usage error\n");
}

static int run(int argc, char **argv)
{
    size_t i;
    if (argc < 2)
        return cli_usage("missing command");
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0) {
        printf("teagen %s\n", tn_version_string());
        return CLI_OK;
    }
    for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0) {
            cli_command = commands[i].name;
            return commands[i].run(argc - 1, argv + 1);
        }
#if !TN_WITH_EMBREE
    /* The renderer is a library of its own that needs Embree: not in this build, so not in the
     * list either, but named rather than unknown. */
    if (strcmp(argv[1], "render") == 0)
        return cli_usage("render is not available: this teagen was built without Embree "
                         "(WITH_EMBREE=0)");
#endif
    if (argv[1][0] == '-')
        return cli_usage("unknown option '%s'", argv[1]);
    return cli_usage("unknown command '%s'", argv[1]);
}

int main(int argc, char **argv)
{
    cli_process_init();
    return cli_exit(run(argc, argv));
}
