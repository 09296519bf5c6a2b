#!/usr/bin/env bash
# teagen-mpi and examples/mpi_pi under mpirun with 1, 2, 3 and 5 ranks (oversubscribed), against
# the single-process teagen: the one-file outputs (raw, noise, sample, render frames) equal
# teagen's byte for byte, --per-rank files equal `teagen raw --key derived --device r`, the
# example prints the same estimate for every rank count, bad options (the example's too) give one
# line and exit 2 on every rank, and a rank that cannot write makes the run exit 1 with one line
# and no file.
#   bash tests/mpi_test.sh TEAGEN TEAGEN_MPI MPI_PI
# Prints "mpi: N passed, 0 failed" or fails at the first difference.
set -euo pipefail
teagen=${1:?usage: mpi_test.sh TEAGEN TEAGEN_MPI MPI_PI}
tmpi=${2:?usage: mpi_test.sh TEAGEN TEAGEN_MPI MPI_PI}
pi=${3:?usage: mpi_test.sh TEAGEN TEAGEN_MPI MPI_PI}
# Root may run mpirun here (CI containers); -q keeps mpirun's own banners out of stderr.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Under SANITIZE=1, AddressSanitizer still checks every access, but not leaks: Open MPI unloads
# its components before the leak check, so what they keep cannot be told from ours.
export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0
# Small collective rounds, so that small files take many (and shares end inside one).
export TEAGEN_MPI_CHUNK=64K
# Shared memory only: one host, and no time spent probing networks.
export OMPI_MCA_btl=self,vader
mpirun=(mpirun -q --oversubscribe)
# Each launch costs about a second here, so the cases share out the rank counts; raw, the one
# every other output is built like, runs under all of them.

passed=0
tmp=$(mktemp -d)
trap 'chmod -R u+w "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "mpi: $*" >&2; echo "mpi: $passed passed, 1 failed"; exit 1; }
ok() { passed=$((passed + 1)); }
# No temporary file of an output is left in the folder.
no_temps() {
  ! ls -a "${1:-.}" | grep -q '\.tmp\.' || fail "temporary files left: $(ls -a "${1:-.}")"
}

# ---- one file, equal to teagen's, for every rank count ----
# Sizes: under a block, odd, fewer blocks than ranks, several 4 MiB rounds with a tail.
same() { # RANKS ("1 2 3 5"), NAME, then teagen's arguments (the command and its options)
  local ranks=$1 name=$2 n
  shift 2
  "$teagen" "$@" -o "ref.$name" 2>/dev/null || fail "teagen $* failed"
  for n in $ranks; do
    "${mpirun[@]}" -n "$n" "$tmpi" "$@" -o "out.$name" || fail "-n $n teagen-mpi $* failed"
    cmp -s "ref.$name" "out.$name" || fail "-n $n teagen-mpi $*: differs from teagen"
    rm -f "out.$name"
  done
  rm -f "ref.$name"
  ok
}
same "1 2 3 5" 13.bin raw --bytes 13
same "2 5" 1001.bin raw --bytes 1001 --key derived --seed 42 --counter 0xfffffffffffffffe
same "2" big.bin raw --bytes 1048579 --rounds 6 --key 00112233445566778899aabbccddeeff
same "3" fbm.npy noise fbm --size 333x77
same "2" white.raw noise white --size 64x5 --z 2.5 --seed 3
same "5" grad.npy noise gradient --size 17x3 --period 4 --scale 0.25
same "3" normal.npy sample normal --count 12345 --type f32 --seed 7
same "2" int.raw sample integer --high 1000 --count 1001 --offset 5
same "2" npydata sample uniform --count 777 --format npy
no_temps

# ---- render: each frame as teagen's ----
if "$teagen" render --width 8 --height 8 -o probe.png 2>/dev/null; then
  "$teagen" render --frames 3 --width 48 --height 32 --step 0.2 -o ref.png
  for n in 2; do
    "${mpirun[@]}" -n "$n" "$tmpi" render --frames 3 --width 48 --height 32 --step 0.2 -o fr.png ||
      fail "-n $n render failed"
    for f in 0000 0001 0002; do
      cmp -s "ref_$f.png" "fr_$f.png" || fail "-n $n render: frame $f differs"
    done
    rm -f fr_*.png
  done
  ok
