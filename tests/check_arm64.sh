#!/usr/bin/env bash
# make check-arm64: cross-build the core library (streams, keys, noise and their NEON kernels)
# and its TEA, stream and noise suites for AArch64, and run them under qemu's user mode. The
# suites check the frozen known-answer vectors, which were made on x86-64, and compare every
# variant with the scalar reference, so passing means the same bits on both architectures.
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
      lib/noise.c lib/noise_fill.c)
objs=()
for src in "${core[@]}"; do
  o=$out/$(basename "${src%.c}").o
  "$cc" "${flags[@]}" -c "$src" -o "$o"
  objs+=("$o")
done
for src in lib/kern/stream_k.c lib/kern/noise_k.c lib/kern/table_k.c; do
  o=$out/$(basename "${src%.c}").neon.o
  "$cc" "${flags[@]}" -DTN_VARIANT=neon -DTN_VARIANT_ISA=TN__ISA_NEON -c "$src" -o "$o"
  objs+=("$o")
done
"$cc" "${flags[@]}" -c tests/tn_test.c -o "$out/tn_test.o"
fail=0
for t in test_tea test_stream test_noise; do
  # Static, so qemu needs no arm64 root; Check's own libraries come from the multiarch packages.
  "$cc" "${flags[@]}" -static -o "$out/$t" "tests/$t.c" "$out/tn_test.o" "${objs[@]}" \
      -lcheck -lsubunit -lm -lrt -pthread
  echo "== arm64 $t"
  TN_SRCDIR=$PWD "$qemu" "$out/$t" || fail=1
done
[ $fail = 0 ] && echo "check-arm64: all suites passed under $("$qemu" --version | head -n 1)" ||
  { echo "check-arm64: FAILED"; exit 1; }
