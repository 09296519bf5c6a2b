/* cmd_bench.c - teagen bench: the speed tables of docs/BENCHMARKS.md.
 *
 * Every figure is a ratio measured in the same run against a baseline doing the same amount of
 * writing on the same threads (memset, a plain C TEA loop), because these machines are shared
 * and absolute speeds drift. Rates are medians of interleaved repetitions. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench.h"
#include "cli.h"

/* ---- baselines on the same threads ------------------------------------------------------- */

typedef struct split {
    unsigned char *buf;
    size_t bytes;
    unsigned part, parts;
    tn_key key;
    unsigned rounds;
    int what; /* 0 memset, 1 plain TEA loop */
} split;

/* The straightforward counter-mode TEA a user would write: one block at a time. */
static void plain_tea(uint32_t *out, uint64_t c, size_t nblocks, const tn_key *k, unsigned rounds)
{
    size_t b;
    for (b = 0; b < nblocks; b++, c++) {
        uint32_t v0 = (uint32_t)c, v1 = (uint32_t)(c >> 32), sum = 0;
        unsigned r;
        for (r = 0; r < rounds; r++) {
            sum += 0x9E3779B9u;
            v0 += ((v1 << 4) + k->k[0]) ^ (v1 + sum) ^ ((v1 >> 5) + k->k[1]);
            v1 += ((v0 << 4) + k->k[2]) ^ (v0 + sum) ^ ((v0 >> 5) + k->k[3]);
        }
        out[2 * b] = v0;
        out[2 * b + 1] = v1;
    }
}

static void *split_main(void *arg)
{
    split *s = arg;
    size_t per = (s->bytes / s->parts) & ~(size_t)63;
    size_t from = per * s->part;
    size_t len = s->part + 1 == s->parts ? s->bytes - from : per;
    if (s->what == 0)
        memset(s->buf + from, (int)s->part + 1, len);
    else
        plain_tea((uint32_t *)(void *)(s->buf + from), from / 8, len / 8, &s->key, s->rounds);
    return NULL;
}

/* Run a baseline over buf on `threads` threads; returns seconds, or -1 if threads failed. */
static double baseline(int what, unsigned char *buf, size_t bytes, unsigned threads,
                       const tn_key *key, unsigned rounds)
{
    split parts[256];
    pthread_t tid[256];
    unsigned i, started = 0;
    double t0;
    if (threads > 256)
        threads = 256;
    if (threads == 0) /* part 0 always runs, on this thread */
        threads = 1;
    for (i = 0; i < threads; i++) {
        parts[i].buf = buf;
        parts[i].bytes = bytes;
        parts[i].part = i;
        parts[i].parts = threads;
        parts[i].key = *key;
        parts[i].rounds = rounds;
        parts[i].what = what;
    }
    t0 = bench_now();
    for (i = 1; i < threads; i++) {
        if (pthread_create(&tid[i], NULL, split_main, &parts[i]) != 0)
            break;
        started = i;
    }
    split_main(&parts[0]);
    for (i = 1; i <= started; i++)
        pthread_join(tid[i], NULL);
    if (started + 1 != threads)
        return -1.0;
    return bench_now() - t0;
}

/* ---- tables ------------------------------------------------------------------------------ */

