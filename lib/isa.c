/* isa.c - which vector variant runs: built in, supported by the CPU, asked for. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "isa.h"

#ifndef TN_WITH_VECTORS
#define TN_WITH_VECTORS 0
#endif
#if TN_WITH_VECTORS && defined(__x86_64__)
#define TN_X86_VARIANTS 1
#else
#define TN_X86_VARIANTS 0
#endif
#if TN_WITH_VECTORS && defined(__aarch64__)
#define TN_NEON_VARIANT 1
#else
#define TN_NEON_VARIANT 0
#endif

static const char *const names[TN__ISA_COUNT] = {"scalar", "baseline", "avx2", "avx512", "neon"};

const char *tn__isa_name(tn__isa isa)
{
    return (unsigned)isa < TN__ISA_COUNT ? names[isa] : "unknown";
}

int tn__isa_built(tn__isa isa)
{
    switch (isa) {
    case TN__ISA_SCALAR: return 1;
    case TN__ISA_BASELINE:
    case TN__ISA_AVX2:
    case TN__ISA_AVX512: return TN_X86_VARIANTS;
    case TN__ISA_NEON: return TN_NEON_VARIANT;
    case TN__ISA_COUNT: break;
    }
    return 0;
}

int tn__isa_runs(tn__isa isa)
{
    if (!tn__isa_built(isa))
        return 0;
#if TN_X86_VARIANTS
    /* __builtin_cpu_supports reads a table the runtime fills before main: no state of ours. */
    if (isa == TN__ISA_AVX2)
        return __builtin_cpu_supports("x86-64-v3") != 0;
    if (isa == TN__ISA_AVX512)
#ifdef TN_TEST_WIDE_AVX512
        return __builtin_cpu_supports("x86-64-v3") != 0; /* 16 lanes in AVX2 code (check-wide) */
#else
        return __builtin_cpu_supports("x86-64-v4") != 0;
#endif
#endif
    return 1;
}

static tn__isa best(void)
{
    int i;
    for (i = TN__ISA_COUNT - 1; i > 0; i--)
        if (tn__isa_runs((tn__isa)i))
            return (tn__isa)i;
    return TN__ISA_SCALAR;
}

static int by_name(const char *name, tn__isa *out)
{
    int i;
    for (i = 0; i < TN__ISA_COUNT; i++)
        if (strcmp(name, names[i]) == 0) {
            *out = (tn__isa)i;
            return 1;
        }
    return 0;
}

/* -1: not chosen yet. Set once from the environment, or by tn_isa_select; an int store is a
 * single access on every target we build for, and selecting is documented as not thread-safe. */
static int active = -1;

tn__isa tn__isa_active(void)
{
    if (active < 0) {
        const char *env = getenv("TEANOISE_ISA");
        tn__isa want;
        if (env && *env && by_name(env, &want) && tn__isa_runs(want))
            active = (int)want;
        else
            active = (int)best();
    }
    return (tn__isa)active;
}

const tn__kern *tn__kern_active(void)
{
    switch (tn__isa_active()) {
#if TN_X86_VARIANTS
    case TN__ISA_BASELINE: return &tn__kern_baseline;
    case TN__ISA_AVX2: return &tn__kern_avx2;
    case TN__ISA_AVX512: return &tn__kern_avx512;
#endif
#if TN_NEON_VARIANT
    case TN__ISA_NEON: return &tn__kern_neon;
#endif
    default: return 0;
    }
}

const char *tn_isa_name(void)
{
    return tn__isa_name(tn__isa_active());
}

int tn_isa_available(const char *name)
{
    tn__isa isa;
    if (!name || !by_name(name, &isa))
        return -1;
    return tn__isa_runs(isa) ? 1 : 0;
}

const char *tn_isa_variant(unsigned i)
{
    return i < TN__ISA_COUNT && tn__isa_built((tn__isa)i) ? names[i] : 0;
}

tn_status tn_isa_select(const char *name)
{
    tn__isa isa;
    if (!name) {
        active = (int)best();
        return TN_OK;
    }
    if (!by_name(name, &isa))
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__isa_runs(isa))
        return TN_ERR_UNSUPPORTED;
    active = (int)isa;
    return TN_OK;
}
