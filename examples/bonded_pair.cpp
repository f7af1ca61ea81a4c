// Drives one bonded pair of equal spheres along an imposed relative motion
// until the bond breaks; prints the load history as CSV and a final line
//   broken mode=<tension|compression|coupled> at=<displacement m | rotation rad> fn= fs2= fr2= ft2=
//
// bonded_pair --bond serial|parallel
//             --path tension|compression|shear|rolling|twisting|shear+rolling|shear+twisting
//             [--radius R] [--beta-b B] [--gap Hb] [--eb-over-ep X] [--sigma-c S] [--sigma-t S]
//             [--normal-force F] [--steps N] [--increment X] [--csv FILE]
//
// Defaults: the paper's basic set, R = 1e-4 m, beta_b = 0.29, gap 0 (parallel)
// or 0.05 Db (serial), no normal force. `at` is the imposed normal
// displacement (tension, compression), shear displacement (shear and the
// combined paths, which turn by 2/Db rad per metre of shear) or rotation
// (rolling, twisting). The imposed increment is the hand estimate of the
// breaking value divided by --steps (default 2000), so breakage comes after
// about that many steps wherever it really is. --increment imposes X per step
// instead (tests use it to keep breakage away from a step boundary).
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

#include "dem/options.hpp"

namespace {

using V = bondlaw::Vec3<double>;

struct Options {
  std::string bond = "parallel", path = "shear", csv;
  double radius = 1e-4, beta_b = 0.29, gap = -1, eb_over_ep = 0.05, sigma_c = 80e6, sigma_t = 7e6, normal_force = 0;
  long steps = 2000;
  double increment = 0;  // 0: the hand estimate / steps
};

Options parse(int argc, char** argv) {
  Options o;
  dem::parse_option_pairs(argc, argv, [&o](const std::string& a, const std::string& v) {
    if (a == "--bond") o.bond = v;
    else if (a == "--path") o.path = v;
    else if (a == "--csv") o.csv = v;
    else if (a == "--radius") o.radius = std::stod(v);
    else if (a == "--beta-b") o.beta_b = std::stod(v);
    else if (a == "--gap") o.gap = std::stod(v);
    else if (a == "--eb-over-ep") o.eb_over_ep = std::stod(v);
    else if (a == "--sigma-c") o.sigma_c = std::stod(v);
    else if (a == "--sigma-t") o.sigma_t = std::stod(v);
    else if (a == "--normal-force") o.normal_force = std::stod(v);
    else if (a == "--steps") o.steps = std::stol(v);
    else if (a == "--increment") o.increment = std::stod(v);
    else return false;
    return true;
  });
  if (o.bond != "parallel" && o.bond != "serial") throw std::invalid_argument("--bond must be serial or parallel");
  if (o.steps < 10) throw std::invalid_argument("--steps must be at least 10");
  if (!(o.increment >= 0)) throw std::invalid_argument("--increment must be >= 0 (0: the hand estimate)");
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  const bondlaw::ParticleParameters<double> particle;
  const bondlaw::BondMaterial<double> material({.youngs_modulus = o.eb_over_ep * particle->youngs_modulus,
                                                .compressive_strength = o.sigma_c,
                                                .tensile_strength = o.sigma_t});
  const bondlaw::ContactLaw<double> law(particle, material);
  const double R = o.radius, Db = o.beta_b * 2 * R;
  const double Hb = o.gap >= 0 ? o.gap : (o.bond == "serial" ? 0.05 * Db : 0.0);
  if ((o.bond == "serial") != (Hb > 0)) throw std::invalid_argument("a serial bond needs --gap > 0, a parallel one 0");
  const auto bond = law.make_bond(R, R, Db, Hb);
  auto state = law.form_bond({}, bond, -Hb);

  // Hold the normal force: the overlap where the contact carries it.
  const double Kn_p = bondlaw::particle_normal_stiffness(particle->youngs_modulus, R);
  const double Kb = bond.normal_stiffness, F0 = o.normal_force;
  const double overlap0 = bond.type == bondlaw::BondType::serial ? -Hb + F0 / Kb : (F0 >= 0 ? F0 / (Kn_p + Kb) : F0 / Kb);

  // Hand estimate of the breaking value (Eqs. 9-13), only to size the increment.
  const auto& fit = law.fit();
  const double Rnc = bond.strength.Rnc, Rnt = bond.strength.Rnt, range = Rnc + Rnt;
  const double Fn_b = bond.type == bondlaw::BondType::serial ? F0 : Kb * overlap0;
  const double fn = (Fn_b + Rnt) / range;
  const double Rs = fit->shear(fn) * range, Rr = fit->rolling(fn) * range * Db / 2, Rt = fit->twisting(fn) * range * Db / 2;
  double an = 0, as = 0, ar = 0, at = 0, estimate = 0;
  const std::string& p = o.path;
  if (p == "tension") an = -1, estimate = (Rnt + Fn_b) / Kb;
  else if (p == "compression") an = 1, estimate = (Rnc - Fn_b) / Kb;
  else if (p == "shear") as = 1, estimate = Rs / bond.shear_stiffness;
  else if (p == "rolling") ar = 1, estimate = Rr / bond.rolling_stiffness;
  else if (p == "twisting") at = 1, estimate = Rt / bond.twisting_stiffness;
  else if (p == "shear+rolling" || p == "shear+twisting") {
    as = 1;
    const double turn = 2 / Db, x = bond.shear_stiffness / Rs;
    const double y = p == "shear+rolling" ? bond.rolling_stiffness * turn / Rr : bond.twisting_stiffness * turn / Rt;
    (p == "shear+rolling" ? ar : at) = turn;
    estimate = 1 / std::sqrt(x * x + y * y);
  } else {
    throw std::invalid_argument("unknown --path " + p);
  }
  const double increment = o.increment > 0 ? o.increment : estimate / static_cast<double>(o.steps);

  std::FILE* csv = o.csv.empty() ? stdout : std::fopen(o.csv.c_str(), "w");
  if (!csv) throw std::runtime_error("cannot write " + o.csv);
  std::fprintf(csv, "step,imposed,normal_force,shear_force,rolling_moment,twisting_moment\n");
  const double dt = 1e-8;
  bondlaw::ContactKinematics<double> k;
  k.normal = {0, 0, 1};
  k.radius1 = k.radius2 = R;
  k.dt = dt;
  k.overlap = -Hb;
  // Bring the pair to the held normal force first (the bond sees only this).
  k.contact_velocity = {0, 0, (overlap0 + Hb) / dt};
  k.overlap = overlap0;
  state = law.step(state, bond, k).state;
  const long every = std::max(1L, o.steps / 200);
  for (long i = 1; i <= 10 * o.steps; ++i) {
    const double dn = an * increment;
    k.overlap += dn;
    k.contact_velocity = {as * increment / dt, 0, dn / dt};
    k.relative_angular_velocity = {0, ar * increment / dt, at * increment / dt};
    const auto r = law.step(state, bond, k);
    state = r.state;
    const double imposed = increment * static_cast<double>(i);
    if (i % every == 0 || r.event.occurred())
      std::fprintf(csv, "%ld,%.17g,%.17g,%.17g,%.17g,%.17g\n", i, imposed, r.loads.normal_force, r.loads.force.x,
                   r.loads.moment.y, r.loads.moment.z);
    if (r.event.occurred()) {
      if (csv != stdout) std::fclose(csv);
      const auto& d = r.event.diagnostics;
      std::printf("broken mode=%s at=%.17g fn=%.17g fs2=%.17g fr2=%.17g ft2=%.17g\n", bondlaw::to_string(r.event.mode),
                  imposed, r.event.fn, d.fs2, d.fr2, d.ft2);
      return 0;
    }
  }
  if (csv != stdout) std::fclose(csv);
  std::printf("intact after %ld steps\n", 10 * o.steps);
  return 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bonded_pair: %s\n", e.what());
  return 2;
}
