/* tn_spectrum - power spectrum of a 2D noise field (from the library, or a raw float32 file)
 * with FFTW: flatness statistics for white noise, band statistics for gradient noise, the
 * radially averaged profile as CSV and as a plot, the log-spectrum as PNG; or (--table) the
 * flatness of white noise, and gradient noise against a 16-round reference, for fixed and
 * derived keys over rounds 1..8. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "noisefig.h"
#include "opts.h"
#include "plot.h"
#include "table.h"

static void help(void)
{
    printf("usage: tn_spectrum [--kind white|gradient] [--rounds N] [--key fixed|derived|HEX]\n"
           "                   [--device D] [--seed S] [--size N] [--scale S] [--input FILE]\n"
           "                   [--csv FILE] [--plot FILE] [--png FILE] [--db LO,HI]\n"
           "       tn_spectrum --table [--size N] [--md FILE]\n\n"
           "White noise is one TEA hash per pixel; gradient noise one octave at S lattice cells\n"
           "per pixel (default 1/16). --input reads an N x N raw little-endian float32 field\n"
           "instead (e.g. from teagen noise -o FILE.raw). The spectrum is the periodogram\n"
           "normalised by the field's variance: 1 (0 dB) on average, Exp(1) at each frequency\n"
           "for independent samples. White noise is 'flat' when both the spectral-flatness\n"
           "z-test and the KS test of the radial bins give p >= %g.\n\n"
           "  --kind K       white (default) or gradient\n"
           "  --rounds N     TEA rounds 1..64 (default 4)\n"
           "  --key K        fixed (default), derived or 32 hex digits; --device, --seed as in\n"
           "                 tn_device_key (defaults 0 and 1)\n"
           "  --size N       field size N x N, even, 16..8192 (default 1024)\n"
           "  --scale S      lattice cells per pixel for gradient noise (default 0.0625)\n"
           "  --csv FILE     radially averaged spectrum (dB) as CSV\n"
           "  --plot FILE    the same as a PNG plot\n"
           "  --png FILE     the log spectrum as a PNG picture (zero frequency at the centre)\n"
           "  --db LO,HI     dB range of --png (default -10,10 white, -60,40 gradient)\n"
           "  --table        for the keys of tn_stats --table, rounds 1..8: white-noise flatness\n"
           "                 and gradient noise (4 pixels per cell) against a 16-round reference\n"
           "  --md FILE      write the table there instead of standard output\n\n"
           "exit status: 0 done (whatever the verdict), 1 runtime failure, 2 usage error\n",
           ST_FLAT_BELOW);
}

static int read_raw(const char *path, uint32_t n, float **out)
{
    size_t cnt = (size_t)n * n, i;
    unsigned char b[4];
    FILE *f = fopen(path, "rb");
    float *v;
    *out = NULL;
    if (!f)
        return st_fail("cannot open %s: %s", path, strerror(errno));
    v = malloc(cnt * sizeof *v);
    if (!v) {
        fclose(f);
        return st_fail("out of memory");
    }
    for (i = 0; i < cnt; i++) {
        uint32_t w;
        if (fread(b, 1, 4, f) != 4) {
            int bad = ferror(f);
            fclose(f);
            free(v);
            return bad ? st_fail("reading %s: %s", path, strerror(errno))
                       : st_fail("%s holds fewer than %zu float32 values (%u x %u)", path,
                                 cnt, n, n);
        }
        w = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
        memcpy(&v[i], &w, 4);
        if (!isfinite(v[i])) {
            fclose(f);
            free(v);
            return st_fail("%s: value %zu is not finite", path, i);
        }
    }
    /* A longer file is some other field (a wider image, another size): its first n * n values
     * are not an n x n image. */
    if (fread(b, 1, 1, f) == 1) {
        fclose(f);
        free(v);
        return st_fail("%s holds more than %zu float32 values (%u x %u)", path, cnt, n, n);
    }
    fclose(f);
    *out = v;
    return 0;
}

/* One noise spectrum, by key option. */
static tn_status spectrum_for(tn_noise_kind kind, const st_keyopt *ko, unsigned rounds,
                              uint32_t n, float scale, st_spectrum *s)
{
    tn_key key;
    float *f;
    tn_status st;
    if (st_key_resolve(ko, &key) != 0)
        return TN_ERR_INVALID_ARGUMENT;
    st = st_noise_field(kind, &key, rounds, n, scale, &f);
    if (st == TN_OK) {
        st = st_spectrum_compute(f, n, s);
        free(f);
    }
    return st;
}

