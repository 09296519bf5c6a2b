/*
 * teanoise_core.h - the one source of truth for every bit teanoise produces, and the header for
 * your own kernels.
 *
 * This header is valid C99, C++11 (and later), OpenCL C 1.2 and CUDA. The C library includes it
 * directly and the build embeds it in front of teanoise's OpenCL kernels, so the host and every
 * device run the very same expressions; include it in your own OpenCL or CUDA kernels (or C/C++
 * code) to compute the same words and noise values there:
 *
 *     tn_core_key k = tn_core_key_make(0xA341316Cu, 0xC8013EA4u, 0xAD90777Du, 0x7E95761Eu);
 *     tn_core_pair p = tn_core_block(counter, k, 8u);     word 2c of the stream is p.x, 2c+1 p.y
 *     float n = tn_core_gradient2(x, y, k, 4u, 0u);       2D gradient noise, as tn_gradient2
 *
 * Bit-identical results follow by construction, provided that:
 *   - floating point uses only +, -, * and exact conversions (no division, no library maths:
 *     OpenCL only guarantees correct rounding for those), which is what this header does, and
 *   - contraction into fused multiply-add is off where you compile it: -ffp-contract=off for
 *     GCC and Clang (C and C++), --fmad=false for nvcc; OpenCL kernels get the pragma below. No
 *     fast-math option (-ffast-math, -cl-fast-relaxed-math, --use_fast_math).
 * Integer results (TEA, keys, stream words, hashes) need neither.
 *
 * The noise functions' bits are part of teanoise's version: they stay the same within a minor
 * version (TN_CORE_VERSION, equal to teanoise.h's TN_VERSION_NUMBER of the release whose bits
 * these are) and a change of them bumps it. Nothing here allocates, prints or touches memory
 * other than its arguments.
 */
#ifndef TN_CORE_H
#define TN_CORE_H

#define TN_CORE_VERSION 100 /* 0.1.x */

#if defined(__OPENCL_VERSION__)
#pragma OPENCL FP_CONTRACT OFF
typedef uint tn_u32;
typedef int tn_i32;
typedef ulong tn_u64;
typedef long tn_i64;
#define TN_CORE static inline
#define tn_core_floorf floor
#else
#include <math.h>
#include <stdint.h>
typedef uint32_t tn_u32;
typedef int32_t tn_i32;
typedef uint64_t tn_u64;
typedef int64_t tn_i64;
#if defined(__CUDACC__)
#define TN_CORE static inline __host__ __device__
#else
#define TN_CORE static inline
#endif
#define tn_core_floorf floorf
#endif

/* The TEA key schedule constant, floor(2^32 / golden ratio). */
#define TN_CORE_DELTA 0x9E3779B9u

/* The fixed key of Zafar et al. (also the OptiX SDK's). */
#define TN_CORE_FIXED_K0 0xA341316Cu
#define TN_CORE_FIXED_K1 0xC8013EA4u
#define TN_CORE_FIXED_K2 0xAD90777Du
#define TN_CORE_FIXED_K3 0x7E95761Eu

typedef struct tn_core_pair {
    tn_u32 x, y;
} tn_core_pair;

typedef struct tn_core_key {
    tn_u32 k0, k1, k2, k3;
} tn_core_key;

TN_CORE tn_core_key tn_core_key_make(tn_u32 k0, tn_u32 k1, tn_u32 k2, tn_u32 k3)
{
    tn_core_key k;
    k.k0 = k0;
    k.k1 = k1;
    k.k2 = k2;
    k.k3 = k3;
    return k;
}

/* Standard TEA (Wheeler & Needham 1994): sum grows by delta before each round's two halves.
 * 32 rounds is the full cipher; fewer rounds make a faster, weaker hash. */
TN_CORE tn_core_pair tn_core_tea(tn_u32 v0, tn_u32 v1, tn_core_key k, tn_u32 rounds)
{
    tn_u32 sum = 0u;
    tn_u32 i;
    tn_core_pair r;
    for (i = 0u; i < rounds; i++) {
        sum += TN_CORE_DELTA;
        v0 += ((v1 << 4) + k.k0) ^ (v1 + sum) ^ ((v1 >> 5) + k.k1);
        v1 += ((v0 << 4) + k.k2) ^ (v0 + sum) ^ ((v0 >> 5) + k.k3);
    }
    r.x = v0;
    r.y = v1;
    return r;
}

/* The paper's Figure 4: a device-unique key from an input key, a device identifier d0 and a
 * seed d1, with 16-round TEA:
 *   t = tea16((d0, d1), ik);  u = tea16((d0, d1), (ik.k1, t.x, ik.k3, t.y));
 *   key = (u.x, t.x, u.y, t.y). */
