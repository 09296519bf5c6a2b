"""teanoise: counter-mode TEA random streams and procedural noise, from the C library.

- ``TEA``: a ``numpy.random.BitGenerator``; ``numpy.random.Generator(TEA(seed))`` gives every
  numpy distribution, ``TEA(...).random_raw(n)`` the raw 64-bit blocks in bulk.
- ``stream_bytes``: the stream as bytes (``teagen raw``); ``generate_key`` / ``device_key``:
  derived keys (``teagen key``, ``teagen devices``).
- ``noise_grid``: noise images (``teagen noise``); ``noise``: the point functions over arrays.
- ``normal``, ``uniform``, ``exponential``, ``integers``: the library's own bit-exact variates
  (``teagen sample``), where the C library has them.
- ``devices`` and ``backend="opencl"`` where the library was built with OpenCL.

Errors are ValueError for bad arguments, OSError for files, NotImplementedError for parts not
built in, with the library's messages (``tn_strerror``) and its status as ``exc.status``.
"""

from . import _core
from ._api import (Device, device_key, devices, exponential, generate_key, identity_d0, integers,
                   isa, isa_variants, noise, noise_grid, normal, opencl_available, select_isa,
                   stream_bytes, uniform, write_image)
from ._bitgen import TEA
from ._keys import FIXED as _FIXED_WORDS
from ._keys import hex_of as _hex_of

__version__ = _core.version
#: The fixed key of Zafar et al. 2010 as 32 hex digits (teagen's default key).
FIXED_KEY = _hex_of(_FIXED_WORDS)

__all__ = ["TEA", "Device", "FIXED_KEY", "device_key", "devices", "exponential",
           "generate_key", "identity_d0", "integers", "isa", "isa_variants", "noise",
           "noise_grid", "normal", "opencl_available", "select_isa", "stream_bytes", "uniform",
           "write_image"]
