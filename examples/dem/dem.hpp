// A minimal reference DEM integrator around bondlaw, for examples and tests:
// spheres with translation and rotation, leapfrog integration with Cundall's
// local non-viscous damping, a Verlet neighbour list built from a cell grid
// (cost linear in the sphere count), six frictionless planar walls with servo
// control, and per-step calls of the contact law exactly as docs/contact-law.md
// describes. Optional OpenMP over contacts: loads are computed in parallel into
// per-contact slots and summed in contact order, so results do not depend on
// the number of threads. The law keeps its energy budget (the energy
// feature): Simulation::energy() balances the walls' work against the
// elastic, kinetic and dissipated energies (docs/validation.md).
#pragma once

#include <bondlaw/bondlaw.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace dem {

using V = bondlaw::Vec3<double>;
using Law = bondlaw::ContactLaw<double, bondlaw::full_model_with_energy>;

struct Sphere {
  V x{}, v{}, w{};     // position, velocity, angular velocity
  V force{}, torque{};
  double radius = 0, mass = 0, inertia = 0;
};

// A candidate pair of the neighbour list, with its contact history and bond.
struct Pair {
  std::uint32_t i = 0, j = 0;
  Law::State state{};
  int bond = -1;  // index into Simulation::bonds, -1: none
};

struct BreakageRecord {
  double time = 0, axial_strain = 0;
  bondlaw::FailureMode mode{};
  bondlaw::BondKind kind{};
  double fn = 0, fs2 = 0, fr2 = 0, ft2 = 0;
  double released_energy = 0;  // [J]
};

// The energy budget of a run [J], cumulative since the run began (or since
// Simulation::start_energy_budget): the work the walls did on the spheres
// against where it went. Energies held (elastic, kinetic) are the change
// since the start.
struct EnergyBudget {
  double boundary_work = 0;  // work of the walls on the spheres (trapezoid on each step's wall displacement)
  double elastic = 0;        // contact springs (particle and bond) and sphere-wall springs
  double kinetic = 0;        // translational and rotational, at the half step (leapfrog)
  double damping = 0;        // work of Cundall's local damping
  double sliding = 0, rolling = 0, twisting = 0;  // the contacts' sliders, rollers (with Mod. 2's wear), twisters
  double released = 0;       // elastic energy let go at bond breakage
  double accounted() const { return elastic + kinetic + damping + sliding + rolling + twisting + released; }
  // The imbalance relative to the boundary work (0 where no work was done).
  double residual() const { return boundary_work != 0 ? (boundary_work - accounted()) / boundary_work : 0; }
};

class Simulation {
 public:
  Simulation(const Law& law, std::vector<Sphere> initial_spheres, const V& box_low, const V& box_high)
      : law_(law), spheres(std::move(initial_spheres)), low(box_low), high(box_high) {}

  // Physics.
  Law law_;
  std::vector<Sphere> spheres;
  std::vector<Law::Bond> bonds;
  std::vector<Pair> pairs;
  std::vector<BreakageRecord> breakages;
  V low{}, high{};               // wall positions (the box)
  V wall_velocity_low{}, wall_velocity_high{};
  V wall_force_low{}, wall_force_high{};  // compressive force the spheres put on each wall [N]
  V wall_contacts_low{}, wall_contacts_high{};  // spheres touching each wall
  double dt = 0, damping = 0.7, time = 0, axial_strain_now = 0;
  double skin = 0;
  std::size_t rebuilds = 0;
  // Wall-clock seconds spent in each part of step(), for the profile line.
  double seconds_neighbours = 0, seconds_law = 0, seconds_walls_integration = 0;
  std::size_t contact_steps = 0;
  // Energy: the walls' work and the damping's, accumulated each step; the
  // contacts' dissipation lives in their states (pairs dropped from the list
  // leave theirs in `retired_`).
  double boundary_work = 0, damping_work = 0;