/* Stream fill for each round count against memset and the plain loop, same threads. */
static int table_sweep(bench_ctx *b)
{
    static const unsigned rounds[] = {1, 2, 4, 8, 16, 32};
    size_t bytes = b->quick ? ((size_t)64 << 20) : ((size_t)256 << 20);
    int reps = b->quick ? 3 : 7;
    unsigned char *buf = malloc(bytes);
    size_t r;
    tn_stream s;
    if (!buf)
        return cli_fail("bench: out of memory for %zu MiB", bytes >> 20);
    memset(buf, 1, bytes); /* fault the pages in before timing */
    s.key = TN_KEY_FIXED;
    s.counter = 0;
    printf("\nStream fill, %zu MiB in one call, %u threads (GB/s; median of %d interleaved runs)\n",
           bytes >> 20, b->threads, reps);
    printf("  %-7s %10s %10s %10s %12s %12s\n", "rounds", "teanoise", "memset", "plain C",
           "vs memset", "vs plain C");
    for (r = 0; r < sizeof rounds / sizeof rounds[0]; r++) {
        double tf[16], tm[16], tp[16], f, m, p;
        int i;
        s.rounds = rounds[r];
        for (i = 0; i < reps; i++) {
            double t0 = bench_now();
            tn_status st = tn_fill_u32(&s, 0, (uint32_t *)(void *)buf, bytes / 4, b->threads);
            tf[i] = bench_now() - t0;
            if (st != TN_OK) {
                free(buf);
                return cli_status(st, "bench: stream fill");
            }
            tm[i] = baseline(0, buf, bytes, b->threads, &s.key, s.rounds);
            tp[i] = baseline(1, buf, bytes, b->threads, &s.key, s.rounds);
            if (tm[i] < 0 || tp[i] < 0) {
                free(buf);
                return cli_fail("bench: could not start %u threads", b->threads);
            }
        }
        f = (double)bytes / bench_median(tf, reps) / 1e9;
        m = (double)bytes / bench_median(tm, reps) / 1e9;
        p = (double)bytes / bench_median(tp, reps) / 1e9;
        printf("  TEA-%-3u %10.2f %10.2f %10.2f %11.2fx %11.2fx\n", rounds[r], f, m, p, f / m,
               f / p);
        {
            char name[32];
            snprintf(name, sizeof name, "tea%u", rounds[r]);
            bench_row(b, "stream_sweep", name, "cpu", f, "GB/s", f / m, "memset");
            bench_row(b, "stream_sweep", name, "cpu", f, "GB/s", f / p, "plain_c");
        }
    }
    free(buf);
    return CLI_OK;
}

/* The paper's Table 2: 2048 MB as 2048 calls of 1 MB, fixed against derived key; and the same
 * 2048 MB in one call. */
