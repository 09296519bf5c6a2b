/* dist_tests.c - KS, Anderson-Darling, moments, tails and chi-square for the distributions. */
#define _POSIX_C_SOURCE 200809L
#include "dist_tests.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "pvalue.h"
#include "teanoise.h"

/* ---- sorting --------------------------------------------------------------------------------
 * The bits of a float, flipped so that unsigned order is numeric order (negative: all bits,
 * positive: the sign bit), sorted 16 bits a pass. */

static uint32_t key32(uint32_t b)
{
    return (b & 0x80000000u) ? ~b : b | 0x80000000u;
}

static uint32_t unkey32(uint32_t k)
{
    return (k & 0x80000000u) ? k & 0x7FFFFFFFu : ~k;
}

static uint64_t key64(uint64_t b)
{
    return (b >> 63) ? ~b : b | ((uint64_t)1 << 63);
}

static uint64_t unkey64(uint64_t k)
{
    return (k >> 63) ? k & ~((uint64_t)1 << 63) : ~k;
}

/* LSD radix sort of n keys of `width` bytes (4 or 8) in x, 16 bits a pass; an even number of
 * passes leaves the result in x. */
static int radix_sort(void *x, size_t n, size_t width)
{
    unsigned char *a = x, *b = malloc((n ? n : 1) * width), *t;
    size_t i, pass, passes = width / 2u, *count = calloc(65536, sizeof *count);
    if (!b || !count) {
        free(b);
        free(count);
        return -1;
    }
    for (pass = 0; pass < passes; pass++) {
        unsigned sh = (unsigned)(16 * pass);
        size_t sum = 0, c;
        memset(count, 0, 65536 * sizeof *count);
        for (i = 0; i < n; i++) {
            uint64_t k = width == 4u ? ((uint32_t *)(void *)a)[i] : ((uint64_t *)(void *)a)[i];
            count[(k >> sh) & 0xFFFFu]++;
        }
        for (c = 0; c < 65536; c++) {
            size_t k = count[c];
            count[c] = sum;
            sum += k;
        }
        for (i = 0; i < n; i++) {
            if (width == 4u) {
                uint32_t k = ((uint32_t *)(void *)a)[i];
                ((uint32_t *)(void *)b)[count[(k >> sh) & 0xFFFFu]++] = k;
            } else {
                uint64_t k = ((uint64_t *)(void *)a)[i];
                ((uint64_t *)(void *)b)[count[(k >> sh) & 0xFFFFu]++] = k;
            }
        }
        t = a;
        a = b;
        b = t;
    }
    free(b);
    free(count);
    return 0;
}

int st_sort_f32(float *x, size_t n)
{
    uint32_t *a = (uint32_t *)(void *)x;
    size_t i;
    int rc;
    for (i = 0; i < n; i++)
        a[i] = key32(a[i]);
    rc = radix_sort(x, n, 4u);
    for (i = 0; i < n; i++)
        a[i] = unkey32(a[i]);
    return rc;
}

int st_sort_f64(double *x, size_t n)
{
    uint64_t *a = (uint64_t *)(void *)x;
    size_t i;
    int rc;
    for (i = 0; i < n; i++)
        a[i] = key64(a[i]);
    rc = radix_sort(x, n, 8u);
    for (i = 0; i < n; i++)
        a[i] = unkey64(a[i]);
    return rc;
}

/* ---- the laws ------------------------------------------------------------------------------ */

/* F(x) and 1 - F(x), each computed directly. */
static void law_cdf(st_law law, double x, double *f, double *sf)
{
    if (law == ST_LAW_NORMAL) {
        *f = st_normal_sf(-x);
        *sf = st_normal_sf(x);
    } else if (x <= 0.0) {
        *f = 0.0;
        *sf = 1.0;
    } else {
        *f = -expm1(-x);
        *sf = exp(-x);
    }
}

/* ---- KS and AD --------------------------------------------------------------------------- */

