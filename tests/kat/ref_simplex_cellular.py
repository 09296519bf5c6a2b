"""Independent reference for simplex and cellular noise (known-answer vectors).

Written from the "Simplex and cellular noise, exactly" block of include/teanoise.h, not from
the C: Python integers masked to 32 bits, every float32 operation done in double and rounded
to float32 (exact for +, -, * since 53 >= 2*24 + 2), gradients and scales from tables.
gen_vectors.py calls lines(), which returns the vector lines of these kinds.
"""
import math
import struct

M = 0xFFFFFFFF
DELTA = 0x9E3779B9


def f32(x):
    return struct.unpack('<f', struct.pack('<f', x))[0]


def bits(x):
    return struct.unpack('<I', struct.pack('<f', x))[0]


def f32_of(u):
    return struct.unpack('<f', struct.pack('<I', u & M))[0]


def tea(v, k, rounds):
    y, z = v
    s = 0
    for _ in range(rounds):
        s = (s + DELTA) & M
        y = (y + ((((z << 4) & M) + k[0]) ^ (z + s) ^ ((z >> 5) + k[1]))) & M
        z = (z + ((((y << 4) & M) + k[2]) ^ (y + s) ^ ((y >> 5) + k[3]))) & M
    return y, z


def hash_n(c, k, r):
    """The lattice hash of 2, 3 or 4 cell indices: word 2 of the key takes z, word 0 takes w;
    TEA's second word, then h ^= h >> 16, h *= 0x7FEB352D, h ^= h >> 15."""
    k = list(k)
    if len(c) > 2:
        k[2] = (k[2] + c[2]) & M
    if len(c) > 3:
        k[0] = (k[0] + c[3]) & M
    h = tea((c[0], c[1]), k, r)[1]
    h ^= h >> 16
    h = (h * 0x7FEB352D) & M
    return h ^ (h >> 15)


def cell(fl):
    if not (-2.0 ** 62 < fl < 2.0 ** 62):
        return 0
    return int(fl) & M


def frac(x):
    """floor and the fraction (0 where it is NaN, i.e. for non-finite x)."""
    if math.isnan(x) or math.isinf(x):
        return (x if not math.isnan(x) else x), 0.0
    fl = float(math.floor(x))
    return fl, f32(x - fl)


def c32(s):
    return f32(float(s))


def add_seq(vals):
    acc = vals[0]
    for v in vals[1:]:
        acc = f32(acc + v)
    return acc


# ---- simplex ----------------------------------------------------------------------------
SKEW = {2: (c32('0.366025403784'), c32('0.211324865405'), c32('99.15')),
        3: (c32('0.333333333333'), c32('0.166666666667'), c32('76.84')),
        4: (c32('0.309016994375'), c32('0.138196601125'), c32('62.74'))}
COS32 = [c32(v) for v in ('1.0', '0.980785280', '0.923879533', '0.831469612', '0.707106781',
                          '0.555570233', '0.382683432', '0.195090322')]
# 3D: the twelve cube edges, entry ((h >> 16) * 12) >> 16 (each edge equally likely).
GRAD3 = [(1, 1, 0), (-1, 1, 0), (1, -1, 0), (-1, -1, 0), (1, 0, 1), (-1, 0, 1), (1, 0, -1),
         (-1, 0, -1), (0, 1, 1), (0, -1, 1), (0, 1, -1), (0, -1, -1)]


def grad2(h):
    g = h >> 27
    q, j = g >> 3, g & 7
    c = COS32[j]
    s = COS32[8 - j] if j else 0.0
    return [(c, s), (-s, c), (-c, -s), (s, -c)][q]


def grad4(h):
    g = h >> 27
    zero = g >> 3
    signs = [-1.0 if g & 4 else 1.0, -1.0 if g & 2 else 1.0, -1.0 if g & 1 else 1.0]
    out, n = [], 0
    for a in range(4):
        if a == zero:
            out.append(0.0)
        else:
            out.append(signs[n])
            n += 1
    return out


def gradient_of(n, h):
    if n == 2:
        return list(grad2(h))
    if n == 3:
        return [float(v) for v in GRAD3[((h >> 16) * 12) >> 16]]
    return grad4(h)


def dot(g, d):
    """g . d over the gradient's non-zero terms in axis order (a sum of two terms is the same
    in either order)."""
    terms = [f32(gi * di) for gi, di in zip(g, d) if gi != 0.0]
    if len(g) == 2:  # 2D: gx*dx + gy*dy, both terms always
        return f32(f32(g[0] * d[0]) + f32(g[1] * d[1]))
    return add_seq(terms)


