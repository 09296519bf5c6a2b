"""Speed of the Python package against numpy's bit generators and the C core, one thread.

    python bench.py [--reps N] [--quick] [--cpu K] [--only raw,random,noise] [--lib PATH]

The process pins itself to one CPU (--cpu, default the last one it may run on) and times every
contender by its thread's CPU time (time.thread_time: time the scheduler gives to others is not
counted). Contenders run interleaved: one round runs each once, in an order shuffled afresh each
round (a fixed seed, so runs are alike), so that a change of the machine's state hits all of
them alike. For each contender it prints the best and the median rate; for each against the
base, the ratio of the best times and the median and range of the ratios within one round,
which are the figures to quote: they come from one run. The load average is printed before and
after each part.
  raw     TEA(rounds=8).random_raw(2**23) against PCG64 and Philox random_raw (GB/s)
  random  Generator(TEA()).random(n) against Generator(PCG64()) and Generator(Philox()), for
          n = 2**23 and 2**16, into a preallocated out= and into a new array (M doubles/s);
          "TEA fill alone" is the vector fill of the same number of blocks into a preallocated
          array (TEA's share of the work, without numpy's per-value call); "TEA().random
          (bulk)" is TEA.random, the same doubles without numpy's per-value call
  noise   noise_grid(threads=1) against the C core's tn_noise_fill on the same image, called
          through ctypes in the make-built lib/libteanoise.so (M samples/s)
Goals (issue 16): raw >= PCG64 and >= 2x Philox; random >= 0.8x PCG64; noise within 10%.
"""

import argparse
import ctypes
import os
import random
import sys
import time
from pathlib import Path

import numpy as np

import teanoise


# The rounds' orders: one fixed sequence, so that two runs of the script run alike.
ORDER = random.Random(16)


def interleaved(fns, reps, order=ORDER):
    """Per contender the list of its times; within each round the contenders run once each, in
    a shuffled order."""
    times = {name: [] for name in fns}
    names = list(fns)
    for _ in range(reps):
        order.shuffle(names)
        for name in names:
            fn = fns[name]
            t = time.thread_time()
            fn()
            times[name].append(time.thread_time() - t)
    return times


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def report(title, times, work, unit, base, goal=None):
    """Best and median rate per contender; against base the ratio of the best times and the
    median and range of the per-round ratios (> 1: faster than base)."""
    print(title)
    best_base = min(times[base])
    for name, ts in times.items():
        rate = "%9.2f %s (median %8.2f)" % (work / min(ts), unit, work / median(ts))
        if name == base:
            print("  %-32s %s" % (name, rate))
            continue
        r = sorted(b / t for b, t in zip(times[base], ts))
        print("  %-32s %s   %.2fx (per round: median %.2f, %.2f..%.2f)" %
              (name, rate, best_base / min(ts), median(r), r[0], r[-1]))
    if goal:
        print("  goal: " + goal)


def load():
    return "load average %.2f %.2f %.2f" % os.getloadavg()


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


class NoiseParams(ctypes.Structure):
    # tn_noise_params of teanoise.h (0.2).
    _fields_ = [("key", ctypes.c_uint32 * 4), ("rounds", ctypes.c_uint), ("octaves", ctypes.c_uint),
                ("lacunarity", ctypes.c_float), ("gain", ctypes.c_float),
                ("period", ctypes.c_uint32), ("periods", ctypes.c_uint32 * 4),
                ("fractal", ctypes.c_int), ("weighted", ctypes.c_float),
                ("pingpong", ctypes.c_float), ("warp_amp", ctypes.c_float),
                ("warp_freq", ctypes.c_float), ("warp_octaves", ctypes.c_uint),
                ("derivative", ctypes.c_uint), ("cell_return", ctypes.c_int),
                ("distance", ctypes.c_int), ("jitter", ctypes.c_float)]


class Grid(ctypes.Structure):
    # tn_grid of teanoise.h (0.2).
    _fields_ = [("width", ctypes.c_uint32), ("height", ctypes.c_uint32), ("x0", ctypes.c_float),
                ("y0", ctypes.c_float), ("dx", ctypes.c_float), ("dy", ctypes.c_float),
                ("dims", ctypes.c_int), ("z", ctypes.c_float), ("w", ctypes.c_float),
                ("cell", ctypes.c_int64 * 4)]


