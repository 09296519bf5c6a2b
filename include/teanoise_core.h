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
 * Integer results (TEA, keys, stream words, hashes) need neither. On a C host the noise
 * functions call floorf: link the maths library (-lm).
 *
 * The noise functions' bits are part of teanoise's version: they stay the same within a minor
 * version (TN_CORE_VERSION, equal to teanoise.h's TN_VERSION_NUMBER of the release whose bits
 * these are) and a change of them bumps it. Nothing here allocates, prints or touches memory
 * other than its arguments.
 */
#ifndef TN_CORE_H
#define TN_CORE_H

#define TN_CORE_VERSION 200 /* 0.2.x */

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

/* ---- noise: shared lattice helpers and the classic (0.1) gradient noise ------------------ */
/* The classic functions (the 8-gradient 2D set, Perlin's cube edges, separable fade) are the
 * 0.1 noise, kept bit for bit because the fog renderer (lib/fog/) builds its density from them:
 * tn_core_gradient2_mix, tn_core_fbm_eval and friends. The library's noise kinds are below,
 * under "noise kinds". */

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
    return isnan(t) ? 0.0f : t;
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

/* Classic 2D gradient noise in the style of Perlin's improved noise, in [-1, 1]; 0 on lattice
 * points. */
TN_CORE float tn_core_gradient2_classic(float x, float y, tn_core_key k, tn_u32 rounds,
                                        tn_u32 period)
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

