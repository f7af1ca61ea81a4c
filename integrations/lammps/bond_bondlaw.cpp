// bond_style bondlaw (see bond_bondlaw.h and integrations/lammps/README.md).
// Only LAMMPS calls that link against Debian's liblammps are used: the
// plain-string error and log helpers, no formatted logging.
#include "lammps_fmt_compat.h"  // first: before any LAMMPS header

// Built for the default target: the library's batch kernel and the bond
// loop cloned for wider vector units too (why these four: step_block below).
#if defined(BONDLAW_LAMMPS_TARGET_CLONES)
#define BONDLAW_LAMMPS_CLONES "arch=x86-64-v4", "arch=x86-64-v3", "avx2", "default"
#define BONDLAW_KERNEL_TARGETS __attribute__((target_clones(BONDLAW_LAMMPS_CLONES)))
#endif

#include "bond_bondlaw.h"
#include "lammps_input.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "output.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;
using namespace bondlaw_lammps;

namespace {

// The restart file's mark of the bond style's section and of its record layout.
constexpr char restart_magic[8] = {'b', 'o', 'n', 'd', 'l', 'a', 'w', '3'};

const char *const events_header = "step atom1 atom2 mode type fn fs2 fr2 ft2 bond_normal_force released_energy";

}  // namespace

namespace {
Fix *make_prune_fix(LAMMPS *lmp, int narg, char **arg) { return new FixBondlawPrune(lmp, narg, arg); }
Fix *make_state_fix(LAMMPS *lmp, int narg, char **arg) { return new FixBondlawState(lmp, narg, arg); }
Compute *make_local_compute(LAMMPS *lmp, int narg, char **arg) { return new ComputeBondlawLocal(lmp, narg, arg); }
}  // namespace

// ---- fix bondlaw/prune ----

int FixBondlawPrune::setmask() {
  return FixConst::PRE_EXCHANGE | FixConst::MIN_PRE_EXCHANGE | FixConst::PRE_NEIGHBOR | FixConst::MIN_PRE_NEIGHBOR |
         FixConst::POST_RUN;
}

// The records must be current before any fix moves atoms in its pre_exchange.
void FixBondlawPrune::init() {
  for (int i = 0; i < modify->nfix && modify->fix[i] != this; ++i)
    if (modify->fix[i]->pre_exchange_migrate)
      fail_all(error, std::string("fix ") + modify->fix[i]->style + " (id " + modify->fix[i]->id +
                          ") moves atoms before fix " + id + " stores the bonds' state: declare 'fix " + id +
                          " all bondlaw/prune' before it");
}

void FixBondlawPrune::pre_exchange() {
  if (auto *style = dynamic_cast<BondBondlaw *>(force->bond)) style->store_records();
}

void FixBondlawPrune::pre_neighbor() {
  if (auto *style = dynamic_cast<BondBondlaw *>(force->bond)) style->before_neighbor_build();
}

void FixBondlawPrune::post_run() {
  if (auto *style = dynamic_cast<BondBondlaw *>(force->bond)) style->end_of_run();
}

// ---- fix bondlaw/state ----

