#!/bin/bash
# Bad input to bond_style bondlaw gets a clear error naming the command, the
# parameter and its valid range, and never a silent default; an events file
# that cannot be written stops the run with its name. One bonded pair, a deck
# per case.
#   input_errors.sh LMP_BONDLAW MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 mpiexec=$2 work=$3
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

# deck NAME STYLE_ARGS COEFF_ARGS [SPECIAL] : NAME.in for one pair of spheres bonded by create_bonds.
deck() {
  cat >"$1.in" <<DECK
units           si
atom_style      hybrid sphere bond
boundary        f f f
comm_modify     vel yes
region          box block -1e-3 1e-3 -1e-3 1e-3 -1e-3 1e-3
create_box      1 box bond/types 1 extra/bond/per/atom 1 extra/special/per/atom 1
create_atoms    1 single 0 0 0
create_atoms    1 single 0 0 2e-4
set             type 1 diameter 2e-4 density 2650
special_bonds   ${4:-lj/coul 1 1 1}
pair_style      granular
pair_coeff      * * hooke 1.4e5 0 tangential linear_history 2.8e4 0 0.5 damping velocity
bond_style      bondlaw $2
bond_coeff      $3
create_bonds    single/bond 1 1 2
timestep        1e-8
run             10
DECK
}
coeff="1 3.5e7 0.2 8e7 7e6 0.29"

# case NAME PATTERN STYLE_ARGS [COEFF_ARGS] [SPECIAL]: the run stops with the error.
case_() {
  local name=$1 pattern=$2
  deck "$name" "$3" "${4:-$coeff}" "${5:-}"
  if lmp "$name" 1 "$name.in"; then
    echo "FAIL: $name ran"
    failures=$((failures + 1))
  else
    check expect_error "$name" "$pattern"
  fi
}

deck good "events good/events.txt flush 1" "$coeff"
check lmp good 1 good.in
check bash -c "! grep -q 'breaking opening' good/log.lammps"

# Bonds so stiff that their breaking opening (Rnt/Kn,b) is below what the coordinates resolve: a warning with both
# numbers at setup, on 1 and 2 ranks.
deck stiff "" "1 3.5e18 0.2 8e7 7e6 0.29"
for ranks in 1 2; do
  check lmp stiff_$ranks $ranks stiff.in
  check grep -qE "WARNING: bond_style bondlaw: the smallest bond breaking opening \(Rnt/Kn,b\) [0-9.e-]+ m is \
within 1000 ulps of what the double coordinates resolve at \|x\| = 0.0002 m" stiff_$ranks/log.lammps
done

case_ flush_zero "bond_style bondlaw: flush = 0 is out of range; valid range: \[1, 1000000000\]" "flush 0"
case_ flush_negative "bond_style bondlaw: flush = -5 is out of range" "flush -5"
case_ flush_nan "bond_style bondlaw: flush expects an integer, got 'nan'" "flush nan"
case_ flush_huge "bond_style bondlaw: flush expects an integer, got '1e30'" "flush 1e30"
case_ flush_fraction "bond_style bondlaw: flush expects an integer, got '2.5'" "flush 2.5"
case_ unknown_keyword "bond_style bondlaw: unknown keyword 'frction'" "frction 0.5"
case_ youngs_nan "bond_style bondlaw: youngs expects a finite number, got 'nan'" "youngs nan"
case_ youngs_negative "bond_style bondlaw: bondlaw: parameter particle.youngs_modulus \(Ep\) = -1 is invalid" \
  "youngs -1"
case_ friction_text "bond_style bondlaw: friction expects a finite number, got '0.5x'" "friction 0.5x"
case_ type_fraction "bond_coeff bondlaw: bond type expects an integer, got '1.5'" "" "1.5 3.5e7 0.2 8e7 7e6 0.29"
case_ type_range "bond_coeff bondlaw: bond type = 3 is out of range; valid range: \[1, 1\]" "" \
  "3 3.5e7 0.2 8e7 7e6 0.29"
case_ beta_b "bond_coeff bondlaw: beta_b = 1.5 is invalid; valid range: \(0, 1\]" "" "1 3.5e7 0.2 8e7 7e6 1.5"
case_ poisson "bond_coeff bondlaw: bondlaw: parameter bond.poisson_ratio \(nu_b\) = 0.7 is invalid; valid range: \(-1, 0.5\)" \
  "" "1 3.5e7 0.7 8e7 7e6 0.29"
case_ strength_text "bond_coeff bondlaw: sigma_c expects a finite number, got '8e7Pa'" "" "1 3.5e7 0.2 8e7Pa 7e6 0.29"
case_ special "bond_style bondlaw needs 'special_bonds lj/coul 1 1 1' \(have lj 0 1 1\)" "" "$coeff" "lj/coul 0 1 1"

# Geometry files: exactly four fields, numbers whole, ids > 0, each pair once.
printf '1 2 5.8e-5 0 extra\n' >trailing.geometry
case_ geometry_trailing "trailing.geometry line 1: expected exactly 'atom1 atom2 Db Hb'" "geometry trailing.geometry"
printf '# a comment\n1 2 5.8e-5 0\n\n2 1 5.8e-5 0\n' >duplicate.geometry
case_ geometry_duplicate "duplicate.geometry line 4: the pair 2-1 is given again \(first on line 2\)" \
  "geometry duplicate.geometry"
printf '1 2 5.8e-5x 0\n' >number.geometry
case_ geometry_number "number.geometry line 1: Db expects a finite number, got '5.8e-5x'" "geometry number.geometry"
printf '0 2 5.8e-5 0\n' >id.geometry
case_ geometry_id "id.geometry line 1: atom1 = 0 is out of range" "geometry id.geometry"
printf '1 2 5.8e-8 1e-4\n' >slender.geometry  # Hb/Db ~ 1700: exp(C2 m) of Eq. 10a overflows
case_ geometry_slender "bond 1-2: bondlaw: bond geometry .*gives Rnc \(Eqs. 9a, 10a.*valid range" \
  "geometry slender.geometry"

# Events files: written and flushed with every check; a failure stops the run naming the file.
case_ events_full "bond_style bondlaw: cannot write events file /dev/full: No space left on device" "events /dev/full"
touch not_a_directory
case_ events_directory "events file not_a_directory/events.txt: cannot create it: Not a directory" \
  "events not_a_directory/events.txt"
printf 'my notes\n' >notes.txt
case_ events_foreign "events file notes.txt exists and is not an events file of bond_style bondlaw" "events notes.txt"
check grep -q "^my notes$" notes.txt
finish
