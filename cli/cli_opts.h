/* cli_opts.h - the options of teagen's raw, noise, render and sample parsed into structures,
 * so that every program running those commands (teagen, teagen-mpi) takes them the same way.
 * A parser prints its usage errors itself and returns CLI_OK, CLI_HELP (for --help, which the
 * caller prints) or the exit code. Keys are not resolved: the caller does that (teagen-mpi
 * first agrees on the seed over its ranks). */
#ifndef TN_CLI_OPTS_H
#define TN_CLI_OPTS_H

#include "cli.h"
#include "teanoise_render.h"

#define CLI_HELP (-1)

/* Options a program adds to a command's own: long options whose values start at
 * CLI_EXTRA_FIRST, ended by a zero entry, and the function that takes each (0, or the exit code
 * after its message). NULL: none. */
#define CLI_EXTRA_FIRST 1024
typedef struct cli_extra {
    const struct option *opts;
    int (*take)(void *ctx, int val, const char *arg);
    void *ctx;
} cli_extra;

/* The options that raw, noise, render and sample take alike, by these codes in their tables;
 * a command's own codes start at CLI_O_OWN (and stay below CLI_EXTRA_FIRST). */
enum { CLI_O_ROUNDS = 256, CLI_O_KEY, CLI_O_SEED, CLI_O_DEVICE, CLI_O_COUNTER, CLI_O_THREADS,
       CLI_O_BACKEND, CLI_O_DEVICES, CLI_O_FORCE, CLI_O_OWN };
/* Where a command keeps those options' values, and -o/--output's: NULL for one it does not
 * take (--help, which makes the parser return CLI_HELP, every command takes). rounds_given is
 * set when --rounds comes. */
typedef struct cli_common {
    unsigned *rounds;
    cli_keyopt *ko;
    uint64_t *counter;
    unsigned *threads;
    const char **backend, **devices, **out;
    int *force;
    int rounds_given;
} cli_common;

/* cli_getopt over the shared options cm has places for, the command's own table and the extra
 * one (at most 64 entries in all; cm and extra may be NULL). */
int cli_getopt_x(int argc, char **argv, const char *shortopts, const struct option *own,
                 const cli_common *cm, const cli_extra *extra);
/* The parsers' last case: a shared option's value into its place in cm (CLI_OK, CLI_HELP for
 * --help, or the usage exit code after its message), an extra option's value to its function;
 * anything else ('?', an error already said) is the usage exit code. */
int cli_option_take(cli_common *cm, const cli_extra *extra, int c, const char *arg);

/* ---- raw ---- */
typedef struct cli_raw_opts {
    tn_stream s; /* rounds and counter; the key comes from ko */
    cli_keyopt ko;
    uint64_t bytes; /* with have_bytes */
    int have_bytes, force;
    unsigned threads; /* 0: the default */
    const char *out, *backend, *devices, *per_device; /* out NULL: not given */
} cli_raw_opts;
int cli_raw_parse(int argc, char **argv, cli_raw_opts *o, const cli_extra *extra);

/* ---- noise ---- */
typedef struct cli_noise_opts {
    tn_noise_params p; /* checked; the key comes from ko */
    tn_noise_kind kind;
    tn_grid g;
    cli_keyopt ko;
    tn_format fmt; /* resolved from the extension when not given */
    unsigned bits, threads;
    int force, normalize; /* normalize: stretch the image's min..max onto [-1, 1] */
    const char *out, *backend, *devices;
} cli_noise_opts;
int cli_noise_parse(int argc, char **argv, cli_noise_opts *o, const cli_extra *extra);

/* ---- render ---- */
typedef struct cli_render_opts {
    uint32_t w, h;
    int have_step, no_fog, jitter, fog_shadows, stats, force;
    tn_format format;
    float step, fov, density, eye[3], at[3];
    unsigned rounds, frames, spp, threads, octaves; /* frames 0: one image, no number */
    tn_noise_kind noise;
    cli_keyopt ko;
    const char *out;
} cli_render_opts;
/* The options not given take defaults' values (tn_render_params_default's, for teagen). */
int cli_render_parse(int argc, char **argv, cli_render_opts *o, const cli_extra *extra,
                     const tn_render_params *defaults);
/* The library's parameters from the options and the resolved key: 0 or an exit code. */
int cli_render_params(const cli_render_opts *o, const tn_key *key, tn_render_params *p);
/* A rendered frame (linear RGB, w x h) into out as fmt: PNG gets sRGB through tmp (the frame's
 * size), the others the floats as they are. */
tn_status cli_render_write(tn_output *out, tn_format fmt, float *rgb, float *tmp, uint32_t w,
                           uint32_t h, const tn_progress *pr);
/* The file name of frame i: PATH_%04u with the extension kept (malloc'ed; NULL: no memory). */
char *cli_frame_path(const char *path, unsigned i);

/* ---- sample ---- */
/* The file's format: from --format, else the extension, else (for -o -) raw. */
typedef enum cli_out_kind { CLI_OUT_NPY, CLI_OUT_RAW } cli_out_kind;
typedef struct cli_sample_opts {
    tn_stream s; /* rounds and counter; the key comes from ko */
    tn_dist d;   /* checked */
    cli_keyopt ko;
    uint64_t count, offset;
    unsigned threads;
    int force, to_stdout; /* to_stdout: -o - */
    cli_out_kind kind;
    const char *out, *backend, *devices;
} cli_sample_opts;
int cli_sample_parse(int argc, char **argv, cli_sample_opts *o, const cli_extra *extra);

/* ---- .npy (cli_npy.c) ---- */
/* n values of size bytes each to little-endian order, in place (nothing on a little-endian
 * host). */
void cli_to_le(void *buf, size_t n, size_t size);

#endif
