#!/usr/bin/env python3
"""Independent reference for teanoise's known-answer vectors.

Written from the specification in include/teanoise.h (the stream layout and the "noise,
exactly" block), not by translating lib/: table-driven gradients, Python integers masked to 32
bits, and every float32 operation done in double and rounded to float32 (exact for +, -, *
because 53 >= 2*24 + 2). Its TEA is checked against the published vectors first. Run once; its output, tests/kat/vectors.txt, is frozen and read
by the C tests:  python3 tests/kat/gen_vectors.py > tests/kat/vectors.txt
"""
import math
import struct

M = 0xFFFFFFFF
DELTA = 0x9E3779B9
FIXED = (0xA341316C, 0xC8013EA4, 0xAD90777D, 0x7E95761E)


def f32(x):
    return struct.unpack('<f', struct.pack('<f', x))[0]


def bits(x):
    return struct.unpack('<I', struct.pack('<f', x))[0]


def tea(v, k, rounds):
    y, z = v
    s = 0
    for _ in range(rounds):
        s = (s + DELTA) & M
        y = (y + ((((z << 4) & M) + k[0]) ^ (z + s) ^ ((z >> 5) + k[1]))) & M
        z = (z + ((((y << 4) & M) + k[2]) ^ (y + s) ^ ((y >> 5) + k[3]))) & M
    return y, z


def derive(ik, d0, d1):
    t = tea((d0, d1), ik, 16)
    u = tea((d0, d1), (ik[1], t[0], ik[3], t[1]), 16)
    return (u[0], t[0], u[1], t[1])


