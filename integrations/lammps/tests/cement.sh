#!/bin/bash
# bondlaw/cement: Section 3 inside LAMMPS. On packings written by make_sample
# (its packing.data) the command makes exactly make_sample's bonds and Db
# (the geometry files byte for byte), on 1 and 2 ranks, newton_bond on and
# off, with beta_0 given or found for a bond content, with defects; the bonds'
# states equal those of the sample.data route; a restart written right after
# cementing keeps them; the LAMMPS-cemented sample pulled apart breaks as
# make_sample's; bad input stops with a message naming the parameter; a
# second call, or one on bonds read from a file, is refused; sparse packings
# (a stray sphere, a gas in a big box) cement in bounded memory; coincident
# centres and non-finite positions or radii stop naming the atoms.
#   cement.sh LMP_BONDLAW MAKE_SAMPLE DECK MPIEXEC WORKDIR
set -uo pipefail
lmp_bondlaw=$1 make_sample=$2 deck=$3 mpiexec=$4 work=$5
source "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
"$make_sample" --spheres 300 --seed 3 --out plain >/dev/null || exit 1
"$make_sample" --spheres 300 --seed 3 --content 1 --defects 0.2 --out content >/dev/null || exit 1

# cement.in: DIR/packing.data cemented with ${cement} (or, -var route data, DIR/sample.data with
# its geometry file), a restart written and quit (-var restart yes) or run 0 with every bond's state dumped.
cat >cement.in <<'DECK'
variable        route index cement
variable        newton_bond index on
variable        restart index no
variable        special index "lj/coul 1 1 1"
variable        type index 1
variable        again index no
variable        again_with index "seed 3"
units           si
atom_style      hybrid sphere bond
boundary        f f f
newton          on ${newton_bond}
if "${route} == cement" then "read_data ${dir}/packing.data" else "read_data ${dir}/sample.data"
special_bonds   ${special}
if "${route} == cement" then "bond_style bondlaw" else "bond_style bondlaw geometry ${dir}/sample.geometry"
bond_coeff      1 3.5e7 0.2 8e7 7e6 0.29
comm_modify     vel yes
if "${route} == cement" then "bondlaw/cement all ${type} geometry ${geometry} ${cement}"
if "${again} == yes" then "bondlaw/cement all ${type} ${again_with}"
if "${restart} == yes" then "write_restart ${out}/cemented.restart" "quit"
label           states
include         ${dir}/sample.in
pair_style      granular
pair_coeff      * * hooke ${kn} 0 tangential linear_history ${kt} 0 0.5 damping velocity
neighbor        2e-5 bin
timestep        ${dt}
compute         states all bondlaw/local atom1 atom2 kind fn fs2 fr2 ft2 sum energy
dump            states all local 1 ${out}/states.*.txt c_states[*]
dump_modify     states format float %.17g
run             0
DECK
# from_restart.in: the same states dump, from the restart file in ${from}.
{ echo 'read_restart    ${from}/cemented.restart'; echo 'comm_modify     vel yes'; sed -n '/^label           states/,$p' cement.in; } >from_restart.in

same_geometry() {  # A B: byte for byte
  if cmp -s "$1" "$2"; then echo "$1: the same $(($(wc -l <"$1") - 1)) bonds and Db, Hb as $2"
  else echo "$1 differs from $2: $(cmp "$1" "$2" | head -1)"; return 1; fi
}
intact_bonds() {  # DUMP COUNT: the dump lists COUNT intact bonds
  local n=$(awk 'NR > 9 && $3 != 0' "$1" | wc -l)
  [ "$n" = "$2" ] && echo "$1: $n intact bonds" || { echo "$1: $n intact bonds, expected $2"; return 1; }
}

