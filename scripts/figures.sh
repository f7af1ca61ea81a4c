#!/usr/bin/env bash
# Regenerates the PNG figures under docs/figures from the library itself.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh gnuplot-nox
cmake -S . -B build-figures -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_TESTS=OFF -DBONDLAW_BUILD_BENCHMARKS=OFF \
      -DBONDLAW_BUILD_TOOLS=ON >/dev/null
cmake --build build-figures -j"$(nproc)" --target formula_figures
data=build-figures/figure-data
mkdir -p "$data" docs/figures
./build-figures/tools/formula_figures "$data"
gnuplot -e "data='$data'; out='docs/figures'" tools/formula_figures.gp
echo "figures written to docs/figures"
