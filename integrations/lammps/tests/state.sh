#!/bin/bash
# The bonds' state through a data file and its state file (write_data writes
# DATA.state beside DATA; bondlaw/read_state reads it after read_data): the
# cemented sample pulled 4000 steps without pair history or damping, the
# first 2000 ending in write_restart and write_data, continued from each on
# 1 -> 1, 1 -> 2 and 2 -> 1 ranks. The data continuation against the restart
# continuation of the same ranks: the same breakages, stress and bond states
# within 1e-7 (fix move starts again from the positions read: x0 + v t
# becomes x + v (t - t0): measured 1.2e-10 of the stress, 1e-8 of the
# states; the triaxial deck, without fix
# move, is bit for bit: state_triaxial.sh), and against the uninterrupted run
# within restart.sh's 1e-6. The bond style's non-default settings come from
# the state file. Bad state files (a malformed field, truncated, another
# layout, a missing atom, a bond twice, a bond of the topology missing, an
# edited setting, an unknown keyword) stop naming the line and the field;
# a full disk stops write_state naming the file; write_data nofix writes no
# state file. The converter (tools/lammps_state.cpp) to the library's
# checkpoint and back gives the same bytes. A state file written by Python
# for two spheres: the force it holds is the one LAMMPS applies.
#   state.sh LMP_BONDLAW MAKE_SAMPLE DECK MPIEXEC LAMMPS_STATE WORKDIR
set -uo pipefail
lmp_bondlaw=$1 make_sample=$2 deck=$3 mpiexec=$4 converter=$5 work=$6
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
"$make_sample" --spheres 300 --seed 3 --out . >/dev/null || exit 1
exact=(-var dir . -var speed 5.5e-4 -var history no -var damping 0 -var print_every 50)
settings="contact_size 0.2 crushing 3 crushed_fn 0.8 flush 7"

for ranks in 1 2; do
  check lmp reference_$ranks $ranks "$deck" "${exact[@]}" -var steps 4000 -var dump_every 4000 -var bond_settings "$settings"
done
with_runs "$deck" first.in $'run 2000\nwrite_restart ${out}/restart.2000\nwrite_data ${out}/data.2000' || exit 1
for ranks in 1 2; do
  check lmp first_$ranks $ranks first.in "${exact[@]}" -var bond_settings "$settings"
  check grep -q "^Bonds" first_$ranks/data.2000
  check grep -q "write_data: first_$ranks/data.2000.state: 7[0-9][0-9] bonds" first_$ranks/log.lammps
done

# continued NAME FROM RANKS restart|data: from first_FROM's files, its events file copied.
continued() {
  local name=$1 from=$2 ranks=$3 kind=$4
  mkdir -p "$name" && cp "first_$from/events.txt" "$name/events.txt" && cp "first_$from/stress.txt" "$name/stress.txt"
  if [ "$kind" = restart ]; then
    lmp "$name" "$ranks" "$deck" "${exact[@]}" -var steps 2000 -var continue_from 2000 -var restart_dir "first_$from" \
      -var reissue yes -var bond_settings "$settings" -var dump_every 2000
  else
    lmp "$name" "$ranks" "$deck" "${exact[@]}" -var steps 2000 -var continue_from 2000 -var restart_dir "first_$from" \
      -var continue_with data -var dump_every 2000
  fi
}
# compare NAME REF TOLERANCE
compare() {
  check same_events "$2/events.txt" "$1/events.txt" "$3"
  check same_stress "$2/stress.txt" "$1/stress.txt" "$3" 2050 2500 3000 3500 4000
  check same_bond_states "$2/bond_states.4000.txt" "$1/bond_states.4000.txt" "$3"
}
for pair in "1 1" "1 2" "2 1"; do
  set -- $pair
  check continued restart_$1_$2 "$1" "$2" restart
  check continued data_$1_$2 "$1" "$2" data
  check grep -q "bondlaw/read_state: first_$1/data.2000.state: 7[0-9][0-9] bonds" data_$1_$2/log.lammps
  check grep -q "bond_style bondlaw: youngs 7e+08 stiffness_ratio 5 friction 0.5 contact_size 0.2 crushing 3 \
crushed_fn 0.8 flush 7" data_$1_$2/log.lammps
  [ "$1" = "$2" ] && compare data_$1_$2 restart_$1_$2 1e-7
  compare data_$1_$2 reference_$1 1e-6
