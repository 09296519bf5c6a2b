/* cli.h - what teagen's subcommands share: messages with fixed exit codes, number parsing and
 * the common options. The CLI is thin: parsing and I/O over the public API only. */
#ifndef TN_CLI_H
#define TN_CLI_H

#include <getopt.h>
#include <stdint.h>
#include <stdio.h>

#include "teanoise.h"

/* Exit codes. */
#define CLI_OK 0
#define CLI_FAIL 1  /* runtime failure */
#define CLI_USAGE 2 /* usage error */

/* The subcommand being run ("raw", ...), or NULL before one is chosen: usage errors end with a
 * pointer to its --help. */
extern const char *cli_command;
/* The program that messages name: "teagen" unless the program (teagen-mpi) says otherwise. */
extern const char *cli_program;

/* Where message lines go: stderr ("PROGRAM: LINE") unless a program sets this hook, which then
 * gets each line, already one line and escaped, without the program's name (teagen-mpi keeps
 * them for rank 0 to print). kind says what made it. */
enum { CLI_MSG_NOTE, CLI_MSG_FAIL, CLI_MSG_USAGE };
typedef void (*cli_msg_fn)(int kind, const char *line);
extern cli_msg_fn cli_msg_hook;

/* One line on stderr each. cli_usage: "teagen: MESSAGE; see 'teagen CMD --help'", returning 2;
 * cli_fail: "teagen: MESSAGE", returning 1; for `return cli_usage(...)`. */
int cli_usage(const char *fmt, ...);
int cli_fail(const char *fmt, ...);
/* "teagen: WHAT: tn_strerror(st)", returning 2 (with the usage hint) for argument errors, else
 * 1. */
int cli_status(tn_status st, const char *what);
/* strerror(err) in tn_strerror()'s words (lower case first; EBADF and EPIPE as the library
 * says them), so that an error reads the same whichever layer saw it. One static buffer. */
const char *cli_strerror(int err);
/* An informational line on stderr ("teagen: ..."). */
void cli_note(const char *fmt, ...);

/* ---- the first argument (cli_main.c) ---- */

/* A command as the program's --help lists it. Each entry of a program's command table starts
 * with one (the rest says how to run it). */
typedef struct cli_cmd_info {
    const char *name, *summary;
} cli_cmd_info;

/* A program's command table for cli_main_option and cli_main_command. */
typedef struct cli_cmd_table {
    const char *usage;         /* --help's text before the list of commands */
    const char *status;        /* its last line, on the exit status */
    const cli_cmd_info *first; /* the first entry's cli_cmd_info */
    size_t stride, n;          /* the table's entry size and length */
    int speak;                 /* print --help and --version (0: another rank does) */
} cli_cmd_table;

/* The program's own first argument: none (a usage error), --help, -h or help (the list of
 * commands) or --version, -V ("PROGRAM VERSION"). Returns 1 with *rc the exit code when argv[1]
 * is one of those, else 0. */
int cli_main_option(const cli_cmd_table *p, int argc, char **argv, int *rc);
/* The index of the command that arg names, with cli_command set to its name; or -1 with *rc the
 * usage exit code after its message (an unknown command or option, or render in a build
 * without Embree). */
int cli_main_command(const cli_cmd_table *p, const char *arg, int *rc);

/* TEANOISE_ISA, when set and not empty, must name a vector variant this build has and this
 * CPU runs: the library ignores any other name (its documented rule) and would run its best
 * variant instead of the one asked for. 0, or the usage exit code after its message. */
int cli_check_isa(void);

/* getopt_long with teagen's messages (opterr off): returns the next option, -1 at the end, or
 * '?' after printing the usage error for an unknown option, a missing value or a value given
 * to an option that takes none. */
int cli_getopt(int argc, char **argv, const char *shortopts, const struct option *longopts);

/* Strict parsers: the whole text must be a valid number in range, with no white space, sign or
 * second prefix. Return 0 on success. */
int cli_parse_u64(const char *s, uint64_t *out);          /* decimal or 0x hex */
int cli_parse_uint(const char *s, unsigned lo, unsigned hi, unsigned *out);
int cli_parse_u32(const char *s, uint32_t *out);          /* decimal or 0x hex, 0..2^32-1 */
int cli_parse_size(const char *s, uint64_t *out);         /* bytes, with K/M/G/T suffix (2^10..) */
int cli_parse_float(const char *s, float *out);           /* finite, |v| <= 3e38 */
int cli_parse_double(const char *s, double *out);         /* finite */
int cli_parse_dims(const char *s, uint32_t *w, uint32_t *h); /* WxH, decimal, 1..TN_GRID_SIDE_MAX */
int cli_parse_vec3(const char *s, float v[3]);            /* X,Y,Z */
/* --format png|exr|pgm|npy|raw. Returns 0 on success. */
int cli_parse_format(const char *s, tn_format *f);
/* --rounds N (1..64) into *out: 0, or the usage error's exit code after its message. */
int cli_parse_rounds(const char *arg, unsigned *out);

