from collections.abc import Mapping, Sequence
from typing import SupportsIndex
from dataclasses import dataclass
from os import PathLike
from typing import Any, Literal, TypedDict, overload

import numpy as np
import numpy.typing as npt

__all__ = ["TEA", "Device", "FIXED_KEY", "device_key", "devices", "exponential",
           "generate_key", "identity_d0", "integers", "isa", "isa_variants", "noise",
           "noise_grid", "normal", "opencl_available", "select_isa", "stream_bytes", "uniform",
           "write_image"]

__version__: str
FIXED_KEY: str

_KeyLike = str | int | Sequence[int] | npt.NDArray[np.uint32]
_Kind = Literal["white", "gradient", "fbm", "value", "simplex", "cellular"]
_Backend = Literal["cpu", "opencl"]
_Devices = Literal["all"] | int | Sequence[int]
_SeedLike = None | int | Sequence[int] | np.random.SeedSequence | npt.ArrayLike

class _Inner(TypedDict):
    key: str
    rounds: int
    counter: int

class _TEAState(TypedDict):
    bit_generator: Literal["TEA"]
    state: _Inner
    has_uint32: int
    uinteger: int

class TEA(np.random.BitGenerator):
    def __init__(self, seed: _SeedLike = ..., *, key: _KeyLike | None = ..., rounds: int = ...,
                 counter: int = ...) -> None: ...
    # capsule, ctypes and cffi as numpy.random.BitGenerator declares them.
    @property
    def state(self) -> Mapping[str, Any]: ...  # a dict shaped as _TEAState
    @state.setter
    def state(self, value: Mapping[str, Any]) -> None: ...
    @property
    def key(self) -> str: ...
    @property
    def rounds(self) -> int: ...
    @property
    def counter(self) -> int: ...
    def advance(self, delta: int) -> TEA: ...
    def jumped(self, jumps: int = ...) -> TEA: ...
    def spawn(self, n_children: int) -> list[TEA]: ...
    @overload
    def random_raw(self, size: None = ..., output: Literal[True] = ..., *,
                   threads: int = ...) -> int: ...
    @overload
    def random_raw(self, size: SupportsIndex | Sequence[SupportsIndex],
                   output: Literal[True] = ..., *,
                   threads: int = ...) -> npt.NDArray[np.uint64]: ...
    @overload
    def random_raw(self, size: SupportsIndex | Sequence[SupportsIndex] | None,
                   output: Literal[False], *, threads: int = ...) -> None: ...
    @overload
    def random_raw(self, size: SupportsIndex | Sequence[SupportsIndex] | None = ..., *,
                   output: Literal[False], threads: int = ...) -> None: ...
    @overload
    def random(self, size: None = ..., dtype: npt.DTypeLike = ..., out: None = ..., *,
               threads: int = ...) -> float: ...
    @overload
    def random(self, size: SupportsIndex | Sequence[SupportsIndex], dtype: npt.DTypeLike = ...,
               out: None = ..., *, threads: int = ...) -> npt.NDArray[np.floating[Any]]: ...
    @overload
    def random(self, size: SupportsIndex | Sequence[SupportsIndex] | None = ...,
               dtype: npt.DTypeLike = ..., *, out: npt.NDArray[np.floating[Any]],
               threads: int = ...) -> npt.NDArray[np.floating[Any]]: ...

def stream_bytes(n: int, *, key: _KeyLike = ..., rounds: int = ..., counter: int = ...,
                 offset: int = ..., threads: int = ..., backend: _Backend = ...,
                 devices: _Devices = ...) -> bytes: ...
def generate_key(device: int, seed: int, key: _KeyLike = ...) -> str: ...
def uniform(n: int, low: float = ..., high: float = ..., *, dtype: npt.DTypeLike = ...,
            key: _KeyLike = ..., rounds: int = ..., counter: int = ..., offset: int = ...,
            threads: int = ..., backend: _Backend = ...,
            devices: _Devices = ...) -> npt.NDArray[np.floating[Any]]: ...
