#!/bin/bash
# run_stats.sh [OUT] - what `make stats` runs; everything lands in OUT (default results/stats):
#   table.md / table.csv    fixed key against derived keys, rounds 1..8, and the negative controls
#   noise_spectra.md        white-noise flatness and gradient noise against a 16-round reference
#   white_r4.* white_r8.* gradient_r4.*  single spectra: verdicts (.txt), profile (.csv, _profile.png),
#                           log spectrum (_spectrum.png)
#   anisotropy.md           the anisotropy (issue 15's measure), range and std of every noise kind
#   stdin_check.txt         teagen raw | tn_stats --stdin must equal the library source's numbers
#   summary.md              the two tables and the run time
set -euo pipefail
out=${1:-results/stats}
mkdir -p "$out"
start=$(date +%s)
teagen=cli/teagen

echo "== stream battery: fixed and derived keys, rounds 1..8, controls (about a minute)"
stats/tn_stats --table -v --streams 64 --words 1M --md "$out/table.md" --csv "$out/table.csv"

echo "== noise spectra: white-noise flatness, gradient noise against a reference"
stats/tn_spectrum --table --md "$out/noise_spectra.md"

for r in 4 8; do
    stats/tn_spectrum --kind white --rounds "$r" --csv "$out/white_r$r.csv" \
        --plot "$out/white_r${r}_profile.png" --png "$out/white_r${r}_spectrum.png" \
        > "$out/white_r$r.txt"
    cat "$out/white_r$r.txt"
done
stats/tn_spectrum --kind gradient --rounds 4 --csv "$out/gradient_r4.csv" \
    --plot "$out/gradient_r4_profile.png" --png "$out/gradient_r4_spectrum.png" \
    > "$out/gradient_r4.txt"
cat "$out/gradient_r4.txt"

echo "== anisotropy of every noise kind (4096^2 at scale 1/16; the goal for gradient noise: <= 1.08)"
stats/tn_aniso --md "$out/anisotropy.md"
cat "$out/anisotropy.md"

echo "== standard input: teagen raw (8 rounds, fixed key) against the library source"
"$teagen" raw --backend cpu --bytes 256M | stats/tn_stats --stdin --streams 64 --words 1M \
    > "$out/stdin_teagen.txt"
stats/tn_stats --streams 64 --words 1M > "$out/library_r8.txt"
if cmp -s <(tail -n +2 "$out/stdin_teagen.txt") <(tail -n +2 "$out/library_r8.txt"); then
    echo "stdin path: identical results for teagen raw and the library" | tee "$out/stdin_check.txt"
else
    echo "stdin path: teagen raw and the library DIFFER" | tee "$out/stdin_check.txt"
    exit 1
fi
cat "$out/stdin_teagen.txt"

end=$(date +%s)
{
    echo "# make stats results ($(date -u +%Y-%m-%d), $(git rev-parse --short HEAD 2>/dev/null || echo unknown))"
    echo
    cat "$out/table.md"
    echo
    cat "$out/noise_spectra.md"
    echo
    cat "$out/anisotropy.md"
    echo
    cat "$out/stdin_check.txt"
    echo
    echo "make stats took $((end - start)) s on $(nproc) cores."
} > "$out/summary.md"
echo "== wrote $out/summary.md ($((end - start)) s)"
