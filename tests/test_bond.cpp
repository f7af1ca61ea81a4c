// One bond's constants (bond.hpp): Eqs. 3-10 as built, the regularization,
// the series springs of a serial bond (Fig. 3b), the field table, and the
// bond springs' loads.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "test_support.hpp"

TEST_CASE_TEMPLATE("make_bond_constants evaluates Eqs. 3-10 with the regularization; serial bonds in series", T,
                   float, double) {
  const bondlaw::ParticleParameters<T> particle;
  const bondlaw::BondMaterial<T> mat;
  const bondlaw::FailureFit<T> fit;
  const T R = T(1e-4), Db = T(0.29) * T(2e-4);
  const auto parallel = bondlaw::make_bond_constants<T>(R, R, Db, T(0), particle, mat, fit);
  CHECK(parallel.kind == bondlaw::BondKind::parallel);
  CHECK(parallel.breakable);
  const T n = std::max(T(2e-4) / Db, T(1));
  const T Eb = mat->youngs_modulus;
  // A parallel bond's constants are the bond's own (Eqs. 3, 4, 7, 8), Eq. 3 at the 1 % floor of m.
  CHECK(parallel.normal_stiffness == bondlaw::bond_normal_stiffness(Eb, Db, mat->min_slenderness, n));
  CHECK(parallel.rolling_stiffness == bondlaw::bond_rolling_stiffness(Eb, Db, T(0), n));  // finite, unregularized
  CHECK(parallel.shear_stiffness ==
        doctest::Approx(static_cast<double>(parallel.normal_stiffness / T(2.4))).epsilon(4 * test::eps<T>));
  CHECK(parallel.twisting_stiffness ==
        doctest::Approx(static_cast<double>(parallel.rolling_stiffness / T(1.2))).epsilon(4 * test::eps<T>));
  CHECK(parallel.radius == Db / T(2));
  // Strength at the unregularized m = 0 (Eqs. 9a, 10a).
  const T chi = T(1.444) * std::pow(n, T(0.168));
  CHECK(parallel.strength.Rnc ==
        doctest::Approx(static_cast<double>(chi * T(80e6) * std::numbers::pi_v<T> * Db * Db / T(4)))
            .epsilon(16 * test::eps<T>));
  CHECK(parallel.strength.Rnt ==
        doctest::Approx(static_cast<double>(T(7e6) * std::numbers::pi_v<T> * Db * Db / T(4))).epsilon(16 * test::eps<T>));

  // Serial (Hb = 0.05 Db, above the floor): Eqs. 3-8 in series with Table 1 (Kn,p = 2 Ep R, Rc = beta_c R).
  const T Hb = T(0.05) * Db, m = T(0.05);
  const auto serial = bondlaw::make_bond_constants<T>(R, R, Db, Hb, particle, mat, fit);
  CHECK(serial.kind == bondlaw::BondKind::serial);
  const T Kn_p = T(2) * particle->youngs_modulus * R, Ks_p = Kn_p / T(5), Rc = T(0.15) * R;
  const auto series = [](T a, T b) { return a * b / (a + b); };
  const T Kn_b = bondlaw::bond_normal_stiffness(Eb, Db, m, n), Kr_b = bondlaw::bond_rolling_stiffness(Eb, Db, m, n);
  const T tol = 8 * test::eps<T>;
  CHECK(serial.normal_stiffness == doctest::Approx(static_cast<double>(series(Kn_p, Kn_b))).epsilon(tol));
  CHECK(serial.shear_stiffness == doctest::Approx(static_cast<double>(series(Ks_p, Kn_b / T(2.4)))).epsilon(tol));
  CHECK(serial.rolling_stiffness ==
        doctest::Approx(static_cast<double>(series(T(0.25) * Kn_p * Rc * Rc, Kr_b))).epsilon(tol));
  CHECK(serial.twisting_stiffness ==
        doctest::Approx(static_cast<double>(series(T(0.5) * Ks_p * Rc * Rc, Kr_b / T(1.2)))).epsilon(tol));
  CHECK(serial.strength.Rnc > parallel.strength.Rnc);  // exp(C2 m) > 1 with the printed sign
  // Above the floor the regularization changes nothing.
  const auto thick = bondlaw::make_bond_constants<T>(R, R, Db, T(0.5) * Db, particle, mat, fit);
  CHECK(thick.normal_stiffness ==
        doctest::Approx(static_cast<double>(series(Kn_p, bondlaw::bond_normal_stiffness(Eb, Db, T(0.5), n))))
            .epsilon(tol));
  // Unbreakable on request (Fig. 22's experiment).
  CHECK(!bondlaw::make_bond_constants<T>(R, R, Db, T(0), particle, mat, fit, false).breakable);
}