static int table_paper(bench_ctx *b)
{
    const size_t mb = (size_t)1 << 20;
    unsigned calls = b->quick ? 256 : 2048;
    size_t one = (size_t)calls * mb;
    unsigned char *buf = malloc(mb), *big = malloc(one);
    tn_stream s[2];
    double us[2][2], t;
    int k, pass;
    if (!buf || !big) {
        free(buf);
        free(big);
        return cli_fail("bench: out of memory for %u MB", calls);
    }
    memset(big, 1, one);
    s[0].key = TN_KEY_FIXED;
    s[1].key = tn_device_key(0, 2010);
    s[0].rounds = s[1].rounds = TN_ROUNDS_STREAM_DEFAULT;
    s[0].counter = s[1].counter = 0;
    /* Fixed and derived key take turns call by call (who goes first alternates too), so the
     * machine's drift falls on both alike: a 2% difference is then measurable on a shared VM.
     * Each key's time is its calls' sum in the least disturbed pass. The one-call figures
     * alternate the same way, best of the passes. */
    for (k = 0; k < 2; k++)
        us[k][0] = us[k][1] = 1e300;
    for (pass = 0; pass < (b->quick ? 3 : 5); pass++) {
        double sum[2] = {0.0, 0.0};
        unsigned c;
        int turn;
        for (c = 0; c < calls; c++) {
            for (turn = 0; turn < 2; turn++) {
                double t0;
                tn_status st;
                k = turn ^ (int)(c & 1);
                t0 = bench_now();
                st = tn_fill_bytes(&s[k], (uint64_t)c * mb, buf, mb, b->threads);
                sum[k] += bench_now() - t0;
                if (st != TN_OK) {
                    free(buf);
                    free(big);
                    return cli_status(st, "bench: stream fill");
                }
            }
        }
        for (k = 0; k < 2; k++)
            if (sum[k] * 1e6 < us[k][0])
                us[k][0] = sum[k] * 1e6;
        for (turn = 0; turn < 2; turn++) {
            double t0;
            k = turn ^ (pass & 1); /* alternate which key's big call goes first */
            t0 = bench_now();
            if (tn_fill_bytes(&s[k], 0, big, one, b->threads) != TN_OK) {
                free(buf);
                free(big);
                return cli_fail("bench: stream fill failed");
            }
            t = (bench_now() - t0) * 1e6;
            if (t < us[k][1])
                us[k][1] = t;
        }
    }
    printf("\nTable 2 (paper's protocol): %u MB as %u calls of 1 MB, TEA-8, C core, %u threads\n",
           calls, calls, b->threads);
    printf("  %-22s %14s %12s %14s %12s\n", "", "time (us)", "MB/s", "one call (us)", "MB/s");
    for (k = 0; k < 2; k++) {
        printf("  %-22s %14.0f %12.2f %14.0f %12.2f\n", k ? "derived key" : "fixed key", us[k][0],
               calls / (us[k][0] * 1e-6), us[k][1], calls / (us[k][1] * 1e-6));
        bench_row(b, "table2", k ? "derived" : "fixed", "cpu", calls / (us[k][0] * 1e-6), "MB/s",
                  us[0][0] / us[k][0], "fixed");
        bench_row(b, "table2_one_call", k ? "derived" : "fixed", "cpu",
                  calls / (us[k][1] * 1e-6), "MB/s", us[0][1] / us[k][1], "fixed");
    }
    printf("  derived/fixed speed: %.3f (1 MB calls), %.3f (one call)\n", us[0][0] / us[1][0],
           us[0][1] / us[1][1]);
    printf("  paper (GeForce GT 330M): fixed %.2f MB/s, derived %.2f MB/s, ratio %.3f\n",
           BENCH_PAPER_FIXED_MBS, BENCH_PAPER_DERIVED_MBS,
           BENCH_PAPER_DERIVED_MBS / BENCH_PAPER_FIXED_MBS);
    free(buf);
    free(big);
    return CLI_OK;
}

/* Samples per second of one noise image configuration (median of reps), or < 0 on failure. */
static double noise_rate(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                         float *img, unsigned threads, int reps, tn_status *st)
{
    double t[8];
    int i;
    for (i = 0; i < reps; i++) {
        double t0 = bench_now();
        *st = tn_noise_fill(p, kind, g, img, threads);
        t[i] = bench_now() - t0;
        if (*st != TN_OK)
            return -1.0;
    }
    return (double)g->width * g->height / bench_median(t, reps) / 1e6;
}

/* Noise samples per second over a whole image: gradient (2D/3D, 1 and 6 octaves of fBm),
 * value (2D/3D, 1 octave), simplex and cellular noise (2D/3D), by the vector variant in use
 * and, in the same run, by the scalar reference (the point functions, sample by sample) on a
 * smaller image. */
