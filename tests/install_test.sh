#!/usr/bin/env bash
# Install into a staging folder, then check the exported symbols (exports_test.sh), what the
# libraries load (deps_test.sh) and the manual pages, build and run the README's example against
# it through pkg-config, static and shared, and through CMake, the same for the render library's
# example where it is built (TN_WITH_EMBREE=1), and uninstall. Prints "install: N passed, 0
# failed" or fails.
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
grep -q 'SONAME *libteanoise.so.1' <<< "$(objdump -p "$lib/libteanoise.so")" || fail "soname"
passed=$((passed + 1))
# The installed libraries export exactly what the installed headers declare TN_API.
bash "$src/tests/exports_test.sh" "$stage/opt/teanoise" || fail "exported symbols (above)"
bash "$src/tests/deps_test.sh" "$stage/opt/teanoise" || fail "needed libraries (above)"
passed=$((passed + 1))
render=${TN_WITH_EMBREE:-1}
if [ "$render" = 1 ]; then
  [ -f "$stage/opt/teanoise/include/teanoise_render.h" ] && [ -e "$lib/libteanoise_render.so" ] ||
    fail "the render library or its header is not installed"
  grep -q 'SONAME *libteanoise_render.so.0' <<< "$(objdump -p "$lib/libteanoise_render.so")" ||
    fail "render soname"
else
  [ -z "$(find "$stage/opt/teanoise" -name '*render*')" ] ||
    fail "a build without Embree installed: $(find "$stage/opt/teanoise" -name '*render*')"
fi
# The manual pages, with the version in their footer, render without a warning.
command -v groff >/dev/null || fail "groff not found (bash .ci/deps.sh installs groff-base)"
version=$("$stage/opt/teanoise/bin/teagen" --version | awk '{print $2}')
pages="man1/teagen.1 man3/teanoise.3"
[ "$render" = 0 ] || pages="$pages man3/teanoise_render.3"
for page in $pages; do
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
        -DRENDER_SRC="$([ "$render" = 1 ] && echo "$src/examples/render_frame.c")" \
        -DCMAKE_C_FLAGS="${TN_CC_FLAGS:-}" -DCMAKE_EXE_LINKER_FLAGS="${TN_CC_FLAGS:-}" \
        >"cmake_$kind.log" 2>&1 || { cat "cmake_$kind.log" >&2; fail "cmake configure ($kind)"; }
  cmake --build "cmake_$kind" >>"cmake_$kind.log" 2>&1 || { cat "cmake_$kind.log" >&2; fail "cmake build ($kind)"; }
  (cd "cmake_$kind" && ./example > out.txt) || fail "cmake example run ($kind)"
  cmp -s out_shared.txt "cmake_$kind/out.txt" || fail "cmake example ($kind) output differs"
done
passed=$((passed + 1))
if [ "$render" = 1 ]; then
  # The render library's example through pkg-config (shared, static) and CMake (teanoise::render):
  # its frame is teagen render's, bit for bit.
  "$stage/opt/teanoise/bin/teagen" render --width 64 --height 48 -o render_teagen.raw ||
    fail "teagen render"
  cc ${TN_CC_FLAGS:-} -std=c99 -Wall -Wextra -Wpedantic -Werror "$src/examples/render_frame.c" \
     $(pc --cflags teanoise_render) $(pc --libs teanoise_render) -Wl,-rpath,"$lib" -o render_shared ||
    fail "render example: shared build"
  cc ${TN_CC_FLAGS:-} -std=c99 "$src/examples/render_frame.c" $(pc --cflags teanoise_render) \
     "$lib/libteanoise_render.a" "$lib/libteanoise.a" \
     $(pc --static --libs teanoise_render | sed 's/-lteanoise_render//; s/-lteanoise//') \
     -o render_static || fail "render example: static build"
  # A program that calls only the renderer (no NEEDED entry of its own for the core) starts
  # from a prefix outside the loader's paths: the renderer finds the core beside itself.
  printf '%s\n' '#include <teanoise_render.h>' 'int main(void)' '{' \
    '    tn_render_params *p;' '    if (tn_render_params_create(&p) != TN_OK)' '        return 1;' \
    '    tn_render_params_free(p);' '    return 0;' '}' > render_only.c
  cc ${TN_CC_FLAGS:-} -std=c99 -Wall -Wextra -Wpedantic -Werror render_only.c \
     $(pc --cflags teanoise_render) $(pc --libs teanoise_render) -Wl,--as-needed \
     -Wl,-rpath,"$lib" -o render_only || fail "render-only program: build"
  ./render_only 2> render_only.err ||
    fail "a program calling only the render library does not start: $(head -c 300 render_only.err)"
  for prog in ./render_shared ./render_static cmake_shared/render_frame cmake_static/render_frame; do
    out=render_$(echo "$prog" | tr -c 'a-z0-9\n' _).raw
    "$prog" "$out" > /dev/null || fail "render example: $prog failed"
    cmp -s "$out" render_teagen.raw || fail "render example: $prog's frame differs from teagen render's"
  done
  # The shared build loads the render library, which loads the core.
  loads=$(ldd ./render_shared)
  grep -q 'libteanoise_render\.so\.0 => '"$lib" <<< "$loads" ||
    fail "render_shared: not the staged library: $(tr '\n' ' ' <<< "$loads")"
  passed=$((passed + 1))
