/*
 * teanoise.h - counter-based random numbers and procedural noise from the Tiny Encryption
 * Algorithm (TEA), with the same bits on a CPU and on every OpenCL device.
 *
 * Quick manual
 *   - tn_tea() is standard TEA (Wheeler & Needham), rounds 1..64; 32 is the full cipher.
 *   - tn_generate_key() derives a device-unique key (Sebald's Figure 4, 16-round TEA);
 *     tn_device_key(device, seed) derives from the fixed key TN_KEY_FIXED.
 *   - Streams are counter mode: block c = TEA(((uint32)c, (uint32)(c >> 32)), key) gives words
 *     x then y; word j of a stream that starts at counter c0 comes from block c0 + j / 2; bytes
 *     are little-endian. Every fill function can start at any offset and uses any number of
 *     threads with identical results. Typical rounds: 8 for streams (TEA needs 6 to pass
 *     TestU01 Crush in counter mode), 4 for noise.
 *   - Noise: white (one hash per integer cell), value and gradient noise in 2D..4D (2D
 *     gradient noise isotropic), from TEA-hashed lattice points; fractals over any kind (fBm,
 *     ridged, billow, ping-pong), domain warp, derivatives, per-axis tiling, a double-precision
 *     origin. All values lie in [-1, 1]. Batch functions fill whole images and are the fast
 *     path; the point functions are the slow one.
 *   - Distributions: uniform, normal (Box-Muller), exponential and integer variates over a
 *     stream (tn_fill_dist and the typed tn_fill_normal_f32, ...), float or double, the same
 *     bits on every backend; value i depends only on (key, rounds, counter, i).
 *   - Keys: TEA has equivalent keys. Flipping bit 31 of k[0] and k[1] together, or of k[2] and
 *     k[3] together, gives the same cipher, so the same stream and noise (each key has three
 *     twins; 126 effective bits). Packing a 64-bit seed into k[0], k[1] therefore maps seeds
 *     that differ in exactly bits 31 and 63 to one stream: derive keys (tn_generate_key) or
 *     keep those bits fixed.
 *   - Every function that can fail returns a tn_status; tn_strerror() names it. The library never
 *     prints, exits or aborts. Files are written through tn_output (temporary file and rename,
 *     links followed, descriptors and devices in place).
 *
 * Thread safety: all functions are reentrant; handles (OpenCL contexts) are not shared between
 * threads without locking.
 */
#ifndef TEANOISE_H
#define TEANOISE_H

#include <stddef.h>
#include <stdint.h>

/* TN_API marks the declarations a shared library of teanoise exports: the libraries are built
 * with -fvisibility=hidden, so everything else stays internal. Every public header uses it
 * (each defines it the same way, guarded, so any of them may come first); a program may define
 * it itself before including them. */
#ifndef TN_API
#if defined(__GNUC__) || defined(__clang__)
#define TN_API __attribute__((visibility("default")))
#else
#define TN_API
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- version ----------------------------------------------------------------------------- */

#define TN_VERSION_MAJOR 0
#define TN_VERSION_MINOR 2
#define TN_VERSION_PATCH 0
#define TN_VERSION_NUMBER (TN_VERSION_MAJOR * 10000 + TN_VERSION_MINOR * 100 + TN_VERSION_PATCH)
/* The binary interface's number, the shared library's soname (libteanoise.so.N): it grows with
 * every change that breaks programs built against the previous one (0.1: 0; 0.2: 1, since
 * tn_noise_params and tn_grid grew). */
#define TN_ABI_VERSION 1

/* The library's version as MAJOR*10000 + MINOR*100 + PATCH (may differ from the header's). */
TN_API unsigned tn_version_number(void);
/* The library's version as "MAJOR.MINOR.PATCH". */
TN_API const char *tn_version_string(void);

/* ---- errors ------------------------------------------------------------------------------ */

/* Status codes. Values are pinned: they never change between versions. */
typedef enum tn_status {
    TN_OK = 0,
    TN_ERR_INVALID_ARGUMENT = 1, /* a NULL pointer or a value out of its documented range */
    TN_ERR_ROUNDS = 2,           /* rounds outside 1..64 */
    TN_ERR_OVERFLOW = 3,         /* a size or count that overflows */
    TN_ERR_NOMEM = 4,            /* memory allocation failed */
    TN_ERR_IO = 5,               /* a file could not be opened, written or renamed */
    TN_ERR_FORMAT = 6,           /* an unknown or unsupported file format */
    TN_ERR_THREAD = 7,           /* a thread could not be started */
    TN_ERR_UNSUPPORTED = 8,      /* the feature was not built into this library, or a request
                                    it does not compute (simplex noise with a period, 4D
                                    cellular noise, derivatives of other kinds) */
    TN_ERR_OPENCL = 9,           /* an OpenCL call failed (see tn_cl_last_error) */
    TN_ERR_CL_BUILD = 10,        /* an OpenCL program failed to build (log available) */
    TN_ERR_NO_DEVICE = 11,       /* no OpenCL platform or device matched */
    TN_ERR_EMBREE = 12,          /* an Embree call failed (teanoise_render.h) */
    TN_ERR_LIBPNG = 13,          /* libpng reported an error */
    TN_ERR_OPENEXR = 14,         /* OpenEXR reported an error */
    TN_ERR_DISK_FULL = 15,       /* the device holding an output file is full */
    /* Why a file could not be opened or written (errno, named): */
    TN_ERR_NOT_FOUND = 16,       /* a folder on the path does not exist (ENOENT) */
    TN_ERR_PERMISSION = 17,      /* permission denied (EACCES, EPERM) */
    TN_ERR_IS_DIRECTORY = 18,    /* the target is a folder (EISDIR, or a name ending in '/') */
    TN_ERR_NOT_DIRECTORY = 19,   /* a part of the path that must be a folder is not (ENOTDIR) */
    TN_ERR_READ_ONLY = 20,       /* the file system is mounted read-only (EROFS) */
    TN_ERR_NAME_TOO_LONG = 21,   /* a file name or the path is too long (ENAMETOOLONG) */
    TN_ERR_NO_READER = 22,       /* a FIFO or pipe without a reader, or whose reader went away
                                    (ENXIO when opening a FIFO, EPIPE when writing) */
    TN_ERR_BAD_DESCRIPTOR = 23,  /* a file descriptor that is not open for writing (EBADF) */
    TN_ERR_SYMLINK_LOOP = 24,    /* too many levels of symbolic links (ELOOP) */
    TN_ERR_FILE_TOO_LARGE = 25   /* beyond the file size limit (EFBIG) */
} tn_status;

/* A short, constant, human-readable description of a status; never NULL. */
TN_API const char *tn_strerror(tn_status status);

/* ---- TEA and keys ------------------------------------------------------------------------ */

#define TN_ROUNDS_MIN 1
#define TN_ROUNDS_MAX 64
#define TN_ROUNDS_FULL 32
#define TN_ROUNDS_STREAM_DEFAULT 8
#define TN_ROUNDS_NOISE_DEFAULT 4
#define TN_ROUNDS_WHITE_DEFAULT 6 /* white noise used as values (docs/QUALITY.md) */

/* A 128-bit TEA key as four 32-bit words. */
typedef struct tn_key {
    uint32_t k[4];
} tn_key;

/* The fixed key of Zafar et al. 2010 (and the OptiX SDK). */
#define TN_KEY_FIXED_INIT {{0xA341316Cu, 0xC8013EA4u, 0xAD90777Du, 0x7E95761Eu}}
TN_API extern const tn_key tn_key_fixed;
#define TN_KEY_FIXED (tn_key_fixed)

/* Encrypt the two words in[0], in[1] under key with the given rounds into out (which may alias
 * in). Standard TEA: sum grows by 0x9E3779B9 before each round. Returns TN_ERR_ROUNDS for rounds
 * outside 1..64, TN_ERR_INVALID_ARGUMENT for NULL pointers. */
