#!/bin/bash
# run_dist_stats.sh [OUT] - what `make stats-dist` runs (part of `make stats`); into OUT
# (default results/stats):
#   dist_table.md     KS, Anderson-Darling, moments and tails of 10^8 normals and exponentials,
#                     chi-square of integers, fixed and derived keys, rounds 4..8
#   dist_accuracy.md  log, sqrt, sin, cos and normals against libm (every float input)
#   dist_normal.png, dist_exponential.png  histograms against the density (docs/img has copies)
# DIST_COUNT changes the values per draw (default 10^8).
set -euo pipefail
out=${1:-results/stats}
mkdir -p "$out"
start=$(date +%s)
echo "== distributions against their laws, ${DIST_COUNT:-100000000} values a draw (several minutes)"
stats/tn_dist_stats -v --count "${DIST_COUNT:-100000000}" --md "$out/dist_table.md" --figures "$out"
cat "$out/dist_table.md"
echo "== accuracy against libm: every float input, 10^8 samples of the doubles"
stats/tn_dist_accuracy --exhaustive --samples 100M --md "$out/dist_accuracy.md"
cat "$out/dist_accuracy.md"
echo "== distributions took $(( $(date +%s) - start )) s"
