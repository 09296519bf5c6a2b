"""Streams, keys, noise arrays, image files and OpenCL devices."""

import ctypes
import operator
import os
import threading
from dataclasses import dataclass
from typing import Optional

import numpy as np

from . import _core
from ._keys import hex_of, real, rounds_of, threads_of, uint, words_of

KINDS = {"white": 0, "gradient": 1, "fbm": 2, "value": 3, "simplex": 4, "cellular": 5}
FRACTALS = {None: 0, "none": 0, "fbm": 1, "ridged": 2, "billow": 3, "pingpong": 4}
DERIVATIVES = {None: 0, "x": 1, "y": 2, "z": 3}
CELL_RETURNS = {"f1": 0, "f2": 1, "f2-f1": 2, "value": 3}
DISTANCES = {"euclidean": 0, "manhattan": 1, "chebyshev": 2}
FORMATS = {"png": 1, "exr": 2, "pgm": 3, "npy": 4, "raw": 5}


# ---- streams and keys --------------------------------------------------------------------

def stream_bytes(n, *, key="fixed", rounds=8, counter=0, offset=0, threads=0, backend="cpu",
                 devices="all"):
    """Bytes ``offset .. offset + n`` of the stream (little-endian words), as
    ``teagen raw --bytes N --key KEY --rounds R --counter C`` writes them.

    ``threads``: C core threads, 0 = every core (never changes the bytes). ``backend="opencl"``
    computes them on ``devices`` ("all", an index or a list of indices of ``devices()``), split
    by counter range; the bytes are the same."""
    n = uint("n", n, 64)
    args = (words_of(key), rounds_of(rounds), uint("counter", counter, 64),
            uint("offset", offset, 64), n)
    if backend == "cpu":
        return _core.fill_bytes(*args, threads_of(threads))
    if backend == "opencl":
        ctx, lock, dev = _cl_context(devices)
        with lock:
            return ctx.fill_bytes(dev, *args)
    raise ValueError("backend: expected 'cpu' or 'opencl', got %r" % (backend,))


def generate_key(device, seed, key="fixed"):
    """``tn_generate_key(key, device, seed)``, the paper's device-unique key (16-round TEA of
    the device identifier and the seed), as the 32 hex digits ``teagen key --device D --seed S
    [--ik KEY]`` prints."""
    return hex_of(_core.generate_key(words_of(key), uint("device", device, 32),
                                     uint("seed", seed, 32)))


def identity_d0(identity):
    """The device identifier of an identity text, the library's ``tn_device_id`` (FNV-1a-32
    over its UTF-8 bytes), as OpenCL devices get it."""
    if not isinstance(identity, str):
        raise TypeError("identity: expected a str, got %r" % (identity,))
    if "\0" in identity:
        raise ValueError("identity: must not contain NUL characters")
    return _core.device_id(identity)


def device_key(identity, seed):
    """The stream key ``teagen devices --seed S`` shows for a device of this identity
    ("uuid:...", "pci:...", "name:..."): ``generate_key(identity_d0(identity), seed)``."""
    return generate_key(identity_d0(identity), seed)


# ---- distributions -------------------------------------------------------------------------

_DIST_KINDS = {"uniform": 0, "normal": 1, "exponential": 2, "integer": 3}
_DIST_TYPES = {np.dtype(np.float32): 0, np.dtype(np.float64): 1, np.dtype(np.int32): 2,
               np.dtype(np.int64): 3}


# The names of each distribution's two real parameters, for messages.
_DIST_PARAMS = {"uniform": ("low", "high"), "normal": ("mean", "sd"),
                "exponential": ("rate", "p1"), "integer": ("p0", "p1")}


def _dist(kind, n, dtype, p0, p1, low, high, key, rounds, counter, offset, threads, backend,
          devices):
    n0, n1 = _DIST_PARAMS[kind]
    if not hasattr(_core, "fill_dist"):
        raise NotImplementedError("this build's C library has no distributions (tn_fill_dist)")
    try:
        t = _DIST_TYPES[np.dtype(dtype)]
    except (KeyError, TypeError):
        t = -1
    if (t >= 2) != (kind == "integer") or t < 0:
        raise ValueError("dtype: expected %s for %s, got %r" % (
            "int32 or int64" if kind == "integer" else "float32 or float64", kind, dtype))
    args = (words_of(key), rounds_of(rounds), uint("counter", counter, 64),
            uint("offset", offset, 64), _DIST_KINDS[kind], t, real(n0, p0), real(n1, p1),
            int(low), int(high), uint("n", n, 64))
    if backend == "cpu":
        return _core.fill_dist(threads_of(threads), *args)
    if backend == "opencl":
        ctx, lock, dev = _cl_context(devices)
        with lock:
            return ctx.fill_dist(dev, *args)
    raise ValueError("backend: expected 'cpu' or 'opencl', got %r" % (backend,))


