"""Bit-exactness against the built teagen (TN_TEAGEN, default cli/teagen)."""

import re

import numpy as np
import pytest

import teanoise

RAW = [
    dict(rounds=8, key="fixed", counter=0),
    dict(rounds=1, key="0123456789abcdef0123456789abcdef", counter=12345),
    dict(rounds=16, key="fixed", counter=(1 << 32) - 100),  # the low counter word wraps
    dict(rounds=8, key="fixed", counter=(1 << 64) - 3),     # the whole counter wraps
]


@pytest.mark.parametrize("p", RAW)
def test_raw(teagen, p):
    n = 65536 + 24
    out = teagen("raw", "--backend", "cpu", "--bytes", n, "--rounds", p["rounds"], "--key",
                 p["key"], "--counter", p["counter"])
    assert out == teanoise.stream_bytes(n, **p)
    bg = teanoise.TEA(**p)
    assert np.array_equal(np.frombuffer(out, "<u8"), bg.random_raw(n // 8))
    # Doubles: the top 53 bits of each block, as tn_fill_double.
    g = np.random.Generator(teanoise.TEA(**p))
    want = (np.frombuffer(out, "<u8") >> np.uint64(11)).astype(np.float64) * 2.0 ** -53
    assert np.array_equal(g.random(n // 8), want)


def test_raw_derived(teagen):
    out = teagen("raw", "--backend", "cpu", "--bytes", 4096, "--key", "derived", "--device", 1,
                 "--seed", 42)
    assert out == teanoise.stream_bytes(4096, key=teanoise.generate_key(1, 42))


@pytest.mark.parametrize("device,seed,ik", [(0, 0, None), (1, 2010, None), (7, 4294967295, None),
                                            (3, 99, "deadbeef0123456789abcdeffeedface")])
def test_key(teagen, device, seed, ik):
    args = ["key", "--device", device, "--seed", seed] + (["--ik", ik] if ik else [])
    want = teagen(*args).decode().strip()
    assert teanoise.generate_key(device, seed, key=ik or "fixed") == want


def test_devices(teagen):
    if not teanoise.opencl_available():
        pytest.skip("built without OpenCL")
    listed = teanoise.devices(seed=2010)
    if not listed:
        pytest.skip("no OpenCL device")
    text = teagen("devices", "--seed", 2010).decode()
    ids = re.findall(r"identity\s+(\S.*) \(from (\w+)\)", text)
    keys = re.findall(r"key\s+([0-9a-f]{32})", text)
    assert len(ids) == len(keys) == len(listed)
    for (identity, source), key, d in zip(ids, keys, listed):
        assert d.identity == identity and d.id_source == source and d.key == key
        assert teanoise.device_key(identity, 2010) == key


NOISE = [
    ("white", dict()),
    ("gradient", dict(scale=0.03125, rounds=8)),
    ("fbm", dict(scale=0.01, octaves=6)),
    ("fbm", dict(scale=0.0625, z=2.5, x0=-3.25, y0=100.5, octaves=3, lacunarity=1.875,
                 gain=0.625, key="0b8a267eec95d4d79421c1041b575881")),
    ("fbm", dict(scale=0.03125, period=4, octaves=4)),
    ("gradient", dict(scale=0.07, z=-7.75)),
    ("white", dict(scale=0.25, z=3.0, rounds=6)),
    # octaves alone asks for fBm of any kind, as --octaves does; a warp with its options
    ("value", dict(scale=0.05, octaves=3)),
    ("cellular", dict(scale=0.05, octaves=2, gain=0.4)),
    ("gradient", dict(scale=0.05, warp=0.5, warp_scale=2.0, warp_octaves=2)),
]


@pytest.mark.parametrize("kind,kw", NOISE)
def test_noise(teagen, tmp_path, kind, kw):
    w, h = 67, 45
    args = ["noise", kind, "--backend", "cpu", "--size", "%dx%d" % (w, h)]
    for name, v in kw.items():
        args += ["--" + name.replace("_", "-"), v]
    path = tmp_path / "x.npy"
    teagen(*args, "-o", path)
    want = np.load(path)
    got = teanoise.noise_grid(kind, w, h, **kw)
    assert got.dtype == np.float32 and got.shape == (h, w)
    assert np.array_equal(got.view(np.uint32), want.view(np.uint32))
