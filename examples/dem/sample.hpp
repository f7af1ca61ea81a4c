// Sample preparation for the reference integrator: a loose random packing and
// strain-controlled compaction by the six walls. Used by the cemented
// triaxial example and by the LAMMPS sample generator.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem.hpp"

namespace dem {

inline constexpr double pi = 3.14159265358979323846;

// Random non-overlapping spheres (radii 0.08-0.12 mm) in a loose 1 x 1 x 2 box
// (solid fraction 0.22); `density` may be scaled up for quasi-static runs.
inline Simulation loose_packing(const Law& law, int spheres, double density, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> radius(0.8e-4, 1.2e-4), u(0, 1);
  std::vector<Sphere> s;
  double solid = 0;
  if (spheres < 2 || spheres > 1000000)
    throw std::invalid_argument("loose_packing: " + std::to_string(spheres) + " spheres; valid range: [2, 1000000]");
  std::vector<double> radii(static_cast<unsigned>(spheres));
  for (double& r : radii) r = radius(rng), solid += 4.0 / 3 * pi * r * r * r;
  const double width = std::cbrt(solid / 0.22 / 2);  // solid fraction 0.22 at the start
  const V low{0, 0, 0}, high{width, width, 2 * width};
  for (double r : radii) {
    for (int attempt = 0; attempt < 100000; ++attempt) {
      const V x{r + u(rng) * (width - 2 * r), r + u(rng) * (width - 2 * r), r + u(rng) * (2 * width - 2 * r)};
      bool free = true;
      for (const Sphere& t : s)
        if (bondlaw::squared_norm(t.x - x) < (t.radius + r) * (t.radius + r)) free = false;
      if (!free) continue;
      Sphere p;
      p.x = x;
      p.radius = r;
      p.mass = density * 4.0 / 3 * pi * r * r * r;
      p.inertia = 0.4 * p.mass * r * r;
      s.push_back(p);
      break;
    }
  }
  Simulation sim(law, std::move(s), low, high);
  sim.skin = 0.4 * sim.mean_radius();
  return sim;
}

// The volume of the spheres, Vs (in sphere order).
inline double solids_volume(const Simulation& s) {
  double v = 0;
  for (const Sphere& p : s.spheres) v += bondlaw::sphere_volume(p.radius);
  return v;
}

inline double solid_fraction(const Simulation& s) { return solids_volume(s) / s.volume(); }

// Section 3's candidate pairs: every pair of a fresh neighbour list (within
// R1 + R2 + skin), in (i, j) order, ids the sphere indices (what
// bondlaw::cement_pair and bond_size_for_content take).
inline std::vector<bondlaw::CandidatePair<double>> candidate_pairs(const Simulation& s) {
  Simulation trial = s;
  std::vector<bondlaw::CandidatePair<double>> pairs;
  trial.assign_bonds([&](const Pair& p, double gap) {
    pairs.push_back({p.i, p.j, trial.spheres[p.i].radius, trial.spheres[p.j].radius, gap});
    return 0.0;  // none bonded here: only the list
  });
  return pairs;
}

// Strain-controlled compaction: all walls move in at a fixed speed (a
// thousandth of a radius per step) until the solid fraction reaches `target`
// (wall stresses of a loose gas of spheres are too noisy to stop on).
// `before_step()` runs before each step (a program's interrupt check).
template <class BeforeStep = void (*)()>
void compact(Simulation& s, double target, long max_steps, BeforeStep&& before_step = [] {}) {
  const double speed = 1e-3 * s.mean_radius() / s.dt;
  for (long i = 0; i < max_steps && solid_fraction(s) < target; ++i) {
    before_step();
    s.wall_velocity_low = {speed, speed, 2 * speed};
    s.wall_velocity_high = {-speed, -speed, -2 * speed};
    s.step();
  }
  s.wall_velocity_low = s.wall_velocity_high = V{};
}

}  // namespace dem
