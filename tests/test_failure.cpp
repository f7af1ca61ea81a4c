// Eq. 13 and the basic modes; the fast check agrees with the exact one.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>

#include "test_support.hpp"

namespace {
template <class T>
struct Setup {
  bondlaw::FailureFit<T> fit;
  // A bond with Rnc = 9, Rnt = 1 (so fn = (Fn + 1)/10) and Db = 2 (moment range 10).
  bondlaw::BondStrength<T> s{T(9), T(1), T(0.1), T(0.1)};
};
}  // namespace

TEST_CASE_TEMPLATE("compression and tension failure at fn = 1 and fn = 0", T, float, double) {
  Setup<T> k;
  auto r = bondlaw::evaluate_failure(k.fit, k.s, T(9), T(0), T(0), T(0));
  CHECK(r.mode == bondlaw::FailureMode::compression);
  CHECK(r.fn == T(1));
  r = bondlaw::evaluate_failure(k.fit, k.s, std::nextafter(T(9), T(0)), T(0), T(0), T(0));
  CHECK(r.intact());
  r = bondlaw::evaluate_failure(k.fit, k.s, T(-1), T(0), T(0), T(0));
  CHECK(r.mode == bondlaw::FailureMode::tension);
  CHECK(r.fn == T(0));
  r = bondlaw::evaluate_failure(k.fit, k.s, T(-0.999), T(0), T(0), T(0));
  CHECK(r.intact());
  // Zero shear, rolling and twisting loads never fail, wherever fn is inside (0, 1).
  for (T Fn : {T(-0.99999), T(0), T(8.99999)}) CHECK(bondlaw::evaluate_failure(k.fit, k.s, Fn, T(0), T(0), T(0)).intact());
}

TEST_CASE_TEMPLATE("coupled failure: fs^2 + fr^2 + ft^2 >= 1 with the hand values of Eqs. 11-12", T, float, double) {
  Setup<T> k;
  const T Fn = T(4);  // fn = 0.5
  const T fn = T(0.5);
  const T Ss = k.fit->shear(fn), Sr = k.fit->rolling(fn), St = k.fit->twisting(fn);
  const T Rs = Ss * T(10), Rr = Sr * T(10), Rt = St * T(10);
  // Each alone at 99.9 % and at 100.1 % of its strength.
  for (int dir = 0; dir < 3; ++dir)
    for (T scale : {T(0.999), T(1.001)}) {
      const T loads[3] = {dir == 0 ? scale * Rs : T(0), dir == 1 ? scale * Rr : T(0), dir == 2 ? scale * Rt : T(0)};
      const auto r = bondlaw::evaluate_failure(k.fit, k.s, Fn, loads[0] * loads[0], loads[1] * loads[1],
                                               loads[2] * loads[2]);
      INFO("direction ", dir, " scale ", scale);
      CHECK(r.fn == doctest::Approx(0.5).epsilon(4 * test::eps<T>));
      CHECK(r.mode == (scale > T(1) ? bondlaw::FailureMode::coupled : bondlaw::FailureMode::intact));
      const T sum = r.fs2 + r.fr2 + r.ft2;
      CHECK(sum == doctest::Approx(static_cast<double>(scale * scale)).epsilon(32 * test::eps<T>));
    }
  // Combined: 0.6^2 + 0.6^2 + 0.6^2 = 1.08 breaks, 0.5^2 * 3 = 0.75 does not.
  auto r = bondlaw::evaluate_failure(k.fit, k.s, Fn, T(0.36) * Rs * Rs, T(0.36) * Rr * Rr, T(0.36) * Rt * Rt);
  CHECK(r.mode == bondlaw::FailureMode::coupled);
  CHECK(r.fs2 == doctest::Approx(0.36).epsilon(32 * test::eps<T>));
  CHECK(r.fr2 == doctest::Approx(0.36).epsilon(32 * test::eps<T>));
  CHECK(r.ft2 == doctest::Approx(0.36).epsilon(32 * test::eps<T>));
  r = bondlaw::evaluate_failure(k.fit, k.s, Fn, T(0.25) * Rs * Rs, T(0.25) * Rr * Rr, T(0.25) * Rt * Rt);
  CHECK(r.intact());
}

TEST_CASE_TEMPLATE("the fast check decides exactly as the exact one (random loads)", T, float, double) {
  Setup<T> k;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> Fn_dist(-1.2, 9.2), load(0.0, 2.5);
  int broken = 0, intact = 0;
  for (int i = 0; i < 200000; ++i) {
    const T Fn = T(Fn_dist(rng));
    const T a = T(load(rng)), b = T(load(rng)), c = T(load(rng) * 0.5);
    const auto exact = bondlaw::evaluate_failure(k.fit, k.s, Fn, a * a, b * b, c * c);
    const auto fast = bondlaw::check_failure(k.fit, k.s, Fn, a * a, b * b, c * c);
    INFO("Fn = ", Fn, " loads ", a, " ", b, " ", c);
    REQUIRE(exact.mode == fast.mode);
    CHECK(exact.fn == fast.fn);
    (exact.intact() ? intact : broken)++;
  }
  CHECK(broken > 1000);
  CHECK(intact > 1000);
}

TEST_CASE_TEMPLATE("diagnostics stay finite where an envelope vanishes", T, float, double) {
  Setup<T> k;
  // fn just below 1: Sr -> 0 (k1 = 0 for rolling); a rolling moment gives a huge but finite fr2.
  const T Fn = std::nextafter(T(9), T(0));
  const auto r = bondlaw::evaluate_failure(k.fit, k.s, Fn, T(0), T(1), T(0));
  CHECK(r.mode == bondlaw::FailureMode::coupled);
  CHECK(std::isfinite(r.fr2));
  CHECK(std::isfinite(r.fs2 + r.fr2 + r.ft2));
}

TEST_CASE("failure modes have names") {
  CHECK(std::string(bondlaw::to_string(bondlaw::FailureMode::coupled)) == "coupled");
  CHECK(std::string(bondlaw::to_string(bondlaw::FailureMode::tension)) == "tension");
  CHECK(std::string(bondlaw::to_string(bondlaw::FailureMode::compression)) == "compression");
  CHECK(std::string(bondlaw::to_string(bondlaw::FailureMode::intact)) == "intact");
}
