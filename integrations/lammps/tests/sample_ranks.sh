#!/bin/bash
# The cemented sample pulled in LAMMPS gives the same stress history and the
# same broken bonds on 1 and on 2 MPI ranks (and on 2 ranks with
# newton_bond off, where each bond is stored and computed on both owners); and
# with the neighbour lists rebuilt every 20 steps on 1 and on 2 ranks, where
# atoms migrate and are sorted and the bond style stores its batch copy of the
# bond states into the per-atom records and loads it back 300 times. (The
# rebuilds themselves move the trajectory by ~2e-5 of the stress from step
# ~700 on, with the earlier scalar bond loop as well: those runs are compared
# with each other.)
# Forces are summed in another order across ranks, so values agree to
# round-off, amplified over the run (the difference grows from ~1e-12 of the
# stress before the first breakage to ~3e-7 in the post-peak cascade of
# breakages, and there ~10x every 200 steps): the test allows, up to step
# 4500, 1e-6 of the peak stress and 1e-5 on each event's fn, fs2, fr2, ft2,
# and in the cascade that follows 1e-3 on both (measured on this sample: up
# to 1.3e-7 and 6e-7 before; after, 9.5e-6 and 1.2e-4 with the earlier
# rounding of the contact velocity, 1.5e-4 and 2.9e-4 with the current one,
# both with newton_bond off); steps, atoms and modes must be equal.
#   sample_ranks.sh LMP_BONDLAW MAKE_SAMPLE DECK MPIEXEC WORKDIR
set -euo pipefail
lmp=$1 make_sample=$2 deck=$3 mpiexec=$4 work=$5
mkdir -p "$work" && cd "$work"
# One OpenMP thread for make_sample too: beside another test (ctest -j), its
# two spinning threads took 200 s instead of 2 once.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
"$make_sample" --spheres 300 --seed 3 --out .
run() {  # name ranks newton_bond [more -var pairs]
  mkdir -p "$1"
  "$mpiexec" --oversubscribe -np "$2" "$lmp" -in "$deck" -var dir . -var out "$1" -var steps 6000 \
    -var speed 5.5e-4 -var bond_newton "$3" "${@:4}" -log "$1/log.lammps" -screen none
}
run one 1 on
run two 2 on
run two_newton_off 2 off
run one_reneighbor 1 on -var every 20 -var check no
run two_reneighbor 2 on -var every 20 -var check no
builds=$(awk '/Neighbor list builds/ {print $5}' two_reneighbor/log.lammps)
echo "two_reneighbor: $builds neighbour list builds"
status=0
[ "$builds" -ge 290 ] || { echo "two_reneighbor: expected ~300 neighbour list builds"; status=1; }
# The rebuilt runs follow the plain one until the first breakage (step ~1245):
# a bond state lost in a store or load would be off by the whole bond force.
if ! paste one/stress.txt one_reneighbor/stress.txt | awk 'NR > 1 && $1 <= 1200 {
    d = $2 - $4; if (d < 0) d = -d; if (d > worst) worst = d; s = $2 < 0 ? -$2 : $2; if (s > peak) peak = s
  } END {
    printf "one_reneighbor: stress up to step 1200 within %.2e of the plain run\n", worst / peak
    exit worst > 1e-3 * peak }'; then status=1; fi
for pair in one:two one:two_newton_off one_reneighbor:two_reneighbor; do
  one=${pair%%:*} other=${pair#*:}
  if ! paste "$one/stress.txt" "$other/stress.txt" | awk -v name="$other" 'NR > 1 {
      d = $2 - $4; if (d < 0) d = -d; if ($1 <= 4500) { if (d > worst) worst = d } else if (d > late) late = d
      s = $2 < 0 ? -$2 : $2; if (s > peak) peak = s; if ($1 != $3) bad = 1
    } END {
      printf "%s: stress history, %d rows, worst difference %.2e of the peak %.4g Pa (after step 4500: %.2e)\n",
             name, NR - 1, worst / peak, peak, late / peak
      exit bad || NR < 10 || worst > 1e-6 * peak || late > 1e-3 * peak }'; then status=1; fi
  if ! paste -d' ' "$one/events.txt" "$other/events.txt" | awk -v name="$other" 'NR > 1 {
      h = NF / 2
      if ($1 != $(1 + h) || $2 != $(2 + h) || $3 != $(3 + h) || $4 != $(4 + h) || $5 != $(5 + h)) bad = 1
      for (c = 6; c <= 9; c++) { d = $c - $(c + h); if (d < 0) d = -d
        if ($1 <= 4500) { if (d > worst) worst = d } else if (d > late) late = d }
    } END {
      printf "%s: %d breakages, same steps, atoms and modes: %s; worst difference of fn, fs2, fr2, ft2 %.2e (after step 4500: %.2e)\n",
             name, NR - 1, bad ? "NO" : "yes", worst, late
      exit bad || NR < 6 || worst > 1e-5 || late > 1e-3 }'; then status=1; fi
  [ "$(wc -l <"$one/events.txt")" = "$(wc -l <"$other/events.txt")" ] || { echo "$other: breakage counts differ"; status=1; }
done
exit $status
