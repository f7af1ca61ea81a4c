#!/bin/bash
# Several run commands in one input give the trajectory of one run of the
# same total length: the bond style reloads its bond-list copy after every
# neighbour build, also the one at each run's setup (LAMMPS resets its own
# build count there), and stores it back at the end of each run.
#
# LAMMPS itself does not continue every style exactly across a run boundary
# (at the second setup fix viscous sees full-step velocities, pair granular's
# tangential history differs), so the bond style is tested on its own: the
# cemented sample pulled with pair granular without history and no viscous
# damping (-var history no -var damping 0). Stress within 1e-9 (relative) at
# steps 2010, 2300 and 2900, the same breakages (fn ... ft2 within 1e-6),
# for run 2000 + run 2000 on 1 and 2 ranks, with and without atom sorting;
# run ... pre no post no; run ... start/stop; three runs of 1000, 1000,
# 2000. A change of time step between runs (on the bonded pair sheared by
# spins that nothing integrates: fix move would jump when dt changes): the
# same breakage however the runs around it are split. minimize stops with a
# message.
# The stock deck split in two completes with the number of events within 10 %.
#   runs.sh LMP_BONDLAW MAKE_SAMPLE DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 make_sample=$2 deck=$3 mpiexec=$4 work=$5
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
"$make_sample" --spheres 300 --seed 3 --out . >/dev/null || exit 1
exact=(-var dir . -var speed 5.5e-4 -var history no -var damping 0 -var print_every 10)
steps="2010 2300 2900"

decks() {  # the decks of this test, from the stock one
  with_runs "$deck" one.in 'run 4000'
  with_runs "$deck" two.in $'run 2000\nrun 2000'
  with_runs "$deck" pre_no.in $'run 2000\nrun 2000 pre no post no'
  with_runs "$deck" start_stop.in $'run 2000 start 0 stop 4000\nrun 2000 start 0 stop 4000'
  with_runs "$deck" three.in $'run 1000\nrun 1000\nrun 2000'
  local pair_deck=$(dirname "$deck")/in.bonded_pair
  with_runs "$pair_deck" dt_once.in $'run 1000\ntimestep 5e-9\nrun 2500'
  with_runs "$pair_deck" dt_split.in $'run 500\nrun 500\ntimestep 5e-9\nrun 1250\nrun 1250'
  with_runs "$deck" minimize.in $'run 100\nmin_style cg\nminimize 0 0 10 10'
}
check decks

for ranks in 1 2; do
  for sort in yes no; do
    ref=one_${ranks}_sort_$sort
    lmp "$ref" "$ranks" one.in "${exact[@]}" -var sort "$sort" || { echo "FAIL: $ref did not run"; failures=$((failures + 1)); continue; }
    for split in two pre_no start_stop three; do
      name=${split}_${ranks}_sort_$sort
      if ! lmp "$name" "$ranks" "$split.in" "${exact[@]}" -var sort "$sort"; then
        check expect_error "$name" "^ERROR: NONE"  # prints the error it did stop with
        continue
      fi
      check same_stress "$ref/stress.txt" "$name/stress.txt" 1e-9 $steps
      # At each run boundary the setup's row equals the last step's.
      check same_stress "$ref/stress.txt" "$name/stress.txt" 1e-9 1000 2000
      check same_events "$ref/events.txt" "$name/events.txt" 1e-6
    done
  done
done

# A new time step between runs: the bond breaks at the same step, with the same
# loads, however the runs around the change are split (about 2000 steps of
# 1e-8 s to breakage; after step 1000 the increments are halved).
echo "1 2 5.8e-05 0" >pair.geometry
pair=(-var radius 1e-4 -var Hb 0 -var geometry pair.geometry -var v2z 0 -var shear_rate 0.075 -var roll_rate 0
      -var twist_rate 0)
for name in dt_once dt_split; do check lmp $name 1 $name.in "${pair[@]}" -var events $name/events.txt -var steps 0; done
check test "$(sed -n 2p dt_once/events.txt | cut -d' ' -f1)" -gt 2000
check test "$(sed -n 2p dt_once/events.txt)" = "$(sed -n 2p dt_split/events.txt)"
echo "time step change: breakage $(sed -n 2p dt_once/events.txt | cut -d' ' -f1-4) in one run, $(sed -n 2p dt_split/events.txt | cut -d' ' -f1-4) split"

# The law's history depends on the path: minimize is refused, with the reason.
lmp minimize 1 minimize.in "${exact[@]}" && { echo "FAIL: minimize ran"; failures=$((failures + 1)); }
check expect_error minimize "bond_style bondlaw cannot be used in minimize"

# The stock deck (pair granular with history, viscous damping): the split run completes.
check lmp stock_one 1 one.in -var dir . -var speed 5.5e-4
check lmp stock_two 1 two.in -var dir . -var speed 5.5e-4
one_events=$(($(wc -l <stock_one/events.txt) - 1)) two_events=$(($(wc -l <stock_two/events.txt) - 1))
echo "stock deck: $one_events events in one run, $two_events in two"
check test $((10 * (two_events - one_events) <= one_events && 10 * (one_events - two_events) <= one_events)) = 1
check test "$one_events" -ge 10
finish
