"""Where teanoise meets numpy's own conventions: TEA.random's out arrays as
Generator.random takes them, shapes as numpy reads them, subclasses kept through pickling and
jumped, numpy's private benchmark hook, and arguments refused with a message that names them."""

import copy
import pickle
import subprocess
import sys

import numpy as np
import pytest

import teanoise
from teanoise import TEA

KEY = "0123456789abcdef0123456789abcdef"


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_random_fills_fortran_out_as_generator(dtype):
    # Generator.random fills any contiguous out (C or Fortran order) in memory order.
    bulk, one = TEA(key=KEY), TEA(key=KEY)
    a = np.empty((3, 5), dtype=dtype, order="F")
    b = np.empty((3, 5), dtype=dtype, order="F")
    assert bulk.random(dtype=dtype, out=a) is a
    assert np.random.Generator(one).random(dtype=dtype, out=b) is b
    assert np.array_equal(a, b) and bulk.state == one.state


def test_random_out_checks_in_numpy_order():
    # A non-contiguous, read-only, misaligned or byte-swapped out is refused as numpy refuses
    # it (ValueError), whatever its dtype, and nothing is drawn.
    bg = TEA(key=KEY)
    ro = np.empty(4)
    ro.setflags(write=False)
    unaligned = np.frombuffer(bytearray(8 * 4 + 1), dtype=np.float64, offset=1, count=4)
    unaligned.flags.writeable = True
    for out in (np.empty(8, np.float32)[::2], ro, unaligned, np.empty(4, ">f8")):
        g = np.random.Generator(np.random.PCG64(0))
        with pytest.raises(ValueError):
            g.random(out=out)
        with pytest.raises(ValueError):
            bg.random(out=out)
    assert bg.counter == 0


@pytest.mark.parametrize("size", [1.5, (-1, -1), (2, -3), "abc", (2.0, 3)])
def test_random_raw_skip_reads_size_as_numpy(size):
    # random_raw(size, output=False) takes the same sizes random_raw(size) does.
    bg = TEA(key=KEY)
    with pytest.raises((TypeError, ValueError)):
        bg.random_raw(size)
    with pytest.raises((TypeError, ValueError)):
        bg.random_raw(size, output=False)
    assert bg.counter == 0


def test_random_raw_skip_counts_any_shape():
    bg = TEA(key=KEY)
    bg.random_raw((), output=False)
    bg.random_raw((0, 7), output=False)
    bg.random_raw([np.int64(2), 3], output=False)
    assert bg.counter == 7
    bg.random_raw(1 << 70, output=False)  # the counter wraps, as the fill would
    assert bg.counter == (7 + (1 << 70)) % (1 << 64)


class SubTEA(TEA):
    pass


def test_subclass_survives_pickle_copy_and_jumped():
    bg = SubTEA(5, rounds=6)
    np.random.Generator(bg).random(3)
    for other in (pickle.loads(pickle.dumps(bg)), copy.deepcopy(bg), copy.copy(bg),
                  bg.jumped(0)):
        assert type(other) is SubTEA and other.state == bg.state
    assert type(bg.spawn(1)[0]) is SubTEA


def test_benchmark_hook_does_not_crash():
    # numpy's BitGenerator._benchmark used the base class's empty bitgen_t: a segfault.
    code = ("import teanoise; b = teanoise.TEA(key=%r); b._benchmark(3000); "
            "b._benchmark(5, 'double'); print(b.counter)" % KEY)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "3005"
    with pytest.raises(ValueError):
        TEA(1)._benchmark(3, "float")


def test_bytes_are_not_a_key():
    for k in (b"abcd", bytearray(b"abcd"), b"fixed"):
        with pytest.raises(TypeError):
            TEA(key=k)


@pytest.mark.parametrize("scale", [1e39, 1e-50])
def test_noise_grid_scale_must_be_a_positive_float(scale):
    # Positive as a double but inf or 0 as the float the library steps by: an image of zeros
    # (1e39) or of one value (1e-50) came back; teagen --scale refuses both.
    with pytest.raises(ValueError, match="^scale"):
        teanoise.noise_grid("gradient", 4, 3, scale=scale)


def test_float_options_name_themselves():
    with pytest.raises(ValueError, match="^lacunarity"):
        teanoise.noise_grid("fbm", 4, 3, lacunarity=1e39)
    with pytest.raises(ValueError, match="^warp"):
        teanoise.noise("gradient", 0.5, 0.5, warp=1e39)
    with pytest.raises(TypeError):
        teanoise.noise_grid("fbm", 4, 3, lacunarity="2")
    with pytest.raises(TypeError):
        teanoise.normal(3, sd="2")


