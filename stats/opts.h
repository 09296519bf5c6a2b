/* opts.h - strict option parsing and messages shared by the statistics programs. */
#ifndef ST_OPTS_H
#define ST_OPTS_H

#include <stdint.h>
#include <stdio.h>

#include "teanoise.h"

/* Exit codes, as teagen's. */
#define ST_EXIT_OK 0
#define ST_EXIT_FAIL 1
#define ST_EXIT_USAGE 2

/* The program name used in messages (set once by main). */
extern const char *st_prog;

/* "PROG: message" on stderr; return ST_EXIT_USAGE / ST_EXIT_FAIL for `return st_usage(...)`. */
int st_usage(const char *fmt, ...);
int st_fail(const char *fmt, ...);

/* Whole-string unsigned numbers in [lo, hi], parsed by teagen's parsers (cli/cli_util.c) so
 * both tools read numbers alike: decimal or 0x hex; with `suffix`, decimal with an optional
 * K/M/G suffix (powers of 2) instead. Return 0 on success. */
int st_parse_u64(const char *s, int suffix, uint64_t lo, uint64_t hi, uint64_t *out);
int st_parse_u32(const char *s, uint32_t *out);

/* An output folder that exists and is a folder: ST_EXIT_OK, or ST_EXIT_FAIL after saying which
 * it is not. */
int st_out_dir(const char *path);

/* Whether a comma-separated option list has no empty item, which strtok would skip silently:
 * not empty, no leading, trailing or doubled comma. */
int st_list_ok(const char *list);

/* A key: "fixed", "derived" (tn_device_key(device, seed)) or 32 hex digits. */
typedef struct st_keyopt {
    const char *spec;
    uint32_t device, seed;
} st_keyopt;
#define ST_KEYOPT_INIT {"fixed", 0u, 1u}
int st_key_resolve(const st_keyopt *o, tn_key *out); /* 0, or -1 on malformed text */

/* The options the programs share, each ST_EXIT_OK or ST_EXIT_USAGE after its message:
 * --rounds (TN_ROUNDS_MIN..TN_ROUNDS_MAX), a 32-bit number such as --device and --seed (name
 * without the dashes), and the key options resolved (after the options, for --key's message);
 * derive_given says --device or --seed was given, which, as in teagen, needs --key derived
 * (they would otherwise be ignored without a word). */
int st_opt_rounds(const char *arg, uint64_t *rounds);
int st_opt_u32(const char *name, const char *arg, uint32_t *out);
int st_opt_key(const st_keyopt *o, int derive_given, tn_key *out);

/* A short description of the key for reports: "fixed", "derived(d=1,s=2)" or the hex. */
void st_key_describe(const st_keyopt *o, char *buf, unsigned cap);

/* Result files go through the library's tn_output: the target is opened first (a bad path
 * fails before any work), the programs print to st_out.f, which collects the text in memory
 * (results are tables, a few kB), and st_out_close checks every write, then hands the text to
 * the output and commits it (keep) or discards it, so a target is replaced only by a complete
 * file. st_out_open returns NULL on failure; st_out_close returns 0 on success (a discard
 * always succeeds). Either way st_out_why then says what failed. A st_out that is all zero
 * bytes, or already closed, may be closed again. */
typedef struct st_out {
    tn_output *out; /* the target, NULL when none */
    FILE *f;        /* the text so far (open_memstream), NULL when none */
    char *text;
    size_t len;
    tn_status status;
} st_out;
FILE *st_out_open(st_out *o, const char *path);
int st_out_close(st_out *o, int keep);
const char *st_out_why(const st_out *o);

#endif
