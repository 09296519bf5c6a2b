"""teanoise.TEA as a numpy BitGenerator: protocol, buffer accounting, state, pickling, advance,
jumped, spawn and threads."""

import copy
import pickle
import threading

import numpy as np
import pytest

import teanoise
from teanoise import TEA

KEY = "0123456789abcdef0123456789abcdef"


def blocks(n, counter=0, key=KEY, rounds=8):
    """Blocks counter .. counter + n of the stream, from stream_bytes (an independent path)."""
    return np.frombuffer(teanoise.stream_bytes(8 * n, key=key, rounds=rounds, counter=counter),
                         "<u8")


def doubles(b):
    return (b >> np.uint64(11)).astype(np.float64) * 2.0 ** -53


def test_generator_distributions():
    g = np.random.Generator(TEA(12345))
    assert g.bit_generator.__class__ is TEA
    for draw in (g.random(10), g.normal(size=10), g.integers(0, 100, 10), g.exponential(size=4),
                 g.permutation(10), g.choice(5, 3), g.integers(0, 2**32, 5, dtype=np.uint32),
                 g.bytes(7)):
        assert len(draw) > 0
    assert np.random.RandomState(TEA(1)).random_sample(3).shape == (3,)
    assert isinstance(np.random.default_rng(TEA(2)), np.random.Generator)


def test_raw_equals_next_uint64_and_stream():
    bg = TEA(key=KEY, counter=77)
    other = TEA(key=KEY, counter=77)  # kept alive: the interface holds raw pointers into it
    cf = other.ctypes
    one = [cf.next_uint64(cf.state) for _ in range(2500)]  # across two buffer refills
    assert np.array_equal(bg.random_raw(2500), np.array(one, dtype=np.uint64))
    assert np.array_equal(np.array(one, dtype=np.uint64), blocks(2500, 77))


def test_random_raw_shapes():
    bg = TEA(key=KEY)
    assert isinstance(bg.random_raw(), int)
    a = bg.random_raw((3, 4))
    assert a.shape == (3, 4) and a.dtype == np.uint64
    assert bg.random_raw(0).shape == (0,)
    assert bg.random_raw(5, output=False) is None
    assert bg.counter == 1 + 12 + 5
    assert np.array_equal(a.ravel(), blocks(13)[1:])
    # Skipping is the same as drawing, mid-buffer and with a kept 32-bit half, and takes no time
    # for any count (it once generated every skipped block).
    for skip in (0, 1, 1000, 5000):
        one, two = TEA(key=KEY), TEA(key=KEY)
        for g in (one, two):
            g.random_raw(7)
            np.random.Generator(g).integers(0, 2**32, size=3, dtype=np.uint32)
        one.random_raw(skip, output=False)
        two.random_raw(skip)
        assert one.state == two.state
        assert np.array_equal(one.random_raw(2000), two.random_raw(2000))
    far = TEA(key=KEY)
    far.random_raw((1 << 31, 1 << 31), output=False)
    assert far.counter == 1 << 62 and far.random_raw() == blocks(1, 1 << 62)[0]


@pytest.mark.parametrize("k", [0, 1, 3, 1023, 1024, 1025, 5000])
def test_buffer_accounting(k):
    # Doubles drawn one at a time come from the buffer; state, random_raw, pickling and advance
    # must all see exactly k blocks used.
    bg = TEA(key=KEY, counter=10)
    g = np.random.Generator(bg)
    assert np.array_equal(g.random(k), doubles(blocks(k, 10)))
    assert bg.counter == 10 + k
    clone = pickle.loads(pickle.dumps(bg))
    assert clone.state == bg.state
    assert np.array_equal(bg.random_raw(3000), blocks(3000, 10 + k))
    assert np.array_equal(clone.random_raw(3000), blocks(3000, 10 + k))
    bg2 = TEA(key=KEY, counter=10)
    np.random.Generator(bg2).random(k)
    bg2.advance(100)
    assert bg2.counter == 10 + k + 100
    assert bg2.random_raw() == blocks(1, 10 + k + 100)[0]


def test_uint32_follows_numpy_convention():
    # A 32-bit draw takes word x of a fresh block and keeps y for the next 32-bit draw; 64-bit
    # draws in between take whole blocks (numpy's PCG64 and Philox do the same).
    bg = TEA(key=KEY)
    cf = bg.ctypes
    b = blocks(3)
    assert cf.next_uint32(cf.state) == b[0] & 0xFFFFFFFF
    assert bg.state["has_uint32"] == 1 and bg.state["uinteger"] == int(b[0]) >> 32
    assert cf.next_uint64(cf.state) == b[1]
    saved = bg.state
    assert cf.next_uint32(cf.state) == int(b[0]) >> 32
    assert cf.next_uint32(cf.state) == b[2] & 0xFFFFFFFF
    bg.state = saved
    assert cf.next_uint32(cf.state) == int(b[0]) >> 32
    assert cf.next_double(cf.state) == doubles(b[2:3])[0]


