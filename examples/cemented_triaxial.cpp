// The paper's Section 4 at laptop scale: a polydisperse packing in a box of
// six frictionless walls, brought to 50 kPa unbonded, cemented with the
// Section 3 procedure at a target bond content, compressed to the confining
// stress and sheared in triaxial compression at constant lateral stress;
// or (--test unconfined, Fig. 17) unloaded to a 1 kPa seating stress and
// compressed axially while the lateral walls retreat from it (the sample stands free).
//
// cemented_triaxial [--spheres N] [--contents 0,1,3] [--confining P1,P2,...] ... (--help lists them all)
//
// Writes DIR/triaxial_<content>pct.csv (unconfined_<content>pct.csv; with several confining stresses
// triaxial_<content>pct_<P>kPa.csv; <content> as given: 1, 1.04) (axial strain, q, volumetric strain,
// broken bond fraction, the energy budget of the shear stage) and
// DIR/breakage_<content>pct.csv (mode, fn, fs2, fr2, ft2, strain, released
// energy) and prints the peak deviator stress and the energy balance of each
// content. Each file is written as NAME.partial and renamed when complete;
// DIR/summary.csv, written last, marks the whole run complete.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/options.hpp"
#include "cli/output.hpp"
#include "dem/dem.hpp"
#include "dem/lammps_data.hpp"
#include "dem/sample.hpp"
#include "dem/snapshot.hpp"

