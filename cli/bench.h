/* bench.h - what the tables of teagen bench share (bench.c). A table is a function of the run's
 * settings that prints its lines, adds its CSV rows and returns an exit code; cmd_bench.c lists
 * them, runs the C core's and parses the options, bench_cl.c has the OpenCL tables. */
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

/* The paper's Table 2 (Sebald; GeForce GT 330M, 2048 calls of 1 MB, TEA-8), which the C core's
 * and each OpenCL device's Table 2 are printed beside. */
#define BENCH_PAPER_FIXED_MBS 4610.74
#define BENCH_PAPER_DERIVED_MBS 4477.06

double bench_now(void);                /* monotonic seconds */
double bench_median(double *v, int n); /* sorts v */

/* One machine-readable result: value in unit, and its ratio to the named baseline. */
void bench_row(bench_ctx *b, const char *table, const char *name, const char *backend,
               double value, const char *unit, double ratio, const char *ratio_to);

/* The OpenCL tables, per device (bench_cl.c): skipped with a line when this build or machine
 * has no OpenCL. */
int bench_opencl(bench_ctx *b);

#endif
