// The contact law (contact.hpp): Table 1 responses, parallel and serial
// composition, breakage on every loading path against hand values of
// Eqs. 9-13, post-failure rules, objectivity, energy and pair symmetry.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>
#include <type_traits>

#include "contact_rig.hpp"
#include "test_support.hpp"

using bondlaw::BondKind;
using bondlaw::FailureMode;
using bondlaw::Features;
using bondlaw::Vec3;

using rig::R0;
using rig::Rig;
using rig::tol;

TEST_CASE_TEMPLATE("parallel bond: stiffness is the sum, bond carries tension", T, float, double) {
  Rig<T> rig;
  const T Db = T(0.29) * T(2) * R0<T>;
  rig.form(Db, T(0));
  CHECK(rig.s.bond == BondKind::parallel);
  const T Kn_sum = rig.Kn_p() + rig.bond.normal_stiffness;
  auto r = rig.move(T(1e-8), {});
  CHECK(r.loads.normal_force == doctest::Approx(Kn_sum * 1e-8).epsilon(tol<T>()));
  r = rig.move(T(-2e-8), {});  // gap of 1e-8: only the bond, in tension
  CHECK(r.loads.normal_force == doctest::Approx(-rig.bond.normal_stiffness * 1e-8).epsilon(tol<T>()));
  CHECK(r.loads.force.z == r.loads.normal_force);
  rig.move(T(2e-8), {});  // back to 1e-8 overlap
  const T Ks_sum = rig.Kn_p() / T(5) + rig.bond.shear_stiffness;
  r = rig.move(T(0), {T(1e-10), 0, 0});
  CHECK(r.loads.force.x == doctest::Approx(Ks_sum * 1e-10).epsilon(tol<T>()));
  const T Rc = rig.Rc();
  const T Kr_sum = T(0.25) * rig.Kn_p() * Rc * Rc + rig.bond.rolling_stiffness;
  r = rig.move(T(0), {}, {T(1e-6), 0, 0});
  CHECK(r.loads.moment.x == doctest::Approx(Kr_sum * 1e-6).epsilon(tol<T>()));
}

TEST_CASE_TEMPLATE("serial bond: series stiffness, locked against sliding, tension transmitted", T, float, double) {
  Rig<T> rig;
  const T Db = T(0.29) * T(2) * R0<T>, Hb = T(0.05) * Db;
  rig.form(Db, Hb);
  CHECK(rig.s.bond == BondKind::serial);
  // The bond alone by Eqs. 3-4 (m = 0.05 is above the regularization's floor), then in series with Table 1.
  const T Kn_b = bondlaw::bond_normal_stiffness(rig.law.material()->youngs_modulus, Db, T(0.05), T(2) * R0<T> / Db);
  const T Ks_b = Kn_b / (T(2) * (T(1) + rig.law.material()->poisson_ratio));
  const T Kn = rig.Kn_p() * Kn_b / (rig.Kn_p() + Kn_b);
  const T Ks = rig.Kn_p() / T(5) * Ks_b / (rig.Kn_p() / T(5) + Ks_b);
  CHECK(rig.bond.normal_stiffness == doctest::Approx(Kn).epsilon(8 * test::eps<T>));
  CHECK(rig.bond.shear_stiffness == doctest::Approx(Ks).epsilon(8 * test::eps<T>));
  auto r = rig.move(T(-1e-8), {});  // pulled apart: tension through the bond
  CHECK(r.loads.normal_force == doctest::Approx(-Kn * 1e-8).epsilon(tol<T>()));
  // Shear far beyond mu |Fn|: no slider while the bond is intact.
  for (int i = 0; i < 20; ++i) r = rig.move(T(0), {T(1e-9), 0, 0});
  CHECK(r.event.mode == FailureMode::intact);
  CHECK(r.loads.force.x == doctest::Approx(Ks * 2e-8).epsilon(tol<T>()));
  CHECK(std::abs(r.loads.force.x) > T(0.5) * std::abs(r.loads.normal_force));
}