FixBondlawState::FixBondlawState(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {
  if (narg != 4) fail_all(error, "fix bondlaw/state: expected 'fix ID group bondlaw/state COLUMNS'");
  columns_ = int(integer(error, "fix bondlaw/state", "COLUMNS", arg[3], 1, 1 << 20));
  restart_peratom = 1;
  create_attribute = 1;
  wd_section = 1;  // refused in write_data_section_size
  maxexchange = columns_;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

FixBondlawState::~FixBondlawState() {
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(records_);
}

// New rows are zero: records of slots without a formed bond.
void FixBondlawState::grow_arrays(int nmax) {
  memory->grow(records_, nmax, columns_, "bondlaw/state:records");
  for (int i = rows_; i < nmax; ++i) std::memset(records_[i], 0, sizeof(double) * std::size_t(columns_));
  rows_ = std::max(rows_, nmax);
}

void FixBondlawState::copy_arrays(int i, int j, int) {
  std::memcpy(records_[j], records_[i], sizeof(double) * std::size_t(columns_));
}

void FixBondlawState::set_arrays(int i) { std::memset(records_[i], 0, sizeof(double) * std::size_t(columns_)); }

int FixBondlawState::pack_exchange(int i, double *buf) {
  std::memcpy(buf, records_[i], sizeof(double) * std::size_t(columns_));
  return columns_;
}

int FixBondlawState::unpack_exchange(int nlocal, double *buf) {
  std::memcpy(records_[nlocal], buf, sizeof(double) * std::size_t(columns_));
  return columns_;
}

int FixBondlawState::pack_restart(int i, double *buf) {
  buf[0] = columns_ + 1;
  std::memcpy(buf + 1, records_[i], sizeof(double) * std::size_t(columns_));
  return columns_ + 1;
}

void FixBondlawState::unpack_restart(int nlocal, int nth) {
  double **extra = atom->extra;
  int m = 0;  // skip the values of the fixes before this one
  for (int i = 0; i < nth; ++i) m += static_cast<int>(extra[nlocal][m]);
  if (static_cast<int>(extra[nlocal][m]) != columns_ + 1)
    fail_one(error, "fix bondlaw/state: the restart file's records have " +
                        std::to_string(static_cast<int>(extra[nlocal][m]) - 1) + " values per atom, this run " +
                        std::to_string(columns_) + " (bonds per atom or the record layout changed)");
  std::memcpy(records_[nlocal], &extra[nlocal][m + 1], sizeof(double) * std::size_t(columns_));
}

int FixBondlawState::size_restart(int) { return columns_ + 1; }
int FixBondlawState::maxsize_restart() { return columns_ + 1; }

void FixBondlawState::write_data_section_size(int, int &, int &) {
  fail_all(error, "write_data cannot keep the bonds' state (fix bondlaw/state): LAMMPS 2021 cannot read a fix's "
                  "per-atom array back from a data file. lmp_bondlaw's write_data writes it into FILE.state "
                  "(bondlaw/write_state); else use write_restart, or 'write_data FILE nofix' for positions and "
                  "bonds only (read back, every bond forms again, stress-free where it then is)");
}

double FixBondlawState::memory_usage() { return double(rows_) * columns_ * sizeof(double); }

// ---- compute bondlaw/local ----

ComputeBondlawLocal::ComputeBondlawLocal(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg) {
  if (narg < 4) fail_all(error, "compute bondlaw/local: expected 'compute ID group bondlaw/local value ...'");
  static const std::pair<const char *, Value> names[] = {
      {"atom1", Value::atom1}, {"atom2", Value::atom2}, {"kind", Value::kind}, {"mode", Value::mode},
      {"fn", Value::fn},       {"fs2", Value::fs2},     {"fr2", Value::fr2},   {"ft2", Value::ft2},
      {"sum", Value::sum},     {"energy", Value::energy}};
  for (int i = 3; i < narg; ++i) {
    const auto it = std::find_if(std::begin(names), std::end(names),
                                 [&](const auto &n) { return std::strcmp(n.first, arg[i]) == 0; });
    if (it == std::end(names))
      fail_all(error, std::string("compute bondlaw/local: unknown value '") + arg[i] +
                          "'; values: atom1 atom2 kind mode fn fs2 fr2 ft2 sum energy");
    values_.push_back(it->second);
  }
  local_flag = 1;
  size_local_cols = values_.size() == 1 ? 0 : int(values_.size());
  scalar_flag = 1;
  extscalar = 1;
}

ComputeBondlawLocal::~ComputeBondlawLocal() = default;

void ComputeBondlawLocal::init() {
  if (!dynamic_cast<BondBondlaw *>(force->bond)) fail_all(error, "compute bondlaw/local needs bond_style bondlaw");
}

int ComputeBondlawLocal::count_or_fill(bool fill) {
  auto *style = dynamic_cast<BondBondlaw *>(force->bond);
  if (!style) fail_all(error, "compute bondlaw/local needs bond_style bondlaw");
  int rows = 0;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    for (int m = 0; m < atom->num_bond[i]; ++m) {
      if (atom->bond_type[i][m] <= 0) continue;
      const int j = atom->map(atom->bond_atom[i][m]);
      if (j < 0 || !(mask[j] & groupbit)) continue;
      if (!force->newton_bond && atom->tag[i] > atom->tag[j]) continue;  // the bond is on both atoms: once
      const BondBondlaw::BondReport r = style->report(i, m);
      if (!r.intact) continue;
      if (fill) {
        double *row = rows_[std::size_t(rows)];
        for (std::size_t c = 0; c < values_.size(); ++c) {
          double v = 0;
          switch (values_[c]) {
            case Value::atom1: v = double(r.atom1); break;
            case Value::atom2: v = double(r.atom2); break;
            case Value::kind: v = double(r.kind); break;
            case Value::mode: v = double(r.failure.mode); break;
            case Value::fn: v = r.failure.fn; break;
            case Value::fs2: v = r.failure.fs2; break;
            case Value::fr2: v = r.failure.fr2; break;
            case Value::ft2: v = r.failure.ft2; break;
            case Value::sum: v = r.failure.fs2 + r.failure.fr2 + r.failure.ft2; break;
            case Value::energy: v = r.energy; break;
          }
          row[c] = v;
        }
      }
      ++rows;
    }
  }
  return rows;
}

void ComputeBondlawLocal::compute_local() {
  invoked_local = update->ntimestep;
  if (auto *style = dynamic_cast<BondBondlaw *>(force->bond)) style->store_records();
  const int rows = count_or_fill(false);
  if (rows > capacity_) {
    capacity_ = rows + rows / 4 + 16;
    storage_.assign(std::size_t(capacity_) * values_.size(), 0.0);
    rows_.resize(std::size_t(capacity_));
    for (int r = 0; r < capacity_; ++r) rows_[std::size_t(r)] = &storage_[std::size_t(r) * values_.size()];
  }
  count_or_fill(true);
  size_local_rows = rows;
  vector_local = values_.size() == 1 ? storage_.data() : nullptr;
  array_local = values_.size() == 1 ? nullptr : rows_.data();
}

double ComputeBondlawLocal::compute_scalar() {
  invoked_scalar = update->ntimestep;
  if (auto *style = dynamic_cast<BondBondlaw *>(force->bond)) style->store_records();
  const double mine = count_or_fill(false);
  MPI_Allreduce(&mine, &scalar, 1, MPI_DOUBLE, MPI_SUM, world);
  return scalar;
}

double ComputeBondlawLocal::memory_usage() { return double(storage_.size() * sizeof(double)); }

// ---- bond_style bondlaw ----

BondBondlaw::BondBondlaw(LAMMPS *lmp) : Bond(lmp) {
  (*modify->fix_map)["bondlaw/prune"] = &make_prune_fix;
  (*modify->fix_map)["bondlaw/state"] = &make_state_fix;
  (*modify->compute_map)["bondlaw/local"] = &make_local_compute;
  writedata = 0;
  laws_.emplace_back();  // index 0: bond type 0 (broken) is never stepped
}

BondBondlaw::~BondBondlaw() {
  if (allocated) memory->destroy(setflag);
  if (events_) std::fclose(events_);
}

void BondBondlaw::allocate() {
  allocated = 1;
  const int n = atom->nbondtypes;
  memory->create(setflag, n + 1, "bond:setflag");
  for (int i = 0; i <= n; ++i) setflag[i] = 0;
  coefficients_.assign(std::size_t(n) + 1, TypeCoefficients{});
}

void BondBondlaw::settings(int narg, char **arg) {
  const std::string where = "bond_style bondlaw";
  if (narg % 2 != 0) fail_all(error, where + ": keywords come in pairs 'keyword value'");
  double flush = double(flush_every_);
  for (int i = 0; i < narg; i += 2) {
    const std::string key = arg[i];
    const char *value = arg[i + 1];
    if (key == "youngs") particle_.youngs_modulus = number(error, where, key, value);
    else if (key == "stiffness_ratio") particle_.stiffness_ratio = number(error, where, key, value);
    else if (key == "friction") particle_.friction = number(error, where, key, value);
    else if (key == "contact_size") particle_.contact_size_factor = number(error, where, key, value);
    else if (key == "crushing") particle_.crushing_factor = number(error, where, key, value);
    else if (key == "crushed_fn") crushed_fn_ = number(error, where, key, value);
    else if (key == "geometry") geometry_file_ = value;
    else if (key == "events") events_file_ = value;
    else if (key == "flush") flush = double(integer(error, where, key, value, LLONG_MIN, LLONG_MAX));
    else fail_all(error, where + ": unknown keyword '" + key + "'");
  }
  check_settings(where, flush);  // now, where the user typed them
}

// The deck's settings and a restart file's alike (its flush is a double there).
void BondBondlaw::check_settings(const std::string &where, double flush) {
  if (!(flush >= 1 && flush <= 1e9 && flush == std::floor(flush)))
    fail_all(error, where + ": flush = " + shortest(flush) +
                        " is out of range; valid range: [1, 1000000000], an integer");
  flush_every_ = long(flush);
  try {
    (void)bondlaw::ParticleParameters<double>(particle_);
    (void)bondlaw::PostFailureParameters<double>({.crushed_fn = crushed_fn_});
  } catch (const std::invalid_argument &e) {
    fail_all(error, where + ": " + e.what());
  }
}

// A bond type's coefficients from the deck or a restart file.
void BondBondlaw::check_coefficients(const std::string &where, const TypeCoefficients &c) const {
  if (c.post_failure) return;
  try {
    (void)c.material();
  } catch (const std::invalid_argument &e) {
    fail_all(error, where + ": " + e.what());
  }
  if (!(c.beta_b > 0 && c.beta_b <= 1))
    fail_all(error, where + ": beta_b = " + shortest(c.beta_b) + " is invalid; valid range: (0, 1]");
}

void BondBondlaw::coeff(int narg, char **arg) {
  const std::string where = "bond_coeff bondlaw";
  if (!allocated) allocate();
  if (narg < 1) fail_all(error, where + ": missing bond type");
  int lo = 1, hi = atom->nbondtypes;
  if (std::strcmp(arg[0], "*") != 0) lo = hi = int(integer(error, where, "bond type", arg[0], 1, atom->nbondtypes));
  TypeCoefficients c;
  if (narg == 2 && std::strcmp(arg[1], "post_failure") == 0) {
    c.post_failure = true;
  } else if (narg == 6) {
    c.youngs_modulus = number(error, where, "Eb", arg[1]);
    c.poisson_ratio = number(error, where, "nu_b", arg[2]);
    c.compressive_strength = number(error, where, "sigma_c", arg[3]);
    c.tensile_strength = number(error, where, "sigma_t", arg[4]);
    c.beta_b = number(error, where, "beta_b", arg[5]);
    check_coefficients(where, c);  // now, where the user typed them
  } else {
    fail_all(error, where + ": expected 'T Eb nu_b sigma_c sigma_t beta_b' or 'T post_failure'");
  }
  for (int t = lo; t <= hi; ++t) {
    coefficients_[std::size_t(t)] = c;
    setflag[t] = 1;
  }
}

void BondBondlaw::build_laws() {
  const bondlaw::ParticleParameters<double> particle(particle_);
  const bondlaw::PostFailureParameters<double> post({.crushed_fn = crushed_fn_});
  laws_.assign(1, Law(particle));
  step_law_ = Law(particle, bondlaw::BondMaterial<double>{}, bondlaw::FailureFit<double>{}, post);
  post_failure_type_ = 0;
  for (std::size_t t = 1; t < coefficients_.size(); ++t) {
    const TypeCoefficients &c = coefficients_[t];
    if (c.post_failure) {
      post_failure_type_ = int(t);  // the last one declared
      laws_.emplace_back(particle, bondlaw::BondMaterial<double>{}, bondlaw::FailureFit<double>{}, post);
      continue;
    }
    laws_.emplace_back(particle, c.material(), bondlaw::FailureFit<double>{}, post);
  }
}

// Lines 'atom1 atom2 Db Hb', nothing more ('#' starts a comment line); each pair once.
void BondBondlaw::read_geometry() {
  geometry_.clear();
  if (geometry_file_.empty()) return;
  std::ifstream in(geometry_file_);
  if (!in) fail_all(error, "bond_style bondlaw: cannot read geometry file " + geometry_file_);
  std::unordered_map<std::uint64_t, long> line_of;
  std::string line;
  long number_of_line = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = "bond_style bondlaw: " + geometry_file_ + " line " + std::to_string(number_of_line);
    std::istringstream fields(line);
    std::string token[4], extra;
    if (!(fields >> token[0] >> token[1] >> token[2] >> token[3]) || (fields >> extra))
      fail_all(error, where + ": expected exactly 'atom1 atom2 Db Hb', got '" + line + "'");
    const long long limit = std::numeric_limits<tagint>::max();
    const auto a = tagint(integer(error, where, "atom1", token[0].c_str(), 1, limit));
    const auto b = tagint(integer(error, where, "atom2", token[1].c_str(), 1, limit));
    const double Db = number(error, where, "Db", token[2].c_str()), Hb = number(error, where, "Hb", token[3].c_str());
    if (a == b) fail_all(error, where + ": a bond needs two different atoms");
    if (!(Db > 0) || !(Hb >= 0)) fail_all(error, where + ": expected Db > 0 and Hb >= 0 [m]");
    const std::uint64_t key = pair_key(a, b);
    if (const auto seen = line_of.find(key); seen != line_of.end())
      fail_all(error, where + ": the pair " + token[0] + "-" + token[1] + " is given again (first on line " +
                          std::to_string(seen->second) + ")");
    line_of[key] = number_of_line;
    geometry_[key] = {Db, Hb};
  }
  if (in.bad()) fail_all(error, "bond_style bondlaw: error reading geometry file " + geometry_file_);
}

