#!/bin/bash
# The programs as a user runs them: --help, bad options, a full disk, an
# unwritable output directory and an interrupt. Each case names what must happen; the test
# fails on the first case that does not.
#   command_lines.sh BONDED_PAIR CEMENTED_TRIAXIAL BOND_PROPERTIES [MAKE_SAMPLE] WORKDIR
set -uo pipefail
if [ $# -eq 5 ]; then
  bonded_pair=$1 triaxial=$2 properties=$3 make_sample=$4 work=$5
else
  bonded_pair=$1 triaxial=$2 properties=$3 make_sample="" work=$4
fi
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect STATUS PATTERN -- COMMAND...: the exit status and a pattern of stdout+stderr.
expect() {
  local status=$1 pattern=$2
  shift 3
  local out code
  out=$(timeout 120 "$@" 2>&1)
  code=$?
  if [ "$code" != "$status" ]; then fail "$* -> status $code, expected $status: $(echo "$out" | tail -2)"; return; fi
  if ! grep -qE -- "$pattern" <<<"$out"; then fail "$* -> output lacks /$pattern/: $(echo "$out" | tail -2)"; return; fi
  echo "ok: $* -> $code"
}

# --help: every option listed with its default, status 0.
for program in "$bonded_pair" "$triaxial" "$properties" $make_sample; do
  expect 0 "^usage: " -- "$program" --help
  out=$("$program" --help)
  options=$(grep -cE '^  --' <<<"$out")
  defaults=$(grep -cE '; default: ' <<<"$out")
  [ "$options" -ge 3 ] && [ "$defaults" -ge $((options - 1)) ] || fail "$program --help: $options options, $defaults defaults"
done
grep -q -- "--radius X" <<<"$("$bonded_pair" --help)" && grep -q "\[m\]; range (0, inf); default: 1e-04" <<<"$("$bonded_pair" --help)" ||
  fail "bonded_pair --help does not give --radius with unit, range and default"

# Malformed numbers, NaN, out of range, inexact integers, unknown options, missing values: status 2, the option named.
expect 2 "--normal-force = nan is not a finite number" -- "$bonded_pair" --normal-force nan
expect 2 "--gap = -1e-6 is out of range; valid range: \[0, inf\)" -- "$bonded_pair" --gap -1e-6
expect 2 "--gap = nan is not a finite number" -- "$bonded_pair" --gap nan
expect 2 "--radius expects a number, got '1e-4abc'" -- "$bonded_pair" --radius 1e-4abc
expect 2 "--steps = 1e12 is out of range" -- "$bonded_pair" --steps 1e12
expect 2 "--steps expects an integer, got '1.5'" -- "$bonded_pair" --steps 1.5
expect 2 "--steps = 9223372036854775807 is out of range" -- "$bonded_pair" --steps 9223372036854775807
expect 2 "--radius = 1e999 is not a finite number" -- "$bonded_pair" --radius 1e999
expect 2 "missing value after --steps" -- "$bonded_pair" --steps
expect 2 "missing value after --steps" -- "$bonded_pair" --steps --csv x.csv
expect 2 "unknown option --bogus" -- "$bonded_pair" --bogus 1
expect 2 "option --steps is given twice" -- "$bonded_pair" --steps 100 --steps=200
expect 2 "--bond = 'diagonal' is not one of parallel\|serial" -- "$bonded_pair" --bond diagonal
expect 2 "a serial bond needs --gap > 0" -- "$bonded_pair" --bond serial --gap 0
expect 2 "--normal-force 10 N alone breaks the bond" -- "$bonded_pair" --normal-force 10
expect 1 "Rnc \(Eqs. 9a, 10a.*valid range" -- "$bonded_pair" --bond serial --gap 0.1 --radius 1e-4 --beta-b 1e-4
expect 0 "^broken mode=coupled" -- "$bonded_pair" --steps 4e2 --csv x.csv
expect 2 "--spheres = 0 is out of range; valid range: \[20, 1000000\]" -- "$triaxial" --spheres 0
expect 2 "--confining = nan is not a finite number" -- "$triaxial" --confining nan
expect 2 "--strain = nan is not a finite number" -- "$triaxial" --strain nan
expect 2 "--contents = nan is not a finite number" -- "$triaxial" --contents 1,nan
expect 2 "--contents: -1 is out of range" -- "$triaxial" --contents -1
expect 2 "--shear-steps = 1e12 is out of range" -- "$triaxial" --shear-steps 1e12
expect 2 "--time-step-fraction = 0 is out of range; valid range: \(0, 1\]" -- "$triaxial" --time-step-fraction 0
expect 2 "--time-step-fraction = 1.5 is out of range" -- "$triaxial" --time-step-fraction 1.5
expect 2 "--chi-c-signs = 'minus' is not one of printed\|negative" -- "$triaxial" --chi-c-signs minus
expect 2 "--defects = 1 is out of range; valid range: \[0, 1\)" -- "$triaxial" --defects 1
expect 2 "--radius expects a number, got 'abc'" -- "$properties" --radius abc
expect 2 "--confining: 1e\+05 Pa is given twice" -- "$triaxial" --confining 1e5,50e3,1e5
expect 2 "--void-ratio and --packing-friction both choose the packing friction" -- \
  "$triaxial" --void-ratio 0.9 --packing-friction 0.2
expect 2 "--void-ratio = 4 is out of range; valid range: \[0, 3\]" -- "$triaxial" --void-ratio 4
expect 2 "--confining: 0 is out of range; valid range: \(0, 1e\+09\]" -- "$triaxial" --confining 50e3,0
# A confining-pressure list: each content at each pressure on the one sample, files named by both.
expect 0 "^confining 200 kPa" -- "$triaxial" --spheres 20 --contents 0,1 --confining 50e3,200e3 --shear-steps 20 \
  --out pressures
for tag in 0pct_50kPa 1pct_50kPa 0pct_200kPa 1pct_200kPa; do
  [ -s pressures/triaxial_$tag.csv ] && [ -s pressures/breakage_$tag.csv ] || fail "--confining list: no files for $tag"
  grep -q ",$tag," pressures/summary.csv || fail "--confining list: summary.csv has no row for $tag"
done
[ "$(wc -l <pressures/summary.csv)" -eq 5 ] || fail "--confining list: summary.csv has not 4 rows"
# --shear-steps below 5 used to divide by zero (SIGFPE) in the progress report.
for n in 1 3; do
  expect 0 "^0.00,[-0-9.]+,[-0-9.]+," -- "$triaxial" --spheres 20 --contents 0 --shear-steps $n --out steps_$n
  [ "$(wc -l <steps_$n/triaxial_0pct.csv)" -ge 2 ] || fail "--shear-steps $n wrote no CSV rows"
done
# Contents are named by their exact text: 1 and 1.04 % keep files and summary rows of their own; a content
# given twice, or one that cannot be reached, is refused before the first test runs.
expect 0 "^1.04,[0-9.]+," -- "$triaxial" --spheres 20 --contents 1,1.04 --shear-steps 20 --out near_contents
for tag in 1pct 1.04pct; do
  [ -s near_contents/triaxial_$tag.csv ] && [ "$(grep -c ",$tag," near_contents/summary.csv)" = 1 ] ||
    fail "--contents 1,1.04: no file or not one summary row for $tag"
done
cmp -s near_contents/triaxial_1pct.csv near_contents/triaxial_1.04pct.csv && fail "--contents 1,1.04: one curve twice"
expect 2 "--contents: 1 % is given twice" -- "$triaxial" --contents 1,1
expect 1 "--contents 0.04: bondlaw: bond content 0.0004 cannot be reached" -- \
  "$triaxial" --spheres 20 --contents 0,0.04 --shear-steps 2000 --out unreachable
[ -n "$(ls -A unreachable)" ] && fail "--contents 0,0.04: files written before the content was refused: $(ls unreachable)"

# A program that does not poll for interrupts ends at once on SIGTERM (the default action).
"$bonded_pair" --steps 100000000 --csv /dev/null >/dev/null 2>&1 &
pid=$!
sleep 0.5
kill -s TERM $pid
wait $pid
code=$?
[ "$code" = 143 ] || fail "bonded_pair on SIGTERM: status $code, expected 143 (killed by the signal)"

# Bonds so stiff that their breaking opening is below what the coordinates resolve: a warning with both numbers.
expect 0 "warning: the smallest bond breaking opening \(Rnt/Kn,b\) [0-9.e-]+ m is within 1000 ulps of what the double \
coordinates resolve at \|x\| = [0-9.e-]+ m" -- "$triaxial" --spheres 20 --contents 1 --shear-steps 1 --eb-over-ep 1e9 \
  --out stiff_bonds
out=$("$triaxial" --spheres 20 --contents 1 --shear-steps 1 --out plain_bonds 2>&1)
grep -q "warning" <<<"$out" && fail "the paper's bonds were warned of: $(grep warning <<<"$out")"

# SIGTERM or SIGINT in the shear stage: a message, status 128 + signal, and nothing that looks complete (the
# test in progress left as *.partial, no summary.csv).
for signal in TERM INT; do
  dir=interrupted_$signal
  "$triaxial" --spheres 100 --contents 0 --shear-steps 100000000 --out "$dir" >"$dir.log" 2>&1 &
  pid=$!
  for _ in $(seq 600); do [ -e "$dir/triaxial_0pct.csv.partial" ] && break; sleep 0.1; done  # in the shear stage
  sleep 0.5
  kill -s "$signal" $pid
  wait $pid
  code=$?
  want=$([ $signal = TERM ] && echo 143 || echo 130)
  [ "$code" = "$want" ] || fail "SIG$signal: status $code, expected $want"
  grep -q "cemented_triaxial: interrupted by SIG$signal: files not complete are left as NAME.partial" \
    "$dir.log" || fail "SIG$signal: no message: $(tail -1 "$dir.log")"
  [ -e "$dir/triaxial_0pct.csv.partial" ] && [ ! -e "$dir/triaxial_0pct.csv" ] && [ ! -e "$dir/summary.csv" ] ||
    fail "SIG$signal: files that look complete: $(ls "$dir")"
done

# A full disk: an error naming the file, never status 0.
expect 1 "/dev/full: write failed: No space left on device" -- "$bonded_pair" --csv /dev/full
expect 1 "standard output: write failed" -- bash -c "'$bonded_pair' > /dev/full"
# (A file is written as NAME.partial and renamed when complete; a link at NAME is written through, in place.)
mkdir -p full_disk && ln -sf /dev/full full_disk/triaxial_0pct.csv
mkdir -p full_packing && ln -sf /dev/full full_packing/packing.data
mkdir -p full_partial && ln -sf /dev/full full_partial/triaxial_0pct.csv.partial
expect 1 "full_partial/triaxial_0pct.csv: write failed: No space left on device" -- \
  "$triaxial" --spheres 20 --contents 0 --shear-steps 400 --out full_partial
[ -c /dev/full ] || fail "/dev/full is no longer the device: $(ls -l /dev/full)"
expect 1 "full_packing/packing.data: write failed: No space left on device" -- \
  "$triaxial" --spheres 20 --contents 0 --shear-steps 400 --lammps-packing full_packing --out packing_out
expect 1 "full_disk/triaxial_0pct.csv: write failed: No space left on device" -- \
  "$triaxial" --spheres 20 --contents 0 --shear-steps 400 --out full_disk
expect 1 "standard output: write failed" -- bash -c "'$properties' > /dev/full"

# An output directory that cannot be written is found before any computation.
touch not_a_directory
start=$(date +%s)
expect 1 "output directory not_a_directory/out cannot be created" -- "$triaxial" --out not_a_directory/out
expect 1 "output directory not_a_directory/packing cannot be created" -- \
  "$triaxial" --lammps-packing not_a_directory/packing
if [ -n "$make_sample" ]; then
  expect 1 "output directory not_a_directory/out cannot be created" -- "$make_sample" --out not_a_directory/out
  expect 2 "--spheres = 1 is out of range" -- "$make_sample" --spheres 1
  expect 1 "parameter cementation.beta_0 = 0.1 is invalid; valid range: \(w, 1 - w\]" -- "$make_sample" --beta0 0.1 --w 0.2
fi
[ $(( $(date +%s) - start )) -le 5 ] || fail "the unwritable directory was found only after $(( $(date +%s) - start )) s"

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