TN_API tn_status tn_tea(const uint32_t in[2], uint32_t out[2], const tn_key *key, unsigned rounds);

/* The inverse of tn_tea() for the same key and rounds. */
TN_API tn_status tn_tea_decrypt(const uint32_t in[2], uint32_t out[2], const tn_key *key,
                                unsigned rounds);

/* The paper's key derivation (16-round TEA): d0 is the device identifier, d1 the seed.
 * With t = tea16((d0, d1), ik): rv = (ik.k[1], t.x, ik.k[3], t.y), u = tea16((d0, d1), rv),
 * result = (u.x, t.x, u.y, t.y). */
TN_API tn_key tn_generate_key(tn_key ik, uint32_t d0, uint32_t d1);

/* tn_generate_key(TN_KEY_FIXED, device, seed). The seed is 32 bits, as in the paper: n jobs
 * that each pick a random seed share one with probability about n^2 / 2^33 (1% at ~9,300
 * jobs, more likely than not beyond ~77,000), so large farms should make whole keys from their
 * own entropy instead (tn_key_parse, teagen --key HEX). */
TN_API tn_key tn_device_key(uint32_t device, uint32_t seed);

/* The device identifier d0 of an identity text such as tn_cl_device_info's "uuid:...",
 * "pci:..." or "name:..." (FNV-1a-32 of its bytes: offset basis 2166136261, prime 16777619):
 * tn_device_key(tn_device_id(identity), seed) is the key `teagen devices --seed S` shows for a
 * device of that identity, on any machine. identity must not be NULL. */
TN_API uint32_t tn_device_id(const char *identity);

/* Parse 32 hex digits (optionally "0x"-prefixed, optionally separated into four words of 8
 * digits by one ',' or ':' between each pair of words, the same character each time) into a
 * key; word 0 comes first. Returns TN_ERR_INVALID_ARGUMENT on anything else (white space,
 * repeated or missing separators, too few or too many digits). */
TN_API tn_status tn_key_parse(const char *text, tn_key *key);

/* Format a key as 32 lower-case hex digits, word 0 first, into buf (at least 33 bytes); a NULL
 * key gives "", a NULL buf nothing. */
TN_API void tn_key_format(const tn_key *key, char buf[33]);

/* ---- counter streams --------------------------------------------------------------------- */

/* A stream: a key, a round count and the block counter its word 0 comes from. */
typedef struct tn_stream {
    tn_key key;
    unsigned rounds;
    uint64_t counter;
} tn_stream;

/* Word `index` of the stream (block counter + index / 2, word index & 1). Rounds outside 1..64
 * are clamped into that range; a NULL s gives 0. */
TN_API uint32_t tn_stream_word(const tn_stream *s, uint64_t index);

/* Fill out[0..n) with words offset..offset+n of the stream. threads = 0 uses every core; the
 * result never depends on threads. Block counters wrap modulo 2^64 (counter + index / 2); the
 * index range itself may not: offset + n above 2^64 is TN_ERR_OVERFLOW, and so is an n of more
 * bytes than SIZE_MAX (likewise bytes, floats and doubles for the functions below). */
TN_API tn_status tn_fill_u32(const tn_stream *s, uint64_t offset, uint32_t *out, size_t n,
                             unsigned threads);

/* Fill nbytes bytes starting at byte `offset` of the stream (little-endian words). */
TN_API tn_status tn_fill_bytes(const tn_stream *s, uint64_t offset, void *out, size_t nbytes,
                               unsigned threads);

/* Floats in [0, 1): value i is tn_u32_to_float(word offset + i). */
TN_API tn_status tn_fill_float(const tn_stream *s, uint64_t offset, float *out, size_t n,
                               unsigned threads);

/* Doubles in [0, 1): value i uses block counter + offset + i, words x (low) and y (high):
 * ((uint64)y << 32 | x) >> 11, times 2^-53. */
TN_API tn_status tn_fill_double(const tn_stream *s, uint64_t offset, double *out, size_t n,
                                unsigned threads);

/* (w >> 8) * 2^-24: exact, in [0, 1), identical on every backend. */
TN_API float tn_u32_to_float(uint32_t w);
/* (w >> 11) * 2^-53: exact, in [0, 1). */
TN_API double tn_u64_to_double(uint64_t w);

/* The number of threads that threads = 0 means (the online processor count). */
TN_API unsigned tn_default_threads(void);

/* Vector variants. The hot loops (stream fills, noise fills) are compiled once per instruction
 * set the build targets: "scalar" (the plain reference code, always present), "baseline"
 * (x86-64 SSE2), "avx2" (x86-64-v3), "avx512" (x86-64-v4), "neon" (AArch64). Every variant gives
 * the same bits. The best one the CPU runs is used, unless the environment variable TEANOISE_ISA
 * names another runnable one (for tests, benchmarks and bug reports; an unknown or unrunnable
 * name is ignored). */
TN_API const char *tn_isa_name(void); /* the variant in use */
/* 1: built in and runnable here; 0: built in or known but not runnable; -1: unknown name. */
TN_API int tn_isa_available(const char *name);
/* The name of variant i if this build contains it, else NULL (i from 0 up to 8). */
TN_API const char *tn_isa_variant(unsigned i);
/* Use variant `name` from now on (NULL: the best runnable one again). TN_ERR_INVALID_ARGUMENT
 * for an unknown name, TN_ERR_UNSUPPORTED when this build or CPU cannot run it. Not thread-safe:
 * call it while no other thread is inside the library. */
TN_API tn_status tn_isa_select(const char *name);

/* Progress of a long call. The library calls fn(ctx, done, total) as work completes: done counts
 * finished units out of total (the call documents its unit), never decreases, and the last call
 * has done == total. Calls may come from the library's worker threads but never two at once; fn
 * must return quickly and must not call back into the library. A NULL tn_progress, or one with
 * a NULL fn, reports nothing. */
typedef void (*tn_progress_fn)(void *ctx, uint64_t done, uint64_t total);
typedef struct tn_progress {
    tn_progress_fn fn;
    void *ctx;
} tn_progress;

