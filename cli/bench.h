/* bench.h - what the parts of teagen bench share. */
#ifndef TN_CLI_BENCH_H
#define TN_CLI_BENCH_H

#include <stdio.h>

#include "teanoise.h"

typedef struct bench_ctx {
    int quick;        /* smaller sizes, fewer repetitions */
    unsigned threads; /* C core threads (resolved, never 0) */
    tn_output *csv;   /* machine-readable rows (replaced only when the run completes), or NULL */
    tn_status csv_st; /* the first failed row write */
} bench_ctx;

double bench_now(void);                /* monotonic seconds */
double bench_median(double *v, int n); /* sorts v */

/* One machine-readable result: value in unit, and its ratio to the named baseline. */
void bench_row(bench_ctx *b, const char *table, const char *name, const char *backend,
               double value, const char *unit, double ratio, const char *ratio_to);

/* Backend tables beyond the C core (OpenCL devices): run those that `only` selects (NULL: all),
 * and their lines for --help. */
int bench_extra(bench_ctx *b, const char *only);
const char *bench_extra_help(void);

#endif
