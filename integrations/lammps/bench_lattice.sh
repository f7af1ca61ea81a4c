#!/bin/bash
# ns per bond-step of bond_style bondlaw next to bond_style harmonic on the
# 8000-sphere bonded lattice (in.lattice: 24000 bonds, 2000 steps, no
# breakage), on 1 and 2 MPI ranks, from the Bond line of LAMMPS's timer
# (average over ranks). Wall-clock: noisy on shared machines; repeat to judge.
#   bench_lattice.sh LMP_BONDLAW [steps] [workdir]
set -euo pipefail
lmp=$(realpath "$1") steps=${2:-2000} work=${3:-lattice-bench}
deck=$(cd "$(dirname "$0")" && pwd)/in.lattice
mkdir -p "$work" && cd "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
echo "ranks style     bond_s    ns_per_bond_step  ratio_to_harmonic"
for ranks in 1 2; do
  declare -A ns=()
  for style in harmonic bondlaw; do
    mpirun --oversubscribe -np $ranks "$lmp" -in "$deck" -var style $style -var steps "$steps" \
      -log "$style-$ranks.log" -screen none
    bond=$(awk '/^Bond +\|/ {print $5}' "$style-$ranks.log")
    bonds=$(awk '/Added [0-9]+ bonds/ {print $2}' "$style-$ranks.log")
    ns[$style]=$(awk -v t="$bond" -v n="$bonds" -v s="$steps" 'BEGIN {printf "%.1f", t / (n * s) * 1e9}')
    printf "%-5s %-9s %-9s %-17s %s\n" $ranks $style "$bond" "${ns[$style]}" \
      "$(awk -v a="${ns[$style]}" -v b="${ns[harmonic]}" 'BEGIN {printf "%.1f", a / b}')"
  done
done
