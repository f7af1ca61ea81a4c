// Post-failure rules (Section 2.5): Modification 1 (Eq. 14, serial bonds) and
// Modification 2 (the contact radius after breakage, Fig. 7c), and the
// hand-over from a breaking bond to the unbonded contact that goes on.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bond.hpp"
#include "config.hpp"
#include "frame_turn.hpp"
#include "parameters.hpp"
#include "state.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"

namespace bondlaw {

// How Modification 2 measures S, the tangential displacement since breakage
// that wears the contact radius down. The paper: Rc "decreases as S increases
// and remains constant when S reverses": S is the magnitude of the
// displacement accumulated since breakage, and Rc follows the largest S
// reached (default). path_length: S is the distance slid, which keeps
// growing when the sliding reverses (an alternative reading, kept as an option).
enum class SlipMeasure : std::uint8_t { largest_displacement, path_length };

// What a serial bond crushed at breakage (fn > crushed_fn) leaves to the
// unbonded normal spring. The paper (Eq. 14): no modification, un0 = 0, so
// the normal force jumps to Kn,p un: the series spring was soft, the spheres
// overlap by much more than the particle spring alone would. continuous:
// un0 = un - Fn/Kn,p as in the compressive case, the force carries on.
enum class CrushedNormal : std::uint8_t { zero_offset, continuous };

// What the stored unbonded rolling and twisting moments do when Modification
// 2 shrinks Rc, and with it Kr,p = 0.25 Kn,p Rc^2 and Kt,p = 0.5 Ks,p Rc^2.
// scale_with_stiffness (default): they keep their elastic rotation, M = K
// theta, so they scale with the stiffness and the springs lose energy (worn
// away, counted as the roller's and twister's dissipation); kept: the moments
// stay, and the energy 0.5 M^2/K of the softer springs grows: elastic energy
// created from nothing (an alternative reading, kept as an option).
enum class ShrinkingMoments : std::uint8_t { scale_with_stiffness, kept };

template <class T>
class PostFailureParameters {
 public:
  struct Values {
    // Modification 1 is not applied when fn exceeds this at breakage (the bond
    // material is crushed; the paper's "e.g. 0.9").
    T crushed_fn = T(0.9);
    CrushedNormal crushed_normal = CrushedNormal::zero_offset;
    SlipMeasure slip_measure = SlipMeasure::largest_displacement;
    ShrinkingMoments shrinking_moments = ShrinkingMoments::scale_with_stiffness;
  };
  explicit PostFailureParameters(const Values& v = Values{}) : values_(v) {
    detail::require(v.crushed_fn > T(0) && v.crushed_fn <= T(1), "post_failure.crushed_fn", v.crushed_fn, "(0, 1]");
    detail::require(v.crushed_normal == CrushedNormal::zero_offset || v.crushed_normal == CrushedNormal::continuous,
                    "post_failure.crushed_normal", int(v.crushed_normal), "zero_offset or continuous");
    detail::require(v.slip_measure == SlipMeasure::largest_displacement || v.slip_measure == SlipMeasure::path_length,
                    "post_failure.slip_measure", int(v.slip_measure), "largest_displacement or path_length");
    detail::require(v.shrinking_moments == ShrinkingMoments::scale_with_stiffness ||
                        v.shrinking_moments == ShrinkingMoments::kept,
                    "post_failure.shrinking_moments", int(v.shrinking_moments), "scale_with_stiffness or kept");
  }
  BONDLAW_HOST_DEVICE const Values& values() const noexcept { return values_; }
  BONDLAW_HOST_DEVICE const Values* operator->() const noexcept { return &values_; }

 private:
  Values values_;
};

// Eq. 14: after a serial bond breaks, Fn,p = Kn,p (un - un0) with
//   un0 = un - Fn/Kn,p  if Fn was compressive (no jump of the normal force),
//   un0 = un at formation (= -Hb) if Fn was tensile (contact resumes when the gap closes back to Hb),
//   un0 = 0             if fn > crushed_fn (bond material crushed: no modification; or, with
//                       CrushedNormal::continuous, un - Fn/Kn,p as in the compressive case).
template <class T>
BONDLAW_HOST_DEVICE constexpr T reference_overlap_after_breakage(T fn, T Fn_at_breakage, T overlap, T overlap_at_formation,
                                                                 T Kn_p, T crushed_fn,
                                                                 CrushedNormal crushed = CrushedNormal::zero_offset) noexcept {
  if (fn > crushed_fn && crushed == CrushedNormal::zero_offset) return T(0);
  if (Fn_at_breakage < T(0)) return overlap_at_formation;
  return overlap - Fn_at_breakage / Kn_p;
}

// Modification 2, default policy: after breakage the contact radius starts at
// Rb (when Rb > beta_c R) and wears down linearly with S (SlipMeasure):
//   Rc(S) = max(beta_c R, Rb - wear_rate * S).
// With wear_rate = 1 the radius reaches beta_c R after S = Rb - beta_c R.
// Replace it by any type with the same call operator (monotone non-increasing in S).
template <class T>
struct LinearContactShrink {
  T wear_rate = T(1);