double st_ad_sf(size_t n, double z)
{
    /* Marsaglia and Marsaglia, "Evaluating the Anderson-Darling distribution", J. Stat. Softw.
     * 9(2), 2004: ADinf(z) plus the finite-n correction errfix(n, x); P(A^2 < z). */
    double x, c, t, dn = (double)n, e;
    if (!(z > 0.0))
        return 1.0;
    /* Beyond 12 the fit's tail is below 2e-8 and then breaks down (errfix leaves a constant
     * of order 1e-11 / n): the p-value is 0 for every purpose here. */
    if (z > 12.0)
        return 0.0;
    if (z < 2.0)
        x = exp(-1.2337141 / z) / sqrt(z) *
            (2.00012 +
             (.247105 - (.0649821 - (.0347962 - (.0116720 - .00168691 * z) * z) * z) * z) * z);
    else
        x = exp(-exp(1.0776 -
                     (2.30695 - (.43424 - (.082433 - (.008056 - .0003146 * z) * z) * z) * z) * z));
    if (x > .8) {
        e = (-130.2137 +
             (745.2337 - (1705.091 - (1950.646 - (1116.360 - 255.7844 * x) * x) * x) * x) * x) /
            dn;
    } else {
        c = .01265 + .1757 / dn;
        if (x < c) {
            t = x / c;
            t = sqrt(t) * (1. - t) * (49 * t - 102);
            e = t * (.0037 / (dn * dn) + .00078 / dn + .00006) / dn;
        } else {
            t = (x - c) / (.8 - c);
            t = -.00022633 +
                (6.54034 - (14.6538 - (14.458 - (8.259 - 1.91864 * t) * t) * t) * t) * t;
            e = t * (.04213 + .01365 / dn) / dn;
        }
    }
    x += e;
    return x >= 1.0 ? 0.0 : x <= 0.0 ? 1.0 : 1.0 - x;
}

typedef struct gof_part {
    const float *xf;
    const double *xd;
    size_t n, from, to;
    st_law law;
    double d;     /* max deviation over the part */
    long double s; /* AD's sum over the part */
} gof_part;

static void *gof_main(void *arg)
{
    gof_part *p = arg;
    const double dn = (double)p->n;
    size_t i;
    double d = 0.0;
    long double s = 0.0L;
    for (i = p->from; i < p->to; i++) {
        double x = p->xf ? (double)p->xf[i] : p->xd[i], f, sf, lf, lsf;
        law_cdf(p->law, x, &f, &sf);
        if (f - (double)i / dn > d)
            d = f - (double)i / dn;
        if ((double)(i + 1) / dn - f > d)
            d = (double)(i + 1) / dn - f;
        lf = log(f > 1e-300 ? f : 1e-300);
        lsf = log(sf > 1e-300 ? sf : 1e-300);
        /* sum over i (1-based) of (2i - 1) ln F(x_i) + (2n + 1 - 2i) ln(1 - F(x_i)) */
        s += (long double)(2.0 * (double)i + 1.0) * lf +
             (long double)(2.0 * dn - 2.0 * (double)i - 1.0) * lsf;
    }
    p->d = d;
    p->s = s;
    return NULL;
}

static void gof(const float *xf, const double *xd, size_t n, st_law law, unsigned threads,
                st_gof *out)
{
    gof_part parts[64];
    pthread_t tid[64];
    int started[64] = {0};
    unsigned t, nt = threads ? threads : tn_default_threads();
    long double s = 0.0L;
    double d = 0.0;
    if (nt > 64)
        nt = 64;
    if (n < 64 * (size_t)nt)
        nt = 1;
    for (t = 0; t < nt; t++) {
        parts[t].xf = xf;
        parts[t].xd = xd;
        parts[t].n = n;
        parts[t].law = law;
        parts[t].from = n / nt * t;
        parts[t].to = t + 1 == nt ? n : n / nt * (t + 1);
    }
    for (t = 1; t < nt; t++)
        started[t] = pthread_create(&tid[t], NULL, gof_main, &parts[t]) == 0;
    gof_main(&parts[0]);
    for (t = 1; t < nt; t++) {
        if (started[t])
            pthread_join(tid[t], NULL);
        else
            gof_main(&parts[t]);
    }
    for (t = 0; t < nt; t++) {
        s += parts[t].s; /* in part order: the same sum for the same thread count */
        if (parts[t].d > d)
            d = parts[t].d;
    }
    out->n = n;
    out->ks_d = d;
    out->ks_p = n ? st_ks_sf(n, d) : 1.0;
    out->ad_a2 = n ? (double)(-(long double)n - s / (long double)n) : 0.0;
    out->ad_p = st_ad_sf(n, out->ad_a2);
}

void st_gof_sorted_f32(const float *x, size_t n, st_law law, unsigned threads, st_gof *out)
{
    gof(x, NULL, n, law, threads, out);
}

void st_gof_sorted_f64(const double *x, size_t n, st_law law, unsigned threads, st_gof *out)
{
    gof(NULL, x, n, law, threads, out);
}

/* ---- moments and tails ------------------------------------------------------------------- */

double st_poisson_2sided(uint64_t k, double lambda)
{
    /* P(X <= k) = Q(k + 1, lambda), P(X >= k) = P(k, lambda) (regularised gammas); k = 0 has
     * P(X >= 0) = 1. */
    double le = st_gamma_q((double)k + 1.0, lambda);
    double ge = k == 0 ? 1.0 : st_gamma_p((double)k, lambda);
    double p = 2.0 * (le < ge ? le : ge);
    return p > 1.0 ? 1.0 : p;
}