namespace {

enum class Path { tension, compression, shear, rolling, twisting, shear_rolling, shear_twisting };

struct PathCase {
  Path path;
  bool serial;
};

// Drives a fresh bond along `path` in 1000-ish equal steps and checks that it
// breaks in the step where the hand value of Eqs. 9-13 is crossed.
template <class T>
void check_breakage(PathCase c) {
  Rig<T> rig;
  const T Db = T(0.29) * T(2) * R0<T>, Hb = c.serial ? T(0.05) * Db : T(0);
  rig.form(Db, Hb);
  const auto& b = rig.bond;
  const auto& fit = rig.law.fit();
  const T Rnc = b.strength.Rnc, Rnt = b.strength.Rnt, range = Rnc + Rnt;
  const T fn0 = Rnt / range;  // Fn,b = 0 on the shear-like paths
  const T Rs = fit->shear(fn0) * range, Rr = fit->rolling(fn0) * range * Db / T(2),
          Rt = fit->twisting(fn0) * range * Db / T(2);
  // Direction of the imposed motion per unit path parameter, and the parameter at breakage.
  T a_n = 0, a_s = 0, a_r = 0, a_t = 0, at_break = 0;
  FailureMode mode = FailureMode::coupled;
  switch (c.path) {
    case Path::tension: a_n = T(-1), at_break = Rnt / b.normal_stiffness, mode = FailureMode::tension; break;
    case Path::compression: a_n = T(1), at_break = Rnc / b.normal_stiffness, mode = FailureMode::compression; break;
    case Path::shear: a_s = T(1), at_break = Rs / b.shear_stiffness; break;
    case Path::rolling: a_r = T(1), at_break = Rr / b.rolling_stiffness; break;
    case Path::twisting: a_t = T(1), at_break = Rt / b.twisting_stiffness; break;
    case Path::shear_rolling: {
      a_s = T(1), a_r = T(1) / Db;  // one shear displacement of Db per radian
      const T x = b.shear_stiffness * a_s / Rs, y = b.rolling_stiffness * a_r / Rr;
      at_break = T(1) / std::sqrt(x * x + y * y);
      break;
    }
    case Path::shear_twisting: {
      a_s = T(1), a_t = T(1) / Db;
      const T x = b.shear_stiffness * a_s / Rs, y = b.twisting_stiffness * a_t / Rt;
      at_break = T(1) / std::sqrt(x * x + y * y);
      break;
    }
  }
  // On the parallel shear-like paths the unbonded part would slide at zero
  // normal force; it carries nothing there, so the bond alone is checked.
  const T step = at_break / T(997.3);
  for (int i = 1; i <= 2000; ++i) {
    const auto r = rig.move(a_n * step, {a_s * step, 0, 0}, {a_r * step, 0, a_t * step});
    if (!r.event.occurred()) continue;
    const T at = step * T(i);
    INFO("path ", static_cast<int>(c.path), " serial ", c.serial, " broke at ", at, " predicted ", at_break);
    CHECK(at >= at_break * (T(1) - 64 * test::eps<T>));
    CHECK(at - step < at_break * (T(1) + 64 * test::eps<T>));
    CHECK(r.event.mode == mode);
    CHECK(r.event.kind == (c.serial ? bondlaw::BondKind::serial : bondlaw::BondKind::parallel));
    CHECK(r.state.bond == BondKind::none);
    const auto& d = r.event.diagnostics;
    if (mode == FailureMode::coupled) {
      CHECK(r.event.fn == doctest::Approx(fn0).epsilon(tol<T>()));
      const T sum = d.fs2 + d.fr2 + d.ft2;
      CHECK(sum >= T(1));
      CHECK(sum <= T(1.003));  // one step of 1/997 in displacement
      CHECK(d.normal_force == doctest::Approx(0).epsilon(tol<T>()));
      if (a_r == T(0)) CHECK(d.fr2 == T(0));
      if (a_t == T(0)) CHECK(d.ft2 == T(0));
      if (a_s == T(0)) CHECK(d.fs2 == T(0));
      if (a_s != T(0) && a_r == T(0) && a_t == T(0)) CHECK(d.shear_force.x == doctest::Approx(Rs).epsilon(0.002));
    } else {
      CHECK(d.normal_force == doctest::Approx(mode == FailureMode::tension ? -Rnt : Rnc).epsilon(0.002));
    }
    return;
  }
  FAIL("no breakage");
}

}  // namespace