/* Classic 3D gradient noise (improved-noise gradients), scaled into [-1, 1]. */
TN_CORE float tn_core_gradient3_classic(float x, float y, float z, tn_core_key k, tn_u32 rounds,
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

/* A noise value with its analytic partial derivatives (2D noise leaves dz 0). */
typedef struct tn_core_deriv {
    float v, dx, dy, dz;
} tn_core_deriv;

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
/* The norm of a sum of octaves (host code only: its one division is correctly rounded there):
 * the amplitudes 1, gain, gain^2, ... summed in float, then 1.0f / sum. */
static inline float tn_core_octave_norm(tn_u32 octaves, float gain)
{
    float total = 0.0f, amp = 1.0f;
    tn_u32 o;
    for (o = 0u; o < octaves; o++) {
        total += amp;
        amp *= gain;
    }
    return 1.0f / total;
}

/* The fBm block for these parameters, as the library makes it (host code only); with tiling
 * (period > 0) the lacunarity must be a whole number. */
static inline tn_core_fbm tn_core_fbm_make(tn_u32 octaves, float lacunarity, float gain,
                                           tn_u32 period)
{
    tn_core_fbm f;
    f.octaves = octaves;
    f.lacunarity = lacunarity;
    f.gain = gain;
    f.norm = tn_core_octave_norm(octaves, gain);
    f.period = period;
    f.period_mul = period ? (tn_u32)lacunarity : 0u;
    return f;
}
#endif

/* Classic fBm (the fog's): sum over octaves o of gain^o * classic gradient noise(lacunarity^o *
 * p) under octave o's key, times norm, so the result stays in [-1, 1]. dims is 2 or 3. */
TN_CORE float tn_core_fbm_eval(float x, float y, float z, tn_u32 dims, tn_core_key k,
                               tn_u32 rounds, tn_core_fbm f)
{
    float sum = 0.0f, amp = 1.0f, freq = 1.0f;
    tn_u32 period = f.period;
    tn_u32 o;
    for (o = 0u; o < f.octaves; o++) {
        tn_core_key ko = tn_core_octave_key(k, o);
        float n = (dims == 3u)
                      ? tn_core_gradient3_classic(x * freq, y * freq, z * freq, ko, rounds, period)
                      : tn_core_gradient2_classic(x * freq, y * freq, ko, rounds, period);
        sum += amp * n;
        amp *= f.gain;
        freq *= f.lacunarity;
        period *= f.period_mul;
    }
    return sum * f.norm;
}

/* ---- exact float helpers (bit reinterpretation, square root; used by cellular noise and
 * the distributions below) ---- */
#if defined(__OPENCL_VERSION__)
#if defined(cl_khr_fp64)
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#define TN_CORE_HAVE_F64 1
#else
#define TN_CORE_HAVE_F64 0
#endif
#define tn_core_f32_bits(x) as_uint(x)
#define tn_core_f32_of(u) as_float(u)
#if TN_CORE_HAVE_F64
#define tn_core_f64_bits(x) as_ulong(x)
#define tn_core_f64_of(u) as_double(u)
#endif
#else
#include <string.h>
#define TN_CORE_HAVE_F64 1
TN_CORE tn_u32 tn_core_f32_bits(float x)
{
    tn_u32 u;
    memcpy(&u, &x, sizeof u);
    return u;
}
TN_CORE float tn_core_f32_of(tn_u32 u)
{
    float x;
    memcpy(&x, &u, sizeof x);
    return x;
}
TN_CORE tn_u64 tn_core_f64_bits(double x)
{
    tn_u64 u;
    memcpy(&u, &x, sizeof u);
    return u;
}
TN_CORE double tn_core_f64_of(tn_u64 u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}
#endif

/* Square root of a finite a >= 0 (zero or normal): 1/sqrt(a) from the bit-level seed
 * 0x5F375A86 and two Newton steps (relative error below 5e-6), s = a * y, then one correction
 * s + (y / 2)(a - s s), which squares the error. sqrt(0) = 0. */
TN_CORE float tn_core_sqrt_f32(float a)
{
    float y = tn_core_f32_of(0x5F375A86u - (tn_core_f32_bits(a) >> 1));
    float h = 0.5f * a, s;
    y = y * (1.5f - h * y * y);
    y = y * (1.5f - h * y * y);
    s = a * y;
    return s + 0.5f * y * (a - s * s);
}

/* ---- noise kinds ------------------------------------------------------------------------- */
/* Every noise kind of the library, as teanoise.h's "noise, exactly" block specifies it. A base
 * kind maps (dims, x, y, z, w) and a tn_core_base (key, rounds, per-axis tiling periods and
 * lattice cell offsets) to a value in [-1, 1]; tn_core_noise_base() is the one switch over the
 * kinds, and fractals (tn_core_fractal_eval) and domain warp (tn_core_noise_eval) are written
 * over it, so they work for every kind, including kinds added to that switch later.
 *
 * Adding a kind: its point function here (same tn_core_base argument), one case in
 * tn_core_noise_base() (and tn_core_noise_base_d() if it has derivatives), TN_CORE_KIND_*
 * equal to its tn_noise_kind value; the library then offers it everywhere (fill, OpenCL,
 * fractals, warp), with a point-by-point batch fill until it adds a row kernel. */

/* Base kinds, equal to tn_noise_kind (TN_NOISE_FBM = 2 is gradient noise with the fBm fractal,
 * not a base kind). */
#define TN_CORE_KIND_WHITE 0u
#define TN_CORE_KIND_GRADIENT 1u
#define TN_CORE_KIND_VALUE 3u
#define TN_CORE_KIND_SIMPLEX 4u
#define TN_CORE_KIND_CELLULAR 5u

/* What a base kind needs besides its coordinates. Axis a is 0 x, 1 y, 2 z, 3 w. */
typedef struct tn_core_base {
    tn_core_key key;
    tn_u32 rounds;
    tn_u32 period[4]; /* tiling period in lattice cells per axis, 0 = none */
    tn_u32 offset[4]; /* lattice cell offset per axis (below period[a] when tiling) */
    /* cellular noise: TN_CORE_CELL_* return, TN_CORE_DIST_* metric, jitter 0..1 */
    tn_u32 cell_ret, cell_metric;
    float cell_jitter;
} tn_core_base;

TN_CORE tn_core_base tn_core_base_make(tn_core_key k, tn_u32 rounds, tn_u32 period)
{
    tn_core_base b;
    int a;
    b.key = k;
    b.rounds = rounds;
    for (a = 0; a < 4; a++) {
        b.period[a] = period;
        b.offset[a] = 0u;
    }
    b.cell_ret = 0u;
    b.cell_metric = 0u;
    b.cell_jitter = 1.0f;
    return b;
}

/* The lattice cell of floor value fl on an axis with cell offset off and tiling period (0 =
 * none): cell(fl) + off, wrapping; when tiling, (cell(fl) mod period + off) mod period with
 * off < period. */
TN_CORE tn_u32 tn_core_lcell_of(tn_u32 c, tn_u32 off, tn_u32 period)
{
    if (period == 0u)
        return c + off;
    c = tn_core_wrap(c, period) + off;
    return c >= period ? c - period : c;
}

TN_CORE tn_u32 tn_core_lcell(float fl, tn_u32 off, tn_u32 period)
{
    return tn_core_lcell_of(tn_core_cell(fl), off, period);
}

/* The lattice hash of every kind: the second word of TEA((x, y), key, rounds), with z added to
 * key word 2 and w to key word 0, then mixed once more, h ^= h >> 16, h *= 0x7FEB352D,
 * h ^= h >> 15: at the few rounds noise uses, TEA's output words of neighbouring lattice points
 * are still correlated (the classic 2D noise's axis streaks), and the multiply spreads them. */
TN_CORE tn_u32 tn_core_lmix(tn_u32 h)
{
    h ^= h >> 16;
    h *= 0x7FEB352Du;
    return h ^ (h >> 15);
}

TN_CORE tn_u32 tn_core_lhash(tn_u32 x, tn_u32 y, tn_u32 z, tn_u32 w, tn_core_key k, tn_u32 rounds)
{
    k.k2 += z;
    k.k0 += w;
    return tn_core_lmix(tn_core_tea(x, y, k, rounds).y);
}

/* A hash as a value in [-1, 1): (h >> 8) * 2^-24 * 2 - 1. */
TN_CORE float tn_core_hash_value(tn_u32 h)
{
    return tn_core_u32_to_f32(h) * 2.0f - 1.0f;
}

/* The cells and offsets of a sample on one axis. */
typedef struct tn_core_axis {
    tn_u32 c0, c1; /* the lower cell and its upper neighbour */
    float t;       /* offset in the cell, x - floor(x) (0 if not finite) */
} tn_core_axis;

TN_CORE tn_core_axis tn_core_axis_of(float x, tn_u32 off, tn_u32 period)
{
    tn_core_axis a;
    float fl = tn_core_floorf(x);
    a.t = tn_core_frac(x, fl);
    a.c0 = tn_core_lcell(fl, off, period);
    a.c1 = tn_core_next(a.c0, period);
    return a;
}

/* White noise: the hash of the sample's cell as a value; dims 2, 3 or 4 (z, w unused below). */
TN_CORE float tn_core_white_at(tn_u32 dims, float x, float y, float z, float w, tn_core_base b)
{
    tn_u32 ix = tn_core_lcell(tn_core_floorf(x), b.offset[0], b.period[0]);
    tn_u32 iy = tn_core_lcell(tn_core_floorf(y), b.offset[1], b.period[1]);
    tn_u32 iz = dims >= 3u ? tn_core_lcell(tn_core_floorf(z), b.offset[2], b.period[2]) : 0u;
    tn_u32 iw = dims >= 4u ? tn_core_lcell(tn_core_floorf(w), b.offset[3], b.period[3]) : 0u;
    return tn_core_hash_value(tn_core_lhash(ix, iy, iz, iw, b.key, b.rounds));
}

TN_CORE float tn_core_white2(float x, float y, tn_core_key k, tn_u32 rounds, tn_u32 period)
{
    return tn_core_white_at(2u, x, y, 0.0f, 0.0f, tn_core_base_make(k, rounds, period));
}

TN_CORE float tn_core_white3(float x, float y, float z, tn_core_key k, tn_u32 rounds,
                             tn_u32 period)
{
    return tn_core_white_at(3u, x, y, z, 0.0f, tn_core_base_make(k, rounds, period));
}

/* ---- value noise: lattice values (tn_core_hash_value), lerped with the quintic fade, x first,
 * then y, z, w. In [-1, 1). */
TN_CORE float tn_core_value2_mix(tn_u32 h00, tn_u32 h10, tn_u32 h01, tn_u32 h11, float u, float v)
{
    return tn_core_lerp(tn_core_lerp(tn_core_hash_value(h00), tn_core_hash_value(h10), u),
                        tn_core_lerp(tn_core_hash_value(h01), tn_core_hash_value(h11), u), v);
}

TN_CORE float tn_core_value_at(tn_u32 dims, float x, float y, float z, float w, tn_core_base b)
{
    tn_core_axis ax = tn_core_axis_of(x, b.offset[0], b.period[0]);
    tn_core_axis ay = tn_core_axis_of(y, b.offset[1], b.period[1]);
    tn_core_axis az, aw;
    float u = tn_core_fade(ax.t), v = tn_core_fade(ay.t), s, q, r[4];
    tn_u32 nz = dims >= 3u ? 2u : 1u, nw = dims >= 4u ? 2u : 1u, iz, iw;
    az.c0 = az.c1 = aw.c0 = aw.c1 = 0u;
    az.t = aw.t = 0.0f;
    if (dims >= 3u)
        az = tn_core_axis_of(z, b.offset[2], b.period[2]);
    if (dims >= 4u)
        aw = tn_core_axis_of(w, b.offset[3], b.period[3]);
    s = tn_core_fade(az.t);
    q = tn_core_fade(aw.t);
    for (iw = 0u; iw < nw; iw++)
        for (iz = 0u; iz < nz; iz++) {
            tn_u32 cz = iz ? az.c1 : az.c0, cw = iw ? aw.c1 : aw.c0;
            r[iw * 2u + iz] = tn_core_value2_mix(
                tn_core_lhash(ax.c0, ay.c0, cz, cw, b.key, b.rounds),
                tn_core_lhash(ax.c1, ay.c0, cz, cw, b.key, b.rounds),
                tn_core_lhash(ax.c0, ay.c1, cz, cw, b.key, b.rounds),
                tn_core_lhash(ax.c1, ay.c1, cz, cw, b.key, b.rounds), u, v);
        }
    if (dims == 2u)
        return r[0];
    if (dims == 3u)
        return tn_core_lerp(r[0], r[1], s);
    return tn_core_lerp(tn_core_lerp(r[0], r[1], s), tn_core_lerp(r[2], r[3], s), q);
}

/* ---- gradient noise. 2D is isotropic: each corner of the sample's cell (no other lattice
 * point is nearer than 1) adds q^4 (g . d), d the sample minus the corner, q = 1 - (d . d)
 * where positive (else 0), g the corner's gradient; the radial falloff has no preferred axis,
 * where the separable fade of classic noise has. The sum is scaled by the reciprocal of its
 * largest possible magnitude, so it lies in [-1, 1]. */

/* 2D gradients: 16 unit vectors at 11.25 + 22.5 k degrees, from the top four bits of the hash:
 * bit 28 picks the pair (cos, sin) of 11.25 (0) or 33.75 degrees (1), bit 29 swaps the two,
 * bits 31 and 30 negate x and y. */
TN_CORE float tn_core_igrad2_x(tn_u32 h)
{
    float a = (h & 0x10000000u) ? 0.831469595f : 0.980785251f;
    float b = (h & 0x10000000u) ? 0.555570245f : 0.195090324f;
    float g = (h & 0x20000000u) ? b : a;
    return (h & 0x80000000u) ? -g : g;
}

TN_CORE float tn_core_igrad2_y(tn_u32 h)
{
    float a = (h & 0x10000000u) ? 0.831469595f : 0.980785251f;
    float b = (h & 0x10000000u) ? 0.555570245f : 0.195090324f;
    float g = (h & 0x20000000u) ? a : b;
    return (h & 0x40000000u) ? -g : g;
}

/* The falloff q^4 of a squared distance: q = 1 - d2, 0 beyond 1; (q * q) * (q * q). */
TN_CORE float tn_core_falloff(float d2)
{
    float q = 1.0f - d2;
    q = q > 0.0f ? q : 0.0f;
    q = q * q;
    return q * q;
}

/* The scale: 1 / max |sum| over the cell (81/256, reached on an edge's middle), rounded
 * down. */
#define TN_CORE_IGRAD2_SCALE 3.16049f

/* One 2D corner's term, q^4 * (gx dx + gy dy), d2 = dx dx + dy dy. */
TN_CORE float tn_core_igrad2_term(tn_u32 h, float dx, float dy)
{
    float d2 = dx * dx + dy * dy;
    return tn_core_falloff(d2) * (tn_core_igrad2_x(h) * dx + tn_core_igrad2_y(h) * dy);
}

/* The sum of the four corners (00 + 10) + (01 + 11), scaled; shared by point and batch code. */
TN_CORE float tn_core_gradient2_sum(tn_u32 h00, tn_u32 h10, tn_u32 h01, tn_u32 h11, float tx,
                                    float ty)
{
    float sx = tx - 1.0f, sy = ty - 1.0f;
    float a = tn_core_igrad2_term(h00, tx, ty) + tn_core_igrad2_term(h10, sx, ty);
    float c = tn_core_igrad2_term(h01, tx, sy) + tn_core_igrad2_term(h11, sx, sy);
    return (a + c) * TN_CORE_IGRAD2_SCALE;
}

/* 3D and 4D gradient noise: each corner of the cell adds W (g . d), W = f(dx) f(dy) f(dz)
 * (f(dw) too in 4D), f(t) = (1 - t^2)^3 (1 - 2 t^2 + 3.5 t^4). The product of f is nearly
 * radial: ln f(t) = -5 t^2 + O(t^6), so W is the Gaussian exp(-5 |d|^2) up to sixth order and
 * the cut-off, and the noise's power spectrum is isotropic in 3D itself, not only in xy slices
 * (issue 15's measure: <= 1.08 in xy, xz and diagonal slices, where the separable fade of
 * classic noise measures 1.2-1.3). f vanishes with its first two derivatives at |t| = 1, so a
 * corner that leaves the sample's cell has faded out to second order (C2 noise), and f > 0
 * inside, so mid-cell samples (|d| = 0.87 in 3D, 1 in 4D) still see every corner (W = 0.028
 * in 3D, 0.0084 in 4D there), where a radial falloff that ends at distance 1 leaves dead spots
 * (0.0039 in 3D, 0 in 4D). The windows are per axis, so batch code makes them once per
 * column, row or slice. */

TN_CORE float tn_core_sgn(tn_u32 h, tn_u32 bit, float d)
{
    return (h & bit) ? -d : d;
}

/* The window f(t) of an offset from its square d2 = t * t: o = 1 - d2,
 * ((o * o) * o) * ((3.5 d2 - 2) d2 + 1). */
TN_CORE float tn_core_win(float d2)
{
    float o = 1.0f - d2;
    return ((o * o) * o) * ((3.5f * d2 - 2.0f) * d2 + 1.0f);
}

/* f'(t) = 2 t (1 - t^2)^2 ((1 - t^2) (7 t^2 - 2) - 3 P), P = (3.5 t^2 - 2) t^2 + 1:
 * ((2 t) (o * o)) (o (7 d2 - 2) - 3 P). */
TN_CORE float tn_core_win_d(float t)
{
    float d2 = t * t, o = 1.0f - d2;
    float p = (3.5f * d2 - 2.0f) * d2 + 1.0f;
    return ((2.0f * t) * (o * o)) * (o * (7.0f * d2 - 2.0f) - 3.0f * p);
}

/* 3D gradients: Perlin's twelve cube edges, each equally likely and independent of the signs:
 * the pair of axes p = ((h & 0x0FFFFFFF) * 3) >> 28 (0: x, y; 1: y, z; 2: x, z), bit 31
 * negating the pair's first offset, bit 30 the second; the dot product is first + second. The
 * mean gradient is 0 and the second moments are equal and uncorrelated, all the spectrum asks
 * of a gradient set. */
TN_CORE tn_u32 tn_core_edge3(tn_u32 h)
{
    return ((h & 0x0FFFFFFFu) * 3u) >> 28;
}

TN_CORE float tn_core_dot3e(tn_u32 h, float dx, float dy, float dz)
{
    tn_u32 p = tn_core_edge3(h);
    float u = p == 1u ? dy : dx;
    float v = p == 0u ? dy : dz;
    return tn_core_sgn(h, 0x80000000u, u) + tn_core_sgn(h, 0x40000000u, v);
}

/* 4D gradients: the 32 vectors with one 0 and three +-1: the zero axis (h >> 27) & 3, bits 31,
 * 30, 29 negating the other three offsets in x, y, z, w order; (first + second) + third. */
TN_CORE float tn_core_dot4(tn_u32 h, float dx, float dy, float dz, float dw)
{
    tn_u32 z = (h >> 27) & 3u;
    float a = z == 0u ? dy : dx;
    float b = z <= 1u ? dz : dy;
    float c = z <= 2u ? dw : dz;
    return (tn_core_sgn(h, 0x80000000u, a) + tn_core_sgn(h, 0x40000000u, b)) +
           tn_core_sgn(h, 0x20000000u, c);
}

/* The corner hash of 3D and 4D gradient noise: the 2D lattice hash of (x, y ^ z' ^ w'),
 * z' = z * 0x9E3779B9 and w' = w * 0x85EBCA6B (wrapping). z and w go into TEA's input, not
 * into its key as tn_core_lhash has them: at 4 rounds the hashes under neighbouring keys are
 * correlated, which showed as streaks along z (anisotropy 1.15 in an xz plane, 1.07 here). */
TN_CORE tn_u32 tn_core_ghash(tn_u32 x, tn_u32 y, tn_u32 z, tn_u32 w, tn_core_base b)
{
    return tn_core_lhash(x, y ^ (z * 0x9E3779B9u) ^ (w * 0x85EBCA6Bu), 0u, 0u, b.key, b.rounds);
}

/* 1 / the largest possible magnitude, rounded down, so both lie in [-1, 1]: every corner's
 * gradient the best aligned one, the largest sum of W (the two, in 4D three, largest |d|
 * components) over the corners, found numerically: 0.4093740 at (0, 0.2992, 0.2992) in 3D,
 * 0.4879306 at (0, 0.2403, 0.2403, 0.2403) in 4D (and their mirror images). */
#define TN_CORE_GRAD3_SCALE 2.4427f
#define TN_CORE_GRAD4_SCALE 2.0494f

/* The windows of one axis: w0 = f(t) for the lower corner, w1 = f(t - 1) for the upper. */
typedef struct tn_core_wins {
    float w0, w1;
} tn_core_wins;

TN_CORE tn_core_wins tn_core_wins_of(float t)
{
    tn_core_wins r;
    float s = t - 1.0f;
    r.w0 = tn_core_win(t * t);
    r.w1 = tn_core_win(s * s);
    return r;
}

/* The 3D sum from the eight corner hashes h[i] (corner bits x = 1, y = 2, z = 4), the offsets,
 * the windows of each axis, unscaled; shared by point and batch code. With d4 set it is one
 * half of the 4D sum (the corners' w offset dw, 4D gradients). Along x a = x0 * d000 +
 * x1 * d100 (b, c, d for the other three x edges), then e = y0 * a + y1 * b,
 * f = y0 * c + y1 * d, then z0 * e + z1 * f. */
TN_CORE float tn_core_gradient3_wsum(const tn_u32 h[8], float tx, float ty, float tz,
                                     tn_core_wins x, tn_core_wins y, tn_core_wins z, tn_u32 d4,
                                     float dw)
{
    float sx = tx - 1.0f, sy = ty - 1.0f, sz = tz - 1.0f, a, b, c, d;
    if (!d4) {
        a = x.w0 * tn_core_dot3e(h[0], tx, ty, tz) + x.w1 * tn_core_dot3e(h[1], sx, ty, tz);
        b = x.w0 * tn_core_dot3e(h[2], tx, sy, tz) + x.w1 * tn_core_dot3e(h[3], sx, sy, tz);
        c = x.w0 * tn_core_dot3e(h[4], tx, ty, sz) + x.w1 * tn_core_dot3e(h[5], sx, ty, sz);
        d = x.w0 * tn_core_dot3e(h[6], tx, sy, sz) + x.w1 * tn_core_dot3e(h[7], sx, sy, sz);
    } else {
        a = x.w0 * tn_core_dot4(h[0], tx, ty, tz, dw) + x.w1 * tn_core_dot4(h[1], sx, ty, tz, dw);
        b = x.w0 * tn_core_dot4(h[2], tx, sy, tz, dw) + x.w1 * tn_core_dot4(h[3], sx, sy, tz, dw);
        c = x.w0 * tn_core_dot4(h[4], tx, ty, sz, dw) + x.w1 * tn_core_dot4(h[5], sx, ty, sz, dw);
        d = x.w0 * tn_core_dot4(h[6], tx, sy, sz, dw) + x.w1 * tn_core_dot4(h[7], sx, sy, sz, dw);
    }
    return z.w0 * (y.w0 * a + y.w1 * b) + z.w1 * (y.w0 * c + y.w1 * d);
}

TN_CORE float tn_core_gradient_at(tn_u32 dims, float x, float y, float z, float w,
                                  tn_core_base b)
{
    tn_core_axis ax = tn_core_axis_of(x, b.offset[0], b.period[0]);
    tn_core_axis ay = tn_core_axis_of(y, b.offset[1], b.period[1]);
    tn_core_axis az, aw;
    tn_core_wins wx, wy, wz, ww;
    tn_u32 h[8];
    float hw[2];
    tn_u32 iw, i;
    if (dims == 2u)
        return tn_core_gradient2_sum(tn_core_lhash(ax.c0, ay.c0, 0u, 0u, b.key, b.rounds),
                                     tn_core_lhash(ax.c1, ay.c0, 0u, 0u, b.key, b.rounds),
                                     tn_core_lhash(ax.c0, ay.c1, 0u, 0u, b.key, b.rounds),
                                     tn_core_lhash(ax.c1, ay.c1, 0u, 0u, b.key, b.rounds), ax.t,
                                     ay.t);
    az = tn_core_axis_of(z, b.offset[2], b.period[2]);
    aw.c0 = aw.c1 = 0u;
    aw.t = 0.0f;
    if (dims >= 4u)
        aw = tn_core_axis_of(w, b.offset[3], b.period[3]);
    wx = tn_core_wins_of(ax.t);
    wy = tn_core_wins_of(ay.t);
    wz = tn_core_wins_of(az.t);
    for (iw = 0u; iw < (dims >= 4u ? 2u : 1u); iw++) {
        tn_u32 cw = iw ? aw.c1 : aw.c0;
        for (i = 0u; i < 8u; i++)
            h[i] = tn_core_ghash((i & 1u) ? ax.c1 : ax.c0, (i & 2u) ? ay.c1 : ay.c0,
                                 (i & 4u) ? az.c1 : az.c0, cw, b);
        if (dims == 3u)
            return tn_core_gradient3_wsum(h, ax.t, ay.t, az.t, wx, wy, wz, 0u, 0.0f) *
                   TN_CORE_GRAD3_SCALE;
        hw[iw] = tn_core_gradient3_wsum(h, ax.t, ay.t, az.t, wx, wy, wz, 1u,
                                        iw ? aw.t - 1.0f : aw.t);
    }
    ww = tn_core_wins_of(aw.t);
    return (ww.w0 * hw[0] + ww.w1 * hw[1]) * TN_CORE_GRAD4_SCALE;
}

TN_CORE float tn_core_gradient2(float x, float y, tn_core_key k, tn_u32 rounds, tn_u32 period)
{
    return tn_core_gradient_at(2u, x, y, 0.0f, 0.0f, tn_core_base_make(k, rounds, period));
}

TN_CORE float tn_core_gradient3(float x, float y, float z, tn_core_key k, tn_u32 rounds,
                                tn_u32 period)
{
    return tn_core_gradient_at(3u, x, y, z, 0.0f, tn_core_base_make(k, rounds, period));
}

/* Analytic derivatives of gradient noise (2D and 3D); the value is tn_core_gradient_at's, bit
 * for bit. 2D: per corner, d/dx of q^4 (g . d) is q^4 g_x - (8 q^3 (g . d)) d_x (q before
 * squaring, 0 beyond 1), summed as the value and scaled by the same factor. 3D: the product
 * rule along the sums of tn_core_gradient3_wsum: each step w0 A + w1 B along axis k gives
 * w0 dA + w1 dB + (w0' A + w1' B) for d/dk and w0 dA + w1 dB for the other axes (the corners'
 * dot products have the gradient as their derivatives), w' = tn_core_win_d of the corner's
 * offset; then the scale. */

/* One windowed step with its derivatives: a value and d/dx, d/dy, d/dz. */
TN_CORE tn_core_deriv tn_core_wsum_d(tn_core_deriv a, tn_core_deriv b, tn_core_wins w,
                                     tn_core_wins dw, tn_u32 axis)
{
    tn_core_deriv r;
    float e = dw.w0 * a.v + dw.w1 * b.v;
    r.v = w.w0 * a.v + w.w1 * b.v;
    r.dx = w.w0 * a.dx + w.w1 * b.dx;
    r.dy = w.w0 * a.dy + w.w1 * b.dy;
    r.dz = w.w0 * a.dz + w.w1 * b.dz;
    if (axis == 0u)
        r.dx = r.dx + e;
    else if (axis == 1u)
        r.dy = r.dy + e;
    else
        r.dz = r.dz + e;
    return r;
}

TN_CORE tn_core_wins tn_core_wins_d(float t)
{
    tn_core_wins r;
    r.w0 = tn_core_win_d(t);
    r.w1 = tn_core_win_d(t - 1.0f);
    return r;
}

TN_CORE tn_core_deriv tn_core_gradient_d(tn_u32 dims, float x, float y, float z, tn_core_base b)
{
    tn_core_axis ax = tn_core_axis_of(x, b.offset[0], b.period[0]);
    tn_core_axis ay = tn_core_axis_of(y, b.offset[1], b.period[1]);
    tn_core_axis az;
    tn_core_deriv r, c[8];
    tn_u32 i;
    if (dims == 3u) {
        tn_core_wins ws, wd; /* one axis's windows and their derivatives */
        az = tn_core_axis_of(z, b.offset[2], b.period[2]);
        for (i = 0u; i < 8u; i++) {
            float dx = (i & 1u) ? ax.t - 1.0f : ax.t, dy = (i & 2u) ? ay.t - 1.0f : ay.t;
            float dz = (i & 4u) ? az.t - 1.0f : az.t;
            tn_u32 h = tn_core_ghash((i & 1u) ? ax.c1 : ax.c0, (i & 2u) ? ay.c1 : ay.c0,
                                     (i & 4u) ? az.c1 : az.c0, 0u, b);
            tn_u32 p = tn_core_edge3(h);
            float s1 = (h & 0x80000000u) ? -1.0f : 1.0f, s2 = (h & 0x40000000u) ? -1.0f : 1.0f;
            c[i].v = tn_core_dot3e(h, dx, dy, dz);
            c[i].dx = p == 1u ? 0.0f : s1;
            c[i].dy = p == 0u ? s2 : (p == 1u ? s1 : 0.0f);
            c[i].dz = p == 0u ? 0.0f : s2;
        }
        ws = tn_core_wins_of(ax.t);
        wd = tn_core_wins_d(ax.t);
        for (i = 0u; i < 4u; i++)
            c[i] = tn_core_wsum_d(c[2u * i], c[2u * i + 1u], ws, wd, 0u);
        ws = tn_core_wins_of(ay.t);
        wd = tn_core_wins_d(ay.t);
        for (i = 0u; i < 2u; i++)
            c[i] = tn_core_wsum_d(c[2u * i], c[2u * i + 1u], ws, wd, 1u);
        r = tn_core_wsum_d(c[0], c[1], tn_core_wins_of(az.t), tn_core_wins_d(az.t), 2u);
        r.v = r.v * TN_CORE_GRAD3_SCALE;
        r.dx = r.dx * TN_CORE_GRAD3_SCALE;
        r.dy = r.dy * TN_CORE_GRAD3_SCALE;
        r.dz = r.dz * TN_CORE_GRAD3_SCALE;
        return r;
    }
    {
        float v[4], gx[4], gy[4];
        for (i = 0u; i < 4u; i++) {
            float dx = (i & 1u) ? ax.t - 1.0f : ax.t, dy = (i & 2u) ? ay.t - 1.0f : ay.t;
            tn_u32 h = tn_core_lhash((i & 1u) ? ax.c1 : ax.c0, (i & 2u) ? ay.c1 : ay.c0, 0u, 0u,
                                     b.key, b.rounds);
            float ex = tn_core_igrad2_x(h), ey = tn_core_igrad2_y(h);
            float d2 = dx * dx + dy * dy, dot = ex * dx + ey * dy;
            float q = 1.0f - d2, qq, q4, k;
            q = q > 0.0f ? q : 0.0f;
            qq = q * q;
            q4 = qq * qq;
            k = 8.0f * (qq * q) * dot;
            v[i] = q4 * dot;
            gx[i] = q4 * ex - k * dx;
            gy[i] = q4 * ey - k * dy;
        }
        r.v = ((v[0] + v[1]) + (v[2] + v[3])) * TN_CORE_IGRAD2_SCALE;
        r.dx = ((gx[0] + gx[1]) + (gx[2] + gx[3])) * TN_CORE_IGRAD2_SCALE;
        r.dy = ((gy[0] + gy[1]) + (gy[2] + gy[3])) * TN_CORE_IGRAD2_SCALE;
        r.dz = 0.0f;
        return r;
    }
}

/* ---- simplex noise ----------------------------------------------------------------------- */
/* Simplex noise on the skewed simplex lattice (the lattice of OpenSimplex2's 2D noise and of
 * Gustavson's 3D and 4D simplex noise), with the kernel (0.5 - |d|^2)^4 around each of the
 * n + 1 corners of the simplex that holds the sample. 0.5 is the largest squared radius at
 * which every lattice point outside that simplex is farther than the kernel reaches, so the
 * noise is continuous (C^3) everywhere. Corner hashes are the lattice hash of every kind
 * (tn_core_lhash, mixed: TEA's words of diagonal neighbours, which the simplex corners are,
 * would line up the gradients otherwise). Coordinates are skewed to s = p + (p.1) F, the cell is
 * floor(s), the corners are ordered by ranking the fractional parts, and each corner's offset
 * d is unskewed back. Gradients come from the corners' lattice hashes: 2D 32 unit directions
 * (every 11.25 degrees: no axis bias), 3D the twelve cube edges, equally likely
 * (tn_core_sdot3), 4D the 32 tesseract edges (+-1, +-1, +-1, 0): in each dimension the
 * gradients' covariance is a multiple of the identity, so the power spectrum is isotropic (in
 * every slice too; the kernel is radial and the gradients independent, so the lattice's
 * orientation does not enter it). The sum is scaled into [-1, 1] by TN_CORE_SIMPLEX_S*,
 * 0.9995 / (the largest possible sum: every corner's gradient the best aligned one, found by
 * numerical maximisation over the simplex). The skewed lattice does not tile with a period per
 * axis, and a whole-cell offset of the grid is no lattice vector of it, so simplex noise takes
 * neither (tn_core_base's periods and offsets are ignored; the library rejects them). */
#define TN_CORE_SIMPLEX_F2 0.366025403784f /* (sqrt(3) - 1) / 2 */
#define TN_CORE_SIMPLEX_G2 0.211324865405f /* (3 - sqrt(3)) / 6 */
#define TN_CORE_SIMPLEX_F3 0.333333333333f /* 1 / 3 */
#define TN_CORE_SIMPLEX_G3 0.166666666667f /* 1 / 6 */
#define TN_CORE_SIMPLEX_F4 0.309016994375f /* (sqrt(5) - 1) / 4 */
#define TN_CORE_SIMPLEX_G4 0.138196601125f /* (5 - sqrt(5)) / 20 */
#define TN_CORE_SIMPLEX_S2 99.15f          /* 0.9995 / 0.0100802 */
#define TN_CORE_SIMPLEX_S3 76.84f          /* 0.9995 / 0.0130072 */
#define TN_CORE_SIMPLEX_S4 62.74f          /* 0.9995 / 0.0159292 */

/* cos(j * 11.25 degrees) for j in 0..7. */
TN_CORE float tn_core_cos32(tn_u32 j)
{
    return (j & 4u) ? ((j & 2u) ? ((j & 1u) ? 0.195090322f : 0.382683432f)
                                : ((j & 1u) ? 0.555570233f : 0.707106781f))
                    : ((j & 2u) ? ((j & 1u) ? 0.831469612f : 0.923879533f)
                                : ((j & 1u) ? 0.980785280f : 1.0f));
}

/* The 2D simplex gradient of hash h: direction g = h >> 27 at g * 11.25 degrees, as quadrant
 * q = g >> 3 and step j = g & 7: (c, s) = (cos32(j), j ? cos32(8 - j) : 0) turned by q * 90
 * degrees, (c, s) (-s, c) (-c, -s) (s, -c) for q = 0..3. */
TN_CORE float tn_core_sgrad2_x(tn_u32 h)
{
    tn_u32 q = h >> 30, j = (h >> 27) & 7u;
    float c = tn_core_cos32(j), s = j ? tn_core_cos32(8u - j) : 0.0f;
    float a = (q & 1u) ? s : c;
    return (q == 1u || q == 2u) ? -a : a;
}

TN_CORE float tn_core_sgrad2_y(tn_u32 h)
{
    tn_u32 q = h >> 30, j = (h >> 27) & 7u;
    float c = tn_core_cos32(j), s = j ? tn_core_cos32(8u - j) : 0.0f;
    float a = (q & 1u) ? c : s;
    return (q >= 2u) ? -a : a;
}

/* The 4D gradient of hash h: g = h >> 27; axis g >> 3 is 0 and the other three, in axis order,
 * are -1 where bits 2, 1, 0 of g (in that order) are set, else +1. The dot product adds the
 * three signed offsets in axis order. */
TN_CORE float tn_core_sdot4(tn_u32 h, float dx, float dy, float dz, float dw)
{
    tn_u32 g = h >> 27, zero = g >> 3;
    float a = (zero == 0u) ? dy : dx;
    float b = (zero <= 1u) ? dz : dy;
    float c = (zero <= 2u) ? dw : dz;
    a = (g & 4u) ? -a : a;
    b = (g & 2u) ? -b : b;
    c = (g & 1u) ? -c : c;
    return (a + b) + c;
}

/* The 3D simplex gradient of (mixed) hash h: one of the twelve cube edges, each equally likely,
 * g = ((h >> 16) * 12) >> 16 in 0..11 (each edge takes 5461 or 5462 of the 65536 values):
 * g < 4 (+-1, +-1, 0), g < 8 (+-1, 0, +-1), else (0, +-1, +-1), the first of the two axes
 * negated where bit 0 of g is set, the second where bit 1 is. An equal share per edge makes the
 * gradients' covariance a multiple of the identity, which is what makes the noise's power
 * spectrum isotropic (in 3D and in every plane slice): with four edges repeated (a 16-entry
 * table by h >> 28), y had 12/10 the power of x and z, and xy slices measured anisotropy
 * 1.06-1.08 (stats/tn_aniso). */
TN_CORE float tn_core_sdot3(tn_u32 h, float dx, float dy, float dz)
{
    tn_u32 g = ((h >> 16) * 12u) >> 16;
    float u = (g < 8u) ? dx : dy;
    float v = (g < 4u) ? dy : dz;
    return ((g & 1u) ? -u : u) + ((g & 2u) ? -v : v);
}

/* A corner's kernel weight: a = (0.5 - dx^2) - dy^2 [- dz^2 [- dw^2]], 0 where negative; the
 * contribution is (a^2)^2 * (g . d). */
TN_CORE float tn_core_simplex_w(float a)
{
    return a > 0.0f ? a : 0.0f;
}

/* The simplex that holds a sample in dims (2..4) dimensions: corner q (0..dims) at lattice
 * point c[q] and offset d[q] (the sample minus the corner, in unskewed coordinates); entries of
 * the axes from dims on are 0 (the lattice hash of fewer dimensions takes 0 there), those of
 * corners past dims are unused. */
typedef struct tn_core_simplexc {
    float d[5][4];
    tn_u32 c[5][4];
} tn_core_simplexc;

/* The corners of the sample (x, y[, z[, w]]) (later coordinates ignored). The skew sum
 * s = (x + y [+ z [+ w]]) F and the unskew sum u = (tx + ty [+ tz [+ tw]]) G are added left to
 * right, F and G of the dimension; the fractional parts t come from tn_core_frac, the cell from
 * tn_core_cell. Each axis's rank among the t: the pairs in order xy xz [xw] yz [yw zw], the
 * first of a pair scoring if strictly greater, else the second. Corner 0 is at d0 = t - u;
 * corner q >= 1 steps along the axes whose rank is at least dims - q, at offset
 * (d0 - step) + G q (G q the float product G * (float)q: G, G * 2, ...). */
TN_CORE void tn_core_simplex_corners(tn_core_simplexc *c, tn_u32 dims, float x, float y, float z,
                                     float w)
{
    const float F = dims == 2u ? TN_CORE_SIMPLEX_F2
                               : (dims == 3u ? TN_CORE_SIMPLEX_F3 : TN_CORE_SIMPLEX_F4);
    const float G = dims == 2u ? TN_CORE_SIMPLEX_G2
                               : (dims == 3u ? TN_CORE_SIMPLEX_G3 : TN_CORE_SIMPLEX_G4);
    float p[4], t[4], s, u;
    tn_u32 cell[4], rank[4], a, e, q;
    p[0] = x;
    p[1] = y;
    p[2] = z;
    p[3] = w;
    s = p[0];
    for (a = 1u; a < dims; a++)
        s = s + p[a];
    s = s * F;
    for (a = 0u; a < dims; a++) {
        float sa = p[a] + s, fa = tn_core_floorf(sa);
        t[a] = tn_core_frac(sa, fa);
        cell[a] = tn_core_cell(fa);
        rank[a] = 0u;
    }
    u = t[0];
    for (a = 1u; a < dims; a++)
        u = u + t[a];
    u = u * G;
    for (a = 0u; a < dims; a++)
        for (e = a + 1u; e < dims; e++) {
            tn_u32 g = t[a] > t[e] ? 1u : 0u; /* a select: a branch would go either way */
            rank[a] += g;
            rank[e] += 1u - g;
        }
    for (q = 0u; q <= dims; q++)
        for (a = 0u; a < 4u; a++) {
            tn_u32 step = (q > 0u && a < dims && rank[a] >= dims - q) ? 1u : 0u;
            float d0 = a < dims ? t[a] - u : 0.0f;
            c->c[q][a] = a < dims ? cell[a] + step : 0u;
            c->d[q][a] = (q == 0u || a >= dims) ? d0 : (d0 - (float)step) + G * (float)q;
        }
}

/* Corner q's kernel weight: tn_core_simplex_w of (0.5 - d[0]^2) - d[1]^2 ..., axis by axis. */
TN_CORE float tn_core_simplex_kernel(const tn_core_simplexc *c, tn_u32 q, tn_u32 dims)
{
    float a = 0.5f;
    tn_u32 e;
    for (e = 0u; e < dims; e++)
        a = a - c->d[q][e] * c->d[q][e];
    return tn_core_simplex_w(a);
}

/* Corner q's lattice hash. */
TN_CORE tn_u32 tn_core_simplex_hash(const tn_core_simplexc *c, tn_u32 q, tn_core_key k,
                                     tn_u32 rounds)
{
    return tn_core_lhash(c->c[q][0], c->c[q][1], c->c[q][2], c->c[q][3], k, rounds);
}

/* g . d for corner q's gradient of hash h: 2D g_x d_x + g_y d_y (tn_core_sgrad2_*), 3D
 * tn_core_sdot3, 4D tn_core_sdot4. */
TN_CORE float tn_core_simplex_dot(const tn_core_simplexc *c, tn_u32 q, tn_u32 dims, tn_u32 h)
{
    if (dims == 2u)
        return tn_core_sgrad2_x(h) * c->d[q][0] + tn_core_sgrad2_y(h) * c->d[q][1];
    if (dims == 3u)
        return tn_core_sdot3(h, c->d[q][0], c->d[q][1], c->d[q][2]);
    return tn_core_sdot4(h, c->d[q][0], c->d[q][1], c->d[q][2], c->d[q][3]);
}

/* Corner q's contribution (a^2)^2 (g . d). */
TN_CORE float tn_core_simplex_part(const tn_core_simplexc *c, tn_u32 q, tn_u32 dims, tn_u32 h)
{
    float a = tn_core_simplex_kernel(c, q, dims), b = a * a;
    return (b * b) * tn_core_simplex_dot(c, q, dims, h);
}

/* The scale into [-1, 1] of a dimension. */
TN_CORE float tn_core_simplex_scale(tn_u32 dims)
{
    return dims == 2u ? TN_CORE_SIMPLEX_S2 : (dims == 3u ? TN_CORE_SIMPLEX_S3 : TN_CORE_SIMPLEX_S4);
}

/* Simplex noise in dims dimensions in the lattice's own axes, in [-1, 1]: the corners'
 * contributions added in corner order to 0.0f, times the scale. The hashes come first and the
 * contributions one call each, not in a loop: so GCC keeps the corners in registers, and 3D
 * and 4D run faster than with one corner's hash and sum after the other. */
TN_CORE float tn_core_simplex_n(tn_u32 dims, float x, float y, float z, float w, tn_core_key k,
                                tn_u32 rounds)
{
    tn_core_simplexc c;
    float n = 0.0f;
    tn_u32 h[5], q;
    tn_core_simplex_corners(&c, dims, x, y, z, w);
    for (q = 0u; q <= dims; q++)
        h[q] = tn_core_simplex_hash(&c, q, k, rounds);
    n = n + tn_core_simplex_part(&c, 0u, dims, h[0]);
    n = n + tn_core_simplex_part(&c, 1u, dims, h[1]);
    n = n + tn_core_simplex_part(&c, 2u, dims, h[2]);
    if (dims >= 3u)
        n = n + tn_core_simplex_part(&c, 3u, dims, h[3]);
    if (dims >= 4u)
        n = n + tn_core_simplex_part(&c, 4u, dims, h[4]);
    return n * tn_core_simplex_scale(dims);
}

/* 2D simplex noise in [-1, 1]. */
TN_CORE float tn_core_simplex2(float x, float y, tn_core_key k, tn_u32 rounds)
{
    return tn_core_simplex_n(2u, x, y, 0.0f, 0.0f, k, rounds);
}

/* 3D simplex noise in [-1, 1]. */
TN_CORE float tn_core_simplex3(float x, float y, float z, tn_core_key k, tn_u32 rounds)
{
    return tn_core_simplex_n(3u, x, y, z, 0.0f, k, rounds);
}

/* The gradient of tn_core_sdot3's entry for hash h, component by component. */
TN_CORE float tn_core_grad3_c(tn_u32 h, tn_u32 axis)
{
    float e[3];
    e[0] = axis == 0u ? 1.0f : 0.0f;
    e[1] = axis == 1u ? 1.0f : 0.0f;
    e[2] = axis == 2u ? 1.0f : 0.0f;
    return tn_core_sdot3(h, e[0], e[1], e[2]);
}

/* Corner q's part of a 2D or 3D derivative, added to r: with a its kernel weight and g its
 * gradient (2D: g_z = 0, at d_z = 0), t = ((a^2 a) (g . d)) 8, the value part (a^2)^2 (g . d)
 * and the gradient parts (a^2)^2 g_x - t d_x (and y, z alike). The 2D g . d is taken from g_x
 * and g_y (tn_core_simplex_dot's products): one copy of the gradient's selects keeps the
 * function small enough for GCC to inline, which made 2D derivatives 1.3x faster. */
TN_CORE void tn_core_simplex_dpart(tn_core_deriv *r, const tn_core_simplexc *c, tn_u32 q,
                                   tn_u32 dims, tn_core_key k, tn_u32 rounds)
{
    tn_u32 h = tn_core_simplex_hash(c, q, k, rounds);
    float gx = dims == 2u ? tn_core_sgrad2_x(h) : tn_core_grad3_c(h, 0u);
    float gy = dims == 2u ? tn_core_sgrad2_y(h) : tn_core_grad3_c(h, 1u);
    float gz = dims == 2u ? 0.0f : tn_core_grad3_c(h, 2u);
    float a = tn_core_simplex_kernel(c, q, dims);
    float dot = dims == 2u ? gx * c->d[q][0] + gy * c->d[q][1]
                           : tn_core_simplex_dot(c, q, dims, h);
    float b = a * a, b2 = b * b, t = ((b * a) * dot) * 8.0f;
    r->v = r->v + b2 * dot;
    r->dx = r->dx + (b2 * gx - t * c->d[q][0]);
    r->dy = r->dy + (b2 * gy - t * c->d[q][1]);
    r->dz = r->dz + (b2 * gz - t * c->d[q][2]);
}

/* 2D or 3D simplex noise with d/dx, d/dy and d/dz (0 in 2D): the corners' parts
 * (tn_core_simplex_dpart) summed in corner order from 0.0f, then times the scale; v is
 * tn_core_simplex_n's value. The corners are calls one by one, not a loop: GCC then keeps each
 * corner's data in registers. */
TN_CORE tn_core_deriv tn_core_simplex_nd(tn_u32 dims, float x, float y, float z, tn_core_key k,
                                         tn_u32 rounds)
{
    const float S = tn_core_simplex_scale(dims);
    tn_core_simplexc c;
    tn_core_deriv r;
    tn_core_simplex_corners(&c, dims, x, y, z, 0.0f);
    r.v = 0.0f;
    r.dx = 0.0f;
    r.dy = 0.0f;
    r.dz = 0.0f;
    tn_core_simplex_dpart(&r, &c, 0u, dims, k, rounds);
    tn_core_simplex_dpart(&r, &c, 1u, dims, k, rounds);
    tn_core_simplex_dpart(&r, &c, 2u, dims, k, rounds);
    if (dims >= 3u)
        tn_core_simplex_dpart(&r, &c, 3u, dims, k, rounds);
    r.v = r.v * S;
    r.dx = r.dx * S;
    r.dy = r.dy * S;
    r.dz = dims == 2u ? 0.0f : r.dz * S;
    return r;
}

/* 2D simplex noise with its analytic derivatives d/dx, d/dy (dz = 0). */
TN_CORE tn_core_deriv tn_core_simplex2_deriv(float x, float y, tn_core_key k, tn_u32 rounds)
{
    return tn_core_simplex_nd(2u, x, y, 0.0f, k, rounds);
}

/* 3D simplex noise with d/dx, d/dy, d/dz. */
TN_CORE tn_core_deriv tn_core_simplex3_deriv(float x, float y, float z, tn_core_key k,
                                             tn_u32 rounds)
{
    return tn_core_simplex_nd(3u, x, y, z, k, rounds);
}

/* 4D simplex noise's frame. The lattice holds vectors such as (0, 0, 1, -1) in the coordinate
 * planes, so an xy slice at (z, w) meets lattice points at distances that depend on z - w: the
 * slices' standard deviation went from 0.30 (z = w) to 0.17 (z - w = 1/2), and a loop (z, w) on
 * a circle pulsed in contrast. The input (x, y, z, w) is therefore turned into the lattice's
 * frame by a fixed rotation whose xy plane is one of the two planes that the lattice's 5-fold
 * symmetry (the cycle of the five vertex directions of its simplices) turns by 72 degrees, and
 * zw the other (144 degrees); the lattice's projection on either plane is dense, so every xy
 * slice, and every zw slice, is statistically the same (std 0.25), and each is 5-fold symmetric
 * on average. With A = sqrt((5 + sqrt(5)) / 20), B = sqrt((5 - sqrt(5)) / 20), C = sqrt(1/2),
 * the lattice frame's coordinates are
 *   X = (A y + C z) + B w,   Y = (C x + B y) - A w,
 *   Z = (C x - B y) + A w,   W = (C z - A y) - B w
 * (each product rounded, then added left to right). The noise's largest value does not change
 * under a rotation, so S4 stays. */
#define TN_CORE_SIMPLEX_RA 0.601500955008f /* sqrt((5 + sqrt(5)) / 20) */
#define TN_CORE_SIMPLEX_RB 0.371748034460f /* sqrt((5 - sqrt(5)) / 20) */
#define TN_CORE_SIMPLEX_RC 0.707106781187f /* sqrt(1 / 2) */

/* 4D simplex noise in [-1, 1]: the input turned into the lattice's frame (above), then
 * tn_core_simplex_n with four axes. */
TN_CORE float tn_core_simplex4(float ux, float uy, float uz, float uw, tn_core_key k,
                               tn_u32 rounds)
{
    const float A = TN_CORE_SIMPLEX_RA, B = TN_CORE_SIMPLEX_RB, C = TN_CORE_SIMPLEX_RC;
    float x = (A * uy + C * uz) + B * uw, y = (C * ux + B * uy) - A * uw;
    float z = (C * ux - B * uy) + A * uw, w = (C * uz - A * uy) - B * uw;
    return tn_core_simplex_n(4u, x, y, z, w, k, rounds);
}

/* ---- cellular noise ---------------------------------------------------------------------- */
/* Cellular (Worley) noise: one feature point per integer cell, at offset o = 0.5 + jitter *
 * (u - 0.5) per axis inside the cell, u from the cell's lattice hash h: 2D u_x = (h >> 16)
 * 2^-16, u_y = (h & 0xFFFF) 2^-16; 3D u_x = (h >> 21) 2^-11, u_y = ((h >> 10) & 0x7FF) 2^-11,
 * u_z = (h & 0x3FF) 2^-10. The sample at offset t in its cell (tn_core_frac) looks at the 3 x 3
 * (x 3) cells around it, dz outer, then dy, dx inner, each from -1 to 1; the candidate's offset
 * is e = (float)d + o, its distance from (e - t) per axis: Euclidean squared (dx^2 + (dy^2
 * [+ dz^2])), Manhattan |dx| + (|dy| [+ |dz|]) or Chebyshev max(|dx|, max(|dy| [, |dz|])):
 * the y and z terms first (tn_core_cell_dist). F1 and F2 are the smallest and second
 * smallest (F2 = min(F2, max(F1, d)), F1 =
 * min(F1, d) per candidate) and the nearest cell is the first candidate with the smallest
 * distance. Euclidean F1, F2 are then tn_core_sqrt_f32 of the squared ones (only +, -, *, so
 * every backend agrees; no library sqrt). The returns, mapped into [-1, 1] and clamped there:
 * F1, F2 and F2 - F1 as value * A - 1 with A = 2 / D for a reference distance D
 * (tn_core_cellular_scale: about the 99.9th percentile at jitter 1), and the cell value as
 * white noise of the nearest cell's hash under the key with word 1 increased by 0x9E3779B9.
 * Cell indices are the lattice cells of every kind (tn_core_lcell: the grid's cell offset and
 * the axis's period, 0 = none), so cellular noise tiles; its hash is tn_core_lhash. */
#define TN_CORE_CELL_F1 0u
#define TN_CORE_CELL_F2 1u
#define TN_CORE_CELL_F2_F1 2u
#define TN_CORE_CELL_VALUE 3u
#define TN_CORE_DIST_EUCLIDEAN 0u
#define TN_CORE_DIST_MANHATTAN 1u
#define TN_CORE_DIST_CHEBYSHEV 2u

typedef struct tn_core_cellular {
    tn_u32 ret;    /* TN_CORE_CELL_* */
    tn_u32 metric; /* TN_CORE_DIST_* */
    float jitter;  /* 0..1 */
} tn_core_cellular;

/* A = 2 / D, D by dimensions, metric and return (F1, F2, F2 - F1):
 *   2D Euclidean 1, 1.25, 1; Manhattan 1.25, 1.5, 1.25; Chebyshev 0.875, 1.125, 0.875;
 *   3D Euclidean 1, 1.125, 0.875; Manhattan 1.5, 1.75, 1.25; Chebyshev 0.875, 1, 0.75. */
TN_CORE float tn_core_cellular_scale(tn_u32 dims, tn_u32 metric, tn_u32 ret)
{
    if (dims == 3u) {
        if (metric == TN_CORE_DIST_MANHATTAN)
            return ret == 0u ? 1.33333333f : (ret == 1u ? 1.14285714f : 1.6f);
        if (metric == TN_CORE_DIST_CHEBYSHEV)
            return ret == 0u ? 2.28571429f : (ret == 1u ? 2.0f : 2.66666667f);
        return ret == 0u ? 2.0f : (ret == 1u ? 1.77777778f : 2.28571429f);
    }
    if (metric == TN_CORE_DIST_MANHATTAN)
        return ret == 0u ? 1.6f : (ret == 1u ? 1.33333333f : 1.6f);
    if (metric == TN_CORE_DIST_CHEBYSHEV)
        return ret == 0u ? 2.28571429f : (ret == 1u ? 1.77777778f : 2.28571429f);
    return ret == 0u ? 2.0f : (ret == 1u ? 1.6f : 2.0f);
}

/* |a| by clearing the sign bit (so |-0| is +0). */
TN_CORE float tn_core_absf(float a)
{
    return tn_core_f32_of(tn_core_f32_bits(a) & 0x7FFFFFFFu);
}

TN_CORE float tn_core_minf(float a, float b)
{
    return b < a ? b : a;
}

TN_CORE float tn_core_maxf(float a, float b)
{
    return b > a ? b : a;
}

/* The cell before c, modulo the period (0 = none, plain wrapping). */
TN_CORE tn_u32 tn_core_prev(tn_u32 cell, tn_u32 period)
{
    return (period != 0u && cell == 0u) ? period - 1u : cell - 1u;
}

/* Cell d in -1..1 from c (already reduced modulo its period). */
TN_CORE tn_u32 tn_core_step(tn_u32 cell, tn_i32 d, tn_u32 period)
{
    return d < 0 ? tn_core_prev(cell, period) : (d > 0 ? tn_core_next(cell, period) : cell);
}

TN_CORE float tn_core_feature(float jitter, tn_u32 bits, float unit)
{
    return 0.5f + jitter * ((float)(tn_i32)bits * unit - 0.5f);
}

/* A candidate's distance term along one axis. */
TN_CORE float tn_core_cell_term(tn_u32 metric, float d)
{
    return metric == TN_CORE_DIST_EUCLIDEAN ? d * d : tn_core_absf(d);
}

/* Two terms combined: added, or for Chebyshev the larger. */
TN_CORE float tn_core_cell_join(tn_u32 metric, float a, float b)
{
    return metric == TN_CORE_DIST_CHEBYSHEV ? tn_core_maxf(a, b) : a + b;
}

/* The distance of a candidate from its per-axis differences: the x term joined to the rest,
 * x_term + r with r = y_term (2D) or y_term + z_term (3D), so that batch code, whose rows
 * share y and z, computes r once per lattice column. */
TN_CORE float tn_core_cell_dist(tn_u32 metric, float dx, float dy, float dz, tn_u32 dims)
{
    float r = tn_core_cell_term(metric, dy);
    if (dims == 3u)
        r = tn_core_cell_join(metric, r, tn_core_cell_term(metric, dz));
    return tn_core_cell_join(metric, tn_core_cell_term(metric, dx), r);
}

/* The return from F1, F2 (distances, Euclidean ones still squared) and the nearest cell's
 * value hash. */
TN_CORE float tn_core_cellular_out(tn_core_cellular c, tn_u32 dims, float f1, float f2,
                                   tn_u32 vh)
{
    float v;
    if (c.ret == TN_CORE_CELL_VALUE)
        return tn_core_u32_to_f32(vh) * 2.0f - 1.0f;
    if (c.metric == TN_CORE_DIST_EUCLIDEAN) {
        f1 = tn_core_sqrt_f32(f1);
        f2 = tn_core_sqrt_f32(f2);
    }
    v = (c.ret == TN_CORE_CELL_F1) ? f1 : (c.ret == TN_CORE_CELL_F2 ? f2 : f2 - f1);
    v = v * tn_core_cellular_scale(dims, c.metric, c.ret) - 1.0f;
    return tn_core_minf(tn_core_maxf(v, -1.0f), 1.0f);
}

/* The key of the cell value hashes. */
TN_CORE tn_core_key tn_core_cell_value_key(tn_core_key k)
{
    k.k1 += TN_CORE_DELTA;
    return k;
}

/* Candidate distance d against the smallest two so far: F2 = min(F2, max(F1, d)), F1 =
 * min(F1, d); whether d is the new nearest (strictly smaller than F1 was). */
TN_CORE int tn_core_cell_take(float *f1, float *f2, float d)
{
    int nearer = d < *f1;
    *f2 = tn_core_minf(*f2, tn_core_maxf(*f1, d));
    *f1 = tn_core_minf(*f1, d);
    return nearer;
}

/* 2D cellular noise under base b: its key, rounds, periods and cell offsets (the cell of an
 * axis is tn_core_axis_of's lower cell), cellular parameters c. */
TN_CORE float tn_core_cellular2(float x, float y, tn_core_base b, tn_core_cellular c)
{
    tn_core_axis ax = tn_core_axis_of(x, b.offset[0], b.period[0]);
    tn_core_axis ay = tn_core_axis_of(y, b.offset[1], b.period[1]);
    float f1 = 3.0e38f, f2 = 3.0e38f;
    tn_u32 bx = ax.c0, by = ay.c0;
    tn_i32 dx, dy;
    for (dy = -1; dy <= 1; dy++) {
        tn_u32 ny = tn_core_step(ay.c0, dy, b.period[1]);
        for (dx = -1; dx <= 1; dx++) {
            tn_u32 nx = tn_core_step(ax.c0, dx, b.period[0]);
            tn_u32 h = tn_core_lhash(nx, ny, 0u, 0u, b.key, b.rounds);
            float ex = (float)dx + tn_core_feature(c.jitter, h >> 16, 1.52587890625e-05f);
            float ey = (float)dy + tn_core_feature(c.jitter, h & 0xFFFFu, 1.52587890625e-05f);
            if (tn_core_cell_take(&f1, &f2,
                                  tn_core_cell_dist(c.metric, ex - ax.t, ey - ay.t, 0.0f, 2u))) {
                bx = nx;
                by = ny;
            }
        }
    }
    return tn_core_cellular_out(
        c, 2u, f1, f2,
        c.ret == TN_CORE_CELL_VALUE
            ? tn_core_lhash(bx, by, 0u, 0u, tn_core_cell_value_key(b.key), b.rounds)
            : 0u);
}

/* 3D cellular noise under base b. */
TN_CORE float tn_core_cellular3(float x, float y, float z, tn_core_base b, tn_core_cellular c)
{
    tn_core_axis ax = tn_core_axis_of(x, b.offset[0], b.period[0]);
    tn_core_axis ay = tn_core_axis_of(y, b.offset[1], b.period[1]);
    tn_core_axis az = tn_core_axis_of(z, b.offset[2], b.period[2]);
    float f1 = 3.0e38f, f2 = 3.0e38f;
    tn_u32 bx = ax.c0, by = ay.c0, bz = az.c0;
    tn_i32 dx, dy, dz;
    for (dz = -1; dz <= 1; dz++) {
        tn_u32 nz = tn_core_step(az.c0, dz, b.period[2]);
        for (dy = -1; dy <= 1; dy++) {
            tn_u32 ny = tn_core_step(ay.c0, dy, b.period[1]);
            for (dx = -1; dx <= 1; dx++) {
                tn_u32 nx = tn_core_step(ax.c0, dx, b.period[0]);
                tn_u32 h = tn_core_lhash(nx, ny, nz, 0u, b.key, b.rounds);
                float ex = (float)dx + tn_core_feature(c.jitter, h >> 21, 4.8828125e-04f);
                float ey = (float)dy +
                           tn_core_feature(c.jitter, (h >> 10) & 0x7FFu, 4.8828125e-04f);
                float ez = (float)dz + tn_core_feature(c.jitter, h & 0x3FFu, 9.765625e-04f);
                if (tn_core_cell_take(&f1, &f2, tn_core_cell_dist(c.metric, ex - ax.t, ey - ay.t,
                                                                  ez - az.t, 3u))) {
                    bx = nx;
                    by = ny;
                    bz = nz;
                }
            }
        }
    }
    return tn_core_cellular_out(
        c, 3u, f1, f2,
        c.ret == TN_CORE_CELL_VALUE
            ? tn_core_lhash(bx, by, bz, 0u, tn_core_cell_value_key(b.key), b.rounds)
            : 0u);
}

/* The base-kind forms (tn_core_noise_base's switch). Simplex: dims 2..4, periods and offsets
 * ignored. Cellular: dims 2 or 3 (w ignored), its parameters from the base block. */
TN_CORE float tn_core_simplex_at(tn_u32 dims, float x, float y, float z, float w,
                                 tn_core_base b)
{
    if (dims == 2u)
        return tn_core_simplex2(x, y, b.key, b.rounds);
    if (dims == 3u)
        return tn_core_simplex3(x, y, z, b.key, b.rounds);
    return tn_core_simplex4(x, y, z, w, b.key, b.rounds);
}

TN_CORE tn_core_deriv tn_core_simplex_d(tn_u32 dims, float x, float y, float z, tn_core_base b)
{
    return dims == 3u ? tn_core_simplex3_deriv(x, y, z, b.key, b.rounds)
                      : tn_core_simplex2_deriv(x, y, b.key, b.rounds);
}

TN_CORE tn_core_cellular tn_core_cellular_of(tn_core_base b)
{
    tn_core_cellular c;
    c.ret = b.cell_ret;
    c.metric = b.cell_metric;
    c.jitter = b.cell_jitter;
    return c;
}

TN_CORE float tn_core_cellular_at(tn_u32 dims, float x, float y, float z, tn_core_base b)
{
    return dims >= 3u ? tn_core_cellular3(x, y, z, b, tn_core_cellular_of(b))
                      : tn_core_cellular2(x, y, b, tn_core_cellular_of(b));
}

/* ---- the dispatch ---- */

/* Base kind `kind` (TN_CORE_KIND_*) at (x, y[, z[, w]]), dims 2..4. Kinds this header does not
 * have give 0 (the library rejects them before they get here). */
TN_CORE float tn_core_noise_base(tn_u32 kind, tn_u32 dims, float x, float y, float z, float w,
                                 tn_core_base b)
{
    switch (kind) {
    case TN_CORE_KIND_WHITE: return tn_core_white_at(dims, x, y, z, w, b);
    case TN_CORE_KIND_GRADIENT: return tn_core_gradient_at(dims, x, y, z, w, b);
    case TN_CORE_KIND_VALUE: return tn_core_value_at(dims, x, y, z, w, b);
    case TN_CORE_KIND_SIMPLEX: return tn_core_simplex_at(dims, x, y, z, w, b);
    case TN_CORE_KIND_CELLULAR: return tn_core_cellular_at(dims, x, y, z, b);
    default: return 0.0f;
    }
}

/* The value and derivatives of a base kind that has them (gradient, 2D and 3D); 0 for others. */
TN_CORE tn_core_deriv tn_core_noise_base_d(tn_u32 kind, tn_u32 dims, float x, float y, float z,
                                           tn_core_base b)
{
    tn_core_deriv r;
    switch (kind) {
    case TN_CORE_KIND_GRADIENT: return tn_core_gradient_d(dims, x, y, z, b);
    case TN_CORE_KIND_SIMPLEX: return tn_core_simplex_d(dims, x, y, z, b);
    default: break;
    }
    r.v = r.dx = r.dy = r.dz = 0.0f;
    return r;
}

/* ---- fractals ---- */
#define TN_CORE_FRACTAL_NONE 0u
#define TN_CORE_FRACTAL_FBM 1u
#define TN_CORE_FRACTAL_RIDGED 2u
#define TN_CORE_FRACTAL_BILLOW 3u
#define TN_CORE_FRACTAL_PINGPONG 4u

/* Fractal parameters shared by host and devices; norm (1 / sum of the octave amplitudes
 * gain^o) is computed once on the host, as the classic fBm's. */
typedef struct tn_core_fractal {
    tn_u32 type;      /* TN_CORE_FRACTAL_* */
    tn_u32 octaves;   /* 1..32 */
    float lacunarity; /* frequency ratio */
    float gain;       /* amplitude ratio */
    float weighted;   /* weighted strength: 0 = plain */
    float pingpong;   /* ping-pong strength */
    float norm;
    tn_u32 mul;       /* the lacunarity as an integer (1..65536) if it is one, else 1: periods
                         and cell offsets of octave o are those of octave 0 times mul^o */
} tn_core_fractal;

/* Ping-pong of t >= 0: t - 2 floor(t / 2), reflected above 1 (a triangle wave in [0, 1]). */
TN_CORE float tn_core_pingpong(float t)
{
    t = t - tn_core_floorf(t * 0.5f) * 2.0f;
    return t < 1.0f ? t : 2.0f - t;
}

/* One octave's value n transformed by the fractal type: fbm n, ridged 1 - 2|n|, billow
 * 2|n| - 1, ping-pong (pingpong((n + 1) s) - 0.5) * 2; and (*wt) the octave's weight term
 * (n + 1) / 2, 1 - |n|, |n| (= (billow + 1) / 2), pingpong(...) of FastNoiseLite's weighted
 * strength. */
TN_CORE float tn_core_fractal_term(tn_u32 type, float n, float pp, float *wt)
{
    float a = n < 0.0f ? -n : n, p;
    switch (type) {
    case TN_CORE_FRACTAL_RIDGED: *wt = 1.0f - a; return 1.0f - 2.0f * a;
    case TN_CORE_FRACTAL_BILLOW: *wt = a; return 2.0f * a - 1.0f;
    case TN_CORE_FRACTAL_PINGPONG:
        p = tn_core_pingpong((n + 1.0f) * pp);
        *wt = p;
        return (p - 0.5f) * 2.0f;
    default: *wt = (n + 1.0f) * 0.5f; return n;
    }
}

/* The amplitude after an octave: amp * (1 + weighted (wt - 1)) * gain. */
TN_CORE float tn_core_fractal_amp(float amp, float wt, tn_core_fractal f)
{
    return (amp * (1.0f + f.weighted * (wt - 1.0f))) * f.gain;
}

/* Octave o's base: its key (word 3 plus o * delta), periods and cell offsets times mul^o. */
TN_CORE tn_core_base tn_core_octave_base(tn_core_base b, tn_u32 o, tn_u32 mulo)
{
    int a;
    b.key = tn_core_octave_key(b.key, o);
    for (a = 0; a < 4; a++) {
        b.period[a] *= mulo;
        b.offset[a] *= mulo;
    }
    return b;
}

/* The fractal of a base kind: sum = 0; per octave o, n = base(p * freq) under octave o's base,
 * sum += amp * term(n), amp = tn_core_fractal_amp(amp, wt), freq *= lacunarity; the result is
 * sum * norm clamped to [-1, 1]. Type NONE is the base kind itself. */
TN_CORE float tn_core_fractal_eval(tn_u32 kind, tn_u32 dims, float x, float y, float z, float w,
                                   tn_core_base b, tn_core_fractal f)
{
    float sum = 0.0f, amp = 1.0f, freq = 1.0f, r;
    tn_u32 o, mulo = 1u;
    if (f.type == TN_CORE_FRACTAL_NONE)
        return tn_core_noise_base(kind, dims, x, y, z, w, b);
    for (o = 0u; o < f.octaves; o++) {
        float wt, n = tn_core_noise_base(kind, dims, x * freq, y * freq, z * freq, w * freq,
                                         tn_core_octave_base(b, o, mulo));
        sum += amp * tn_core_fractal_term(f.type, n, f.pingpong, &wt);
        amp = tn_core_fractal_amp(amp, wt, f);
        freq *= f.lacunarity;
        mulo *= f.mul;
    }
    r = sum * f.norm;
    r = r < -1.0f ? -1.0f : r;
    return r > 1.0f ? 1.0f : r;
}

/* Value and derivatives of a fractal of a kind with derivatives: NONE, or FBM with weighted
 * strength 0 (the library allows no other); the derivative of octave o is scaled by its
 * frequency: sum += amp * n, dsum += amp * (freq * dn), result (sum, dsum) * norm, the value
 * clamped as tn_core_fractal_eval's (it equals that value bit for bit). */
TN_CORE tn_core_deriv tn_core_fractal_d(tn_u32 kind, tn_u32 dims, float x, float y, float z,
                                        tn_core_base b, tn_core_fractal f)
{
    tn_core_deriv s, n;
    float amp = 1.0f, freq = 1.0f;
    tn_u32 o, mulo = 1u;
    if (f.type == TN_CORE_FRACTAL_NONE)
        return tn_core_noise_base_d(kind, dims, x, y, z, b);
    s.v = s.dx = s.dy = s.dz = 0.0f;
    for (o = 0u; o < f.octaves; o++) {
        float wt;
        n = tn_core_noise_base_d(kind, dims, x * freq, y * freq, z * freq,
                                 tn_core_octave_base(b, o, mulo));
        s.v += amp * tn_core_fractal_term(TN_CORE_FRACTAL_FBM, n.v, f.pingpong, &wt);
        s.dx += amp * (freq * n.dx);
        s.dy += amp * (freq * n.dy);
        s.dz += amp * (freq * n.dz);
        amp = tn_core_fractal_amp(amp, wt, f);
        freq *= f.lacunarity;
        mulo *= f.mul;
    }
    s.v = s.v * f.norm;
    s.v = s.v < -1.0f ? -1.0f : (s.v > 1.0f ? 1.0f : s.v);
    s.dx = s.dx * f.norm;
    s.dy = s.dy * f.norm;
    s.dz = s.dz * f.norm;
    return s;
}

/* ---- domain warp ---- */

/* Domain warp parameters: amp 0 = off. The displacement along axis a is amp times gradient
 * fBm (octaves, the fractal's lacunarity and gain, its own norm) at p * freq under the key
 * with word 1 increased by (a + 1) * 0x6A09E667, periods times pmul (freq as an integer when
 * tiling) and cell offsets times omul (freq as an integer if it is one, else 1). */
typedef struct tn_core_warp {
    float amp, freq;
    tn_core_fractal fbm; /* type FBM, weighted 0 */
    tn_u32 pmul, omul;
} tn_core_warp;

TN_CORE float tn_core_warp_axis(tn_u32 a, tn_u32 dims, float x, float y, float z, float w,
                                tn_core_base b, tn_core_warp wp)
{
    int i;
    b.key.k1 += (a + 1u) * 0x6A09E667u;
    for (i = 0; i < 4; i++) {
        b.period[i] *= wp.pmul;
        b.offset[i] *= wp.omul;
    }
    return wp.amp * tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, dims, x * wp.freq, y * wp.freq,
                                         z * wp.freq, w * wp.freq, b, wp.fbm);
}

