// Helpers shared by the unit tests: tolerances derived from each scalar's
// epsilon, relative errors and ulp distances.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

namespace test {

template <class T>
constexpr T eps = std::numeric_limits<T>::epsilon();

template <class A, class B>
long double relative_error(A value, B reference) {
  const long double v = static_cast<long double>(value), r = static_cast<long double>(reference);
  return r == 0 ? std::fabs(v) : std::fabs((v - r) / r);
}

// Distance in units of the T spacing at the reference.
template <class T>
long double ulps(T value, long double reference) {
  const T r = static_cast<T>(reference);
  const T spacing = std::nextafter(std::fabs(r), std::numeric_limits<T>::infinity()) - std::fabs(r);
  return std::fabs(static_cast<long double>(value) - reference) / static_cast<long double>(spacing);
}

template <class T>
std::vector<T> log_grid(T lo, T hi, int points) {
  std::vector<T> g;
  for (int i = 0; i < points; ++i)
    g.push_back(static_cast<T>(std::exp(std::log(static_cast<long double>(lo)) +
                                        (std::log(static_cast<long double>(hi)) - std::log(static_cast<long double>(lo))) *
                                            i / (points - 1))));
  g.back() = hi;
  g.front() = lo;
  return g;
}

}  // namespace test
