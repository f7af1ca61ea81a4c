// The plain 3-vector (vec3.hpp): arithmetic, products, norms, and the
// by-value select of the branch-free step.
#include <doctest/doctest.h>

#include <bondlaw/vec3.hpp>
#include <cmath>
#include <type_traits>

#include "test_support.hpp"

using bondlaw::Vec3;

TEST_CASE_TEMPLATE("Vec3: arithmetic, dot, cross and norms by hand", T, float, double) {
  const Vec3<T> a{T(1), T(2), T(3)}, b{T(-4), T(5), T(0.5)};
  CHECK(a + b == Vec3<T>{T(-3), T(7), T(3.5)});
  CHECK(a - b == Vec3<T>{T(5), T(-3), T(2.5)});
  CHECK(-a == Vec3<T>{T(-1), T(-2), T(-3)});
  CHECK(a * T(2) == Vec3<T>{T(2), T(4), T(6)});
  CHECK(T(2) * a == a * T(2));
  CHECK(bondlaw::dot(a, b) == T(-4 + 10 + 1.5));
  CHECK(bondlaw::cross(a, b) == Vec3<T>{T(2 * 0.5 - 3 * 5), T(3 * -4 - 1 * 0.5), T(1 * 5 - 2 * -4)});
  CHECK(bondlaw::dot(bondlaw::cross(a, b), a) == T(0));  // orthogonal to both
  CHECK(bondlaw::squared_norm(a) == T(14));
  CHECK(bondlaw::norm(Vec3<T>{T(3), T(4), T(0)}) == T(5));
  Vec3<T> c = a;
  c += b;
  c -= b;
  c *= T(3);
  CHECK(c == a * T(3));
  static_assert(std::is_trivially_copyable_v<Vec3<T>> && std::is_standard_layout_v<Vec3<T>>);
  static_assert(sizeof(Vec3<T>) == 3 * sizeof(T));
}

TEST_CASE_TEMPLATE("pick: the branch-free select by value, component by component", T, float, double) {
  const Vec3<T> a{T(1), T(2), T(3)}, b{T(4), T(5), T(6)};
  CHECK(bondlaw::detail::pick(true, a, b) == a);
  CHECK(bondlaw::detail::pick(false, a, b) == b);
  CHECK(bondlaw::detail::pick(true, T(1), T(2)) == T(1));
  CHECK(bondlaw::detail::pick(false, T(1), T(2)) == T(2));
}
