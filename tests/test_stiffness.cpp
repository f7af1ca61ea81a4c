// Eqs. 2-8 against long-double quadrature of the paper's integrals, limits,
// monotonicity and finiteness.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "reference/quadrature.hpp"
#include "test_support.hpp"

namespace {

using reference::Real;

template <class T>
T tolerance();
template <>
float tolerance<float>() { return 1e-5f; }
template <>
double tolerance<double>() { return 1e-13; }

template <class T>
std::vector<T> m_grid() { return test::log_grid<T>(T(1e-8), T(100), 41); }

template <class T>
std::vector<T> n_grid() {
  auto g = test::log_grid<T>(T(1), T(1e6), 41);
  g.push_back(T(1) + std::ldexp(T(1), -23));  // the float just above 1
  return g;
}

// Quadrature at the exact T-representable inputs, computed once per (m, n).
Real cached(bool rolling, Real m, Real n) {
  static std::map<std::tuple<bool, Real, Real>, Real> cache;
  const auto key = std::make_tuple(rolling, m, n);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const Real v = rolling ? reference::rolling_stiffness(m, n) : reference::normal_stiffness(m, n);
  cache.emplace(key, v);
  return v;
}

constexpr Real pi = 3.141592653589793238462643383279502884L;

}  // namespace

TEST_CASE_TEMPLATE("Eq. 3 (Kn,b) matches quadrature of Eq. 2 on the m-n grid", T, float, double) {
  long double worst = 0;
  for (T m : m_grid<T>())
    for (T n : n_grid<T>()) {
      const T k = bondlaw::bond_normal_stiffness(T(1), T(1), m, n);
      const Real ref = pi * cached(false, m, n);
      const long double err = test::relative_error(k, ref);
      worst = std::max(worst, err);
      INFO("m = ", m, " n = ", n, " Kn = ", k, " quadrature = ", static_cast<double>(ref));
      CHECK(err <= tolerance<T>());
    }
  MESSAGE("Kn,b worst relative error: ", static_cast<double>(worst));
}

TEST_CASE_TEMPLATE("Eq. 7 (Kr,b) matches quadrature of Eq. 6 on the m-n grid, m = 0 included", T, float, double) {
  long double worst = 0;
  auto ms = m_grid<T>();
  ms.push_back(T(0));
  for (T m : ms)
    for (T n : n_grid<T>()) {
      const T k = bondlaw::bond_rolling_stiffness(T(1), T(1), m, n);
      const Real ref = pi * cached(true, m, n);
      const long double err = test::relative_error(k, ref);
      worst = std::max(worst, err);
      INFO("m = ", m, " n = ", n, " Kr = ", k, " quadrature = ", static_cast<double>(ref));
      CHECK(err <= tolerance<T>());
    }
  MESSAGE("Kr,b worst relative error: ", static_cast<double>(worst));
}

TEST_CASE_TEMPLATE("stiffness scales with Eb and Db as the integrals do", T, float, double) {
  const T m = T(0.05), n = T(3.5), Eb = T(3.5e7), Db = T(5.8e-5);
  CHECK(test::relative_error(bondlaw::bond_normal_stiffness(Eb, Db, m, n),
                             Eb * Db * bondlaw::bond_normal_stiffness(T(1), T(1), m, n)) <= 8 * test::eps<T>);
  CHECK(test::relative_error(bondlaw::bond_rolling_stiffness(Eb, Db, m, n),
                             Eb * Db * Db * Db * bondlaw::bond_rolling_stiffness(T(1), T(1), m, n)) <= 8 * test::eps<T>);
}

TEST_CASE_TEMPLATE("Eqs. 4 and 8 by hand", T, float, double) {
  CHECK(bondlaw::bond_tangential_stiffness(T(2.4), T(0.2)) == doctest::Approx(1.0).epsilon(4 * test::eps<T>));
  CHECK(bondlaw::bond_twisting_stiffness(T(2.4), T(0.2)) == doctest::Approx(2.0).epsilon(4 * test::eps<T>));
  CHECK(bondlaw::series_stiffness(T(3), T(6)) == doctest::Approx(2.0).epsilon(4 * test::eps<T>));
}

