// Bond strength, Eqs. 9-12 (Section 2.4), and the fit that parametrizes it.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>

#include "config.hpp"
#include "parameters.hpp"

namespace bondlaw {

// Eq. 10a: geometry factor of the compressive strength, chi_c = C1 exp(C2 m) n^C3.
// The extracted text may have lost minus signs in the exponents; C2, C3 keep
// the printed (positive) defaults and accept either sign.
template <class T>
BONDLAW_HOST_DEVICE inline T compression_geometry_factor(T m, T n, T C1, T C2, T C3) noexcept {
  return C1 * std::exp(C2 * m + C3 * std::log(n));
}

// Eq. 10b: chi_t = 1.
template <class T>
BONDLAW_HOST_DEVICE constexpr T tension_geometry_factor() noexcept { return T(1); }

// Eq. 9a: Rnc = chi_c sigma_c pi (Db/2)^2.
template <class T>
BONDLAW_HOST_DEVICE constexpr T compressive_bond_strength(T chi_c, T sigma_c, T Db) noexcept {
  return chi_c * sigma_c * std::numbers::pi_v<T> * (Db / T(2)) * (Db / T(2));
}

// Eq. 9b: Rnt = chi_t sigma_t pi (Db/2)^2.
template <class T>
BONDLAW_HOST_DEVICE constexpr T tensile_bond_strength(T chi_t, T sigma_t, T Db) noexcept {
  return chi_t * sigma_t * std::numbers::pi_v<T> * (Db / T(2)) * (Db / T(2));
}

// Dimensionless normal force (after Eq. 12): fn = (Fn,b + Rnt)/(Rnc + Rnt);
// 0 at the tension limit, 1 at the compression limit.
template <class T>
BONDLAW_HOST_DEVICE constexpr T normalized_normal_force(T Fn_b, T Rnc, T Rnt) noexcept {
  return (Fn_b + Rnt) / (Rnc + Rnt);
}

// Eq. 12: S = k1 fn + k2 fn [ln(1/fn)]^k3, for 0 <= fn <= 1 (clamped).
// ln(1/fn) is evaluated as -ln(fn): 1/fn would round away 1 - fn near fn = 1.
// S(0) = 0 without the 0 * inf of the naive form.
template <class T>
BONDLAW_HOST_DEVICE inline T strength_factor(T fn, T k1, T k2, T k3) noexcept {
  const T f = std::min(std::max(fn, T(0)), T(1));
  if (!(f > T(0))) return T(0);
  return f * (k1 + k2 * std::pow(-std::log(f), k3));
}

// Eq. 11a: Rs = Ss (Rnc + Rnt).
template <class T>
BONDLAW_HOST_DEVICE constexpr T shear_bond_strength(T Ss, T Rnc, T Rnt) noexcept { return Ss * (Rnc + Rnt); }

// Eq. 11b: Rr = Sr (Rnc + Rnt) Db/2.
template <class T>
BONDLAW_HOST_DEVICE constexpr T rolling_bond_strength(T Sr, T Rnc, T Rnt, T Db) noexcept {
  return Sr * (Rnc + Rnt) * Db / T(2);
}

// Eq. 11c: Rt = St (Rnc + Rnt) Db/2.
template <class T>
BONDLAW_HOST_DEVICE constexpr T twisting_bond_strength(T St, T Rnc, T Rnt, T Db) noexcept {
  return St * (Rnc + Rnt) * Db / T(2);
}

// One strength envelope of Eq. 12.
template <class T>
struct EnvelopeFit {
  T k1{}, k2{}, k3{};

  BONDLAW_HOST_DEVICE T operator()(T fn) const noexcept { return strength_factor(fn, k1, k2, k3); }
};

// The 12 fitting parameters of Eqs. 10 and 12, validated when built.
//
// Built once, it also tabulates a lower bound of each envelope on
// `bins` equal intervals of fn. The failure check uses it to prove a bond
// intact without the logarithms and powers of Eq. 12 (failure.hpp).
template <class T>
class FailureFit {
 public:
  static constexpr int bins = 64;

  struct Values {
    T C1 = T(1.444), C2 = T(0.702), C3 = T(0.168);  // Eq. 10a (printed signs)
    EnvelopeFit<T> shear{T(0.055), T(0.439), T(0.696)};
    EnvelopeFit<T> rolling{T(0), T(0.324), T(0.757)};
    EnvelopeFit<T> twisting{T(0.031), T(0.327), T(0.692)};
  };

  explicit FailureFit(const Values& v = Values{}) : values_(v) {
    detail::require_positive("fit.C1", v.C1);
    detail::require_finite("fit.C2", v.C2);
    detail::require_finite("fit.C3", v.C3);
    check_envelope("fit.shear (ms)", v.shear);
    check_envelope("fit.rolling (mr)", v.rolling);
    check_envelope("fit.twisting (mt)", v.twisting);
    tabulate(v.shear, inv_sq_lower_[0]);
    tabulate(v.rolling, inv_sq_lower_[1]);
    tabulate(v.twisting, inv_sq_lower_[2]);
    for (std::size_t b = 0; b < bins; ++b)
      packed_[b] = std::uint64_t(packed_code(inv_sq_lower_[0][b])) << 42 |
                   std::uint64_t(packed_code(inv_sq_lower_[1][b])) << 21 | packed_code(inv_sq_lower_[2][b]);
  }

  BONDLAW_HOST_DEVICE const Values& values() const noexcept { return values_; }
  BONDLAW_HOST_DEVICE const Values* operator->() const noexcept { return &values_; }