def test_state_roundtrip_and_repr():
    bg = TEA(key=KEY, rounds=12, counter=5)
    np.random.Generator(bg).random(7)
    s = bg.state
    assert s == {"bit_generator": "TEA", "state": {"key": KEY, "rounds": 12, "counter": 12},
                 "has_uint32": 0, "uinteger": 0}
    other = TEA(1)
    other.state = s
    assert other.key == KEY and other.rounds == 12 and other.counter == 12
    assert np.array_equal(other.random_raw(10), blocks(10, 12, rounds=12))
    assert repr(bg) == "TEA(key=%r, rounds=12, counter=12)" % KEY


def test_pickle_generator_and_copies():
    g = np.random.Generator(TEA(7))
    g.random(17)
    g2 = pickle.loads(pickle.dumps(g))
    g3 = copy.deepcopy(g)
    want = g.random(2000)
    assert np.array_equal(g2.random(2000), want)
    assert np.array_equal(g3.random(2000), want)
    # The seed sequence travels too, so spawning after unpickling gives the same children.
    bg = TEA(99)
    assert pickle.loads(pickle.dumps(bg)).spawn(1)[0].key == bg.spawn(1)[0].key


def test_advance():
    bg = TEA(key=KEY, counter=1000)
    assert bg.advance(24) is bg
    assert bg.counter == 1024
    bg.advance(-1024)
    assert bg.counter == 0
    bg.advance(-1)
    assert bg.counter == (1 << 64) - 1
    bg.advance(np.uint64(2) ** np.uint64(63))
    assert bg.counter == (1 << 63) - 1
    bg = TEA(key=KEY)
    bg.ctypes.next_uint32(bg.ctypes.state)
    bg.advance(0)  # drops the kept half, as numpy's Philox
    assert bg.state["has_uint32"] == 0 and bg.counter == 1
    with pytest.raises(TypeError):
        bg.advance(1.5)


def test_counter_wraps():
    top = (1 << 64) - 2
    got = TEA(key=KEY, counter=top).random_raw(4)
    want = np.concatenate([blocks(2, top), blocks(2, 0)])
    assert np.array_equal(got, want)
    g = np.random.Generator(TEA(key=KEY, counter=top))
    assert np.array_equal(g.random(4), doubles(want))


def test_jumped():
    bg = TEA(key=KEY, counter=3)
    np.random.Generator(bg).random(5)
    j = bg.jumped()
    assert bg.counter == 8 and j.counter == 8 + (1 << 48)
    assert j.key == bg.key and j.rounds == bg.rounds
    assert bg.jumped(3).counter == 8 + 3 * (1 << 48)
    assert TEA(key=KEY, counter=(1 << 64) - 1).jumped().counter == (1 << 48) - 1
    assert j.random_raw() == blocks(1, 8 + (1 << 48))[0]


def test_seed_maps_to_key():
    for seed in (0, 1, 2**100, [1, 2, 3], np.random.SeedSequence(5)):
        ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        words = ss.generate_state(4, np.uint32)
        assert TEA(seed).key == "".join("%08x" % w for w in words)
    assert TEA().key != TEA().key  # fresh entropy


def test_spawn():
    parent = TEA(2024, rounds=6)
    kids = parent.spawn(3)
    ss = np.random.SeedSequence(2024).spawn(3)
    assert [k.key for k in kids] == [TEA(s).key for s in ss]
    assert all(k.rounds == 6 and k.counter == 0 for k in kids)
    assert len({k.key for k in kids} | {parent.key}) == 4
    assert parent.spawn(1)[0].key == TEA(np.random.SeedSequence(2024).spawn(4)[3]).key
    g = np.random.Generator(TEA(1))
    assert all(isinstance(c.bit_generator, TEA) for c in g.spawn(2))
    keyed = TEA(key=KEY).spawn(2)
    assert keyed[0].key == TEA(np.random.SeedSequence(int(KEY, 16)).spawn(1)[0]).key


def test_key_forms():
    words = (0x01234567, 0x89ABCDEF, 0x01234567, 0x89ABCDEF)
    for k in (KEY, "0x" + KEY.upper(), "01234567,89abcdef,01234567,89abcdef", int(KEY, 16),
              words, np.array(words, dtype=np.uint32)):
        assert TEA(key=k).key == KEY
    assert TEA(key="fixed").key == teanoise.FIXED_KEY == "a341316cc8013ea4ad90777d7e95761e"


