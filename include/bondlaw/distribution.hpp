// Bond distribution, Section 3 (Eqs. 15-16): the bond-size factor beta_b
// follows a normal law of mean beta_0 truncated to [beta_0 - w, beta_0 + w],
// w being three standard deviations.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "parameters.hpp"

namespace bondlaw {

// Eq. 16 as printed: f(beta_b; beta_0, w) = 3/(sqrt(2 pi) w) exp(-9 (beta_b - beta_0)^2 / (2 w^2)),
// zero outside [beta_0 - w, beta_0 + w]. Not renormalized: it integrates to
// erf(3/sqrt 2) = 0.9973 over the window (the sampler below draws from the
// truncated law, which is). w = 0 (Section 4.6: every bond at beta_0) is a
// delta at beta_0: +inf there, 0 elsewhere (never NaN).
template <class T>
T bond_size_density(T beta_b, T beta_0, T w) noexcept {
  if (w == T(0)) return beta_b == beta_0 ? std::numeric_limits<T>::infinity() : T(0);
  if (!(std::abs(beta_b - beta_0) <= w)) return T(0);
  const T z = T(3) * (beta_b - beta_0) / w;
  return T(3) / (std::sqrt(T(2) * std::numbers::pi_v<T>) * w) * std::exp(-z * z / T(2));
}

// Draws beta_b from Eq. 16, the normal law of mean beta_0 and standard
// deviation w/3 truncated to [beta_0 - w, beta_0 + w], by rejection (99.7 %
// of draws accepted). w = 0 gives beta_0 exactly.
template <class T>
class BondSizeSampler {
 public:
  BondSizeSampler(T beta_0, T w) : beta_0_(beta_0), w_(w), normal_(T(0), T(1)) {
    detail::require_positive("distribution.beta_0", beta_0);
    detail::require_non_negative("distribution.w", w);
    detail::require(beta_0 + w <= T(1), "distribution.beta_0 + w", beta_0 + w, "(0, 1] (Db <= Ds)");
    detail::require(beta_0 - w > T(0), "distribution.beta_0 - w", beta_0 - w, "(0, 1)");
  }

  template <class Generator>
  T operator()(Generator& g) {
    if (w_ == T(0)) return beta_0_;
    for (;;) {
      const T z = normal_(g);
      if (std::abs(z) <= T(3)) return beta_0_ + w_ * z / T(3);
    }
  }

  // The truncated law's mean and variance (a = 3 standard deviations:
  // sigma^2 (1 - 2 a phi(a) / (2 Phi(a) - 1)), phi and Phi the standard normal's).
  T mean() const noexcept { return beta_0_; }
  T variance() const noexcept {
    const T sigma = w_ / T(3), a = T(3);
    const T phi = std::exp(-a * a / T(2)) / std::sqrt(T(2) * std::numbers::pi_v<T>);
    const T mass = std::erf(a / std::sqrt(T(2)));
    return sigma * sigma * (T(1) - T(2) * a * phi / mass);
  }

 private:
  T beta_0_, w_;
  std::normal_distribution<T> normal_;
};

}  // namespace bondlaw
