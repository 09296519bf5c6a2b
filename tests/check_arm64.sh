#!/usr/bin/env bash
# make check-arm64: cross-build the core library (streams, keys, noise, distributions and their
# NEON kernels) and its TEA, stream, noise (every kind) and distribution suites for AArch64, and
# the fog marcher of the render library (the part that needs no Embree: parameters, the portable
# marcher and its NEON kernels) with test_march, and run them under qemu's user mode. The suites
# check the frozen known-answer vectors, which were made on x86-64, and compare every variant with
# the scalar reference (test_march: the marcher's NEON kernels with its portable path, and its
# noise with the classic fBm), so passing means the same bits on both architectures.
set -euo pipefail
cd "$(dirname "$0")/.."
cc=${ARM64_CC:-aarch64-linux-gnu-gcc}
qemu=${QEMU_AARCH64:-qemu-aarch64}
out=build/arm64
command -v "$cc" >/dev/null || { echo "check-arm64: $cc not found (bash .ci/deps-arm64.sh installs it)" >&2; exit 1; }
command -v "$qemu" >/dev/null || { echo "check-arm64: $qemu not found (bash .ci/deps-arm64.sh)" >&2; exit 1; }
mkdir -p "$out"
flags=(-std=c99 -Wall -Wextra -Wpedantic -Werror -O2 -ffp-contract=off -fno-fast-math -pthread
       -Iinclude -Ilib -DTN_WITH_OPENCL=0 -DTN_WITH_EMBREE=0 -DTN_WITH_VECTORS=1)
core=(lib/status.c lib/isa.c lib/threads.c lib/progress.c lib/tea.c lib/key_text.c lib/stream.c
      lib/noise.c lib/noise_sc.c lib/noise_fill.c lib/noise_fill_cols.c lib/noise_fill_gradient.c
      lib/noise_fill_value.c lib/noise_fill_sc.c lib/dist.c cl/cl_dist.c)
objs=()
for src in "${core[@]}"; do
  o=$out/$(basename "${src%.c}").o
  "$cc" "${flags[@]}" -c "$src" -o "$o"
  objs+=("$o")
done
for src in lib/kern/stream_k.c lib/kern/noise_k.c lib/kern/noise_sc_k.c lib/kern/table_k.c \
    lib/kern/dist_k.c; do
  o=$out/$(basename "${src%.c}").neon.o
  "$cc" "${flags[@]}" -DTN_VARIANT=neon -DTN_VARIANT_ISA=TN__ISA_NEON -c "$src" -o "$o"
  objs+=("$o")
done
"$cc" "${flags[@]}" -c tests/tn_test.c -o "$out/tn_test.o"
# test_dist's statistics (its teagen cases need a teagen for the host: only "core" runs here).
dist_objs=()
for src in stats/dist_tests.c stats/dist_accuracy.c stats/pvalue.c; do
  o=$out/$(basename "${src%.c}").o
  "$cc" "${flags[@]}" -Istats -c "$src" -o "$o"
  dist_objs+=("$o")
done
# The marcher as lib/fog/fog.mk builds it: the render library's objects see its private names
# (its own copies of the thread pool and progress helpers).
march_objs=()
rflags=("${flags[@]}" -fvisibility=hidden -include lib/fog/private_names.h)
for src in lib/fog/params.c lib/fog/march.c lib/fog/variant.c lib/threads.c lib/progress.c; do
  o=$out/render_$(basename "${src%.c}").o
  extra=()
  [ "$src" = lib/fog/march.c ] && extra=(-fno-trapping-math)
  "$cc" "${rflags[@]}" "${extra[@]}" -c "$src" -o "$o"
  march_objs+=("$o")
done
"$cc" "${rflags[@]}" -DTN_VARIANT=neon -DTN_VARIANT_ISA=TN__ISA_NEON -c lib/fog/kern/march_k.c \
    -o "$out/march_k.neon.o"
march_objs+=("$out/march_k.neon.o")
fail=0
for t in test_tea test_stream test_noise test_noise_sc; do
  # Static, so qemu needs no arm64 root; Check's own libraries come from the multiarch packages.
  "$cc" "${flags[@]}" -static -o "$out/$t" "tests/$t.c" "$out/tn_test.o" "${objs[@]}" \
      -lcheck -lsubunit -lm -lrt -pthread
  echo "== arm64 $t"
  log=$(TN_SRCDIR=$PWD "$qemu" "$out/$t") || fail=1
  echo "$log"
  # A suite that compares vector variants must have compared NEON, not skipped it.
  if grep -q 'variants compared' <<< "$log" && ! grep -q 'variants compared: scalar neon' <<< "$log"; then
    echo "check-arm64: $t did not compare the NEON kernels"
    fail=1
  fi
done
"$cc" "${flags[@]}" -Istats -static -o "$out/test_dist" tests/test_dist.c "$out/tn_test.o" \
    "${dist_objs[@]}" "${objs[@]}" -lcheck -lsubunit -lm -lrt -pthread
echo "== arm64 test_dist (core)"
CK_RUN_CASE=core TN_SRCDIR=$PWD "$qemu" "$out/test_dist" || fail=1
"$cc" "${flags[@]}" -static -o "$out/test_march" tests/test_march.c "$out/tn_test.o" \
    "${march_objs[@]}" "${objs[@]}" -lcheck -lsubunit -lm -lrt -pthread
echo "== arm64 test_march"
out_march=$(TN_SRCDIR=$PWD "$qemu" "$out/test_march") || fail=1
echo "$out_march"
# The NEON kernels must have been compared, not skipped.
grep -q '^marcher variants compared: scalar neon' <<< "$out_march" ||
  { echo "check-arm64: test_march did not compare the NEON marcher"; fail=1; }
[ $fail = 0 ] && echo "check-arm64: all suites passed under $("$qemu" --version | head -n 1)" ||
  { echo "check-arm64: FAILED"; exit 1; }
