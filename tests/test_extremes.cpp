// Extreme loads and states: no NaN or inf, no spurious breakage, and float
// tracking double on a long loading-unloading path.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <limits>

#include "test_support.hpp"

using bondlaw::Vec3;

namespace {

template <class T>
bool finite(const Vec3<T>& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

template <class T>
void require_finite(const typename bondlaw::ContactLaw<T>::Result& r) {
  REQUIRE(finite(r.loads.force));
  REQUIRE(finite(r.loads.moment));
  REQUIRE(std::isfinite(r.loads.normal_force));
  REQUIRE(finite(r.state.shear_force));
  REQUIRE(finite(r.state.rolling_moment));
  REQUIRE(std::isfinite(r.state.twisting_moment));
  REQUIRE(finite(r.state.bond_shear_force));
  REQUIRE(finite(r.state.bond_rolling_moment));
  REQUIRE(std::isfinite(r.state.bond_twisting_moment));
}

template <class T>
bondlaw::ContactKinematics<T> at_rest(T R, T overlap) {
  bondlaw::ContactKinematics<T> k;
  k.normal = {0, 0, 1};
  k.radius1 = k.radius2 = R;
  k.overlap = overlap;
  k.dt = T(1e-8);
  return k;
}

}  // namespace

TEST_CASE_TEMPLATE("zero normal force with shear: the slider holds nothing, no NaN", T, float, double) {
  const bondlaw::ContactLaw<T> law;
  auto k = at_rest<T>(T(1e-4), T(0));
  k.contact_velocity = {T(1), T(-2), 0};
  k.relative_angular_velocity = {T(100), T(50), T(30)};
  typename bondlaw::ContactLaw<T>::State s{};
  for (int i = 0; i < 100; ++i) {
    const auto r = law.step(s, k);
    require_finite<T>(r);
    CHECK(r.loads.force == Vec3<T>{});
    CHECK(r.loads.moment == Vec3<T>{});
    s = r.state;
  }
}

TEST_CASE_TEMPLATE("fn exactly at 0 and 1 breaks; just inside does not (no spurious breakage)", T, float, double) {
  const bondlaw::ContactLaw<T> law;
  const auto bond = law.make_bond(T(1e-4), T(1e-4), T(5.8e-5), T(0));
  const T Kn = bond.normal_stiffness, Rnt = bond.strength.Rnt, Rnc = bond.strength.Rnc;
  const auto state = law.form_bond({}, bond, T(0));
  // Tension at Rnt (fn = 0 up to one rounding of Kn un): finite, and if it
  // breaks it is by tension; the exact boundaries are in test_failure.cpp.
  auto r = law.step(state, bond, at_rest<T>(T(1e-4), -Rnt / Kn));
  require_finite<T>(r);
  CHECK((!r.event.occurred() || r.event.mode == bondlaw::FailureMode::tension));
  r = law.step(state, bond, at_rest<T>(T(1e-4), T(-0.999) * Rnt / Kn));
  CHECK(!r.event.occurred());
  r = law.step(state, bond, at_rest<T>(T(1e-4), T(1.001) * Rnc / Kn));
  CHECK(r.event.mode == bondlaw::FailureMode::compression);
  r = law.step(state, bond, at_rest<T>(T(1e-4), T(0.999) * Rnc / Kn));
  CHECK(!r.event.occurred());
}

TEST_CASE_TEMPLATE("contact radius towards 0, Rb < beta_c R, and huge rotations per step", T, float, double) {
  // beta_c -> tiny: Rc -> 0, Table 1 rolling and twisting vanish without NaN.
  const bondlaw::ContactLaw<T> law(bondlaw::ParticleParameters<T>({.contact_size_factor = T(1e-30)}));
  // A small bond (Rb < beta_c R of the default law below) and a wide one.
  for (T beta : {T(0.05), T(0.9)}) {
    const bondlaw::ContactLaw<T> normal_law;
    for (const auto* l : {&law, &normal_law}) {
      const T R = T(1e-4);
      const auto bond = l->make_bond(R, R, beta * T(2) * R, T(0));
      auto s = l->form_bond({}, bond, T(1e-7));
      auto k = at_rest<T>(R, T(1e-7));
      k.relative_angular_velocity = {T(1e9), T(-1e9), T(1e9)};  // 10 rad per step
      k.frame_rotation = {T(3), T(-2), T(5)};                     // a rotation of ~6 rad in one step
      k.contact_velocity = {T(1e3), 0, 0};
      for (int i = 0; i < 50; ++i) {
        const auto r = l->step(s, bond, k);
        require_finite<T>(r);
        s = r.state;
      }
      CHECK(s.bond == bondlaw::BondKind::none);  // such motion breaks any bond
      CHECK(std::isfinite(s.initial_contact_radius));
    }
  }
}

TEST_CASE_TEMPLATE("overlaps of 1e-12 R and 0.5 R, a flipping normal and subnormal inputs", T, float, double) {
  const bondlaw::ContactLaw<T> law;
  const T R = T(1e-4);
  const auto bond = law.make_bond(R, R, T(5.8e-5), T(0));
  for (T overlap : {T(1e-12) * R, T(0.5) * R, std::numeric_limits<T>::denorm_min(), T(-0.5) * R}) {
    auto s = law.form_bond({}, bond, T(0));
    auto k = at_rest<T>(R, overlap);
    const T tiny = std::numeric_limits<T>::denorm_min();
    k.contact_velocity = {tiny, -tiny, tiny};
    k.relative_angular_velocity = {tiny, tiny, -tiny};
    k.frame_rotation = {tiny, 0, tiny};
    for (int i = 0; i < 20; ++i) {
      k.normal = (i % 2) ? Vec3<T>{0, 0, -1} : Vec3<T>{0, 0, 1};  // flips every step
      const auto r = law.step(s, bond, k);
      require_finite<T>(r);
      s = r.state;
    }
  }
}


TEST_CASE("float tracks double over 1e5 steps of loading and unloading") {
  // A parallel bond loaded in shear, rolling and twisting and unloaded, 50
  // cycles of 2000 steps, while the normal overlap breathes. The float loads
  // stay within 1e-4 of the double loads relative to the cycle's peak.
  const bondlaw::ContactLaw<double> law_d;
  const bondlaw::ContactLaw<float> law_f;
  const auto bond_d = law_d.make_bond(1e-4, 1e-4, 5.8e-5, 0.0);
  const auto bond_f = law_f.make_bond(1e-4f, 1e-4f, 5.8e-5f, 0.0f);
  auto sd = law_d.form_bond({}, bond_d, 1e-7);
  auto sf = law_f.form_bond({}, bond_f, 1e-7f);
  double worst = 0, peak = 0;
  for (int i = 0; i < 100000; ++i) {
    const double phase = 2 * 3.14159265358979323846 * (i % 2000) / 2000.0;
    bondlaw::ContactKinematics<double> kd;
    kd.normal = {0, 0, 1};
    kd.radius1 = kd.radius2 = 1e-4;
    kd.dt = 1e-7;
    kd.overlap = 1e-7 * (1 + 0.5 * std::sin(phase));
    kd.contact_velocity = {2e-4 * std::cos(phase), 1e-4 * std::sin(phase), 0};
    kd.relative_angular_velocity = {0.5 * std::cos(phase), 0.3 * std::cos(phase), 0.4 * std::sin(phase)};
    bondlaw::ContactKinematics<float> kf;
    kf.normal = {0, 0, 1};
    kf.radius1 = kf.radius2 = 1e-4f;
    kf.dt = 1e-7f;
    kf.overlap = float(kd.overlap);
    kf.contact_velocity = {float(kd.contact_velocity.x), float(kd.contact_velocity.y), 0};
    kf.relative_angular_velocity = {float(kd.relative_angular_velocity.x), float(kd.relative_angular_velocity.y),
                                    float(kd.relative_angular_velocity.z)};
    const auto rd = law_d.step(sd, bond_d, kd);
    const auto rf = law_f.step(sf, bond_f, kf);
    REQUIRE(!rd.event.occurred());
    REQUIRE(!rf.event.occurred());
    sd = rd.state;
    sf = rf.state;
    const bondlaw::Vec3<double> f{rf.loads.force.x, rf.loads.force.y, rf.loads.force.z};
    peak = std::max(peak, bondlaw::norm(rd.loads.force));
    worst = std::max(worst, bondlaw::norm(f - rd.loads.force));
  }
  MESSAGE("float vs double over 1e5 steps: worst force difference ", worst / peak, " of the peak force");
  CHECK(worst <= 1e-4 * peak);
}

TEST_CASE_TEMPLATE("make_bond refuses geometry whose constants the step cannot square, naming the constant", T, float,
                   double) {
  const bondlaw::ContactLaw<T> law;
  const bool is_double = sizeof(T) == 8;
  const T R = T(1e-4), Db = T(0.29) * T(2) * R;
  struct Case {
    T R1, Db, Hb;
    const char* names;
  };
  // Hb/Db past exp(C2 m)'s overflow (Eq. 10a); huge spheres (Kr,p = 0.25 Kn,p Rc^2 ~ R^3); a vanishing bond.
  const Case cases[] = {{R, Db, T(is_double ? 1000 : 130) * Db, "Rnc (Eqs. 9a, 10a"},
                        {T(is_double ? 1e60 : 1e8), T(1e-3), T(0), "Kr,p (Table 1"},
                        {R, T(is_double ? 1e-200 : 1e-25), T(0), "Rnc"}};
  for (const Case& c : cases) {
    std::string message;
    try {
      (void)law.make_bond(c.R1, c.R1, c.Db, c.Hb);
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
    INFO(message);
    CHECK(message.find(c.names) != std::string::npos);
    CHECK(message.find("valid range") != std::string::npos);
  }
}

TEST_CASE_TEMPLATE("every bond make_bond accepts steps finitely, intact, at breakage and after", T, float, double) {
  const bondlaw::ContactLaw<T> law;
  // Radii across the whole range make_bond takes and past both of its ends.
  const T big = sizeof(T) == 8 ? T(1e60) : T(1e8), small = sizeof(T) == 8 ? T(1e-60) : T(1e-8);
  int accepted = 0, refused = 0;
  for (const T R : test::log_grid(small, big, 25))
    for (const T beta : {T(1e-6), T(0.01), T(0.29), T(1)})
      for (const T m : {T(0), T(0.05), T(1), T(100), T(1000)}) {
        const T Db = beta * T(2) * R, Hb = m * Db;
        typename bondlaw::ContactLaw<T>::Bond bond;
        try {
          bond = law.make_bond(R, R, Db, Hb);
        } catch (const std::invalid_argument&) {
          ++refused;
          continue;
        }
        ++accepted;
        // Motion scaled to the geometry: per step 1e-4 R of shear and
        // normal travel (in, then out), 1e-4 rad of rolling and twisting.
        auto s = law.form_bond({}, bond, -Hb);
        auto k = at_rest<T>(R, -Hb);
        for (int i = 0; i < 400; ++i) {
          const T dn = (i < 100 ? T(1e-4) : T(-2e-4)) * R;
          k.overlap += dn;
          k.contact_velocity = Vec3<T>{T(1e-4) * R, T(0.5e-4) * R, dn} * (T(1) / k.dt);
          k.relative_angular_velocity = Vec3<T>{T(1e-4), T(-1e-4), T(1e-4)} * (T(1) / k.dt);
          k.frame_rotation = {T(1e-4), 0, 0};
          const auto r = law.step(s, bond, k);
          INFO("R = ", R, ", Db = ", Db, ", Hb = ", Hb, ", step ", i);
          require_finite<T>(r);
          s = r.state;
        }
      }
  MESSAGE(accepted, " geometries accepted, ", refused, " refused");
  CHECK(accepted > 150);  // 318 double, 198 float
  CHECK(refused > 150);
}
