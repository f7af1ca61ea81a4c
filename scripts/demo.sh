#!/usr/bin/env bash
# Sets up, builds and runs the demo: the cemented-sand triaxial example
# (uncemented, 1 % and 3 % bond content at 100 kPa, ~1 minute on 2 cores),
# with its plots, into demo-output/. Extra arguments go to cemented_triaxial.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh gnuplot-nox
cmake -S . -B build-demo -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_TESTS=OFF -DBONDLAW_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-demo -j"$(nproc)" --target bond_properties cemented_triaxial
./build-demo/examples/bond_properties | head -3
mkdir -p demo-output
./build-demo/examples/cemented_triaxial --out demo-output "$@"
gnuplot -e "dir='demo-output'" tools/triaxial_plots.gp
echo "plots: demo-output/triaxial_curves.png demo-output/breakage_statistics.png"