TEST_CASE_TEMPLATE("breakage on every pure and combined path at the hand value of Eqs. 9-13", T, float, double) {
  for (bool serial : {false, true})
    for (Path p : {Path::tension, Path::compression, Path::shear, Path::rolling, Path::twisting,
                   Path::shear_rolling, Path::shear_twisting})
      check_breakage<T>({p, serial});
}

TEST_CASE_TEMPLATE("an unbreakable bond holds any load", T, float, double) {
  Rig<T> rig;
  rig.form(T(0.29) * T(2) * R0<T>, T(0), false);
  for (int i = 0; i < 100; ++i) {
    const auto r = rig.move(T(-1e-8), {T(1e-8), 0, 0});
    CHECK(!r.event.occurred());
  }
  CHECK(rig.s.bond == BondKind::parallel);
}

TEST_CASE_TEMPLATE("parallel breakage drops the bond loads at once; the contact goes on", T, float, double) {
  Rig<T> rig;
  const T Db = T(0.29) * T(2) * R0<T>;
  rig.form(Db, T(0));
  rig.move(T(2e-7), {});  // in contact: the unbonded part carries Kn,p un
  const T Fn_p = rig.Kn_p() * T(2e-7);
  typename Rig<T>::Law::Result r;
  for (int i = 0; i < 100000 && !r.event.occurred(); ++i) r = rig.move(T(0), {}, {T(1e-4), 0, 0});
  REQUIRE(r.event.occurred());
  CHECK(r.loads.normal_force == doctest::Approx(Fn_p).epsilon(tol<T>()));  // only the unbonded part
  CHECK(std::abs(r.loads.moment.x) <= T(0.25) * T(4) * Fn_p * Db / T(2) * T(1.0001));  // roller limit (Rc = Rb now)
  CHECK(r.state.reference_overlap == T(0));
  r = rig.move(T(0), {});
  CHECK(r.loads.normal_force == doctest::Approx(Fn_p).epsilon(tol<T>()));
}


namespace {

// Rodrigues rotation of v by angle |axis_angle| about its direction (test only).
template <class T>
Vec3<T> rotate(const Vec3<T>& v, const Vec3<T>& axis_angle) {
  const long double a = std::sqrt(static_cast<long double>(bondlaw::squared_norm(axis_angle)));
  if (a == 0) return v;
  const Vec3<T> e = axis_angle * T(1 / a);
  const T c = T(std::cos(a)), s = T(std::sin(a));
  return v * c + bondlaw::cross(e, v) * s + e * (bondlaw::dot(e, v) * (T(1) - c));
}

}  // namespace

