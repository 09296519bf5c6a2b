/* spectrum.c - periodograms with FFTW (double precision), radial profiles, flatness. */
#include "spectrum.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pvalue.h"

#define ST_EULER_GAMMA 0.57721566490153286061
#define ST_PI 3.14159265358979323846

tn_status st_spectrum_compute(const float *field, uint32_t n, st_spectrum *s)
{
    size_t nn = (size_t)n * n, i, half, u, v;
    double *in, mean = 0.0, var = 0.0, scale;
    fftw_complex *out;
    fftw_plan plan;
    memset(s, 0, sizeof *s);
    if (!field || n < 8 || (n & 1) || n > 16384)
        return TN_ERR_INVALID_ARGUMENT;
    half = n / 2 + 1;
    for (i = 0; i < nn; i++)
        mean += field[i];
    mean /= (double)nn;
    for (i = 0; i < nn; i++)
        var += ((double)field[i] - mean) * ((double)field[i] - mean);
    var /= (double)nn;
    if (!(var > 0.0))
        return TN_ERR_INVALID_ARGUMENT;
    in = fftw_malloc(nn * sizeof *in);
    out = fftw_malloc((size_t)n * half * sizeof *out);
    s->power = malloc(nn * sizeof *s->power);
    if (!in || !out || !s->power) {
        fftw_free(in);
        fftw_free(out);
        free(s->power);
        s->power = NULL;
        return TN_ERR_NOMEM;
    }
    /* Plan before filling: FFTW_ESTIMATE does not touch the arrays, and is fast to plan. */
    plan = fftw_plan_dft_r2c_2d((int)n, (int)n, in, out, FFTW_ESTIMATE);
    if (!plan) {
        fftw_free(in);
        fftw_free(out);
        free(s->power);
        s->power = NULL;
        return TN_ERR_NOMEM;
    }
    for (i = 0; i < nn; i++)
        in[i] = (double)field[i] - mean;
    fftw_execute(plan);
    fftw_destroy_plan(plan);
    fftw_free(in);
    /* out[v * half + u] is frequency (u, v) for u <= n/2; the rest is its conjugate mirror. */
    scale = 1.0 / ((double)nn * var);
    for (v = 0; v < n; v++) {
        for (u = 0; u < n; u++) {
            size_t su = u, sv = v, cu, cv;
            double re, im;
            if (u >= half) { /* mirror: P(u, v) = P(n - u, n - v) */
                su = n - u;
                sv = (n - v) % n;
            }
            re = out[sv * half + su][0];
            im = out[sv * half + su][1];
            cu = (u + n / 2) % n;
            cv = (v + n / 2) % n;
            s->power[cv * n + cu] = (re * re + im * im) * scale;
        }
    }
    fftw_free(out);
    s->n = n;
    s->mean = mean;
    s->var = var;
    return TN_OK;
}

void st_spectrum_free(st_spectrum *s)
{
    free(s->power);
    s->power = NULL;
}

/* Signed frequency of centred index i. */
static long freq_of(size_t i, uint32_t n)
{
    return (long)i - (long)(n / 2);
}

static size_t radius_bin(long fu, long fv)
{
    return (size_t)floor(sqrt((double)(fu * fu + fv * fv)) + 0.5);
}

void st_radial_profile(const st_spectrum *s, double *mean, size_t *count)
{
    size_t nb = s->n / 2, u, v, r;
    for (r = 0; r < nb; r++) {
        mean[r] = 0.0;
        count[r] = 0;
    }
    for (v = 0; v < s->n; v++)
        for (u = 0; u < s->n; u++) {
            r = radius_bin(freq_of(u, s->n), freq_of(v, s->n));
            if (r < nb) {
                mean[r] += s->power[v * s->n + u];
                count[r]++;
            }
        }
    for (r = 0; r < nb; r++)
        if (count[r])
            mean[r] /= (double)count[r];
}

/* One representative of each conjugate pair {k, -k}: fv > 0, or fv == 0 and fu > 0. */
static int independent(long fu, long fv)
{
    return fv > 0 || (fv == 0 && fu > 0);
}

tn_status st_flatness_test(const st_spectrum *s, st_flatness *f)
{
    size_t nb = s->n / 2, u, v, r, m = 0, used = 0;
    double *sum = calloc(nb, sizeof *sum), *p = malloc(nb * sizeof *p);
    size_t *cnt = calloc(nb, sizeof *cnt);
    double slog = 0.0, sp = 0.0;
    memset(f, 0, sizeof *f);
    if (!sum || !p || !cnt) {
        free(sum);
        free(p);
        free(cnt);
        return TN_ERR_NOMEM;
    }
    for (v = 0; v < s->n; v++)
        for (u = 0; u < s->n; u++) {
            long fu = freq_of(u, s->n), fv = freq_of(v, s->n);
            double x = s->power[v * s->n + u];
            if (!independent(fu, fv))
                continue;
            r = radius_bin(fu, fv);
            if (r == 0 || r >= nb)
                continue;
            sum[r] += x;
            cnt[r]++;
            slog += log(x > 1e-300 ? x : 1e-300);
            sp += x;
            m++;
        }
    f->m = m;
    f->sfm = exp(slog / (double)m) / (sp / (double)m);
    f->z_sfm = sqrt((double)m) * (log(f->sfm) + ST_EULER_GAMMA) / sqrt(ST_PI * ST_PI / 6.0 - 1.0);
    f->p_sfm = st_normal_2sided(f->z_sfm);
    for (r = 1; r < nb; r++) {
        double a = (double)cnt[r], lo, hi, two, db;
        if (cnt[r] == 0)
            continue;
        lo = st_gamma_p(a, sum[r]);
        hi = st_gamma_q(a, sum[r]);
        two = 2.0 * (lo < hi ? lo : hi);
        p[used++] = two > 1.0 ? 1.0 : two;
        db = fabs(10.0 * log10(sum[r] / a));
        if (db > f->max_db)
            f->max_db = db;
    }
    f->nbins = used;
    f->p_bins = st_ks_uniform(p, used, &f->d_bins);
    free(sum);
    free(p);
    free(cnt);
    if (isnan(f->p_bins))
        return TN_ERR_NOMEM;
    f->flat = f->p_sfm >= ST_FLAT_BELOW && f->p_bins >= ST_FLAT_BELOW;
    return TN_OK;
}