/* ---- noise ------------------------------------------------------------------------------- */
/* The noise, exactly (every backend computes this, in float, with these operations in this
 * order, contraction off; include/teanoise_core.h is the code, "noise kinds"):
 *   - Axis a (x, y, z, w) of a sample: fl = floor(coordinate), t = coordinate - fl (0 if that
 *     is NaN: non-finite input); the lattice cell c = fl as a wrapping 32-bit integer (0 beyond
 *     +-2^62 or for NaN) plus the axis's cell offset o (the grid origin's integer part); with a
 *     tiling period P on the axis, c = ((c mod P, non-negative) + o) mod P with o < P, and the
 *     upper neighbour is (c + 1) mod P, else c + 1. fade(t) = t*t*t*(t*(t*6 - 15) + 10);
 *     lerp(a, b, t) = a + t*(b - a).
 *   - Lattice hash h(x, y, z, w) = the SECOND word of TEA((x, y), key', rounds), key' = key
 *     with z added to word 2 and w to word 0 (2D: z = w = 0), then h ^= h >> 16,
 *     h *= 0x7FEB352D (wrapping), h ^= h >> 15. value(h) = (h >> 8) * 2^-24 * 2 - 1.
 *   - white: value(h) of the sample's cell. In [-1, 1).
 *   - value: value(h) of the cell's corners, lerped with the fades along x, then y, z, w (the
 *     corners 0 before 1 on each axis). In [-1, 1).
 *   - gradient, 2D (isotropic): per corner of the cell, d = t - corner (t - 1 on the corner's
 *     upper axes), d2 = dx*dx + dy*dy, q = 1 - d2, 0 if not positive, q = q*q, q = q*q, term =
 *     q * (gx*dx + gy*dy), g by bits 31..28 of h: pair (a, b) = (0.980785251, 0.195090324)
 *     or, bit 28 set, (0.831469595, 0.555570245); bit 29 swaps them to (b, a); bit 31 negates
 *     x, bit 30 y. Sum ((00 + 10) + (01 + 11)) * 3.16049 (corner bits x = 1, y = 2).
 *   - gradient, 3D/4D: corner hash hg = h(x, y ^ (z * 0x9E3779B9) ^ (w * 0x85EBCA6B), 0, 0)
 *     (products wrapping; 3D: w = 0). Windows per axis: win(t) = ((o*o)*o) * ((3.5*d2 - 2)*d2
 *     + 1) with d2 = t*t, o = 1 - d2; w0 = win(t) for the lower corner, w1 = win(t - 1) for
 *     the upper. Each corner's g . d (below) is summed along x as w0*A + w1*B (A the corner
 *     with x bit 0), then the results along y, z, w the same way with those axes' windows;
 *     times 2.4427 (3D) or 2.0494 (4D). 3D g: the edge pair p = ((hg & 0x0FFFFFFF) * 3) >> 28
 *     (wrapping; 0: x, y; 1: y, z; 2: x, z), g . d = (+-first) + (+-second), bit 31 and 30
 *     negating; 4D g: zero axis (hg >> 27) & 3, the other three offsets in axis order negated
 *     by bits 31, 30, 29, summed (first + second) + third. In [-1, 1]; 0 on lattice points.
 *   - Fractals over a base kind: sum = 0, amp = 1, freq = 1; octave o samples the base at
 *     (x, y, z, w) * freq (freq built by repeated float multiplication by the lacunarity) under
 *     the key with word 3 increased by o * 0x9E3779B9, the periods and cell offsets multiplied
 *     by mul^o (mul: the lacunarity if it is an integer 1..65536, else 1). term: fbm n, ridged
 *     1 - 2|n|, billow 2|n| - 1, ping-pong (pp((n + 1) * s) - 0.5) * 2 with pp(t) = t - floor(t
 *     * 0.5) * 2 reflected as 2 - t above 1; wt: (n + 1) * 0.5, 1 - |n|, |n|, pp(...). sum +=
 *     amp * term; amp = (amp * (1 + weighted * (wt - 1))) * gain. Result sum * norm, norm =
 *     1 / (the sum of gain^o in float) computed once in float on the host, clamped to [-1, 1].
 *   - Domain warp: displacement a = warp amp * gradient fBm(p * warp freq) (warp octaves, the
 *     lacunarity and gain, weighted 0) under the key with word 1 increased by (a + 1) *
 *     0x6A09E667, periods times the warp frequency (an integer when tiling), offsets times it
 *     if it is an integer 1..65536 (else 1); every axis is displaced from the unwarped point.
 *   - Derivatives (gradient, 2D/3D): 2D per corner q4 * g_a - (8 * (q*q*q) * (g . d)) * d_a
 *     (q before squaring), summed as the value, times the scale; 3D by the product rule along
 *     the sums: w0*A + w1*B along axis k has derivative (w0*dA + w1*dB) + (w0'*A + w1'*B) on
 *     k, w0*dA + w1*dB on the others, w' = ((2*t) * (o*o)) * (o * (7*d2 - 2) - 3 * ((3.5*d2 -
 *     2)*d2 + 1)) of the corner's offset t (t, t - 1), the corners' derivatives their
 *     gradients, then the scale. fBm: dsum += amp * (freq * dn), times norm.
 * The classic 0.1 noise (8 gradients, separable fade, no hash mix) stays in teanoise_core.h
 * for the fog renderer. */

/* Simplex and cellular noise, exactly (include/teanoise_core.h is the code; float constants are
 * the decimal literals there, rounded once to float; every operation rounds to float):
 *   - simplex 4D first turns (x, y, z, w) into the lattice's frame: with A 0.601500955008,
 *     B 0.371748034460, C 0.707106781187, X = (A*y + C*z) + B*w, Y = (C*x + B*y) - A*w,
 *     Z = (C*x - B*y) + A*w, W = (C*z - A*y) - B*w, and goes on with (X, Y, Z, W).
 *   - simplex, n = 2, 3, 4 axes: s = (sum of the coordinates, added in axis order) * F_n;
 *     skewed p_a + s per axis a, cell floor of it (tn cell rule above), t_a its fraction; rank
 *     of each axis: for the pairs xy xz yz (xw yw zw in 4D), in that order, the first axis
 *     scores 1 if t_first > t_second, else the second does. Corner 0 is the cell, corner c
 *     (1..n) adds 1 on every axis of rank >= n - c; u = (sum of t in axis order) * G_n, d0_a =
 *     t_a - u, corner c's offset (d0_a - step_a) + G_n * c (G_n * c a float product; corner 0
 *     has d0). Weight a = ((0.5 - d_x^2) - d_y^2) [- d_z^2] [- d_w^2], 0 if not > 0; the
 *     corner's term ((a*a)*(a*a)) * (g . d). sum = 0, then sum = sum + term in corner order;
 *     the value is sum * S_n. F2 0.366025403784, G2 0.211324865405, S2 99.15; F3 1/3
 *     (0.333333333333), G3 0.166666666667, S3 76.84; F4 0.309016994375, G4 0.138196601125,
 *     S4 62.74. Corner hashes: the lattice hash h(i, j[, l[, m]]) above. Periods and cell
 *     offsets do not apply (the library rejects them for simplex).
 *   - simplex gradients from the corner hash m. 2D:
 *     g = m >> 27, q = g >> 3, j = g & 7, c = C[j], s = j ? C[8 - j] : 0 with C = cos(j *
 *     11.25 deg) rounded (1, 0.980785280, 0.923879533, 0.831469612, 0.707106781, 0.555570233,
 *     0.382683432, 0.195090322); (gx, gy) = (c, s), (-s, c), (-c, -s), (s, -c) for q = 0..3;
 *     g . d = gx*dx + gy*dy. 3D: the twelve cube edges, equally likely, by g = ((m >> 16) *
 *     12) >> 16: g < 4 (+-1, +-1, 0), g < 8 (+-1, 0, +-1), else (0, +-1, +-1), the first
 *     non-zero axis negated where bit 0 of g is set, the second where bit 1 is; g . d the sum
 *     of the two signed offsets. 4D:
 *     g = m >> 27: axis g >> 3 is left out, the other three in axis order are negated where
 *     bit 2, 1, 0 of g is set; g . d = (a + b) + c of those.
 *   - simplex derivatives (2D, 3D): per corner b = a*a, t = ((b*a)*(g . d))*8, value part
 *     (b*b)*(g . d), axis part (b*b)*g_axis - t*d_axis; each of v, dx, dy, dz summed from 0
 *     in corner order and multiplied by S_n (v equals the noise; 2D dz = 0).
 *   - cellular, 2D/3D: cell c of each axis as above (cell offset, period), t the fraction;
 *     neighbours dz outer, dy, dx inner in -1, 0, 1: cell (c + d) with the period's wrap
 *     (c - 1 of cell 0 is P - 1). Its lattice hash h (2D h(x, y), 3D h(x, y, z)) gives u per
 *     axis (2D (h >> 16) and (h & 0xFFFF) times 2^-16; 3D (h >> 21) and ((h >> 10) & 0x7FF)
 *     times 2^-11, (h & 0x3FF) times 2^-10), o = 0.5 + jitter * (u - 0.5), e = d + o,
 *     difference e - t per axis; distance Euclidean dx*dx + (dy*dy [+ dz*dz]), Manhattan
 *     |dx| + (|dy| [+ |dz|]) or Chebyshev max(|dx|, max(|dy|[, |dz|])). Per candidate
 *     F2 = min(F2, max(F1, d)), F1 = min(F1, d) from 3e38; the nearest cell is the first
 *     candidate with d < F1. Euclidean F1, F2 then become tn_core_sqrt_f32's (bit seed
 *     0x5F375A86, two Newton steps, one correction: only +, -, *). F1, F2, F2 - F1: v * A - 1
 *     clamped to [-1, 1], A = 2 / D from tn_core_cellular_scale's table; cell value: the
 *     nearest cell's hash under the key with word 1 plus 0x9E3779B9, as white noise. */

