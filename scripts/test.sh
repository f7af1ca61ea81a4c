#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: gcc and clang with warnings
# as errors, then once more under AddressSanitizer + UndefinedBehaviorSanitizer.
# Usage: scripts/test.sh [build-root]   (default: build-test)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
root=${1:-build-test}
jobs=$(nproc)

run() {  # name, then extra cmake arguments
  local name=$1; shift
  echo "=== $name ==="
  cmake -S . -B "$root/$name" -DBONDLAW_WARNINGS_AS_ERRORS=ON -DBONDLAW_BUILD_EXAMPLES=ON "$@" >/dev/null
  cmake --build "$root/$name" -j"$jobs"
  ctest --test-dir "$root/$name" --output-on-failure -j"$jobs"
}

run gcc -DCMAKE_CXX_COMPILER=g++ -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_BENCHMARKS=ON
run clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_BENCHMARKS=ON
run sanitizers -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBONDLAW_SANITIZE=ON \
    -DBONDLAW_BUILD_BENCHMARKS=OFF
echo "all test configurations passed"
