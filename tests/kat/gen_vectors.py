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

import ref_simplex_cellular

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


# The 0.2 noise kinds ("noise, exactly"): per-axis periods and cell offsets, the mixed lattice
# hash, white, value and isotropic gradient noise in 2D..4D, fractals, warp and derivatives.
def lcell(fl, off, period):
    c = cell(fl)
    if period == 0:
        return (c + off) & M
    return (wrap(c, period) + off) % period


def lhash(c, k, r):
    x, y, z, w = (list(c) + [0, 0])[:4]
    kk = ((k[0] + w) & M, k[1], (k[2] + z) & M, k[3])
    h = tea((x, y), kk, r)[1]
    h ^= h >> 16
    h = (h * 0x7FEB352D) & M
    return h ^ (h >> 15)


def hval(h):
    return f32(f32(f32((h >> 8) * 2.0 ** -24) * 2.0) - 1.0)


def axes(p, dims, base):
    """Per axis: (lower cell, upper cell, offset t)."""
    out = []
    for a in range(dims):
        fl = float(math.floor(p[a])) if math.isfinite(p[a]) else p[a]
        t = f32(p[a] - fl) if math.isfinite(p[a]) else 0.0
        per, off = base['period'][a], base['offset'][a]
        c0 = lcell(fl, off, per)
        out.append((c0, nxt(c0, per), t))
    return out


def white_k(p, dims, base):
    cs = [lcell(float(math.floor(p[a])) if math.isfinite(p[a]) else p[a], base['offset'][a],
                base['period'][a]) for a in range(dims)]
    return hval(lhash(cs, base['key'], base['rounds']))


def corner_cells(ax, bitsel):
    return [ax[a][1] if (bitsel >> a) & 1 else ax[a][0] for a in range(len(ax))]


