/* tn_stats - two-level statistical tests of a word stream: the library's TEA streams, the
 * negative controls, or raw little-endian 32-bit words on standard input; or (--table) the
 * whole comparison of fixed and derived keys over rounds 1..8 with the controls. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "battery.h"
#include "opts.h"
#include "table.h"

static void help(void)
{
    printf("usage: tn_stats [--gen tea|fig3|counter|lcg|stdin] [--stdin] [--rounds N]\n"
           "                [--key fixed|derived|HEX] [--device D] [--seed S] [--counter C]\n"
           "                [--streams M] [--words N] [--tests LIST] [--threads T]\n"
           "                [--csv FILE] [-v]\n"
           "       tn_stats --table [--streams M] [--words N] [--threads T] [--md FILE]\n"
           "                [--csv FILE] [-v]\n\n"
           "Runs each test on M consecutive sub-streams of N words and tests the M p-values\n"
           "for uniformity (Kolmogorov-Smirnov): FAIL below %g, WEAK below %g.\n\n"
           "  --gen G        tea (the library, default), fig3 (the paper's Figure 3 listing\n"
           "                 literally: no sum += delta), counter, lcg (low bits), stdin\n"
           "  --stdin        read raw little-endian 32-bit words from standard input\n"
           "  --rounds N     TEA rounds 1..64 (default 8)\n"
           "  --key K        fixed (default), derived (tn_device_key(device, seed)) or 32 hex\n"
           "  --device D     device identifier of the derived key (default 0)\n"
           "  --seed S       seed of the derived key (default 1)\n"
           "  --counter C    first block counter (default 0)\n"
           "  --streams M    sub-streams, 10..100000 (default 64)\n"
           "  --words N      words per sub-stream, 8192..2^28, K/M suffixes (default 1M)\n"
           "  --tests LIST   comma-separated subset of:",
           ST_FAIL_BELOW, ST_WEAK_BELOW);
    {
        size_t n, i;
        const st_test *t = st_tests(&n);
        for (i = 0; i < n; i++)
            printf(" %s", t[i].name);
        printf("\n");
        for (i = 0; i < n; i++)
            printf("                   %-7s %s\n", t[i].name, t[i].what);
    }
    printf("  --threads T    generator threads, 0..256 (default 0: all cores)\n"
           "  --table        the results table (Markdown on stdout or --md FILE)\n"
           "  --csv FILE     also write every result as CSV\n"
           "  -v             p-value deciles (single run) or progress (table) on stderr\n\n"
           "exit status: 0 done (whatever the verdicts), 1 runtime failure, 2 usage error\n");
}

static int parse_tests(char *list, const st_test **out, size_t *n)
{
    char *tok;
    *n = 0;
    if (!st_list_ok(list))
        return -1;
    for (tok = strtok(list, ","); tok; tok = strtok(NULL, ",")) {
        const st_test *t = st_test_find(tok);
        if (!t || *n >= 16)
            return -1;
        out[(*n)++] = t;
    }
    return *n ? 0 : -1;
}

static void report(FILE *f, const st_result *res, size_t ntests, int deciles)
{
    size_t t, h[10], i;
    fprintf(f, "%-7s %6s %8s %10s  %-7s%s\n", "test", "n", "KS D", "KS p", "verdict",
            deciles ? "  p-value deciles" : "");
    for (t = 0; t < ntests; t++) {
        fprintf(f, "%-7s %6zu %8.4f %10.3g  %-7s", res[t].test->name, res[t].n, res[t].ks_d,
                res[t].ks_p, st_verdict_name(res[t].verdict));
        if (deciles) {
            st_deciles(res[t].p, res[t].n, h);
            fputc(' ', f);
            for (i = 0; i < 10; i++)
                fprintf(f, " %zu", h[i]);
        }
        fputc('\n', f);
    }
}

int main(int argc, char **argv)
{
    static const struct option lo[] = {
        {"gen", required_argument, NULL, 'g'},     {"stdin", no_argument, NULL, 'i'},
        {"rounds", required_argument, NULL, 'r'},  {"key", required_argument, NULL, 'k'},
        {"device", required_argument, NULL, 'd'},  {"seed", required_argument, NULL, 's'},
        {"counter", required_argument, NULL, 'c'}, {"streams", required_argument, NULL, 'm'},
        {"words", required_argument, NULL, 'n'},   {"tests", required_argument, NULL, 't'},
        {"threads", required_argument, NULL, 'T'}, {"table", no_argument, NULL, 'a'},
        {"md", required_argument, NULL, 'M'},      {"csv", required_argument, NULL, 'C'},
        {"help", no_argument, NULL, 'h'},          {NULL, 0, NULL, 0}};
    st_keyopt ko = ST_KEYOPT_INIT;
    int derive_given = 0, stream_given = 0; /* --rounds or --counter */
    int kind = ST_GEN_TEA, table = 0, verbose = 0, opt, rc = ST_EXIT_OK, key_given = 0;
    uint64_t rounds = 8, counter = 0, nsub = 64, words = 1u << 20, threads = 0;
    const char *md_path = NULL, *csv_path = NULL;
    const st_test *list[16];
    size_t ntests = 0, i, done;
    st_result res[16];
    st_out csv_out, md_out;
    FILE *csv = NULL, *md = stdout;
    tn_key key;
    st_gen g;
    char kd[64];

    st_prog = "tn_stats";
    while ((opt = getopt_long(argc, argv, "vh", lo, NULL)) != -1) {
        switch (opt) {
        case 'g':
            if ((kind = st_gen_kind_parse(optarg)) < 0)
                return st_usage("unknown generator '%s' (tea, fig3, counter, lcg, stdin)", optarg);
            break;
        case 'i': kind = ST_GEN_FILE; break;
        case 'r':
            if (st_opt_rounds(optarg, &rounds) != ST_EXIT_OK)
                return ST_EXIT_USAGE;
            stream_given = 1;
            break;
        case 'k': ko.spec = optarg; key_given = 1; break;
        case 'd':
            if (st_opt_u32("device", optarg, &ko.device) != ST_EXIT_OK)
                return ST_EXIT_USAGE;
            derive_given = 1;
            break;
        case 's':
            if (st_opt_u32("seed", optarg, &ko.seed) != ST_EXIT_OK)
                return ST_EXIT_USAGE;
            derive_given = 1;
            break;
        case 'c':
            if (st_parse_u64(optarg, 0, 0, UINT64_MAX, &counter) != 0)
                return st_usage("--counter must be a 64-bit unsigned number, not '%s'", optarg);
            stream_given = 1;
            break;
        case 'm':
            if (st_parse_u64(optarg, 0, 10, 100000, &nsub) != 0)
                return st_usage("--streams must be 10..100000, not '%s'", optarg);
            break;
        case 'n':
            if (st_parse_u64(optarg, 1, 8192, (uint64_t)1 << 28, &words) != 0)
                return st_usage("--words must be 8192..2^28 (K/M suffixes), not '%s'", optarg);
            break;
        case 't':
            if (parse_tests(optarg, list, &ntests) != 0)
                return st_usage("--tests: unknown or empty test list (see --help)");
            break;
        case 'T':
            if (st_parse_u64(optarg, 0, 0, 256, &threads) != 0)
                return st_usage("--threads must be 0..256, not '%s'", optarg);
            break;
        case 'a': table = 1; break;
        case 'M': md_path = optarg; break;
        case 'C': csv_path = optarg; break;
        case 'v': verbose = 1; break;
        case 'h': help(); return ST_EXIT_OK;
        default: return ST_EXIT_USAGE; /* getopt printed the reason */
        }
    }
    if (optind < argc)
        return st_usage("unexpected argument '%s' (see --help)", argv[optind]);
    if (st_opt_key(&ko, derive_given, &key) != ST_EXIT_OK)
        return ST_EXIT_USAGE;
    if (md_path && !table)
        return st_usage("--md needs --table");
    if (table && (kind != ST_GEN_TEA || key_given || derive_given || stream_given || ntests))
        return st_usage("--table chooses its own generators, keys, rounds and tests");
    /* The other sources have no key, rounds or counter: such options would be ignored. */
    if (kind != ST_GEN_TEA && kind != ST_GEN_FIG3 && (key_given || derive_given || stream_given))
        return st_usage("--gen %s takes no --key, --device, --seed, --rounds or --counter",
                        st_gen_kind_name((st_gen_kind)kind));
    if (csv_path && !(csv = st_out_open(&csv_out, csv_path)))
        return st_fail("cannot create %s: %s", csv_path, st_out_why(&csv_out));
    if (md_path && !(md = st_out_open(&md_out, md_path))) {
        rc = st_fail("cannot create %s: %s", md_path, st_out_why(&md_out));
        if (csv)
            st_out_close(&csv_out, 0); /* no partial CSV either */
        return rc;
    }

    if (table) {
        rc = st_table_run(md, csv, (size_t)nsub, (size_t)words, (unsigned)threads, verbose);
    } else {
        if (ntests == 0) {
            const st_test *all = st_tests(&ntests);
            for (i = 0; i < ntests; i++)
                list[i] = &all[i];
        }
        st_gen_init(&g, (st_gen_kind)kind, &key, (unsigned)rounds, counter);
        g.threads = (unsigned)threads;
        g.file = stdin;
        if (st_battery_run(&g, (size_t)nsub, (size_t)words, list, ntests, res, &done) !=
            ST_GEN_OK) {
            rc = g.status == TN_ERR_IO
                     ? st_fail("reading standard input: %s", strerror(g.err))
                     : st_fail("%s", tn_strerror(g.status));
        } else if (done < 10) {
            rc = st_fail("only %zu complete sub-streams of %zu words: need at least 10",
                         done, (size_t)words);
            st_results_free(res, ntests);
        } else {
            st_key_describe(&ko, kd, sizeof kd);
            if (kind == ST_GEN_FILE)
                printf("# source stdin: %zu sub-streams x %zu words\n", done, (size_t)words);
            else if (kind == ST_GEN_TEA || kind == ST_GEN_FIG3)
                printf("# source %s, key %s, rounds %u, counter %llu: %zu sub-streams x %zu"
                       " words\n", st_gen_kind_name((st_gen_kind)kind), kd, (unsigned)rounds,
                       (unsigned long long)counter, done, (size_t)words);
            else
                printf("# source %s: %zu sub-streams x %zu words\n",
                       st_gen_kind_name((st_gen_kind)kind), done, (size_t)words);
            if (done < nsub)
                fprintf(stderr, "%s: input ended after %zu of %zu sub-streams\n", st_prog,
                        done, (size_t)nsub);
            report(stdout, res, ntests, verbose);
            if (csv) {
                fputs(ST_CSV_HEADER, csv);
                st_csv_rows(csv, st_gen_kind_name((st_gen_kind)kind), kd, (unsigned)rounds,
                            res, ntests, (size_t)words);
            }
            st_results_free(res, ntests);
        }
    }
    if (fflush(stdout) != 0 && rc == ST_EXIT_OK)
        rc = st_fail("writing standard output: %s", strerror(errno));
    if (csv && st_out_close(&csv_out, rc == ST_EXIT_OK) != 0)
        rc = st_fail("writing %s: %s", csv_path, st_out_why(&csv_out));
    if (md_path && st_out_close(&md_out, rc == ST_EXIT_OK) != 0)
        rc = st_fail("writing %s: %s", md_path, st_out_why(&md_out));
    return rc;
}
