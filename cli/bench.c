/* bench.c - what the tables of teagen bench share: the clock, medians, the CSV rows. The C
 * core's tables and the command are in cmd_bench.c, the OpenCL tables in bench_cl.c; both use
 * only this file and the public API. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <time.h>

#include "bench.h"

double bench_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void bench_row(bench_ctx *b, const char *table, const char *name, const char *backend,
               double value, const char *unit, double ratio, const char *ratio_to)
{
    char line[512];
    int n;
    if (!b->csv || b->csv_st != TN_OK)
        return;
    n = snprintf(line, sizeof line, "%s,%s,%s,%.6g,%s,%.4f,%s\n", table, name, backend, value,
                 unit, ratio, ratio_to);
    if (n < 0 || (size_t)n >= sizeof line)
        b->csv_st = TN_ERR_OVERFLOW;
    else
        b->csv_st = tn_output_write(b->csv, line, (size_t)n);
}