fi
# The EXAMPLE program of each installed section-3 page, as the page prints it, builds against
# the install without a warning and runs: the stream page's words are teagen's.
page_example() { sed -n '/^\.SH EXAMPLE/,/^\.SH /{/^\.nf/,/^\.fi/p}' "$1" |
                 sed -e '/^\.nf/d' -e '/^\.fi/d' -e 's/\\-/-/g' -e 's/\\e/\\/g'; }
mkdir man_examples
for page in teanoise teanoise_render; do
  [ "$page" = teanoise ] || [ "$render" = 1 ] || continue
  page_example "$stage/opt/teanoise/share/man/man3/$page.3" > "man_examples/$page.c"
  [ -s "man_examples/$page.c" ] || fail "$page.3: no EXAMPLE program"
  cc ${TN_CC_FLAGS:-} -std=c99 -Wall -Wextra -Wpedantic -Werror "man_examples/$page.c" \
     $(pc --cflags "$page") $(pc --libs "$page") -Wl,-rpath,"$lib" -o "man_examples/$page" \
     >"man_examples/$page.log" 2>&1 ||
    { cat "man_examples/$page.log" >&2; fail "$page.3: EXAMPLE build"; }
  (cd man_examples && "./$page" > "$page.out") || fail "$page.3: EXAMPLE run"
done
[ "$(cat man_examples/teanoise.out)" = "$want" ] ||
  fail "teanoise.3 EXAMPLE words differ from teagen's"
[ -s man_examples/fbm.png ] && { [ "$render" = 0 ] || [ -s man_examples/fog.png ]; } ||
  fail "a page's EXAMPLE wrote no image"
passed=$((passed + 1))
[ -f "$stage/opt/teanoise/include/teanoise_core.h" ] || fail "device header not installed"
# The device header as a user's C++11 code includes it: its words and floats are the library's.
c++ -std=c++11 -Wall -Wextra -pedantic -Werror -ffp-contract=off ${TN_CC_FLAGS:-} "$src/examples/core_cxx.cpp" \
    $(pc --cflags teanoise) $(pc --libs teanoise) -Wl,-rpath,"$lib" -o core_cxx >core_cxx.log 2>&1 ||
  { cat core_cxx.log >&2; fail "C++11 build of the device header"; }
./core_cxx > core_cxx.out || { cat core_cxx.out >&2; fail "C++11 device header differs from the library"; }
passed=$((passed + 1))
# Every installed header compiles cleanly under the warnings users turn on.
strict="-std=c99 -Wall -Wextra -Wpedantic -Wfloat-equal -Wshadow -Wconversion -Wsign-conversion
  -Wcast-qual -Wdouble-promotion -Wstrict-prototypes -Wundef -Wredundant-decls -Werror"
# teanoise_mpi.h needs mpi.h (as a system header: Open MPI's own would warn), where there is one.
strict_not=""
for h in "$stage"/opt/teanoise/include/*.h; do
  name=$(basename "$h") extra=""
  if [ "$name" = teanoise_mpi.h ]; then
    command -v mpicc >/dev/null || { strict_not=" ($name not compiled: no mpicc)"; continue; }
    extra=$(mpicc --showme:compile | sed 's/-I/-isystem /g')
  fi
  printf '#include <%s>\nint tn_user_main(void);\nint tn_user_main(void) { return 0; }\n' \
    "$name" > strict.c
  cc $strict $(pc --cflags teanoise) $extra ${TN_CC_FLAGS:-} -c strict.c -o strict.o \
    >strict.log 2>&1 || { cat strict.log >&2; fail "$name warns under strict user flags"; }
done
[ -z "$strict_not" ] || echo "install: strict header check$strict_not"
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
# teanoise_mpi.h is installed either way; with Open MPI, the example builds against the install
# and teagen-mpi's page renders.
[ -f "$stage/opt/teanoise/include/teanoise_mpi.h" ] || fail "teanoise_mpi.h not installed"
if command -v mpicc >/dev/null && [ -x "$stage/opt/teanoise/bin/teagen-mpi" ]; then
  cc -std=c99 -Wall -Wextra -Wpedantic -Werror ${TN_CC_FLAGS:-} "$src/examples/mpi_pi.c" \
      $(pc --cflags teanoise) $(mpicc --showme:compile) $(pc --libs teanoise) \
      $(mpicc --showme:link) -Wl,-rpath,"$lib" -o mpi_pi || fail "teanoise_mpi.h example build"
  f=$stage/opt/teanoise/share/man/man1/teagen-mpi.1
  warn=$(groff -man -Tutf8 -ww -z "$f" 2>&1) || fail "teagen-mpi.1: groff failed: $warn"
  [ -z "$warn" ] || fail "teagen-mpi.1: groff warnings: $warn"
fi
passed=$((passed + 1))
make -s -C "$src" uninstall DESTDIR="$stage" PREFIX=/opt/teanoise >/dev/null
[ -z "$(find "$stage/opt/teanoise" -type f -o -type l)" ] || fail "uninstall left files: $(find "$stage/opt/teanoise" -type f -o -type l)"
passed=$((passed + 1))
echo "install: $passed passed, 0 failed"