static void moments(const float *xf, const double *xd, size_t n, st_law law, st_moments *m)
{
    long double s1 = 0.0L, s2 = 0.0L, s3 = 0.0L, s4 = 0.0L, mean, c2, c3, c4;
    double dn = (double)n, t0, t1;
    uint64_t k0 = 0, k1 = 0;
    size_t i;
    memset(m, 0, sizeof *m);
    m->n = n;
    if (n < 2)
        return;
    for (i = 0; i < n; i++)
        s1 += xf ? (long double)xf[i] : (long double)xd[i];
    mean = s1 / (long double)n;
    t0 = law == ST_LAW_NORMAL ? 4.0 : 10.0;
    t1 = law == ST_LAW_NORMAL ? 5.0 : 15.0;
    for (i = 0; i < n; i++) {
        double x = xf ? (double)xf[i] : xd[i];
        long double dv = (long double)x - mean, d2 = dv * dv;
        double a = law == ST_LAW_NORMAL ? fabs(x) : x;
        s2 += d2;
        s3 += d2 * dv;
        s4 += d2 * d2;
        k0 += a > t0;
        k1 += a > t1;
    }
    c2 = s2 / (long double)n;
    c3 = s3 / (long double)n;
    c4 = s4 / (long double)n;
    m->mean = (double)mean;
    m->var = (double)c2;
    m->skew = (double)(c3 / powl(c2, 1.5L));
    m->kurt = (double)(c4 / (c2 * c2)) - 3.0;
    m->tail_at[0] = t0;
    m->tail_at[1] = t1;
    m->tail[0] = k0;
    m->tail[1] = k1;
    if (law == ST_LAW_NORMAL) {
        m->z_mean = m->mean * sqrt(dn);
        m->z_var = (m->var - 1.0) / sqrt(2.0 / dn);
        m->z_skew = m->skew / sqrt(6.0 / dn);
        m->z_kurt = m->kurt / sqrt(24.0 / dn);
        m->tail_expect[0] = dn * 2.0 * st_normal_sf(t0);
        m->tail_expect[1] = dn * 2.0 * st_normal_sf(t1);
    } else {
        /* exponential: variance 1, fourth central moment 9 */
        m->z_mean = (m->mean - 1.0) * sqrt(dn);
        m->z_var = (m->var - 1.0) / sqrt(8.0 / dn);
        m->z_skew = NAN;
        m->z_kurt = NAN;
        m->tail_expect[0] = dn * exp(-t0);
        m->tail_expect[1] = dn * exp(-t1);
    }
    m->tail_p[0] = st_poisson_2sided(k0, m->tail_expect[0]);
    m->tail_p[1] = st_poisson_2sided(k1, m->tail_expect[1]);
}

void st_moments_f32(const float *x, size_t n, st_law law, st_moments *out)
{
    moments(x, NULL, n, law, out);
}

void st_moments_f64(const double *x, size_t n, st_law law, st_moments *out)
{
    moments(NULL, x, n, law, out);
}

/* ---- integers ---------------------------------------------------------------------------- */

#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 st_u128;

double st_chi2_int64(const int64_t *v, size_t n, int64_t low, int64_t high, unsigned cells,
                     double *chi2)
{
    uint64_t range = (uint64_t)high - (uint64_t)low, *count;
    double x2 = 0.0;
    size_t i;
    unsigned c;
    if (!(low < high) || cells < 2 || cells > (1u << 20) || (uint64_t)cells > range)
        return NAN;
    count = calloc(cells, sizeof *count);
    if (!count)
        return NAN;
    for (i = 0; i < n; i++) {
        uint64_t off = (uint64_t)v[i] - (uint64_t)low;
        if (v[i] < low || v[i] >= high) {
            free(count);
            return NAN;
        }
        count[(size_t)((st_u128)off * cells / range)]++;
    }
    for (c = 0; c < cells; c++) {
        /* cell c holds the offsets o with floor(o cells / range) = c: from ceil(c range / cells)
         * up to ceil((c + 1) range / cells) */
        st_u128 a = ((st_u128)c * range + cells - 1) / cells;
        st_u128 b = ((st_u128)(c + 1) * range + cells - 1) / cells;
        double e = (double)n * (double)(b - a) / (double)range, dv = (double)count[c] - e;
        x2 += dv * dv / e;
    }
    free(count);
    if (chi2)
        *chi2 = x2;
    return st_chi2_sf(x2, (double)(cells - 1));
}
#else
double st_chi2_int64(const int64_t *v, size_t n, int64_t low, int64_t high, unsigned cells,
                     double *chi2)
{
    (void)v;
    (void)n;
    (void)low;
    (void)high;
    (void)cells;
    (void)chi2;
    return NAN; /* needs a 128-bit integer type */
}
#endif