typedef enum tn_noise_kind {
    TN_NOISE_WHITE = 0,    /* one hash per integer cell, in [-1, 1) */
    TN_NOISE_GRADIENT = 1, /* gradient noise 2D (isotropic), 3D, 4D, in [-1, 1] */
    TN_NOISE_FBM = 2,      /* gradient noise with the fBm fractal (fractal NONE means FBM) */
    TN_NOISE_VALUE = 3,    /* lattice values with the quintic fade, 2D/3D/4D, in [-1, 1) */
    TN_NOISE_SIMPLEX = 4,  /* simplex noise, 2D/3D/4D, in [-1, 1]; no tiling, no cell offsets */
    TN_NOISE_CELLULAR = 5  /* cellular (Worley) noise, 2D/3D, in [-1, 1]; tiles */
} tn_noise_kind;

/* What cellular noise returns: the distance to the nearest feature point (F1), to the second
 * nearest (F2), their difference, or a value per cell (the nearest point's cell). */
typedef enum tn_cell_return {
    TN_CELL_F1 = 0,
    TN_CELL_F2 = 1,
    TN_CELL_F2_F1 = 2,
    TN_CELL_VALUE = 3
} tn_cell_return;

/* Cellular noise's distance. */
typedef enum tn_distance {
    TN_DISTANCE_EUCLIDEAN = 0,
    TN_DISTANCE_MANHATTAN = 1,
    TN_DISTANCE_CHEBYSHEV = 2
} tn_distance;
#define TN_NOISE_KIND_COUNT 6

/* Fractals over any kind (tn_noise_params.fractal). */
typedef enum tn_fractal {
    TN_FRACTAL_NONE = 0,    /* one octave of the kind */
    TN_FRACTAL_FBM = 1,     /* fractional Brownian motion */
    TN_FRACTAL_RIDGED = 2,  /* 1 - 2|n| per octave */
    TN_FRACTAL_BILLOW = 3,  /* 2|n| - 1 per octave (turbulence) */
    TN_FRACTAL_PINGPONG = 4 /* a triangle wave of the octave's value */
} tn_fractal;

/* Noise parameters. Start from tn_noise_params_default() and change what you need. */
typedef struct tn_noise_params {
    tn_key key;       /* gradient/hash key; default TN_KEY_FIXED */
    unsigned rounds;  /* TEA rounds per lattice hash, 1..64; default 4 (white noise wants 6) */
    unsigned octaves; /* fractal octaves, 1..32; default 6 */
    float lacunarity; /* frequency ratio per octave, > 0; default 2 */
    float gain;       /* amplitude ratio per octave, > 0; default 0.5 */
    uint32_t period;  /* tiling period in lattice cells (octave 0) of every axis whose
                         periods[] entry is 0; 0 = none. With tiling the lacunarity must be an
                         integer and period * lacunarity^(octaves-1) must fit in 31 bits */
    /* since 0.2 */
    uint32_t periods[4];   /* per-axis periods x, y, z, w (0: `period`) */
    tn_fractal fractal;    /* default NONE (TN_NOISE_FBM: NONE means FBM) */
    float weighted;        /* weighted strength in [0, 1]: octaves scaled by the previous
                              octave's value; default 0 */
    float pingpong;        /* ping-pong strength, > 0; default 2 */
    float warp_amp;        /* domain warp amplitude in lattice units, 0 = off (default) */
    float warp_freq;       /* the warp field's frequency, > 0; default 1 */
    unsigned warp_octaves; /* fBm octaves of the warp field, 1..32; default 1 */
    unsigned derivative;   /* fills: 0 the value (default), 1, 2, 3 its d/dx, d/dy, d/dz
                              (gradient noise, 2D/3D, fractal NONE or FBM, weighted 0, no
                              warp) */
    /* cellular noise */
    tn_cell_return cell_return; /* default TN_CELL_F1 */
    tn_distance distance;       /* default TN_DISTANCE_EUCLIDEAN */
    float jitter;               /* feature point spread inside its cell, 0..1; default 1 */
} tn_noise_params;

/* The defaults: TN_KEY_FIXED, 4 rounds, 6 octaves, lacunarity 2, gain 0.5, no tiling, no
 * fractal, weighted 0, ping-pong 2, no warp (freq 1, 1 octave), the value. 4 rounds suit
 * gradient, value noise and fractals; white noise, whose hashes are the values themselves,
 * wants TN_ROUNDS_WHITE_DEFAULT (6), which is what teagen noise white uses. */
TN_API void tn_noise_params_default(tn_noise_params *p);

/* Check parameters; TN_OK or the reason they are unusable. */
TN_API tn_status tn_noise_params_check(const tn_noise_params *p);

/* Which kinds tile: white, gradient, value, fBm and cellular tile on every axis with its own
 * period; simplex does not (its lattice is skewed): a period, or a grid cell offset, with
 * simplex noise is TN_ERR_UNSUPPORTED. Cellular noise is 2D or 3D (dims 4:
 * TN_ERR_UNSUPPORTED); simplex has derivatives in 2D and 3D (tn_noise_deriv_point). */

/* Point functions: the slow path (use tn_noise_fill for images). Parameters must pass
 * tn_noise_params_check (they are not re-checked here; out-of-range rounds are clamped into
 * 1..64). Coordinates are lattice units: one integer cell per unit. Float coordinates resolve
 * 2^-24 of their magnitude: for |coordinate| beyond about 2^16 the noise turns blocky; put the
 * large part in the grid's cell offset (tn_grid_origin) instead. A NULL p gives NaN, here and
 * in the simplex and cellular functions below. tn_gradient2/3 and tn_fbm2/3 ignore the
 * fractal, warp and derivative fields (fBm is FBM with the octaves, lacunarity, gain and
 * weighted strength); tn_noise_point honours every field. */
TN_API float tn_white2(const tn_noise_params *p, float x, float y);
TN_API float tn_white3(const tn_noise_params *p, float x, float y, float z);
TN_API float tn_gradient2(const tn_noise_params *p, float x, float y);
TN_API float tn_gradient3(const tn_noise_params *p, float x, float y, float z);
TN_API float tn_fbm2(const tn_noise_params *p, float x, float y);
TN_API float tn_fbm3(const tn_noise_params *p, float x, float y, float z);

/* Simplex noise (an OpenSimplex2-style skewed simplex lattice, 32 gradient directions in 2D)
 * in [-1, 1], 2D, 3D and 4D; p's period is ignored (simplex noise does not tile). */
TN_API float tn_simplex2(const tn_noise_params *p, float x, float y);
TN_API float tn_simplex3(const tn_noise_params *p, float x, float y, float z);
TN_API float tn_simplex4(const tn_noise_params *p, float x, float y, float z, float w);

/* Cellular (Worley) noise in [-1, 1] with p->cell_return, p->distance and p->jitter; tiles
 * with p's periods. */
TN_API float tn_cellular2(const tn_noise_params *p, float x, float y);
TN_API float tn_cellular3(const tn_noise_params *p, float x, float y, float z);