TEST_CASE_TEMPLATE("objectivity: a rigidly spinning loaded pair keeps its loads, turned with the pair", T, float,
                   double) {
  for (const Vec3<T> axis : {Vec3<T>{0, 0, 1}, Vec3<T>{1, 0, 0}, Vec3<T>{T(0.48), T(-0.6), T(0.64)}}) {
    for (bool bonded : {true, false}) {
      Rig<T> rig;
      if (bonded) rig.form(T(0.29) * T(2) * R0<T>, T(0));
      rig.move(T(2e-7), {});
      // Load it: shear in x, rolling about y, twist about z (the sliding pair slides in x).
      for (int i = 0; i < 50; ++i) rig.move(T(0), {T(bonded ? 2e-10 : 2e-8), 0, 0}, {0, T(2e-6), T(2e-6)});
      const auto loaded = rig.move(T(0), {});
      // Now spin the pair rigidly about `axis` through sphere 1's centre, Omega dt = 1e-3 rad.
      const T dt = rig.k.dt;
      const Vec3<T> omega = axis * T(1e-3 / static_cast<double>(dt));
      Vec3<T> x1{}, x2{0, 0, T(2) * R0<T> - rig.k.overlap};
      const int steps = 6000;  // 6 rad in total
      typename Rig<T>::Law::Result r = loaded;
      for (int i = 1; i <= steps; ++i) {
        x2 = rotate(Vec3<T>{0, 0, T(2) * R0<T> - T(2e-7)}, omega * (dt * T(i)));
        const Vec3<T> v1{}, v2 = bondlaw::cross(omega, x2);
        rig.k = bondlaw::contact_kinematics(x1, v1, omega, R0<T>, x2, v2, omega, R0<T>, dt);
        r = rig.bonded ? rig.law.step(rig.s, rig.bond, rig.k) : rig.law.step(rig.s, rig.k);
        rig.s = r.state;
      }
      const Vec3<T> total = omega * (dt * T(steps));
      const Vec3<T> expected_force = rotate(loaded.loads.force, total);
      const Vec3<T> expected_moment = rotate(loaded.loads.moment, total);
      const T f_tol = T(sizeof(T) == 4 ? 2e-3 : 1e-5);
      INFO("axis ", axis.x, " ", axis.y, " ", axis.z, " bonded ", bonded);
      CHECK(bondlaw::norm(r.loads.force) == doctest::Approx(bondlaw::norm(loaded.loads.force)).epsilon(f_tol));
      CHECK(bondlaw::norm(r.loads.moment) == doctest::Approx(bondlaw::norm(loaded.loads.moment)).epsilon(f_tol));
      CHECK(bondlaw::norm(r.loads.force - expected_force) <= f_tol * bondlaw::norm(loaded.loads.force));
      CHECK(bondlaw::norm(r.loads.moment - expected_moment) <= f_tol * bondlaw::norm(loaded.loads.moment));
      // The torsional moment keeps its sign (it is stored along the normal).
      CHECK(r.state.twisting_moment == doctest::Approx(loaded.state.twisting_moment).epsilon(f_tol));
    }
  }
}

TEST_CASE_TEMPLATE("a history vector lying along the new normal gives no NaN", T, float, double) {
  Rig<T> rig;
  rig.form(T(0.29) * T(2) * R0<T>, T(0));
  rig.move(T(1e-7), {T(1e-9), 0, 0}, {T(1e-5), 0, 0});
  rig.k.normal = {1, 0, 0};  // the normal jumps onto the stored vectors
  rig.k.frame_rotation = {};
  const auto r = rig.law.step(rig.s, rig.bond, rig.k);
  for (T v : {r.loads.force.x, r.loads.force.y, r.loads.force.z, r.loads.moment.x, r.loads.moment.y,
              r.loads.moment.z})
    CHECK(std::isfinite(v));
  CHECK(std::abs(r.state.shear_force.x) <= T(1e-6) * bondlaw::norm(rig.s.shear_force) + T(0));
  rig.k.normal = {0, 0, -1};  // flips
  const auto flipped = rig.law.step(r.state, rig.bond, rig.k);
  CHECK(std::isfinite(bondlaw::norm(flipped.loads.force)));
}