# 4D: the input turned into the lattice's frame first; per output axis the nonzero entries
# (input axis, coefficient) in input-axis order, products rounded, summed left to right.
ROT_A, ROT_B, ROT_C = c32('0.601500955008'), c32('0.371748034460'), c32('0.707106781187')
ROT4 = [[(1, ROT_A), (2, ROT_C), (3, ROT_B)],
        [(0, ROT_C), (1, ROT_B), (3, -ROT_A)],
        [(0, ROT_C), (1, -ROT_B), (3, ROT_A)],
        [(1, -ROT_A), (2, ROT_C), (3, -ROT_B)]]


def rotate4(p):
    return [add_seq([f32(c * p[a]) for a, c in row]) for row in ROT4]


def simplex(p, k, r, deriv=False):
    n = len(p)
    if n == 4:
        p = rotate4(p)
    F, G, S = SKEW[n]
    s = f32(add_seq(list(p)) * F)
    cells, t = [], []
    for a in range(n):
        fl, ta = frac(f32(p[a] + s))
        cells.append(cell(fl) if not math.isinf(fl) and not math.isnan(fl) else 0)
        t.append(ta)
    rank = [0] * n
    for a in range(n):
        for b in range(a + 1, n):
            if t[a] > t[b]:
                rank[a] += 1
            else:
                rank[b] += 1
    u = f32(add_seq(t) * G)
    d0 = [f32(ta - u) for ta in t]
    acc = [0.0, 0.0, 0.0, 0.0]
    for c in range(n + 1):
        step = [0] * n if c == 0 else [1 if rank[a] >= n - c else 0 for a in range(n)]
        gc = f32(G * c)
        d = d0 if c == 0 else [f32(f32(d0[a] - step[a]) + gc) for a in range(n)]
        a = 0.5
        for da in d:
            a = f32(a - f32(da * da))
        a = a if a > 0.0 else 0.0
        h = hash_n([(cells[ax] + step[ax]) & M for ax in range(n)], k, r)
        g = gradient_of(n, h)
        gd = dot(g, d)
        b = f32(a * a)
        b2 = f32(b * b)
        acc[0] = f32(acc[0] + f32(b2 * gd))
        if deriv:
            tt = f32(f32(f32(b * a) * gd) * 8.0)
            for ax in range(n):
                acc[1 + ax] = f32(acc[1 + ax] + f32(f32(b2 * g[ax]) - f32(tt * d[ax])))
    if not deriv:
        return f32(acc[0] * S)
    out = [f32(v * S) for v in acc]
    if n == 2:
        out[3] = 0.0
    return out


# ---- cellular ---------------------------------------------------------------------------
RETURNS = ('f1', 'f2', 'f2-f1', 'value')
METRICS = ('euclidean', 'manhattan', 'chebyshev')
# D by dimensions, metric, return (F1, F2, F2 - F1); A = 2 / D as the header's literals.
A_LIT = {2: {'euclidean': ('2.0', '1.6', '2.0'), 'manhattan': ('1.6', '1.33333333', '1.6'),
             'chebyshev': ('2.28571429', '1.77777778', '2.28571429')},
         3: {'euclidean': ('2.0', '1.77777778', '2.28571429'),
             'manhattan': ('1.33333333', '1.14285714', '1.6'),
             'chebyshev': ('2.28571429', '2.0', '2.66666667')}}


def sqrt_f32(a):
    """The library's square root (the distributions' spec): seed 0x5F375A86 - (bits >> 1),
    two Newton steps y (1.5 - (a/2) y y), s = a y, s + (y/2)(a - s s)."""
    y = f32_of(0x5F375A86 - (bits(a) >> 1))
    h = f32(0.5 * a)
    for _ in range(2):
        y = f32(y * f32(1.5 - f32(f32(h * y) * y)))
    s = f32(a * y)
    return f32(s + f32(f32(0.5 * y) * f32(a - f32(s * s))))


def wrapc(c, period):
    if period == 0:
        return c
    sc = c - (1 << 32) if c & 0x80000000 else c
    return sc % period


def stepc(c, d, period):
    if d < 0:
        return period - 1 if (period and c == 0) else (c - 1) & M
    if d > 0:
        n = (c + 1) & M
        return 0 if period and n == period else n
    return c


def feature(jitter, b, unit):
    return f32(0.5 + f32(jitter * f32(f32(b * unit) - 0.5)))


