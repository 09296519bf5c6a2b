#!/usr/bin/env bash
# teagen-mpi raw on one machine (make bench-mpi): the stream's compute time with 1 and 2 ranks,
# and the MPI-IO write against teagen raw -o into the same folder, the same bytes. Compute and
# write are measured apart (--stats: the slowest rank's time in tn_fill_bytes and in
# MPI_File_write_at_all), because writes from several ranks into one file meet at its inode
# lock on a local file system. Each figure is the best of REPS runs; runs alternate, so the
# ratios come from the same minutes of a shared machine. Ranks are not bound (--bind-to none),
# so that one rank's threads may use every core.
# The 2-rank write is also timed with Open MPI's "individual" collective module (each rank
# writes its own part: the parts are contiguous, so the default two-phase exchange only adds a
# copy between the ranks on one machine).
#   bash bench/mpi_bench.sh TEAGEN TEAGEN_MPI     env: BYTES (1G), REPS (3), DIR (a folder on
#                                                 the file system to test; default /dev/shm,
#                                                 tmpfs, else /tmp)
set -euo pipefail
teagen=${1:?usage: mpi_bench.sh TEAGEN TEAGEN_MPI}
tmpi=${2:?usage: mpi_bench.sh TEAGEN TEAGEN_MPI}
bytes=${BYTES:-1G}
reps=${REPS:-3}
base=${DIR:-$([ -w /dev/shm ] && echo /dev/shm || echo /tmp)}
dir=$(mktemp -d "$base/mpi_bench.XXXXXX")
trap 'rm -rf "$dir"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
cores=$(nproc)

# "compute write all" seconds of one teagen-mpi run (its --stats line).
mpi_run() { # RANKS, then options
  local n=$1
  shift
  mpirun -q --oversubscribe --bind-to none -n "$n" "$tmpi" raw --bytes "$bytes" -o "$dir/mpi.bin" --stats "$@" \
    2>&1 >/dev/null |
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
min() { sort -g | head -1; }

declare -A best
keep() { # NAME VALUE: the smallest value seen
  if [ -z "${best[$1]:-}" ] || [ "$(echo "$2 < ${best[$1]}" | bc -l)" = 1 ]; then best[$1]=$2; fi
}
for ((i = 0; i < reps; i++)); do
  read -r c w a < <(mpi_run 1 --threads 1); keep c1t1 "$c"
  read -r c w a < <(mpi_run 2 --threads 1); keep c2t1 "$c"
  read -r c w a < <(mpi_run 1); keep c1 "$c"; keep w1 "$w"; keep a1 "$a"
  read -r c w a < <(mpi_run 2); keep c2 "$c"; keep w2d "$w"
  read -r c w a < <(OMPI_MCA_fcoll=individual mpi_run 2); keep w2i "$w"
  # teagen raw: into the file, and into /dev/null (its compute alone); the difference is its
  # write (and commit: sync and rename, as teagen-mpi's includes MPI_File_sync and the rename).
  keep tfile "$(secs "$teagen" raw --bytes "$bytes" --backend cpu -o "$dir/teagen.bin")"
  keep tnull "$(secs "$teagen" raw --bytes "$bytes" --backend cpu -o /dev/null)"
  cmp -s "$dir/teagen.bin" "$dir/mpi.bin" || { echo "mpi_bench: the files differ" >&2; exit 1; }
done
ratio() { printf '%.2f' "$(echo "$1 / $2" | bc -l)"; }
tw=$(echo "${best[tfile]} - ${best[tnull]}" | bc -l)
fs=$(df -T "$dir" | awk 'NR == 2 {print $2}')
echo "teagen-mpi raw --bytes $bytes, $cores cores, best of $reps, in $base ($fs)"
printf '  compute, 1 thread a rank:  1 rank %.3f s, 2 ranks %.3f s: %sx\n' \
  "${best[c1t1]}" "${best[c2t1]}" "$(ratio "${best[c1t1]}" "${best[c2t1]}")"
printf '  compute, the cores shared: 1 rank %.3f s (%d threads), 2 ranks %.3f s: %sx\n' \
  "${best[c1]}" "$cores" "${best[c2]}" "$(ratio "${best[c1]}" "${best[c2]}")"
# What a second core gives at all right now: threads in one process, the same runs.
printf '  control, 1 rank, %d threads against 1: %sx\n' "$cores" "$(ratio "${best[c1t1]}" "${best[c1]}")"
printf '  write (open, write_at_all, sync, close, rename): 1 rank %.3f s; 2 ranks %.3f s, %.3f s %s\n' \
  "${best[w1]}" "${best[w2d]}" "${best[w2i]}" "(fcoll individual)"
printf '  teagen raw -o: %.3f s in all, %.3f s to /dev/null: its write %.3f s\n' \
  "${best[tfile]}" "${best[tnull]}" "$tw"
printf '  MPI-IO write / teagen write (1 rank): %s; teagen-mpi / teagen in all: %s\n' \
  "$(ratio "${best[w1]}" "$tw")" "$(ratio "${best[a1]}" "${best[tfile]}")"