_DIST_DOC = """

    Value i depends only on (key, rounds, counter, offset + i): any offset, thread count,
    vector variant or backend gives the same values, equal to ``teagen sample``. ``threads``:
    0 = every core. NotImplementedError where the C library has no distributions."""


def uniform(n, low=0.0, high=1.0, *, dtype=np.float64, key="fixed", rounds=8, counter=0,
            offset=0, threads=0, backend="cpu", devices="all"):
    return _dist("uniform", n, dtype, low, high, 0, 0, key, rounds, counter, offset, threads,
                 backend, devices)


def normal(n, mean=0.0, sd=1.0, *, dtype=np.float64, key="fixed", rounds=8, counter=0,
           offset=0, threads=0, backend="cpu", devices="all"):
    return _dist("normal", n, dtype, mean, sd, 0, 0, key, rounds, counter, offset, threads,
                 backend, devices)


def exponential(n, rate=1.0, *, dtype=np.float64, key="fixed", rounds=8, counter=0, offset=0,
                threads=0, backend="cpu", devices="all"):
    return _dist("exponential", n, dtype, rate, 0.0, 0, 0, key, rounds, counter, offset,
                 threads, backend, devices)


def integers(n, low, high, *, dtype=np.int64, key="fixed", rounds=8, counter=0, offset=0,
             threads=0, backend="cpu", devices="all"):
    if isinstance(low, bool) or isinstance(high, bool):
        raise TypeError("low, high: expected integers")
    low, high = operator.index(low), operator.index(high)
    for name, v in (("low", low), ("high", high)):
        if not -(1 << 63) <= v < 1 << 63:
            raise ValueError("%s: expected an integer -2**63..2**63-1, got %d" % (name, v))
    return _dist("integer", n, dtype, 0.0, 0.0, low, high, key, rounds, counter, offset,
                 threads, backend, devices)


uniform.__doc__ = ("``n`` values uniform in [low, high) of ``dtype`` (float32 or float64) from "
                   "the stream (``teagen sample uniform``)." + _DIST_DOC)
normal.__doc__ = ("``n`` normal values (Box-Muller) of ``dtype`` (float32 or float64) from the "
                  "stream (``teagen sample normal --mean --sd``)." + _DIST_DOC)
exponential.__doc__ = ("``n`` exponential values of rate ``rate`` (``dtype`` float32 or "
                       "float64; ``teagen sample exponential --lambda``)." + _DIST_DOC)
integers.__doc__ = ("``n`` integers low <= v < high of ``dtype`` (int32 or int64) from the "
                    "stream (``teagen sample integer``), without rejection." + _DIST_DOC)


# ---- noise -------------------------------------------------------------------------------

def _kind(kind):
    try:
        return KINDS[kind]
    except (KeyError, TypeError):
        raise ValueError("kind: expected one of %s, got %r" % (", ".join(KINDS), kind)) from None


def _choice(name, table, v):
    try:
        return table[v]
    except (KeyError, TypeError):
        raise ValueError("%s: expected one of %s, got %r" %
                         (name, ", ".join(str(k) for k in table if k is not None), v)) from None


def _periods(period):
    """None (no tiling), one period for every axis, or one per axis (x, y[, z[, w]]; 0: that
    axis does not tile)."""
    if period is None:
        return 0, (0, 0, 0, 0)
    if isinstance(period, (tuple, list)):
        if not 1 <= len(period) <= 4:
            raise ValueError("period: one to four periods, got %r" % (period,))
        per = [uint("period", v, 32) for v in period] + [0] * (4 - len(period))
        return 0, tuple(per)  # 0: that axis does not tile
    return uint("period", period, 32), (0, 0, 0, 0)


def _check_dims(period, derivative, dims):
    """What teagen checks against the noise's dimensions, with its messages: a per-axis period
    tuple tiles no axis the noise does not have (they were ignored; 0 there, no tiling, is
    fine), and d/dz needs 3D noise (the library only says "invalid argument")."""
    if isinstance(period, (tuple, list)) and any(v != 0 for v in period[dims:]):
        raise ValueError("period: %d periods for %dD noise" % (len(period), dims))
    if derivative == "z" and dims != 3:
        raise ValueError("derivative: 'z' needs 3D noise (give z)")


