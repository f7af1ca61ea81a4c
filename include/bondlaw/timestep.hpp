// Critical time step of explicit central-difference integration (velocity
// Verlet, leapfrog) for one contact between two spheres: stable while
// omega_max dt <= 2, omega_max^2 the largest eigenvalue of M^-1 K.
//
//   normal:           omega^2 = Kn (1/m1 + 1/m2)
//   shear + rolling:  the shear spring acts on du = u1 - u2 + R1 phi1 + R2 phi2
//                     (R1, R2: the lever arms R - un/2 that the kinematics use),
//                     the rolling spring on phi1 - phi2 (phi about n x t), so
//                     omega^2 = largest eigenvalue of [[Ks A, Ks C], [Kr C, Kr B]],
//                     A = 1/m1 + 1/m2 + R1^2/I1 + R2^2/I2, B = 1/I1 + 1/I2, C = R1/I1 - R2/I2
//   twisting:         omega^2 = Kt (1/I1 + 1/I2)
//
// The shear-rotation mode is often the stiffest: for equal solid spheres
// A = 7/m, so a bond with Ks,b = Kn,b/2.4 limits the step more than its normal spring.
// In an assembly a sphere feels all its contacts at once: apply a safety factor
// (or sum the stiffnesses per sphere). The examples take 0.2 of the smallest
// step over all contacts (docs/contact-law.md: a sphere with ~6 bonded
// neighbours and its wall contacts; 0.2 keeps the energy residual of the
// demo at 1e-4, 0.4 doubles it). ContactLaw::critical_time_step(state, bond,
// overlap, sphere1, sphere2) does it all for one contact.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "config.hpp"
#include "unbonded.hpp"

namespace bondlaw {

template <class T>
struct CriticalTimeStep {
  T normal{}, shear_rolling{}, twisting{};  // [s]; +inf for a mode without stiffness

  BONDLAW_HOST_DEVICE constexpr T min() const noexcept { return std::min(normal, std::min(shear_rolling, twisting)); }
};

template <class T>
struct SphereInertia {
  T mass{};               // [kg]
  T moment_of_inertia{};  // [kg m^2]; 0.4 m R^2 for a solid sphere
  T lever_arm{};          // centre to contact point, R - un/2 (R + Hb/2 across a serial bond's gap) [m]
};

namespace detail {
template <class T>
BONDLAW_HOST_DEVICE inline T step_for(T omega_squared) noexcept {
  return omega_squared > T(0) ? T(2) / std::sqrt(omega_squared) : std::numeric_limits<T>::infinity();
}
}  // namespace detail

// Kn, Ks [N/m], Kr, Kt [N m/rad]: a contact's stiffness (ContactLaw::stiffness gives it).
template <class T>
BONDLAW_HOST_DEVICE inline CriticalTimeStep<T> critical_time_step(T Kn, T Ks, T Kr, T Kt, const SphereInertia<T>& s1,
                                                                  const SphereInertia<T>& s2) noexcept {
  const T inv_m = T(1) / s1.mass + T(1) / s2.mass;
  const T inv_I = T(1) / s1.moment_of_inertia + T(1) / s2.moment_of_inertia;
  const T A = inv_m + s1.lever_arm * s1.lever_arm / s1.moment_of_inertia + s2.lever_arm * s2.lever_arm / s2.moment_of_inertia;
  const T C = s1.lever_arm / s1.moment_of_inertia - s2.lever_arm / s2.moment_of_inertia;
  const T p = Ks * A, q = Kr * inv_I;
  const T shear_rolling = (p + q) / T(2) + std::sqrt((p - q) * (p - q) / T(4) + Ks * Kr * C * C);
  return {detail::step_for(Kn * inv_m), detail::step_for(shear_rolling), detail::step_for(Kt * inv_I)};
}

// The same from the stiffness a contact presents (ContactLaw::stiffness).
template <class T>
BONDLAW_HOST_DEVICE inline CriticalTimeStep<T> critical_time_step(const ContactStiffness<T>& k, const SphereInertia<T>& s1,
                                                                  const SphereInertia<T>& s2) noexcept {
  return critical_time_step(k.normal, k.shear, k.rolling, k.twisting, s1, s2);
}

// A sphere as the host knows it: its radius, mass and moment of inertia.
template <class T>
struct SphereBody {
  T radius{};             // [m]
  T mass{};               // [kg]
  T moment_of_inertia{};  // [kg m^2]
};

// A solid sphere of radius R and density rho: m = 4/3 pi R^3 rho, I = 0.4 m R^2.
template <class T>
BONDLAW_HOST_DEVICE inline SphereBody<T> solid_sphere(T radius, T density) noexcept {
  const T m = T(4) / T(3) * T(3.14159265358979323846) * radius * radius * radius * density;
  return {radius, m, T(0.4) * m * radius * radius};
}

// The inertia a contact of overlap un sees: lever arm R - un/2 (across a
// serial bond's gap, un = -Hb: R + Hb/2), as the kinematics use it.
template <class T>
BONDLAW_HOST_DEVICE inline SphereInertia<T> contact_inertia(const SphereBody<T>& s, T overlap) noexcept {
  return {s.mass, s.moment_of_inertia, s.radius - overlap / T(2)};
}

}  // namespace bondlaw