plain_bonds=$(($(wc -l <plain/sample.geometry) - 1))
content_bonds=$(($(wc -l <content/sample.geometry) - 1))
for ranks in 1 2; do
  for newton in on off; do
    name=plain_${ranks}_$newton
    check lmp "$name" "$ranks" cement.in -var dir plain -var newton_bond "$newton" \
      -var cement "beta0 0.29 seed 3" -var geometry "$name/cemented.geometry"
    check same_geometry "$name/cemented.geometry" plain/sample.geometry
    check intact_bonds "$name/states.0.txt" "$plain_bonds"
    name=content_${ranks}_$newton
    check lmp "$name" "$ranks" cement.in -var dir content -var newton_bond "$newton" \
      -var cement "content 1 defects 0.2 seed 3" -var geometry "$name/cemented.geometry"
    check same_geometry "$name/cemented.geometry" content/sample.geometry
    check intact_bonds "$name/states.0.txt" "$content_bonds"
  done
done
grep -h "^bondlaw/cement:" plain_1_on/log.lammps content_2_off/log.lammps

# The bonds' states: as the sample.data + geometry route forms them (the
# reference overlap rounds differently there: its kinematics use FMA).
check lmp data_route 2 cement.in -var dir plain -var route data
check same_bond_states data_route/states.0.txt plain_2_on/states.0.txt 1e-9
# A restart written right after cementing, before any run: the records are in it.
check lmp restart_write 2 cement.in -var dir plain -var restart yes -var cement "beta0 0.29 seed 3" \
  -var geometry restart_write/cemented.geometry
check lmp restart_read 1 from_restart.in -var dir plain -var from restart_write
check same_bond_states plain_2_on/states.0.txt restart_read/states.0.txt 0

# The whole deck: cemented in LAMMPS and pulled apart, against make_sample's sample.
pull=(-var dir plain -var steps 4000 -var speed 5.5e-4 -var print_every 10)
check lmp pull_data 2 "$deck" "${pull[@]}"
check lmp pull_cement 2 "$deck" "${pull[@]}" -var cement yes -var cement_with "beta0 0.29 seed 3"
check same_geometry pull_cement/cemented.geometry plain/sample.geometry
check same_stress pull_data/stress.txt pull_cement/stress.txt 1e-7 1000 2000 3000 4000
check same_events pull_data/events.txt pull_cement/events.txt 1e-6

# Bad input: the command stops with a message naming the parameter and its range.
mkdir -p tight && cp plain/sample.in tight/ &&
  sed 's/^16 extra bond per atom/1 extra bond per atom/' plain/packing.data >tight/packing.data
bad() {  # NAME PATTERN CEMENT [more -var ...]; packing from ${bad_dir:-plain}, geometry file ${bad_geometry:-NAME/g}
  local name=$1 pattern=$2 cement=$3
  shift 3
  if lmp "$name" 1 cement.in -var dir "${bad_dir:-plain}" -var cement "$cement" -var geometry "${bad_geometry:-$name/g}" \
    "$@"; then
    echo "FAIL: $name ran"; failures=$((failures + 1))
  else
    check expect_error "$name" "$pattern"
  fi
}
bad w_range "bondlaw/cement: bondlaw: parameter cementation.w = 1.5 is invalid; valid range: \[0, 1\)" "w 1.5"
bad m0_negative "bondlaw/cement: m0 = -0.1 is out of range; valid range: \[0, inf\)" "m0 -0.1"
bad defects_range "parameter cementation.defects = 1 is invalid; valid range: \[0, 1\)" "defects 1"
bad beta0_nan "bondlaw/cement: beta0 expects a finite number, got 'nan'" "beta0 nan"
bad beta0_range "parameter cementation.beta_0 = 0.9 is invalid; valid range: \(w, 1 - w\]" "beta0 0.9"
bad content_unreachable "bondlaw/cement: content 99 % \(Vb/Vs = 0.99\): bondlaw: bond content 0.99 cannot be reached .* reachable: \[0.00[0-9]*, 0.5[0-9]*\]" "content 99"
bad content_range "bondlaw/cement: content = 100 is out of range; valid range: \(0, 100\) %" "content 100"
bad both "bondlaw/cement: give beta0 or content, not both" "beta0 0.29 content 1"
bad unknown "bondlaw/cement: unknown keyword 'sead'" "sead 3"
bad seed_range "bondlaw/cement: seed = -1 is out of range" "seed -1"
bad missing_value "bondlaw/cement: keyword seed needs a value" "seed"
bad type_range "bondlaw/cement: bond type = 2 is out of range; valid range: \[1, 1\]" "seed 3" -var type 2
bad special "bondlaw/cement: needs 'special_bonds lj/coul 1 1 1' first" "seed 3" -var special "lj/coul 0 1 1"
bad_dir=tight bad no_room "bondlaw/cement: atom [0-9]+ needs more than 1 bonds" "seed 3"
bad_geometry=missing/dir/g bad no_directory "bondlaw/cement: cannot write geometry file missing/dir/g" "seed 3"
bad_geometry=/dev/full bad full_disk "bondlaw/cement: error writing geometry file /dev/full" "seed 3"

