// The batched SoA path against the scalar step on a mixture of unbonded,
// parallel and serial contacts, some of them breaking (test_batch*.cpp):
// step_batch against step(), step_batch_bonds against step_bond(). Both run
// the one contact-step of step.hpp, so without FMA contraction every load,
// every field of every state (compared field by field from the state's
// table: a new field cannot be left out) and every breakage event is equal
// bit for bit. With contraction each path may fuse a * b + c differently:
// BONDLAW_TEST_BATCH_EPS sets the bound, in eps of each value's scale.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "test_support.hpp"

namespace batch_test {

#ifndef BONDLAW_TEST_BATCH_EPS
#define BONDLAW_TEST_BATCH_EPS 0  // bit for bit
#endif

template <class T>
bool same(T a, T b, T scale) {
  if constexpr (BONDLAW_TEST_BATCH_EPS == 0) return a == b || (std::isnan(a) && std::isnan(b));
  else return std::abs(a - b) <= T(BONDLAW_TEST_BATCH_EPS) * test::eps<T> * scale;
}
template <class T>
bool same(const bondlaw::Vec3<T>& a, const bondlaw::Vec3<T>& b, T scale) {
  return same(a.x, b.x, scale) && same(a.y, b.y, scale) && same(a.z, b.z, scale);
}
template <class T>
T scale_of(T v) { return std::abs(v) + T(1e-30); }
template <class T>
T scale_of(const bondlaw::Vec3<T>& v) { return bondlaw::norm(v) + T(1e-30); }

// Every field of two states, from the state's table. Returns the names that differ.
template <class State>
std::string differing_fields(const State& a, const State& b) {
  std::string out;
  bondlaw::for_each_state_field(
      [&](const char* name, const auto& x, const auto& y) {
        using V = std::remove_cvref_t<decltype(x)>;
        bool equal;
        if constexpr (std::is_enum_v<V>) equal = x == y;
        else equal = same(x, y, scale_of(y));
        if (!equal) out += std::string(out.empty() ? "" : ", ") + name;
      },
      a, b);
  return out;
}

template <class T, bondlaw::Features F>
bool same_event(const bondlaw::BreakageEvent<T, F>& a, const bondlaw::BreakageEvent<T, F>& b) {
  bool equal = a.mode == b.mode && a.kind == b.kind && same(a.fn, b.fn, scale_of(b.fn));
  if constexpr (F.energy) equal = equal && same(a.released_energy, b.released_energy, scale_of(b.released_energy));
  if constexpr (F.diagnostics) {
    const auto &x = a.diagnostics, &y = b.diagnostics;
    equal = equal && same(x.fs2, y.fs2, scale_of(y.fs2)) && same(x.fr2, y.fr2, scale_of(y.fr2)) &&
            same(x.ft2, y.ft2, scale_of(y.ft2)) && same(x.normal_force, y.normal_force, scale_of(y.normal_force)) &&
            same(x.shear_force, y.shear_force, scale_of(y.shear_force)) &&
            same(x.rolling_moment, y.rolling_moment, scale_of(y.rolling_moment)) &&
            same(x.twisting_moment, y.twisting_moment, scale_of(y.twisting_moment));
  }
  return equal;
}

// BondOnly: step_batch_bonds against step_bond, with an unbonded history
// that neither may touch.
template <class T, bondlaw::Features F, bool BondOnly = false>
void compare_paths(std::size_t n = 2000, int steps = 200) {
  using Law = bondlaw::ContactLaw<T, F>;
  const Law law;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  bondlaw::ContactArrays<T, F> arrays(n);
  std::vector<typename Law::State> states(n);
  std::vector<typename Law::Bond> bonds(n);
  std::vector<T> overlap(n), load_scale(n);
  const T R = T(1e-4);
  for (std::size_t i = 0; i < n; ++i) {
    const double kind = u(rng);
    overlap[i] = T(1e-7 * u(rng));
    load_scale[i] = T(std::pow(10.0, 3 * u(rng) - 1));  // some bonds break within the run, most do not
    if constexpr (F.bonds) {
      if (kind >= 0.3) {
        const T Db = T((0.15 + 0.3 * u(rng)) * 2e-4);
        const bool serial = F.serial && kind > 0.65;
        const T Hb = serial ? T(0.05 * u(rng)) * Db : T(0);
        bonds[i] = law.make_bond(R, R, Db, Hb, u(rng) > 0.05);
        if (serial) overlap[i] = -Hb;
        states[i] = law.form_bond({}, bonds[i], overlap[i]);
        arrays.set_bond(i, bonds[i]);
      }
    }
    (void)kind;
    if (BondOnly) states[i].shear_force = {T(1e-3 * u(rng)), T(-2e-3), T(0)};
    arrays.set_state(i, states[i]);
  }
  bondlaw::KinematicsArrays<T> kin(n);
  std::vector<std::uint8_t> flags(n);
  kin.dt = T(2e-8);
  std::size_t scalar_breaks = 0, batch_breaks = 0, flagged = 0, mismatched_events = 0;
  std::vector<std::pair<std::size_t, typename Law::Event>> scalar_events, batch_events;
  std::vector<bondlaw::ContactLoads<T>> scalar_loads(n);
  for (int step = 0; step < steps; ++step) {
    scalar_events.clear();
    batch_events.clear();
    for (std::size_t i = 0; i < n; ++i) {
      bondlaw::ContactKinematics<T> k;
      const double a = u(rng) * 6.283185, b = std::acos(2 * u(rng) - 1);
      k.normal = {T(std::sin(b) * std::cos(a) * 0.01), T(std::sin(b) * std::sin(a) * 0.01), T(1)};
      k.normal = k.normal * (T(1) / bondlaw::norm(k.normal));
      overlap[i] += T(2e-10 * (u(rng) - 0.5));
      k.overlap = overlap[i];
      const T g = load_scale[i];
      k.contact_velocity = {T(0.05 * (u(rng) - 0.3)) * g, T(0.05 * (u(rng) - 0.5)) * g, T(0.01 * (u(rng) - 0.5))};
      k.relative_angular_velocity = {T(300 * (u(rng) - 0.3)) * g, T(300 * (u(rng) - 0.5)) * g,
                                     T(300 * (u(rng) - 0.4)) * g};
      k.frame_rotation = {T(1e-4 * (u(rng) - 0.5)), T(1e-4 * (u(rng) - 0.5)), T(1e-4 * (u(rng) - 0.5))};
      k.radius1 = k.radius2 = R;
      k.dt = kin.dt;
      kin.set(i, k);
      typename Law::Result r;
      if constexpr (BondOnly) r = law.step_bond(states[i], bonds[i], k);
      else if constexpr (F.bonds) r = law.step(states[i], bonds[i], k);
      else r = law.step(states[i], k);
      states[i] = r.state;
      scalar_loads[i] = r.loads;
      if (r.event.occurred()) scalar_events.emplace_back(i, r.event);
    }
    scalar_breaks += scalar_events.size();
    bondlaw::LoadArrays<T> batch_loads(n);
    const auto record = [&](std::size_t i, const auto& e) { batch_events.emplace_back(i, e); };
    if constexpr (BondOnly)
      flagged += bondlaw::step_batch_bonds(law, arrays.view(), kin.view(), batch_loads.view(), flags.data(), record);
    else
      flagged += bondlaw::step_batch(law, arrays.view(), kin.view(), batch_loads.view(), flags.data(), record);
    batch_breaks += batch_events.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto a = batch_loads.get(i), &b = scalar_loads[i];
      INFO("contact ", i, " step ", step);
      REQUIRE(same(a.force, b.force, scale_of(b.force)));
      REQUIRE(same(a.moment, b.moment, scale_of(b.moment)));
      REQUIRE(same(a.normal_force, b.normal_force, scale_of(b.normal_force)));
      const std::string fields = differing_fields(arrays.state(i), states[i]);
      INFO("state fields that differ: ", fields);
      REQUIRE(fields.empty());
    }
    REQUIRE(scalar_events.size() == batch_events.size());
    for (std::size_t e = 0; e < scalar_events.size(); ++e)
      mismatched_events += scalar_events[e].first != batch_events[e].first ||
                           !same_event(scalar_events[e].second, batch_events[e].second);
  }
  INFO("breakages scalar ", scalar_breaks, " batched ", batch_breaks, "; contact-steps sent to pass 2: ", flagged);
  CHECK(scalar_breaks == batch_breaks);
  CHECK(mismatched_events == 0);
  if constexpr (F.bonds) CHECK(scalar_breaks > 10);
}

