# Shared by the LAMMPS test scripts (sourced): running the driver, decks
# with other run commands, and the comparisons of stress histories and
# breakage events. Each comparison prints one line and returns nonzero
# when it fails; `check` counts the failures.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
failures=0
check() {  # command...: run it, count a failure
  "$@" || { echo "FAIL: $*"; failures=$((failures + 1)); }
}
finish() {
  echo "$failures failure(s)"
  [ "$failures" -eq 0 ]
}

# lmp NAME RANKS DECK [-var ...]: runs the deck with output directory NAME
# (created; log in NAME/log.lammps); returns LAMMPS's status.
lmp() {
  local name=$1 ranks=$2 deck=$3
  shift 3
  mkdir -p "$name"
  local launch=("$mpiexec" --oversubscribe -np "$ranks")
  [ "$ranks" = 1 ] && launch=()  # a singleton MPI process: no launcher start-up
  "${launch[@]}" "$lmp_bondlaw" -in "$deck" -var out "$name" "$@" -log "$name/log.lammps" -screen none \
    >"$name/screen.txt" 2>&1
}

# with_runs DECK OUT COMMANDS: DECK with its last line (the run command) replaced by COMMANDS.
with_runs() {
  local deck=$1 out=$2 commands=$3
  [[ "$(tail -n 1 "$deck")" == run* ]] || { echo "with_runs: $deck does not end with its run command"; return 1; }
  { head -n -1 "$deck"; printf '%s\n' "$commands"; } >"$out"
}

# same_stress REF OTHER TOLERANCE STEP...: the stress rows of OTHER at these
# steps (every row of a step: the end of one run and the setup of the next)
# within TOLERANCE of REF's, relative.
same_stress() {
  local ref=$1 other=$2 tolerance=$3
  shift 3
  awk -v tol="$tolerance" -v steps="$*" -v name="$other" '
    BEGIN { n = split(steps, s, " "); for (i = 1; i <= n; ++i) want[s[i]] = 1 }
    FNR == NR { if (!($1 in ref)) ref[$1] = $2; next }
    ($1 in want) {
      if (!($1 in ref)) { print name ": step " $1 " missing from the reference"; bad = 1; next }
      d = $2 - ref[$1]; if (d < 0) d = -d; r = ref[$1] < 0 ? -ref[$1] : ref[$1]
      if (d / r > worst) worst = d / r
      seen[$1] = 1
    }
    END {
      for (k in want) if (!(k in seen)) { print name ": no row at step " k; bad = 1 }
      printf "%s: stress at steps %s within %.2e of the reference (allowed %s)\n", name, steps, worst, tol
      exit bad || worst > tol }' "$ref" "$other"
}

# same_events REF OTHER TOLERANCE: the same breakages (step, atoms, mode,
# type) in the same order, fn, fs2, fr2, ft2 within TOLERANCE, the released
# energy within TOLERANCE relative; each once.
same_events() {
  local ref=$1 other=$2 tolerance=$3
  if [ "$(wc -l <"$ref")" != "$(wc -l <"$other")" ]; then
    echo "$other: $(($(wc -l <"$other") - 1)) events, the reference $(($(wc -l <"$ref") - 1))"
    return 1
  fi
  paste -d' ' "$ref" "$other" | awk -v tol="$tolerance" -v name="$other" '
    NR == 1 { if (NF != 22) bad = 1; next }
    { h = NF / 2
      if ($1 != $(1 + h) || $2 != $(2 + h) || $3 != $(3 + h) || $4 != $(4 + h) || $5 != $(5 + h)) bad = 1
      for (c = 6; c <= 9; c++) { d = $c - $(c + h); if (d < 0) d = -d; if (d > worst) worst = d }
      d = $11 - $(11 + h); s = $11; if (d < 0) d = -d; if (s < 0) s = -s
      if (d > tol * s) released_bad = 1 }
    END {
      printf "%s: %d events, same steps, atoms and modes: %s; fn, fs2, fr2, ft2 within %.2e (allowed %s); released energies %s\n",
             name, NR - 1, bad ? "NO" : "yes", worst, tol, released_bad ? "DIFFER" : "agree"
      exit bad || released_bad || NR < 4 || worst > tol }'
}

# same_bond_states REF OTHER TOLERANCE: two dumps of compute bondlaw/local
# (atom1 atom2 kind fn fs2 fr2 ft2 sum energy): the same bonds, every value
# within TOLERANCE of its column's largest magnitude.
same_bond_states() {
  local ref=$1 other=$2 tolerance=$3
  paste -d' ' <(awk 'NR > 9' "$ref" | sort -k1,1n -k2,2n) <(awk 'NR > 9' "$other" | sort -k1,1n -k2,2n) |
    awk -v tol="$tolerance" -v name="$other" '
      { if ($1 != $10 || $2 != $11 || $3 != $12) bad = 1
        for (c = 4; c <= 9; c++) { d = $c - $(c + 9); if (d < 0) d = -d; s = $c < 0 ? -$c : $c
                                   if (s > scale[c]) scale[c] = s; if (d > diff[c]) diff[c] = d } }
      END {
        for (c = 4; c <= 9; c++) if (scale[c] > 0 && diff[c] / scale[c] > worst) worst = diff[c] / scale[c]
        printf "%s: %d intact bonds, same bonds: %s; states within %.2e of each value'"'"'s scale (allowed %s)\n",
               name, NR, bad ? "NO" : "yes", worst, tol
        exit bad || NR < 10 || worst > tol }'
}

# expect_error NAME PATTERN: the run NAME stopped, its log or screen names the error.
expect_error() {
  local name=$1 pattern=$2
  if grep -qE -- "$pattern" "$name/log.lammps" "$name/screen.txt" 2>/dev/null; then
    echo "$name: stopped with /$pattern/"
  else
    echo "$name: no /$pattern/ in its log: $(grep -h ERROR "$name/log.lammps" "$name/screen.txt" 2>/dev/null | head -1)"
    return 1
  fi
}

# triaxial_packing CEMENTED_TRIAXIAL DIR: a 300-sphere packing for
# in.cemented_triaxial (DIR/packing.data, DIR/packing.in) from the reference
# program's shortest run.
triaxial_packing() {
  "$1" --spheres 300 --contents 0 --axial-strain 0.1 --shear-steps 10 --lammps-packing "$2" --out "$2.reference" \
    >"$2.log" 2>&1 || { cat "$2.log"; echo "FAIL: cemented_triaxial --lammps-packing $2"; return 1; }
}

# in.cemented_triaxial's settings under which LAMMPS continues exactly (pair
# granular without history, no sorting, neighbour lists every step), on the
# 3 % sample of triaxial_packing's directory, 2 % in 4000 steps.
triaxial_exact=(-var dir packing -var content 3 -var strain 2 -var shear_steps 4000 -var history no -var sort no
                -var every 1 -var check no)
