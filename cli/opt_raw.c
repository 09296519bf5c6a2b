/* opt_raw.c - the options of `teagen raw` (and teagen-mpi raw). */
#include <string.h>

#include "cli_opts.h"

int cli_raw_parse(int argc, char **argv, cli_raw_opts *o, const cli_extra *extra)
{
    enum { O_BYTES = CLI_O_OWN, O_PER_DEVICE };
    static const struct option opts[] = {
        {"bytes", required_argument, 0, O_BYTES},
        {"per-device", required_argument, 0, O_PER_DEVICE}, {0, 0, 0, 0}};
    cli_common cm = {.rounds = &o->s.rounds, .ko = &o->ko, .counter = &o->s.counter,
                     .threads = &o->threads, .backend = &o->backend, .devices = &o->devices,
                     .out = &o->out, .force = &o->force};
    int c, rc;

    memset(o, 0, sizeof *o);
    o->s.rounds = TN_ROUNDS_STREAM_DEFAULT;
    o->backend = "auto";
    o->devices = "all";
    optind = 1;
    while ((c = cli_getopt_x(argc, argv, "o:h", opts, &cm, extra)) != -1) {
        switch (c) {
        case O_BYTES:
            if (cli_parse_size(optarg, &o->bytes) || o->bytes == 0)
                return cli_usage("--bytes: expected a positive size like 4096, 64K or 1G, got '%s'",
                                 optarg);
            o->have_bytes = 1;
            break;
        case O_PER_DEVICE: o->per_device = optarg; break;
        default:
            if ((rc = cli_option_take(&cm, extra, c, optarg)) != CLI_OK)
                return rc;
        }
    }
    if (optind < argc)
        return cli_usage("raw: unexpected argument '%s'", argv[optind]);
    if (o->out && !*o->out)
        return cli_usage("-o: empty file name");
    return CLI_OK;
}