namespace {

using dem::Simulation;
using dem::Sphere;
using dem::V;

struct Options {
  long spheres = 500;
  std::vector<double> contents{0, 1, 3};  // bond volume content Vb/Vs [%]
  std::vector<double> confining{100e3};  // each content is tested at each, on the one sample [Pa]
  double eb_over_ep = 0.05, sigma_c = 80e6, sigma_t = 7e6, m0 = 0.1, w = 0.2, strain = 0.08;
  double defects = 0;  // fraction of eligible pairs left unbonded (Section 5, Fig. 19b)
  double axial_strain = 0;  // > 0: the shear stage to this (H0 - H)/H0 [%] at a constant wall speed, not --strain
  unsigned seed = 1;
  long shear_steps = 40000;
  long profile_steps = 0;  // > 0: only generate, compact for this many steps and print the profile
  std::string profile = "no";  // yes: each test's cost (time per step, the law's share) on standard error
  double time_step_fraction = 0.2;  // of the smallest critical time step
  std::string servo = "pi";  // the walls' servo in the tests: pi (dem::servo's default) or proportional only
  std::string chi_c_signs = "printed";  // Eq. 10a: printed (exp(C2 m) n^C3) or negative (exp(-C2 m) n^-C3)
  std::string test = "triaxial";        // or unconfined (Fig. 17): lateral walls free, --confining unused
  std::vector<double> snapshots;        // axial strains [%] at which to write VTK files and cluster sizes
  double unbreakable_from = 100;        // axial strain [%] from which every bond is unbreakable (Fig. 22)
  double void_ratio = 0;                // > 0: the sample's void ratio at 50 kPa, by the packing friction
  std::optional<double> packing_friction;  // the friction while packing (default 0.1, or --void-ratio's)
  std::string out = ".";
  std::string lammps_packing;  // non-empty: the packed sample written there for in.cemented_triaxial
};

// Returns false after --help.
bool parse(int argc, char** argv, Options& o) {
  cli::OptionParser p("cemented_triaxial",
                      "Section 4 of the paper at laptop scale: a packing in six frictionless walls, cemented at each "
                      "bond content,\ncompressed to the confining stress and sheared in drained triaxial "
                      "compression (or unconfined compression). Writes DIR/triaxial_<content>pct.csv\n"
                      "(unconfined_<content>pct.csv) and DIR/breakage_<content>pct.csv, each as NAME.partial until "
                      "complete, and DIR/summary.csv last;\nprints the peak deviator stress of each content. "
                      "SIGINT/SIGTERM stop it cleanly between steps, then by that signal.");
  p.integer("--spheres", o.spheres, "", "number of spheres", 20L, 1000000L)
      .real_list("--contents", o.contents, "%", "bond contents Vb/Vs to test (0: uncemented)", cli::closed_open(0, 100))
      .real_list("--confining", o.confining, "Pa",
                 "confining stresses; each content is tested at each on the one sample (several: the files are "
                 "named <test>_<content>_<P>kPa.csv, for Fig. 18's envelopes)",
                 cli::open_closed(0, 1e9))
      .real("--eb-over-ep", o.eb_over_ep, "", "bond to particle Young's modulus ratio Eb/Ep", cli::positive())
      .real("--sigma-c", o.sigma_c, "Pa", "bond compressive strength", cli::positive())
      .real("--sigma-t", o.sigma_t, "Pa", "bond tensile strength", cli::positive())
      .real("--m0", o.m0, "", "largest bond slenderness Hb/Db bonded (Section 3)", cli::closed(0, 10))
      .real("--w", o.w, "", "half-width of the beta_b distribution (Eq. 16)", cli::closed_open(0, 1))
      .real("--defects", o.defects, "", "fraction of the eligible pairs left without a bond (Section 5)",
            cli::closed_open(0, 1))
      .integer("--seed", o.seed, "", "random seed of the packing and the bond sizes", 0U, 4294967295U)
      .real("--strain", o.strain, "", "axial strain of the shear stage (ln of the height ratio)",
            cli::open_closed(0, 0.9))
      .real("--axial-strain", o.axial_strain, "%",
            "axial strain of the shear stage as the paper's axes, (H0 - H)/H0, at a constant wall speed "
            "(0: --strain instead)",
            cli::closed_open(0, 90))
      .integer("--shear-steps", o.shear_steps, "", "time steps of the shear stage", 1L, 1000000000L)
      .real("--time-step-fraction", o.time_step_fraction, "",
            "time step of the compression and shear stages as a fraction of the critical one (the loading rate "
            "is --strain over --shear-steps steps)",
            cli::open_closed(0, 1))
      .choice("--servo", o.servo,
              "the walls' servo in consolidation and shear (dem::servo): pi, proportional-integral with the "
              "prediction of the pending wall move; proportional: proportional only (gain 0.3, for comparisons)",
              {"pi", "proportional"})
      .choice("--test", o.test,
              "triaxial: drained, lateral walls servoed to --confining; unconfined (Fig. 17): after cementation "
              "at 50 kPa the walls are unloaded to 1 kPa, then the lateral walls retreat (at twice the axial "
              "strain rate, faster where the sample pushes them) and the sample stands free (writes "
              "DIR/unconfined_<content>.csv, volumetric strain nan)",
              {"triaxial", "unconfined"})
      .real_list("--snapshots", o.snapshots, "%",
                 "axial strains at which to write DIR/<test>_<content>_at_<strain>pct_{spheres,bonds}.vtp "
                 "(ParaView) and the sizes of the clusters joined by intact bonds to DIR/clusters_<content>.csv",
                 cli::closed(0, 100))
      .real("--void-ratio", o.void_ratio, "",
            "target void ratio e0 of the sample at 50 kPa, before cementation (within 0.01): the packing friction "
            "is found by bisection over [0, 1], a whole packing per trial (0: --packing-friction instead)",
            cli::closed(0, 3))
      .real("--packing-friction", o.packing_friction, "",
            "friction coefficient between the spheres while the walls pack them (lower: denser); the tests run "
            "at 0.5",
            cli::closed(0, 10), "0.1 (a medium-dense sample), or what --void-ratio finds")
      .real("--unbreakable-from", o.unbreakable_from, "%",
            "axial strain of the shear stage from which no bond breaks any more (Fig. 22); 100: never",
            cli::closed(0, 100))
      .choice("--chi-c-signs", o.chi_c_signs,
              "signs of C2 and C3 in Eq. 10a: printed, exp(C2 m) n^C3, or negative, exp(-C2 m) n^-C3",
              {"printed", "negative"})
      .path("--out", o.out, "output directory (created if missing)")
      .path("--lammps-packing", o.lammps_packing,
            "also write the packed sample (50 kPa, before cementation) as DIR/packing.data and DIR/packing.in for "
            "LAMMPS (integrations/lammps/in.cemented_triaxial)")
      .choice("--profile", o.profile, "yes: each test's cost (time per step, the law's share) on standard error",
              {"no", "yes"})
      .integer("--profile-steps", o.profile_steps, "", "> 0: only compact for this many steps and print the cost",
               0L, 1000000000L);
  if (!p.parse(argc, argv)) return false;
  if (o.void_ratio > 0 && o.packing_friction)
    throw cli::UsageError("--void-ratio and --packing-friction both choose the packing friction: give one");
  const auto once_each = [](const std::vector<double>& list, const char* option, const char* unit) {
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (list[i] == list[j])
          throw cli::UsageError(std::string(option) + ": " + cli::format_number(list[i]) + " " + unit +
                                " is given twice (each once: its files are named by it)");
  };
  once_each(o.contents, "--contents", "%");
  once_each(o.confining, "--confining", "Pa");
  return true;
}

using dem::pi;
constexpr double density = 2650, density_scaling = 1e3;  // quasi-static: masses scaled up (documented)
// Unconfined compression: the stress every wall is unloaded to after cementation, before the axial loading.
constexpr double unconfined_seating = 1e3;

dem::Law make_law(const Options& o, double friction) {
  const bondlaw::ParticleParameters<double> particle({.friction = friction});
  const bondlaw::BondMaterial<double> material({.youngs_modulus = o.eb_over_ep * particle->youngs_modulus,
                                                .compressive_strength = o.sigma_c,
                                                .tensile_strength = o.sigma_t});
  bondlaw::FailureFit<double>::Values fit;
  if (o.chi_c_signs == "negative") fit.C2 = -fit.C2, fit.C3 = -fit.C3;
  return dem::Law(particle, material, bondlaw::FailureFit<double>(fit));
}

// dem::servo's settings.
struct ServoLaw {
  double alpha, integral_steps;
  bool prediction;
};
constexpr ServoLaw pi_servo{dem::servo_alpha, dem::servo_integral_steps, true};
constexpr ServoLaw proportional_servo{0.3, 0, false};  // proportional only: no integral action, no prediction
ServoLaw servo_law(const Options& o) { return o.servo == "pi" ? pi_servo : proportional_servo; }
void servo(Simulation& s, int axis, double target, const ServoLaw& law) {
  dem::servo(s, axis, target, law.alpha, law.integral_steps, law.prediction);
}

// Servo every axis to `stress` until all three agree within 1 % (or the step budget ends).
void consolidate(Simulation& s, double stress, long max_steps, const ServoLaw& law) {
  for (long i = 0; i < max_steps; ++i) {
    cli::check_interrupt();
    for (int axis = 0; axis < 3; ++axis) servo(s, axis, stress, law);
    s.step();
    if (i % 200 == 0 && i > 2000) {
      bool done = true;
      for (int axis = 0; axis < 3; ++axis) done &= std::abs(s.wall_stress(axis) - stress) < 0.01 * stress;
      if (done) break;
    }
  }
  s.wall_velocity_low = s.wall_velocity_high = V{};
}

// Section 3 (bondlaw::cement_pair): every candidate pair of the neighbour
// list draws beta_b from Eq. 16, bonded if m = Hb/Db <= m0, parallel at
// contact, serial across a gap; beta_0 for a bond content by bisection
// (bondlaw::bond_size_for_content). Returns the bond content Vb/Vs.
double cement(Simulation& s, const bondlaw::CementationParameters<double>& c) {
  return s.assign_bonds([&](const dem::Pair& p, double gap) {
           const auto site = bondlaw::cement_pair(c, {p.i, p.j, s.spheres[p.i].radius, s.spheres[p.j].radius, gap});
           return site.bonded ? site.Db : 0.0;
         }) /
         dem::solids_volume(s);
}

// The paper's beta_0 for a content (its Section 4 at w = 0.2, m0 = 0.1), on the dense and loose samples.
std::string paper_beta_0(double content) {
  struct Row {
    double content, dense, loose;
  };
  constexpr Row rows[] = {{0.5, 0.235, 0.244}, {1, 0.29, 0.3}, {2, 0.348, 0.36}, {3, 0.387, 0.4}};
  for (const Row& r : rows)
    if (std::abs(content - r.content) < 1e-9)
      return "paper: " + cli::format_number(r.dense) + " at e0 0.82, " + cli::format_number(r.loose) + " at 0.91";
  return "the paper has 0.5, 1, 2 and 3 %";
}

struct Curve {
  double peak_q = 0, p_at_peak = 0, initial_stiffness = 0, residual_q = 0;
  double residual_p = 0;  // the mean stress at the end: residual_q / residual_p, the critical-state ratio if reached
  std::size_t bonds = 0;  // formed by the cementation
  double energy_relative_residual = 0;  // the shear stage's energy imbalance over the walls' work
};

// Section 3's parameters for `content` [%] on the packed sample (its
// candidate pairs and solids volume): beta_0 by bisection; refused (before
// any test runs) where the content cannot be reached.
bondlaw::CementationParameters<double>::Values cementation_for(const std::vector<bondlaw::CandidatePair<double>>& pairs,
                                                               double solids_volume, const Options& o,
                                                               double content) {
  bondlaw::CementationParameters<double>::Values c{.w = o.w, .m0 = o.m0, .defects = o.defects, .seed = o.seed};
  try {
    c.beta_0 = bondlaw::bond_size_for_content(content / 100, c, pairs, solids_volume);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("--contents " + cli::format_number(content) + ": " + e.what());
  }
  const double achieved =
      100 * bondlaw::bond_content(bondlaw::CementationParameters<double>(c), pairs, solids_volume);
  if (std::abs(achieved - content) > 0.02 * content)
    throw std::runtime_error("bond content " + cli::format_number(content) + " % cannot be reached with m0 = " +
                             cli::format_number(o.m0) + " and w = " + cli::format_number(o.w) + " (" +
                             cli::format_number(achieved) + " % at beta_0 = " + cli::format_number(c.beta_0) + ")");
  return c;
}

// The files of a test are named by its content's exact text: DIR/<test>_<tag>.csv, <tag> = "1.04pct".
std::string content_tag(double content) { return cli::format_number(content) + "pct"; }

// One test of `content` at `confining` on a copy of the packed sample; its files are DIR/<test>_<tag>.csv.
Curve run_content(Simulation s, const Options& o, double content,
                  const bondlaw::CementationParameters<double>::Values& cementation, double confining,
                  const std::string& tag) {
  if (content > 0) {
    // The content cementation_for checked: the same candidate pairs.
    const double achieved = cement(s, bondlaw::CementationParameters<double>(cementation)) * 100;
    std::fprintf(stderr, "  bond content %.2f %%: beta_0 = %.3f (%s), %zu bonds\n", achieved, cementation.beta_0,
                paper_beta_0(content).c_str(), s.bonds.size());
  } else {
    std::fprintf(stderr, "  uncemented\n");
  }
  s.reset_profile();
  s.servo_states = {};  // the servo learns afresh, as in.cemented_triaxial's from the packing
  s.dt = o.time_step_fraction * s.critical_time_step();
  std::fprintf(stderr, "  time step %.17g s\n", s.dt);  // what in.cemented_triaxial takes as -var dt to compare
  const bool unconfined = o.test == "unconfined";
  const double lateral = unconfined ? 0.0 : confining;  // unconfined: the lateral walls push on nothing
  consolidate(s, unconfined ? unconfined_seating : confining, 60000, servo_law(o));
  const double H0 = s.high.z - s.low.z, V0 = s.volume();
  const std::size_t bonds0 = std::max<std::size_t>(1, s.intact_bonds());
  // Axial strain per second: logarithmic (--strain, the walls slow down with H) or engineering (--axial-strain).
  const bool engineering = o.axial_strain > 0;
  const double rate = (engineering ? o.axial_strain / 100 : o.strain) / (double(o.shear_steps) * s.dt);
  cli::OutputFile curve(o.out + "/" + o.test + "_" + tag + ".csv");
  // breakage_rate: d(broken fraction)/d(axial strain), dilation_rate: -d(volumetric)/d(axial strain), both
  // over the rows (Figs. 20, 21). sigma_x, sigma_y, sigma_z: the mean stress on each axis's two walls
  // (compression positive; x and y the lateral walls, z the axial ones), appended so the earlier columns keep
  // their indices.
  curve.print("axial_strain,q_kPa,volumetric_strain,broken_bond_fraction,boundary_work_J,elastic_J,sliding_J,"
              "rolling_J,twisting_J,damping_J,kinetic_J,released_J,relative_residual,breakage_rate,dilation_rate,"
              "sigma_x_kPa,sigma_y_kPa,sigma_z_kPa\n");
  double last_ea = 0, last_ev = 0, last_broken = 0;
  bool made_unbreakable = false;
  const long progress_every = std::max(1L, o.shear_steps / 5);
  std::vector<double> snapshots = o.snapshots;  // still to write, in increasing strain
  std::sort(snapshots.begin(), snapshots.end());
  std::unique_ptr<cli::OutputFile> clusters, sizes;
  if (snapshots.empty()) {  // none this run: an earlier run's must not pass for this one's
    for (const char* name : {"/clusters_", "/bond_sizes_"}) {
      const std::string path = o.out + name + tag + ".csv";
      if (std::filesystem::is_regular_file(std::filesystem::symlink_status(path))) std::filesystem::remove(path);
    }
  } else {
    clusters = std::make_unique<cli::OutputFile>(o.out + "/clusters_" + tag + ".csv");
    clusters->print("axial_strain_percent,cluster_size,clusters\n");
    sizes = std::make_unique<cli::OutputFile>(o.out + "/bond_sizes_" + tag + ".csv");  // Fig. 15c
    sizes->print("axial_strain_percent,beta_b\n");
  }
  Curve c;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i <= o.shear_steps; ++i) {
    cli::check_interrupt();
    servo(s, 0, lateral, servo_law(o));
    servo(s, 1, lateral, servo_law(o));
    if (unconfined) {  // the lateral walls retreat at twice the axial rate at least: the sample stands free
      const V width = s.high - s.low;
      s.wall_velocity_low.x = std::min(s.wall_velocity_low.x, -rate * width.x);
      s.wall_velocity_high.x = std::max(s.wall_velocity_high.x, rate * width.x);
      s.wall_velocity_low.y = std::min(s.wall_velocity_low.y, -rate * width.y);
      s.wall_velocity_high.y = std::max(s.wall_velocity_high.y, rate * width.y);
    }
    const double H = s.high.z - s.low.z;
    s.wall_velocity_low.z = 0.5 * rate * (engineering ? H0 : H);
    s.wall_velocity_high.z = -0.5 * rate * (engineering ? H0 : H);
    s.axial_strain_now = (H0 - H) / H0;
    if (!made_unbreakable && 100 * s.axial_strain_now >= o.unbreakable_from) {  // Fig. 22's experiment
      s.make_bonds_unbreakable();
      made_unbreakable = true;
      std::fprintf(stderr, "    every bond unbreakable from %.2f %% strain\n", 100 * s.axial_strain_now);
    }
    const bool row = i % 200 == 0 || i == o.shear_steps;
    s.step(row);  // row: the energies held are measured too
    if (i == 0) s.start_energy_budget();
    if (row) {
      const double ea = (H0 - (s.high.z - s.low.z)) / H0;
      const double q = s.wall_stress(2) - 0.5 * (s.wall_stress(0) + s.wall_stress(1));
      // Unconfined: the walls no longer bound the sample, so its volume is not measured (nan).
      const double ev = unconfined ? std::numeric_limits<double>::quiet_NaN() : (V0 - s.volume()) / V0;
      const double broken = s.bonds.empty() ? 0.0 : 1.0 - double(s.intact_bonds()) / double(bonds0);
      const dem::EnergyBudget e = s.energy();
      const double dea = i > 0 ? ea - last_ea : 0.0;  // the first row: no rate yet
      const double breakage_rate = dea > 0 ? (broken - last_broken) / dea : 0.0;
      const double dilation_rate = dea > 0 ? -(ev - last_ev) / dea : (unconfined ? ev : 0.0);  // nan unconfined
      last_ea = ea, last_ev = ev, last_broken = broken;
      curve.print("%.6f,%.4f,%.6f,%.5f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.3e,%.5g,%.5g,%.4f,%.4f,%.4f\n", ea,
                  q / 1e3, ev, broken, e.boundary_work, e.elastic, e.sliding, e.rolling, e.twisting, e.damping,
                  e.kinetic, e.released, e.residual(), breakage_rate, dilation_rate, s.wall_stress(0) / 1e3,
                  s.wall_stress(1) / 1e3, s.wall_stress(2) / 1e3);
      while (!snapshots.empty() && 100 * ea >= snapshots.front()) {  // Fig. 11: clusters; pictures of the bonds
        const std::vector<int> cluster = dem::bond_clusters(s);
        for (const auto& [size, count] : dem::cluster_size_histogram(cluster))
          clusters->print("%g,%zu,%zu\n", snapshots.front(), size, count);
        dem::write_vtk(o.out + "/" + o.test + "_" + tag + "_at_" + cli::format_number(snapshots.front()) + "pct", s,
                       cluster);
        for (const double beta_b : dem::intact_bond_size_ratios(s))
          sizes->print("%g,%.6f\n", snapshots.front(), beta_b);
        snapshots.erase(snapshots.begin());
      }
      if (q > c.peak_q) {  // the peak and its mean stress p (Fig. 18's envelopes)
        c.peak_q = q;
        c.p_at_peak = (s.wall_stress(0) + s.wall_stress(1) + s.wall_stress(2)) / 3;
      }
      if (ea > 0.002 && c.initial_stiffness == 0) c.initial_stiffness = q / ea;
      c.residual_q = q;
      c.residual_p = (s.wall_stress(0) + s.wall_stress(1) + s.wall_stress(2)) / 3;
    }
    if (i > 0 && i % progress_every == 0) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "    strain %.1f %%, %.0f steps/s, %.0f s left\n", 100 * s.axial_strain_now, double(i) / elapsed,
                  elapsed * double(o.shear_steps - i) / double(i));
    }
  }
  curve.close();
  if (clusters) clusters->close();
  if (sizes) sizes->close();
  const dem::EnergyBudget e = s.energy();
  c.bonds = s.bonds.size();
  c.energy_relative_residual = e.residual();
  std::fprintf(stderr,
               "  energy [J]: boundary=%.6e elastic=%.6e sliding=%.6e rolling=%.6e twisting=%.6e damping=%.6e "
               "kinetic=%.6e released=%.6e; relative_residual=%.3e (of the boundary work)\n",
               e.boundary_work, e.elastic, e.sliding, e.rolling, e.twisting, e.damping, e.kinetic, e.released,
               e.residual());
  cli::OutputFile breakage(o.out + "/breakage_" + tag + ".csv");
  breakage.print("mode,type,fn,fs2,fr2,ft2,axial_strain,released_J\n");
  for (const auto& b : s.breakages)
    breakage.print("%s,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6e\n", bondlaw::to_string(b.mode), bondlaw::to_string(b.kind),
                   b.fn, b.fs2, b.fr2, b.ft2, b.axial_strain, b.released_energy);
  breakage.close();
  if (o.profile != "yes") return c;
  const double total = s.seconds_neighbours + s.seconds_law + s.seconds_walls_integration;
  // Side by side: the whole step per contact against the law's own scalar step on the same contacts.
  const double whole = total / double(s.contact_steps), law_alone = s.scalar_law_seconds_per_contact();
  std::fprintf(stderr, "  profile: %.1f us per step, %.2e contact-steps/s; law %.0f %%, neighbour search %.0f %%, walls and "
              "integration %.0f %%; whole step %.1f ns per contact, the law's scalar step alone %.1f ns (ratio %.2f)\n",
              1e6 * total / double(s.steps_taken()), double(s.contact_steps) / total, 100 * s.seconds_law / total,
              100 * s.seconds_neighbours / total, 100 * s.seconds_walls_integration / total, 1e9 * whole,
              1e9 * law_alone, whole / law_alone);
  return c;
}

