// make_sample: a cemented sample for LAMMPS, made with the project's own
// reference integrator (examples/dem): a loose random packing of N spheres
// compacted by the walls, then bonds assigned as in Section 3 by the
// library's bondlaw::cement_pair (beta_b from Eq. 16, slenderness limit m0;
// parallel at contact, serial across a gap; defects; beta_0 by bisection for
// a bond content with --content).
// Writes, into --out DIR:
//   sample.data      LAMMPS data file (atom_style hybrid sphere bond), one bond type
//   packing.data     the same spheres without bonds (room for 16 per atom): for bondlaw/cement
//   sample.geometry  atom1 atom2 Db Hb, one line per bond (bond_style bondlaw geometry)
//   sample.in        variables for the deck: time step, pair granular coefficients
//                    mapped from Table 1 at the mean radius, box and layer heights
//
// make_sample [--spheres N] [--seed S] [--beta0 B | --content C] [--w W] [--m0 M] [--defects F] [--out DIR]
//             (--help: all, with ranges)
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "cli/options.hpp"
#include "cli/output.hpp"
#include "dem/dem.hpp"
#include "dem/lammps_data.hpp"
#include "dem/sample.hpp"

namespace {

struct Options {
  long spheres = 300;
  unsigned seed = 3;
  double beta0 = 0.29, content = 0, w = 0.2, m0 = 0.1, defects = 0;
  std::string out = ".";
};

// Returns false after --help.
bool parse(int argc, char **argv, Options &o) {
  cli::OptionParser p("make_sample",
                      "A cemented sample for LAMMPS made on the reference integrator: writes DIR/sample.data, "
                      "DIR/sample.geometry\nand DIR/sample.in (see integrations/lammps/README.md).");
  p.integer("--spheres", o.spheres, "", "number of spheres", 20L, 1000000L)
      .integer("--seed", o.seed, "", "random seed of the packing and the bond sizes", 0U, 4294967295U)
      .real("--beta0", o.beta0, "", "mean bond size ratio beta_0 (Eq. 16)", cli::open_closed(0, 1))
      .real("--content", o.content, "%",
            "bond content Vb/Vs to reach by choosing beta_0 (bisection); 0: --beta0 as given",
            cli::closed_open(0, 100))
      .real("--w", o.w, "", "half-width of the beta_b distribution (Eq. 16)", cli::closed_open(0, 1))
      .real("--m0", o.m0, "", "largest bond slenderness Hb/Db bonded (Section 3)", cli::closed(0, 10))
      .real("--defects", o.defects, "", "fraction of the eligible pairs left without a bond (Section 5)",
            cli::closed_open(0, 1))
      .path("--out", o.out, "output directory (created if missing)");
  return p.parse(argc, argv);
}

int run(const Options &o) {
  cli::require_writable_directory(o.out);  // before the minutes of packing
  // Section 3 (bondlaw::cement_pair; checked here, before the packing): each pair's draw from the seed and its
  // two spheres.
  // With --content, beta_0 is found after the packing (a mid-range value stands in for the check).
  bondlaw::CementationParameters<double>::Values values{
      .beta_0 = o.content > 0 ? 0.5 : o.beta0, .w = o.w, .m0 = o.m0, .defects = o.defects, .seed = o.seed};
  bondlaw::CementationParameters<double> cementation(values);
  constexpr double density = 2650e3;  // quartz x 1e3: quasi-static mass scaling, as in cemented_triaxial
  std::mt19937_64 rng(o.seed);
  const bondlaw::ParticleParameters<double> packing({.friction = 0.1});
  dem::Simulation sim = dem::loose_packing(dem::Law(packing), int(o.spheres), density, rng);
  sim.dt = 0.2 * sim.critical_time_step();
  dem::compact(sim, 0.6, 400000);  // just past jamming at friction 0.1: most neighbours touch
  for (int i = 0; i < 20000; ++i) {  // servo the walls to a light 10 kPa: the sample is nearly unloaded when freed
    for (int axis = 0; axis < 3; ++axis) dem::servo(sim, axis, 10e3);
    sim.step();
  }
  sim.wall_velocity_low = sim.wall_velocity_high = dem::V{};
  sim.law_ = dem::Law{};  // the paper's basic set from here on (friction 0.5), as bond_style bondlaw's defaults

  if (o.content > 0) {
    values.beta_0 =
        bondlaw::bond_size_for_content(o.content / 100, values, dem::candidate_pairs(sim), dem::solids_volume(sim));
    cementation = bondlaw::CementationParameters<double>(values);
  }

  // Bonds: every neighbour-list pair whose drawn Db gives m = Hb/Db within [0, m0].
  struct BondLine {
    std::size_t i, j;
    double Db, Hb;
  };
  std::vector<BondLine> bonds;
  sim.assign_bonds([&](const dem::Pair &p, double gap) {
    const auto site =
        bondlaw::cement_pair(cementation, {p.i, p.j, sim.spheres[p.i].radius, sim.spheres[p.j].radius, gap});
    if (!site.bonded) return 0.0;
    bonds.push_back({p.i, p.j, site.Db, site.Hb});
    return site.Db;
  });

  const double R = sim.mean_radius();
  const auto print_atoms = [&](cli::OutputFile &file) { dem::print_lammps_atoms(file, sim, density); };
  const auto print_box = [&](cli::OutputFile &file) { dem::print_lammps_box(file, sim); };
  cli::OutputFile data(o.out + "/sample.data");
  data.print("cemented sample by bondlaw make_sample: %ld spheres, %zu bonds, seed %u\n\n", o.spheres, bonds.size(),
             o.seed);
  data.print("%zu atoms\n%zu bonds\n1 atom types\n1 bond types\n\n", sim.spheres.size(), bonds.size());
  print_box(data);
  print_atoms(data);
  data.print("\nBonds\n\n");
  for (std::size_t n = 0; n < bonds.size(); ++n) data.print("%zu 1 %zu %zu\n", n + 1, bonds[n].i + 1, bonds[n].j + 1);
  data.close();

  // The packing alone (sphere i is atom i + 1, as above), for bondlaw/cement in LAMMPS.
  cli::OutputFile packing_data(o.out + "/packing.data");
  packing_data.print("uncemented packing by bondlaw make_sample: %ld spheres, seed %u\n\n", o.spheres, o.seed);
  packing_data.print("%zu atoms\n0 bonds\n1 atom types\n1 bond types\n16 extra bond per atom\n\n",
                     sim.spheres.size());
  print_box(packing_data);
  print_atoms(packing_data);
  packing_data.close();

  cli::OutputFile geometry(o.out + "/sample.geometry");
  geometry.print("# atom1 atom2 Db Hb [m]\n");
  for (const BondLine &b : bonds) geometry.print("%zu %zu %.17g %.17g\n", b.i + 1, b.j + 1, b.Db, b.Hb);
  geometry.close();

  cli::OutputFile in(o.out + "/sample.in");
  in.print("# written by make_sample: include after read_data\n");
  in.print("variable dt equal %.17g\n", 0.2 * sim.critical_time_step());
  dem::print_pair_granular_variables(in, sim);
  in.print("variable bottom equal %.17g\nvariable top equal %.17g\n", sim.low.z + 2 * R, sim.high.z - 2 * R);
  in.print("variable area equal %.17g\nvariable height equal %.17g\n",
           (sim.high.x - sim.low.x) * (sim.high.y - sim.low.y), sim.high.z - sim.low.z);
  in.close();
  std::printf("%ld spheres, %zu bonds, beta_0 = %.17g (void ratio %.3f) in %s\n", o.spheres, bonds.size(),
              values.beta_0, 1 / dem::solid_fraction(sim) - 1, o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char **argv) {
  return cli::run_program("make_sample", [&] {
    Options o;
    return parse(argc, argv, o) ? run(o) : 0;
  });
}
