/* tn_test.h - shared helpers for the Check test programs. */
#ifndef TN_TEST_H
#define TN_TEST_H

#include <check.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "teanoise.h"

/* Run one suite with Check's defaults; returns the process exit status (0 when all passed). */
int tn_test_run(Suite *s);

/* Path of the built teagen (from $TN_TEAGEN, else ./cli/teagen). */
const char *tn_test_teagen(void);

/* Run a shell command line; returns its exit status (or -1), capturing stderr into err (may be
 * NULL) and at most errcap-1 bytes of it. */
int tn_test_sh(const char *cmdline, char *err, size_t errcap);

/* A fresh temporary directory (mkdtemp under $TMPDIR or /tmp), removed by tn_test_rmdir. */
char *tn_test_tmpdir(void);
void tn_test_rmdir(char *dir);

/* The whole file at path in a new buffer (free it), its size in *len; a failure to open or
 * read it fails the test. */
unsigned char *tn_test_slurp(const char *path, size_t *len);

/* A float's bits and the float of bits. */
uint32_t tn_test_bits(float f);
float tn_test_float(uint32_t b);

/* The parameters and grid origin of case i (0..2) of the OpenCL noise comparisons: the
 * defaults; a derived key with 7 rounds and 5 octaves of period 8; 32 rounds and 3 octaves of
 * lacunarity 2.7. The grid g (its size and scale set) is moved off the origin. */
void tn_test_cl_noise_case(int i, tn_noise_params *p, tn_grid *g);

/* A test's fresh temporary folder, made before each test and removed after it when a test case
 * takes tcase_add_checked_fixture(tc, tn_test_dir_setup, tn_test_dir_teardown). */
extern char *tn_test_dir;
void tn_test_dir_setup(void);
void tn_test_dir_teardown(void);

/* The number of lines in s (its '\n's). */
int tn_test_lines(const char *s);

/* A rejected run of teagen ARGS that exited rc with stderr err: asserts the status is want,
 * stderr exactly one line starting "teagen: " and holding needle (NULL: any), and nothing left
 * in the folder dir. */
void tn_test_assert_rejected(const char *args, int rc, int want, const char *err,
                             const char *needle, const char *dir);

/* Number of entries in a directory (not counting . and ..), or -1. */
int tn_test_count_entries(const char *dir);

/* Open a file of the source tree (relative to $TN_SRCDIR, else the current directory). */
FILE *tn_test_open_src(const char *relpath);

/* Read the next known-answer line of tests/kat/vectors.txt whose first word is tag; the rest of
 * the line goes to rest (cap bytes). Returns 1, or 0 at the end of the file. */
int tn_test_kat_next(FILE *f, const char *tag, char *rest, size_t cap);

/* One "stream" line of tests/kat/vectors.txt (the text after the tag): word idx of stream s is
 * want. 1 on success, 0 for a malformed line. */
int tn_test_kat_stream(const char *rest, tn_stream *s, uint64_t *idx, uint32_t *want);

/* One "noise" line of tests/kat/vectors.txt (the text after the tag): the parameters, the kind,
 * a 1x1 grid at the point (dims and z set) and the expected value's bits. Returns 1 if the line
 * parsed. */
#include "teanoise.h"
typedef struct tn_test_noise_kat {
    tn_noise_params p;
    tn_noise_kind kind;
    char name[16]; /* "white", "gradient", "fbm", "value" */
    tn_grid g;
    uint32_t want;
} tn_test_noise_kat;
int tn_test_kat_noise(const char *rest, tn_test_noise_kat *v);
/* One "noisex" line: every field of tn_noise_params that the line sets, the kind, a 1x1 grid at
 * the point with its cell offsets and dims. tn_noise_point(&p, kind, dims, (x0, y0, z, w),
 * cell) is the value. */
int tn_test_kat_noisex(const char *rest, tn_test_noise_kat *v);

/* Vector variants (tn_isa_*): the ones this build contains that this CPU runs, scalar first,
 * into run[] (returns their count), and the ones it contains but cannot run into notrun[]
 * (*nnot of them). Arrays of 8. */
int tn_test_variants(const char *run[8], const char *notrun[8], int *nnot);

/* Print "WHAT: vector variants compared: scalar baseline avx2 (not run: avx512)" on stdout: the
 * line make check shows for each suite that compares variants. */
void tn_test_report_variants(const char *what);

#endif