def test_threads_option_and_lock():
    assert np.array_equal(TEA(key=KEY).random_raw(300000, threads=2),
                          TEA(key=KEY).random_raw(300000, threads=1))
    # Several threads share one generator: every call takes its own run of blocks under the
    # lock, so together they cover the first N blocks exactly once.
    bg = TEA(key=KEY)
    g = np.random.Generator(bg)
    got = []

    def work():
        for i in range(40):
            # Both kinds of draw as the top 53 bits of their blocks.
            if i % 2:
                got.append(bg.random_raw(777) >> np.uint64(11))
            else:
                got.append((g.random(777) * 2.0 ** 53).astype(np.uint64))
    ts = [threading.Thread(target=work) for _ in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    n = 4 * 40 * 777
    assert bg.counter == n
    assert np.array_equal(np.sort(np.concatenate(got)), np.sort(blocks(n) >> np.uint64(11)))


def test_ctypes_and_cffi():
    bg = TEA(key=KEY)
    cf = bg.ctypes
    assert cf.state_address == cf.state.value
    assert cf.next_uint64(cf.state) == blocks(1)[0]
    pytest.importorskip("cffi")
    ff = bg.cffi
    assert ff.next_uint64(ff.state) == blocks(2)[1]


def test_pickle_keeps_the_kept_half_and_skips_in_bulk():
    bg = TEA(key=KEY)
    bg.ctypes.next_uint32(bg.ctypes.state)
    clone = pickle.loads(pickle.dumps(bg))
    assert clone.state == bg.state and clone.state["has_uint32"] == 1
    assert clone.ctypes.next_uint32(clone.ctypes.state) == int(blocks(1)[0]) >> 32
    # output=False moves on in chunks, exactly as far as the values it would have returned.
    bg.random_raw(200003, output=False)
    assert bg.counter == 1 + 200003
    assert bg.random_raw() == blocks(1, 200004)[0]


def _after(prefix, bg):
    """Draws that leave bg's buffer part used and, for "half", a kept 32-bit word."""
    g = np.random.Generator(bg)
    if prefix in ("some", "half"):
        g.random(5)
    if prefix == "half":
        g.random(3, dtype=np.float32)
    if prefix == "raw":
        bg.random_raw(1024)  # the buffer is empty, the counter past it
    return bg


@pytest.mark.parametrize("prefix", ["fresh", "some", "half", "raw"])
@pytest.mark.parametrize("n", [0, 1, 2, 3, 1018, 1019, 1024, 2049, 70001])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_bulk_random_is_generator_random(prefix, n, dtype):
    # TEA.random gives Generator(TEA).random's values and leaves the same state, from any
    # buffer position, with or without a kept 32-bit word, across refills and tasks.
    bulk, one = (_after(prefix, TEA(key=KEY, counter=3)) for _ in range(2))
    got = bulk.random(n, dtype=dtype, threads=2)
    want = np.random.Generator(one).random(n, dtype=dtype)
    assert got.dtype == want.dtype and np.array_equal(got.view(np.uint8), want.view(np.uint8))
    assert bulk.state == one.state
    assert np.array_equal(bulk.random_raw(1500), one.random_raw(1500))
    assert np.array_equal(np.random.Generator(bulk).random(9, dtype=np.float32),
                          np.random.Generator(one).random(9, dtype=np.float32))


def test_bulk_random_values_and_arguments():
    bg = TEA(key=KEY)
    assert isinstance(bg.random(), float) and isinstance(bg.random(dtype=np.float32), float)
    a = bg.random((2, 3))
    assert a.shape == (2, 3) and a.dtype == np.float64
    # blocks 0 (the double) and 1 (word x; y is kept, and doubles skip it) went first
    assert np.array_equal(a.ravel(), doubles(blocks(8))[2:8])
    buf = np.empty(4)
    assert bg.random(out=buf) is buf and bg.random(4, out=buf) is buf
    f = np.empty((2, 2), np.float32)
    assert bg.random(dtype=np.float32, out=f) is f
    # the kept word, then blocks 16 and 17 (its y kept again)
    assert np.all((f >= 0) & (f < 1)) and bg.counter == 18 and bg.state["has_uint32"] == 1
    for args, kw, err in [((), {"dtype": np.int32}, TypeError),
                          ((), {"out": np.empty(3, np.float32)}, TypeError),
                          ((), {"out": [0.0, 0.0]}, TypeError),
                          ((5,), {"out": np.empty(4)}, ValueError),
                          ((), {"out": np.empty(8)[::2]}, ValueError),
                          ((-1,), {}, ValueError),
                          ((3,), {"threads": -1}, ValueError)]:
        with pytest.raises(err):
            bg.random(*args, **kw)
    assert bg.counter == 18  # a refused call draws nothing
