// Contact kinematics and sphere loads (kinematics.hpp).
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <limits>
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

// The kinematics' definitions evaluated in long double from the spheres'
// states: each sphere's velocity at the contact point (lever arms R - un/2),
// the normal's rate and the mean spin about it.
TEST_CASE_TEMPLATE("contact_kinematics: every field against the definitions in long double", T, float, double) {
  using L = long double;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto random3 = [&](double scale) { return Vec3<T>{T(u(rng) * scale), T(u(rng) * scale), T(u(rng) * scale)}; };
  const auto wide = [](const Vec3<T>& a) { return Vec3<L>{L(a.x), L(a.y), L(a.z)}; };
  const auto length = [&](const Vec3<T>& a) { return std::sqrt(bondlaw::dot(wide(a), wide(a))); };
  for (int i = 0; i < 200; ++i) {
    const T R1 = T(1e-4 * (1 + 0.5 * u(rng))), R2 = T(1e-4 * (1 + 0.5 * u(rng)));
    const Vec3<T> x1 = random3(1e-3), v1 = random3(1e-2), w1 = random3(50), v2 = random3(1e-2), w2 = random3(50);
    Vec3<T> direction = random3(1);
    direction = direction * (T(1) / bondlaw::norm(direction));
    const Vec3<T> x2 = x1 + direction * ((R1 + R2) * T(1 + 1e-3 * u(rng)));
    const T dt = T(1e-7);
    const auto k = bondlaw::contact_kinematics(x1, v1, w1, R1, x2, v2, w2, R2, dt);

    const Vec3<L> branch = wide(x2) - wide(x1);
    const L distance = std::sqrt(bondlaw::dot(branch, branch));
    const Vec3<L> n = branch * (L(1) / distance);
    const L overlap = L(R1) + L(R2) - distance;
    const L arm1 = L(R1) - overlap / 2, arm2 = L(R2) - overlap / 2;
    const Vec3<L> point1 = wide(v1) + bondlaw::cross(wide(w1), n * arm1);
    const Vec3<L> point2 = wide(v2) + bondlaw::cross(wide(w2), n * -arm2);
    const Vec3<L> dv = wide(v2) - wide(v1);
    const Vec3<L> n_rate = (dv - n * bondlaw::dot(dv, n)) * (L(1) / distance);
    const Vec3<L> rotation = (bondlaw::cross(n, n_rate) + n * (bondlaw::dot(wide(w1) + wide(w2), n) / 2)) * L(dt);

    const auto close = [&](const Vec3<T>& got, const Vec3<L>& want, L scale) {
      const Vec3<L> d = wide(got) - want;
      return std::sqrt(bondlaw::dot(d, d)) <= L(64) * L(test::eps<T>) * scale;
    };
    INFO("pair ", i);
    CHECK(close(k.normal, n, 1));
    // The overlap is a difference of nearly equal lengths: its error is relative to them.
    CHECK(std::abs(L(k.overlap) - overlap) <= L(8) * L(test::eps<T>) * (L(R1) + L(R2)));
    // Each term's size: the velocities and the spins times the arms.
    const L spin = length(w1) + length(w2);
    const L speed = length(v1) + length(v2) + spin * (L(R1) + L(R2));
    CHECK(close(k.contact_velocity, point1 - point2, speed));
    CHECK(close(k.relative_angular_velocity, wide(w1) - wide(w2), spin));
    CHECK(close(k.frame_rotation, rotation, speed / (L(R1) + L(R2)) * L(dt)));
    CHECK(k.radius1 == R1);
    CHECK(k.radius2 == R2);
    CHECK(k.dt == dt);
    // From the pair's differences (what a host that gathers them has): the same numbers, bit for bit.
    const auto from_differences = bondlaw::relative_contact_kinematics(x2 - x1, v2 - v1, w1, R1, w2, R2, dt);
    CHECK(from_differences.normal == k.normal);
    CHECK(from_differences.overlap == k.overlap);
    CHECK(from_differences.contact_velocity == k.contact_velocity);
    CHECK(from_differences.relative_angular_velocity == k.relative_angular_velocity);
    CHECK(from_differences.frame_rotation == k.frame_rotation);
  }
}

