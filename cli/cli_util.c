/* cli_util.c - messages with fixed exit codes, teagen's option errors, strict number parsing,
 * key options. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/random.h>
#endif

#include "cli.h"

const char *cli_command;
const char *cli_program = "teagen";
cli_msg_fn cli_msg_hook;

/* A longer message keeps its first and last MSG_PART bytes around "...": its end says why,
 * after a file name that may be thousands of characters long. */
#define MSG_PART 1000

/* The whole line is formatted first and written at once: stderr is unbuffered, and a line in
 * pieces could interleave with another process's. Control characters (from arguments and file
 * names quoted in it) are escaped, so that a message stays one line and cannot drive the
 * terminal. */
static void vmsg(int kind, int hint, const char *fmt, va_list ap)
{
    char line[2 * MSG_PART + 128], out[4 * sizeof line + 16], *full = NULL;
    const char *text = line;
    size_t n, i, o = 0, head, tail;
    va_list aq;
    int k;
    va_copy(aq, ap);
    k = vsnprintf(line, sizeof line, fmt, ap);
    n = k < 0 ? 0 : (size_t)k;
    if (n >= sizeof line) {
        if ((full = malloc(n + 1)) != NULL && vsnprintf(full, n + 1, fmt, aq) == k)
            text = full;
        else
            n = sizeof line - 1; /* no memory: the end is lost */
    }
    va_end(aq);
    if (n > 2 * MSG_PART + 3) {
        /* cut between UTF-8 characters, not inside one */
        head = MSG_PART;
        tail = n - MSG_PART;
        while (head > 0 && ((unsigned char)text[head] & 0xC0) == 0x80)
            head--;
        while (tail < n && ((unsigned char)text[tail] & 0xC0) == 0x80)
            tail++;
        memmove(line, text, head);
        memcpy(line + head, "...", 3);
        memmove(line + head + 3, text + tail, n - tail);
        n = head + 3 + (n - tail);
        line[n] = '\0';
    }
    free(full);
    if (hint)
        snprintf(line + n, sizeof line - n, "; see '%s%s%s --help'", cli_program,
                 cli_command ? " " : "", cli_command ? cli_command : "");
    for (i = 0; line[i]; i++) {
        unsigned char c = (unsigned char)line[i];
        char e = c == '\t' ? 't' : c == '\n' ? 'n' : c == '\r' ? 'r' : c == '\v' ? 'v'
               : c == '\f' ? 'f' : 0;
        if (c >= 0x20 && c != 0x7f) {
            out[o++] = (char)c;
        } else if (e) {
            out[o++] = '\\';
            out[o++] = e;
        } else {
            o += (size_t)sprintf(out + o, "\\x%02x", c);
        }
    }
    out[o] = '\0';
    if (cli_msg_hook)
        cli_msg_hook(kind, out);
    else
        fprintf(stderr, "%s: %s\n", cli_program, out);
}

/* The body of a message function: its arguments through vmsg as a message of kind. */
#define CLI_VMSG(kind, hint)                                                                    \
    do {                                                                                        \
        va_list ap;                                                                             \
        va_start(ap, fmt);                                                                      \
        vmsg(kind, hint, fmt, ap);                                                              \
        va_end(ap);                                                                             \
    } while (0)

int cli_usage(const char *fmt, ...)
{
    CLI_VMSG(CLI_MSG_USAGE, 1);
    return CLI_USAGE;
}

int cli_fail(const char *fmt, ...)
{
    CLI_VMSG(CLI_MSG_FAIL, 0);
    return CLI_FAIL;
}

void cli_note(const char *fmt, ...)
{
    CLI_VMSG(CLI_MSG_NOTE, 0);
}

int cli_status(tn_status st, const char *what)
{
    int usage = st == TN_ERR_INVALID_ARGUMENT || st == TN_ERR_ROUNDS || st == TN_ERR_OVERFLOW ||
                st == TN_ERR_FORMAT;
    if (usage)
        return cli_usage("%s: %s", what, tn_strerror(st));
    return cli_fail("%s: %s", what, tn_strerror(st));
}

