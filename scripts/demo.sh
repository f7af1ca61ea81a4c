#!/usr/bin/env bash
# Sets up, builds and runs the demo: bond stiffnesses and strengths of the
# paper's basic parameter set.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build-demo -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_TESTS=OFF -DBONDLAW_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-demo -j"$(nproc)" --target bond_properties
./build-demo/examples/bond_properties "$@"
