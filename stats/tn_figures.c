/* tn_figures - the paper's Figures 5-7, fixed key beside derived key, as PNG files:
 *   fig5_white.png            64x64 white noise, rounds 1, 2, 3, 4, 8
 *   fig6_gradient.png         256x256 gradient noise, one octave, 4 rounds (the paper's Fig. 6)
 *   fig6_gradient_rounds.png  the same at rounds 2, 3, 4, 8
 *   fig7_white_spectrum.png   log power spectra of 1024x1024 white noise, rounds 2, 4, 5, 8
 *   fig7_gradient_spectrum.png  log power spectrum of 1024x1024 gradient noise, 4 rounds
 *   fig7_profile_white.png, fig7_profile_gradient.png  radially averaged spectra (and .csv)
 *   kinds_spectra.png         log power spectra of every 0.2 noise kind, Fig. 7 style
 *   kinds_anisotropy.png      their power per 5-degree angle bin over the mean (issue 15's
 *                             measure, tn_aniso's), one line per kind
 * The derived key is tn_device_key(device, seed), device 0 and seed 1 unless given. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canvas.h"
#include "noisefig.h"
#include "opts.h"
#include "plot.h"

#define GAP 10
#define TS 2

static const st_rgb white = {1.0f, 1.0f, 1.0f}, black = {0.0f, 0.0f, 0.0f};

static const char *outdir = "docs/img";
static tn_key keys[2];
static char key_label[2][64];  /* one line, for column heads */
static char key_label2[2][64]; /* three lines, for row heads */
static char key_label3[2][64]; /* two lines, for narrow column heads */

/* A grid of rows x cols grey panels (each pw x ph pixels after zoom) with labels. */
typedef struct layout {
    const char *title;
    int rows, cols;
    const char *const *row_label; /* rows entries, or NULL */
    const char *const *col_label; /* cols entries, or NULL */
    long pw, ph;
    const char *const *panel_label; /* rows x cols heads, one above each panel, or NULL */
} layout;

static int path_of(char *buf, size_t cap, const char *name)
{
    int n = snprintf(buf, cap, "%s/%s", outdir, name);
    return n < 0 || (size_t)n >= cap ? -1 : 0;
}

