/* tn_stream.cl - counter-mode stream kernels. The build puts include/teanoise_core.h in front of this file,
 * so the blocks are the core's own (tn_core_block); no #include here.
 *
 * A launch of G work-items writes blocks c0 .. c0 + G * TN_BPW - 1 as words x, y of each block
 * in turn, from out[0] on: the canonical layout. TN_BPW (blocks per work-item, a build option):
 *   1, 2, 4, 8  each work-item runs tn_core_block TN_BPW times and writes its 2 * TN_BPW words
 *               with one vector store: consecutive work-items write consecutive memory, which
 *               GPUs coalesce;
 *   16, 32, 64  the blocks are the lanes of one, two or four uint16 (tn_cl_tea16): CPU compilers
 *               (PoCL) keep them in AVX-512 registers, where they do not vectorise across
 *               work-items; several vectors give independent chains to overlap.
 * TN_NT (PoCL only) makes the uint16 stores non-temporal, as the C core's are: the host then
 * guarantees that `out` is 64-byte aligned. */

#ifndef TN_BPW
#define TN_BPW 2
#endif

#if TN_BPW == 16 || TN_BPW == 32 || TN_BPW == 64
#define TN_CL_GROUPS (TN_BPW / 16)

/* Vector i (of 16 words) of o. */
#if TN_NT
#define TN_CL_STORE16(v, i, o) __builtin_nontemporal_store((v), (__global uint16 *)(o) + (i))
#else
#define TN_CL_STORE16(v, i, o) vstore16((v), (i), (o))
#endif

/* Rounds from .. rounds - 1 of tn_core_tea lane by lane: the same statements on uint16 (OpenCL
 * vector operators act per lane, shifts below the lane width), as lib/stream.c's tile does on
 * arrays; TN_CL_GROUPS vectors in step give the CPU independent chains to overlap. The tests
 * compare it with the core bit for bit. */
static inline void tn_cl_tea16(uint16 *a, uint16 *b, tn_core_key k, uint from, uint rounds)
{
    uint sum = TN_CORE_DELTA * from;
    uint i, g;
    for (i = from; i < rounds; i++) {
        sum += TN_CORE_DELTA;
#pragma unroll
        for (g = 0u; g < TN_CL_GROUPS; g++) {
            a[g] += ((b[g] << 4) + k.k0) ^ (b[g] + sum) ^ ((b[g] >> 5) + k.k1);
            b[g] += ((a[g] << 4) + k.k2) ^ (a[g] + sum) ^ ((a[g] >> 5) + k.k3);
        }
    }
}

/* Blocks c .. c + TN_BPW - 1: low words in the lanes of a, high words in b (carried where the
 * low word wraps: a comparison yields -1 per true lane). */
static inline void tn_cl_blocks(ulong c, tn_core_key k, uint rounds, __global uint *o)
{
    const uint16 lane = (uint16)(0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u, 11u, 12u, 13u, 14u,
                                 15u);
    const uint16 lo_half = (uint16)(0u, 16u, 1u, 17u, 2u, 18u, 3u, 19u, 4u, 20u, 5u, 21u, 6u, 22u,
                                    7u, 23u);
    const uint16 hi_half = lo_half + (uint16)8u;
    uint16 a[TN_CL_GROUPS], b[TN_CL_GROUPS];
    uint lo = (uint)c, hi = (uint)(c >> 32), g;
    if (lo <= 0xFFFFFFFFu - (TN_BPW - 1u)) {
        /* No low word wraps, so every high word is hi and the first half of round 1 adds one
         * scalar to every lane: a quarter of TEA-2's vector work gone, which is what lets PoCL
         * pass the C core at 2 rounds. */
        uint f = ((hi << 4) + k.k0) ^ (hi + TN_CORE_DELTA) ^ ((hi >> 5) + k.k1);
#pragma unroll
        for (g = 0u; g < TN_CL_GROUPS; g++) {
            a[g] = (uint16)(lo + f) + lane + (uint16)(16u * g);
            b[g] = (uint16)hi;
            b[g] += ((a[g] << 4) + k.k2) ^ (a[g] + TN_CORE_DELTA) ^ ((a[g] >> 5) + k.k3);
        }
        tn_cl_tea16(a, b, k, 1u, rounds);
    } else {
#pragma unroll
        for (g = 0u; g < TN_CL_GROUPS; g++) {
            a[g] = (uint16)lo + lane + (uint16)(16u * g);
            b[g] = (uint16)hi - as_uint16(a[g] < (uint16)lo);
        }
        tn_cl_tea16(a, b, k, 0u, rounds);
    }
#pragma unroll
    for (g = 0u; g < TN_CL_GROUPS; g++) {
        TN_CL_STORE16(shuffle2(a[g], b[g], lo_half), 2u * g, o);
        TN_CL_STORE16(shuffle2(a[g], b[g], hi_half), 2u * g + 1u, o);
    }
}

