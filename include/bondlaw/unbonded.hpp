// Table 1: stiffness and peak resistance of the unbonded (particle-particle)
// contact. The incremental elastic-perfectly-plastic response itself is in
// <bondlaw/contact.hpp>.
#pragma once

#include "config.hpp"

namespace bondlaw {

// Kn,p = 2 Ep R.
template <class T>
BONDLAW_HOST_DEVICE constexpr T particle_normal_stiffness(T Ep, T R) noexcept { return T(2) * Ep * R; }

// Ks,p = Kn,p / xi.
template <class T>
BONDLAW_HOST_DEVICE constexpr T particle_tangential_stiffness(T Kn_p, T xi) noexcept { return Kn_p / xi; }

// Kr,p = 0.25 Kn,p Rc^2.
template <class T>
BONDLAW_HOST_DEVICE constexpr T particle_rolling_stiffness(T Kn_p, T Rc) noexcept {
  return T(0.25) * Kn_p * Rc * Rc;
}

// Kt,p = 0.5 Ks,p Rc^2.
template <class T>
BONDLAW_HOST_DEVICE constexpr T particle_twisting_stiffness(T Ks_p, T Rc) noexcept {
  return T(0.5) * Ks_p * Rc * Rc;
}

// Rc = beta_c R.
template <class T>
BONDLAW_HOST_DEVICE constexpr T contact_radius(T beta_c, T R) noexcept { return beta_c * R; }

// Slider: |Fs,p| <= mu Fn,p.
template <class T>
BONDLAW_HOST_DEVICE constexpr T sliding_limit(T mu, T Fn_p) noexcept { return mu * Fn_p; }

// Roller: |Mr,p| <= 0.25 f_c Fn,p Rc.
template <class T>
BONDLAW_HOST_DEVICE constexpr T rolling_limit(T f_c, T Fn_p, T Rc) noexcept { return T(0.25) * f_c * Fn_p * Rc; }

// Twister: |Mt,p| <= 0.65 mu Fn,p Rc.
template <class T>
BONDLAW_HOST_DEVICE constexpr T twisting_limit(T mu, T Fn_p, T Rc) noexcept { return T(0.65) * mu * Fn_p * Rc; }

}  // namespace bondlaw