else
  echo "mpi: render skipped (built without Embree)"
fi

# ---- per-rank streams: the derived key of device index r ----
for n in 5; do
  "${mpirun[@]}" -n "$n" "$tmpi" raw --per-rank "pr$n-" --seed 9 --bytes 777 ||
    fail "-n $n --per-rank failed"
  for ((r = 0; r < n; r++)); do
    "$teagen" raw --key derived --device "$r" --seed 9 --bytes 777 -o want.bin
    cmp -s want.bin "pr$n-$r.bin" || fail "-n $n --per-rank: rank $r's file differs"
  done
done
ik=0123456789abcdef0123456789abcdef
"${mpirun[@]}" -n 2 "$tmpi" raw --per-rank ik- --key "$ik" --seed 5 --bytes 100
"$teagen" raw --key "$("$teagen" key --ik "$ik" --device 1 --seed 5)" --bytes 100 -o want.bin
cmp -s want.bin ik-1.bin || fail "--per-rank --key HEX: rank 1's file differs"
# --identity host: d0 = FNV-1a of "host:HOSTNAME:#LOCALRANK".
"${mpirun[@]}" -n 2 "$tmpi" raw --per-rank host- --identity host --seed 5 --bytes 64
d0=$(python3 -c 'import socket, sys
h = 2166136261
for c in ("host:%s:#1" % socket.gethostname()).encode():
    h = ((h ^ c) * 16777619) & 0xffffffff
print(h)')
"$teagen" raw --key derived --device "$d0" --seed 5 --bytes 64 -o want.bin
cmp -s want.bin host-1.bin || fail "--identity host: rank 1's file differs"
ok

# ---- the seed: drawn by rank 0, said once, used by every rank ----
"${mpirun[@]}" -n 3 "$tmpi" raw --key derived --bytes 4099 -o os.bin 2> seed.txt
[ "$(wc -l < seed.txt)" = 1 ] || fail "the OS seed: expected one note, got: $(cat seed.txt)"
seed=$(sed -n 's/.*repeat with --seed \([0-9]*\).*/\1/p' seed.txt)
"$teagen" raw --key derived --seed "$seed" --bytes 4099 -o want.bin
cmp -s want.bin os.bin || fail "the OS seed: the file is not that of seed $seed"
# A warning is said once, by rank 0, in teagen-mpi's name (width and height: two lines).
"${mpirun[@]}" -n 2 "$tmpi" noise gradient --size 8x8 --period 3 -o warn.npy 2> warn.txt
[ "$(grep -c '^teagen-mpi: warning: ' warn.txt)" = 2 ] && [ "$(wc -l < warn.txt)" = 2 ] ||
  fail "the tiling warning: expected two lines from rank 0, got: $(cat warn.txt)"
rm -f warn.npy
# Threads: the node's cores shared among its ranks (rank 0 takes the odd one), unbound ranks
# (mpirun binds up to two ranks to a core each by default, and then each runs one thread).
cores=$(nproc)
"${mpirun[@]}" --bind-to none -n 2 "$tmpi" raw --bytes 1K -o t.bin --stats 2> st.txt
grep -q "2 ranks x $((cores / 2 + cores % 2)) threads" st.txt ||
  fail "2 ranks on $cores cores: $(cat st.txt)"
ok

# ---- output safety: links written through, a failed run leaves the target as it was ----
echo old > real.bin
ln -s real.bin link.bin
"${mpirun[@]}" -n 3 "$tmpi" raw --bytes 5000 -o link.bin
[ -L link.bin ] || fail "the link was replaced"
"$teagen" raw --bytes 5000 -o want.bin
cmp -s want.bin real.bin || fail "the link's target does not hold the stream"
ok

# ---- the example: the same estimate for every rank count ----
want=$("${mpirun[@]}" -n 1 "$pi" 300000 7)
case $want in "pi ~ 3.1"*) ;; *) fail "mpi_pi printed '$want'" ;; esac
for n in 3 5; do
  got=$("${mpirun[@]}" -n "$n" "$pi" 300000 7)
  [ "$got" = "$want" ] || fail "mpi_pi -n $n: '$got', not '$want'"
