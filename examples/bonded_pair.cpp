// Drives one bonded pair of equal spheres along an imposed relative motion
// until the bond breaks; prints the load history as CSV and a final line
//   broken mode=<tension|compression|coupled> at=<displacement m | rotation rad> fn= fs2= fr2= ft2= released=
// (released: the elastic energy the breakage let go [J], the energy feature's).
//
// bonded_pair [--bond serial|parallel] [--path ...] [--radius R] ... (bonded_pair --help lists them all)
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
#include <optional>
#include <string>

#include "cli/options.hpp"
#include "cli/output.hpp"

namespace {

using V = bondlaw::Vec3<double>;

struct Options {
  std::string bond = "parallel", path = "shear", csv = "-";
  double radius = 1e-4, beta_b = 0.29, eb_over_ep = 0.05, sigma_c = 80e6, sigma_t = 7e6, normal_force = 0;
  std::optional<double> gap;  // default: 0 (parallel) or 0.05 Db (serial)
  long steps = 2000;
  double increment = 0;  // 0: the hand estimate / steps
};

// Returns false after --help.
bool parse(int argc, char** argv, Options& o) {
  cli::OptionParser p("bonded_pair",
                      "Drives one bonded pair of equal spheres (the paper's basic set) along an imposed path until "
                      "the bond breaks;\nwrites the load history as CSV and prints the breaking line.");
  p.choice("--bond", o.bond, "bond type", {"parallel", "serial"})
      .choice("--path", o.path, "imposed relative motion",
              {"tension", "compression", "shear", "rolling", "twisting", "shear+rolling", "shear+twisting"})
      .real("--radius", o.radius, "m", "sphere radius R", cli::positive())
      .real("--beta-b", o.beta_b, "", "bond size ratio beta_b = Db/Ds (Eq. 15)", cli::open_closed(0, 1))
      .real("--gap", o.gap, "m", "bond gap Hb (0 makes a parallel bond)", cli::non_negative(),
            "0 (parallel), 0.05 Db (serial)")
      .real("--eb-over-ep", o.eb_over_ep, "", "bond to particle Young's modulus ratio Eb/Ep", cli::positive())
      .real("--sigma-c", o.sigma_c, "Pa", "bond compressive strength", cli::positive())
      .real("--sigma-t", o.sigma_t, "Pa", "bond tensile strength", cli::positive())
      .real("--normal-force", o.normal_force, "N", "normal force held while the path is imposed (compression > 0)",
            cli::any_finite())
      .integer("--steps", o.steps, "", "steps to the hand estimate of breakage (the run stops at 10x)", 10L,
               100000000L)
      .real("--increment", o.increment, "m or rad per step", "imposed increment (0: hand estimate / --steps)",
            cli::non_negative())
      .path("--csv", o.csv, "load history file (- : standard output)");
  return p.parse(argc, argv);
}

// Drives the pair; returns 0 when the bond broke, 1 when it held.
int drive(const Options& o) {
  const bondlaw::ParticleParameters<double> particle;
  const bondlaw::BondMaterial<double> material({.youngs_modulus = o.eb_over_ep * particle->youngs_modulus,
                                                .compressive_strength = o.sigma_c,
                                                .tensile_strength = o.sigma_t});
  const bondlaw::ContactLaw<double, bondlaw::full_model_with_energy> law(particle, material);
  const double R = o.radius, Db = o.beta_b * 2 * R;
  const double Hb = o.gap ? *o.gap : (o.bond == "serial" ? 0.05 * Db : 0.0);
  if ((o.bond == "serial") != (Hb > 0))
    throw cli::UsageError(o.bond == "serial" ? "a serial bond needs --gap > 0" : "a parallel bond needs --gap 0");
  const auto bond = law.make_bond(R, R, Db, Hb);
  auto state = law.form_bond({}, bond, -Hb);

  // Hold the normal force: the overlap where the contact carries it.
  const double Kn_p = bondlaw::particle_normal_stiffness(particle->youngs_modulus, R);
  const double Kb = bond.normal_stiffness, F0 = o.normal_force;
  const double overlap0 = bond.kind == bondlaw::BondKind::serial ? -Hb + F0 / Kb : (F0 >= 0 ? F0 / (Kn_p + Kb) : F0 / Kb);

  // Hand estimate of the breaking value (Eqs. 9-13), only to size the increment.
  const auto& fit = law.fit();
  const double Rnc = bond.strength.Rnc, Rnt = bond.strength.Rnt, range = Rnc + Rnt;
  const double Fn_b = bond.kind == bondlaw::BondKind::serial ? F0 : Kb * overlap0;
  const double fn = (Fn_b + Rnt) / range;
  if (!(fn > 0 && fn < 1))
    throw cli::UsageError("--normal-force " + cli::format_number(F0) + " N alone breaks the bond (its share " +
                          cli::format_number(Fn_b) + " N; the bond holds (" + cli::format_number(-Rnt) + ", " +
                          cli::format_number(Rnc) + ") N)");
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
  }
  const double increment = o.increment > 0 ? o.increment : estimate / static_cast<double>(o.steps);

  cli::OutputFile csv(o.csv);
  csv.print("step,imposed,normal_force,shear_force,rolling_moment,twisting_moment\n");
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
      csv.print("%ld,%.17g,%.17g,%.17g,%.17g,%.17g\n", i, imposed, r.loads.normal_force, r.loads.force.x,
                r.loads.moment.y, r.loads.moment.z);
    if (r.event.occurred()) {
      csv.close();
      const auto& d = r.event.diagnostics;
      std::printf("broken mode=%s at=%.17g fn=%.17g fs2=%.17g fr2=%.17g ft2=%.17g released=%.17g\n",
                  bondlaw::to_string(r.event.mode), imposed, r.event.fn, d.fs2, d.fr2, d.ft2, r.event.released_energy);
      return 0;
    }
  }
  csv.close();
  std::printf("intact after %ld steps\n", 10 * o.steps);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run_program("bonded_pair", [&] {
    Options o;
    return parse(argc, argv, o) ? drive(o) : 0;
  });
}
