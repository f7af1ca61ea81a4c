// Critical time step: hand values and the largest eigenvalue of M^-1 K by power iteration.
#include <doctest/doctest.h>

#include <array>
#include <bondlaw/bondlaw.hpp>
#include <cmath>

#include "test_support.hpp"

namespace {
// Largest eigenvalue of M^-1 (Ks a a^T + Kr b b^T) over (u1, u2, phi1, phi2), by power iteration.
double shear_rolling_reference(double Ks, double Kr, double m1, double m2, double I1, double I2, double R1,
                               double R2) {
  const std::array<double, 4> a{1, -1, R1, R2}, b{0, 0, 1, -1}, inv_mass{1 / m1, 1 / m2, 1 / I1, 1 / I2};
  std::array<double, 4> x{1, 0.3, 0.2, 0.1};
  double lambda = 0;
  for (int it = 0; it < 2000; ++it) {
    double ax = 0, bx = 0;
    for (int i = 0; i < 4; ++i) ax += a[i] * x[i], bx += b[i] * x[i];
    std::array<double, 4> y{};
    double norm = 0;
    for (int i = 0; i < 4; ++i) {
      y[i] = inv_mass[i] * (Ks * a[i] * ax + Kr * b[i] * bx);
      norm += y[i] * y[i];
    }
    norm = std::sqrt(norm);
    double xn = 0;
    for (int i = 0; i < 4; ++i) xn += x[i] * x[i];
    lambda = norm / std::sqrt(xn);
    for (int i = 0; i < 4; ++i) x[i] = y[i] / norm;
  }
  return lambda;
}
}  // namespace

TEST_CASE_TEMPLATE("critical time step: hand values for equal spheres", T, float, double) {
  const T m = T(1e-8), R = T(1e-4), I = T(0.4) * m * R * R;
  const bondlaw::SphereInertia<T> s{m, I, R};
  const T Kn = T(1e5), Ks = T(2e4), Kr = T(1e-5), Kt = T(4e-6);
  const auto dt = bondlaw::critical_time_step(Kn, Ks, Kr, Kt, s, s);
  CHECK(dt.normal == doctest::Approx(2 / std::sqrt(2 * 1e5 / 1e-8)).epsilon(8 * test::eps<T>));
  // C = 0 for equal spheres: the shear mode 7 Ks/m and the rolling mode 2 Kr/I decouple.
  const double I_d = 0.4 * 1e-8 * 1e-8;
  const double shear = 7 * 2e4 / 1e-8, rolling = 2 * 1e-5 / I_d;
  CHECK(dt.shear_rolling == doctest::Approx(2 / std::sqrt(std::max(shear, rolling))).epsilon(16 * test::eps<T>));
  CHECK(dt.twisting == doctest::Approx(2 / std::sqrt(2 * 4e-6 / I_d)).epsilon(8 * test::eps<T>));
  CHECK(dt.min() == std::min({dt.normal, dt.shear_rolling, dt.twisting}));
  // No stiffness: no limit.
  CHECK(std::isinf(bondlaw::critical_time_step(T(0), T(0), T(0), T(0), s, s).min()));
}

TEST_CASE("critical time step: the coupled shear-rolling mode matches power iteration") {
  for (double ratio : {1.0, 1.5, 4.0, 10.0}) {
    const double R1 = 1e-4, R2 = ratio * 1e-4, rho = 2650;
    const double m1 = rho * 4.18879 * R1 * R1 * R1, m2 = rho * 4.18879 * R2 * R2 * R2;
    const bondlaw::SphereInertia<double> s1{m1, 0.4 * m1 * R1 * R1, R1}, s2{m2, 0.4 * m2 * R2 * R2, R2};
    for (double Kr : {1e-7, 1e-5, 1e-3}) {
      const double Ks = 3e4;
      const auto dt = bondlaw::critical_time_step(1e5, Ks, Kr, 1e-6, s1, s2);
      const double lambda = shear_rolling_reference(Ks, Kr, m1, m2, s1.moment_of_inertia, s2.moment_of_inertia, R1, R2);
      INFO("radius ratio ", ratio, " Kr ", Kr);
      CHECK(dt.shear_rolling == doctest::Approx(2 / std::sqrt(lambda)).epsilon(1e-9));
    }
  }
}

TEST_CASE_TEMPLATE("critical time step of a contact from the law: stiffness, spheres and lever arms in one call", T,
                   float, double) {
  // A serial bond across a gap Hb: lever arms R + Hb/2 (un = -Hb), the series springs' stiffness.
  const bondlaw::ContactLaw<T> law;
  const T R1 = T(1e-4), R2 = T(1.5e-4), Hb = T(4e-6);
  const auto bond = law.make_bond(R1, R2, T(0.29) * T(2) * R1, Hb);
  const auto state = law.form_bond({}, bond, -Hb);
  const auto s1 = bondlaw::solid_sphere(R1, T(2650)), s2 = bondlaw::solid_sphere(R2, T(2650));
  // By hand: m = 4/3 pi R^3 rho, I = 0.4 m R^2.
  CHECK(s1.mass == doctest::Approx(4.0 / 3.0 * 3.141592653589793 * 1e-12 * 2650).epsilon(8 * test::eps<T>));
  CHECK(s2.moment_of_inertia == doctest::Approx(0.4 * double(s2.mass) * 2.25e-8).epsilon(8 * test::eps<T>));
  const auto k = law.stiffness(state, &bond, R1, R2);
  const auto by_hand = bondlaw::critical_time_step(k.normal, k.shear, k.rolling, k.twisting,
                                                   {s1.mass, s1.moment_of_inertia, R1 + Hb / 2},
                                                   {s2.mass, s2.moment_of_inertia, R2 + Hb / 2});
  const auto dt = law.critical_time_step(state, &bond, -Hb, s1, s2);
  CHECK(dt.normal == by_hand.normal);
  CHECK(dt.shear_rolling == by_hand.shear_rolling);
  CHECK(dt.twisting == by_hand.twisting);
  CHECK(bondlaw::critical_time_step(k, bondlaw::contact_inertia(s1, -Hb), bondlaw::contact_inertia(s2, -Hb)).min() ==
        dt.min());
  // The serial bond's springs are in series with the particles' (Eb/Ep = 0.05): softer than the particles
  // touching, whose step is shorter.
  CHECK(law.critical_time_step(typename bondlaw::ContactLaw<T>::State{}, nullptr, T(1e-7), s1, s2).min() < dt.min());
}
