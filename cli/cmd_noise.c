/* cmd_noise.c - teagen noise: noise images of every kind. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "cli.h"

static void help(void)
{
    printf("usage: teagen noise white|value|gradient|simplex|cellular|fbm [--fractal F]\n"
           "                  [--octaves N] [--lacunarity L] [--gain G] [--weighted W]\n"
           "                  [--pingpong S] [--warp AMP [--warp-scale F] [--warp-octaves N]]\n"
           "                  [--size WxH] [--scale F] [--x0 X] [--y0 Y] [--z Z] [--w W]\n"
           "                  [--period P|PxQ|PxQxR|PxQxRxS] [--derivative x|y|z] [--normalize]\n"
           "                  [--cell-return R] [--distance D] [--jitter J]\n"
           "                  [--rounds N] [--key fixed|derived|HEX] [--seed S] [--device D]\n"
           "                  [--bits 8|16] [--threads T] [--backend B] [--devices L]\n"
           "                  [--format F] [--force] -o FILE|-\n\n"
           "Pixel (i, j) samples the noise at (x0 + i*scale, y0 + j*scale) lattice units (and z,\n"
           "w if given: 3D, 4D noise). The format follows the extension, or --format: png and pgm\n"
           "map [-1, 1] to black..white; exr, npy (float32) and raw (float32 LE) keep values.\n\n"
           "  kinds           white, value, gradient (isotropic), simplex, cellular; fbm is\n"
           "                  gradient --fractal fbm\n"
           "  --fractal F     none, fbm, ridged, billow or pingpong (default none; fbm for the\n"
           "                  kind fbm or when --octaves is given)\n"
           "  --octaves N     fractal octaves 1..32 (default 6); --lacunarity (2), --gain (0.5),\n"
           "                  --weighted 0..1 (weighted strength, 0), --pingpong S (2)\n"
           "  --warp AMP      domain warp by gradient fBm, AMP lattice units; --warp-scale F its\n"
           "                  frequency (1), --warp-octaves N (1)\n"
           "  --size WxH      image size (default 512x512, at most 16777216 a side)\n"
           "  --scale F       lattice units per pixel (default 1 for white, 1/32 otherwise)\n"
           "  --x0, --y0      the origin, any size: the integer part shifts the lattice\n"
           "  --z Z, --w W    3D noise at slice z; 4D noise at (z, w) (--w alone: z = 0)\n"
           "  --period P      tile every P lattice cells on every axis; PxQ[xR[xS]] per axis\n"
           "                  (not simplex: its lattice is skewed)\n"
           "                  (seamless when W*scale and H*scale are whole periods)\n"
           "  --derivative A  the analytic d/dA (x, y or z) of gradient or simplex noise (or fBm)\n"
           "  --cell-return R cellular: f1 (default), f2, f2-f1 or value (of the nearest cell)\n"
           "  --distance D    cellular: euclidean (default), manhattan or chebyshev\n"
           "  --jitter J      cellular: feature point spread in its cell, 0..1 (default 1)\n"
           "  --normalize     stretch the image's min..max to [-1, 1] (for viewing)\n"
           "  --rounds N      TEA rounds per lattice hash, 1..64 (default 4, the paper's visual\n"
           "                  quality; 6 for white noise, whose values need 5 to be flat;\n"
           "                  streams default to 8 because statistics need more)\n"
           "  --key K         fixed (default), derived, or 32 hex digits; --seed, --device\n"
           "  --bits B        PNG/PGM grey depth, 8 (default) or 16\n"
           "  --backend B     cpu, opencl or auto (default auto); --devices as for raw\n"
           "  --format F      png, exr, pgm, npy or raw, whatever the extension; needed for -o -\n"
           "  -o FILE|-       the image: written whole, then renamed (links followed); devices,\n"
           "                  FIFOs and /dev/stdout written in place; - is stdout\n"
           "  --force         write to stdout even when it is a terminal\n");
}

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

/* Stretch min..max linearly onto [-1, 1] (a constant image becomes 0). */
static void cli_normalize(float *v, size_t n)
{
    float lo = v[0], hi = v[0];
    size_t i;
    for (i = 1; i < n; i++) {
        lo = v[i] < lo ? v[i] : lo;
        hi = v[i] > hi ? v[i] : hi;
    }
    for (i = 0; i < n; i++)
        v[i] = hi > lo ? (float)(((double)v[i] - lo) / ((double)hi - lo) * 2.0 - 1.0) : 0.0f;
}

