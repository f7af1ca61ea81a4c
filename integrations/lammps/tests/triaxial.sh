#!/bin/bash
# in.cemented_triaxial against examples/cemented_triaxial on the same
# packing (cemented_triaxial --lammps-packing), shortened: 300 spheres,
# uncemented and 3 %, 100 kPa, 2 % axial strain in 6000 steps, each at the
# time step the reference used. Required: the same bonds formed, the same
# ordering of the contents, peak q within 10 % and the initial stiffness
# (secant at 0.2 % axial strain) within 15 % of the reference's, on 1 and 2
# ranks; the lateral walls within 1.5 % of 100 kPa after the first 0.1 % of
# axial strain (fix bondlaw/walls' servo, as the reference's; 1.5 %: at this
# loading rate, 1.7 times cemented_triaxial's default, the brittle 3 % sample
# takes its post-peak drop to 1.06 % in the reference); the shear stage split in two runs continues as one, bit for bit
# (pair granular without history, no atom sorting, neighbour lists rebuilt
# every step: what LAMMPS itself continues exactly), and so does a restart;
# the pictures' dumps; bad input to the fixes stops with its message.
#   triaxial.sh LMP_BONDLAW CEMENTED_TRIAXIAL DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 reference=$2 deck=$3 mpiexec=$4 work=$5
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

"$reference" --spheres 300 --contents 0,3 --axial-strain 2 --shear-steps 6000 --lammps-packing packing --out ref \
  >ref.txt 2>&1 || { cat ref.txt; echo "FAIL: cemented_triaxial"; exit 1; }
dt_uncemented=$(awk '/time step/ { if (++n == 1) print $3 }' ref.txt)
dt_cemented=$(awk '/time step/ { if (++n == 2) print $3 }' ref.txt)
reference_bonds=$(awk '/bond content 3.00 %/ { print $(NF - 1) }' ref.txt)
shear=(-var dir packing -var strain 2 -var shear_steps 6000)

check lmp uncemented 1 "$deck" "${shear[@]}" -var content 0 -var dt "$dt_uncemented"
check lmp cemented 1 "$deck" "${shear[@]}" -var content 3 -var dt "$dt_cemented" -var dump_every 3000
check lmp cemented_2ranks 2 "$deck" "${shear[@]}" -var content 3 -var dt "$dt_cemented"

