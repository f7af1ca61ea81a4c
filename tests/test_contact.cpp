// The contact law (contact.hpp): Table 1 responses, parallel and serial
// composition, breakage on every loading path against hand values of
// Eqs. 9-13, post-failure rules, objectivity, energy and pair symmetry.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>
#include <type_traits>

#include "test_support.hpp"

using bondlaw::BondKind;
using bondlaw::FailureMode;
using bondlaw::Features;
using bondlaw::Vec3;

namespace {

template <class T>
constexpr T R0 = T(1e-4);  // sphere radius of the tests [m]

// Imposes relative motion on one contact with a fixed normal (+z) and steps the law.
template <class T, Features F = bondlaw::full_model>
struct Rig {
  using Law = bondlaw::ContactLaw<T, F>;
  Law law;
  typename Law::State s{};
  typename Law::Bond bond{};
  bool bonded = false;
  bondlaw::ContactKinematics<T> k{};

  explicit Rig(Law l = Law{}) : law(l) {
    k.normal = {0, 0, 1};
    k.radius1 = k.radius2 = R0<T>;
    k.dt = T(1e-7);
  }

  void form(T Db, T Hb, bool breakable = true) {
    bond = law.make_bond(R0<T>, R0<T>, Db, Hb, breakable);
    k.overlap = -Hb;
    s = law.form_bond(s, bond, k.overlap);
    bonded = true;
  }

  // Overlap change, relative shear displacement of the contact points, relative rotation (w1 - w2) dt.
  typename Law::Result move(T d_overlap, Vec3<T> d_shear, Vec3<T> d_rotation = {}) {
    k.overlap += d_overlap;
    k.contact_velocity = d_shear * (T(1) / k.dt) + Vec3<T>{0, 0, d_overlap / k.dt};
    k.relative_angular_velocity = d_rotation * (T(1) / k.dt);
    auto r = bonded ? law.step(s, bond, k) : law.step(s, k);
    s = r.state;
    return r;
  }

  T Kn_p() const { return T(2) * law.particle()->youngs_modulus * R0<T>; }
  T Rc() const { return law.particle()->contact_size_factor * R0<T>; }
};

template <class T>
T tol() {
  return sizeof(T) == 4 ? T(2e-5) : T(1e-12);
}

}  // namespace

TEST_CASE_TEMPLATE("unbonded normal: Fn = Kn,p un, no tension", T, float, double) {
  Rig<T> rig;
  auto r = rig.move(T(1e-7), {});
  CHECK(r.loads.normal_force == doctest::Approx(rig.Kn_p() * 1e-7).epsilon(tol<T>()));
  CHECK(r.loads.force.z == doctest::Approx(rig.Kn_p() * 1e-7).epsilon(tol<T>()));
  r = rig.move(T(-2e-7), {});
  CHECK(r.loads.normal_force == T(0));
  CHECK(r.loads.force == Vec3<T>{});
}

TEST_CASE_TEMPLATE("unbonded tangential, rolling and twisting: Table 1 slopes, then the peak holds", T, float,
                   double) {
  Rig<T> rig;
  const T un = T(1e-7);
  rig.move(un, {});
  const T Fn = rig.Kn_p() * un, Ks = rig.Kn_p() / T(5), Rc = rig.Rc();
  const T Kr = T(0.25) * rig.Kn_p() * Rc * Rc, Kt = T(0.5) * Ks * Rc * Rc;
  const T Fs_peak = T(0.5) * Fn, Mr_peak = T(0.25) * T(4) * Fn * Rc, Mt_peak = T(0.65) * T(0.5) * Fn * Rc;
  // Shear along x, rolling about y, twisting about z, all at once: each direction is independent.
  const T du = Fs_peak / Ks / T(100), dthr = Mr_peak / Kr / T(80), dtht = Mt_peak / Kt / T(60);
  for (int i = 1; i <= 200; ++i) {
    const auto r = rig.move(T(0), {du, 0, 0}, {0, dthr, dtht});
    INFO("step ", i);
    const T fs = r.state.shear_force.x, mr = r.state.rolling_moment.y, mt = r.state.twisting_moment;
    if (i < 100) CHECK(fs == doctest::Approx(Ks * du * T(i)).epsilon(tol<T>()));
    else CHECK(fs == doctest::Approx(Fs_peak).epsilon(tol<T>()));
    if (i < 80) CHECK(mr == doctest::Approx(Kr * dthr * T(i)).epsilon(tol<T>()));
    else CHECK(mr == doctest::Approx(Mr_peak).epsilon(tol<T>()));
    if (i < 60) CHECK(mt == doctest::Approx(Kt * dtht * T(i)).epsilon(tol<T>()));
    else CHECK(mt == doctest::Approx(Mt_peak).epsilon(tol<T>()));
    CHECK(std::abs(r.state.shear_force.y) == T(0));
    CHECK(r.loads.moment.y == mr);
    CHECK(r.loads.moment.z == mt);
  }
  // Reversal unloads elastically from the peak.
  const auto back = rig.move(T(0), {-du, 0, 0});
  CHECK(back.state.shear_force.x == doctest::Approx(Fs_peak - Ks * du).epsilon(tol<T>()));
}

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

