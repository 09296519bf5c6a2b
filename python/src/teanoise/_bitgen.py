"""teanoise.TEA: the counter-mode TEA stream as a numpy.random.BitGenerator."""

import ctypes
import operator
from collections import namedtuple

import numpy as np

from . import _core
from ._keys import hex_of, int_of, rounds_of, threads_of, uint, words_of

_M64 = (1 << 64) - 1
JUMP_BLOCKS = 1 << 48

interface = namedtuple("interface", ["state_address", "state", "next_uint64", "next_uint32",
                                     "next_double", "bit_generator"])


class _bitgen_t(ctypes.Structure):
    _fields_ = [("state", ctypes.c_void_p),
                ("next_uint64", ctypes.CFUNCTYPE(ctypes.c_uint64, ctypes.c_void_p)),
                ("next_uint32", ctypes.CFUNCTYPE(ctypes.c_uint32, ctypes.c_void_p)),
                ("next_double", ctypes.CFUNCTYPE(ctypes.c_double, ctypes.c_void_p)),
                ("next_raw", ctypes.CFUNCTYPE(ctypes.c_uint64, ctypes.c_void_p))]


def _capsule_address(capsule):
    get = ctypes.pythonapi.PyCapsule_GetPointer
    get.restype = ctypes.c_void_p
    get.argtypes = [ctypes.py_object, ctypes.c_char_p]
    return get(capsule, b"BitGenerator")