/* Any kind, fractal, warp and derivative of p, in dims 2..4, at cell offset cell[a] (NULL:
 * none) plus x[a] (x[0..dims-1] read): exactly what tn_noise_fill puts at a grid sample with
 * those coordinates. NaN if kind, dims or the derivative request is unusable (see
 * tn_noise_fill's statuses). */
TN_API float tn_noise_point(const tn_noise_params *p, tn_noise_kind kind, int dims,
                            const float x[4], const int64_t cell[4]);

/* A value with its analytic derivatives. */
typedef struct tn_noise_deriv {
    float v, dx, dy, dz; /* dz 0 in 2D */
} tn_noise_deriv;

/* Gradient or simplex noise (kind GRADIENT or SIMPLEX, or FBM / fractal FBM with weighted 0)
 * and its derivatives at
 * (x, y[, z]) for dims 2 or 3; v equals tn_noise_point's value bit for bit. TN_ERR_INVALID_
 * ARGUMENT / TN_ERR_UNSUPPORTED as tn_noise_fill with p->derivative set. */
TN_API tn_status tn_noise_deriv_point(const tn_noise_params *p, tn_noise_kind kind, int dims,
                                      const float x[3], tn_noise_deriv *out);

/* A regular grid of sample positions: sample (i, j), 0 <= i < width, 0 <= j < height, is taken
 * at x = x0 + (float)i * dx, y = y0 + (float)j * dy and, for 3D and 4D noise, at z and w. Each
 * operation is rounded to float, in that order, on every backend. The lattice is shifted by
 * cell[a] whole cells per axis (x, y, z, w): the noise at sample (i, j) is the noise at
 * (cell[0] + x, cell[1] + y, ...), so a tile far from the origin keeps full float resolution. */
typedef struct tn_grid {
    uint32_t width, height;
    float x0, y0, dx, dy;
    int dims;   /* 2, 3 or 4 */
    float z;    /* the slice, for dims >= 3 */
    float w;    /* the 4th coordinate, for dims 4 (since 0.2) */
    int64_t cell[4]; /* lattice cell offsets (since 0.2), |cell| < 2^31 */
} tn_grid;

/* A grid of width x height samples, dx = dy = scale, from (0, 0); dims 2. */
TN_API tn_grid tn_grid_make(uint32_t width, uint32_t height, float scale);

/* The largest grids a noise fill takes (every backend): width and height at most
 * TN_GRID_SIDE_MAX, width * height at most TN_GRID_SAMPLES_MAX. */
#define TN_GRID_SIDE_MAX ((uint32_t)1 << 24)    /* 2^24 */
#define TN_GRID_SAMPLES_MAX ((uint64_t)1 << 34) /* 2^34 */

/* Put the grid's origin at the double-precision point (x0, y0, z, w): the integer parts
 * (floor) go to cell[], the remainders to x0, y0, z, w. TN_ERR_INVALID_ARGUMENT for a
 * non-finite coordinate or one of magnitude 2^31 - 1 or more. Simplex noise takes no cell
 * offsets: set its grid's x0, y0, z, w directly instead. */
TN_API tn_status tn_grid_origin(tn_grid *g, double x0, double y0, double z, double w);

/* Fill out[j * width + i] with noise of `kind` at grid sample (i, j). Equal, bit for bit, to
 * tn_noise_point at the same coordinates; threads = 0 uses every core. Larger grids than
 * TN_GRID_SIDE_MAX per side or TN_GRID_SAMPLES_MAX in all give TN_ERR_OVERFLOW;
 * TN_ERR_UNSUPPORTED for a kind this build lacks, or derivatives of a kind or fractal without
 * them. */
TN_API tn_status tn_noise_fill(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                               float *out, unsigned threads);

/* tn_noise_fill reporting its progress in samples (done of width * height). */
TN_API tn_status tn_noise_fill_progress(const tn_noise_params *p, tn_noise_kind kind,
                                        const tn_grid *g, float *out, unsigned threads,
                                        const tn_progress *progress);

/* Rows row0 .. row0 + rows - 1 of the grid into out[(j - row0) * width + i]: the same values as
 * those rows of tn_noise_fill, so an image split by rows (over processes, machines: teagen-mpi)
 * is the whole image. rows 0, or row0 + rows beyond the grid's height, is
 * TN_ERR_INVALID_ARGUMENT. Progress in samples (done of width * rows). */
TN_API tn_status tn_noise_fill_rows(const tn_noise_params *p, tn_noise_kind kind,
                                    const tn_grid *g, uint32_t row0, uint32_t rows, float *out,
                                    unsigned threads, const tn_progress *progress);

/* ---- image and data files ---------------------------------------------------------------- */

/* Output formats. Values of PNG and PGM are clamped to [0, 1] and quantised round half up,
 * floor(v * maxval + 0.5) with maxval 255 or 65535 (NaN gives 0); EXR, NPY and RAW keep the
 * floats as given, bit for bit. */
typedef enum tn_format {
    TN_FORMAT_NONE = 0,
    TN_FORMAT_PNG = 1, /* 8- or 16-bit grey, or 8-bit RGB */
    TN_FORMAT_EXR = 2, /* 32-bit float, "Y" or "R", "G", "B" channels, ZIP compressed */
    TN_FORMAT_PGM = 3, /* binary P5, 8- or 16-bit */
    TN_FORMAT_NPY = 4, /* NumPy float32, shape (height, width) or (height, width, 3) */
    TN_FORMAT_RAW = 5  /* float32 little-endian, row-major, no header */
} tn_format;

/* The format named by a path's extension (.png .exr .pgm .npy .raw), or TN_FORMAT_NONE. */
TN_API tn_format tn_format_from_path(const char *path);

/* An image of width x height pixels with 1 (grey) or 3 (RGB) interleaved float channels. */
typedef struct tn_image {
    uint32_t width, height;
    unsigned channels;
    const float *data;
} tn_image;

/* Write an image to path through a tn_output (below: a temporary file renamed into place, links
 * followed, descriptors and devices written in place). format TN_FORMAT_NONE takes the format
 * from the path's extension. bits is 8 or 16 for PNG/PGM grey (PNG RGB is 8-bit only, PGM is
 * grey only), ignored otherwise. Arguments are checked before the target is touched:
 * TN_ERR_INVALID_ARGUMENT (NULL, a zero size, channels not 1 or 3, bad bits), TN_ERR_FORMAT (no
 * known format), TN_ERR_OVERFLOW (too large for the format). Then the statuses of
 * tn_output_open() and tn_output_write(), and TN_ERR_LIBPNG, TN_ERR_OPENEXR, TN_ERR_NOMEM. A
 * failure leaves no partial file and an existing target intact. */
TN_API tn_status tn_write_image(const char *path, tn_format format, const tn_image *img,
                                unsigned bits);

/* tn_write_image reporting its progress in rows (done of img->height) as they are encoded. */
TN_API tn_status tn_write_image_progress(const char *path, tn_format format, const tn_image *img,
                                         unsigned bits, const tn_progress *progress);

/* The largest NPY header tn_npy_header() makes. */
#define TN_NPY_HEADER_MAX 192

/* The NPY v1.0 header of a C-order array for programs that write the values themselves (as
 * TN_FORMAT_NPY's writer does for images): the magic "\x93NUMPY", version 1.0, the header's
 * length as a little-endian uint16, then the dict {'descr': DESCR, 'fortran_order': False,
 * 'shape': (...), } padded with spaces and ended by '\n' so that the values start at a multiple
 * of 64 bytes. descr is NumPy's type string ("<f4", "<f8", "<i4", "<i8": the values are then
 * written little-endian), 1 to 16 characters without quotes or backslashes; shape holds ndims
 * (1 to 3) sizes. The header goes into head and its length into *len. TN_ERR_INVALID_ARGUMENT
 * for NULL or arguments out of those ranges. */