TEST_CASE("the bond constants' table: every member once, the features' members only") {
  std::set<std::string> names;
  bondlaw::BondConstants<double> full;
  bondlaw::for_each_bond_field([&](const char* name, auto&) { CHECK(names.insert(name).second); }, full);
  CHECK(names == std::set<std::string>{"normal_stiffness", "shear_stiffness", "rolling_stiffness",
                                        "twisting_stiffness", "strength", "radius", "kind", "breakable"});
  int kept = 0;
  bondlaw::BondConstants<double, bondlaw::minimal_bonded> minimal;
  bondlaw::for_each_bond_field([&](const char*, auto&) { ++kept; }, minimal);
  CHECK(kept == 5);  // no rolling, twisting or Modification 2 radius
  CHECK(sizeof(minimal) < sizeof(full));
  // Defaults: no bond, breakable, zero constants.
  CHECK(full.kind == bondlaw::BondKind::none);
  CHECK(full.breakable);
  CHECK(full.normal_stiffness == 0.0);
}

TEST_CASE_TEMPLATE("bond springs: Fn,b = Kn,b (un - un at formation), Mt,b advanced by Kt,b dtheta", T, float, double) {
  bondlaw::BondConstants<T> b;
  b.normal_stiffness = T(3e4);
  b.twisting_stiffness = T(2e-6);
  const bondlaw::Vec3<T> shear{T(1), T(2), 0}, rolling{0, T(3), T(4)};
  const auto l = bondlaw::bond_spring_loads(b, T(1e-7), T(-2e-7), shear, rolling, T(5e-9), T(1e-3));
  CHECK(l.normal_force == doctest::Approx(3e4 * 3e-7).epsilon(4 * test::eps<T>));
  CHECK(l.shear_force == shear);
  CHECK(l.rolling_moment == rolling);
  CHECK(l.twisting_moment == doctest::Approx(5e-9 + 2e-9).epsilon(4 * test::eps<T>));
  // Without rolling and twisting, those loads are zero whatever comes in.
  bondlaw::BondConstants<T, bondlaw::minimal_bonded> m;
  m.normal_stiffness = T(1);
  const auto lm = bondlaw::bond_spring_loads(m, T(1), T(0), shear, rolling, T(5), T(1));
  CHECK(lm.rolling_moment == bondlaw::Vec3<T>{});
  CHECK(lm.twisting_moment == T(0));
}

TEST_CASE_TEMPLATE("the tensile breaking opening Rnt/Kn,b: a pull just short of it holds, just past it breaks", T,
                   float, double) {
  const bondlaw::ContactLaw<T> law;
  const T R = T(1e-4), Db = T(0.29) * T(2e-4);
  for (const T Hb : {T(0), T(3e-6)}) {  // parallel, serial (the series spring)
    INFO("Hb = ", Hb);
    const auto bond = law.make_bond(R, R, Db, Hb);
    const T opening = bondlaw::tensile_breaking_opening(bond);
    CHECK(opening == bond.strength.Rnt / bond.normal_stiffness);
    for (const auto& [factor, breaks] : {std::pair{T(0.999), false}, std::pair{T(1.001), true}}) {
      bondlaw::ContactKinematics<T> k{};
      k.normal = {0, 0, 1};
      k.radius1 = k.radius2 = R;
      k.dt = T(1e-9);
      const auto formed = law.form_bond(bondlaw::ContactState<T>{}, bond, -Hb);
      k.overlap = -Hb - factor * opening;  // pulled apart, straight along the normal
      const auto result = law.step(formed, bond, k);
      CHECK(result.event.occurred() == breaks);
      if (breaks) CHECK(result.event.mode == bondlaw::FailureMode::tension);
    }
  }
}

TEST_CASE("a breaking opening the coordinates cannot resolve is warned of, with both numbers") {
  // Eb/Ep = 1e6 makes the opening ~3e-14 m; float resolves ~1.2e-10 m at 1 mm, double ~2.2e-19 m.
  const bondlaw::ParticleParameters<double> particle;
  const bondlaw::BondMaterial<double> stiff({.youngs_modulus = 1e6 * particle->youngs_modulus});
  const bondlaw::ContactLaw<double> law(particle, stiff);
  const double opening = bondlaw::tensile_breaking_opening(law.make_bond(1e-4, 1e-4, 0.58e-4, 0));
  CHECK(opening < 1e-13);
  CHECK(bondlaw::coordinate_resolution(1e-3f) == std::nextafter(1e-3f, 1.f) - 1e-3f);
  CHECK(bondlaw::coordinate_resolution(-1e-3) == std::nextafter(1e-3, 1.0) - 1e-3);
  const std::string in_float = bondlaw::breaking_opening_warning(float(opening), 1e-3f);
  CHECK(in_float.find("within 1000 ulps of what the float coordinates resolve at |x| = 0.001 m") != std::string::npos);
  CHECK(in_float.find(" m a ulp") != std::string::npos);
  CHECK(bondlaw::breaking_opening_warning(opening, 1e-3).empty());  // double: 1e5 ulps and more
  CHECK(!bondlaw::breaking_opening_warning(opening, 1e3).empty());  // double, coordinates far from 0
  CHECK(bondlaw::breaking_opening_warning(1e-6f, 1e-3f).empty());
}