tn_status st_spectrum_compare(const st_spectrum *a, const st_spectrum *b, uint32_t rmax,
                              st_compare *c)
{
    size_t nb = rmax < a->n / 2 ? rmax : a->n / 2, u, v, r, m = 0, used = 0;
    double *su = calloc(nb, sizeof *su), *pa = calloc(nb, sizeof *pa), *pb = calloc(nb, sizeof *pb);
    size_t *cnt = calloc(nb, sizeof *cnt);
    double *all = NULL;
    tn_status st = TN_OK;
    memset(c, 0, sizeof *c);
    if (a->n != b->n || nb < 2) {
        st = TN_ERR_INVALID_ARGUMENT;
        goto out;
    }
    all = malloc((size_t)a->n * a->n / 2 * sizeof *all);
    if (!su || !pa || !pb || !cnt || !all) {
        st = TN_ERR_NOMEM;
        goto out;
    }
    for (v = 0; v < a->n; v++)
        for (u = 0; u < a->n; u++) {
            long fu = freq_of(u, a->n), fv = freq_of(v, a->n);
            size_t i = v * a->n + u;
            double xa, xb, t;
            if (!independent(fu, fv))
                continue;
            r = radius_bin(fu, fv);
            if (r == 0 || r >= nb)
                continue;
            xa = a->power[i] * a->var;
            xb = b->power[i] * b->var;
            t = xa + xb > 0.0 ? xa / (xa + xb) : 0.5;
            su[r] += t;
            pa[r] += xa;
            pb[r] += xb;
            cnt[r]++;
            all[m++] = t;
        }
    for (r = 1; r < nb; r++) {
        double mr = (double)cnt[r], z, db;
        if (cnt[r] == 0)
            continue;
        z = (su[r] - mr / 2.0) / sqrt(mr / 12.0);
        c->chi2 += z * z;
        used++;
        if (pa[r] > 0.0 && pb[r] > 0.0) {
            db = fabs(10.0 * log10(pa[r] / pb[r]));
            if (db > c->max_db)
                c->max_db = db;
        }
    }
    c->m = m;
    c->nbins = used;
    c->p_bins = st_chi2_sf(c->chi2, (double)used);
    c->p_all = st_ks_uniform(all, m, &c->d_all);
    if (isnan(c->p_all))
        st = TN_ERR_NOMEM;
    c->same = c->p_bins >= ST_FLAT_BELOW && c->p_all >= ST_FLAT_BELOW;
out:
    free(su);
    free(pa);
    free(pb);
    free(cnt);
    free(all);
    return st;
}

double st_power_below(const st_spectrum *s, double r)
{
    double in = 0.0, all = 0.0;
    size_t u, v;
    for (v = 0; v < s->n; v++)
        for (u = 0; u < s->n; u++) {
            long fu = freq_of(u, s->n), fv = freq_of(v, s->n);
            double x = s->power[v * s->n + u];
            all += x;
            if (sqrt((double)(fu * fu + fv * fv)) < r)
                in += x;
        }
    return all > 0.0 ? in / all : 0.0;
}

void st_anisotropy_of(const st_spectrum *s, st_anisotropy *a)
{
    uint32_t n = s->n, h = n / 2, r, rmin = n / 64 > 2 ? n / 64 : 2, best = rmin;
    double *mean = malloc(h * sizeof *mean);
    size_t *count = malloc(h * sizeof *count);
    if (!mean || !count) {
        free(mean);
        free(count);
        memset(a, 0, sizeof *a);
        a->ratio = NAN;
        return;
    }
    st_radial_profile(s, mean, count);
    for (r = rmin; r < h; r++)
        if (mean[r] > mean[best])
            best = r;
    free(mean);
    free(count);
    st_anisotropy_at(s, best, a);
}

void st_anisotropy_at(const st_spectrum *s, uint32_t peak, st_anisotropy *a)
{
    uint32_t n = s->n, h = n / 2, u, v;
    double sum = 0.0;
    size_t cnt[36];
    int b;
    memset(a, 0, sizeof *a);
    a->peak = peak;
    for (b = 0; b < 36; b++)
        cnt[b] = 0;
    for (v = 0; v < n; v++)
        for (u = 0; u < n; u++) {
            double kx = (double)u - h, ky = (double)v - h, k = sqrt(kx * kx + ky * ky), deg;
            if (k < 0.5 * peak || k > 2.0 * peak)
                continue;
            deg = atan2(ky, kx) * (180.0 / 3.14159265358979323846);
            deg = fmod(deg + 360.0, 180.0);
            b = (int)(deg / 5.0);
            b = b > 35 ? 35 : b;
            a->bins[b] += s->power[(size_t)v * n + u];
            cnt[b]++;
        }
    for (b = 0; b < 36; b++) {
        a->bins[b] = cnt[b] ? a->bins[b] / (double)cnt[b] : 0.0;
        sum += a->bins[b];
        if (a->bins[b] > a->bins[a->max_bin])
            a->max_bin = b;
    }
    a->ratio = a->bins[a->max_bin] / (sum / 36.0);
}
