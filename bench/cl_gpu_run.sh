#!/bin/bash
# cl_gpu_run.sh OUTDIR - the OpenCL checks and measurements of docs/BENCHMARKS.md on a GPU machine,
# from a bundle made here with ../shared/device/bundle.sh (bin/teagen, bin/test_cl,
# bin/test_cl_user, bin/cl_throughput, bin/cuda_core if built, lib/..., opencl-env.sh) in
# $BUNDLE (default .dev), run from the repo root:
#   bash bench/cl_gpu_run.sh "$OUT"
# Writes devices.txt, test_cl.txt, exact.txt, big.txt, calls.txt, second.txt, user.txt and
# cuda.txt into OUTDIR.
# QUEUES and BATCHES pick the call protocol's queue counts and calls per launch.
# BIG_MIB, CALLS, RAW_BYTES and IMG shrink the run for a dry run on a CPU; PARTS picks parts.
# The benchmarks and the image checks run on the first GPU (the CPU platform may come first).
set -u
PARTS=${PARTS:-devices test exact big calls second user cuda}
has() { case " $PARTS " in *" $1 "*) return 0 ;; esac; return 1; }
BIG_MIB=${BIG_MIB:-2048}
CALLS=${CALLS:-2048}
RAW_BYTES=${RAW_BYTES:-300000003}
IMG=${IMG:-2048x2048}
out=${1:?usage: cl_gpu_run.sh OUTDIR}
B=${BUNDLE:-.dev}
case $B in /*) ;; *) B=$PWD/$B ;; esac
export LD_LIBRARY_PATH=$B/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
# shellcheck disable=SC1091
. "$B/opencl-env.sh"
T=$B/bin/teagen
CT=$B/bin/cl_throughput
tmp=$(mktemp -d)
gpu=$("$T" devices 2>/dev/null | awk '/^device /{i=$2} /^  type +GPU/{sub(":","",i); print i; exit}')
gpu=${gpu:-0}

has devices && {
    date -u
    uname -a
    nvidia-smi --query-gpu=name,uuid,pci.bus_id,driver_version,memory.total,clocks.max.sm,clocks.max.mem,compute_mode \
        --format=csv 2>&1
    echo "first GPU: device $gpu"
    echo
    "$T" devices --seed 1
    echo
    "$T" devices --seed 1 --index-ids
} >"$out/devices.txt" 2>&1

# Bit for bit: the suite (C core, frozen vectors, build log, teagen), then large streams and images.
has test && {
    TN_TEAGEN=$T TN_SRCDIR=$PWD timeout 300 "$B/bin/test_cl"
    echo "test_cl exit status $?"
    # teanoise_cl.h on the test's own context (the first GPU), teanoise_core.h in its kernel.
    TN_SRCDIR=$PWD timeout 300 "$B/bin/test_cl_user"
    echo "test_cl_user exit status $?"
} >"$out/test_cl.txt" 2>&1

has exact && {
    timeout 120 "$CT" --device gpu --verify 1024 --reps 1
    echo
    for args in "--rounds 1" "--rounds 4 --counter 0xFFFFFFFF00" "--rounds 8 --key derived --seed 5" \
        "--rounds 16 --key derived --seed 6 --counter 0x123456789" \
        "--rounds 32 --key 0123456789abcdef0123456789abcdef --counter 0xFFFFFFFFFFFFF000"; do
        # shellcheck disable=SC2086
        if cmp <("$T" raw --backend opencl $args --bytes $RAW_BYTES) \
            <("$T" raw --backend cpu $args --bytes $RAW_BYTES); then
            echo "raw $args --bytes $RAW_BYTES: opencl = cpu"
        else
            echo "raw $args --bytes $RAW_BYTES: DIFFERENT"
        fi
    done
    # Every kind, fractal, dimension, derivative and cell option the CLI offers (issue 15).
    while read -r kind opts; do
        # shellcheck disable=SC2086
        "$T" noise $kind --backend opencl --devices "$gpu" --size $IMG --x0 -100.25 --y0 7.5 $opts -o "$tmp/cl.npy" &&
            "$T" noise $kind --backend cpu --size $IMG --x0 -100.25 --y0 7.5 $opts -o "$tmp/cpu.npy" &&
            cmp "$tmp/cl.npy" "$tmp/cpu.npy" && echo "noise $kind $IMG $opts: opencl = cpu" ||
            echo "noise $kind $IMG $opts: DIFFERENT"
    done <<'KINDS'
white
white --z 0.37
fbm
fbm --z 0.37
gradient
gradient --z 0.37
gradient --z 0.37 --w 1.25
gradient --derivative x
gradient --z 0.37 --derivative z
gradient --fractal ridged --octaves 5
gradient --fractal billow --octaves 4 --period 64
gradient --fractal pingpong --octaves 3
gradient --warp 2.5 --warp-scale 0.5 --warp-octaves 2
value
value --z 0.37
value --fractal fbm --octaves 6
simplex
simplex --z 0.37
simplex --z 0.37 --w 1.25
simplex --derivative y
simplex --z 0.37 --derivative x
simplex --fractal fbm --octaves 6
cellular
cellular --cell-return f2 --distance manhattan
cellular --cell-return f2-f1 --distance chebyshev
cellular --cell-return value --z 0.37
cellular --z 0.37 --fractal fbm --octaves 3
KINDS
} >"$out/exact.txt" 2>&1

# Kernel-only throughput: one 2048 MiB launch against the store kernel, per blocks-per-work-item.
has big && for bpw in 2 1 4 8 16; do
    timeout 120 "$CT" --device gpu --bpw $bpw --big "$BIG_MIB" --rounds 2,4,8,16 --reps 5
done >"$out/big.txt" 2>&1

# The paper's protocol: 2048 calls of 1 MiB, queued without waiting, over 1, 4 and 8 queues, a
# launch per call and batched (tn_cl_batch's kernel, B calls a launch); then the user's view,
# into host memory: separate tn_cl_fill_bytes calls against one tn_cl_batch.
has calls && {
    timeout 300 "$CT" --device gpu --calls "$CALLS" --call-kib 1024 --queues "${QUEUES:-1,4}" \
        --batch "${BATCHES:-1,16,64,256,2048}" --rounds 2,4,8,16 --reps 3
    timeout 200 "$CT" --device gpu --host-calls "$CALLS" --call-kib 1024 --rounds 2,8 --reps 3
} >"$out/calls.txt" 2>&1

# Into a caller's buffer (teanoise_cl.h): tn_cl_enqueue_stream filling BIG_MIB MiB of a buffer of
# the program's own context, against the store kernel timed in the same run (goal: >= 97% of it
# for TEA <= 4 at offset 0), also at odd offsets; every fill checked against the C core.
has user && {
    timeout 300 "$CT" --device gpu --user-buffer "$BIG_MIB" --rounds 1,2,4,8 --reps 5
} >"$out/user.txt" 2>&1

# teanoise_core.h in a CUDA kernel (examples/cuda_core.cu, built here with nvcc --fmad=false):
# words and noise floats against the C core, bit for bit.
has cuda && {
    if [ -x "$B/bin/cuda_core" ]; then
        nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>&1
        timeout 120 "$B/bin/cuda_core"
        echo "cuda_core exit status $?"
    else
        echo "no $B/bin/cuda_core in the bundle: CUDA example not run"
    fi
} >"$out/cuda.txt" 2>&1

# A second device: the machine's own OpenCL CPU platform next to the GPU, where it has one.
has second && {
    for icd in /etc/OpenCL/vendors/*.icd; do
        [ -e "$icd" ] && cp "$icd" "$OCL_ICD_VENDORS/" && echo "added $icd: $(cat "$icd")"
    done
    "$T" devices --seed 1
    n=$("$T" devices 2>/dev/null | grep -c '^device ')
    if [ "$n" -ge 2 ]; then
        cd "$tmp" && timeout 120 "$T" raw --per-device dev --seed 3 --bytes 10000007 &&
            for f in dev*.bin; do
                i=${f#dev}
                i=${i%.bin}
                key=$("$T" devices --seed 3 | awk -v d="device $i:" '$0 ~ "^"d {f=1} f && $1=="key" {print $2; exit}')
                "$T" raw --backend cpu --key "$key" --bytes 10000007 | cmp - "$f" &&
                    echo "mode (a) device $i (key $key): opencl = cpu"
            done
        cmp dev0.bin dev1.bin >/dev/null || echo "mode (a): device streams differ"
        timeout 120 "$T" raw --backend opencl --devices all --rounds 8 --bytes 200000003 | cmp - \
            <("$T" raw --backend cpu --rounds 8 --bytes 200000003) && echo "mode (b), all devices: opencl = cpu"
    else
        echo "only one device: no second-device run"
    fi
} >"$out/second.txt" 2>&1
rm -rf "$tmp"
