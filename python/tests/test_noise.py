"""noise_grid and noise: equal to each other and to the C point functions, broadcasting, dtypes,
tiling, threads."""

import threading

import numpy as np
import pytest

import teanoise

KINDS = ["white", "gradient", "fbm", "value"]


def grid_coords(w, h, x0, y0, scale):
    # x = x0 + (float)i * dx, each step rounded to float, as tn_grid documents.
    f = np.float32
    xs = f(x0) + np.arange(w, dtype=f) * f(scale)
    ys = f(y0) + np.arange(h, dtype=f) * f(scale)
    return xs, ys


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("z", [None, 1.75])
def test_grid_equals_points(kind, z):
    w, h, x0, y0, scale = 131, 37, -5.5, 3.25, 0.0371
    img = teanoise.noise_grid(kind, w, h, scale=scale, x0=x0, y0=y0, z=z, octaves=5)
    # The origin's integer parts become the lattice's cell offsets (floor: -6 and 3).
    xs, ys = grid_coords(w, h, 0.5, 0.25, scale)
    cz = 0 if z is None else 1
    zz = None if z is None else z - cz
    pts = teanoise.noise(kind, xs[None, :], ys[:, None], zz, cell=(-6, 3, cz), octaves=5)
    assert pts.shape == (h, w) and pts.dtype == np.float32
    assert np.array_equal(img.view(np.uint32), pts.view(np.uint32))
    assert np.all(np.abs(img) <= 1.0)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("fractal", [None, "fbm", "ridged", "billow", "pingpong"])
def test_every_kind_and_fractal(kind, fractal):
    kw = dict(fractal=fractal, octaves=3, weighted=0.5, pingpong=1.5)
    for z, w in ((None, None), (0.4, None), (0.4, 0.3)):  # origins in cell 0: no split
        img = teanoise.noise_grid(kind, 40, 24, scale=0.07, x0=0.25, y0=0.5, z=z, w=w, **kw)
        xs, ys = grid_coords(40, 24, 0.25, 0.5, 0.07)
        pts = teanoise.noise(kind, xs[None, :], ys[:, None], z, w, **kw)
        assert np.array_equal(img.view(np.uint32), pts.view(np.uint32))
        assert np.all(np.abs(img) <= 1.0) and np.ptp(img) > 0.1


def test_warp_period_derivative_and_far_origin():
    # Domain warp, per-axis tiling (8 x 4 cells over a 64 x 32 image at 1/8: it tiles).
    img = teanoise.noise_grid("gradient", 64, 32, scale=0.125, period=(8, 4), warp=0.7,
                              warp_scale=2.0, warp_octaves=2)
    twice = teanoise.noise_grid("gradient", 128, 64, scale=0.125, period=(8, 4), warp=0.7,
                                warp_scale=2.0, warp_octaves=2)
    assert np.allclose(twice[:32, 64:], img, atol=1e-5) and np.allclose(twice[32:, :64], img,
                                                                         atol=1e-5)
    # Analytic derivatives against differences of the image.
    v = teanoise.noise_grid("gradient", 200, 3, scale=1 / 512)
    dx = teanoise.noise_grid("gradient", 200, 3, scale=1 / 512, derivative="x")
    fd = (v[1, 2:] - v[1, :-2]) * 256
    assert np.max(np.abs(fd - dx[1, 1:-1])) < 0.01
    # Far from the origin the image is as smooth as near it.
    far = teanoise.noise_grid("fbm", 256, 2, scale=1 / 64, x0=4000000.0)
    steps = np.diff(far[0])
    assert np.count_nonzero(steps) == 255 and np.max(np.abs(steps)) < 0.2
    with pytest.raises(NotImplementedError):  # TN_ERR_UNSUPPORTED: no derivatives there
        teanoise.noise_grid("value", 4, 4, derivative="x")
    with pytest.raises(ValueError):
        teanoise.noise_grid("gradient", 4, 4, fractal="spiky")
    with pytest.raises(ValueError):
        teanoise.noise_grid("gradient", 4, 4, period=(8, 4, 2, 1, 1))
    with pytest.raises(ValueError):
        teanoise.noise_grid("gradient", 4, 4, x0=float("inf"))
    with pytest.raises(ValueError):
        teanoise.noise_grid("gradient", 4, 4, warp=float("nan"))


def test_broadcasting_and_dtypes():
    x = np.linspace(-3, 3, 24).reshape(2, 3, 4)
    y = np.float32(0.3)
    z = np.arange(4)
    a = teanoise.noise("fbm", x, y, z)
    assert a.shape == (2, 3, 4)
    b = teanoise.noise("fbm", x.astype(np.float32), np.full((2, 3, 4), y),
                       np.broadcast_to(z.astype(np.float32), (2, 3, 4)))
    assert np.array_equal(a.view(np.uint32), b.view(np.uint32))
    # Strided and reversed views, lists, Python scalars.
    c = teanoise.noise("gradient", x[:, ::-1, ::2], y)
    d = teanoise.noise("gradient", np.ascontiguousarray(x[:, ::-1, ::2]), y)
    assert np.array_equal(c, d)
    assert teanoise.noise("white", [0.5, 1.5], [2.5]).shape == (2,)
    s = teanoise.noise("gradient", 0.3, 0.6)
    assert isinstance(s, np.float32)
    assert teanoise.noise("gradient", np.float64(0.3), 0.6) == s
    assert teanoise.noise("fbm", np.empty((0, 3)), 0.0).shape == (0, 3)
    with pytest.raises(TypeError):
        teanoise.noise("white", np.array([1 + 2j]), 0.0)
    with pytest.raises(ValueError):
        teanoise.noise("white", np.zeros(3), np.zeros(4))


