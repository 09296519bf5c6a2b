/* test_stats.c - the statistics of stats/: p-value functions against independent reference
 * values (stats/ref_pvalues.py: closed forms, Steck's determinant in exact arithmetic), and every
 * test on known-good input (the library's TEA-8 stream, splitmix64 written here) passing and on
 * known-bad input (a counter, LCG low bits, the literal Figure-3 TEA and TEA at 2 rounds)
 * failing, so none can pass everything silently. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../stats/battery.h"
#include "../stats/canvas.h"
#include "../stats/font.h"
#include "../stats/gen.h"
#include "../stats/noisefig.h"
#include "../stats/pvalue.h"
#include "teanoise_core.h"
#include "../stats/spectrum.h"
#include "tn_test.h"

static int close_rel(double got, double want, double rel)
{
    return fabs(got - want) <= rel * fabs(want);
}

/* ---- p-values -------------------------------------------------------------------------- */

/* From stats/ref_pvalues.py: {x, df, P(X >= x)} by closed forms for integer df. */
static const double chi2_kat[][3] = {
    {3.841458820694124, 1, 0.050000000000000079},
    {10, 2, 0.006737946999085467},
    {18.307038053275146, 10, 0.050000000000000044},
    {0.10000000000000001, 4, 0.99879089572574975},
    {50, 100, 0.99999304669474764},
    {293.24779999999998, 255, 0.050000146005518935},
    {200, 255, 0.995425444541996},
    {600, 255, 7.5319737522783009e-30},
    {0.001, 3, 0.9999915920809419},
    {66000, 65535, 0.099707849237855528},
    {64800, 65535, 0.97912391837983292},
    {120, 99, 0.074243855805965459},
    {1, 1, 0.31731050786291404},
};

START_TEST(test_chi2_known_values)
{
    size_t i;
    for (i = 0; i < sizeof chi2_kat / sizeof chi2_kat[0]; i++) {
        double p = st_chi2_sf(chi2_kat[i][0], chi2_kat[i][1]);
        ck_assert_msg(close_rel(p, chi2_kat[i][2], 1e-9), "chi2 x=%g df=%g: %.17g, want %.17g",
                      chi2_kat[i][0], chi2_kat[i][1], p, chi2_kat[i][2]);
    }
    /* P + Q = 1 on both sides of the series / fraction switch. */
    ck_assert(fabs(st_gamma_p(7.5, 3.0) + st_gamma_q(7.5, 3.0) - 1.0) < 1e-14);
    ck_assert(fabs(st_gamma_p(7.5, 12.0) + st_gamma_q(7.5, 12.0) - 1.0) < 1e-14);
    ck_assert(st_chi2_sf(0.0, 5.0) == 1.0);
    ck_assert(isnan(st_chi2_sf(1.0, 0.0)));
    ck_assert(isnan(st_gamma_q(-1.0, 1.0)));
}
END_TEST

START_TEST(test_normal_known_values)
{
    /* Python: 0.5 * math.erfc(z / sqrt(2)). */
    static const double kat[][2] = {{0, 0.5},
                                    {1.959963984540054, 0.025000000000000019},
                                    {-1, 0.84134474606854293},
                                    {5, 2.866515718791946e-07},
                                    {8, 6.2209605742718194e-16}};
    size_t i;
    for (i = 0; i < sizeof kat / sizeof kat[0]; i++)
        ck_assert_msg(close_rel(st_normal_sf(kat[i][0]), kat[i][1], 1e-12), "z=%g", kat[i][0]);
    ck_assert(close_rel(st_normal_2sided(-1.959963984540054), 0.05, 1e-12));
    /* chi-square with 1 df is the square of a normal. */
    ck_assert(close_rel(st_chi2_sf(2.5 * 2.5, 1.0), st_normal_2sided(2.5), 1e-12));
}
END_TEST

START_TEST(test_ks_known_values)
{
    /* Kolmogorov's limit: both series in Python. */
    static const double kq[][2] = {
        {0.3, 0.99999069419866549},   {0.5, 0.96394524366487511}, {0.8, 0.54414241157419796},
        {1, 0.26999967167735456},     {1.3581, 0.0499996304316674},
        {1.6276, 0.010001537333060776}, {2, 0.00067092525577969533},
        {3, 3.0459959489425258e-08}};
    /* Two-sided exact P(D_n >= d): Steck's determinant in exact rationals up to n = 100. */
    static const double ks[][3] = {
        {5, 0.3, 0.664},
        {10, 0.2, 0.74871904},
        {10, 0.4, 0.058989245199999998},
        {20, 0.25, 0.13762569836717625},
        {30, 0.1, 0.89607826800508972},
        {64, 0.1, 0.51208799213376088},
        {64, 0.2, 0.010153367486566645},
        {64, 0.3, 1.3240647991817648e-05},
        {64, 0.45, 2.39524667382939e-12},
        {100, 0.15, 0.019839242125646039},
        /* 100 < n <= 1000 (256 sub-streams, the 511 flatness bins): Noe's recursion in
         * 40-digit decimal arithmetic, itself checked against Steck's determinant. */
        {101, 0.1, 0.24770602501432232},
        {256, 0.05, 0.5276698480398867},
        {256, 0.1, 0.011101562821488293},
        {256, 0.13, 0.00031217326276158295},
        {511, 0.05, 0.15017849119449095},
        {511, 0.08, 0.0027188075243162763},
        {1000, 0.03, 0.32269024641329991},
        {1000, 0.05, 0.013012071309966901}};
    /* One-sided exact P(D_n^+ >= d): Birnbaum-Tingey in exact rationals. */
    static const double sm[][3] = {{1, 0.5, 0.5},
                                   {10, 0.3, 0.13546355560000001},
                                   {64, 0.1, 0.26050260780791246},
                                   {64, 0.5, 1.2741549181724169e-15},
                                   {200, 0.2, 8.6589373086541831e-08}};
    size_t i;
    for (i = 0; i < sizeof kq / sizeof kq[0]; i++)
        ck_assert_msg(close_rel(st_kolmogorov_q(kq[i][0]), kq[i][1], 1e-12), "Q(%g)", kq[i][0]);
    for (i = 0; i < sizeof ks / sizeof ks[0]; i++) {
        double p = st_ks_sf((size_t)ks[i][0], ks[i][1]);
        ck_assert_msg(close_rel(p, ks[i][2], 1e-9), "KS n=%g d=%g: %.17g want %.17g", ks[i][0],
                      ks[i][1], p, ks[i][2]);
    }
    for (i = 0; i < sizeof sm / sizeof sm[0]; i++)
        ck_assert_msg(close_rel(st_smirnov_sf((size_t)sm[i][0], sm[i][1]), sm[i][2], 1e-12),
                      "Smirnov n=%g d=%g", sm[i][0], sm[i][1]);
    /* The tabled 5% critical value for n = 10 (0.40925), and large n near the limit. */
    ck_assert(fabs(st_ks_sf(10, 0.40925) - 0.05) < 2e-4);
    ck_assert(fabs(st_ks_sf(5000, 1.3581 / sqrt(5000.0)) - 0.05) < 2e-3);
    ck_assert(st_ks_sf(10, 0.0) == 1.0 && st_ks_sf(10, 1.0) == 0.0);
}
END_TEST

