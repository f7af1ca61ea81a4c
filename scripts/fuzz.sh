#!/usr/bin/env bash
# Builds the libFuzzer target and fuzzes the contact step for a fixed time.
# Usage: scripts/fuzz.sh [build-dir] [seconds]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
dir=${1:-build-fuzz}
seconds=${2:-60}
cmake -S . -B "$dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBONDLAW_BUILD_FUZZERS=ON \
      -DBONDLAW_BUILD_BENCHMARKS=OFF -DBONDLAW_BUILD_EXAMPLES=OFF -DBONDLAW_BUILD_TOOLS=OFF >/dev/null
cmake --build "$dir" -j"$(nproc)" --target fuzz_step
work="$dir/corpus"
rm -rf "$work" && mkdir -p "$work" && cp fuzz/corpus/* "$work"/
echo "=== fuzzing the step for ${seconds} s ==="
rc=0
"$dir/fuzz/fuzz_step" -max_total_time="$seconds" -print_final_stats=1 "$work" >"$dir/fuzz.log" 2>&1 || rc=$?
grep -E "^stat::|^Done|ERROR|invariant|SUMMARY" "$dir/fuzz.log" || true
if [ "$rc" -ne 0 ]; then
  tail -40 "$dir/fuzz.log"
  echo "fuzzing found a failure (exit $rc); the crashing input is in $(pwd)"
fi
exit "$rc"
