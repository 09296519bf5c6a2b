#!/usr/bin/env python3
"""The polynomial coefficients of teanoise_core.h's log, sin and cos (issue 14).

Chebyshev fits (mpmath.chebyfit, near-minimax) of
  Q(t) = (log1p(t) - t) / t^2        on [sqrt(1/2) - 1, sqrt(2) - 1], degree 9 (float), 20 (double)
  S(v) = sin(pi/4 sqrt(v)) / sqrt(v) on [0, 1], degree 3 / 6  (the header keeps only S - pi/4)
  C(v) = (cos(pi/4 sqrt(v)) - 1) / v on [0, 1], degree 3 / 6
printed highest degree first, each rounded to float32 (9 digits) or float64 (17 digits) so that
the decimal literal reads back as the same number in C, OpenCL, CUDA and Python. Run once; the
header and tests/kat/gen_vectors.py carry the numbers:  python3 stats/dist_coeffs.py
"""
import struct

import mpmath as mp

mp.mp.dps = 60


def f32(x):
    return struct.unpack('<f', struct.pack('<f', float(x)))[0]


def q(t):
    if abs(t) < mp.mpf('1e-30'):
        return mp.mpf(-0.5)
    return (mp.log1p(t) - t) / t ** 2


def s(v):
    if v == 0:
        return mp.pi / 4
    h = mp.sqrt(v)
    return mp.sin(mp.pi / 4 * h) / h


def c(v):
    if v == 0:
        return -(mp.pi / 4) ** 2 / 2
    h = mp.sqrt(v)
    return (mp.cos(mp.pi / 4 * h) - 1) / v


def show(name, f, interval, degree, single):
    poly, err = mp.chebyfit(f, interval, degree + 1, error=True)
    out = []
    for coef in poly:
        if single:
            v = f32(coef)
            text = '%.9g' % v
            assert f32(float(text)) == v
        else:
            v = float(coef)
            text = '%.17g' % v
            assert float(text) == v
        out.append(text)
    print('%s (degree %d, fit error %s): %s' % (name, degree, mp.nstr(err, 3), ', '.join(out)))


def main():
    lo, hi = mp.sqrt(0.5) - 1, mp.sqrt(2) - 1
    show('log Q, float', q, [lo, hi], 9, True)
    show('log Q, double', q, [lo, hi], 20, False)
    show('sin S, float', s, [0, 1], 3, True)
    show('cos C, float', c, [0, 1], 3, True)
    show('sin S, double', s, [0, 1], 6, False)
    show('cos C, double', c, [0, 1], 6, False)
    a = f32(mp.pi / 4)
    print('pi/4 = A + B: float A %.9g, B %.9g; double A %.17g, B %.17g' %
          (a, f32(mp.pi / 4 - mp.mpf(a)), float(mp.pi / 4), float(mp.pi / 4 - mp.mpf(float(mp.pi / 4)))))


if __name__ == '__main__':
    main()