// Rank 0. An existing events file is continued: the events up to the present
// step are kept, those of later steps (written by an earlier, longer run of
// which this one is a continuation) dropped; the log says which.
void BondBondlaw::open_events_file() {
  namespace fs = std::filesystem;
  const std::string name = "bond_style bondlaw: events file " + events_file_;
  const bigint now = update->ntimestep;
  std::error_code ec;
  if (fs::is_regular_file(events_file_, ec) && fs::file_size(events_file_, ec) > 0) {
    std::ifstream in(events_file_, std::ios::binary);
    if (!in) fail_one(error, name + " exists but cannot be read");
    std::string line;
    if (!std::getline(in, line) || line != events_header)
      fail_one(error, name + " exists and is not an events file of bond_style bondlaw (its first line is not '" +
                          events_header + "'): remove it or name another file");
    std::uintmax_t keep = std::uintmax_t(in.tellg());
    long kept = 0, dropped = 0, number_of_line = 1;
    bool later = false;
    while (std::getline(in, line)) {
      ++number_of_line;
      const bool complete = !in.eof();  // the last line of a run cut short may lack its newline
      long long step = -1;
      const auto [end, error_code] = std::from_chars(line.data(), line.data() + line.size(), step);
      if (error_code != std::errc{} || end == line.data() || (end != line.data() + line.size() && *end != ' '))
        fail_one(error, name + " line " + std::to_string(number_of_line) + " does not start with a step: '" + line +
                            "'");
      if (complete && step <= now && !later) {
        ++kept;
        keep = std::uintmax_t(in.tellg());
      } else if (step <= now && later) {
        fail_one(error, name + " is not in step order at line " + std::to_string(number_of_line));
      } else {
        later = true;
        ++dropped;
      }
    }
    in.close();
    fs::resize_file(events_file_, keep, ec);
    if (ec) fail_one(error, name + ": cannot truncate it to the events up to step " + std::to_string(now) + ": " +
                                ec.message());
    events_ = std::fopen(events_file_.c_str(), "a");
    if (!events_) fail_one(error, name + ": cannot append to it: " + std::strerror(errno));
    utils::logmesg(lmp, name + ": continued at step " + std::to_string(now) + ": " + std::to_string(kept) +
                            " earlier events kept, " + std::to_string(dropped) + " of later steps dropped\n");
    return;
  }
  events_ = std::fopen(events_file_.c_str(), "w");
  if (!events_) fail_one(error, name + ": cannot create it: " + std::strerror(errno));
  write_events({});
  utils::logmesg(lmp, name + ": new\n");
}

void BondBondlaw::init_style() {
  if (update->whichflag == 2)
    fail_all(error, "bond_style bondlaw cannot be used in minimize: each force evaluation would advance the "
                    "bonds' history (their loads depend on the path, not on positions alone)");
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    fail_all(error, "bond_style bondlaw needs spheres with radius, omega and torque (atom_style hybrid sphere bond)");
  if (!comm->ghost_velocity) fail_all(error, "bond_style bondlaw needs 'comm_modify vel yes'");
  // Checked when a run starts: other commands initialize too (create_bonds many needs lj 0 then).
  const bool run_starts = update->whichflag == 1;
  if (run_starts && (force->special_lj[1] != 1.0 || force->special_lj[2] != 1.0 || force->special_lj[3] != 1.0))
    fail_all(error, "bond_style bondlaw needs 'special_bonds lj/coul 1 1 1' (have lj " +
                        shortest(force->special_lj[1]) + " " + shortest(force->special_lj[2]) + " " +
                        shortest(force->special_lj[3]) + "): bonded spheres keep their pair granular contact");
  build_laws();
  read_geometry();

  records();
  if (modify->find_fix(prune_fix_id_) < 0) modify->add_fix(prune_fix_id_ + " all bondlaw/prune");
  if (run_starts && comm->me == 0 && !settings_logged_) {  // what is in effect (also after read_restart)
    settings_logged_ = true;
    utils::logmesg(lmp, "bond_style bondlaw: youngs " + shortest(particle_.youngs_modulus) + " stiffness_ratio " +
                            shortest(particle_.stiffness_ratio) + " friction " + shortest(particle_.friction) +
                            " contact_size " + shortest(particle_.contact_size_factor) + " crushing " +
                            shortest(particle_.crushing_factor) + " crushed_fn " + shortest(crushed_fn_) +
                            " flush " + std::to_string(flush_every_) + " geometry " +
                            (geometry_file_.empty() ? "(none)" : geometry_file_) + " events " +
                            (events_file_.empty() ? "(none)" : events_file_) + "\n");
  }
  if (run_starts && comm->me == 0 && !events_file_.empty() && !events_) open_events_file();
}

// The per-bond records: fix bondlaw/state, one slot of record_doubles per bond of the atom.
FixBondlawState *BondBondlaw::records() {
  const int columns = atom->bond_per_atom * record_doubles;
  int index = modify->find_fix(fix_id_);
  if (index < 0) {
    modify->add_fix(fix_id_ + " all bondlaw/state " + std::to_string(columns));
    index = modify->find_fix(fix_id_);
  }
  storage_ = dynamic_cast<FixBondlawState *>(modify->fix[index]);
  if (!storage_ || storage_->columns() != columns)
    fail_all(error, "bond_style bondlaw: fix " + fix_id_ + " is not the bonds' records (fix bondlaw/state with " +
                        std::to_string(columns) + " columns): bonds per atom changed since it was made?");
  return storage_;
}

void BondBondlaw::before_neighbor_build() {
  ++builds_seen_;
  for (int i = 0; i < atom->nlocal; ++i) {
    int kept = 0;
    const int count = atom->num_bond[i];
    for (int m = 0; m < count; ++m) {
      if (atom->bond_type[i][m] <= 0) continue;
      if (kept != m) {
        atom->bond_type[i][kept] = atom->bond_type[i][m];
        atom->bond_atom[i][kept] = atom->bond_atom[i][m];
        std::memcpy(record_of(i, kept), record_of(i, m), sizeof(Record));
      }
      ++kept;
    }
    pruned_ += count - kept;
    for (int m = kept; m < count; ++m) std::memset(record_of(i, m), 0, sizeof(Record));  // free slots: unformed
    atom->num_bond[i] = kept;
  }
}

int BondBondlaw::slot_of(int atom_index, tagint partner) const {
  const int count = atom->num_bond[atom_index];
  const tagint *partners = atom->bond_atom[atom_index];
  for (int m = 0; m < count; ++m)
    if (partners[m] == partner) return m;
  return -1;
}

