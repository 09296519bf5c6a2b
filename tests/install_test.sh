#!/usr/bin/env bash
# Install into a staging folder, then check the exported symbols (exports_test.sh) and the
# manual pages, build and run the README's example against it through pkg-config, static and
# shared, and through CMake, and uninstall. Prints "install: N passed, 0 failed" or fails.
set -euo pipefail
src=$(cd "${TN_SRCDIR:-.}" && pwd)
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
make -s -C "$src" install DESTDIR="$stage" PREFIX=/opt/teanoise >/dev/null
lib=$stage/opt/teanoise/lib
# pkg-config looks in the staging folder only for the example's builds, never for make's.
pc() { PKG_CONFIG_PATH=$lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$stage pkg-config "$@"; }
passed=0
fail() { echo "install: $*" >&2; echo "install: $passed passed, 1 failed"; exit 1; }
[ -f "$stage/opt/teanoise/include/teanoise.h" ] || fail "header not installed"
[ -x "$stage/opt/teanoise/bin/teagen" ] || fail "teagen not installed"
[ "$(readlink "$lib/libteanoise.so")" = "$(readlink "$lib/libteanoise.so.1")" ] || fail "soname links"
objdump -p "$lib/libteanoise.so" | grep -q 'SONAME *libteanoise.so.1' || fail "soname"
passed=$((passed + 1))
# The installed libraries export exactly what the installed headers declare TN_API.
bash "$src/tests/exports_test.sh" "$stage/opt/teanoise" || fail "exported symbols (above)"
passed=$((passed + 1))
# The manual pages, with the version in their footer, render without a warning.
command -v groff >/dev/null || fail "groff not found (bash .ci/deps.sh installs groff-base)"
version=$("$stage/opt/teanoise/bin/teagen" --version | awk '{print $2}')
for page in man1/teagen.1 man3/teanoise.3; do
  f=$stage/opt/teanoise/share/man/$page
  [ -f "$f" ] || fail "$page not installed"
  grep -q "^\.TH .*\"teanoise $version\"" "$f" || fail "$page: .TH does not name teanoise $version"
  warn=$(groff -man -Tutf8 -ww -z "$f" 2>&1) || fail "$page: groff failed: $warn"
  [ -z "$warn" ] || fail "$page: groff warns: $warn"
  lines=$(groff -man -Tutf8 "$f" 2>/dev/null | grep -c .)
  [ "$lines" -gt 50 ] || fail "$page renders almost empty ($lines lines)"
done
passed=$((passed + 1))
cd "$stage"
cc ${TN_CC_FLAGS:-} -std=c99 -Wall -Wextra -Wpedantic "$src/docs/example.c" $(pc --cflags teanoise) \
   $(pc --libs teanoise) -Wl,-rpath,"$lib" -o example_shared || fail "shared build"
./example_shared > out_shared.txt || fail "shared run"
[ -s fbm.png ] || fail "example wrote no image"
passed=$((passed + 1))
cc ${TN_CC_FLAGS:-} -std=c99 "$src/docs/example.c" $(pc --cflags teanoise) "$lib/libteanoise.a" \
   $(pc --libs-only-other --static teanoise) \
   $(pc --static --libs teanoise | sed 's/-lteanoise//') -o example_static || fail "static build"
./example_static > out_static.txt || fail "static run"
cmp -s out_shared.txt out_static.txt || fail "static and shared outputs differ"
# The words equal teagen's for the same key: device 1, seed 2010, 8 rounds.
want=$("$stage/opt/teanoise/bin/teagen" raw --key derived --device 1 --seed 2010 --bytes 16 | od -An -tx4 -v | tr -s ' \n' ' ' | sed 's/^ //; s/ $//')
[ "$(cat out_shared.txt)" = "$want" ] || fail "example words '$(cat out_shared.txt)' != teagen '$want'"
passed=$((passed + 1))
# A CMake project finds the staged install through CMAKE_PREFIX_PATH alone, shared and static.
for kind in shared static; do
  cmake -S "$src/tests/cmake" -B "cmake_$kind" -DCMAKE_PREFIX_PATH="$stage/opt/teanoise" \
        -DEXAMPLE_SRC="$src/docs/example.c" -DTEANOISE_STATIC=$([ $kind = static ] && echo ON || echo OFF) \
        -DCMAKE_C_FLAGS="${TN_CC_FLAGS:-}" -DCMAKE_EXE_LINKER_FLAGS="${TN_CC_FLAGS:-}" \
        >"cmake_$kind.log" 2>&1 || { cat "cmake_$kind.log" >&2; fail "cmake configure ($kind)"; }
  cmake --build "cmake_$kind" >>"cmake_$kind.log" 2>&1 || { cat "cmake_$kind.log" >&2; fail "cmake build ($kind)"; }
  (cd "cmake_$kind" && ./example > out.txt) || fail "cmake example run ($kind)"
  cmp -s out_shared.txt "cmake_$kind/out.txt" || fail "cmake example ($kind) output differs"
done
passed=$((passed + 1))
[ -f "$stage/opt/teanoise/include/teanoise_core.h" ] || fail "device header not installed"
# The device header as a user's C++11 code includes it: its words and floats are the library's.
c++ -std=c++11 -Wall -Wextra -pedantic -Werror -ffp-contract=off ${TN_CC_FLAGS:-} "$src/examples/core_cxx.cpp" \
    $(pc --cflags teanoise) $(pc --libs teanoise) -Wl,-rpath,"$lib" -o core_cxx >core_cxx.log 2>&1 ||
  { cat core_cxx.log >&2; fail "C++11 build of the device header"; }
./core_cxx > core_cxx.out || { cat core_cxx.out >&2; fail "C++11 device header differs from the library"; }
passed=$((passed + 1))
# teanoise_cl.h is installed either way (its functions are stubs without OpenCL, exported alike).
[ -f "$stage/opt/teanoise/include/teanoise_cl.h" ] || fail "teanoise_cl.h not installed"
if [ "${TN_WITH_OPENCL:-1}" = 1 ]; then
  # A user's own OpenCL kernel including the installed header (on the first device, PoCL in CI),
  # and the cl_mem example through pkg-config.
  CK_RUN_CASE=core_header TN_CORE_INCLUDE="$stage/opt/teanoise/include" TN_SRCDIR="$src" \
      "$src/tests/test_cl_user" > cl_user.log 2>&1 || { cat cl_user.log >&2; fail "installed device header in a user's OpenCL kernel"; }
  cc -std=c99 -Wall -Wextra -Wpedantic -Werror ${TN_CC_FLAGS:-} "$src/examples/cl_buffer.c" $(pc --cflags teanoise) \
      $(pc --libs teanoise) -lOpenCL -Wl,-rpath,"$lib" -o cl_buffer || fail "teanoise_cl.h example build"
  ./cl_buffer > cl_buffer.out || { cat cl_buffer.out >&2; fail "teanoise_cl.h example run"; }
  passed=$((passed + 1))
fi
make -s -C "$src" uninstall DESTDIR="$stage" PREFIX=/opt/teanoise >/dev/null
[ -z "$(find "$stage/opt/teanoise" -type f -o -type l)" ] || fail "uninstall left files: $(find "$stage/opt/teanoise" -type f -o -type l)"
passed=$((passed + 1))
echo "install: $passed passed, 0 failed"
