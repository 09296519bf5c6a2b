/* opt_noise.c - the options of `teagen noise` (and teagen-mpi noise). */
#include <math.h>
#include <string.h>

#include "cli_opts.h"

static int parse_kind(const char *s, tn_noise_kind *k)
{
    static const struct {
        const char *name;
        tn_noise_kind k;
    } names[] = {{"white", TN_NOISE_WHITE},       {"gradient", TN_NOISE_GRADIENT},
                 {"fbm", TN_NOISE_FBM},           {"value", TN_NOISE_VALUE},
                 {"simplex", TN_NOISE_SIMPLEX},   {"cellular", TN_NOISE_CELLULAR}};
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(s, names[i].name) == 0) {
            *k = names[i].k;
            return 0;
        }
    return -1;
}

/* A name's index in a NULL-terminated list, or -1. */
static int name_index(const char *const *names, const char *s)
{
    int i;
    for (i = 0; names[i]; i++)
        if (strcmp(names[i], s) == 0)
            return i;
    return -1;
}

static const char *const cell_returns[] = {"f1", "f2", "f2-f1", "value", NULL};
static const char *const distances[] = {"euclidean", "manhattan", "chebyshev", NULL};

static int parse_fractal(const char *s, tn_fractal *f)
{
    static const char *const names[] = {"none", "fbm", "ridged", "billow", "pingpong"};
    unsigned i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(s, names[i]) == 0) {
            *f = (tn_fractal)i;
            return 0;
        }
    return -1;
}

/* P, PxQ, PxQxR or PxQxRxS: 1..2^31-1 each; one number means every axis. Returns the count. */
static int parse_periods(const char *s, uint32_t per[4])
{
    int n = 0;
    for (;;) {
        const char *x = strchr(s, 'x');
        size_t len = x ? (size_t)(x - s) : strlen(s);
        char buf[16];
        uint32_t v;
        if (n == 4 || len == 0 || len >= sizeof buf)
            return -1;
        memcpy(buf, s, len);
        buf[len] = 0;
        if (cli_parse_u32(buf, &v) || v == 0 || v > 0x7fffffffu)
            return -1;
        per[n++] = v;
        if (!x)
            return n;
        s = x + 1;
    }
}

/* How many whole periods an image side of `pixels` at `scale` covers, or -1 if not whole. */
static int whole_periods(uint32_t pixels, float scale, uint32_t period)
{
    double cells = (double)pixels * scale, k = cells / period;
    return fabs(k - floor(k + 0.5)) < 1e-6 * (k > 1.0 ? k : 1.0) ? 1 : 0;
}