double *BondBondlaw::record_of(int atom_index, int slot) {
  return storage_->row(atom_index) + std::size_t(slot) * record_doubles;
}

// Bond n is no longer an intact bond: new_type 0 (broken) or the post-failure
// type, in the bond list and in its atoms' bond arrays.
void BondBondlaw::switch_type(int n, int new_type) {
  int **bondlist = neighbor->bondlist;
  bondlist[n][2] = new_type;
  atom->bond_type[bondlist[n][0]][slot1_[std::size_t(n)]] = new_type;
  if (slot2_[std::size_t(n)] >= 0) atom->bond_type[bondlist[n][1]][slot2_[std::size_t(n)]] = new_type;
}

std::pair<int, int> BondBondlaw::ordered(int i, int j) const {
  return atom->tag[i] > atom->tag[j] ? std::pair{j, i} : std::pair{i, j};
}

std::pair<int, int> BondBondlaw::spheres_of(int n) const {
  return ordered(neighbor->bondlist[n][0], neighbor->bondlist[n][1]);
}

BondBondlaw::Kinematics BondBondlaw::kinematics_of(int a, int b, double dt) const {
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double *radius = atom->radius;
  return bondlaw::contact_kinematics(vec(x[a]), vec(v[a]), vec(omega[a]), radius[a], vec(x[b]), vec(v[b]),
                                     vec(omega[b]), radius[b], dt);
}

bool BondBondlaw::bond_list_current() const {
  return loaded_build_ == BuildKey{builds_seen_, neighbor->ncalls, neighbor->lastcall};
}

void BondBondlaw::load_bonds() {
  const int nbondlist = neighbor->nbondlist;
  int **bondlist = neighbor->bondlist;
  const tagint *tag = atom->tag;
  const double *radius = atom->radius;
  const auto count = std::size_t(nbondlist);
  // Reallocated only when the list outgrows it (or shrinks to less than
  // half): fresh storage every build costs page faults and zeroing (~0.5 us a bond).
  if (count > bonds_.size() || 2 * count < bonds_.size()) bonds_.resize(count + count / 8 + block);
  bond_count_ = count;
  slot1_.assign(count, -1);
  slot2_.assign(count, -1);
  tag1_.assign(count, 0);
  sphere1_.resize(count);
  sphere2_.resize(count);
  gap_.assign(count, 0.0);
  const bondlaw::ContactView<double, features> view = bonds_.view();
  for (int n = 0; n < nbondlist; ++n) {
    const auto e = std::size_t(n);
    const int type = bondlist[n][2], i1 = bondlist[n][0], i2 = bondlist[n][1];
    tag1_[e] = tag[i1];
    std::tie(sphere1_[e], sphere2_[e]) = spheres_of(n);
    if (type <= 0) {  // switched off: a zero state, never written back
      view.set_state(e, {});
      view.set_bond(e, {});
      continue;
    }
    const int slot = slot_of(i1, tag[i2]);
    if (slot < 0)
      fail_one(error, "bond_style bondlaw: bond " + std::to_string(tag[i1]) + "-" + std::to_string(tag[i2]) +
                          " not found in its atom's bond list");
    slot1_[e] = slot;
    // newton_bond off with both atoms here: one bond-list entry, two records to keep equal.
    slot2_[e] = !force->newton_bond && i2 < atom->nlocal ? slot_of(i2, tag[i1]) : -1;
    double *stored = record_of(i1, slot);
    Record r;
    std::memcpy(static_cast<void *>(&r), stored, sizeof r);
    if (r.formed == 0.0) {  // first sight: the bond's constants from geometry and material
      if (coefficients_[std::size_t(type)].post_failure)
        fail_one(error, "bond_style bondlaw: a post_failure bond type needs a broken bond");
      const int a = sphere1_[e], b = sphere2_[e];
      const Kinematics k = kinematics_of(a, b, 0.0);
      const auto found = geometry_.find(pair_key(tag[a], tag[b]));
      double Db = 0, Hb = 0;
      if (found != geometry_.end()) {
        Db = found->second.first;
        Hb = found->second.second;
      } else {
        Db = bondlaw::bond_diameter(coefficients_[std::size_t(type)].beta_b,
                                    2 * bondlaw::harmonic_mean_radius(radius[a], radius[b]));  // Eq. 15
        Hb = std::max(0.0, -k.overlap);
      }
      r = formed_record(type, radius[a], radius[b], Db, Hb, k.overlap, [&] {
        return "bond_style bondlaw: bond " + std::to_string(tag[a]) + "-" + std::to_string(tag[b]);
      });
      std::memcpy(stored, &r, sizeof r);
      if (slot2_[e] >= 0) std::memcpy(record_of(i2, slot2_[e]), &r, sizeof r);
    }
    view.set_state(e, r.state);
    view.set_bond(e, r.bond);
    gap_[e] = r.gap;
  }
  highest_atom_ = 0;
  for (std::size_t e = 0; e < bond_count_; ++e) highest_atom_ = std::max({highest_atom_, sphere1_[e], sphere2_[e]});
  loaded_build_ = {builds_seen_, neighbor->ncalls, neighbor->lastcall};
  records_behind_ = false;
}

// A bond's record at formation: its constants from the two radii, Db and Hb,
// its state stress-free at this overlap. `name()` says which bond a bad
// geometry stops the run for.
BondBondlaw::Record BondBondlaw::formed_record(int type, double radius1, double radius2, double Db, double Hb,
                                               double overlap, const std::function<std::string()> &name) {
  Record r{};
  const Law &law = laws_[std::size_t(type)];
  try {
    r.bond = law.make_bond(radius1, radius2, Db, Hb);
  } catch (const std::invalid_argument &ex) {
    fail_one(error, name() + ": " + ex.what());
  }
  r.state = law.form_bond({}, r.bond, overlap);
  r.gap = Hb;
  r.formed = 1.0;
  return r;
}

void BondBondlaw::form_record(int atom_index, int slot, int type, double radius1, double radius2, double Db,
                              double Hb, double overlap) {
  if (!storage_) fail_one(error, "bond_style bondlaw: its records do not exist before the style is initialized");
  const Record r = formed_record(type, radius1, radius2, Db, Hb, overlap, [&] {
    return "bondlaw/cement: bond of atom " + std::to_string(atom->tag[atom_index]);
  });
  std::memcpy(record_of(atom_index, slot), &r, sizeof r);
}

void BondBondlaw::store_records() {
  if (!records_behind_) return;
  int **bondlist = neighbor->bondlist;
  if (std::size_t(neighbor->nbondlist) != bond_count_ || !bond_list_current())
    fail_one(error, "bond_style bondlaw: the bond list changed before the bonds' state was stored");
  const bondlaw::ContactView<double, features> view = bonds_.view();
  static_assert(offsetof(Record, state) == 0);  // the state leads the record; the constants stay as they are
  for (std::size_t e = 0; e < bond_count_; ++e) {
    if (slot1_[e] < 0) continue;
    const int i1 = bondlist[e][0];
    if (i1 >= atom->nlocal || atom->tag[i1] != tag1_[e])
      fail_one(error, "bond_style bondlaw: atoms moved before the bonds' state was stored (a fix that migrates "
                      "atoms in pre_exchange, such as fix balance, must come after 'fix " + prune_fix_id_ +
                          " all bondlaw/prune': declare that fix first)");
    double *stored = record_of(i1, slot1_[e]);
    const Law::State state = view.state(e);
    std::memcpy(stored, &state, sizeof state);
    if (slot2_[e] >= 0) std::memcpy(record_of(bondlist[e][1], slot2_[e]), stored, sizeof(Record));
  }
  records_behind_ = false;
}

void BondBondlaw::end_of_run() {
  store_records();
  flush_events();
}

void BondBondlaw::apply_loads(int a, int b, const bondlaw::SphereLoads<double> &sphere) {
  double **f = atom->f, **torque = atom->torque;
  const int nlocal = atom->nlocal, newton_bond = force->newton_bond;
  if (newton_bond || a < nlocal) {
    add(f[a], sphere.force1);
    add(torque[a], sphere.torque1);
  }
  if (newton_bond || b < nlocal) {
    add(f[b], sphere.force2);
    add(torque[b], sphere.torque2);
  }
}

