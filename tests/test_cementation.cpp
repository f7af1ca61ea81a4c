// Section 3 as a library call (cementation.hpp): each pair's draw depends on
// the seed and its two spheres only (order-, rank- and beta_0-independent),
// the draws follow Eq. 16's truncated normal, the m <= m0 rule and the
// bond types by hand, defects at their rate, and the bisection on beta_0.
#include <doctest/doctest.h>

#include <limits>

#include <algorithm>
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "test_support.hpp"

using bondlaw::CandidatePair;
using bondlaw::CementationParameters;

namespace {

template <class T>
std::vector<CandidatePair<T>> random_pairs(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> radius(0.8e-4, 1.2e-4), gap(-2e-6, 8e-6);
  std::vector<CandidatePair<T>> pairs(n);
  for (std::size_t k = 0; k < n; ++k)
    pairs[k] = {k, k + 1 + rng() % 1000, T(radius(rng)), T(radius(rng)), T(gap(rng))};
  return pairs;
}

}  // namespace

TEST_CASE_TEMPLATE("each pair's bond depends on the seed and its spheres only, not on the order", T, float, double) {
  const CementationParameters<T> c({.beta_0 = T(0.3), .w = T(0.2), .m0 = T(0.1), .seed = 42});
  auto pairs = random_pairs<T>(2000, 1);
  const auto sites = bondlaw::cement(c, pairs);
  // Shuffled, and with the spheres of every pair swapped: the same site per pair.
  std::vector<std::size_t> order(pairs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  std::vector<CandidatePair<T>> shuffled;
  for (const std::size_t k : order) {
    CandidatePair<T> p = pairs[k];
    std::swap(p.sphere1, p.sphere2);
    std::swap(p.radius1, p.radius2);
    shuffled.push_back(p);
  }
  const auto again = bondlaw::cement(c, shuffled);
  std::size_t bonded = 0, serial = 0;
  for (std::size_t n = 0; n < order.size(); ++n) {
    const auto &a = sites[order[n]], &b = again[n];
    REQUIRE(a.bonded == b.bonded);
    REQUIRE(a.beta_b == b.beta_b);
    REQUIRE(a.Db == b.Db);
    bonded += a.bonded;
    serial += a.bonded && a.Hb > T(0);
  }
  CHECK(bonded > 200);
  CHECK(serial > 50);
  // The draw does not depend on beta_0 (the bisection relies on it); another seed draws otherwise.
  const CementationParameters<T> bigger({.beta_0 = T(0.4), .w = T(0.2), .m0 = T(0.1), .seed = 42});
  const CementationParameters<T> other_seed({.beta_0 = T(0.3), .w = T(0.2), .m0 = T(0.1), .seed = 43});
  CHECK(bondlaw::cement_pair(bigger, pairs[7]).beta_b - sites[7].beta_b == doctest::Approx(0.1).epsilon(1e-5));
  CHECK(bondlaw::cement_pair(other_seed, pairs[7]).beta_b != sites[7].beta_b);
}

TEST_CASE("the draws follow Eq. 16: the truncated normal's mean, variance and range") {
  const double b0 = 0.3, w = 0.2, sigma = w / 3;
  const CementationParameters<double> c({.beta_0 = b0, .w = w, .m0 = 10, .seed = 9});
  const auto pairs = random_pairs<double>(200000, 2);
  double sum = 0, sum2 = 0, lowest = 1, highest = 0;
  for (const auto& p : pairs) {
    const double b = bondlaw::cement_pair(c, p).beta_b;
    sum += b;
    sum2 += (b - b0) * (b - b0);
    lowest = std::min(lowest, b);
    highest = std::max(highest, b);
  }
  const double n = double(pairs.size()), variance = sigma * sigma * 0.973337;  // docs/formulas.md, by hand
  CHECK(std::abs(sum / n - b0) < 4 * std::sqrt(variance / n));
  CHECK(std::abs(sum2 / n - variance) < 4 * variance * std::sqrt(1.9 / n));
  CHECK(lowest >= b0 - w);
  CHECK(highest <= b0 + w);
  CHECK(lowest < b0 - 0.9 * w);  // the tails are reached
  // w = 0: every bond at beta_0 exactly.
  const CementationParameters<double> delta({.beta_0 = 0.29, .w = 0, .m0 = 10});
  for (std::size_t k = 0; k < 100; ++k) CHECK(bondlaw::cement_pair(delta, pairs[k]).beta_b == 0.29);
}

TEST_CASE_TEMPLATE("the m <= m0 rule, parallel at contact, serial across a gap, volumes, by hand", T, float, double) {
  const CementationParameters<T> c({.beta_0 = T(0.29), .w = T(0), .m0 = T(0.1)});
  const T R = T(1e-4), Db = T(0.29) * T(2) * R;  // Ds = 2 R for equal spheres
  const auto site = [&](T gap) { return bondlaw::cement_pair(c, CandidatePair<T>{1, 2, R, R, gap}); };
  const auto touching = site(T(-1e-7));
  CHECK(touching.bonded);
  CHECK(touching.Hb == T(0));
  CHECK(touching.Db == doctest::Approx(Db).epsilon(4 * test::eps<T>));
  CHECK(touching.volume == doctest::Approx(bondlaw::bond_volume(Db, T(0), T(2) * R)).epsilon(8 * test::eps<T>));
  const auto gap = site(T(0.05) * Db);
  CHECK(gap.bonded);
  CHECK(gap.Hb == T(0.05) * Db);
  CHECK(!site(T(0.1001) * Db).bonded);  // m > m0
  CHECK(site(T(0.1001) * Db).volume == T(0));
  CHECK(site(T(0.0999) * Db).bonded);
}

TEST_CASE("defects: that fraction of the eligible pairs is left unbonded, independently of the draws") {
  const auto pairs = random_pairs<double>(100000, 3);
  const CementationParameters<double> all({.beta_0 = 0.3, .w = 0.2, .m0 = 10, .seed = 4});
  const CementationParameters<double> some({.beta_0 = 0.3, .w = 0.2, .m0 = 10, .defects = 0.3, .seed = 4});
  std::size_t kept = 0;
  for (const auto& p : pairs) {
    const auto a = bondlaw::cement_pair(all, p), b = bondlaw::cement_pair(some, p);
    REQUIRE(a.bonded);
    CHECK_FALSE(a.defect);
    CHECK(a.beta_b == b.beta_b);
    CHECK(b.defect == !b.bonded);  // every pair is eligible here: unbonded means a defect
    kept += b.bonded;
  }
  // A pair beyond m0 is neither bonded nor a defect.
  const auto far = bondlaw::cement_pair(CementationParameters<double>({.m0 = 0.1, .defects = 0.9}),
                                        {1, 2, 1e-4, 1e-4, 1e-5});
  CHECK_FALSE(far.bonded);
  CHECK_FALSE(far.defect);
  const double n = double(pairs.size()), expected = 0.7 * n;
  CHECK(std::abs(double(kept) - expected) < 4 * std::sqrt(n * 0.3 * 0.7));
}

TEST_CASE("beta_0 for a bond content by bisection; unreachable contents named with the reachable range") {
  const auto pairs = random_pairs<double>(20000, 4);
  double solids = 0;
  for (std::size_t k = 0; k < 8000; ++k) solids += 4.0 / 3 * 3.141592653589793 * 1e-12;  // 8000 spheres of 0.1 mm
  const CementationParameters<double>::Values base{.w = 0.2, .m0 = 0.1, .seed = 6};
  for (const double content : {0.005, 0.01, 0.03}) {
    const double beta_0 = bondlaw::bond_size_for_content(content, base, pairs, solids);
    auto v = base;
    v.beta_0 = beta_0;
    const double reached = bondlaw::bond_content(CementationParameters<double>(v), pairs, solids);
    INFO("content ", content, ": beta_0 = ", beta_0, ", reached ", reached);
    CHECK(std::abs(reached - content) < 0.01 * content);  // bonds switch on one by one: steps of ~1e-4 of it
  }
  // Any w: the bisection's upper end 1 - w is kept within the parameters' range (1 - w + w <= 1 after rounding).
  for (const double w : {0.0, 0.1, 0.15, 0.2, 0.3, 0.35, 0.45}) {
    auto v = base;
    v.w = w;
    CHECK_NOTHROW(bondlaw::bond_size_for_content(0.1, v, pairs, solids));  // reachable for each w here
  }
  CHECK_THROWS_WITH_AS(bondlaw::bond_size_for_content(0.9, base, pairs, solids),
                       doctest::Contains("cannot be reached"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(bondlaw::bond_size_for_content(-0.1, base, pairs, solids),
                       doctest::Contains("content (Vb/Vs)"), std::invalid_argument);
}

TEST_CASE("bad cementation parameters are refused, naming the parameter and its range") {
  using C = CementationParameters<double>;
  CHECK_THROWS_WITH_AS(C({.beta_0 = 0.1, .w = 0.2}), doctest::Contains("cementation.beta_0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(C({.w = -0.1}), doctest::Contains("cementation.w"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(C({.m0 = std::nan("")}), doctest::Contains("cementation.m0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(C({.defects = 1}), doctest::Contains("cementation.defects = 1 is invalid; valid range: [0, 1)"),
                       std::invalid_argument);
  CHECK_NOTHROW(C({.beta_0 = 0.29, .w = 0}));
}

TEST_CASE_TEMPLATE("cement_pair refuses a NaN gap, a radius not in (0, inf) and coincident centres, naming the pair", T,
                   float, double) {
  const bondlaw::CementationParameters<T> c;
  const T R = T(1e-4), nan = std::numeric_limits<T>::quiet_NaN();
  CHECK(bondlaw::cement_pair(c, {3, 8, R, R, T(0)}).bonded);
  for (const bondlaw::CandidatePair<T>& bad : {bondlaw::CandidatePair<T>{3, 8, R, R, nan},
                                               bondlaw::CandidatePair<T>{3, 8, -R, -R, T(0)},
                                               bondlaw::CandidatePair<T>{3, 8, R, T(0), T(0)},
                                               bondlaw::CandidatePair<T>{3, 8, R, R, T(-2) * R},
                                               bondlaw::CandidatePair<T>{3, 8, R, std::numeric_limits<T>::infinity(), T(0)}})
    CHECK_THROWS_WITH_AS(bondlaw::cement_pair(c, bad), doctest::Contains("cement_pair: spheres 3 and 8: radii"),
                         std::invalid_argument);
}
