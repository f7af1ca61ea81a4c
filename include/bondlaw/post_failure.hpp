// Post-failure rules (Section 2.5): Modification 1 (Eq. 14, serial bonds) and
// Modification 2 (the contact radius after breakage, Fig. 7c).
#pragma once

#include <algorithm>

#include "config.hpp"
#include "parameters.hpp"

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

}  // namespace bondlaw