BondBondlaw::Loads BondBondlaw::loads_now(int type, const Law::State &state, const Law::Bond &bond,
                                          const Kinematics &k) const {
  Law::State s = state;
  Loads loads;
  const Law &law = laws_[std::size_t(type)];
  if (coefficients_[std::size_t(type)].post_failure) law.step_in_place(s, k, loads);
  else law.step_bond_in_place(s, bond, k, loads);
  return loads;
}

double BondBondlaw::energy_of(int type, const Law::State &state, const Law::Bond &bond, const Kinematics &k) const {
  if (type <= 0) return 0.0;
  const bool post_failure = coefficients_[std::size_t(type)].post_failure;
  const bondlaw::ContactEnergy<double> e =
      laws_[std::size_t(type)].elastic_energy(state, post_failure ? nullptr : &bond, k.overlap, k.radius1, k.radius2);
  // pair granular holds the unbonded springs beside a parallel bond; the rest is this style's.
  return state.bond == bondlaw::BondKind::parallel ? e.bond.total() : e.total();
}

void BondBondlaw::tally(int a, int b, const V &force1, double energy_of_bond) {
  const int nlocal = atom->nlocal;
  const double share = force->newton_bond ? 1.0 : 0.5 * ((a < nlocal) + (b < nlocal));
  if (eflag_global) energy += energy_of_bond * share;
  if (vflag_global) {  // (x_a - x_b) (x) force on a, as ev_tally does for a central bond
    double **x = atom->x;
    const V d = vec(x[a]) - vec(x[b]);
    virial[0] += share * d.x * force1.x;
    virial[1] += share * d.y * force1.y;
    virial[2] += share * d.z * force1.z;
    virial[3] += share * d.x * force1.y;
    virial[4] += share * d.x * force1.z;
    virial[5] += share * d.y * force1.z;
  }
}

void BondBondlaw::report_breakage(int n, const Law::Event &event, const Law::State &after) {
  // Serial bonds with Modification 1's offset go on as post-failure contacts
  // where a post_failure type exists; everything else is off.
  const bool offset = event.kind == bondlaw::BondKind::serial && after.reference_overlap != 0.0;
  switch_type(n, offset ? post_failure_type_ : 0);
  // One report per bond: with newton_bond off both owners compute it; the owner of sphere 1 reports.
  const int i1 = neighbor->bondlist[n][0], i2 = neighbor->bondlist[n][1];
  const int a = sphere1_[std::size_t(n)], b = sphere2_[std::size_t(n)];
  if (force->newton_bond || i2 < atom->nlocal || a == i1) {
    const auto &d = event.diagnostics;
    pending_.push_back({double(update->ntimestep), double(atom->tag[a]), double(atom->tag[b]), double(event.mode),
                        double(event.kind), event.fn, d.fs2, d.fr2, d.ft2, d.normal_force, event.released_energy});
  }
}

// Setup: the loads of the present state (dt = 0), no breakage; the history moves with the steps.
void BondBondlaw::compute_setup() {
  const bondlaw::ContactView<double, features> view = bonds_.view();
  for (int n = 0; n < neighbor->nbondlist; ++n) {
    const int type = neighbor->bondlist[n][2];
    if (type <= 0) continue;
    const int a = sphere1_[std::size_t(n)], b = sphere2_[std::size_t(n)];
    const Kinematics k = kinematics_of(a, b, 0.0);
    const Law::State state = view.state(std::size_t(n));
    const Law::Bond bond = view.bond(std::size_t(n));
    const bondlaw::SphereLoads<double> sphere = bondlaw::sphere_loads(loads_now(type, state, bond, k), k);
    apply_loads(a, b, sphere);
    if (evflag) tally(a, b, sphere.force1, eflag_global ? energy_of(type, state, bond, k) : 0.0);
  }
}

