/* dist_tests.h - goodness of fit of the distributions (lib/dist.c) against their laws: the
 * Kolmogorov-Smirnov and Anderson-Darling statistics of a whole sample, moments, tail counts and
 * chi-square of integers. Shared by tn_dist_stats (10^8 values, make stats) and test_dist (10^6
 * values, make check). */
#ifndef ST_DIST_TESTS_H
#define ST_DIST_TESTS_H

#include <stddef.h>
#include <stdint.h>

/* The laws tested: the standard normal and the exponential of rate 1. */
typedef enum st_law { ST_LAW_NORMAL = 0, ST_LAW_EXPONENTIAL = 1 } st_law;

/* Sort x[0..n) ascending, in place (LSD radix sort on the ordered bits; scratch of n values,
 * returns -1 if it cannot be allocated). x holds no NaN. */
int st_sort_f32(float *x, size_t n);
int st_sort_f64(double *x, size_t n);

/* KS and AD of a sorted sample against law (the CDF in its tails without cancellation; a CDF
 * of exactly 0 or 1 at a sample, which the discreteness of floats allows, is clamped to
 * 1e-300 from the end in AD's logarithms). The p-values: st_ks_sf for D, Marsaglia and
 * Marsaglia (2004) for A^2. threads = 0: every core. */
typedef struct st_gof {
    size_t n;
    double ks_d, ks_p;
    double ad_a2, ad_p;
} st_gof;
void st_gof_sorted_f32(const float *x, size_t n, st_law law, unsigned threads, st_gof *out);
void st_gof_sorted_f64(const double *x, size_t n, st_law law, unsigned threads, st_gof *out);

/* P(A^2 >= a2) for a sample of n under the null hypothesis (Marsaglia and Marsaglia 2004). */
double st_ad_sf(size_t n, double a2);

/* Mean, variance, skewness and excess kurtosis, with z-scores against the law's values (the
 * normal's large-sample standard errors; for the exponential only mean and variance have one,
 * the others' z is NaN), and tail counts against their Poisson expectation: |z| > 4 and > 5 for
 * the normal, x > 10 and x > 15 for the exponential. */
typedef struct st_moments {
    size_t n;
    double mean, var, skew, kurt;
    double z_mean, z_var, z_skew, z_kurt;
    double tail_at[2];
    uint64_t tail[2];
    double tail_expect[2], tail_p[2]; /* two-sided Poisson p-values */
} st_moments;
void st_moments_f32(const float *x, size_t n, st_law law, st_moments *out);
void st_moments_f64(const double *x, size_t n, st_law law, st_moments *out);

/* Two-sided p-value of a Poisson count k with mean lambda: 2 min(P(X <= k), P(X >= k)), at
 * most 1. */
double st_poisson_2sided(uint64_t k, double lambda);

/* Pearson chi-square of integers in [low, high) put into `cells` equal cells (cell of v:
 * (v - low) * cells / (high - low), exactly, in 128-bit arithmetic by halves), against equal
 * expectation (each cell's exact share of the range). Returns the p-value, the statistic in
 * *chi2 (if not NULL), or NaN for a value out of range or cells too many (over 2^20) or below 2. */
double st_chi2_int64(const int64_t *v, size_t n, int64_t low, int64_t high, unsigned cells,
                     double *chi2);

#endif
