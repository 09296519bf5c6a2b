/* tn_dist_stats - the distributions against their laws: Kolmogorov-Smirnov and Anderson-Darling
 * of 10^8 normals and exponentials (float and double), moments and tail counts, chi-square of
 * integers, for a fixed and a derived key over rounds 4 to 8; and the figures of
 * docs/QUALITY.md (histograms against the density, log scale). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "battery.h" /* verdict thresholds */
#include "dist_tests.h"
#include "opts.h"
#include "plot.h"
#include "pvalue.h"

static void help(void)
{
    printf("usage: tn_dist_stats [--count N] [--rounds LIST] [--keys fixed,derived] [--threads T]\n"
           "                     [--md FILE] [--figures DIR] [-v]\n\n"
           "Draws N values (default 10^8) of each distribution from the library for each key and\n"
           "round count and tests them against their laws: normal (mean 0, sd 1) and\n"
           "exponential (rate 1), float and double, by KS and Anderson-Darling over the whole\n"
           "sorted sample, z-scores of mean, variance, skewness and kurtosis, and the counts\n"
           "beyond |z| = 4, 5 (x = 10, 15) against Poisson; integers by chi-square. Every\n"
           "p-value below %g is FAIL, below %g WEAK (about 1 in 1000 for a good generator).\n\n"
           "  --count N      values per draw (K/M/G suffixes; default 100000000)\n"
           "  --rounds LIST  comma-separated TEA rounds (default 4,5,6,7,8)\n"
           "  --keys LIST    fixed and/or derived (tn_device_key(1, 2010)); default both\n"
           "  --threads T    threads, 0..256 (default 0: every core)\n"
           "  --md FILE      write the tables there instead of standard output\n"
           "  --figures DIR  also write DIR/dist_normal.png and DIR/dist_exponential.png (float\n"
           "                 draws, rounds 8, fixed key: histogram against the density, log10)\n"
           "  -v             progress on stderr\n",
           ST_FAIL_BELOW, ST_WEAK_BELOW);
}

static double worst(double a, double b)
{
    return isnan(b) ? a : b < a ? b : a;
}

static const char *verdict(double p)
{
    return st_verdict_name(st_verdict_of(p));
}

/* A histogram of x[0..n) (280 bins over [-7, 7) or [0, 24)) as log10 of the density, with the
 * law's log10 density, into a PNG. Empty bins leave gaps. */
static st_series series(const double *x, const double *y, size_t n, float r, float g, float b,
                        const char *label)
{
    st_series s;
    s.x = x;
    s.y = y;
    s.n = n;
    s.color.r = r;
    s.color.g = g;
    s.color.b = b;
    s.label = label;
    return s;
}

static int figure(const float *x, size_t n, st_law law, const char *path)
{
    enum { BINS = 280, FINE = 561 };
    double lo = law == ST_LAW_NORMAL ? -7.0 : 0.0, hi = law == ST_LAW_NORMAL ? 7.0 : 24.0;
    double w = (hi - lo) / BINS, cx[BINS], cy[BINS], fx[FINE], fy[FINE];
    uint64_t count[BINS] = {0};
    st_series s[2];
    st_plot p;
    size_t i;
    tn_status st;
    char label[96];
    for (i = 0; i < n; i++) {
        double v = (double)x[i];
        if (v >= lo && v < hi)
            count[(size_t)((v - lo) / w)]++;
    }
    for (i = 0; i < BINS; i++) {
        cx[i] = lo + ((double)i + 0.5) * w;
        cy[i] = count[i] ? log10((double)count[i] / ((double)n * w)) : NAN;
    }
    for (i = 0; i < FINE; i++) {
        fx[i] = lo + (hi - lo) * (double)i / (FINE - 1);
        /* log10 of the density: -x^2 / 2 / ln 10 - log10(sqrt(2 pi)), or -x / ln 10 */
        fy[i] = law == ST_LAW_NORMAL
                    ? -0.5 * fx[i] * fx[i] / log(10.0) - log10(sqrt(2.0 * 3.14159265358979323846))
                    : -fx[i] / log(10.0);
    }
    snprintf(label, sizeof label, "teanoise, %zu float values, 8 rounds, fixed key", n);
    s[0] = series(fx, fy, FINE, 0.85f, 0.2f, 0.15f,
                  law == ST_LAW_NORMAL ? "density of N(0, 1)" : "density of Exp(1)");
    s[1] = series(cx, cy, BINS, 0.1f, 0.3f, 0.8f, label);
    memset(&p, 0, sizeof p);
    p.title = law == ST_LAW_NORMAL ? "tn_fill_normal_f32: histogram against the density"
                                   : "tn_fill_exponential_f32: histogram against the density";
    p.xlabel = law == ST_LAW_NORMAL ? "z" : "x";
    p.ylabel = "log10 density";
    p.xmin = lo;
    p.xmax = hi;
    p.ymin = law == ST_LAW_NORMAL ? -9.0 : -10.5;
    p.ymax = 1.3; /* room for the legend above the curve */
    p.series = s;
    p.nseries = 2;
    p.hline = NAN;
    st = st_plot_write(&p, path);
    if (st != TN_OK)
        return st_fail("%s: %s", path, tn_strerror(st));
    return ST_EXIT_OK;
}

