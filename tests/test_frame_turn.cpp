// Objectivity (frame_turn.hpp): the turn of a stored tangent-plane vector
// with the contact frame, alone and several at once.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <algorithm>
#include <random>

#include "contact_rig.hpp"
#include "test_support.hpp"

using bondlaw::BondKind;
using bondlaw::FailureMode;
using bondlaw::Features;
using bondlaw::Vec3;
using rig::R0;
using rig::Rig;
using rig::tol;


// The frame turn against Rodrigues' formula in long double: the Cayley
// rotation by theta is the rotation about theta by 2 atan(|theta|/2); then
// the increment is added and the sum projected onto the plane normal to n.
template <class T>
Vec3<long double> reference_advance(const Vec3<T>& theta, const Vec3<T>& normal, const Vec3<T>& v,
                                    const Vec3<T>& rate, T scale) {
  using L = long double;
  const Vec3<L> t{theta.x, theta.y, theta.z}, n{normal.x, normal.y, normal.z}, x{v.x, v.y, v.z};
  const L size = bondlaw::norm(t);
  const L angle = 2 * std::atan(size / 2);
  Vec3<L> turned = x;
  if (size > 0) {
    const Vec3<L> axis = t * (L(1) / size);
    turned = x * std::cos(angle) + bondlaw::cross(axis, x) * std::sin(angle) +
             axis * (bondlaw::dot(axis, x) * (1 - std::cos(angle)));
  }
  const Vec3<L> w = turned + Vec3<L>{rate.x, rate.y, rate.z} * L(scale);
  return w - n * bondlaw::dot(w, n);
}

TEST_CASE_TEMPLATE("frame turn: Rodrigues' rotation, increment, projection; the paired and four-wide advances "
                   "equal single ones",
                   T, float, double) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto random_vector = [&](double size) { return Vec3<T>{T(size * u(rng)), T(size * u(rng)), T(size * u(rng))}; };
  long double worst = 0, worst_pair = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double angle_scale = trial % 4 == 0 ? 1.0 : (trial % 4 == 1 ? 1e-3 : (trial % 4 == 2 ? 1e-7 : 0.0));
    const Vec3<T> theta = random_vector(angle_scale);
    Vec3<T> n = random_vector(1);
    n = n * (T(1) / bondlaw::norm(n));
    const Vec3<T> a = random_vector(3), b = random_vector(1e-3), rate_a = random_vector(1), rate_b = random_vector(2);
    const T scale_a = T(0.5), scale_b = T(1e-4);
    const auto turn = bondlaw::detail::frame_turn(theta, n);
    const Vec3<T> single_a = turn(a, rate_a, scale_a), single_b = turn(b, rate_b, scale_b);
    const auto pair = bondlaw::detail::advance_pair(turn, a, rate_a, scale_a, b, rate_b, scale_b);
    const auto error = [](const Vec3<T>& value, const Vec3<long double>& reference, long double size) {
      return bondlaw::norm(Vec3<long double>{value.x, value.y, value.z} - reference) / size;
    };
    const long double size_a = bondlaw::norm(a) + bondlaw::norm(rate_a) * scale_a;
    const long double size_b = bondlaw::norm(b) + bondlaw::norm(rate_b) * scale_b;
    worst = std::max({worst, error(single_a, reference_advance(theta, n, a, rate_a, scale_a), size_a),
                      error(single_b, reference_advance(theta, n, b, rate_b, scale_b), size_b)});
    worst_pair = std::max({worst_pair, error(pair.first, {single_a.x, single_a.y, single_a.z}, size_a),
                           error(pair.second, {single_b.x, single_b.y, single_b.z}, size_b)});
    // Four at once (the parallel bond's set): lanes 0 and 2 take the first
    // rate, 1 and 3 the second, each lane its own scale.
    const Vec3<T> c = random_vector(1e3), d = random_vector(1e-6);
    const T scale_c = T(3), scale_d = T(1e-9);
    const auto quad = bondlaw::detail::advance_quad(turn, a, b, c, d, rate_a, rate_b, scale_a, scale_b, scale_c, scale_d);
    const Vec3<T> singles[4] = {single_a, single_b, turn(c, rate_a, scale_c), turn(d, rate_b, scale_d)};
    const long double sizes[4] = {size_a, size_b, bondlaw::norm(c) + bondlaw::norm(rate_a) * scale_c,
                                  bondlaw::norm(d) + bondlaw::norm(rate_b) * scale_d};
    for (int lane = 0; lane < 4; ++lane)
      worst_pair = std::max(worst_pair, error(quad.v[lane], {singles[lane].x, singles[lane].y, singles[lane].z},
                                              sizes[lane]));
    // The result lies in the new tangent plane.
    CHECK(std::abs(bondlaw::dot(single_a, n)) <= T(8) * test::eps<T> * T(size_a));
  }
  CHECK(worst <= 4 * test::eps<T>);
  CHECK(worst_pair <= 2 * test::eps<T>);  // the same operations lane by lane; only FMA contraction may differ
}


