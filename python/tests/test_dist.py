"""The library's own variates (tn_fill_dist) against teagen sample; skipped where the C library
has no distributions."""

import numpy as np
import pytest

import teanoise

pytestmark = pytest.mark.skipif(not hasattr(teanoise._core, "fill_dist"),
                                reason="the C library has no distributions (tn_fill_dist)")

KEY = "0123456789abcdef0123456789abcdef"
CASES = [
    ("normal", dict(mean=1.5, sd=2.0), ["--mean", 1.5, "--sd", 2.0], "f64"),
    ("normal", dict(), [], "f32"),
    ("uniform", dict(low=-3.0, high=5.0), ["--low", -3.0, "--high", 5.0], "f64"),
    ("uniform", dict(), [], "f32"),
    ("exponential", dict(rate=0.5), ["--lambda", 0.5], "f64"),
    ("exponential", dict(rate=3.0), ["--lambda", 3.0], "f32"),
    ("integers", dict(low=-7, high=100), ["--low", -7, "--high", 100], "i32"),
    ("integers", dict(low=0, high=1 << 40), ["--low", 0, "--high", 1 << 40], "i64"),
]
DTYPES = {"f32": np.float32, "f64": np.float64, "i32": np.int32, "i64": np.int64}


@pytest.mark.parametrize("fn,kw,args,t", CASES)
def test_against_teagen(teagen, tmp_path, fn, kw, args, t):
    n = 5001
    name = "integer" if fn == "integers" else fn
    path = tmp_path / "x.npy"
    teagen("sample", name, "--count", n, "--type", t, "--key", KEY, "--rounds", 8, "--counter",
           12345, "--offset", 3, "--backend", "cpu", *args, "-o", path)
    want = np.load(path)
    got = getattr(teanoise, fn)(n, **kw, dtype=DTYPES[t], key=KEY, counter=12345, offset=3)
    assert got.dtype == want.dtype and got.shape == (n,)
    assert got.tobytes() == want.tobytes()
    # Any offset and thread count: the same values.
    part = getattr(teanoise, fn)(100, **kw, dtype=DTYPES[t], key=KEY, counter=12345, offset=503,
                                 threads=1)
    assert part.tobytes() == got[500:600].tobytes()


def test_bad_distribution_arguments():
    with pytest.raises(ValueError):
        teanoise.normal(4, sd=0.0)
    with pytest.raises(ValueError):
        teanoise.uniform(4, low=1.0, high=1.0)
    with pytest.raises(ValueError):
        teanoise.integers(4, 5, 5)
    with pytest.raises(ValueError):
        teanoise.integers(4, 0, 1 << 40, dtype=np.int32)
    with pytest.raises(ValueError, match="dtype"):
        teanoise.normal(4, dtype=np.int32)
    with pytest.raises(ValueError, match="rounds"):
        teanoise.normal(4, rounds=0)
    # Bounds beyond int64 are bad arguments too (they were an OverflowError without a message).
    for low, high in ((0, 1 << 63), (-(1 << 63) - 1, 0)):
        with pytest.raises(ValueError, match="^(low|high): expected an integer"):
            teanoise.integers(4, low, high)
    assert len(teanoise.integers(4, -(1 << 63), (1 << 63) - 1)) == 4


def test_opencl_distributions():
    if not teanoise.opencl_available() or not teanoise.devices():
        pytest.skip("no OpenCL device")
    want = teanoise.normal(70001, key=KEY, dtype=np.float32)
    got = teanoise.normal(70001, key=KEY, dtype=np.float32, backend="opencl")
    assert got.tobytes() == want.tobytes()