int cli_noise_parse(int argc, char **argv, cli_noise_opts *o, const cli_extra *extra)
{
    enum { O_SIZE = CLI_O_OWN, O_SCALE, O_OCT, O_LAC, O_GAIN, O_PERIOD, O_Z, O_W, O_X0, O_Y0,
           O_BITS, O_FORMAT, O_FRACTAL, O_WEIGHTED, O_PINGPONG, O_WARP, O_WARP_SCALE, O_WARP_OCT,
           O_DERIV, O_NORMALIZE, O_CELLRET, O_DIST, O_JITTER };
    static const struct option opts[] = {
        {"size", required_argument, 0, O_SIZE}, {"scale", required_argument, 0, O_SCALE},
        {"octaves", required_argument, 0, O_OCT}, {"lacunarity", required_argument, 0, O_LAC},
        {"gain", required_argument, 0, O_GAIN}, {"period", required_argument, 0, O_PERIOD},
        {"z", required_argument, 0, O_Z}, {"w", required_argument, 0, O_W},
        {"x0", required_argument, 0, O_X0}, {"y0", required_argument, 0, O_Y0},
        {"bits", required_argument, 0, O_BITS}, {"format", required_argument, 0, O_FORMAT},
        {"fractal", required_argument, 0, O_FRACTAL},
        {"weighted", required_argument, 0, O_WEIGHTED},
        {"pingpong", required_argument, 0, O_PINGPONG}, {"warp", required_argument, 0, O_WARP},
        {"warp-scale", required_argument, 0, O_WARP_SCALE},
        {"warp-octaves", required_argument, 0, O_WARP_OCT},
        {"derivative", required_argument, 0, O_DERIV}, {"normalize", no_argument, 0, O_NORMALIZE},
        {"cell-return", required_argument, 0, O_CELLRET},
        {"distance", required_argument, 0, O_DIST}, {"jitter", required_argument, 0, O_JITTER},
        {0, 0, 0, 0}};
    tn_noise_params p;
    tn_noise_kind kind;
    tn_grid g;
    cli_keyopt ko = {0};
    uint32_t w = 512, h = 512, per[4] = {0, 0, 0, 0};
    float scale = 0.0f;
    double x0 = 0.0, y0 = 0.0, z = 0.0, w4 = 0.0;
    int have_scale = 0, have_z = 0, have_w = 0, have_rounds = 0, have_oct = 0, have_fr = 0;
    int have_warp_opt = 0, nper = 0, normalize = 0, force = 0, c, rc, a, ix;
    int have_cell = 0; /* a cellular option was given */
    unsigned bits = 8, threads = 0;
    const char *out = NULL, *backend = "auto", *devices = "all";
    tn_format fmt = TN_FORMAT_NONE;
    tn_status st;
    cli_common cm = {.rounds = &p.rounds, .ko = &ko, .threads = &threads, .backend = &backend,
                     .devices = &devices, .out = &out, .force = &force};

    tn_noise_params_default(&p);
    optind = 1;
    while ((c = cli_getopt_x(argc, argv, "o:h", opts, &cm, extra)) != -1) {
        switch (c) {
        case O_SIZE:
            if (cli_parse_dims(optarg, &w, &h))
                return cli_usage("--size: expected WxH with 1..16777216 each, got '%s'", optarg);
            break;
        case O_SCALE:
            if (cli_parse_float(optarg, &scale) || !(scale > 0.0f))
                return cli_usage("--scale: expected a positive number, got '%s'", optarg);
            have_scale = 1;
            break;
        case O_OCT:
            if (cli_parse_uint(optarg, 1, 32, &p.octaves))
                return cli_usage("--octaves: expected 1..32, got '%s'", optarg);
            have_oct = 1;
            break;
        case O_LAC:
            if (cli_parse_float(optarg, &p.lacunarity) || !(p.lacunarity > 0.0f))
                return cli_usage("--lacunarity: expected a positive number, got '%s'", optarg);
            break;
        case O_GAIN:
            if (cli_parse_float(optarg, &p.gain) || !(p.gain > 0.0f))
                return cli_usage("--gain: expected a positive number, got '%s'", optarg);
            break;
        case O_FRACTAL:
            if (parse_fractal(optarg, &p.fractal))
                return cli_usage("--fractal: expected none, fbm, ridged, billow or pingpong, got "
                                 "'%s'",
                                 optarg);
            have_fr = 1;
            break;
        case O_WEIGHTED:
            if (cli_parse_float(optarg, &p.weighted) || !(p.weighted >= 0.0f) ||
                p.weighted > 1.0f)
                return cli_usage("--weighted: expected a number in [0, 1], got '%s'", optarg);
            break;
        case O_PINGPONG:
            if (cli_parse_float(optarg, &p.pingpong) || !(p.pingpong > 0.0f) ||
                p.pingpong > 1e6f)
                return cli_usage("--pingpong: expected a number in (0, 1e6], got '%s'", optarg);
            break;
        case O_WARP:
            if (cli_parse_float(optarg, &p.warp_amp) || !(fabsf(p.warp_amp) <= 1e6f))
                return cli_usage("--warp: expected a number within +-1e6, got '%s'", optarg);
            break;
        case O_WARP_SCALE:
            if (cli_parse_float(optarg, &p.warp_freq) || !(p.warp_freq > 0.0f))
                return cli_usage("--warp-scale: expected a positive number, got '%s'", optarg);
            have_warp_opt = 1;
            break;
        case O_WARP_OCT:
            if (cli_parse_uint(optarg, 1, 32, &p.warp_octaves))
                return cli_usage("--warp-octaves: expected 1..32, got '%s'", optarg);
            have_warp_opt = 1;
            break;
        case O_DERIV:
            if (strcmp(optarg, "x") == 0)
                p.derivative = 1;
            else if (strcmp(optarg, "y") == 0)
                p.derivative = 2;
            else if (strcmp(optarg, "z") == 0)
                p.derivative = 3;
            else
                return cli_usage("--derivative: expected x, y or z, got '%s'", optarg);
            break;
        case O_NORMALIZE: normalize = 1; break;
        case O_PERIOD:
            if ((nper = parse_periods(optarg, per)) < 0)
                return cli_usage("--period: expected P or PxQ[xR[xS]] with 1..2147483647 each, "
                                 "got '%s'",
                                 optarg);
            break;
        case O_Z:
            if (cli_parse_double(optarg, &z) || fabs(z) >= 2147483647.0)
                return cli_usage("--z: expected a number within +-2^31, got '%s'", optarg);
            have_z = 1;
            break;
        case O_W:
            if (cli_parse_double(optarg, &w4) || fabs(w4) >= 2147483647.0)
                return cli_usage("--w: expected a number within +-2^31, got '%s'", optarg);
            have_w = 1;
            break;
        case O_X0:
            if (cli_parse_double(optarg, &x0) || fabs(x0) >= 2147483647.0)
                return cli_usage("--x0: expected a number within +-2^31, got '%s'", optarg);
            break;
        case O_Y0:
            if (cli_parse_double(optarg, &y0) || fabs(y0) >= 2147483647.0)
                return cli_usage("--y0: expected a number within +-2^31, got '%s'", optarg);
            break;
        case O_BITS:
            if (cli_parse_uint(optarg, 8, 16, &bits) || (bits != 8 && bits != 16))
                return cli_usage("--bits: expected 8 or 16, got '%s'", optarg);
            break;
        case O_FORMAT:
            if (cli_parse_format(optarg, &fmt))
                return cli_usage("--format: expected png, exr, pgm, npy or raw, got '%s'", optarg);
            break;
        case O_CELLRET:
            if ((ix = name_index(cell_returns, optarg)) < 0)
                return cli_usage("--cell-return: expected f1, f2, f2-f1 or value, got '%s'",
                                 optarg);
            p.cell_return = (tn_cell_return)ix;
            have_cell = 1;
            break;
        case O_DIST:
            if ((ix = name_index(distances, optarg)) < 0)
                return cli_usage("--distance: expected euclidean, manhattan or chebyshev, got '%s'",
                                 optarg);
            p.distance = (tn_distance)ix;
            have_cell = 1;
            break;
        case O_JITTER:
            if (cli_parse_float(optarg, &p.jitter) || !(p.jitter >= 0.0f && p.jitter <= 1.0f))
                return cli_usage("--jitter: expected a number in [0, 1], got '%s'", optarg);
            have_cell = 1;
            break;
        default:
            if ((rc = cli_option_take(&cm, extra, c, optarg)) != CLI_OK)
                return rc;
        }
    }
    have_rounds = cm.rounds_given;
    if (optind >= argc)
        return cli_usage("noise: say which noise: white, value, gradient, simplex, cellular or "
                         "fbm");
    if (parse_kind(argv[optind], &kind))
        return cli_usage("noise: unknown kind '%s' (white, value, gradient, simplex, cellular or "
                         "fbm)",
                         argv[optind]);
    if (optind + 1 < argc)
        return cli_usage("noise: unexpected argument '%s'", argv[optind + 1]);
    if (kind == TN_NOISE_SIMPLEX && nper)
        return cli_usage("--period: simplex noise does not tile (its lattice is skewed)");
    if (kind != TN_NOISE_CELLULAR && have_cell)
        return cli_usage("--cell-return, --distance and --jitter apply to cellular noise only");
    if (kind == TN_NOISE_CELLULAR && have_w)
        return cli_usage("--w: cellular noise is 2D or 3D");
    if (!out || !*out)
        return cli_usage("noise: give the output file with -o FILE.{png,exr,pgm,npy,raw}");
    if (strcmp(out, "-") == 0 && fmt == TN_FORMAT_NONE)
        return cli_usage("noise: -o - (stdout) needs --format png|exr|pgm|npy|raw");
    if (fmt == TN_FORMAT_NONE)
        fmt = tn_format_from_path(out);
    if (fmt == TN_FORMAT_NONE)
        return cli_usage("%s: unknown extension (use .png, .exr, .pgm, .npy or .raw, or --format)",
                         out);
    if (bits == 16 && fmt != TN_FORMAT_PNG && fmt != TN_FORMAT_PGM)
        return cli_usage("--bits applies to png and pgm only");
    /* --octaves alone asks for fBm; with --fractal none it would be ignored. */
    if (have_oct && !have_fr && kind != TN_NOISE_FBM)
        p.fractal = TN_FRACTAL_FBM;
    if (have_oct && have_fr && p.fractal == TN_FRACTAL_NONE)
        return cli_usage("--octaves needs a fractal: --fractal none is one octave");
    if (have_warp_opt && p.warp_amp == 0.0f)
        return cli_usage("--warp-scale and --warp-octaves need --warp AMP");
    if (nper == 1)
        p.period = per[0];
    else
        for (a = 0; a < nper; a++)
            p.periods[a] = per[a];
    {
        int dims = have_w ? 4 : have_z ? 3 : 2;
        if (nper > dims)
            return cli_usage("--period: %d periods for %dD noise", nper, dims);
        if (nper > 1 && nper < dims)
            return cli_usage("--period: give one period or %d (one per axis), not %d", dims, nper);
        if (p.derivative == 3 && dims != 3)
            return cli_usage("--derivative z needs 3D noise (--z)");
    }
    if ((p.period || nper) && (floorf(p.lacunarity) != p.lacunarity || p.lacunarity > 65536.0f))
        return cli_usage("--period needs an integer --lacunarity (at most 65536)");
    if ((p.period || nper) && p.warp_amp != 0.0f &&
        (floorf(p.warp_freq) != p.warp_freq || p.warp_freq > 65536.0f))
        return cli_usage("--period with --warp needs an integer --warp-scale (at most 65536)");
    /* Hashes used directly as values need more rounds than gradients (docs/QUALITY.md). */
    if (kind == TN_NOISE_WHITE && !have_rounds)
        p.rounds = TN_ROUNDS_WHITE_DEFAULT;
    if ((st = tn_noise_params_check(&p)) != TN_OK)
        return cli_status(st, "noise parameters");
    g = tn_grid_make(w, h, have_scale ? scale : kind == TN_NOISE_WHITE ? 1.0f : 1.0f / 32.0f);
    g.dims = have_w ? 4 : have_z ? 3 : 2;
    if ((st = tn_grid_origin(&g, x0, y0, z, w4)) != TN_OK)
        return cli_status(st, "grid origin");
    if (kind == TN_NOISE_SIMPLEX) {
        /* A whole-cell shift is no lattice vector of the skewed simplex lattice: the origin
         * stays in float (precise to 2^-24 of its size). */
        g.x0 = (float)x0;
        g.y0 = (float)y0;
        g.z = (float)z;
        g.w = (float)w4;
        for (a = 0; a < 4; a++)
            g.cell[a] = 0;
    }
    {
        float probe[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        if (isnan(tn_noise_point(&p, kind, g.dims, probe, NULL))) {
            if (p.derivative)
                return cli_usage("--derivative: only gradient and simplex noise and their fBm "
                                 "(weighted 0, no warp, 2D or 3D) have derivatives");
            return cli_usage("noise: these options do not go together");
        }
    }
    for (a = 0; a < 2; a++) {
        uint32_t pa = p.periods[a] ? p.periods[a] : p.period;
        if (pa && !whole_periods(a ? h : w, g.dx, pa))
            cli_note_later("warning: %s * scale is not a whole number of periods (%lu): the "
                           "image does not tile",
                           a ? "height" : "width", (unsigned long)pa);
    }
    if ((uint64_t)w * h > ((uint64_t)1 << 30))
        return cli_usage("--size: at most 2^30 pixels in one image");
    memset(o, 0, sizeof *o);
    o->p = p;
    o->kind = kind;
    o->g = g;
    o->ko = ko;
    o->fmt = fmt;
    o->bits = bits;
    o->threads = threads;
    o->force = force;
    o->normalize = normalize;
    o->out = out;
    o->backend = backend;
    o->devices = devices;
    return CLI_OK;
}
