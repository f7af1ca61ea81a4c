#!/bin/bash
# The cemented sample pulled in LAMMPS gives the same stress history and the
# same broken bonds on 1 and on 2 MPI ranks (and on 2 ranks with
# newton_bond off, where each bond is stored and computed on both owners).
# Forces are summed in another order across ranks, so values agree to
# round-off, amplified over the run (the difference grows from ~1e-12 of the
# stress before the first breakage to ~3e-7 in the post-peak cascade of
# breakages): the test allows 1e-6 of the peak stress and 1e-5 on each
# event's fn, fs2, fr2, ft2; steps, atoms and modes must be equal.
#   sample_ranks.sh LMP_BONDLAW MAKE_SAMPLE DECK MPIEXEC WORKDIR
set -euo pipefail
lmp=$1 make_sample=$2 deck=$3 mpiexec=$4 work=$5
mkdir -p "$work" && cd "$work"
"$make_sample" --spheres 300 --seed 3 --out .
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
run() {  # name ranks newton_bond
  mkdir -p "$1"
  "$mpiexec" --oversubscribe -np "$2" "$lmp" -in "$deck" -var dir . -var out "$1" -var steps 6000 \
    -var speed 5.5e-4 -var bond_newton "$3" -log "$1/log.lammps" -screen none
}
run one 1 on
run two 2 on
run two_newton_off 2 off
status=0
for other in two two_newton_off; do
  if ! paste one/stress.txt "$other/stress.txt" | awk -v name="$other" 'NR > 1 {
      d = $2 - $4; if (d < 0) d = -d; if (d > worst) worst = d
      s = $2 < 0 ? -$2 : $2; if (s > peak) peak = s; if ($1 != $3) bad = 1
    } END {
      printf "%s: stress history, %d rows, worst difference %.2e of the peak %.4g Pa\n", name, NR - 1, worst / peak, peak
      exit bad || NR < 10 || worst > 1e-6 * peak }'; then status=1; fi
  if ! paste -d' ' one/events.txt "$other/events.txt" | awk -v name="$other" 'NR > 1 {
      if ($1 != $11 || $2 != $12 || $3 != $13 || $4 != $14 || $5 != $15) bad = 1
      for (c = 6; c <= 9; c++) { d = $c - $(c + 10); if (d < 0) d = -d; if (d > worst) worst = d }
    } END {
      printf "%s: %d breakages, same steps, atoms and modes: %s; worst difference of fn, fs2, fr2, ft2 %.2e\n",
             name, NR - 1, bad ? "NO" : "yes", worst
      exit bad || NR < 6 || worst > 1e-5 }'; then status=1; fi
  [ "$(wc -l <one/events.txt)" = "$(wc -l <"$other/events.txt")" ] || { echo "$other: breakage counts differ"; status=1; }
done
exit $status