/* The reference for gradient noise: 16 rounds under a key independent of the table's. */
#define REF_ROUNDS 16u
static const st_keyopt ref_key = {"derived", 1000, 1000};
#define GRAD_SCALE 0.25f /* 4 pixels per cell: n/4 cells, radii 1..n/8-1 independent */

/* White-noise flatness and gradient noise against the reference, rounds 1..8, every key. */
static int noise_tables(FILE *md, uint32_t n)
{
    size_t nk, k;
    const st_keyopt *keys = st_table_keys(&nk);
    st_spectrum s, ref;
    unsigned r;
    tn_status st;
    fprintf(md, "White noise %ux%u, one hash per pixel. Each cell: SFM (0.5615 expected), p of the "
                "SFM z-test / p of the radial-bin KS test; **flat** when both are >= %g.\n\n",
            n, n, ST_FLAT_BELOW);
    st_table_head(md, keys, nk);
    for (r = 1; r <= 8; r++) {
        fprintf(md, "| %u |", r);
        for (k = 0; k < nk; k++) {
            st_flatness fl;
            if ((st = spectrum_for(TN_NOISE_WHITE, &keys[k], r, n, 1.0f, &s)) == TN_OK) {
                st = st_flatness_test(&s, &fl);
                st_spectrum_free(&s);
            }
            if (st != TN_OK)
                return st_fail("white noise, %u rounds: %s", r, tn_strerror(st));
            fprintf(md, " %.4f, %.2g / %.2g %s |", fl.sfm, fl.p_sfm, fl.p_bins,
                    fl.flat ? "**flat**" : "not flat");
        }
        fputc('\n', md);
    }
    if ((st = spectrum_for(TN_NOISE_GRADIENT, &ref_key, REF_ROUNDS, n, GRAD_SCALE, &ref)) !=
        TN_OK)
        return st_fail("reference gradient noise: %s", tn_strerror(st));
    fprintf(md, "\nGradient noise %ux%u, one octave, %g pixels per cell, against a %u-round "
                "reference under another key (derived(d=%lu,s=%lu)), over the %u independent "
                "radii 1..%u. Each cell: p of the radial-profile test / p of the KS test of "
                "Pa/(Pa+Pb); **same** when both are >= %g.\n\n",
            n, n, 1.0 / GRAD_SCALE, REF_ROUNDS, (unsigned long)ref_key.device,
            (unsigned long)ref_key.seed, (unsigned)(n * GRAD_SCALE / 2) - 1,
            (unsigned)(n * GRAD_SCALE / 2) - 1, ST_FLAT_BELOW);
    st_table_head(md, keys, nk);
    for (r = 1; r <= 8; r++) {
        fprintf(md, "| %u |", r);
        for (k = 0; k < nk; k++) {
            st_compare cmp;
            if ((st = spectrum_for(TN_NOISE_GRADIENT, &keys[k], r, n, GRAD_SCALE, &s)) ==
                TN_OK) {
                st = st_spectrum_compare(&s, &ref, (uint32_t)(n * GRAD_SCALE / 2), &cmp);
                st_spectrum_free(&s);
            }
            if (st != TN_OK) {
                st_spectrum_free(&ref);
                return st_fail("gradient noise, %u rounds: %s", r, tn_strerror(st));
            }
            fprintf(md, " %.2g / %.2g %s |", cmp.p_bins, cmp.p_all,
                    cmp.same ? "**same**" : "differs");
        }
        fputc('\n', md);
    }
    st_spectrum_free(&ref);
    return 0;
}

static int parse_range(const char *s, double *lo, double *hi)
{
    char *end;
    *lo = strtod(s, &end);
    if (end == s || *end != ',')
        return -1;
    s = end + 1;
    *hi = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(*lo) || !isfinite(*hi) || !(*hi > *lo))
        return -1;
    return 0;
}

