#!/usr/bin/env bash
# The demo's configuration (cemented_triaxial's defaults: 500 spheres,
# uncemented, 1 % and 3 % at 100 kPa) on seeds 1-8, into docs/demo/seed<N>/
# (summary.csv, the curves gzipped, seed 1's breakage records too, the
# progress log): the runs the demo's expected ranges (docs/demo/ranges.csv),
# the docs' demo numbers and figures come from (tools/demo_report.py,
# tools/triaxial_plots.gp). One run at a time, as the demo runs (its
# OpenMP threads on every core: two at once would oversubscribe them and
# time nothing real); a seed whose summary.csv exists is not run again.
# Usage: scripts/demo_seeds.sh [PROGRAM] [SEEDS...]   (default: build/examples/cemented_triaxial, 1-8)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/examples/cemented_triaxial}
shift || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4 5 6 7 8)
run_seed() {
  local dir=docs/demo/seed$1
  [ -f "$dir/summary.csv" ] && { echo "seed $1: done before"; return; }
  mkdir -p "$dir"
  local start=$SECONDS
  "$exe" --seed "$1" --out "$dir" >"$dir/results.txt" 2>"$dir/progress.txt"
  echo "$((SECONDS - start))" >"$dir/seconds"
  [ "$1" = 1 ] || rm -f "$dir"/breakage_*.csv  # 0.1 MB a seed: seed 1's kept for the figures
  gzip -nf "$dir"/triaxial_*.csv
  [ "$1" != 1 ] || gzip -nf "$dir"/breakage_*.csv
  echo "seed $1: $((SECONDS - start)) s"
}
for seed in "${seeds[@]}"; do run_seed "$seed"; done
python3 tools/demo_report.py ranges docs/demo
python3 tools/demo_report.py docs docs/demo
# The docs' figures of the demo (docs/validation.md) from seed 1.
plots=$(mktemp -d)
for f in docs/demo/seed1/*.csv.gz; do gunzip -c "$f" >"$plots/$(basename "$f" .gz)"; done
cp docs/demo/seed1/summary.csv "$plots/"
gnuplot -e "dir='$plots'" tools/triaxial_plots.gp
cp "$plots"/triaxial_curves.png "$plots"/breakage_statistics.png "$plots"/energy_budget.png docs/figures/
rm -rf "$plots"
echo "docs/demo: ranges, the docs' numbers and docs/figures/{triaxial_curves,breakage_statistics,energy_budget}.png"
