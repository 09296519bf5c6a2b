/* simd.h - the portable vector layer of the kernels in lib/kern/: GCC vector extensions whose
 * width follows the instruction set the file is compiled for (16 bytes for SSE2 and NEON, 32
 * for AVX2, 64 for AVX-512), so one source serves every variant. Loads and stores go through
 * memcpy (any alignment, no aliasing questions); the compiler turns them into vector moves.
 * Floating point is +, -, * only, contraction off (the build's -ffp-contract=off), so every
 * lane rounds exactly as the scalar code in teanoise_core.h does. */
#ifndef TN_KERN_SIMD_H
#define TN_KERN_SIMD_H

#include <stdint.h>
#include <string.h>

#include "isa.h"

/* The width in bytes: the hardware's, unless the includer set another (the fog kernels' test
 * builds, lib/fog/kern/fog_simd.h), which then has to run on portable code paths. */
#ifndef TN_VW
#if defined(__AVX512F__)
#define TN_VW 64
#elif defined(__AVX2__)
#define TN_VW 32
#else
#define TN_VW 16
#endif
#endif
#define TN_VL (TN_VW / 4) /* lanes */

typedef uint32_t tn_vu __attribute__((vector_size(TN_VW)));
typedef int32_t tn_vi __attribute__((vector_size(TN_VW)));
typedef float tn_vf __attribute__((vector_size(TN_VW)));

/* The variant's name on a symbol: TN_V(foo) is foo_avx2 in the AVX2 compilation. */
#define TN_V2(a, b) a##_##b
#define TN_V1(a, b) TN_V2(a, b)
#define TN_V(name) TN_V1(name, TN_VARIANT)

static inline tn_vu tn_ldu(const void *p)
{
    tn_vu v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline tn_vf tn_ldf(const void *p)
{
    tn_vf v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline tn_vi tn_ldi(const void *p)
{
    tn_vi v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline void tn_stu(void *p, tn_vu v)
{
    memcpy(p, &v, sizeof v);
}

static inline void tn_stf(void *p, tn_vf v)
{
    memcpy(p, &v, sizeof v);
}

static inline void tn_sti(void *p, tn_vi v)
{
    memcpy(p, &v, sizeof v);
}

static inline tn_vu tn_splatu(uint32_t x)
{
    return (tn_vu){0} + x;
}

static inline tn_vf tn_splatf(float x)
{
    return (tn_vf){0} + x;
}

static inline tn_vi tn_splati(int32_t x)
{
    return (tn_vi){0} + x;
}

/* Lane numbers 0, 1, 2, ...: tn_iota unsigned, tn_iotai signed. Each fills its own type (a
 * conversion of the one into the other made GCC schedule the kernels around it differently). */
#define TN_IOTA_FN(name, vtype, itype)                                                          \
    static inline vtype name(void)                                                             \
    {                                                                                          \
        vtype v;                                                                               \
        itype i;                                                                               \
        for (i = 0; i < TN_VL; i++)                                                            \
            v[i] = i;                                                                          \
        return v;                                                                              \
    }
TN_IOTA_FN(tn_iota, tn_vu, unsigned)
TN_IOTA_FN(tn_iotai, tn_vi, int)
#undef TN_IOTA_FN

/* Bitwise select: lanes of a where m is all ones, of b where it is zero (m from a comparison:
 * GCC makes a blend of it). */
static inline tn_vf tn_self(tn_vi m, tn_vf a, tn_vf b)
{
    return (tn_vf)((m & (tn_vi)a) | (~m & (tn_vi)b));
}

static inline tn_vi tn_seli(tn_vi m, tn_vi a, tn_vi b)
{
    return (m & a) | (~m & b);
}

/* Exact int-to-float conversion on every lane. */
static inline tn_vf tn_cvtf(tn_vi v)
{
    return __builtin_convertvector(v, tn_vf);
}

/* Truncation toward zero, as the scalar (int32_t) cast (in range). */
static inline tn_vi tn_cvti(tn_vf v)
{
    return __builtin_convertvector(v, tn_vi);
}

static inline tn_vf tn_absf(tn_vf v)
{
    return (tn_vf)((tn_vi)v & 0x7FFFFFFF);
}

/* One TEA half-round on every lane: x += ((y << 4) + ka) ^ (y + sum) ^ ((y >> 5) + kb). */
#define TN_VHALF(x, y, ka, kb, s) ((x) += (((y) << 4) + (ka)) ^ ((y) + (s)) ^ (((y) >> 5) + (kb)))

/* Lanes of two sources picked by index: lane i is idx[i] < TN_VL ? lo[idx[i]] :
 * hi[idx[i] - TN_VL] (indices below 2 * TN_VL). */
static inline tn_vf tn_pick2f(tn_vf lo, tn_vf hi, tn_vi idx)
{
    return __builtin_shuffle(lo, hi, idx);
}

static inline tn_vu tn_pick2u(tn_vu lo, tn_vu hi, tn_vi idx)
{
    return __builtin_shuffle(lo, hi, idx);
}

#endif