// The frame turn against Rodrigues' formula in long double: the Cayley
// rotation by theta is the rotation about theta by 2 atan(|theta|/2); then
// the increment is added and the sum projected onto the plane normal to n.
template <class T>
Vec3<long double> reference_advance(const Vec3<T>& theta, const Vec3<T>& normal, const Vec3<T>& v,
                                    const Vec3<T>& rate, T scale) {
  using L = long double;
  const Vec3<L> t{theta.x, theta.y, theta.z}, n{normal.x, normal.y, normal.z}, x{v.x, v.y, v.z};
  const L size = bondlaw::norm(t);
  const L angle = 2 * std::atan(size / 2);
  Vec3<L> turned = x;
  if (size > 0) {
    const Vec3<L> axis = t * (L(1) / size);
    turned = x * std::cos(angle) + bondlaw::cross(axis, x) * std::sin(angle) +
             axis * (bondlaw::dot(axis, x) * (1 - std::cos(angle)));
  }
  const Vec3<L> w = turned + Vec3<L>{rate.x, rate.y, rate.z} * L(scale);
  return w - n * bondlaw::dot(w, n);
}

TEST_CASE_TEMPLATE("frame turn: Rodrigues' rotation, increment, projection; the paired and four-wide advances "
                   "equal single ones",
                   T, float, double) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto random_vector = [&](double size) { return Vec3<T>{T(size * u(rng)), T(size * u(rng)), T(size * u(rng))}; };
  long double worst = 0, worst_pair = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double angle_scale = trial % 4 == 0 ? 1.0 : (trial % 4 == 1 ? 1e-3 : (trial % 4 == 2 ? 1e-7 : 0.0));
    const Vec3<T> theta = random_vector(angle_scale);
    Vec3<T> n = random_vector(1);
    n = n * (T(1) / bondlaw::norm(n));
    const Vec3<T> a = random_vector(3), b = random_vector(1e-3), rate_a = random_vector(1), rate_b = random_vector(2);
    const T scale_a = T(0.5), scale_b = T(1e-4);
    const auto turn = bondlaw::detail::frame_turn(theta, n);
    const Vec3<T> single_a = turn(a, rate_a, scale_a), single_b = turn(b, rate_b, scale_b);
    const auto pair = bondlaw::detail::advance_pair(turn, a, rate_a, scale_a, b, rate_b, scale_b);
    const auto error = [](const Vec3<T>& value, const Vec3<long double>& reference, long double size) {
      return bondlaw::norm(Vec3<long double>{value.x, value.y, value.z} - reference) / size;
    };
    const long double size_a = bondlaw::norm(a) + bondlaw::norm(rate_a) * scale_a;
    const long double size_b = bondlaw::norm(b) + bondlaw::norm(rate_b) * scale_b;
    worst = std::max({worst, error(single_a, reference_advance(theta, n, a, rate_a, scale_a), size_a),
                      error(single_b, reference_advance(theta, n, b, rate_b, scale_b), size_b)});
    worst_pair = std::max({worst_pair, error(pair.first, {single_a.x, single_a.y, single_a.z}, size_a),
                           error(pair.second, {single_b.x, single_b.y, single_b.z}, size_b)});
    // Four at once (the parallel bond's set): lanes 0 and 2 take the first
    // rate, 1 and 3 the second, each lane its own scale.
    const Vec3<T> c = random_vector(1e3), d = random_vector(1e-6);
    const T scale_c = T(3), scale_d = T(1e-9);
    const auto quad = bondlaw::detail::advance_quad(turn, a, b, c, d, rate_a, rate_b, scale_a, scale_b, scale_c, scale_d);
    const Vec3<T> singles[4] = {single_a, single_b, turn(c, rate_a, scale_c), turn(d, rate_b, scale_d)};
    const long double sizes[4] = {size_a, size_b, bondlaw::norm(c) + bondlaw::norm(rate_a) * scale_c,
                                  bondlaw::norm(d) + bondlaw::norm(rate_b) * scale_d};
    for (int lane = 0; lane < 4; ++lane)
      worst_pair = std::max(worst_pair, error(quad.v[lane], {singles[lane].x, singles[lane].y, singles[lane].z},
                                              sizes[lane]));
    // The result lies in the new tangent plane.
    CHECK(std::abs(bondlaw::dot(single_a, n)) <= T(8) * test::eps<T> * T(size_a));
  }
  CHECK(worst <= 4 * test::eps<T>);
  CHECK(worst_pair <= 2 * test::eps<T>);  // the same operations lane by lane; only FMA contraction may differ
}