/* A sample of any kind, fractal and warp: with warp on, every axis of the sample (up to dims)
 * is displaced first, all displacements computed at the unwarped point, x first. */
TN_CORE float tn_core_noise_eval(tn_u32 kind, tn_u32 dims, float x, float y, float z, float w,
                                 tn_core_base b, tn_core_fractal f, tn_core_warp wp)
{
    if (!(wp.amp >= 0.0f && wp.amp <= 0.0f)) { /* amp != 0, NaN included */
        float wx = x + tn_core_warp_axis(0u, dims, x, y, z, w, b, wp);
        float wy = y + tn_core_warp_axis(1u, dims, x, y, z, w, b, wp);
        float wz = dims >= 3u ? z + tn_core_warp_axis(2u, dims, x, y, z, w, b, wp) : z;
        float ww = dims >= 4u ? w + tn_core_warp_axis(3u, dims, x, y, z, w, b, wp) : w;
        x = wx;
        y = wy;
        z = wz;
        w = ww;
    }
    return tn_core_fractal_eval(kind, dims, x, y, z, w, b, f);
}

/* What a fill puts at a sample: the value (deriv 0) or its d/dx, d/dy, d/dz (deriv 1..3; no
 * warp then). */
TN_CORE float tn_core_noise_sample(tn_u32 kind, tn_u32 dims, float x, float y, float z, float w,
                                   tn_core_base b, tn_core_fractal f, tn_core_warp wp,
                                   tn_u32 deriv)
{
    if (deriv != 0u) {
        tn_core_deriv d = tn_core_fractal_d(kind, dims, x, y, z, b, f);
        return deriv == 1u ? d.dx : (deriv == 2u ? d.dy : d.dz);
    }
    return tn_core_noise_eval(kind, dims, x, y, z, w, b, f, wp);
}