/* The long option that arg ("--name" or "--name=value") names as getopt_long reads it: the
 * option of that exact name, else the one that name abbreviates. NULL for none; *others then
 * counts the options it would abbreviate besides the first (an ambiguous abbreviation). */
static const struct option *long_named(const char *arg, const struct option *longopts,
                                       int *others)
{
    const struct option *lo, *first = NULL;
    size_t n;
    *others = 0;
    if (strncmp(arg, "--", 2) != 0)
        return NULL;
    arg += 2;
    n = strcspn(arg, "=");
    if (n == 0) /* "--=VALUE" names no option */
        return NULL;
    for (lo = longopts; lo->name; lo++) {
        if (strncmp(lo->name, arg, n) != 0)
            continue;
        if (strlen(lo->name) == n)
            return lo;
        if (first)
            ++*others;
        else
            first = lo;
    }
    return *others ? NULL : first;
}

int cli_getopt(int argc, char **argv, const char *shortopts, const struct option *longopts)
{
    char spec[64], name[3] = {'-', 0, 0}, names[256];
    const char *arg, *who = cli_command ? cli_command : cli_program;
    const struct option *lo;
    int c, others;
    size_t n;
    /* A leading ':' makes getopt tell a missing value (':') from an unknown option ('?'). */
    snprintf(spec, sizeof spec, ":%s", shortopts);
    opterr = 0;
    c = getopt_long(argc, argv, spec, longopts, NULL);
    if (c != '?' && c != ':')
        return c;
    arg = optind >= 1 && optind <= argc ? argv[optind - 1] : "";
    /* A short option's letter is in optopt (its argv element may be a bundle like -xo). */
    if (strncmp(arg, "--", 2) != 0 && optopt > 0 && optopt < 128 && isalnum(optopt)) {
        name[1] = (char)optopt;
        arg = name;
    }
    lo = long_named(arg, longopts, &others);
    n = strcspn(arg, "=");
    if (c == ':') {
        cli_usage("%s: option '%.*s' needs a value", who, (int)n, arg);
    } else if (lo && lo->has_arg == no_argument && strchr(arg, '=')) {
        cli_usage("%s: option '--%s' takes no value", who, lo->name);
    } else if (others) {
        names[0] = '\0';
        for (lo = longopts; lo->name; lo++)
            if (strncmp(lo->name, arg + 2, n - 2) == 0)
                snprintf(names + strlen(names), sizeof names - strlen(names), "%s--%s",
                         names[0] ? ", " : "", lo->name);
        cli_usage("%s: option '%.*s' is ambiguous (%s)", who, (int)n, arg, names);
    } else {
        cli_usage("%s: unknown option '%s'", who, arg);
    }
    return '?';
}

/* Digits of base 10 or 16 only: strtoull would also take white space, a sign and, in base 16,
 * a second "0x". */
static int parse_digits(const char *s, unsigned base, uint64_t *out)
{
    uint64_t v = 0;
    if (!*s)
        return -1;
    for (; *s; s++) {
        unsigned d;
        if (*s >= '0' && *s <= '9')
            d = (unsigned)(*s - '0');
        else if (base == 16 && *s >= 'a' && *s <= 'f')
            d = (unsigned)(*s - 'a' + 10);
        else if (base == 16 && *s >= 'A' && *s <= 'F')
            d = (unsigned)(*s - 'A' + 10);
        else
            return -1;
        if (v > (UINT64_MAX - d) / base)
            return -1;
        v = v * base + d;
    }
    *out = v;
    return 0;
}

int cli_parse_u64(const char *s, uint64_t *out)
{
    /* Decimal, or hex after 0x; never octal (010 is ten). */
    if (!s)
        return -1;
    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X'))
        return parse_digits(s + 2, 16, out);
    return parse_digits(s, 10, out);
}

