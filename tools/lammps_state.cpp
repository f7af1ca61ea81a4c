// lammps_state: bond_style bondlaw's state file (integrations/lammps/README.md,
// "The state file") to the library's checkpoint and back.
//
//   lammps_state to-checkpoint STATE CHECKPOINT [binary]
//       the bonds' contacts in the state file's order, as save_contacts writes
//       them (text, or binary); load_contacts reads them
//   lammps_state from-checkpoint STATE CHECKPOINT OUT
//       STATE with each bond's state and constants replaced by the
//       checkpoint's contact of the same index (the same count); atom IDs,
//       types, Hb, settings and fixes from STATE
//
// Both files are read and checked field by field (state_file.h and
// checkpoint.hpp); a bond that was never formed ("unformed") has no contact
// to convert and is refused. Every write is checked.
#include "../integrations/lammps/state_file.h"

#include <cstring>
#include <fstream>
#include <iostream>

namespace {

using Contacts = bondlaw::ContactArrays<double, bondlaw_state::features>;

struct StateFile {
  bondlaw_state::Header header;
  std::vector<bondlaw_state::Bond> bonds;
};

StateFile read_state(const std::string &name) {
  std::ifstream in(name);
  if (!in) throw std::runtime_error("cannot read " + name);
  bondlaw_state::Reader reader(in, name);
  StateFile s{reader.read_header(), {}};
  bondlaw_state::Bond b;
  while (reader.next(b)) s.bonds.push_back(b);
  return s;
}

void written(std::ostream &out, const std::string &name) {
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + name + ": " + std::strerror(errno));
}

}  // namespace

int main(int argc, char **argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "to-checkpoint" && (argc == 4 || (argc == 5 && std::string(argv[4]) == "binary"))) {
      const StateFile s = read_state(argv[2]);
      Contacts contacts;
      for (const auto &b : s.bonds) {
        if (!b.formed)
          throw std::invalid_argument(std::string(argv[2]) + " line " + std::to_string(b.line) + ": bond " +
                                      std::to_string(b.atom1) + "-" + std::to_string(b.atom2) +
                                      " is unformed: it has no state to convert");
        contacts.push_back(b.state, b.constants);
      }
      std::ofstream out(argv[3], std::ios::binary);
      bondlaw::save_contacts(out, contacts, argc == 5 ? bondlaw::CheckpointFormat::binary : bondlaw::CheckpointFormat::text);
      written(out, argv[3]);
    } else if (mode == "from-checkpoint" && argc == 5) {
      StateFile s = read_state(argv[2]);
      std::ifstream in(argv[3], std::ios::binary);
      if (!in) throw std::runtime_error(std::string("cannot read ") + argv[3]);
      Contacts contacts;
      bondlaw::load_contacts(in, contacts);
      if (contacts.size() != s.bonds.size())
        throw std::invalid_argument(std::string(argv[3]) + ": " + std::to_string(contacts.size()) + " contacts, " +
                                    argv[2] + " has " + std::to_string(s.bonds.size()) + " bonds");
      std::ofstream out(argv[4]);
      bondlaw_state::write_header(out, s.header);
      for (std::size_t i = 0; i < s.bonds.size(); ++i) {
        s.bonds[i].state = contacts.state(i);
        s.bonds[i].constants = contacts.bond(i);
        s.bonds[i].formed = true;
        bondlaw_state::write_bond(out, s.bonds[i]);
        if (!out) break;
      }
      written(out, argv[4]);
    } else {
      std::cerr << "usage: lammps_state to-checkpoint STATE CHECKPOINT [binary]\n"
                   "       lammps_state from-checkpoint STATE CHECKPOINT OUT\n";
      return 2;
    }
  } catch (const std::exception &e) {
    std::cerr << "lammps_state: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
