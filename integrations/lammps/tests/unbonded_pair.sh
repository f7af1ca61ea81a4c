#!/bin/bash
# pair granular, set up as the README maps it, against hand values of Table 1
# (the paper's basic set: Ep = 0.7 GPa, xi = 5, mu = 0.5, beta_c = 0.15,
# f_c = 4; equal spheres R = 1e-4 m): the normal force Kn,p un, the elastic
# slopes Ks,p, Kr,p, Kt,p of the tangential, rolling and twisting springs and
# their peaks mu Fn, 0.25 f_c Fn Rc, 0.65 mu Fn Rc, each within 1e-6
# relative. The overlap (1e-9 m) makes the lever arms R and R - un/2 the same
# to 5e-6, below what the slopes are measured from.
#   unbonded_pair.sh LMP_BONDLAW DECK WORKDIR
set -euo pipefail
lmp=$1 deck=$2 work=$3
mkdir -p "$work" && cd "$work"
read -r R un Ep xi mu beta fc <<<"1e-4 1e-9 0.7e9 5 0.5 0.15 4"
# Table 1 at R (harmonic mean of equal radii) and the README's mapping.
read -r kn kt Kr Kt Rc k_roll mu_roll k_twist mu_twist <<<"$(awk -v R=$R -v Ep=$Ep -v xi=$xi -v mu=$mu \
    -v b=$beta -v fc=$fc 'BEGIN {
  kn = 2 * Ep * R; kt = kn / xi; Rc = b * R; Kr = 0.25 * kn * Rc^2; Kt = 0.5 * kt * Rc^2
  printf "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g", kn, kt, Kr, Kt, Rc, kn * b^2, 0.5 * fc * b, Kt, 0.65 * mu * Rc }')"
dt=1e-8 steps=400 status=0
# Spins that reach each peak after about 200 of the 400 steps (the elastic part first, then the peak held).
for path in shear rolling twisting; do
  read -r w1x w2x w1z w2z <<<"$(awk -v path=$path -v R=$R -v un=$un -v kn=$kn -v kt=$kt -v Kr=$Kr -v Kt=$Kt \
      -v mu=$mu -v fc=$fc -v Rc=$Rc -v dt=$dt 'BEGIN {
    Fn = kn * un; n = 200
    if (path == "shear") { w = mu * Fn / kt / n / dt / (2 * R); printf "%.17g %.17g 0 0", w, w }
    else if (path == "rolling") { w = 0.25 * fc * Fn * Rc / Kr / n / dt / 2; printf "%.17g %.17g 0 0", w, -w }
    else { w = 0.65 * mu * Fn * Rc / Kt / n / dt / 2; printf "0 0 %.17g %.17g", w, -w } }')"
  "$lmp" -in "$deck" -log "$path.log" -screen none -var radius $R -var overlap $un -var kn "$kn" -var kt "$kt" \
    -var mu $mu -var k_roll "$k_roll" -var mu_roll "$mu_roll" -var k_twist "$k_twist" -var mu_twist "$mu_twist" \
    -var w1x "$w1x" -var w2x "$w2x" -var w1z "$w1z" -var w2z "$w2z" -var steps $steps -var out "$path.txt"
  # Columns: step fy2 fz2 tqx2 tqz2. The imposed displacement or rotation after `step` steps is
  # rate * dt * step; the load is compared with min(stiffness * imposed, peak).
  if ! awk -v path=$path -v R=$R -v un=$un -v kn=$kn -v kt=$kt -v Kr=$Kr -v Kt=$Kt -v mu=$mu -v fc=$fc -v Rc=$Rc \
      -v dt=$dt -v w1x="$w1x" -v w2x="$w2x" -v w1z="$w1z" 'function abs(x) { return x < 0 ? -x : x }
      NR > 1 && $1 > 0 {
        Fn = kn * un
        if (abs($3 - Fn) > 1e-6 * Fn) { bad = 1; normal = $3 }
        if (path == "shear") { imposed = 2 * R * w1x * dt * $1; k = kt; peak = mu * Fn; load = $2 }
        else if (path == "rolling") { imposed = 2 * w1x * dt * $1; k = Kr; peak = 0.25 * fc * Fn * Rc; load = $4 }
        else { imposed = 2 * w1z * dt * $1; k = Kt; peak = 0.65 * mu * Fn * Rc; load = $5 }
        want = k * imposed; if (want > peak) want = peak
        err = abs(abs(load) - want) / peak; if (err > worst) worst = err
        if (abs(load) >= peak * (1 - 1e-9)) held++; else elastic++
      } END {
        printf "%-8s elastic steps %d, steps at the peak %d, worst |load - Table 1| %.2e of the peak\n",
               path, elastic, held, worst
        if (bad) printf "%-8s normal force %.17g, Table 1 %.17g\n", path, normal, kn * un
        exit bad || worst > 1e-6 || elastic < 150 || held < 150 }' "$path.txt"; then status=1; fi
done
exit $status