int cli_parse_u32(const char *s, uint32_t *out)
{
    uint64_t v;
    if (cli_parse_u64(s, &v) || v > UINT32_MAX)
        return -1;
    *out = (uint32_t)v;
    return 0;
}

int cli_parse_uint(const char *s, unsigned lo, unsigned hi, unsigned *out)
{
    uint64_t v;
    if (cli_parse_u64(s, &v) || v < lo || v > hi)
        return -1;
    *out = (unsigned)v;
    return 0;
}

int cli_parse_size(const char *s, uint64_t *out)
{
    char digits[32];
    size_t n;
    uint64_t v;
    unsigned shift = 0;
    const char *end;
    if (!s)
        return -1;
    n = strspn(s, "0123456789");
    if (n == 0 || n >= sizeof digits)
        return -1;
    memcpy(digits, s, n);
    digits[n] = '\0';
    if (parse_digits(digits, 10, &v))
        return -1;
    end = s + n;
    if (*end) {
        switch (*end) {
        case 'k': case 'K': shift = 10; break;
        case 'm': case 'M': shift = 20; break;
        case 'g': case 'G': shift = 30; break;
        case 't': case 'T': shift = 40; break;
        default: return -1;
        }
        end++;
        /* K, KB or KiB (all powers of two) */
        if (strcmp(end, "") != 0 && strcmp(end, "B") != 0 && strcmp(end, "iB") != 0)
            return -1;
    }
    if (shift && v > (UINT64_MAX >> shift))
        return -1;
    *out = v << shift;
    return 0;
}