def _params(kind, key, rounds, octaves, lacunarity, gain, period, fractal=None, weighted=0.0,
            pingpong=2.0, warp=0.0, warp_scale=None, warp_octaves=None, derivative=None,
            cell_return="f1", distance="euclidean", jitter=1.0):
    # teagen's rules, after each value's own check: octaves given for a kind other than fbm
    # asks for fBm, and is refused with fractal "none"; the warp's scale and octaves mean
    # nothing without a warp.
    oct_ = 6 if octaves is None else _count("octaves", octaves)
    if octaves is not None and fractal is None and kind != KINDS["fbm"]:
        fractal = "fbm"
    elif octaves is not None and fractal == "none":
        raise ValueError("octaves: needs a fractal; fractal='none' is one octave")
    amp = _real("warp", warp)
    freq = 1.0 if warp_scale is None else _real("warp_scale", warp_scale, 0.0)
    woct = 1 if warp_octaves is None else _count("warp_octaves", warp_octaves)
    if (warp_scale is not None or warp_octaves is not None) and amp == 0.0:
        raise ValueError("warp_scale and warp_octaves need warp")
    if rounds is None:  # teagen's defaults: white noise is used as values and wants more
        rounds = _core.ROUNDS_WHITE_DEFAULT if kind == KINDS["white"] else \
            _core.ROUNDS_NOISE_DEFAULT
    per, pers = _periods(period)
    lac = _real("lacunarity", lacunarity, 0.0)
    # Tiling needs octaves (and warp octaves) whose periods are whole cells; teagen's messages.
    if (per or any(pers)) and (lac != int(lac) or lac > 65536):
        raise ValueError("period: needs an integer lacunarity (at most 65536), got %r"
                         % (lacunarity,))
    if (per or any(pers)) and amp != 0 and (freq != int(freq) or freq > 65536):
        raise ValueError("period: with warp needs an integer warp_scale (at most 65536), got %r"
                         % (warp_scale,))
    return (words_of(key), rounds_of(rounds), oct_,
            lac, _real("gain", gain, 0.0), per, pers,
            _choice("fractal", FRACTALS, fractal), _real("weighted", weighted, 0.0, 1.0, True),
            _real("pingpong", pingpong, 0.0, 1e6), amp,
            freq, woct,
            _choice("derivative", DERIVATIVES, derivative),
            _choice("cell_return", CELL_RETURNS, cell_return),
            _choice("distance", DISTANCES, distance), _real("jitter", jitter, 0.0, 1.0, True))


# The library's own limits (tn_noise_params_check), checked here first so that the message
# names the argument; the library checks again.
def _count(name, value):
    v = uint(name, value, 32)
    if not 1 <= v <= 32:
        raise ValueError("%s: expected 1..32, got %d" % (name, v))
    return v


def _real(name, value, lo=None, hi=None, closed=False):
    """value as a finite float, above lo (at least lo if closed) and at most hi, all as the
    float32 the library is given (1e39 is inf there, 1e-50 is 0), as teagen checks them."""
    v = ctypes.c_float(real(name, value)).value
    ok = v == v and abs(v) != float("inf")
    if ok and lo is not None:
        ok = v >= lo if closed else v > lo
    if ok and hi is not None:
        ok = v <= hi
    if not ok:
        want = "a finite number"
        if lo is not None and hi is not None:
            want += " in %s%g, %g]" % ("[" if closed else "(", lo, hi)
        elif lo is not None:
            want += " above %g" % lo
        raise ValueError("%s: expected %s, got %r" % (name, want, value))
    return v


_NOISE_OPTS_DOC = """
    Options as ``teagen noise``: ``fractal`` None (fbm for kind "fbm", or when ``octaves`` is
    given), "none", "fbm", "ridged", "billow" or "pingpong" over any kind, with ``octaves``
    (1..32, 6 when not given), ``lacunarity``, ``gain``, ``weighted`` (weighted strength,
    0..1) and ``pingpong`` (its strength); ``warp`` (domain warp amplitude in lattice units,
    0 = off) with ``warp_scale`` (1) and ``warp_octaves`` (1), which need a warp;
    ``period`` None, one period for every axis, or a tuple per axis (8, 4) (the lacunarity
    must then be an integer); ``derivative`` None or "x", "y", "z" (gradient noise and its fBm:
    the analytic derivative instead of the value); for cellular noise ``cell_return`` "f1",
    "f2", "f2-f1" or "value", ``distance`` "euclidean", "manhattan" or "chebyshev" and
    ``jitter`` (0..1, the feature points' spread in their cells); ``key``, ``rounds``."""