static int table_noise(bench_ctx *b)
{
    static const struct {
        tn_noise_kind kind;
        int dims, oct;
        const char *label, *name;
    } rows[] = {
        {TN_NOISE_GRADIENT, 2, 1, "2D gradient, 1 octave", "gradient2d_1oct"},
        {TN_NOISE_FBM, 2, 6, "2D gradient, 6 octaves", "gradient2d_6oct"},
        {TN_NOISE_GRADIENT, 3, 1, "3D gradient, 1 octave", "gradient3d_1oct"},
        {TN_NOISE_FBM, 3, 6, "3D gradient, 6 octaves", "gradient3d_6oct"},
        {TN_NOISE_VALUE, 2, 1, "2D value, 1 octave", "value2d_1oct"},
        {TN_NOISE_VALUE, 3, 1, "3D value, 1 octave", "value3d_1oct"},
        {TN_NOISE_GRADIENT, 4, 1, "4D gradient, 1 octave", "gradient4d_1oct"},
        {TN_NOISE_SIMPLEX, 2, 1, "2D simplex", "simplex2d"},
        {TN_NOISE_SIMPLEX, 3, 1, "3D simplex", "simplex3d"},
        {TN_NOISE_CELLULAR, 2, 1, "2D cellular (F1, Eucl.)", "cellular2d"},
        {TN_NOISE_CELLULAR, 3, 1, "3D cellular (F1, Eucl.)", "cellular3d"},
        {TN_NOISE_SIMPLEX, 4, 1, "4D simplex", "simplex4d"},
    };
    uint32_t side = b->quick ? 1024 : 2048, sside = b->quick ? 256 : 512;
    size_t n = (size_t)side * side, r;
    float *img = malloc(n * sizeof *img);
    int reps = b->quick ? 3 : 5;
    const char *isa = tn_isa_name();
    tn_noise_params p;
    tn_status st;
    if (!img)
        return cli_fail("bench: out of memory");
    tn_noise_params_default(&p);
    printf("\nNoise images, %ux%u (scalar: %ux%u), 4 rounds, scale 1/37, %u threads "
           "(M samples/s, median of %d)\n",
           side, side, sside, sside, b->threads, reps);
    printf("  %-24s %10s %10s %8s\n", "", isa, "scalar", "ratio");
    for (r = 0; r < sizeof rows / sizeof rows[0]; r++) {
        tn_grid g = tn_grid_make(side, side, 1.0f / 37), gs = tn_grid_make(sside, sside, 1.0f / 37);
        double rate, srate;
        char name[64];
        g.dims = gs.dims = rows[r].dims;
        g.z = gs.z = 0.3f;
        g.w = gs.w = 0.6f;
        p.octaves = (unsigned)rows[r].oct;
        /* 4D has no vector kernel: the same image size as the scalar row */
        rate = noise_rate(&p, rows[r].kind, rows[r].dims == 4 ? &gs : &g, img, b->threads, reps,
                          &st);
        if (rate >= 0.0 && tn_isa_select("scalar") == TN_OK) {
            srate = noise_rate(&p, rows[r].kind, &gs, img, b->threads, reps, &st);
            /* back to the variant measured (TEANOISE_ISA's), not the best one */
            if (tn_isa_select(isa) != TN_OK)
                st = TN_ERR_UNSUPPORTED;
        } else {
            srate = -1.0;
        }
        if (rate < 0.0 || srate < 0.0) {
            free(img);
            return cli_status(st, "bench: noise");
        }
        printf("  %-24s %10.1f %10.1f %7.1fx\n", rows[r].label, rate, srate, rate / srate);
        bench_row(b, "noise", rows[r].name, "cpu", rate, "Msamples/s", rate / srate,
                  "scalar point functions");
        snprintf(name, sizeof name, "%s_scalar", rows[r].name);
        bench_row(b, "noise", name, "cpu", srate, "Msamples/s", 0, "");
    }
    free(img);
    return CLI_OK;
}

