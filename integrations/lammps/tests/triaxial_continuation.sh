#!/bin/bash
# in.cemented_triaxial killed (SIGKILL) in its shear stage and continued
# from its last restart file into the same output directory, on 1 and on 2
# ranks: every record of the deck holds each step once, in order, as one run
# would have written it. The deck kills itself (a shell command after `run
# ... upto`, 1300 steps before the stage's end), so the crash falls on the
# same step each time. 300 spheres, 3 %, 2 % axial strain in 4000 steps,
# restart files every 1000 steps, dumps every 1000; on 1 rank with what
# LAMMPS continues exactly (pair granular without history, no atom sorting,
# neighbour lists rebuilt every step): triaxial.txt, events.txt and every
# dump the same bytes as one uninterrupted run's; on 2 ranks (the sums over
# ranks round differently after the restart's redistribution): one header,
# the uninterrupted run's steps, each once and in order, the rows and events
# up to the restart step those of the killed run, the rows after it within
# 1e-6 of an uninterrupted 2-rank run for 600 steps, every event once. A
# triaxial.txt that is not the deck's record (a second header mid-file, as
# fix print's append writes) is refused, left as it was. The shear stage in
# two runs writes the step between them once: the same bytes as one run.
#   triaxial_continuation.sh LMP_BONDLAW CEMENTED_TRIAXIAL DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 reference=$2 deck=$3 mpiexec=$4 work=$5
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
triaxial_packing "$reference" packing || exit 1

run=("${triaxial_exact[@]}" -var restart_every 1000 -var dump_every 1000)
with_runs "$deck" killed.in 'run $(v_shear_end-1300) upto
shell "kill -9 $PPID"' || exit 1

# killed_and_continued NAME RANKS: the killed run, then its continuation from its last restart file.
killed_and_continued() {
  local name=$1 ranks=$2 restart_step
  if (lmp "$name" "$ranks" killed.in "${run[@]}") 2>/dev/null; then  # (no "Killed" from bash)
    echo "$name: the deck was not killed"
    return 1
  fi
  restart_step=$(ls "$name" | sed -n 's/^restart\.\([0-9]*\)$/\1/p' | sort -n | tail -n 1)
  [ -n "$restart_step" ] || { echo "$name: no restart file"; return 1; }
  mkdir -p "$name/killed" && cp "$name"/{triaxial.txt,events.txt,log.lammps} "$name/killed/" || return 1
  echo "$name: killed at step $(awk '$1 ~ /^[0-9]+$/ { s = $1 } END { print s }' "$name/triaxial.txt") (the last row)," \
       "continued from step $restart_step"
  echo "$restart_step" >"$name/restart_step"
  lmp "$name" "$ranks" "$deck" "${run[@]}" -var continue_from "$restart_step"
}

# One rank: the same bytes as one run.
check lmp one_run 1 "$deck" "${run[@]}"
check killed_and_continued killed_1rank 1
check cmp one_run/triaxial.txt killed_1rank/triaxial.txt
check cmp one_run/events.txt killed_1rank/events.txt
with_runs "$deck" split.in 'run $(v_shear_end-2000) upto
run ${shear_end} upto' || exit 1
check lmp two_runs 1 split.in "${run[@]}"
check cmp one_run/triaxial.txt two_runs/triaxial.txt
same_dumps() {  # every dump of one run, the same bytes in the continued directory
  local n=0 bad=0 file
  for file in one_run/bond_states.*.txt one_run/spheres.*.txt; do
    n=$((n + 1))
    cmp -s "$file" "killed_1rank/${file#one_run/}" || { echo "differs: killed_1rank/${file#one_run/}"; bad=$((bad + 1)); }
  done
  echo "dumps: $n of one run, $bad differ in the continued directory"
  [ "$n" -ge 8 ] && [ "$bad" = 0 ]
}
check same_dumps
check grep -q "triaxial.txt continued at step $(cat killed_1rank/restart_step): [0-9]* earlier rows kept, [1-9][0-9]* of later steps dropped" \
  killed_1rank/log.lammps

# Two ranks.
check lmp one_run_2ranks 2 "$deck" "${run[@]}"
check killed_and_continued killed_2ranks 2
# in_order NAME: one header, then the steps of one run, each once, in order.
in_order() {
  awk 'FNR == NR { if ($1 !~ /^#/) want = want " " $1; next }
       FNR == 1 { if ($1 != "#") bad = "no header"; next }
       $1 ~ /^#/ { bad = "a header at line " FNR; next }
       { if ($1 + 0 <= last) bad = bad " step " $1 " after " last; last = $1 + 0; got = got " " $1 }
       END { if (got != want) bad = bad " steps differ from one run"
             printf "%s/triaxial.txt: %d rows: %s\n", name, FNR - 1, bad == "" ? "each step of one run once, in order" : bad
             exit bad != "" }' name="$1" one_run/triaxial.txt "$1/triaxial.txt"
}
check in_order killed_2ranks
# kept_before NAME FILE: FILE's lines up to the restart step are the killed run's.
kept_before() {
  local name=$1 file=$2 step
  step=$(cat "$name/restart_step")
  awk -v s="$step" '$1 !~ /^[0-9]+$/ || $1 <= s' "$name/killed/$file" >"$name/$file.before"
  awk -v s="$step" '$1 !~ /^[0-9]+$/ || $1 <= s' "$name/$file" | cmp -s - "$name/$file.before" &&
    echo "$name/$file: its $(wc -l <"$name/$file.before") lines up to step $step are the killed run's"
}
check kept_before killed_2ranks triaxial.txt
check kept_before killed_2ranks events.txt
check awk -v s="$(cat killed_2ranks/restart_step)" '
  FNR == NR { if ($1 !~ /^#/) q[$1] = $3; next }
  $1 ~ /^[0-9]+$/ && $1 > s && $1 <= s + 600 { n++; d = ($3 - q[$1]) / q[$1]; if (d < 0) d = -d; if (d > worst) worst = d }
  END { printf "killed_2ranks: %d rows after step %d within %.2e of one run on 2 ranks (allowed 1e-6)\n", n, s, worst
        exit n < 3 || worst > 1e-6 }' one_run_2ranks/triaxial.txt killed_2ranks/triaxial.txt
check awk 'NR > 1 { key = $1 " " $2 " " $3; if (key in seen) bad++; seen[key] = 1; if ($1 + 0 < last) bad++; last = $1 + 0 }
           END { printf "killed_2ranks/events.txt: %d events, %d repeated or out of order\n", NR - 1, bad; exit bad > 0 || NR < 3 }' \
  killed_2ranks/events.txt
check grep -q "triaxial.txt continued at step $(cat killed_2ranks/restart_step): [0-9]* earlier rows kept, [1-9][0-9]* of later steps dropped" \
  killed_2ranks/log.lammps

# Not the deck's record: refused, untouched.
not_a_record() {
  local step
  step=$(cat killed_1rank/restart_step)
  mkdir -p appended && cp one_run/{shear.in,events.txt,restart.$step} appended/ || return 1
  { cat one_run/triaxial.txt; grep '^#' one_run/triaxial.txt; grep -v '^#' one_run/triaxial.txt | tail -n 2; } \
    >appended/triaxial.txt
  cp appended/triaxial.txt appended/triaxial.before
  if lmp appended 1 "$deck" "${run[@]}" -var continue_from "$step"; then
    echo "appended: continued over a file that is not its record"
    return 1
  fi
  expect_error appended "appended/triaxial.txt is not its record \(line [0-9]* does not start with a step: '# step" &&
    cmp appended/triaxial.txt appended/triaxial.before
}
check not_a_record
finish
