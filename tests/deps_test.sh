#!/usr/bin/env bash
# What the shared libraries load: libteanoise.so needs only libc, libm, pthread, libpng,
# OpenEXRCore and the OpenCL loader (never Embree, TBB or libstdc++: a program that wants streams
# or noise must not load a ray tracer), and libteanoise_render.so, where built, needs libteanoise
# and Embree and takes from libteanoise only what teanoise.h declares TN_API.
#   bash tests/deps_test.sh ROOT    ROOT holds include/ and lib/: the source tree after make, or
#                                   an install prefix
# Prints "deps: N passed, 0 failed" or fails, naming the entries at fault.
set -euo pipefail
root=${1:?usage: deps_test.sh ROOT}
here=$(cd "$(dirname "$0")" && pwd)
passed=0
fail() { echo "deps: $*" >&2; echo "deps: $passed passed, 1 failed"; exit 1; }
needed() { readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'; }

core=$root/lib/libteanoise.so
[ -e "$core" ] || fail "$core not found"
deps=$(needed "$core")
[ -n "$deps" ] || fail "no NEEDED entries in $core (readelf broken?)"
banned=$(grep -Ei '^lib(embree|tbb|stdc\+\+)' <<< "$deps" || true)
[ -z "$banned" ] || fail "libteanoise.so needs $(echo $banned)"
# The sanitizer runtimes come with SANITIZE=1 builds.
other=$(grep -Evx 'lib(c|m|pthread|png[0-9]*|OpenEXRCore[-0-9_]*|OpenCL|asan|ubsan)\.so(\.[0-9]+)*' \
        <<< "$deps" || true)
[ -z "$other" ] || fail "libteanoise.so needs what it should not: $(echo $other)"
passed=$((passed + 1))

render=$root/lib/libteanoise_render.so
if [ -e "$render" ]; then
  deps=$(needed "$render")
  grep -qx 'libteanoise\.so\.[0-9]*' <<< "$deps" || fail "libteanoise_render.so does not need libteanoise"
  grep -q '^libembree3\.' <<< "$deps" || fail "libteanoise_render.so does not need Embree"
  # The core's symbols the renderer uses: its public API only (the internals are hidden anyway,
  # so a use would fail to load; this names it).
  public=$(bash "$here/exports_test.sh" --names "$root/include/teanoise.h" | sort -u)
  [ -n "$public" ] || fail "no TN_API names in $root/include/teanoise.h"
  used=$(nm -D --undefined-only "$render" | awk '$NF ~ /^tn_/ {print $NF}' | sort -u)
  [ -n "$used" ] || fail "libteanoise_render.so uses nothing of libteanoise (nm broken?)"
  beyond=$(comm -23 <(echo "$used") <(echo "$public"))
  [ -z "$beyond" ] || fail "libteanoise_render.so uses what teanoise.h does not declare: $(echo $beyond)"
  internal=$(nm -D --undefined-only "$render" | awk '$NF ~ /^tn__/ {print $NF}')
  [ -z "$internal" ] || fail "libteanoise_render.so uses internals: $(echo $internal)"
  passed=$((passed + 1))
fi
echo "deps: $passed passed, 0 failed"
