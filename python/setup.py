"""Build teanoise._core: the repository's C core compiled into the extension.

The source lists come from the project's own make files (lib/lib.mk, cl/cl.mk) and the vector
variants' flags from its Makefile, so a file added there is built here too. Each kernel source
(KERN_SRCS) is compiled once per vector variant with that variant's flags, as the Makefile does;
every C file gets -ffp-contract=off -fno-fast-math, which the bit-exactness rests on.

Environment:
  TEANOISE_WITH_OPENCL=0|1   leave OpenCL out / insist on it (default: in when CL/cl.h and
                             libOpenCL link)
  TEANOISE_VECTORS=0         only the scalar reference code
  TEANOISE_BUILD_JOBS=N      parallel compilations (default: the number of CPUs, at most 8)
"""

import hashlib
import os
import platform
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.sdist import sdist

HERE = Path(__file__).resolve().parent
# An sdist carries the C sources under _csrc/; a checkout has them one level up.
ROOT = HERE / "_csrc" if (HERE / "_csrc" / "include" / "teanoise.h").is_file() else HERE.parent
# What an sdist needs of the repository: the core (lib/ without the renderer and the CMake
# package), the OpenCL backend, the headers, the make files the lists come from, and the frozen
# vectors the tests read.
SDIST_PARTS = ["Makefile", "include", "lib", "cl", "tests/kat"]
SDIST_SKIP = ["fog", "cmake", "*.o", "*.d", "*.a", "*.so", "*.so.*", "*.pc", "__pycache__"]

# Warning flags and C standard of the project (the Makefile's WARNFLAGS); the optimisation and
# the floating-point rules its BASEFLAGS insists on.
CFLAGS = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-O3", "-g0", "-ffp-contract=off",
          "-fno-fast-math", "-pthread", "-fvisibility=hidden"]


# ---- reading the make files --------------------------------------------------------------

def read_make(path, defs):
    """Assignments of a make file, evaluated as make would for the few constructs the project's
    .mk files use: VAR := / = / += / ?= with backslash continuation, $(VAR) references and
    ifeq/ifneq/else/endif. `defs` act like command-line variables (never overridden). Rules,
    recipes, includes and functions are ignored; a variable defined through a function such as
    $(shell ...) expands to "" unless `defs` gives it."""
    env = dict(defs)
    text = Path(path).read_text().replace("\\\n", " ")
    stack = []  # one bool per open conditional: this branch is live

    def expand(s):
        def ref(m):
            return expand(env.get(m.group(1), ""))
        return re.sub(r"\$\(([A-Za-z0-9_]+)\)", ref, s)

    def live():
        return all(stack)

    for line in text.splitlines():
        if line.startswith("\t"):
            continue  # a recipe
        line = re.split(r"(?<!\\)#", line, maxsplit=1)[0].strip()
        if not line:
            continue
        arg = r"([^,()]*|\$\([A-Za-z0-9_]+\))"
        m = re.match(r"(ifeq|ifneq)\s*\(%s,%s\)$" % (arg, arg), line)
        if line.startswith(("ifeq", "ifneq")) and not m:
            raise RuntimeError("%s: conditional not understood: %s" % (path, line))
        if m:
            same = expand(m.group(2)).strip() == expand(m.group(3)).strip()
            stack.append(same if m.group(1) == "ifeq" else not same)
            continue
        if line.startswith(("ifdef", "ifndef")):
            name = line.split()[1]
            has = bool(env.get(name))
            stack.append(has if line.startswith("ifdef") else not has)
            continue
        if line == "else":
            stack[-1] = not stack[-1]
            continue
        if line == "endif":
            stack.pop()
            continue
        if not live():
            continue
        m = re.match(r"([A-Za-z0-9_]+)\s*(:=|\?=|\+=|=)\s*(.*)$", line)
        if not m:
            continue
        name, op, value = m.groups()
        if name in defs:
            continue
        if "$(shell" in value or "$(call" in value or "$(if" in value:
            value = ""
        if op == "+=":
            env[name] = (env.get(name, "") + " " + expand(value)).strip()
        elif op == "?=":
            env.setdefault(name, expand(value))
        else:
            env[name] = expand(value)
    return env


# ---- probing the system ------------------------------------------------------------------

