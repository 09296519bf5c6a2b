/* fog_simd.h - the vector layer of the fog kernels (lib/fog/kern/): GCC vector extensions whose
 * width follows the variant's instruction set, as in lib/kern/simd.h, with what the fog needs
 * besides: a 16-lane packet or block is TN_FNB vectors of TN_VL lanes (GCC compiles operations
 * on wider types than the hardware's well, but compares and variable shuffles of them lane by
 * lane), floor, sqrt, an exact multiply-add, lane masks and gathers.
 *
 * The few operations plain vector code cannot say, or that GCC would expand lane by lane, are
 * the per-instruction-set shim at the end; each has a portable fallback with the same results.
 * TN_FOG_VW may be set (16, 32 or 64 bytes) to build the kernels with another lane count than
 * the hardware's, which then runs on the fallbacks: that is how the 16-lane code is tested on
 * CPUs without AVX-512. */
#ifndef TN_FOG_KERN_FOG_SIMD_H
#define TN_FOG_KERN_FOG_SIMD_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* The vector types, loads, stores, splats and selects are lib/kern/simd.h's, at TN_FOG_VW bytes
 * where that is set. */
#ifdef TN_FOG_VW
#define TN_VW TN_FOG_VW
#endif
#include "kern/simd.h"
#ifndef TN_FOG_VW
#define TN_FOG_VW TN_VW
#endif
#define TN_FNB (16 / TN_VL) /* vectors per 16 lanes */

/* Which native shim applies: the hardware's width only. */
#if TN_FOG_VW == 64 && defined(__AVX512F__)
#define TN_FOG_X86 64
#elif TN_FOG_VW == 32 && defined(__AVX2__) && defined(__FMA__)
#define TN_FOG_X86 32
#elif TN_FOG_VW == 16 && defined(__SSE2__)
#define TN_FOG_X86 16
#else
#define TN_FOG_X86 0
#endif
#if TN_FOG_VW == 16 && defined(__aarch64__) && defined(__ARM_NEON)
#define TN_FOG_NEON 1
#else
#define TN_FOG_NEON 0
#endif
#if TN_FOG_X86
#include <immintrin.h>
#endif
#if TN_FOG_NEON
#include <arm_neon.h>
#endif

/* Variable permutes within a vector are single instructions with AVX (vpermilps, vpermps,
 * vpermd) and NEON (tbl), not with SSE2, where GCC would go lane by lane through memory: there
 * the kernels look entries up lane by lane themselves. */
#if TN_VL >= 8 || defined(__AVX__) || TN_FOG_NEON
#define TN_FOG_PERMUTES 1
#else
#define TN_FOG_PERMUTES 0
#endif

/* ---- the per-instruction-set shim --------------------------------------------------------- */

/* floorf on every lane, bit for bit (-0 stays -0). */
static inline tn_vf tn_ffloor(tn_vf x)
{
#if TN_FOG_X86 == 64
    return (tn_vf)_mm512_roundscale_ps((__m512)x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
#elif TN_FOG_X86 == 32
    return (tn_vf)_mm256_floor_ps((__m256)x);
#elif TN_FOG_X86 == 16 && defined(__SSE4_1__)
    return (tn_vf)_mm_floor_ps((__m128)x);
#elif TN_FOG_NEON
    return (tn_vf)vrndmq_f32((float32x4_t)x);
#else
    /* Truncate, step down where that rounded up; |x| >= 2^23 is integral already. */
    tn_vf t = tn_cvtf(tn_cvti(x));
    tn_vi big = ~(tn_absf(x) < 0x1p23f); /* and NaN */
    t = t - (tn_vf)((t > x) & (tn_vi)tn_splatf(1.0f));
    t = (tn_vf)((tn_vi)t | ((tn_vi)x & (int32_t)0x80000000 & (t == 0.0f))); /* -0 */
    return tn_self(big, x, t);
#endif
}

static inline tn_vf tn_fsqrt(tn_vf x)
{
#if TN_FOG_X86 == 64
    return (tn_vf)_mm512_sqrt_ps((__m512)x);
#elif TN_FOG_X86 == 32
    return (tn_vf)_mm256_sqrt_ps((__m256)x);
#elif TN_FOG_X86 == 16
    return (tn_vf)_mm_sqrt_ps((__m128)x);
#elif TN_FOG_NEON
    return (tn_vf)vsqrtq_f32((float32x4_t)x);
#else
    int i;
    for (i = 0; i < TN_VL; i++)
        x[i] = sqrtf(x[i]);
    return x;
#endif
}

/* a * b + c for an a whose products are exact (lanes of -1, 0 or 1): one rounding, as the
 * separate product and sum would give, so a fused multiply-add may do it. */
static inline tn_vf tn_fmadd_exact(tn_vf a, tn_vf b, tn_vf c)
{
#if TN_FOG_X86 == 64
    return (tn_vf)_mm512_fmadd_ps((__m512)a, (__m512)b, (__m512)c);
#elif TN_FOG_X86 == 32
    return (tn_vf)_mm256_fmadd_ps((__m256)a, (__m256)b, (__m256)c);
#elif TN_FOG_NEON
    return (tn_vf)vfmaq_f32((float32x4_t)c, (float32x4_t)a, (float32x4_t)b);
#else
    return a * b + c;
#endif
}

/* Bit l set where lane l of m (a comparison's result) is true. */
static inline unsigned tn_fbits(tn_vi m)
{
#if TN_FOG_X86 == 64
    return (unsigned)_mm512_movepi32_mask((__m512i)m);
#elif TN_FOG_X86 == 32
    return (unsigned)_mm256_movemask_ps((__m256)m);
#elif TN_FOG_X86 == 16
    return (unsigned)_mm_movemask_ps((__m128)m);
#else
    unsigned b = 0;
    int i;
    for (i = 0; i < TN_VL; i++)
        b |= (unsigned)(m[i] != 0) << i;
    return b;
#endif
}

/* t[idx[l]] for every lane. */
static inline tn_vu tn_fgather(const uint32_t *t, tn_vi idx)
{
#if TN_FOG_X86 == 64
    return (tn_vu)_mm512_i32gather_epi32((__m512i)idx, (const void *)t, 4);
#elif TN_FOG_X86 == 32
    return (tn_vu)_mm256_i32gather_epi32((const int *)t, (__m256i)idx, 4);
#else
    tn_vu r;
    int i;
    for (i = 0; i < TN_VL; i++)
        r[i] = t[idx[i]];
    return r;
#endif
}

#endif