  double volume() const { return (high.x - low.x) * (high.y - low.y) * (high.z - low.z); }
  // Mean stress on the two walls normal to `axis`, compression positive [Pa].
  double wall_stress(int axis) const {
    const double area = axis == 0 ? (high.y - low.y) * (high.z - low.z)
                        : axis == 1 ? (high.x - low.x) * (high.z - low.z)
                                    : (high.x - low.x) * (high.y - low.y);
    return 0.5 * (component(wall_force_low, axis) + component(wall_force_high, axis)) / area;
  }
  double mean_contact_stiffness() const { return bondlaw::particle_normal_stiffness(law_.particle()->youngs_modulus, mean_radius()); }
  double mean_radius() const {
    double s = 0;
    for (const auto& p : spheres) s += p.radius;
    return s / double(spheres.size());
  }

  // Critical step of the stiffest bonded pair (from the law's helper), for choosing dt.
  double critical_time_step() const {
    double dt_min = 1e300;
    for (const Pair& p : pairs) {
      const Sphere &a = spheres[p.i], &b = spheres[p.j];
      const double overlap = a.radius + b.radius - bondlaw::norm(b.x - a.x);
      const auto c = law_.critical_time_step(p.state, p.bond >= 0 ? &bonds[std::size_t(p.bond)] : nullptr, overlap,
                                             {a.radius, a.mass, a.inertia}, {b.radius, b.mass, b.inertia});
      dt_min = std::min(dt_min, c.min());
    }
    for (const Sphere& s : spheres)  // a wall contact: one spring on one sphere
      dt_min = std::min(dt_min, 2 / std::sqrt(bondlaw::particle_normal_stiffness(law_.particle()->youngs_modulus, s.radius) / s.mass));
    return dt_min;
  }

  // One time step: neighbour list if needed, contact and wall loads, integration, walls.
  // `measure_energy`: also take the elastic energies held at this step (energy()).
  void step(bool measure_energy = false) {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    if (needs_rebuild()) rebuild();
    const auto t1 = clock::now();
    for (Sphere& s : spheres) s.force = s.torque = V{};
    contact_loads(measure_energy);
    const auto t2 = clock::now();
    wall_loads(measure_energy);
    integrate();
    if (measure_energy) measured_.kinetic = kinetic_energy();
    move_walls();
    const auto t3 = clock::now();
    seconds_neighbours += std::chrono::duration<double>(t1 - t0).count();
    seconds_law += std::chrono::duration<double>(t2 - t1).count();
    seconds_walls_integration += std::chrono::duration<double>(t3 - t2).count();
    contact_steps += pairs.size();
    ++steps_;
    time += dt;
  }
  std::size_t steps_taken() const { return steps_; }

  // The budget at the last step(true), less what it was when
  // start_energy_budget() was called (just after a step(true)).
  EnergyBudget energy() const {
    EnergyBudget b;
    b.boundary_work = measured_.boundary_work - start_.boundary_work;
    b.elastic = measured_.elastic - start_.elastic;
    b.kinetic = measured_.kinetic - start_.kinetic;
    b.damping = measured_.damping - start_.damping;
    b.sliding = measured_.sliding - start_.sliding;
    b.rolling = measured_.rolling - start_.rolling;
    b.twisting = measured_.twisting - start_.twisting;
    b.released = measured_.released - start_.released;
    return b;
  }
  void start_energy_budget() { start_ = measured_; }
  void reset_profile() {
    seconds_neighbours = seconds_law = seconds_walls_integration = 0;
    contact_steps = steps_ = 0;
  }

  // Bond the pairs selected by `choose(pair, gap) -> Db or 0`. Returns bond volume.
  template <class Choose>
  double assign_bonds(Choose&& choose) {
    rebuild();
    double volume_of_bonds = 0;
    for (Pair& p : pairs) {
      const Sphere &a = spheres[p.i], &b = spheres[p.j];
      const double gap = bondlaw::norm(b.x - a.x) - a.radius - b.radius;
      const double Db = choose(p, gap);
      if (Db <= 0) continue;
      const double Hb = std::max(gap, 0.0);
      bonds.push_back(law_.make_bond(a.radius, b.radius, Db, Hb));
      p.bond = int(bonds.size() - 1);
      p.state = law_.form_bond(p.state, bonds.back(), -gap);
      volume_of_bonds += bondlaw::bond_volume(Db, Hb, 2 * bondlaw::harmonic_mean_radius(a.radius, b.radius));
    }
    return volume_of_bonds;
  }

