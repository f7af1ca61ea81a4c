#!/usr/bin/env bash
# Sets up, builds and runs the demo: the cemented-sand triaxial example
# (uncemented, 1 % and 3 % bond content at 100 kPa, 500 spheres, seed 1),
# with its plots, into demo-output/; then its results against the range of
# the same configuration on seeds 1-8 (docs/demo/ranges.csv): each number
# inside that range or not. The first call installs the packages and builds
# (a few minutes); the run itself takes seconds (README). Progress goes to
# standard error, the results table to standard output. Extra arguments go
# to cemented_triaxial (the comparison is then only a guide).
# Every step's failure stops the script with a nonzero status (a full disk
# included: the programs check their writes, the plots are checked here).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh gnuplot-nox
cmake -S . -B build-demo -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_TESTS=OFF -DBONDLAW_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-demo -j"$(nproc)" --target bond_properties cemented_triaxial
mkdir -p demo-output
./build-demo/examples/bond_properties >demo-output/bond_properties.txt
head -3 demo-output/bond_properties.txt
./build-demo/examples/cemented_triaxial --out demo-output "$@" >demo-output/results.csv
gnuplot -e "dir='demo-output'" tools/triaxial_plots.gp
for png in demo-output/triaxial_curves.png demo-output/breakage_statistics.png demo-output/energy_budget.png; do
  [ -s "$png" ] || { echo "demo: $png was not written" >&2; exit 1; }
done
echo
echo "results (demo-output/results.csv; the curves: demo-output/triaxial_<content>pct.csv):"
column -s, -t demo-output/results.csv 2>/dev/null || cat demo-output/results.csv
echo
echo "against the same configuration on seeds 1-8 (docs/demo):"
python3 tools/demo_report.py check demo-output docs/demo/ranges.csv
echo "plots: demo-output/triaxial_curves.png demo-output/breakage_statistics.png demo-output/energy_budget.png"
