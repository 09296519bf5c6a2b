/* tn_dist_accuracy - the accuracy of teanoise_core.h's log, sqrt, sin, cos and normals against
 * libm, in ulps of the result's type: every float input (--exhaustive) or samples, as a
 * Markdown table (docs/QUALITY.md). */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "dist_accuracy.h"
#include "opts.h"

static void help(void)
{
    printf("usage: tn_dist_accuracy [--exhaustive] [--samples N] [--seed S] [--threads T]\n"
           "                        [--md FILE]\n\n"
           "Largest error, in units in the last place of the result, of the header's log, sqrt,\n"
           "sin and cos (float and double) and of the normals' r cos and r sin, against libm\n"
           "(float results against the double functions, double results against long double).\n\n"
           "  --exhaustive   every float input: log over all positive normal floats and over\n"
           "                 [2^-33, 1], sqrt over 0 and all positive normal floats, sin and cos\n"
           "                 over all 2^27 angles (doubles and normals stay sampled)\n"
           "  --samples N    inputs per sampled function (default 10M; K/M/G suffixes)\n"
           "  --seed S       the samples' seed (default 1)\n"
           "  --threads T    threads, 0..64 (default 0: every core, at most 64)\n"
           "  --md FILE      write the table there instead of standard output\n");
}

int main(int argc, char **argv)
{
    static const struct option lo[] = {
        {"exhaustive", no_argument, NULL, 'x'},    {"samples", required_argument, NULL, 'n'},
        {"seed", required_argument, NULL, 's'},    {"threads", required_argument, NULL, 'T'},
        {"md", required_argument, NULL, 'M'},      {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    st_acc_opts o = {0, 0, 10000000u, 1u, 0};
    uint64_t samples = 10000000u, threads = 0;
    const char *md_path = NULL;
    st_out md_out;
    FILE *md = stdout;
    int opt, f, rc = ST_EXIT_OK;

    st_prog = "tn_dist_accuracy";
    while ((opt = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
        switch (opt) {
        case 'x': o.exhaustive = 1; break;
        case 'n':
            if (st_parse_u64(optarg, 1, 1, (uint64_t)1 << 40, &samples) != 0)
                return st_usage("--samples must be 1..2^40 (K/M/G suffixes), not '%s'", optarg);
            break;
        case 's':
            if (st_opt_u32("seed", optarg, &o.seed) != ST_EXIT_OK)
                return ST_EXIT_USAGE;
            break;
        case 'T':
            if (st_parse_u64(optarg, 0, 0, 64, &threads) != 0)
                return st_usage("--threads must be 0..64, not '%s'", optarg);
            break;
        case 'M': md_path = optarg; break;
        case 'h': help(); return ST_EXIT_OK;
        default: return ST_EXIT_USAGE;
        }
    }
    if (optind < argc)
        return st_usage("unexpected argument '%s' (see --help)", argv[optind]);
    o.samples = samples;
    o.threads = (unsigned)threads;
    if (md_path && !(md = st_out_open(&md_out, md_path)))
        return st_fail("cannot create %s: %s", md_path, st_out_why(&md_out));
    fprintf(md, "| function | inputs | max error (ulp) | at input (bits) |\n|---|---|---|---|\n");
    for (f = 0; f < ST_ACC_COUNT; f++) {
        int pass, passes = (f == ST_ACC_LOG_F32 || f == ST_ACC_LOG_F64) ? 2 : 1;
        for (pass = 0; pass < passes; pass++) {
            st_acc a;
            const char *set;
            int exh = o.exhaustive && f < ST_ACC_NORMAL_F32;
            o.used_range = pass;
            st_acc_run((st_acc_fn)f, &o, &a);
            if (f == ST_ACC_LOG_F32 || f == ST_ACC_LOG_F64)
                set = pass ? (f == ST_ACC_LOG_F32 ? "[2^-33, 1]" : "[2^-65, 1]")
                           : "positive normal";
            else if (f == ST_ACC_SQRT_F32 || f == ST_ACC_SQRT_F64)
                set = "0 and positive normal";
            else if (f == ST_ACC_NORMAL_F32 || f == ST_ACC_NORMAL_F64)
                set = "random blocks and the ends";
            else
                set = "angles";
            fprintf(md, "| %s | %s, %s %llu | %.3f | %llx |\n", st_acc_name((st_acc_fn)f), set,
                    exh ? "all" : "sampled", (unsigned long long)a.count, a.max_ulp,
                    (unsigned long long)a.at);
            fflush(md);
        }
    }
    if (md_path && st_out_close(&md_out, 1) != 0)
        rc = st_fail("writing %s: %s", md_path, st_out_why(&md_out));
    else if (!md_path && fflush(stdout) != 0)
        rc = st_fail("writing standard output: %s", strerror(errno));
    return rc;
}