typedef struct run {
    size_t n;
    unsigned threads;
    int verbose;
    const char *figdir;
    void *buf; /* n doubles */
} run;

static int real_row(FILE *md, const run *r, const tn_stream *s, const char *keyname, int kind,
                    int dbl)
{
    st_law law = kind == 0 ? ST_LAW_NORMAL : ST_LAW_EXPONENTIAL;
    tn_status st;
    st_moments m;
    st_gof g;
    double p;
    int sorted;
    if (kind == 0)
        st = dbl ? tn_fill_normal_f64(s, 0, r->buf, r->n, 0.0, 1.0, r->threads)
                 : tn_fill_normal_f32(s, 0, r->buf, r->n, 0.0f, 1.0f, r->threads);
    else
        st = dbl ? tn_fill_exponential_f64(s, 0, r->buf, r->n, 1.0, r->threads)
                 : tn_fill_exponential_f32(s, 0, r->buf, r->n, 1.0f, r->threads);
    if (st != TN_OK)
        return st_fail("generating: %s", tn_strerror(st));
    if (dbl) {
        st_moments_f64(r->buf, r->n, law, &m);
        sorted = st_sort_f64(r->buf, r->n);
    } else {
        st_moments_f32(r->buf, r->n, law, &m);
        if (r->figdir && s->rounds == 8 && strcmp(keyname, "fixed") == 0) {
            char path[4096];
            int rc;
            snprintf(path, sizeof path, "%s/%s", r->figdir,
                     kind == 0 ? "dist_normal.png" : "dist_exponential.png");
            if ((rc = figure(r->buf, r->n, law, path)) != ST_EXIT_OK)
                return rc;
        }
        sorted = st_sort_f32(r->buf, r->n);
    }
    if (sorted != 0)
        return st_fail("out of memory sorting %zu values", r->n);
    if (dbl)
        st_gof_sorted_f64(r->buf, r->n, law, r->threads, &g);
    else
        st_gof_sorted_f32(r->buf, r->n, law, r->threads, &g);
    p = worst(g.ks_p, g.ad_p);
    p = worst(p, st_normal_2sided(m.z_mean));
    p = worst(p, st_normal_2sided(m.z_var));
    if (law == ST_LAW_NORMAL) {
        p = worst(p, st_normal_2sided(m.z_skew));
        p = worst(p, st_normal_2sided(m.z_kurt));
    }
    p = worst(p, m.tail_p[0]);
    p = worst(p, m.tail_p[1]);
    {
        char zs[32] = "-", zk[32] = "-"; /* the exponential's have no simple standard error */
        if (law == ST_LAW_NORMAL) {
            snprintf(zs, sizeof zs, "%+.2f", m.z_skew);
            snprintf(zk, sizeof zk, "%+.2f", m.z_kurt);
        }
        fprintf(md,
                "| %s | %u | %s %s | %.3g | %.3g | %.3f | %.3g | %+.2f | %+.2f | %s | %s | "
                "%llu (%.0f), p %.2g | %llu (%.1f), p %.2g | %s |\n",
                keyname, s->rounds, kind == 0 ? "normal" : "exponential", dbl ? "f64" : "f32",
                g.ks_d, g.ks_p, g.ad_a2, g.ad_p, m.z_mean, m.z_var, zs, zk,
                (unsigned long long)m.tail[0], m.tail_expect[0], m.tail_p[0],
                (unsigned long long)m.tail[1], m.tail_expect[1], m.tail_p[1], verdict(p));
    }
    fflush(md);
    if (r->verbose)
        fprintf(stderr, "%s rounds %u %s %s: KS p %.3g, AD p %.3g\n", keyname, s->rounds,
                kind == 0 ? "normal" : "exponential", dbl ? "f64" : "f32", g.ks_p, g.ad_p);
    return ST_EXIT_OK;
}