TEST_CASE_TEMPLATE("pair symmetry: swapping the spheres gives equal and opposite loads", T, float, double) {
  bondlaw::ContactLaw<T> law;
  const T R1 = T(1e-4), R2 = T(1.6e-4);
  const auto bond = law.make_bond(R1, R2, T(1e-4), T(0));
  auto s12 = law.form_bond({}, bond, T(1e-7)), s21 = s12;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  Vec3<T> x1{}, x2{T(0.3e-4), T(-0.2e-4), R1 + R2 - T(1e-7)};
  x2 = x2 * ((R1 + R2 - T(1e-7)) / bondlaw::norm(x2));
  for (int i = 0; i < 300; ++i) {
    const Vec3<T> v1{T(u(rng) * 1e-3), T(u(rng) * 1e-3), T(u(rng) * 1e-3)}, v2{T(u(rng) * 1e-3), T(u(rng) * 1e-3), T(u(rng) * 1e-3)};
    const Vec3<T> w1{T(u(rng) * 10), T(u(rng) * 10), T(u(rng) * 10)}, w2{T(u(rng) * 10), T(u(rng) * 10), T(u(rng) * 10)};
    const T dt = T(1e-8);
    const auto k12 = bondlaw::contact_kinematics(x1, v1, w1, R1, x2, v2, w2, R2, dt);
    const auto k21 = bondlaw::contact_kinematics(x2, v2, w2, R2, x1, v1, w1, R1, dt);
    const auto r12 = law.step(s12, bond, k12), r21 = law.step(s21, bond, k21);
    s12 = r12.state;
    s21 = r21.state;
    const T scale = bondlaw::norm(r12.loads.force) + T(1e-30);
    CHECK(bondlaw::norm(r12.loads.force + r21.loads.force) <= 64 * test::eps<T> * scale);
    CHECK(bondlaw::norm(r12.loads.moment + r21.loads.moment) <=
          64 * test::eps<T> * (bondlaw::norm(r12.loads.moment) + T(1e-30)));
    const auto s1 = bondlaw::sphere_loads(r12.loads, k12), s2 = bondlaw::sphere_loads(r21.loads, k21);
    CHECK(bondlaw::norm(s1.torque1 - s2.torque2) <= 64 * test::eps<T> * (bondlaw::norm(s1.torque1) + T(1e-30)));
    x1 += v1 * dt;
    x2 += v2 * dt;
  }
}

namespace {

// A random path of a bonded pair to breakage, for the step_bond and
// step_in_place tests: normal +z, shear and rolling with a steady drift
// along y, the overlap wandering, the frame turning a little every step.
template <class T>
struct RandomBondPath {
  std::mt19937 rng;
  std::uniform_real_distribution<T> u{T(-1), T(1)};
  T Db;
  bondlaw::ContactKinematics<T> k{};

  RandomBondPath(unsigned seed, T bond_diameter, T Hb) : rng(seed), Db(bond_diameter) {
    k.normal = {0, 0, 1};
    k.radius1 = k.radius2 = R0<T>;
    k.dt = T(1e-7);
    k.overlap = Hb > 0 ? -Hb : T(1e-7);  // a parallel bond forms on a loaded contact
  }

  const bondlaw::ContactKinematics<T>& next() {
    const T step_size = T(2e-9);
    const Vec3<T> d{u(rng) * step_size, T(0.5) * step_size, u(rng) * step_size};
    k.overlap += d.z * T(0.1);
    k.contact_velocity = d * (T(1) / k.dt);
    k.relative_angular_velocity = Vec3<T>{u(rng), T(1), u(rng)} * (step_size / Db / k.dt);
    k.frame_rotation = Vec3<T>{u(rng), u(rng), u(rng)} * T(1e-4);
    return k;
  }
};

}  // namespace