/* --key fixed|derived|HEX with --seed/--device: the key that results. Without --key, a seed or
 * device means derived, else fixed. A derived key without a seed takes a 32-bit seed from the
 * operating system (cli_os_seed); cli_announce() then prints it on stderr, so that the run can
 * be repeated. */
typedef struct cli_keyopt {
    const char *key; /* "fixed", "derived", 32 hex digits, or NULL */
    int have_seed, have_device;
    uint32_t seed;
    uint32_t device;
} cli_keyopt;
int cli_resolve_key(const cli_keyopt *o, tn_key *out); /* 0 or an exit code */
/* Whether cli_resolve_key would derive the key (so take a seed from the OS without --seed). */
int cli_key_derives(const cli_keyopt *o);
/* --seed S and --device D into o: 0, or the usage error's exit code after its message. */
int cli_keyopt_seed(cli_keyopt *o, const char *arg);
int cli_keyopt_device(cli_keyopt *o, const char *arg);
/* Say the seed a derived key took from the OS, if it did, and the notes kept by
 * cli_note_later; call once set-up has succeeded, just before generating (so that a failure
 * in the set-up stays one line). */
void cli_announce(void);
/* A note (cli_note's) for cli_announce to say; at most 4 are kept. */
void cli_note_later(const char *fmt, ...);
/* A seed from getrandom(), or /dev/urandom where that is missing: 0, or the exit code after a
 * one-line message. */
int cli_os_seed(uint32_t *seed);

/* ---- process, outputs and progress (cli_out.c) ---- */

/* First thing in main: occupy any closed descriptor 0-2 (with /dev/null opened read-only, so
 * that writes to a closed stdout still fail and no output file can become fd 2), ignore
 * SIGPIPE (a reader going away is seen as EPIPE), and on SIGINT, SIGTERM and SIGHUP remove the
 * current temporary output file before dying of the signal. A signal ignored at start (nohup)
 * stays ignored. */
void cli_process_init(void);

/* Last thing in main: flush standard output; if anything written there was lost, say so and
 * return 1 (a reader that went away is a quiet end). Otherwise rc. */
int cli_exit(int rc);

/* Outputs of every command: tn_output, with its temporary file registered for the signal
 * handler ("-" is standard output). cli_output_open prints nothing; the caller reports with
 * cli_output_fail. Only one output is open at a time. */
tn_status cli_output_open(tn_output **o, const char *path);
tn_status cli_output_commit(tn_output *o);
void cli_output_abort(tn_output *o); /* accepts NULL */
/* The temporary file the signal handler removes, for outputs written by other means (MPI-IO
 * into an output's temporary file); NULL: none. */
void cli_guard_temp(const char *path);
/* "teagen: PATH: reason" (PATH "-" is "standard output"), returning 1. */
int cli_output_fail(const char *path, tn_status st);

/* The usage error for binary output to a terminal on stdout, unless force: 0 or 2. */
int cli_refuse_terminal(int force);

/* A progress line on stderr, drawn only when stderr is a terminal and the job has run for a
 * second ($TEAGEN_PROGRESS_AFTER seconds); erased by cli_progress_end. cli_progress_report is a
 * tn_progress_fn (ctx: the cli_progress); the label may change between phases. */
typedef struct cli_progress {
    int on, shown;
    double t0, after, last;
    int width; /* characters of the line on screen */
    char label[96];
} cli_progress;
void cli_progress_begin(cli_progress *p, const char *label);
void cli_progress_label(cli_progress *p, const char *label);
void cli_progress_report(void *ctx, uint64_t done, uint64_t total);
tn_progress cli_progress_fn(cli_progress *p);
void cli_progress_end(cli_progress *p);

/* Subcommands: each gets argv from its own name on and returns the exit code. */
int cmd_raw(int argc, char **argv);
int cmd_key(int argc, char **argv);
int cmd_noise(int argc, char **argv);
int cmd_devices(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_sample(int argc, char **argv); /* cmd_sample.c: distributions */

#endif
