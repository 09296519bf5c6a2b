/* opt_noise.c - the options of `teagen noise` (and teagen-mpi noise). */
#include <math.h>
#include <string.h>

#include "cli_opts.h"

static int parse_kind(const char *s, tn_noise_kind *k)
{
    if (strcmp(s, "white") == 0)
        *k = TN_NOISE_WHITE;
    else if (strcmp(s, "gradient") == 0)
        *k = TN_NOISE_GRADIENT;
    else if (strcmp(s, "fbm") == 0)
        *k = TN_NOISE_FBM;
    else
        return -1;
    return 0;
}

int cli_noise_parse(int argc, char **argv, cli_noise_opts *o, const cli_extra *extra)
{
    enum { O_SIZE = 256, O_SCALE, O_OCT, O_LAC, O_GAIN, O_ROUNDS, O_KEY, O_SEED, O_DEVICE,
           O_PERIOD, O_Z, O_X0, O_Y0, O_BITS, O_THREADS, O_BACKEND, O_DEVICES, O_FORMAT,
           O_FORCE };
    static const struct option opts[] = {
        {"size", required_argument, 0, O_SIZE},       {"scale", required_argument, 0, O_SCALE},
        {"octaves", required_argument, 0, O_OCT},     {"lacunarity", required_argument, 0, O_LAC},
        {"gain", required_argument, 0, O_GAIN},       {"rounds", required_argument, 0, O_ROUNDS},
        {"key", required_argument, 0, O_KEY},         {"seed", required_argument, 0, O_SEED},
        {"device", required_argument, 0, O_DEVICE},   {"period", required_argument, 0, O_PERIOD},
        {"z", required_argument, 0, O_Z},             {"x0", required_argument, 0, O_X0},
        {"y0", required_argument, 0, O_Y0},           {"bits", required_argument, 0, O_BITS},
        {"threads", required_argument, 0, O_THREADS}, {"backend", required_argument, 0, O_BACKEND},
        {"devices", required_argument, 0, O_DEVICES}, {"output", required_argument, 0, 'o'},
        {"format", required_argument, 0, O_FORMAT},   {"force", no_argument, 0, O_FORCE},
        {"help", no_argument, 0, 'h'},                {0, 0, 0, 0}};
    tn_noise_params p;
    tn_noise_kind kind;
    tn_grid g;
    cli_keyopt ko = {0};
    tn_status st;
    uint32_t w = 512, h = 512;
    float scale = 0.0f, z = 0.0f, x0 = 0.0f, y0 = 0.0f;
    int have_scale = 0, have_z = 0, have_rounds = 0, force = 0, c, rc;
    unsigned bits = 8, threads = 0;
    const char *out = NULL, *backend = "auto", *devices = "all";
    tn_format fmt = TN_FORMAT_NONE;
    tn_noise_params_default(&p);
    optind = 1;
    while ((c = cli_getopt_x(argc, argv, "o:h", opts, extra)) != -1) {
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
            break;
        case O_LAC:
            if (cli_parse_float(optarg, &p.lacunarity) || !(p.lacunarity > 0.0f))
                return cli_usage("--lacunarity: expected a positive number, got '%s'", optarg);
            break;
        case O_GAIN:
            if (cli_parse_float(optarg, &p.gain) || !(p.gain > 0.0f))
                return cli_usage("--gain: expected a positive number, got '%s'", optarg);
            break;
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
            if (cli_parse_u32(optarg, &p.period) || p.period == 0 || p.period > 0x7fffffffu)
                return cli_usage("--period: expected 1..2147483647, got '%s'", optarg);
            break;
        case O_Z:
            if (cli_parse_float(optarg, &z))
                return cli_usage("--z: expected a number, got '%s'", optarg);
            have_z = 1;
            break;
        case O_X0:
            if (cli_parse_float(optarg, &x0))
                return cli_usage("--x0: expected a number, got '%s'", optarg);
            break;
        case O_Y0:
            if (cli_parse_float(optarg, &y0))
                return cli_usage("--y0: expected a number, got '%s'", optarg);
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
        case 'o': out = optarg; break;
        case 'h': return CLI_HELP;
        default:
            if ((rc = cli_extra_take(extra, c, optarg)) != CLI_OK)
                return rc;
        }
    }
    if (optind >= argc)
        return cli_usage("noise: say which noise: white, gradient or fbm");
    if (parse_kind(argv[optind], &kind))
        return cli_usage("noise: unknown kind '%s' (white, gradient or fbm)", argv[optind]);
    if (optind + 1 < argc)
        return cli_usage("noise: unexpected argument '%s'", argv[optind + 1]);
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
    if (p.period && (floorf(p.lacunarity) != p.lacunarity || p.lacunarity > 65536.0f))
        return cli_usage("--period needs an integer --lacunarity (at most 65536)");
    /* Hashes used directly as values need more rounds than gradients (docs/QUALITY.md). */
    if (kind == TN_NOISE_WHITE && !have_rounds)
        p.rounds = TN_ROUNDS_WHITE_DEFAULT;
    if ((st = tn_noise_params_check(&p)) != TN_OK)
        return cli_status(st, "noise parameters");
    g = tn_grid_make(w, h, have_scale ? scale : kind == TN_NOISE_WHITE ? 1.0f : 1.0f / 32.0f);
    g.x0 = x0;
    g.y0 = y0;
    if (have_z) {
        g.dims = 3;
        g.z = z;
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
    o->out = out;
    o->backend = backend;
    o->devices = devices;
    return CLI_OK;
}
