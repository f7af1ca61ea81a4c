// Table 1: stiffness and peak resistance of the unbonded (particle-particle)
// contact, and its incremental elastic-perfectly-plastic response: springs
// advanced by this step's increments, then held to their peaks (slider,
// roller, twister). The step (step.hpp) turns the stored vectors with the
// contact frame first (frame_turn.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "config.hpp"
#include "parameters.hpp"
#include "vec3.hpp"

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

// Stiffness of a contact in each direction (Table 1, or with a bond: ContactLaw::stiffness).
template <class T>
struct ContactStiffness {
  T normal{}, shear{}, rolling{}, twisting{};
};

// Table 1's stiffnesses at harmonic radius R and contact radius Rc.
template <class T>
BONDLAW_HOST_DEVICE inline ContactStiffness<T> particle_stiffness(const typename ParticleParameters<T>::Values& p, T R,
                                                                  T Rc) noexcept {
  const T Kn = particle_normal_stiffness(p.youngs_modulus, R);
  const T Ks = particle_tangential_stiffness(Kn, p.stiffness_ratio);
  return {Kn, Ks, particle_rolling_stiffness(Kn, Rc), particle_twisting_stiffness(Ks, Rc)};
}

// Fn,p = Kn,p (un - un0), compression only (un0: Eq. 14 after a serial bond
// broke, else 0).
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE T particle_normal_force(T Kn_p, T overlap, T un0) noexcept {
  return std::max(T(0), Kn_p * (overlap - un0));
}

namespace detail {

// The slider and the roller: v scaled back onto |v| <= limit (limit >= 0),
// by limit/|v| where |v| > limit; an elastic v passes unchanged. Branching
// and branch-free, the same arithmetic (the branch-free form divides
// unconditionally: the vectorizer will not speculate a division).
template <Evaluation E, class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE Vec3<T> limit_magnitude(Vec3<T> v, T limit) noexcept {
  const T m2 = squared_norm(v);
  if constexpr (E == Evaluation::branching) {
    if (m2 > limit * limit) v *= limit / std::sqrt(std::max(m2, std::numeric_limits<T>::min()));
    return v;
  } else {
    return pick(m2 > limit * limit, v * (limit / std::sqrt(std::max(m2, std::numeric_limits<T>::min()))), v);
  }
}

// The twister: a moment along the normal held to [-limit, limit].
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr T limit_value(T v, T limit) noexcept {
  return std::min(std::max(v, -limit), limit);
}

// Table 1's response in one step: the shear and rolling springs come turned
// and incremented (frame_turn.hpp), the twisting spring is advanced here;
// each is then held to its peak (slider, roller, twister) at the normal force
// Fn,p and contact radius Rc.
template <class T>
struct UnbondedSpringLoads {
  Vec3<T> shear_force;     // Fs,p
  Vec3<T> rolling_moment;  // Mr,p (zero without rolling)
  T twisting_moment;       // Mt,p (zero without twisting)
};

template <Evaluation E, bool Rolling, bool Twisting, class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE UnbondedSpringLoads<T> unbonded_spring_loads(
    const typename ParticleParameters<T>::Values& p, T Fn_p, T Ks_p, T Rc, const Vec3<T>& shear_turned,
    [[maybe_unused]] const Vec3<T>& rolling_turned, [[maybe_unused]] T twisting_before,
    [[maybe_unused]] T twist_increment) noexcept {
  UnbondedSpringLoads<T> l{limit_magnitude<E>(shear_turned, sliding_limit(p.friction, Fn_p)), {}, T(0)};
  if constexpr (Rolling) l.rolling_moment = limit_magnitude<E>(rolling_turned, rolling_limit(p.crushing_factor, Fn_p, Rc));
  if constexpr (Twisting)
    l.twisting_moment = limit_value(twisting_before + twist_increment * particle_twisting_stiffness(Ks_p, Rc),
                                    twisting_limit(p.friction, Fn_p, Rc));
  return l;
}

}  // namespace detail

}  // namespace bondlaw
