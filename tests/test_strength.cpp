// Eqs. 9-12: strength factors, their accuracy in ulps, and hand values.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "test_support.hpp"

namespace {

// Eq. 12 in long double from the T-rounded inputs, as the reference.
template <class T>
long double reference_S(T fn, T k1, T k2, T k3) {
  const long double f = fn;
  if (f == 0) return 0;
  return f * (static_cast<long double>(k1) + static_cast<long double>(k2) * std::pow(-std::log(f), static_cast<long double>(k3)));
}

template <class T>
std::vector<T> fn_samples() {
  std::vector<T> v{T(0),
                   std::numeric_limits<T>::denorm_min(),
                   std::numeric_limits<T>::denorm_min() * T(1000),
                   std::numeric_limits<T>::min(),
                   T(1e-30),
                   T(1e-10),
                   T(1e-3),
                   T(0.25),
                   T(0.5),
                   T(0.9),
                   T(1) - T(1e-6),
                   std::nextafter(T(1), T(0)),
                   T(1)};
  if constexpr (sizeof(T) == 8) v.push_back(T(1) - T(1e-12));
  for (int i = 1; i < 200; ++i) v.push_back(T(i) / T(200));
  return v;
}

}  // namespace

TEST_CASE_TEMPLATE("Eq. 12 strength_factor is accurate to a few ulps over [0, 1]", T, float, double) {
  const bondlaw::FailureFit<T> fit;
  long double worst = 0;
  for (const auto& e : {fit->shear, fit->rolling, fit->twisting})
    for (T fn : fn_samples<T>()) {
      const T s = bondlaw::strength_factor(fn, e.k1, e.k2, e.k3);
      const long double ref = reference_S(fn, e.k1, e.k2, e.k3);
      INFO("fn = ", fn, " k = ", e.k1, " ", e.k2, " ", e.k3);
      REQUIRE(std::isfinite(s));
      if (ref == 0) {
        CHECK(s == T(0));
        continue;
      }
      const long double u = test::ulps(s, ref);
      worst = std::max(worst, u);
      CHECK(u <= 4);
    }
  MESSAGE("strength_factor worst error in ulps: ", static_cast<double>(worst));
}

TEST_CASE_TEMPLATE("Eq. 12 limits: S(0) = 0, S(1) = k1, clamped outside [0, 1]", T, float, double) {
  CHECK(bondlaw::strength_factor(T(0), T(0.055), T(0.439), T(0.696)) == T(0));
  CHECK(bondlaw::strength_factor(T(1), T(0.055), T(0.439), T(0.696)) == T(0.055));
  CHECK(bondlaw::strength_factor(T(-1), T(0.055), T(0.439), T(0.696)) == T(0));
  CHECK(bondlaw::strength_factor(T(2), T(0.055), T(0.439), T(0.696)) == T(0.055));
}

TEST_CASE_TEMPLATE("Eq. 12 envelopes peak where the spec says (Fig. 6)", T, float, double) {
  const bondlaw::FailureFit<T> fit;
  struct Peak {
    bondlaw::EnvelopeFit<T> e;
    double fn, S;
  };
  for (const Peak& p : {Peak{fit->shear, 0.555, 0.199}, Peak{fit->rolling, 0.469, 0.123},
                        Peak{fit->twisting, 0.543, 0.143}}) {
    T best_fn = 0, best = 0;
    for (int i = 1; i < 100000; ++i) {
      const T fn = T(i) / T(100000);
      const T s = p.e(fn);
      if (s > best) best = s, best_fn = fn;
    }
    CHECK(best_fn == doctest::Approx(p.fn).epsilon(0.002));
    CHECK(best == doctest::Approx(p.S).epsilon(0.003));
  }
  // Sr has k1 = 0: its peak is exactly at ln(1/fn) = k3, fn = exp(-0.757).
  const T fn_star = std::exp(-fit->rolling.k3);
  CHECK(fit->rolling(fn_star) >= fit->rolling(fn_star * T(1.001)));
  CHECK(fit->rolling(fn_star) >= fit->rolling(fn_star / T(1.001)));
}