TEST_CASE_TEMPLATE("flat-cylinder limit n -> inf at fixed m: Kn -> pi Eb Db^2/(4 Hb), Kr -> pi Eb Db^4/(64 Hb)", T,
                   float, double) {
  for (T m : {T(0.01), T(0.1), T(1)}) {
    for (T n : {T(1e5), T(1e7)}) {
      // The leading correction is of relative size 1/(2 m n) (the curved ends).
      const T bound = T(1) / (m * n) + 16 * test::eps<T>;
      const T kn = bondlaw::bond_normal_stiffness(T(1), T(1), m, n) * T(4) * m / std::numbers::pi_v<T>;
      const T kr = bondlaw::bond_rolling_stiffness(T(1), T(1), m, n) * T(64) * m / std::numbers::pi_v<T>;
      INFO("m = ", m, " n = ", n);
      CHECK(std::abs(kn - T(1)) <= bound);
      CHECK(std::abs(kr - T(1)) <= bound);
      CHECK(kn <= T(1) + 4 * test::eps<T>);  // the curved ends only add thickness
      CHECK(kr <= T(1) + 4 * test::eps<T>);
    }
  }
}

TEST_CASE_TEMPLATE("flat-cylinder limit m -> inf: Kn -> pi Eb Db^2/(4 Hb) with an O(1/m) correction", T, float,
                   double) {
  for (T n : {T(1), T(2), T(10)}) {
    T previous_gap = T(1);
    for (T m : {T(1e2), T(1e3), T(1e4)}) {
      const T kn = bondlaw::bond_normal_stiffness(T(1), T(1), m, n) * T(4) * m / std::numbers::pi_v<T>;
      const T kr = bondlaw::bond_rolling_stiffness(T(1), T(1), m, n) * T(64) * m / std::numbers::pi_v<T>;
      const T gap = T(1) - kn;
      INFO("m = ", m, " n = ", n);
      CHECK(gap > T(0));
      CHECK(gap <= T(1) / m);
      CHECK(std::abs(T(1) - kr) <= T(2) / m);
      CHECK(gap < previous_gap / T(5));  // shrinks like 1/m
      previous_gap = gap;
    }
  }
}

TEST_CASE_TEMPLATE("Kn,b grows like (pi Eb Db n/2) ln(1/m) as m -> 0", T, float, double) {
  // By hand from Eq. 2: Kn,b / (pi Eb Db n/2) = -ln m - ln(n + w) - d/n + O(m ln m).
  for (T n : {T(1), T(3.448), T(100)}) {
    const T w = std::sqrt(n * n - T(1));
    const T asymptote = -std::log(n + w) - T(1) / ((n + w) * n);
    for (T m : {T(1e-12), T(1e-20), T(1e-30)}) {
      const T scaled = bondlaw::bond_normal_stiffness(T(1), T(1), m, n) * T(2) / (std::numbers::pi_v<T> * n);
      INFO("m = ", m, " n = ", n);
      CHECK(std::abs(scaled + std::log(m) - asymptote) <= T(1e-9) + 64 * test::eps<T> * std::abs(std::log(m)));
    }
  }
}

TEST_CASE_TEMPLATE("Kr,b at m = 0 equals the spec's hand formula", T, float, double) {
  // Kr,b(m = 0) = pi Eb Db^3 (2n^3 - 2n^2 s + 3n + 2s)/96, s = sqrt(n^2 - 1), evaluated in
  // long double: the form cancels ~n digits, harmless there for n <= 100.
  for (T n : {T(1), T(1.001), T(1.5), T(3.448), T(10), T(100)}) {
    const long double nl = n, s = std::sqrt(nl * nl - 1);
    const long double hand = pi * (2 * nl * nl * nl - 2 * nl * nl * s + 3 * nl + 2 * s) / 96;
    INFO("n = ", n);
    CHECK(test::relative_error(bondlaw::bond_rolling_stiffness(T(1), T(1), T(0), n), hand) <= 32 * test::eps<T>);
  }
}

