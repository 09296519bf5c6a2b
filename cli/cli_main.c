/* cli_main.c - the first argument of a program with commands (teagen, teagen-mpi): its own
 * options, which command it names, and the variant the environment asks for. */
#include <stdio.h>
#include <stdlib.h>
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

/* The names of the variants built (runs: only those this CPU runs), comma-separated; whether
 * `name` is among them. */
static int variant_list(char *buf, size_t cap, int runs, const char *name)
{
    const char *v;
    unsigned i;
    int found = 0;
    buf[0] = '\0';
    for (i = 0; i <= 8; i++) /* tn_isa_variant's range */
        if ((v = tn_isa_variant(i)) != NULL && (!runs || tn_isa_available(v) == 1)) {
            snprintf(buf + strlen(buf), cap - strlen(buf), "%s%s", buf[0] ? ", " : "", v);
            found |= strcmp(v, name) == 0;
        }
    return found;
}

int cli_check_isa(void)
{
    const char *want = getenv("TEANOISE_ISA");
    char list[128];
    int avail;
    if (!want || !*want)
        return CLI_OK;
    avail = tn_isa_available(want);
    if (avail == 1)
        return CLI_OK;
    if (avail < 0) {
        variant_list(list, sizeof list, 0, want);
        return cli_usage("TEANOISE_ISA: unknown variant '%s' (this build has %s)", want, list);
    }
    if (!variant_list(list, sizeof list, 0, want))
        return cli_usage("TEANOISE_ISA: %s is not in this build (it has %s)", want, list);
    variant_list(list, sizeof list, 1, want);
    return cli_usage("TEANOISE_ISA: %s does not run on this CPU (it runs %s)", want, list);
}