class TEA(np.random.BitGenerator):
    """Counter-mode TEA as a NumPy bit generator.

    ``TEA(seed=None, *, key=None, rounds=8, counter=0)``

    Block ``c`` of the stream is ``TEA((c mod 2**32, c >> 32), key, rounds)``, words ``x``, ``y``.
    Each 64-bit output (``next_uint64``, ``random_raw``) is one block, ``x | y << 32``, so
    ``np.frombuffer(teagen_raw_bytes, '<u8')`` equals ``TEA(...).random_raw(n)``; a 32-bit
    output is the next word (``x``, then ``y`` of the same block); a double is the block's top
    53 bits times 2**-53, as ``tn_fill_double``.

    Parameters
    ----------
    seed : None, int, array of ints or numpy.random.SeedSequence
        Passed to ``numpy.random.SeedSequence`` (fresh OS entropy when None); the key is then
        ``seed_seq.generate_state(4, np.uint32)``, those four words being key words 0..3.
    key : "fixed", str, int or four ints, optional
        An explicit key instead of a seed: ``"fixed"`` (Zafar et al.'s, teagen's default), 32
        hex digits as ``teagen key`` prints them, an int below 2**128 (word 0 in its top 32
        bits: ``int(hex, 16)``) or four 32-bit words. ``seed_seq`` (for ``spawn``) is then
        ``SeedSequence(int(key))``.
    rounds : int
        TEA rounds, 1..64 (8 by default: counter-mode TEA passes TestU01 Crush from 6).
    counter : int
        The block the first output comes from, 0..2**64-1.

    Outputs are served from a buffer of 1024 blocks filled by the library's vector code;
    ``state``, pickling, ``advance`` and ``jumped`` see the exact position inside it.
    """

    def __init__(self, seed=None, *, key=None, rounds=8, counter=0):
        rounds = rounds_of(rounds)
        counter = uint("counter", counter, 64)
        if key is not None:
            if seed is not None:
                raise ValueError("give a seed or a key, not both")
            words = words_of(key)
            super().__init__(np.random.SeedSequence(int_of(words)))
        else:
            super().__init__(seed)
            words = tuple(int(w) for w in self._seed_seq.generate_state(4, np.uint32))
        core = getattr(self, "_core", None)
        if core is None:
            self._core = _core.TeaCore(words, rounds, counter)
            self._iface = None
            self._cffi_iface = None
        else:
            # __init__ again (reseeding): a Generator over this TEA holds a copy of the bitgen_t
            # whose state points into this core, so the core stays and takes the new state.
            core.set_state(words, rounds, counter, 0, 0)

    # -- the C-level protocol ------------------------------------------------------------

    @property
    def capsule(self):
        """PyCapsule named "BitGenerator" holding this generator's ``bitgen_t``."""
        return self._core.capsule

    @property
    def ctypes(self):
        """ctypes interface: (state_address, state, next_uint64, next_uint32, next_double,
        bit_generator), as numpy's bit generators give it."""
        if self._iface is None:
            addr = _capsule_address(self.capsule)
            bg = _bitgen_t.from_address(addr)
            self._iface = interface(bg.state, ctypes.c_void_p(bg.state), bg.next_uint64,
                                    bg.next_uint32, bg.next_double, ctypes.c_void_p(addr))
        return self._iface

    @property
    def cffi(self):
        """cffi interface, as numpy's bit generators give it (needs cffi)."""
        if self._cffi_iface is None:
            try:
                import cffi  # type: ignore[import-untyped]
            except ImportError:
                raise ImportError("cffi cannot be imported.") from None
            ffi = cffi.FFI()
            addr = _capsule_address(self.capsule)
            bg = _bitgen_t.from_address(addr)

            def fn(ptr, sig):
                return ffi.cast(sig, ctypes.cast(ptr, ctypes.c_void_p).value)
            self._cffi_iface = interface(bg.state, ffi.cast("void *", bg.state),
                                         fn(bg.next_uint64, "uint64_t (*)(void *)"),
                                         fn(bg.next_uint32, "uint32_t (*)(void *)"),
                                         fn(bg.next_double, "double (*)(void *)"),
                                         ffi.cast("void *", addr))
        return self._cffi_iface

    # -- state -----------------------------------------------------------------------------

    @property
    def state(self):
        """The state as a dict: ``{"bit_generator": "TEA", "state": {"key": hex, "rounds": r,
        "counter": next block}, "has_uint32": 0 or 1, "uinteger": kept word}``. ``counter`` is
        the block the next 64-bit output comes from, counting what the buffer has handed out;
        ``uinteger`` is the ``y`` word a 32-bit draw keeps for the next one."""
        with self.lock:
            k, r, c, has, u = self._core.get_state()
        return {"bit_generator": "TEA", "state": {"key": hex_of(k), "rounds": r, "counter": c},
                "has_uint32": has, "uinteger": u}

    @state.setter
    def state(self, value):
        if not isinstance(value, dict):
            raise TypeError("state must be a dict")
        if value.get("bit_generator") != "TEA":
            raise ValueError("state must be for a TEA bit generator")
        try:
            inner = value["state"]
            words = words_of(inner["key"])
            rounds = rounds_of(inner["rounds"])
            counter = uint("counter", inner["counter"], 64)
            has = uint("has_uint32", value.get("has_uint32", 0), 1)
            u = uint("uinteger", value.get("uinteger", 0), 32)
        except (KeyError, TypeError) as e:
            raise ValueError("state: not a TEA state (%s)" % e) from None
        with self.lock:
            self._core.set_state(words, rounds, counter, has, u)

    @property
    def key(self):
        """The key as 32 hex digits (word 0 first)."""
        return self.state["state"]["key"]

    @property
    def rounds(self):
        """TEA rounds per block."""
        return self.state["state"]["rounds"]

    @property
    def counter(self):
        """The block the next 64-bit output comes from."""
        return self.state["state"]["counter"]

    def __reduce__(self):
        return _restore, (self.state, self._seed_seq, type(self))

    # -- moving ----------------------------------------------------------------------------

    def advance(self, delta):
        """Move ``delta`` blocks (mod 2**64; negative moves back) from the current position and
        drop the kept 32-bit half, as numpy's Philox does. Returns self."""
        if isinstance(delta, bool):
            raise TypeError("delta: expected an integer, got a bool")
        try:
            d = operator.index(delta)
        except TypeError:
            raise TypeError("delta: expected an integer, got %r" % (delta,)) from None
        with self.lock:
            self._core.advance(d & _M64)
        return self

    def jumped(self, jumps=1):
        """A new TEA at this one's position plus ``jumps * 2**48`` blocks (mod 2**64), same key
        and rounds, sharing this one's SeedSequence; this one does not move."""
        j = uint("jumps", jumps, 64)
        bg = _restore(self.state, self._seed_seq, type(self))
        bg.advance((j * JUMP_BLOCKS) & _M64)
        return bg

    def spawn(self, n_children):
        """``n_children`` new TEA generators, keys from ``seed_seq.spawn(n_children)``, same
        rounds, counters from 0."""
        n = uint("n_children", n_children, 63)
        seq = self._seed_seq
        if not hasattr(seq, "spawn"):
            raise TypeError("The underlying SeedSequence does not implement spawning.")
        r = self.rounds
        return [type(self)(seed=s, rounds=r) for s in seq.spawn(n)]

    # -- bulk ------------------------------------------------------------------------------

    def random_raw(self, size=None, output=True, *, threads=1):
        """The next 64-bit outputs (blocks ``x | y << 32``), in bulk from the vector fill.

        ``size``: None for one Python int, else an int or shape; ``output=False`` advances
        without returning. ``threads`` (0 = every core) only changes the speed."""
        t = threads_of(threads)
        if not output:
            n = 1
            for d in (() if size is None else _shape(size)):
                n *= d
            # Counter mode: skipping n blocks is moving the counter (at once, for any n), the
            # kept 32-bit half staying as the fill would leave it.
            with self.lock:
                k, r, c, has, u = self._core.get_state()
                self._core.set_state(k, r, (c + n) & _M64, has, u)
            return None
        out = np.empty(1 if size is None else size, dtype=np.uint64)
        with self.lock:
            self._core.fill_raw(out, t)
        return int(out[0]) if size is None else out

    def random(self, size=None, dtype=np.float64, out=None, *, threads=1):
        """What ``np.random.Generator(self).random(size, dtype, out)`` returns, in bulk.

        The same values, and the generator left in the same state, but computed by the
        library's vector fill rather than one call a value (several times faster). ``dtype``:
        float64 (a block a value, its top 53 bits times 2**-53) or float32 (a 32-bit word a
        value, its top 24 bits times 2**-24). ``out``: a contiguous array of that dtype (C or
        Fortran order, filled in memory order as numpy fills it; ``size``, if given, must be
        its shape). ``threads`` (0 = every core) only changes the speed."""
        dt = np.dtype(dtype)
        if dt not in (np.dtype(np.float64), np.dtype(np.float32)):
            raise TypeError("Unsupported dtype %r for random" % (dt,))
        t = threads_of(threads)
        if out is None:
            arr = np.empty(1 if size is None else size, dtype=dt)
        else:
            # numpy's checks, in numpy's order (check_output): layout, then dtype, then size.
            if not isinstance(out, np.ndarray):
                raise TypeError("out must be a numpy array")
            f = out.flags
            if not ((f.c_contiguous or f.f_contiguous) and f.writeable and f.aligned and
                    out.dtype.isnative):
                raise ValueError("Supplied output array must be contiguous, writable, aligned, "
                                 "and in machine byte-order.")
            if out.dtype != dt:
                raise TypeError("Supplied output array has the wrong type. Expected %s, got %s"
                                % (dt, out.dtype))
            if size is not None and _shape(size) != out.shape:
                raise ValueError("size must match out.shape when used together")
            # Generator.random fills out in memory order; a Fortran-ordered array's transpose
            # is the same memory in C order.
            arr = out if f.c_contiguous else out.T
        with self.lock:
            self._core.fill_random(arr, t)
        if out is not None:
            return out
        return arr[0].item() if size is None else arr

    def _benchmark(self, cnt, method="uint64"):
        """numpy's benchmark hook: ``cnt`` one-value calls of next_uint64 ("uint64") or
        next_double ("double"), under the lock. The base class's version would call through
        its own, empty, bitgen_t."""
        if method not in ("uint64", "double"):
            raise ValueError("Unknown method")
        n = operator.index(cnt)
        with self.lock:
            self._core.benchmark(n, method == "double")

    def __repr__(self):
        s = self.state
        return "TEA(key=%r, rounds=%d, counter=%d)" % (s["state"]["key"], s["state"]["rounds"],
                                                       s["state"]["counter"])


def _shape(size):
    """size as the shape tuple np.empty(size) would make, with numpy's errors."""
    try:
        dims = (operator.index(size),)
    except TypeError:
        try:
            dims = tuple(operator.index(d) for d in size)
        except TypeError:
            raise TypeError("expected a sequence of integers or a single integer, got %r"
                            % (size,)) from None
    if any(d < 0 for d in dims):
        raise ValueError("negative dimensions are not allowed")
    return dims


def _restore(state, seed_seq, cls=None):
    """Rebuild a TEA (or the subclass cls) from its state and SeedSequence (pickling, jumped)."""
    cls = TEA if cls is None else cls
    bg = cls(seed=seed_seq if seed_seq is not None else 0, rounds=state["state"]["rounds"])
    bg.state = state
    return bg
