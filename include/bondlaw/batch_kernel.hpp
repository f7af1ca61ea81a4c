// Implementation of step_batch (included by batch.hpp). Pass 1 mirrors
// ContactLaw::step operation by operation, with selects instead of branches,
// so that both paths round alike.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "batch.hpp"

#if defined(__clang__)
#define BONDLAW_VECTORIZE _Pragma("clang loop vectorize(enable) interleave(enable)")
#elif defined(__GNUC__)
#define BONDLAW_VECTORIZE _Pragma("GCC ivdep")
#else
#define BONDLAW_VECTORIZE
#endif

namespace bondlaw {

namespace detail {

template <class T>
BONDLAW_HOST_DEVICE inline Vec3<T> select(bool c, const Vec3<T>& a, const Vec3<T>& b) noexcept {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

template <class P>
inline auto load3(P* const (&a)[3], std::size_t i) noexcept {
  using T = std::remove_const_t<P>;
  return Vec3<T>{a[0][i], a[1][i], a[2][i]};
}

template <class T>
inline void store3(T* const (&a)[3], std::size_t i, const Vec3<T>& v) noexcept {
  a[0][i] = v.x;
  a[1][i] = v.y;
  a[2][i] = v.z;
}

}  // namespace detail

template <class T, Features F, class Shrink, class OnBreakage>
std::size_t step_batch(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c, const KinematicsView<T>& k,
                       const LoadsView<T>& out, std::uint8_t* flags, OnBreakage&& on_breakage) noexcept {
  const std::size_t n = c.size;
  const auto& p = law.particle().values();
  const FailureFit<T>& fit = law.fit();
  const Shrink& shrink = law.contact_shrink();
  [[maybe_unused]] const T* bound_s = fit.inverse_squared_lower_bounds(0);
  [[maybe_unused]] const T* bound_r = fit.inverse_squared_lower_bounds(1);
  [[maybe_unused]] const T* bound_t = fit.inverse_squared_lower_bounds(2);
  const T dt = k.dt;
  std::uint8_t* __restrict flag = flags;

  // Pass 1: every contact that cannot break this step.
  BONDLAW_VECTORIZE
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3<T> nrm = detail::load3(k.normal, i);
    const T un = k.overlap[i];
    const Vec3<T> vc = detail::load3(k.contact_velocity, i);
    const Vec3<T> w = detail::load3(k.relative_angular_velocity, i);
    const detail::FrameUpdate<T> turn(detail::load3(k.frame_rotation, i), nrm);

    const Vec3<T> Fs_old = detail::load3(c.shear_force, i);
    const Vec3<T> Fs_turned = turn(Fs_old);
    const Vec3<T> shear_increment = (vc - nrm * dot(vc, nrm)) * dt;
    const T twist_rate = dot(w, nrm);
    [[maybe_unused]] const Vec3<T> roll_increment = (w - nrm * twist_rate) * dt;
    [[maybe_unused]] const T twist_increment = twist_rate * dt;
    const T R = harmonic_mean_radius(k.radius1[i], k.radius2[i]);
    const T Kn_p = particle_normal_stiffness(p.youngs_modulus, R);

    bool bonded = false, serial = false, parallel = false;
    T un0 = T(0);
    if constexpr (F.bonds) {
      const std::uint8_t st = c.bond_state[i];
      bonded = st != 0;
      serial = st == static_cast<std::uint8_t>(BondState::serial);
      parallel = st == static_cast<std::uint8_t>(BondState::parallel);
      un0 = bonded ? T(0) : c.reference_overlap[i];
    }

    // Unbonded contact (Table 1).
    const T Fn_p = std::max(T(0), Kn_p * (un - un0));
    const T Ks_p = particle_tangential_stiffness(Kn_p, p.stiffness_ratio);
    const Vec3<T> Fs_p = detail::limit_magnitude(Fs_turned + shear_increment * Ks_p, sliding_limit(p.friction, Fn_p));
    Vec3<T> force = nrm * Fn_p + Fs_p;
    Vec3<T> moment{};
    T normal_force = Fn_p;
    [[maybe_unused]] Vec3<T> Mr_p{};
    [[maybe_unused]] T Mt_p{}, slip_new{};
    if constexpr (F.rolling || F.twisting) {
      T Rc = contact_radius(p.contact_size_factor, R);
      if constexpr (F.modification2) {
        const T Rc0 = c.initial_contact_radius[i];
        const bool wearing = Rc0 > T(0);
        slip_new = wearing ? c.slip[i] + norm(shear_increment) : c.slip[i];
        Rc = wearing ? std::max(Rc, shrink(Rc0, Rc, slip_new)) : Rc;
      }
      if constexpr (F.rolling) {
        Mr_p = detail::limit_magnitude(turn(detail::load3(c.rolling_moment, i)) +
                                           roll_increment * particle_rolling_stiffness(Kn_p, Rc),
                                       rolling_limit(p.crushing_factor, Fn_p, Rc));
        moment = Mr_p;
      }
      if constexpr (F.twisting) {
        Mt_p = detail::limit_value(c.twisting_moment[i] + twist_increment * particle_twisting_stiffness(Ks_p, Rc),
                                   twisting_limit(p.friction, Fn_p, Rc));
        moment += nrm * Mt_p;
      }
    }

    bool must_check = false;
    if constexpr (F.bonds) {
      // Bond springs: Table 2 (parallel) or the series springs (serial), same form.
      const T Fn_b = c.normal_stiffness[i] * (un - c.reference_overlap[i]);
      const Vec3<T> Fsb = turn(detail::load3(c.bond_shear_force, i)) + shear_increment * c.shear_stiffness[i];
      Vec3<T> bond_moment{};
      T Mr2 = T(0), Mt2 = T(0);
      [[maybe_unused]] Vec3<T> Mrb{};
      [[maybe_unused]] T Mtb{};
      if constexpr (F.rolling) {
        Mrb = turn(detail::load3(c.bond_rolling_moment, i)) + roll_increment * c.rolling_stiffness[i];
        bond_moment = Mrb;
        Mr2 = squared_norm(Mrb);
      }
      if constexpr (F.twisting) {
        Mtb = c.bond_twisting_moment[i] + twist_increment * c.twisting_stiffness[i];
        bond_moment += nrm * Mtb;
        Mt2 = Mtb * Mtb;
      }
      // check_failure's fast bound, branch-free; anything it cannot prove goes to pass 2.
      const T inv_range = c.inv_normal_range[i], inv_moment = c.inv_moment_range[i];
      const T fn = (Fn_b + c.tensile_strength[i]) * inv_range;
      const T fn_clamped = std::min(std::max(fn, T(0)), T(1));
      const int bin = FailureFit<T>::bin_of(fn_clamped);
      const T nr2 = inv_range * inv_range, mr2 = inv_moment * inv_moment;
      T upper = squared_norm(Fsb) * nr2 * bound_s[bin];
      if constexpr (F.rolling) upper += Mr2 * mr2 * bound_r[bin];
      if constexpr (F.twisting) upper += Mt2 * mr2 * bound_t[bin];
      const bool proven = fn > T(0) && fn < T(1) && upper < T(1);
      const bool breakable = (c.bond_flags[i] & ContactView<T, F>::breakable_flag) != 0;
      must_check = bonded && breakable && !proven;

      const Vec3<T> bond_force = nrm * Fn_b + Fsb;
      force = serial ? bond_force : (parallel ? force + bond_force : force);
      moment = serial ? bond_moment : (parallel ? moment + bond_moment : moment);
      normal_force = serial ? Fn_b : (parallel ? normal_force + Fn_b : normal_force);

      const bool advance_bond = bonded && !must_check;
      detail::store3(c.bond_shear_force, i, detail::select(advance_bond, Fsb, detail::load3(c.bond_shear_force, i)));
      if constexpr (F.rolling)
        detail::store3(c.bond_rolling_moment, i,
                       detail::select(advance_bond, Mrb, detail::load3(c.bond_rolling_moment, i)));
      if constexpr (F.twisting) c.bond_twisting_moment[i] = advance_bond ? Mtb : c.bond_twisting_moment[i];
    }

    // Unbonded histories advance unless the contact is a serial bond (locked)
    // or waits for pass 2.
    const bool advance_unbonded = !serial && !must_check;
    detail::store3(c.shear_force, i, detail::select(advance_unbonded, Fs_p, Fs_old));
    if constexpr (F.rolling)
      detail::store3(c.rolling_moment, i, detail::select(advance_unbonded, Mr_p, detail::load3(c.rolling_moment, i)));
    if constexpr (F.twisting) c.twisting_moment[i] = advance_unbonded ? Mt_p : c.twisting_moment[i];
    if constexpr (F.modification2) c.slip[i] = advance_unbonded ? slip_new : c.slip[i];
    detail::store3(out.force, i, force);
    detail::store3(out.moment, i, moment);
    out.normal_force[i] = normal_force;
    flag[i] = must_check ? 1 : 0;
  }

  // Pass 2: the scalar step, with the exact failure check, for the flagged contacts.
  std::size_t flagged = 0;
  if constexpr (F.bonds) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!flag[i]) continue;
      ++flagged;
      const auto r = law.step(c.state(i), c.bond(i), k.get(i));
      c.set_state(i, r.state);
      out.set(i, r.loads);
      if (r.event.occurred()) on_breakage(i, r.event);
    }
  }
  return flagged;
}

}  // namespace bondlaw
