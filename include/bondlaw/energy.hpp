// The elastic energy a contact holds: 0.5 load^2 / stiffness for each spring
// of Table 1 (the unbonded contact) and Table 2 (the bond) as its state holds
// them (ContactLaw::elastic_energy).
#pragma once

#include <algorithm>

#include "bond.hpp"
#include "config.hpp"
#include "features.hpp"
#include "geometry.hpp"
#include "parameters.hpp"
#include "state.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"

namespace bondlaw {

// Elastic energy held by one set of springs, 0.5 load^2 / stiffness [J].
template <class T>
struct SpringEnergy {
  T normal{}, shear{}, rolling{}, twisting{};

  BONDLAW_HOST_DEVICE constexpr T total() const noexcept { return normal + shear + rolling + twisting; }
};

// The elastic energy of a contact now: the unbonded (particle) springs of
// Table 1 and the bond springs of Table 2. An intact serial bond's series
// springs carry one load each: 0.5 F^2/Kp in the particle spring and
// 0.5 F^2 (1/K - 1/Kp) in the bond spring, K the series stiffness.
template <class T>
struct ContactEnergy {
  SpringEnergy<T> particle, bond;

  BONDLAW_HOST_DEVICE constexpr T total() const noexcept { return particle.total() + bond.total(); }
};

namespace detail {

template <class T, Features F>
BONDLAW_HOST_DEVICE T rolling_stiffness_of([[maybe_unused]] const BondConstants<T, F>& b) noexcept {
  if constexpr (F.rolling) return b.rolling_stiffness;
  else return T(1);  // never used: no rolling load
}
template <class T, Features F>
BONDLAW_HOST_DEVICE T twisting_stiffness_of([[maybe_unused]] const BondConstants<T, F>& b) noexcept {
  if constexpr (F.twisting) return b.twisting_stiffness;
  else return T(1);
}


template <class T, Features F, class Shrink>
BONDLAW_HOST_DEVICE ContactEnergy<T> elastic_energy(const typename ParticleParameters<T>::Values& p,
                                                    [[maybe_unused]] const Shrink& shrink,
                                                    const ContactState<T, F>& s, const BondConstants<T, F>* bond,
                                                    T overlap, T R1, T R2) noexcept {
  ContactEnergy<T> e;
  const T R = harmonic_mean_radius(R1, R2);
  // No load, no energy: also where a stiffness is 0 (beta_c -> 0) or a direction is switched off.
  const auto half_squared_over = [](T load_squared, T stiffness) {
    return load_squared > T(0) ? T(0.5) * load_squared / stiffness : T(0);
  };
  Vec3<T> rolling_p{}, rolling_b{};
  T twisting_p = T(0), twisting_b = T(0);
  if constexpr (F.rolling) rolling_p = s.rolling_moment;
  if constexpr (F.twisting) twisting_p = s.twisting_moment;
  if constexpr (F.bonds) {
    if constexpr (F.rolling) rolling_b = s.bond_rolling_moment;
    if constexpr (F.twisting) twisting_b = s.bond_twisting_moment;
    if (bond != nullptr && s.bond == BondKind::serial) {  // locked series springs, one load each
      const ContactStiffness<T> kp = particle_stiffness(p, R, contact_radius(p.contact_size_factor, R));
      const T Fn = bond->normal_stiffness * (overlap - s.reference_overlap);
      const T loads_squared[4] = {Fn * Fn, squared_norm(s.bond_shear_force), squared_norm(rolling_b),
                                  twisting_b * twisting_b};
      const T series[4] = {bond->normal_stiffness, bond->shear_stiffness, rolling_stiffness_of(*bond),
                           twisting_stiffness_of(*bond)};
      const T particle_k[4] = {kp.normal, kp.shear, kp.rolling, kp.twisting};
      T* particle_out[4] = {&e.particle.normal, &e.particle.shear, &e.particle.rolling, &e.particle.twisting};
      T* bond_out[4] = {&e.bond.normal, &e.bond.shear, &e.bond.rolling, &e.bond.twisting};
      for (int d = 0; d < 4; ++d) {
        if (!(loads_squared[d] > T(0))) continue;
        *particle_out[d] = half_squared_over(loads_squared[d], particle_k[d]);
        *bond_out[d] = half_squared_over(loads_squared[d], series[d]) - *particle_out[d];
      }
      return e;
    }
  }
  T un0 = T(0), Rc_now = T(0);
  if constexpr (F.bonds) un0 = s.bond == BondKind::none ? s.reference_overlap : T(0);
  if constexpr (F.modification2)
    if (s.initial_contact_radius > T(0)) {  // as the step wears it (post_failure.hpp)
      const T Rc_min = contact_radius(p.contact_size_factor, R);
      Rc_now = std::max(Rc_min, shrink(s.initial_contact_radius, Rc_min, s.slip));
    }
  const ContactStiffness<T> kp =
      particle_stiffness(p, R, Rc_now > T(0) ? Rc_now : contact_radius(p.contact_size_factor, R));
  const T Fn_p = std::max(T(0), kp.normal * (overlap - un0));
  e.particle.normal = half_squared_over(Fn_p * Fn_p, kp.normal);
  e.particle.shear = half_squared_over(squared_norm(s.shear_force), kp.shear);
  if constexpr (F.rolling) e.particle.rolling = half_squared_over(squared_norm(rolling_p), kp.rolling);
  if constexpr (F.twisting) e.particle.twisting = half_squared_over(twisting_p * twisting_p, kp.twisting);
  if constexpr (F.bonds) {
    if (bond != nullptr && s.bond == BondKind::parallel) {
      const T stretch = overlap - s.reference_overlap;
      e.bond.normal = T(0.5) * bond->normal_stiffness * stretch * stretch;
      e.bond.shear = half_squared_over(squared_norm(s.bond_shear_force), bond->shear_stiffness);
      if constexpr (F.rolling) e.bond.rolling = half_squared_over(squared_norm(rolling_b), bond->rolling_stiffness);
      if constexpr (F.twisting)
        e.bond.twisting = half_squared_over(twisting_b * twisting_b, bond->twisting_stiffness);
    }
  }
  return e;
}

}  // namespace detail
}  // namespace bondlaw
