// Host-code adapters: Eigen vectors and raw arrays in, the law's plain types
// out, without copies of the host's buffers (Eigen::Map views).
//
// Raw-array convention: positions, velocities, angular velocities, forces and
// torques of sphere i at p[3*i], p[3*i+1], p[3*i+2] (array of structures, the
// layout of LAMMPS' x, v, omega, f, torque); radius[i] one scalar per sphere.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "kinematics.hpp"
#include "vec3.hpp"

namespace bondlaw {

template <class Derived>
inline Vec3<typename Derived::Scalar> to_vec3(const Eigen::MatrixBase<Derived>& v) noexcept {
  return {v(0), v(1), v(2)};
}

template <class T>
inline Eigen::Matrix<T, 3, 1> to_eigen(const Vec3<T>& v) noexcept {
  return {v.x, v.y, v.z};
}

// The kinematics helper with Eigen vectors (or Maps of host memory).
template <class D1, class D2, class D3, class D4, class D5, class D6, class T = typename D1::Scalar>
inline ContactKinematics<T> contact_kinematics(const Eigen::MatrixBase<D1>& x1, const Eigen::MatrixBase<D2>& v1,
                                               const Eigen::MatrixBase<D3>& w1, T R1, const Eigen::MatrixBase<D4>& x2,
                                               const Eigen::MatrixBase<D5>& v2, const Eigen::MatrixBase<D6>& w2, T R2,
                                               T dt) noexcept {
  return contact_kinematics(to_vec3(x1), to_vec3(v1), to_vec3(w1), R1, to_vec3(x2), to_vec3(v2), to_vec3(w2), R2, dt);
}

// Views of one sphere's 3-vector inside a host's raw array.
template <class T>
inline Eigen::Map<const Eigen::Matrix<T, 3, 1>> sphere_vector(const T* array, std::size_t i) noexcept {
  return Eigen::Map<const Eigen::Matrix<T, 3, 1>>(array + 3 * i);
}
template <class T>
inline Eigen::Map<Eigen::Matrix<T, 3, 1>> sphere_vector(T* array, std::size_t i) noexcept {
  return Eigen::Map<Eigen::Matrix<T, 3, 1>>(array + 3 * i);
}

// Kinematics of the contact between spheres i and j of raw host arrays.
template <class T>
inline ContactKinematics<T> contact_kinematics(const T* x, const T* v, const T* omega, const T* radius, std::size_t i,
                                               std::size_t j, T dt) noexcept {
  return contact_kinematics(sphere_vector(x, i), sphere_vector(v, i), sphere_vector(omega, i), radius[i],
                            sphere_vector(x, j), sphere_vector(v, j), sphere_vector(omega, j), radius[j], dt);
}

// Adds a contact's loads to spheres i and j of raw host force and torque arrays.
template <class T>
inline void add_sphere_loads(T* force, T* torque, std::size_t i, std::size_t j, const ContactLoads<T>& loads,
                             const ContactKinematics<T>& k) noexcept {
  const SphereLoads<T> s = sphere_loads(loads, k);
  sphere_vector(force, i) += to_eigen(s.force1);
  sphere_vector(torque, i) += to_eigen(s.torque1);
  sphere_vector(force, j) += to_eigen(s.force2);
  sphere_vector(torque, j) += to_eigen(s.torque2);
}

}  // namespace bondlaw
