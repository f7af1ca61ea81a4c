// The post-failure rules (post_failure.hpp): Modification 1 (Eq. 14) and
// Modification 2 (the contact radius wearing from Rb to beta_c R).
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>

#include "contact_rig.hpp"
#include "test_support.hpp"

using bondlaw::BondKind;
using bondlaw::FailureMode;
using bondlaw::Features;
using bondlaw::Vec3;
using rig::R0;
using rig::Rig;
using rig::tol;

TEST_CASE_TEMPLATE("Modification 1: the three cases of Eq. 14", T, float, double) {
  const T Db = T(0.29) * T(2) * R0<T>, Hb = T(0.05) * Db;
  SUBCASE("compressive: no jump of the normal force") {
    Rig<T> rig;
    rig.form(Db, Hb);
    const T Fn_target = T(0.3) * rig.bond.strength.Rnc;  // fn ~ 0.34 < 0.9
    auto r = rig.move(Fn_target / rig.bond.normal_stiffness, {});
    const T Fn = r.loads.normal_force;
    for (int i = 0; i < 100000 && !r.event.occurred(); ++i) r = rig.move(T(0), {T(1e-9), 0, 0});
    REQUIRE(r.event.mode == FailureMode::coupled);
    CHECK(r.loads.normal_force == doctest::Approx(Fn).epsilon(tol<T>()));
    CHECK(r.state.reference_overlap ==
          doctest::Approx(rig.k.overlap - Fn / rig.Kn_p()).epsilon(sizeof(T) == 4 ? 1e-4 : 1e-10));
    // The post-breakage contact follows Fn,p = Kn,p (un - un0) (Eq. 14).
    r = rig.move(T(1e-9), {});
    CHECK(r.loads.normal_force == doctest::Approx(Fn + rig.Kn_p() * T(1e-9)).epsilon(sizeof(T) == 4 ? 1e-4 : 1e-10));
  }
  SUBCASE("tensile: un0 = -Hb, contact resumes when the gap closes back to Hb") {
    Rig<T> rig;
    rig.form(Db, Hb);
    typename Rig<T>::Law::Result r;
    for (int i = 0; i < 100000 && !r.event.occurred(); ++i) r = rig.move(T(-1e-9), {});
    REQUIRE(r.event.mode == FailureMode::tension);
    CHECK(r.state.reference_overlap == doctest::Approx(-Hb).epsilon(tol<T>()));
    CHECK(r.loads.normal_force == T(0));
    const T gap_now = -rig.k.overlap;
    r = rig.move(gap_now - Hb - T(1e-9), {});  // gap Hb + 1 nm: still open
    CHECK(r.loads.normal_force == T(0));
    r = rig.move(T(2e-9), {});  // gap Hb - 1 nm: the fragments touch
    CHECK(r.loads.normal_force == doctest::Approx(rig.Kn_p() * 1e-9).epsilon(sizeof(T) == 4 ? 2e-3 : 1e-6));
  }
  SUBCASE("crushed (fn > 0.9): un0 = 0, no modification") {
    Rig<T> rig;
    rig.form(Db, Hb);
    typename Rig<T>::Law::Result r;
    for (int i = 0; i < 1000000 && !r.event.occurred(); ++i) r = rig.move(T(1e-9), {});
    REQUIRE(r.event.mode == FailureMode::compression);
    CHECK(r.event.fn >= T(1));
    CHECK(r.state.reference_overlap == T(0));
    CHECK(r.loads.normal_force == doctest::Approx(std::max(T(0), rig.Kn_p() * rig.k.overlap)).epsilon(tol<T>()));
  }
}


TEST_CASE_TEMPLATE("Modification 2: Rc starts at Rb, shrinks monotonically to beta_c R, never grows back", T, float,
                   double) {
  Rig<T> rig;
  const T Db = T(0.4) * T(2) * R0<T>;  // Rb = 0.4 R > beta_c R = 0.15 R
  rig.form(Db, T(0));
  rig.move(T(2e-7), {});
  typename Rig<T>::Law::Result r;
  for (int i = 0; i < 100000 && !r.event.occurred(); ++i) r = rig.move(T(0), {T(2e-10), 0, 0});
  REQUIRE(r.event.occurred());
  CHECK(r.state.initial_contact_radius == doctest::Approx(Db / T(2)).epsilon(tol<T>()));
  const auto radius_now = [&] {
    const auto k = rig.law.stiffness(rig.s, nullptr, R0<T>, R0<T>);
    return std::sqrt(k.rolling / (T(0.25) * rig.Kn_p()));
  };
  T previous = radius_now();
  CHECK(previous == doctest::Approx(Db / T(2)).epsilon(1e-4));
  // Slide back and forth: Rc never increases, and ends at beta_c R.
  for (int cycle = 0; cycle < 60; ++cycle)
    for (int i = 0; i < 100; ++i) {
      rig.move(T(0), {(cycle % 2 ? T(-1) : T(1)) * T(2e-8), 0, 0});
      const T now = radius_now();
      CHECK(now <= previous * (T(1) + 4 * test::eps<T>));
      previous = now;
    }
  CHECK(previous == doctest::Approx(rig.Rc()).epsilon(1e-4));
}


