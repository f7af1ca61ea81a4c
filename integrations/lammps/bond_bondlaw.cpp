// bond_style bondlaw (see bond_bondlaw.h and integrations/lammps/README.md).
// Only LAMMPS calls that link against Debian's liblammps are used: the
// plain-string error helpers, no formatted logging.
#include "lammps_fmt_compat.h"  // first: before any LAMMPS header

#include "bond_bondlaw.h"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <fstream>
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
#include "update.h"

using namespace LAMMPS_NS;

namespace {

using V = bondlaw::Vec3<double>;

V vec(const double *a) { return {a[0], a[1], a[2]}; }
void add(double *a, const V &b) {
  a[0] += b.x;
  a[1] += b.y;
  a[2] += b.z;
}

std::uint64_t pair_key(tagint a, tagint b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) ^ std::uint64_t(b);
}

// The plain-string error calls (the formatted overloads do not link here).
[[noreturn]] void fail_all(Error *error, const std::string &message) { error->all(FLERR, message); }
[[noreturn]] void fail_one(Error *error, const std::string &message) { error->one(FLERR, message); }

double number(Error *error, const std::string &what, const char *text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == std::strlen(text)) return v;
  } catch (const std::exception &) {
  }
  fail_all(error, "bond_style bondlaw: " + what + " expects a number, got '" + std::string(text) + "'");
}

}  // namespace

namespace {
Fix *make_prune_fix(LAMMPS *lmp, int narg, char **arg) { return new FixBondlawPrune(lmp, narg, arg); }
}  // namespace

int FixBondlawPrune::setmask() { return FixConst::PRE_NEIGHBOR | FixConst::MIN_PRE_NEIGHBOR; }

void FixBondlawPrune::pre_neighbor() {
  if (auto *style = dynamic_cast<BondBondlaw *>(force->bond)) style->prune_broken_bonds();
}

BondBondlaw::BondBondlaw(LAMMPS *lmp) : Bond(lmp) {
  (*modify->fix_map)["bondlaw/prune"] = &make_prune_fix;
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
  if (narg % 2 != 0) fail_all(error, "bond_style bondlaw: keywords come in pairs 'keyword value'");
  for (int i = 0; i < narg; i += 2) {
    const std::string key = arg[i];
    const char *value = arg[i + 1];
    if (key == "youngs") particle_.youngs_modulus = number(error, key, value);
    else if (key == "stiffness_ratio") particle_.stiffness_ratio = number(error, key, value);
    else if (key == "friction") particle_.friction = number(error, key, value);
    else if (key == "contact_size") particle_.contact_size_factor = number(error, key, value);
    else if (key == "crushing") particle_.crushing_factor = number(error, key, value);
    else if (key == "crushed_fn") crushed_fn_ = number(error, key, value);
    else if (key == "geometry") geometry_file_ = value;
    else if (key == "events") events_file_ = value;
    else if (key == "flush") flush_every_ = std::max(1L, long(number(error, key, value)));
    else fail_all(error, "bond_style bondlaw: unknown keyword '" + key + "'");
  }
  try {
    (void)bondlaw::ParticleParameters<double>(particle_);  // validate now, where the user typed it
    (void)bondlaw::PostFailureParameters<double>({.crushed_fn = crushed_fn_});
  } catch (const std::invalid_argument &e) {
    fail_all(error, std::string("bond_style bondlaw: ") + e.what());
  }
}

