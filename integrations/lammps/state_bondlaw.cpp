// bondlaw/write_state, bondlaw/read_state and lmp_bondlaw's write_data (state_bondlaw.h).
#include <mpi.h>

#include "lammps_fmt_compat.h"  // first: before any LAMMPS header

#include "state_bondlaw.h"

#include "bond_bondlaw.h"
#include "lammps_input.h"
#include "state_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;
using namespace bondlaw_lammps;

namespace {

static_assert(std::is_same_v<bondlaw_state::State, BondBondlaw::Law::State>, "the state file's layout is the bond style's");
static_assert(sizeof(BondBondlaw::Record) == sizeof(bondlaw_state::State) + sizeof(bondlaw_state::Constants) +
                                                 2 * sizeof(double));
static_assert(std::is_trivially_copyable_v<bondlaw_state::Bond>);

constexpr std::size_t chunk_bonds = 4096;  // bonds read and sent out at a time

BondBondlaw *bond_style(Error *error, Force *force, const std::string &where) {
  auto *style = dynamic_cast<BondBondlaw *>(force->bond);
  if (!style) fail_all(error, where + " needs bond_style bondlaw");
  return style;
}

// The bondlaw fixes that keep a global state in restart files (fix bondlaw/walls).
std::vector<Fix *> stateful_fixes(Modify *modify) {
  std::vector<Fix *> out;
  for (int i = 0; i < modify->nfix; ++i)
    if (modify->fix[i]->restart_global && std::strncmp(modify->fix[i]->style, "bondlaw/", 8) == 0)
      out.push_back(modify->fix[i]);
  return out;
}

// A fix's restart values as it writes them (rank 0's; the others write none).
std::vector<double> restart_values(Error *error, Fix *fix, const std::string &where) {
  char *data = nullptr;
  std::size_t size = 0;
  FILE *memory = open_memstream(&data, &size);
  if (!memory) fail_one(error, where + ": out of memory");
  fix->write_restart(memory);
  const bool ok = std::fclose(memory) == 0;
  std::vector<double> values;
  int bytes = 0;
  if (ok && size >= sizeof bytes) std::memcpy(&bytes, data, sizeof bytes);
  if (!ok || (size > 0 && (bytes < 0 || std::size_t(bytes) + sizeof bytes != size || bytes % 8 != 0))) {
    std::free(data);
    fail_one(error, where + ": fix " + fix->id + " (" + fix->style + ") writes restart values that are not doubles");
  }
  values.resize(std::size_t(bytes) / sizeof(double));
  if (bytes > 0) std::memcpy(values.data(), data + sizeof bytes, std::size_t(bytes));
  std::free(data);
  return values;
}

// Rank 0's string on every rank.
void broadcast(std::string &s, MPI_Comm world) {
  long long n = (long long)s.size();
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, world);
  s.resize(std::size_t(n));
  MPI_Bcast(s.data(), int(n), MPI_CHAR, 0, world);
}

}  // namespace

// ---- bondlaw/write_state ----

void WriteStateBondlaw::command(int narg, char **arg) {
  if (narg != 1) fail_all(error, "bondlaw/write_state: expected 'bondlaw/write_state FILE'");
  write(arg[0], "bondlaw/write_state");
}