// The loose random packing of the seed, `friction` between the spheres, its time step set.
Simulation loose_sample(const Options& o, double friction) {
  std::mt19937_64 rng(o.seed);
  Simulation s = dem::loose_packing(make_law(o, friction), int(o.spheres), density_scaling * density, rng);
  s.dt = 0.2 * s.critical_time_step();
  return s;
}

// The sample: the loose packing compacted by the walls with `friction`
// between the spheres (lower: denser), consolidated at 50 kPa, then given
// the tests' friction 0.5 at the same stress. The servo here is the
// proportional one: how fast the walls close in sets the void ratio (with
// the integral action they close faster and leave a looser sample, e 0.93
// against 0.77 at 2000 spheres), and the samples keep the void ratios the
// studies were made with.
Simulation pack(const Options& o, double friction) {
  Simulation s = loose_sample(o, friction);
  dem::compact(s, 0.5, 400000, cli::check_interrupt);
  consolidate(s, 50e3, 100000, proportional_servo);
  s.law_ = make_law(o, 0.5);
  consolidate(s, 50e3, 20000, proportional_servo);
  return s;
}

double void_ratio_of(const Simulation& s) { return 1 / dem::solid_fraction(s) - 1; }

// --void-ratio: the packing friction by bisection (the void ratio grows
// with it), a whole packing per trial, until the void ratio is within 0.005
// of the target (12 trials at most; the closest within 0.01 is kept).
Simulation pack_to_void_ratio(const Options& o) {
  constexpr double tolerance = 0.005, accepted = 0.01;
  const double target = o.void_ratio;
  const auto trial = [&](double friction) {
    Simulation s = pack(o, friction);
    std::fprintf(stderr, "  packing friction %.4f: void ratio %.4f\n", friction, void_ratio_of(s));
    return s;
  };
  double low = 0, high = 1;
  Simulation best = trial(low);
  if (void_ratio_of(best) >= target - accepted) {
    if (void_ratio_of(best) <= target + accepted) return best;
    throw std::runtime_error("--void-ratio " + cli::format_number(target) + ": the densest sample of " +
                             std::to_string(o.spheres) + " spheres this procedure makes (packing friction 0) has e = " +
                             cli::format_number(void_ratio_of(best)));
  }
  Simulation loose = trial(high);
  if (void_ratio_of(loose) < target - accepted)
    throw std::runtime_error("--void-ratio " + cli::format_number(target) + ": the loosest sample of " +
                             std::to_string(o.spheres) + " spheres this procedure makes (packing friction 1) has e = " +
                             cli::format_number(void_ratio_of(loose)));
  if (std::abs(void_ratio_of(loose) - target) < std::abs(void_ratio_of(best) - target)) best = loose;
  for (int i = 0; i < 12 && std::abs(void_ratio_of(best) - target) > tolerance; ++i) {
    const double friction = 0.5 * (low + high);
    Simulation s = trial(friction);
    (void_ratio_of(s) < target ? low : high) = friction;
    if (std::abs(void_ratio_of(s) - target) < std::abs(void_ratio_of(best) - target)) best = std::move(s);
  }
  if (std::abs(void_ratio_of(best) - target) > accepted)
    throw std::runtime_error("--void-ratio " + cli::format_number(target) + ": the closest of 14 packings has e = " +
                             cli::format_number(void_ratio_of(best)));
  return best;
}