def value_k(p, dims, base):
    ax = axes(p, dims, base)
    fd = [fade(a[2]) for a in ax]
    vals = [hval(lhash(corner_cells(ax, i), base['key'], base['rounds']))
            for i in range(1 << dims)]
    # lerp along x first (pairs of corners differing in bit 0), then y, z, w
    for a in range(dims):
        vals = [lerp(vals[2 * j], vals[2 * j + 1], fd[a]) for j in range(len(vals) // 2)]
    return vals[0]


G2 = {0: (0.980785251, 0.195090324), 1: (0.831469595, 0.555570245)}
SCALE2 = f32(3.16049)
SCALE34 = {3: f32(2.4427), 4: f32(2.0494)}


def grad2_vec(h):
    a, b = (f32(v) for v in G2[(h >> 28) & 1])
    gx, gy = (b, a) if (h >> 29) & 1 else (a, b)
    return [-gx if h >> 31 else gx, -gy if (h >> 30) & 1 else gy]


def grad34_vec(h, dims):
    """The gradient as a vector of -1, 0, 1, and the axes of its non-zero terms in the order
    the dot product adds them."""
    if dims == 3:
        pair = [(0, 1), (1, 2), (0, 2)][((h & 0x0FFFFFFF) * 3 & M) >> 28]
    else:
        zero = (h >> 27) & 3
        pair = [a for a in range(4) if a != zero]
    g = [0.0] * dims
    for j, a in enumerate(pair):
        g[a] = -1.0 if (h >> (31 - j)) & 1 else 1.0
    return g, pair


def dot34(h, d, dims):
    g, axes_ = grad34_vec(h, dims)
    acc = None
    for a in axes_:
        t = -d[a] if g[a] < 0 else d[a]
        acc = t if acc is None else f32(acc + t)
    return acc


def corner2(h, d, want_deriv=False):
    d2 = f32(f32(d[0] * d[0]) + f32(d[1] * d[1]))
    q = f32(1.0 - d2)
    q = q if q > 0.0 else 0.0
    qq = f32(q * q)
    q4 = f32(qq * qq)
    g = grad2_vec(h)
    dot = f32(f32(g[0] * d[0]) + f32(g[1] * d[1]))
    if not want_deriv:
        return f32(q4 * dot)
    kk = f32(f32(8.0 * f32(qq * q)) * dot)
    return f32(q4 * dot), [f32(f32(q4 * g[a]) - f32(kk * d[a])) for a in range(2)]


def win(t):
    """The window f(t) = (1 - t^2)^3 (1 - 2 t^2 + 3.5 t^4) from d2 = t*t, in the documented
    order."""
    d2 = f32(t * t)
    o = f32(1.0 - d2)
    return f32(f32(f32(o * o) * o) * f32(f32(f32(f32(3.5 * d2) - 2.0) * d2) + 1.0))


def win_d(t):
    d2 = f32(t * t)
    o = f32(1.0 - d2)
    p = f32(f32(f32(f32(3.5 * d2) - 2.0) * d2) + 1.0)
    return f32(f32(f32(2.0 * t) * f32(o * o)) *
               f32(f32(o * f32(f32(7.0 * d2) - 2.0)) - f32(3.0 * p)))


def ghash(c, k, r):
    """3D/4D gradient noise's corner hash: the 2D hash of (x, y ^ z * 0x9E3779B9 ^ w *
    0x85EBCA6B), products wrapping."""
    if len(c) == 2:
        return lhash(c, k, r)
    y = c[1] ^ ((c[2] * 0x9E3779B9) & M)
    if len(c) > 3:
        y ^= (c[3] * 0x85EBCA6B) & M
    return lhash([c[0], y], k, r)


def gradient_k(p, dims, base, deriv=False):
    ax = axes(p, dims, base)
    hs = [ghash(corner_cells(ax, i), base['key'], base['rounds']) for i in range(1 << dims)]
    ds = [[f32(ax[a][2] - 1.0) if (i >> a) & 1 else ax[a][2] for a in range(dims)]
          for i in range(1 << dims)]
    if dims == 2:
        terms = [corner2(hs[i], ds[i], deriv) for i in range(4)]
        if not deriv:
            return f32(f32(f32(terms[0] + terms[1]) + f32(terms[2] + terms[3])) * SCALE2)
        v = f32(f32(f32(terms[0][0] + terms[1][0]) + f32(terms[2][0] + terms[3][0])) * SCALE2)
        dd = [f32(f32(f32(terms[0][1][a] + terms[1][1][a]) +
                      f32(terms[2][1][a] + terms[3][1][a])) * SCALE2) for a in range(2)]
        return v, dd
    # windows of each axis: the lower corner's f(t), the upper's f(t - 1)
    ws = [(win(a[2]), win(f32(a[2] - 1.0))) for a in ax]
    # per corner W (g . d), W the product of the windows, summed along x (corner pairs
    # differing in bit 0) as w0 * A + w1 * B, then along y, z, w
    vals = [dot34(hs[i], ds[i], dims) for i in range(1 << dims)]
    if not deriv:
        for a in range(dims):
            w0, w1 = ws[a]
            vals = [f32(f32(w0 * vals[2 * j]) + f32(w1 * vals[2 * j + 1]))
                    for j in range(len(vals) // 2)]
        return f32(vals[0] * SCALE34[dims])
    # derivatives (3D): each step w0 A + w1 B along axis k: the same sum of the derivatives,
    # plus w0' A + w1' B on axis k
    cur = [(vals[i], grad34_vec(hs[i], 3)[0]) for i in range(8)]
    for a in range(3):
        w0, w1 = ws[a]
        e0, e1 = win_d(ax[a][2]), win_d(f32(ax[a][2] - 1.0))
        nxt_ = []
        for j in range(len(cur) // 2):
            (va, da), (vb, db) = cur[2 * j], cur[2 * j + 1]
            dv = [f32(f32(w0 * da[k]) + f32(w1 * db[k])) for k in range(3)]
            dv[a] = f32(dv[a] + f32(f32(e0 * va) + f32(e1 * vb)))
            nxt_.append((f32(f32(w0 * va) + f32(w1 * vb)), dv))
        cur = nxt_
    v, dv = cur[0]
    return f32(v * SCALE34[3]), [f32(c * SCALE34[3]) for c in dv]


def base_k(kind, p, dims, base):
    return {'white': white_k, 'value': value_k, 'gradient': gradient_k}[kind](p, dims, base)


def pingpong(t):
    t = f32(t - f32(math.floor(f32(t * 0.5)) * 2.0))
    return t if t < 1.0 else f32(2.0 - t)


def frac_term(ftype, n):
    a = abs(n)
    if ftype == 'ridged':
        return f32(1.0 - f32(2.0 * a)), f32(1.0 - a)
    if ftype == 'billow':
        return f32(f32(2.0 * a) - 1.0), a
    if ftype == 'pingpong':
        raise AssertionError('handled by the caller')
    return n, f32(f32(n + 1.0) * 0.5)


def int_mul(v):
    return int(v) if 1.0 <= v <= 65536.0 and v == math.floor(v) else 1


def fractal(kind, ftype, p, dims, base, fr):
    if ftype == 'none':
        return base_k(kind, p, dims, base)
    total, amp = 0.0, 1.0
    for _ in range(fr['octaves']):
        total = f32(total + amp)
        amp = f32(amp * fr['gain'])
    norm = f32(1.0 / total)
    s, amp, freq, mul = 0.0, 1.0, 1.0, 1
    m = int_mul(fr['lac'])
    k = base['key']
    for o in range(fr['octaves']):
        bo = {'key': (k[0], k[1], k[2], (k[3] + o * DELTA) & M), 'rounds': base['rounds'],
              'period': [(c * mul) & M for c in base['period']],
              'offset': [(c * mul) & M for c in base['offset']]}
        n = base_k(kind, [f32(c * freq) for c in p], dims, bo)
        if ftype == 'pingpong':
            pp = pingpong(f32(f32(n + 1.0) * fr['pp']))
            t, wt = f32(f32(pp - 0.5) * 2.0), pp
        else:
            t, wt = frac_term(ftype, n)
        s = f32(s + f32(amp * t))
        amp = f32(f32(amp * f32(1.0 + f32(fr['weighted'] * f32(wt - 1.0)))) * fr['gain'])
        freq = f32(freq * fr['lac'])
        mul = (mul * m) & M
    r = f32(s * norm)
    return min(1.0, max(-1.0, r))


def noise_sample(kind, ftype, p, dims, base, fr, warp):
    """What a fill puts at a sample with these parameters (value; warp as specified)."""
    if warp['amp'] != 0.0:
        disp = []
        for a in range(dims):
            wb = dict(base)
            kk = base['key']
            wb['key'] = (kk[0], (kk[1] + (a + 1) * 0x6A09E667) & M, kk[2], kk[3])
            tiling = any(base['period'])
            pm = int(warp['freq']) if tiling else 1
            om = int_mul(warp['freq'])
            wb['period'] = [(c * pm) & M for c in base['period']]
            wb['offset'] = [(c * om) & M for c in base['offset']]
            wfr = dict(fr, octaves=warp['octaves'], weighted=0.0)
            v = fractal('gradient', 'fbm', [f32(c * warp['freq']) for c in p], dims, wb, wfr)
            disp.append(f32(warp['amp'] * v))
        p = [f32(p[a] + disp[a]) for a in range(dims)]
    return fractal(kind, ftype, p, dims, base, fr)


def deriv_sample(ftype, p, dims, base, fr, axis):
    if ftype == 'none':
        return gradient_k(p, dims, base, True)[1][axis]
    total, amp = 0.0, 1.0
    for _ in range(fr['octaves']):
        total = f32(total + amp)
        amp = f32(amp * fr['gain'])
    norm = f32(1.0 / total)
    ds, amp, freq, mul = 0.0, 1.0, 1.0, 1
    m = int_mul(fr['lac'])
    k = base['key']
    for o in range(fr['octaves']):
        bo = {'key': (k[0], k[1], k[2], (k[3] + o * DELTA) & M), 'rounds': base['rounds'],
              'period': [(c * mul) & M for c in base['period']],
              'offset': [(c * mul) & M for c in base['offset']]}
        _, d = gradient_k([f32(c * freq) for c in p], dims, bo, True)
        ds = f32(ds + f32(amp * f32(freq * d[axis])))
        amp = f32(amp * fr['gain'])
        freq = f32(freq * fr['lac'])
        mul = (mul * m) & M
    return f32(ds * norm)


def white(x, y, z, dims, k, r, period):
    return white_k([x, y, z][:dims], dims, plain_base(k, r, period))


def plain_base(k, r, period):
    return {'key': k, 'rounds': r, 'period': [period] * 4, 'offset': [0] * 4}


def gradient2(x, y, k, r, period):
    return gradient_k([x, y], 2, plain_base(k, r, period))


def gradient3(x, y, z, k, r, period):
    return gradient_k([x, y, z], 3, plain_base(k, r, period))


def fbm(x, y, z, dims, k, r, period, octaves, lac, gain):
    fr = {'octaves': octaves, 'lac': lac, 'gain': gain, 'weighted': 0.0, 'pp': 2.0}
    return fractal('gradient', 'fbm', [x, y, z][:dims], dims, plain_base(k, r, period), fr)


def noisex_lines(keys):
    """Every kind, fractal, dims, per-axis period, cell offset, warp and derivative."""
    out = []
    pts = [(0.0, 0.0, 0.0, 0.0), (0.5, 0.25, 0.75, 0.125), (3.7, -2.2, 1.9, -0.6),
           (-0.001, 123.456, -7.5, 2.25), (1000.3, 2000.7, 3.3, 4.4), (7.99, 7.01, 0.5, 0.5)]
    pts = [[f32(c) for c in q] for q in pts]
    cases = [
        # (kind, fractal, dims, key, rounds, periods, offsets, octaves, lac, gain, weighted,
        #  pingpong, warp (amp, freq, octaves), deriv)
        ('value', 'none', 2, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('value', 'none', 3, 3, 3, (0, 0, 0, 0), (5, -7, 0, 0), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('value', 'none', 4, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('gradient', 'none', 4, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('gradient', 'none', 4, 2, 5, (3, 4, 5, 6), (1, 2, 3, 4), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('white', 'none', 4, 3, 6, (0, 0, 0, 0), (-9, 4, 1, 2), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('gradient', 'none', 2, 0, 4, (8, 4, 0, 0), (3, -5, 0, 0), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('gradient', 'none', 2, 3, 4, (0, 0, 0, 0), (4000000, -123456, 0, 0), 1, 2.0, 0.5, 0.0,
         2.0, (0, 1, 1), 0),
        ('gradient', 'fbm', 3, 0, 4, (8, 4, 2, 0), (1, 2, 1, 0), 4, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('gradient', 'ridged', 2, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 5, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('value', 'billow', 3, 3, 4, (0, 0, 0, 0), (0, 0, 0, 0), 4, 1.875, 0.625, 0.5, 2.0,
         (0, 1, 1), 0),
        ('gradient', 'pingpong', 2, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 3, 2.0, 0.5, 0.0, 2.0,
         (0, 1, 1), 0),
        ('value', 'pingpong', 2, 2, 4, (0, 0, 0, 0), (0, 0, 0, 0), 3, 2.5, 0.5, 0.7, 1.5,
         (0, 1, 1), 0),
        ('gradient', 'fbm', 2, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 6, 2.0, 0.5, 1.0, 2.0, (0, 1, 1), 0),
        ('white', 'fbm', 2, 0, 6, (0, 0, 0, 0), (0, 0, 0, 0), 3, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 0),
        ('gradient', 'none', 2, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 1, 2.0, 0.5, 0.0, 2.0,
         (1.5, 0.5, 2), 0),
        ('value', 'fbm', 3, 3, 4, (0, 0, 0, 0), (2, 3, 4, 0), 3, 2.0, 0.5, 0.0, 2.0, (0.75, 2.0, 1), 0),
        ('gradient', 'ridged', 2, 0, 4, (8, 8, 0, 0), (0, 0, 0, 0), 2, 2.0, 0.5, 0.0, 2.0,
         (2.0, 2.0, 1), 0),
        ('gradient', 'none', 2, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 1),
        ('gradient', 'none', 2, 0, 4, (0, 0, 0, 0), (0, 0, 0, 0), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 2),
        ('gradient', 'none', 3, 3, 4, (0, 0, 0, 0), (0, 0, 0, 0), 1, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 3),
        ('gradient', 'fbm', 3, 0, 4, (4, 4, 4, 0), (0, 0, 0, 0), 3, 2.0, 0.5, 0.0, 2.0, (0, 1, 1), 1),
        ('gradient', 'fbm', 2, 2, 4, (0, 0, 0, 0), (7, 8, 0, 0), 4, 1.875, 0.5, 0.0, 2.0,
         (0, 1, 1), 2),
    ]
    for (kind, ftype, dims, ki, r, pers, offs, octv, lac, gain, wgt, ppv, warp, deriv) in cases:
        k = keys[ki]
        lac, gain, wgt, ppv = f32(lac), f32(gain), f32(wgt), f32(ppv)
        wamp, wfreq, woct = f32(warp[0]), f32(warp[1]), warp[2]
        base = {'key': k, 'rounds': r, 'period': list(pers),
                'offset': [(o % pp if pp else o & M) for o, pp in zip(offs, pers)]}
        fr = {'octaves': octv, 'lac': lac, 'gain': gain, 'weighted': wgt, 'pp': ppv}
        wp = {'amp': wamp, 'freq': wfreq, 'octaves': woct}
        for q in pts:
            p = q[:dims]
            if deriv:
                val = deriv_sample(ftype, p, dims, base, fr, deriv - 1)
            else:
                val = noise_sample(kind, ftype, p, dims, base, fr, wp)
            q4 = list(q[:dims]) + [0.0] * (4 - dims)
            out.append('noisex %s %s %d %d %08x %08x %08x %08x %d %d %d %d %d %d %d %d %d %08x '
                       '%08x %08x %08x %08x %08x %d %d %08x %08x %08x %08x %08x' %
                       ((kind, ftype, dims, r) + tuple(k) + tuple(pers) + tuple(offs) +
                        (octv, bits(lac), bits(gain), bits(wgt), bits(ppv), bits(wamp),
                         bits(wfreq), woct, deriv) + tuple(bits(c) for c in q4) + (bits(val),)))
    return out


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
    'noisex KIND FRACTAL DIMS ROUNDS K0 K1 K2 K3 P0 P1 P2 P3 C0 C1 C2 C3 OCTAVES LACUNARITY GAIN',
    '       WEIGHTED PINGPONG WARP_AMP WARP_FREQ WARP_OCTAVES DERIVATIVE X Y Z W VALUE',
    '    KIND white, value or gradient; FRACTAL none, fbm, ridged, billow or pingpong; P0..P3 the',
    '    per-axis periods, C0..C3 the grid cell offsets (signed decimal), DERIVATIVE 0 (value),',
    '    1..3 (d/dx, d/dy, d/dz): tn_noise_point(p, KIND, DIMS, (X, Y, Z, W), (C0..C3)) = VALUE',
    'normal_f32 ROUNDS K0 K1 K2 K3 COUNTER INDEX MEAN SD VALUE',
    'normal_f64 ROUNDS K0 K1 K2 K3 COUNTER INDEX MEAN SD VALUE',
    'exponential_f32 ROUNDS K0 K1 K2 K3 COUNTER INDEX LAMBDA VALUE',
    'exponential_f64 ROUNDS K0 K1 K2 K3 COUNTER INDEX LAMBDA VALUE',
    'uniform_f32 ROUNDS K0 K1 K2 K3 COUNTER INDEX LOW HIGH VALUE',
    'uniform_f64 ROUNDS K0 K1 K2 K3 COUNTER INDEX LOW HIGH VALUE',
    '    value INDEX of tn_fill_KIND_f32 (_f64) over the stream {key (K0, K1, K2, K3), ROUNDS,',
    '    COUNTER} with those parameters = VALUE; floats as their bits, doubles as 16 digits',
    'integer_i32 ROUNDS K0 K1 K2 K3 COUNTER INDEX LOW HIGH VALUE',
    'integer_i64 ROUNDS K0 K1 K2 K3 COUNTER INDEX LOW HIGH VALUE',
    '    value INDEX of tn_fill_integers_i32 (_i64) = VALUE; LOW, HIGH, VALUE signed decimal',
]


# ---- distributions ------------------------------------------------------------------------
# From the "distributions" block of include/teanoise.h / teanoise_core.h: the words each value
# uses, the transforms' operations in order. float32 operations in double then rounded (exact
# for * and innocuous for + and - by Figueroa's theorem, 53 >= 2*24 + 2); float64 natively.
# Bit reinterpretation through struct.
def f32_of(u):
    return struct.unpack('<f', struct.pack('<I', u & M))[0]


def f64_of(u):
    return struct.unpack('<d', struct.pack('<Q', u & 0xFFFFFFFFFFFFFFFF))[0]


def f64_bits(x):
    return struct.unpack('<Q', struct.pack('<d', x))[0]


def block(k, rounds, counter, b):
    c = (counter + b) % (1 << 64)
    return tea((c & M, c >> 32), k, rounds)


# The header's coefficients, constant term first (c[k] multiplies t^k or v^k).
LOGQ_F32 = ['-0.5', '0.333333224', '-0.250000119', '0.200014472', '-0.166675374', '0.142323181',
            '-0.124208145', '0.118121363', '-0.115572877', '0.0676902384']
LOGQ_F64 = ['-0.5', '0.3333333333333337', '-0.24999999999999434', '0.19999999999975535',
            '-0.16666666666809152', '0.14285714290226392', '-0.12499999988229632',
            '0.1111111072996344', '-0.10000000293648051', '0.090909265195292355',
            '-0.083333418596051215', '0.076918462514951214', '-0.071421781449313659',
            '0.066737464351654618', '-0.062668711410289124', '0.058250702386463023',
            '-0.053492389973253424', '0.054081381753003616', '-0.062074960387939519',
            '0.056478140735387768', '-0.02432617491821441']
SIN_F32 = ['-0.0807454363', '0.00249000685', '-3.59542901e-05']  # S'(v), after pi/4
COS_F32 = ['-0.308425128', '0.0158543382', '-0.000325961388', '3.54195276e-06']
SIN_F64 = ['-0.080745512188280535', '0.002490394570188844', '-3.6576204158913872e-05',
           '3.1336162254334162e-07', '-1.7571500746983935e-09', '6.877360573166326e-12']
COS_F64 = ['-0.30842513753404244', '0.015854344243815488', '-0.00032599188692719957',
           '3.5908604474486119e-06', '-2.4611366238309744e-08', '1.1500679700940496e-10',
           '-3.8631569488326561e-13']


def c32(s):  # a float literal of the header (decimal, rounded once to float32)
    return f32(float(s))


def pair32(c, k, t):  # c[k] + c[k+1] t, in float
    return f32(c32(c[k]) + f32(c32(c[k + 1]) * t))


def pair64(c, k, t):
    return float(c[k]) + float(c[k + 1]) * t


def open01_f32(w):
    return f32(float(w >> 8) * 2.0 ** -24 + float(((w & 0xFF) << 1) | 1) * 2.0 ** -33)


def log_f32(x):
    ix = (bits(x) + 0x3F800000 - 0x3F3504F3) & M
    k = f32(float(ix >> 23) - 127.0)
    t = f32(f32_of((ix & 0x007FFFFF) + 0x3F3504F3) - 1.0)
    c = LOGQ_F32
    t2 = f32(t * t)
    t4 = f32(t2 * t2)
    t8 = f32(t4 * t4)
    # Q = c0 + t P(t), P by Estrin's scheme over the pairs (c1 + c2 t), (c3 + c4 t), ...
    a = f32(pair32(c, 1, t) + f32(pair32(c, 3, t) * t2))
    b = f32(f32(pair32(c, 5, t) + f32(pair32(c, 7, t) * t2)) * t4)
    inner = f32(f32(a + b) + f32(c32(c[9]) * t8))
    q = f32(c32(c[0]) + f32(t * inner))
    lo = f32(f32(t2 * q) + f32(k * c32('9.05800061445e-06')))
    return f32(f32(k * c32('0.693138122559')) + f32(t + lo))


def sqrt_f32(a):
    y = f32_of(0x5F375A86 - (bits(a) >> 1))
    h = f32(0.5 * a)
    for _ in range(2):
        y = f32(y * f32(1.5 - f32(f32(h * y) * y)))
    s = f32(a * y)
    return f32(s + f32(f32(0.5 * y) * f32(a - f32(s * s))))


def octant(o, s, c):  # (cos, sin) of the octant from sin and cos of h pi/4
    swap = ((o + 1) & 2) != 0
    cs, sn = (s, c) if swap else (c, s)
    if (o + 2) & 4:
        cs = -cs
    if o & 4:
        sn = -sn
    return cs, sn


def sincos_f32(w):
    o = w >> 29
    g = f32(float((w >> 5) & 0xFFFFFF) * 2.0 ** -24)
    h = f32(1.0 - g) if o & 1 else g
    v = f32(h * h)
    # sin(h pi/4) = h (A + B) + h v S'(v): A h split into an exact leading product hh Ah
    hh = f32_of(bits(h) & 0xFFFFF000)
    hl = f32(h - hh)
    v2 = f32(v * v)
    sp = f32(pair32(SIN_F32, 0, v) + f32(c32(SIN_F32[2]) * v2))
    tail = f32(h * f32(c32('-2.18556941e-08') + f32(v * sp)))
    mid = f32(f32(hh * c32('2.41935253143310546875e-04')) + f32(hl * c32('0.785398185')))
    s = f32(f32(hh * 0.78515625) + f32(mid + tail))
    cp = f32(pair32(COS_F32, 1, v) + f32(c32(COS_F32[3]) * v2))
    c = f32(1.0 + f32(v * f32(c32(COS_F32[0]) + f32(v * cp))))
    return octant(o, s, c)


def uniform_f32(w, lo, hi):
    scale = f32(hi - lo)
    top = f32_of(bits(hi) - 1) if hi > 0 else (f32_of(bits(hi) + 1) if hi < 0 else -f32_of(1))
    v = f32(lo + f32(f32(float(w >> 8) * 2.0 ** -24) * scale))
    return v if v < top else top


def normal_f32(x, y, mean, sd):
    r = sqrt_f32(f32(f32(0.0 - log_f32(open01_f32(x))) * 2.0))
    cs, sn = sincos_f32(y)
    return (f32(mean + f32(sd * f32(r * cs))), f32(mean + f32(sd * f32(r * sn))))


def exponential_f32(w, lam):
    inv = f32(1.0 / lam)
    return f32(f32(0.0 - log_f32(open01_f32(w))) * inv)


def open01_f64(x, y):
    return float(y) * 2.0 ** -32 + float((x << 1) | 1) * 2.0 ** -65


def log_f64(x):
    ix = (f64_bits(x) + 0x3FF0000000000000 - 0x3FE6A09E667F3BCD) & 0xFFFFFFFFFFFFFFFF
    k = float(ix >> 52) - 1023.0
    t = f64_of((ix & 0x000FFFFFFFFFFFFF) + 0x3FE6A09E667F3BCD) - 1.0
    c = LOGQ_F64
    t2 = t * t
    t4 = t2 * t2
    t8 = t4 * t4
    t16 = t8 * t8
    p = [pair64(c, 2 * j + 1, t) for j in range(10)]
    r0 = (p[0] + p[1] * t2) + (p[2] + p[3] * t2) * t4
    r1 = (p[4] + p[5] * t2) + (p[6] + p[7] * t2) * t4
    r2 = p[8] + p[9] * t2
    q = float(c[0]) + t * ((r0 + r1 * t8) + r2 * t16)
    return k * 6.93147180369123816490e-01 + (t + (t2 * q + k * 1.90821492927058770002e-10))


def sqrt_f64(a):
    y = f64_of(0x5FE6EB50C7B537A9 - (f64_bits(a) >> 1))
    h = 0.5 * a
    for _ in range(3):
        y = y * (1.5 - h * y * y)
    s = a * y
    return s + 0.5 * y * (a - s * s)


def sincos_f64(x, y):
    o = y >> 29
    g = float(y & 0x1FFFFFFF) * 2.0 ** -29 + float(x >> 8) * 2.0 ** -53
    h = 1.0 - g if o & 1 else g
    v = h * h
    hh = f64_of(f64_bits(h) & ~0x7FFFFFF)
    hl = h - hh
    v2 = v * v
    v4 = v2 * v2
    sp = (pair64(SIN_F64, 0, v) + pair64(SIN_F64, 2, v) * v2) + pair64(SIN_F64, 4, v) * v4
    s = hh * 0.7853981554508209 + ((hh * 7.9466273561479284e-09 + hl * 0.78539816339744828) +
                                    h * (3.061616997868383e-17 + v * sp))
    cp = (pair64(COS_F64, 1, v) + pair64(COS_F64, 3, v) * v2) + pair64(COS_F64, 5, v) * v4
    c = 1.0 + v * (float(COS_F64[0]) + v * cp)
    return octant(o, s, c)


def uniform_f64(x, y, lo, hi):
    scale = hi - lo
    b = f64_bits(hi)
    top = f64_of(b - 1) if hi > 0 else (f64_of(b + 1) if hi < 0 else -f64_of(1))
    v = lo + (((y << 32 | x) >> 11) * 2.0 ** -53) * scale
    return v if v < top else top


def normal_f64(b0, b1, mean, sd):
    r = sqrt_f64((0.0 - log_f64(open01_f64(*b0))) * 2.0)
    cs, sn = sincos_f64(*b1)
    return (mean + sd * (r * cs), mean + sd * (r * sn))


def exponential_f64(b, lam):
    return (0.0 - log_f64(open01_f64(*b))) * (1.0 / lam)


def integer(k, r, c, i, lo, hi):
    rng = hi - lo
    if rng < (1 << 32):
        return lo + ((stream_word(k, r, c, i) * rng) >> 32)
    x, y = block(k, r, c, i)
    return lo + ((((y << 32) | x) * rng) >> 64)


def distribution_lines(keys):
    out = []
    cases = [(r, k, c) for r in (8, 4) for k in (keys[0], keys[3])
             for c in (0, 0xFFFFFFFF, 0x123456789ABCDEF0, 0xFFFFFFFFFFFFFFFF)]
    indices = [0, 1, 2, 3, 1001, (1 << 33) + 7, (1 << 64) - 1]
    f32p = [(0.0, 1.0), (3.5, 0.25), (-1000.0, 12.5)]
    f64p = [(0.0, 1.0), (3.5, 0.25), (-1000.0, 1.0e-3)]
    lams = [1.0, 0.5, 3.25]
    ranges32 = [(0.0, 1.0), (-2.5, 7.75), (1.0e6, 1.0e6 + 64.0)]
    ranges64 = [(0.0, 1.0), (-2.5, 7.75), (-1.0e300, 1.0e300)]
    ints32 = [(0, 6), (-5, 5), (-(1 << 31), (1 << 31) - 1)]
    ints64 = [(0, 6), (-(1 << 40), 1 << 40), (-(1 << 63), (1 << 63) - 1), (0, 1 << 32),
              (10, 10 + (1 << 32) - 1)]
    head = '%d %08x %08x %08x %08x %016x %016x'
    for r, k, c in cases:
        for i in indices:
            h = head % ((r,) + k + (c, i))
            x, y = block(k, r, c, i // 2)
            for mean, sd in f32p:
                mean, sd = f32(mean), f32(sd)
                z = normal_f32(x, y, mean, sd)[i & 1]
                out.append('normal_f32 %s %08x %08x %08x' % (h, bits(mean), bits(sd), bits(z)))
            w = stream_word(k, r, c, i)
            for lam in lams:
                lam = f32(lam)
                out.append('exponential_f32 %s %08x %08x' %
                           (h, bits(lam), bits(exponential_f32(w, lam))))
            for lo, hi in ranges32:
                lo, hi = f32(lo), f32(hi)
                out.append('uniform_f32 %s %08x %08x %08x' %
                           (h, bits(lo), bits(hi), bits(uniform_f32(w, lo, hi))))
            b0 = block(k, r, c, 2 * (i // 2))
            b1 = block(k, r, c, 2 * (i // 2) + 1)
            for mean, sd in f64p:
                z = normal_f64(b0, b1, mean, sd)[i & 1]
                out.append('normal_f64 %s %016x %016x %016x' %
                           (h, f64_bits(mean), f64_bits(sd), f64_bits(z)))
            bi = block(k, r, c, i)
            for lam in lams:
                out.append('exponential_f64 %s %016x %016x' %
                           (h, f64_bits(lam), f64_bits(exponential_f64(bi, lam))))
            for lo, hi in ranges64:
                out.append('uniform_f64 %s %016x %016x %016x' %
                           (h, f64_bits(lo), f64_bits(hi), f64_bits(uniform_f64(bi[0], bi[1], lo, hi))))
            for lo, hi in ints32:
                out.append('integer_i32 %s %d %d %d' % (h, lo, hi, integer(k, r, c, i, lo, hi)))
            for lo, hi in ints64:
                out.append('integer_i64 %s %d %d %d' % (h, lo, hi, integer(k, r, c, i, lo, hi)))
    return out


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
    out.extend(noisex_lines(keys))
    out.extend(distribution_lines(keys))
    out.extend(ref_simplex_cellular.lines(keys))  # simplex and cellular: their own reference
    print('# teanoise known-answer vectors, from tests/kat/gen_vectors.py (independent reference)')
    print('\n'.join('# ' + line for line in LEGEND + ref_simplex_cellular.LEGEND))
    print('\n'.join(out))


if __name__ == '__main__':
    main()