@pytest.mark.parametrize("name,arg", [("x", None), ("y", None), ("x", "abc"),
                                      ("y", np.array([0.5j])), ("x", np.array([0.1], object))])
def test_noise_coordinates_must_be_real(name, arg):
    kw = {"x": 0.25, "y": 0.5}
    kw[name] = arg
    with pytest.raises(TypeError, match="^%s: " % name):
        teanoise.noise("gradient", kw["x"], kw["y"])


def test_noise_cell_offsets_are_integers():
    with pytest.raises(TypeError):
        teanoise.noise("gradient", 0.5, 0.5, cell=(1.7, 0))
    with pytest.raises(TypeError, match="^cell"):
        teanoise.noise("gradient", 0.5, 0.5, cell=3)
    assert teanoise.noise("gradient", 0.5, 0.5, cell=(np.int64(2),)) == \
        teanoise.noise("gradient", 2.5, 0.5)


def test_reinit_keeps_the_core_a_generator_uses():
    # Generator copies the bitgen_t, whose state points into the core: __init__ again (as
    # reseeding PCG64 in place) must not free it under the Generator.
    bg = TEA(1)
    g = np.random.Generator(bg)
    addr = bg.ctypes.state_address
    bg.__init__(key=KEY, counter=5)
    assert bg.ctypes.state_address == addr
    assert bg.state == TEA(key=KEY, counter=5).state
    want = np.random.Generator(TEA(key=KEY, counter=5)).random(3000)
    assert np.array_equal(g.random(3000), want)


def test_more_periods_than_axes_refused():
    # A third period for 2D noise was ignored without a word; teagen --period refuses it.
    with pytest.raises(ValueError, match="^period: 3 periods for 2D"):
        teanoise.noise_grid("gradient", 8, 8, period=(8, 4, 2))
    with pytest.raises(ValueError, match="^period: 4 periods for 3D"):
        teanoise.noise("gradient", 0.3, 0.2, 0.1, period=(8, 4, 2, 2))
    assert teanoise.noise_grid("gradient", 8, 8, z=0.5, period=(8, 4, 2)).shape == (8, 8)
    assert teanoise.noise("gradient", 0.3, 0.2, period=(8, 4, 0, 0)) == \
        teanoise.noise("gradient", 0.3, 0.2, period=(8, 4))


def test_dimension_and_tiling_errors_say_what_is_wrong():
    # The library says only "invalid argument" for these; the messages are teagen's.
    with pytest.raises(ValueError, match="^derivative: 'z' needs 3D"):
        teanoise.noise_grid("gradient", 4, 4, derivative="z")
    with pytest.raises(ValueError, match="^derivative: 'z' needs 3D"):
        teanoise.noise("gradient", 0.5, 0.5, derivative="z")
    with pytest.raises(ValueError, match="^period: needs an integer lacunarity"):
        teanoise.noise_grid("fbm", 4, 4, period=8, lacunarity=2.5)
    with pytest.raises(ValueError, match="^period: with warp needs an integer warp_scale"):
        teanoise.noise("gradient", 0.5, 0.5, period=(8, 8), warp=0.5, warp_scale=1.5)
    assert teanoise.noise_grid("gradient", 4, 4, z=0.5, derivative="z").shape == (4, 4)
    assert teanoise.noise_grid("fbm", 4, 4, period=8, lacunarity=3.0).shape == (4, 4)


def test_select_isa_names_the_variants():
    with pytest.raises(ValueError, match="^select_isa: unknown variant 'sse9' .*scalar"):
        teanoise.select_isa("sse9")
    for name, runs in teanoise.isa_variants().items():
        if not runs:
            with pytest.raises(NotImplementedError, match="does not run on this CPU"):
                teanoise.select_isa(name)
    assert teanoise.isa() in teanoise.isa_variants()


def test_devices_bool_is_not_an_index():
    # devices=True was read as device 1 (an OpenCL error, or the wrong device).
    for fn in (lambda: teanoise.stream_bytes(8, backend="opencl", devices=True),
               lambda: teanoise.noise_grid("gradient", 4, 4, backend="opencl", devices=False)):
        with pytest.raises(TypeError, match="^devices"):
            fn()
