#!/bin/bash
# A bonded pair pulled, pushed, sheared, rolled and twisted to breakage in
# LAMMPS (bond_style bondlaw) must break at the same step as
# examples/bonded_pair, with mode, fn, fs2, fr2, ft2 equal to 1e-10 relative.
#   bonded_pair.sh LMP_BONDLAW BONDED_PAIR DECK WORKDIR
set -euo pipefail
lmp=$1 pair=$2 deck=$3 work=$4
mkdir -p "$work" && cd "$work"
R=1e-4 dt=1e-8 beta=0.29
failures=0
for bond in parallel serial; do
  for path in tension compression shear rolling twisting shear+rolling shear+twisting; do
    tag=$bond-${path/+/_}
    # The hand estimate lands exactly on the strength for the linear paths:
    # 1999.5 steps of it put breakage half an increment before step 2000.
    "$pair" --bond "$bond" --path "$path" --csv "$tag.csv" >/dev/null
    inc=$(tail -1 "$tag.csv" | awk -F, '{printf "%.17g", $2 / $1 * 2000 / 1999.5}')
    line=$("$pair" --bond "$bond" --path "$path" --increment "$inc" --csv "$tag.csv")
    read -r step imposed <<<"$(tail -1 "$tag.csv" | awk -F, '{print $1, $2}')"
    # Rates that reproduce bonded_pair's imposed increments through the kinematics helper.
    vars=$(awk -v R=$R -v dt=$dt -v beta=$beta -v bond=$bond -v path=$path -v step="$step" -v imposed="$imposed" 'BEGIN {
      Db = beta * 2 * R; Hb = (bond == "serial") ? 0.05 * Db : 0; arm = R + Hb / 2
      s = imposed / step / dt; turn = 2 / Db
      v2z = 0; w1x = w1y = w1z = w2x = w2y = w2z = 0
      if (path == "tension") v2z = s
      else if (path == "compression") v2z = -s
      else if (path == "shear") { w1y = w2y = s / (2 * arm) }
      else if (path == "rolling") { w1y = s / 2; w2y = -s / 2 }
      else if (path == "twisting") { w1z = s / 2; w2z = -s / 2 }
      else if (path == "shear+rolling") { r = turn * s; w1y = (s / arm + r) / 2; w2y = (s / arm - r) / 2 }
      else if (path == "shear+twisting") { w1y = w2y = s / (2 * arm); w1z = turn * s / 2; w2z = -turn * s / 2 }
      printf "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g", Db, Hb, v2z, w1x, w1y, w1z, w2x, w2y, w2z }')
    read -r Db Hb v2z w1x w1y w1z w2x w2y w2z <<<"$vars"
    echo "1 2 $Db $Hb" >"$tag.geometry"
    "$lmp" -in "$deck" -log "$tag.log" -screen none -var radius $R -var Hb "$Hb" -var geometry "$tag.geometry" \
      -var events "$tag.events" -var steps $((step + 2)) -var v2z "$v2z" -var w1x "$w1x" -var w1y "$w1y" \
      -var w1z "$w1z" -var w2x "$w2x" -var w2y "$w2y" -var w2z "$w2z"
    event=$(sed -n 2p "$tag.events")
    if ! result=$(awk -v ref="$line" -v step="$step" -v ev="$event" 'BEGIN {
        n = split(ev, e, " "); split(ref, r, "[ =]")
        # r: broken mode <m> at <x> fn <v> fs2 <v> fr2 <v> ft2 <v>
        bad = (n < 10 || e[1] != step || e[4] != r[3])
        names[6] = "fn"; names[7] = "fs2"; names[8] = "fr2"; names[9] = "ft2"
        worst = 0
        for (c = 6; c <= 9; c++) {
          want = r[2 * (c - 6) + 7] + 0; got = e[c] + 0
          err = (want == 0) ? (got < 0 ? -got : got) : ((got - want) / want); if (err < 0) err = -err
          if (err > worst) worst = err
          if (err > 1e-10) bad = 1
        }
        printf "step %s/%s mode %s/%s worst relative difference %.2e", e[1], step, e[4], r[3], worst
        exit bad }'); then
      echo "FAIL $tag: $result"
      failures=$((failures + 1))
    else
      echo "ok   $tag: $result"
    fi
  done
done
exit $((failures > 0))
