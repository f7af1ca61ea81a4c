// Scenes shared by the step benchmarks and the instruction counter: contacts
// of one case, their bond constants, and two in-cache pools of kinematics
// (forward and reversed motion, alternated so that loads stay bounded).
#pragma once

#include <bondlaw/bondlaw.hpp>
#include <random>
#include <vector>

namespace scenes {

using bondlaw::Features;

enum class Case { unbonded_sliding, parallel_intact, serial_intact };

constexpr Features no_rolling_twisting(Features f) {
  f.rolling = false;
  f.twisting = false;
  return f;
}
constexpr Features unbonded_minimal = no_rolling_twisting(bondlaw::unbonded_only);
constexpr Features parallel_minimal = [] {
  Features f = bondlaw::minimal_bonded;
  f.serial = false;
  return f;
}();

constexpr std::size_t pool_size = 1024;

template <class T>
std::vector<bondlaw::ContactKinematics<T>> kinematics_pool(Case c, double sign) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<bondlaw::ContactKinematics<T>> pool(pool_size);
  const double speed = c == Case::unbonded_sliding ? 1e-2 : 1e-5;  // the unbonded case slides
  for (auto& k : pool) {
    bondlaw::Vec3<T> n{T(0.05 * u(rng)), T(0.05 * u(rng)), T(1)};
    k.normal = n * (T(1) / bondlaw::norm(n));
    k.overlap = c == Case::serial_intact ? T(-2.9e-6 + 1e-10 * u(rng)) : T(1e-7 * (1.2 + u(rng)));
    k.contact_velocity = {T(sign * speed * u(rng)), T(sign * speed * u(rng)), T(sign * speed * 0.1 * u(rng))};
    k.relative_angular_velocity = {T(sign * 0.1 * u(rng)), T(sign * 0.1 * u(rng)), T(sign * 0.1 * u(rng))};
    k.frame_rotation = {T(sign * 1e-7 * u(rng)), T(sign * 1e-7 * u(rng)), T(sign * 1e-7 * u(rng))};
    k.radius1 = T(1e-4 * (1 + 0.2 * u(rng)));
    k.radius2 = T(1e-4 * (1 + 0.2 * u(rng)));
    k.dt = T(1e-7);
  }
  return pool;
}

template <class T, Features F>
struct Scene {
  using Law = bondlaw::ContactLaw<T, F>;
  Law law;
  std::vector<typename Law::State> states;
  std::vector<typename Law::Bond> bonds;
  std::vector<bondlaw::ContactKinematics<T>> forward, backward;

  Scene(Case c, std::size_t n) : states(n), forward(kinematics_pool<T>(c, 1)), backward(kinematics_pool<T>(c, -1)) {
    if constexpr (F.bonds) {
      if (c != Case::unbonded_sliding) {
        bonds.resize(n);
        const T Db = T(5.8e-5), Hb = c == Case::serial_intact ? T(2.9e-6) : T(0);
        for (std::size_t i = 0; i < n; ++i) {
          const auto& k = forward[i % pool_size];
          bonds[i] = law.make_bond(k.radius1, k.radius2, Db, Hb);
          states[i] = law.form_bond({}, bonds[i], k.overlap);
        }
      }
    }
  }
};


// Steps every contact of the scene once through the scalar path (BondOnly:
// the bond's share, step_bond_in_place); returns breakages.
template <class T, Features F, bool BondOnly = false>
std::size_t scalar_sweep(Scene<T, F>& scene, std::vector<bondlaw::ContactLoads<T>>& loads, bool reverse) {
  const auto& pool = reverse ? scene.backward : scene.forward;
  const std::size_t n = scene.states.size();
  std::size_t breaks = 0;
  if constexpr (F.bonds) {
    if (!scene.bonds.empty()) {
      for (std::size_t i = 0; i < n; ++i) {
        const auto& k = pool[i % pool_size];
        if constexpr (BondOnly)
          breaks += scene.law.step_bond_in_place(scene.states[i], scene.bonds[i], k, loads[i]).occurred();
        else
          breaks += scene.law.step_in_place(scene.states[i], scene.bonds[i], k, loads[i]).occurred();
      }
      return breaks;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    scene.law.step_in_place(scene.states[i], pool[i % pool_size], loads[i]);
  }
  return breaks;
}

}  // namespace scenes
