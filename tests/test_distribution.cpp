// The bond distribution of Section 3 (distribution.hpp): Eq. 16's truncated
// normal density and its sampler.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "test_support.hpp"

TEST_CASE("Eq. 16: density of the truncated normal and the sampler") {
  const double b0 = 0.29, w = 0.2;
  CHECK(bondlaw::bond_size_density(b0, b0, w) == doctest::Approx(3 / (std::sqrt(2 * std::numbers::pi) * w)));
  CHECK(bondlaw::bond_size_density(b0 + w * 1.0001, b0, w) == 0.0);
  CHECK(bondlaw::bond_size_density(b0 + w, b0, w) == doctest::Approx(bondlaw::bond_size_density(b0, b0, w) * std::exp(-4.5)));
  // Density integrates to erf(3/sqrt 2) = 0.9973 over the window (midpoint rule).
  double integral = 0;
  const int cells = 20000;
  for (int i = 0; i < cells; ++i) integral += bondlaw::bond_size_density(b0 - w + (i + 0.5) * 2 * w / cells, b0, w) * 2 * w / cells;
  CHECK(integral == doctest::Approx(std::erf(3 / std::sqrt(2.0))).epsilon(1e-7));

  bondlaw::BondSizeSampler<double> sample(b0, w);
  std::mt19937_64 rng(7);
  double sum = 0, sum2 = 0;
  const int draws = 200000;
  for (int i = 0; i < draws; ++i) {
    const double b = sample(rng);
    REQUIRE(std::abs(b - b0) <= w);
    sum += b;
    sum2 += b * b;
  }
  const double mean = sum / draws, sd = std::sqrt(sum2 / draws - mean * mean);
  CHECK(mean == doctest::Approx(b0).epsilon(0.002));
  // Truncation at 3 sigma reduces the standard deviation by 1.3 %.
  CHECK(sd == doctest::Approx(w / 3 * 0.9865).epsilon(0.01));
  CHECK_THROWS_AS(bondlaw::BondSizeSampler<double>(0.9, 0.2), std::invalid_argument);
}

TEST_CASE("the sampler's mean and variance are the truncated normal's, by hand") {
  // Var = sigma^2 (1 - 2 a phi(a) / (2 Phi(a) - 1)) at a = 3, sigma = w/3: by hand 0.973337 sigma^2.
  const double b0 = 0.3, w = 0.15, sigma = w / 3;
  const double phi3 = std::exp(-4.5) / std::sqrt(2 * std::numbers::pi), mass = std::erf(3 / std::sqrt(2.0));
  const double hand = sigma * sigma * (1 - 6 * phi3 / mass);
  CHECK(hand / (sigma * sigma) == doctest::Approx(0.973337).epsilon(1e-6));
  bondlaw::BondSizeSampler<double> sample(b0, w);
  CHECK(sample.mean() == b0);
  CHECK(sample.variance() == doctest::Approx(hand).epsilon(1e-12));
  std::mt19937_64 rng(11);
  const int draws = 400000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < draws; ++i) {
    const double b = sample(rng);
    sum += b;
    sum2 += (b - b0) * (b - b0);
  }
  // Within 4 standard errors of the mean and of the variance (kurtosis of a 3-sigma truncation ~2.9).
  CHECK(std::abs(sum / draws - b0) < 4 * std::sqrt(hand / draws));
  CHECK(std::abs(sum2 / draws - hand) < 4 * hand * std::sqrt(1.9 / draws));
}

TEST_CASE("w = 0 (Section 4.6): every bond at beta_0; the density is a delta, never NaN") {
  bondlaw::BondSizeSampler<double> sample(0.29, 0.0);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 100; ++i) CHECK(sample(rng) == 0.29);
  CHECK(sample.variance() == 0.0);
  CHECK(std::isinf(bondlaw::bond_size_density(0.29, 0.29, 0.0)));
  CHECK(bondlaw::bond_size_density(0.2901, 0.29, 0.0) == 0.0);
  CHECK(!std::isnan(bondlaw::bond_size_density(0.29, 0.29, 0.0)));
  CHECK_THROWS_AS(bondlaw::BondSizeSampler<double>(0.29, -0.1), std::invalid_argument);
}
