// A reference-integrator sample as LAMMPS input: the data file's box and
// atoms, and Table 1 mapped onto pair granular (integrations/lammps/README.md).
// Shared by make_sample and cemented_triaxial --lammps-packing.
#pragma once

#include <cstddef>

#include "../cli/output.hpp"
#include "dem.hpp"

namespace dem {

// LAMMPS fixed boundaries hold every sphere: the walls' box padded by 4 mean radii.
inline void print_lammps_box(cli::OutputFile& file, const Simulation& s) {
  const double pad = 4 * s.mean_radius();
  file.print("%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", s.low.x - pad, s.high.x + pad,
             s.low.y - pad, s.high.y + pad, s.low.z - pad, s.high.z + pad);
}

// atom_style hybrid sphere bond: sphere i is atom i + 1, type 1, molecule 1, at `density` [kg/m^3].
inline void print_lammps_atoms(cli::OutputFile& file, const Simulation& s, double density) {
  file.print("Atoms # hybrid\n\n");
  for (std::size_t i = 0; i < s.spheres.size(); ++i) {
    const Sphere& p = s.spheres[i];
    file.print("%zu 1 %.17g %.17g %.17g %.17g %.17g 1\n", i + 1, p.x.x, p.x.y, p.x.z, 2 * p.radius, density);
  }
}

// Table 1 at the mean radius as pair granular's coefficients (LAMMPS variables kn kt k_roll mu_roll k_twist
// mu_twist; the deck's pair_coeff uses them with the friction mu).
inline void print_pair_granular_variables(cli::OutputFile& file, const Simulation& s) {
  const double R = s.mean_radius();
  const auto& pp = s.law_.particle().values();
  const double kn = bondlaw::particle_normal_stiffness(pp.youngs_modulus, R), kt = kn / pp.stiffness_ratio;
  const double Rc = bondlaw::contact_radius(pp.contact_size_factor, R);
  // pair granular's rolling spring acts on R_eff (dtheta) with R_eff = R/2 for equal spheres, and its
  // torque is R_eff times the rolling force: k_roll = Kr,p / R_eff^2, mu_roll = (0.25 f_c Rc) / R_eff.
  const double R_eff = R / 2, k_roll = bondlaw::particle_rolling_stiffness(kn, Rc) / (R_eff * R_eff);
  const double mu_roll = 0.25 * pp.crushing_factor * Rc / R_eff;
  const double k_twist = bondlaw::particle_twisting_stiffness(kt, Rc), mu_twist = 0.65 * pp.friction * Rc;
  file.print("variable kn equal %.17g\nvariable kt equal %.17g\n", kn, kt);
  file.print("variable k_roll equal %.17g\nvariable mu_roll equal %.17g\n", k_roll, mu_roll);
  file.print("variable k_twist equal %.17g\nvariable mu_twist equal %.17g\n", k_twist, mu_twist);
}

}  // namespace dem