#if !defined(__OPENCL_VERSION__)
/* The fractal block as the library makes it (host code only, as tn_core_octave_norm). */
static inline tn_core_fractal tn_core_fractal_make(tn_u32 type, tn_u32 octaves, float lacunarity,
                                                   float gain, float weighted, float pingpong)
{
    tn_core_fractal f;
    f.type = type;
    f.octaves = octaves;
    f.lacunarity = lacunarity;
    f.gain = gain;
    f.weighted = weighted;
    f.pingpong = pingpong;
    f.norm = tn_core_octave_norm(octaves, gain);
    /* An integral lacunarity (floorf never exceeds it) multiplies tiling periods. */
    f.mul = (lacunarity >= 1.0f && lacunarity <= 65536.0f && lacunarity <= floorf(lacunarity))
                ? (tn_u32)lacunarity
                : 1u;
    return f;
}
#endif

/* ---- distributions ----------------------------------------------------------------------- */
/* Uniform, normal, exponential and integer variates from stream words, exactly specified: only
 * +, -, * (each rounded to nearest, contraction off), exact integer-to-float conversions and
 * bit reinterpretation, so every backend computes the same bits. log, sqrt, sin and cos are
 * written here from those operations (no library maths, no division); docs/QUALITY.md gives
 * their measured accuracy against libm (stats/tn_dist_accuracy). Which words a value uses:
 *   float uniform, exponential:  value i from word i (block i / 2, word i & 1);
 *   float normal:                values 2j, 2j+1 from block j (words x, y);
 *   double uniform, exponential: value i from block i, as the 64-bit number (y << 32) | x;
 *   double normal:               values 2j, 2j+1 from blocks 2j and 2j + 1;
 *   integers, range < 2^32:      value i from word i, range >= 2^32: from block i (64 bits).
 * Block numbers count from the stream's counter, modulo 2^64. Parameters that divide (1 / rate)
 * are computed once by the host and passed in, as fBm's norm is. The double functions exist
 * where doubles do: everywhere but on OpenCL devices without cl_khr_fp64. */

