// lmp_bondlaw: a LAMMPS executable with bond_style bondlaw and the
// bondlaw/cement command registered.
// Debian's LAMMPS has no PLUGIN package, so the style is added to the
// bond-style map of a LAMMPS instance built here, which then reads its input
// as lmp does (-in FILE, -var, -log, ...).
#include <mpi.h>

#include "lammps_fmt_compat.h"  // first: before any LAMMPS header

#include "bond_bondlaw.h"
#include "cement_bondlaw.h"
#include "force.h"
#include "input.h"
#include "lammps.h"

namespace {
LAMMPS_NS::Bond *make_bondlaw(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::BondBondlaw(lmp); }
LAMMPS_NS::Command *make_cement(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::CementBondlaw(lmp); }
}  // namespace

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  {
    auto *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    (*lmp->force->bond_map)["bondlaw"] = &make_bondlaw;
    (*lmp->input->command_map)["bondlaw/cement"] = &make_cement;
    lmp->input->file();
    delete lmp;
  }
  MPI_Finalize();
  return 0;
}
