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
# another record layout is refused; one whose settings or bond_coeff row were
# edited (flush 0, -5, 2.5; friction NaN; crushed_fn 2; beta_b NaN; Eb -1)
# stops with the deck's error naming the setting. write_data writes the data
# file and its state file; write_data nofix writes the data file.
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

# A restart file whose bond style settings or bond_coeff row were edited: the
# values pass the deck's checks, or the run stops with a LAMMPS error naming
# the setting (not a signal: status 1-127). The section after its mark
# 'bondlaw3': the layout tag (int length, characters), 7 doubles (youngs,
# stiffness_ratio, friction, contact_size, crushing, crushed_fn, flush), the
# geometry and events file names (int length, characters each), then per bond
# type 6 doubles (Eb nu_b sigma_c sigma_t beta_b post_failure).
edit_restart() {  # IN OUT settings|type1 INDEX VALUE
  perl -e '
    my ($in, $out, $row, $index, $value) = @ARGV;
    open(my $f, "<:raw", $in) or die "$in: $!"; local $/; my $d = <$f>; close $f;
    my $at = index($d, "bondlaw3"); die "$in: no bondlaw section\n" if $at < 0;
    my $p = $at + 12 + unpack("l", substr($d, $at + 8, 4));
    if ($row eq "type1") { $p += 56; for (1 .. 2) { $p += 4 + unpack("l", substr($d, $p, 4)) } }
    substr($d, $p + 8 * $index, 8) = pack("d", $value eq "nan" ? unpack("d", pack("Q", 0x7ff8000000000000)) : $value);
    open(my $o, ">:raw", $out) or die "$out: $!"; print $o $d; close $o or die "$out: $!";' "$@"
}
edited() {  # NAME PATTERN settings|type1 INDEX VALUE: two_to_one's restart file so edited, continued on 1 rank
  local name=$1 pattern=$2 status
  shift 2
  mkdir -p "$name" && edit_restart two_to_one/restart.2000 "$name/restart.2000" "$@" || return 1
  lmp "$name" 1 "$deck" "${exact[@]}" -var steps 10 -var continue_from 2000 -var restart_dir "$name"
  status=$?
  echo "$name: status $status"
  [ "$status" -gt 0 ] && [ "$status" -lt 128 ] && expect_error "$name" "$pattern"
}
# The editor finds the fields: each written back with its own value (flush 7, beta_b 0.29) leaves the file as it was.
mkdir -p unedited && check edit_restart two_to_one/restart.2000 unedited/restart.2000 settings 6 7
check cmp unedited/restart.2000 two_to_one/restart.2000
check edit_restart two_to_one/restart.2000 unedited/restart.2000 type1 4 0.29
check cmp unedited/restart.2000 two_to_one/restart.2000
restart_settings="bond_style bondlaw: restart file"
check edited flush_zero "$restart_settings: flush = 0 is out of range; valid range: \[1, 1000000000\]" settings 6 0
check edited flush_negative "$restart_settings: flush = -5 is out of range" settings 6 -5
check edited flush_fraction "$restart_settings: flush = 2.5 is out of range; valid range: \[1, 1000000000\], an integer" \
  settings 6 2.5
check edited friction_nan "$restart_settings: bondlaw: parameter particle.friction \(mu\) = nan is invalid" settings 2 nan
check edited crushed_fn "$restart_settings: bondlaw: parameter post_failure.crushed_fn = 2 is invalid" settings 5 2
check edited beta_b_nan "bond_coeff bondlaw: restart file, bond type 1: beta_b = nan is invalid; valid range: \(0, 1\]" type1 4 nan
check edited eb_negative "bond_coeff bondlaw: restart file, bond type 1: bondlaw: parameter bond.youngs_modulus \(Eb\) = -1 is invalid" \
  type1 0 -1

# The bond style issued again, naming the events file of the longer run.
mkdir -p reissued && cp reference_1/events.txt reissued/events.txt
check lmp reissued 1 "$deck" "${exact[@]}" -var steps 2000 -var continue_from 2000 -var restart_dir reference_1 \
  -var reissue yes -var bond_settings "$settings" -var dump_every 2000
later=$(awk 'NR > 1 && $1 > 2000' reference_1/events.txt | wc -l)
check grep -q "events file reissued/events.txt: continued at step 2000: $(awk 'NR > 1 && $1 <= 2000' \
reference_1/events.txt | wc -l) earlier events kept, $later of later steps dropped" reissued/log.lammps
echo "reissued: $later events of steps after 2000 dropped and written again"
compare reissued reference_1 2050 3000 4000

# write_data writes the data file and the bonds' state beside it (state.sh continues from them).
with_runs "$deck" write_data.in $'run 10\nwrite_data ${out}/sample.data'
check lmp write_data 1 write_data.in "${exact[@]}"
check grep -q "^Bonds" write_data/sample.data
check grep -q "^bondlaw-state 1" write_data/sample.data.state
with_runs "$deck" write_data_nofix.in $'run 10\nwrite_data ${out}/sample.data nofix'
check lmp write_data_nofix 1 write_data_nofix.in "${exact[@]}"
check grep -q "^Bonds" write_data_nofix/sample.data
finish
