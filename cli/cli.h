/* cli.h - what teagen's subcommands share: messages with fixed exit codes, number parsing and
 * the common options. The CLI is thin: parsing and I/O over the public API only. */
#ifndef TN_CLI_H
#define TN_CLI_H

#include <stdint.h>
#include <stdio.h>

#include "teanoise.h"

/* Exit codes. */
#define CLI_OK 0
#define CLI_FAIL 1  /* runtime failure */
#define CLI_USAGE 2 /* usage error */

/* "teagen: MESSAGE" on stderr; each returns its exit code, for `return cli_usage(...)`. */
int cli_usage(const char *fmt, ...);
int cli_fail(const char *fmt, ...);
/* "teagen: WHAT: tn_strerror(st)", returning 2 for argument errors, else 1. */
int cli_status(tn_status st, const char *what);
/* An informational line on stderr ("teagen: ..."). */
void cli_note(const char *fmt, ...);

/* Strict parsers: the whole text must be a valid number in range. Return 0 on success. */
int cli_parse_u64(const char *s, uint64_t *out);          /* decimal or 0x hex */
int cli_parse_uint(const char *s, unsigned lo, unsigned hi, unsigned *out);
int cli_parse_u32(const char *s, uint32_t *out);          /* decimal or 0x hex, 0..2^32-1 */
int cli_parse_size(const char *s, uint64_t *out);         /* bytes, with K/M/G/T suffix (2^10..) */
int cli_parse_float(const char *s, float *out);           /* finite */
int cli_parse_dims(const char *s, uint32_t *w, uint32_t *h); /* WxH, each 1..2^24 */
int cli_parse_vec3(const char *s, float v[3]);            /* X,Y,Z */
/* --rounds N (1..64) into *out: 0, or the usage error's exit code after its message. */
int cli_parse_rounds(const char *arg, unsigned *out);

/* --key fixed|derived|HEX with --seed/--device: the key that results. Without --key, a seed or
 * device means derived, else fixed. A derived key without a seed takes the current UNIX time
 * (as in the paper); cli_announce() then says so on stderr. */
typedef struct cli_keyopt {
    const char *key; /* "fixed", "derived", 32 hex digits, or NULL */
    int have_seed, have_device;
    uint32_t seed;
    uint32_t device;
} cli_keyopt;
int cli_resolve_key(const cli_keyopt *o, tn_key *out); /* 0 or an exit code */
/* --seed S and --device D into o: 0, or the usage error's exit code after its message. */
int cli_keyopt_seed(cli_keyopt *o, const char *arg);
int cli_keyopt_device(cli_keyopt *o, const char *arg);
/* Say the seed a derived key took from the clock, if it did; call once set-up has succeeded,
 * just before generating. */
void cli_announce(void);

/* Subcommands: each gets argv from its own name on and returns the exit code. */
int cmd_raw(int argc, char **argv);
int cmd_key(int argc, char **argv);
int cmd_noise(int argc, char **argv);
int cmd_devices(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_sample(int argc, char **argv); /* cmd_sample.c: distributions */

#endif