TEST_CASE_TEMPLATE("n -> 1: the bond as wide as the grain, by hand", T, float, double) {
  // n = 1: w = 0, d = 1, Kn,b = (pi Eb Db/2) [(m + 1) ln(1 + 1/m) - 1].
  for (T m : {T(1e-3), T(0.1), T(1), T(10)}) {
    const long double ml = m;
    const long double hand = pi / 2 * ((ml + 1) * std::log1p(1 / ml) - 1);
    INFO("m = ", m);
    CHECK(test::relative_error(bondlaw::bond_normal_stiffness(T(1), T(1), m, T(1)), hand) <= 64 * test::eps<T>);
    // Continuity: one ulp above n = 1 moves Kn,b by O(sqrt(ulp)) at most.
    const T above = std::nextafter(T(1), T(2));
    CHECK(test::relative_error(bondlaw::bond_normal_stiffness(T(1), T(1), m, above),
                               bondlaw::bond_normal_stiffness(T(1), T(1), m, T(1))) <=
          4 * std::sqrt(test::eps<T>));
  }
  CHECK(test::relative_error(bondlaw::bond_rolling_stiffness(T(1), T(1), T(0), T(1)), 5 * pi / 96) <=
        8 * test::eps<T>);
}

TEST_CASE_TEMPLATE("Kn,b and Kr,b decrease with m on the grid", T, float, double) {
  for (T n : n_grid<T>()) {
    T kn_prev = std::numeric_limits<T>::infinity(), kr_prev = std::numeric_limits<T>::infinity();
    for (T m : m_grid<T>()) {
      const T kn = bondlaw::bond_normal_stiffness(T(1), T(1), m, n);
      const T kr = bondlaw::bond_rolling_stiffness(T(1), T(1), m, n);
      INFO("m = ", m, " n = ", n);
      CHECK(kn < kn_prev);
      CHECK(kr <= kr_prev);
      kn_prev = kn;
      kr_prev = kr;
    }
  }
}

TEST_CASE_TEMPLATE("stiffness is finite and positive over its whole domain", T, float, double) {
  const T tiny = std::numeric_limits<T>::denorm_min();
  const T big = T(1e15);
  for (T m : {tiny, std::numeric_limits<T>::min(), T(1e-30), T(1e-8), T(1), T(1e6), big})
    for (T n : {T(1), std::nextafter(T(1), T(2)), T(2), T(1e6), big}) {
      INFO("m = ", m, " n = ", n);
      const T kn = bondlaw::bond_normal_stiffness(T(1), T(1), m, n);
      const T kr = bondlaw::bond_rolling_stiffness(T(1), T(1), m, n);
      CHECK(std::isfinite(kn));
      CHECK(kn > T(0));
      CHECK(std::isfinite(kr));
      CHECK(kr > T(0));
    }
  for (T n : {T(1), T(1e6), big}) CHECK(std::isfinite(bondlaw::bond_rolling_stiffness(T(1), T(1), T(0), n)));
}

TEST_CASE_TEMPLATE("bond volume matches quadrature of 2 pi r h(r)", T, float, double) {
  for (T m : {T(0), T(0.01), T(0.1), T(1)})
    for (T n : {T(1), T(1.5), T(3.448), T(1e3), T(1e6)}) {
      INFO("m = ", m, " n = ", n);
      CHECK(test::relative_error(bondlaw::bond_volume(T(1), m, n), reference::bond_volume(m, n)) <=
            64 * test::eps<T>);
    }
  // n = 1, m = 0 by hand: cylinder pi/4 * 1 minus two hemispheres of radius 1/2: pi/4 - pi/6.
  CHECK(test::relative_error(bondlaw::bond_volume(T(1), T(0), T(1)), pi / 12) <= 8 * test::eps<T>);
}