def noise_grid(kind, width, height, *, scale=None, x0=0.0, y0=0.0, z=None, w=None, octaves=None,
               lacunarity=2.0, gain=0.5, period=None, fractal=None, weighted=0.0,
               pingpong=2.0, warp=0.0, warp_scale=None, warp_octaves=None, derivative=None,
               cell_return="f1", distance="euclidean", jitter=1.0,
               key="fixed", rounds=None, threads=0, backend="cpu", devices="all", out=None):
    """A float32 image of shape (height, width): pixel (j, i) is noise of ``kind`` ("white",
    "value", "gradient", "fbm"; "simplex" and "cellular" where the library has them) at
    ``(x0 + i*scale, y0 + j*scale)`` lattice units, at ``z`` for 3D noise and ``(z, w)`` for 4D
    (``w`` alone: z = 0). The origin is taken in double precision: its integer parts shift the
    lattice (``tn_grid_origin``), so x0 = 4e6 stays smooth; sample coordinates are the
    remainders plus i * scale, each step rounded to float as the library does (simplex noise,
    whose skewed lattice takes no cell offsets, keeps the origin in float, as teagen does). Equal to
    ``teagen noise KIND --size WxH --scale ... -o x.npy`` and to ``noise()`` at those points
    with ``cell`` the integer parts.

    Defaults are teagen's: scale 1 for white noise, 1/32 otherwise; 6 octaves, lacunarity 2,
    gain 0.5; no tiling; the fixed key; 4 rounds, 6 for white noise (its values need 5 for a
    flat spectrum). ``threads`` 0 = every core. ``out``: an existing C-contiguous float32 array
    of that shape to fill. ``backend="opencl"`` computes it on ``devices`` with the same bits.
    The GIL is released while filling."""
    k = _kind(kind)
    if scale is None:
        scale = 1.0 if k == KINDS["white"] else 1.0 / 32.0
    scale = _real("scale", scale, lo=0.0)  # teagen's --scale: a positive number
    dims = 4 if w is not None else 3 if z is not None else 2
    _check_dims(period, derivative, dims)
    args = (k, _params(k, key, rounds, octaves, lacunarity, gain, period, fractal, weighted,
                       pingpong, warp, warp_scale, warp_octaves, derivative, cell_return,
                       distance, jitter),
            uint("width", width, 32), uint("height", height, 32), real("x0", x0),
            real("y0", y0), scale, scale, dims, 0.0 if z is None else real("z", z),
            0.0 if w is None else real("w", w), threads_of(threads), out)
    if backend == "cpu":
        return _core.noise_fill(*args)
    if backend == "opencl":
        ctx, lock, dev = _cl_context(devices)
        with lock:
            return ctx.noise_fill(dev, *args)
    raise ValueError("backend: expected 'cpu' or 'opencl', got %r" % (backend,))


def noise(kind, x, y, z=None, w=None, *, cell=(0, 0, 0, 0), octaves=None, lacunarity=2.0,
          gain=0.5, period=None, fractal=None, weighted=0.0, pingpong=2.0, warp=0.0,
          warp_scale=None, warp_octaves=None, derivative=None, cell_return="f1",
          distance="euclidean", jitter=1.0, key="fixed", rounds=None):
    """Noise of ``kind`` at coordinates ``x``, ``y`` (and ``z`` for 3D, ``z``, ``w`` for 4D),
    broadcast together, cast to float32 as C would (same-kind casting: ints and floats, not
    complex): the C point function ``tn_noise_point`` at every element, on the lattice shifted
    by ``cell`` (up to four integer cell offsets, x first). Rounds as for ``noise_grid``: 4, or
    6 for white noise. Returns a float32 array of the broadcast shape (a numpy float32 for
    scalars). A NaN or infinite coordinate samples cell 0's lattice point, as the C core does
    on every backend (no NaN comes out). The GIL is released while computing."""
    k = _kind(kind)
    if w is not None and z is None:
        z = 0.0
    try:
        cells = tuple(operator.index(c) for c in cell)
    except TypeError:
        raise TypeError("cell: expected up to four integer cell offsets, got %r" % (cell,)) \
            from None
    if len(cells) > 4:
        raise ValueError("cell: up to four offsets, got %r" % (cell,))
    cells += (0,) * (4 - len(cells))
    coords = [_coords(name, v) for name, v in (("x", x), ("y", y), ("z", z), ("w", w))]
    _check_dims(period, derivative, 4 if w is not None else 3 if z is not None else 2)
    r = _core.noise_points(k, _params(k, key, rounds, octaves, lacunarity, gain, period, fractal,
                                      weighted, pingpong, warp, warp_scale, warp_octaves,
                                      derivative, cell_return, distance, jitter),
                       *coords, cells)
    return r[()] if r.ndim == 0 else r