START_TEST(test_ks_statistic)
{
    /* D of {0.1, 0.5, 0.9} against uniform, by hand: i/n - x(i) = .2333, .1667, .1 and
     * x(i) - (i-1)/n = .1, .1667, .2333, so D = 1/3 - 0.1. */
    const double x[3] = {0.9, 0.1, 0.5};
    double d = st_ks_uniform_d(x, 3);
    ck_assert(fabs(d - (1.0 / 3.0 - 0.1)) < 1e-15);
    /* Evenly spread p-values pass, piled-up ones fail. */
    {
        double e[100], piled[100];
        size_t i;
        for (i = 0; i < 100; i++) {
            e[i] = ((double)i + 0.5) / 100.0;
            piled[i] = 0.001 * (double)i / 100.0;
        }
        ck_assert(st_ks_uniform(e, 100, NULL) > 0.99);
        ck_assert(st_ks_uniform(piled, 100, NULL) < 1e-30);
    }
}
END_TEST

/* ---- tests on streams ------------------------------------------------------------------ */

#define NSUB 32
#define WORDS ((size_t)1 << 17)

static uint64_t splitmix_state;

/* splitmix64 (Steele, Lea, Flood 2014), a good reference generator independent of TEA. */
static uint64_t splitmix64(void)
{
    uint64_t z = (splitmix_state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

/* KS p-value of `test` over NSUB sub-streams of a source: st_gen kinds, or -1 for splitmix. */
static double run_on(const st_test *test, int kind, unsigned rounds)
{
    uint32_t *w = malloc(WORDS * sizeof *w);
    double p[NSUB], ksp;
    st_scratch sc;
    st_gen g;
    tn_key key = TN_KEY_FIXED;
    size_t i, j, got;
    sc.counts = malloc(ST_SCRATCH_CELLS * sizeof *sc.counts);
    ck_assert(w && sc.counts);
    splitmix_state = 12345;
    if (kind >= 0)
        st_gen_init(&g, (st_gen_kind)kind, &key, rounds, 0);
    for (i = 0; i < NSUB; i++) {
        if (kind < 0) {
            for (j = 0; j < WORDS; j += 2) {
                uint64_t z = splitmix64();
                w[j] = (uint32_t)z;
                w[j + 1] = (uint32_t)(z >> 32);
            }
        } else {
            ck_assert_int_eq(st_gen_fill(&g, w, WORDS, &got), ST_GEN_OK);
            ck_assert_uint_eq(got, WORDS);
        }
        p[i] = test->run(w, WORDS, &sc);
        ck_assert(p[i] >= 0.0 && p[i] <= 1.0);
    }
    ksp = st_ks_uniform(p, NSUB, NULL);
    free(w);
    free(sc.counts);
    return ksp;
}

#define SPLITMIX (-1)

/* Test _i of st_tests(): passes TEA-8 and splitmix64, fails its bad inputs. */
START_TEST(test_each_test_discriminates)
{
    size_t n;
    const st_test *t = &st_tests(&n)[_i];
    double p;
    ck_assert_uint_eq(n, 6);
    p = run_on(t, ST_GEN_TEA, 8);
    ck_assert_msg(p >= 1e-3, "%s fails TEA-8: KS p %g", t->name, p);
    p = run_on(t, SPLITMIX, 0);
    ck_assert_msg(p >= 1e-3, "%s fails splitmix64: KS p %g", t->name, p);
    p = run_on(t, ST_GEN_COUNTER, 0);
    ck_assert_msg(p < 1e-6, "%s passes a counter: KS p %g", t->name, p);
    p = run_on(t, ST_GEN_FIG3, 2);
    ck_assert_msg(p < 1e-6, "%s passes Figure-3 TEA at 2 rounds: KS p %g", t->name, p);
    p = run_on(t, ST_GEN_TEA, 2);
    ck_assert_msg(p < 1e-6, "%s passes TEA at 2 rounds: KS p %g", t->name, p);
    if (t->tag != 'R') { /* the runs test only sees order, which LCG low bits keep */
        p = run_on(t, ST_GEN_LCG, 0);
        ck_assert_msg(p < 1e-6, "%s passes LCG low bits: KS p %g", t->name, p);
    }
}
END_TEST

/* P(R = k), k = 0..m-1, for the runs up and down of m >= 2 values: the permutations of m
 * values with k runs satisfy A(m, k) = k A(m-1, k) + 2 A(m-1, k-1) + (m-k) A(m-1, k-2), from
 * A(2, 1) = 2 (checked against brute force in stats/ref_pvalues.py); divided by m as it goes. */
static double *runs_distribution(size_t m)
{
    double *a = calloc(m + 1, sizeof *a), *b = calloc(m + 1, sizeof *b), *t;
    size_t j, k;
    ck_assert(a && b);
    a[1] = 1.0;
    for (j = 3; j <= m; j++) {
        for (k = 1; k < j; k++)
            b[k] = ((double)k * a[k] + 2.0 * a[k - 1] +
                    (k >= 2 ? (double)(j - k) * a[k - 2] : 0.0)) / (double)j;
        t = a;
        a = b;
        b = t;
    }
    free(b);
    return a;
}

/* Largest |P(p <= x) - x| over x = 0.001, 0.002, ..., for the runs test's p-value of m values
 * under R's exact distribution: randomised (u on a 2048-point midpoint grid) or, with
 * plain = 1, the normal p-value of R itself. */
static double runs_calibration(size_t m, int plain)
{
    enum { BINS = 1000, U = 2048 };
    double *pr = runs_distribution(m), *hist = calloc(BINS, sizeof *hist), worst = 0.0, cdf = 0.0;
    double mean = (2.0 * (double)m - 1.0) / 3.0, sd = sqrt((16.0 * (double)m - 29.0) / 90.0);
    size_t k, j;
    ck_assert(hist);
    for (k = 1; k < m; k++) {
        if (fabs((double)k - mean) > 12.0 * sd) /* P(R = k) < 1e-30 */
            continue;
        for (j = 0; j < (plain ? 1u : (size_t)U); j++) {
            double p = plain ? st_normal_2sided(((double)k - mean) / sd)
                             : st_runs_pvalue(m, (double)k, ((double)j + 0.5) / U);
            int bin = (int)(p * BINS);
            hist[bin < BINS ? bin : BINS - 1] += pr[k] / (plain ? 1.0 : U);
        }
    }
    for (j = 0; j + 1 < BINS; j++) {
        cdf += hist[j];
        if (fabs(cdf - (double)(j + 1) / BINS) > worst)
            worst = fabs(cdf - (double)(j + 1) / BINS);
    }
    free(pr);
    free(hist);
    return worst;
}

START_TEST(test_runs_exact)
{
    /* Permutations of 5 and 6 values by runs, enumerated in stats/ref_pvalues.py. */
    static const double a5[] = {0, 2, 28, 58, 32}, a6[] = {0, 2, 60, 236, 300, 122};
    double *p = runs_distribution(5), sum = 0.0, mean = 0.0, var = 0.0;
    size_t k, m = 8191;
    for (k = 0; k < 5; k++)
        ck_assert(close_rel(p[k] * 120.0, a5[k], 1e-14) || (a5[k] == 0.0 && p[k] == 0.0));
    free(p);
    p = runs_distribution(6);
    for (k = 0; k < 6; k++)
        ck_assert(close_rel(p[k] * 720.0, a6[k], 1e-14) || (a6[k] == 0.0 && p[k] == 0.0));
    free(p);
    /* The exact distribution has the moments the test assumes. */
    p = runs_distribution(m);
    for (k = 0; k < m; k++) {
        sum += p[k];
        mean += (double)k * p[k];
    }
    for (k = 0; k < m; k++)
        var += ((double)k - mean) * ((double)k - mean) * p[k];
    free(p);
    ck_assert(fabs(sum - 1.0) < 1e-12);
    ck_assert(close_rel(mean, (2.0 * (double)m - 1.0) / 3.0, 1e-12));
    ck_assert(close_rel(var, (16.0 * (double)m - 29.0) / 90.0, 1e-9));
    /* The randomised p-value is uniform within 1e-4 for the smallest block (4096 words, 4095
     * values) and the tn_stats minimum (8192); R's plain normal p-value is off by about 0.01,
     * which is what 10^5 sub-streams exposed. */
    ck_assert_msg(runs_calibration(4095, 0) < 1e-4, "%g", runs_calibration(4095, 0));
    ck_assert_msg(runs_calibration(8191, 0) < 1e-4, "%g", runs_calibration(8191, 0));
    ck_assert_msg(runs_calibration(8191, 1) > 5e-3, "%g", runs_calibration(8191, 1));
}
END_TEST

START_TEST(test_runs_statistic)
{
    /* A zigzag of 4095 values has 4094 runs; the 4096th word is the randomisation. */
    static uint32_t w[4096];
    size_t i;
    for (i = 0; i < 4095; i++)
        w[i] = (i & 1) ? 100000u + (uint32_t)i : 100000u - (uint32_t)i;
    w[4095] = 0xC0000000u;
    ck_assert(st_test_runs(w, 4096, NULL) ==
              st_runs_pvalue(4095, 4094.0, (0xC0000000u + 0.5) * 0x1p-32));
    /* Increasing values: one run. */
    for (i = 0; i < 4095; i++)
        w[i] = (uint32_t)i;
    ck_assert(st_test_runs(w, 4096, NULL) ==
              st_runs_pvalue(4095, 1.0, (0xC0000000u + 0.5) * 0x1p-32));
    /* By hand: m = 4095 has mean 2729.667 and variance 727.678 + 1/12, so R = 2730 with
     * u = 0.5 gives z = 0.33333 / sqrt(727.761) = 0.012356 and p = erfc(z / sqrt 2) = 0.990141;
     * u = 0 moves R + u - 1/2 half a run below the mean: z = -0.16667 / 26.977, p = 0.995071. */
    ck_assert(fabs(st_runs_pvalue(4095, 2730.0, 0.5) - 0.990141) < 1e-6);
    ck_assert(fabs(st_runs_pvalue(4095, 2730.0, 0.0) - 0.995071) < 1e-6);
}
END_TEST

/* Calibration: a good generator passes every test with many sub-streams (2000 x 8192 words of
 * TEA at 32 rounds, 64 MiB); KS over 2000 p-values notices a distortion of about 0.04. */
START_TEST(test_battery_calibration)
{
    size_t n, i, done;
    const st_test *all = st_tests(&n), *list[16];
    st_result res[16];
    st_gen g;
    for (i = 0; i < n; i++)
        list[i] = &all[i];
    st_gen_init(&g, ST_GEN_TEA, &TN_KEY_FIXED, 32, 0);
    ck_assert_int_eq(st_battery_run(&g, 2000, 8192, list, n, res, &done), ST_GEN_OK);
    ck_assert_uint_eq(done, 2000);
    for (i = 0; i < n; i++)
        ck_assert_msg(res[i].ks_p >= 1e-3, "%s: KS p %g over 2000 sub-streams",
                      res[i].test->name, res[i].ks_p);
    st_results_free(res, n);
}
END_TEST

START_TEST(test_tests_reject_small_input)
{
    size_t n, i;
    const st_test *t = st_tests(&n);
    uint32_t w[256] = {0};
    st_scratch sc;
    sc.counts = malloc(ST_SCRATCH_CELLS * sizeof *sc.counts);
    ck_assert(sc.counts);
    for (i = 0; i < n; i++)
        ck_assert_msg(isnan(t[i].run(w, 256, &sc)), "%s accepts 256 words", t[i].name);
    free(sc.counts);
    ck_assert(st_test_find("gap") == &t[4]);
    ck_assert(st_test_find("nope") == NULL);
}
END_TEST

START_TEST(test_pearson_by_hand)
{
    /* Counts 10, 20, 30 over 3 cells: E = 20, chi2 = (100 + 0 + 100) / 20 = 10. */
    const uint32_t c[3] = {10, 20, 30};
    ck_assert(fabs(st_pearson_equal(c, 3, 60.0) - 10.0) < 1e-12);
}
END_TEST

START_TEST(test_battery_verdicts)
{
    const st_test *list[2];
    st_result res[2];
    st_gen g;
    size_t done;
    list[0] = st_test_find("bytes");
    list[1] = st_test_find("runs");
    st_gen_init(&g, ST_GEN_TEA, &TN_KEY_FIXED, 8, 0);
    ck_assert_int_eq(st_battery_run(&g, 20, 8192, list, 2, res, &done), ST_GEN_OK);
    ck_assert_uint_eq(done, 20);
    ck_assert_uint_eq(res[0].n, 20);
    ck_assert(res[0].verdict == ST_PASS && res[1].verdict == ST_PASS);
    st_results_free(res, 2);
    st_gen_init(&g, ST_GEN_COUNTER, NULL, 0, 0);
    ck_assert_int_eq(st_battery_run(&g, 20, 8192, list, 2, res, &done), ST_GEN_OK);
    ck_assert(res[0].verdict == ST_FAIL && res[1].verdict == ST_FAIL);
    st_results_free(res, 2);
    ck_assert(st_verdict_of(NAN) == ST_FAIL && st_verdict_of(5e-4) == ST_WEAK &&
              st_verdict_of(0.5) == ST_PASS);
}
END_TEST

/* ---- sources --------------------------------------------------------------------------- */

START_TEST(test_fig3_is_literal)
{
    /* Without sum += delta every round is the same map, so r rounds are r one-round steps;
     * the standard cipher does not compose that way. */
    tn_key k = TN_KEY_FIXED;
    uint32_t a[2] = {1, 2}, b[2] = {1, 2}, s[2], one[2] = {1, 2};
    int i;
    st_fig3_tea(a, &k, 5);
    for (i = 0; i < 5; i++)
        st_fig3_tea(b, &k, 1);
    ck_assert(a[0] == b[0] && a[1] == b[1]);
    /* One round by hand: v0 += ((v1<<4)+k0) ^ v1 ^ ((v1>>5)+k1), then v1 likewise with k2, k3. */
    {
        uint32_t v0 = 1, v1 = 2;
        v0 += ((v1 << 4) + k.k[0]) ^ v1 ^ ((v1 >> 5) + k.k[1]);
        v1 += ((v0 << 4) + k.k[2]) ^ v0 ^ ((v0 >> 5) + k.k[3]);
        st_fig3_tea(one, &k, 1);
        ck_assert(one[0] == v0 && one[1] == v1);
    }
    /* It differs from TEA, which adds delta before the first round already. */
    ck_assert_int_eq(tn_tea((const uint32_t[2]){1, 2}, s, &k, 1), TN_OK);
    ck_assert(s[0] != one[0]);
}
END_TEST

START_TEST(test_gen_streams)
{
    /* The TEA source is tn_fill_u32, read sequentially in any chunking. */
    tn_stream s;
    st_gen g;
    uint32_t a[1000], b[1000];
    size_t got;
    s.key = tn_device_key(3, 4);
    s.rounds = 8;
    s.counter = 77;
    ck_assert_int_eq(tn_fill_u32(&s, 0, a, 1000, 1), TN_OK);
    st_gen_init(&g, ST_GEN_TEA, &s.key, 8, 77);
    ck_assert_int_eq(st_gen_fill(&g, b, 333, &got), ST_GEN_OK);
    ck_assert_int_eq(st_gen_fill(&g, b + 333, 667, &got), ST_GEN_OK);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    /* Figure 3 source: word j from block counter + j/2, x then y, even from an odd start. */
    st_gen_init(&g, ST_GEN_FIG3, &s.key, 3, 77);
    ck_assert_int_eq(st_gen_fill(&g, a, 3, &got), ST_GEN_OK);
    ck_assert_int_eq(st_gen_fill(&g, a + 3, 3, &got), ST_GEN_OK);
    {
        uint32_t v[2] = {78, 0}, w[2] = {79, 0};
        st_fig3_tea(v, &s.key, 3);
        st_fig3_tea(w, &s.key, 3);
        ck_assert(a[2] == v[0] && a[3] == v[1] && a[4] == w[0]);
    }
    /* Counter and LCG controls. */
    st_gen_init(&g, ST_GEN_COUNTER, NULL, 0, 0);
    ck_assert_int_eq(st_gen_fill(&g, a, 5, &got), ST_GEN_OK);
    ck_assert_int_eq(st_gen_fill(&g, a, 5, &got), ST_GEN_OK);
    ck_assert(a[0] == 5 && a[4] == 9);
    st_gen_init(&g, ST_GEN_LCG, NULL, 0, 0);
    ck_assert_int_eq(st_gen_fill(&g, a, 1, &got), ST_GEN_OK);
    /* From state 1: the low halves of the next two states, first in the high half. */
    {
        uint32_t s1 = 1u * 1664525u + 1013904223u, s2 = s1 * 1664525u + 1013904223u;
        ck_assert_uint_eq(a[0], (s1 & 0xffffu) << 16 | (s2 & 0xffffu));
    }
    st_gen_init(&g, ST_GEN_FIG3, &s.key, 0, 0);
    ck_assert_int_eq(st_gen_fill(&g, a, 1, &got), ST_GEN_ERROR);
    ck_assert_int_eq(g.status, TN_ERR_ROUNDS);
}
END_TEST

START_TEST(test_gen_file)
{
    /* Little-endian words from a file; a trailing partial word is dropped at EOF. */
    FILE *f = tmpfile();
    const unsigned char bytes[11] = {1, 0, 0, 0, 0x78, 0x56, 0x34, 0x12, 9, 9, 9};
    uint32_t w[4];
    size_t got;
    st_gen g;
    ck_assert(f != NULL);
    ck_assert_uint_eq(fwrite(bytes, 1, sizeof bytes, f), sizeof bytes);
    rewind(f);
    st_gen_init(&g, ST_GEN_FILE, NULL, 0, 0);
    g.file = f;
    ck_assert_int_eq(st_gen_fill(&g, w, 1, &got), ST_GEN_OK);
    ck_assert_int_eq(st_gen_fill(&g, w + 1, 3, &got), ST_GEN_EOF);
    ck_assert_uint_eq(got, 1);
    ck_assert_uint_eq(w[0], 1);
    ck_assert_uint_eq(w[1], 0x12345678u);
    fclose(f);
}
END_TEST

/* ---- spectra --------------------------------------------------------------------------- */

START_TEST(test_spectrum_cosine)
{
    /* cos(2 pi 5 x / n): variance 1/2, |F(+-5, 0)|^2 = (N/2)^2, so P = N/2 there, 0 elsewhere;
     * the zero frequency sits at (n/2, n/2). */
    const uint32_t n = 64;
    float *f = malloc(n * n * sizeof *f);
    st_spectrum s;
    size_t i, j;
    double rest = 0.0;
    ck_assert(f);
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            f[j * n + i] = (float)cos(2.0 * 3.14159265358979323846 * 5.0 * (double)i / n);
    ck_assert_int_eq(st_spectrum_compute(f, n, &s), TN_OK);
    ck_assert(fabs(s.var - 0.5) < 1e-6);
    ck_assert(close_rel(s.power[(n / 2) * n + n / 2 + 5], n * n / 2.0, 1e-5));
    ck_assert(close_rel(s.power[(n / 2) * n + n / 2 - 5], n * n / 2.0, 1e-5));
    for (i = 0; i < (size_t)n * n; i++)
        rest += s.power[i];
    ck_assert(close_rel(rest, (double)n * n, 1e-6)); /* Parseval: mean P is 1 */
    st_spectrum_free(&s);
    for (i = 0; i < (size_t)n * n; i++)
        f[i] = 0.25f;
    ck_assert_int_eq(st_spectrum_compute(f, n, &s), TN_ERR_INVALID_ARGUMENT); /* constant */
    ck_assert_int_eq(st_spectrum_compute(f, 7, &s), TN_ERR_INVALID_ARGUMENT);
    free(f);
}
END_TEST

static void white_spectrum(unsigned rounds, const tn_key *key, uint32_t n, st_spectrum *s)
{
    float *f;
    ck_assert_int_eq(st_noise_field(TN_NOISE_WHITE, key, rounds, n, 1.0f, &f), TN_OK);
    ck_assert_int_eq(st_spectrum_compute(f, n, s), TN_OK);
    free(f);
}

START_TEST(test_flatness_discriminates)
{
    st_spectrum s;
    st_flatness fl;
    tn_key k = TN_KEY_FIXED;
    float *f;
    size_t i;
    /* The library's white noise at 8 rounds is flat; at 1 round it is not (since 0.2, with the
     * lattice hash's final mix, 2 rounds are flat). */
    white_spectrum(8, &k, 512, &s);
    ck_assert_int_eq(st_flatness_test(&s, &fl), TN_OK);
    ck_assert_msg(fl.flat, "8 rounds: SFM p %g, bins p %g", fl.p_sfm, fl.p_bins);
    ck_assert(fabs(fl.sfm - 0.5615) < 0.005);
    st_spectrum_free(&s);
    white_spectrum(1, &k, 512, &s);
    ck_assert_int_eq(st_flatness_test(&s, &fl), TN_OK);
    ck_assert(!fl.flat && fl.p_sfm < 1e-6 && fl.p_bins < 1e-6);
    st_spectrum_free(&s);
    /* splitmix64 noise is flat; a running mean of it (a low-pass filter) is not. */
    f = malloc(512 * 512 * sizeof *f);
    ck_assert(f);
    splitmix_state = 99;
    for (i = 0; i < 512 * 512; i++)
        f[i] = (float)(splitmix64() >> 40) * 0x1p-24f;
    ck_assert_int_eq(st_spectrum_compute(f, 512, &s), TN_OK);
    ck_assert_int_eq(st_flatness_test(&s, &fl), TN_OK);
    ck_assert_msg(fl.flat, "splitmix: SFM p %g, bins p %g", fl.p_sfm, fl.p_bins);
    st_spectrum_free(&s);
    for (i = 512 * 512 - 1; i > 0; i--)
        f[i] = 0.5f * (f[i] + f[i - 1]);
    ck_assert_int_eq(st_spectrum_compute(f, 512, &s), TN_OK);
    ck_assert_int_eq(st_flatness_test(&s, &fl), TN_OK);
    ck_assert(!fl.flat);
    st_spectrum_free(&s);
    free(f);
}
END_TEST

START_TEST(test_compare_discriminates)
{
    st_spectrum a, b, c;
    st_compare cmp;
    tn_key k1 = tn_device_key(1, 1), k2 = tn_device_key(2, 2);
    float *f;
    white_spectrum(8, &k1, 256, &a);
    white_spectrum(16, &k2, 256, &b);
    ck_assert_int_eq(st_spectrum_compare(&a, &b, 128, &cmp), TN_OK);
    ck_assert_msg(cmp.same, "two good white fields differ: %g %g", cmp.p_bins, cmp.p_all);
    /* Gradient noise (band-limited) is not white noise. */
    ck_assert_int_eq(st_noise_field(TN_NOISE_GRADIENT, &k1, 8, 256, 0.25f, &f), TN_OK);
    ck_assert_int_eq(st_spectrum_compute(f, 256, &c), TN_OK);
    free(f);
    ck_assert_int_eq(st_spectrum_compare(&c, &b, 32, &cmp), TN_OK);
    ck_assert(!cmp.same && cmp.p_bins < 1e-6);
    ck_assert_int_eq(st_spectrum_compare(&c, &b, 1, &cmp), TN_ERR_INVALID_ARGUMENT);
    st_spectrum_free(&a);
    st_spectrum_free(&b);
    st_spectrum_free(&c);
}
END_TEST

START_TEST(test_radial_profile)
{
    st_spectrum s;
    double mean[64];
    size_t count[64];
    tn_key k = TN_KEY_FIXED;
    white_spectrum(8, &k, 128, &s);
    st_radial_profile(&s, mean, count);
    ck_assert_uint_eq(count[0], 1);
    ck_assert(mean[0] < 1e-20);     /* the mean is removed */
    ck_assert_uint_eq(count[1], 8); /* (+-1, 0), (0, +-1), (+-1, +-1) */
    ck_assert(mean[60] > 0.8 && mean[60] < 1.25);
    st_spectrum_free(&s);
}
END_TEST

/* The anisotropy measure tells the isotropic gradient noise from the classic one (axis
 * streaks) and from stripes, on 2048^2 at scale 1/16 (the estimate's noise is about +-0.03). */
START_TEST(test_anisotropy_discriminates)
{
    const uint32_t n = 2048;
    float *f = malloc((size_t)n * n * sizeof *f);
    tn_noise_params p;
    tn_grid g = tn_grid_make(n, n, 1.0f / 16);
    tn_core_key k = tn_core_key_make(TN_CORE_FIXED_K0, TN_CORE_FIXED_K1, TN_CORE_FIXED_K2,
                                     TN_CORE_FIXED_K3);
    st_spectrum s;
    st_anisotropy a;
    uint32_t i, j;
    ck_assert_ptr_nonnull(f);
    tn_noise_params_default(&p);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_GRADIENT, &g, f, 0), TN_OK);
    ck_assert_int_eq(st_spectrum_compute(f, n, &s), TN_OK);
    st_anisotropy_of(&s, &a);
    st_spectrum_free(&s);
    ck_assert_msg(a.ratio < 1.09, "isotropic gradient noise: %g", a.ratio);
    ck_assert(a.peak > 50 && a.peak < 100); /* about 0.6 cycles per lattice cell */
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            f[(size_t)j * n + i] =
                tn_core_gradient2_classic((float)i / 16, (float)j / 16, k, 4u, 0u);
    ck_assert_int_eq(st_spectrum_compute(f, n, &s), TN_OK);
    st_anisotropy_of(&s, &a);
    st_spectrum_free(&s);
    ck_assert_msg(a.ratio > 1.25, "classic gradient noise: %g", a.ratio);
    /* Stripes (noise along x, constant along y): all the power in one angle bin. */
    g.dy = 0.0f;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_GRADIENT, &g, f, 0), TN_OK);
    for (i = 0; i < n; i++)
        f[i] += 0.001f * (float)(i % 7); /* not exactly constant along y either */
    ck_assert_int_eq(st_spectrum_compute(f, n, &s), TN_OK);
    st_anisotropy_of(&s, &a);
    st_spectrum_free(&s);
    ck_assert_msg(a.ratio > 10.0 && a.max_bin == 0, "stripes: %g in bin %d", a.ratio, a.max_bin);
    free(f);
}
END_TEST

