/* opt_sample.c - the options of `teagen sample` (and teagen-mpi sample). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli_opts.h"

/* A decimal int64, the whole text. */
static int parse_i64(const char *s, int64_t *out)
{
    char *end;
    long long v;
    if (!s || !*s || (*s != '-' && (*s < '0' || *s > '9')))
        return -1;
    errno = 0;
    v = strtoll(s, &end, 10);
    if (errno || *end)
        return -1;
    *out = (int64_t)v;
    return 0;
}

static int parse_kind(const char *s, tn_dist_kind *k)
{
    static const char *const names[] = {"uniform", "normal", "exponential", "integer"};
    unsigned i;
    for (i = 0; i < 4; i++)
        if (strcmp(s, names[i]) == 0) {
            *k = (tn_dist_kind)i;
            return 0;
        }
    return -1;
}

static int parse_type(const char *s, tn_dist_type *t)
{
    static const char *const names[] = {"f32", "f64", "i32", "i64"};
    unsigned i;
    for (i = 0; i < 4; i++)
        if (strcmp(s, names[i]) == 0) {
            *t = (tn_dist_type)i;
            return 0;
        }
    return -1;
}

/* The value as the type rounds it (f32 parameters are floats in the library). */
static double as_type(double v, tn_dist_type t)
{
    return t == TN_TYPE_F32 && fabs(v) <= 3.4028234663852886e38 ? (double)(float)v : v;
}

/* Which options were given, to refuse those the distribution does not take. */
enum { HAVE_MEAN = 1, HAVE_SD = 2, HAVE_LAMBDA = 4, HAVE_LOW = 8, HAVE_HIGH = 16 };

static int check_params(tn_dist *d, unsigned have, const char *low_s, const char *high_s)
{
    static const struct {
        unsigned bit;
        const char *name;
        unsigned kinds; /* bit per tn_dist_kind that takes it */
    } opt[] = {{HAVE_MEAN, "--mean", 1u << TN_DIST_NORMAL},
               {HAVE_SD, "--sd", 1u << TN_DIST_NORMAL},
               {HAVE_LAMBDA, "--lambda", 1u << TN_DIST_EXPONENTIAL},
               {HAVE_LOW, "--low", (1u << TN_DIST_UNIFORM) | (1u << TN_DIST_INTEGER)},
               {HAVE_HIGH, "--high", (1u << TN_DIST_UNIFORM) | (1u << TN_DIST_INTEGER)}};
    static const char *const kind_name[] = {"uniform", "normal", "exponential", "integer"};
    size_t i;
    for (i = 0; i < sizeof opt / sizeof opt[0]; i++)
        if ((have & opt[i].bit) && !(opt[i].kinds & (1u << d->kind)))
            return cli_usage("%s does not apply to %s", opt[i].name, kind_name[d->kind]);
    switch (d->kind) {
    case TN_DIST_NORMAL:
        if (!(as_type(d->p1, d->type) > 0.0) || !isfinite(as_type(d->p1, d->type)))
            return cli_usage("--sd: expected a positive number that fits the type");
        break;
    case TN_DIST_EXPONENTIAL:
        if (!(as_type(d->p0, d->type) > 0.0))
            return cli_usage("--lambda: expected a positive number that fits the type");
        break;
    case TN_DIST_UNIFORM:
        if (!(as_type(d->p0, d->type) < as_type(d->p1, d->type)))
            return cli_usage("--low must be below --high (as %s values)",
                             d->type == TN_TYPE_F32 ? "f32" : "f64");
        break;
    case TN_DIST_INTEGER:
        if (!(have & HAVE_HIGH))
            return cli_usage("integer: give --high (values --low <= v < --high)");
        if (parse_i64(low_s ? low_s : "0", &d->low) || parse_i64(high_s, &d->high))
            return cli_usage("--low, --high: expected integers, got '%s' and '%s'",
                             low_s ? low_s : "0", high_s);
        if (!(d->low < d->high))
            return cli_usage("--low must be below --high");
        if (d->type == TN_TYPE_I32 && (d->low < INT32_MIN || d->high > INT32_MAX))
            return cli_usage("--low, --high: outside the range of --type i32");
        break;
    }
    if (tn_dist_check(d) != TN_OK)
        return cli_usage("sample: parameters out of range for the type");
    return CLI_OK;
}

