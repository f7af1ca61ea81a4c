// bond_style bondlaw: the bonded part of the Shen, Jiang & Thornton (2016)
// model in LAMMPS. Table 2 springs in all four directions (parallel bonds) or
// the series springs (serial bonds), coupled failure every step, Modification
// 1 for serial bonds, breakage events gathered to one file. The unbonded
// contact is LAMMPS's pair granular (integrations/lammps/README.md maps it to
// Table 1). Per-bond state lives in per-atom records (fix bondlaw/state), so
// it migrates with its atom across MPI ranks and goes into restart files.
// Between neighbour-list builds the style steps its own structure-of-arrays
// copy of the bonds in bond-list order (the library's batched path) and
// writes it back to the records before atoms move (fix bondlaw/prune's
// pre_exchange), before restart, dump and per-bond output, and at the end of
// each run.
//
//   bond_style bondlaw [youngs Ep] [stiffness_ratio xi] [friction mu]
//                      [contact_size beta_c] [crushing f_c] [crushed_fn f]
//                      [geometry FILE] [events FILE] [flush N]
//   bond_coeff T Eb nu_b sigma_c sigma_t beta_b    (a bond type)
//   bond_coeff T post_failure                      (broken serial bonds under Modification 1)
//   compute ID group bondlaw/local value ...       (per-bond state: atom1 atom2 kind mode fn fs2 fr2 ft2 sum energy)
#pragma once

#include <bondlaw/bondlaw.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "bond.h"
#include "compute.h"
#include "fix.h"

namespace LAMMPS_NS {

class BondBondlaw : public Bond {
 public:
  // The full model with its energy budget: the events file reports the energy each breakage released.
  static constexpr bondlaw::Features features = bondlaw::full_model_with_energy;
  using Law = bondlaw::ContactLaw<double, features>;

  explicit BondBondlaw(LAMMPS *lmp);
  ~BondBondlaw() override;

  void settings(int narg, char **arg) override;
  void coeff(int narg, char **arg) override;
  void init_style() override;
  void compute(int eflag, int vflag) override;
  double equilibrium_distance(int type) override;
  // The restart file keeps the settings (LAMMPS calls only these two for a
  // bond style: they write and read the settings themselves) and the types.
  void write_restart(FILE *fp) override;
  void read_restart(FILE *fp) override;
  void write_restart_settings(FILE *fp) override;
  void read_restart_settings(FILE *fp) override;
  // Bond i-j now: its elastic energy; fforce times (x_i - x_j) is the force's
  // component along the line of centres on atom i (compute bond/local).
  double single(int type, double rsq, int i, int j, double &fforce) override;

  // One bond's history as stored in the per-atom records, one slot per bond of the atom.
  struct Record {
    bondlaw::ContactState<double, features> state;
    bondlaw::BondConstants<double, features> bond;
    double gap;     // Hb at formation [m]
    double formed;  // 0 until the bond's constants are built
  };
  static constexpr int record_doubles = int(sizeof(Record) / sizeof(double));
  static_assert(sizeof(Record) % sizeof(double) == 0);

  // Before each neighbour build: drops switched-off bonds (type <= 0) from
  // the owned atoms' bond lists, with their records (LAMMPS's all-bonds
  // builder would otherwise stop on a broken bond whose atoms drifted
  // apart), and marks the bond-list copy for reloading.
  void before_neighbor_build();

  // Writes the bond-list copy of the states back to the per-atom records
  // (a no-op when they are current). Called before atoms migrate or sort.
  void store_records();

  // At the end of each run: the records stored, the events written (collective).
  void end_of_run();

  // What compute bondlaw/local reports of the bond in slot `slot` of local atom `atom`.
  struct BondReport {
    tagint atom1 = 0, atom2 = 0;  // atom1 < atom2
    bondlaw::BondKind kind = bondlaw::BondKind::none;
    bondlaw::FailureDiagnostics<double> failure;
    double energy = 0;
    bool intact = false;  // false: not an intact bond (switched off, post-failure, or not yet formed)
  };
  BondReport report(int atom, int slot);

  // For bondlaw/cement (after init()): whether bond type T is a post-failure
  // type, and the record of a bond just put in slot `slot` of a local atom,
  // formed now (radius1: the sphere of the smaller atom ID; overlap R1 + R2 - distance).
  bool is_post_failure_type(int type) const { return coefficients_[std::size_t(type)].post_failure; }
  void form_record(int atom, int slot, int type, double radius1, double radius2, double Db, double Hb,
                   double overlap);

  // For bondlaw/write_state and bondlaw/read_state (state_bondlaw.cpp): the
  // settings (youngs stiffness_ratio friction contact_size crushing
  // crushed_fn flush) and a bond type's coefficients (Eb nu_b sigma_c
  // sigma_t beta_b post_failure) as the restart file's rows, set from such
  // rows through the deck's checks (`where` names the source in errors);
  // the records' storage, made now if no run has made it yet; one record.
  static constexpr int settings_count = 7, coefficients_count = 6;
  std::array<double, settings_count> settings_row() const;
  void set_settings(const std::string &where, const std::array<double, settings_count> &row);
  std::array<double, coefficients_count> coefficients_row(int type) const;
  void set_coefficients(const std::string &where, int type, const std::array<double, coefficients_count> &row);
  class FixBondlawState *records();
  double *record_of(int atom, int slot);

