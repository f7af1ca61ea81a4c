#!/usr/bin/env bash
# Runs the step benchmarks and prints ns per contact-step as a Markdown table.
# Usage: scripts/bench_table.sh [build-dir] [min-time-seconds]
set -euo pipefail
exe=${1:-build}/bench/bondlaw_bench
"$exe" --benchmark_filter='^step/' --benchmark_min_time="${2:-0.3}" --benchmark_format=csv 2>/dev/null |
  awk -F, 'NR > 1 && $1 ~ /^"step/ {
    gsub(/"/, "", $1); n = split($1, p, "/"); key = p[3] "/" p[4] "/" p[5]; col = p[2] "/" p[6];
    value[key, col] = sprintf("%.1f", $3 / p[6]); keys[key] = 1; cols[col] = 1 }
    END {
      printf "| case/features/scalar | scalar 1e3 | scalar 1e6 | batched 1e3 | batched 1e6 |\n|---|---|---|---|---|\n";
      for (k in keys) printf "| %s | %s | %s | %s | %s |\n", k, value[k, "scalar/1000"], value[k, "scalar/1000000"],
        value[k, "batched/1000"], value[k, "batched/1000000"] }' | sort