TN_API tn_status tn_npy_header(const char *descr, const uint64_t *shape, unsigned ndims,
                               unsigned char head[TN_NPY_HEADER_MAX], size_t *len);

/* ---- output files ------------------------------------------------------------------------ */
/* The library's one way of writing a file, open to programs for their own data: a failed or
 * abandoned output never leaves a partial file, and an existing target stays intact until the
 * new one is complete. Where the target is:
 *   - a new or regular file: the data goes to ".NAME.tmp.XXXXXX" in the same folder, which
 *     tn_output_commit() syncs and renames over NAME. A replaced file keeps its permission bits
 *     (and, where the process may, its owner and group); a new one gets 0666 & ~umask. Being a
 *     new file, it is no longer one with the old file's other hard links.
 *   - a symbolic link: it is followed (40 links at most); the file it resolves to is written as
 *     above, the temporary file beside it, and the link stays a link. A dangling link creates
 *     the file it names.
 *   - /dev/stdin, /dev/stdout, /dev/stderr, /dev/fd/N or /proc/self/fd/N (named, or reached
 *     through links): that descriptor of this process, written in place whatever it is open on,
 *     as tn_output_open_fd() does (so "/dev/stdout" with standard output on a file writes that
 *     file at its current offset, appending if it was opened to append).
 *   - anything else that exists and is not a folder (a terminal, a FIFO, /dev/null, a device):
 *     opened and written in place. A FIFO without a reader fails at once (TN_ERR_NO_READER)
 *     instead of blocking.
 * An output is used by one thread at a time. */
typedef struct tn_output tn_output;

/* Open an output for path. Fails with TN_ERR_INVALID_ARGUMENT (NULL, ""), TN_ERR_NOT_FOUND,
 * TN_ERR_NOT_DIRECTORY, TN_ERR_IS_DIRECTORY, TN_ERR_PERMISSION, TN_ERR_READ_ONLY,
 * TN_ERR_NAME_TOO_LONG, TN_ERR_SYMLINK_LOOP, TN_ERR_NO_READER, TN_ERR_BAD_DESCRIPTOR,
 * TN_ERR_DISK_FULL, TN_ERR_NOMEM or TN_ERR_IO; then *out is NULL and nothing was created. */
TN_API tn_status tn_output_open(tn_output **out, const char *path);

/* An output writing in place to the open descriptor fd, which stays open afterwards (the output
 * writes through a duplicate). TN_ERR_BAD_DESCRIPTOR if fd is not open for writing. */
TN_API tn_status tn_output_open_fd(tn_output **out, int fd);

/* Append n bytes (buffered). The first failure is kept: later writes and the commit return it.
 * Statuses: TN_ERR_DISK_FULL (ENOSPC, EDQUOT), TN_ERR_NO_READER (the pipe's reader went away;
 * SIGPIPE must be ignored or handled to see it), TN_ERR_FILE_TOO_LARGE, TN_ERR_BAD_DESCRIPTOR,
 * TN_ERR_IO. */
TN_API tn_status tn_output_write(tn_output *o, const void *data, size_t n);

/* Encode an image into o (which must not have been written yet, for the formats to be valid
 * files), as tn_write_image does; progress in rows as for tn_write_image_progress (may be NULL).
 * TN_FORMAT_NONE takes the format from the path o was opened with (TN_ERR_FORMAT for a
 * descriptor). A failure makes o fail: its commit returns the status. */
TN_API tn_status tn_output_write_image(tn_output *o, tn_format format, const tn_image *img,
                                       unsigned bits, const tn_progress *progress);

/* Flush, sync and rename the temporary file into place (in place: flush), then free o. On any
 * failure, also an earlier write's, the temporary file is removed and the status returned. NULL
 * gives TN_ERR_INVALID_ARGUMENT. */
TN_API tn_status tn_output_commit(tn_output *o);

/* Throw the data away: close, remove the temporary file, free o. Accepts NULL. */
TN_API void tn_output_abort(tn_output *o);

/* The temporary file's path while o has one (NULL when written in place); valid until o is
 * committed or aborted. A program that dies on a signal may unlink() it from its handler, so
 * that even an interrupted run leaves nothing behind. */
TN_API const char *tn_output_temp_path(const tn_output *o);

/* ---- OpenCL backend ---------------------------------------------------------------------- */
/* TN_SECTION_OPENCL_BEGIN (owned by cl/) */
/* Every OpenCL device of every platform, numbered in one list (platforms in the loader's order,
 * then each platform's devices): that index is what --devices and tn_cl_params.devices name.
 * A context opens some of them; each device's stream key is tn_generate_key(ik, d0, seed) with
 * its device identifier d0 (tn_cl_device_info), so every device of a system gets its own stream
 * (mode a), or one stream is split over the devices by counter range (mode b, TN_CL_ALL), equal
 * to tn_fill_bytes() whatever the number of devices. In the default TN_CL_IDS_AUTO mode d0
 * follows the hardware's identity (UUID, else PCI address, else vendor, name and index): another
 * card, or the same job on another machine, gets another stream with the same seed. Runs that
 * must repeat on other hardware use TN_CL_IDS_INDEX (d0 = list index, as in the paper), or pass
 * the keys themselves. Kernels are the core's (teanoise_core.h) built from sources embedded in
 * the library; $TEANOISE_CL_DIR may name a folder whose teanoise_core.h, tn_stream.cl or
 * tn_noise.cl replace the embedded ones (debugging). Built without OpenCL, every tn_cl_ function
 * returns TN_ERR_UNSUPPORTED (tn_cl_available() says 0). To have the results stay on the
 * device, in your own buffers on your own context and queue, see teanoise_cl.h; to compute them
 * in your own kernels, teanoise_core.h. */

/* Where a device's identity came from. */
typedef enum tn_cl_id_source {
    TN_CL_ID_UUID = 0,  /* cl_khr_device_uuid */
    TN_CL_ID_PCI = 1,   /* cl_khr_pci_bus_info, or NVIDIA's CL_DEVICE_PCI_*_NV */
    TN_CL_ID_NAME = 2,  /* neither: vendor id, device name and list index */
    TN_CL_ID_INDEX = 3  /* the paper's plain index (TN_CL_IDS_INDEX) */
} tn_cl_id_source;

/* How device identifiers are made. */
typedef enum tn_cl_id_mode {
    TN_CL_IDS_AUTO = 0, /* d0 = tn_device_id of the identity text (see tn_cl_device_info) */
    TN_CL_IDS_INDEX = 1 /* d0 = the list index, as in the paper */
} tn_cl_id_mode;

#define TN_CL_TEXT_MAX 128

typedef struct tn_cl_device_info {
    unsigned index;          /* position in the device list */
    unsigned platform_index; /* position of its platform */
    char platform[TN_CL_TEXT_MAX];
    char name[TN_CL_TEXT_MAX];
    char vendor[TN_CL_TEXT_MAX];
    char version[TN_CL_TEXT_MAX]; /* CL_DEVICE_VERSION */
    char driver[TN_CL_TEXT_MAX];  /* CL_DRIVER_VERSION */
    uint32_t vendor_id;
    int is_gpu, is_cpu;
    int host_unified; /* device memory is host memory (CPU devices): output is written in place */
    uint64_t global_mem, max_alloc;
    unsigned compute_units;
    int has_uuid; /* uuid[] valid */
    uint8_t uuid[16];
    int has_pci; /* pci_* valid */
    uint32_t pci_domain, pci_bus, pci_device, pci_function;
    tn_cl_id_source id_source;
    /* The identity as text: "uuid:" + the UUID as 8-4-4-4-12 lower-case hex digits;
     * "pci:DDDD:BB:DD.F" (hex); "name:VVVV:NAME:#I" (vendor id in hex, name, list index); or
     * "index:I". The first source the device offers wins. */
    char identity[TN_CL_TEXT_MAX + 32];
    /* The device identifier fed to tn_generate_key: tn_device_id(identity), or the index
     * itself in index mode. */
    uint32_t d0;
} tn_cl_device_info;

