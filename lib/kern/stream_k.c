/* stream_k.c - counter-mode blocks, many at a time: the stream fill's kernel.
 *
 * A step is TN_VL * SETS consecutive blocks: SETS independent pairs of vectors (a, b) hold the
 * two TEA words of TN_VL blocks each, so several rounds are in flight at once. Every block of a
 * step shares the counter's high word, so round 1's first half, which reads only that word, is
 * one scalar for all lanes. Words leave interleaved (x, y of block 0, then of block 1, ...). */
#include "store_nt.h"

#if TN_VL >= 16
#define SETS 2
#else
#define SETS 4
#endif

#if TN_VL == 4
#define MASK_LO {0, 4, 1, 5}
#define MASK_HI {2, 6, 3, 7}
#elif TN_VL == 8
#define MASK_LO {0, 8, 1, 9, 2, 10, 3, 11}
#define MASK_HI {4, 12, 5, 13, 6, 14, 7, 15}
#else
#define MASK_LO {0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23}
#define MASK_HI {8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31}
#endif

void TN_V(tn__stream_steps)(uint32_t *out, uint32_t lo, uint32_t hi, size_t steps,
                            tn_core_key k, unsigned rounds, int nt)
{
    const tn_vi mlo = MASK_LO, mhi = MASK_HI;
    const tn_vu k0 = tn_splatu(k.k0), k1 = tn_splatu(k.k1), k2 = tn_splatu(k.k2),
                k3 = tn_splatu(k.k3);
    const tn_u32 first = ((hi << 4) + k.k0) ^ (hi + TN_CORE_DELTA) ^ ((hi >> 5) + k.k1);
    const tn_vu vhi = tn_splatu(hi);
    tn_vu base = tn_iota() + lo;
    size_t t;
    for (t = 0; t < steps; t++) {
        tn_vu a[SETS], b[SETS];
        tn_u32 sum = TN_CORE_DELTA;
        unsigned r;
        int q;
        for (q = 0; q < SETS; q++) {
            a[q] = base + (tn_u32)(q * TN_VL) + first;
            b[q] = vhi;
            TN_VHALF(b[q], a[q], k2, k3, sum);
        }
        for (r = 1; r < rounds; r++) {
            sum += TN_CORE_DELTA;
            for (q = 0; q < SETS; q++)
                TN_VHALF(a[q], b[q], k0, k1, sum);
            for (q = 0; q < SETS; q++)
                TN_VHALF(b[q], a[q], k2, k3, sum);
        }
        for (q = 0; q < SETS; q++) {
            tn_vu w0 = __builtin_shuffle(a[q], b[q], mlo), w1 = __builtin_shuffle(a[q], b[q], mhi);
            uint32_t *o = out + 2 * TN_VL * q;
            if (nt) {
                tn_st_nt(o, w0);
                tn_st_nt(o + TN_VL, w1);
            } else {
                tn_stu(o, w0);
                tn_stu(o + TN_VL, w1);
            }
        }
        out += 2 * TN_VL * SETS;
        base += (tn_u32)(TN_VL * SETS);
    }
    if (nt)
        tn_nt_fence();
}

unsigned TN_V(tn__stream_step_blocks)(void)
{
    return TN_VL * SETS;
}