done

# Bad state files: each edit of first_1's stops bondlaw/read_state with its message.
state=first_1/data.2000.state
cat >read.in <<'DECK'
units           si
atom_style      hybrid sphere bond
boundary        f f f
read_data       first_1/data.2000
special_bonds   lj/coul 1 1 1
bond_style      bondlaw
bondlaw/read_state ${state}
comm_modify     vel yes
run             0
DECK
check lmp read_good 1 read.in -var state "$state"
check grep -q "bondlaw/read_state: $state: 7[0-9][0-9] bonds" read_good/log.lammps
first_bond=$(awk '/^bonds /{ print NR + 1; exit }' "$state")
refused() {  # NAME PATTERN: NAME.state (made by the caller) stops the read with PATTERN
  if lmp "$1" 1 read.in -var state "$1.state"; then
    echo "FAIL: $1 was read"
    return 1
  fi
  expect_error "$1" "$2"
}
awk -v n=$((first_bond + 2)) 'NR == n { $6 = "x" } { print }' "$state" >malformed.state
check refused malformed "malformed.state line $((first_bond + 2)): field shear_force: expected a number, got 'x'"
head -n -1 "$state" >truncated.state
check refused truncated "truncated.state line .*: missing, 7[0-9]+ bonds announced, 7[0-9]+ given"
sed 's/scalar double 8/scalar dooble 8/' "$state" >layout.state
check refused layout "layout.state line 3: the layout differs from this build's"
awk -v n=$first_bond 'NR == n { $2 = 9999 } { print }' "$state" >missing_atom.state
check refused missing_atom "missing_atom.state line $first_bond: bond 1-9999: atom 9999 does not exist"
awk -v n=$first_bond '/^bonds / { $2 += 1 } { print } NR == n { print }' "$state" >twice.state
check refused twice "twice.state line $((first_bond + 1)): the bond .* is given again \(first on line $first_bond\)"
awk -v n=$first_bond '/^bonds / { $2 -= 1 } NR != n { print }' "$state" >missing_bond.state
check refused missing_bond "missing_bond.state has no line for the bond 1-"
sed 's/crushed_fn 0.8/crushed_fn 2/' "$state" >crushed_fn.state
check refused crushed_fn "crushed_fn.state, its bond_style line: bondlaw: parameter post_failure.crushed_fn = 2 is invalid"
sed 's/friction 0.5/friction nan/' "$state" >friction.state
check refused friction "friction.state line 6: field friction: expected a finite number, got 'nan'"
sed 's/^step /stop /' "$state" >keyword.state
check refused keyword "keyword.state line 4: unknown keyword 'stop'"

# Writes: a full disk stops write_state naming the file; write_data nofix writes no state file.
ln -sf /dev/full full.state
printf 'bondlaw/write_state full.state\n' >full.in
cat read.in full.in >write_full.in
lmp write_full 1 write_full.in -var state "$state" && { echo "FAIL: write_state on a full disk"; failures=$((failures + 1)); }
check expect_error write_full "bondlaw/write_state: cannot write full.state: No space left on device"
printf 'write_data ${out}/nofix.data nofix\n' >nofix.in
cat read.in nofix.in >write_nofix.in
check lmp write_nofix 1 write_nofix.in -var state "$state"
check test -s write_nofix/nofix.data
check test ! -e write_nofix/nofix.data.state

