/* fog_test.h - what the fog tests (test_march, test_render) share: the vector variants they
 * compare and a small input generator. */
#ifndef TN_FOG_TEST_H
#define TN_FOG_TEST_H

#include <stdio.h>

#include "isa.h"

/* ---- vector variants --------------------------------------------------------------------- */

/* The variants this build holds that this CPU runs, scalar first, into run[] (returns their
 * count); the ones it holds but cannot run into notrun[] (*nnot). */
static int fog_variants(tn__isa run[TN__ISA_COUNT], tn__isa notrun[TN__ISA_COUNT], int *nnot)
{
    int i, n = 0;
    *nnot = 0;
    for (i = 0; i < TN__ISA_COUNT; i++) {
        if (!tn__isa_built((tn__isa)i))
            continue;
        if (tn__isa_runs((tn__isa)i))
            run[n++] = (tn__isa)i;
        else
            notrun[(*nnot)++] = (tn__isa)i;
    }
    return n;
}

/* "fog variants compared: scalar baseline avx2 (not run: avx512)" on stdout. */
static void report_variants(const char *what)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, n = fog_variants(run, notrun, &nnot), i;
    printf("%s variants compared:", what);
    for (i = 0; i < n; i++)
        printf(" %s", tn__isa_name(run[i]));
    if (nnot > 0) {
        printf(" (not run:");
        for (i = 0; i < nnot; i++)
            printf(" %s", tn__isa_name(notrun[i]));
        printf(")");
    }
    printf("\n");
    fflush(stdout);
}

/* A small deterministic generator for test inputs (xorshift32), independent of the library. */
static uint32_t rng = 2463534242u;
static float frand(float lo, float hi)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return lo + (hi - lo) * (float)(rng >> 8) * (1.0f / 16777216.0f);
}

#endif