typedef struct tn_core_f32x2 {
    float x, y;
} tn_core_f32x2;

/* Integers uniform in [0, range) without rejection, so index -> value stays a pure function:
 * (w * range) >> 32 from one word (range < 2^32; each value has probability within 2^-32 of
 * 1 / range), and the high 64 bits of b * range from a 64-bit b (any range; within 2^-64). */
TN_CORE tn_u32 tn_core_below_u32(tn_u32 w, tn_u32 range)
{
    return (tn_u32)(((tn_u64)w * range) >> 32);
}

/* The high 64 bits of a * b, from 32 x 32 -> 64-bit products (no 128-bit type needed). */
TN_CORE tn_u64 tn_core_mulhi64(tn_u64 a, tn_u64 b)
{
    tn_u64 al = a & 0xFFFFFFFFu, ah = a >> 32, bl = b & 0xFFFFFFFFu, bh = b >> 32;
    tn_u64 ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
    tn_u64 mid = (ll >> 32) + (lh & 0xFFFFFFFFu) + (hl & 0xFFFFFFFFu);
    return hh + (lh >> 32) + (hl >> 32) + (mid >> 32);
}

TN_CORE tn_u64 tn_core_below_u64(tn_u32 x, tn_u32 y, tn_u64 range)
{
    return tn_core_mulhi64(((tn_u64)y << 32) | x, range);
}

