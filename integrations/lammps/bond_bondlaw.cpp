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
#include "output.h"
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

// Bond n is no longer an intact bond: new_type 0 (broken) or the post-failure
// type, in the bond list and in its atoms' bond arrays.
void BondBondlaw::switch_type(int n, int new_type) {
  int **bondlist = neighbor->bondlist;
  bondlist[n][2] = new_type;
  atom->bond_type[bondlist[n][0]][slot1_[std::size_t(n)]] = new_type;
  if (slot2_[std::size_t(n)] >= 0) atom->bond_type[bondlist[n][1]][slot2_[std::size_t(n)]] = new_type;
}

std::pair<int, int> BondBondlaw::spheres_of(int n) const {
  const int i1 = neighbor->bondlist[n][0], i2 = neighbor->bondlist[n][1];
  return atom->tag[i1] > atom->tag[i2] ? std::pair{i2, i1} : std::pair{i1, i2};
}

BondBondlaw::Kinematics BondBondlaw::kinematics_of(int a, int b, double dt) const {
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double *radius = atom->radius;
  return bondlaw::contact_kinematics(vec(x[a]), vec(v[a]), vec(omega[a]), radius[a], vec(x[b]), vec(v[b]),
                                     vec(omega[b]), radius[b], dt);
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
  const bondlaw::ContactView<double> view = bonds_.view();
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
      const Law &law = laws_[std::size_t(type)];
      try {
        r.bond = law.make_bond(radius[a], radius[b], Db, Hb);
      } catch (const std::invalid_argument &ex) {
        fail_one(error, "bond_style bondlaw: bond " + std::to_string(tag[a]) + "-" + std::to_string(tag[b]) +
                            ": " + ex.what());
      }
      r.state = law.form_bond({}, r.bond, k.overlap);
      r.gap = Hb;
      r.formed = 1.0;
      std::memcpy(stored, &r, sizeof r);
      if (slot2_[e] >= 0) std::memcpy(record_of(i2, slot2_[e]), &r, sizeof r);
    }
    view.set_state(e, r.state);
    view.set_bond(e, r.bond);
    gap_[e] = r.gap;
  }
  loaded_build_ = neighbor->ncalls;
  records_behind_ = false;
}