void BondBondlaw::coeff(int narg, char **arg) {
  if (!allocated) allocate();
  if (narg < 1) fail_all(error, "bond_coeff bondlaw: missing bond type");
  int lo = 1, hi = atom->nbondtypes;
  if (std::strcmp(arg[0], "*") != 0) lo = hi = int(number(error, "bond type", arg[0]));
  if (lo < 1 || hi > atom->nbondtypes)
    fail_all(error, "bond_coeff bondlaw: bond type " + std::string(arg[0]) + " is outside [1, " +
                          std::to_string(atom->nbondtypes) + "]");
  TypeCoefficients c;
  if (narg == 2 && std::strcmp(arg[1], "post_failure") == 0) {
    c.post_failure = true;
  } else if (narg == 6) {
    c.youngs_modulus = number(error, "Eb", arg[1]);
    c.poisson_ratio = number(error, "nu_b", arg[2]);
    c.compressive_strength = number(error, "sigma_c", arg[3]);
    c.tensile_strength = number(error, "sigma_t", arg[4]);
    c.beta_b = number(error, "beta_b", arg[5]);
    try {
      (void)c.material();  // validate now, where the user typed it
    } catch (const std::invalid_argument &e) {
      fail_all(error, std::string("bond_coeff bondlaw: ") + e.what());
    }
    if (!(c.beta_b > 0 && c.beta_b <= 1))
      fail_all(error, "bond_coeff bondlaw: beta_b = " + std::string(arg[5]) + " is invalid; valid range: (0, 1]");
  } else {
    fail_all(error, "bond_coeff bondlaw: expected 'T Eb nu_b sigma_c sigma_t beta_b' or 'T post_failure'");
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

void BondBondlaw::read_geometry() {
  geometry_.clear();
  if (geometry_file_.empty()) return;
  std::ifstream in(geometry_file_);
  if (!in) fail_all(error, "bond_style bondlaw: cannot read geometry file " + geometry_file_);
  std::string line;
  long number_of_line = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    long long a = 0, b = 0;
    double Db = 0, Hb = 0;
    if (!(fields >> a >> b >> Db >> Hb) || a <= 0 || b <= 0 || !(Db > 0) || !(Hb >= 0))
      fail_all(error, "bond_style bondlaw: " + geometry_file_ + " line " + std::to_string(number_of_line) +
                            ": expected 'atom1 atom2 Db Hb' with ids > 0, Db > 0, Hb >= 0");
    geometry_[pair_key(tagint(a), tagint(b))] = {Db, Hb};
  }
}

void BondBondlaw::init_style() {
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    fail_all(error, "bond_style bondlaw needs spheres with radius, omega and torque (atom_style hybrid sphere bond)");
  if (!comm->ghost_velocity) fail_all(error, "bond_style bondlaw needs 'comm_modify vel yes'");
  build_laws();
  read_geometry();

  // The per-bond records: a per-atom array of fix property/atom, which
  // migrates with the atom, one slot of record_doubles per bond of the atom.
  const int columns = atom->bond_per_atom * record_doubles;
  if (modify->find_fix(fix_id_) < 0)
    modify->add_fix(fix_id_ + " all property/atom d2_bondlaw_state " + std::to_string(columns) + " ghost no");
  if (modify->find_fix(prune_fix_id_) < 0) modify->add_fix(prune_fix_id_ + " all bondlaw/prune");
  int is_double = 0, cols = 0;
  state_index_ = atom->find_custom("bondlaw_state", is_double, cols);
  if (state_index_ < 0 || !is_double || cols != columns)
    fail_all(error, "bond_style bondlaw: per-atom array bondlaw_state missing or of the wrong size "
                      "(bonds per atom changed since it was made?)");
  if (comm->me == 0 && !events_file_.empty() && !events_) {
    events_ = std::fopen(events_file_.c_str(), "w");
    if (!events_) fail_one(error, "bond_style bondlaw: cannot write events file " + events_file_);
    std::fprintf(events_, "step atom1 atom2 mode type fn fs2 fr2 ft2 bond_normal_force\n");
    std::fflush(events_);
  }
}

void BondBondlaw::prune_broken_bonds() {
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
  return atom->darray[state_index_][atom_index] + std::size_t(slot) * record_doubles;
}

// Bond n is no longer an intact bond: new_type 0 (broken) or the post-failure type.
// slot2 >= 0: the partner's copy of the bond (newton_bond off, partner owned here).
void BondBondlaw::switch_type(int n, int i1, int slot1, int i2, int slot2, int new_type) {
  neighbor->bondlist[n][2] = new_type;
  atom->bond_type[i1][slot1] = new_type;
  if (slot2 >= 0) atom->bond_type[i2][slot2] = new_type;
}

void BondBondlaw::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  double **x = atom->x, **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  const double *radius = atom->radius;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_bond = force->newton_bond;
  const bool setup = update->setupflag != 0;
  const double dt = setup ? 0.0 : update->dt;  // setup: loads of the present state, no increment
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;

  for (int n = 0; n < nbondlist; ++n) {
    const int type = bondlist[n][2];
    if (type <= 0) continue;
    const int i1 = bondlist[n][0], i2 = bondlist[n][1];
    const int slot = slot_of(i1, tag[i2]);
    if (slot < 0) fail_one(error, "bond_style bondlaw: bond " + std::to_string(tag[i1]) + "-" +
                                        std::to_string(tag[i2]) + " not found in its atom's bond list");
    double *stored = record_of(i1, slot);
    Record r;
    std::memcpy(static_cast<void *>(&r), stored, sizeof r);

    // Sphere 1 is the atom with the smaller id: every rank and every copy of
    // the bond (newton_bond off) computes the same thing in the same order.
    const bool swapped = tag[i1] > tag[i2];
    const int a = swapped ? i2 : i1, b = swapped ? i1 : i2;
    const bondlaw::ContactKinematics<double> k = bondlaw::contact_kinematics(
        vec(x[a]), vec(v[a]), vec(omega[a]), radius[a], vec(x[b]), vec(v[b]), vec(omega[b]), radius[b], dt);
    const Law &law = laws_[std::size_t(type)];
    const bool post_failure = coefficients_[std::size_t(type)].post_failure;

    if (r.formed == 0.0) {  // first sight: the bond's constants from geometry and material
      if (post_failure) fail_one(error, "bond_style bondlaw: a post_failure bond type needs a broken bond");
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
      try {
        r.bond = law.make_bond(radius[a], radius[b], Db, Hb);
      } catch (const std::invalid_argument &e) {
        fail_one(error, "bond_style bondlaw: bond " + std::to_string(tag[a]) + "-" + std::to_string(tag[b]) +
                              ": " + e.what());
      }
      r.state = law.form_bond({}, r.bond, k.overlap);
      r.gap = Hb;
      r.formed = 1.0;
      std::memcpy(stored, &r, sizeof r);
    }

    // In place on the local copy of the record: no Result to copy in and out.
    bondlaw::ContactLoads<double> contact_loads;
    const Law::Event event = post_failure ? law.step_in_place(r.state, k, contact_loads)
                                          : law.step_bond_in_place(r.state, r.bond, k, contact_loads);
    const bondlaw::SphereLoads<double> loads = bondlaw::sphere_loads(contact_loads, k);
    if (newton_bond || a < nlocal) {
      add(f[a], loads.force1);
      add(torque[a], loads.torque1);
    }
    if (newton_bond || b < nlocal) {
      add(f[b], loads.force2);
      add(torque[b], loads.torque2);
    }
    if (evflag) {
      const double share = newton_bond ? 1.0 : 0.5 * ((a < nlocal) + (b < nlocal));
      if (eflag_global && r.state.bond != bondlaw::BondState::none) {  // elastic energy of the bond springs
        const double Fn = r.bond.normal_stiffness * (k.overlap - r.state.reference_overlap);
        double e = Fn * Fn / r.bond.normal_stiffness +
                   bondlaw::squared_norm(r.state.bond_shear_force) / r.bond.shear_stiffness;
        e += bondlaw::squared_norm(r.state.bond_rolling_moment) / r.bond.rolling_stiffness;
        e += r.state.bond_twisting_moment * r.state.bond_twisting_moment / r.bond.twisting_stiffness;
        energy += 0.5 * e * share;
      }
      if (vflag_global) {  // (x_a - x_b) (x) force on a, as ev_tally does for a central bond
        const V d = vec(x[a]) - vec(x[b]), F = loads.force1;
        virial[0] += share * d.x * F.x;
        virial[1] += share * d.y * F.y;
        virial[2] += share * d.z * F.z;
        virial[3] += share * d.x * F.y;
        virial[4] += share * d.x * F.z;
        virial[5] += share * d.y * F.z;
      }
    }
    if (setup) continue;  // setup computes loads only: the history moves with the steps

    // Commit the history: the state leads the record, the constants stay as
    // they are. The partner's copy follows when this rank owns both atoms.
    static_assert(offsetof(Record, state) == 0);
    std::memcpy(stored, &r.state, sizeof r.state);
    const int partner_slot = !newton_bond && i2 < nlocal ? slot_of(i2, tag[i1]) : -1;
    if (partner_slot >= 0) std::memcpy(record_of(i2, partner_slot), stored, sizeof(Record));

    if (event.occurred()) {
      // Serial bonds with Modification 1's offset go on as post-failure
      // contacts where a post_failure type exists; everything else is off.
      const bool offset = event.type == bondlaw::BondType::serial && r.state.reference_overlap != 0.0;
      switch_type(n, i1, slot, i2, partner_slot, offset ? post_failure_type_ : 0);
      // One report per bond: with newton_bond off both owners compute it; the owner of sphere 1 reports.
      if (newton_bond || i2 < nlocal || a == i1) {
        const auto &d = event.diagnostics;
        pending_.push_back({double(update->ntimestep), double(tag[a]), double(tag[b]), double(event.mode),
                            double(event.type), event.fn, d.fs2, d.fr2, d.ft2, d.normal_force});
      }
    } else if (post_failure && k.overlap < r.state.reference_overlap - r.gap) {
      switch_type(n, i1, slot, i2, partner_slot, 0);  // the post-failure contact has opened by more than its gap: over
    }
  }
  if (!setup && (update->ntimestep % flush_every_ == 0 || update->ntimestep == update->laststep)) flush_events();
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
  if (comm->me != 0 || !events_) return;
  std::sort(all.begin(), all.end(), [](const Event &p, const Event &q) {
    return std::tie(p.step, p.tag1, p.tag2) < std::tie(q.step, q.tag1, q.tag2);
  });
  for (const Event &e : all)
    std::fprintf(events_, "%.0f %.0f %.0f %s %s %.17g %.17g %.17g %.17g %.17g\n", e.step, e.tag1, e.tag2,
                 bondlaw::to_string(bondlaw::FailureMode(int(e.mode))),
                 e.type == double(bondlaw::BondType::serial) ? "serial" : "parallel", e.fn, e.fs2, e.fr2, e.ft2,
                 e.normal_force);
  std::fflush(events_);
}

