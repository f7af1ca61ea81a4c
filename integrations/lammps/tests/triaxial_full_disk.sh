#!/bin/bash
# in.cemented_triaxial's own records on a full disk: triaxial.txt, a dump of
# the bonds' states, a dump of the spheres and shear.in, each in turn a link
# to /dev/full (every write fails with ENOSPC), on 1 and 2 ranks. Required: the
# deck stops with a nonzero status and an error naming the file and "No space
# left on device". The same deck on a disk with room writes every one of
# them and ends with status 0. 300 spheres, 1 %, 1 % axial strain in 600 steps.
#   triaxial_full_disk.sh LMP_BONDLAW CEMENTED_TRIAXIAL DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 reference=$2 deck=$3 mpiexec=$4 work=$5
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
triaxial_packing "$reference" packing || exit 1
run=(-var dir packing -var content 1 -var strain 1 -var shear_steps 600 -var dump_every 200)

check lmp written 1 "$deck" "${run[@]}"
start=$(awk '/^consolidated at step/ { print $4 + 0 }' written/log.lammps)
[ -n "$start" ] || { echo "FAIL: written: no consolidation step in its log"; exit 1; }
bonds=bond_states.$((start + 200)).txt spheres=spheres.$((start + 400)).txt
written() {
  local file rows
  for file in triaxial.txt shear.in "$bonds" "$spheres"; do
    [ -s "written/$file" ] || { echo "written: no $file"; return 1; }
  done
  rows=$(grep -vc '^#' written/triaxial.txt)
  echo "written: triaxial.txt ($rows rows), shear.in, $bonds, $spheres"
  [ "$rows" = 4 ]
}
check written

# on_full_disk NAME RANKS FILE: the deck with NAME/FILE a link to /dev/full.
on_full_disk() {
  local name=$1 ranks=$2 file=$3
  mkdir -p "$name" && ln -s /dev/full "$name/$file" || return 1
  if lmp "$name" "$ranks" "$deck" "${run[@]}"; then
    echo "$name: status 0 with $file on a full disk"
    return 1
  fi
  expect_error "$name" "cannot write $name/$file: No space left on device"
}
check on_full_disk triaxial_full 1 triaxial.txt
check on_full_disk triaxial_full_2ranks 2 triaxial.txt
check on_full_disk bonds_full 1 "$bonds"
check on_full_disk bonds_full_2ranks 2 "$bonds"
check on_full_disk spheres_full 2 "$spheres"
check on_full_disk shear_in_full 1 shear.in
finish