static int int_row(FILE *md, const run *r, const tn_stream *s, const char *keyname, int i)
{
    static const struct {
        int64_t lo, hi;
        int i32;
        unsigned cells;
        const char *what;
    } c[] = {{0, 6, 0, 6, "[0, 6), i64"},
             {-1000, 1000, 1, 2000, "[-1000, 1000), i32"},
             {0, 3000000000, 0, 1024, "[0, 3e9), 1024 cells"},
             {INT64_MIN, INT64_MAX, 0, 1024, "[-2^63, 2^63 - 1), 1024 cells"}};
    int64_t *v = r->buf;
    double chi2 = 0.0, p;
    tn_status st;
    if (c[i].i32) {
        int32_t *w = r->buf;
        size_t k;
        st = tn_fill_integers_i32(s, 0, w, r->n, (int32_t)c[i].lo, (int32_t)c[i].hi, r->threads);
        /* widen in place from the end */
        for (k = r->n; st == TN_OK && k-- > 0;)
            v[k] = w[k];
    } else {
        st = tn_fill_integers_i64(s, 0, v, r->n, c[i].lo, c[i].hi, r->threads);
    }
    if (st != TN_OK)
        return st_fail("generating: %s", tn_strerror(st));
    p = st_chi2_int64(v, r->n, c[i].lo, c[i].hi, c[i].cells, &chi2);
    fprintf(md, "| %s | %u | %s | %u | %.1f | %.3g | %s |\n", keyname, s->rounds, c[i].what,
            c[i].cells - 1, chi2, p, verdict(isnan(p) ? 0.0 : p));
    fflush(md);
    return ST_EXIT_OK;
}

/* Row i (0..3) of the real table: normal f32 and f64, then exponential f32 and f64. */
static int real_row_at(FILE *md, const run *r, const tn_stream *s, const char *keyname, int i)
{
    return real_row(md, r, s, keyname, i / 2, i % 2);
}

/* A table's four rows (row 0..3) for each key asked for (use_key: fixed, derived) and each
 * round count, in that order, up to the first failure. */
static int table_rows(FILE *md, const run *r, const int use_key[2], const unsigned *rounds,
                      size_t nrounds,
                      int (*row)(FILE *, const run *, const tn_stream *, const char *, int))
{
    int rc = ST_EXIT_OK, k, i;
    size_t ri;
    for (k = 0; k < 2 && rc == ST_EXIT_OK; k++) {
        if (!use_key[k])
            continue;
        for (ri = 0; ri < nrounds && rc == ST_EXIT_OK; ri++) {
            tn_stream s;
            s.key = k == 0 ? TN_KEY_FIXED : tn_device_key(1, 2010);
            s.rounds = rounds[ri];
            s.counter = 0;
            for (i = 0; i < 4 && rc == ST_EXIT_OK; i++)
                rc = row(md, r, &s, k == 0 ? "fixed" : "derived", i);
        }
    }
    return rc;
}

/* --keys: "fixed", "derived" or both, comma-separated. */
static int parse_keys(char *list, int use_key[2])
{
    char *tok;
    use_key[0] = use_key[1] = 0;
    if (!st_list_ok(list))
        return -1;
    for (tok = strtok(list, ","); tok; tok = strtok(NULL, ",")) {
        if (strcmp(tok, "fixed") == 0)
            use_key[0] = 1;
        else if (strcmp(tok, "derived") == 0)
            use_key[1] = 1;
        else
            return -1;
    }
    return 0;
}

static int parse_rounds(char *list, unsigned *out, size_t *n)
{
    char *tok;
    *n = 0;
    if (!st_list_ok(list))
        return -1;
    for (tok = strtok(list, ","); tok; tok = strtok(NULL, ",")) {
        uint64_t r;
        if (*n >= 64 || st_parse_u64(tok, 0, TN_ROUNDS_MIN, TN_ROUNDS_MAX, &r) != 0)
            return -1;
        out[(*n)++] = (unsigned)r;
    }
    return *n ? 0 : -1;
}