  // 1 / (lower bound of S on bin)^2 for direction 0 = shear, 1 = rolling,
  // 2 = twisting; +inf where the bound is 0 (the envelope touches 0 there).
  BONDLAW_HOST_DEVICE const T* inverse_squared_lower_bounds(int direction) const noexcept {
    return inv_sq_lower_[direction].data();
  }

  // The three bounds of each bin in one 64-bit word, so that the batched
  // pass reads a bin with one vector gather, not three (docs/performance.md).
  // Each bound is the top 21 bits of its magnitude (exponent and leading
  // mantissa bits: 10 of double's, 13 of float's), rounded up, at bits 42, 21
  // and 0 for directions 0, 1, 2: a decoded bound is never below the
  // tabulated one, and at most 2^-10 (float: 2^-13) above it; +inf stays +inf.
  using Word = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
  BONDLAW_HOST_DEVICE const std::uint64_t* packed_bounds() const noexcept { return packed_.data(); }
  BONDLAW_HOST_DEVICE static T unpack_bound(std::uint64_t word, int direction) noexcept {
    const std::uint64_t code = (word >> (21 * (2 - direction))) & 0x1FFFFFu;
    return std::bit_cast<T>(static_cast<Word>(static_cast<Word>(code) << dropped_bits));
  }

  // The bin of fn in [0, 1]. Index: any integer type (the batched pass picks
  // one as wide as T).
  template <class Index = int>
  BONDLAW_HOST_DEVICE static Index bin_of(T fn) noexcept {
    return std::min(static_cast<Index>(fn * T(bins)), static_cast<Index>(bins - 1));
  }

  // The same bin as a signed integer as wide as T, read from the bits of
  // 2^52 + floor(fn bins) (2^23 for float) instead of converted: AVX2 has no
  // vector conversion to 64-bit integers, this needs only a rounding, an
  // addition and an integer subtraction (the batched pass, batch_kernel.hpp).
  using WideIndex = std::conditional_t<sizeof(T) == 8, std::int64_t, std::int32_t>;
  static WideIndex wide_bin_of(T fn) noexcept {
    static_assert(sizeof(WideIndex) == sizeof(T) && std::numeric_limits<T>::digits <= 53);
    constexpr T shift = T(std::uint64_t(1) << (std::numeric_limits<T>::digits - 1));
    const WideIndex k = std::bit_cast<WideIndex>(T(std::floor(fn * T(bins)) + shift)) - std::bit_cast<WideIndex>(shift);
    return std::min(k, static_cast<WideIndex>(bins - 1));
  }

 private:
  static void check_envelope(const char* name, const EnvelopeFit<T>& e) {
    const std::string n(name);
    detail::require_non_negative((n + ".k1").c_str(), e.k1);
    detail::require_non_negative((n + ".k2").c_str(), e.k2);
    detail::require(std::isfinite(e.k3) && e.k3 > T(0) && e.k3 <= T(16), (n + ".k3").c_str(), e.k3, "(0, 16]");
    detail::require(e.k1 + e.k2 > T(0), (n + ".k1 + k2").c_str(), e.k1 + e.k2, "(0, inf)");
  }

  // The minimum of S over each bin, from its ends and 31 interior samples,
  // lowered by 0.1 %: Eq. 12 has at most one interior minimum per bin and is
  // smooth there, so this stays below the true minimum.
  static void tabulate(const EnvelopeFit<T>& e, std::array<T, bins>& out) {
    constexpr int samples = 32;
    for (int b = 0; b < bins; ++b) {
      T lowest = std::numeric_limits<T>::infinity();
      for (int s = 0; s <= samples; ++s) {
        const T fn = (T(b) + T(s) / T(samples)) / T(bins);
        lowest = std::min(lowest, e(fn));
      }
      lowest *= T(0.999);
      out[b] = lowest > T(0) ? T(1) / (lowest * lowest) : std::numeric_limits<T>::infinity();
    }
  }

  // A bound's code: its bits less the sign and the `dropped_bits` lowest
  // mantissa bits, rounded up (a carry into the exponent is exact; the
  // largest finite values go to +inf, still above the bound).
  static constexpr int dropped_bits = sizeof(T) == 8 ? 42 : 10;
  static Word packed_code(T bound) noexcept {
    return static_cast<Word>((std::bit_cast<Word>(bound) + ((Word(1) << dropped_bits) - 1)) >> dropped_bits);
  }

  Values values_;
  std::array<std::array<T, bins>, 3> inv_sq_lower_{};
  std::array<std::uint64_t, bins> packed_{};
};

// Per-bond strength constants (Eqs. 9-11), with the reciprocals the check needs.
template <class T>
struct BondStrength {
  T Rnc{};               // Eq. 9a [N]
  T Rnt{};               // Eq. 9b [N]
  T inv_normal_range{};  // 1 / (Rnc + Rnt)
  T inv_moment_range{};  // 1 / ((Rnc + Rnt) Db/2)
  friend constexpr bool operator==(const BondStrength&, const BondStrength&) = default;
};

// Eqs. 9-10 for a bond of diameter Db with ratios m, n.
template <class T>
BONDLAW_HOST_DEVICE inline BondStrength<T> bond_strength(T m, T n, T Db, T sigma_c, T sigma_t,
                                                         const typename FailureFit<T>::Values& fit) noexcept {
  const T chi_c = compression_geometry_factor(m, n, fit.C1, fit.C2, fit.C3);
  const T Rnc = compressive_bond_strength(chi_c, sigma_c, Db);
  const T Rnt = tensile_bond_strength(tension_geometry_factor<T>(), sigma_t, Db);
  const T range = Rnc + Rnt;
  return {Rnc, Rnt, T(1) / range, T(2) / (range * Db)};
}

}  // namespace bondlaw
