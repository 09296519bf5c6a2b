/* store_nt.h - the one per-instruction-set piece of the kernels: a store that bypasses the
 * caches (for fills larger than them, so the output is not read before it is written), and the
 * fence that orders such stores before the fill returns. p is aligned to the vector width. */
#ifndef TN_KERN_STORE_NT_H
#define TN_KERN_STORE_NT_H

#include "simd.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
static inline void tn_st_nt(void *p, tn_vu v)
{
#if TN_VW == 64 && defined(__AVX512F__)
    _mm512_stream_si512((void *)p, (__m512i)v);
#elif TN_VW == 64 /* a wider vector than the hardware's (check-wide): plain stores */
    tn_stu(p, v);
#elif TN_VW == 32
    _mm256_stream_si256((__m256i *)p, (__m256i)v);
#else
    _mm_stream_si128((__m128i *)p, (__m128i)v);
#endif
}
static inline void tn_nt_fence(void)
{
    _mm_sfence();
}
#else
/* AArch64 has non-temporal pairs (STNP) but no intrinsic for them; a plain store is correct. */
static inline void tn_st_nt(void *p, tn_vu v)
{
    tn_stu(p, v);
}
static inline void tn_nt_fence(void)
{
}
#endif

#endif
