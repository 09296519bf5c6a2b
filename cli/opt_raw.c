/* opt_raw.c - the options of `teagen raw` (and teagen-mpi raw). */
#include <string.h>

#include "cli_opts.h"

int cli_raw_parse(int argc, char **argv, cli_raw_opts *o, const cli_extra *extra)
{
    enum { O_ROUNDS = 256, O_KEY, O_SEED, O_DEVICE, O_COUNTER, O_BYTES, O_THREADS, O_BACKEND,
           O_DEVICES, O_PER_DEVICE, O_FORCE };
    static const struct option opts[] = {
        {"rounds", required_argument, 0, O_ROUNDS},   {"key", required_argument, 0, O_KEY},
        {"seed", required_argument, 0, O_SEED},       {"device", required_argument, 0, O_DEVICE},
        {"counter", required_argument, 0, O_COUNTER}, {"bytes", required_argument, 0, O_BYTES},
        {"threads", required_argument, 0, O_THREADS}, {"backend", required_argument, 0, O_BACKEND},
        {"devices", required_argument, 0, O_DEVICES}, {"output", required_argument, 0, 'o'},
        {"per-device", required_argument, 0, O_PER_DEVICE}, {"force", no_argument, 0, O_FORCE},
        {"help", no_argument, 0, 'h'},                {0, 0, 0, 0}};
    int c, rc;

    memset(o, 0, sizeof *o);
    o->s.rounds = TN_ROUNDS_STREAM_DEFAULT;
    o->backend = "auto";
    o->devices = "all";
    optind = 1;
    while ((c = cli_getopt_x(argc, argv, "o:h", opts, extra)) != -1) {
        switch (c) {
        case O_ROUNDS:
            if (cli_parse_rounds(optarg, &o->s.rounds) != CLI_OK)
                return CLI_USAGE;
            break;
        case O_KEY: o->ko.key = optarg; break;
        case O_SEED:
            if (cli_keyopt_seed(&o->ko, optarg) != CLI_OK)
                return CLI_USAGE;
            break;
        case O_DEVICE:
            if (cli_keyopt_device(&o->ko, optarg) != CLI_OK)
                return CLI_USAGE;
            break;
        case O_COUNTER:
            if (cli_parse_u64(optarg, &o->s.counter))
                return cli_usage("--counter: expected an integer 0..2^64-1, got '%s'", optarg);
            break;
        case O_BYTES:
            if (cli_parse_size(optarg, &o->bytes) || o->bytes == 0)
                return cli_usage("--bytes: expected a positive size like 4096, 64K or 1G, got '%s'",
                                 optarg);
            o->have_bytes = 1;
            break;
        case O_THREADS:
            if (cli_parse_uint(optarg, 1, 256, &o->threads))
                return cli_usage("--threads: expected 1..256, got '%s'", optarg);
            break;
        case O_BACKEND: o->backend = optarg; break;
        case O_DEVICES: o->devices = optarg; break;
        case O_PER_DEVICE: o->per_device = optarg; break;
        case O_FORCE: o->force = 1; break;
        case 'o': o->out = optarg; break;
        case 'h': return CLI_HELP;
        default:
            if ((rc = cli_extra_take(extra, c, optarg)) != CLI_OK)
                return rc;
        }
    }
    if (optind < argc)
        return cli_usage("raw: unexpected argument '%s'", argv[optind]);
    if (o->out && !*o->out)
        return cli_usage("-o: empty file name");
    return CLI_OK;
}