TN_CORE tn_core_key tn_core_generate_key(tn_core_key ik, tn_u32 d0, tn_u32 d1)
{
    tn_core_pair t = tn_core_tea(d0, d1, ik, 16u);
    tn_core_pair u = tn_core_tea(d0, d1, tn_core_key_make(ik.k1, t.x, ik.k3, t.y), 16u);
    return tn_core_key_make(u.x, t.x, u.y, t.y);
}

/* Counter mode: block c encrypts (low word of c, high word of c) and yields the words x then y.
 * Word j of a stream that starts at block c0 is word (j & 1) of block c0 + j / 2. */
TN_CORE tn_core_pair tn_core_block(tn_u64 c, tn_core_key k, tn_u32 rounds)
{
    return tn_core_tea((tn_u32)c, (tn_u32)(c >> 32), k, rounds);
}

/* The one exact word-to-float conversion: the top 24 bits scaled by 2^-24, so every result is a
 * multiple of 2^-24 in [0, 1) and every such multiple is equally likely. */
TN_CORE float tn_core_u32_to_f32(tn_u32 w)
{
    return (float)(w >> 8) * 5.9604644775390625e-08f /* 2^-24 */;
}

/* ---- noise ------------------------------------------------------------------------------- */

/* Perlin's quintic fade 6t^5 - 15t^4 + 10t^3, written in Horner form; exact order matters. */
TN_CORE float tn_core_fade(float t)
{
    return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

TN_CORE float tn_core_lerp(float a, float b, float t)
{
    return a + t * (b - a);
}

/* Lattice index of a coordinate: floor, as a wrapping 32-bit integer. Coordinates beyond
 * +-2^62 (and NaN) map to cell 0; float coordinates that large have no fractional part anyway. */
TN_CORE tn_u32 tn_core_cell(float fl)
{
    if (!(fl > -4611686018427387904.0f && fl < 4611686018427387904.0f)) /* 2^62 */
        return 0u;
    return (tn_u32)(tn_i64)fl;
}

/* The offset of a coordinate inside its cell, x - floor(x). A non-finite coordinate gives NaN
 * here, and NaN's sign and payload are not the same on every backend, so it becomes 0: such a
 * coordinate samples the lattice point of cell 0, where gradient noise is 0. */
TN_CORE float tn_core_frac(float x, float fl)
{
    float t = x - fl;
    return (t == t) ? t : 0.0f;
}

/* The cell index reduced modulo a tiling period (0 = no tiling); the neighbour is (i + 1) mod p. */
TN_CORE tn_u32 tn_core_wrap(tn_u32 cell, tn_u32 period)
{
    tn_i32 c = (tn_i32)cell;
    tn_i32 m;
    if (period == 0u)
        return cell;
    m = (tn_i32)((tn_i64)c % (tn_i64)period);
    if (m < 0)
        m += (tn_i32)period;
    return (tn_u32)m;
}

TN_CORE tn_u32 tn_core_next(tn_u32 cell, tn_u32 period)
{
    tn_u32 n = cell + 1u;
    return (period != 0u && n == period) ? 0u : n;
}

/* Hash of a 2D lattice point: the second word of one TEA encryption of (x, y). The second word
 * has had one more half-round of mixing than the first; at the 4 rounds noise uses, the first
 * word still shows runs along lattice rows that the eye picks out as streaks. */
TN_CORE tn_u32 tn_core_hash2(tn_u32 x, tn_u32 y, tn_core_key k, tn_u32 rounds)
{
    return tn_core_tea(x, y, k, rounds).y;
}

/* Hash of a 3D lattice point: z enters the key's third word, so slice z = 0 is the 2D field. */
TN_CORE tn_u32 tn_core_hash3(tn_u32 x, tn_u32 y, tn_u32 z, tn_core_key k, tn_u32 rounds)
{
    k.k2 += z;
    return tn_core_tea(x, y, k, rounds).y;
}

/* Octave o of fBm uses its own key, so octaves are independent fields (no shared zero at the
 * origin). Octave 0 uses the key itself. */
TN_CORE tn_core_key tn_core_octave_key(tn_core_key k, tn_u32 octave)
{
    k.k3 += octave * TN_CORE_DELTA;
    return k;
}

/* 2D gradients: the four diagonals (+-1, +-1) and the four axes, picked by the top three bits.
 * Each |g . d| <= |dx| + |dy|, which bounds 2D gradient noise to [-1, 1]. */
TN_CORE float tn_core_grad2_x(tn_u32 h)
{
    tn_u32 g = h >> 29;
    if (g >= 6u)
        return 0.0f;
    return (g & 1u) ? -1.0f : 1.0f;
}

TN_CORE float tn_core_grad2_y(tn_u32 h)
{
    tn_u32 g = h >> 29;
    if (g == 4u || g == 5u)
        return 0.0f;
    if (g >= 6u)
        return (g & 1u) ? -1.0f : 1.0f;
    return (g & 2u) ? -1.0f : 1.0f;
}

TN_CORE float tn_core_dot2(tn_u32 h, float dx, float dy)
{
    return tn_core_grad2_x(h) * dx + tn_core_grad2_y(h) * dy;
}

/* 3D gradients: the twelve cube edge directions of improved noise (four repeated to make
 * sixteen), picked by the top four bits. */
TN_CORE float tn_core_dot3(tn_u32 h, float dx, float dy, float dz)
{
    tn_u32 g = h >> 28;
    float u = (g < 8u) ? dx : dy;
    float v = (g < 4u) ? dy : ((g == 12u || g == 14u) ? dx : dz);
    return ((g & 1u) ? -u : u) + ((g & 2u) ? -v : v);
}

/* 3D noise is scaled by 2/3 so that, like 2D, it is guaranteed to lie in [-1, 1]
 * (|g . d| <= |dx| + |dy| + |dz| bounds the unscaled value by 3/2). */
#define TN_CORE_SCALE3 0.6666667f

/* White noise: one hash per integer cell, mapped to [-1, 1). */
TN_CORE float tn_core_white2(float x, float y, tn_core_key k, tn_u32 rounds, tn_u32 period)
{
    float fx = tn_core_floorf(x), fy = tn_core_floorf(y);
    tn_u32 ix = tn_core_wrap(tn_core_cell(fx), period);
    tn_u32 iy = tn_core_wrap(tn_core_cell(fy), period);
    return tn_core_u32_to_f32(tn_core_hash2(ix, iy, k, rounds)) * 2.0f - 1.0f;
}

TN_CORE float tn_core_white3(float x, float y, float z, tn_core_key k, tn_u32 rounds,
                             tn_u32 period)
{
    float fx = tn_core_floorf(x), fy = tn_core_floorf(y), fz = tn_core_floorf(z);
    tn_u32 ix = tn_core_wrap(tn_core_cell(fx), period);
    tn_u32 iy = tn_core_wrap(tn_core_cell(fy), period);
    tn_u32 iz = tn_core_wrap(tn_core_cell(fz), period);
    return tn_core_u32_to_f32(tn_core_hash3(ix, iy, iz, k, rounds)) * 2.0f - 1.0f;
}

/* The interpolation step of 2D gradient noise, given the four corner hashes, the offsets inside
 * the cell and their fades. Batch code computes the inputs once per cell, row or column and
 * calls this per sample, so it is bit-identical to the point function. */
TN_CORE float tn_core_gradient2_mix(tn_u32 h00, tn_u32 h10, tn_u32 h01, tn_u32 h11, float tx,
                                    float ty, float u, float v)
{
    float n00 = tn_core_dot2(h00, tx, ty);
    float n10 = tn_core_dot2(h10, tx - 1.0f, ty);
    float n01 = tn_core_dot2(h01, tx, ty - 1.0f);
    float n11 = tn_core_dot2(h11, tx - 1.0f, ty - 1.0f);
    return tn_core_lerp(tn_core_lerp(n00, n10, u), tn_core_lerp(n01, n11, u), v);
}

/* 2D gradient noise in the style of Perlin's improved noise, in [-1, 1]; 0 on lattice points. */
TN_CORE float tn_core_gradient2(float x, float y, tn_core_key k, tn_u32 rounds, tn_u32 period)
{
    float fx = tn_core_floorf(x), fy = tn_core_floorf(y);
    float tx = tn_core_frac(x, fx), ty = tn_core_frac(y, fy);
    tn_u32 x0 = tn_core_wrap(tn_core_cell(fx), period), x1 = tn_core_next(x0, period);
    tn_u32 y0 = tn_core_wrap(tn_core_cell(fy), period), y1 = tn_core_next(y0, period);
    return tn_core_gradient2_mix(tn_core_hash2(x0, y0, k, rounds), tn_core_hash2(x1, y0, k, rounds),
                                 tn_core_hash2(x0, y1, k, rounds), tn_core_hash2(x1, y1, k, rounds),
                                 tx, ty, tn_core_fade(tx), tn_core_fade(ty));
}

/* The interpolation step of 3D gradient noise from its eight corner hashes (hXYZ, 0 = lower
 * corner), the offsets inside the cell and their fades; shared by point and batch code. */
TN_CORE float tn_core_gradient3_mix(tn_u32 h000, tn_u32 h100, tn_u32 h010, tn_u32 h110,
                                    tn_u32 h001, tn_u32 h101, tn_u32 h011, tn_u32 h111,
                                    float tx, float ty, float tz, float u, float v, float w)
{
    float sx = tx - 1.0f, sy = ty - 1.0f, sz = tz - 1.0f;
    float a = tn_core_lerp(tn_core_dot3(h000, tx, ty, tz), tn_core_dot3(h100, sx, ty, tz), u);
    float b = tn_core_lerp(tn_core_dot3(h010, tx, sy, tz), tn_core_dot3(h110, sx, sy, tz), u);
    float c = tn_core_lerp(tn_core_dot3(h001, tx, ty, sz), tn_core_dot3(h101, sx, ty, sz), u);
    float d = tn_core_lerp(tn_core_dot3(h011, tx, sy, sz), tn_core_dot3(h111, sx, sy, sz), u);
    return tn_core_lerp(tn_core_lerp(a, b, v), tn_core_lerp(c, d, v), w) * TN_CORE_SCALE3;
}

/* 3D gradient noise (improved-noise gradients), scaled into [-1, 1]. */
TN_CORE float tn_core_gradient3(float x, float y, float z, tn_core_key k, tn_u32 rounds,
                                tn_u32 period)
{
    float fx = tn_core_floorf(x), fy = tn_core_floorf(y), fz = tn_core_floorf(z);
    float tx = tn_core_frac(x, fx), ty = tn_core_frac(y, fy), tz = tn_core_frac(z, fz);
    tn_u32 x0 = tn_core_wrap(tn_core_cell(fx), period), x1 = tn_core_next(x0, period);
    tn_u32 y0 = tn_core_wrap(tn_core_cell(fy), period), y1 = tn_core_next(y0, period);
    tn_u32 z0 = tn_core_wrap(tn_core_cell(fz), period), z1 = tn_core_next(z0, period);
    return tn_core_gradient3_mix(
        tn_core_hash3(x0, y0, z0, k, rounds), tn_core_hash3(x1, y0, z0, k, rounds),
        tn_core_hash3(x0, y1, z0, k, rounds), tn_core_hash3(x1, y1, z0, k, rounds),
        tn_core_hash3(x0, y0, z1, k, rounds), tn_core_hash3(x1, y0, z1, k, rounds),
        tn_core_hash3(x0, y1, z1, k, rounds), tn_core_hash3(x1, y1, z1, k, rounds), tx, ty, tz,
        tn_core_fade(tx), tn_core_fade(ty), tn_core_fade(tz));
}

/* fBm parameters shared by host and devices. norm is 1 / (sum of octave amplitudes), computed
 * once on the host (tn_core_fbm_make) and passed in, because devices may divide inexactly. */
typedef struct tn_core_fbm {
    tn_u32 octaves;
    float lacunarity;
    float gain;
    float norm;
    tn_u32 period;     /* period of octave 0; octave o tiles with period * lacunarity^o */
    tn_u32 period_mul; /* lacunarity as an integer when tiling, else 0 */
} tn_core_fbm;

#if !defined(__OPENCL_VERSION__)
/* The fBm block for these parameters, as the library makes it (host code only: its one division
 * is correctly rounded there). The amplitudes 1, gain, gain^2, ... are summed in float and norm
 * is 1.0f / sum; with tiling (period > 0) the lacunarity must be a whole number. */
static inline tn_core_fbm tn_core_fbm_make(tn_u32 octaves, float lacunarity, float gain,
                                           tn_u32 period)
{
    tn_core_fbm f;
    float total = 0.0f, amp = 1.0f;
    tn_u32 o;
    for (o = 0u; o < octaves; o++) {
        total += amp;
        amp *= gain;
    }
    f.octaves = octaves;
    f.lacunarity = lacunarity;
    f.gain = gain;
    f.norm = 1.0f / total;
    f.period = period;
    f.period_mul = period ? (tn_u32)lacunarity : 0u;
    return f;
}
#endif

/* fBm: sum over octaves o of gain^o * noise(lacunarity^o * p) under octave o's key, times norm,
 * so the result stays in [-1, 1]. dims is 2 or 3. */
TN_CORE float tn_core_fbm_eval(float x, float y, float z, tn_u32 dims, tn_core_key k,
                               tn_u32 rounds, tn_core_fbm f)
{
    float sum = 0.0f, amp = 1.0f, freq = 1.0f;
    tn_u32 period = f.period;
    tn_u32 o;
    for (o = 0u; o < f.octaves; o++) {
        tn_core_key ko = tn_core_octave_key(k, o);
        float n = (dims == 3u) ? tn_core_gradient3(x * freq, y * freq, z * freq, ko, rounds, period)
                               : tn_core_gradient2(x * freq, y * freq, ko, rounds, period);
        sum += amp * n;
        amp *= f.gain;
        freq *= f.lacunarity;
        period *= f.period_mul;
    }
    return sum * f.norm;
}

#endif /* TN_CORE_H */
