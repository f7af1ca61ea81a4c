// Contact kinematics and sphere loads (kinematics.hpp).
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