/* The store baseline's pattern: the counters themselves, same stores. */
static inline void tn_cl_store_blocks(ulong c, __global uint *o)
{
    const uint16 lane = (uint16)(0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u, 11u, 12u, 13u, 14u,
                                 15u);
    uint16 a = (uint16)(uint)c + lane;
    uint g;
#pragma unroll
    for (g = 0u; g < 2u * TN_CL_GROUPS; g++)
        TN_CL_STORE16(a + (uint16)(16u * g), g, o);
}

#elif TN_BPW == 1 || TN_BPW == 2 || TN_BPW == 4 || TN_BPW == 8

#if TN_BPW == 1
#define TN_CL_VSTORE(w, o) vstore2((uint2)(w[0], w[1]), 0, o)
#elif TN_BPW == 2
#define TN_CL_VSTORE(w, o) vstore4((uint4)(w[0], w[1], w[2], w[3]), 0, o)
#elif TN_BPW == 4
#define TN_CL_VSTORE(w, o) vstore8((uint8)(w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]), 0, o)
#else
#define TN_CL_VSTORE(w, o)                                                                      \
    vstore16((uint16)(w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7], w[8], w[9], w[10], w[11], \
                      w[12], w[13], w[14], w[15]),                                              \
             0, o)
#endif

static inline void tn_cl_blocks(ulong c, tn_core_key k, uint rounds, __global uint *o)
{
    uint w[2 * TN_BPW];
    uint t;
#pragma unroll
    for (t = 0u; t < TN_BPW; t++) {
        tn_core_pair p = tn_core_block(c + t, k, rounds);
        w[2u * t] = p.x;
        w[2u * t + 1u] = p.y;
    }
    TN_CL_VSTORE(w, o);
}

static inline void tn_cl_store_blocks(ulong c, __global uint *o)
{
    uint w[2 * TN_BPW];
    uint t;
#pragma unroll
    for (t = 0u; t < 2u * TN_BPW; t++)
        w[t] = (uint)c + t;
    TN_CL_VSTORE(w, o);
}

#else
#error "TN_BPW must be 1, 2, 4, 8, 16, 32 or 64"
#endif

/* The stream under any key (passed as k0..k3). */
__kernel void tn_fill(ulong c0, uint4 key, uint rounds, __global uint *out)
{
    size_t g = get_global_id(0);
    tn_cl_blocks(c0 + (ulong)g * TN_BPW, tn_core_key_make(key.s0, key.s1, key.s2, key.s3), rounds,
                 out + g * (2 * TN_BPW));
}

/* The stream under the fixed key of Zafar et al., compiled in as constants (their setting). */
__kernel void tn_fill_fixed(ulong c0, uint rounds, __global uint *out)
{
    size_t g = get_global_id(0);
    tn_cl_blocks(c0 + (ulong)g * TN_BPW,
                 tn_core_key_make(TN_CORE_FIXED_K0, TN_CORE_FIXED_K1, TN_CORE_FIXED_K2,
                                  TN_CORE_FIXED_K3),
                 rounds, out + g * (2 * TN_BPW));
}

/* The benchmark baseline: the same geometry and stores with no TEA. */
__kernel void tn_store(ulong c0, __global uint *out)
{
    size_t g = get_global_id(0);
    tn_cl_store_blocks(c0 + (ulong)g * TN_BPW, out + g * (2 * TN_BPW));
}

