/* cmd_key.c - teagen key: print a derived key. */
#include <string.h>

#include "cli.h"

static void help(void)
{
    printf("usage: teagen key [--seed S] [--device D] [--ik HEX]\n\n"
           "Print tn_generate_key(IK, D, S): the paper's device-unique key (16-round TEA).\n"
           "  --seed S    32-bit seed (d1); default: one from the OS, printed to stderr\n"
           "  --device D  device identifier (d0); default 0\n"
           "  --ik HEX    input key, 32 hex digits; default the fixed key a341316c...\n");
}

int cmd_key(int argc, char **argv)
{
    static const struct option opts[] = {{"seed", required_argument, 0, 's'},
                                         {"device", required_argument, 0, 'd'},
                                         {"ik", required_argument, 0, 'k'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    tn_key ik = TN_KEY_FIXED, key;
    uint32_t seed = 0, device = 0;
    int have_seed = 0, c, rc;
    char hex[33];
    optind = 1;
    while ((c = cli_getopt(argc, argv, "h", opts)) != -1) {
        switch (c) {
        case 's':
            if (cli_parse_u32(optarg, &seed))
                return cli_usage("--seed: expected an integer 0..4294967295, got '%s'", optarg);
            have_seed = 1;
            break;
        case 'd':
            if (cli_parse_u32(optarg, &device))
                return cli_usage("--device: expected an integer 0..4294967295, got '%s'", optarg);
            break;
        case 'k':
            if (tn_key_parse(optarg, &ik) != TN_OK)
                return cli_usage("--ik: expected 32 hex digits, got '%s'", optarg);
            break;
        case 'h': help(); return CLI_OK;
        default: return CLI_USAGE;
        }
    }
    if (optind < argc)
        return cli_usage("key: unexpected argument '%s'", argv[optind]);
    if (!have_seed) {
        if ((rc = cli_os_seed(&seed)) != CLI_OK)
            return rc;
        cli_note("seed %lu (from the OS; repeat with --seed %lu)", (unsigned long)seed,
                 (unsigned long)seed);
    }
    key = tn_generate_key(ik, device, seed);
    tn_key_format(&key, hex);
    printf("%s\n", hex); /* a lost write is reported by main */
    return CLI_OK;
}