# peak_and_stiffness FILE KIND: "peak stiffness" [Pa]: the largest q and the secant q/ea at ea = 0.2 %,
# interpolated between rows (KIND csv: cemented_triaxial's; txt: the deck's step ea q ...; q in kPa in both).
peak_and_stiffness() {
  awk -v kind="$2" '
    kind == "csv" { if (FNR == 1) next; split($0, c, ","); ea = c[1]; q = 1e3 * c[2] }
    kind == "txt" { if ($1 ~ /^#/) next; ea = $2; q = 1e3 * $3 }
    { if (q > peak) peak = q
      if (k == "" && ea >= 0.002 && last_ea != "") k = (last_q + (q - last_q) * (0.002 - last_ea) / (ea - last_ea)) / 0.002
      last_ea = ea; last_q = q }
    END { printf "%.10g %.10g\n", peak, k }' "$1"
}

# agrees NAME REFERENCE_CSV LAMMPS_TXT: peak within 10 %, stiffness within 15 %.
agrees() {
  local name=$1 ref lmp
  ref=$(peak_and_stiffness "$2" csv) lmp=$(peak_and_stiffness "$3" txt)
  awk -v name="$name" -v r="$ref" -v l="$lmp" 'BEGIN {
    split(r, a, " "); split(l, b, " ")
    dp = b[1] / a[1] - 1; dk = b[2] / a[2] - 1
    printf "%s: peak q %.1f kPa against %.1f (%+.2f %%, allowed 10 %%), stiffness %.1f MPa against %.1f (%+.2f %%, allowed 15 %%)\n",
           name, b[1] / 1e3, a[1] / 1e3, 100 * dp, b[2] / 1e6, a[2] / 1e6, 100 * dk
    exit !(a[1] > 0 && a[2] > 0 && dp * dp < 0.01 && dk * dk < 0.0225) }'
}
check agrees uncemented ref/triaxial_0pct.csv uncemented/triaxial.txt
check agrees cemented ref/triaxial_3pct.csv cemented/triaxial.txt
check agrees "cemented, 2 ranks" ref/triaxial_3pct.csv cemented_2ranks/triaxial.txt

# holds FILE KIND: every row after the first 0.1 % of axial strain has sigma_x and sigma_y within 1.5 % of
# 100 kPa (KIND csv: the reference's sigma_x_kPa, sigma_y_kPa, found by name; txt: the deck's columns 7, 8).
holds() {
  awk -v kind="$2" -v name="$1" '
    kind == "csv" && FNR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    kind == "csv" { ea = $1; sx = 1e3 * $col["sigma_x_kPa"]; sy = 1e3 * $col["sigma_y_kPa"] }
    kind == "txt" { if ($1 ~ /^#/) next; ea = $2; sx = 1e3 * $7; sy = 1e3 * $8 }
    ea >= 0.001 { n++; for (k = 0; k < 2; ++k) { d = (k ? sy : sx) / 1e5 - 1; if (d < 0) d = -d; if (d > worst) worst = d } }
    END { printf "%s: lateral stresses within %.2f %% of 100 kPa over %d rows (allowed 1.5 %%)\n", name, 100 * worst, n
          exit n < 20 || worst >= 0.015 }' FS="$([ "$2" = csv ] && echo , || echo ' ')" "$1"
}
check holds ref/triaxial_0pct.csv csv
check holds ref/triaxial_3pct.csv csv
check holds uncemented/triaxial.txt txt
check holds cemented/triaxial.txt txt
check holds cemented_2ranks/triaxial.txt txt

# ordered: the cemented peak above the uncemented one, in LAMMPS as in the reference.
ordered() {
  local u c
  u=$(peak_and_stiffness uncemented/triaxial.txt txt | cut -d' ' -f1)
  c=$(peak_and_stiffness cemented/triaxial.txt txt | cut -d' ' -f1)
  echo "peaks in LAMMPS: uncemented $u Pa, 3 % $c Pa"
  awk -v u="$u" -v c="$c" 'BEGIN { exit !(c > 1.5 * u) }'
}
check ordered

# The same bonds: bondlaw/cement's count against the reference's, on 1 and 2 ranks.
same_bond_count() {
  local log=$1 added
  added=$(awk '/^bondlaw\/cement:/ { for (i = 1; i < NF; ++i) if ($(i + 1) == "bonds" && $(i + 2) == "added") print $i }' "$log")
  echo "$log: $added bonds added, the reference $reference_bonds"
  [ -n "$added" ] && [ "$added" = "$reference_bonds" ]
}
check same_bond_count cemented/log.lammps
check same_bond_count cemented_2ranks/log.lammps

# The uncemented test: no bonds at all (the bond style on an empty bond list), no breakage.
no_breakage() {
  echo "uncemented: broken fraction $(tail -n 1 uncemented/triaxial.txt | cut -d' ' -f6), $(($(wc -l <uncemented/events.txt) - 1)) events"
  [ "$(tail -n 1 uncemented/triaxial.txt | cut -d' ' -f6)" = 0 ] && [ "$(wc -l <uncemented/events.txt)" = 1 ]
}
check no_breakage

# Pictures: the dumps of the shear stage hold the intact bonds' rows and every sphere.
dumps() {
  local bonds=cemented/bond_states.6000.txt spheres=cemented/spheres.6000.txt rows atoms
  rows=$(awk '/ITEM: NUMBER OF ENTRIES/ { getline; print }' "$bonds" 2>/dev/null)
  atoms=$(awk '/ITEM: NUMBER OF ATOMS/ { getline; print }' "$spheres" 2>/dev/null)
  echo "dumps at step 6000: ${rows:-no} bond rows of $reference_bonds bonds, ${atoms:-no} spheres"
  [ -n "$rows" ] && [ "$rows" -gt 0 ] && [ "$rows" -lt "$reference_bonds" ] && [ "$atoms" = 300 ]
}
check dumps

# Several runs: the shear stage in two runs against one.
with_runs "$deck" split.in "run 3000
run 3000" || exit 1
exact=(-var history no -var sort no -var every 1 -var check no -var content 3 -var dt "$dt_cemented")
check lmp one_run 1 "$deck" "${shear[@]}" "${exact[@]}"
check lmp two_runs 1 split.in "${shear[@]}" "${exact[@]}"
same_rows() {  # the rows of one step are the same (the second run's setup row aside)
  awk 'FNR == NR { if (!($1 in a)) a[$1] = $0; next }
       !($1 in seen) { seen[$1] = 1; n++; if (a[$1] != $0) { bad++; if (bad == 1) print "differs: " $0 " / " a[$1] } }
       END { printf "two runs against one: %d rows, %d differ\n", n, bad; exit bad > 0 || n < 30 }' \
    one_run/triaxial.txt two_runs/triaxial.txt
}
check same_rows
check cmp one_run/events.txt two_runs/events.txt

# Restarts: restart files during the shear stage, the stage continued from the one at step 6000 (of 8000):
# on 2 ranks within 1e-6 of one run over the first 600 steps (the sums over ranks round differently), on
# 1 rank every row and event of one run bit for bit (the events file continued where the restart names it).
check lmp restarted 1 "$deck" "${shear[@]}" "${exact[@]}" -var restart_every 3000
check cmp restarted/triaxial.txt one_run/triaxial.txt
# continued_rows NAME TOLERANCE LAST_STEP: NAME/triaxial.txt's rows after its setup row against one run's.
continued_rows() {
  grep -v '^#' "$1/triaxial.txt" | tail -n +2 | awk -v tol="$2" -v last="$3" -v name="$1" '
    FNR == NR { if ($1 !~ /^#/) q[$1] = $3; next }
    $1 <= last { n++; d = ($3 - q[$1]) / q[$1]; if (d < 0) d = -d; if (d > worst) worst = d }
    END { printf "%s: %d rows up to step %d within %.2e of one run (allowed %s)\n", name, n, last, worst, tol
          exit n < 3 || worst > tol }' one_run/triaxial.txt -
}
check lmp continued_2ranks 2 "$deck" "${shear[@]}" "${exact[@]}" -var restart_dir restarted -var continue_from 6000
check continued_rows continued_2ranks 1e-6 6600
check lmp continued 1 "$deck" "${shear[@]}" "${exact[@]}" -var restart_dir restarted -var continue_from 6000
check continued_rows continued 0 8000
check cmp restarted/events.txt one_run/events.txt

# Bad input: DECK with SED applied stops with PATTERN.
refused() {
  local name=$1 edit=$2 pattern=$3
  sed "$edit" "$deck" >"$name.in"
  if lmp "$name" 1 "$name.in" "${shear[@]}" -var content 0; then
    echo "FAIL: $name ran"
    return 1
  fi
  expect_error "$name" "$pattern"
}
check refused zhi_missing 's/ zhi ${zhi}//' "fix bondlaw/walls: the wall position zhi is missing"
check refused walls_inverted 's/xhi ${xhi}/xhi 0/' "fix bondlaw/walls: xlo = .* must be below xhi = 0"
check refused gain 's/youngs ${youngs}/youngs ${youngs} gain 2/' "fix bondlaw/walls: gain = 2 is invalid; valid range: \(0, 1\]"
check refused youngs_nan 's/youngs ${youngs}/youngs nan/' "fix bondlaw/walls: youngs expects a finite number, got 'nan'"
check refused stress_negative 's/x stress ${confining}/x stress -1/' \
  "fix_modify walls x: stress = -1 is invalid; valid range: \[0, inf\) Pa"
check refused control_unknown 's/z speed ${speed}/z pull 1/' "fix_modify walls z: unknown control 'pull'"
check refused damping 's/damping ${damping}/damping 1/' "fix bondlaw/leapfrog: damping = 1 is invalid; valid range: \[0, 1\)"
finish