double BondBondlaw::equilibrium_distance(int) { return 0.0; }  // spheres of any radius: no single rest length

void BondBondlaw::write_restart(FILE *fp) {
  for (std::size_t t = 1; t < coefficients_.size(); ++t) {
    const TypeCoefficients &c = coefficients_[t];
    const double row[6] = {c.youngs_modulus, c.poisson_ratio, c.compressive_strength, c.tensile_strength, c.beta_b,
                           c.post_failure ? 1.0 : 0.0};
    std::fwrite(row, sizeof(double), 6, fp);
  }
}

void BondBondlaw::read_restart(FILE *fp) {
  allocate();
  std::vector<double> rows(std::size_t(atom->nbondtypes) * 6);
  if (comm->me == 0 && std::fread(rows.data(), sizeof(double), rows.size(), fp) != rows.size())
    fail_one(error, "bond_style bondlaw: truncated restart file");
  MPI_Bcast(rows.data(), int(rows.size()), MPI_DOUBLE, 0, world);
  for (int t = 1; t <= atom->nbondtypes; ++t) {
    const double *row = &rows[std::size_t(t - 1) * 6];
    coefficients_[std::size_t(t)] = {row[0], row[1], row[2], row[3], row[4], row[5] != 0.0};
    setflag[t] = 1;
  }
}

void BondBondlaw::write_restart_settings(FILE *fp) {
  const double row[7] = {particle_.youngs_modulus,      particle_.stiffness_ratio, particle_.friction,
                         particle_.contact_size_factor, particle_.crushing_factor, crushed_fn_,
                         double(flush_every_)};
  std::fwrite(row, sizeof(double), 7, fp);
}

void BondBondlaw::read_restart_settings(FILE *fp) {
  double row[7] = {};
  if (comm->me == 0 && std::fread(row, sizeof(double), 7, fp) != 7)
    fail_one(error, "bond_style bondlaw: truncated restart file");
  MPI_Bcast(row, 7, MPI_DOUBLE, 0, world);
  particle_ = {row[0], row[1], row[2], row[3], row[4]};
  crushed_fn_ = row[5];
  flush_every_ = long(row[6]);
}

// The loads of a bond depend on its history, not on the distance alone.
double BondBondlaw::single(int, double, int, int, double &fforce) {
  fforce = 0.0;
  fail_all(error, "bond_style bondlaw has no single(): its loads depend on each bond's history "
                    "(use the events file or compute bond/local with other quantities)");
}