def stream_word(k, rounds, counter, index):
    c = (counter + index // 2) % (1 << 64)
    blk = tea((c & M, c >> 32), k, rounds)
    return blk[index % 2]


# ---- noise ------------------------------------------------------------------------------
def fade(t):
    t3 = f32(f32(t * t) * t)
    inner = f32(f32(t * f32(f32(t * 6.0) - 15.0)) + 10.0)
    return f32(t3 * inner)


def lerp(a, b, t):
    return f32(a + f32(t * f32(b - a)))


def cell(fl):
    if not (-2.0 ** 62 < fl < 2.0 ** 62):
        return 0
    return int(fl) & M


def wrap(c, period):
    if period == 0:
        return c
    sc = c - (1 << 32) if c & 0x80000000 else c
    return sc % period  # Python's % is already non-negative for period > 0


def nxt(c, period):
    n = (c + 1) & M
    return 0 if period and n == period else n


def hash2(x, y, k, r):
    return tea((x, y), k, r)[1]


def hash3(x, y, z, k, r):
    return tea((x, y), (k[0], k[1], (k[2] + z) & M, k[3]), r)[1]


def grad2(h):
    g = h >> 29
    table = [(1, 1), (-1, 1), (1, -1), (-1, -1), (1, 0), (-1, 0), (0, 1), (0, -1)]
    return table[g]


def dot2(h, dx, dy):
    gx, gy = grad2(h)
    return f32(f32(gx * dx) + f32(gy * dy))


def dot3(h, dx, dy, dz):
    g = h >> 28
    # the twelve edge vectors of improved noise, four repeated (Perlin 2002)
    vecs = [(1, 1, 0), (-1, 1, 0), (1, -1, 0), (-1, -1, 0), (1, 0, 1), (-1, 0, 1), (1, 0, -1),
            (-1, 0, -1), (0, 1, 1), (0, -1, 1), (0, 1, -1), (0, -1, -1), (1, 1, 0), (0, -1, 1),
            (-1, 1, 0), (0, -1, -1)]
    gx, gy, gz = vecs[g]
    terms = [(gx, dx), (gy, dy), (gz, dz)]
    nz = [f32(a * d) for a, d in terms if a != 0]
    # the two non-zero terms, added in the order the spec lists them (u then v)
    order = {0: (0, 1), 1: (0, 1), 2: (0, 1), 3: (0, 1), 4: (0, 2), 5: (0, 2), 6: (0, 2),
             7: (0, 2), 8: (1, 2), 9: (1, 2), 10: (1, 2), 11: (1, 2), 12: (1, 0), 13: (1, 2),
             14: (1, 0), 15: (1, 2)}[g]
    a, b = order
    return f32(f32(terms[a][0] * terms[a][1]) + f32(terms[b][0] * terms[b][1]))


def white(x, y, z, dims, k, r, period):
    ix = wrap(cell(math.floor(x)), period)
    iy = wrap(cell(math.floor(y)), period)
    if dims == 3:
        h = hash3(ix, iy, wrap(cell(math.floor(z)), period), k, r)
    else:
        h = hash2(ix, iy, k, r)
    return f32(f32(f32((h >> 8) * 2.0 ** -24) * 2.0) - 1.0)


def gradient2(x, y, k, r, period):
    fx, fy = float(math.floor(x)), float(math.floor(y))
    tx, ty = f32(x - fx), f32(y - fy)
    x0 = wrap(cell(fx), period)
    y0 = wrap(cell(fy), period)
    x1, y1 = nxt(x0, period), nxt(y0, period)
    u, v = fade(tx), fade(ty)
    sx, sy = f32(tx - 1.0), f32(ty - 1.0)
    n00 = dot2(hash2(x0, y0, k, r), tx, ty)
    n10 = dot2(hash2(x1, y0, k, r), sx, ty)
    n01 = dot2(hash2(x0, y1, k, r), tx, sy)
    n11 = dot2(hash2(x1, y1, k, r), sx, sy)
    return lerp(lerp(n00, n10, u), lerp(n01, n11, u), v)


def gradient3(x, y, z, k, r, period):
    f = [float(math.floor(c)) for c in (x, y, z)]
    t = [f32(c - fc) for c, fc in zip((x, y, z), f)]
    s = [f32(c - 1.0) for c in t]
    lo = [wrap(cell(fc), period) for fc in f]
    hi = [nxt(c, period) for c in lo]
    fd = [fade(c) for c in t]

    def corner(bx, by, bz):
        h = hash3(hi[0] if bx else lo[0], hi[1] if by else lo[1], hi[2] if bz else lo[2], k, r)
        return dot3(h, s[0] if bx else t[0], s[1] if by else t[1], s[2] if bz else t[2])

    a = lerp(corner(0, 0, 0), corner(1, 0, 0), fd[0])
    b = lerp(corner(0, 1, 0), corner(1, 1, 0), fd[0])
    c = lerp(corner(0, 0, 1), corner(1, 0, 1), fd[0])
    d = lerp(corner(0, 1, 1), corner(1, 1, 1), fd[0])
    return f32(lerp(lerp(a, b, fd[1]), lerp(c, d, fd[1]), fd[2]) * f32(2.0 / 3.0))


def fbm(x, y, z, dims, k, r, period, octaves, lac, gain):
    total, amp = 0.0, 1.0
    for _ in range(octaves):
        total = f32(total + amp)
        amp = f32(amp * gain)
    norm = f32(1.0 / total)
    acc, amp, freq, per = 0.0, 1.0, 1.0, period
    for o in range(octaves):
        ko = (k[0], k[1], k[2], (k[3] + o * DELTA) & M)
        px, py, pz = f32(x * freq), f32(y * freq), f32(z * freq)
        n = gradient3(px, py, pz, ko, r, per) if dims == 3 else gradient2(px, py, ko, r, per)
        acc = f32(acc + f32(amp * n))
        amp = f32(amp * gain)
        freq = f32(freq * lac)
        per = (per * int(lac)) & M if period else 0
    return f32(acc * norm)


# The column legend printed at the top of vectors.txt, so that the table can be read (and
# checked in another language) without this script.
LEGEND = [
    'One vector a line, fields separated by one space; lines starting with "#" are comments.',
    'ROUNDS, DIMS, PERIOD and OCTAVES are decimal; every other number is hex without "0x":',
    '32-bit words as 8 digits, COUNTER and INDEX as 16, floats as the 8 digits of their bits.',
    'tea ROUNDS K0 K1 K2 K3 V0 V1 OUT0 OUT1',
    '    tn_tea((V0, V1), key (K0, K1, K2, K3), ROUNDS) = (OUT0, OUT1)',
    'key IK0 IK1 IK2 IK3 D0 D1 R0 R1 R2 R3',
    '    tn_generate_key(key (IK0, IK1, IK2, IK3), D0, D1) = key (R0, R1, R2, R3)',
    'stream ROUNDS K0 K1 K2 K3 COUNTER INDEX WORD',
    '    tn_stream_word({key (K0, K1, K2, K3), ROUNDS, COUNTER}, INDEX) = WORD',
    'noise KIND DIMS ROUNDS K0 K1 K2 K3 PERIOD OCTAVES LACUNARITY GAIN X Y Z VALUE',
    '    KIND white, gradient or fbm; DIMS 2 or 3; the other fields are tn_noise_params (PERIOD',
    '    0: no tiling); tn_KIND2(p, X, Y) (Z unused) or tn_KIND3(p, X, Y, Z) = VALUE',
]


def main():
    # The reference's TEA must reproduce the published 32-round vectors before anything else.
    assert tea((0, 0), (0, 0, 0, 0), 32) == (0x41EA3A0A, 0x94BAA940)
    assert tea((0x01020304, 0x05060708), (0x01234567, 0x12345678, 0x23456789, 0x3456789A),
               32) == (0x773DC179, 0x878A81C0)
    out = []
    keys = [FIXED, (0, 0, 0, 0), (0x01234567, 0x12345678, 0x23456789, 0x3456789A),
            derive(FIXED, 1, 1234567)]
    # TEA at every round count, a few inputs and keys.
    for r in list(range(1, 65)):
        for k, v in ((keys[0], (0, 0)), (keys[2], (0x01020304, 0x05060708)),
                     (keys[3], (0xFFFFFFFF, 0x80000000))):
            e = tea(v, k, r)
            out.append('tea %d %08x %08x %08x %08x %08x %08x %08x %08x' % ((r,) + k + v + e))
    # Key derivation.
    for ik in (FIXED, (0, 0, 0, 0), (0xDEADBEEF, 0x01234567, 0x89ABCDEF, 0xFEEDFACE)):
        for d0, d1 in ((0, 0), (0, 1), (1, 0), (1, 1234567), (7, 0xFFFFFFFF), (0xFFFFFFFF, 42)):
            kk = derive(ik, d0, d1)
            out.append('key %08x %08x %08x %08x %08x %08x %08x %08x %08x %08x' %
                       (ik + (d0, d1) + kk))
    # Stream words: several counters, indices and rounds, including wrap of the low word.
    counters = [0, 1, 0xFFFFFFFF, 0x100000000, 0x123456789ABCDEF0, 0xFFFFFFFFFFFFFFFF]
    indices = [0, 1, 2, 3, 4095, 4096, 1000001, (1 << 33) + 5]
    for r in (1, 2, 3, 4, 5, 6, 8, 12, 16, 24, 32, 48, 64):
        for k in (keys[0], keys[3]):
            for c in counters:
                for i in indices:
                    out.append('stream %d %08x %08x %08x %08x %016x %016x %08x' %
                               ((r,) + k + (c, i, stream_word(k, r, c, i))))
    # Noise at fixed points.
    pts = [(0.0, 0.0, 0.0), (0.5, 0.5, 0.5), (0.25, 0.75, 0.125), (3.7, -2.2, 1.9),
           (-0.001, 123.456, -7.5), (1000.3, 2000.7, 3.3), (-65536.6, 17.1, -0.9),
           (12.0, 13.0, 14.0), (7.99, 7.01, 0.5)]
    pts = [tuple(f32(c) for c in p) for p in pts]
    for (k, r, period, octaves, lac, gain) in ((keys[0], 4, 0, 6, 2.0, 0.5),
                                               (keys[3], 2, 0, 3, 1.875, 0.625),
                                               (keys[0], 8, 16, 4, 2.0, 0.5),
                                               (keys[1], 1, 3, 2, 3.0, 0.25)):
        lac, gain = f32(lac), f32(gain)
        for x, y, z in pts:
            for dims in (2, 3):
                vals = {
                    'white': white(x, y, z, dims, k, r, period),
                    'gradient': (gradient3(x, y, z, k, r, period) if dims == 3
                                 else gradient2(x, y, k, r, period)),
                    'fbm': fbm(x, y, z, dims, k, r, period, octaves, lac, gain),
                }
                for kind, val in vals.items():
                    out.append('noise %s %d %d %08x %08x %08x %08x %d %d %08x %08x %08x %08x '
                               '%08x %08x' % ((kind, dims, r) + k + (period, octaves, bits(lac),
                                              bits(gain), bits(x), bits(y), bits(z), bits(val))))
    print('# teanoise known-answer vectors, from tests/kat/gen_vectors.py (independent reference)')
    print('\n'.join('# ' + line for line in LEGEND))
    print('\n'.join(out))


if __name__ == '__main__':
    main()