void WriteStateBondlaw::write(const std::string &file, const std::string &where) {
  BondBondlaw *style = bond_style(error, force, where);
  if (!domain->box_exist) fail_all(error, where + ": no atoms yet (before read_data)");
  style->records();
  style->store_records();  // the bond-list copy's steps into the records
  // Each bond once, from its atom with the smaller ID where both hold it (newton_bond off).
  constexpr int per_bond = 3 + BondBondlaw::record_doubles;  // atom1 atom2 type, the record
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; ++i)
    for (int m = 0; m < atom->num_bond[i]; ++m) {
      const int type = atom->bond_type[i][m];
      const tagint self = atom->tag[i], partner = atom->bond_atom[i][m];
      if (type <= 0 || (!force->newton_bond && self > partner)) continue;
      mine.push_back(double(std::min(self, partner)));
      mine.push_back(double(std::max(self, partner)));
      mine.push_back(double(type));
      const double *record = style->record_of(i, m);
      mine.insert(mine.end(), record, record + BondBondlaw::record_doubles);
    }
  const int count = int(mine.size());
  std::vector<int> counts(std::size_t(comm->nprocs)), offsets(std::size_t(comm->nprocs));
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (comm->me == 0) {
    long long total = 0;
    for (int p = 0; p < comm->nprocs; ++p) {
      offsets[std::size_t(p)] = int(total);
      total += counts[std::size_t(p)];
    }
    if (total > std::numeric_limits<int>::max())
      fail_one(error, where + ": " + std::to_string(total / per_bond) + " bonds: more than one gather holds");
    all.resize(std::size_t(total));
  }
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, world);

  bondlaw_state::Header header;
  header.step = update->ntimestep;
  header.time_step = update->dt;
  const auto settings = style->settings_row();
  std::copy(settings.begin(), settings.end(), header.settings.begin());
  for (int t = 1; t <= atom->nbondtypes; ++t) {
    const auto row = style->coefficients_row(t);
    std::copy(row.begin(), row.end(), header.coefficients[t].begin());
  }
  for (Fix *fix : stateful_fixes(modify)) header.fixes.push_back({fix->id, fix->style, restart_values(error, fix, where), 0});
  if (comm->me != 0) return;

  const std::size_t n = all.size() / per_bond;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) {
    return std::tie(all[p * per_bond], all[p * per_bond + 1]) < std::tie(all[q * per_bond], all[q * per_bond + 1]);
  });
  header.bonds = n;
  FILE *fp = std::fopen(file.c_str(), "w");
  if (!fp) fail_one(error, where + ": cannot create " + file + ": " + std::strerror(errno));
  const auto put = [&](std::ostringstream &text) {
    const std::string s = text.str();
    if (std::fwrite(s.data(), 1, s.size(), fp) != s.size())
      fail_one(error, where + ": cannot write " + file + ": " + std::strerror(errno));
    text.str("");
  };
  std::ostringstream text;
  bondlaw_state::write_header(text, header);
  put(text);
  std::size_t formed = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double *row = &all[order[k] * per_bond];
    BondBondlaw::Record r;
    std::memcpy(static_cast<void *>(&r), row + 3, sizeof r);
    bondlaw_state::Bond b;
    b.atom1 = (long long)row[0];
    b.atom2 = (long long)row[1];
    b.type = int(row[2]);
    b.formed = r.formed != 0.0;
    if (b.formed) {
      b.gap = r.gap;
      b.state = r.state;
      b.constants = r.bond;
      ++formed;
    }
    bondlaw_state::write_bond(text, b);
    if (k % 1024 == 1023) put(text);
  }
  put(text);
  if (std::fflush(fp) != 0 || std::ferror(fp) || std::fclose(fp) != 0)
    fail_one(error, where + ": cannot write " + file + ": " + std::strerror(errno));
  std::string fixes;
  for (const auto &f : header.fixes) fixes += ", fix " + f.id;
  utils::logmesg(lmp, where + ": " + file + ": " + std::to_string(n) + " bonds (" + std::to_string(formed) +
                          " formed) at step " + std::to_string(update->ntimestep) + fixes + "\n");
}

// ---- bondlaw/read_state ----