TEST_CASE_TEMPLATE("step_bond: the bond's share of step, for hosts that supply the unbonded contact", T, float, double) {
  using Law = bondlaw::ContactLaw<T>;
  const Law law;
  const T Db = T(0.29) * T(2) * R0<T>;
  for (const T Hb : {T(0), T(0.05) * Db}) {
    CAPTURE(Hb);
    const auto bond = law.make_bond(R0<T>, R0<T>, Db, Hb);
    RandomBondPath<T> path(7, Db, Hb);
    typename Law::State whole = law.form_bond({}, bond, path.k.overlap), share = whole, contact{};
    bool broke = false;
    for (int i = 0; i < 20000 && !broke; ++i) {
      const auto& k = path.next();
      const auto full = law.step(whole, bond, k);
      const auto part = law.step_bond(share, bond, k);
      auto expected = part.loads;
      if (Hb == 0) {  // parallel: the unbonded contact on its own, plus the bond
        const auto c = law.step(contact, k);
        contact = c.state;
        expected.force += c.loads.force;
        expected.moment += c.loads.moment;
        expected.normal_force += c.loads.normal_force;
      }
      REQUIRE(part.event.mode == full.event.mode);
      const T scale = bondlaw::norm(full.loads.force) + T(1e-12);
      CHECK(bondlaw::norm(expected.force - full.loads.force) <= T(64) * test::eps<T> * scale);
      CHECK(std::abs(expected.normal_force - full.loads.normal_force) <= T(64) * test::eps<T> * scale);
      CHECK(bondlaw::norm(expected.moment - full.loads.moment) <=
            T(64) * test::eps<T> * (bondlaw::norm(full.loads.moment) + scale * Db));
      broke = full.event.occurred();
      if (broke) CHECK(part.state.bond == BondKind::none);
      whole = full.state;
      share = part.state;
    }
    CHECK(broke);  // the path ends in breakage
  }
}

TEST_CASE_TEMPLATE("step_in_place: the pure steps' numbers, bit for bit, through breakage and after", T, float,
                   double) {
  using Law = bondlaw::ContactLaw<T>;
  const Law law;
  const T Db = T(0.29) * T(2) * R0<T>;
  const auto same_loads = [](const bondlaw::ContactLoads<T>& a, const bondlaw::ContactLoads<T>& b) {
    return a.force == b.force && a.moment == b.moment && a.normal_force == b.normal_force;
  };
  for (const bool bond_share_only : {false, true}) {
    for (const T Hb : {T(0), T(0.05) * Db}) {
      CAPTURE(Hb);
      CAPTURE(bond_share_only);
      const auto bond = law.make_bond(R0<T>, R0<T>, Db, Hb);
      RandomBondPath<T> path(9, Db, Hb);
      typename Law::State pure = law.form_bond({}, bond, path.k.overlap), in_place = pure;
      int breakages = 0, steps_after = 0;
      for (int i = 0; i < 20000 && steps_after < 50; ++i) {
        const auto& k = path.next();
        const bool bonded = pure.bond != BondKind::none;
        bondlaw::ContactLoads<T> loads{{T(1), T(2), T(3)}, {T(4), T(5), T(6)}, T(7)};  // overwritten
        typename Law::Result r;
        typename Law::Event e;
        if (!bonded) {
          r = law.step(pure, k);
          e = law.step_in_place(in_place, k, loads);
          ++steps_after;
        } else if (bond_share_only) {
          r = law.step_bond(pure, bond, k);
          e = law.step_bond_in_place(in_place, bond, k, loads);
        } else {
          r = law.step(pure, bond, k);
          e = law.step_in_place(in_place, bond, k, loads);
        }
        REQUIRE(r.state == in_place);
        REQUIRE(same_loads(r.loads, loads));
        REQUIRE(r.event.mode == e.mode);
        REQUIRE(r.event.fn == e.fn);
        REQUIRE(r.event.diagnostics.fs2 == e.diagnostics.fs2);
        REQUIRE(r.event.diagnostics.shear_force == e.diagnostics.shear_force);
        breakages += e.occurred();
        pure = r.state;
      }
      CHECK(breakages == 1);
      CHECK(steps_after == 50);
    }
  }
}

