"""The OpenCL backend gives the C core's bytes and images (skipped without OpenCL devices)."""

import numpy as np
import pytest

import teanoise


@pytest.fixture(scope="module")
def cl_devices():
    if not teanoise.opencl_available():
        with pytest.raises(NotImplementedError):
            teanoise.devices()
        pytest.skip("built without OpenCL")
    d = teanoise.devices()
    if not d:
        pytest.skip("no OpenCL device")
    return d


def test_devices(cl_devices):
    for d in cl_devices:
        assert d.d0 == teanoise.identity_d0(d.identity)
        assert d.key == teanoise.device_key(d.identity, 0)
    assert [d.d0 for d in teanoise.devices(index_ids=True)] == list(range(len(cl_devices)))


def test_stream(cl_devices):
    kw = dict(key="0123456789abcdef0123456789abcdef", rounds=8, counter=(1 << 32) - 7)
    n, off = (1 << 20) + 5, 3
    want = teanoise.stream_bytes(n, offset=off, **kw)
    assert teanoise.stream_bytes(n, offset=off, backend="opencl", **kw) == want
    assert teanoise.stream_bytes(n, offset=off, backend="opencl", devices=0, **kw) == want
    with pytest.raises(RuntimeError, match="no OpenCL device"):
        teanoise.stream_bytes(16, backend="opencl", devices=len(cl_devices) + 5)


def test_noise(cl_devices):
    for kind, kw in (("fbm", dict(scale=0.02)), ("gradient", dict(z=1.5, scale=0.05)),
                     ("white", dict(rounds=6)), ("simplex", dict(x0=-3.25, z=1.5, scale=0.05))):
        want = teanoise.noise_grid(kind, 150, 70, **kw)
        got = teanoise.noise_grid(kind, 150, 70, backend="opencl", **kw)
        assert np.array_equal(got.view(np.uint32), want.view(np.uint32))
