// Geometry, bond construction (Table 2 constants) and the Eq. 16 distribution.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>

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