void ReadStateBondlaw::command(int narg, char **arg) {
  const std::string where = "bondlaw/read_state";
  if (narg != 1) fail_all(error, where + ": expected 'bondlaw/read_state FILE'");
  const std::string file = arg[0];
  BondBondlaw *style = bond_style(error, force, where);
  if (!domain->box_exist) fail_all(error, where + ": no atoms yet (read_data first)");
  style->records();
  style->store_records();
  style->before_neighbor_build();  // switched-off bonds dropped, the bond-list copy reloaded at the next step

  // The header: rank 0 reads and checks it, the others parse rank 0's copy of it.
  std::ifstream in;
  std::unique_ptr<bondlaw_state::Reader> reader;
  bondlaw_state::Header header;
  std::string header_text;
  if (comm->me == 0) {
    in.open(file);
    if (!in) fail_one(error, where + ": cannot read " + file + ": " + std::strerror(errno));
    reader = std::make_unique<bondlaw_state::Reader>(in, file);
    try {
      header = reader->read_header();
    } catch (const std::exception &e) {  // a malformed file's named error (or any other): a LAMMPS error
      fail_one(error, where + ": " + e.what());
    }
    std::ostringstream text;
    bondlaw_state::write_header(text, header);
    header_text = text.str();
  }
  broadcast(header_text, world);
  if (comm->me != 0) {
    std::istringstream text(header_text);
    header = bondlaw_state::Reader(text, file).read_header();
  }
  std::vector<std::size_t> fix_lines(header.fixes.size());
  if (comm->me == 0)
    for (std::size_t k = 0; k < fix_lines.size(); ++k) fix_lines[k] = header.fixes[k].line;

  // The settings, the coefficients of every bond type, the fixes' values.
  style->set_settings(where + ": " + file + ", its bond_style line", header.settings);
  for (int t = 1; t <= atom->nbondtypes; ++t)
    if (!header.coefficients.count(t))
      fail_all(error, where + ": " + file + ": bond type " + std::to_string(t) + " has no bond_coeff line");
  for (const auto &[type, row] : header.coefficients) {
    if (type > atom->nbondtypes)
      fail_all(error, where + ": " + file + ": bond_coeff for type " + std::to_string(type) + ", but there are " +
                          std::to_string(atom->nbondtypes) + " bond types");
    style->set_coefficients(where + ": " + file + ", its bond_coeff line for type " + std::to_string(type), type, row);
  }
  for (std::size_t k = 0; k < header.fixes.size(); ++k) {
    const bondlaw_state::FixValues &f = header.fixes[k];
    const std::string line = where + ": " + file + " line " + std::to_string(fix_lines[k]) + ": fix " + f.id;
    const int index = modify->find_fix(f.id.c_str());
    if (index < 0) fail_all(error, line + " (" + f.style + ") is not defined: define it before " + where);
    Fix *fix = modify->fix[index];
    if (f.style != fix->style) fail_all(error, line + " is a " + f.style + " in the file, a " + fix->style + " here");
    long long now = (long long)restart_values(error, fix, where).size();
    MPI_Bcast(&now, 1, MPI_LONG_LONG, 0, world);
    if (now != (long long)f.values.size())
      fail_all(error, line + ": " + std::to_string(f.values.size()) + " values, the fix keeps " + std::to_string(now));
    std::vector<char> buffer(f.values.size() * sizeof(double) + 1);
    std::memcpy(buffer.data(), f.values.data(), f.values.size() * sizeof(double));
    fix->restart(buffer.data());
  }
  if (comm->me == 0 && header.step >= 0 && header.step != update->ntimestep)
    error->warning(FLERR, where + ": " + file + " was written at step " + std::to_string(header.step) +
                              ", this run is at step " + std::to_string(update->ntimestep) + " (reset_timestep?)");
  if (comm->me == 0 && std::isfinite(header.time_step) && header.time_step != update->dt)
    error->warning(FLERR, where + ": " + file + " was written with time step " + shortest(header.time_step) +
                              " s, this run has " + shortest(update->dt) + " s");

  // The owned atoms' bond slots by (atom1, atom2); each gets its record from the file.
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, int>>> slots;
  std::vector<std::vector<char>> assigned(std::size_t(atom->nlocal));
  for (int i = 0; i < atom->nlocal; ++i) {
    assigned[std::size_t(i)].assign(std::size_t(atom->num_bond[i]), 0);
    for (int m = 0; m < atom->num_bond[i]; ++m)
      if (atom->bond_type[i][m] > 0) slots[pair_key(atom->tag[i], atom->bond_atom[i][m])].emplace_back(i, m);
  }
  const auto owned = [&](long long id) {
    const int j = atom->map(tagint(id));
    return j >= 0 && j < atom->nlocal ? 1 : 0;
  };
  std::size_t read = 0, formed = 0;
  std::vector<bondlaw_state::Bond> chunk;
  if (header.bonds == 0 && comm->me == 0) {  // no bond lines: still nothing may follow the header
    try {
      bondlaw_state::Bond b;
      reader->next(b);
    } catch (const std::exception &e) {
      fail_one(error, where + ": " + e.what());
    }
  }
  while (read < header.bonds) {
    long long n = 0;
    if (comm->me == 0) {
      chunk.clear();
      try {
        bondlaw_state::Bond b;
        while (chunk.size() < chunk_bonds && read + chunk.size() < header.bonds && reader->next(b)) chunk.push_back(b);
        if (read + chunk.size() == header.bonds) reader->next(b);  // nothing may follow the last
      } catch (const std::exception &e) {
        fail_one(error, where + ": " + e.what());
      }
      n = (long long)chunk.size();
    }
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, world);
    chunk.resize(std::size_t(n));
    MPI_Bcast(static_cast<void *>(chunk.data()), int(n * (long long)sizeof(bondlaw_state::Bond)), MPI_BYTE, 0, world);
    // Per bond: slots found here, atom1 here, atom2 here, slots of the file's type.
    std::vector<int> local(std::size_t(4 * n), 0), total(std::size_t(4 * n), 0);
    for (std::size_t k = 0; k < chunk.size(); ++k) {
      const bondlaw_state::Bond &b = chunk[k];
      int *flags = &local[4 * k];
      flags[1] = owned(b.atom1);
      flags[2] = owned(b.atom2);
      const auto found = slots.find(pair_key(tagint(b.atom1), tagint(b.atom2)));
      if (found == slots.end()) continue;
      BondBondlaw::Record r{};
      if (b.formed) {
        r.state = b.state;
        r.bond = b.constants;
        r.gap = b.gap;
        r.formed = 1.0;
      }
      for (const auto &[i, m] : found->second) {
        ++flags[0];
        if (atom->bond_type[i][m] != b.type) continue;
        ++flags[3];
        std::memcpy(style->record_of(i, m), &r, sizeof r);
        assigned[std::size_t(i)][std::size_t(m)] = 1;
      }
    }
    MPI_Allreduce(local.data(), total.data(), int(local.size()), MPI_INT, MPI_SUM, world);
    for (std::size_t k = 0; k < chunk.size(); ++k) {
      const bondlaw_state::Bond &b = chunk[k];
      const int *flags = &total[4 * k];
      const std::string line = where + ": " + file + " line " + std::to_string(b.line) + ": bond " +
                               std::to_string(b.atom1) + "-" + std::to_string(b.atom2);
      for (const auto &[id, here] : {std::pair{b.atom1, flags[1]}, std::pair{b.atom2, flags[2]}})
        if (here == 0) fail_all(error, line + ": atom " + std::to_string(id) + " does not exist");
      if (flags[0] == 0) fail_all(error, line + ": the atoms have no such bond (the data file's Bonds)");
      if (flags[3] != flags[0])
        fail_all(error, line + ": type " + std::to_string(b.type) +
                            " in the file, another in the topology (the data file's Bonds)");
      if (b.formed) ++formed;
    }
    read += chunk.size();
  }
  // Every bond of the topology has its line.
  long long missing[2] = {0, std::numeric_limits<long long>::max()}, all_missing[2] = {0, 0};
  for (int i = 0; i < atom->nlocal; ++i)
    for (int m = 0; m < atom->num_bond[i]; ++m)
      if (atom->bond_type[i][m] > 0 && !assigned[std::size_t(i)][std::size_t(m)]) {
        ++missing[0];
        missing[1] = std::min<long long>(missing[1], (long long)pair_key(atom->tag[i], atom->bond_atom[i][m]));
      }
  MPI_Allreduce(&missing[0], &all_missing[0], 1, MPI_LONG_LONG, MPI_SUM, world);
  MPI_Allreduce(&missing[1], &all_missing[1], 1, MPI_LONG_LONG, MPI_MIN, world);
  if (all_missing[0] > 0) {
    const auto key = std::uint64_t(all_missing[1]);
    fail_all(error, where + ": " + file + " has no line for the bond " + std::to_string(key >> 32) + "-" +
                        std::to_string(key & 0xffffffffu) + " of the topology (the data file's Bonds; " +
                        std::to_string(all_missing[0]) + " bond records without a line in all)");
  }
  std::string fixes;
  for (const auto &f : header.fixes) fixes += ", fix " + f.id;
  if (comm->me == 0)
    utils::logmesg(lmp, where + ": " + file + ": " + std::to_string(read) + " bonds (" + std::to_string(formed) +
                            " formed) of step " + std::to_string(header.step) + fixes + "\n");
}