static int lines_of(const char *s)
{
    int n = 1;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

static int compose(const layout *l, const float *const *img, const uint32_t *iw, int zoom,
                   const char *name)
{
    long lw = 0, head = 1, phead = 0, top, x, y, w;
    st_canvas c;
    char path[4096];
    tn_status st;
    int r, k;
    if (l->row_label)
        for (r = 0; r < l->rows; r++)
            if (st_text_width(l->row_label[r], TS) + 2 * GAP > lw)
                lw = st_text_width(l->row_label[r], TS) + 2 * GAP;
    if (lw == 0)
        lw = GAP;
    for (k = 0; l->col_label && k < l->cols; k++)
        if (lines_of(l->col_label[k]) > head)
            head = lines_of(l->col_label[k]);
    for (k = 0; l->panel_label && k < l->rows * l->cols; k++)
        if (20 * lines_of(l->panel_label[k]) + 6 > phead)
            phead = 20 * lines_of(l->panel_label[k]) + 6;
    /* Title line, then the column heads (20 px a line), then the panels, each under its own
     * head when there are panel heads. */
    top = 16 + 20 * lines_of(l->title) + 10 + (l->col_label ? 20 * head : 0);
    w = lw + l->cols * (l->pw + GAP);
    if (st_text_width(l->title, TS) + 2 * GAP > w)
        w = st_text_width(l->title, TS) + 2 * GAP;
    if ((st = st_canvas_init(&c, (uint32_t)w,
                             (uint32_t)(top + l->rows * (phead + l->ph + GAP)), white)) != TN_OK)
        return st_fail("%s: %s", name, tn_strerror(st));
    st_canvas_text(&c, GAP, 16, l->title, TS, black);
    for (k = 0; l->col_label && k < l->cols; k++)
        st_canvas_text(&c, lw + k * (l->pw + GAP) + (l->pw - st_text_width(l->col_label[k], TS)) / 2,
                       top - 6 - 20 * lines_of(l->col_label[k]), l->col_label[k], TS, black);
    for (r = 0; r < l->rows; r++) {
        y = top + r * (phead + l->ph + GAP) + phead;
        if (l->row_label)
            st_canvas_text(&c, GAP, y + l->ph / 2 - 10 * lines_of(l->row_label[r]),
                           l->row_label[r], TS, black);
        for (k = 0; k < l->cols; k++) {
            const char *pl = l->panel_label ? l->panel_label[r * l->cols + k] : NULL;
            x = lw + k * (l->pw + GAP);
            if (pl)
                st_canvas_text(&c, x + (l->pw - st_text_width(pl, TS)) / 2, y - phead + 2, pl,
                               TS, black);
            st_canvas_gray(&c, x, y, img[r * l->cols + k], iw[r * l->cols + k],
                           iw[r * l->cols + k], zoom);
        }
    }
    if (path_of(path, sizeof path, name) != 0) {
        st_canvas_free(&c);
        return st_fail("%s: output path too long", name);
    }
    st = st_canvas_write(&c, path);
    st_canvas_free(&c);
    if (st != TN_OK)
        return st_fail("writing %s: %s", path, tn_strerror(st));
    printf("wrote %s\n", path);
    return 0;
}

/* A noise panel as grey, n x n. */
static int noise_panel(tn_noise_kind kind, int key, unsigned rounds, uint32_t n, float scale,
                       float **grey)
{
    tn_status st = st_noise_field(kind, &keys[key], rounds, n, scale, grey);
    if (st != TN_OK)
        return st_fail("noise (%u rounds): %s", rounds, tn_strerror(st));
    st_noise_to_grey(*grey, (size_t)n * n, *grey);
    return 0;
}

static void free_all(float **p, int n)
{
    int i;
    for (i = 0; i < n; i++)
        free(p[i]);
}

static int fig5(void)
{
    static const unsigned rounds[5] = {1, 2, 3, 4, 8};
    static const char *const cols[5] = {"1 ROUND", "2 ROUNDS", "3 ROUNDS", "4 ROUNDS",
                                        "8 ROUNDS"};
    const char *rows[2] = {key_label2[0], key_label2[1]};
    float *img[10] = {0};
    uint32_t iw[10];
    layout l = {"FIG. 5: 64X64 WHITE NOISE, ONE TEA HASH PER PIXEL (3X ZOOM)", 2, 5, NULL, cols,
                192, 192, NULL};
    int r, k, rc = 0;
    l.row_label = rows;
    for (r = 0; r < 2 && rc == 0; r++)
        for (k = 0; k < 5 && rc == 0; k++) {
            rc = noise_panel(TN_NOISE_WHITE, r, rounds[k], 64, 1.0f, &img[r * 5 + k]);
            iw[r * 5 + k] = 64;
        }
    if (rc == 0)
        rc = compose(&l, (const float *const *)img, iw, 3, "fig5_white.png");
    free_all(img, 10);
    return rc;
}

static int fig6(void)
{
    static const unsigned rounds[4] = {2, 3, 4, 8};
    static const char *const cols4[4] = {"2 ROUNDS", "3 ROUNDS", "4 ROUNDS", "8 ROUNDS"};
    const char *cols2[2] = {key_label3[0], key_label3[1]};
    const char *rows[2] = {key_label2[0], key_label2[1]};
    float *img[8] = {0};
    uint32_t iw[8] = {256, 256, 256, 256, 256, 256, 256, 256};
    layout one = {"FIG. 6: GRADIENT NOISE 256X256,\nONE OCTAVE, 4 ROUNDS, 16 CELLS", 1, 2, NULL,
                  NULL, 256, 256, NULL};
    layout many = {"GRADIENT NOISE 256X256, ONE OCTAVE, AT 2, 3, 4 AND 8 ROUNDS", 2, 4, NULL, cols4,
                   256, 256, NULL};
    const float *pair[2];
    int r, k, rc = 0;
    one.col_label = cols2;
    many.row_label = rows;
    for (r = 0; r < 2 && rc == 0; r++)
        for (k = 0; k < 4 && rc == 0; k++)
            rc = noise_panel(TN_NOISE_GRADIENT, r, rounds[k], 256, 1.0f / 16.0f, &img[r * 4 + k]);
    if (rc == 0) {
        pair[0] = img[2];
        pair[1] = img[6];
        rc = compose(&one, pair, iw, 1, "fig6_gradient.png");
    }
    if (rc == 0)
        rc = compose(&many, (const float *const *)img, iw, 1, "fig6_gradient_rounds.png");
    free_all(img, 8);
    return rc;
}

/* The spectrum of one 1024x1024 field; its radial profile into prof (512 bins) if not NULL. */
static int spectrum_of(tn_noise_kind kind, int key, unsigned rounds, st_spectrum *s,
                       double *prof, size_t *count)
{
    float *f;
    tn_status st = st_noise_field(kind, &keys[key], rounds, 1024, 1.0f / 16.0f, &f);
    if (st == TN_OK) {
        st = st_spectrum_compute(f, 1024, s);
        free(f);
    }
    if (st != TN_OK)
        return st_fail("spectrum (%u rounds): %s", rounds, tn_strerror(st));
    if (prof)
        st_radial_profile(s, prof, count);
    return 0;
}

static int write_csv(const char *name, const size_t *count, const double *const *mean,
                     const char *const *names, size_t nprof)
{
    char path[4096];
    st_out o;
    if (path_of(path, sizeof path, name) != 0)
        return st_fail("%s: output path too long", name);
    if (!st_out_open(&o, path))
        return st_fail("cannot create %s: %s", path, st_out_why(&o));
    st_profile_csv(o.f, 512, count, mean, names, nprof); /* st_out_close checks ferror */
    if (st_out_close(&o, 1) != 0)
        return st_fail("writing %s: %s", path, st_out_why(&o));
    printf("wrote %s\n", path);
    return 0;
}

static int plot_profiles(const char *name, const char *title, double ymin, double ymax,
                         const double *const *mean, const char *const *labels,
                         const st_rgb *colors, size_t nprof)
{
    double x[512], y[4][512];
    st_series se[4];
    st_plot p;
    char path[4096];
    size_t k, r;
    tn_status st;
    for (r = 0; r < 512; r++)
        x[r] = (double)r;
    for (k = 0; k < nprof; k++) {
        for (r = 0; r < 512; r++)
            y[k][r] = r == 0 ? NAN : 10.0 * log10(mean[k][r] > 1e-30 ? mean[k][r] : 1e-30);
        se[k].x = x;
        se[k].y = y[k];
        se[k].n = 512;
        se[k].color = colors[k];
        se[k].label = labels[k];
    }
    p.title = title;
    p.xlabel = "RADIUS (CYCLES PER 1024 PIXELS)";
    p.ylabel = "MEAN POWER / VARIANCE (DB)";
    p.xmin = 0.0;
    p.xmax = 512.0;
    p.ymin = ymin;
    p.ymax = ymax;
    p.series = se;
    p.nseries = nprof;
    p.hline = 0.0;
    if (path_of(path, sizeof path, name) != 0)
        return st_fail("%s: output path too long", name);
    if ((st = st_plot_write(&p, path)) != TN_OK)
        return st_fail("writing %s: %s", path, tn_strerror(st));
    printf("wrote %s\n", path);
    return 0;
}

static int fig7(void)
{
    static const unsigned wr[4] = {2, 4, 5, 8};
    static const int prof_of[4] = {-1, 0, -1, 1}; /* profiles kept: 4 and 8 rounds */
    static const char *const cols4[4] = {"2 ROUNDS", "4 ROUNDS", "5 ROUNDS", "8 ROUNDS"};
    const char *cols2[2] = {key_label[0], key_label[1]};
    const char *rows[2] = {key_label2[0], key_label2[1]};
    static const st_rgb colors[4] = {{0.85f, 0.2f, 0.1f}, {0.1f, 0.3f, 0.85f},
                                     {0.95f, 0.6f, 0.1f}, {0.1f, 0.65f, 0.3f}};
    double prof[4][512];
    size_t count[512];
    const double *means[4];
    float *img[8] = {0};
    uint32_t iw[8] = {256, 256, 256, 256, 256, 256, 256, 256}, iw2[2] = {512, 512};
    layout lw = {"FIG. 7: LOG POWER SPECTRUM OF 1024X1024 WHITE NOISE (4X4 MEANS, -6..+6 DB)", 2,
                 4, NULL, cols4, 256, 256, NULL};
    layout lg = {"FIG. 7: LOG POWER SPECTRUM OF 1024X1024 GRADIENT NOISE, 4 ROUNDS (-60..+40 DB)",
                 1, 2, NULL, NULL, 512, 512, NULL};
    st_spectrum s;
    int r, k, rc = 0;
    lw.row_label = rows;
    lg.col_label = cols2;
    /* White noise: pictures at 2, 4, 8 rounds; profiles of fixed/derived at 4 and 8 rounds. */
    for (r = 0; r < 2 && rc == 0; r++)
        for (k = 0; k < 4 && rc == 0; k++) {
            int pi = prof_of[k] < 0 ? -1 : r * 2 + prof_of[k];
            if ((rc = spectrum_of(TN_NOISE_WHITE, r, wr[k], &s, pi >= 0 ? prof[pi] : NULL,
                                  count)) != 0)
                break;
            img[r * 4 + k] = malloc(256 * 256 * sizeof(float));
            if (!img[r * 4 + k])
                rc = st_fail("out of memory");
            else
                st_spectrum_picture(&s, 4, -6.0, 6.0, img[r * 4 + k]);
            st_spectrum_free(&s);
        }
    if (rc == 0)
        rc = compose(&lw, (const float *const *)img, iw, 1, "fig7_white_spectrum.png");
    if (rc == 0) {
        static const char *const names[4] = {"fixed_r4", "fixed_r8", "derived_r4", "derived_r8"};
        static const char *const labels[4] = {"FIXED KEY, 4 ROUNDS", "FIXED KEY, 8 ROUNDS",
                                              "DERIVED KEY, 4 ROUNDS", "DERIVED KEY, 8 ROUNDS"};
        for (k = 0; k < 4; k++)
            means[k] = prof[k];
        rc = write_csv("spectrum_profile_white.csv", count, means, names, 4);
        if (rc == 0)
            rc = plot_profiles("fig7_profile_white.png",
                               "RADIAL SPECTRUM OF 1024X1024 WHITE NOISE (FLAT = 0 DB)", -8.0, 8.0,
                               means, labels, colors, 4);
    }
    free_all(img, 8);
    memset(img, 0, sizeof img);
    /* Gradient noise at 4 rounds: pictures and profiles, fixed and derived. */
    for (r = 0; r < 2 && rc == 0; r++) {
        if ((rc = spectrum_of(TN_NOISE_GRADIENT, r, 4, &s, prof[r], count)) != 0)
            break;
        img[r] = malloc(512 * 512 * sizeof(float));
        if (!img[r])
            rc = st_fail("out of memory");
        else
            st_spectrum_picture(&s, 2, -60.0, 40.0, img[r]);
        st_spectrum_free(&s);
    }
    if (rc == 0)
        rc = compose(&lg, (const float *const *)img, iw2, 1, "fig7_gradient_spectrum.png");
    if (rc == 0) {
        static const char *const names[2] = {"fixed_r4", "derived_r4"};
        static const char *const labels[2] = {"FIXED KEY, 4 ROUNDS", "DERIVED KEY, 4 ROUNDS"};
        means[0] = prof[0];
        means[1] = prof[1];
        rc = write_csv("spectrum_profile_gradient.csv", count, means, names, 2);
        if (rc == 0)
            rc = plot_profiles("fig7_profile_gradient.png",
                               "RADIAL SPECTRUM OF GRADIENT NOISE, 16 PIXELS PER CELL", -50.0,
                               30.0, means, labels, colors, 2);
    }
    free_all(img, 2);
    return rc;
}

/* ---- every noise kind: its spectrum and its power by angle (--only kinds) ------------------ */

/* The kinds shown, 4 rounds, the fixed key (tn_aniso measures the same slices). */
typedef struct kind_row {
    const char *label; /* panel head and legend */
    tn_noise_kind kind;
    int dims;
    float z, w;
    st_rgb color;
} kind_row;

static const kind_row kind_rows[] = {
    {"VALUE 2D", TN_NOISE_VALUE, 2, 0.0f, 0.0f, {0.55f, 0.55f, 0.55f}},
    {"GRADIENT 2D", TN_NOISE_GRADIENT, 2, 0.0f, 0.0f, {0.85f, 0.2f, 0.1f}},
    {"GRADIENT 3D\nZ 0.3", TN_NOISE_GRADIENT, 3, 0.3f, 0.0f, {0.95f, 0.6f, 0.1f}},
    {"GRADIENT 4D\nZ 0.3, W 0.6", TN_NOISE_GRADIENT, 4, 0.3f, 0.6f, {0.6f, 0.35f, 0.1f}},
    {"SIMPLEX 2D", TN_NOISE_SIMPLEX, 2, 0.0f, 0.0f, {0.1f, 0.3f, 0.85f}},
    {"SIMPLEX 3D\nZ 0.3", TN_NOISE_SIMPLEX, 3, 0.3f, 0.0f, {0.3f, 0.7f, 0.95f}},
    {"SIMPLEX 4D\nZ 0.3, W 0.6", TN_NOISE_SIMPLEX, 4, 0.3f, 0.6f, {0.5f, 0.2f, 0.7f}},
    {"CELLULAR F1 2D", TN_NOISE_CELLULAR, 2, 0.0f, 0.0f, {0.1f, 0.65f, 0.3f}},
    {"CELLULAR F1 3D\nZ 0.3", TN_NOISE_CELLULAR, 3, 0.3f, 0.0f, {0.5f, 0.8f, 0.2f}},
};
#define KINDS (sizeof kind_rows / sizeof kind_rows[0])
#define KIND_N 4096u /* tn_aniso's size and scale, so the figure shows its numbers */

static int kind_spectrum(const kind_row *k, st_spectrum *s)
{
    tn_noise_params p;
    tn_grid g = tn_grid_make(KIND_N, KIND_N, 1.0f / 16.0f);
    float *f = malloc((size_t)KIND_N * KIND_N * sizeof *f);
    tn_status st;
    if (!f)
        return st_fail("out of memory");
    tn_noise_params_default(&p);
    g.dims = k->dims;
    g.z = k->z;
    g.w = k->w;
    st = tn_noise_fill(&p, k->kind, &g, f, 0);
    if (st == TN_OK)
        st = st_spectrum_compute(f, KIND_N, s);
    free(f);
    if (st != TN_OK)
        return st_fail("%s: %s", k->label, tn_strerror(st));
    return 0;
}

static int fig_kinds(void)
{
    const char *cols[KINDS];
    float *img[KINDS] = {0};
    uint32_t iw[KINDS];
    double x[36], y[KINDS][36];
    char legend[KINDS][64];
    st_series se[KINDS];
    st_plot pl;
    char path[4096];
    layout l = {"LOG POWER SPECTRA OF 4096X4096 NOISE, 16 PIXELS PER CELL, 4 ROUNDS\n"
                "(16X16 MEANS, -60..+40 DB). THE CROSS ON THE AXES IS THE IMAGES' BORDERS",
                3, 3, NULL, NULL, 256, 256, NULL};
    size_t k, b;
    int rc = 0;
    tn_status st;
    for (k = 0; k < KINDS && rc == 0; k++) {
        st_spectrum s;
        st_anisotropy a;
        double mean = 0.0;
        cols[k] = kind_rows[k].label;
        iw[k] = KIND_N / 16u;
        if ((rc = kind_spectrum(&kind_rows[k], &s)) != 0)
            break;
        st_anisotropy_of(&s, &a);
        img[k] = malloc((size_t)iw[k] * iw[k] * sizeof(float));
        if (!img[k])
            rc = st_fail("out of memory");
        else
            st_spectrum_picture(&s, 16, -60.0, 40.0, img[k]);
        st_spectrum_free(&s);
        for (b = 0; b < 36; b++)
            mean += a.bins[b] / 36.0;
        for (b = 0; b < 36; b++) {
            x[b] = 5.0 * (double)b + 2.5;
            y[k][b] = a.bins[b] / mean;
        }
        snprintf(legend[k], sizeof legend[k], "%s: MAX/MEAN %.3f", kind_rows[k].label, a.ratio);
        for (b = 0; legend[k][b]; b++) /* the panel heads' line breaks */
            if (legend[k][b] == '\n')
                legend[k][b] = ' ';
        se[k].x = x;
        se[k].y = y[k];
        se[k].n = 36;
        se[k].color = kind_rows[k].color;
        se[k].label = legend[k];
    }
    l.panel_label = cols;
    if (rc == 0)
        rc = compose(&l, (const float *const *)img, iw, 1, "kinds_spectra.png");
    free_all(img, (int)KINDS);
    if (rc != 0)
        return rc;
    pl.title = "ANISOTROPY: POWER BY ANGLE / MEAN, RADII 0.5-2X THE PEAK";
    pl.xlabel = "ANGLE OF THE FREQUENCY (DEGREES, 5-DEGREE BINS)";
    pl.ylabel = "BIN POWER / MEAN";
    pl.xmin = 0.0;
    pl.xmax = 180.0;
    pl.ymin = 0.8;
    pl.ymax = 1.7;
    pl.series = se;
    pl.nseries = KINDS;
    pl.hline = 1.0;
    if (path_of(path, sizeof path, "kinds_anisotropy.png") != 0)
        return st_fail("kinds_anisotropy.png: output path too long");
    if ((st = st_plot_write(&pl, path)) != TN_OK)
        return st_fail("writing %s: %s", path, tn_strerror(st));
    printf("wrote %s\n", path);
    return 0;
}

static void help(void)
{
    printf("usage: tn_figures [--out DIR] [--only fig5|fig6|fig7|kinds] [--device D] [--seed S]\n\n"
           "Writes the paper's Figures 5-7 (fixed key beside derived key) and the spectra and\n"
           "anisotropy of every noise kind (kinds_*.png, fixed key) into DIR\n"
           "(default docs/img). The derived key is tn_device_key(D, S), default D 0, S 1.\n\n"
           "exit status: 0 success, 1 runtime failure, 2 usage error\n");
}

int main(int argc, char **argv)
{
    static const struct option lo[] = {{"out", required_argument, NULL, 'o'},
                                       {"only", required_argument, NULL, 'y'},
                                       {"device", required_argument, NULL, 'd'},
                                       {"seed", required_argument, NULL, 's'},
                                       {"help", no_argument, NULL, 'h'},
                                       {NULL, 0, NULL, 0}};
    uint32_t device = 0, seed = 1;
    const char *only = NULL;
    int opt, rc = 0;
    st_prog = "tn_figures";
    while ((opt = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
        switch (opt) {
        case 'o': outdir = optarg; break;
        case 'y':
            if (strcmp(optarg, "fig5") && strcmp(optarg, "fig6") && strcmp(optarg, "fig7") &&
                strcmp(optarg, "kinds"))
                return st_usage("--only must be fig5, fig6, fig7 or kinds, not '%s'", optarg);
            only = optarg;
            break;
        case 'd':
            if (st_opt_u32("device", optarg, &device) != ST_EXIT_OK)
                return ST_EXIT_USAGE;
            break;
        case 's':
            if (st_opt_u32("seed", optarg, &seed) != ST_EXIT_OK)
                return ST_EXIT_USAGE;
            break;
        case 'h': help(); return ST_EXIT_OK;
        default: return ST_EXIT_USAGE;
        }
    }
    if (optind < argc)
        return st_usage("unexpected argument '%s' (see --help)", argv[optind]);
    if (st_out_dir(outdir) != ST_EXIT_OK)
        return ST_EXIT_FAIL;
    keys[0] = TN_KEY_FIXED;
    keys[1] = tn_device_key(device, seed);
    snprintf(key_label[0], sizeof key_label[0], "FIXED KEY");
    snprintf(key_label[1], sizeof key_label[1], "DERIVED KEY (DEVICE %lu, SEED %lu)",
             (unsigned long)device, (unsigned long)seed);
    snprintf(key_label2[0], sizeof key_label2[0], "FIXED KEY");
    snprintf(key_label3[0], sizeof key_label3[0], "FIXED KEY");
    snprintf(key_label3[1], sizeof key_label3[1], "DERIVED KEY\n(DEVICE %lu, SEED %lu)",
             (unsigned long)device, (unsigned long)seed);
    snprintf(key_label2[1], sizeof key_label2[1], "DERIVED KEY\n(DEVICE %lu,\n SEED %lu)",
             (unsigned long)device, (unsigned long)seed);
    if (!only || strcmp(only, "fig5") == 0)
        rc = fig5();
    if (rc == 0 && (!only || strcmp(only, "fig6") == 0))
        rc = fig6();
    if (rc == 0 && (!only || strcmp(only, "fig7") == 0))
        rc = fig7();
    if (rc == 0 && (!only || strcmp(only, "kinds") == 0))
        rc = fig_kinds();
    if (fflush(stdout) != 0 && rc == 0)
        rc = st_fail("writing standard output: %s", strerror(errno));
    return rc;
}
