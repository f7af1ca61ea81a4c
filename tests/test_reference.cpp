// The reference quadrature checks itself before it judges anything else.
#include <doctest/doctest.h>

#include <cmath>

#include "reference/quadrature.hpp"

using reference::Real;

TEST_CASE("Gauss-Kronrod 15 constants integrate polynomials exactly") {
  for (int degree = 0; degree <= 22; ++degree) {
    const auto e = reference::gauss_kronrod15([&](Real x) { return std::pow(x, degree); }, -1, 1);
    const Real exact = degree % 2 ? 0 : Real(2) / (degree + 1);
    INFO("degree ", degree);
    CHECK(std::fabs(e.kronrod - exact) <= 1e-18L);
    if (degree <= 13) CHECK(std::fabs(e.gauss - exact) <= 1e-18L);
  }
}

TEST_CASE("graded adaptive quadrature on near-singular integrands") {
  // Integral_0^1 sqrt(x) = 2/3 and Integral_0^1 x/(x^2 + 1e-16) = ln(1 + 1e16)/2.
  CHECK(std::fabs(reference::integrate([](Real x) { return std::sqrt(x); }, 0, 1) - Real(2) / 3) <= 1e-18L);
  const Real peaked = reference::integrate([](Real x) { return x / (x * x + 1e-16L); }, 0, 1);
  CHECK(std::fabs(peaked / (std::log1p(1e16L) / 2) - 1) <= 1e-17L);
}
