// A plain 3-vector: trivially copyable and standard layout, so contact state
// built from it can live in a host code's own arrays (and in device memory).
// Eigen interop is in <bondlaw/eigen.hpp>.
#pragma once

#include <cmath>

#include "config.hpp"

namespace bondlaw {

template <class T>
struct Vec3 {
  T x{}, y{}, z{};

  BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3& operator+=(const Vec3& o) noexcept {
    x += o.x; y += o.y; z += o.z;
    return *this;
  }
  BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3& operator-=(const Vec3& o) noexcept {
    x -= o.x; y -= o.y; z -= o.z;
    return *this;
  }
  BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3& operator*=(T s) noexcept {
    x *= s; y *= s; z *= s;
    return *this;
  }
  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3<T> operator+(Vec3<T> a, const Vec3<T>& b) noexcept { return a += b; }
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3<T> operator-(Vec3<T> a, const Vec3<T>& b) noexcept { return a -= b; }
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3<T> operator-(const Vec3<T>& a) noexcept { return {-a.x, -a.y, -a.z}; }
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3<T> operator*(T s, Vec3<T> a) noexcept { return a *= s; }
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3<T> operator*(Vec3<T> a, T s) noexcept { return a *= s; }

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) noexcept {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) noexcept {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr T squared_norm(const Vec3<T>& a) noexcept { return dot(a, a); }
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE T norm(const Vec3<T>& a) noexcept { return std::sqrt(dot(a, a)); }

namespace detail {

// How one step of a contact is evaluated: with branches and early exits (the
// scalar step), or branch-free (the batched pass: every path computed, the
// lane's own picked by selects, so that a loop over contacts vectorizes).
// Both do the same arithmetic: their results are equal bit for bit.
enum class Evaluation { branching, branch_free };

// c ? a : b by value (a conditional over references selects an address,
// which Clang will not vectorize a loop through).
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr T pick(bool c, T a, T b) noexcept {
  return c ? a : b;
}
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr Vec3<T> pick(bool c, const Vec3<T>& a, const Vec3<T>& b) noexcept {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

}  // namespace detail

}  // namespace bondlaw