TEST_CASE_TEMPLATE("Eqs. 9-11 by hand for the basic parameter set", T, float, double) {
  const bondlaw::FailureFit<T> fit;
  // chi_c = 1.444 exp(0.702 m) n^0.168: at m = 0, n = 2: 1.444 * 2^0.168 = 1.6224...
  const T chi = bondlaw::compression_geometry_factor(T(0), T(2), fit->C1, fit->C2, fit->C3);
  CHECK(chi == doctest::Approx(1.444 * std::pow(2.0, 0.168)).epsilon(8 * test::eps<T>));
  const T chi2 = bondlaw::compression_geometry_factor(T(0.1), T(10), fit->C1, fit->C2, fit->C3);
  CHECK(chi2 == doctest::Approx(1.444 * std::exp(0.0702) * std::pow(10.0, 0.168)).epsilon(8 * test::eps<T>));
  // The spec: with the printed signs chi_c is in 1.6-2.3 for m in [0, 0.1], n in [2, 10].
  CHECK(chi > T(1.6));
  CHECK(chi2 < T(2.3));
  CHECK(bondlaw::tension_geometry_factor<T>() == T(1));
  // Db = 58 um, sigma_c = 80 MPa: Rnc = chi * 80e6 * pi * (29e-6)^2.
  const T Db = T(58e-6);
  const double area = 3.14159265358979323846 * 29e-6 * 29e-6;
  CHECK(bondlaw::compressive_bond_strength(chi, T(80e6), Db) ==
        doctest::Approx(static_cast<double>(chi) * 80e6 * area).epsilon(8 * test::eps<T>));
  CHECK(bondlaw::tensile_bond_strength(T(1), T(7e6), Db) == doctest::Approx(7e6 * area).epsilon(8 * test::eps<T>));
  CHECK(bondlaw::shear_bond_strength(T(0.2), T(3), T(1)) == doctest::Approx(0.8).epsilon(4 * test::eps<T>));
  CHECK(bondlaw::rolling_bond_strength(T(0.1), T(3), T(1), T(2)) == doctest::Approx(0.4).epsilon(4 * test::eps<T>));
  CHECK(bondlaw::twisting_bond_strength(T(0.1), T(3), T(1), T(2)) == doctest::Approx(0.4).epsilon(4 * test::eps<T>));
  CHECK(bondlaw::normalized_normal_force(T(-1), T(3), T(1)) == T(0));
  CHECK(bondlaw::normalized_normal_force(T(3), T(3), T(1)) == T(1));
}

TEST_CASE_TEMPLATE("the tabulated envelope bounds lie below Eq. 12 everywhere", T, float, double) {
  const bondlaw::FailureFit<T> fit;
  const bondlaw::EnvelopeFit<T> envelopes[3] = {fit->shear, fit->rolling, fit->twisting};
  for (int d = 0; d < 3; ++d)
    for (int i = 0; i <= 20000; ++i) {
      const T fn = T(i) / T(20000);
      const T S = envelopes[d](fn);
      const T inv = fit.inverse_squared_lower_bounds(d)[bondlaw::FailureFit<T>::bin_of(fn)];
      INFO("direction ", d, " fn = ", fn);
      CHECK((std::isinf(inv) || S * S * inv >= T(1)));  // S >= the bound; inf where the bound is 0
    }
}

// The failure check reads a bin's three bounds from one packed word: each
// decoded bound at or above the tabulated one (never a weaker proof), within
// the code's rounding (2^-10 for double, 2^-13 for float), +inf kept, and
// still below Eq. 12 over its bin; for the paper's fit and one whose rolling
// envelope nears 0 over many bins (k3 = 12: bounds beyond float's range).
TEST_CASE_TEMPLATE("the packed envelope bounds decode to the tabulated ones, rounded up", T, float, double) {
  using Fit = bondlaw::FailureFit<T>;
  typename Fit::Values steep;
  steep.rolling = {T(0), T(0.4), T(12)};
  const T rounding = std::is_same_v<T, double> ? T(1) / T(1024) : T(1) / T(8192);
  for (const auto& values : {typename Fit::Values{}, steep}) {
    const Fit fit(values);
    const bondlaw::EnvelopeFit<T> envelopes[3] = {fit->shear, fit->rolling, fit->twisting};
    int infinite = 0;
    for (int b = 0; b < Fit::bins; ++b)
      for (int d = 0; d < 3; ++d) {
        const T table = fit.inverse_squared_lower_bounds(d)[b];
        const T decoded = Fit::unpack_bound(fit.packed_bounds()[b], d);
        INFO("bin ", b, " direction ", d, " table ", table, " decoded ", decoded);
        if (std::isinf(table)) {
          CHECK(std::isinf(decoded));
          ++infinite;
          continue;
        }
        CHECK(decoded >= table);
        CHECK(decoded <= table * (T(1) + rounding));
        for (int i = 0; i <= 200; ++i) {  // a valid bound over the whole bin, both ends included
          const T fn = (T(b) + T(i) / T(200)) / T(Fit::bins);
          const T S = envelopes[d](fn);
          CHECK(S * S * decoded >= T(1));
        }
      }
    CHECK(infinite > 0);  // the rolling envelope is 0 at fn = 1 (k1 = 0) in both fits
  }
}

// The batched pass reads the bin from the bits of 2^52 + floor(fn bins) where
// it cannot convert to a 64-bit integer: the same bin everywhere on [0, 1],
// bin edges included.
TEST_CASE_TEMPLATE("wide_bin_of gives bin_of's bin over [0, 1]", T, float, double) {
  using Fit = bondlaw::FailureFit<T>;
  for (int i = 0; i <= 100000; ++i) {
    const T fn = T(i) / T(100000);
    INFO("fn = ", fn);
    CHECK(Fit::wide_bin_of(fn) == Fit::bin_of(fn));
  }
  for (int b = 0; b <= Fit::bins; ++b) {  // the edges b / bins and their neighbours
    const T edge = T(b) / T(Fit::bins);
    for (const T fn : {edge, std::nextafter(edge, T(0)), std::nextafter(edge, T(1))}) {
      INFO("fn = ", fn);
      CHECK(Fit::wide_bin_of(fn) == Fit::bin_of(fn));
    }
  }
  CHECK(Fit::wide_bin_of(T(0)) == 0);
  CHECK(Fit::wide_bin_of(T(1)) == Fit::bins - 1);
  CHECK(Fit::bin_of(T(0.5)) == Fit::bins / 2);
}