// At a run's setup, once for each time step: dt against the critical step
// of the stiffest single bond (bondlaw::critical_time_step; solid spheres,
// lever arms R - un/2). Collective.
void BondBondlaw::check_time_step() {
  if (update->dt == checked_time_step_) return;  // each time step once
  checked_time_step_ = update->dt;
  const bondlaw::ContactView<double, features> view = bonds_.view();
  const double *radius = atom->radius, *rmass = atom->rmass;
  double local[2] = {std::numeric_limits<double>::infinity(), 0};  // critical step, bond id pair of it
  for (int n = 0; n < neighbor->nbondlist; ++n) {
    const int type = neighbor->bondlist[n][2];
    if (type <= 0 || coefficients_[std::size_t(type)].post_failure || !rmass) continue;
    const int a = sphere1_[std::size_t(n)], b = sphere2_[std::size_t(n)];
    const Law::State state = view.state(std::size_t(n));
    const Law::Bond bond = view.bond(std::size_t(n));
    const Law &law = laws_[std::size_t(type)];
    const double overlap = kinematics_of(a, b, 0.0).overlap;
    const auto body = [&](int i) {
      return bondlaw::SphereBody<double>{radius[i], rmass[i], 0.4 * rmass[i] * radius[i] * radius[i]};
    };
    const double dt = law.critical_time_step(state, &bond, overlap, body(a), body(b)).min();
    if (dt < local[0]) local[0] = dt, local[1] = double(pair_key(atom->tag[a], atom->tag[b]));
  }
  struct {
    double value;
    int rank;
  } mine{local[0], comm->me}, lowest{};
  MPI_Allreduce(&mine, &lowest, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  double pair = local[1];
  MPI_Bcast(&pair, 1, MPI_DOUBLE, lowest.rank, world);
  if (comm->me != 0 || !std::isfinite(lowest.value)) return;
  const double ratio = update->dt / lowest.value;
  const auto key = std::uint64_t(pair);
  const std::string bond_name = std::to_string(key >> 32) + "-" + std::to_string(key & 0xffffffffu);
  const std::string text = "bond_style bondlaw: time step " + shortest(update->dt) + " s is " + shortest(ratio) +
                           " of the critical step " + shortest(lowest.value) + " s of the stiffest bond (" +
                           bond_name + ")";
  if (ratio > time_step_fraction)
    error->warning(FLERR, text + ", above " + shortest(time_step_fraction) +
                              ": a sphere feels all its bonds at once, the run may be unstable");
  else
    utils::logmesg(lmp, text + "\n");
}

// At a run's setup: a warning where the smallest intact bond's breaking
// opening (Rnt/Kn,b) is within 1000 ulps of what the atoms' coordinates
// resolve (bondlaw::breaking_opening_warning; doubles, the largest |x|).
// Collective; once per run.
void BondBondlaw::check_breaking_openings() {
  const bondlaw::ContactView<double, features> view = bonds_.view();
  double local[2] = {std::numeric_limits<double>::infinity(), 0};  // smallest opening, largest |coordinate|
  for (int n = 0; n < neighbor->nbondlist; ++n) {
    const int type = neighbor->bondlist[n][2];
    if (type <= 0 || coefficients_[std::size_t(type)].post_failure) continue;
    if (view.state(std::size_t(n)).bond == bondlaw::BondKind::none) continue;
    local[0] = std::min(local[0], bondlaw::tensile_breaking_opening(view.bond(std::size_t(n))));
  }
  for (int i = 0; i < atom->nlocal; ++i)
    for (int c = 0; c < 3; ++c) local[1] = std::max(local[1], std::abs(atom->x[i][c]));
  double opening = 0, coordinate = 0;
  MPI_Allreduce(&local[0], &opening, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&local[1], &coordinate, 1, MPI_DOUBLE, MPI_MAX, world);
  if (comm->me != 0 || !std::isfinite(opening)) return;
  const std::string warning = bondlaw::breaking_opening_warning(opening, coordinate);
  if (!warning.empty()) error->warning(FLERR, "bond_style bondlaw: " + warning);
}

// Built for the baseline target, GCC notes that 32-byte vectors passed by
// value have another ABI without AVX: these helpers have internal linkage
// and are inlined, no ABI is involved.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
namespace {
// An atom's 3-vector (x, v, omega, f, torque are rows of three doubles) in a
// 4-wide register: the bonds' gather and scatter move rows, four bonds at a
// time, and turn four rows into three columns (and back) by shuffles.
using Row4 = double __attribute__((vector_size(32)));

inline Row4 load4(const double *p) {
  Row4 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}

// Four rows as three columns of four: column c gets element c of each row.
inline void rows_to_columns(const Row4 (&rows)[4], double *c0, double *c1, double *c2) {
  const Row4 t0 = __builtin_shufflevector(rows[0], rows[1], 0, 4, 2, 6);
  const Row4 t1 = __builtin_shufflevector(rows[0], rows[1], 1, 5, 3, 7);
  const Row4 t2 = __builtin_shufflevector(rows[2], rows[3], 0, 4, 2, 6);
  const Row4 t3 = __builtin_shufflevector(rows[2], rows[3], 1, 5, 3, 7);
  const Row4 x = __builtin_shufflevector(t0, t2, 0, 1, 4, 5), y = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  const Row4 z = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  std::memcpy(c0, &x, sizeof x);
  std::memcpy(c1, &y, sizeof y);
  std::memcpy(c2, &z, sizeof z);
}

// Elements j..j+3 of three columns as four rows {c0, c1, c2, 0}.
inline void columns_to_rows(const double *c0, const double *c1, const double *c2, Row4 (&rows)[4]) {
  const Row4 x = load4(c0), y = load4(c1), z = load4(c2), zero{};
  const Row4 t0 = __builtin_shufflevector(x, y, 0, 4, 2, 6), t1 = __builtin_shufflevector(x, y, 1, 5, 3, 7);
  const Row4 t2 = __builtin_shufflevector(z, zero, 0, 4, 2, 6), t3 = __builtin_shufflevector(z, zero, 1, 5, 3, 7);
  rows[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  rows[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  rows[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  rows[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

// p[0..2] += r[0..2]: two elements and one, so that a later read of this
// row (or of the next atom's) is served from the stores in flight; a 4-wide
// write across into the next row would stall that read.
inline void add_row(double *p, Row4 r) {
  using Row2 = double __attribute__((vector_size(16)));
  Row2 xy;
  std::memcpy(&xy, p, sizeof xy);
  xy += Row2{r[0], r[1]};
  std::memcpy(p, &xy, sizeof xy);
  p[2] += r[2];
}
}  // namespace

// The loads of one batch added to the atoms a row at a time: sphere 2 gets
// +F and its torque, sphere 1 -F and its torque (sphere_loads), each load on
// a ghost atom only with newton_bond (the bond is on both ranks otherwise).
// A bond broken before this step (type 0 since) carries exact zeros: added
// all the same, so that the bond list's types need not be read.
#if defined(BONDLAW_LAMMPS_TARGET_CLONES)
__attribute__((target_clones(BONDLAW_LAMMPS_CLONES)))
#endif
void BondBondlaw::add_loads(int count, const int *sphere1, const int *sphere2,
                            const double *const (&force2)[3], const double *const (&torque1)[3],
                            const double *const (&torque2)[3]) {
  double *f = atom->f[0], *torque = atom->torque[0];
  const int nlocal = atom->nlocal;
  const bool newton_bond = force->newton_bond;
  // Consecutive bonds of one sphere 1 (the bond list groups an atom's bonds)
  // add up in registers first: one store per run, not a chain of
  // store-to-load forwarding through f and torque.
  int run_atom = -1;
  Row4 run_force{}, run_torque{};
  const auto flush = [&] {
    if (run_atom < 0 || !(newton_bond || run_atom < nlocal)) return;
    add_row(f + 3 * run_atom, run_force);
    add_row(torque + 3 * run_atom, run_torque);
  };
  const auto add_bond = [&](int j, Row4 force_2, Row4 torque_1, Row4 torque_2) {
    const int a = sphere1[j], b = sphere2[j];
    if (a != run_atom) {
      flush();
      run_atom = a;
      run_force = run_torque = Row4{};
    }
    run_force -= force_2;
    run_torque += torque_1;
    if (newton_bond || b < nlocal) {
      add_row(f + 3 * b, force_2);
      add_row(torque + 3 * b, torque_2);
    }
  };
  int j = 0;
  for (; j + 4 <= count; j += 4) {
    Row4 force_2[4], torque_1[4], torque_2[4];
    columns_to_rows(force2[0] + j, force2[1] + j, force2[2] + j, force_2);
    columns_to_rows(torque1[0] + j, torque1[1] + j, torque1[2] + j, torque_1);
    columns_to_rows(torque2[0] + j, torque2[1] + j, torque2[2] + j, torque_2);
    for (int m = 0; m < 4; ++m) add_bond(j + m, force_2[m], torque_1[m], torque_2[m]);
  }
  for (; j < count; ++j)
    add_bond(j, Row4{force2[0][j], force2[1][j], force2[2][j], 0.0},
             Row4{torque1[0][j], torque1[1][j], torque1[2][j], 0.0},
             Row4{torque2[0][j], torque2[1][j], torque2[2][j], 0.0});
  flush();
}

// Built for the compiler's default target (-DBONDLAW_LAMMPS_ARCH=, what a
// user's LAMMPS build gives), the batch loop is also compiled, with
// everything it calls inlined, for x86-64-v4 (AVX-512: eight lanes and
// masked selects), x86-64-v3 (AVX2 with FMA) and AVX2 alone (virtual
// machines often hide a v3 feature such as LZCNT, and the v3 clone is then
// never picked); the loader picks the first the machine runs: the
// vectorized batch without -march.
#if defined(BONDLAW_LAMMPS_TARGET_CLONES)
__attribute__((target_clones(BONDLAW_LAMMPS_CLONES), flatten))
#endif
void BondBondlaw::step_block(int start, int count, double dt) {
  int **bondlist = neighbor->bondlist;
  // LAMMPS's per-atom arrays are contiguous rows: index them from their first element.
  const double *x = atom->x[0], *v = atom->v[0], *omega = atom->omega[0], *radius = atom->radius;
  const int *sphere1 = &sphere1_[std::size_t(start)], *sphere2 = &sphere2_[std::size_t(start)];
  // The types, before breakage switches them, only where something reads them.
  int types[block];
  const bool with_types = post_failure_type_ > 0 || evflag;
  if (with_types)
    for (int j = 0; j < count; ++j) types[j] = bondlist[start + j][2];
  // The batch's columns, in the library's table order: kinematics after the
  // torques, then the loads.
  int row = torque_columns;
  const auto next_row = [&] { return batch_[row++]; };
  bondlaw::KinematicsColumns<double> kinematics_out;
  bondlaw::assign_columns(kinematics_out, next_row);
  bondlaw::LoadsView<double> loads;
  bondlaw::assign_columns(loads, next_row);
  loads.size = std::size_t(count);
  bondlaw::KinematicsView<double> kinematics;
  row = torque_columns;
  bondlaw::assign_columns(kinematics, next_row);
  kinematics.size = std::size_t(count);
  kinematics.dt = dt;
  // The two atoms' rows gathered into columns, four bonds at a time (one
  // 4-wide read per row, its fourth element the next atom's: cheaper than
  // gathering element by element), then the kinematics vectorized over the
  // contiguous columns. By elements, every batch, while some bond of the
  // list reaches the arrays' last row (only where the arrays are full up to
  // it; atom->nmax never shrinks, and the bond list is rebuilt where it grows).
  double(*g)[column_stride] = gather_;
  const int in_fours = highest_atom_ < atom->nmax - 1 ? count & ~3 : 0;
  for (int j = 0; j < in_fours; j += 4) {
    // The rows' offsets in locals: the column stores (memcpy) may alias any
    // memory, and would otherwise make the compiler reload every index.
    std::ptrdiff_t a[4], b[4];
    for (int m = 0; m < 4; ++m) a[m] = sphere1[j + m], b[m] = sphere2[j + m];
    Row4 row1[4], row2[4];
    const auto gather = [&](const double *rows, const std::ptrdiff_t(&atoms)[4], Row4(&out)[4]) {
      for (int m = 0; m < 4; ++m) out[m] = load4(rows + 3 * atoms[m]);
    };
    for (int m = 0; m < 4; ++m) {
      g[12][j + m] = radius[a[m]];
      g[13][j + m] = radius[b[m]];
    }
    gather(x, a, row1);
    gather(x, b, row2);
    for (int m = 0; m < 4; ++m) row2[m] -= row1[m];  // the branch vector x_b - x_a
    rows_to_columns(row2, &g[0][j], &g[1][j], &g[2][j]);
    gather(v, a, row1);
    gather(v, b, row2);
    for (int m = 0; m < 4; ++m) row2[m] -= row1[m];  // the velocity difference v_b - v_a
    rows_to_columns(row2, &g[3][j], &g[4][j], &g[5][j]);
    gather(omega, a, row1);
    rows_to_columns(row1, &g[6][j], &g[7][j], &g[8][j]);
    gather(omega, b, row2);
    rows_to_columns(row2, &g[9][j], &g[10][j], &g[11][j]);
  }
  for (int j = in_fours; j < count; ++j) {
    const int a = sphere1[j], b = sphere2[j];
    for (int c = 0; c < 3; ++c) {
      g[c][j] = x[3 * b + c] - x[3 * a + c];
      g[3 + c][j] = v[3 * b + c] - v[3 * a + c];
      g[6 + c][j] = omega[3 * a + c];
      g[9 + c][j] = omega[3 * b + c];
    }
    g[12][j] = radius[a];
    g[13][j] = radius[b];
  }
  BONDLAW_VECTORIZE
  for (int j = 0; j < count; ++j) {
    // contact_kinematics from the same differences: the same numbers.
    const V branch{g[0][j], g[1][j], g[2][j]}, velocity_difference{g[3][j], g[4][j], g[5][j]};
    const Kinematics k = bondlaw::relative_contact_kinematics(branch, velocity_difference, V{g[6][j], g[7][j], g[8][j]},
                                                              g[12][j], V{g[9][j], g[10][j], g[11][j]}, g[13][j], dt);
    kinematics_out.set(std::size_t(j), k);
  }
  const bondlaw::ContactView<double, features> contacts = bonds_.view().slice(std::size_t(start), std::size_t(count));
  // Broken and switched-off bonds carry no bond loads here and are never flagged.
  bondlaw::step_batch_bonds(step_law_, contacts, kinematics, loads, batch_flags_,
                            [&](std::size_t j, const Law::Event &event) {
                              report_breakage(start + int(j), event, contacts.state(j));
                            });
  if (post_failure_type_ > 0)
    for (int j = 0; j < count; ++j) {
      if (types[j] <= 0 || !coefficients_[std::size_t(types[j])].post_failure) continue;
      const int n = start + j;
      const auto e = std::size_t(j);
      Law::State state = contacts.state(e);
      const Kinematics k = kinematics.get(e);
      Loads contact_loads;
      const Law::Event event = laws_[std::size_t(types[j])].step_in_place(state, k, contact_loads);
      contacts.set_state(e, state);
      loads.set(e, contact_loads);
      if (event.occurred()) report_breakage(n, event, state);
      else if (k.overlap < state.reference_overlap - gap_[std::size_t(n)])
        switch_type(n, 0);  // the post-failure contact has opened by more than its gap: over
    }
  // Each sphere's torque (sphere_loads), vectorized; the forces are +-F.
  double(*torque1)[column_stride] = batch_, (*torque2)[column_stride] = batch_ + 3;
  BONDLAW_VECTORIZE
  for (int j = 0; j < count; ++j) {
    const auto e = std::size_t(j);
    const bondlaw::SphereLoads<double> sphere = bondlaw::sphere_loads(loads.get(e), kinematics.get(e));
    for (int c = 0; c < 3; ++c) {
      torque1[c][j] = c == 0 ? sphere.torque1.x : c == 1 ? sphere.torque1.y : sphere.torque1.z;
      torque2[c][j] = c == 0 ? sphere.torque2.x : c == 1 ? sphere.torque2.y : sphere.torque2.z;
    }
  }
  const double *force2[3] = {loads.force[0], loads.force[1], loads.force[2]};
  const double *rows1[3] = {torque1[0], torque1[1], torque1[2]}, *rows2[3] = {torque2[0], torque2[1], torque2[2]};
  add_loads(count, sphere1, sphere2, force2, rows1, rows2);
  if (evflag)
    for (int j = 0; j < count; ++j) {
      if (types[j] <= 0) continue;
      const auto e = std::size_t(j);
      tally(sphere1[j], sphere2[j], -loads.get(e).force,
            eflag_global ? energy_of(types[j], contacts.state(e), contacts.bond(e), kinematics.get(e)) : 0.0);
    }
}

void BondBondlaw::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  if (!bond_list_current()) {
    if (records_behind_)
      fail_one(error, "bond_style bondlaw: the bond list was rebuilt before the bonds' state was stored "
                      "(fix " + prune_fix_id_ + " missing?)");
    load_bonds();
  }
  if (update->setupflag) {
    compute_setup();
    check_time_step();
    check_breaking_openings();
    return;
  }
  const int nbondlist = neighbor->nbondlist;
  for (int start = 0; start < nbondlist; start += block)
    step_block(start, std::min(block, nbondlist - start), update->dt);
  records_behind_ = nbondlist > 0;
  const bigint step = update->ntimestep;
  // A restart file written this step must agree with the events file: both as of this step.
  const bool restart_step = step == output->next_restart;
  if (restart_step || step == output->next_dump_any) store_records();  // output reads the records
  if (restart_step || step % flush_every_ == 0 || step == update->laststep) flush_events();
}

// Gathers every rank's events to rank 0, which writes them sorted by (step, atom1, atom2). Collective.
void BondBondlaw::flush_events() {
  const int mine = int(pending_.size()) * event_doubles;
  std::vector<int> counts(std::size_t(comm->nprocs)), offsets(std::size_t(comm->nprocs));
  MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<Event> all;
  if (comm->me == 0) {
    int total = 0;
    for (int p = 0; p < comm->nprocs; ++p) offsets[std::size_t(p)] = total, total += counts[std::size_t(p)];
    all.resize(std::size_t(total / event_doubles));
  }
  MPI_Gatherv(pending_.data(), mine, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, world);
  pending_.clear();
  long pruned = 0;  // keep LAMMPS's bond count in step with the dropped bonds (stored twice with newton_bond off)
  MPI_Allreduce(&pruned_, &pruned, 1, MPI_LONG, MPI_SUM, world);
  atom->nbonds -= force->newton_bond ? pruned : pruned / 2;
  pruned_ = 0;
  if (comm->me != 0 || !events_ || all.empty()) return;
  std::sort(all.begin(), all.end(), [](const Event &p, const Event &q) {
    return std::tie(p.step, p.tag1, p.tag2) < std::tie(q.step, q.tag1, q.tag2);
  });
  write_events(all);
}

// Rank 0: the events (the header when there are none yet), flushed; a failed write stops the run.
void BondBondlaw::write_events(const std::vector<Event> &events) {
  bool ok = true;
  if (events.empty()) ok = std::fprintf(events_, "%s\n", events_header) > 0;
  for (const Event &e : events)
    ok = ok && std::fprintf(events_, "%.0f %.0f %.0f %s %s %.17g %.17g %.17g %.17g %.17g %.17g\n", e.step, e.tag1,
                            e.tag2, bondlaw::to_string(bondlaw::FailureMode(int(e.mode))),
                            bondlaw::to_string(bondlaw::BondKind(int(e.kind))), e.fn, e.fs2, e.fr2, e.ft2,
                            e.normal_force, e.released_energy) > 0;
  ok = ok && std::fflush(events_) == 0 && !std::ferror(events_);
  if (!ok)
    fail_one(error, "bond_style bondlaw: cannot write events file " + events_file_ + ": " + std::strerror(errno));
}

double BondBondlaw::equilibrium_distance(int) { return 0.0; }  // spheres of any radius: no single rest length

void BondBondlaw::write_restart(FILE *fp) {
  write_restart_settings(fp);
  bool ok = true;
  for (int t = 1; t < int(coefficients_.size()); ++t) {
    const std::array<double, coefficients_count> row = coefficients_row(t);
    ok = ok && std::fwrite(row.data(), sizeof(double), row.size(), fp) == row.size();
  }
  if (!ok) fail_one(error, std::string("bond_style bondlaw: cannot write the restart file: ") + std::strerror(errno));
}

void BondBondlaw::read_restart(FILE *fp) {
  read_restart_settings(fp);
  allocate();
  std::vector<double> rows(std::size_t(atom->nbondtypes) * 6);
  if (comm->me == 0 && std::fread(rows.data(), sizeof(double), rows.size(), fp) != rows.size())
    fail_one(error, "bond_style bondlaw: truncated restart file");
  MPI_Bcast(rows.data(), int(rows.size()), MPI_DOUBLE, 0, world);
  for (int t = 1; t <= atom->nbondtypes; ++t) {
    std::array<double, coefficients_count> row;
    std::copy_n(&rows[std::size_t(t - 1) * 6], row.size(), row.begin());
    set_coefficients("bond_coeff bondlaw: restart file, bond type " + std::to_string(t), t, row);
  }
}

std::array<double, BondBondlaw::coefficients_count> BondBondlaw::coefficients_row(int type) const {
  const TypeCoefficients &c = coefficients_[std::size_t(type)];
  return {c.youngs_modulus, c.poisson_ratio, c.compressive_strength, c.tensile_strength, c.beta_b,
          c.post_failure ? 1.0 : 0.0};
}

void BondBondlaw::set_coefficients(const std::string &where, int type,
                                   const std::array<double, coefficients_count> &row) {
  if (!allocated) allocate();
  if (type < 1 || type > atom->nbondtypes)
    fail_all(error, where + ": bond type " + std::to_string(type) + " is out of range; valid range: [1, " +
                        std::to_string(atom->nbondtypes) + "]");
  if (row[5] != 0.0 && row[5] != 1.0)
    fail_all(error, where + ": post_failure = " + shortest(row[5]) + " is invalid; valid: 0 or 1");
  coefficients_[std::size_t(type)] = {row[0], row[1], row[2], row[3], row[4], row[5] != 0.0};
  check_coefficients(where, coefficients_[std::size_t(type)]);
  setflag[type] = 1;
}

std::array<double, BondBondlaw::settings_count> BondBondlaw::settings_row() const {
  return {particle_.youngs_modulus,      particle_.stiffness_ratio, particle_.friction,
          particle_.contact_size_factor, particle_.crushing_factor, crushed_fn_,
          double(flush_every_)};
}

void BondBondlaw::set_settings(const std::string &where, const std::array<double, settings_count> &row) {
  particle_ = {row[0], row[1], row[2], row[3], row[4]};
  crushed_fn_ = row[5];
  check_settings(where, row[6]);
  settings_logged_ = false;  // the next run logs what is in effect
}

// The bond records' layout, named field by field (checkpoint.hpp's tag of
// the library's state and constants, then the style's two columns).
static std::string record_layout_tag() {
  return bondlaw::layout_tag<double, BondBondlaw::features>() + "; record gap:s formed:s";
}

// Rank 0 writes; the layout: the mark, the records' layout tag, the
// settings, then the geometry and events file names (each string: length,
// characters).
void BondBondlaw::write_restart_settings(FILE *fp) {
  const std::array<double, settings_count> row = settings_row();
  const std::string layout = record_layout_tag();
  const int layout_length = int(layout.size());
  bool ok = std::fwrite(restart_magic, 1, sizeof restart_magic, fp) == sizeof restart_magic &&
            std::fwrite(&layout_length, sizeof layout_length, 1, fp) == 1 &&
            std::fwrite(layout.data(), 1, layout.size(), fp) == layout.size() &&
            std::fwrite(row.data(), sizeof(double), row.size(), fp) == row.size();
  for (const std::string *name : {&geometry_file_, &events_file_}) {
    const int length = int(name->size());
    ok = ok && std::fwrite(&length, sizeof length, 1, fp) == 1 &&
         std::fwrite(name->data(), 1, name->size(), fp) == name->size();
  }
  if (!ok) fail_one(error, std::string("bond_style bondlaw: cannot write the restart file: ") + std::strerror(errno));
}

void BondBondlaw::read_restart_settings(FILE *fp) {
  char magic[sizeof restart_magic] = {};
  std::array<double, settings_count> row{};
  if (comm->me == 0) {
    if (std::fread(magic, 1, sizeof magic, fp) != sizeof magic || std::memcmp(magic, restart_magic, sizeof magic) != 0)
      fail_one(error, "bond_style bondlaw: the restart file was written by another version of the bond style");
    int layout_length = 0;
    if (std::fread(&layout_length, sizeof layout_length, 1, fp) != 1 || layout_length < 0 || layout_length > 1 << 16)
      fail_one(error, "bond_style bondlaw: truncated restart file");
    std::string layout(std::size_t(layout_length), '\0');
    if (std::fread(layout.data(), 1, layout.size(), fp) != layout.size() ||
        std::fread(row.data(), sizeof(double), row.size(), fp) != row.size())
      fail_one(error, "bond_style bondlaw: truncated restart file");
    if (layout != record_layout_tag())
      fail_one(error, "bond_style bondlaw: the restart file's bond records have another layout (number type, feature "
                      "set or version)\n  file:  " + layout + "\n  build: " + record_layout_tag());
  }
  MPI_Bcast(row.data(), int(row.size()), MPI_DOUBLE, 0, world);
  set_settings("bond_style bondlaw: restart file", row);  // as the deck's: an edited file stops here
  for (std::string *name : {&geometry_file_, &events_file_}) {
    int length = 0;
    if (comm->me == 0 && (std::fread(&length, sizeof length, 1, fp) != 1 || length < 0 || length > 1 << 20))
      fail_one(error, "bond_style bondlaw: truncated restart file");
    MPI_Bcast(&length, 1, MPI_INT, 0, world);
    name->assign(std::size_t(length), '\0');
    if (comm->me == 0 && std::fread(name->data(), 1, name->size(), fp) != name->size())
      fail_one(error, "bond_style bondlaw: truncated restart file");
    MPI_Bcast(name->data(), length, MPI_CHAR, 0, world);
  }
}

double BondBondlaw::single(int type, double rsq, int i, int j, double &fforce) {
  fforce = 0.0;
  if (type <= 0 || !storage_) return 0.0;
  store_records();  // the records as of this step
  int owner = i, slot = slot_of(i, atom->tag[j]);
  if (slot < 0 && j < atom->nlocal) owner = j, slot = slot_of(j, atom->tag[i]);
  if (slot < 0) return 0.0;
  Record r;
  std::memcpy(static_cast<void *>(&r), record_of(owner, slot), sizeof r);
  if (r.formed == 0.0) return 0.0;  // not computed yet: no history, no load
  const auto [a, b] = ordered(i, j);
  const Kinematics k = kinematics_of(a, b, 0.0);
  const Loads loads = loads_now(type, r.state, r.bond, k);
  const V on_i = i == a ? -loads.force : loads.force;
  double **x = atom->x;
  if (rsq > 0) fforce = bondlaw::dot(on_i, vec(x[i]) - vec(x[j])) / rsq;
  return energy_of(type, r.state, r.bond, k);
}

BondBondlaw::BondReport BondBondlaw::report(int atom_index, int slot) {
  BondReport out;
  const int type = atom->bond_type[atom_index][slot];
  const int partner = atom->map(atom->bond_atom[atom_index][slot]);
  if (type <= 0 || coefficients_[std::size_t(type)].post_failure || partner < 0) return out;
  Record r;
  std::memcpy(static_cast<void *>(&r), record_of(atom_index, slot), sizeof r);
  if (r.formed == 0.0 || r.state.bond == bondlaw::BondKind::none) return out;
  const auto [a, b] = ordered(atom_index, partner);
  const Kinematics k = kinematics_of(a, b, 0.0);
  out.atom1 = atom->tag[a];
  out.atom2 = atom->tag[b];
  out.kind = r.state.bond;
  out.failure = laws_[std::size_t(type)].bond_failure(r.state, r.bond, k.overlap);
  out.energy = energy_of(type, r.state, r.bond, k);
  out.intact = true;
  return out;
}
