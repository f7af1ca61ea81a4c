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



namespace {

// A law whose post-failure rules differ from the paper's default in one choice.
template <class T, Features F = bondlaw::full_model>
bondlaw::ContactLaw<T, F> law_with(typename bondlaw::PostFailureParameters<T>::Values post) {
  return bondlaw::ContactLaw<T, F>(bondlaw::ParticleParameters<T>{}, bondlaw::BondMaterial<T>{}, bondlaw::FailureFit<T>{},
                                   bondlaw::PostFailureParameters<T>(post));
}

// The state a parallel bond of radius Rb leaves (post_failure.hpp), in compression by `overlap`.
template <class T, Features F>
void broken_parallel_bond(Rig<T, F>& rig, T Rb, T overlap) {
  rig.s = {};
  rig.s.bond = BondKind::none;
  rig.s.reference_overlap = T(0);
  rig.s.initial_contact_radius = Rb;
  rig.k.overlap = overlap;
}

// Rc from the rolling stiffness the law reports, Kr,p = 0.25 Kn,p Rc^2 (Table 1).
template <class T, Features F>
T contact_radius_now(const Rig<T, F>& rig) {
  const auto k = rig.law.stiffness(rig.s, nullptr, R0<T>, R0<T>);
  return std::sqrt(k.rolling / (T(0.25) * rig.Kn_p()));
}

}  // namespace

TEST_CASE_TEMPLATE("Modification 2: S reversed leaves Rc constant; path_length keeps wearing", T, float, double) {
  // Rb = 0.29 R = 29 um, beta_c R = 15 um, wear rate 1. Slide +5 um, back
  // -5 um, +2 um, +6 um: the displacement since breakage reaches 5, 0, 2,
  // 8 um. The paper: Rc "decreases as S increases and remains constant when
  // S reverses": 24, 24, 24, 21 um. As distance slid (5, 10, 12, 18 um):
  // 24, 19, 17, 15 (the floor) um.
  const T Rb = T(0.29) * R0<T>;
  const T legs[4] = {T(5e-6), T(-5e-6), T(2e-6), T(6e-6)};
  const T largest[4] = {T(24e-6), T(24e-6), T(24e-6), T(21e-6)};
  const T path[4] = {T(24e-6), T(19e-6), T(17e-6), T(15e-6)};
  for (const auto measure : {bondlaw::SlipMeasure::largest_displacement, bondlaw::SlipMeasure::path_length}) {
    Rig<T> rig(law_with<T>({.slip_measure = measure}));
    broken_parallel_bond(rig, Rb, T(2e-7));
    const T* expected = measure == bondlaw::SlipMeasure::path_length ? path : largest;
    T previous = contact_radius_now(rig);
    CHECK(previous == doctest::Approx(Rb).epsilon(1e-5));
    for (int leg = 0; leg < 4; ++leg) {
      const int steps = 100;
      for (int i = 0; i < steps; ++i) {
        rig.move(T(0), {legs[leg] / T(steps), T(0), T(0)});
        const T now = contact_radius_now(rig);
        CHECK(now <= previous * (T(1) + 4 * test::eps<T>));  // never grows back
        if (measure == bondlaw::SlipMeasure::largest_displacement && leg > 0 && leg < 3)
          CHECK(now == doctest::Approx(T(24e-6)).epsilon(sizeof(T) == 4 ? 1e-4 : 1e-9));  // S reversed: constant
        previous = now;
      }
      INFO("leg ", leg, ", measure ", int(measure));
      CHECK(previous == doctest::Approx(expected[leg]).epsilon(sizeof(T) == 4 ? 1e-4 : 1e-9));
    }
  }
}

