#!/bin/bash
# What LAMMPS users expect of a bond style, on one bonded pair (in.bonded_pair):
# - single(): compute bond/local dist engpot force gives the bond's length,
#   elastic energy and force. Pulled in tension (no contact), the force is
#   the force on sphere 2 (fix print) and the energy 0.5 |F| (r - r0) by
#   hand, both within 1e-9; thermo's ebond is the same energy. Pulled on to
#   breakage, the events file's released energy is that spring's energy at
#   the breaking force.
# - compute bondlaw/local: each intact bond's kind, mode and Eq. 13 terms.
#   Sheared (fn fixed), fs2 grows as the square of the imposed displacement
#   (ratio within 1e-9), stays below 1 until the step that breaks the bond,
#   where the event's fs2 reaches 1; then the bond is gone from the output.
# - the time step is checked at setup against the stiffest bond's critical
#   step: logged when fine, a warning above the stated fraction.
#   outputs.sh LMP_BONDLAW DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 deck=$2 mpiexec=$3 work=$4
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
echo "1 2 5.8e-05 0" >pair.geometry
outputs=$'compute pair_local all bond/local dist engpot force
dump pair_local all local 500 ${out}/pair_local.*.txt c_pair_local[*]
dump_modify pair_local format float %.17g
compute states all bondlaw/local atom1 atom2 kind mode fn fs2 fr2 ft2 sum energy
dump states all local 100 ${out}/states.*.txt c_states[*]
dump_modify states format float %.17g
thermo_style custom step ebond
thermo_modify format float %.17g
thermo 500'
with_runs "$deck" pair.in "$outputs"$'\nrun ${steps}'
pair=(-var radius 1e-4 -var Hb 0 -var geometry pair.geometry -var roll_rate 0 -var twist_rate 0)

# Tension: 2000 steps of 0.02 m/s x 1e-8 s (breakage would come at ~3100).
check lmp tension 1 pair.in "${pair[@]}" -var events tension/events.txt -var steps 2000 -var v2z 0.02 -var shear_rate 0
for step in 1000 2000; do
  row=$(awk 'NR == 10' tension/pair_local.$step.txt)
  f2=$(awk -v s=$step '$1 == s { print $2 }' tension/events.txt.force)
  ebond=$(awk -v s=$step '$1 == s && NF == 2 { print $2 }' tension/log.lammps | tail -1)
  check awk -v row="$row" -v f2="$f2" -v ebond="$ebond" -v step=$step 'BEGIN {
    split(row, v, " "); dist = v[1]; engpot = v[2]; force = v[3]
    hand = 0.5 * (force < 0 ? -force : force) * (dist - 2e-4)
    e1 = (force - f2) / f2; e2 = (engpot - hand) / hand; e3 = (ebond - engpot) / engpot
    if (e1 < 0) e1 = -e1; if (e2 < 0) e2 = -e2; if (e3 < 0) e3 = -e3
    printf "tension step %d: force %.6g N (sphere 2: %.6g, %.1e), energy %.6g J (by hand %.1e, ebond %.1e)\n",
           step, force, f2, e1, engpot, e2, e3
    exit !(force < 0 && e1 < 1e-9 && e2 < 1e-9 && e3 < 1e-9) }'
done
check awk 'NR == 10 { printf "tension states: kind %d mode %d fn %.6g energy %.6g\n", $3, $4, $5, $10
                      exit !($1 == 1 && $2 == 2 && $3 == 1 && $4 == 0 && $5 > 0 && $5 < 0.0469) }' tension/states.2000.txt

# On to breakage: the events file's released energy is the bond spring's at
# the breaking force, 0.5 F^2/Kn = engpot(1000) (F/F(1000))^2 (the normal
# spring alone, linear).
check lmp tension_break 1 pair.in "${pair[@]}" -var events tension_break/events.txt -var steps 3200 -var v2z 0.02 \
  -var shear_rate 0
check awk -v row="$(awk 'NR == 10' tension/pair_local.1000.txt)" -v event="$(sed -n 2p tension_break/events.txt)" 'BEGIN {
  split(row, v, " "); split(event, e, " ")
  hand = v[2] * (e[10] / v[3]) ^ 2; err = (e[11] - hand) / hand; if (err < 0) err = -err
  printf "tension: breakage at step %d (%s), released %.6g J, by hand %.6g J (%.1e)\n", e[1], e[4], e[11], hand, err
  exit !(e[4] == "tension" && err < 1e-9) }'
check test "$(head -1 tension_break/events.txt)" = \
  "step atom1 atom2 mode type fn fs2 fr2 ft2 bond_normal_force released_energy"

# Shear at a fixed fn: breakage near step 2000.
check lmp shear 1 pair.in "${pair[@]}" -var events shear/events.txt -var steps 2100 -var v2z 0 -var shear_rate 0.075
broke=$(sed -n 2p shear/events.txt | cut -d' ' -f1)
last=$(( (broke - 1) / 100 * 100 ))
echo "shear: the bond broke at step $broke; the last state before it at step $last"
check awk -v broke="$broke" -v last=$last -v event="$(sed -n 2p shear/events.txt)" '
  FNR == 10 { fs2[FILENAME] = $6; sum[FILENAME] = $9; fn[FILENAME] = $5; mode[FILENAME] = $4 }
  END {
    a = "shear/states.1000.txt"; b = "shear/states." last ".txt"; split(event, e, " ")
    ratio = fs2[b] / fs2[a]; want = (last / 1000) ^ 2; err = (ratio - want) / want; if (err < 0) err = -err
    dfn = (fn[b] - e[6]) / e[6]; if (dfn < 0) dfn = -dfn
    printf "shear: fs2 %.6g at step 1000, %.6g at %d (ratio %.1e from (step ratio)^2); sum %.6g < 1 <= event fs2 %.6g; fn %.1e from the event\n",
           fs2[a], fs2[b], last, err, sum[b], e[7], dfn
    exit !(err < 1e-9 && sum[b] < 1 && sum[b] > 0.85 && e[7] >= 1 && dfn < 1e-9 && mode[b] == 0 && sum[b] == fs2[b]) }' \
  shear/states.1000.txt shear/states.$last.txt
check test "$(awk 'NR == 4' shear/states.2100.txt)" = 0  # no intact bond left to report

# The time step check at setup.
with_runs "$deck" coarse.in $'timestep 1e-6\nrun 5'
check lmp fine 1 pair.in "${pair[@]}" -var events fine/events.txt -var steps 5 -var v2z 0 -var shear_rate 0
check lmp coarse 1 coarse.in "${pair[@]}" -var events coarse/events.txt -var steps 5 -var v2z 0 -var shear_rate 0
check grep -q "^bond_style bondlaw: time step 1e-08 s is 0.0[0-9]* of the critical step" fine/log.lammps
check test "$(grep -c WARNING.*bondlaw fine/log.lammps)" = 0
check grep -q "WARNING: bond_style bondlaw: time step 1e-06 s is [0-9.]* of the critical step .* above 0.4" coarse/log.lammps
grep -h "bond_style bondlaw: time step" fine/log.lammps coarse/log.lammps
finish
