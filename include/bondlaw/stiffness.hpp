// Bond stiffness, Eqs. 1-8 (Section 2.3).
//
// Closed forms of the integrals
//   Kn,b = Integral_0^{Db/2} 2 pi r Eb / h(r) dr              (Eq. 2)
//   Kr,b = Integral_0^{Db/2}   pi r^3 Eb / h(r) dr            (Eq. 6)
// with h(r) from Eq. 1, rewritten so that no digits cancel (docs/formulas.md
// derives them). Symbols: m = Hb/Db, n = Ds/Db, w = sqrt(n^2 - 1),
// d = n - w = 1/(n + w), p = m (n + w), x = 1/p = d/m.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

#include "config.hpp"

namespace bondlaw {

namespace detail {

// With u = x/(2 + x), so that log1p(x) = 2 atanh(u) and x = 2u/(1 - u):
//   x - log1p(x)                 = sum_{k>=2} c2_k u^k,  c2_k = 2 - [k odd] 2/k
//   x - log1p(x) - x^2/2 + x^3/3 = sum_{k>=4} c4_k u^k,  c4_k = 4k^2/3 - 6k + 20/3 - [k odd] 2/k
// Every coefficient is positive, so the sums lose no digits; for x <= 1
// (u <= 1/3) the terms fall at least threefold each step.
template <class T, class Coefficient>
BONDLAW_HOST_DEVICE constexpr T positive_u_series(T u, int first_power, T first_term, Coefficient c) noexcept {
  T power = first_term;  // u^first_power, or that power scaled as the caller needs
  T sum = 0;
  for (int k = first_power; k < first_power + 200; ++k) {
    const T term = c(k) * power;
    sum += term;
    if (term <= sum * (std::numeric_limits<T>::epsilon() / T(8))) break;
    power *= u;
  }
  return sum;
}

// x - log1p(x) for 0 <= x <= 1.
template <class T>
BONDLAW_HOST_DEVICE constexpr T x_minus_log1p_small(T x) noexcept {
  const T u = x / (T(2) + x);
  return positive_u_series<T>(u, 2, u * u, [](int k) { return T(2) - ((k & 1) ? T(2) / T(k) : T(0)); });
}

// (x - log1p(x) - x^2/2 + x^3/3) / x^3 for 0 <= x <= 1; dividing by x^3
// (u^3/x^3 = 1/(2 + x)^3) keeps it clear of underflow for tiny x.
template <class T>
BONDLAW_HOST_DEVICE constexpr T log1p_tail4_over_cube_small(T x) noexcept {
  const T u = x / (T(2) + x);
  const T scale = T(2) + x;
  return positive_u_series<T>(u, 4, u, [](int k) {
           const T kk = T(k);
           return T(4) * kk * kk / T(3) - T(6) * kk + T(20) / T(3) - ((k & 1) ? T(2) / kk : T(0));
         }) /
         (scale * scale * scale);
}

// The shared geometry of Eqs. 3 and 7.
template <class T>
struct BondShape {
  T w, d, p;
};

template <class T>
BONDLAW_HOST_DEVICE inline BondShape<T> bond_shape(T m, T n) noexcept {
  const T w = std::sqrt((n - T(1)) * (n + T(1)));  // exact n - 1 keeps n -> 1 accurate
  return {w, T(1) / (n + w), m * (n + w)};
}

// m ln(1 + 1/p) for p < 1, with m ln(...) -> 0 at m = 0 (no 0 * inf).
template <class T>
BONDLAW_HOST_DEVICE inline T m_log1p_inverse(T m, T p) noexcept {
  return m > T(0) ? m * (std::log1p(p) - std::log(p)) : T(0);
}

}  // namespace detail

// Eq. 3: normal stiffness of the bond cylinder, for m > 0, n >= 1.
//   Kn,b = (pi Eb Db / 2) [ (m + n) ln(1 + x) - d ]                 (printed form, x > 1)
//        = (pi Eb Db / 2) [ n ln(1 + x) - m (x - ln(1 + x)) ]        (x <= 1, series)
// Diverges like (pi Eb Db n / 2) ln(1/m) as m -> 0 (see BondMaterial::min_slenderness).
template <class T>
BONDLAW_HOST_DEVICE inline T bond_normal_stiffness(T Eb, T Db, T m, T n) noexcept {
  [[maybe_unused]] const auto [w, d, p] = detail::bond_shape(m, n);  // w: only Eq. 7 needs it
  T bracket;
  if (p >= T(1)) {
    const T x = T(1) / p;
    bracket = n * std::log1p(x) - m * detail::x_minus_log1p_small(x);
  } else {
    bracket = (m + n) * (std::log1p(p) - std::log(p)) - d;
  }
  return std::numbers::pi_v<T> / T(2) * Eb * Db * bracket;
}

// Eq. 4: Ks,b = Kn,b / (2 (1 + nu_b)).
template <class T>
BONDLAW_HOST_DEVICE constexpr T bond_tangential_stiffness(T Kn_b, T nu_b) noexcept {
  return Kn_b / (T(2) * (T(1) + nu_b));
}

// Eq. 7: rolling stiffness of the bond cylinder, for m >= 0, n >= 1.
//   Kr,b = (pi Eb Db^3 / 16) B, with (L = m + n)
//   B = L (m + 2n) (d - m ln(1 + x)) - (m + 3n) d^2/2 + d^3/3                       (x > 1)
//   B = d x (n w - 2 n^2 x / 3) + L (m + 2n) m (x - ln(1+x) - x^2/2 + x^3/3)        (x <= 1)
// The second line is the first with its leading terms cancelled by hand; it
// keeps full precision in the flat-cylinder limits (n -> inf or m -> inf).
template <class T>
BONDLAW_HOST_DEVICE inline T bond_rolling_stiffness(T Eb, T Db, T m, T n) noexcept {
  const auto [w, d, p] = detail::bond_shape(m, n);
  const T L = m + n;
  T bracket;
  if (p >= T(1)) {
    const T x = T(1) / p;
    // m x = d; the tail is scaled by x^3 so that no product over- or underflows.
    bracket = d * ((n * w - T(2) / T(3) * n * n * x) * x +
                   (L * x) * ((m + T(2) * n) * x) * detail::log1p_tail4_over_cube_small(x));
  } else {
    bracket = L * (m + T(2) * n) * (d - detail::m_log1p_inverse(m, p)) - (m + T(3) * n) * d * d / T(2) +
              d * d * d / T(3);
  }
  return std::numbers::pi_v<T> / T(16) * Eb * Db * Db * Db * bracket;
}

// Eq. 8: Kt,b = Kr,b / (1 + nu_b).
template <class T>
BONDLAW_HOST_DEVICE constexpr T bond_twisting_stiffness(T Kr_b, T nu_b) noexcept {
  return Kr_b / (T(1) + nu_b);
}

// Fig. 3b: a particle spring and a bond spring in series.
template <class T>
BONDLAW_HOST_DEVICE constexpr T series_stiffness(T K_particle, T K_bond) noexcept {
  return K_particle * K_bond / (K_particle + K_bond);
}

}  // namespace bondlaw