/* The stream into a caller's buffer whose words are aligned but whose blocks are not (the
 * stream's bytes start 4 bytes off an 8-byte boundary of the buffer, as when words from an odd
 * index fill a uint array): tn_fill's blocks and stores, from word woff of out on. Vector stores
 * need only word alignment. Never built with TN_NT's aligned stores in use (the host's rule). */
__kernel void tn_fill_words(ulong c0, uint4 key, uint rounds, ulong woff, __global uint *out)
{
    size_t g = get_global_id(0);
    tn_cl_blocks(c0 + (ulong)g * TN_BPW, tn_core_key_make(key.s0, key.s1, key.s2, key.s3), rounds,
                 out + woff + g * (2 * TN_BPW));
}

/* Stream bytes into any byte range of a buffer, writing nothing outside it: for what the
 * whole-block kernels cannot write into a caller's buffer (a partial first or last block, blocks
 * short of a work-group, a destination whose blocks are not aligned for a sub-buffer). Bytes
 * are counted from byte 0 of block c0 (byte b of block c0 + g is byte 8g + b); bytes
 * [skip, skip + n) go to out[off], out[off + 1], ... Work-item g computes block c0 + g and
 * stores those of its bytes that fall in the range: whole words where the destination is
 * word-aligned (words = 1, set by the host when off - skip is a multiple of 4), else byte by
 * byte, little-endian. The host pads the launch to whole work-groups; padding items store
 * nothing. */
__kernel void tn_fill_range(ulong c0, uint4 key, uint rounds, ulong skip, ulong n, uint words,
                            ulong off, __global uchar *out)
{
    ulong g = get_global_id(0), r0 = 8u * g, end = skip + n;
    tn_core_pair p;
    uint w, b;
    if (r0 >= end)
        return;
    p = tn_core_block(c0 + g, tn_core_key_make(key.s0, key.s1, key.s2, key.s3), rounds);
    for (w = 0u; w < 2u; w++) {
        ulong r = r0 + 4u * w;
        uint v = w ? p.y : p.x;
        if (words && r >= skip && r + 4u <= end) {
            *(__global uint *)(out + off + (r - skip)) = v;
        } else {
            for (b = 0u; b < 4u; b++)
                if (r + b >= skip && r + b < end)
                    out[off + (r + b - skip)] = (uchar)(v >> (8u * b));
        }
    }
}

/* Many requests in one launch (tn_cl_batch, and the benchmark's batched calls): requests
 * req[r0 .. r0 + nreq) in turn, request r owning the work-groups from its first one on (ascending
 * from 0) up to the next request's, where it writes its blocks exactly as tn_fill would in a
 * launch of its own. A request is (counter lo, counter hi, k0, k1, k2, k3, rounds, first
 * work-group). Requests of one size, the common case, put work-group grp in request
 * grp * nreq / groups: one look, the same for a whole work-group (so GPUs read it once from
 * cache); other batches fall back to a binary search. */
__kernel void tn_fill_batch(__global const uint8 *req, uint r0, uint nreq, __global uint *out)
{
    __global const uint8 *q = req + r0;
    uint grp = (uint)get_group_id(0), groups = (uint)get_num_groups(0);
    uint lo = (uint)((ulong)grp * nreq / groups), hi;
    uint8 r;
    ulong item;
    if (q[lo].s7 > grp || (lo + 1u < nreq && q[lo + 1u].s7 <= grp)) {
        lo = 0u;
        hi = nreq - 1u;
        while (lo < hi) {
            uint mid = (lo + hi + 1u) >> 1;
            if (q[mid].s7 <= grp)
                lo = mid;
            else
                hi = mid - 1u;
        }
    }
    r = q[lo];
    item = (ulong)(grp - r.s7) * get_local_size(0) + get_local_id(0);
    tn_cl_blocks(upsample(r.s1, r.s0) + item * TN_BPW, tn_core_key_make(r.s2, r.s3, r.s4, r.s5),
                 r.s6, out + get_global_id(0) * (2 * TN_BPW));
}