def test_tiling():
    p = 6
    x = np.arange(-4, 20, 0.125, dtype=np.float32)  # x + p is exact in float
    for kind in KINDS:
        a = teanoise.noise(kind, x, 2.5, period=p, octaves=3)
        b = teanoise.noise(kind, x + np.float32(p), 2.5, period=p, octaves=3)
        assert np.array_equal(a, b)
    img = teanoise.noise_grid("fbm", 64, 64, scale=p / 64, period=p, octaves=3)
    assert img.shape == (64, 64)


def test_options_change_output():
    base = teanoise.noise_grid("fbm", 32, 32)
    for kw in (dict(rounds=5), dict(key=1), dict(octaves=2), dict(gain=0.6),
               dict(lacunarity=2.5), dict(x0=1.0), dict(z=0.5), dict(scale=0.05)):
        assert not np.array_equal(base, teanoise.noise_grid("fbm", 32, 32, **kw)), kw


def test_threads_and_out():
    a = teanoise.noise_grid("fbm", 300, 200, threads=1)
    b = teanoise.noise_grid("fbm", 300, 200, threads=2)
    c = teanoise.noise_grid("fbm", 300, 200, threads=0)
    assert np.array_equal(a, b) and np.array_equal(a, c)
    out = np.empty((200, 300), dtype=np.float32)
    assert teanoise.noise_grid("fbm", 300, 200, out=out) is out
    assert np.array_equal(out, a)
    with pytest.raises(ValueError):
        teanoise.noise_grid("fbm", 300, 200, out=np.empty((300, 200), dtype=np.float32))
    with pytest.raises(ValueError):
        teanoise.noise_grid("fbm", 300, 200, out=np.empty((200, 300)))
    # Python threads at once (the GIL is released while filling): same images.
    res = [None] * 4

    def work(i):
        res[i] = teanoise.noise_grid("fbm", 300, 200, threads=1)
    ts = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert all(np.array_equal(r, a) for r in res)
    x = np.linspace(-50, 50, 200001, dtype=np.float32)
    want = teanoise.noise("fbm", x, 0.25)

    def points(i):
        res[i] = teanoise.noise("fbm", x, 0.25)
    ts = [threading.Thread(target=points, args=(i,)) for i in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert all(np.array_equal(r, want) for r in res)


def test_bad_noise_arguments():
    with pytest.raises(ValueError, match="kind"):
        teanoise.noise_grid("pink", 4, 4)
    for kw in (dict(rounds=0), dict(rounds=65), dict(octaves=0), dict(octaves=33),
               dict(lacunarity=0.0), dict(gain=-1.0), dict(gain=float("inf")),
               dict(period=4, lacunarity=2.5)):
        with pytest.raises(ValueError) as e:
            teanoise.noise_grid("fbm", 4, 4, **kw)
        assert getattr(e.value, "status", 2) in (1, 2)  # from the library, or checked first
    # A bad value of a named option says which option, as teagen does.
    for name, bad in (("octaves", 0), ("octaves", 33), ("warp_octaves", 0), ("lacunarity", 0.0),
                      ("lacunarity", float("nan")), ("gain", -1.0), ("gain", float("inf")),
                      ("weighted", 1.5), ("weighted", -0.1), ("pingpong", 0.0),
                      ("pingpong", 2e6), ("warp", float("inf")), ("warp_scale", 0.0),
                      ("jitter", 1.5), ("jitter", float("nan"))):
        for call in (lambda kw: teanoise.noise_grid("cellular", 4, 4, **kw),
                     lambda kw: teanoise.noise("cellular", 0.5, 0.5, **kw)):
            with pytest.raises(ValueError, match="^%s: expected " % name):
                call({name: bad})
    # teagen's combinations: octaves with fractal "none", a warp's options without a warp.
    for call in (lambda kw: teanoise.noise_grid("value", 4, 4, **kw),
                 lambda kw: teanoise.noise("value", 0.5, 0.5, **kw)):
        with pytest.raises(ValueError, match="^octaves: needs a fractal"):
            call(dict(octaves=3, fractal="none"))
        for kw in (dict(warp_scale=2.0), dict(warp_octaves=2), dict(warp_scale=1.0, warp=0.0)):
            with pytest.raises(ValueError, match="^warp_scale and warp_octaves need warp"):
                call(kw)
    # One octave unless asked: octaves makes fBm of a single-octave kind, fractal "none" not.
    one = teanoise.noise_grid("value", 16, 8, scale=0.1)
    assert np.array_equal(one, teanoise.noise_grid("value", 16, 8, scale=0.1, fractal="none"))
    assert not np.array_equal(one, teanoise.noise_grid("value", 16, 8, scale=0.1, octaves=2))
    # The step between samples is positive, as teagen's --scale.
    for bad in (0.0, -0.5, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="^scale: expected a finite number"):
            teanoise.noise_grid("gradient", 4, 4, scale=bad)
    # The edges are allowed.
    teanoise.noise_grid("cellular", 4, 4, octaves=32, weighted=1.0, jitter=0.0, pingpong=1e6)
    with pytest.raises(ValueError, match="rounds must be between 1 and 64"):
        teanoise.noise("fbm", 0.0, 0.0, rounds=99)
    with pytest.raises(ValueError, match="invalid argument"):
        teanoise.noise_grid("white", 0, 4)
    with pytest.raises(ValueError, match="size too large"):  # refused before allocating
        teanoise.noise_grid("white", 1 << 24, 1 << 24)
    with pytest.raises(ValueError, match="size too large"):  # the library's own limits
        teanoise.noise_grid("white", teanoise._core.GRID_SIDE_MAX + 1, 1)
    assert (teanoise._core.GRID_SIDE_MAX, teanoise._core.GRID_SAMPLES_MAX) == (2**24, 2**34)
    with pytest.raises(ValueError, match="size too large"):
        teanoise.noise_grid("fbm", 4, 4, period=1 << 30, octaves=4)
    with pytest.raises(ValueError):
        teanoise.noise_grid("white", -1, 4)
    with pytest.raises(TypeError):
        teanoise.noise_grid("white", 4.0, 4)


@pytest.mark.parametrize("ret", ["f1", "f2", "f2-f1", "value"])
@pytest.mark.parametrize("dist", ["euclidean", "manhattan", "chebyshev"])
def test_cellular_options_equal_teagen(teagen, tmp_path, ret, dist):
    out = tmp_path / "c.npy"
    teagen("noise", "cellular", "--size", "48x20", "--scale", "0.11", "--x0", "-2.5", "--z", "0.75",
           "--cell-return", ret, "--distance", dist, "--jitter", "0.6", "-o", out)
    want = np.load(out)
    img = teanoise.noise_grid("cellular", 48, 20, scale=0.11, x0=-2.5, z=0.75, cell_return=ret,
                              distance=dist, jitter=0.6)
    assert np.array_equal(img.view(np.uint32), want.view(np.uint32))
    assert np.all(np.abs(img) <= 1.0) and np.ptp(img) > 0.1
    # The options reach the library: the default (f1, euclidean, jitter 1) differs.
    if (ret, dist) != ("f1", "euclidean"):
        assert not np.array_equal(img, teanoise.noise_grid("cellular", 48, 20, scale=0.11,
                                                           x0=-2.5, z=0.75, jitter=0.6))


@pytest.mark.parametrize("origin", [dict(x0=-2.5, y0=1.25), dict(z=1.75), dict(z=-0.5, w=2.25)])
def test_simplex_origin_equals_teagen(teagen, tmp_path, origin):
    # Simplex noise takes no cell offsets (its lattice is skewed): the origin stays in float,
    # whatever its integer part, as teagen keeps it; it once raised NotImplementedError.
    out = tmp_path / "s.npy"
    args = [a for k, v in origin.items() for a in ("--" + k, v)]
    teagen("noise", "simplex", "--size", "40x24", "--scale", "0.07", *args, "-o", out)
    want = np.load(out)
    img = teanoise.noise_grid("simplex", 40, 24, scale=0.07, **origin)
    assert np.array_equal(img.view(np.uint32), want.view(np.uint32))
    assert np.all(np.abs(img) <= 1.0) and np.ptp(img) > 0.1
    xs, ys = grid_coords(40, 24, origin.get("x0", 0.0), origin.get("y0", 0.0), 0.07)
    pts = teanoise.noise("simplex", xs[None, :], ys[:, None], origin.get("z"), origin.get("w"))
    assert np.array_equal(img.view(np.uint32), pts.view(np.uint32))


def test_rejected_not_silent():
    # Cell offsets with simplex noise are refused, as by noise_grid with a period, not NaN.
    with pytest.raises(NotImplementedError, match="^noise: "):
        teanoise.noise("simplex", 0.5, 0.5, cell=(1,))
    assert not np.isnan(teanoise.noise("simplex", 0.5, 0.5, cell=(0, 0)))
    # A scale that is no number is an error, as teagen's --scale nan (it gave a blank image).
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError, match="^scale: expected "):
            teanoise.noise_grid("gradient", 4, 4, scale=bad)


def test_cellular_bad_options():
    for kw in (dict(cell_return="f3"), dict(distance="cosine"), dict(jitter=1.5),
               dict(jitter=float("nan"))):
        with pytest.raises(ValueError):
            teanoise.noise_grid("cellular", 8, 8, **kw)
