// Bond failure, Eq. 13 with the basic compression and tension modes (Section 2.4).
// The strengths it checks against are in strength.hpp (Eqs. 9-12).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "config.hpp"
#include "strength.hpp"

namespace bondlaw {

enum class FailureMode : std::uint8_t { intact = 0, compression = 1, tension = 2, coupled = 3 };

inline const char* to_string(FailureMode mode) noexcept {
  switch (mode) {
    case FailureMode::intact: return "intact";
    case FailureMode::compression: return "compression";
    case FailureMode::tension: return "tension";
    case FailureMode::coupled: return "coupled";
  }
  return "unknown";
}

// What Figs. 23-25 plot at breakage. fs2, fr2, ft2 are (|Fs,b|/Rs)^2,
// (|Mr,b|/Rr)^2, (|Mt,b|/Rt)^2 at the bond's fn; they are only evaluated for
// fn strictly inside (0, 1) and are 0 for the compression and tension modes.
template <class T>
struct FailureDiagnostics {
  FailureMode mode = FailureMode::intact;
  T fn{}, fs2{}, fr2{}, ft2{};

  BONDLAW_HOST_DEVICE constexpr bool intact() const noexcept { return mode == FailureMode::intact; }
};

namespace detail {
// Each ratio is capped so that their sum stays finite when an envelope is ~0.
template <class T>
BONDLAW_HOST_DEVICE inline T capped_ratio_squared(T load_squared, T inv_range_squared, T S) noexcept {
  constexpr T cap = std::numeric_limits<T>::max() / T(8);
  const T denom = S * S;
  const T scaled = load_squared * inv_range_squared;
  if (!(scaled > T(0))) return T(0);  // no load never fails, even where S = 0
  return scaled < cap * denom ? scaled / denom : cap;
}

// The fast check's sum of squared load ratios over their lower envelope
// bounds, the moments' range factored out (one multiplication fewer).
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE T envelope_bound(T nr2, T mr2, T Fs_squared, T Mr_squared, T Mt_squared,
                                                    T bound_s, T bound_r, T bound_t) noexcept {
  return Fs_squared * bound_s * nr2 + (Mr_squared * bound_r + Mt_squared * bound_t) * mr2;
}
}  // namespace detail

// Eq. 13, exact: evaluates Eq. 12 for all three directions with one pair of
// logarithms. Inputs are the loads the bond carries: Fn_b (compression
// positive) and the squared magnitudes of Fs,b, Mr,b and Mt,b.
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_COLD FailureDiagnostics<T> evaluate_failure(const FailureFit<T>& fit, const BondStrength<T>& s,
                                                                  T Fn_b, T Fs_squared, T Mr_squared,
                                                                  T Mt_squared) noexcept {
  FailureDiagnostics<T> out;
  out.fn = (Fn_b + s.Rnt) * s.inv_normal_range;
  if (out.fn >= T(1)) {
    out.mode = FailureMode::compression;
    return out;
  }
  if (out.fn <= T(0)) {
    out.mode = FailureMode::tension;
    return out;
  }
  const auto& v = fit.values();
  const T log_fn = std::log(out.fn);
  const T log_log = std::log(-log_fn);  // -inf at fn = 1 - 0 is harmless: exp(k3 * -inf) = 0
  const auto S = [&](const EnvelopeFit<T>& e) { return out.fn * (e.k1 + e.k2 * std::exp(e.k3 * log_log)); };
  const T nr2 = s.inv_normal_range * s.inv_normal_range;
  const T mr2 = s.inv_moment_range * s.inv_moment_range;
  out.fs2 = detail::capped_ratio_squared(Fs_squared, nr2, S(v.shear));
  out.fr2 = detail::capped_ratio_squared(Mr_squared, mr2, S(v.rolling));
  out.ft2 = detail::capped_ratio_squared(Mt_squared, mr2, S(v.twisting));
  out.mode = out.fs2 + out.fr2 + out.ft2 >= T(1) ? FailureMode::coupled : FailureMode::intact;
  return out;
}

namespace detail {
// FailureFit::bin_of as a function object (the scalar check's bin index).
struct IntBin {
  template <class T>
  BONDLAW_HOST_DEVICE BONDLAW_INLINE int operator()(T fn) const noexcept {
    return FailureFit<T>::bin_of(fn);
  }
};

// Eq. 13's fast bound: the sum of the squared load ratios over the tabulated
// lower bounds of Eq. 12 in fn's bin (below 1: the bond is intact). For fn
// in [0, 1]; `bin_of` maps fn to its bin (an index type of the caller's
// choice). The scalar check reads the three tables; `packed` reads the bin's
// one word instead (the batched pass: one vector gather, not three), whose
// bounds are the same rounded up by at most 2^-10 (FailureFit::packed_bounds).
template <bool packed = false, class T, class BinOf>
BONDLAW_HOST_DEVICE BONDLAW_INLINE T envelope_upper_bound(const FailureFit<T>& fit, const BondStrength<T>& s, T fn,
                                                         T Fs_squared, T Mr_squared, T Mt_squared,
                                                         BinOf bin_of) noexcept {
  const auto bin = bin_of(fn);
  const T nr2 = s.inv_normal_range * s.inv_normal_range;
  const T mr2 = s.inv_moment_range * s.inv_moment_range;
  if constexpr (packed) {
    const std::uint64_t word = fit.packed_bounds()[bin];
    return envelope_bound(nr2, mr2, Fs_squared, Mr_squared, Mt_squared, FailureFit<T>::unpack_bound(word, 0),
                          FailureFit<T>::unpack_bound(word, 1), FailureFit<T>::unpack_bound(word, 2));
  } else {
    return envelope_bound(nr2, mr2, Fs_squared, Mr_squared, Mt_squared, fit.inverse_squared_lower_bounds(0)[bin],
                          fit.inverse_squared_lower_bounds(1)[bin], fit.inverse_squared_lower_bounds(2)[bin]);
  }
}

// The same decision branch-free (the batched pass, from the packed bounds):
// true where the bound proves the bond intact; false for NaN (from 0 * inf or
// a NaN fn: the exact check decides), which the clamp, in this order, sends
// to the last bin rather than an undefined index.
template <class T, class BinOf>
BONDLAW_HOST_DEVICE BONDLAW_INLINE bool bound_proves_intact(const FailureFit<T>& fit, const BondStrength<T>& s, T fn,
                                                            T Fs_squared, T Mr_squared, T Mt_squared,
                                                            BinOf bin_of) noexcept {
  const T upper = envelope_upper_bound<true>(fit, s, std::max(T(0), std::min(T(1), fn)), Fs_squared, Mr_squared,
                                             Mt_squared, bin_of);
  return (fn > T(0)) & (fn < T(1)) & (upper < T(1));  // & not &&: no branches
}
}  // namespace detail

// Eq. 13, fast: the same decision, but a bond that the tabulated lower bounds
// of Eq. 12 already prove intact returns without any transcendental call.
// The result differs from evaluate_failure() only in fs2, fr2, ft2 of an
// intact bond (left 0 here).
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE FailureDiagnostics<T> check_failure(const FailureFit<T>& fit, const BondStrength<T>& s,
                                                               T Fn_b, T Fs_squared, T Mr_squared,
                                                               T Mt_squared) noexcept {
  const T fn = (Fn_b + s.Rnt) * s.inv_normal_range;
  if (fn > T(0) && fn < T(1)) {
    // false for NaN from 0 * inf: falls through to the exact check
    if (detail::envelope_upper_bound(fit, s, fn, Fs_squared, Mr_squared, Mt_squared, detail::IntBin{}) < T(1)) {
      FailureDiagnostics<T> out;
      out.fn = fn;
      return out;
    }
  }
  return evaluate_failure(fit, s, Fn_b, Fs_squared, Mr_squared, Mt_squared);
}

}  // namespace bondlaw
