"""noise_grid and noise: equal to each other and to the C point functions, broadcasting, dtypes,
tiling, threads."""

import threading

import numpy as np
import pytest

import teanoise

KINDS = ["white", "gradient", "fbm"]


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
    xs, ys = grid_coords(w, h, x0, y0, scale)
    pts = teanoise.noise(kind, xs[None, :], ys[:, None], z, octaves=5)
    assert pts.shape == (h, w) and pts.dtype == np.float32
    assert np.array_equal(img.view(np.uint32), pts.view(np.uint32))
    assert np.all(np.abs(img) <= 1.0)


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