 private:
  // Material of one bond type (bond_coeff), or the post-failure marker.
  struct TypeCoefficients {
    double youngs_modulus = 0, poisson_ratio = 0, compressive_strength = 0, tensile_strength = 0, beta_b = 0;
    bool post_failure = false;
    // The validated bond material (throws std::invalid_argument naming the bad parameter).
    bondlaw::BondMaterial<double> material() const {
      return bondlaw::BondMaterial<double>({.youngs_modulus = youngs_modulus,
                                            .poisson_ratio = poisson_ratio,
                                            .compressive_strength = compressive_strength,
                                            .tensile_strength = tensile_strength});
    }
  };
  struct Event {
    double step, tag1, tag2, mode, kind, fn, fs2, fr2, ft2, normal_force, released_energy;
  };
  static constexpr int event_doubles = int(sizeof(Event) / sizeof(double));

  using Loads = bondlaw::ContactLoads<double>;
  using Kinematics = bondlaw::ContactKinematics<double>;
  static constexpr int block = 128;  // bonds per batch: its columns fit in L1
  // At setup the style warns when dt exceeds this fraction of the stiffest
  // single bond's critical step: a sphere with ~6 bonds feels ~6 times the
  // stiffness, which lowers the stable step by sqrt(6) ~ 2.4 (README).
  static constexpr double time_step_fraction = 0.4;

  void allocate();
  // The settings (flush_every_ set from `flush`) and a type's coefficients,
  // from the deck or a restart file: stop with an error naming the parameter.
  void check_settings(const std::string &where, double flush);
  void check_coefficients(const std::string &where, const TypeCoefficients &c) const;
  Record formed_record(int type, double radius1, double radius2, double Db, double Hb, double overlap,
                       const std::function<std::string()> &name);
  void build_laws();
  void read_geometry();
  void open_events_file();
  int slot_of(int atom, tagint partner) const;
  void switch_type(int n, int new_type);
  void flush_events();
  void write_events(const std::vector<Event> &events);
  // Sphere 1 of bond n: the atom with the smaller id, so that every rank and
  // every copy of the bond (newton_bond off) computes the same numbers. Kept
  // per bond in sphere1_, sphere2_ when the bond-list copy is loaded.
  std::pair<int, int> spheres_of(int n) const;
  std::pair<int, int> ordered(int i, int j) const;
  Kinematics kinematics_of(int a, int b, double dt) const;
  // The bond list is the one the copy was loaded from.
  bool bond_list_current() const;
  // Fills the bond-list copy from the records (bonds seen the first time are formed).
  void load_bonds();
  void compute_setup();
  void check_time_step();
  void check_breaking_openings();
  void step_block(int start, int count, double dt);
  void add_loads(int count, const int *sphere1, const int *sphere2, const double *const (&force2)[3],
                 const double *const (&torque1)[3], const double *const (&torque2)[3]);
  // The loads of a bond (or post-failure contact) of this type and state at k, the state unchanged.
  Loads loads_now(int type, const Law::State &state, const Law::Bond &bond, const Kinematics &k) const;
  // The elastic energy the style accounts for: the bond springs of a
  // parallel bond, the whole contact of a serial one or of a post-failure contact.
  double energy_of(int type, const Law::State &state, const Law::Bond &bond, const Kinematics &k) const;
  // Adds a bond's loads to its spheres a (sphere 1) and b.
  void apply_loads(int a, int b, const bondlaw::SphereLoads<double> &sphere);
  // The bond's elastic energy and virial, when asked for.
  void tally(int a, int b, const bondlaw::Vec3<double> &force1, double energy);
  void report_breakage(int n, const Law::Event &event, const Law::State &after);

  bondlaw::ParticleParameters<double>::Values particle_{};
  double crushed_fn_ = 0.9;
  std::string geometry_file_, events_file_;
  long flush_every_ = 1000;
  std::vector<TypeCoefficients> coefficients_;  // by bond type, 1-based
  std::vector<Law> laws_;                       // by bond type, 1-based (index 0 unused)
  int post_failure_type_ = 0;                   // where broken serial bonds go on (Modification 1); 0: none
  std::unordered_map<std::uint64_t, std::pair<double, double>> geometry_;  // (tag, tag) -> (Db, Hb)
  std::vector<Event> pending_;                                             // events not yet written
  FILE *events_ = nullptr;                                                 // rank 0 only
  class FixBondlawState *storage_ = nullptr;                               // the per-atom records
  long pruned_ = 0;                                                        // bonds dropped since the last flush
  double checked_time_step_ = 0;                                           // the dt last checked at setup
  bool settings_logged_ = false;                                           // the settings in effect, in the log
  std::string fix_id_ = "BONDLAW_STATE", prune_fix_id_ = "BONDLAW_PRUNE";