// --lammps-packing: the sample as in.cemented_triaxial reads it (integrations/lammps/README.md):
// DIR/packing.data (sphere i is atom i + 1; room for 16 bonds per atom) and DIR/packing.in (the walls,
// pair granular's coefficients from Table 1 at the mean radius, a time step for the uncemented packing).
void write_lammps_packing(const Simulation& s, const Options& o) {
  cli::OutputFile data(o.lammps_packing + "/packing.data");
  data.print("packed sample by bondlaw cemented_triaxial: %ld spheres, seed %u, void ratio %.4f, at 50 kPa\n\n",
             o.spheres, o.seed, void_ratio_of(s));
  data.print("%zu atoms\n0 bonds\n1 atom types\n1 bond types\n16 extra bond per atom\n\n", s.spheres.size());
  dem::print_lammps_box(data, s);
  dem::print_lammps_atoms(data, s, density_scaling * density);
  data.close();
  cli::OutputFile in(o.lammps_packing + "/packing.in");
  in.print("# written by cemented_triaxial --lammps-packing: include after read_data\n");
  in.print("variable xlo equal %.17g\nvariable xhi equal %.17g\n", s.low.x, s.high.x);
  in.print("variable ylo equal %.17g\nvariable yhi equal %.17g\n", s.low.y, s.high.y);
  in.print("variable zlo equal %.17g\nvariable zhi equal %.17g\n", s.low.z, s.high.z);
  in.print("variable packing_dt equal %.17g\n", o.time_step_fraction * s.critical_time_step());
  in.print("variable youngs equal %.17g\n", s.law_.particle()->youngs_modulus);
  in.print("variable skin equal %.17g\n", s.skin);
  dem::print_pair_granular_variables(in, s);
  in.close();
  std::fprintf(stderr, "LAMMPS packing written to %s/packing.data and %s/packing.in\n", o.lammps_packing.c_str(),
              o.lammps_packing.c_str());
}

