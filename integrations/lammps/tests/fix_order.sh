#!/bin/bash
# bond_style bondlaw keeps its bonds' states in bond-list order between
# neighbour builds and stores them into the per-atom records in fix
# bondlaw/prune's pre_exchange. A fix that moves atoms in its own pre_exchange
# (fix balance) before that would carry stale records to other ranks: the run
# must stop with a message that says what to declare first, and go on when
# the fix is declared first.
#   fix_order.sh LMP_BONDLAW MPIEXEC WORKDIR
set -euo pipefail
lmp=$1 mpiexec=$2 work=$3
mkdir -p "$work" && cd "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
deck() {  # $1: commands before fix balance
  cat <<DECK
units           si
atom_style      hybrid sphere bond
boundary        p p p
comm_modify     vel yes
lattice         sc 2e-4
region          box block 0 8 0 4 0 4
create_box      1 box bond/types 1 extra/bond/per/atom 6 extra/special/per/atom 30
create_atoms    1 box
set             type 1 diameter 2e-4 density 2650e3
special_bonds   lj/coul 0 1 1
pair_style      granular
pair_coeff      * * hooke 1.4e5 0 tangential linear_history 2.8e4 0 0.5 damping velocity
neighbor        2e-5 bin
neigh_modify    delay 0 every 5 check no
bond_style      bondlaw
bond_coeff      1 3.5e7 0.2 8e10 7e9 0.29
$1
fix             balance all balance 10 1.0 shift x 5 1.0
create_bonds    many all all 1 1.98e-4 2.02e-4
special_bonds   lj/coul 1 1 1
velocity        all create 1e10 4928459 loop geom
fix             integrate all nve/sphere
timestep        1e-7
run             50
DECK
}
status=0
deck "" >in.wrong_order
if "$mpiexec" --oversubscribe -np 2 "$lmp" -in in.wrong_order -log wrong_order.log -screen none >wrong_order.out 2>&1; then
  echo "fix balance before fix bondlaw/prune: ran, expected an error"; status=1
elif grep -q "declare 'fix BONDLAW_PRUNE all bondlaw/prune' before it" wrong_order.log wrong_order.out; then
  echo "fix balance before fix bondlaw/prune: stopped with the message"
else
  echo "fix balance before fix bondlaw/prune: failed without the message:"; cat wrong_order.out; status=1
fi
deck "fix BONDLAW_PRUNE all bondlaw/prune" >in.right_order
if "$mpiexec" --oversubscribe -np 2 "$lmp" -in in.right_order -log right_order.log -screen none >right_order.out 2>&1 &&
   grep -q "Loop time" right_order.log; then
  echo "fix bondlaw/prune declared first: ran ($(awk '/Neighbor list builds/ {print $5}' right_order.log) neighbour list builds)"
else
  echo "fix bondlaw/prune declared first: did not run:"; cat right_order.out; status=1
fi
exit $status