# The converter: state file -> checkpoint -> state file, the same bytes; the checkpoint is the library's.
check "$converter" to-checkpoint "$state" bonds.checkpoint
check grep -q "^text 7[0-9][0-9]$" bonds.checkpoint
check "$converter" from-checkpoint "$state" bonds.checkpoint back.state
check cmp "$state" back.state
check "$converter" to-checkpoint "$state" bonds.binary binary
check "$converter" from-checkpoint "$state" bonds.binary back_binary.state
check cmp "$state" back_binary.state
"$converter" to-checkpoint layout.state refused.checkpoint 2>converter.txt &&
  { echo "FAIL: the converter read another layout"; failures=$((failures + 1)); }
check grep -q "layout.state line 3: the layout differs" converter.txt

# Python writes a two-sphere sample and its state file: a bond whose stored
# bond shear force (the load sphere 1, the smaller ID, exerts on sphere 2, in
# the global frame) is F; at run 0 the force on atom 2 is F (no motion, the
# normal spring at its reference overlap). The constants: those LAMMPS formed
# for the same pair (any tool computing them gives these).
cat >pair.in <<'DECK'
units           si
atom_style      hybrid sphere bond
boundary        f f f
read_data       pair.data
special_bonds   lj/coul 1 1 1
bond_style      bondlaw
bond_coeff      1 3.5e7 0.2 8e7 7e6 0.29
comm_modify     vel yes
if "${use_state} == 1" then "bondlaw/read_state ${state}"
variable        fx2 equal fx[2]
variable        fy2 equal fy[2]
variable        fz2 equal fz[2]
thermo_style    custom step v_fx2 v_fy2 v_fz2
thermo_modify   format float %.17g
run             0
bondlaw/write_state ${out}/pair.state
DECK
python3 - <<'PY' || { echo "FAIL: python"; failures=$((failures + 1)); }
r = 1e-4
with open("pair.data", "w") as f:
    f.write("two spheres\n\n2 atoms\n1 bonds\n1 atom types\n1 bond types\n1 extra bond per atom\n\n"
            "-1e-3 1e-3 xlo xhi\n-1e-3 1e-3 ylo yhi\n-1e-3 1e-3 zlo zhi\n\nAtoms # hybrid\n\n"
            f"1 1 0 0 0 {2 * r} 2650 0\n2 1 {2 * r} 0 0 {2 * r} 2650 0\n\nBonds\n\n1 1 1 2\n")
PY
check lmp pair_formed 1 pair.in -var use_state 0 -var state none
python3 - pair_formed/pair.state python.state <<'PY' || { echo "FAIL: python state file"; failures=$((failures + 1)); }
import sys
formed, out = sys.argv[1], sys.argv[2]
constants = [l for l in open(formed) if l.startswith("1 2 ")][0].split("|")[1].split()
layout = [l for l in open(formed) if l.startswith("layout ")][0].strip()
# State fields in table order (the layout line names them): shear_force rolling_moment twisting_moment
# bond_shear_force bond_rolling_moment bond_twisting_moment reference_overlap slip slip_displacement
# initial_contact_radius bond sliding/rolling/twisting dissipation released_energy.
zero = 0.0
state = [zero] * 7 + [zero, 2e-4, zero] + [zero] * 10 + [1] + [zero] * 4  # bond: 1 (parallel)
with open(out, "w") as f:
    f.write("bondlaw-state 1\n" + layout + "\n")
    f.write("bond_style youngs 7e8 stiffness_ratio 5 friction 0.5 contact_size 0.15 crushing 4 crushed_fn 0.9 flush 1000\n")
    f.write("bond_coeff 1 3.5e7 0.2 8e7 7e6 0.29\nbonds 1\n")
    f.write("1 2 1 0 contact " + " ".join(repr(v) for v in state)
            + " | " + " ".join(constants) + "\n")
PY
check lmp pair_python 1 pair.in -var use_state 1 -var state python.state
check awk '$1 == 0 && NF == 4 { seen = 1; d = $3 - 2e-4; if (d < 0) d = -d
             printf "python state: force on atom 2 (%s, %s, %s), F = (0, 2e-4, 0) within %.2e\n", $2, $3, $4, d / 2e-4
             exit !(d < 1e-12 && $2 * $2 < 1e-30 && $4 * $4 < 1e-30) } END { exit !seen }' pair_python/log.lammps
finish
