// The host's particle arrays, read and written in place by the batched path:
// the kinematics of every contact built from the spheres' positions,
// velocities, angular velocities and radii, and the contacts' loads added to
// the spheres' forces and torques, whatever the host's layout:
//   - array of structures (a record per sphere: record_vectors, record_scalars),
//   - interleaved triples (x[3 i + c], LAMMPS' x, v, omega, f, torque: interleaved),
//   - structure of arrays (one column per component: column_vectors, columns).
// Nothing is copied into an AoS scratch of ContactKinematics (the kinematics
// gather blocks of 128 contacts' sphere data into columns, so that their
// arithmetic vectorizes); both loops do what contact_kinematics and
// sphere_loads do for one contact, bit for bit.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "batch.hpp"
#include "kinematics.hpp"
#include "vec3.hpp"

namespace bondlaw {

// A 3-vector per sphere: component c of sphere i at component[c][i * stride].
// P is T (written: forces, torques) or const T (read).
template <class P>
struct StridedVectors {
  using T = std::remove_const_t<P>;
  P* component[3]{};
  std::ptrdiff_t stride = 1;  // in elements of T

  BONDLAW_INLINE Vec3<T> get(std::size_t i) const noexcept {
    const auto at = std::ptrdiff_t(i) * stride;
    return {component[0][at], component[1][at], component[2][at]};
  }
  BONDLAW_INLINE void add(std::size_t i, const Vec3<T>& v) const noexcept
    requires(!std::is_const_v<P>)
  {
    const auto at = std::ptrdiff_t(i) * stride;
    component[0][at] += v.x;
    component[1][at] += v.y;
    component[2][at] += v.z;
  }
};

// A scalar per sphere (a radius) or per contact (a sphere index): value[i * stride].
template <class P>
struct StridedScalars {
  P* value{};
  std::ptrdiff_t stride = 1;
  BONDLAW_INLINE std::remove_const_t<P> operator[](std::size_t i) const noexcept {
    return value[std::ptrdiff_t(i) * stride];
  }
};

// Interleaved triples: sphere i at xyz[3 i], xyz[3 i + 1], xyz[3 i + 2].
template <class P>
constexpr StridedVectors<P> interleaved(P* xyz) noexcept {
  return {{xyz, xyz + 1, xyz + 2}, 3};
}

// Three columns, one per component.
template <class P>
constexpr StridedVectors<P> column_vectors(P* x, P* y, P* z) noexcept {
  return {{x, y, z}, 1};
}

// One column.
template <class P>
constexpr StridedScalars<P> column(P* values) noexcept {
  return {values, 1};
}

namespace detail {
// The scalar of a 3-vector member type: T[3], std::array<T, 3>, Vec3<T>, Eigen::Matrix<T, 3, 1>.
template <class M>
struct VectorScalar;
template <class T>
struct VectorScalar<T[3]> {
  using type = T;
};
template <class M>
  requires requires { typename M::value_type; }
struct VectorScalar<M> {
  using type = typename M::value_type;
};
template <class T>
struct VectorScalar<Vec3<T>> {
  using type = T;
};

template <class T, class Record>
std::ptrdiff_t record_stride() {
  static_assert(sizeof(Record) % sizeof(T) == 0,
                "a record's size must be a whole number of its scalars for a strided view");
  return std::ptrdiff_t(sizeof(Record) / sizeof(T));
}
}  // namespace detail

// A member of each record that holds three contiguous scalars (T[3],
// std::array<T, 3>, Vec3<T>, Eigen::Vector3d, ...): `record_vectors(spheres, &Sphere::x)`.
template <class Record, class Member>
auto record_vectors(Record* records, Member std::remove_const_t<Record>::*member) noexcept {
  using Scalar = typename detail::VectorScalar<Member>::type;
  static_assert(sizeof(Member) == 3 * sizeof(Scalar), "the member must hold exactly three scalars");
  using P = std::conditional_t<std::is_const_v<Record>, const Scalar, Scalar>;
  if (!records) return StridedVectors<P>{{}, detail::record_stride<Scalar, Record>()};  // no records (an empty vector)
  P* x = reinterpret_cast<P*>(&(records->*member));
  return StridedVectors<P>{{x, x + 1, x + 2}, detail::record_stride<Scalar, Record>()};
}

// A scalar member of each record: `record_scalars(spheres, &Sphere::radius)`,
// or a sphere index of each pair record: `record_scalars(pairs, &Pair::i)`.
template <class Record, class Member>
auto record_scalars(Record* records, Member std::remove_const_t<Record>::*member) noexcept {
  using P = std::conditional_t<std::is_const_v<Record>, const Member, Member>;
  return StridedScalars<P>{records ? &(records->*member) : nullptr, detail::record_stride<Member, Record>()};
}

// What the kinematics read of each sphere.
template <class T>
struct SphereArrays {
  StridedVectors<const T> position, velocity, angular_velocity;
  StridedScalars<const T> radius;
};

// Where the loads go: each sphere's force and torque (added to).
template <class T>
struct SphereLoadArrays {
  StridedVectors<T> force, torque;
};

// No periodic boundary: sphere 2 is where it is.
struct NoWrap {
  template <class T>
  BONDLAW_INLINE Vec3<T> operator()(std::size_t, const Vec3<T>&, const Vec3<T>& x2) const noexcept {
    return x2;
  }
};

namespace detail {

// A block of contacts' sphere data gathered into columns, so that the
// arithmetic runs in a loop of its own over contiguous data: it vectorizes
// (one loop that gathers and computes does not: 19.5 against 9.2 ns per
// contact, 8000 contacts in cache, AVX-512, docs/performance.md).
template <class T>
struct KinematicsGather {
  static constexpr std::size_t size = 128;
  alignas(64) T x1[3][size], v1[3][size], w1[3][size], r1[size];
  alignas(64) T x2[3][size], v2[3][size], w2[3][size], r2[size];
};

// (Clang: where it cannot vectorize, at the x86-64 baseline, the loop stays
// scalar; -Wpass-failed silenced as for the batched pass.)
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
template <class T>
BONDLAW_NOINLINE void kinematics_of_gather(const KinematicsGather<T>& __restrict g, const KinematicsColumns<T> out,
                                           std::size_t first, std::size_t count, T dt) noexcept {
  BONDLAW_VECTORIZE
  for (std::size_t m = 0; m < count; ++m) {
    const Vec3<T> x1{g.x1[0][m], g.x1[1][m], g.x1[2][m]}, v1{g.v1[0][m], g.v1[1][m], g.v1[2][m]};
    const Vec3<T> w1{g.w1[0][m], g.w1[1][m], g.w1[2][m]};
    const Vec3<T> x2{g.x2[0][m], g.x2[1][m], g.x2[2][m]}, v2{g.v2[0][m], g.v2[1][m], g.v2[2][m]};
    const Vec3<T> w2{g.w2[0][m], g.w2[1][m], g.w2[2][m]};
    out.set(first + m, contact_kinematics(x1, v1, w1, g.r1[m], x2, v2, w2, g.r2[m], dt));
  }
}
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

template <class T>
BONDLAW_INLINE void put(T (&columns)[3][KinematicsGather<T>::size], std::size_t m, const Vec3<T>& v) noexcept {
  columns[0][m] = v.x;
  columns[1][m] = v.y;
  columns[2][m] = v.z;
}

}  // namespace detail

// The kinematics of contacts [first, last) only, into columns the caller
// sized (KinematicsArrays::columns(); dt is the caller's to set): for a host
// that splits its contacts among threads. What build_kinematics does for
// those contacts, bit for bit, unchecked (first_invalid_kinematics below is
// the host's check).
template <class T, class Index, class Wrap = NoWrap>
void build_kinematics_range(const KinematicsColumns<T>& out, const SphereArrays<T>& spheres,
                            StridedScalars<const Index> sphere1, StridedScalars<const Index> sphere2, std::size_t first,
                            std::size_t last, T dt, Wrap&& wrap = Wrap{}) {
  detail::KinematicsGather<T> g;
  constexpr std::size_t block = detail::KinematicsGather<T>::size;
  for (std::size_t start = first; start < last; start += block) {
    const std::size_t count = last - start < block ? last - start : block;
    for (std::size_t m = 0; m < count; ++m) {
      const std::size_t c = start + m;
      const auto i = std::size_t(sphere1[c]), j = std::size_t(sphere2[c]);
      const Vec3<T> x1 = spheres.position.get(i);
      detail::put(g.x1, m, x1);
      detail::put(g.v1, m, spheres.velocity.get(i));
      detail::put(g.w1, m, spheres.angular_velocity.get(i));
      g.r1[m] = spheres.radius[i];
      detail::put(g.x2, m, wrap(c, x1, spheres.position.get(j)));
      detail::put(g.v2, m, spheres.velocity.get(j));
      detail::put(g.w2, m, spheres.angular_velocity.get(j));
      g.r2[m] = spheres.radius[j];
    }
    detail::kinematics_of_gather(g, out, start, count, dt);
  }
}

// The first of contacts [first, last) whose kinematics are not finite (a
// non-finite position, velocity or radius, or coincident centres: no
// normal), or `last`: a host's check after build_kinematics_range.
template <class T>
std::size_t first_invalid_kinematics(const KinematicsView<T>& k, std::size_t first, std::size_t last) noexcept {
  const auto finite = [&](std::size_t c) {
    // v - v is 0 for a finite v, NaN for inf and NaN; their sum is 0 only when every one is (no overflow, no branch)
    const auto zero = [](T v) { return v - v; };
    return zero(k.normal[0][c]) + zero(k.normal[1][c]) + zero(k.normal[2][c]) + zero(k.overlap[c]) +
               zero(k.contact_velocity[0][c]) + zero(k.contact_velocity[1][c]) + zero(k.contact_velocity[2][c]) +
               zero(k.frame_rotation[0][c]) + zero(k.frame_rotation[1][c]) + zero(k.frame_rotation[2][c]) ==
           T(0);
  };
  constexpr std::size_t block = 256;
  for (std::size_t start = first; start < last; start += block) {  // a vectorized test per block, then the search
    const std::size_t end = last - start < block ? last : start + block;
    bool all = true;
    for (std::size_t c = start; c < end; ++c) all &= finite(c);
    if (all) continue;
    for (std::size_t c = start; c < end; ++c)
      if (!finite(c)) return c;
  }
  return last;
}

// The kinematics of contacts [0, count) between spheres sphere1[c] and
// sphere2[c], into `out` (resized to count; its dt set to this step's dt).
// `wrap(c, x1, x2)` returns where sphere 2's image in contact with sphere 1
// is (periodic boundaries: x2 plus the host's image shift; by default x2).
// Throws std::invalid_argument for a dt not in (0, inf) and for a contact
// whose kinematics are not finite (naming it and its spheres: a non-finite
// position, velocity or radius, or coincident centres), before any step
// reads them (a state stepped with NaN stays NaN).
template <class T, class Index, class Wrap = NoWrap>
void build_kinematics(KinematicsArrays<T>& out, const SphereArrays<T>& spheres, StridedScalars<const Index> sphere1,
                      StridedScalars<const Index> sphere2, std::size_t count, T dt, Wrap&& wrap = Wrap{}) {
  if (!(dt > T(0)) || !std::isfinite(dt))
    throw std::invalid_argument("build_kinematics: dt = " + detail::shortest_text(dt) + " s is out of range (0, inf)");
  if (out.size() != count) out.resize(count);
  out.dt = dt;
  build_kinematics_range(out.columns(), spheres, sphere1, sphere2, 0, count, dt, std::forward<Wrap>(wrap));
  const std::size_t bad = first_invalid_kinematics(out.view(), 0, count);
  if (bad < count)
    throw std::invalid_argument("build_kinematics: contact " + std::to_string(bad) + " (spheres " +
                                std::to_string(sphere1[bad]) + " and " + std::to_string(sphere2[bad]) +
                                ") has no finite kinematics: a position, velocity or radius is not finite, or the "
                                "centres coincide");
}

// The same with plain index arrays (int, std::uint32_t, std::size_t, ...).
template <class T, class Index, class Wrap = NoWrap>
void build_kinematics(KinematicsArrays<T>& out, const SphereArrays<T>& spheres, const Index* sphere1,
                      const Index* sphere2, std::size_t count, T dt, Wrap&& wrap = Wrap{}) {
  build_kinematics(out, spheres, column(sphere1), column(sphere2), count, dt, std::forward<Wrap>(wrap));
}

// Adds the loads of contacts [0, loads.size) to their spheres' forces and
// torques (sphere_loads of each contact), in contact order: the sums do not
// depend on how the host splits its work elsewhere.
template <class T, class Index>
void add_sphere_loads(const SphereLoadArrays<T>& out, StridedScalars<const Index> sphere1,
                      StridedScalars<const Index> sphere2, const LoadsView<T>& loads,
                      const KinematicsView<T>& kinematics) noexcept {
  for (std::size_t c = 0; c < loads.size; ++c) {
    const SphereLoads<T> s = sphere_loads(loads.get(c), kinematics.get(c));
    const auto i = std::size_t(sphere1[c]), j = std::size_t(sphere2[c]);
    out.force.add(i, s.force1);
    out.torque.add(i, s.torque1);
    out.force.add(j, s.force2);
    out.torque.add(j, s.torque2);
  }
}

template <class T, class Index>
void add_sphere_loads(const SphereLoadArrays<T>& out, const Index* sphere1, const Index* sphere2,
                      const LoadsView<T>& loads, const KinematicsView<T>& kinematics) noexcept {
  add_sphere_loads(out, column(sphere1), column(sphere2), loads, kinematics);
}

}  // namespace bondlaw
