#!/bin/bash
# in.cemented_triaxial refuses what it cannot do. A strain the box cannot
# take (outside (0, 90) %: 0, 90, 150, -1) or no number at all (abc, nan,
# 5x), and an unknown -var unconsolidated, stop before anything runs (no
# run in the log, no file written) with an error naming the variable, the
# value and its range. A consolidation unfinished after max_consolidation
# steps (10 steps to 1 MPa) stops with the three stresses reached and the
# target, before the shear stage; with -var unconsolidated continue it
# warns with them and shears. A consolidated run says so and shears.
# 300 spheres, 1 %, 400 shear steps.
#   triaxial_input.sh LMP_BONDLAW CEMENTED_TRIAXIAL DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 reference=$2 deck=$3 mpiexec=$4 work=$5
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
triaxial_packing "$reference" packing || exit 1
run=(-var dir packing -var content 1 -var shear_steps 400)  # the first -var of a name counts: strain given by each run

# refused NAME PATTERN -var ...: stops before any run and any file, naming the error.
refused() {
  local name=$1 pattern=$2
  shift 2
  if lmp "$name" 1 "$deck" "${run[@]}" "$@"; then
    echo "$name: ran"
    return 1
  fi
  expect_error "$name" "ERROR: $pattern" || return 1
  if grep -q "^Loop time" "$name/log.lammps" || [ -n "$(ls "$name" | grep -v -e '^log.lammps$' -e '^screen.txt$')" ]; then
    echo "$name: refused only after running: $(ls "$name" | tr '\n' ' ')"
    return 1
  fi
}
range='valid range: \(0, 90\) % axial strain'
check refused strain_150 "variable strain = 150 is out of range; $range" -var strain 150
check refused strain_90 "variable strain = 90 is out of range; $range" -var strain 90
check refused strain_0 "variable strain = 0 is out of range; $range" -var strain 0
check refused strain_negative "variable strain = -1 is out of range; $range" -var strain -1
check refused strain_abc "variable strain expects a number, got 'abc'; $range" -var strain abc
check refused strain_nan "variable strain expects a number, got 'nan'; $range" -var strain nan
check refused strain_5x "variable strain expects a number, got '5x'; $range" -var strain 5x
check refused unconsolidated_maybe "variable unconsolidated = 'maybe' is not one of \{stop, continue\}" \
  -var unconsolidated maybe
check refused continue_with_Data "variable continue_with = 'Data' is not one of \{restart, data\}" \
  -var continue_with Data
check refused history_off "variable history = 'off' is not one of \{yes, no\}" -var history off

# off_by NAME LINE_PATTERN: the three stresses of NAME's log line, each more than 1 % off 1e6 Pa.
off_by() {
  grep -h "$2" "$1/log.lammps" | head -n 1 | awk -v name="$1" '{
    for (i = 1; i < NF; ++i) if ($i == "stresses") { x = $(i + 1); y = $(i + 2); z = $(i + 3) }
    off = 0; for (k = 1; k <= 3; ++k) { s = k == 1 ? x : k == 2 ? y : z; d = s / 1e6 - 1; if (d < 0) d = -d; if (d > off) off = d }
    printf "%s: stresses %s %s %s Pa, up to %.1f %% off the target\n", name, x, y, z, 100 * off
    found = 1; exit !(x > 0 && y > 0 && z > 0 && off > 0.01) }
    END { if (!found) { print name ": no stresses"; exit 1 } }'
}
unfinished=(-var strain 0.5 -var max_consolidation 10 -var confining 1e6)
stopped_unfinished() {
  if lmp unfinished 1 "$deck" "${run[@]}" "${unfinished[@]}"; then
    echo "unfinished: sheared"
    return 1
  fi
  expect_error unfinished "ERROR: not consolidated in max_consolidation = 10 steps: stresses .* Pa at step 10, the target 1e6 Pa" &&
    off_by unfinished "^ERROR: not consolidated" && [ ! -e unfinished/triaxial.txt ]
}
check stopped_unfinished
check lmp unfinished_continue 1 "$deck" "${run[@]}" "${unfinished[@]}" -var unconsolidated continue
check grep -q "^WARNING: not consolidated in max_consolidation = 10 steps: .*shearing as asked" unfinished_continue/log.lammps
check off_by unfinished_continue "^WARNING: not consolidated"
check test "$(grep -vc '^#' unfinished_continue/triaxial.txt 2>/dev/null)" = 2  # steps 200 and 400

check lmp consolidated 1 "$deck" "${run[@]}" -var strain 0.5
check grep -q "^consolidated at step" consolidated/log.lammps
check test "$(grep -Ec "^(WARNING|ERROR): not consolidated" consolidated/log.lammps)" = 0
finish
