#!/usr/bin/env bash
# Instructions per contact-step of the scalar step, by callgrind (repeatable).
# Usage: scripts/count_instructions.sh [build-dir]   (needs bench/step_instructions built)
set -euo pipefail
exe=${1:-build}/bench/step_instructions
contacts=1000
count() {  # case features scalar sweeps -> Ir
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$exe" --case "$1" --features "$2" --scalar "$3" \
    --contacts $contacts --sweeps "$4" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
printf "%-18s %-14s %-7s %s\n" case features scalar instructions/contact-step
for scalar in double float; do
  for c in unbonded_sliding parallel_intact serial_intact; do
    for f in full energy minimal $([ $c = unbonded_sliding ] && echo unbonded_only || echo bond_share); do
      base=$(count $c $f $scalar 2)
      more=$(count $c $f $scalar 12)
      printf "%-18s %-14s %-7s %s\n" $c $f $scalar $(( (more - base) / (contacts * 10) ))
    done
  done
done
