#!/bin/bash
# A bonded pair pulled, pushed, sheared, rolled and twisted to breakage in
# LAMMPS (bond_style bondlaw) must break at the same step as
# examples/bonded_pair, with mode, fn, fs2, fr2, ft2 and the released energy
# equal to 1e-10 relative.
#   bonded_pair.sh LMP_BONDLAW BONDED_PAIR DECK WORKDIR
set -euo pipefail
lmp=$1 pair=$2 deck=$3 work=$4
mkdir -p "$work" && cd "$work"
R=1e-4 dt=1e-8 beta=0.29
failures=0
cases=()
for bond in parallel serial; do
  for path in tension compression shear rolling twisting shear+rolling shear+twisting; do cases+=("$bond $path 0"); done
done
# Modification 1: a serial bond sheared off under a held compressive force goes on as a
# post-failure contact carrying the same normal force (checked below, after the event).
cases+=("serial shear 0.02")
for case in "${cases[@]}"; do
    read -r bond path held <<<"$case"
    tag=$bond-${path/+/_}-$held
    # The hand estimate lands exactly on the strength for the linear paths:
    # 1999.5 steps of it put breakage half an increment before step 2000.
    "$pair" --bond "$bond" --path "$path" --normal-force "$held" --csv "$tag.csv" >/dev/null
    inc=$(tail -1 "$tag.csv" | awk -F, '{printf "%.17g", $2 / $1 * 2000 / 1999.5}')
    line=$("$pair" --bond "$bond" --path "$path" --normal-force "$held" --increment "$inc" --csv "$tag.csv")
    read -r step imposed <<<"$(tail -1 "$tag.csv" | awk -F, '{print $1, $2}')"
    # Rates that reproduce bonded_pair's imposed increments through the kinematics helper.
    read -r Db Hb v2z shear roll twist <<<"$(awk -v R=$R -v dt=$dt -v beta=$beta -v bond=$bond -v path=$path \
        -v step="$step" -v imposed="$imposed" 'BEGIN {
      Db = beta * 2 * R; Hb = (bond == "serial") ? 0.05 * Db : 0
      s = imposed / step / dt; turn = 2 / Db; v2z = shear = roll = twist = 0
      if (path == "tension") v2z = s
      else if (path == "compression") v2z = -s
      else if (path == "shear") shear = s
      else if (path == "rolling") roll = s
      else if (path == "twisting") twist = s
      else if (path == "shear+rolling") { shear = s; roll = turn * s }
      else if (path == "shear+twisting") { shear = s; twist = turn * s }
      printf "%.17g %.17g %.17g %.17g %.17g %.17g", Db, Hb, v2z, shear, roll, twist }')"
    echo "1 2 $Db $Hb" >"$tag.geometry"
    "$lmp" -in "$deck" -log "$tag.log" -screen none -var radius $R -var Hb "$Hb" -var geometry "$tag.geometry" \
      -var events "$tag.events" -var steps $((step + 2)) -var v2z "$v2z" -var shear_rate "$shear" \
      -var roll_rate "$roll" -var twist_rate "$twist" -var held_force "$held"
    event=$(sed -n 2p "$tag.events")
    # The released energy too, except where bonded_pair's whole contact and the style differ by design: a
    # parallel bond's unbonded springs are pair granular's in LAMMPS, and on rolling and twisting paths the
    # hand-over changes their energy (Rc from beta_c R to Rb).
    compare_released=1
    if [ "$bond" = parallel ] && [[ "$path" == *rolling* || "$path" == *twisting* ]]; then compare_released=0; fi
    # A serial bond crushed in compression (fn > 0.9) hands over with un0 = 0 (Eq. 14): the normal force
    # jumps up, so the energy "released" is negative (created); every other breakage releases energy.
    crushed=0
    if [ "$bond" = serial ] && [ "$path" = compression ]; then crushed=1; fi
    if ! result=$(awk -v ref="$line" -v step="$step" -v ev="$event" -v released=$compare_released \
        -v crushed=$crushed 'BEGIN {
        n = split(ev, e, " "); split(ref, r, "[ =]")
        # r: broken mode <m> at <x> fn <v> fs2 <v> fr2 <v> ft2 <v> released <v>; e: the events file (column 11 released)
        bad = (n < 11 || e[1] != step || e[4] != r[3])
        worst = 0
        for (c = 6; c <= 10; c++) {
          if (c == 10 && !released) continue
          want = r[2 * (c - 6) + 7] + 0; got = (c == 10 ? e[11] : e[c]) + 0
          err = (want == 0) ? (got < 0 ? -got : got) : ((got - want) / want); if (err < 0) err = -err
          if (err > worst) worst = err
          if (err > 1e-10) bad = 1
        }
        if (released && !(crushed ? r[15] < 0 : r[15] > 0)) bad = 1
        printf "step %s/%s mode %s/%s worst relative difference %.2e (fn, fs2, fr2, ft2%s)", e[1], step, e[4], r[3],
               worst, released ? ", released energy " r[15] " J" : ""
        exit bad }'); then
      echo "FAIL $tag: $result"
      failures=$((failures + 1))
    else
      echo "ok   $tag: $result"
    fi
    if [ "$held" != 0 ]; then  # no jump of the normal force on sphere 2 across breakage (Eq. 14, compressive case)
      if awk -v step="$step" -v held="$held" '$1 == step - 1 || $1 == step + 1 {
          d = ($2 - held) / held; if (d < 0) d = -d; if (d > 1e-9) bad = 1; n++ }
          END { printf "     normal force on sphere 2 before and after breakage: %s\n", (bad || n != 2) ? "JUMPS" : "held"
                exit bad || n != 2 }' "$tag.events.force"; then :; else failures=$((failures + 1)); fi
    fi
done
exit $((failures > 0))