def cellular(p, periods, k, r, ret, metric, jitter):
    n = len(p)
    cs, ts = [], []
    for a in range(n):
        fl, ta = frac(p[a])
        c = cell(fl) if not (math.isinf(fl) or math.isnan(fl)) else 0
        cs.append(wrapc(c, periods[a]))
        ts.append(ta)
    f1 = f2 = c32('3.0e38')
    best = tuple(cs)
    rng = (-1, 0, 1)
    if n == 2:
        offs = [(dx, dy) for dy in rng for dx in rng]
    else:
        offs = [(dx, dy, dz) for dz in rng for dy in rng for dx in rng]
    for off in offs:
        nc = tuple(stepc(cs[a], off[a], periods[a]) for a in range(n))
        h = hash_n(list(nc), k, r)
        if n == 2:
            us = [(h >> 16, 2.0 ** -16), (h & 0xFFFF, 2.0 ** -16)]
        else:
            us = [(h >> 21, 2.0 ** -11), ((h >> 10) & 0x7FF, 2.0 ** -11), (h & 0x3FF, 2.0 ** -10)]
        diff = [f32(f32(off[a] + feature(jitter, us[a][0], us[a][1])) - ts[a]) for a in range(n)]
        # the x term joined to the others: x + (y [+ z])
        terms = [f32(v * v) if metric == 'euclidean' else abs(v) for v in diff]
        join = (lambda a, b: max(a, b)) if metric == 'chebyshev' else (lambda a, b: f32(a + b))
        rest = terms[1] if n == 2 else join(terms[1], terms[2])
        d = join(terms[0], rest)
        if d < f1:
            best = nc
        f2 = min(f2, max(f1, d))
        f1 = min(f1, d)
    if ret == 'value':
        kv = (k[0], (k[1] + DELTA) & M, k[2], k[3])
        h = hash_n(list(best), kv, r)
        return f32(f32(f32((h >> 8) * 2.0 ** -24) * 2.0) - 1.0)
    if metric == 'euclidean':
        f1, f2 = sqrt_f32(f1), sqrt_f32(f2)
    v = {'f1': f1, 'f2': f2, 'f2-f1': f32(f2 - f1)}[ret]
    a = c32(A_LIT[n][metric][RETURNS.index(ret)])
    v = f32(f32(v * a) - 1.0)
    return min(max(v, -1.0), 1.0)


# ---- vector lines -----------------------------------------------------------------------
LEGEND = [
    'simplex DIMS ROUNDS K0 K1 K2 K3 X Y Z W VALUE',
    '    tn_simplex2(p, X, Y), tn_simplex3(p, X, Y, Z) or tn_simplex4(p, X, Y, Z, W) = VALUE',
    'simplex_deriv DIMS ROUNDS K0 K1 K2 K3 X Y Z V DX DY DZ',
    '    tn_simplex2_deriv / tn_simplex3_deriv at (X, Y[, Z]) = (V, DX, DY, DZ)',
    'cellular DIMS ROUNDS K0 K1 K2 K3 PX PY PZ RETURN METRIC JITTER X Y Z VALUE',
    '    tn_cellular2 / tn_cellular3 with periods PX PY PZ (decimal), RETURN f1 f2 f2-f1',
    '    value, METRIC euclidean manhattan chebyshev = VALUE',
]


def lines(keys):
    pts = [(0.0, 0.0, 0.0, 0.0), (0.5, 0.5, 0.5, 0.5), (0.25, 0.75, 0.125, -0.3),
           (3.7, -2.2, 1.9, 0.8), (-0.001, 123.456, -7.5, 2.25), (1000.3, 2000.7, 3.3, -9.1),
           (-65536.6, 17.1, -0.9, 0.0), (12.0, 13.0, 14.0, 15.0), (7.99, 7.01, 0.5, 4.44),
           (0.2113, 0.7887, 0.5774, 0.1)]
    pts = [tuple(f32(c) for c in p) for p in pts]
    out = []
    for k, r in ((keys[0], 4), (keys[3], 2), (keys[1], 1)):
        kh = ' '.join('%08x' % w for w in k)
        for p in pts:
            for n in (2, 3, 4):
                v = simplex(p[:n], k, r)
                out.append('simplex %d %d %s %s %08x' % (n, r, kh,
                                                         ' '.join('%08x' % bits(c) for c in p),
                                                         bits(v)))
            for n in (2, 3):
                d = simplex(p[:n], k, r, deriv=True)
                out.append('simplex_deriv %d %d %s %s %s' % (
                    n, r, kh, ' '.join('%08x' % bits(c) for c in p[:3]),
                    ' '.join('%08x' % bits(c) for c in d)))
    cases = [((0, 0, 0), 1.0), ((4, 3, 2), 1.0), ((0, 0, 0), 0.5), ((5, 0, 7), 0.0),
             ((0, 0, 0), 0.8125)]
    for k, r in ((keys[0], 4), (keys[3], 3)):
        kh = ' '.join('%08x' % w for w in k)
        for per, jit in cases:
            jit = f32(jit)
            for p in pts[:8]:
                for n in (2, 3):
                    for ret in RETURNS:
                        for metric in METRICS:
                            v = cellular(p[:n], per[:n], k, r, ret, metric, jit)
                            out.append('cellular %d %d %s %d %d %d %s %s %08x %s %08x' % (
                                n, r, kh, per[0], per[1], per[2], ret, metric, bits(jit),
                                ' '.join('%08x' % bits(c) for c in p[:3]), bits(v)))
    return out