done
# Bad arguments: one line, exit 2 on every rank, at once ("-5" once meant 2^64 - 5 points, a run
# without end; "x" a seed of 0).
for args in "-5" "abc" "0" "99999999999999999999999" "10 x" "10 4294967296" "1 2 3"; do
  rc=0
  # shellcheck disable=SC2086
  timeout 60 "${mpirun[@]}" -n 2 "$pi" $args > out.txt 2> err.txt || rc=$?
  [ "$rc" = 2 ] && [ "$(wc -l < err.txt)" = 1 ] && grep -q '^mpi_pi: usage: ' err.txt &&
    [ ! -s out.txt ] || fail "mpi_pi $args: exit $rc, $(cat err.txt)"
done
ok

# ---- bad input: exit 2 on every rank, one line ----
usage() { # expected exit code, then teagen-mpi's arguments
  local want=$1 rc=0
  shift
  "${mpirun[@]}" -n 2 "$tmpi" "$@" > out.txt 2> err.txt || rc=$?
  [ "$rc" = "$want" ] || fail "teagen-mpi $*: exit $rc, not $want ($(cat err.txt))"
  [ "$(wc -l < err.txt)" = 1 ] && grep -q '^teagen-mpi: ' err.txt ||
    fail "teagen-mpi $*: not one line: $(cat err.txt)"
}
TEAGEN_MPI_CHUNK=1K usage 2 raw --bytes 10 -o x.bin
TEANOISE_ISA=junk usage 2 raw --bytes 10 -o x.bin
for args in "raw --bytes 0 -o x.bin" "raw --bytes 10 -o -" \
            "raw --bytes 10 -o x.bin --backend opencl" "raw --bytes 10 --per-rank p --key fixed" \
            "noise fbm -o x.png" \
            "render --frames 2 --width 4 --height 4 --format png -o /dev/null"; do
  # shellcheck disable=SC2086
  usage 2 $args
done
[ ! -e x.bin ] && [ ! -e x.npy ] || fail "a refused run wrote a file"
ok

# ---- a rank that cannot write: exit 1 everywhere, one line, no file ----
# Rank 1's file is a folder:
mkdir -p per && mkdir per/q1.bin
usage 1 raw --bytes 100 --per-rank per/q
[ -z "$(ls per | grep -v '^q1.bin$')" ] || fail "--per-rank left files: $(ls per)"
no_temps per
# No folder for the target:
usage 1 raw --bytes 100 -o missing/x.bin
# (the tiling warning, kept until the file is open, does not join the error)
usage 1 noise gradient --size 8x8 --period 3 -o missing/x.npy
# Every rank limited to 32 KiB files: the ranks whose parts lie beyond cannot write them (over
# TCP: the limit would stop the shared-memory transport's own files too).
echo keep > kept.bin
rc=0
OMPI_MCA_btl=self,tcp "${mpirun[@]}" -n 3 \
  sh -c "trap '' XFSZ; ulimit -f 64; exec \"$tmpi\" raw --bytes 1M -o kept.bin" 2> err.txt || rc=$?
[ "$rc" = 1 ] && [ "$(wc -l < err.txt)" = 1 ] ||
  fail "a write beyond the file size limit: exit $rc, $(cat err.txt)"
[ "$(cat kept.bin)" = keep ] || fail "the failed run changed the target"
no_temps
ok

# A signal to mpirun reaches every rank: the temporary file goes, no target appears.
"${mpirun[@]}" -n 2 "$tmpi" raw --bytes 4G -o sig.bin 2>/dev/null &
pid=$!
sleep 1
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" != 0 ] || fail "the run ended before the signal (too fast to test?)"
[ ! -e sig.bin ] || fail "an interrupted run left its target"
no_temps
ok

echo "mpi: $passed passed, 0 failed"