TEST_CASE_TEMPLATE("bond_failure: Eq. 13's terms of an intact bond by hand, crossing 1 where the step breaks it", T,
                   float, double) {
  Rig<T> rig;
  const T Db = T(0.29) * T(2) * R0<T>;
  rig.form(Db, T(0));
  rig.move(T(-1e-8), {});  // a little tension: fn below its value at rest
  const T Rnc = rig.bond.strength.Rnc, Rnt = rig.bond.strength.Rnt, range = Rnc + Rnt;
  const auto S = [](T fn, T k1, T k2, T k3) { return fn * (k1 + k2 * std::pow(-std::log(fn), k3)); };
  T last_sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const typename Rig<T>::Law::State before = rig.s;
    const auto r = rig.move(T(0), {T(2e-10), 0, 0}, {0, T(1e-6), T(1e-6)});
    if (r.event.occurred()) {
      INFO("broke after ", i, " steps; last intact sum ", last_sum);
      CHECK(last_sum < T(1));
      CHECK(r.event.diagnostics.fs2 + r.event.diagnostics.fr2 + r.event.diagnostics.ft2 >= T(1));
      CHECK(i > 10);
      (void)before;
      return;
    }
    const auto f = rig.law.bond_failure(rig.s, rig.bond, rig.k.overlap);
    const T Fn = rig.bond.normal_stiffness * (rig.k.overlap - rig.s.reference_overlap);
    const T fn = (Fn + Rnt) / range;
    const T fs2 = squared_norm(rig.s.bond_shear_force) / (S(fn, T(0.055), T(0.439), T(0.696)) * range) /
                  (S(fn, T(0.055), T(0.439), T(0.696)) * range);
    const T Rr = S(fn, T(0), T(0.324), T(0.757)) * range * Db / T(2);
    const T Rt = S(fn, T(0.031), T(0.327), T(0.692)) * range * Db / T(2);
    const T t = sizeof(T) == 4 ? T(2e-4) : T(1e-11);
    REQUIRE(f.mode == FailureMode::intact);
    CHECK(test::relative_error(f.fn, fn) < t);
    CHECK(test::relative_error(f.fs2, fs2) < t);
    CHECK(test::relative_error(f.fr2, squared_norm(rig.s.bond_rolling_moment) / (Rr * Rr)) < t);
    CHECK(test::relative_error(f.ft2, rig.s.bond_twisting_moment * rig.s.bond_twisting_moment / (Rt * Rt)) < t);
    last_sum = f.fs2 + f.fr2 + f.ft2;
  }
  FAIL("the bond never broke");
}

TEST_CASE_TEMPLATE("bond_failure: no intact bond, empty terms", T, float, double) {
  Rig<T> rig;
  rig.form(T(0.29) * T(2) * R0<T>, T(0));
  rig.s.bond = BondKind::none;
  const auto f = rig.law.bond_failure(rig.s, rig.bond, rig.k.overlap);
  CHECK(f.mode == FailureMode::intact);
  CHECK(f.fn == T(0));
  CHECK(f.fs2 + f.fr2 + f.ft2 == T(0));
}

TEST_CASE_TEMPLATE("make_bond_from_ratio: Db = beta_b 2R (Eq. 15), the same constants as make_bond", T, float,
                   double) {
  const bondlaw::ContactLaw<T> law;
  const T R1 = T(1e-4), R2 = T(1.5e-4), beta_b = T(0.3), Hb = T(2e-6);
  const T Db = beta_b * T(2) * (T(2) * R1 * R2 / (R1 + R2));  // by hand: R = 2 R1 R2/(R1 + R2)
  const auto from_ratio = law.make_bond_from_ratio(R1, R2, beta_b, Hb);
  const auto from_diameter = law.make_bond(R1, R2, Db, Hb);
  CHECK(from_ratio.radius == doctest::Approx(Db / 2).epsilon(4 * test::eps<T>));
  CHECK(from_ratio.normal_stiffness == doctest::Approx(from_diameter.normal_stiffness).epsilon(64 * test::eps<T>));
  CHECK(from_ratio.kind == bondlaw::BondKind::serial);
  CHECK_THROWS_AS(law.make_bond_from_ratio(R1, R2, T(1.5), Hb), std::invalid_argument);  // Db > Ds
}
