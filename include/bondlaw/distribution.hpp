// Bond distribution, Section 3 (Eqs. 15-16): the bond-size factor beta_b
// follows a normal law of mean beta_0 truncated to [beta_0 - w, beta_0 + w],
// w being three standard deviations.
#pragma once

#include <cmath>
#include <numbers>
#include <random>

#include "parameters.hpp"

namespace bondlaw {

// Eq. 16: f(beta_b; beta_0, w) = 3/(sqrt(2 pi) w) exp(-9 (beta_b - beta_0)^2 / (2 w^2)),
// zero outside [beta_0 - w, beta_0 + w] (values there are not used).
template <class T>
T bond_size_density(T beta_b, T beta_0, T w) noexcept {
  if (!(std::abs(beta_b - beta_0) <= w)) return T(0);
  const T z = T(3) * (beta_b - beta_0) / w;
  return T(3) / (std::sqrt(T(2) * std::numbers::pi_v<T>) * w) * std::exp(-z * z / T(2));
}

// Draws beta_b from Eq. 16 by rejection of the untruncated normal.
template <class T>
class BondSizeSampler {
 public:
  BondSizeSampler(T beta_0, T w) : beta_0_(beta_0), w_(w), normal_(beta_0, w / T(3)) {
    detail::require_positive("distribution.beta_0", beta_0);
    detail::require_positive("distribution.w", w);
    detail::require(beta_0 + w <= T(1), "distribution.beta_0 + w", beta_0 + w, "(0, 1] (Db <= Ds)");
    detail::require(beta_0 - w > T(0), "distribution.beta_0 - w", beta_0 - w, "(0, 1)");
  }

  template <class Generator>
  T operator()(Generator& g) {
    for (;;) {  // accepts 99.7 % of draws
      const T b = normal_(g);
      if (std::abs(b - beta_0_) <= w_) return b;
    }
  }

 private:
  T beta_0_, w_;
  std::normal_distribution<T> normal_;
};

}  // namespace bondlaw
