#!/usr/bin/env bash
# ns per contact-step of the scalar and batched paths (double), GCC and Clang,
# as docs/figures/step_cost.png. Minimum of 5 interleaved repetitions each.
# Usage: scripts/performance_figure.sh [gcc-build-dir] [clang-build-dir]
#   (Release builds with benchmarks; missing ones are configured and built here)
# GCC_MIN=file CLANG_MIN=file: draw from earlier scripts/bench_min.sh output
# instead (the numbers of a table in docs/performance.md, say).
set -euo pipefail
cd "$(dirname "$0")/.."
gcc_build=${1:-build-bench-gcc}
clang_build=${2:-build-bench-clang}
bash scripts/setup.sh gnuplot-nox
data=$(mktemp -d)
if [ -n "${GCC_MIN:-}" ] && [ -n "${CLANG_MIN:-}" ]; then
  cp "$GCC_MIN" "$data/gcc.txt"
  cp "$CLANG_MIN" "$data/clang.txt"
else
  for pair in "$gcc_build g++" "$clang_build clang++"; do
    set -- $pair
    [ -x "$1/bench/bondlaw_bench" ] || {
      CXX=$2 cmake -S . -B "$1" -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_TESTS=OFF >/dev/null
      cmake --build "$1" -j"$(nproc)" --target bondlaw_bench
    }
  done
  bash scripts/bench_min.sh "$gcc_build" '^step/.*/double/' 5 0.15 > "$data/gcc.txt"
  bash scripts/bench_min.sh "$clang_build" '^step/batched/.*/double/' 5 0.15 > "$data/clang.txt"
fi
# One row per case: label, scalar 1e6, batched 1e3, batched 1e6 (GCC), batched 1e3, 1e6 (Clang).
awk 'FNR == NR { clang[$1] = $3; next } { gcc[$1] = $3 }
  END {
    n = split("parallel_intact/full parallel_intact/minimal serial_intact/full serial_intact/minimal " \
              "unbonded_sliding/full unbonded_sliding/unbonded_only unbonded_sliding/minimal", cases, " ")
    for (i = 1; i <= n; i++) {
      c = cases[i]; label = c; gsub("_intact", "", label); gsub("unbonded_sliding", "unbonded", label)
      printf "\"%s\" %s %s %s %s %s\n", label, gcc["step/scalar/" c "/double/1000000"],
        gcc["step/batched/" c "/double/1000"], gcc["step/batched/" c "/double/1000000"],
        clang["step/batched/" c "/double/1000"], clang["step/batched/" c "/double/1000000"] } }' \
  "$data/clang.txt" "$data/gcc.txt" > "$data/step_cost.dat"
cat "$data/step_cost.dat"
gnuplot -e "data='$data/step_cost.dat'; out='docs/figures/step_cost.png'" tools/performance_figure.gp
echo "written docs/figures/step_cost.png"
