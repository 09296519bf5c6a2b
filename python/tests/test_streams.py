"""stream_bytes, keys, image files, vector variants and argument errors."""

import errno

import numpy as np
import pytest

import teanoise

KEY = "0123456789abcdef0123456789abcdef"


def test_stream_bytes_offsets_and_threads():
    whole = teanoise.stream_bytes(100003, key=KEY, counter=5)
    for off, n in ((0, 1), (1, 7), (3, 4096), (4097, 50001), (99999, 4)):
        assert teanoise.stream_bytes(n, key=KEY, counter=5, offset=off, threads=1) == \
            whole[off:off + n]
    assert teanoise.stream_bytes(100003, key=KEY, counter=5, threads=2) == whole
    assert teanoise.stream_bytes(0) == b""
    # Bytes 8c.. of the stream from counter 0 are the stream from counter c.
    assert teanoise.stream_bytes(64, key=KEY, offset=8 * 5) == whole[:64]
    # The last byte of the 2^64-byte stream is addressable; one past it is not.
    assert len(teanoise.stream_bytes(1, offset=(1 << 64) - 1)) == 1
    with pytest.raises(ValueError, match="size too large"):
        teanoise.stream_bytes(2, offset=(1 << 64) - 1)


def _fnv(text):
    """FNV-1a-32 of the UTF-8 bytes, written again here to check the library's."""
    h = 2166136261
    for b in text.encode():
        h = ((h ^ b) * 16777619) % 2**32
    return h


def test_keys():
    assert teanoise.generate_key(1, 2010) == teanoise.generate_key(1, 2010, key="fixed")
    assert teanoise.generate_key(0, 0) != teanoise.generate_key(0, 1)
    ident = "pci:0000:17:00.0"
    h = _fnv(ident)
    assert teanoise.identity_d0(ident) == h
    assert teanoise.device_key(ident, 7) == teanoise.generate_key(h, 7)
    assert teanoise.identity_d0("name:10de:GPU \u00e9:#0") == _fnv("name:10de:GPU \u00e9:#0")
    with pytest.raises(TypeError):
        teanoise.device_key(5, 7)
    with pytest.raises(ValueError):
        teanoise.identity_d0("uuid:\0")
    with pytest.raises(ValueError):
        teanoise.generate_key(2**32, 0)


def test_write_image(tmp_path):
    img = teanoise.noise_grid("fbm", 40, 30)
    teanoise.write_image(tmp_path / "a.npy", img)
    assert np.array_equal(np.load(tmp_path / "a.npy"), img)
    teanoise.write_image(tmp_path / "a.png", img * 0.5 + 0.5, bits=16)
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    teanoise.write_image(tmp_path / "a.exr", img)
    assert (tmp_path / "a.exr").read_bytes()[:4] == b"\x76\x2f\x31\x01"
    rgb = np.stack([img * 0.5 + 0.5] * 3, axis=-1)
    teanoise.write_image(tmp_path / "rgb.png", rgb)
    teanoise.write_image(tmp_path / "b", img, format="raw")
    assert np.array_equal(np.fromfile(tmp_path / "b", "<f4").reshape(30, 40), img)
    with pytest.raises(ValueError):
        teanoise.write_image(tmp_path / "a.txt", img)
    with pytest.raises(ValueError):
        teanoise.write_image(tmp_path / "a.png", img, bits=12)
    # File errors are OSError subclasses by their errno, with the library's message and status.
    with pytest.raises(FileNotFoundError) as e:
        teanoise.write_image(tmp_path / "missing" / "a.npy", img)
    assert e.value.errno == errno.ENOENT and e.value.status == 16
    assert "no such file or directory" in str(e.value)
    (tmp_path / "d.npy").mkdir()
    with pytest.raises(IsADirectoryError):
        teanoise.write_image(tmp_path / "d.npy", img)
    with pytest.raises(NotADirectoryError):
        teanoise.write_image(tmp_path / "a.npy" / "x.npy", img)


def test_isa():
    v = teanoise.isa_variants()
    assert v["scalar"] and teanoise.isa() in v
    ref = teanoise.stream_bytes(4096 * 3)
    img = teanoise.noise_grid("fbm", 70, 20)
    try:
        for name, runs in v.items():
            if runs:
                teanoise.select_isa(name)
                assert teanoise.isa() == name
                assert teanoise.stream_bytes(4096 * 3) == ref
                assert np.array_equal(teanoise.noise_grid("fbm", 70, 20), img)
        with pytest.raises(ValueError):
            teanoise.select_isa("sse9")
    finally:
        teanoise.select_isa(None)


def test_bad_arguments():
    T = teanoise.TEA
    with pytest.raises(ValueError, match="^rounds must be between 1 and 64, got 0$"):
        T(rounds=0)
    with pytest.raises(ValueError):
        T(rounds=65)
    with pytest.raises(ValueError):
        T(counter=-1)
    with pytest.raises(ValueError):
        T(counter=1 << 64)
    with pytest.raises(TypeError):
        T(counter=1.0)
    with pytest.raises(ValueError, match="invalid argument"):
        T(key="abc")
    with pytest.raises(ValueError):
        T(key=1 << 128)
    with pytest.raises(ValueError):
        T(key=(1, 2, 3))
    with pytest.raises(TypeError):
        T(key=True)
    with pytest.raises(TypeError):
        T(key=1.5)
    with pytest.raises(ValueError, match="not both"):
        T(1, key="fixed")
    bg = T(1)
    for bad in ({"bit_generator": "PCG64", "state": {}},
                {"bit_generator": "TEA", "state": {"key": KEY, "rounds": 8}},
                {"bit_generator": "TEA", "state": {"key": KEY, "rounds": 0, "counter": 0}},
                {"bit_generator": "TEA", "state": {"key": "zz", "rounds": 8, "counter": 0}}):
        with pytest.raises(ValueError):
            bg.state = bad
    with pytest.raises(TypeError):
        bg.state = [1]
    with pytest.raises(ValueError):
        bg.random_raw(3, threads=1000)
    with pytest.raises(ValueError):
        bg.spawn(-1)
    with pytest.raises(ValueError):
        teanoise.stream_bytes(-1)
    with pytest.raises(ValueError, match="backend"):
        teanoise.stream_bytes(4, backend="cuda")


def test_distributions_where_absent():
    if hasattr(teanoise._core, "fill_dist"):
        pytest.skip("this build has the distributions (tests/test_dist.py)")
    with pytest.raises(NotImplementedError, match="tn_fill_dist"):
        teanoise.normal(4)
