// Geometry, bond construction (Table 2 constants) and the Eq. 16 distribution.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>
#include <type_traits>

#include "test_support.hpp"

TEST_CASE_TEMPLATE("harmonic mean radius, Ds, m, n and Eq. 15 by hand", T, float, double) {
  CHECK(bondlaw::harmonic_mean_radius(T(1), T(1)) == T(1));
  CHECK(bondlaw::harmonic_mean_radius(T(1), T(3)) == doctest::Approx(1.5).epsilon(2 * test::eps<T>));
  CHECK(bondlaw::bond_particle_diameter(T(1.5)) == T(3));
  CHECK(bondlaw::bond_diameter(T(0.29), T(2e-4)) == doctest::Approx(5.8e-5).epsilon(2 * test::eps<T>));
  CHECK(bondlaw::slenderness_ratio(T(1), T(4)) == T(0.25));
  CHECK(bondlaw::size_ratio(T(2), T(0.5)) == T(4));
  // Eq. 1 at r = 0 is Hb; at r = Ds/2 it is Hb + Ds.
  CHECK(bondlaw::bond_thickness(T(0), T(0.1), T(2)) == doctest::Approx(0.1).epsilon(2 * test::eps<T>));
  CHECK(bondlaw::bond_thickness(T(1), T(0.1), T(2)) == doctest::Approx(2.1).epsilon(2 * test::eps<T>));
}

TEST_CASE_TEMPLATE("sphere volume by hand: 4/3 pi R^3, and the reference integrator's sum in double", T, float,
                   double) {
  // R = 1: 4.18879020478639098... (4 pi / 3 by hand); R = 1e-4 m: 4.18879e-12 m^3.
  CHECK(bondlaw::sphere_volume(T(1)) == doctest::Approx(4.18879020478639098).epsilon(4 * test::eps<T>));
  CHECK(bondlaw::sphere_volume(T(1e-4)) == doctest::Approx(4.18879020478639098e-12).epsilon(8 * test::eps<T>));
  CHECK(bondlaw::sphere_volume(T(0)) == T(0));
  if constexpr (std::is_same_v<T, double>)  // the expression examples/dem used: bit for bit (bond contents match)
    for (const double r : {0.8e-4, 1.0e-4, 1.2e-4, 0.123456789e-4})
      CHECK(bondlaw::sphere_volume(r) == 4.0 / 3 * 3.14159265358979323846 * r * r * r);
}