void BondBondlaw::store_records() {
  if (!records_behind_) return;
  int **bondlist = neighbor->bondlist;
  if (std::size_t(neighbor->nbondlist) != bond_count_ || loaded_build_ != neighbor->ncalls)
    fail_one(error, "bond_style bondlaw: the bond list changed before the bonds' state was stored");
  const bondlaw::ContactView<double> view = bonds_.view();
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

void BondBondlaw::tally(int a, int b, const V &force1, double overlap, const Law::State &state,
                        const Law::Bond &bond) {
  const int nlocal = atom->nlocal;
  const double share = force->newton_bond ? 1.0 : 0.5 * ((a < nlocal) + (b < nlocal));
  if (eflag_global && state.bond != bondlaw::BondState::none) {  // elastic energy of the bond springs
    const double Fn = bond.normal_stiffness * (overlap - state.reference_overlap);
    double e = Fn * Fn / bond.normal_stiffness + bondlaw::squared_norm(state.bond_shear_force) / bond.shear_stiffness;
    e += bondlaw::squared_norm(state.bond_rolling_moment) / bond.rolling_stiffness;
    e += state.bond_twisting_moment * state.bond_twisting_moment / bond.twisting_stiffness;
    energy += 0.5 * e * share;
  }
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
  const bool offset = event.type == bondlaw::BondType::serial && after.reference_overlap != 0.0;
  switch_type(n, offset ? post_failure_type_ : 0);
  // One report per bond: with newton_bond off both owners compute it; the owner of sphere 1 reports.
  const int i1 = neighbor->bondlist[n][0], i2 = neighbor->bondlist[n][1];
  const int a = sphere1_[std::size_t(n)], b = sphere2_[std::size_t(n)];
  if (force->newton_bond || i2 < atom->nlocal || a == i1) {
    const auto &d = event.diagnostics;
    pending_.push_back({double(update->ntimestep), double(atom->tag[a]), double(atom->tag[b]), double(event.mode),
                        double(event.type), event.fn, d.fs2, d.fr2, d.ft2, d.normal_force});
  }
}

// Setup: the loads of the present state (dt = 0), no breakage; the history moves with the steps.
void BondBondlaw::compute_setup() {
  const bondlaw::ContactView<double> view = bonds_.view();
  for (int n = 0; n < neighbor->nbondlist; ++n) {
    const int type = neighbor->bondlist[n][2];
    if (type <= 0) continue;
    const int a = sphere1_[std::size_t(n)], b = sphere2_[std::size_t(n)];
    const Kinematics k = kinematics_of(a, b, 0.0);
    Law::State state = view.state(std::size_t(n));
    const Law::Bond bond = view.bond(std::size_t(n));
    const Law &law = laws_[std::size_t(type)];
    Loads loads;
    if (coefficients_[std::size_t(type)].post_failure) law.step_in_place(state, k, loads);
    else law.step_bond_in_place(state, bond, k, loads);
    const bondlaw::SphereLoads<double> sphere = bondlaw::sphere_loads(loads, k);
    apply_loads(a, b, sphere);
    if (evflag) tally(a, b, sphere.force1, k.overlap, state, bond);
  }
}

// Bonds [start, start + count) of the bond list, one step: the spheres'
// kinematics (one vectorized loop that gathers the atoms' rows), the
// library's batched bond step, the scalar post-failure contacts, each
// sphere's torque (vectorized), then the loads added to the atoms in
// bond-list order.
void BondBondlaw::step_block(int start, int count, double dt) {
  int **bondlist = neighbor->bondlist;
  // LAMMPS's per-atom arrays are contiguous rows: index them from their first element.
  const double *x = atom->x[0], *v = atom->v[0], *omega = atom->omega[0], *radius = atom->radius;
  int types[block];
  const int *sphere1 = &sphere1_[std::size_t(start)], *sphere2 = &sphere2_[std::size_t(start)];
  for (int j = 0; j < count; ++j) types[j] = bondlist[start + j][2];  // before breakage switches it
  double(*k_column)[column_stride] = batch_ + torque_columns;
  // Gathers and kinematics in one vectorized loop (AVX-512 and AVX2 gather the atoms' rows).
  BONDLAW_VECTORIZE
  for (int j = 0; j < count; ++j) {
    const int a = sphere1[j], b = sphere2[j];
    // contact_kinematics with sphere 1 at the origin: the same branch vector, the same numbers.
    const Kinematics k = bondlaw::contact_kinematics(
        V{}, V{v[3 * a], v[3 * a + 1], v[3 * a + 2]}, V{omega[3 * a], omega[3 * a + 1], omega[3 * a + 2]}, radius[a],
        V{x[3 * b] - x[3 * a], x[3 * b + 1] - x[3 * a + 1], x[3 * b + 2] - x[3 * a + 2]},
        V{v[3 * b], v[3 * b + 1], v[3 * b + 2]}, V{omega[3 * b], omega[3 * b + 1], omega[3 * b + 2]}, radius[b], dt);
    const double values[15] = {k.normal.x, k.normal.y, k.normal.z, k.overlap,
                               k.contact_velocity.x, k.contact_velocity.y, k.contact_velocity.z,
                               k.relative_angular_velocity.x, k.relative_angular_velocity.y,
                               k.relative_angular_velocity.z, k.frame_rotation.x, k.frame_rotation.y,
                               k.frame_rotation.z, k.radius1, k.radius2};
    for (int c = 0; c < 15; ++c) k_column[c][j] = values[c];
  }
  const bondlaw::ContactView<double> contacts = bonds_.view().slice(std::size_t(start), std::size_t(count));
  bondlaw::KinematicsView<double> kinematics;
  kinematics.size = std::size_t(count);
  kinematics.dt = dt;
  for (int c = 0; c < 3; ++c) {
    kinematics.normal[c] = k_column[c];
    kinematics.contact_velocity[c] = k_column[4 + c];
    kinematics.relative_angular_velocity[c] = k_column[7 + c];
    kinematics.frame_rotation[c] = k_column[10 + c];
  }
  kinematics.overlap = k_column[3];
  kinematics.radius1 = k_column[13];
  kinematics.radius2 = k_column[14];
  double(*l_column)[column_stride] = batch_ + torque_columns + kinematics_columns;
  bondlaw::LoadsView<double> loads;
  loads.size = std::size_t(count);
  for (int c = 0; c < 3; ++c) {
    loads.force[c] = l_column[c];
    loads.moment[c] = l_column[3 + c];
  }
  loads.normal_force = l_column[6];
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
    Kinematics k;
    k.normal = {k_column[0][j], k_column[1][j], k_column[2][j]};
    k.overlap = k_column[3][j];
    k.radius1 = k_column[13][j];
    k.radius2 = k_column[14][j];
    const Loads l{{l_column[0][j], l_column[1][j], l_column[2][j]}, {l_column[3][j], l_column[4][j], l_column[5][j]},
                  0.0};
    const bondlaw::SphereLoads<double> sphere = bondlaw::sphere_loads(l, k);
    const auto e = std::size_t(j);
    bondlaw::detail::store3(torque1[0], torque1[1], torque1[2], e, sphere.torque1);
    bondlaw::detail::store3(torque2[0], torque2[1], torque2[2], e, sphere.torque2);
  }
  double *f = atom->f[0], *torque = atom->torque[0];
  const int nlocal = atom->nlocal;
  const bool newton_bond = force->newton_bond;
  // Consecutive bonds of one sphere 1 (the bond list groups an atom's bonds)
  // add up in registers first: one store per run, not a chain of
  // store-to-load forwarding through f and torque.
  int run_atom = -1;
  double run_force[3] = {}, run_torque[3] = {};
  const auto flush = [&] {
    if (run_atom >= 0 && (newton_bond || run_atom < nlocal))
      for (int c = 0; c < 3; ++c) {
        f[3 * run_atom + c] += run_force[c];
        torque[3 * run_atom + c] += run_torque[c];
      }
  };
  for (int j = 0; j < count; ++j) {
    if (types[j] <= 0) continue;
    const int a = sphere1[j], b = sphere2[j];
    if (a != run_atom) {
      flush();
      run_atom = a;
      for (int c = 0; c < 3; ++c) run_force[c] = run_torque[c] = 0.0;
    }
    for (int c = 0; c < 3; ++c) {
      run_force[c] -= l_column[c][j];
      run_torque[c] += torque1[c][j];
    }
    if (newton_bond || b < nlocal)
      for (int c = 0; c < 3; ++c) {
        f[3 * b + c] += l_column[c][j];
        torque[3 * b + c] += torque2[c][j];
      }
  }
  flush();
  if (evflag)
    for (int j = 0; j < count; ++j) {
      if (types[j] <= 0) continue;
      const auto e = std::size_t(j);
      tally(sphere1[j], sphere2[j], -V{l_column[0][j], l_column[1][j], l_column[2][j]}, k_column[3][j],
            contacts.state(e), contacts.bond(e));
    }
}

void BondBondlaw::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  if (neighbor->ncalls != loaded_build_) {
    if (records_behind_)
      fail_one(error, "bond_style bondlaw: the bond list was rebuilt before the bonds' state was stored "
                      "(fix " + prune_fix_id_ + " missing?)");
    load_bonds();
  }
  if (update->setupflag) {
    compute_setup();
    return;
  }
  const int nbondlist = neighbor->nbondlist;
  for (int start = 0; start < nbondlist; start += block)
    step_block(start, std::min(block, nbondlist - start), update->dt);
  records_behind_ = nbondlist > 0;
  const bigint step = update->ntimestep;
  if (step == output->next_restart || step == output->next_dump_any) store_records();  // output reads the records
  if (step % flush_every_ == 0 || step == update->laststep) flush_events();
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
