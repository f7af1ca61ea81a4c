#!/bin/bash
# A run continued from a restart file carries on as the uninterrupted run
# would, and nothing already written is lost. The cemented sample without
# pair granular history or viscous damping (LAMMPS's own styles do not
# continue exactly; runs.sh), pulled 4000 steps in one run against
# 2000 + 2000 through a restart file:
#   1 -> 2 ranks: the periodic `restart N` file, the bond style not issued
#      again (its settings, with non-default ones, and file names come from
#      the restart file; the events file is appended to);
#   2 -> 1 ranks: the write_restart command;
#   the bond style issued again with the events file of a longer run: the
#      events after the restart step are dropped and written again, once.
# Each against the uninterrupted run on the rank count of its first half:
# every event once (steps, atoms, modes; fn ... ft2 within 1e-6), the stress
# within 1e-6 and every intact bond's state at step 4000 within 1e-6 (forces
# are summed in another order on 2 ranks; measured ~1e-8). A restart file of
# another record layout is refused. write_data refuses the bonds' state and
# names the way out; write_data nofix writes the file.
#   restart.sh LMP_BONDLAW MAKE_SAMPLE DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 make_sample=$2 deck=$3 mpiexec=$4 work=$5
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
"$make_sample" --spheres 300 --seed 3 --out . >/dev/null || exit 1
exact=(-var dir . -var speed 5.5e-4 -var history no -var damping 0 -var print_every 50)
settings="contact_size 0.2 crushing 3 crushed_fn 0.8 flush 7"
compare() {  # NAME REFERENCE STEPS...: against the uninterrupted run
  local name=$1 ref=$2
  shift 2
  check same_events "$ref/events.txt" "$name/events.txt" 1e-6
  check same_stress "$ref/stress.txt" "$name/stress.txt" 1e-6 "$@"
  check same_bond_states "$ref/bond_states.4000.txt" "$name/bond_states.4000.txt" 1e-6
}

# The uninterrupted runs on 1 and on 2 ranks (which differ by the round-off
# of the force sums, amplified: ~1e-5 of the states at step 4000).
for ranks in 1 2; do
  check lmp reference_$ranks $ranks "$deck" "${exact[@]}" -var steps 4000 -var restart_every 2000 \
    -var dump_every 4000 -var bond_settings "$settings"
done

# 1 -> 2 ranks through the periodic restart file; the bond style from it.
check lmp one_to_two 1 "$deck" "${exact[@]}" -var steps 2000 -var restart_every 2000 -var bond_settings "$settings"
check lmp one_to_two 2 "$deck" "${exact[@]}" -var steps 2000 -var continue_from 2000 -var dump_every 2000
mv one_to_two/log.lammps one_to_two/continued.log
check grep -q "bond_style bondlaw: youngs 7e+08 stiffness_ratio 5 friction 0.5 contact_size 0.2 crushing 3 \
crushed_fn 0.8 flush 7 geometry ./sample.geometry events one_to_two/events.txt" one_to_two/continued.log
check grep -q "events file one_to_two/events.txt: continued at step 2000" one_to_two/continued.log
compare one_to_two reference_1 1000 2000 2050 3000 4000

# 2 -> 1 ranks through write_restart.
with_runs "$deck" write_restart.in $'run 2000\nwrite_restart ${out}/restart.2000'
check lmp two_to_one 2 write_restart.in "${exact[@]}" -var bond_settings "$settings"
check lmp two_to_one 1 "$deck" "${exact[@]}" -var steps 2000 -var continue_from 2000 -var dump_every 2000
compare two_to_one reference_2 1000 2000 2050 3000 4000

# A restart file whose bond records have another layout (here: its layout tag
# edited to another number type) is refused, naming both layouts.
mkdir -p other_layout && sed 's/scalar double 8/scalar dooble 8/' two_to_one/restart.2000 >other_layout/restart.2000
lmp other_layout 1 "$deck" "${exact[@]}" -var steps 10 -var continue_from 2000 -var restart_dir other_layout &&
  { echo "FAIL: a restart file of another layout was read"; failures=$((failures + 1)); }
check expect_error other_layout "bond records have another layout"
check grep -q "file:  bondlaw-contacts 1; scalar dooble" other_layout/log.lammps other_layout/screen.txt

# The bond style issued again, naming the events file of the longer run.
mkdir -p reissued && cp reference_1/events.txt reissued/events.txt
check lmp reissued 1 "$deck" "${exact[@]}" -var steps 2000 -var continue_from 2000 -var restart_dir reference_1 \
  -var reissue yes -var bond_settings "$settings" -var dump_every 2000
later=$(awk 'NR > 1 && $1 > 2000' reference_1/events.txt | wc -l)
check grep -q "events file reissued/events.txt: continued at step 2000: $(awk 'NR > 1 && $1 <= 2000' \
reference_1/events.txt | wc -l) earlier events kept, $later of later steps dropped" reissued/log.lammps
echo "reissued: $later events of steps after 2000 dropped and written again"
compare reissued reference_1 2050 3000 4000

# write_data: the bonds' state cannot round-trip through a data file in LAMMPS 2021.
with_runs "$deck" write_data.in $'run 10\nwrite_data ${out}/sample.data'
lmp write_data 1 write_data.in "${exact[@]}" && { echo "FAIL: write_data wrote the bonds' state"; failures=$((failures + 1)); }
check expect_error write_data "write_data cannot keep the bonds' state .*write_data FILE nofix"
with_runs "$deck" write_data_nofix.in $'run 10\nwrite_data ${out}/sample.data nofix'
check lmp write_data_nofix 1 write_data_nofix.in "${exact[@]}"
check grep -q "^Bonds" write_data_nofix/sample.data
finish
