// bondlaw/cement: Section 3 of the paper as a LAMMPS command. Cements the
// packing in the box now: every pair of the group's spheres touching or
// across a gap is a candidate; bondlaw::cement_pair draws its beta_b (Eq. 16),
// Db = beta_b Ds (Eq. 15), and bonds it when m = Hb/Db <= m0 (parallel at
// contact, serial across the gap) unless it is a defect; beta_0 may be found
// for a target bond content (bondlaw::bond_size_for_content). Each new bond's
// record (constants and state) is formed at once, so restarts and migration
// keep it as they keep every bond of the style.
//
//   bondlaw/cement group-ID bond-type [beta0 B | content C] [w W] [m0 M]
//                  [defects F] [seed S] [geometry FILE]
//
// Every rank gathers the group's positions and radii and computes the same
// candidate list in atom-ID order (a cell list of the occupied cells only),
// so the bonds and their Db do not depend on the number of ranks; a pair's
// draws come from (seed, its two sphere ids) with sphere id = atom ID - 1: a
// packing written by make_sample (atom i + 1 for the reference integrator's
// sphere i) cements exactly as make_sample cements it. Once per packing:
// bonds already joining atoms of the group stop it, as do coincident centres
// and non-finite positions or radii.
#pragma once

#include "pointers.h"

namespace LAMMPS_NS {

// LAMMPS's base of input commands (src/command.h of its sources, which
// Debian's liblammps-dev does not install): made by Input's command map, run once.
class Command : protected Pointers {
 public:
  explicit Command(LAMMPS *lmp) : Pointers(lmp) {}
  virtual void command(int, char **) = 0;
};

class CementBondlaw : public Command {
 public:
  explicit CementBondlaw(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;
};

}  // namespace LAMMPS_NS
