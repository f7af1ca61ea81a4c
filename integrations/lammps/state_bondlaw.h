// The bonds' state in a portable text file (state_file.h; README.md, "The
// state file"), and write_data that keeps it:
//
//   bondlaw/write_state FILE   every bond's record (atom IDs, type, Hb, the
//                              state and constants), bond_style bondlaw's
//                              settings and coefficients, the bondlaw fixes'
//                              restart values (fix bondlaw/walls), in
//                              atom-ID order: gathered to rank 0, which writes
//                              (each write checked)
//   bondlaw/read_state FILE    the same back, after read_data (or any other
//                              way to the same atoms and bonds), bond_style
//                              bondlaw and the fixes it names: rank 0 reads,
//                              the bonds go out by atom ID in chunks; a bond
//                              of the file missing from the topology, or of the
//                              topology missing from the file, stops it
//   write_data FILE ...        LAMMPS's write_data (the bonds' switched-off
//                              entries dropped first, as before a neighbour
//                              build), then bondlaw/write_state FILE.state;
//                              `nofix` writes no state file
//
// Neither depends on the number of ranks or the processor grid.
#pragma once

#include "cement_bondlaw.h"  // LAMMPS's Command base (Debian installs no command.h)

#include <string>

namespace LAMMPS_NS {

class WriteStateBondlaw : public Command {
 public:
  explicit WriteStateBondlaw(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;
  // The state file `file` (collective); `where` names the command in errors.
  void write(const std::string &file, const std::string &where);
};

class ReadStateBondlaw : public Command {
 public:
  explicit ReadStateBondlaw(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;
};

// Registered in place of LAMMPS's write_data, which it runs (`original`).
class WriteDataBondlaw : public Command {
 public:
  using Creator = Command *(*)(LAMMPS *);
  static Creator original;
  explicit WriteDataBondlaw(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;
};

}  // namespace LAMMPS_NS