int main(int argc, char **argv)
{
    static const struct option lo[] = {
        {"kind", required_argument, NULL, 'k'},  {"rounds", required_argument, NULL, 'r'},
        {"key", required_argument, NULL, 'K'},   {"device", required_argument, NULL, 'd'},
        {"seed", required_argument, NULL, 's'},  {"size", required_argument, NULL, 'n'},
        {"scale", required_argument, NULL, 'S'}, {"input", required_argument, NULL, 'i'},
        {"csv", required_argument, NULL, 'c'},   {"plot", required_argument, NULL, 'p'},
        {"png", required_argument, NULL, 'g'},   {"db", required_argument, NULL, 'b'},
        {"table", no_argument, NULL, 't'},       {"md", required_argument, NULL, 'm'},
        {"help", no_argument, NULL, 'h'},        {NULL, 0, NULL, 0}};
    st_keyopt ko = ST_KEYOPT_INIT;
    int derive_given = 0, noise_given = 0, db_given = 0; /* noise: --kind .. --scale */
    tn_noise_kind kind = TN_NOISE_WHITE;
    uint64_t rounds = 4, size = 1024;
    float scale = 1.0f / 16.0f;
    double db_lo = NAN, db_hi = NAN;
    const char *input = NULL, *csv_path = NULL, *plot_path = NULL, *png_path = NULL,
               *md_path = NULL;
    int opt, table = 0, rc = 0;
    float *field = NULL;
    st_spectrum s;
    tn_key key;
    tn_status st;
    char *end;

    st_prog = "tn_spectrum";
    while ((opt = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
        switch (opt) {
        case 'k':
            if (strcmp(optarg, "white") == 0)
                kind = TN_NOISE_WHITE;
            else if (strcmp(optarg, "gradient") == 0)
                kind = TN_NOISE_GRADIENT;
            else
                return st_usage("--kind must be white or gradient, not '%s'", optarg);
            noise_given = 1;
            break;
        case 'r':
            if (st_opt_rounds(optarg, &rounds) != ST_EXIT_OK)
                return ST_EXIT_USAGE;
            noise_given = 1;
            break;
        case 'K':
            ko.spec = optarg;
            noise_given = 1;
            break;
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
        case 'n':
            if (st_parse_u64(optarg, 0, 16, 8192, &size) != 0 || (size & 1))
                return st_usage("--size must be even, 16..8192, not '%s'", optarg);
            break;
        case 'S':
            scale = strtof(optarg, &end);
            if (end == optarg || *end || !isfinite(scale) || !(scale > 0.0f))
                return st_usage("--scale must be a positive number, not '%s'", optarg);
            noise_given = 1;
            break;
        case 'i': input = optarg; break;
        case 'c': csv_path = optarg; break;
        case 'p': plot_path = optarg; break;
        case 'g': png_path = optarg; break;
        case 'b':
            if (parse_range(optarg, &db_lo, &db_hi) != 0)
                return st_usage("--db must be LO,HI with LO < HI, not '%s'", optarg);
            db_given = 1;
            break;
        case 't': table = 1; break;
        case 'm': md_path = optarg; break;
        case 'h': help(); return ST_EXIT_OK;
        default: return ST_EXIT_USAGE;
        }
    }
    if (optind < argc)
        return st_usage("unexpected argument '%s' (see --help)", argv[optind]);
    if (st_opt_key(&ko, derive_given, &key) != ST_EXIT_OK)
        return ST_EXIT_USAGE;
    if (md_path && !table)
        return st_usage("--md needs --table");
    /* Options the run would ignore are refused. */
    noise_given |= derive_given;
    if (table && (noise_given || input || csv_path || plot_path || png_path || db_given))
        return st_usage("--table takes only --size and --md");
    if (input && noise_given)
        return st_usage("--input takes no --kind, --rounds, --key, --device, --seed or --scale");
    if (db_given && !png_path)
        return st_usage("--db needs --png");
    if (table) {
        st_out o;
        FILE *md = stdout;
        if (md_path && !(md = st_out_open(&o, md_path)))
            return st_fail("cannot create %s: %s", md_path, st_out_why(&o));
        rc = noise_tables(md, (uint32_t)size);
        if (md_path && st_out_close(&o, rc == 0) != 0)
            rc = st_fail("writing %s: %s", md_path, st_out_why(&o));
        if (!md_path && fflush(stdout) != 0 && rc == 0)
            rc = st_fail("writing standard output: %s", strerror(errno));
        return rc;
    }
    if (isnan(db_lo)) {
        db_lo = kind == TN_NOISE_WHITE ? -10.0 : -60.0;
        db_hi = kind == TN_NOISE_WHITE ? 10.0 : 40.0;
    }

    if (input)
        rc = read_raw(input, (uint32_t)size, &field);
    else if ((st = st_noise_field(kind, &key, (unsigned)rounds, (uint32_t)size, scale, &field)) !=
             TN_OK)
        rc = st_fail("noise: %s", tn_strerror(st));
    if (rc)
        return rc;
    st = st_spectrum_compute(field, (uint32_t)size, &s);
    free(field);
    if (st != TN_OK)
        return st_fail("spectrum: %s%s", tn_strerror(st),
                       st == TN_ERR_INVALID_ARGUMENT ? " (constant field?)" : "");
    {
        uint32_t nb = (uint32_t)size / 2, r;
        double *mean = malloc(nb * sizeof *mean), *x = malloc(nb * sizeof *x),
               *y = malloc(nb * sizeof *y);
        size_t *count = malloc(nb * sizeof *count);
        char kd[64];
        if (!mean || !count || !x || !y) {
            rc = st_fail("out of memory");
            goto done;
        }
        st_radial_profile(&s, mean, count);
        st_key_describe(&ko, kd, sizeof kd);
        if (input)
            printf("# input %s, %ux%u\n", input, (unsigned)size, (unsigned)size);
        else
            printf("# %s noise %ux%u, key %s, rounds %u%s\n",
                   kind == TN_NOISE_WHITE ? "white" : "gradient", (unsigned)size, (unsigned)size,
                   kd, (unsigned)rounds, kind == TN_NOISE_WHITE ? "" : ", one octave");
        if (kind == TN_NOISE_WHITE || input) {
            st_flatness fl;
            if ((st = st_flatness_test(&s, &fl)) != TN_OK) {
                rc = st_fail("flatness: %s", tn_strerror(st));
                goto done;
            }
            printf("spectral flatness SFM %.5f (white: 0.56146), z %.2f, p %.3g\n", fl.sfm,
                   fl.z_sfm, fl.p_sfm);
            printf("radial bins: %zu, KS D %.4f, p %.3g; largest bin deviation %.2f dB\n",
                   fl.nbins, fl.d_bins, fl.p_bins, fl.max_db);
            printf("verdict: %s (threshold p >= %g on both)\n", fl.flat ? "flat" : "NOT FLAT",
                   ST_FLAT_BELOW);
        }
        if (kind == TN_NOISE_GRADIENT || input) {
            double lattice = (double)size * (input ? 1.0 / 16.0 : scale);
            printf("power below radius %.0f (the lattice frequency): %.4f; below %.0f: %.6f\n",
                   lattice, st_power_below(&s, lattice), 2.0 * lattice,
                   st_power_below(&s, 2.0 * lattice));
        }
        if (csv_path) {
            st_out o;
            const double *means[1];
            const char *names[1] = {"power_db"};
            means[0] = mean;
            if (!st_out_open(&o, csv_path)) {
                rc = st_fail("cannot create %s: %s", csv_path, st_out_why(&o));
                goto done;
            }
            st_profile_csv(o.f, nb, count, means, names, 1); /* st_out_close checks ferror */
            if (st_out_close(&o, 1) != 0) {
                rc = st_fail("writing %s: %s", csv_path, st_out_why(&o));
                goto done;
            }
        }
        if (plot_path) {
            st_series se;
            st_plot p;
            static const st_rgb blue = {0.1f, 0.3f, 0.85f};
            double ylo = 1e300, yhi = -1e300;
            for (r = 0; r < nb; r++) {
                x[r] = (double)r;
                y[r] = (r == 0 || mean[r] <= 0.0) ? NAN : 10.0 * log10(mean[r]);
                if (isfinite(y[r])) {
                    ylo = y[r] < ylo ? y[r] : ylo;
                    yhi = y[r] > yhi ? y[r] : yhi;
                }
            }
            se.x = x;
            se.y = y;
            se.n = nb;
            se.color = blue;
            se.label = NULL;
            p.title = "RADIALLY AVERAGED POWER SPECTRUM";
            p.xlabel = "RADIUS (CYCLES PER FIELD)";
            p.ylabel = "MEAN POWER / VARIANCE (DB)";
            p.xmin = 0.0;
            p.xmax = (double)nb;
            p.ymin = floor(ylo < -3.0 ? ylo : -3.0) - 1.0;
            p.ymax = ceil(yhi > 3.0 ? yhi : 3.0) + 1.0;
            p.series = &se;
            p.nseries = 1;
            p.hline = 0.0;
            if ((st = st_plot_write(&p, plot_path)) != TN_OK) {
                rc = st_fail("writing %s: %s", plot_path, tn_strerror(st));
                goto done;
            }
        }
        if (png_path) {
            tn_image img;
            float *pic = malloc((size_t)size * size * sizeof *pic);
            if (!pic) {
                rc = st_fail("out of memory");
                goto done;
            }
            st_spectrum_picture(&s, 1, db_lo, db_hi, pic);
            img.width = img.height = (uint32_t)size;
            img.channels = 1;
            img.data = pic;
            st = tn_write_image(png_path, TN_FORMAT_PNG, &img, 8);
            free(pic);
            if (st != TN_OK) {
                rc = st_fail("writing %s: %s", png_path, tn_strerror(st));
                goto done;
            }
        }
    done:
        free(mean);
        free(count);
        free(x);
        free(y);
    }
    st_spectrum_free(&s);
    if (fflush(stdout) != 0 && rc == 0)
        rc = st_fail("writing standard output: %s", strerror(errno));
    return rc;
}
