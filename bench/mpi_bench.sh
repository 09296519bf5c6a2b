#!/usr/bin/env bash
# teagen-mpi raw on one machine (make bench-mpi): the stream's compute time with 1 and 2 ranks,
# and the MPI-IO write against teagen raw -o into the same folder (DIR, the file system under
# test), the same bytes. Compute and write are measured apart (--stats: the slowest rank's time
# in tn_fill_bytes, and in creating and reserving the file, MPI_File_write_at_all, the sync,
# close and rename), because writes from several ranks into one file meet at its inode lock on
# a local file system. teagen's write is its run into the file less its run into /dev/null: the
# creation, the buffered writes, the fsync and the rename of tn_output_commit, so both sides
# count the same steps.
# Runs alternate (teagen first in even repetitions, teagen-mpi first in odd ones), so each
# repetition's ratio comes from the same minute of a shared machine; the ratios printed are the
# median of the repetitions' ratios, with their range. Every target is removed before its run
# and the disk given PAUSE seconds, so that no run pays for freeing an earlier run's file (its
# page cache, and on ext4 its extents) or for its writeback. Ranks are not bound (--bind-to
# none), so that one rank's threads may use every core.
# Two controls say what the file system makes of where the writes fall: teagen-mpi writes its
# 4 MiB rounds at 4 MiB boundaries, teagen's stdio writes fall 4 KiB off them (after the first);
# so plain dd from /dev/zero writes the same bytes in 4 MiB blocks at and 4 KiB off the
# boundaries, and one teagen-mpi rank runs with 4100 KiB rounds (TEAGEN_MPI_CHUNK=4100K).
#   bash bench/mpi_bench.sh TEAGEN TEAGEN_MPI    env: BYTES (1G), REPS (5), PAUSE (3, seconds),
#                                                DIR (a folder on the file system to test;
#                                                default /dev/shm, tmpfs, else /tmp)
set -euo pipefail
teagen=${1:?usage: mpi_bench.sh TEAGEN TEAGEN_MPI}
tmpi=${2:?usage: mpi_bench.sh TEAGEN TEAGEN_MPI}
bytes=${BYTES:-1G}
reps=${REPS:-5}
pause=${PAUSE:-3}
base=${DIR:-$([ -w /dev/shm ] && echo /dev/shm || echo /tmp)}
dir=$(mktemp -d "$base/mpi_bench.XXXXXX")
trap 'rm -rf "$dir"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
cores=$(nproc)
load() { cut -d' ' -f1-3 /proc/loadavg; }
load0=$(load)