# Once per packing: a second call (it drew new Db for the bonded pairs and
# logged 'bond content 2 %' at 1.056 %), or a call on bonds read from a data
# file, stops naming the bonds; the first call's bonds are make_sample's.
refused="bonds already join atoms of group 'all' \(the first: atoms 1-[0-9]+\); bondlaw/cement cements a packing once"
bad twice "bondlaw/cement: $plain_bonds $refused" "beta0 0.29 seed 3" -var again yes -var again_with "content 1 seed 3"
check same_geometry twice/g plain/sample.geometry
check grep -q "^bondlaw/cement: 300 spheres, .* $plain_bonds bonds added" twice/log.lammps
lmp twice_2_off 2 cement.in -var dir plain -var newton_bond off -var cement "seed 3" -var geometry twice_2_off/g \
  -var again yes && { echo "FAIL: twice_2_off ran"; failures=$((failures + 1)); }
check expect_error twice_2_off "bondlaw/cement: $plain_bonds $refused"
bad data_bonds "bondlaw/cement: $plain_bonds $refused" "seed 3" -var route data -var again yes

# Sparse packings: memory goes with the sphere count, not the box (the cell
# grid over the box took up to 1000^3 cells on every rank: 24 GB here, a
# bad_alloc abort under the address-space limit; 1.2 GB with the stray sphere
# at 0.08 m). Three spheres, one 0.3 m from the touching pair; a 50-sphere gas
# in a periodic 500 m box (2^20 cells a side at most), one pair touching
# across its boundary. On 1 and 2 ranks under a 4 GB address-space limit: each
# makes its one bond and logs it; peak resident memory under 200 MB (~50 MB;
# where /usr/bin/time is installed).
spheres_data() {  # FILE LO HI, lines "x y z" on stdin: spheres of diameter 2e-4 m in the box [LO, HI]^3
  awk -v lo="$2" -v hi="$3" 'BEGIN { OFMT = CONVFMT = "%.17g" } { x[NR] = $1; y[NR] = $2; z[NR] = $3 }
    END { printf "spheres for bondlaw/cement\n\n%d atoms\n0 bonds\n1 atom types\n1 bond types\n4 extra bond per atom\n\n", NR
          for (d = 1; d <= 3; ++d) print lo, hi, substr("xyz", d, 1) "lo", substr("xyz", d, 1) "hi"
          print "\nAtoms # hybrid\n"; for (i = 1; i <= NR; ++i) print i, 1, x[i], y[i], z[i], 2e-4, 2650, 1 }' >"$1"
}
printf '0 0 0\n1.9e-4 0 0\n0.3 0.3 0.3\n' | spheres_data stray.data -1e-3 0.301
{ awk 'BEGIN { for (i = 0; i < 48; ++i) print 100 * (i % 4) + 50, 100 * (int(i / 4) % 4) + 50, 100 * int(i / 16) + 50 }'
  printf '499.9999 250 250\n9e-5 250 250\n'; } | spheres_data gas.data 0 500