/* 1 if this library was built with OpenCL, else 0. */
TN_API int tn_cl_available(void);

/* Describe the devices: up to cap entries into out (may be NULL when cap is 0) and the total in
 * *count. No OpenCL platform is not an error: *count is 0. */
TN_API tn_status tn_cl_list_devices(tn_cl_id_mode mode, tn_cl_device_info *out, unsigned cap,
                                    unsigned *count);

/* Context options. Start from tn_cl_params_default(). */
typedef struct tn_cl_params {
    const unsigned *devices; /* list indices to open (ndevices of them; NULL only with 0) */
    unsigned ndevices;       /* entries in devices; 0 = every device */
    tn_cl_id_mode id_mode;   /* default TN_CL_IDS_AUTO */
    size_t chunk_bytes;      /* output per kernel launch and device buffer; default 64 MiB */
    unsigned blocks_per_item; /* stream blocks per work-item: 1, 2, 4, 8 (scalar blocks, one
                                vector store) or 16, 32, 64 (uint16 lanes, for CPUs);
                                0 = 64 on CPUs, 2 elsewhere */
} tn_cl_params;

TN_API void tn_cl_params_default(tn_cl_params *p);

/* An open set of devices, each with its own OpenCL context, queues and program. */
typedef struct tn_cl_context tn_cl_context;

/* Open the devices of p (NULL = defaults). TN_ERR_NO_DEVICE when there is none or an index is
 * not in the list. Programs are built on first use, or by tn_cl_build(). */
TN_API tn_status tn_cl_context_create(tn_cl_context **out, const tn_cl_params *p);
TN_API void tn_cl_context_free(tn_cl_context *ctx); /* accepts NULL */

/* Build the programs now (else the first generating call does). TN_ERR_CL_BUILD: see
 * tn_cl_build_log(). A failed build is not retried by this context. */
TN_API tn_status tn_cl_build(tn_cl_context *ctx);

/* The log of a failed build, with the device it came from; "" when none. Owned by ctx. */
TN_API const char *tn_cl_build_log(const tn_cl_context *ctx);

/* The last failed OpenCL call in ctx: its OpenCL error code (0 if none) and, when call is not
 * NULL, its name ("clBuildProgram", ...). */
TN_API int tn_cl_last_error(const tn_cl_context *ctx, const char **call);

/* The name of an OpenCL error code ("CL_OUT_OF_RESOURCES"), or "unknown OpenCL error". */
TN_API const char *tn_cl_error_name(int code);

TN_API unsigned tn_cl_device_count(const tn_cl_context *ctx);
/* Device i of the context (0 <= i < count, in the order opened). */
TN_API tn_status tn_cl_device(const tn_cl_context *ctx, unsigned i, tn_cl_device_info *info);

/* Output per launch (and size of each of the two device buffers per device); rounded to whole
 * work-groups, clamped to what the devices allow. */
TN_API tn_status tn_cl_set_chunk_bytes(tn_cl_context *ctx, size_t bytes);

/* `device` in the generating calls: a context device index (mode a: that device alone) or: */
#define TN_CL_ALL (~0u) /* every device, the output split by counter range (mode b) */

/* Bytes [offset, offset + nbytes) of stream s, equal to tn_fill_bytes(), with its argument
 * checks and statuses (offset + nbytes above 2^64 is TN_ERR_OVERFLOW; exactly 2^64 is fine).
 * Large requests run in chunks, two device buffers per device, so each device's next kernel
 * overlaps the previous chunk's read-back into out; with TN_CL_ALL the chunks go to the devices
 * in turn, none larger than an equal share, so every device takes part. Devices whose memory is
 * host memory (CPUs) write the bulk in place, straight into out. */
TN_API tn_status tn_cl_fill_bytes(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                                  uint64_t offset, void *out, size_t nbytes);

/* Called with the stream's bytes in order, a chunk at a time; data is valid during the call. A
 * status other than TN_OK stops the generation and is returned. */
typedef tn_status (*tn_cl_sink)(void *user, const void *data, size_t n);

/* As tn_cl_fill_bytes(), handing the bytes to sink instead: while sink writes one chunk, the
 * devices compute and read back the next ones. */
TN_API tn_status tn_cl_generate(tn_cl_context *ctx, unsigned device, const tn_stream *s,
                                uint64_t offset, uint64_t nbytes, tn_cl_sink sink, void *user);

/* Many requests, few launches: the calls of tn_cl_fill_bytes() queued without waiting on each.
 * tn_cl_batch_add() checks a request as tn_cl_fill_bytes() does and queues it (out must stay
 * valid); tn_cl_batch_run() runs everything queued and returns when every out holds its bytes,
 * then the batch is empty and may be reused (also after a failure). Requests are packed, as
 * many as fit a chunk (tn_cl_set_chunk_bytes; a request that does not fit is cut), into one
 * launch of a kernel that computes each request's blocks in its own range of work-groups, from a
 * table uploaded once per device and run; launches alternate between each device's two buffers,
 * so one launch's read-back overlaps the next launch. Separate calls would cost a launch and a
 * wait each: on a GPU that is what decides the speed of small requests (docs/BENCHMARKS.md,
 * Table 2: 2048 x 1 MB at 256 MiB chunks, 1.17 TB/s on an H100). With TN_CL_ALL the launches go
 * to the devices in turn, in about equal shares. Devices whose memory is host memory (CPUs) run
 * the requests one by one in place (tn_cl_fill_bytes), where launches are cheap. */
typedef struct tn_cl_batch tn_cl_batch;
TN_API tn_status tn_cl_batch_create(tn_cl_context *ctx, unsigned device, tn_cl_batch **out);
TN_API void tn_cl_batch_free(tn_cl_batch *b); /* accepts NULL; the context must still be open */
TN_API tn_status tn_cl_batch_add(tn_cl_batch *b, const tn_stream *s, uint64_t offset, void *out,
                                 size_t nbytes);
TN_API tn_status tn_cl_batch_run(tn_cl_batch *b);

/* A noise image, equal to tn_noise_fill() (the same argument checks and statuses); with
 * TN_CL_ALL the rows are dealt to the devices. */
TN_API tn_status tn_cl_noise_fill(tn_cl_context *ctx, unsigned device, const tn_noise_params *p,
                                  tn_noise_kind kind, const tn_grid *g, float *out);

/* Benchmarks: kernels only, timed by OpenCL profiling events; nothing is read back. */
typedef enum tn_cl_bench_kernel {
    TN_CL_BENCH_STREAM = 0, /* the stream kernel under s's key and rounds */
    TN_CL_BENCH_STORE = 1   /* the same stores with no TEA: the baseline */
} tn_cl_bench_kernel;

typedef struct tn_cl_bench_params {
    tn_cl_bench_kernel kernel;
    tn_stream stream;        /* key, rounds and first counter */
    uint64_t bytes_per_call; /* rounded up to whole work-groups */
    unsigned calls;          /* launches enqueued back to back without waiting (>= 1); call i
                                writes region i of one buffer, or cycles through as many
                                regions as fit a device allocation */
    unsigned queues;         /* in-order queues per device the calls are dealt to, 1..8 */
    unsigned batch;          /* 0 or 1: a launch per call; B > 1: B consecutive calls per launch
                                of tn_cl_batch's kernel (its request table upload timed too) */
} tn_cl_bench_params;

typedef struct tn_cl_bench_result {
    uint64_t bytes;  /* written, in all */
    double kernel_s; /* sum over launches of END - START */
    double span_s;   /* first START to last END; with several devices the largest device's */
    double host_s;   /* host clock from the first enqueue to the end of clFinish */
} tn_cl_bench_result;

