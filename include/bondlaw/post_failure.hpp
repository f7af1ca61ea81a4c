// Post-failure rules (Section 2.5): Modification 1 (Eq. 14, serial bonds) and
// Modification 2 (the contact radius after breakage, Fig. 7c), and the
// hand-over from a breaking bond to the unbonded contact that goes on.
#pragma once

#include <algorithm>
#include <cmath>

#include "bond.hpp"
#include "config.hpp"
#include "frame_turn.hpp"
#include "parameters.hpp"
#include "state.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"

namespace bondlaw {

template <class T>
class PostFailureParameters {
 public:
  struct Values {
    // Modification 1 is not applied when fn exceeds this at breakage (the bond
    // material is crushed; the paper's "e.g. 0.9").
    T crushed_fn = T(0.9);
  };
  explicit PostFailureParameters(const Values& v = Values{}) : values_(v) {
    detail::require(v.crushed_fn > T(0) && v.crushed_fn <= T(1), "post_failure.crushed_fn", v.crushed_fn, "(0, 1]");
  }
  BONDLAW_HOST_DEVICE const Values& values() const noexcept { return values_; }
  BONDLAW_HOST_DEVICE const Values* operator->() const noexcept { return &values_; }

 private:
  Values values_;
};

// Eq. 14: after a serial bond breaks, Fn,p = Kn,p (un - un0) with
//   un0 = un - Fn/Kn,p  if Fn was compressive (no jump of the normal force),
//   un0 = un at formation (= -Hb) if Fn was tensile (contact resumes when the gap closes back to Hb),
//   un0 = 0             if fn > crushed_fn (bond material crushed: no modification).
template <class T>
BONDLAW_HOST_DEVICE constexpr T reference_overlap_after_breakage(T fn, T Fn_at_breakage, T overlap, T overlap_at_formation,
                                                                 T Kn_p, T crushed_fn) noexcept {
  if (fn > crushed_fn) return T(0);
  if (Fn_at_breakage < T(0)) return overlap_at_formation;
  return overlap - Fn_at_breakage / Kn_p;
}

// Modification 2, default policy: after breakage the contact radius starts at
// Rb (when Rb > beta_c R) and wears down linearly with the accumulated
// tangential displacement S on the contact plane (path length, so it never
// grows back when the sliding reverses):
//   Rc(S) = max(beta_c R, Rb - wear_rate * S).
// With wear_rate = 1 the radius reaches beta_c R after sliding Rb - beta_c R.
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
// Rb > 0): the slip S grows by this step's tangential displacement and the
// contact radius wears from Rb down to Rc = beta_c R. Returns Rc now.
template <Evaluation E, class T, class Shrink>
BONDLAW_HOST_DEVICE BONDLAW_INLINE T worn_contact_radius(T& slip, T initial_radius, T Rc, const Vec3<T>& shear_rate,
                                                         const Vec3<T>& normal, T dt, const Shrink& shrink) noexcept {
  const bool wearing = initial_radius > T(0);
  if (E == Evaluation::branch_free || wearing) {
    const T slid = slip + norm(tangential_increment(shear_rate, normal, dt));
    slip = pick(wearing, slid, slip);
    const T worn = std::max(Rc, shrink(initial_radius, Rc, slip));  // by value: std::max returns a reference
    Rc = pick(wearing, worn, Rc);
  }
  return Rc;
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
    [[maybe_unused]] T crushed_fn, [[maybe_unused]] T fn, [[maybe_unused]] T Fn, [[maybe_unused]] const Vec3<T>& n,
    [[maybe_unused]] T overlap, [[maybe_unused]] T unbonded_contact_radius, [[maybe_unused]] T Kn_p) noexcept {
  s = {};
  loads = {};
  if constexpr (F.serial) {
    T un0 = T(0);
    if constexpr (F.modification1)
      un0 = reference_overlap_after_breakage(fn, Fn, overlap, h.reference_overlap, Kn_p, crushed_fn);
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
