// Objectivity (Section 2.3 and the 2015 unbonded model): every stored
// tangent-plane vector of a contact (shear forces, rolling moments) turns
// with the contact frame before this step's increment is added, and the sum
// is projected onto the new tangent plane. Shared by every path of the step
// (contact.hpp, batch.hpp); the several-vectors-at-once forms are the scalar
// step's, the same operations lane by lane (docs/performance.md).
#pragma once

#include "config.hpp"
#include "vec3.hpp"

namespace bondlaw::detail {

// dst = v, component by component: GCC copies a whole [[no_unique_address]]
// member through the stack instead.
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE void store(Vec3<T>& dst, const Vec3<T>& v) noexcept {
  dst.x = v.x;
  dst.y = v.y;
  dst.z = v.z;
}

// Advances a stored tangent-plane vector by one step: turns it with the
// contact frame (the Cayley rotation by the frame's rotation vector theta:
// exactly orthogonal, angle within |theta|^3/12 of |theta|), adds this step's
// increment `rate * scale` (a relative velocity times K dt) and projects the
// sum onto the new tangent plane, once: P (R v + rate scale) is the turned
// vector plus K times the tangential increment, with the increment's own
// projection saved. R = I + g M, M = H + H^2, H = [h]x, h = theta/2,
// g = 2 / (1 + |h|^2); M and g are built once per step and shared by all
// stored vectors, g applied last so that its division is off the path to
// M v. A vector along the new normal is projected to ~0: no NaN.
template <class T>
struct FrameTurn {
  Vec3<T> row_x, row_y, row_z;  // M by rows
  Vec3<T> normal;               // the new normal
  T gain;                       // g

