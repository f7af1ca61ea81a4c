// The host-code adapters of eigen.hpp: Eigen vectors and raw arrays in, the
// same kinematics and loads as the plain types out, without copies.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <bondlaw/eigen.hpp>
#include <vector>

#include "test_support.hpp"

TEST_CASE_TEMPLATE("Eigen and raw arrays give the plain kinematics and sphere loads", T, float, double) {
  using V = bondlaw::Vec3<T>;
  // Two spheres in a host's AoS arrays (x, v, omega, radius), as LAMMPS keeps them.
  std::vector<T> x = {T(0), T(0), T(0), T(1e-5), T(2e-5), T(1.99e-4)};
  std::vector<T> v = {T(0.01), T(0), T(-0.02), T(0), T(0.03), T(0)};
  std::vector<T> w = {T(5), T(-2), T(1), T(-1), T(0), T(3)};
  std::vector<T> r = {T(1e-4), T(1.1e-4)};
  const T dt = T(1e-7);
  const auto raw = bondlaw::contact_kinematics(x.data(), v.data(), w.data(), r.data(), 0, 1, dt);
  const auto plain = bondlaw::contact_kinematics(V{x[0], x[1], x[2]}, V{v[0], v[1], v[2]}, V{w[0], w[1], w[2]}, r[0],
                                                 V{x[3], x[4], x[5]}, V{v[3], v[4], v[5]}, V{w[3], w[4], w[5]}, r[1], dt);
  CHECK(raw.normal == plain.normal);
  CHECK(raw.overlap == plain.overlap);
  CHECK(raw.contact_velocity == plain.contact_velocity);
  CHECK(raw.relative_angular_velocity == plain.relative_angular_velocity);
  CHECK(raw.frame_rotation == plain.frame_rotation);
  // The Map views are views: writing through one changes the host's array.
  bondlaw::sphere_vector(x.data(), 1)(2) = T(3e-4);
  CHECK(x[5] == T(3e-4));
  CHECK(bondlaw::to_vec3(bondlaw::to_eigen(V{T(1), T(2), T(3)})) == V{T(1), T(2), T(3)});
  // Loads added to both spheres: sphere_loads' forces and torques, summed in place.
  bondlaw::ContactLoads<T> loads{V{T(1), T(-2), T(3)}, V{T(1e-6), T(0), T(-2e-6)}, T(3)};
  std::vector<T> force(6, T(0)), torque(6, T(0));
  bondlaw::add_sphere_loads(force.data(), torque.data(), 0, 1, loads, plain);
  bondlaw::add_sphere_loads(force.data(), torque.data(), 0, 1, loads, plain);
  const auto s = bondlaw::sphere_loads(loads, plain);
  CHECK(force[0] == T(2) * s.force1.x);
  CHECK(force[5] == T(2) * s.force2.z);
  CHECK(torque[1] == T(2) * s.torque1.y);
  CHECK(torque[3] == T(2) * s.torque2.x);
}