int run(const Options& o) {
  cli::require_writable_directory(o.out);
  if (!o.lammps_packing.empty()) cli::require_writable_directory(o.lammps_packing);
  if (o.test == "unconfined")
    std::fprintf(stderr, "cemented_triaxial: %ld spheres, unconfined compression, Eb/Ep = %g, sigma_c = %g MPa, "
                "sigma_t = %g MPa\n",
                o.spheres, o.eb_over_ep, o.sigma_c / 1e6, o.sigma_t / 1e6);
  else {
    std::string pressures;
    for (const double p : o.confining) {
      if (!pressures.empty()) pressures += ", ";
      pressures += cli::format_number(p / 1e3);
    }
    std::fprintf(stderr, "cemented_triaxial: %ld spheres, confining %s kPa, Eb/Ep = %g, sigma_c = %g MPa, sigma_t = %g MPa\n",
                o.spheres, pressures.c_str(), o.eb_over_ep, o.sigma_c / 1e6, o.sigma_t / 1e6);
  }
  if (o.profile_steps > 0) {  // the cost of a step at this size, nothing else
    Simulation s = loose_sample(o, 0.1);
    dem::compact(s, 1.0, o.profile_steps, cli::check_interrupt);
    const double total = s.seconds_neighbours + s.seconds_law + s.seconds_walls_integration;
    std::printf("profile over %ld compaction steps: %.1f us per step, %zu pairs, %.2e contact-steps/s; law %.0f %%, "
                "neighbour search %.0f %%, walls and integration %.0f %%\n",
                o.profile_steps, 1e6 * total / double(s.steps_taken()), s.pairs.size(), double(s.contact_steps) / total,
                100 * s.seconds_law / total, 100 * s.seconds_neighbours / total, 100 * s.seconds_walls_integration / total);
    return 0;
  }
  // Friction 0.1 while packing (the default): a medium-dense sample; --void-ratio chooses it.
  const Simulation s = o.void_ratio > 0 ? pack_to_void_ratio(o) : pack(o, o.packing_friction.value_or(0.1));
  std::fprintf(stderr, "packed at %.1f kPa: void ratio %.3f (paper: 0.82 dense, 0.91 loose)\n",
              (s.wall_stress(0) + s.wall_stress(1) + s.wall_stress(2)) / 3e3, void_ratio_of(s));
  if (!o.lammps_packing.empty()) write_lammps_packing(s, o);
  // Every content's cementation settled before the first test runs (an unreachable one stops here).
  const bool cemented = std::any_of(o.contents.begin(), o.contents.end(), [](double c) { return c > 0; });
  const std::vector<bondlaw::CandidatePair<double>> pairs =  // one neighbour list for every content
      cemented ? dem::candidate_pairs(s) : std::vector<bondlaw::CandidatePair<double>>{};
  std::vector<bondlaw::CementationParameters<double>::Values> cementations;
  for (const double content : o.contents)
    cementations.push_back(content > 0 ? cementation_for(pairs, dem::solids_volume(s), o, content)
                                       : bondlaw::CementationParameters<double>::Values{});
  // The same rows with what the plots label them by (tools/triaxial_plots.gp reads it).
  cli::OutputFile summary(o.out + "/summary.csv");
  // file_tag: the test's files are DIR/<test>_<file_tag>.csv and DIR/breakage_<file_tag>.csv; final_q_over_p:
  // the stress ratio at the end of the shear stage (the sand's critical-state ratio when it has reached it).
  summary.print("test,content_percent,confining_kPa,void_ratio,spheres,peak_q_kPa,initial_stiffness_MPa,final_q_kPa,"
                "p_at_peak_kPa,file_tag,final_q_over_p,bonds,energy_relative_residual\n");
  std::string results;  // the table on standard output, after every test (their progress: standard error)
  char row[256];
  const double void_ratio = void_ratio_of(s);
  const bool unconfined = o.test == "unconfined";
  // Unconfined: one test per content (no confining stress); several pressures: the pressure in the names.
  const std::vector<double> pressures = unconfined ? std::vector<double>{0.0} : o.confining;
  for (const double confining : pressures) {
    if (pressures.size() > 1) std::fprintf(stderr, "confining %g kPa\n", confining / 1e3);
    for (std::size_t k = 0; k < o.contents.size(); ++k) {
      const double content = o.contents[k];
      std::string tag = content_tag(content);
      if (pressures.size() > 1) {
        tag += '_';
        tag += cli::format_number(confining / 1e3);
        tag += "kPa";
      }
      const Curve c = run_content(s, o, content, cementations[k], confining, tag);
      const double final_ratio =  // nan where nothing bears on the walls any more
          c.residual_p > 0 ? c.residual_q / c.residual_p : std::numeric_limits<double>::quiet_NaN();
      std::snprintf(row, sizeof row, "%.2f,%.2f,%.2f,%.2f,%.2f,%.3f,%g,%zu,%.2e\n", content, c.peak_q / 1e3,
                    c.initial_stiffness / 1e6, c.residual_q / 1e3, c.p_at_peak / 1e3, final_ratio, confining / 1e3,
                    c.bonds, c.energy_relative_residual);
      results += row;
      summary.print("%s,%s,%g,%.4f,%ld,%.2f,%.2f,%.2f,%.2f,%s,%.4f,%zu,%.3e\n", o.test.c_str(),
                    cli::format_number(content).c_str(), confining / 1e3,
                    void_ratio, o.spheres, c.peak_q / 1e3, c.initial_stiffness / 1e6, c.residual_q / 1e3,
                    c.p_at_peak / 1e3, tag.c_str(), final_ratio, c.bonds, c.energy_relative_residual);
    }
  }
  summary.close();
  std::printf("content_percent,peak_q_kPa,initial_stiffness_MPa,final_q_kPa,p_at_peak_kPa,final_q_over_p,"
              "confining_kPa,bonds,energy_relative_residual\n%s",
              results.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::stop_cleanly_on_interrupt();  // every long loop calls cli::check_interrupt()
  return cli::run_program("cemented_triaxial", [&] {
    Options o;
    return parse(argc, argv, o) ? run(o) : 0;
  });
}
