/* cli_main.c - the first argument of a program with commands (teagen, teagen-mpi): its own
 * options, and which command it names. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const cli_cmd_info *command_at(const cli_cmd_table *p, size_t i)
{
    return (const cli_cmd_info *)(const void *)((const char *)p->first + i * p->stride);
}

static void usage(const cli_cmd_table *p)
{
    size_t i;
    fputs(p->usage, stdout);
    fputs("commands:\n", stdout);
    for (i = 0; i < p->n; i++)
        printf("  %-8s %s\n", command_at(p, i)->name, command_at(p, i)->summary);
    printf("\n  --help     this text\n  --version  print the version\n\n%s\n", p->status);
}

int cli_main_option(const cli_cmd_table *p, int argc, char **argv, int *rc)
{
    int help, version;
    *rc = CLI_OK;
    if (argc < 2) {
        *rc = cli_usage("missing command");
        return 1;
    }
    help = strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
           strcmp(argv[1], "help") == 0;
    version = strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0;
    if (!help && !version)
        return 0;
    if (argc > 2)
        *rc = cli_usage("%s takes no argument, got '%s' (a command's help: COMMAND --help)",
                        argv[1], argv[2]);
    else if (p->speak && help)
        usage(p);
    else if (p->speak)
        printf("%s %s\n", cli_program, tn_version_string());
    return 1;
}

int cli_main_command(const cli_cmd_table *p, const char *arg, int *rc)
{
    size_t i;
    for (i = 0; i < p->n; i++)
        if (strcmp(arg, command_at(p, i)->name) == 0) {
            cli_command = command_at(p, i)->name;
            *rc = CLI_OK;
            return (int)i;
        }
#if !TN_WITH_EMBREE
    /* The renderer is a library of its own that needs Embree: not in this build, so not in the
     * list either, but named rather than unknown. */
    if (strcmp(arg, "render") == 0) {
        *rc = cli_usage("render is not available: this %s was built without Embree "
                        "(WITH_EMBREE=0)",
                        cli_program);
        return -1;
    }
#endif
    if (arg[0] == '-')
        *rc = cli_usage("unknown option '%s'", arg);
    else
        *rc = cli_usage("unknown command '%s'", arg);
    return -1;
}