  BONDLAW_HOST_DEVICE constexpr T operator()(T bond_radius, T minimum_radius, T slip) const noexcept {
    return std::max(minimum_radius, bond_radius - wear_rate * slip);
  }
};

namespace detail {

// Modification 2, one step of a contact whose bond broke (initial radius
// Rb > 0): S advances by this step's tangential displacement (the turned
// displacement since breakage, or the path length), the contact radius wears
// from Rb down to Rc_min = beta_c R. Returns Rc now and the ratio of the
// rolling and twisting stiffnesses now to before, (Rc now / Rc before)^2.
template <class T>
struct Wear {
  T contact_radius;   // Rc now
  T stiffness_ratio;  // Kr,p now / Kr,p before (= Kt,p now / before); 1 where nothing wears
};

template <Evaluation E, class T, class Shrink>
BONDLAW_HOST_DEVICE BONDLAW_INLINE Wear<T> worn_contact_radius(T& slip, Vec3<T>& slip_displacement,
                                                               const Vec3<T>& displacement_now, T path_increment,
                                                               T initial_radius, T Rc_min, SlipMeasure measure,
                                                               const Shrink& shrink) noexcept {
  const bool wearing = initial_radius > T(0);
  const T S_before = slip;
  T S_now;
  if constexpr (E == Evaluation::branching) {
    S_now = measure == SlipMeasure::largest_displacement ? std::max(S_before, norm(displacement_now))
                                                         : S_before + path_increment;
  } else {  // both, then a select: a conditional here keeps GCC from vectorizing the batched pass (5x slower)
    const T largest = std::max(S_before, norm(displacement_now)), path = S_before + path_increment;
    S_now = pick(measure == SlipMeasure::largest_displacement, largest, path);
  }
  slip = pick(wearing, S_now, S_before);
  slip_displacement = pick(wearing, displacement_now, slip_displacement);
  const T before = std::max(Rc_min, shrink(initial_radius, Rc_min, S_before));  // by value: std::max returns a reference
  const T now = std::max(Rc_min, shrink(initial_radius, Rc_min, slip));
  const T r = now / before;
  return {pick(wearing, now, Rc_min), pick(wearing, r * r, T(1))};
}

// A parallel bond breaks: its loads vanish at once, the unbonded contact
// beside it goes on (no Modification 1); Modification 2 starts from Rb.
template <class T, Features F>
BONDLAW_HOST_DEVICE void hand_over_parallel_bond(ContactState<T, F>& s, [[maybe_unused]] const BondConstants<T, F>& bond,
                                                 [[maybe_unused]] T unbonded_contact_radius) noexcept {
  if constexpr (F.bonds) {
    s.bond = BondKind::none;
    s.reference_overlap = T(0);
    s.bond_shear_force = {};
    if constexpr (F.rolling) s.bond_rolling_moment = {};
    if constexpr (F.twisting) s.bond_twisting_moment = T(0);
  }
  if constexpr (F.modification2) {
    s.slip = T(0);
    s.slip_displacement = {};
    s.initial_contact_radius = bond.radius > unbonded_contact_radius ? bond.radius : T(0);
  }
}

// What a breaking serial bond hands over: the series springs' history.
template <class T>
struct SerialBondHistory {
  T reference_overlap;     // overlap at formation
  Vec3<T> shear_force;     // Fs,b
  Vec3<T> rolling_moment;  // Mr,b (zero without rolling)
  T twisting_moment;       // Mt,b (zero without twisting)
};

// A serial bond breaks: the unbonded contact takes over with Modification 1's
// un0 (Eq. 14) and the bond's tangential loads, limited by its peaks. The
// unbonded history of an intact serial bond is zero (locked), so the new
// state follows from the bond's. Returns the state and loads of the
// post-failure contact (`s` whole, from zero).
template <class T, Features F>
BONDLAW_HOST_DEVICE BONDLAW_COLD void hand_over_serial_bond(
    ContactState<T, F>& s, ContactLoads<T>& loads, [[maybe_unused]] const SerialBondHistory<T>& h,
    [[maybe_unused]] const BondConstants<T, F>& bond, [[maybe_unused]] const typename ParticleParameters<T>::Values& p,
    [[maybe_unused]] const typename PostFailureParameters<T>::Values& post, [[maybe_unused]] T fn,
    [[maybe_unused]] T Fn, [[maybe_unused]] const Vec3<T>& n,
    [[maybe_unused]] T overlap, [[maybe_unused]] T unbonded_contact_radius, [[maybe_unused]] T Kn_p) noexcept {
  s = {};
  loads = {};
  if constexpr (F.serial) {
    T un0 = T(0);
    if constexpr (F.modification1)
      un0 = reference_overlap_after_breakage(fn, Fn, overlap, h.reference_overlap, Kn_p, post.crushed_fn,
                                             post.crushed_normal);
    s.reference_overlap = un0;
    s.bond = BondKind::none;
    const T Fn_p = particle_normal_force(Kn_p, overlap, un0);
    [[maybe_unused]] T Rc = unbonded_contact_radius;
    if constexpr (F.modification2) {
      s.slip = T(0);
      s.initial_contact_radius = bond.radius > Rc ? bond.radius : T(0);
      Rc = std::max(Rc, T(s.initial_contact_radius));
    }
    s.shear_force = limit_magnitude<Evaluation::branching>(h.shear_force, sliding_limit(p.friction, Fn_p));
    loads = {n * Fn_p + s.shear_force, Vec3<T>{}, Fn_p};
    if constexpr (F.rolling) {
      s.rolling_moment =
          limit_magnitude<Evaluation::branching>(h.rolling_moment, rolling_limit(p.crushing_factor, Fn_p, Rc));
      loads.moment = s.rolling_moment;
    }
    if constexpr (F.twisting) {
      s.twisting_moment = limit_value(h.twisting_moment, twisting_limit(p.friction, Fn_p, Rc));
      loads.moment += n * s.twisting_moment;
    }
  }
}

}  // namespace detail

}  // namespace bondlaw