// A pair moving as one rigid body (translation V, rotation Omega about a
// point P): the contact points move together and the frame turns with Omega.
TEST_CASE_TEMPLATE("contact_kinematics: a rigid pair has no contact velocity and turns with the body", T, float,
                   double) {
  const T R1 = T(1e-4), R2 = T(1.5e-4), dt = T(1e-7);
  const Vec3<T> P{T(2e-4), T(-1e-4), T(3e-4)}, V{T(0.02), T(-0.01), T(0.005)}, Omega{T(30), T(-20), T(45)};
  const Vec3<T> x1{T(1e-4), T(2e-4), T(-1e-4)};
  const Vec3<T> n = Vec3<T>{T(2), T(-1), T(2)} * T(1.0 / 3.0);
  const Vec3<T> x2 = x1 + n * (R1 + R2 - T(1e-7));
  const auto velocity = [&](const Vec3<T>& x) { return V + bondlaw::cross(Omega, x - P); };
  const auto k = bondlaw::contact_kinematics(x1, velocity(x1), Omega, R1, x2, velocity(x2), Omega, R2, dt);
  const T speed = bondlaw::norm(V) + bondlaw::norm(Omega) * (R1 + R2 + bondlaw::norm(x1 - P));
  CHECK(bondlaw::norm(k.contact_velocity) <= 64 * test::eps<T> * speed);
  CHECK(k.relative_angular_velocity == Vec3<T>{});
  CHECK(bondlaw::norm(k.frame_rotation - Omega * dt) <= 64 * test::eps<T> * bondlaw::norm(Omega) * dt);
}

TEST_CASE_TEMPLATE("checked_contact_kinematics: refuses non-finite input, bad radii and coincident centres, naming them",
                   T, float, double) {
  using V = bondlaw::Vec3<T>;
  const V x1{0, 0, 0}, x2{0, 0, T(2e-4)}, v{T(0.1), 0, 0}, w{0, T(3), 0};
  const T R = T(1e-4), dt = T(1e-8);
  const auto same = bondlaw::checked_contact_kinematics(x1, v, w, R, x2, v, w, R, dt);
  const auto plain = bondlaw::contact_kinematics(x1, v, w, R, x2, v, w, R, dt);
  CHECK(same.normal == plain.normal);
  CHECK(same.overlap == plain.overlap);
  CHECK(same.contact_velocity == plain.contact_velocity);
  CHECK(same.frame_rotation == plain.frame_rotation);
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  CHECK_THROWS_WITH_AS(bondlaw::checked_contact_kinematics(V{nan, 0, 0}, v, w, R, x2, v, w, R, dt),
                       doctest::Contains("x1 = (nan, 0, 0) is not finite"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(bondlaw::checked_contact_kinematics(x1, v, w, R, x2, V{0, inf, 0}, w, R, dt),
                       doctest::Contains("v2 = "), std::invalid_argument);
  CHECK_THROWS_WITH_AS(bondlaw::checked_contact_kinematics(x1, v, V{nan, 0, 0}, R, x2, v, w, R, dt),
                       doctest::Contains("w1 = "), std::invalid_argument);
  CHECK_THROWS_WITH_AS(bondlaw::checked_contact_kinematics(x1, v, w, -R, x2, v, w, R, dt),
                       doctest::Contains("R1 = -0.0001"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(bondlaw::checked_contact_kinematics(x1, v, w, R, x2, v, w, nan, dt),
                       doctest::Contains("R2 = nan is out of range (0, inf)"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(bondlaw::checked_contact_kinematics(x1, v, w, R, x2, v, w, R, T(0)),
                       doctest::Contains("dt = 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(bondlaw::checked_contact_kinematics(x2, v, w, R, x2, v, w, R, dt),
                       doctest::Contains("coincide"), std::invalid_argument);
  // The unchecked per-step form gives NaN there, silently: what the checked one is for.
  CHECK(std::isnan(bondlaw::contact_kinematics(x2, v, w, R, x2, v, w, R, dt).normal.x));
}