/* ---- drawing and the programs ---------------------------------------------------------- */

START_TEST(test_font_and_canvas)
{
    st_canvas c;
    const st_rgb white = {1, 1, 1}, black = {0, 0, 0};
    char *dir = tn_test_tmpdir(), path[4200];
    ck_assert(st_font_ink('T', 2, 6) && !st_font_ink('T', 0, 6) && st_font_ink('T', 0, 0));
    ck_assert(st_font_ink('t', 2, 6));                       /* lower case as capitals */
    ck_assert(st_font_ink('~', 0, 3) && !st_font_ink('~', 2, 3)); /* unknown: a box */
    ck_assert_int_eq(st_text_width("AB", 2), 22);
    ck_assert_int_eq(st_text_width("AB\nC", 1), 11);
    ck_assert_int_eq(st_canvas_init(&c, 40, 20, white), TN_OK);
    st_canvas_text(&c, 1, 1, "I", 1, black);
    ck_assert(c.rgb[3 * (1 * 40 + 3)] == 0.0f && c.rgb[0] == 1.0f); /* I's top bar */
    st_canvas_line(&c, -10, -10, 100, 100, 1, black); /* clipped, no crash */
    ck_assert(dir != NULL);
    snprintf(path, sizeof path, "%s/c.png", dir);
    ck_assert_int_eq(st_canvas_write(&c, path), TN_OK);
    ck_assert_int_eq(tn_test_count_entries(dir), 1);
    st_canvas_free(&c);
    tn_test_rmdir(dir);
}
END_TEST

