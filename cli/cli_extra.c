/* cli_extra.c - a command's option table with another program's additions (teagen-mpi's). */
#include <string.h>

#include "cli_opts.h"

#define JOIN_MAX 64

int cli_getopt_x(int argc, char **argv, const char *shortopts, const struct option *own,
                 const cli_extra *extra)
{
    /* getopt_long keeps pointers into the table between calls: one table per process, rebuilt
     * only when another pair of tables comes (each parser runs once). */
    static struct option joined[JOIN_MAX];
    static const struct option *last_own;
    static const cli_extra *last_extra;
    size_t n = 0, i;
    if (!extra || !extra->opts)
        return cli_getopt(argc, argv, shortopts, own);
    if (own != last_own || extra != last_extra) {
        for (i = 0; own[i].name && n < JOIN_MAX - 1; i++)
            joined[n++] = own[i];
        for (i = 0; extra->opts[i].name && n < JOIN_MAX - 1; i++)
            joined[n++] = extra->opts[i];
        memset(&joined[n], 0, sizeof joined[n]);
        last_own = own;
        last_extra = extra;
    }
    return cli_getopt(argc, argv, shortopts, joined);
}

int cli_extra_take(const cli_extra *extra, int c, const char *arg)
{
    if (extra && extra->take && c >= CLI_EXTRA_FIRST)
        return extra->take(extra->ctx, c, arg);
    return CLI_USAGE;
}