int cli_parse_format(const char *s, tn_format *f)
{
    static const struct {
        const char *name;
        tn_format f;
    } names[] = {{"png", TN_FORMAT_PNG}, {"exr", TN_FORMAT_EXR}, {"pgm", TN_FORMAT_PGM},
                 {"npy", TN_FORMAT_NPY}, {"raw", TN_FORMAT_RAW}};
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(s, names[i].name) == 0) {
            *f = names[i].f;
            return 0;
        }
    return -1;
}

/* How many whole periods an image side of `pixels` at `scale` covers, or -1 if not whole. */
static int whole_periods(uint32_t pixels, float scale, uint32_t period)
{
    double cells = (double)pixels * scale, k = cells / period;
    return fabs(k - floor(k + 0.5)) < 1e-6 * (k > 1.0 ? k : 1.0) ? 1 : 0;
}

int cmd_noise(int argc, char **argv)
{
    enum { O_SIZE = 256, O_SCALE, O_OCT, O_LAC, O_GAIN, O_ROUNDS, O_KEY, O_SEED, O_DEVICE,
           O_PERIOD, O_Z, O_W, O_X0, O_Y0, O_BITS, O_THREADS, O_BACKEND, O_DEVICES, O_FORMAT,
           O_FORCE, O_FRACTAL, O_WEIGHTED, O_PINGPONG, O_WARP, O_WARP_SCALE, O_WARP_OCT,
           O_DERIV, O_NORMALIZE, O_CELLRET, O_DIST, O_JITTER };
    static const struct option opts[] = {
        {"size", required_argument, 0, O_SIZE},       {"scale", required_argument, 0, O_SCALE},
        {"octaves", required_argument, 0, O_OCT},     {"lacunarity", required_argument, 0, O_LAC},
        {"gain", required_argument, 0, O_GAIN},       {"rounds", required_argument, 0, O_ROUNDS},
        {"key", required_argument, 0, O_KEY},         {"seed", required_argument, 0, O_SEED},
        {"device", required_argument, 0, O_DEVICE},   {"period", required_argument, 0, O_PERIOD},
        {"z", required_argument, 0, O_Z},             {"w", required_argument, 0, O_W},
        {"x0", required_argument, 0, O_X0},           {"y0", required_argument, 0, O_Y0},
        {"bits", required_argument, 0, O_BITS},       {"threads", required_argument, 0, O_THREADS},
        {"backend", required_argument, 0, O_BACKEND}, {"devices", required_argument, 0, O_DEVICES},
        {"output", required_argument, 0, 'o'},        {"format", required_argument, 0, O_FORMAT},
        {"force", no_argument, 0, O_FORCE},           {"fractal", required_argument, 0, O_FRACTAL},
        {"weighted", required_argument, 0, O_WEIGHTED},
        {"pingpong", required_argument, 0, O_PINGPONG},
        {"warp", required_argument, 0, O_WARP},
        {"warp-scale", required_argument, 0, O_WARP_SCALE},
        {"warp-octaves", required_argument, 0, O_WARP_OCT},
        {"derivative", required_argument, 0, O_DERIV},
        {"normalize", no_argument, 0, O_NORMALIZE},   {"help", no_argument, 0, 'h'},
        {"cell-return", required_argument, 0, O_CELLRET},
        {"distance", required_argument, 0, O_DIST},   {"jitter", required_argument, 0, O_JITTER},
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
    cli_gen *gen = NULL;
    tn_output *o = NULL;
    cli_progress prog;
    tn_progress pr;
    float *data;
    size_t n, i;
    tn_status st;
    tn_image img;

    tn_noise_params_default(&p);
    optind = 1;
    while ((c = cli_getopt(argc, argv, "o:h", opts)) != -1) {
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
        case O_ROUNDS:
            if (cli_parse_rounds(optarg, &p.rounds) != CLI_OK)
                return CLI_USAGE;
            have_rounds = 1;
            break;
        case O_KEY: ko.key = optarg; break;
        case O_SEED:
            if (cli_keyopt_seed(&ko, optarg) != CLI_OK)
                return CLI_USAGE;
            break;
        case O_DEVICE:
            if (cli_keyopt_device(&ko, optarg) != CLI_OK)
                return CLI_USAGE;
            break;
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
        case O_THREADS:
            if (cli_parse_uint(optarg, 1, 256, &threads))
                return cli_usage("--threads: expected 1..256, got '%s'", optarg);
            break;
        case O_BACKEND: backend = optarg; break;
        case O_DEVICES: devices = optarg; break;
        case O_FORMAT:
            if (cli_parse_format(optarg, &fmt))
                return cli_usage("--format: expected png, exr, pgm, npy or raw, got '%s'", optarg);
            break;
        case O_FORCE: force = 1; break;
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
                return cli_usage("--jitter: expected a number in 0..1, got '%s'", optarg);
            have_cell = 1;
            break;
        case 'o': out = optarg; break;
        case 'h': help(); return CLI_OK;
        default: return CLI_USAGE;
        }
    }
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
    /* --octaves alone asks for fBm. */
    if (have_oct && !have_fr && kind != TN_NOISE_FBM)
        p.fractal = TN_FRACTAL_FBM;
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
    if (strcmp(out, "-") == 0 && (rc = cli_refuse_terminal(force)) != CLI_OK)
        return rc;
    if ((rc = cli_resolve_key(&ko, &p.key)) != CLI_OK)
        return rc;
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
            fprintf(stderr, "teagen: warning: %s * scale is not a whole number of periods (%lu): "
                            "the image does not tile\n",
                    a ? "height" : "width", (unsigned long)pa);
    }
    n = (size_t)w * h;
    if ((uint64_t)w * h > ((uint64_t)1 << 30))
        return cli_usage("--size: at most 2^30 pixels in one image");
    data = malloc(n * sizeof *data);
    if (!data)
        return cli_fail("out of memory for a %lux%lu image", (unsigned long)w, (unsigned long)h);
    /* The target first, so that a wrong path fails before the devices and the work. */
    if ((st = cli_output_open(&o, out)) != TN_OK) {
        free(data);
        return cli_output_fail(out, st);
    }
    if ((rc = cli_gen_open(&gen, backend, devices, threads)) != CLI_OK) {
        cli_output_abort(o);
        free(data);
        return rc;
    }
    cli_announce();
    cli_progress_begin(&prog, "noise: computing");
    pr = cli_progress_fn(&prog);
    st = cli_gen_noise(gen, &p, kind, &g, data, &pr);
    cli_gen_close(gen);
    if (st != TN_OK) {
        cli_progress_end(&prog);
        cli_output_abort(o);
        free(data);
        return cli_status(st, "generating noise");
    }
    if (normalize)
        cli_normalize(data, n);
    if (fmt == TN_FORMAT_PNG || fmt == TN_FORMAT_PGM)
        for (i = 0; i < n; i++)
            data[i] = data[i] * 0.5f + 0.5f;
    img.width = w;
    img.height = h;
    img.channels = 1;
    img.data = data;
    cli_progress_label(&prog, "noise: writing");
    st = tn_output_write_image(o, fmt, &img, bits, &pr);
    cli_progress_end(&prog);
    free(data);
    if (st == TN_OK)
        st = cli_output_commit(o);
    else
        cli_output_abort(o);
    if (st == TN_ERR_NO_READER) /* the pipe's or FIFO's reader stopped: a quiet end, as raw */
        return CLI_OK;
    if (st != TN_OK)
        return cli_output_fail(out, st);
    return CLI_OK;
}
