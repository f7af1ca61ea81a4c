// lmp_bondlaw: a LAMMPS executable with bond_style bondlaw, the
// bondlaw/cement, bondlaw/write_state and bondlaw/read_state commands (and
// a write_data that writes the bonds' state file beside the data file), the
// bondlaw/walls and bondlaw/leapfrog fixes and the decks' records and checks (fixes bondlaw/record and bondlaw/dump, commands
// bondlaw/write and bondlaw/check) registered.
// Debian's LAMMPS has no PLUGIN package, so the style is added to the
// bond-style map of a LAMMPS instance built here, which then reads its input
// as lmp does (-in FILE, -var, -log, ...).
#include <mpi.h>

#include "lammps_fmt_compat.h"  // first: before any LAMMPS header

#include "bond_bondlaw.h"
#include "cement_bondlaw.h"
#include "deck_bondlaw.h"
#include "fix_bondlaw.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "state_bondlaw.h"

namespace {
LAMMPS_NS::Bond *make_bondlaw(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::BondBondlaw(lmp); }
LAMMPS_NS::Command *make_cement(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::CementBondlaw(lmp); }
LAMMPS_NS::Fix *make_walls(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  return new LAMMPS_NS::FixBondlawWalls(lmp, narg, arg);
}
LAMMPS_NS::Fix *make_leapfrog(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  return new LAMMPS_NS::FixBondlawLeapfrog(lmp, narg, arg);
}
LAMMPS_NS::Fix *make_record(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  return new LAMMPS_NS::FixBondlawRecord(lmp, narg, arg);
}
LAMMPS_NS::Fix *make_dump(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  return new LAMMPS_NS::FixBondlawDump(lmp, narg, arg);
}
LAMMPS_NS::Command *make_write(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::WriteBondlaw(lmp); }
LAMMPS_NS::Command *make_check(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::CheckBondlaw(lmp); }
LAMMPS_NS::Command *make_write_state(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::WriteStateBondlaw(lmp); }
LAMMPS_NS::Command *make_read_state(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::ReadStateBondlaw(lmp); }
LAMMPS_NS::Command *make_write_data(LAMMPS_NS::LAMMPS *lmp) { return new LAMMPS_NS::WriteDataBondlaw(lmp); }
}  // namespace

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  {
    auto *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    (*lmp->force->bond_map)["bondlaw"] = &make_bondlaw;
    (*lmp->input->command_map)["bondlaw/cement"] = &make_cement;
    (*lmp->modify->fix_map)["bondlaw/walls"] = &make_walls;
    (*lmp->modify->fix_map)["bondlaw/leapfrog"] = &make_leapfrog;
    (*lmp->modify->fix_map)["bondlaw/record"] = &make_record;
    (*lmp->modify->fix_map)["bondlaw/dump"] = &make_dump;
    (*lmp->input->command_map)["bondlaw/write"] = &make_write;
    (*lmp->input->command_map)["bondlaw/check"] = &make_check;
    (*lmp->input->command_map)["bondlaw/write_state"] = &make_write_state;
    (*lmp->input->command_map)["bondlaw/read_state"] = &make_read_state;
    // write_data that also writes the bonds' state file (LAMMPS's own runs inside it).
    auto &write_data = (*lmp->input->command_map)["write_data"];
    LAMMPS_NS::WriteDataBondlaw::original = write_data;
    write_data = &make_write_data;
    lmp->input->file();
    delete lmp;
  }
  MPI_Finalize();
  return 0;
}
