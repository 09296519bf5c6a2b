#!/usr/bin/env bash
# make check-wide: the avx512 variant's source on a CPU without AVX-512. The kernels are one
# vector source whose lane count follows the target (lib/kern/simd.h, lib/fog/kern/fog_simd.h);
# here the avx512 objects are compiled as 16-lane vectors for AVX2 (-DTN_VW=64 -march=x86-64-v3,
# which GCC splits into 256-bit operations), in a copy of the tree under build/wide, and the
# dispatcher treats that variant as runnable (-DTN_TEST_WIDE_AVX512). The stream, noise,
# simplex/cellular, distribution, marcher and render suites then compare it with the scalar
# reference and the frozen vectors like every other variant: every 16-lane code path is checked
# bit for bit. Not covered: the few AVX-512 instructions of the shims (stream stores, floor,
# sqrt, fused multiply-add, masks, gathers), which fall back to portable code here.
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/wide
case $(uname -m) in
x86_64) ;;
*) echo "check-wide: not run: not an x86-64 machine"; exit 0 ;;
esac
if ! grep -qw avx2 /proc/cpuinfo; then
  echo "check-wide: not run: this CPU lacks AVX2"
  exit 0
fi
rm -rf "$out"
mkdir -p "$out"
# The working tree's files as git sees them (tracked, and untracked but not ignored); outside a
# checkout, everything but the build folder.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  git ls-files -co --exclude-standard -z | xargs -0 cp --parents -t "$out"
else
  tar --exclude=./build -cf - . | tar -xf - -C "$out"
fi
wide=(VFLAGS_avx512="-march=x86-64-v3 -mtune=generic -Wno-psabi -DTN_VW=64 -DTN_VARIANT_ISA=TN__ISA_AVX512"
      CFLAGS=-DTN_TEST_WIDE_AVX512)
suites=(tests/test_stream tests/test_noise tests/test_noise_sc tests/test_dist)
# The fog's suites where the render library is built (Embree's header, as the Makefile asks).
if [ "${WITH_EMBREE:-1}" != 0 ] &&
   printf '#include <embree3/rtcore.h>\n' | "${CC:-cc}" -E -x c - >/dev/null 2>&1; then
  suites+=(tests/test_march tests/test_render)
else
  wide+=(WITH_EMBREE=0)
fi
make -C "$out" -s -j"$(nproc)" "${wide[@]}" cli/teagen "${suites[@]}"
fail=0
for t in "${suites[@]}"; do
  echo "== $t (16 lanes on AVX2)"
  log=$out/$(basename "$t").log
  if ! (cd "$out" && TN_TEAGEN=$PWD/cli/teagen TN_SRCDIR=$PWD "./$t") >"$log" 2>&1; then
    grep -E 'variants compared|Checks|:F:|:E:' "$log" || true
    fail=1
    continue
  fi
  grep -E 'variants compared|Checks' "$log" || true
  # the point of the run: the avx512 variant was among those compared
  if ! grep -q 'variants compared' "$log" ||
     grep 'variants compared' "$log" | sed 's/(.*//' | grep -vqw avx512; then
    echo "check-wide: $t did not compare the avx512 variant" >&2
    fail=1
  fi
done
if [ $fail = 0 ]; then
  echo "check-wide: ${#suites[@]} suites passed with the avx512 variant's 16-lane code on AVX2"
else
  echo "check-wide: FAILED (logs in $out/*.log)"
  exit 1
fi