/* (w + 1/2) * 2^-32 rounded to float once: in (0, 1], never 0, full resolution near 0 (its
 * parts (w >> 8) * 2^-24 and (2 (w & 255) + 1) * 2^-33 are exact, their sum rounds). */
TN_CORE float tn_core_open01_f32(tn_u32 w)
{
    return (float)(tn_i32)(w >> 8) * 5.9604644775390625e-08f /* 2^-24 */ +
           (float)(tn_i32)(((w & 0xFFu) << 1) | 1u) * 1.16415321826934814453125e-10f /* 2^-33 */;
}

/* Natural log of a positive normal float (no zero, subnormal, infinity or NaN): x = 2^k m with
 * m in [sqrt(1/2), sqrt(2)) (musl's split), t = m - 1 (exact), log(1 + t) = t + t^2 Q(t) with Q
 * of degree 9 (Chebyshev fit, stats/dist_coeffs.py): Q = -1/2 + t P(t), P by Estrin's scheme
 * (pairs, then powers t^2, t^4, t^8: a short dependency chain, which batch code runs into; the
 * large terms still come last, as in Horner's), k ln 2 in two parts (fdlibm's). */
TN_CORE float tn_core_log_f32(float x)
{
    tn_u32 ix = tn_core_f32_bits(x) + (0x3F800000u - 0x3F3504F3u);
    float k = (float)(tn_i32)(ix >> 23) - 127.0f;
    float t = tn_core_f32_of((ix & 0x007FFFFFu) + 0x3F3504F3u) - 1.0f;
    float t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
    float p0 = 0.333333224f + -0.250000119f * t, p1 = 0.200014472f + -0.166675374f * t;
    float p2 = 0.142323181f + -0.124208145f * t, p3 = 0.118121363f + -0.115572877f * t;
    float q = -0.5f + t * (((p0 + p1 * t2) + (p2 + p3 * t2) * t4) + 0.0676902384f * t8);
    return k * 0.693138122559f + (t + (t2 * q + k * 9.05800061445e-06f));
}

