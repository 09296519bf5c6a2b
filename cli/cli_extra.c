/* cli_extra.c - a command's option table with another program's additions (teagen-mpi's), and
 * the options the commands share. */
#include <string.h>

#include "cli_opts.h"

#define JOIN_MAX 64

/* The shared options' entries: each joins a command's table when the command has a place for
 * it. */
static const struct option common_opts[] = {
    {"rounds", required_argument, 0, CLI_O_ROUNDS},
    {"key", required_argument, 0, CLI_O_KEY},
    {"seed", required_argument, 0, CLI_O_SEED},
    {"device", required_argument, 0, CLI_O_DEVICE},
    {"counter", required_argument, 0, CLI_O_COUNTER},
    {"threads", required_argument, 0, CLI_O_THREADS},
    {"backend", required_argument, 0, CLI_O_BACKEND},
    {"devices", required_argument, 0, CLI_O_DEVICES},
    {"force", no_argument, 0, CLI_O_FORCE},
    {"output", required_argument, 0, 'o'},
    {"help", no_argument, 0, 'h'}};

static int common_taken(const cli_common *cm, int val)
{
    switch (val) {
    case CLI_O_ROUNDS: return cm->rounds != NULL;
    case CLI_O_KEY:
    case CLI_O_SEED:
    case CLI_O_DEVICE: return cm->ko != NULL;
    case CLI_O_COUNTER: return cm->counter != NULL;
    case CLI_O_THREADS: return cm->threads != NULL;
    case CLI_O_BACKEND: return cm->backend != NULL;
    case CLI_O_DEVICES: return cm->devices != NULL;
    case CLI_O_FORCE: return cm->force != NULL;
    case 'o': return cm->out != NULL;
    case 'h': return 1;
    }
    return 0;
}

int cli_getopt_x(int argc, char **argv, const char *shortopts, const struct option *own,
                 const cli_common *cm, const cli_extra *extra)
{
    /* getopt_long keeps pointers into the table between calls: one table per process, rebuilt
     * only when another command's tables come (each parser runs once). */
    static struct option joined[JOIN_MAX];
    static const struct option *last_own;
    static const cli_extra *last_extra;
    static int built;
    size_t n = 0, i;
    if (!built || own != last_own || extra != last_extra) {
        for (i = 0; cm && i < sizeof common_opts / sizeof common_opts[0]; i++)
            if (common_taken(cm, common_opts[i].val))
                joined[n++] = common_opts[i];
        for (i = 0; own[i].name && n < JOIN_MAX - 1; i++)
            joined[n++] = own[i];
        for (i = 0; extra && extra->opts && extra->opts[i].name && n < JOIN_MAX - 1; i++)
            joined[n++] = extra->opts[i];
        memset(&joined[n], 0, sizeof joined[n]);
        last_own = own;
        last_extra = extra;
        built = 1;
    }
    return cli_getopt(argc, argv, shortopts, joined);
}

/* A shared option, given that the command's table has it (its place is not NULL then). */
static int common_take(cli_common *cm, int c, const char *arg)
{
    switch (c) {
    case CLI_O_ROUNDS:
        cm->rounds_given = 1;
        return cli_parse_rounds(arg, cm->rounds) != CLI_OK ? CLI_USAGE : CLI_OK;
    case CLI_O_KEY: cm->ko->key = arg; return CLI_OK;
    case CLI_O_SEED: return cli_keyopt_seed(cm->ko, arg) != CLI_OK ? CLI_USAGE : CLI_OK;
    case CLI_O_DEVICE: return cli_keyopt_device(cm->ko, arg) != CLI_OK ? CLI_USAGE : CLI_OK;
    case CLI_O_COUNTER:
        if (cli_parse_u64(arg, cm->counter))
            return cli_usage("--counter: expected an integer 0..2^64-1, got '%s'", arg);
        return CLI_OK;
    case CLI_O_THREADS:
        if (cli_parse_uint(arg, 1, 256, cm->threads))
            return cli_usage("--threads: expected 1..256, got '%s'", arg);
        return CLI_OK;
    case CLI_O_BACKEND: *cm->backend = arg; return CLI_OK;
    case CLI_O_DEVICES: *cm->devices = arg; return CLI_OK;
    case CLI_O_FORCE: *cm->force = 1; return CLI_OK;
    case 'o': *cm->out = arg; return CLI_OK;
    case 'h': return CLI_HELP;
    }
    return CLI_USAGE;
}

int cli_option_take(cli_common *cm, const cli_extra *extra, int c, const char *arg)
{
    if (cm && common_taken(cm, c))
        return common_take(cm, c, arg);
    if (extra && extra->take && c >= CLI_EXTRA_FIRST)
        return extra->take(extra->ctx, c, arg);
    return CLI_USAGE;
}