int cli_parse_double(const char *s, double *out)
{
    char *end;
    double v;
    /* strtod skips any leading white space (tab, newline, vertical tab, ...): refuse it all. */
    if (!s || !*s || isspace((unsigned char)*s))
        return -1;
    errno = 0;
    v = strtod(s, &end);
    /* ERANGE also comes with an underflow (1e-400, or 1e-320 as a subnormal), whose result is
     * still the nearest double: a number like any other; an overflow is not finite. */
    if ((errno && !(errno == ERANGE && fabs(v) <= DBL_MIN)) || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

int cli_parse_float(const char *s, float *out)
{
    double v;
    if (cli_parse_double(s, &v) || fabs(v) > 3.0e38)
        return -1;
    *out = (float)v;
    return 0;
}

int cli_parse_dims(const char *s, uint32_t *w, uint32_t *h)
{
    const char *x = strchr(s, 'x');
    char buf[32];
    uint64_t a, b;
    if (!x || (size_t)(x - s) >= sizeof buf)
        return -1;
    memcpy(buf, s, (size_t)(x - s));
    buf[x - s] = '\0';
    /* Decimal only: after the 'x' a hex prefix would read "8x0x10" as 8x16. */
    if (parse_digits(buf, 10, &a) || parse_digits(x + 1, 10, &b))
        return -1;
    if (a == 0 || b == 0 || a > TN_GRID_SIDE_MAX || b > TN_GRID_SIDE_MAX)
        return -1;
    *w = (uint32_t)a;
    *h = (uint32_t)b;
    return 0;
}

int cli_parse_vec3(const char *s, float v[3])
{
    char buf[128];
    char *p, *q;
    int i;
    if (strlen(s) >= sizeof buf)
        return -1;
    strcpy(buf, s);
    p = buf;
    for (i = 0; i < 3; i++) {
        q = strchr(p, ',');
        if ((i < 2) != (q != NULL))
            return -1;
        if (q)
            *q = '\0';
        if (cli_parse_float(p, &v[i]))
            return -1;
        p = q ? q + 1 : p;
    }
    return 0;
}

/* A seed taken from the OS, to be announced once the command is sure to run (so that an error
 * later in the set-up stays a single line). */
static int pending_note;
static uint32_t pending_seed;

/* Notes kept for cli_announce (a few lines of our own text). */
#define LATER_MAX 4
static char later[LATER_MAX][256];
static int nlater;

void cli_note_later(const char *fmt, ...)
{
    va_list ap;
    if (nlater == LATER_MAX)
        return;
    va_start(ap, fmt);
    vsnprintf(later[nlater++], sizeof later[0], fmt, ap);
    va_end(ap);
}

void cli_announce(void)
{
    int i;
    if (pending_note)
        cli_note("derived key: seed %lu (from the OS; repeat with --seed %lu)",
                 (unsigned long)pending_seed, (unsigned long)pending_seed);
    pending_note = 0;
    for (i = 0; i < nlater; i++)
        cli_note("%s", later[i]);
    nlater = 0;
}

int cli_os_seed(uint32_t *seed)
{
    unsigned char b[4];
    size_t got = 0;
    int fd;
#if defined(__linux__)
    while (got < sizeof b) {
        ssize_t n = getrandom(b + got, sizeof b - got, 0);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            break; /* ENOSYS on old kernels: try the device */
        }
        got += (size_t)n;
    }
#endif
    if (got < sizeof b) {
        got = 0;
        fd = open("/dev/urandom", O_RDONLY | O_CLOEXEC);
        while (fd >= 0 && got < sizeof b) {
            ssize_t n = read(fd, b + got, sizeof b - got);
            if (n < 0 && errno == EINTR)
                continue;
            if (n <= 0)
                break;
            got += (size_t)n;
        }
        if (fd >= 0)
            close(fd); /* read-only: nothing to lose */
    }
    if (got < sizeof b)
        return cli_fail("cannot get a random seed from the OS (getrandom, /dev/urandom); give "
                        "--seed");
    *seed = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
    return CLI_OK;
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

int cli_parse_rounds(const char *arg, unsigned *out)
{
    if (cli_parse_uint(arg, TN_ROUNDS_MIN, TN_ROUNDS_MAX, out))
        return cli_usage("--rounds: expected %d..%d, got '%s'", TN_ROUNDS_MIN, TN_ROUNDS_MAX, arg);
    return CLI_OK;
}

int cli_keyopt_seed(cli_keyopt *o, const char *arg)
{
    if (cli_parse_u32(arg, &o->seed))
        return cli_usage("--seed: expected an integer 0..4294967295, got '%s'", arg);
    o->have_seed = 1;
    return CLI_OK;
}

int cli_keyopt_device(cli_keyopt *o, const char *arg)
{
    if (cli_parse_u32(arg, &o->device))
        return cli_usage("--device: expected an integer 0..4294967295, got '%s'", arg);
    o->have_device = 1;
    return CLI_OK;
}

/* What --key means once defaults apply. */
static const char *key_kind(const cli_keyopt *o)
{
    return o->key ? o->key : (o->have_seed || o->have_device) ? "derived" : "fixed";
}

int cli_key_derives(const cli_keyopt *o)
{
    return strcmp(key_kind(o), "derived") == 0;
}

int cli_resolve_key(const cli_keyopt *o, tn_key *out)
{
    const char *k = key_kind(o);
    if (strcmp(k, "derived") != 0 && (o->have_seed || o->have_device))
        return cli_usage("--seed and --device need --key derived");
    if (strcmp(k, "fixed") == 0) {
        *out = TN_KEY_FIXED;
        return CLI_OK;
    }
    if (strcmp(k, "derived") == 0) {
        uint32_t seed = o->seed;
        int rc;
        if (!o->have_seed) {
            if ((rc = cli_os_seed(&seed)) != CLI_OK)
                return rc;
            pending_note = 1;
            pending_seed = seed;
        }
        *out = tn_device_key(o->device, seed);
        return CLI_OK;
    }
    if (tn_key_parse(k, out) != TN_OK)
        return cli_usage("--key: expected fixed, derived or 32 hex digits, got '%s'", k);
    return CLI_OK;
}