  // The bond-list copy, entry n for bondlist[n]; valid while the bond list is
  // the one of the build it was loaded after: our own count of builds
  // (before_neighbor_build) with LAMMPS's, which it resets at each setup.
  bondlaw::ContactArrays<double, features> bonds_;  // room for more than bond_count_
  std::size_t bond_count_ = 0;
  struct BuildKey {
    bigint ours = 0, ncalls = -1, lastcall = -1;
    bool operator==(const BuildKey &) const = default;
  };
  BuildKey loaded_build_{-1, -1, -1};
  bigint builds_seen_ = 0;
  // The record's slot in the bond arrays of bondlist[n][0] (its owner) and of
  // bondlist[n][1] (newton_bond off with both atoms here; else -1).
  std::vector<int> slot1_, slot2_;
  std::vector<tagint> tag1_;  // bondlist[n][0]'s id: stores into the records check that atoms did not move
  std::vector<int> sphere1_, sphere2_;  // spheres_of(n), read by every use after the load
  std::vector<double> gap_;         // Hb
  bool records_behind_ = false;     // steps taken since the records were last written
  int highest_atom_ = 0;            // the highest atom index in the bond list
  Law step_law_;                    // steps every intact bond (the materials enter make_bond only)
  // One batch: the torques on spheres 1 and 2, the kinematics and the loads
  // (the library's column tables, bondlaw::assign_columns). Fixed columns: one
  // base address for all; an odd number of cache lines apart, so that the
  // streams do not alias in L1.
  static constexpr int torque_columns = 6;
  static constexpr int kinematics_columns = bondlaw::column_count<bondlaw::KinematicsColumns<double>>();
  static constexpr int load_columns = bondlaw::column_count<bondlaw::LoadsView<double>>();
  static constexpr int column_stride = block + 8;
  alignas(64) double batch_[torque_columns + kinematics_columns + load_columns][column_stride] = {};
  alignas(64) double gather_[14][column_stride] = {};  // the atoms' rows of one batch
  std::uint8_t batch_flags_[block] = {};
};

// fix bondlaw/state (added by bond_style bondlaw): the per-atom records, one
// per bond slot of each atom. They migrate and sort with their atoms and go
// into restart files. LAMMPS 2021 cannot read a fix's per-atom array back
// from a data file: lmp_bondlaw's write_data writes them into a state file
// beside the data file instead (state_bondlaw.h), with this fix's data
// section off; LAMMPS's own write_data refuses them.
class FixBondlawState : public Fix {
 public:
  FixBondlawState(LAMMPS *lmp, int narg, char **arg);
  ~FixBondlawState() override;
  int setmask() override { return 0; }
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double *buf) override;
  int unpack_exchange(int nlocal, double *buf) override;
  int pack_restart(int i, double *buf) override;
  void unpack_restart(int nlocal, int nth) override;
  int size_restart(int nlocal) override;
  int maxsize_restart() override;
  void write_data_section_size(int section, int &rows, int &columns) override;
  double memory_usage() override;

  int columns() const { return columns_; }
  double *row(int atom) { return records_[atom]; }

 private:
  int columns_ = 0, rows_ = 0;
  double **records_ = nullptr;
};

// fix bondlaw/prune (added by bond_style bondlaw): store_records() before
// atoms migrate and at the end of each run, before_neighbor_build() before
// each neighbour build. A fix that migrates atoms in its pre_exchange (fix
// balance) must come after it: declare `fix BONDLAW_PRUNE all bondlaw/prune` first.
class FixBondlawPrune : public Fix {
 public:
  FixBondlawPrune(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {}
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override { pre_exchange(); }
  void pre_exchange() override;
  void min_pre_exchange() override { pre_exchange(); }
  void setup_pre_neighbor() override { pre_neighbor(); }
  void pre_neighbor() override;
  void min_pre_neighbor() override { pre_neighbor(); }
  void post_run() override;
};

// compute ID group bondlaw/local value ...: one row per intact bond of the
// group (both atoms in it), the values chosen from
//   atom1 atom2   the atom ids (atom1 < atom2)
//   kind          1 parallel, 2 serial
//   mode          what the next failure check finds: 0 intact, 1 compression, 2 tension, 3 coupled
//   fn fs2 fr2 ft2  Eq. 13's terms now (fn in (0, 1) intact; fs2 + fr2 + ft2 = 1 breaks)
//   sum           fs2 + fr2 + ft2
//   energy        the bond's elastic energy [J] (as single() and the style's energy)
// Its global scalar (c_ID in thermo and variables): the number of rows over
// every rank, the group's intact bonds.
class ComputeBondlawLocal : public Compute {
 public:
  ComputeBondlawLocal(LAMMPS *lmp, int narg, char **arg);
  ~ComputeBondlawLocal() override;
  void init() override;
  void compute_local() override;
  double compute_scalar() override;
  double memory_usage() override;

 private:
  enum class Value { atom1, atom2, kind, mode, fn, fs2, fr2, ft2, sum, energy };
  int count_or_fill(bool fill);
  std::vector<Value> values_;
  std::vector<double> storage_;
  std::vector<double *> rows_;
  int capacity_ = 0;
};

}  // namespace LAMMPS_NS