def c_core(path):
    lib = ctypes.CDLL(str(path))
    lib.tn_noise_params_default.argtypes = [ctypes.POINTER(NoiseParams)]
    lib.tn_noise_fill.argtypes = [ctypes.POINTER(NoiseParams), ctypes.c_int,
                                  ctypes.POINTER(Grid), ctypes.c_void_p, ctypes.c_uint]
    lib.tn_noise_fill.restype = ctypes.c_int
    lib.tn_isa_name.restype = ctypes.c_char_p
    return lib


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=15, help="rounds (x64 for the 2**16 rows)")
    ap.add_argument("--quick", action="store_true", help="3 rounds, smaller images")
    ap.add_argument("--cpu", type=int, help="the CPU to run on (default: the last allowed)")
    ap.add_argument("--only", default="raw,random,noise", help="parts to run, comma-separated")
    ap.add_argument("--lib", default=str(Path(__file__).resolve().parents[1] / "lib" /
                                         "libteanoise.so"),
                    help="the C library for the noise row (default: lib/libteanoise.so)")
    a = ap.parse_args()
    reps = 3 if a.quick else a.reps
    parts = set(a.only.split(","))
    where = "not pinned (no sched_setaffinity here)"
    if hasattr(os, "sched_setaffinity"):
        cpu = a.cpu if a.cpu is not None else max(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        where = "on CPU %d" % cpu
    print("teanoise %s, vector variant %s, numpy %s, Python %s; %s; one thread %s, %d rounds" %
          (teanoise.__version__, teanoise.isa(), np.__version__, sys.version.split()[0],
           cpu_model(), where, reps))

    if "raw" in parts:
        n = 1 << 23
        tea, pcg, philox = teanoise.TEA(1, rounds=8), np.random.PCG64(1), np.random.Philox(1)
        out = {}
        print("\n" + load())
        t = interleaved({"TEA(rounds=8).random_raw": lambda: out.__setitem__(0, tea.random_raw(n)),
                         "PCG64.random_raw": lambda: out.__setitem__(1, pcg.random_raw(n)),
                         "Philox.random_raw": lambda: out.__setitem__(2, philox.random_raw(n))},
                        reps)
        report("random_raw(2**23), GB/s", t, 8 * n / 1e9, "GB/s", "PCG64.random_raw",
               ">= 1x PCG64 and >= 2x Philox")
        r = sorted(p / q for p, q in zip(t["Philox.random_raw"], t["TEA(rounds=8).random_raw"]))
        print("  TEA vs Philox: %.2fx (per round: median %.2f, %.2f..%.2f)" % (
            min(t["Philox.random_raw"]) / min(t["TEA(rounds=8).random_raw"]), median(r), r[0],
            r[-1]))

    if "random" in parts:
        for n, rounds in ((1 << 23, reps), (1 << 16, 64 * reps)):
            for fresh in (False, True):
                gt, gp, gx = (np.random.Generator(teanoise.TEA(1)),
                              np.random.Generator(np.random.PCG64(1)),
                              np.random.Generator(np.random.Philox(1)))
                buf = np.empty(n)
                tb = teanoise.TEA(3)
                if fresh:
                    fns = {"Generator(TEA()).random": lambda: gt.random(n),
                           "Generator(PCG64()).random": lambda: gp.random(n),
                           "Generator(Philox()).random": lambda: gx.random(n),
                           "TEA().random (bulk)": lambda: tb.random(n)}
                else:
                    fns = {"Generator(TEA()).random": lambda: gt.random(n, out=buf),
                           "Generator(PCG64()).random": lambda: gp.random(n, out=buf),
                           "Generator(Philox()).random": lambda: gx.random(n, out=buf),
                           "TEA().random (bulk)": lambda: tb.random(n, out=buf)}
                    raw, tf = np.empty(n, dtype=np.uint64), teanoise.TEA(2)
                    # The bench's own look behind the API: the fill of n blocks alone.
                    fns["TEA fill alone"] = lambda: tf._core.fill_raw(raw, 1)
                print("\n" + load())
                t = interleaved(fns, rounds)
                report("Generator.random(2**%d%s, M doubles/s" % (
                    n.bit_length() - 1, ") into a new array" if fresh else ", out=buf)"), t,
                    n / 1e6, "M/s", "Generator(PCG64()).random", ">= 0.8x PCG64")
        print(load())

    if "noise" not in parts:
        return
    lib_path = Path(a.lib)
    print()
    if not lib_path.is_file():
        print("noise: %s not built (make), skipped" % lib_path)
        return
    lib = c_core(lib_path)
    side = 512 if a.quick else 1024
    img = np.empty((side, side), dtype=np.float32)
    for title, kind, octaves, z in (("2D gradient, 1 octave", "gradient", 1, None),
                                    ("2D fBm, 6 octaves", "fbm", 6, None),
                                    ("3D gradient, 1 octave", "gradient", 1, 2.5)):
        p = NoiseParams()
        lib.tn_noise_params_default(ctypes.byref(p))
        p.octaves = octaves
        g = Grid(side, side, 0.0, 0.0, 1 / 37, 1 / 37, 2 if z is None else 3, z or 0.0, 0.0)
        k = teanoise._api.KINDS[kind]
        ref = np.empty_like(img)

        def c_fill():
            st = lib.tn_noise_fill(ctypes.byref(p), k, ctypes.byref(g), ref.ctypes.data, 1)
            assert st == 0

        def py_fill():
            teanoise.noise_grid(kind, side, side, scale=1 / 37, z=z, octaves=octaves, threads=1,
                                out=img)

        def py_new():
            teanoise.noise_grid(kind, side, side, scale=1 / 37, z=z, octaves=octaves, threads=1)

        t = interleaved({"C core tn_noise_fill": c_fill, "noise_grid(out=img)": py_fill,
                         "noise_grid (new array)": py_new}, reps)
        assert np.array_equal(img, ref)
        report("noise %dx%d %s, M samples/s (C core: %s, %s)" % (
            side, side, title, lib_path.name, lib.tn_isa_name().decode()), t, side * side / 1e6,
            "M/s", "C core tn_noise_fill", "within 10% of the C core (ratio >= 0.90)")


if __name__ == "__main__":
    main()