/* Run the calls on `device` (or spread round-robin over all with TN_CL_ALL), after one untimed
 * warm-up launch per device. */
TN_API tn_status tn_cl_bench(tn_cl_context *ctx, unsigned device, const tn_cl_bench_params *p,
                             tn_cl_bench_result *r);
/* TN_SECTION_OPENCL_END */

/* ---- distributions ----------------------------------------------------------------------- */
/* TN_SECTION_DIST_BEGIN (owned by lib/dist.c) */
/* Uniform, normal, exponential and integer variates from a stream, the same bits on every
 * backend (the C core and every vector variant, OpenCL devices, teagen sample): value i of a
 * draw depends only on (key, rounds, counter, i), so any offset, split, thread or device count
 * gives the same values. teanoise_core.h holds the transforms (only +, -, *, exact conversions
 * and bit reinterpretation; its own log, sqrt, sin, cos); exactly:
 *   float uniform [low, high):  word i: low + ((w >> 8) 2^-24) * (high - low), the difference
 *       rounded to float; a value that rounds up to high becomes the largest float below it.
 *   double uniform [low, high): block i, b = (y << 32) | x: low + ((b >> 11) 2^-53) * (high -
 *       low), capped the same way.
 *   float normal (Box-Muller):  block j gives values 2j and 2j+1: u = (x + 1/2) 2^-32 rounded to
 *       float, r = sqrt(-2 log u), angle 2 pi (y >> 5) 2^-27; mean + sd * (r cos), mean + sd *
 *       (r sin). |z| <= 6.7638 (u >= 2^-33).
 *   double normal:              blocks 2j, 2j+1 give values 2j, 2j+1: u = (b + 1/2) 2^-64 from
 *       block 2j, angle 2 pi (b >> 8) 2^-56 from block 2j+1. |z| <= 9.4926 (u >= 2^-65).
 *   exponential (rate lambda):  -log(u) * (1 / lambda), u as for the normals from word i (float,
 *       at most 22.87 / lambda) or block i (double, at most 45.06 / lambda); 1 / lambda is
 *       rounded to the type on the host.
 *   integers [low, high):       range = high - low; range < 2^32: word i, low + ((w * range) >>
 *       32), so each value has probability within 2^-32 of 1 / range (relative bias below
 *       range / 2^32); range >= 2^32 (int64 only): block i, low + the high 64 bits of b * range
 *       (bias below range / 2^64). No rejection, so index -> value stays a pure function; the
 *       values of a range are the same in int32 and int64.
 * Block numbers count from the stream's counter, modulo 2^64. docs/QUALITY.md gives the
 * accuracy of log, sqrt, sin and cos against libm and the statistics of the variates. */

typedef enum tn_dist_kind {
    TN_DIST_UNIFORM = 0,     /* p0 = low, p1 = high: low < high, both finite, high - low finite */
    TN_DIST_NORMAL = 1,      /* p0 = mean (finite), p1 = sd (finite, > 0) */
    TN_DIST_EXPONENTIAL = 2, /* p0 = rate lambda (finite, > 0, 1 / lambda finite) */
    TN_DIST_INTEGER = 3      /* low < high (within int32 for TN_TYPE_I32) */
} tn_dist_kind;

typedef enum tn_dist_type {
    TN_TYPE_F32 = 0, /* float: uniform, normal, exponential */
    TN_TYPE_F64 = 1, /* double: uniform, normal, exponential */
    TN_TYPE_I32 = 2, /* int32_t: integers */
    TN_TYPE_I64 = 3  /* int64_t: integers */
} tn_dist_type;

/* A distribution and its output type. For TN_TYPE_F32 the parameters are first rounded to
 * float (and must fit it); the checks apply to the rounded values. */
typedef struct tn_dist {
    tn_dist_kind kind;
    tn_dist_type type;
    double p0, p1;      /* uniform, normal, exponential parameters (above) */
    int64_t low, high;  /* integers: low <= value < high */
} tn_dist;

/* TN_OK if d describes a distribution teanoise draws, else TN_ERR_INVALID_ARGUMENT (NULL, an
 * unknown kind or type, a type the kind does not take, parameters out of range). */
TN_API tn_status tn_dist_check(const tn_dist *d);

/* A descriptor of kind (uniform, normal, exponential) and type with parameters p0, p1; and one
 * of integers low <= v < high of type (TN_TYPE_I32 or TN_TYPE_I64). Neither checks its
 * arguments: tn_dist_check and the fills do. */
TN_API tn_dist tn_dist_make(tn_dist_kind kind, tn_dist_type type, double p0, double p1);
TN_API tn_dist tn_dist_make_integer(tn_dist_type type, int64_t low, int64_t high);

/* Bytes per value of a type (4 or 8), 0 for an unknown type. */
TN_API size_t tn_dist_type_size(tn_dist_type type);

/* Values offset .. offset + n - 1 of distribution d over stream s into out (n values of d's
 * type, aligned for it). threads = 0 uses every core; the result never depends on threads or on
 * the vector variant. Checks in order: s (NULL: TN_ERR_INVALID_ARGUMENT, rounds:
 * TN_ERR_ROUNDS), d (tn_dist_check), offset + n above 2^64 or n values of more bytes than
 * SIZE_MAX (TN_ERR_OVERFLOW; exactly 2^64 is fine), then out (NULL or misaligned with n > 0:
 * TN_ERR_INVALID_ARGUMENT). */
TN_API tn_status tn_fill_dist(const tn_stream *s, const tn_dist *d, uint64_t offset, void *out,
                              size_t n, unsigned threads);

/* The typed forms of tn_fill_dist: the same values, checks and statuses. */
TN_API tn_status tn_fill_uniform_f32(const tn_stream *s, uint64_t offset, float *out,
                                     size_t n, float low, float high, unsigned threads);
TN_API tn_status tn_fill_uniform_f64(const tn_stream *s, uint64_t offset, double *out,
                                     size_t n, double low, double high, unsigned threads);
TN_API tn_status tn_fill_normal_f32(const tn_stream *s, uint64_t offset, float *out, size_t n,
                                    float mean, float sd, unsigned threads);
TN_API tn_status tn_fill_normal_f64(const tn_stream *s, uint64_t offset, double *out, size_t n,
                                    double mean, double sd, unsigned threads);
TN_API tn_status tn_fill_exponential_f32(const tn_stream *s, uint64_t offset, float *out,
                                         size_t n, float lambda, unsigned threads);
TN_API tn_status tn_fill_exponential_f64(const tn_stream *s, uint64_t offset, double *out,
                                         size_t n, double lambda, unsigned threads);
TN_API tn_status tn_fill_integers_i32(const tn_stream *s, uint64_t offset, int32_t *out,
                                      size_t n, int32_t low, int32_t high, unsigned threads);
TN_API tn_status tn_fill_integers_i64(const tn_stream *s, uint64_t offset, int64_t *out,
                                      size_t n, int64_t low, int64_t high, unsigned threads);

/* The same values computed on OpenCL devices (built from the same teanoise_core.h) into host
 * memory: `device` as for tn_cl_fill_bytes (TN_CL_ALL: chunks dealt to every device of ctx).
 * NULL ctx, then tn_fill_dist's checks and statuses, then the device; TN_ERR_UNSUPPORTED for a
 * double type on a device without cl_khr_fp64 (and, like every tn_cl_ call, in a build
 * without OpenCL). */
struct tn_cl_context;
TN_API tn_status tn_cl_fill_dist(struct tn_cl_context *ctx, unsigned device, const tn_stream *s,
                                 const tn_dist *d, uint64_t offset, void *out, size_t n);
/* TN_SECTION_DIST_END */

#ifdef __cplusplus
}
#endif

#endif /* TEANOISE_H */