// Every feature set the library admits (Features::consistent), as a list of values.
constexpr auto all_feature_sets() {
  std::array<bondlaw::Features, 256> all{};
  std::size_t count = 0;
  for (int bits = 0; bits < 256; ++bits) {
    const bondlaw::Features f{.rolling = (bits & 1) != 0,
                              .twisting = (bits & 2) != 0,
                              .bonds = (bits & 4) != 0,
                              .serial = (bits & 8) != 0,
                              .modification1 = (bits & 16) != 0,
                              .modification2 = (bits & 32) != 0,
                              .diagnostics = (bits & 64) != 0,
                              .energy = (bits & 128) != 0};
    if (f.consistent()) all[count++] = f;
  }
  return std::pair{all, count};
}
inline constexpr auto feature_sets = all_feature_sets();

// Feature sets [First, Last) of the list, float and double, both batched entry points.
template <std::size_t First, std::size_t Last>
void compare_feature_sets() {
  if constexpr (First < Last && First < feature_sets.second) {
    constexpr bondlaw::Features F = feature_sets.first[First];
    INFO("feature set ", First, ": rolling ", F.rolling, " twisting ", F.twisting, " bonds ", F.bonds, " serial ",
         F.serial, " modification1 ", F.modification1, " modification2 ", F.modification2, " diagnostics ",
         F.diagnostics, " energy ", F.energy);
    compare_paths<double, F>(600, 120);
    compare_paths<float, F>(600, 120);
    if constexpr (F.bonds) {
      compare_paths<double, F, true>(600, 120);
      compare_paths<float, F, true>(600, 120);
    }
    compare_feature_sets<First + 1, Last>();
  }
}

}  // namespace batch_test