// ---- write_data ----

WriteDataBondlaw::Creator WriteDataBondlaw::original = nullptr;

void WriteDataBondlaw::command(int narg, char **arg) {
  auto *style = dynamic_cast<BondBondlaw *>(force->bond);
  Fix *storage = nullptr;
  if (style && domain->box_exist && narg >= 1) {
    storage = style->records();
    style->store_records();
    style->before_neighbor_build();  // switched-off bonds (type 0) are no bonds of a data file
    storage->wd_section = 0;         // the records go into the state file
  }
  // Per-type masses that were never set (hybrid sphere integrates per-atom
  // masses) are written as 1: read_data refuses a mass of 0.
  std::vector<int> unset;
  for (int t = 1; atom->mass && t <= atom->ntypes; ++t)
    if (!atom->mass_setflag[t] && atom->mass[t] == 0.0) {
      unset.push_back(t);
      atom->mass[t] = 1.0;
    }
  Command *lammps = original(lmp);
  lammps->command(narg, arg);
  delete lammps;
  for (const int t : unset) atom->mass[t] = 0.0;
  if (!storage) return;
  storage->wd_section = 1;
  for (int k = 1; k < narg; ++k)
    if (std::strcmp(arg[k], "nofix") == 0) return;  // fixes' data left out: the bonds' state too
  std::string file = arg[0];
  if (const auto star = file.find('*'); star != std::string::npos)
    file.replace(star, 1, std::to_string(update->ntimestep));  // as write_data names it
  WriteStateBondlaw(lmp).write(file + ".state", "write_data");
}
