// Prints the Table 1 and Table 2 constants of the paper's basic parameter set
// (Section 4.1) for one pair of equal spheres: a parallel bond (Hb = 0) and a
// serial bond (Hb = 0.05 Db).
//
// Usage: bond_properties [--radius R] [--beta-b B]   (--help: ranges and defaults)
#include <bondlaw/bondlaw.hpp>
#include <algorithm>
#include <cstdio>

#include "cli/options.hpp"
#include "cli/output.hpp"

namespace {

// One bond of the basic set: Eqs. 3-10 for the bond alone, and the law's
// constants (a serial bond's springs in series with Table 1, Fig. 3b).
void print_bond(const char* title, double R, double Db, double Hb) {
  const bondlaw::ContactLaw<double> law;  // Section 4.1 defaults
  const auto& mat = law.material().values();
  const auto& fit = law.fit();
  const double Ds = bondlaw::bond_particle_diameter(R), m = bondlaw::slenderness_ratio(Hb, Db);
  const double n = bondlaw::size_ratio(Ds, Db);
  const double Kn = bondlaw::bond_normal_stiffness(mat.youngs_modulus, Db, std::max(m, mat.min_slenderness), n);
  const double Kr = bondlaw::bond_rolling_stiffness(mat.youngs_modulus, Db, m, n);
  const auto bond = law.make_bond(R, R, Db, Hb);
  const double Rnc = bond.strength.Rnc, Rnt = bond.strength.Rnt;
  const double fn_peak = 0.5;
  std::printf("\n%s: Db = %.4g m, Hb = %.4g m, m = %.4g, n = %.4g\n", title, Db, Hb, m, n);
  std::printf("  Kn,b  = %.6g N/m      (Eq. 3)\n", Kn);
  std::printf("  Ks,b  = %.6g N/m      (Eq. 4)\n", bondlaw::bond_tangential_stiffness(Kn, mat.poisson_ratio));
  std::printf("  Kr,b  = %.6g N m/rad  (Eq. 7)\n", Kr);
  std::printf("  Kt,b  = %.6g N m/rad  (Eq. 8)\n", bondlaw::bond_twisting_stiffness(Kr, mat.poisson_ratio));
  if (bond.kind == bondlaw::BondKind::serial)
    std::printf("  in series with Table 1 (Fig. 3b): Kn = %.6g N/m, Ks = %.6g N/m, Kr = %.6g, Kt = %.6g N m/rad\n",
                bond.normal_stiffness, bond.shear_stiffness, bond.rolling_stiffness, bond.twisting_stiffness);
  std::printf("  Rnc   = %.6g N        (Eq. 9a, chi_c = %.4g)\n", Rnc,
              bondlaw::compression_geometry_factor(m, std::max(n, 1.0), fit->C1, fit->C2, fit->C3));
  std::printf("  Rnt   = %.6g N        (Eq. 9b)\n", Rnt);
  std::printf("  at fn = %.2f: Rs = %.6g N, Rr = %.6g N m, Rt = %.6g N m  (Eqs. 11-12)\n", fn_peak,
              bondlaw::shear_bond_strength(fit->shear(fn_peak), Rnc, Rnt),
              bondlaw::rolling_bond_strength(fit->rolling(fn_peak), Rnc, Rnt, Db),
              bondlaw::twisting_bond_strength(fit->twisting(fn_peak), Rnc, Rnt, Db));
  std::printf("  bond volume = %.6g m^3\n", bondlaw::bond_volume(Db, Hb, Ds));
}

int print_constants(double radius, double beta_b) {
  const bondlaw::ParticleParameters<double> particle;  // Section 4.1 defaults
  const bondlaw::BondMaterial<double> material;
  const bondlaw::FailureFit<double> fit;

  const double R = bondlaw::harmonic_mean_radius(radius, radius);
  const double Kn_p = bondlaw::particle_normal_stiffness(particle->youngs_modulus, R);
  const double Ks_p = bondlaw::particle_tangential_stiffness(Kn_p, particle->stiffness_ratio);
  const double Rc = bondlaw::contact_radius(particle->contact_size_factor, R);
  std::printf("bondlaw %d.%d.%d: basic parameter set of Shen, Jiang & Thornton (2016), Section 4.1\n",
              BONDLAW_VERSION_MAJOR, BONDLAW_VERSION_MINOR, BONDLAW_VERSION_PATCH);
  std::printf("spheres: R1 = R2 = %.4g m; Ep = %.3g Pa, xi = %g, mu = %g, beta_c = %g, f_c = %g\n", radius,
              particle->youngs_modulus, particle->stiffness_ratio, particle->friction,
              particle->contact_size_factor, particle->crushing_factor);
  std::printf("bond: Eb = %.3g Pa, nu_b = %g, sigma_c = %.3g Pa, sigma_t = %.3g Pa, beta_b = %g, min m = %g\n",
              material->youngs_modulus, material->poisson_ratio, material->compressive_strength,
              material->tensile_strength, beta_b, material->min_slenderness);
  std::printf("\nunbonded contact (Table 1): Rc = %.4g m\n", Rc);
  std::printf("  Kn,p = %.6g N/m, Ks,p = %.6g N/m, Kr,p = %.6g N m/rad, Kt,p = %.6g N m/rad\n", Kn_p, Ks_p,
              bondlaw::particle_rolling_stiffness(Kn_p, Rc), bondlaw::particle_twisting_stiffness(Ks_p, Rc));

  const double Db = bondlaw::bond_diameter(beta_b, bondlaw::bond_particle_diameter(R));
  print_bond("parallel bond", radius, Db, 0.0);
  print_bond("serial bond", radius, Db, 0.05 * Db);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run_program("bond_properties", [&] {
    double radius = 1e-4, beta_b = 0.29;
    cli::OptionParser p("bond_properties",
                        "Prints the Table 1 and Table 2 constants of the paper's basic parameter set for a pair of "
                        "equal spheres.");
    p.real("--radius", radius, "m", "sphere radius R", cli::positive())
        .real("--beta-b", beta_b, "", "bond size ratio beta_b = Db/Ds (Eq. 15)", cli::open_closed(0, 1));
    return p.parse(argc, argv) ? print_constants(radius, beta_b) : 0;
  });
}