/* teagen raw > /dev/null against the core fill of the same bytes into a 4 MiB buffer. */
static int table_raw(bench_ctx *b)
{
    uint64_t bytes = b->quick ? ((uint64_t)512 << 20) : ((uint64_t)4 << 30);
    size_t chunk = (size_t)4 << 20;
    unsigned char *buf = malloc(chunk);
    char arg[64], thr[16];
    double traw = 1e300, tcore = 1e300;
    int pass;
    tn_stream s;
    if (!buf)
        return cli_fail("bench: out of memory");
    snprintf(arg, sizeof arg, "%llu", (unsigned long long)bytes);
    snprintf(thr, sizeof thr, "%u", b->threads);
    s.key = TN_KEY_FIXED;
    s.rounds = TN_ROUNDS_STREAM_DEFAULT;
    s.counter = 0;
    for (pass = 0; pass < 3; pass++) {
        uint64_t done;
        int status;
        double t0;
        pid_t pid;
        fflush(NULL); /* the child must not inherit (and flush again) our buffered tables */
        t0 = bench_now();
        pid = fork();
        if (pid < 0) {
            free(buf);
            return cli_fail("bench: fork: %s", cli_strerror(errno));
        }
        if (pid == 0) {
            if (!freopen("/dev/null", "w", stdout))
                _exit(127);
            /* This very binary, even if the file on disk has been replaced since. */
            execl("/proc/self/exe", "teagen", "raw", "--backend", "cpu", "--threads", thr, "--bytes", arg,
                  (char *)NULL);
            _exit(127);
        }
        if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            free(buf);
            return cli_fail("bench: teagen raw failed (status %d)", status);
        }
        t0 = bench_now() - t0;
        if (t0 < traw)
            traw = t0;
        t0 = bench_now();
        for (done = 0; done < bytes; done += chunk)
            if (tn_fill_bytes(&s, done, buf, chunk, b->threads) != TN_OK) {
                free(buf);
                return cli_fail("bench: stream fill failed");
            }
        t0 = bench_now() - t0;
        if (t0 < tcore)
            tcore = t0;
    }
    printf("\nteagen raw > /dev/null, %llu MiB, TEA-8: %.2f GB/s; core fill into a 4 MiB buffer: "
           "%.2f GB/s; ratio %.2f\n",
           (unsigned long long)(bytes >> 20), bytes / traw / 1e9, bytes / tcore / 1e9,
           tcore / traw);
    bench_row(b, "raw", "teagen_raw_devnull", "cpu", bytes / traw / 1e9, "GB/s", tcore / traw,
              "core_fill");
    free(buf);
    return CLI_OK;
}

/* The tables in the order they run: the name --only takes, and the line --help gives. */
static const struct {
    const char *name, *help;
    int (*run)(bench_ctx *b);
} tables[] = {
    {"sweep", "stream fill for rounds 1..32 against memset and a plain C loop", table_sweep},
    {"paper", "the paper's Table 2: 2048 x 1 MB calls, fixed against derived key", table_paper},
    {"noise", "gradient (2D/3D/4D, 1 and 6 octaves), value, simplex and cellular\n"
              "          noise, against the scalar points",
     table_noise},
    {"raw", "teagen raw > /dev/null against the core fill", table_raw},
    {"opencl", "per OpenCL device: Table 2, the rounds sweep against a store kernel, noise",
     bench_opencl},
};
enum { NTABLES = sizeof tables / sizeof tables[0] };

static void help(void)
{
    int k;
    printf("usage: teagen bench [--quick] [--threads T] [--csv FILE] [--only LIST]\n\n"
           "Speed tables, each figure a ratio measured in the same run:\n");
    for (k = 0; k < NTABLES; k++)
        printf("  %-7s %s\n", tables[k].name, tables[k].help);
    printf("  --quick       smaller sizes, fewer repetitions (under a minute)\n"
           "  --threads T   threads for the C core and the baselines (default: all cores)\n"
           "  --csv FILE    also write table,name,backend,value,unit,ratio,ratio_to rows\n"
           "  --only LIST   comma-separated tables to run (default: all)\n");
}

static int wanted(const char *only, const char *name)
{
    const char *p = only;
    size_t n = strlen(name);
    if (!only)
        return 1;
    while ((p = strstr(p, name)) != NULL) {
        if ((p == only || p[-1] == ',') && (p[n] == '\0' || p[n] == ','))
            return 1;
        p += n;
    }
    return 0;
}