static char cmdbuf[8192];

static const char *srcdir(void)
{
    const char *d = getenv("TN_SRCDIR");
    return d && *d ? d : ".";
}

START_TEST(test_tn_stats_stdin_equals_library)
{
    /* teagen raw's default stream (fixed key, 8 rounds, counter 0) read from stdin gives the
     * same statistics as the library source. */
    char *dir = tn_test_tmpdir();
    char err[512];
    ck_assert(dir != NULL);
    snprintf(cmdbuf, sizeof cmdbuf,
             "%s raw --bytes 327680 --backend cpu | %s/stats/tn_stats --stdin --streams 10 "
             "--words 8192 | tail -n +2 > %s/a && %s/stats/tn_stats --streams 10 --words 8192 "
             "| tail -n +2 > %s/b && cmp %s/a %s/b && test $(wc -l < %s/a) = 7",
             tn_test_teagen(), srcdir(), dir, srcdir(), dir, dir, dir, dir);
    ck_assert_msg(tn_test_sh(cmdbuf, err, sizeof err) == 0, "%s", err);
    tn_test_rmdir(dir);
}
END_TEST

START_TEST(test_programs_reject_bad_usage)
{
    char err[512];
    static const char *const bad[] = {
        "tn_stats --rounds 0", "tn_stats --streams 5", "tn_stats --words 12x",
        "tn_stats --key nothex", "tn_stats --tests bytes,nope", "tn_stats extra",
        "tn_stats --table --gen lcg", "tn_spectrum --size 15", "tn_spectrum --kind pink",
        "tn_spectrum --db 5,1", "tn_figures --only fig9", "tn_aniso --size 15",
        "tn_aniso --scale 0", "tn_aniso extra", "tn_aniso --keys 0", "tn_aniso --draws 65",
        "tn_aniso --only nosuchrow", "tn_dist_stats --count 1000 --rounds 4 --figures .",
        "tn_dist_stats --count 1000 --keys derived --figures .", "tn_dist_stats extra",
        "tn_dist_accuracy extra", "tn_dist_accuracy --samples 0",
        /* Lists are strict: an empty item or a name that only contains a valid one. */
        "tn_stats --tests bytes,,words", "tn_stats --tests bytes,", "tn_dist_stats --rounds 4,,5",
        "tn_dist_stats --rounds ,4", "tn_dist_stats --keys fixedx", "tn_dist_stats --keys fixed,",
        /* A derivation's numbers without --key derived would be ignored, as teagen says. */
        "tn_stats --seed 5", "tn_stats --key fixed --device 1", "tn_spectrum --seed 5",
        /* Nor do sources without a key take one, or rounds, or a counter. */
        "tn_stats --gen lcg --counter 5", "tn_stats --stdin --rounds 5", "tn_stats --gen counter "
        "--key derived", "tn_stats --table --rounds 5", "tn_spectrum --table --kind gradient",
        "tn_spectrum --input f.raw --rounds 5", "tn_spectrum --db -5,5"};
    size_t i;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char prog[32];
        snprintf(cmdbuf, sizeof cmdbuf, "%s/stats/%s", srcdir(), bad[i]);
        ck_assert_msg(tn_test_sh(cmdbuf, err, sizeof err) == 2, "%s: not a usage error", bad[i]);
        ck_assert_msg(strchr(err, '\n') == err + strlen(err) - 1, "%s: not one line: %s", bad[i],
                      err);
        /* The message names the program that printed it. */
        snprintf(prog, sizeof prog, "%.*s: ", (int)strcspn(bad[i], " "), bad[i]);
        ck_assert_msg(strncmp(err, prog, strlen(prog)) == 0, "%s: %s", bad[i], err);
    }
    /* tn_aniso's table: a full disk or a closed standard output is a failure, and an --md that
     * cannot be written is reported as the other programs report it. */
    {
        static const char *const full[] = {"--md /dev/full", "> /dev/full", ">&-",
                                           "--md /nonexistent/x.md"};
        static const char *const why[] = {
            "tn_aniso: writing /dev/full: no space left on device",
            "tn_aniso: writing standard output: ", "tn_aniso: writing standard output: ",
            "tn_aniso: cannot create /nonexistent/x.md: no such file or directory"};
        for (i = 0; i < sizeof full / sizeof full[0]; i++) {
            snprintf(cmdbuf, sizeof cmdbuf,
                     "%s/stats/tn_aniso --size 64 --draws 0 --only white %s", srcdir(), full[i]);
            ck_assert_msg(tn_test_sh(cmdbuf, err, sizeof err) == 1, "tn_aniso %s: %s", full[i],
                          err);
            ck_assert_msg(strncmp(err, why[i], strlen(why[i])) == 0 &&
                              strchr(err, '\n') == err + strlen(err) - 1,
                          "tn_aniso %s: %s", full[i], err);
        }
    }
    /* tn_spectrum --input takes an N x N field only: too short or too long fails. */
    {
        char *dir = tn_test_tmpdir();
        ck_assert(dir != NULL);
        snprintf(cmdbuf, sizeof cmdbuf,
                 "%s noise white --size 32x32 -o %s/f.raw && %s/stats/tn_spectrum --input "
                 "%s/f.raw --size 32 > /dev/null", tn_test_teagen(), dir, srcdir(), dir);
        ck_assert_msg(tn_test_sh(cmdbuf, err, sizeof err) == 0, "%s", err);
        snprintf(cmdbuf, sizeof cmdbuf, "%s/stats/tn_spectrum --input %s/f.raw --size 16",
                 srcdir(), dir);
        ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 1);
        ck_assert_msg(strstr(err, "holds more than 256 float32 values (16 x 16)") != NULL, "%s",
                      err);
        snprintf(cmdbuf, sizeof cmdbuf, "%s/stats/tn_spectrum --input %s/f.raw --size 64",
                 srcdir(), dir);
        ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 1);
        ck_assert_msg(strstr(err, "holds fewer than 4096 float32 values (64 x 64)") != NULL, "%s",
                      err);
        tn_test_rmdir(dir);
    }
    /* An output folder that is a file is named as such. */
    snprintf(cmdbuf, sizeof cmdbuf, "%s/stats/tn_figures --out /dev/null --only fig5", srcdir());
    ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 1);
    ck_assert_msg(strstr(err, "tn_figures: output folder /dev/null is not a folder") == err, "%s",
                  err);
    /* tn_dist_stats checks the figures' folder before the tables' work. */
    snprintf(cmdbuf, sizeof cmdbuf,
             "%s/stats/tn_dist_stats --count 1000 --rounds 8 --keys fixed --figures /nonexistent",
             srcdir());
    ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 1);
    ck_assert_msg(strstr(err, "tn_dist_stats: output folder /nonexistent does not exist") == err,
                  "%s", err);
    /* Too little input is a runtime failure with a reason, not a result. */
    snprintf(cmdbuf, sizeof cmdbuf, "%s/stats/tn_stats --stdin < /dev/null", srcdir());
    ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 1);
    ck_assert(strstr(err, "need at least 10") != NULL);
    /* An unwritable output leaves nothing behind. */
    snprintf(cmdbuf, sizeof cmdbuf, "%s/stats/tn_figures --out /nonexistent/dir --only fig5",
             srcdir());
    ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 1);
    /* An --md that cannot be created: one line with the reason (tn_strerror's), and the --csv
     * already opened is removed again. */
    {
        char *dir = tn_test_tmpdir();
        ck_assert(dir != NULL);
        snprintf(cmdbuf, sizeof cmdbuf,
                 "%s/stats/tn_stats --table --md /nonexistent/x.md --csv %s/t.csv", srcdir(),
                 dir);
        ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 1);
        ck_assert_msg(strstr(err, "cannot create /nonexistent/x.md: no such file or directory") != NULL &&
                          strchr(err, '\n') == err + strlen(err) - 1,
                      "%s", err);
        ck_assert_int_eq(tn_test_count_entries(dir), 0);
        snprintf(cmdbuf, sizeof cmdbuf, "%s/stats/tn_stats --table --md /nonexistent/x.md",
                 srcdir());
        ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 1);
        tn_test_rmdir(dir);
    }
    /* Numbers are read as teagen reads them: 010 is ten, not octal eight. */
    snprintf(cmdbuf, sizeof cmdbuf,
             "%s/stats/tn_stats --streams 010 --words 8K --tests bytes "
             "| grep -q ' 10 sub-streams x 8192 words'", srcdir());
    ck_assert_int_eq(tn_test_sh(cmdbuf, err, sizeof err), 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("stats");
    TCase *p = tcase_create("pvalues"), *t = tcase_create("tests"), *g = tcase_create("sources"),
          *f = tcase_create("spectra"), *d = tcase_create("programs");
    size_t ntests;
    st_tests(&ntests);
    tcase_add_test(p, test_chi2_known_values);
    tcase_add_test(p, test_normal_known_values);
    tcase_add_test(p, test_ks_known_values);
    tcase_add_test(p, test_ks_statistic);
    tcase_add_loop_test(t, test_each_test_discriminates, 0, (int)ntests);
    tcase_add_test(t, test_tests_reject_small_input);
    tcase_add_test(t, test_pearson_by_hand);
    tcase_add_test(t, test_battery_verdicts);
    tcase_add_test(t, test_runs_exact);
    tcase_add_test(t, test_runs_statistic);
    tcase_add_test(t, test_battery_calibration);
    tcase_set_timeout(t, 120);
    tcase_add_test(g, test_fig3_is_literal);
    tcase_add_test(g, test_gen_streams);
    tcase_add_test(g, test_gen_file);
    tcase_add_test(f, test_spectrum_cosine);
    tcase_add_test(f, test_flatness_discriminates);
    tcase_add_test(f, test_compare_discriminates);
    tcase_add_test(f, test_radial_profile);
    tcase_add_test(f, test_anisotropy_discriminates);
    tcase_set_timeout(f, 60);
    tcase_add_test(d, test_font_and_canvas);
    tcase_add_test(d, test_tn_stats_stdin_equals_library);
    tcase_add_test(d, test_programs_reject_bad_usage);
    tcase_set_timeout(d, 60);
    suite_add_tcase(s, p);
    suite_add_tcase(s, t);
    suite_add_tcase(s, g);
    suite_add_tcase(s, f);
    suite_add_tcase(s, d);
    return tn_test_run(s);
}
