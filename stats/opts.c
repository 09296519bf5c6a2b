/* opts.c - strict parsing and messages for the statistics programs. */
#define _POSIX_C_SOURCE 200809L
#include "opts.h"

#include "../cli/cli.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char *st_prog = "tn_stats";

static void vmsg(const char *fmt, va_list ap)
{
    fprintf(stderr, "%s: ", st_prog);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

int st_usage(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmsg(fmt, ap);
    va_end(ap);
    return ST_EXIT_USAGE;
}

int st_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmsg(fmt, ap);
    va_end(ap);
    return ST_EXIT_FAIL;
}

int st_parse_u64(const char *s, int suffix, uint64_t lo, uint64_t hi, uint64_t *out)
{
    uint64_t v;
    if ((suffix ? cli_parse_size(s, &v) : cli_parse_u64(s, &v)) != 0 || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

int st_parse_u32(const char *s, uint32_t *out)
{
    return cli_parse_u32(s, out);
}

int st_out_dir(const char *path)
{
    struct stat sb;
    if (stat(path, &sb) != 0)
        return st_fail("output folder %s does not exist", path);
    if (!S_ISDIR(sb.st_mode))
        return st_fail("output folder %s is not a folder", path);
    return ST_EXIT_OK;
}

int st_list_ok(const char *list)
{
    size_t n = strlen(list);
    return n > 0 && list[0] != ',' && list[n - 1] != ',' && !strstr(list, ",,");
}

int st_key_resolve(const st_keyopt *o, tn_key *out)
{
    if (strcmp(o->spec, "fixed") == 0) {
        *out = TN_KEY_FIXED;
        return 0;
    }
    if (strcmp(o->spec, "derived") == 0) {
        *out = tn_device_key(o->device, o->seed);
        return 0;
    }
    return tn_key_parse(o->spec, out) == TN_OK ? 0 : -1;
}

int st_opt_rounds(const char *arg, uint64_t *rounds)
{
    if (st_parse_u64(arg, 0, TN_ROUNDS_MIN, TN_ROUNDS_MAX, rounds) != 0)
        return st_usage("--rounds must be %d..%d, not '%s'", TN_ROUNDS_MIN, TN_ROUNDS_MAX, arg);
    return ST_EXIT_OK;
}

int st_opt_u32(const char *name, const char *arg, uint32_t *out)
{
    if (st_parse_u32(arg, out) != 0)
        return st_usage("--%s must be 0..4294967295, not '%s'", name, arg);
    return ST_EXIT_OK;
}

int st_opt_key(const st_keyopt *o, int derive_given, tn_key *out)
{
    if (st_key_resolve(o, out) != 0)
        return st_usage("--key must be fixed, derived or 32 hex digits, not '%s'", o->spec);
    if (derive_given && strcmp(o->spec, "derived") != 0)
        return st_usage("--seed and --device need --key derived");
    return ST_EXIT_OK;
}

void st_key_describe(const st_keyopt *o, char *buf, unsigned cap)
{
    if (strcmp(o->spec, "derived") == 0)
        snprintf(buf, cap, "derived(d=%lu,s=%lu)", (unsigned long)o->device,
                 (unsigned long)o->seed);
    else
        snprintf(buf, cap, "%s", o->spec);
}

FILE *st_out_open(st_out *o, const char *path)
{
    memset(o, 0, sizeof *o);
    o->status = tn_output_open(&o->out, path);
    if (o->status != TN_OK)
        return NULL;
    o->f = open_memstream(&o->text, &o->len);
    if (!o->f) {
        tn_output_abort(o->out);
        o->out = NULL;
        o->status = TN_ERR_NOMEM;
    }
    return o->f;
}

int st_out_close(st_out *o, int keep)
{
    int bad;
    if (!o->f)
        return keep ? -1 : 0;
    bad = ferror(o->f); /* an fprintf failed: the text is incomplete */
    bad |= fclose(o->f) != 0;
    o->f = NULL;
    if (bad)
        o->status = TN_ERR_NOMEM; /* a memory stream fails only for want of memory */
    else if (keep)
        o->status = tn_output_write(o->out, o->text, o->len);
    free(o->text);
    o->text = NULL;
    if (!keep || o->status != TN_OK) {
        tn_output_abort(o->out);
        o->out = NULL;
        return keep ? -1 : 0;
    }
    o->status = tn_output_commit(o->out);
    o->out = NULL;
    return o->status == TN_OK ? 0 : -1;
}

const char *st_out_why(const st_out *o)
{
    return tn_strerror(o->status);
}