cat >sparse.in <<'DECK'
variable        before index ""
variable        inf atom 1e308*10
variable        nan atom v_inf-v_inf
units           si
atom_style      hybrid sphere bond
boundary        ${boundary}
read_data       ${data}
${before}
special_bonds   lj/coul 1 1 1
bond_style      bondlaw
bond_coeff      1 3.5e7 0.2 8e7 7e6 0.29
comm_modify     vel yes
bondlaw/cement  all 1 seed 3 geometry ${out}/cemented.geometry
DECK
bounded() {  # NAME RANKS ARGS...: sparse.in with ARGS under the limit; its peak resident memory in NAME/rss [KB]
  local name=$1 ranks=$2
  shift 2
  mkdir -p "$name"
  local run=("$mpiexec" --oversubscribe -np "$ranks")
  [ "$ranks" = 1 ] && run=()
  [ -x /usr/bin/time ] && run=(/usr/bin/time -f %M -o "$name/rss" "${run[@]}")
  (ulimit -v 4000000 && "${run[@]}" "$lmp_bondlaw" -in sparse.in -var out "$name" "$@" -log "$name/log.lammps" \
    -screen none >"$name/screen.txt" 2>&1)
}
sparse() {  # NAME RANKS BOUNDARY DATA SPHERES BOND: one bond, BOND ("1 2"), logged and written, memory bounded
  local name=$1 ranks=$2 boundary=$3 data=$4 spheres=$5 bond=$6 status rss
  bounded "$name" "$ranks" -var boundary "$boundary" -var data "$data"
  status=$?
  rss=$(tail -n 1 "$name/rss" 2>/dev/null)
  echo "$name: status $status, peak resident memory ${rss:-(not measured)} KB"
  [ "$status" = 0 ] || { grep -h ERROR "$name/log.lammps" "$name/screen.txt" 2>/dev/null | head -1; return 1; }
  grep -q "^bondlaw/cement: $spheres spheres, 1 candidate pairs, 1 with m <= m0, 0 left as defects; 1 bonds added \
(1 parallel, 0 serial)" "$name/log.lammps" || { echo "$name: not the one bond in its log"; return 1; }
  [ "$(awk 'NR > 1 { print $1, $2 }' "$name/cemented.geometry")" = "$bond" ] || { echo "$name: not bond $bond"; return 1; }
  [ -z "$rss" ] || [ "$rss" -lt 200000 ]
}
for ranks in 1 2; do
  check sparse stray_$ranks $ranks "f f f" stray.data 3 "1 2"
  check sparse gas_$ranks $ranks "p p p" gas.data 50 "49 50"
done

# Spheres that cannot be bonded: coincident centres (a NaN normal), non-finite
# positions and radii, radius 0 stop naming the atoms.
printf '0 0 0\n1.9e-4 0 0\n0 3e-4 0\n' | spheres_data cluster.data -1e-3 1e-3
check sparse cluster 1 "f f f" cluster.data 3 "1 2"  # as it is: one bond
unbondable() {  # NAME PATTERN SET-COMMAND: cluster.data changed by SET-COMMAND before cementing
  local name=$1 pattern=$2
  if bounded "$name" 1 -var boundary "f f f" -var data cluster.data -var before "$3"; then
    echo "FAIL: $name ran"; failures=$((failures + 1))
  else
    check expect_error "$name" "$pattern"
  fi
}
unbondable coincident "bondlaw/cement: atoms 1 and 2 have the same centre \(0, 0, 0\); a bond needs distinct centres" \
  "set atom 2 x 0"
unbondable position_nan "bondlaw/cement: atom 3 is at \(-?nan, 3e-04, 0\); positions must be finite" "set atom 3 x v_nan"
unbondable position_inf "bondlaw/cement: atom 3 is at \(0, inf, 0\); positions must be finite" "set atom 3 y v_inf"
unbondable radius_inf "bondlaw/cement: atom 3 has radius inf; valid range: \(0, inf\), finite" "set atom 3 diameter v_inf"
unbondable radius_nan "bondlaw/cement: atom 3 has radius -?nan; valid range" "set atom 3 diameter v_nan"
unbondable radius_zero "bondlaw/cement: atom 3 has radius 0; valid range" "set atom 3 diameter 0"
finish