def _coords(name, v):
    """A coordinate argument as an array of real numbers (None stays None for z and w): bool,
    int or float, which the C side casts to float32; anything else is a TypeError naming it."""
    if v is None and name in ("z", "w"):
        return None
    a = np.asarray(v)
    if a.dtype.kind not in "biuf":
        raise TypeError("%s: expected real coordinates (bool, int or float), got %s"
                        % (name, "None" if v is None else "dtype %s" % a.dtype))
    return a


noise_grid.__doc__ = (noise_grid.__doc__ or "") + _NOISE_OPTS_DOC
noise.__doc__ = (noise.__doc__ or "") + _NOISE_OPTS_DOC


# ---- files -------------------------------------------------------------------------------

def write_image(path, image, *, format=None, bits=8):
    """Write a float image (height, width) or (height, width, 3) with ``tn_write_image``: PNG
    (8/16-bit, values in [0, 1]), PGM, EXR (float), NPY (float32) or RAW (float32 LE), by
    ``format`` or the path's extension. The file appears whole or not at all; failures raise
    OSError (ValueError for bad arguments)."""
    fmt = 0
    if format is not None:
        try:
            fmt = FORMATS[format]
        except (KeyError, TypeError):
            raise ValueError("format: expected one of %s, got %r" % (", ".join(FORMATS), format)) \
                from None
    img = np.ascontiguousarray(image, dtype=np.float32)
    _core.write_image(os.fspath(path), img, fmt, uint("bits", bits, 32))


# ---- vector variants ---------------------------------------------------------------------

def isa():
    """The vector variant in use ("avx2", "avx512", "baseline", "neon" or "scalar")."""
    return _core.isa()


def isa_variants():
    """{name: runs on this CPU} for every variant built in ("scalar" always)."""
    return {name: bool(ok) for name, ok in _core.isa_variants()}


def select_isa(name=None):
    """Use variant ``name`` from now on (None: the best one again); every variant gives the same
    bits. Not thread-safe: call it while no other thread is inside teanoise."""
    if isinstance(name, str):
        variants = isa_variants()
        if name not in variants:
            raise ValueError("select_isa: unknown variant %r (this build has %s)"
                             % (name, ", ".join(variants)))
        if not variants[name]:
            raise NotImplementedError("select_isa: %r does not run on this CPU" % (name,))
    _core.isa_select(name)


# ---- OpenCL ------------------------------------------------------------------------------

@dataclass(frozen=True)
class Device:
    """An OpenCL device as ``teagen devices`` lists it."""
    index: int
    platform_index: int
    platform: str
    name: str
    vendor: str
    version: str
    driver: str
    vendor_id: int
    type: str
    compute_units: int
    global_mem: int
    max_alloc: int
    host_unified: bool
    uuid: Optional[str]
    pci: Optional[str]
    identity: str
    id_source: str
    d0: int
    key: str


def opencl_available():
    """Whether this build has the OpenCL backend."""
    return bool(_core.cl_available())


def devices(seed=0, *, index_ids=False):
    """Every OpenCL device (an empty list when there is no platform), each with its identity,
    its device identifier d0 and its stream key for ``seed``, as ``teagen devices --seed S``
    prints them. NotImplementedError when built without OpenCL."""
    s = uint("seed", seed, 32)
    out = []
    for d in _core.cl_devices(bool(index_ids)):
        out.append(Device(key=generate_key(d["d0"], s), **d))
    return out


_cl_lock = threading.Lock()
_cl_contexts: dict = {}


def _cl_context(devices):
    """A cached open context for ``devices``, its lock (a context serves one call at a time) and
    the device argument of its calls (-1: all of them, split)."""
    if isinstance(devices, bool):  # operator.index(True) would be device 1
        raise TypeError("devices: expected 'all', an index or a list of indices, got a bool")
    if isinstance(devices, str):
        if devices != "all":
            raise ValueError("devices: expected 'all', an index or a list of indices")
        key, dev = None, -1
    else:
        try:
            key, dev = (uint("devices", operator.index(devices), 32),), 0
        except TypeError:
            key = tuple(uint("devices", d, 32) for d in devices)
            if not key:
                raise ValueError("devices: an empty list") from None
            dev = -1
    with _cl_lock:
        entry = _cl_contexts.get(key)
        if entry is None:
            entry = (_core.ClContext(key), threading.Lock())
            _cl_contexts[key] = entry
    return entry[0], entry[1], dev