  BONDLAW_HOST_DEVICE BONDLAW_INLINE Vec3<T> operator()(const Vec3<T>& v, const Vec3<T>& rate,
                                                        T scale) const noexcept {
    const Vec3<T> w = v + Vec3<T>{dot(row_x, v), dot(row_y, v), dot(row_z, v)} * gain + rate * scale;
    return w - normal * dot(w, normal);
  }
};

#if (defined(__GNUC__) || defined(__clang__)) && !defined(__CUDACC__) && !defined(BONDLAW_NO_PAIRED_TURN)
#define BONDLAW_PAIRED_TURN 1
// The widest vector register the build targets: four lanes of a type wider
// than it would go through memory (double without AVX: 2.6x slower).
#if defined(__AVX__)
#define BONDLAW_VECTOR_BYTES 32
#else
#define BONDLAW_VECTOR_BYTES 16
#endif
// A vector of `Lanes` values of T (GCC/Clang vector extension).
template <class T, int Lanes>
struct LanesOf {
  typedef T type __attribute__((vector_size(Lanes * sizeof(T))));
};

// FrameTurn's operations on the lanes of vectors (x, y, z: the components
// of several stored vectors; rate and scale: each lane's increment), in place.
template <class P, class T>
BONDLAW_INLINE void turn_lanes(const FrameTurn<T>& t, P& x, P& y, P& z, const P& rate_x, const P& rate_y,
                               const P& rate_z, const P& scale) noexcept {
  const P mx = t.row_x.x * x + t.row_x.y * y + t.row_x.z * z;
  const P my = t.row_y.x * x + t.row_y.y * y + t.row_y.z * z;
  const P mz = t.row_z.x * x + t.row_z.y * y + t.row_z.z * z;
  const P wx = x + mx * t.gain + rate_x * scale;
  const P wy = y + my * t.gain + rate_y * scale;
  const P wz = z + mz * t.gain + rate_z * scale;
  const P along = wx * t.normal.x + wy * t.normal.y + wz * t.normal.z;
  x = wx - t.normal.x * along;
  y = wy - t.normal.y * along;
  z = wz - t.normal.z * along;
}
#endif

// Two vectors advanced at once, lane by lane the same operations as
// FrameTurn's: on a CPU one 2-wide operation does the work of two scalar ones.
template <class T>
struct VectorPair {
  Vec3<T> first, second;
};

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE VectorPair<T> advance_pair(const FrameTurn<T>& t, const Vec3<T>& a,
                                                              const Vec3<T>& rate_a, T scale_a, const Vec3<T>& b,
                                                              const Vec3<T>& rate_b, T scale_b) noexcept {
#ifdef BONDLAW_PAIRED_TURN
  using P = typename LanesOf<T, 2>::type;
  P x{a.x, b.x}, y{a.y, b.y}, z{a.z, b.z};
  turn_lanes(t, x, y, z, P{rate_a.x, rate_b.x}, P{rate_a.y, rate_b.y}, P{rate_a.z, rate_b.z}, P{scale_a, scale_b});
  return {{x[0], y[0], z[0]}, {x[1], y[1], z[1]}};
#else
  return {t(a, rate_a, scale_a), t(b, rate_b, scale_b)};
#endif
}

// Four vectors at once (an intact parallel bond: the unbonded shear force
// and rolling moment, the bond's two), lane by lane FrameTurn's operations.
template <class T>
struct VectorQuad {
  Vec3<T> v[4];
};

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE VectorQuad<T> advance_quad(const FrameTurn<T>& t, const Vec3<T>& v0, const Vec3<T>& v1,
                                                              const Vec3<T>& v2, const Vec3<T>& v3,
                                                              const Vec3<T>& rate_even, const Vec3<T>& rate_odd, T scale0,
                                                              T scale1, T scale2, T scale3) noexcept {
#ifdef BONDLAW_PAIRED_TURN
  if constexpr (sizeof(T) * 4 > BONDLAW_VECTOR_BYTES) {  // the bond's two as a pair, as advance_bond_springs does
    const VectorPair<T> bond = advance_pair(t, v2, rate_even, scale2, v3, rate_odd, scale3);
    return {{t(v0, rate_even, scale0), t(v1, rate_odd, scale1), bond.first, bond.second}};
  } else {
    using Q = typename LanesOf<T, 4>::type;
    Q x{v0.x, v1.x, v2.x, v3.x}, y{v0.y, v1.y, v2.y, v3.y}, z{v0.z, v1.z, v2.z, v3.z};
    turn_lanes(t, x, y, z, Q{rate_even.x, rate_odd.x, rate_even.x, rate_odd.x},
               Q{rate_even.y, rate_odd.y, rate_even.y, rate_odd.y}, Q{rate_even.z, rate_odd.z, rate_even.z, rate_odd.z},
               Q{scale0, scale1, scale2, scale3});
    return {{{x[0], y[0], z[0]}, {x[1], y[1], z[1]}, {x[2], y[2], z[2]}, {x[3], y[3], z[3]}}};
  }
#else
  return {{t(v0, rate_even, scale0), t(v1, rate_odd, scale1), t(v2, rate_even, scale2), t(v3, rate_odd, scale3)}};
#endif
}

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE FrameTurn<T> frame_turn(const Vec3<T>& frame_rotation, const Vec3<T>& normal) noexcept {
  const Vec3<T> h = frame_rotation * T(0.5);
  const T hxy = h.x * h.y, hxz = h.x * h.z, hyz = h.y * h.z;
  const T hxx = h.x * h.x, hyy = h.y * h.y, hzz = h.z * h.z;
  const T g = T(2) / (T(1) + (hxx + hyy + hzz));  // |h|^2 from the squares M needs anyway
  return {{-(hyy + hzz), hxy - h.z, hxz + h.y},
          {hxy + h.z, -(hxx + hzz), hyz - h.x},
          {hxz - h.y, hyz + h.x, -(hxx + hyy)},
          normal,
          g};
}

// The same step vector by vector, without the matrix: cheaper where only
// the two unbonded vectors turn (no bonds in the feature set).
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE T frame_gain(const Vec3<T>& half_rotation) noexcept {
  return T(2) / (T(1) + squared_norm(half_rotation));
}

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE Vec3<T> turn_with_frame(Vec3<T> v, const Vec3<T>& half_rotation, T gain,
                                                           const Vec3<T>& normal, const Vec3<T>& rate,
                                                           T scale) noexcept {
  const Vec3<T> hv = cross(half_rotation, v);
  v += (hv + cross(half_rotation, hv)) * gain + rate * scale;
  return v - normal * dot(v, normal);
}

// The tangential part of a rate times dt: what Modification 2's slip adds.
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE Vec3<T> tangential_increment(const Vec3<T>& rate, const Vec3<T>& normal,
                                                                T dt) noexcept {
  return (rate - normal * dot(rate, normal)) * dt;
}

}  // namespace bondlaw::detail