int cli_sample_parse(int argc, char **argv, cli_sample_opts *o, const cli_extra *extra)
{
    enum { O_COUNT = CLI_O_OWN, O_TYPE, O_MEAN, O_SD, O_LAMBDA, O_LOW, O_HIGH, O_OFFSET,
           O_FORMAT };
    static const struct option opts[] = {
        {"count", required_argument, 0, O_COUNT}, {"type", required_argument, 0, O_TYPE},
        {"mean", required_argument, 0, O_MEAN}, {"sd", required_argument, 0, O_SD},
        {"lambda", required_argument, 0, O_LAMBDA}, {"low", required_argument, 0, O_LOW},
        {"high", required_argument, 0, O_HIGH}, {"offset", required_argument, 0, O_OFFSET},
        {"format", required_argument, 0, O_FORMAT}, {0, 0, 0, 0}};
    cli_keyopt ko = {0};
    tn_stream s;
    tn_dist d;
    uint64_t count = 0, offset = 0;
    unsigned threads = 0, have = 0;
    int have_count = 0, have_type = 0, force = 0, c, rc;
    const char *out = NULL, *backend = "auto", *devices = "all", *type_s = NULL;
    const char *low_s = NULL, *high_s = NULL;
    tn_format fmt = TN_FORMAT_NONE, ext_fmt; /* --format's, the extension's */
    double mean = 0.0, sd = 1.0, lambda = 1.0, low = 0.0, high = 1.0;
    cli_out_kind ok;
    cli_common cm = {.rounds = &s.rounds, .ko = &ko, .counter = &s.counter, .threads = &threads,
                     .backend = &backend, .devices = &devices, .out = &out, .force = &force};

    s.rounds = TN_ROUNDS_STREAM_DEFAULT;
    s.counter = 0;
    memset(&d, 0, sizeof d);
    optind = 1;
    while ((c = cli_getopt_x(argc, argv, "o:h", opts, &cm, extra)) != -1) {
        switch (c) {
        case O_COUNT:
            if (cli_parse_size(optarg, &count) || count == 0)
                return cli_usage("--count: expected a positive count like 1000 or 1M, got '%s'",
                                 optarg);
            have_count = 1;
            break;
        case O_TYPE: type_s = optarg; have_type = 1; break;
        case O_MEAN:
            if (cli_parse_double(optarg, &mean))
                return cli_usage("--mean: expected a finite number, got '%s'", optarg);
            have |= HAVE_MEAN;
            break;
        case O_SD:
            if (cli_parse_double(optarg, &sd) || !(sd > 0.0))
                return cli_usage("--sd: expected a positive number, got '%s'", optarg);
            have |= HAVE_SD;
            break;
        case O_LAMBDA:
            if (cli_parse_double(optarg, &lambda) || !(lambda > 0.0))
                return cli_usage("--lambda: expected a positive number, got '%s'", optarg);
            have |= HAVE_LAMBDA;
            break;
        case O_FORMAT:
            if (cli_parse_format(optarg, &fmt) || (fmt != TN_FORMAT_NPY && fmt != TN_FORMAT_RAW))
                return cli_usage("--format: expected npy or raw, got '%s'", optarg);
            break;
        case O_LOW: low_s = optarg; have |= HAVE_LOW; break;
        case O_HIGH: high_s = optarg; have |= HAVE_HIGH; break;
        case O_OFFSET:
            if (cli_parse_u64(optarg, &offset))
                return cli_usage("--offset: expected an integer 0..2^64-1, got '%s'", optarg);
            break;
        default:
            if ((rc = cli_option_take(&cm, extra, c, optarg)) != CLI_OK)
                return rc;
        }
    }
    if (optind >= argc)
        return cli_usage("sample: say which distribution: normal, exponential, uniform or integer");
    if (parse_kind(argv[optind], &d.kind))
        return cli_usage("sample: unknown distribution '%s' (normal, exponential, uniform or "
                         "integer)",
                         argv[optind]);
    if (optind + 1 < argc)
        return cli_usage("sample: unexpected argument '%s'", argv[optind + 1]);
    d.type = d.kind == TN_DIST_INTEGER ? TN_TYPE_I64 : TN_TYPE_F64;
    if (have_type &&
        (parse_type(type_s, &d.type) ||
         (d.kind == TN_DIST_INTEGER) != (d.type == TN_TYPE_I32 || d.type == TN_TYPE_I64)))
        return cli_usage("--type: expected %s, got '%s'",
                         d.kind == TN_DIST_INTEGER ? "i32 or i64" : "f32 or f64", type_s);
    if (d.kind != TN_DIST_INTEGER) {
        if ((low_s && cli_parse_double(low_s, &low)) || (high_s && cli_parse_double(high_s, &high)))
            return cli_usage("--low, --high: expected finite numbers");
        d.p0 = d.kind == TN_DIST_NORMAL ? mean : d.kind == TN_DIST_EXPONENTIAL ? lambda : low;
        d.p1 = d.kind == TN_DIST_NORMAL ? sd : high;
    }
    if ((rc = check_params(&d, have, low_s, high_s)) != CLI_OK)
        return rc;
    if (!have_count)
        return cli_usage("sample: give the number of values with --count N");
    if (offset > UINT64_MAX - (count - 1))
        return cli_usage("--offset + --count: beyond the stream's end (2^64 values)");
    if (count > (UINT64_MAX - 128) / tn_dist_type_size(d.type))
        return cli_usage("--count: too many values for one file");
    if (!out || !*out)
        return cli_usage("sample: give the output with -o FILE.npy, FILE.raw or - (stdout)");
    /* the extension as noise and render read it (tn_format_from_path: x.NPY is .npy) */
    ext_fmt = tn_format_from_path(out);
    if (fmt != TN_FORMAT_NONE)
        ok = fmt == TN_FORMAT_NPY ? CLI_OUT_NPY : CLI_OUT_RAW;
    else if (strcmp(out, "-") == 0)
        ok = CLI_OUT_RAW;
    else if (ext_fmt == TN_FORMAT_NPY)
        ok = CLI_OUT_NPY;
    else if (ext_fmt == TN_FORMAT_RAW)
        ok = CLI_OUT_RAW;
    else
        return cli_usage("%s: unknown extension (use .npy, .raw, - for standard output, or "
                         "--format)",
                         out);
    memset(o, 0, sizeof *o);
    o->s = s;
    o->d = d;
    o->ko = ko;
    o->count = count;
    o->offset = offset;
    o->threads = threads;
    o->force = force;
    o->kind = ok;
    o->to_stdout = strcmp(out, "-") == 0;
    o->out = out;
    o->backend = backend;
    o->devices = devices;
    return CLI_OK;
}
