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
// to convert and is refused, both ways. Every write is checked, and the
// output is written as NAME.partial and renamed once complete.
#include "../integrations/lammps/state_file.h"

#include <cstdio>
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

// Writes `name` through write(stream): under NAME.partial, renamed once closed without error.
template <class Write>
void write_file(const std::string &name, std::ios::openmode mode, Write &&write) {
  const std::string partial = name + ".partial";
  std::ofstream out(partial, mode);
  if (out) write(out);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + name + ": " + std::strerror(errno));
  if (std::rename(partial.c_str(), name.c_str()) != 0)
    throw std::runtime_error("cannot rename " + partial + " to " + name + ": " + std::strerror(errno));
}

// Refuses a bond that was never formed: no contact to convert.
void require_formed(const bondlaw_state::Bond &b, const std::string &file) {
  if (!b.formed)
    throw std::invalid_argument(file + " line " + std::to_string(b.line) + ": bond " + std::to_string(b.atom1) + "-" +
                                std::to_string(b.atom2) + " is unformed: it has no state to convert");
}

}  // namespace

int main(int argc, char **argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "to-checkpoint" && (argc == 4 || (argc == 5 && std::string(argv[4]) == "binary"))) {
      const StateFile s = read_state(argv[2]);
      Contacts contacts;
      for (const auto &b : s.bonds) {
        require_formed(b, argv[2]);
        contacts.push_back(b.state, b.constants);
      }
      write_file(argv[3], std::ios::binary, [&](std::ostream &out) {
        bondlaw::save_contacts(out, contacts,
                               argc == 5 ? bondlaw::CheckpointFormat::binary : bondlaw::CheckpointFormat::text);
      });
    } else if (mode == "from-checkpoint" && argc == 5) {
      StateFile s = read_state(argv[2]);
      for (const auto &b : s.bonds) require_formed(b, argv[2]);
      std::ifstream in(argv[3], std::ios::binary);
      if (!in) throw std::runtime_error(std::string("cannot read ") + argv[3]);
      Contacts contacts;
      bondlaw::load_contacts(in, contacts);
      if (contacts.size() != s.bonds.size())
        throw std::invalid_argument(std::string(argv[3]) + ": " + std::to_string(contacts.size()) + " contacts, " +
                                    argv[2] + " has " + std::to_string(s.bonds.size()) + " bonds");
      write_file(argv[4], std::ios::out, [&](std::ostream &out) {
        bondlaw_state::write_header(out, s.header);
        for (std::size_t i = 0; i < s.bonds.size() && out; ++i) {
          s.bonds[i].state = contacts.state(i);
          s.bonds[i].constants = contacts.bond(i);
          bondlaw_state::write_bond(out, s.bonds[i]);
        }
      });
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