/* cos (x) and sin (y) of the angle 2 pi (w >> 5) / 2^27: octant o = w >> 29, the fraction g of
 * the octant (24 bits) or, in odd octants, h = 1 - g (exact); sin(pi/4 h) = h S(h^2) and
 * cos(pi/4 h) = 1 + h^2 C(h^2) with S, C of degree 3 (pairs, then h^4: Estrin's scheme, for a
 * short dependency chain); then the octant's swap (octants 1, 2, 5,
 * 6 exchange sin and cos) and signs (cos negative in octants 2..5, sin in 4..7). */
TN_CORE tn_core_f32x2 tn_core_sincos_turn_f32(tn_u32 w)
{
    tn_u32 o = w >> 29;
    float g = (float)(tn_i32)((w >> 5) & 0xFFFFFFu) * 5.9604644775390625e-08f;
    /* The selects and sign flips work on the bits: nothing is computed conditionally, so
     * compilers vectorise the loops around this (and it is exactly the ternaries it replaces). */
    tn_u32 odd = 0u - (o & 1u), sw = 0u - (((o + 1u) >> 1) & 1u);
    float h = tn_core_f32_of((tn_core_f32_bits(1.0f - g) & odd) | (tn_core_f32_bits(g) & ~odd));
    float v = h * h;
    /* h pi/4 with pi/4 = A + B (A the float nearest, B the rest) and A h split so that its
     * leading part hh Ah is exact (12 bits each): about 0.8 ulp instead of 1.7. */
    float hh = tn_core_f32_of(tn_core_f32_bits(h) & 0xFFFFF000u), hl = h - hh;
    float v2 = v * v;
    float s = hh * 0.78515625f +
              ((hh * 2.41935253143310546875e-04f + hl * 0.785398185f) +
               h * (-2.18556941e-08f +
                    v * ((-0.0807454363f + 0.00249000685f * v) + -3.59542901e-05f * v2)));
    float c = 1.0f + v * (-0.308425128f +
                          v * ((0.0158543382f + -0.000325961388f * v) + 3.54195276e-06f * v2));
    tn_u32 sb = tn_core_f32_bits(s), cb = tn_core_f32_bits(c);
    tn_core_f32x2 r;
    r.x = tn_core_f32_of(((sb & sw) | (cb & ~sw)) ^ (((o + 2u) & 4u) << 29));
    r.y = tn_core_f32_of(((cb & sw) | (sb & ~sw)) ^ ((o & 4u) << 29));
    return r;
}

/* Uniform in [lo, lo + scale) from word w: lo + u * scale with u = (w >> 8) * 2^-24, and where
 * rounding reaches the end, top (the largest float below it). The host computes scale and top. */
TN_CORE float tn_core_uniform_f32(tn_u32 w, float lo, float scale, float top)
{
    float v = lo + tn_core_u32_to_f32(w) * scale;
    return v < top ? v : top;
}

/* -log(open01(w)), in [0, 22.87]: the exponential of rate 1 before its scale (as +0 at u = 1),
 * and the square of the normals' radius over 2. */
TN_CORE float tn_core_neglog01_f32(tn_u32 w)
{
    return 0.0f - tn_core_log_f32(tn_core_open01_f32(w));
}

/* Box-Muller's last step: mean + sd * (r cos) and mean + sd * (r sin). */
TN_CORE tn_core_f32x2 tn_core_polar_f32(float r, tn_core_f32x2 cs, float mean, float sd)
{
    tn_core_f32x2 z;
    z.x = mean + sd * (r * cs.x);
    z.y = mean + sd * (r * cs.y);
    return z;
}

