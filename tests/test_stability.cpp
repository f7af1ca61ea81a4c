// Numerical stability of explicit integration with the law: a free bonded pair
// (no damping, unbreakable bond, pre-compressed so every spring is engaged)
// integrated by leapfrog. The measured stability limit of dt must match the
// helper's critical_time_step within 5 %, and 0.9 of the helper's step must
// stay bounded for a long run on the stiffest cases.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <vector>

#include "dem/pair.hpp"

namespace {

using V = bondlaw::Vec3<double>;
using Law = bondlaw::ContactLaw<double>;

using Body = dem::Body<double>;

struct Pair {
  Law law;
  Body a, b;
  Law::Bond bond{};
  Law::State state{};
  double dt_helper = 0;

  Pair(double eb_over_ep, double radius_ratio, double beta_b, double slenderness)
      : law(bondlaw::ParticleParameters<double>{},
            bondlaw::BondMaterial<double>({.youngs_modulus = eb_over_ep * 0.7e9})) {
    const double R1 = 1e-4, R2 = radius_ratio * R1, rho = 2650;
    const auto body = [rho](double R) {
      const double m = rho * 4.0 / 3 * 3.14159265358979323846 * R * R * R;
      return Body{{}, {}, {}, R, m, 0.4 * m * R * R};
    };
    a = body(R1);
    b = body(R2);
    const double Ds = 2 * bondlaw::harmonic_mean_radius(R1, R2), Db = beta_b * Ds, Hb = slenderness * Db;
    const double overlap = Hb > 0 ? -Hb : 1e-3 * R1;  // parallel: pressed so the slider stays elastic
    b.x = {0, 0, R1 + R2 - overlap};
    bond = law.make_bond(R1, R2, Db, Hb, /*breakable=*/false);
    // In equilibrium at rest: a serial bond forms across its gap unloaded; a
    // parallel one is formed so that its tension balances the pressed contact.
    const double Kn_p = bondlaw::particle_normal_stiffness(0.7e9, bondlaw::harmonic_mean_radius(R1, R2));
    state = law.form_bond({}, bond, Hb > 0 ? overlap : overlap * (1 + Kn_p / bond.normal_stiffness));
    const auto k = law.stiffness(state, &bond, R1, R2);
    const double arm1 = R1 - overlap / 2, arm2 = R2 - overlap / 2;  // the kinematics' lever arms
    dt_helper =
        bondlaw::critical_time_step(k.normal, k.shear, k.rolling, k.twisting, {a.m, a.I, arm1}, {b.m, b.I, arm2}).min();
  }

  // Largest speed (m/s, or rad/s times R) over `steps` leapfrog steps from a small kick.
  double run(double dt, long steps) const {
    Body p = a, q = b;
    Law::State s = state;
    q.v = {1e-4, -7e-5, 5e-5};
    q.w = {0.3, -0.2, 0.4};
    double worst = 0;
    for (long i = 0; i < steps; ++i) {
      dem::leapfrog_pair(law, s, bond, p, q, dt);
      worst = std::max({worst, bondlaw::norm(q.v - p.v), bondlaw::norm(q.w - p.w) * a.R});
      if (!(worst < 1e3)) return worst;  // grown (or NaN): unstable
    }
    return worst;
  }

  bool stable(double fraction, long steps) const { return run(fraction * dt_helper, steps) < 1e-2; }

  // The measured stability limit as a multiple of the helper's step (bisection).
  double measured_limit() const {
    double lo = 0.5, hi = 2.0;
    REQUIRE(stable(lo, 4000));
    REQUIRE(!stable(hi, 4000));
    for (int it = 0; it < 14; ++it) {
      const double mid = 0.5 * (lo + hi);
      (stable(mid, 4000) ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

struct Config {
  double eb_over_ep, radius_ratio, beta_b, slenderness;
};

}  // namespace

TEST_CASE("measured stability limit matches critical_time_step within 5 %") {
  const Config configs[] = {
      {0.05, 1, 0.29, 0},    {0.01, 1, 0.29, 0},   {10, 1, 0.29, 0},     {0.05, 3, 0.29, 0},
      {0.05, 10, 0.29, 0},   {1, 1, 1.0, 0},       {0.05, 1, 0.29, 0.05}, {10, 1, 0.29, 0.05},
      {0.05, 1, 0.29, 1.0},  {0.05, 10, 0.29, 0.05}, {1, 1, 0.01, 0.5}};
  for (const Config& c : configs) {
    const Pair pair(c.eb_over_ep, c.radius_ratio, c.beta_b, c.slenderness);
    const double limit = pair.measured_limit();
    INFO("Eb/Ep ", c.eb_over_ep, ", R2/R1 ", c.radius_ratio, ", beta_b ", c.beta_b, ", m ", c.slenderness,
         ": measured limit ", limit, " x helper (", pair.dt_helper, " s)");
    MESSAGE("Eb/Ep ", c.eb_over_ep, " R2/R1 ", c.radius_ratio, " beta_b ", c.beta_b, " m ", c.slenderness,
            ": stable up to ", limit, " x critical_time_step");
    CHECK(limit >= 0.95);  // the helper is not dangerously optimistic
    CHECK(limit <= 1.05);  // nor wastefully pessimistic
  }
}

TEST_CASE("0.9 of the critical step stays bounded for 1e6 steps on the stiffest cases") {
  for (const Config& c : {Config{10, 1, 0.29, 0}, Config{10, 10, 0.29, 0}, Config{10, 1, 0.29, 0.01}}) {
    const Pair pair(c.eb_over_ep, c.radius_ratio, c.beta_b, c.slenderness);
    const double first = pair.run(0.9 * pair.dt_helper, 2000);
    const double late = pair.run(0.9 * pair.dt_helper, 1000000);
    INFO("Eb/Ep ", c.eb_over_ep, " R2/R1 ", c.radius_ratio, " m ", c.slenderness);
    CHECK(std::isfinite(late));
    CHECK(late <= 1.05 * first);  // no growth beyond the first oscillations
  }
}