int cmd_bench(int argc, char **argv)
{
    enum { O_QUICK = 256, O_THREADS, O_CSV, O_ONLY };
    static const struct option opts[] = {{"quick", no_argument, 0, O_QUICK},
                                         {"threads", required_argument, 0, O_THREADS},
                                         {"csv", required_argument, 0, O_CSV},
                                         {"only", required_argument, 0, O_ONLY},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    bench_ctx b;
    const char *csv = NULL, *only = NULL;
    int c, rc = CLI_OK, k, ntables = 0, done = 0;
    cli_progress prog;
    char label[64];
    double t0 = bench_now();
    struct rusage ru;
    memset(&b, 0, sizeof b);
    optind = 1;
    while ((c = cli_getopt(argc, argv, "h", opts)) != -1) {
        switch (c) {
        case O_QUICK: b.quick = 1; break;
        case O_THREADS:
            if (cli_parse_uint(optarg, 1, 256, &b.threads))
                return cli_usage("--threads: expected 1..256, got '%s'", optarg);
            break;
        case O_CSV:
            if (!*optarg)
                return cli_usage("--csv: empty file name");
            csv = optarg;
            break;
        case O_ONLY: only = optarg; break;
        case 'h': help(); return CLI_OK;
        default: return CLI_USAGE;
        }
    }
    if (optind < argc)
        return cli_usage("bench: unexpected argument '%s'", argv[optind]);
    if (only) {
        char buf[256], names[128] = "", *tok, *save = NULL;
        size_t len = strlen(only);
        if (len >= sizeof buf)
            return cli_usage("--only: list too long");
        if (len == 0 || only[0] == ',' || only[len - 1] == ',' || strstr(only, ",,"))
            return cli_usage("--only: expected tables like sweep,noise, got '%s'", only);
        strcpy(buf, only);
        for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            for (k = 0; k < NTABLES; k++)
                if (strcmp(tok, tables[k].name) == 0)
                    break;
            if (k < NTABLES)
                continue;
            for (k = 0; k < NTABLES; k++)
                snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s",
                         k ? ", " : "", tables[k].name);
            return cli_usage("--only: unknown table '%s' (%s)", tok, names);
        }
    }
    if (b.threads == 0)
        b.threads = tn_default_threads();
    if (csv) {
        static const char head[] = "table,name,backend,value,unit,ratio,ratio_to\n";
        tn_status st = cli_output_open(&b.csv, csv);
        if (st != TN_OK)
            return cli_output_fail(csv, st);
        b.csv_st = tn_output_write(b.csv, head, sizeof head - 1);
    }
    /* Progress by tables, when the tables themselves do not show it (stdout not a terminal). */
    cli_progress_begin(&prog, "bench");
    if (isatty(STDOUT_FILENO))
        prog.on = 0;
    printf("teagen bench %s: %u threads, %s run\n", tn_version_string(), b.threads,
           b.quick ? "quick" : "full");
    for (k = 0; k < NTABLES; k++)
        ntables += wanted(only, tables[k].name);
    for (k = 0; k < NTABLES && rc == CLI_OK; k++) {
        if (!wanted(only, tables[k].name))
            continue;
        snprintf(label, sizeof label, "bench: %s table", tables[k].name);
        cli_progress_label(&prog, label);
        cli_progress_report(&prog, done, ntables);
        rc = tables[k].run(&b);
        cli_progress_report(&prog, ++done, ntables);
    }
    cli_progress_end(&prog);
    if (getrusage(RUSAGE_SELF, &ru) == 0)
        printf("\npeak memory (RSS): %ld MiB; whole run: %.1f s (%s variant)\n",
               ru.ru_maxrss / 1024, bench_now() - t0, tn_isa_name());
    if (b.csv) {
        tn_status st = b.csv_st;
        if (rc == CLI_OK && st == TN_OK)
            st = cli_output_commit(b.csv);
        else
            cli_output_abort(b.csv);
        if (rc == CLI_OK && st != TN_OK)
            rc = cli_output_fail(csv, st);
    }
    return rc;
}