int main(int argc, char **argv)
{
    static const struct option lo[] = {
        {"count", required_argument, NULL, 'n'},   {"rounds", required_argument, NULL, 'r'},
        {"keys", required_argument, NULL, 'k'},    {"threads", required_argument, NULL, 'T'},
        {"md", required_argument, NULL, 'M'},      {"figures", required_argument, NULL, 'F'},
        {"help", no_argument, NULL, 'h'},          {NULL, 0, NULL, 0}};
    unsigned rounds[64] = {4, 5, 6, 7, 8};
    size_t nrounds = 5;
    uint64_t count = 100000000u, threads = 0;
    int use_key[2] = {1, 1}, opt, rc = ST_EXIT_OK;
    const char *md_path = NULL;
    st_out md_out;
    FILE *md = stdout;
    run r;

    st_prog = "tn_dist_stats";
    memset(&r, 0, sizeof r);
    while ((opt = getopt_long(argc, argv, "vh", lo, NULL)) != -1) {
        switch (opt) {
        case 'n':
            if (st_parse_u64(optarg, 1, 1000, (uint64_t)1 << 32, &count) != 0)
                return st_usage("--count must be 1000..2^32 (K/M/G suffixes), not '%s'", optarg);
            break;
        case 'r':
            if (parse_rounds(optarg, rounds, &nrounds) != 0)
                return st_usage("--rounds: expected a list like 4,8 of 1..64");
            break;
        case 'k':
            if (parse_keys(optarg, use_key) != 0)
                return st_usage("--keys: expected fixed, derived or both");
            break;
        case 'T':
            if (st_parse_u64(optarg, 0, 0, 256, &threads) != 0)
                return st_usage("--threads must be 0..256, not '%s'", optarg);
            break;
        case 'M': md_path = optarg; break;
        case 'F': r.figdir = optarg; break;
        case 'v': r.verbose = 1; break;
        case 'h': help(); return ST_EXIT_OK;
        default: return ST_EXIT_USAGE;
        }
    }
    if (optind < argc)
        return st_usage("unexpected argument '%s' (see --help)", argv[optind]);
    /* The figures come from one draw; without it, or without their folder, they would fail or
     * be missing only after the tables' hours of work. */
    if (r.figdir) {
        size_t i;
        for (i = 0; i < nrounds && rounds[i] != 8; i++)
            ;
        if (i == nrounds || !use_key[0])
            return st_usage("--figures needs rounds 8 and the fixed key among --rounds and --keys");
        if (st_out_dir(r.figdir) != ST_EXIT_OK)
            return ST_EXIT_FAIL;
    }
    r.n = (size_t)count;
    r.threads = (unsigned)threads;
    r.buf = malloc(r.n * sizeof(double));
    if (!r.buf)
        return st_fail("out of memory for %zu values", r.n);
    if (md_path && !(md = st_out_open(&md_out, md_path))) {
        free(r.buf);
        return st_fail("cannot create %s: %s", md_path, st_out_why(&md_out));
    }
    fprintf(md, "Normals (mean 0, sd 1) and exponentials (rate 1), %zu values a draw; the tail "
                "columns are |z| > 4 and > 5 (normal) or x > 10 and > 15 (exponential): count "
                "(expected), Poisson p.\n\n",
            r.n);
    fprintf(md, "| key | rounds | draw | KS D | KS p | AD A^2 | AD p | z mean | z var | z skew | "
                "z kurt | tail 1 | tail 2 | verdict |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    rc = table_rows(md, &r, use_key, rounds, nrounds, real_row_at);
    fprintf(md, "\nIntegers, %zu values a draw: Pearson chi-square against equal cells.\n\n"
                "| key | rounds | range | df | chi^2 | p | verdict |\n"
                "|---|---|---|---|---|---|---|\n",
            r.n);
    if (rc == ST_EXIT_OK)
        rc = table_rows(md, &r, use_key, rounds, nrounds, int_row);
    free(r.buf);
    if (md_path && st_out_close(&md_out, rc == ST_EXIT_OK) != 0)
        rc = st_fail("writing %s: %s", md_path, st_out_why(&md_out));
    else if (!md_path && fflush(stdout) != 0 && rc == ST_EXIT_OK)
        rc = st_fail("writing standard output: %s", strerror(errno));
    return rc;
}