  std::size_t intact_bonds() const {
    std::size_t n = 0;
    for (const Pair& p : pairs) n += p.bond >= 0 && p.state.bond != bondlaw::BondKind::none;
    return n;
  }

 private:
  static double component(const V& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

  bool needs_rebuild() const {
    if (reference_.size() != spheres.size()) return true;
    double worst = 0;
    for (std::size_t i = 0; i < spheres.size(); ++i)
      worst = std::max(worst, bondlaw::squared_norm(spheres[i].x - reference_[i]));
    return 4 * worst > skin * skin;
  }

  // Verlet list from a cell grid; histories of surviving pairs carried over;
  // bonded pairs always kept.
  void rebuild() {
    ++rebuilds;
    double rmax = 0;
    for (const Sphere& s : spheres) rmax = std::max(rmax, s.radius);
    const double cell = 2 * rmax + skin;
    const V size = high - low;
    const int nx = std::max(1, int(size.x / cell)), ny = std::max(1, int(size.y / cell)), nz = std::max(1, int(size.z / cell));
    std::vector<std::vector<std::uint32_t>> cells(std::size_t(nx) * ny * nz);
    const auto index = [&](const V& x, int& cx, int& cy, int& cz) {
      cx = std::clamp(int((x.x - low.x) / size.x * nx), 0, nx - 1);
      cy = std::clamp(int((x.y - low.y) / size.y * ny), 0, ny - 1);
      cz = std::clamp(int((x.z - low.z) / size.z * nz), 0, nz - 1);
    };
    for (std::uint32_t i = 0; i < spheres.size(); ++i) {
      int cx, cy, cz;
      index(spheres[i].x, cx, cy, cz);
      cells[(std::size_t(cz) * ny + cy) * nx + cx].push_back(i);
    }
    std::unordered_map<std::uint64_t, std::size_t> old;
    old.reserve(pairs.size() * 2);
    for (std::size_t k = 0; k < pairs.size(); ++k) old[key(pairs[k].i, pairs[k].j)] = k;
    std::vector<Pair> next;
    next.reserve(pairs.size() + 16);
    for (std::uint32_t i = 0; i < spheres.size(); ++i) {
      int cx, cy, cz;
      index(spheres[i].x, cx, cy, cz);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = cx + dx, y = cy + dy, z = cz + dz;
            if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) continue;
            for (std::uint32_t j : cells[(std::size_t(z) * ny + y) * nx + x]) {
              if (j <= i) continue;
              const double reach = spheres[i].radius + spheres[j].radius + skin;
              if (bondlaw::squared_norm(spheres[j].x - spheres[i].x) > reach * reach) continue;
              Pair p{i, j, {}, -1};
              if (auto it = old.find(key(i, j)); it != old.end()) {
                p = pairs[it->second];
                old.erase(it);  // what stays in `old` was not found again
              }
              next.push_back(p);
            }
          }
    }
    for (const auto& [pair_key, k] : old) {  // an intact bond holds its pair in the list
      if (pairs[k].bond >= 0 && pairs[k].state.bond != bondlaw::BondKind::none) {
        next.push_back(pairs[k]);
      } else {  // the pair leaves the list: its dissipation stays in the budget (its springs are unloaded)
        add_dissipation(retired_, pairs[k].state);
      }
    }
    std::sort(next.begin(), next.end(), [](const Pair& a, const Pair& b) { return key(a.i, a.j) < key(b.i, b.j); });
    pairs = std::move(next);
    reference_.resize(spheres.size());
    for (std::size_t i = 0; i < spheres.size(); ++i) reference_[i] = spheres[i].x;
  }

  static std::uint64_t key(std::uint32_t i, std::uint32_t j) { return (std::uint64_t(i) << 32) | j; }

  // A contact's cumulative dissipated and released energy, into a budget.
  static void add_dissipation(EnergyBudget& b, const Law::State& s) {
    b.sliding += s.sliding_dissipation;
    b.rolling += s.rolling_dissipation;
    b.twisting += s.twisting_dissipation;
    b.released += s.released_energy;
  }

  void contact_loads(bool measure_energy) {
    loads_.resize(pairs.size());
    events_.assign(pairs.size(), 0);
    event_data_.resize(pairs.size());
    if (measure_energy) elastic_.assign(pairs.size(), 0);
    const long n = long(pairs.size());
#pragma omp parallel for schedule(static)
    for (long c = 0; c < n; ++c) {
      Pair& p = pairs[std::size_t(c)];
      const Sphere &a = spheres[p.i], &b = spheres[p.j];
      const auto k = bondlaw::contact_kinematics(a.x, a.v, a.w, a.radius, b.x, b.v, b.w, b.radius, dt);
      const bool bonded = p.bond >= 0;
      const auto r = bonded ? law_.step(p.state, bonds[std::size_t(p.bond)], k) : law_.step(p.state, k);
      p.state = r.state;
      loads_[std::size_t(c)] = bondlaw::sphere_loads(r.loads, k);
      if (measure_energy)
        elastic_[std::size_t(c)] =
            law_.elastic_energy(p.state, bonded ? &bonds[std::size_t(p.bond)] : nullptr, k.overlap, a.radius, b.radius)
                .total();
      if (r.event.occurred()) {
        events_[std::size_t(c)] = 1;
        const auto& d = r.event.diagnostics;
        event_data_[std::size_t(c)] = {time, 0, r.event.mode, r.event.kind, r.event.fn, d.fs2, d.fr2, d.ft2,
                                       r.event.released_energy};
      }
    }
    for (std::size_t c = 0; c < pairs.size(); ++c) {  // in contact order: independent of threads
      const auto& l = loads_[c];
      Sphere &a = spheres[pairs[c].i], &b = spheres[pairs[c].j];
      a.force += l.force1;
      a.torque += l.torque1;
      b.force += l.force2;
      b.torque += l.torque2;
      if (events_[c]) {
        BreakageRecord e = event_data_[c];
        e.axial_strain = axial_strain_now;
        breakages.push_back(e);
      }
    }
    if (measure_energy) {  // in contact order, as the loads
      EnergyBudget& m = measured_;
      m.elastic = 0;
      m.sliding = retired_.sliding;
      m.rolling = retired_.rolling;
      m.twisting = retired_.twisting;
      m.released = retired_.released;
      for (std::size_t c = 0; c < pairs.size(); ++c) {
        m.elastic += elastic_[c];
        add_dissipation(m, pairs[c].state);
      }
    }
  }

  // Frictionless walls: a normal spring Kn = 2 Ep r per sphere-wall contact.
  // The walls' work on the spheres: the trapezoid of each wall's force on
  // its displacement since the last step (the low wall pushes towards +axis,
  // the high wall towards -axis); the springs' energy 0.5 Kn under^2.
  void wall_loads(bool measure_energy) {
    const V force_low_before = wall_force_low, force_high_before = wall_force_high;
    wall_force_low = wall_force_high = V{};
    wall_contacts_low = wall_contacts_high = V{};
    const double Ep = law_.particle()->youngs_modulus;
    double elastic = 0;
    for (Sphere& s : spheres) {
      const double k = bondlaw::particle_normal_stiffness(Ep, s.radius);
      for (int axis = 0; axis < 3; ++axis) {
        const double x = component(s.x, axis);
        const double under = s.radius - (x - component(low, axis));
        const double over = s.radius - (component(high, axis) - x);
        double f = 0;
        if (under > 0) f += k * under, add(wall_force_low, axis, k * under), add(wall_contacts_low, axis, 1);
        if (over > 0) f -= k * over, add(wall_force_high, axis, k * over), add(wall_contacts_high, axis, 1);
        if (measure_energy) elastic += 0.5 * k * (std::max(under, 0.0) * std::max(under, 0.0) + std::max(over, 0.0) * std::max(over, 0.0));
        add(s.force, axis, f);
      }
    }
    if (walls_seen_) {
      boundary_work += bondlaw::dot(force_low_before + wall_force_low, low - low_before_) * 0.5 -
                       bondlaw::dot(force_high_before + wall_force_high, high - high_before_) * 0.5;
    }
    walls_seen_ = true;
    low_before_ = low;
    high_before_ = high;
    if (measure_energy) {
      measured_.elastic += elastic;
      measured_.boundary_work = boundary_work;
    }
  }

  static void add(V& v, int axis, double value) { (axis == 0 ? v.x : axis == 1 ? v.y : v.z) += value; }

  // Leapfrog with Cundall's local damping: F - damping |F| sign(v), per
  // component. The damping's work: its force on the step's mean velocity
  // (v_old + v_new)/2, the velocity leapfrog's kinetic energy change pairs
  // with: 0.5 m (v_new^2 - v_old^2) = (F + F_damping) (v_old + v_new)/2 dt.
  void integrate() {
    const auto damping_force = [this](double f, double v) { return -damping * std::abs(f) * (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0); };
    double work = 0;
    const auto advance = [&](double& v, double f, double mass) {
      const double fd = damping_force(f, v);
      const double v_new = v + (f + fd) / mass * dt;
      work -= fd * 0.5 * (v + v_new) * dt;
      v = v_new;
    };
    for (Sphere& s : spheres) {
      advance(s.v.x, s.force.x, s.mass);
      advance(s.v.y, s.force.y, s.mass);
      advance(s.v.z, s.force.z, s.mass);
      advance(s.w.x, s.torque.x, s.inertia);
      advance(s.w.y, s.torque.y, s.inertia);
      advance(s.w.z, s.torque.z, s.inertia);
      s.x += s.v * dt;
    }
    damping_work += work;
    measured_.damping = damping_work;
  }

  double kinetic_energy() const {
    double e = 0;
    for (const Sphere& s : spheres) e += 0.5 * (s.mass * squared_norm(s.v) + s.inertia * squared_norm(s.w));
    return e;
  }

  void move_walls() {
    low += wall_velocity_low * dt;
    high += wall_velocity_high * dt;
  }

  std::size_t steps_ = 0;
  EnergyBudget measured_, start_, retired_;
  std::vector<double> elastic_;
  bool walls_seen_ = false;
  V low_before_{}, high_before_{};
  std::vector<V> reference_;
  std::vector<bondlaw::SphereLoads<double>> loads_;
  std::vector<char> events_;
  std::vector<BreakageRecord> event_data_;
};

// Servo control of one axis (as in PFC): both walls move to bring the wall
// stress to `target` (compression positive) at v = G (stress - target), with
// G = alpha A / (k N dt): the change of wall force per step is then at most
// alpha times the error, whatever the number N of spheres on the wall.
inline void servo(Simulation& s, int axis, double target, double alpha = 0.3) {
  const auto pick = [axis](const V& v) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; };
  const V size = s.high - s.low;
  const double area = axis == 0 ? size.y * size.z : axis == 1 ? size.x * size.z : size.x * size.y;
  const double touching = std::max(1.0, 0.5 * (pick(s.wall_contacts_low) + pick(s.wall_contacts_high)));
  const double gain = alpha * area / (s.mean_contact_stiffness() * touching * s.dt);
  const double v = gain * (s.wall_stress(axis) - target);  // > 0: too much stress, open up
  auto set = [axis](V& w, double value) { (axis == 0 ? w.x : axis == 1 ? w.y : w.z) = value; };
  const double limit = 1e-3 * s.mean_radius() / s.dt;  // never faster than a thousandth of a radius per step
  set(s.wall_velocity_low, -std::clamp(v, -limit, limit));
  set(s.wall_velocity_high, std::clamp(v, -limit, limit));
}

}  // namespace dem