/* Box-Muller over one block (x, y): r = sqrt(2 neglog01(x)), the angle from y; value 2j is
 * mean + sd * (r cos), value 2j + 1 mean + sd * (r sin). |r| <= 6.7638. Batch code may run the
 * three steps in separate passes (their values are the same). */
TN_CORE tn_core_f32x2 tn_core_normal_f32(tn_u32 x, tn_u32 y, float mean, float sd)
{
    return tn_core_polar_f32(tn_core_sqrt_f32(tn_core_neglog01_f32(x) * 2.0f),
                             tn_core_sincos_turn_f32(y), mean, sd);
}

/* Exponential with rate 1 / inv: neglog01(w) * inv, in [0, 22.87 inv]. */
TN_CORE float tn_core_exponential_f32(tn_u32 w, float inv)
{
    return tn_core_neglog01_f32(w) * inv;
}

#if TN_CORE_HAVE_F64
typedef struct tn_core_f64x2 {
    double x, y;
} tn_core_f64x2;

/* v < 2^52 as a double, exactly: 2^52 + v has v in its low mantissa bits. */
TN_CORE double tn_core_u52_to_f64(tn_u64 v)
{
    return tn_core_f64_of(((tn_u64)0x43300000u << 32) | v) - 4503599627370496.0 /* 2^52 */;
}

/* (b >> 11) * 2^-53 of b = (y << 32) | x, as tn_fill_double: y 2^-32 + (x >> 11) 2^-53, exact. */
TN_CORE double tn_core_u64_to_f64_b(tn_u64 b)
{
    return tn_core_u52_to_f64(b >> 32) * 2.3283064365386962890625e-10 /* 2^-32 */ +
           tn_core_u52_to_f64((b & 0xFFFFFFFFu) >> 11) *
               1.1102230246251565404236316680908203125e-16 /* 2^-53 */;
}

TN_CORE double tn_core_u64_to_f64(tn_u32 x, tn_u32 y)
{
    return tn_core_u64_to_f64_b(((tn_u64)y << 32) | x);
}

/* The double functions come in two forms: over the block's words (x, y), and over the block
 * as one 64-bit number b = (y << 32) | x (the _b forms, the same operations on the same
 * values), which vector code reads straight from memory with no word shuffles. */

/* (b + 1/2) * 2^-64 rounded once: in (0, 1], full resolution near 0. */
TN_CORE double tn_core_open01_f64_b(tn_u64 b)
{
    return tn_core_u52_to_f64(b >> 32) * 2.3283064365386962890625e-10 /* 2^-32 */ +
           tn_core_u52_to_f64(((b & 0xFFFFFFFFu) << 1) | 1u) *
               2.7105054312137610850186e-20 /* 2^-65 */;
}

TN_CORE double tn_core_open01_f64(tn_u32 x, tn_u32 y)
{
    return tn_core_open01_f64_b(((tn_u64)y << 32) | x);
}

/* Natural log of a positive normal double, as tn_core_log_f32 with Q of degree 20 (Estrin's
 * scheme up to t^16), in three steps that vector code may run as separate passes (shorter
 * dependency chains): the reduction x = 2^k (1 + t) (.x = k, .y = t), the series in t and the
 * join. tn_core_log_f64 is their composition. */
TN_CORE tn_core_f64x2 tn_core_log_reduce_f64(double x)
{
    tn_u64 ix = tn_core_f64_bits(x) +
                ((((tn_u64)0x3FF00000u << 32)) - (((tn_u64)0x3FE6A09Eu << 32) | 0x667F3BCDu));
    tn_core_f64x2 kt;
    kt.x = tn_core_u52_to_f64(ix >> 52) - 1023.0;
    kt.y = tn_core_f64_of((ix & ((((tn_u64)0x000FFFFFu) << 32) | 0xFFFFFFFFu)) +
                          ((((tn_u64)0x3FE6A09Eu) << 32) | 0x667F3BCDu)) -
           1.0;
    return kt;
}

TN_CORE double tn_core_log_series_f64(double t)
{
    double t2 = t * t, t4 = t2 * t2, t8 = t4 * t4, t16 = t8 * t8;
    double p0 = 0.3333333333333337 + -0.24999999999999434 * t;
    double p1 = 0.19999999999975535 + -0.16666666666809152 * t;
    double p2 = 0.14285714290226392 + -0.12499999988229632 * t;
    double p3 = 0.1111111072996344 + -0.10000000293648051 * t;
    double p4 = 0.090909265195292355 + -0.083333418596051215 * t;
    double p5 = 0.076918462514951214 + -0.071421781449313659 * t;
    double p6 = 0.066737464351654618 + -0.062668711410289124 * t;
    double p7 = 0.058250702386463023 + -0.053492389973253424 * t;
    double p8 = 0.054081381753003616 + -0.062074960387939519 * t;
    double p9 = 0.056478140735387768 + -0.02432617491821441 * t;
    double r0 = (p0 + p1 * t2) + (p2 + p3 * t2) * t4;
    double r1 = (p4 + p5 * t2) + (p6 + p7 * t2) * t4;
    double r2 = p8 + p9 * t2;
    return (r0 + r1 * t8) + r2 * t16;
}

/* k log 2 + log(1 + t) from the series s = tn_core_log_series_f64(t). */
TN_CORE double tn_core_log_join_f64(double k, double t, double s)
{
    double t2 = t * t;
    double q = -0.5 + t * s;
    return k * 6.93147180369123816490e-01 + (t + (t2 * q + k * 1.90821492927058770002e-10));
}

TN_CORE double tn_core_log_f64(double x)
{
    tn_core_f64x2 kt = tn_core_log_reduce_f64(x);
    return tn_core_log_join_f64(kt.x, kt.y, tn_core_log_series_f64(kt.y));
}

/* Square root of a finite a >= 0: seed 0x5FE6EB50C7B537A9, three Newton steps (below 3e-11),
 * a correction; in two steps, as the log: the seed and two Newton steps (1/sqrt(a)), then the
 * rest. */
TN_CORE double tn_core_sqrt_seed_f64(double a)
{
    double y = tn_core_f64_of((((tn_u64)0x5FE6EB50u << 32) | 0xC7B537A9u) -
                              (tn_core_f64_bits(a) >> 1));
    double h = 0.5 * a;
    y = y * (1.5 - h * y * y);
    y = y * (1.5 - h * y * y);
    return y;
}

/* The third Newton step from y = tn_core_sqrt_seed_f64(a), and the correction. */
TN_CORE double tn_core_sqrt_finish_f64(double a, double y)
{
    double h = 0.5 * a, s;
    y = y * (1.5 - h * y * y);
    s = a * y;
    return s + 0.5 * y * (a - s * s);
}

TN_CORE double tn_core_sqrt_f64(double a)
{
    return tn_core_sqrt_finish_f64(a, tn_core_sqrt_seed_f64(a));
}

/* cos and sin of 2 pi (b >> 8) / 2^56 for the 64-bit b = (y << 32) | x: octant b >> 61, a
 * 53-bit fraction, S and C of degree 6 (Estrin's scheme, as in the float version). In three
 * steps, as the log: the fraction folded into the octant (h in [0, 1]), sin and cos of pi h / 4
 * (.x sin, .y cos), and their placement by the octant (.x cos, .y sin of the whole angle);
 * tn_core_sincos_turn_f64_b is their composition. */
TN_CORE double tn_core_turn_fold_f64_b(tn_u64 b)
{
    tn_u64 o = b >> 61;
    double g =
        tn_core_u52_to_f64((b >> 32) & 0x1FFFFFFFu) * 1.862645149230957031250e-09 /* 2^-29 */ +
        tn_core_u52_to_f64((b & 0xFFFFFFFFu) >> 8) * 1.1102230246251565404236316680908203125e-16;
    tn_u64 odd = 0u - (o & 1u);
    return tn_core_f64_of((tn_core_f64_bits(1.0 - g) & odd) | (tn_core_f64_bits(g) & ~odd));
}

TN_CORE tn_core_f64x2 tn_core_sincos_fold_f64(double h)
{
    double v = h * h;
    double hh = tn_core_f64_of(tn_core_f64_bits(h) & ~(tn_u64)0x7FFFFFFu), hl = h - hh;
    double v2 = v * v, v4 = v2 * v2;
    double s = ((-0.080745512188280535 + 0.002490394570188844 * v) +
                (-3.6576204158913872e-05 + 3.1336162254334162e-07 * v) * v2) +
               (-1.7571500746983935e-09 + 6.877360573166326e-12 * v) * v4;
    double c = -0.30842513753404244 +
               v * (((0.015854344243815488 + -0.00032599188692719957 * v) +
                     (3.5908604474486119e-06 + -2.4611366238309744e-08 * v) * v2) +
                    (1.1500679700940496e-10 + -3.8631569488326561e-13 * v) * v4);
    tn_core_f64x2 sc;
    /* the split of tn_core_sincos_turn_f32 (26 bits each) */
    sc.x = hh * 0.7853981554508209 +
           ((hh * 7.9466273561479284e-09 + hl * 0.78539816339744828) +
            h * (3.061616997868383e-17 + v * s));
    sc.y = 1.0 + v * c;
    return sc;
}

TN_CORE tn_core_f64x2 tn_core_sincos_place_f64_b(tn_u64 b, tn_core_f64x2 sc)
{
    tn_u64 o = b >> 61, sw = 0u - (((o + 1u) >> 1) & 1u);
    tn_u64 sb = tn_core_f64_bits(sc.x), cb = tn_core_f64_bits(sc.y);
    tn_core_f64x2 r;
    r.x = tn_core_f64_of(((sb & sw) | (cb & ~sw)) ^ (((o + 2u) & 4u) << 61));
    r.y = tn_core_f64_of(((cb & sw) | (sb & ~sw)) ^ ((o & 4u) << 61));
    return r;
}

TN_CORE tn_core_f64x2 tn_core_sincos_turn_f64_b(tn_u64 b)
{
    return tn_core_sincos_place_f64_b(b, tn_core_sincos_fold_f64(tn_core_turn_fold_f64_b(b)));
}

TN_CORE tn_core_f64x2 tn_core_sincos_turn_f64(tn_u32 x, tn_u32 y)
{
    return tn_core_sincos_turn_f64_b(((tn_u64)y << 32) | x);
}

/* Uniform in [lo, lo + scale) from block (x, y): lo + u * scale, u = tn_core_u64_to_f64,
 * capped at top. */
TN_CORE double tn_core_uniform_f64_b(tn_u64 b, double lo, double scale, double top)
{
    double v = lo + tn_core_u64_to_f64_b(b) * scale;
    return v < top ? v : top;
}

TN_CORE double tn_core_uniform_f64(tn_u32 x, tn_u32 y, double lo, double scale, double top)
{
    return tn_core_uniform_f64_b(((tn_u64)y << 32) | x, lo, scale, top);
}

/* -log(open01(x, y)), in [0, 45.06]. */
TN_CORE double tn_core_neglog01_f64(tn_u32 x, tn_u32 y)
{
    return 0.0 - tn_core_log_f64(tn_core_open01_f64(x, y));
}

TN_CORE tn_core_f64x2 tn_core_polar_f64(double r, tn_core_f64x2 cs, double mean, double sd)
{
    tn_core_f64x2 z;
    z.x = mean + sd * (r * cs.x);
    z.y = mean + sd * (r * cs.y);
    return z;
}

/* Box-Muller over two blocks: the radius sqrt(2 neglog01) from block 2j (x0, y0), the angle
 * from block 2j + 1 (x1, y1). |r| <= 9.4925. */
TN_CORE tn_core_f64x2 tn_core_normal_f64(tn_u32 x0, tn_u32 y0, tn_u32 x1, tn_u32 y1,
                                         double mean, double sd)
{
    return tn_core_polar_f64(tn_core_sqrt_f64(tn_core_neglog01_f64(x0, y0) * 2.0),
                             tn_core_sincos_turn_f64(x1, y1), mean, sd);
}

/* Exponential with rate 1 / inv from block (x, y): neglog01 * inv, in [0, 45.06 inv]. */
TN_CORE double tn_core_exponential_f64(tn_u32 x, tn_u32 y, double inv)
{
    return tn_core_neglog01_f64(x, y) * inv;
}
#endif /* TN_CORE_HAVE_F64 */

#endif /* TN_CORE_H */