# "compute write all" seconds of one teagen-mpi run (its --stats line), into a new file.
mpi_run() { # RANKS, then options
  local n=$1
  shift
  rm -f "$dir/mpi.bin"
  sleep "$pause"
  mpirun -q --oversubscribe --bind-to none -n "$n" "$tmpi" raw --bytes "$bytes" -o "$dir/mpi.bin" \
    --stats "$@" 2>&1 >/dev/null |
    sed -n 's/.*compute \([0-9.]*\) s, write \([0-9.]*\) s.*, \([0-9.]*\) s in all.*/\1 \2 \3/p'
}
# Seconds of a command.
secs() {
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
# teagen raw into a new file, and into /dev/null (its compute alone): "all null".
teagen_run() {
  local all
  rm -f "$dir/teagen.bin"
  sleep "$pause"
  all=$(secs "$teagen" raw --bytes "$bytes" --backend cpu -o "$dir/teagen.bin")
  echo "$all $(secs "$teagen" raw --bytes "$bytes" --backend cpu -o /dev/null)"
}
# dd of the same bytes from /dev/zero, 4 MiB blocks, at offset 0 or 4 KiB, synced: seconds.
dd_run() { # SEEK_BYTES
  rm -f "$dir/dd.bin"
  sleep "$pause"
  secs dd if=/dev/zero of="$dir/dd.bin" bs=4M count="$blocks4m" seek="$1" oflag=seek_bytes \
    conv=fsync status=none
}
blocks4m=$(( ($(numfmt --from=iec "$bytes") + (4 << 20) - 1) / (4 << 20) ))
div() { echo "$1 / $2" | bc -l; }
median() {
  sort -g | awk '{v[NR] = $1}
    END {print NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'
}
range() { sort -g | awk 'NR == 1 {lo = $1} {hi = $1} END {printf "%.2f-%.2f", lo, hi}'; }

declare -A col # NAME: one value per repetition, a line each
add() { col[$1]+="$2"$'\n'; }
echo "rep  teagen: all null write | 1 rank: compute write all | 2 ranks: compute write |" \
  "1 rank, 4100K rounds: write | dd: at, off | ratios"
for ((i = 0; i < reps; i++)); do
  if ((i % 2 == 0)); then read -r tall tnull < <(teagen_run); fi
  read -r c1 w1 a1 < <(mpi_run 1)
  read -r c2 w2 a2 < <(mpi_run 2)
  if ((i % 2 == 1)); then read -r tall tnull < <(teagen_run); fi
  cmp -s "$dir/teagen.bin" "$dir/mpi.bin" || { echo "mpi_bench: the files differ" >&2; exit 1; }
  read -r _ w1o _ < <(TEAGEN_MPI_CHUNK=4100K mpi_run 1)
  dda=$(dd_run 0)
  ddo=$(dd_run 4096)
  # Compute scaling, one thread a rank (no file of interest: compute only is read).
  read -r k1 _ _ < <(mpi_run 1 --threads 1)
  read -r k2 _ _ < <(mpi_run 2 --threads 1)
  tw=$(echo "$tall - $tnull" | bc -l)
  add tw "$tw"; add tall "$tall"; add w1 "$w1"; add a1 "$a1"; add w2 "$w2"; add c1 "$c1"
  add c2 "$c2"; add k1 "$k1"; add k2 "$k2"
  add r1 "$(div "$w1" "$tw")"; add r2 "$(div "$w2" "$tw")"; add ra "$(div "$a1" "$tall")"
  add rk "$(div "$k1" "$k2")"; add rt "$(div "$k1" "$c1")"
  add w1o "$w1o"; add r1o "$(div "$w1o" "$tw")"; add dda "$dda"; add ddo "$ddo"
  add rdd "$(div "$dda" "$ddo")"
  printf '%3d  %.3f %.3f %.3f | %.3f %.3f %.3f | %.3f %.3f | %.3f | %.3f %.3f | %.2f %.2f %.2f\n' \
    "$i" "$tall" "$tnull" "$tw" "$c1" "$w1" "$a1" "$c2" "$w2" "$w1o" "$dda" "$ddo" \
    "$(div "$w1" "$tw")" "$(div "$w2" "$tw")" "$(div "$w1o" "$tw")"
done
med() { printf '%s' "${col[$1]}" | median; }
rng() { printf '%s' "${col[$1]}" | range; }
fs=$(df -T "$dir" | awk 'NR == 2 {print $2}')
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
echo "teagen-mpi raw --bytes $bytes into $base ($fs), $cores cores ($cpu), $reps repetitions,"
echo "load average $load0 before, $(load) after; medians (each ratio's range over the repetitions)"
printf '  compute, 1 thread a rank:  1 rank %.3f s, 2 ranks %.3f s: %.2fx (%s)\n' \
  "$(med k1)" "$(med k2)" "$(med rk)" "$(rng rk)"
printf '  compute, the cores shared: 1 rank %.3f s (%d threads), 2 ranks %.3f s\n' \
  "$(med c1)" "$cores" "$(med c2)"
# What a second core gives at all right now: threads in one process, the same runs.
printf '  control, 1 rank, %d threads against 1: %.2fx (%s)\n' "$cores" "$(med rt)" "$(rng rt)"
printf '  write (create, reserve, write_at_all, sync, close, rename): 1 rank %.3f s,' "$(med w1)"
printf ' 2 ranks %.3f s\n' "$(med w2)"
printf '  teagen raw -o write (create, write, fsync, rename): %.3f s\n' "$(med tw)"
printf '  MPI-IO write / teagen write in %s: 1 rank %.2f (%s), 2 ranks %.2f (%s)\n' "$fs" \
  "$(med r1)" "$(rng r1)" "$(med r2)" "$(rng r2)"
printf '  teagen-mpi / teagen in all, 1 rank: %.2f (%s)\n' "$(med ra)" "$(rng ra)"
printf '  controls: 1 rank in 4100 KiB rounds (off the 4 MiB boundaries) %.3f s,' "$(med w1o)"
printf ' / teagen %.2f (%s);\n' "$(med r1o)" "$(rng r1o)"
printf '            dd 4 MiB blocks at the boundaries %.3f s, 4 KiB off %.3f s: %.2f (%s)\n' \
  "$(med dda)" "$(med ddo)" "$(med rdd)" "$(rng rdd)"
