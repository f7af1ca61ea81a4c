#!/usr/bin/env bash
# The paper's Section 4-6 studies with the reference integrator: each test
# of the list below at SPHERES spheres for every seed of SEEDS, on the dense
# (e0 = DENSE_E0) and loose (e0 = LOOSE_E0) samples. Resumable: a finished
# test (its directory holds `done`) is not rerun, a packing found is reused.
# Prints a progress line with the time left; at the end writes
# OUT/studies_summary.csv: per test and content, the mean and spread
# (max - min) over the seeds of peak q, initial stiffness, final q, p at the
# peak and the final stress ratio.
#
# Usage: scripts/studies.sh [OUT]       (default: studies-output)
#   SPHERES=5000 SEEDS="1 2 3" DENSE_E0=0.82 LOOSE_E0=0.91 SHEAR_STEPS=40000
#   ONLY="fig10 fig17"  (run only these tests)   EXE=path/to/cemented_triaxial
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-studies-output}
spheres=${SPHERES:-5000}
seeds=${SEEDS:-"1 2 3"}
dense=${DENSE_E0:-0.82}
loose=${LOOSE_E0:-0.91}
shear_steps=${SHEAR_STEPS:-40000}
if [ -z "${EXE:-}" ]; then
  bash scripts/setup.sh
  cmake -S . -B build-studies -DCMAKE_BUILD_TYPE=Release -DBONDLAW_BUILD_TESTS=OFF \
        -DBONDLAW_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-studies -j"$(nproc)" --target cemented_triaxial
  EXE=build-studies/examples/cemented_triaxial
fi
mkdir -p "$out"

# name | the paper's figure (no commas) | sample (dense or loose) | shear steps (times SHEAR_STEPS) |
# options (besides --spheres, --seed, --packing-friction, --shear-steps)
tests=$(cat <<'EOF'
fig10|10: bond content at 100 kPa to 32 %|dense|4|--contents 0,0.5,1,2,3 --axial-strain 32 --snapshots 1,5,15
basic|12-15 and 22: the basic set (1 %) the variants change|dense|1|--contents 1
fig12_eb_low|12: Eb/Ep 0.02|dense|1|--contents 1 --eb-over-ep 0.02
fig12_eb_high|12: Eb/Ep 0.2|dense|1|--contents 1 --eb-over-ep 0.2
fig13_sigma_c|13: sigma_c 40 MPa|dense|1|--contents 1 --sigma-c 40e6
fig14_sigma_t|13: sigma_t 3.5 MPa|dense|1|--contents 1 --sigma-t 3.5e6
fig15_m0_005|14: m0 0.05|dense|1|--contents 1 --m0 0.05 --snapshots 1,5
fig15_m0_0|14: m0 0|dense|1|--contents 1 --m0 0 --snapshots 1,5
fig15_w|15a-b: w 0.1|dense|1|--contents 1 --w 0.1
fig16_dense|16a and 18: dense at four confining stresses|dense|1|--contents 0,1,3 --confining 50e3,100e3,200e3,400e3
fig16_loose|16b: loose at four confining stresses|loose|1|--contents 0,1,3 --confining 50e3,100e3,200e3,400e3
fig17|17: unconfined compression|dense|1|--contents 0,1,3 --test unconfined
fig19_defects|19b: defects 0.3|dense|1|--contents 1 --defects 0.3 --confining 50e3,100e3,200e3,400e3
fig19_defects_05|19b: defects 0.5|dense|1|--contents 1 --defects 0.5 --confining 50e3,100e3,200e3,400e3
fig21|21: stress-dilatancy at 200 kPa (0.5 %) to 15 %|dense|2|--contents 0.5 --confining 200e3 --axial-strain 15
fig22|22: unbreakable from 1 %|dense|1|--contents 1 --unbreakable-from 1
EOF
)
all_tests=$tests
if [ -n "${ONLY:-}" ]; then
  tests=$(grep -E "^($(tr ' ' '|' <<<"$ONLY"))\|" <<<"$tests" || true)
  [ -n "$tests" ] || { echo "studies: no test named in ONLY='$ONLY'" >&2; exit 2; }
fi