def normal(n: int, mean: float = ..., sd: float = ..., *, dtype: npt.DTypeLike = ...,
           key: _KeyLike = ..., rounds: int = ..., counter: int = ..., offset: int = ...,
           threads: int = ..., backend: _Backend = ...,
           devices: _Devices = ...) -> npt.NDArray[np.floating[Any]]: ...
def exponential(n: int, rate: float = ..., *, dtype: npt.DTypeLike = ..., key: _KeyLike = ...,
                rounds: int = ..., counter: int = ..., offset: int = ..., threads: int = ...,
                backend: _Backend = ...,
                devices: _Devices = ...) -> npt.NDArray[np.floating[Any]]: ...
def integers(n: int, low: int, high: int, *, dtype: npt.DTypeLike = ..., key: _KeyLike = ...,
             rounds: int = ..., counter: int = ..., offset: int = ..., threads: int = ...,
             backend: _Backend = ...,
             devices: _Devices = ...) -> npt.NDArray[np.signedinteger[Any]]: ...
def identity_d0(identity: str) -> int: ...
def device_key(identity: str, seed: int) -> str: ...
_Fractal = Literal["none", "fbm", "ridged", "billow", "pingpong"] | None
_Period = int | tuple[int, ...] | None
_Axis = Literal["x", "y", "z"] | None
_CellReturn = Literal["f1", "f2", "f2-f1", "value"]
_Distance = Literal["euclidean", "manhattan", "chebyshev"]
def noise_grid(kind: _Kind, width: int, height: int, *, scale: float | None = ...,
               x0: float = ..., y0: float = ..., z: float | None = ..., w: float | None = ...,
               octaves: int | None = ..., lacunarity: float = ..., gain: float = ...,
               period: _Period = ..., fractal: _Fractal = ..., weighted: float = ...,
               pingpong: float = ..., warp: float = ..., warp_scale: float | None = ...,
               warp_octaves: int | None = ..., derivative: _Axis = ...,
               cell_return: _CellReturn = ..., distance: _Distance = ..., jitter: float = ...,
               key: _KeyLike = ...,
               rounds: int | None = ..., threads: int = ..., backend: _Backend = ...,
               devices: _Devices = ...,
               out: npt.NDArray[np.float32] | None = ...) -> npt.NDArray[np.float32]: ...
@overload
def noise(kind: _Kind, x: float, y: float, z: float | None = ..., w: float | None = ..., *,
          cell: tuple[int, ...] = ..., octaves: int | None = ..., lacunarity: float = ...,
          gain: float = ..., period: _Period = ..., fractal: _Fractal = ...,
          weighted: float = ..., pingpong: float = ..., warp: float = ...,
          warp_scale: float | None = ..., warp_octaves: int | None = ..., derivative: _Axis = ...,
          cell_return: _CellReturn = ..., distance: _Distance = ..., jitter: float = ...,
          key: _KeyLike = ..., rounds: int | None = ...) -> np.float32: ...
@overload
def noise(kind: _Kind, x: npt.ArrayLike, y: npt.ArrayLike, z: npt.ArrayLike | None = ...,
          w: npt.ArrayLike | None = ..., *, cell: tuple[int, ...] = ..., octaves: int | None = ...,
          lacunarity: float = ..., gain: float = ..., period: _Period = ...,
          fractal: _Fractal = ..., weighted: float = ..., pingpong: float = ...,
          warp: float = ..., warp_scale: float | None = ..., warp_octaves: int | None = ...,
          derivative: _Axis = ..., cell_return: _CellReturn = ..., distance: _Distance = ...,
          jitter: float = ..., key: _KeyLike = ...,
          rounds: int | None = ...) -> npt.NDArray[np.float32] | np.float32: ...
def write_image(path: str | PathLike[str], image: npt.ArrayLike, *,
                format: Literal["png", "exr", "pgm", "npy", "raw"] | None = ...,
                bits: int = ...) -> None: ...
def isa() -> str: ...
def isa_variants() -> dict[str, bool]: ...
def select_isa(name: str | None = ...) -> None: ...
def opencl_available() -> bool: ...

@dataclass(frozen=True)
class Device:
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
    uuid: str | None
    pci: str | None
    identity: str
    id_source: str
    d0: int
    key: str

def devices(seed: int = ..., *, index_ids: bool = ...) -> list[Device]: ...
