#!/usr/bin/env bash
# ns per contact-step over interleaved repetitions: the minimum, then every
# run. On a shared, noisy machine the minimum is the number that repeats.
# Usage: scripts/bench_min.sh [build-dir] [filter-regex] [repetitions] [min-time-seconds]
set -euo pipefail
exe=${1:-build}/bench/bondlaw_bench
"$exe" --benchmark_filter="${2:-^step/}" --benchmark_repetitions="${3:-5}" --benchmark_min_time="${4:-0.2}" \
  --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=false --benchmark_format=csv 2>/dev/null |
  awk -F, 'NR > 1 && $1 ~ /^"step/ && $1 !~ /_(mean|median|stddev|cv)"$/ {
    gsub(/"/, "", $1); n = split($1, p, "/"); ns = $3 / p[n];
    if (!($1 in best) || ns < best[$1]) best[$1] = ns; all[$1] = all[$1] " " ns }
    END { for (k in best) printf "%-58s min %6.1f   runs%s\n", k, best[k], all[k] }' | sort