# The packing friction that gives e0 for a seed, found once (--void-ratio) and kept in OUT/packing_<e0>_<seed>.
friction_for() {  # e0 seed -> friction on stdout
  local file="$out/packing_$1_$2"
  if [ ! -s "$file" ]; then
    local log="$out/packing_$1_$2.log"
    "$EXE" --spheres "$spheres" --seed "$2" --void-ratio "$1" --contents 0 --shear-steps 1 \
           --out "$out/packing_$1_$2.run" >"$log" 2>&1 ||
      { echo "studies: no packing for e0 = $1, seed $2:" >&2; tail -2 "$log" >&2; exit 1; }
    # The trial kept is the one whose void ratio the program then reports.
    local e
    e=$(sed -n 's/^packed at .* void ratio \([0-9.]*\).*/\1/p' "$log")
    awk -v e="$e" '/^  packing friction/ { f = $3; sub(":", "", f); v = $6; d = v - e; if (d < 0) d = -d;
                   if (best == "" || d < bestd) { best = f; bestd = d } } END { print best }' "$log" >"$file.tmp"
    [ -s "$file.tmp" ] || { echo "studies: could not read the packing friction from $log" >&2; exit 1; }
    mv "$file.tmp" "$file"
  fi
  cat "$file"
}

total=$(( $(grep -c . <<<"$tests") * $(wc -w <<<"$seeds") ))
done_now=0 started=$(date +%s) ran=0
while IFS='|' read -r name figure sample factor options; do
  for seed in $seeds; do
    done_now=$((done_now + 1))
    dir="$out/$name/seed$seed"
    if [ -f "$dir/done" ]; then echo "[$done_now/$total] $name seed $seed: done before"; continue; fi
    e0=$([ "$sample" = loose ] && echo "$loose" || echo "$dense")
    friction=$(friction_for "$e0" "$seed")
    mkdir -p "$dir"
    t0=$(date +%s)
    # shellcheck disable=SC2086
    "$EXE" --spheres "$spheres" --seed "$seed" --packing-friction "$friction" --shear-steps $((shear_steps * factor)) \
           $options --out "$dir" >"$dir/log.txt" 2>&1 ||
      { echo "studies: $name seed $seed failed:" >&2; tail -3 "$dir/log.txt" >&2; exit 1; }
    echo "$figure" >"$dir/figure"
    touch "$dir/done"
    ran=$((ran + 1))
    now=$(date +%s)
    left=$(( (now - started) * (total - done_now) / ran ))
    echo "[$done_now/$total] $name seed $seed ($figure, e0 $e0): $((now - t0)) s; about $((left / 60)) min left"
  done
done <<<"$tests"

# Mean and spread over the seeds, per test, content and confining stress (every finished test, ONLY or not).
summary="$out/studies_summary.csv"
{
  printf '%s' "test,figure,content_percent,confining_kPa,seeds,void_ratio_mean,peak_q_mean,peak_q_spread,"
  printf '%s\n' "initial_stiffness_mean,initial_stiffness_spread,final_q_mean,final_q_spread,p_at_peak_mean,final_q_over_p_mean"
  while IFS='|' read -r name figure sample factor options; do
    for seed in $seeds; do
      if [ -f "$out/$name/seed$seed/done" ]; then
        awk -F, -v t="$name" -v f="$figure" 'NR > 1 { print t "|" f "|" $0 }' "$out/$name/seed$seed/summary.csv"
      fi
    done
  done <<<"$all_tests" | awk -F'|' '
    { split($3, c, ","); key = $1 "," $2 "," c[2] "," c[3]; if (!(key in n)) order[++keys] = key
      n[key]++; e[key] += c[4]; p[key] += c[9]; s[key] += c[11]
      mean(key, "q", c[6]); mean(key, "k", c[7]); mean(key, "r", c[8]) }
    function mean(k, what, v) { sum[k, what] += v; if (!((k, what) in lo) || v < lo[k, what]) lo[k, what] = v
                                if (!((k, what) in hi) || v > hi[k, what]) hi[k, what] = v }
    END { for (i = 1; i <= keys; i++) { k = order[i]; m = n[k]
            printf "%s,%d,%.4f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.3f\n", k, m, e[k] / m, sum[k, "q"] / m,
                   hi[k, "q"] - lo[k, "q"], sum[k, "k"] / m, hi[k, "k"] - lo[k, "k"], sum[k, "r"] / m,
                   hi[k, "r"] - lo[k, "r"], p[k] / m, s[k] / m } }'
} >"$summary.tmp"
mv "$summary.tmp" "$summary"
echo "studies: $summary ($(($(wc -l <"$summary") - 1)) rows); each test's files under $out/<test>/seed<N>/"
