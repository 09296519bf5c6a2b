#!/bin/bash
# cpu_host_run.sh OUTDIR - the CPU figures of docs/BENCHMARKS.md on another machine (the device
# host's AVX-512 Xeon), from a bundle made here with ../shared/device/bundle.sh (bin/teagen,
# bin/render_bench, bin/test_stream, bin/test_noise, bin/test_render, bin/test_dist and, for the
# regression check, bin/teagen_old: teagen of an earlier commit) in $BUNDLE (default .dev):
#   PARTS="tests bench render" bash bench/cpu_host_run.sh "$OUT"
# Writes cpu.txt, tests.txt, bench-ISA.txt, bench-old.txt and render-ISA.txt into OUTDIR.
# ISAS picks the variants (default: every variant this build has; forced with TEANOISE_ISA).
set -u
PARTS=${PARTS:-tests bench render}
has() { case " $PARTS " in *" $1 "*) return 0 ;; esac; return 1; }
out=${1:?usage: cpu_host_run.sh OUTDIR}
B=${BUNDLE:-.dev}
case $B in /*) ;; *) B=$PWD/$B ;; esac
export LD_LIBRARY_PATH=$B/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
ISAS=${ISAS:-avx512 avx2 baseline}
{
    date -u
    uname -a
    lscpu
    nproc
} >"$out/cpu.txt" 2>&1

# Every variant the CPU runs against the scalar reference, and the frozen vectors.
has tests && for t in test_stream test_noise test_noise_sc test_render test_dist; do
    [ -x "$B/bin/$t" ] || { echo "$t: not in the bundle"; continue; }
    TN_SRCDIR=$PWD timeout 240 "$B/bin/$t" 2>&1 | grep -v '^[0-9]*%: Checks' | tail -8
    echo "$t exit status ${PIPESTATUS[0]}"
done >"$out/tests.txt" 2>&1

has bench && {
    for isa in $ISAS; do
        TEANOISE_ISA=$isa timeout 200 "$B/bin/teagen" bench --quick --only sweep,noise >"$out/bench-$isa.txt" 2>&1
        echo "exit status $?" >>"$out/bench-$isa.txt"
    done
    [ -x "$B/bin/teagen_old" ] && timeout 200 "$B/bin/teagen_old" bench --quick --only sweep,noise >"$out/bench-old.txt" 2>&1
}

has render && for isa in $ISAS; do
    TEANOISE_ISA=$isa timeout 200 "$B/bin/render_bench" --quick --fps-only >"$out/render-$isa.txt" 2>&1
    echo "exit status $?" >>"$out/render-$isa.txt"
done
exit 0
