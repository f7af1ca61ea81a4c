#!/bin/bash
# in.cemented_triaxial continued from a data file and its state file
# (write_data writes DATA.state: the bonds' states, the bond style's
# settings and the walls' positions, speeds and controls; -var continue_with
# data reads them) against the continuation from a restart file of the same
# step: 300 spheres, 3 %, 2 % axial strain in 4000 steps, the shear stage
# stopped half way by write_restart and write_data, on 1 and on 2 ranks, with
# what LAMMPS continues exactly (pair granular without history, no atom
# sorting, neighbour lists rebuilt every step). 1 -> 1: triaxial.txt and
# events.txt the same bytes as the restart continuation's and one
# uninterrupted run's; 1 -> 2 and 2 -> 1 against the restart continuation
# on the same ranks: the rows within 1e-6 (measured: the same bytes at
# their 10 digits), the same breakages for 600 steps (then the ranks' sums,
# ordered differently, reach the cascade: as triaxial.sh's restarts).
#   state_triaxial.sh LMP_BONDLAW CEMENTED_TRIAXIAL DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 reference=$2 deck=$3 mpiexec=$4 work=$5
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
triaxial_packing "$reference" packing || exit 1

run=("${triaxial_exact[@]}")
with_runs "$deck" first.in 'run $(v_shear_end-2000) upto
write_restart ${out}/restart.$(step)
write_data ${out}/data.$(step)
run ${shear_end} upto' || exit 1
check lmp one_run 1 "$deck" "${run[@]}"
for ranks in 1 2; do
  check lmp first_$ranks $ranks first.in "${run[@]}"
  check grep -q "write_data: first_$ranks/data.4000.state: [0-9]* bonds .*, fix walls" first_$ranks/log.lammps
done
# The step between the two runs of first.in: write_data there changes nothing.
check cmp first_1/triaxial.txt one_run/triaxial.txt

# continued NAME FROM RANKS restart|data: into a copy of first_FROM (its records continued at step 4000).
continued() {
  rm -rf "$1" && cp -r "first_$2" "$1" || return 1
  lmp "$1" "$3" "$deck" "${run[@]}" -var continue_from 4000 -var continue_with "$4"
}
# same_rows A B TOLERANCE: the rows' q within TOLERANCE, relative; the events the same.
same_rows() {
  awk -v tol="$3" -v name="$2" '
    FNR == NR { if ($1 !~ /^#/) q[$1] = $3; next }
    $1 !~ /^#/ { n++; if (!($1 in q)) { bad = 1; next }; d = ($3 - q[$1]) / q[$1]; if (d < 0) d = -d; if (d > worst) worst = d }
    END { printf "%s: %d rows within %.2e of the reference (allowed %s)\n", name, n, worst, tol
          exit bad || n < 10 || worst > tol }' "$1/triaxial.txt" "$2/triaxial.txt"
}
# early_events A B LAST: the breakages up to step LAST (steps, atoms, modes) the same.
early_events() {
  local a b
  a=$(awk -v last="$3" 'NR > 1 && $1 <= last { print $1, $2, $3, $4, $5 }' "$1/events.txt")
  b=$(awk -v last="$3" 'NR > 1 && $1 <= last { print $1, $2, $3, $4, $5 }' "$2/events.txt")
  echo "$2: $(printf '%s\n' "$b" | grep -c .) breakages up to step $3, the same as $1's: $([ "$a" = "$b" ] && echo yes || echo NO)"
  [ "$a" = "$b" ]
}
for pair in "1 1" "1 2" "2 1"; do
  set -- $pair
  check continued restart_$1_$2 "$1" "$2" restart
  check continued data_$1_$2 "$1" "$2" data
  check grep -q "bondlaw/read_state: data_$1_$2/data.4000.state: [0-9]* bonds .* of step 4000, fix walls" \
    data_$1_$2/log.lammps
  check same_rows restart_$1_$2 data_$1_$2 1e-6
  check early_events restart_$1_$2 data_$1_$2 4600
  cmp -s restart_$1_$2/triaxial.txt data_$1_$2/triaxial.txt && echo "data_$1_$2: triaxial.txt the same bytes"
done
# A state file whose walls' values are edited (fix bondlaw/walls' restart values: their count, then xlo
# xhi ... ): refused naming the value, as the deck's fix_modify refuses it.
edited() {  # NAME FIELD VALUE PATTERN
  rm -rf "$1" && cp -r first_1 "$1" || return 1
  awk -v f="$2" -v v="$3" '$1 == "fix" && $3 == "bondlaw/walls" { $f = v } { print }' first_1/data.4000.state \
    >"$1/data.4000.state"
  if lmp "$1" 1 "$deck" "${run[@]}" -var continue_from 4000 -var continue_with data; then
    echo "FAIL: $1: the edited state file was read"
    return 1
  fi
  expect_error "$1" "$4"
}
check edited walls_control 15 7 "restart value x control = 7 is out of range; valid range: 0 \(hold\), 1 \(stress\)"
check edited walls_inverted 6 1 "restart value xhi = .* is out of range; valid range: above xlo = 1"
check edited walls_count 5 21 "restart values are of another layout \(21 values, this build keeps 22\)"
check cmp data_1_1/triaxial.txt restart_1_1/triaxial.txt
check cmp data_1_1/events.txt restart_1_1/events.txt
check cmp data_1_1/triaxial.txt one_run/triaxial.txt
check cmp data_1_1/events.txt one_run/events.txt
finish
