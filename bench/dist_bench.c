/* dist_bench - the distributions per core (one thread) against numpy's Generator(PCG64) in the
 * same run: repetitions interleave ours and numpy's, so both see the same machine (it is
 * shared); each rate is the best of its repetitions, the ratio's spread is over repetitions.
 * Both sides are timed by their process's CPU time (CLOCK_PROCESS_CPUTIME_ID here,
 * time.process_time there), so time the scheduler gives to other programs is not counted.
 * numpy runs as a python3 child that prints its rates; without numpy the row says so. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "teanoise.h"

#define NDIST 10
#define MAXREPS 20

static const char *const names[NDIST] = {
    "normal f32",      "normal f64",  "exponential f32", "exponential f64",
    "uniform f32",     "uniform f64", "integers [0, 6) i64", "integers [0, 6) i32",
    "tn_fill_float",   "tn_fill_double"};

/* numpy's call for each row (a preallocated out= where numpy takes one). */
static const char *const numpy_calls[NDIST] = {
    "g.standard_normal(dtype=np.float32, out=f4)",      "g.standard_normal(out=f8)",
    "g.standard_exponential(dtype=np.float32, out=f4)", "g.standard_exponential(out=f8)",
    "g.random(dtype=np.float32, out=f4)",               "g.random(out=f8)",
    "g.integers(0, 6, n)",            "g.integers(0, 6, n, dtype=np.int32)",
    "g.random(dtype=np.float32, out=f4)",               "g.random(out=f8)"};

/* The goals, as ratios to numpy (0: none). */
static const double goal[NDIST] = {3.0, 2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0};

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static tn_status fill(int i, const tn_stream *s, void *buf, size_t n)
{
    switch (i) {
    case 0: return tn_fill_normal_f32(s, 0, buf, n, 0.0f, 1.0f, 1);
    case 1: return tn_fill_normal_f64(s, 0, buf, n, 0.0, 1.0, 1);
    case 2: return tn_fill_exponential_f32(s, 0, buf, n, 1.0f, 1);
    case 3: return tn_fill_exponential_f64(s, 0, buf, n, 1.0, 1);
    case 4: return tn_fill_uniform_f32(s, 0, buf, n, 0.0f, 1.0f, 1);
    case 5: return tn_fill_uniform_f64(s, 0, buf, n, 0.0, 1.0, 1);
    case 6: return tn_fill_integers_i64(s, 0, buf, n, 0, 6, 1);
    case 7: return tn_fill_integers_i32(s, 0, buf, n, 0, 6, 1);
    case 8: return tn_fill_float(s, 0, buf, n, 1);
    default: return tn_fill_double(s, 0, buf, n, 1);
    }
}

/* Our rate (values/s) for row i: the best of 3 fills. */
static double ours(int i, const tn_stream *s, void *buf, size_t n)
{
    double best = 1e300;
    int k;
    for (k = 0; k < 3; k++) {
        double t = now();
        if (fill(i, s, buf, n) != TN_OK)
            return -1.0;
        t = now() - t;
        if (t < best)
            best = t;
    }
    return (double)n / best;
}

/* numpy's rates for every row (best of 3 each) from one python3 run; 0 when numpy is missing
 * (python3 prints "none"), -1 when python3 cannot run. */
static int numpy_rates(size_t n, double *rate)
{
    char cmd[4096];
    size_t len;
    FILE *p;
    int i, got = 0;
    len = (size_t)snprintf(cmd, sizeof cmd,
                           "python3 -c 'import time\n"
                           "try:\n import numpy as np\n"
                           "except ImportError:\n print(\"none\"); raise SystemExit\n"
                           "n=%zu; g=np.random.Generator(np.random.PCG64(1))\n"
                           "f4=np.empty(n,np.float32); f8=np.empty(n)\n"
                           "for c in [",
                           n);
    for (i = 0; i < NDIST && len < sizeof cmd; i++)
        len += (size_t)snprintf(cmd + len, sizeof cmd - len, "%s\"%s\"", i ? "," : "",
                                numpy_calls[i]);
    if (len >= sizeof cmd - 200)
        return -1;
    snprintf(cmd + len, sizeof cmd - len,
             "]:\n b=1e9\n for r in range(3):\n  t=time.process_time(); eval(c); "
             "b=min(b,time.process_time()-t)\n print(n/b)' 2>/dev/null");
    p = popen(cmd, "r");
    if (!p)
        return -1;
    for (i = 0; i < NDIST; i++) {
        char line[128];
        if (!fgets(line, sizeof line, p))
            break;
        if (strncmp(line, "none", 4) == 0)
            break;
        rate[i] = strtod(line, NULL);
        got++;
    }
    if (pclose(p) != 0 && got == 0)
        return -1;
    return got == NDIST ? 1 : 0;
}

int main(int argc, char **argv)
{
    size_t n = (size_t)1 << 22;
    int reps = argc > 1 ? atoi(argv[1]) : 5, r, i, have_numpy = 1;
    double mine[MAXREPS][NDIST], np_[MAXREPS][NDIST];
    void *buf = malloc(n * 8);
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 0};
    if (reps < 1 || reps > MAXREPS)
        reps = 5;
    if (!buf) {
        fprintf(stderr, "dist_bench: out of memory\n");
        return 1;
    }
    for (r = 0; r < reps; r++) {
        for (i = 0; i < NDIST; i++)
            if ((mine[r][i] = ours(i, &s, buf, n)) < 0.0) {
                fprintf(stderr, "dist_bench: a fill failed\n");
                free(buf);
                return 1;
            }
        if (have_numpy && numpy_rates(n, np_[r]) != 1)
            have_numpy = 0;
    }
    printf("Distributions, one thread, TEA-8, %zu values a call, vector variant %s; best of %d "
           "interleaved repetitions (3 calls each, process CPU time) against numpy %s in the "
           "same run.\n\n",
           n, tn_isa_name(), reps, have_numpy ? "Generator(PCG64)" : "(not installed)");
    printf("| distribution | teanoise M/s | numpy M/s | ratio (best / best) | ratio per repetition "
           "(min .. max) | goal | numpy call |\n|---|---|---|---|---|---|---|\n");
    for (i = 0; i < NDIST; i++) {
        double bm = 0.0, bn = 0.0, lo = 1e300, hi = 0.0;
        for (r = 0; r < reps; r++) {
            if (mine[r][i] > bm)
                bm = mine[r][i];
            if (have_numpy) {
                double q = mine[r][i] / np_[r][i];
                if (np_[r][i] > bn)
                    bn = np_[r][i];
                lo = q < lo ? q : lo;
                hi = q > hi ? q : hi;
            }
        }
        if (have_numpy) {
            char g[48] = "";
            if (goal[i] > 0.0)
                snprintf(g, sizeof g, ">= %.0fx: %s", goal[i],
                         bm / bn >= goal[i] ? "met" : "NOT met");
            printf("| %s | %.1f | %.1f | %.2fx | %.2f .. %.2f | %s | `%s` |\n", names[i],
                   bm / 1e6, bn / 1e6, bm / bn, lo, hi, g, numpy_calls[i]);
        } else {
            printf("| %s | %.1f | numpy not installed: row skipped | | | | |\n", names[i],
                   bm / 1e6);
        }
    }
    free(buf);
    return 0;
}
