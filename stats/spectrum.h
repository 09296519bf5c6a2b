/* spectrum.h - power spectra of square 2D fields with FFTW, their radial profiles and a
 * flatness test for white noise. */
#ifndef ST_SPECTRUM_H
#define ST_SPECTRUM_H

#include <stddef.h>
#include <stdint.h>

#include "teanoise.h"

/* The periodogram P(k) = |F(k)|^2 / (N var) of a field with its mean removed, N = n * n samples,
 * var its sample variance. For independent samples every P(k), k != 0, is close to Exp(1); its
 * average over all k is exactly 1 (Parseval). power[v * n + u] holds frequency
 * (u - n/2, v - n/2), so the zero frequency sits at the centre. */
typedef struct st_spectrum {
    uint32_t n;
    double *power;
    double mean, var; /* of the input field */
} st_spectrum;

/* n >= 8, even. TN_ERR_NOMEM if FFTW cannot allocate or plan, TN_ERR_INVALID_ARGUMENT for a bad
 * size or a constant field. */
tn_status st_spectrum_compute(const float *field, uint32_t n, st_spectrum *s);
void st_spectrum_free(st_spectrum *s);

/* Radial profile: for r = 0 .. n/2 - 1, the mean of P over frequencies whose distance from the
 * centre rounds to r, and how many there are (both halves of the plane; r = 0 is the DC term
 * alone, which is 0). */
void st_radial_profile(const st_spectrum *s, double *mean, size_t *count);

/* Flatness of a white-noise spectrum, over the independent frequencies (one of each conjugate
 * pair) with 0 < |k| < n/2 - 1/2:
 *   - spectral flatness SFM = geometric mean / arithmetic mean of P. For Exp(1) values
 *     log SFM -> -gamma (SFM = 0.5615); with m values, sqrt(m) (log SFM + gamma) is
 *     asymptotically normal with variance pi^2/6 - 1. p_sfm is its two-sided p-value.
 *   - radial bins: the sum of P over the m_r independent values of bin r is Gamma(m_r, 1);
 *     the two-sided p-values of the n/2 - 1 bins are tested for uniformity by KS (p_bins).
 * flat = both p-values >= ST_FLAT_BELOW. */
#define ST_FLAT_BELOW 1e-3
typedef struct st_flatness {
    size_t m;        /* independent frequencies used */
    double sfm, z_sfm, p_sfm;
    size_t nbins;
    double d_bins, p_bins;
    double max_db; /* largest |10 log10| of a radial bin mean (descriptive) */
    int flat;
} st_flatness;
tn_status st_flatness_test(const st_spectrum *s, st_flatness *f);

/* Do two fields have the same spectrum? For independent fields of one process the periodogram
 * values at a frequency are independent with one (exponential) distribution, so
 * u(k) = Pa(k) / (Pa(k) + Pb(k)) is uniform on [0, 1] at every frequency whatever the spectrum.
 * Over the independent frequencies with 0 < |k| < rmax - 1/2, rmax <= n/2 (raw |F|^2, not
 * normalised). Lattice noise with L cells across repeats its lattice's spectrum with period L
 * in k, so only |k| < L/2 are independent there: pass rmax = L/2 for it, n/2 for white noise.
 *   - per radial bin r, z_r = (sum u - m_r/2) / sqrt(m_r/12); chi2 = sum z_r^2 over the bins
 *     against chi-square(nbins): p_bins (a profile difference: more power at some radii);
 *   - the KS test of all u(k) against uniform: p_all (any difference of the distributions).
 * same = both >= ST_FLAT_BELOW. Both spectra must have the same n. */
typedef struct st_compare {
    size_t m, nbins;
    double chi2, p_bins;
    double d_all, p_all;
    double max_db; /* largest |10 log10(mean Pa / mean Pb)| of a radial bin (descriptive) */
    int same;
} st_compare;
tn_status st_spectrum_compare(const st_spectrum *a, const st_spectrum *b, uint32_t rmax,
                              st_compare *c);

/* Anisotropy (issue 15's measure): the spectral peak is the radius r >= n / 64 of the largest
 * radial-profile mean (the floor keeps flat and low-pass spectra, white and value noise and the
 * slices of 3D noise, out of the few coarse frequencies near 0, where 5-degree bins hold a
 * handful of samples); over the frequencies with 0.5 peak <= |k| <= 2 peak, the mean power in
 * each of 36 angle bins of 5 degrees (the angle of k modulo 180 degrees, a real field's
 * spectrum being symmetric); ratio = the largest bin mean / the mean of the bin means (1 for an
 * isotropic spectrum, plus the estimate's noise: about 1.03 for 4096^2 white noise). */
typedef struct st_anisotropy {
    uint32_t peak;   /* radius of the spectral peak, in frequency bins */
    double bins[36]; /* mean power per angle bin, from 0 degrees (the x axis) */
    double ratio;    /* max / mean */
    int max_bin;
} st_anisotropy;
void st_anisotropy_of(const st_spectrum *s, st_anisotropy *a);
/* The same measure with the annulus around a given peak radius (bins). */
void st_anisotropy_at(const st_spectrum *s, uint32_t peak, st_anisotropy *a);

/* Fraction of the power at radius < r (descriptive, for band-limited noise). */
double st_power_below(const st_spectrum *s, double r);

#endif
