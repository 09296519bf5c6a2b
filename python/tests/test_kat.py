"""Bit-exactness against the frozen known-answer vectors of tests/kat/vectors.txt."""

import numpy as np

import teanoise
from conftest import kat


def h(s):
    return int(s, 16)


def f32(bits):
    return np.array([h(bits)], dtype=np.uint32).view(np.float32)[0]


def test_tea_blocks():
    # Block c of a stream is TEA((c mod 2^32, c >> 32)): every round count, three keys.
    for r, k0, k1, k2, k3, v0, v1, e0, e1 in kat("tea"):
        key = (h(k0), h(k1), h(k2), h(k3))
        bg = teanoise.TEA(key=key, rounds=int(r), counter=h(v1) << 32 | h(v0))
        assert bg.random_raw() == h(e1) << 32 | h(e0)
        assert teanoise.stream_bytes(8, key=key, rounds=int(r), counter=h(v1) << 32 | h(v0)) == \
            np.array([h(e0), h(e1)], dtype="<u4").tobytes()


def test_derived_keys():
    for k0, k1, k2, k3, d0, d1, *want in kat("key"):
        ik = "".join((k0, k1, k2, k3))
        assert teanoise.generate_key(h(d0), h(d1), key=ik) == "".join(want)


def test_stream_words():
    for r, k0, k1, k2, k3, c, i, want in kat("stream"):
        key = (h(k0), h(k1), h(k2), h(k3))
        c, i, want = h(c), h(i), h(want)
        got = teanoise.stream_bytes(4, key=key, rounds=int(r), counter=c, offset=4 * i,
                                    threads=1)
        assert int.from_bytes(got, "little") == want
        # The same word as the BitGenerator's 32-bit draws: x then y of block c + i / 2.
        bg = teanoise.TEA(key=key, rounds=int(r), counter=c).advance(i // 2)
        cf = bg.ctypes
        words = [cf.next_uint32(cf.state) for _ in range(2)]
        assert words[i & 1] == want


def test_noise_points():
    for kind, dims, r, k0, k1, k2, k3, period, octaves, lac, gain, x, y, z, want in kat("noise"):
        # octaves given for a single-octave kind would ask for fBm, as teagen's --octaves does
        kw = dict(key="".join((k0, k1, k2, k3)), rounds=int(r), period=int(period),
                  octaves=int(octaves) if kind == "fbm" else None, lacunarity=f32(lac),
                  gain=f32(gain))
        zz = f32(z) if dims == "3" else None
        got = teanoise.noise(kind, f32(x), f32(y), zz, **kw)
        assert isinstance(got, np.float32)
        assert got.view(np.uint32) == h(want), (kind, dims, x, y, z)
        # A 1x1 grid at the point samples exactly there, where splitting the origin into its
        # integer cell and the rest is exact in float (noise_grid's origin is a double) and,
        # for fBm, the octaves' scaling stays exact (lacunarity 2; with another lacunarity the
        # octaves scale the rest and the cells separately, which is not the same rounding).
        coords = [f32(x), f32(y)] + ([zz] if zz is not None else [])
        exact = all(float(np.float32(float(c) - np.floor(float(c)))) ==
                    float(c) - np.floor(float(c)) for c in coords)
        if (kind != "fbm" or f32(lac) == 2.0) and exact:
            img = teanoise.noise_grid(kind, 1, 1, x0=f32(x), y0=f32(y), z=zz, threads=1, **kw)
            assert img.view(np.uint32)[0, 0] == h(want)


def test_noise_points_extended():
    # Every kind, fractal, dims, per-axis period, cell offset, warp and derivative.
    n = 0
    for (kind, fractal, dims, r, k0, k1, k2, k3, p0, p1, p2, p3, c0, c1, c2, c3, octaves, lac,
         gain, wgt, pp, wamp, wfreq, woct, deriv, x, y, z, w, want) in kat("noisex"):
        d = int(dims)
        pers = tuple(int(v) for v in (p0, p1, p2, p3))
        warped = f32(wamp) != 0
        kw = dict(key="".join((k0, k1, k2, k3)), rounds=int(r),
                  octaves=int(octaves) if fractal != "none" or kind == "fbm" else None,
                  lacunarity=f32(lac), gain=f32(gain), weighted=f32(wgt), pingpong=f32(pp),
                  warp=f32(wamp), warp_scale=f32(wfreq) if warped else None,
                  warp_octaves=int(woct) if warped else None,
                  fractal=fractal, derivative=[None, "x", "y", "z"][int(deriv)],
                  period=pers if any(pers) else None)
        got = teanoise.noise(kind, f32(x), f32(y), f32(z) if d >= 3 else None,
                             f32(w) if d == 4 else None,
                             cell=tuple(int(v) for v in (c0, c1, c2, c3)), **kw)
        assert got.view(np.uint32) == h(want), (kind, fractal, dims, x, y, z, w)
        n += 1
    assert n >= 100