def pkg_config(*args):
    try:
        out = subprocess.run(["pkg-config", *args], check=True, capture_output=True, text=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return shlex.split(out.stdout)


def compiles(compiler, code, cflags=(), libs=()):
    """Whether code compiles and links with this compiler."""
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "probe.c"
        src.write_text(code)
        try:
            objs = compiler.compile([str(src)], output_dir=tmp, extra_postargs=list(cflags))
            compiler.link_executable(objs, str(Path(tmp) / "probe"), extra_postargs=list(libs))
        except Exception:  # CompileError, LinkError: either way, not usable
            return False
    return True


def env_flag(name):
    v = os.environ.get(name)
    return None if v is None or v == "" else v not in ("0", "no", "off", "false")


# ---- the build ---------------------------------------------------------------------------

class BuildCore(build_ext):
    """build_ext that first compiles the C core (each kernel once per vector variant) and links
    those objects into teanoise._core."""

    def build_extension(self, ext):
        if ext.name != "teanoise._core":
            return super().build_extension(ext)
        cc = self.compiler
        arch = platform.machine().lower()
        arch = {"amd64": "x86_64", "arm64": "aarch64"}.get(arch, arch)
        # The kernels use GCC's vector extensions: as in the Makefile, any compiler that does
        # not call itself clang counts as GCC.
        try:
            banner = subprocess.run([cc.compiler_so[0], "--version"], capture_output=True,
                                    text=True, check=False).stdout
        except OSError:
            banner = ""
        gcc = "clang" not in banner.lower()

        # OpenCL, libpng and OpenEXR: in where they compile and link.
        with_cl = env_flag("TEANOISE_WITH_OPENCL")
        cl_ok = compiles(cc, "#define CL_TARGET_OPENCL_VERSION 120\n#include <CL/cl.h>\n"
                         "int main(void) { cl_uint n; return (int)clGetPlatformIDs(0, 0, &n); }",
                         libs=["-lOpenCL"])
        if with_cl and not cl_ok:
            raise RuntimeError("TEANOISE_WITH_OPENCL=1 but CL/cl.h or libOpenCL is missing")
        with_cl = cl_ok if with_cl is None else with_cl
        png_cflags = pkg_config("--cflags", "libpng") or []
        png_libs = pkg_config("--libs", "libpng") or ["-lpng"]
        exr_cflags = pkg_config("--cflags", "OpenEXR") or ["-I/usr/include/OpenEXR"]
        exr_libs = ["-lOpenEXRCore"]
        with_png = compiles(cc, "#include <png.h>\n"
                            "int main(void) { return png_access_version_number() == 0; }",
                            png_cflags, png_libs)
        with_exr = compiles(cc, "#include <openexr.h>\nint main(void) { int a, b, c; "
                            "exr_get_library_version(&a, &b, &c, 0); return 0; }",
                            exr_cflags, exr_libs)

        vectors = env_flag("TEANOISE_VECTORS")
        vectors = gcc if vectors is None else vectors
        defs = {"WITH_OPENCL": "1" if with_cl else "0", "ARCH": arch,
                "VECTORS": "1" if vectors else "0", "CC_IS_GCC": "1" if gcc else "0",
                "EXR_CFLAGS": " ".join(exr_cflags)}
        mk = read_make(ROOT / "Makefile", defs)
        lib = read_make(ROOT / "lib" / "lib.mk", defs)
        cl = read_make(ROOT / "cl" / "cl.mk", defs)
        variants = mk.get("VARIANTS", "").split()
        srcs = lib["LIB_SRCS"].split() + cl["LIB_SRCS"].split()
        kern_srcs = lib["KERN_SRCS"].split()
        extra = {k[len("EXTRA_CFLAGS_"):]: v.split() for env in (lib, cl) for k, v in env.items()
                 if k.startswith("EXTRA_CFLAGS_")}
        missing = [s for s in srcs + kern_srcs if not (ROOT / s).is_file()]
        if missing:
            raise RuntimeError("C sources not found: " + " ".join(missing))

        stub = HERE / "ext" / "io_none.c"
        if not with_png:
            srcs = [s for s in srcs if s != "lib/io_png.c"]
        if not with_exr:
            srcs = [s for s in srcs if s != "lib/io_exr.c"]

        feature = ["-DTN_WITH_OPENCL=%d" % with_cl, "-DTN_WITH_EMBREE=0",
                   "-DTN_WITH_VECTORS=%d" % bool(variants)]
        # The distributions (tn_fill_dist) are bound where the library declares them.
        have_dist = "tn_fill_dist(" in (ROOT / "include" / "teanoise.h").read_text()
        module_defs = ["-DTN_PY_HAVE_DIST=%d" % have_dist]
        common = CFLAGS + feature + ["-fPIC", "-I" + str(ROOT / "include"),
                                     "-I" + str(ROOT / "lib")]
        if with_png:
            common += png_cflags
        tag = hashlib.sha1(" ".join(list(cc.compiler_so) + common + variants + srcs).encode())\
            .hexdigest()[:10]
        tmp = Path(self.build_temp).resolve() / ("core-" + tag)
        jobs = []  # (source, object, flags)

        def obj_of(src, sub=""):
            return tmp / sub / (src[:-2].replace("/", "_") + ".o")

        for s in srcs:
            flags = common + extra.get(s[:-2].replace("/", "_"), [])
            jobs.append((ROOT / s, obj_of(s), flags))
        for v in variants:
            vflags = mk.get("VFLAGS_" + v, "").split()
            for s in kern_srcs:
                jobs.append((ROOT / s, obj_of(s, v), common + vflags + ["-DTN_VARIANT=" + v]))
        if not with_png:
            jobs.append((stub, obj_of("io_none_png.c"), common + ["-DTN_NONE_PNG=1"]))
        if not with_exr:
            jobs.append((stub, obj_of("io_none_exr.c"), common + ["-DTN_NONE_EXR=1"]))
        if with_cl:
            gen = tmp / "gen" / "cl_kernels.c"
            kernels = [ROOT / k for k in cl["CL_KERNEL_SRCS"].split()]
            gen.parent.mkdir(parents=True, exist_ok=True)
            if not gen.exists() or any(k.stat().st_mtime > gen.stat().st_mtime for k in kernels):
                subprocess.run(["sh", str(ROOT / "cl" / "embed.sh"), str(gen)] +
                               [str(k) for k in kernels], check=True, cwd=str(ROOT))
            jobs.append((gen, obj_of("gen_cl_kernels.c"), common + ["-I" + str(ROOT / "cl")]))

        headers = [p for d in ("include", "lib", "lib/kern", "cl") for p in (ROOT / d).glob("*.h")]
        newest_header = max(p.stat().st_mtime for p in headers)

        def build(job):
            src, obj, flags = job
            if obj.exists() and obj.stat().st_mtime >= max(src.stat().st_mtime, newest_header):
                return obj
            obj.parent.mkdir(parents=True, exist_ok=True)
            # One compiler call per object, with its own output name, so variants never clash.
            cmd = list(cc.compiler_so) + flags + ["-c", str(src), "-o", str(obj)]
            # The interpreter's own optimisation and debug flags come first, ours last (they win).
            print(" ".join(shlex.quote(c) for c in cmd), flush=True)
            subprocess.run(cmd, check=True)
            return obj

        njobs = int(os.environ.get("TEANOISE_BUILD_JOBS") or min(os.cpu_count() or 1, 8))
        with ThreadPoolExecutor(max_workers=max(njobs, 1)) as pool:
            objs = list(pool.map(build, jobs))

        ext.extra_objects = [str(o) for o in objs]
        ext.depends = ext.depends + ext.extra_objects
        # numpy's C API is a table of object pointers cast to function pointers, which
        # -Wpedantic rejects in every use; the module is otherwise held to the same flags.
        ext.extra_compile_args = [f for f in CFLAGS if f != "-Wpedantic"] + feature + module_defs
        ext.include_dirs = [str(ROOT / "include")] + ext.include_dirs
        libs = ["-lm", "-pthread"]
        if with_png:
            libs += png_libs
        if with_exr:
            libs += exr_libs
        if with_cl:
            libs += ["-lOpenCL"]
        ext.extra_link_args = libs
        self.announce("teanoise: OpenCL %s, PNG %s, EXR %s, vector variants: %s" %
                      ("on" if with_cl else "off", "on" if with_png else "off",
                       "on" if with_exr else "off", " ".join(variants) or "none"), level=2)
        return super().build_extension(ext)


class SdistWithCore(sdist):
    """An sdist that carries the C sources it builds from, under _csrc/."""

    def make_release_tree(self, base_dir, files):
        super().make_release_tree(base_dir, files)
        dest = Path(base_dir) / "_csrc"
        for part in SDIST_PARTS:
            src = ROOT / part
            if src.is_dir():
                shutil.copytree(src, dest / part, dirs_exist_ok=True,
                                ignore=shutil.ignore_patterns(*SDIST_SKIP))
            else:
                (dest / part).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(src, dest / part)


def numpy_include():
    import numpy
    return numpy.get_include()


def version():
    h = (ROOT / "include" / "teanoise.h").read_text()
    parts = [re.search(r"#define TN_VERSION_%s (\d+)" % p, h).group(1)
             for p in ("MAJOR", "MINOR", "PATCH")]
    return ".".join(parts)


setup(
    version=version(),
    ext_modules=[Extension("teanoise._core", sources=["ext/_core.c"],
                           include_dirs=[numpy_include()])],
    cmdclass={"build_ext": BuildCore, "sdist": SdistWithCore},
)
