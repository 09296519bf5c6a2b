"""Streams, keys, noise arrays, image files and OpenCL devices."""

import operator
import os
import threading
from dataclasses import dataclass
from typing import Optional

import numpy as np

from . import _core
from ._keys import hex_of, rounds_of, threads_of, uint, words_of

KINDS = {"white": 0, "gradient": 1, "fbm": 2}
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


def _dist(kind, n, dtype, p0, p1, low, high, key, rounds, counter, offset, threads, backend,
          devices):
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
            uint("offset", offset, 64), _DIST_KINDS[kind], t, float(p0), float(p1), int(low),
            int(high), uint("n", n, 64))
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
    return _dist("integer", n, dtype, 0.0, 0.0, operator.index(low), operator.index(high), key,
                 rounds, counter, offset, threads, backend, devices)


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
        raise ValueError("kind: expected 'white', 'gradient' or 'fbm', got %r" % (kind,)) from None


def _params(kind, key, rounds, octaves, lacunarity, gain, period):
    if rounds is None:  # teagen's defaults: white noise is used as values and wants more
        rounds = _core.ROUNDS_WHITE_DEFAULT if kind == KINDS["white"] else \
            _core.ROUNDS_NOISE_DEFAULT
    return (words_of(key), rounds_of(rounds), uint("octaves", octaves, 32), float(lacunarity),
            float(gain), uint("period", 0 if period is None else period, 32))


def noise_grid(kind, width, height, *, scale=None, x0=0.0, y0=0.0, z=None, octaves=6,
               lacunarity=2.0, gain=0.5, period=None, key="fixed", rounds=None, threads=0,
               backend="cpu", devices="all", out=None):
    """A float32 image of shape (height, width): pixel (j, i) is noise of ``kind`` ("white",
    "gradient", "fbm") at ``(x0 + i*scale, y0 + j*scale)`` lattice units, and at ``z`` for 3D
    noise when z is given, each step rounded to float as the library does. Equal to
    ``teagen noise KIND --size WxH --scale ... -o x.npy`` and to ``noise()`` at those points.

    Defaults are teagen's: scale 1 for white noise, 1/32 otherwise; 6 octaves, lacunarity 2,
    gain 0.5 (fBm); no tiling (``period`` in lattice cells tiles seamlessly); the fixed key;
    4 rounds, 6 for white noise (its values need 5 for a flat spectrum). ``threads`` 0 = every
    core. ``out``: an existing C-contiguous float32 array of that shape to fill. ``backend="opencl"`` computes it on ``devices`` with the same bits.
    The GIL is released while filling."""
    k = _kind(kind)
    if scale is None:
        scale = 1.0 if k == KINDS["white"] else 1.0 / 32.0
    dims, zv = (2, 0.0) if z is None else (3, float(z))
    args = (k, _params(k, key, rounds, octaves, lacunarity, gain, period), uint("width", width, 32),
            uint("height", height, 32), float(x0), float(y0), float(scale), float(scale), dims,
            zv, threads_of(threads), out)
    if backend == "cpu":
        return _core.noise_fill(*args)
    if backend == "opencl":
        ctx, lock, dev = _cl_context(devices)
        with lock:
            return ctx.noise_fill(dev, *args)
    raise ValueError("backend: expected 'cpu' or 'opencl', got %r" % (backend,))


def noise(kind, x, y, z=None, *, octaves=6, lacunarity=2.0, gain=0.5, period=None, key="fixed",
          rounds=None):
    """Noise of ``kind`` at coordinates ``x``, ``y`` (and ``z`` for 3D), broadcast together,
    cast to float32 as C would (same-kind casting: ints and floats, not complex): the C point
    functions ``tn_white2/3``, ``tn_gradient2/3``, ``tn_fbm2/3`` at every element (rounds as
    for ``noise_grid``: 4, or 6 for white noise). Returns a
    float32 array of the broadcast shape (a numpy float32 for scalars). The GIL is released
    while computing."""
    k = _kind(kind)
    r = _core.noise_points(k, _params(k, key, rounds, octaves, lacunarity, gain, period), x, y, z)
    return r[()] if r.ndim == 0 else r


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

