// Implementation of step_batch (included by batch.hpp). Pass 1 mirrors
// ContactLaw::step operation by operation, with selects instead of branches,
// so that both paths round alike (tests/test_batch.cpp holds them to a few ulps).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "batch.hpp"

// (Clang vectorizes the loop by itself where it can; its loop pragma turns a
// refusal into a warning, which is an error in this project's builds.)
#if defined(__clang__)
#define BONDLAW_VECTORIZE
#elif defined(__GNUC__)
#define BONDLAW_VECTORIZE _Pragma("GCC ivdep")
#else
#define BONDLAW_VECTORIZE
#endif

// GCC schedules the kernel's ~1300 instructions per iteration better for
// register pressure with its first scheduling pass on (off by default on
// x86): ~10 % faster (docs/performance.md). Only the kernel: the scalar step
// gains nothing from it and grows by up to 34 instructions.
#if defined(__GNUC__) && !defined(__clang__) && !defined(__CUDACC__)
#define BONDLAW_KERNEL_SCHEDULING __attribute__((optimize("schedule-insns", "sched-pressure")))
#else
#define BONDLAW_KERNEL_SCHEDULING
#endif

namespace bondlaw {

namespace detail {

// By value: a conditional over two references selects an address, and Clang
// will not vectorize a loop that loads through one (the same for Rc below).
template <class T>
BONDLAW_HOST_DEVICE inline Vec3<T> select(bool c, Vec3<T> a, Vec3<T> b) noexcept {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

template <class P>
BONDLAW_INLINE auto load3(P* __restrict x, P* __restrict y, P* __restrict z, std::size_t i) noexcept {
  using T = std::remove_const_t<P>;
  return Vec3<T>{x[i], y[i], z[i]};
}

template <class T>
BONDLAW_INLINE void store3(T* __restrict x, T* __restrict y, T* __restrict z, std::size_t i, const Vec3<T>& v) noexcept {
  x[i] = v.x;
  y[i] = v.y;
  z[i] = v.z;
}

// limit_magnitude without a branch (the vectorizer will not speculate a
// division): the scale is min(1, limit / |v|), so an elastic v passes unchanged.
template <class T>
BONDLAW_INLINE Vec3<T> limit_magnitude_select(const Vec3<T>& v, T limit) noexcept {
  const T inv = T(1) / std::sqrt(std::max(squared_norm(v), std::numeric_limits<T>::min()));
  return v * std::min(T(1), limit * inv);
}

// Pass 1, a function of its own so that its vectorization does not depend on
// where step_batch is called from. Every array is a __restrict parameter: the
// loop then needs no alias checks between its ~45 arrays (GCC honours
// restrict on locals too; Clang only on parameters). WithUnbonded false: the
// bond's share only (step_bond), the unbonded arrays are not touched.
template <bool WithUnbonded, class T, Features F, class Shrink>
BONDLAW_NOINLINE BONDLAW_KERNEL_SCHEDULING std::size_t step_batch_pass1_arrays(
    const ContactLaw<T, F, Shrink>& law, const std::size_t n, const T dt,
    [[maybe_unused]] T* __restrict c_shear_force0,
    [[maybe_unused]] T* __restrict c_shear_force1,
    [[maybe_unused]] T* __restrict c_shear_force2,
    [[maybe_unused]] T* __restrict c_rolling_moment0,
    [[maybe_unused]] T* __restrict c_rolling_moment1,
    [[maybe_unused]] T* __restrict c_rolling_moment2,
    [[maybe_unused]] T* __restrict c_bond_shear_force0,
    [[maybe_unused]] T* __restrict c_bond_shear_force1,
    [[maybe_unused]] T* __restrict c_bond_shear_force2,
    [[maybe_unused]] T* __restrict c_bond_rolling_moment0,
    [[maybe_unused]] T* __restrict c_bond_rolling_moment1,
    [[maybe_unused]] T* __restrict c_bond_rolling_moment2,
    [[maybe_unused]] T* __restrict c_twisting_moment,
    [[maybe_unused]] T* __restrict c_bond_twisting_moment,
    [[maybe_unused]] T* __restrict c_reference_overlap,
    [[maybe_unused]] T* __restrict c_slip,
    [[maybe_unused]] T* __restrict c_initial_contact_radius,
    [[maybe_unused]] T* __restrict c_normal_stiffness,
    [[maybe_unused]] T* __restrict c_shear_stiffness,
    [[maybe_unused]] T* __restrict c_rolling_stiffness,
    [[maybe_unused]] T* __restrict c_twisting_stiffness,
    [[maybe_unused]] T* __restrict c_tensile_strength,
    [[maybe_unused]] T* __restrict c_inv_normal_range,
    [[maybe_unused]] T* __restrict c_inv_moment_range,
    [[maybe_unused]] std::uint8_t* __restrict c_bond_state,
    [[maybe_unused]] std::uint8_t* __restrict c_bond_flags,
    [[maybe_unused]] const T* __restrict k_normal0,
    [[maybe_unused]] const T* __restrict k_normal1,
    [[maybe_unused]] const T* __restrict k_normal2,
    [[maybe_unused]] const T* __restrict k_contact_velocity0,
    [[maybe_unused]] const T* __restrict k_contact_velocity1,
    [[maybe_unused]] const T* __restrict k_contact_velocity2,
    [[maybe_unused]] const T* __restrict k_relative_angular_velocity0,
    [[maybe_unused]] const T* __restrict k_relative_angular_velocity1,
    [[maybe_unused]] const T* __restrict k_relative_angular_velocity2,
    [[maybe_unused]] const T* __restrict k_frame_rotation0,
    [[maybe_unused]] const T* __restrict k_frame_rotation1,
    [[maybe_unused]] const T* __restrict k_frame_rotation2,
    [[maybe_unused]] const T* __restrict k_overlap,
    [[maybe_unused]] const T* __restrict k_radius1,
    [[maybe_unused]] const T* __restrict k_radius2,
    [[maybe_unused]] T* __restrict o_force0,
    [[maybe_unused]] T* __restrict o_force1,
    [[maybe_unused]] T* __restrict o_force2,
    [[maybe_unused]] T* __restrict o_moment0,
    [[maybe_unused]] T* __restrict o_moment1,
    [[maybe_unused]] T* __restrict o_moment2,
    [[maybe_unused]] T* __restrict o_normal_force,
    [[maybe_unused]] std::uint8_t* __restrict flag) noexcept {
  // Parameters by value: a load through a reference inside the loop could
  // alias the stores, which stops the vectorizer.
  [[maybe_unused]] const auto p = law.particle().values();
  const FailureFit<T>& fit = law.fit();
  [[maybe_unused]] const Shrink shrink = law.contact_shrink();
  [[maybe_unused]] const T* bound_s = fit.inverse_squared_lower_bounds(0);
  [[maybe_unused]] const T* bound_r = fit.inverse_squared_lower_bounds(1);
  [[maybe_unused]] const T* bound_t = fit.inverse_squared_lower_bounds(2);

  // The byte-wide arrays go through lane-wide scratch blocks: a byte in the
  // loop would make GCC step 16 or more contacts at once and spill.
  using Lane = std::conditional_t<sizeof(T) >= 8, std::int64_t, std::int32_t>;
  // The failure bound's bin in an integer as wide as T: a 32-bit index among
  // doubles makes GCC step twice the contacts a register holds, every value
  // in two registers, and spill. Converted where the vector units can
  // (AVX-512DQ; off x86, assumed), read from the bits where they can only
  // round (SSE4.1, AVX2); a 32-bit index at the x86-64 baseline (no vector
  // rounding either). Measured on x86 only (docs/performance.md).
#if !defined(__AVX512DQ__) && defined(__SSE4_1__)
  constexpr bool bin_from_bits = sizeof(T) == 8;
#else
  constexpr bool bin_from_bits = false;
#endif
#if defined(__AVX512DQ__) || defined(__SSE4_1__) || !(defined(__x86_64__) || defined(__i386__))
  using BinIndex = Lane;
#else
  using BinIndex = int;
#endif
  const auto bin_of = [](T fn_in_range) noexcept -> BinIndex {
    if constexpr (bin_from_bits) return FailureFit<T>::wide_bin_of(fn_in_range);
    else return FailureFit<T>::template bin_of<BinIndex>(fn_in_range);
  };
  // 512 contacts a block: at 256 the loop ran ~0.5-1 ns per contact slower
  // out of cache (GCC; docs/performance.md); the three scratch blocks stay in L1.
  constexpr std::size_t block = 512;
  alignas(64) Lane lane_state[block], lane_breakable[block], lane_check[block];
  std::size_t flagged = 0;  // pass 2 has nothing to look for if this stays 0
  for (std::size_t start = 0; start < n; start += block) {
    const std::size_t stop = std::min(n, start + block);
    if constexpr (F.bonds)
      for (std::size_t i = start; i < stop; ++i) {
        lane_state[i - start] = c_bond_state[i];
        lane_breakable[i - start] = (c_bond_flags[i] & ContactView<T, F>::breakable_flag) != 0;
      }

    // Pass 1: every contact that cannot break this step; the loop vectorizes.
    BONDLAW_VECTORIZE
    for (std::size_t i = start; i < stop; ++i) {
      const Vec3<T> nrm = detail::load3(k_normal0, k_normal1, k_normal2, i);
      const T un = k_overlap[i];
      const Vec3<T> vc = detail::load3(k_contact_velocity0, k_contact_velocity1, k_contact_velocity2, i);
      const Vec3<T> w = detail::load3(k_relative_angular_velocity0, k_relative_angular_velocity1, k_relative_angular_velocity2, i);
      // The scalar step's frame rotation: the matrix with bonds, built once per
      // contact and kept as locals (GCC will not vectorize the loop with the
      // struct alive across it); vector by vector without bonds.
      const Vec3<T> rotation = detail::load3(k_frame_rotation0, k_frame_rotation1, k_frame_rotation2, i);
      [[maybe_unused]] Vec3<T> row_x{}, row_y{}, row_z{};
      [[maybe_unused]] T gain{};
      if constexpr (F.bonds) {
        const detail::FrameTurn<T> frame = detail::frame_turn(rotation, nrm);
        row_x = frame.row_x;
        row_y = frame.row_y;
        row_z = frame.row_z;
        gain = frame.gain;
      }
      // The scalar step's advance, same operations: turn, add the increment, project.
      const auto advance = [&](const Vec3<T>& v, const Vec3<T>& rate, T scale) {
        if constexpr (F.bonds) {
          return detail::FrameTurn<T>{row_x, row_y, row_z, nrm, gain}(v, rate, scale);
        } else {
          const Vec3<T> half_rotation = rotation * T(0.5);
          return detail::turn_with_frame(v, half_rotation, detail::frame_gain(half_rotation), nrm, rate, scale);
        }
      };
      [[maybe_unused]] const T twist_increment = dot(w, nrm) * dt;

      // Every load is unconditional: a load under a condition blocks if-conversion.
      bool bonded = false, serial = false, parallel = false;
      [[maybe_unused]] T reference = T(0);
      if constexpr (F.bonds) {
        const Lane st = lane_state[i - start];
        bonded = st != 0;
        serial = st == static_cast<Lane>(BondState::serial);
        parallel = st == static_cast<Lane>(BondState::parallel);
        reference = c_reference_overlap[i];
      }

      // Unbonded contact (Table 1). Without it the loads start from zero, as
      // in the scalar step: a parallel bond's loads are then 0 + its own.
      // As there, the loads are summed by kind and assembled at the end.
      T Fn = T(0), Mt = T(0);
      Vec3<T> Fs{}, Mr{};
      [[maybe_unused]] Vec3<T> Fs_old{}, Fs_p{}, Mr_p{}, Mr_old{};
      [[maybe_unused]] T Mt_p{}, Mt_old{}, slip_old{}, slip_new{};
      if constexpr (WithUnbonded) {
        const T R = harmonic_mean_radius(k_radius1[i], k_radius2[i]);
        const T Kn_p = particle_normal_stiffness(p.youngs_modulus, R);
        T un0 = T(0);
        if constexpr (F.bonds) un0 = bonded ? T(0) : reference;
        Fs_old = detail::load3(c_shear_force0, c_shear_force1, c_shear_force2, i);
        const T Fn_p = std::max(T(0), Kn_p * (un - un0));
        const T Ks_p = particle_tangential_stiffness(Kn_p, p.stiffness_ratio);
        Fs_p = detail::limit_magnitude_select(advance(Fs_old, vc, Ks_p * dt), sliding_limit(p.friction, Fn_p));
        Fn = Fn_p;
        Fs = Fs_p;
        if constexpr (F.rolling) Mr_old = detail::load3(c_rolling_moment0, c_rolling_moment1, c_rolling_moment2, i);
        if constexpr (F.twisting) Mt_old = c_twisting_moment[i];
        if constexpr (F.modification2) slip_old = c_slip[i];
        if constexpr (F.rolling || F.twisting) {
          T Rc = contact_radius(p.contact_size_factor, R);
          if constexpr (F.modification2) {
            const T Rc0 = c_initial_contact_radius[i];
            const bool wearing = Rc0 > T(0);
            const T slid = slip_old + norm(detail::tangential_increment(vc, nrm, dt));
            slip_new = wearing ? slid : slip_old;
            // By value: std::max returns a reference (see select).
            const T worn = std::max(Rc, shrink(Rc0, Rc, slip_new));
            Rc = wearing ? worn : Rc;
          }
          if constexpr (F.rolling) {
            Mr_p = detail::limit_magnitude_select(advance(Mr_old, w, particle_rolling_stiffness(Kn_p, Rc) * dt),
                                                  rolling_limit(p.crushing_factor, Fn_p, Rc));
            Mr = Mr_p;
          }
          if constexpr (F.twisting) {
            Mt_p = detail::limit_value(Mt_old + twist_increment * particle_twisting_stiffness(Ks_p, Rc),
                                       twisting_limit(p.friction, Fn_p, Rc));
            Mt = Mt_p;
          }
        }
      }

      bool must_check = false;
      if constexpr (F.bonds) {
        // Bond springs: Table 2 (parallel) or the series springs (serial), same form.
        const T Fn_b = c_normal_stiffness[i] * (un - reference);
        const Vec3<T> Fsb_old = detail::load3(c_bond_shear_force0, c_bond_shear_force1, c_bond_shear_force2, i);
        const Vec3<T> Fsb = advance(Fsb_old, vc, c_shear_stiffness[i] * dt);
        T Mr2 = T(0), Mt2 = T(0);
        [[maybe_unused]] Vec3<T> Mrb{}, Mrb_old{};
        [[maybe_unused]] T Mtb{}, Mtb_old{};
        if constexpr (F.rolling) {
          Mrb_old = detail::load3(c_bond_rolling_moment0, c_bond_rolling_moment1, c_bond_rolling_moment2, i);
          Mrb = advance(Mrb_old, w, c_rolling_stiffness[i] * dt);
          Mr2 = squared_norm(Mrb);
        }
        if constexpr (F.twisting) {
          Mtb_old = c_bond_twisting_moment[i];
          Mtb = Mtb_old + twist_increment * c_twisting_stiffness[i];
          Mt2 = Mtb * Mtb;
        }
        // check_failure's fast bound, branch-free; anything it cannot prove goes to pass 2.
        const T inv_range = c_inv_normal_range[i], inv_moment = c_inv_moment_range[i];
        const T fn = (Fn_b + c_tensile_strength[i]) * inv_range;
        // In this order a NaN fn lands in the last bin, not at an undefined index (and fails `proven`).
        const T fn_clamped = std::max(T(0), std::min(T(1), fn));
        const BinIndex bin = bin_of(fn_clamped);
        const T nr2 = inv_range * inv_range, mr2 = inv_moment * inv_moment;
        const T upper =
            detail::envelope_bound(nr2, mr2, squared_norm(Fsb), Mr2, Mt2, bound_s[bin], bound_r[bin], bound_t[bin]);
        const bool proven = (fn > T(0)) & (fn < T(1)) & (upper < T(1));  // & not &&: no branches
        const bool breakable = lane_breakable[i - start] != 0;
        must_check = bonded & breakable & !proven;

        Fn = serial ? Fn_b : (parallel ? Fn + Fn_b : Fn);
        Fs = detail::select(serial, Fsb, detail::select(parallel, Fs + Fsb, Fs));
        if constexpr (F.rolling) Mr = detail::select(serial, Mrb, detail::select(parallel, Mr + Mrb, Mr));
        if constexpr (F.twisting) Mt = serial ? Mtb : (parallel ? Mt + Mtb : Mt);

        const bool advance_bond = bonded & !must_check;
        detail::store3(c_bond_shear_force0, c_bond_shear_force1, c_bond_shear_force2, i, detail::select(advance_bond, Fsb, Fsb_old));
        if constexpr (F.rolling) detail::store3(c_bond_rolling_moment0, c_bond_rolling_moment1, c_bond_rolling_moment2, i, detail::select(advance_bond, Mrb, Mrb_old));
        if constexpr (F.twisting) c_bond_twisting_moment[i] = advance_bond ? Mtb : Mtb_old;
      }

      // Unbonded histories advance unless the contact is a serial bond (locked)
      // or waits for pass 2.
      if constexpr (WithUnbonded) {
        const bool advance_unbonded = !serial & !must_check;
        detail::store3(c_shear_force0, c_shear_force1, c_shear_force2, i, detail::select(advance_unbonded, Fs_p, Fs_old));
        if constexpr (F.rolling) detail::store3(c_rolling_moment0, c_rolling_moment1, c_rolling_moment2, i, detail::select(advance_unbonded, Mr_p, Mr_old));
        if constexpr (F.twisting) c_twisting_moment[i] = advance_unbonded ? Mt_p : Mt_old;
        if constexpr (F.modification2 && (F.rolling || F.twisting)) c_slip[i] = advance_unbonded ? slip_new : slip_old;
      }
      Vec3<T> moment{};
      if constexpr (F.rolling) moment = Mr;
      if constexpr (F.twisting) moment = moment + nrm * Mt;
      detail::store3(o_force0, o_force1, o_force2, i, nrm * Fn + Fs);
      detail::store3(o_moment0, o_moment1, o_moment2, i, moment);
      o_normal_force[i] = Fn;
      if constexpr (F.bonds) lane_check[i - start] = must_check ? 1 : 0;
    }
    if constexpr (F.bonds)  // without bonds nothing is ever flagged: flags stay untouched
      for (std::size_t i = start; i < stop; ++i) {
        flag[i] = static_cast<std::uint8_t>(lane_check[i - start]);
        flagged += static_cast<std::size_t>(lane_check[i - start]);
      }
  }
  return flagged;
}

template <bool WithUnbonded, class T, Features F, class Shrink>
BONDLAW_INLINE std::size_t step_batch_pass1(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c,
                                     const KinematicsView<T>& k, const LoadsView<T>& out, std::uint8_t* flags) noexcept {
  return step_batch_pass1_arrays<WithUnbonded>(
      law, c.size, k.dt,
      c.shear_force[0],
      c.shear_force[1],
      c.shear_force[2],
      c.rolling_moment[0],
      c.rolling_moment[1],
      c.rolling_moment[2],
      c.bond_shear_force[0],
      c.bond_shear_force[1],
      c.bond_shear_force[2],
      c.bond_rolling_moment[0],
      c.bond_rolling_moment[1],
      c.bond_rolling_moment[2],
      c.twisting_moment,
      c.bond_twisting_moment,
      c.reference_overlap,
      c.slip,
      c.initial_contact_radius,
      c.normal_stiffness,
      c.shear_stiffness,
      c.rolling_stiffness,
      c.twisting_stiffness,
      c.tensile_strength,
      c.inv_normal_range,
      c.inv_moment_range,
      c.bond_state,
      c.bond_flags,
      k.normal[0],
      k.normal[1],
      k.normal[2],
      k.contact_velocity[0],
      k.contact_velocity[1],
      k.contact_velocity[2],
      k.relative_angular_velocity[0],
      k.relative_angular_velocity[1],
      k.relative_angular_velocity[2],
      k.frame_rotation[0],
      k.frame_rotation[1],
      k.frame_rotation[2],
      k.overlap,
      k.radius1,
      k.radius2,
      out.force[0],
      out.force[1],
      out.force[2],
      out.moment[0],
      out.moment[1],
      out.moment[2],
      out.normal_force,
      flags);
}

// Both passes: pass 1 over all contacts, then the scalar step (step, or
// step_bond without the unbonded contact) on those pass 1 flagged.
template <bool WithUnbonded, class T, Features F, class Shrink, class OnBreakage>
std::size_t step_batch_passes(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c,
                              const KinematicsView<T>& k, const LoadsView<T>& out, std::uint8_t* flags,
                              OnBreakage& on_breakage) noexcept {
  const std::size_t flagged = step_batch_pass1<WithUnbonded>(law, c, k, out, flags);
  if constexpr (F.bonds) {
    // Eight flags at a time: most words are all zero.
    std::size_t left = flagged;
    for (std::size_t word = 0; left != 0 && word < c.size; word += 8) {
      std::uint64_t any = 0;
      if (word + 8 <= c.size) std::memcpy(&any, flags + word, 8);
      else any = 1;
      if (any == 0) continue;
      for (std::size_t i = word; i < std::min(c.size, word + 8); ++i) {
        if (!flags[i]) continue;
        --left;
        const ContactState<T, F> before = c.state(i);
        const auto r =
            WithUnbonded ? law.step(before, c.bond(i), k.get(i)) : law.step_bond(before, c.bond(i), k.get(i));
        c.set_state(i, r.state);
        out.set(i, r.loads);
        if (r.event.occurred()) on_breakage(i, r.event);
      }
    }
  }
  return flagged;
}

}  // namespace detail

template <class T, Features F, class Shrink, class OnBreakage>
std::size_t step_batch(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c, const KinematicsView<T>& k,
                       const LoadsView<T>& out, std::uint8_t* flags, OnBreakage&& on_breakage) noexcept {
  return detail::step_batch_passes<true>(law, c, k, out, flags, on_breakage);
}

template <class T, Features F, class Shrink, class OnBreakage>
  requires(F.bonds)
std::size_t step_batch_bonds(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c,
                             const KinematicsView<T>& k, const LoadsView<T>& out, std::uint8_t* flags,
                             OnBreakage&& on_breakage) noexcept {
  return detail::step_batch_passes<false>(law, c, k, out, flags, on_breakage);
}

}  // namespace bondlaw