TEST_CASE_TEMPLATE("energy: a closed elastic cycle returns its work; sliding dissipates", T, float, double) {
  const auto work_of_cycle = [](bool slide) {
    Rig<T> rig;
    rig.form(T(0.29) * T(2) * R0<T>, T(0));
    rig.move(T(2e-7), {});
    const T amplitude = slide ? T(4e-7) : T(2e-10);
    long double work = 0;
    auto previous = rig.move(T(0), {});
    const int n = 400;
    for (int i = 1; i <= n; ++i) {
      const long double phase = 2 * 3.14159265358979323846L * i / n;
      const long double prev_phase = 2 * 3.14159265358979323846L * (i - 1) / n;
      const T du = amplitude * T(std::sin(phase) - std::sin(prev_phase));
      const T dn = T(0.3) * amplitude * T(std::cos(phase) - std::cos(prev_phase));
      const T dr = T(5e3) * amplitude * T(std::sin(2 * phase) - std::sin(2 * prev_phase));
      const auto r = rig.move(dn, {du, 0, 0}, {0, dr, dr});
      // Trapezoidal work of the loads on the imposed motion.
      work += 0.5L * (static_cast<long double>(previous.loads.force.x) + r.loads.force.x) * du +
              0.5L * (static_cast<long double>(previous.loads.normal_force) + r.loads.normal_force) * dn +
              0.5L * (static_cast<long double>(previous.loads.moment.y) + r.loads.moment.y) * dr +
              0.5L * (static_cast<long double>(previous.loads.moment.z) + r.loads.moment.z) * dr;
      previous = r;
    }
    const long double scale = static_cast<long double>(rig.Kn_p()) * amplitude * amplitude;
    return work / scale;
  };
  const long double elastic = work_of_cycle(false), sliding = work_of_cycle(true);
  MESSAGE("cycle work / (Kn,p a^2): elastic ", static_cast<double>(elastic), ", sliding ", static_cast<double>(sliding));
  CHECK(std::fabs(elastic) <= (sizeof(T) == 4 ? 1e-3L : 1e-9L));
  CHECK(sliding > 1e-3L);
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

TEST_CASE_TEMPLATE("sphere_loads: force balance and torques about each centre", T, float, double) {
  bondlaw::ContactKinematics<T> k;
  k.normal = {0, 0, 1};
  k.radius1 = T(1);
  k.radius2 = T(2);
  k.overlap = T(0.2);
  const bondlaw::ContactLoads<T> loads{{T(1), 0, T(5)}, {0, T(0.5), T(0.25)}, T(5)};
  const auto s = bondlaw::sphere_loads(loads, k);
  CHECK(s.force1 == -s.force2);
  // Sphere 1: contact point at +0.9 z, force -F: torque = 0.9 z x (-x) - M = -0.9 y - M.
  CHECK(s.torque1.y == doctest::Approx(-0.9 - 0.5));
  CHECK(s.torque1.z == doctest::Approx(-0.25));
  // Sphere 2: contact point at -1.9 z from its centre, force +F: torque = -1.9 z x x + M = -1.9 y + M.
  CHECK(s.torque2.y == doctest::Approx(-1.9 + 0.5));
  CHECK(s.torque2.z == doctest::Approx(0.25));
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

TEST_CASE_TEMPLATE("elastic_energy: the work done on an elastic path is the energy stored, spring by spring", T, float,
                   double) {
  // Unbonded, parallel and serial contacts loaded along a path that stays
  // elastic (below every slider and strength): the trapezoidal work of the
  // loads on the imposed increments (exact for linear springs) against the
  // change of elastic_energy().
  for (int kind = 0; kind < 3; ++kind) {
    Rig<T> rig;
    const T Db = T(0.29) * T(2) * R0<T>, Hb = kind == 2 ? T(0.05) * Db : T(0);
    if (kind > 0) rig.form(Db, Hb);
    else rig.k.overlap = T(0);
    const auto energy = [&] {
      return rig.law.elastic_energy(rig.s, kind > 0 ? &rig.bond : nullptr, rig.k.overlap, R0<T>, R0<T>);
    };
    const T E0 = energy().total();
    long double work = 0;
    auto previous = rig.move(T(0), {});
    const int n = 200;
    for (int i = 1; i <= n; ++i) {
      const T du = T(i <= n / 2 ? 1e-11 : -0.5e-11), dr = T(i <= n / 2 ? 1e-7 : -0.3e-7);
      const T overlap_before = rig.k.overlap;
      const auto r = rig.move(T(2e-10), {du, T(0.5) * du, 0}, {dr, 0, T(0.7) * dr});
      const long double dn = (long double)rig.k.overlap - overlap_before;  // as rounded into the overlap
      REQUIRE(!r.event.occurred());
      work += 0.5L * ((long double)previous.loads.force.x + r.loads.force.x) * du +
              0.5L * ((long double)previous.loads.force.y + r.loads.force.y) * (0.5L * du) +
              0.5L * ((long double)previous.loads.normal_force + r.loads.normal_force) * dn +
              0.5L * ((long double)previous.loads.moment.x + r.loads.moment.x) * dr +
              0.5L * ((long double)previous.loads.moment.z + r.loads.moment.z) * (0.7L * dr);
      previous = r;
    }
    const auto e = energy();
    INFO("kind ", kind, ": work ", (double)work, ", energy change ", (double)(e.total() - E0));
    CHECK(test::relative_error(e.total() - E0, work) < (sizeof(T) == 4 ? 1e-4 : 1e-10));
    // Each spring by hand: 0.5 load^2 / stiffness.
    const T Kn_p = rig.Kn_p(), Ks_p = Kn_p / T(5), Rc = rig.Rc();
    const T Kr_p = T(0.25) * Kn_p * Rc * Rc, Kt_p = T(0.5) * Ks_p * Rc * Rc;
    const T t = sizeof(T) == 4 ? T(1e-5) : T(1e-13);
    if (kind == 2) {  // series: one load per direction, shared by both springs
      const T Fn = rig.bond.normal_stiffness * (rig.k.overlap + Hb);
      CHECK(test::relative_error(e.particle.normal, T(0.5) * Fn * Fn / Kn_p) < t);
      CHECK(test::relative_error(e.particle.normal + e.bond.normal, T(0.5) * Fn * Fn / rig.bond.normal_stiffness) < t);
      const T Ms = squared_norm(rig.s.bond_shear_force), Mr = squared_norm(rig.s.bond_rolling_moment);
      CHECK(test::relative_error(e.particle.shear, T(0.5) * Ms / Ks_p) < t);
      CHECK(test::relative_error(e.particle.rolling, T(0.5) * Mr / Kr_p) < t);
      CHECK(test::relative_error(e.particle.twisting + e.bond.twisting,
                                 T(0.5) * rig.s.bond_twisting_moment * rig.s.bond_twisting_moment /
                                     rig.bond.twisting_stiffness) < t);
    } else {
      CHECK(test::relative_error(e.particle.normal, T(0.5) * Kn_p * rig.k.overlap * rig.k.overlap) < t);
      CHECK(test::relative_error(e.particle.shear, T(0.5) * squared_norm(rig.s.shear_force) / Ks_p) < t);
      CHECK(test::relative_error(e.particle.rolling, T(0.5) * squared_norm(rig.s.rolling_moment) / Kr_p) < t);
      CHECK(test::relative_error(e.particle.twisting, T(0.5) * rig.s.twisting_moment * rig.s.twisting_moment / Kt_p) <
            t);
      if (kind == 1) {
        const T d = rig.k.overlap;
        CHECK(test::relative_error(e.bond.normal, T(0.5) * rig.bond.normal_stiffness * d * d) < t);
        CHECK(test::relative_error(e.bond.rolling, T(0.5) * squared_norm(rig.s.bond_rolling_moment) /
                                                       rig.bond.rolling_stiffness) < t);
      } else {
        CHECK(e.bond.total() == T(0));
      }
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