TEST_CASE_TEMPLATE("Modification 2: a roll, a slide that wears Rc, the roll undone: the moments' policy", T, float,
                   double) {
  // Roll by theta at Rc = Rb (moment Kr0 theta), slide Rb - beta_c R (Rc
  // wears to beta_c R, Kr,p to Kr1 = Kr0 (beta_c R / Rb)^2), roll back by
  // theta. By hand, the work of the rolling moment over the closed rotation:
  //   scale_with_stiffness: M = Kr theta goes with Kr: +0.5 (Kr0 - Kr1) theta^2,
  //     the elastic energy worn away (the roller's dissipation), and M ends at 0;
  //   kept: M stays Kr0 theta while Kr shrinks, rolled back: -0.5 (Kr0 - Kr1)
  //     theta^2, and M ends at (Kr0 - Kr1) theta: the closed cycle gave work
  //     out and left energy behind, energy from nothing.
  const T Rb = T(0.29) * R0<T>, overlap = T(2e-7);
  for (const auto policy : {bondlaw::ShrinkingMoments::scale_with_stiffness, bondlaw::ShrinkingMoments::kept}) {
    Rig<T, bondlaw::full_model_with_energy> rig(law_with<T, bondlaw::full_model_with_energy>({.shrinking_moments = policy}));
    broken_parallel_bond(rig, Rb, overlap);
    const T Kn_p = rig.Kn_p(), Rc1 = rig.Rc();
    const T Kr0 = T(0.25) * Kn_p * Rb * Rb, Kr1 = T(0.25) * Kn_p * Rc1 * Rc1;
    // Half the rolling limit 0.25 f_c Fn,p Rc at the worn radius: no sliding of the roller on the way.
    const T theta = T(0.5) * T(0.25) * rig.law.particle()->crushing_factor * Kn_p * overlap * Rc1 / Kr0;
    const int n = 200;
    long double rolling_work = 0;
    T moment_before = T(0);
    const auto roll = [&](T angle) {
      for (int i = 0; i < n; ++i) {
        const auto r = rig.move(T(0), {}, {angle / T(n), T(0), T(0)});
        rolling_work += 0.5L * ((long double)moment_before + r.loads.moment.x) * (angle / T(n));
        moment_before = r.loads.moment.x;
      }
    };
    roll(theta);
    CHECK(moment_before == doctest::Approx(Kr0 * theta).epsilon(sizeof(T) == 4 ? 1e-4 : 1e-10));
    for (int i = 0; i < n; ++i) rig.move(T(0), {(Rb - Rc1) / T(n), T(0), T(0)});
    CHECK(contact_radius_now(rig) == doctest::Approx(Rc1).epsilon(sizeof(T) == 4 ? 1e-4 : 1e-9));
    moment_before = rig.s.rolling_moment.x;
    roll(-theta);
    const long double hand = 0.5L * ((long double)Kr0 - Kr1) * theta * theta;
    const double t = sizeof(T) == 4 ? 1e-3 : 1e-8;
    MESSAGE("policy ", int(policy), ": rolling work over the closed roll ", (double)rolling_work, " J, by hand +-",
            (double)hand, " J; moment left ", double(rig.s.rolling_moment.x), " N m");
    if (policy == bondlaw::ShrinkingMoments::scale_with_stiffness) {
      CHECK(test::relative_error((double)rolling_work, (double)hand) < t);
      CHECK(std::fabs(rig.s.rolling_moment.x) <= T(1e-6) * Kr0 * theta);
      CHECK(test::relative_error((double)rig.s.rolling_dissipation, (double)hand) < t);  // all of it counted
    } else {
      CHECK(test::relative_error((double)rolling_work, (double)-hand) < t);
      CHECK(rig.s.rolling_moment.x == doctest::Approx((Kr0 - Kr1) * theta).epsilon(sizeof(T) == 4 ? 1e-3 : 1e-9));
      CHECK(rig.s.rolling_dissipation == T(0));  // nothing slid, nothing counted: the created energy is the reading's
    }
  }
}

TEST_CASE_TEMPLATE("Modification 1, crushed serial bond: the paper's jump of the normal force, or continuous", T,
                   float, double) {
  // A serial bond crushed in compression (fn > 0.9). The paper (un0 = 0): Fn
  // jumps from Kn (un + Hb), the series spring's, to Kn,p un, and the
  // contact's elastic energy grows: the breakage releases a negative energy.
  // continuous: un0 = un - Fn/Kn,p, Fn carries on and the series bond
  // spring's energy is released.
  const T Db = T(0.29) * T(2) * R0<T>, Hb = T(0.05) * Db;
  for (const auto crushed : {bondlaw::CrushedNormal::zero_offset, bondlaw::CrushedNormal::continuous}) {
    Rig<T, bondlaw::full_model_with_energy> rig(law_with<T, bondlaw::full_model_with_energy>({.crushed_normal = crushed}));
    rig.form(Db, Hb);
    typename decltype(rig)::Law::Result r;
    for (int i = 0; i < 1000000 && !r.event.occurred(); ++i) r = rig.move(T(1e-9), {});
    REQUIRE(r.event.mode == FailureMode::compression);
    const T Fn_b = r.event.diagnostics.normal_force, Kn = rig.bond.normal_stiffness, Kn_p = rig.Kn_p();
    CHECK(Fn_b == doctest::Approx(Kn * (rig.k.overlap + Hb)).epsilon(tol<T>()));
    const T e_bond = T(0.5) * Fn_b * Fn_b / Kn;  // the series springs' energy before (normal only here)
    const T t = sizeof(T) == 4 ? T(1e-4) : T(1e-10);
    MESSAGE("crushed ", int(crushed), ": Fn ", double(Fn_b), " -> ", double(r.loads.normal_force), " N, released ",
            double(r.event.released_energy), " J");
    if (crushed == bondlaw::CrushedNormal::zero_offset) {
      const T after = Kn_p * rig.k.overlap;
      CHECK(r.loads.normal_force == doctest::Approx(after).epsilon(t));
      CHECK(r.loads.normal_force > T(5) * Fn_b);  // the jump
      CHECK(test::relative_error(r.event.released_energy, e_bond - T(0.5) * after * after / Kn_p) < t);
      CHECK(r.event.released_energy < T(0));
    } else {
      CHECK(r.loads.normal_force == doctest::Approx(Fn_b).epsilon(t));
      CHECK(test::relative_error(r.event.released_energy, e_bond - T(0.5) * Fn_b * Fn_b / Kn_p) < t);
      CHECK(r.event.released_energy > T(0));
    }
    CHECK(rig.s.released_energy == r.event.released_energy);
  }
}
