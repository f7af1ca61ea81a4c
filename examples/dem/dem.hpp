// A minimal reference DEM integrator around bondlaw, for examples and tests:
// spheres with translation and rotation, leapfrog integration with Cundall's
// local non-viscous damping, a Verlet neighbour list built from a cell grid
// (cost linear in the sphere count), six frictionless planar walls with servo
// control, and the contact law's batched path (bondlaw::step_batch) over
// SoA contact storage that follows the neighbour list (docs/contact-law.md).
// Optional OpenMP: kinematics, the law and the integration run in contiguous
// chunks of contacts and spheres; each sphere sums its contacts' loads in
// contact order (a per-sphere list of its contacts, made at each rebuild), so
// results do not depend on the number of threads and equal a serial loop.
// The law keeps its energy budget (the energy feature): Simulation::energy()
// balances the walls' work against the elastic, kinetic and dissipated
// energies (docs/validation.md).
#pragma once

#include <bondlaw/bondlaw.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dem {

using V = bondlaw::Vec3<double>;
using Law = bondlaw::ContactLaw<double, bondlaw::full_model_with_energy>;

struct Sphere {
  V x{}, v{}, w{};     // position, velocity, angular velocity
  V force{}, torque{};
  double radius = 0, mass = 0, inertia = 0;
};

// A candidate pair of the neighbour list; its contact history and bond
// constants are contact `c` of Simulation::contacts, c its place in `pairs`.
struct Pair {
  std::uint32_t i = 0, j = 0;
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
  std::vector<Law::Bond> bonds;  // as formed (Pair::bond indexes it); the stepped constants are in `contacts`
  std::vector<Pair> pairs;
  bondlaw::ContactArrays<double, Law::features> contacts;  // contact c: pairs[c]'s state and bond constants
  std::vector<BreakageRecord> breakages;
  V low{}, high{};               // wall positions (the box)
  V wall_velocity_low{}, wall_velocity_high{};
  V wall_force_low{}, wall_force_high{};  // compressive force the spheres put on each wall [N]
  V wall_contacts_low{}, wall_contacts_high{};  // spheres touching each wall
  double dt = 0, damping = 0.7, time = 0, axial_strain_now = 0;
  // dem::servo's state, per axis: the wall speed the integral action has learnt and the proportional part
  // of the speed last set [m/s] (> 0: the walls move apart), for which target, and the step it last ran at
  // (a gap or a new target starts it again from 0).
  struct ServoState {
    double target = 0, speed = 0, proportional = 0;
    std::size_t step = 0;
    bool active = false;
  };
  std::array<ServoState, 3> servo_states{};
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
    for (std::size_t c = 0; c < pairs.size(); ++c) {
      const Pair& p = pairs[c];
      const Sphere &a = spheres[p.i], &b = spheres[p.j];
      const double overlap = a.radius + b.radius - bondlaw::norm(b.x - a.x);
      const Law::Bond bond = contacts.bond(c);
      const auto step = law_.critical_time_step(state(c), p.bond >= 0 ? &bond : nullptr, overlap,
                                                {a.radius, a.mass, a.inertia}, {b.radius, b.mass, b.inertia});
      dt_min = std::min(dt_min, step.min());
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
    contact_loads(measure_energy);
    const auto t2 = clock::now();
    sphere_pass(measure_energy);  // contact and wall loads summed, then the integration
    if (measure_energy) measured_.kinetic = kinetic_energy();
    move_walls();
    const auto t3 = clock::now();
    seconds_neighbours += std::chrono::duration<double>(t1 - t0).count();
    seconds_law += std::chrono::duration<double>(t2 - t1).count();
    seconds_walls_integration += std::chrono::duration<double>(t3 - t2).count();
    contact_steps += pairs.size();
    ++steps_;
    ++total_steps_;
    time += dt;
  }
  std::size_t steps_taken() const { return steps_; }
  // Steps since construction (reset_profile() does not reset it).
  std::size_t total_steps() const { return total_steps_; }

  // The law's own cost, for the profile line: the scalar step
  // (ContactLaw::step) over copies of every contact's state with the last
  // step's kinematics, one contact after another, best of `rounds` passes
  // [s per contact]. Nothing of the simulation changes.
  double scalar_law_seconds_per_contact(int rounds = 5) const {
    const std::size_t n = pairs.size();
    if (n == 0 || kinematics_.size() != n) return 0;
    std::vector<Law::State> states(n);
    std::vector<Law::Bond> bond_of(n);
    std::vector<bondlaw::ContactKinematics<double>> k(n);
    for (std::size_t c = 0; c < n; ++c) states[c] = state(c), bond_of[c] = contacts.bond(c), k[c] = kinematics_.get(c);
    double best = 1e300, checksum = 0;
    for (int round = 0; round < rounds; ++round) {
      std::vector<Law::State> trial = states;
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t c = 0; c < n; ++c) {
        const auto r = pairs[c].bond >= 0 ? law_.step(trial[c], bond_of[c], k[c]) : law_.step(trial[c], k[c]);
        trial[c] = r.state;
        checksum += r.loads.force.x;
      }
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    volatile double keep = checksum;  // the loop's results are used
    (void)keep;
    return best / double(n);
  }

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
    for (std::size_t c = 0; c < pairs.size(); ++c) {
      Pair& p = pairs[c];
      const Sphere &a = spheres[p.i], &b = spheres[p.j];
      const double gap = bondlaw::norm(b.x - a.x) - a.radius - b.radius;
      const double Db = choose(std::as_const(p), gap);
      if (Db <= 0) continue;
      const double Hb = std::max(gap, 0.0);
      bonds.push_back(law_.make_bond(a.radius, b.radius, Db, Hb));
      p.bond = int(bonds.size() - 1);
      contacts.set_bond(c, bonds.back());
      contacts.set_state(c, law_.form_bond(state(c), bonds.back(), -gap));
      volume_of_bonds += bondlaw::bond_volume(Db, Hb, 2 * bondlaw::harmonic_mean_radius(a.radius, b.radius));
    }
    warn_unresolved_openings();
    return volume_of_bonds;
  }

  // Warns (standard error) where the stiffest bond's breaking opening is
  // below what the coordinates resolve (bondlaw::breaking_opening_warning).
  void warn_unresolved_openings() const {
    double opening = std::numeric_limits<double>::infinity(), coordinate = 0;
    for (const Law::Bond& b : bonds) opening = std::min(opening, bondlaw::tensile_breaking_opening(b));
    for (const Sphere& sp : spheres)
      coordinate = std::max({coordinate, std::abs(sp.x.x), std::abs(sp.x.y), std::abs(sp.x.z)});
    if (bonds.empty()) return;
    const std::string warning = bondlaw::breaking_opening_warning(opening, coordinate);
    if (!warning.empty()) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }

  // Contact c's state (of pairs[c]).
  Law::State state(std::size_t c) const { return contacts.state(c); }
  // Whether pairs[c] holds a bond that has not broken.
  bool intact_bond(std::size_t c) const {
    return pairs[c].bond >= 0 && contacts.state(c).bond != bondlaw::BondKind::none;
  }
  std::size_t intact_bonds() const {
    std::size_t n = 0;
    for (std::size_t c = 0; c < pairs.size(); ++c) n += intact_bond(c);
    return n;
  }
  // From now on no bond breaks (Fig. 22's experiment): the stepped constants
  // change; `bonds` keeps the bonds as they were formed.
  void make_bonds_unbreakable() {
    for (std::size_t c = 0; c < pairs.size(); ++c)
      if (pairs[c].bond >= 0) {
        Law::Bond b = contacts.bond(c);
        b.breakable = false;
        contacts.set_bond(c, b);
      }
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

  // Verlet list from a cell grid; histories of surviving pairs carried over
  // (the pairs found, sorted, merged with the old list, which is sorted too:
  // no hash map); bonded pairs always kept. The contacts' storage follows
  // (ContactArrays::gather) and each sphere's list of contacts is remade.
  void rebuild() {
    ++rebuilds;
    double rmax = 0;
    for (const Sphere& s : spheres) rmax = std::max(rmax, s.radius);
    const double cell = 2 * rmax + skin;
    const V size = high - low;
    const int nx = std::max(1, int(size.x / cell)), ny = std::max(1, int(size.y / cell)), nz = std::max(1, int(size.z / cell));
    const std::size_t cell_count = std::size_t(nx) * std::size_t(ny) * std::size_t(nz);
    std::vector<std::array<int, 3>> cell_of(spheres.size());
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      const V& x = spheres[i].x;
      cell_of[i] = {std::clamp(int((x.x - low.x) / size.x * nx), 0, nx - 1),
                    std::clamp(int((x.y - low.y) / size.y * ny), 0, ny - 1),
                    std::clamp(int((x.z - low.z) / size.z * nz), 0, nz - 1)};
    }
    const auto cell_index = [&](int x, int y, int z) { return (std::size_t(z) * ny + y) * nx + x; };
    // Spheres by cell, each cell's in increasing index.
    std::vector<std::uint32_t> start, members;
    const auto home = [&](std::size_t i) { return cell_index(cell_of[i][0], cell_of[i][1], cell_of[i][2]); };
    bucket(cell_count, spheres.size(), home, start, members);
    found_.clear();
    for (std::uint32_t i = 0; i < spheres.size(); ++i) {
      const auto& c = cell_of[i];
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = c[0] + dx, y = c[1] + dy, z = c[2] + dz;
            if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) continue;
            const std::size_t n = cell_index(x, y, z);
            for (std::uint32_t m = start[n]; m < start[n + 1]; ++m) {
              const std::uint32_t j = members[m];
              if (j <= i) continue;
              const double reach = spheres[i].radius + spheres[j].radius + skin;
              if (bondlaw::squared_norm(spheres[j].x - spheres[i].x) <= reach * reach) found_.push_back(key(i, j));
            }
          }
    }
    std::sort(found_.begin(), found_.end());
    // Merge: a pair found keeps its old contact; an old pair not found stays
    // if it holds an intact bond, else leaves (its dissipation kept in the budget).
    std::vector<Pair> next;
    next.reserve(found_.size() + 16);
    from_.clear();
    std::size_t k = 0;
    const auto leave_or_keep = [&](std::size_t old) {
      if (intact_bond(old)) {
        next.push_back(pairs[old]);
        from_.push_back(old);
      } else {
        add_dissipation(retired_, contacts.state(old));
      }
    };
    for (const std::uint64_t f : found_) {
      for (; k < pairs.size() && key(pairs[k].i, pairs[k].j) < f; ++k) leave_or_keep(k);
      if (k < pairs.size() && key(pairs[k].i, pairs[k].j) == f) {
        next.push_back(pairs[k]);
        from_.push_back(k++);
      } else {
        next.push_back({std::uint32_t(f >> 32), std::uint32_t(f & 0xffffffffu), -1});
        from_.push_back(decltype(contacts)::fresh);
      }
    }
    for (; k < pairs.size(); ++k) leave_or_keep(k);
    pairs = std::move(next);
    contacts.gather(from_);
    // Each sphere's contacts, in contact order (2 c + 0: its sphere 1, 2 c + 1: its sphere 2).
    bucket(spheres.size(), 2 * pairs.size(),
           [&](std::size_t m) { return std::size_t(m & 1 ? pairs[m / 2].j : pairs[m / 2].i); }, contacts_of_start_,
           contacts_of_);
    reference_.resize(spheres.size());
    for (std::size_t i = 0; i < spheres.size(); ++i) reference_[i] = spheres[i].x;
  }
  static std::uint64_t key(std::uint32_t i, std::uint32_t j) { return (std::uint64_t(i) << 32) | j; }

  // Items [0, count) by bucket (a counting sort): bucket b's items are
  // members[start[b] .. start[b + 1]), in increasing item order.
  template <class BucketOf>
  static void bucket(std::size_t buckets, std::size_t count, BucketOf&& bucket_of, std::vector<std::uint32_t>& start,
                     std::vector<std::uint32_t>& members) {
    start.assign(buckets + 1, 0);
    for (std::size_t m = 0; m < count; ++m) ++start[bucket_of(m) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    members.resize(count);
    for (std::size_t m = 0; m < count; ++m) members[fill[bucket_of(m)]++] = std::uint32_t(m);
  }

  // A contact's cumulative dissipated and released energy, into a budget.
  static void add_dissipation(EnergyBudget& b, const Law::State& s) {
    b.sliding += s.sliding_dissipation;
    b.rolling += s.rolling_dissipation;
    b.twisting += s.twisting_dissipation;
    b.released += s.released_energy;
  }

  // Runs each(first, last) on contiguous chunks of [0, n), one per OpenMP thread.
  template <class Each>
  static void in_chunks(std::size_t n, Each&& each) {
#pragma omp parallel
    {
      std::size_t thread = 0, threads = 1;
#ifdef _OPENMP
      thread = std::size_t(omp_get_thread_num());
      threads = std::size_t(omp_get_num_threads());
#endif
      each(n * thread / threads, n * (thread + 1) / threads);
    }
  }

  // Kinematics, the law's batched pass and each contact's sphere loads, by
  // chunks of contacts.
  void contact_loads(bool measure_energy) {
    const std::size_t n = pairs.size();
    if (kinematics_.size() != n) kinematics_.resize(n);
    kinematics_.dt = dt;
    if (loads_.size() != n) loads_.resize(n);
    sphere_loads_.resize(n);
    flags_.resize(n);
    events_.assign(n, 0);
    event_data_.resize(n);
    if (measure_energy) elastic_.assign(n, 0);
    const bondlaw::KinematicsColumns<double> columns = kinematics_.columns();
    const bondlaw::KinematicsView<double> k = kinematics_.view();
    const bondlaw::ContactView<double, Law::features> c = contacts.view();
    const bondlaw::LoadsView<double> l = loads_.view();
    const Sphere* sphere = spheres.data();
    const bondlaw::SphereArrays<double> sphere_arrays{
        bondlaw::record_vectors(sphere, &Sphere::x), bondlaw::record_vectors(sphere, &Sphere::v),
        bondlaw::record_vectors(sphere, &Sphere::w), bondlaw::record_scalars(sphere, &Sphere::radius)};
    const Pair* pair = pairs.data();
    const auto sphere1 = bondlaw::record_scalars(pair, &Pair::i), sphere2 = bondlaw::record_scalars(pair, &Pair::j);
    in_chunks(n, [&](std::size_t first, std::size_t last) {
      bondlaw::build_kinematics_range(columns, sphere_arrays, sphere1, sphere2, first, last, dt);
      bondlaw::step_batch(law_, c.slice(first, last - first), k.slice(first, last - first),
                          l.slice(first, last - first), flags_.data() + first,
                          [&](std::size_t i, const Law::Event& event) {
                            events_[first + i] = 1;
                            const auto& d = event.diagnostics;
                            event_data_[first + i] = {time,   0,     event.mode, event.kind,           event.fn,
                                                      d.fs2, d.fr2, d.ft2,      event.released_energy};
                          });
      for (std::size_t i = first; i < last; ++i) sphere_loads_[i] = bondlaw::sphere_loads(l.get(i), k.get(i));
      if (measure_energy)
        for (std::size_t i = first; i < last; ++i) {
          const Pair& p = pairs[i];
          const Law::Bond bond = c.bond(i);
          elastic_[i] = law_.elastic_energy(c.state(i), p.bond >= 0 ? &bond : nullptr, k.get(i).overlap,
                                            spheres[p.i].radius, spheres[p.j].radius)
                            .total();
        }
    });
    for (std::size_t i = 0; i < n; ++i)  // in contact order
      if (events_[i]) {
        BreakageRecord e = event_data_[i];
        e.axial_strain = axial_strain_now;
        breakages.push_back(e);
      }
    if (measure_energy) {  // in contact order, as the loads
      EnergyBudget& m = measured_;
      m.elastic = 0;
      m.sliding = retired_.sliding;
      m.rolling = retired_.rolling;
      m.twisting = retired_.twisting;
      m.released = retired_.released;
      for (std::size_t i = 0; i < n; ++i) {
        m.elastic += elastic_[i];
        add_dissipation(m, c.state(i));
      }
    }
  }

  // By chunks of spheres: each sphere sums its contacts' loads in contact
  // order (what a serial loop over the contacts gives, bit for bit), adds its
  // wall springs and is integrated; what the walls and the damping sum over
  // spheres is kept per sphere and summed in sphere order afterwards, so
  // nothing depends on the number of threads.
  //
  // Frictionless walls: a normal spring Kn = 2 Ep r per sphere-wall contact.
  // The walls' work on the spheres: the trapezoid of each wall's force on
  // its displacement since the last step (the low wall pushes towards +axis,
  // the high wall towards -axis); the springs' energy 0.5 Kn under^2.
  //
  // Leapfrog with Cundall's local damping: F - damping |F| sign(v), per
  // component. The damping's work: its force on the step's mean velocity
  // (v_old + v_new)/2, the velocity leapfrog's kinetic energy change pairs
  // with: 0.5 m (v_new^2 - v_old^2) = (F + F_damping) (v_old + v_new)/2 dt.
  void sphere_pass(bool measure_energy) {
    const V force_low_before = wall_force_low, force_high_before = wall_force_high;
    const double Ep = law_.particle()->youngs_modulus;
    terms_.resize(spheres.size());
    in_chunks(spheres.size(), [&](std::size_t first, std::size_t last) {
      for (std::size_t i = first; i < last; ++i) {
        Sphere& s = spheres[i];
        SphereTerms& t = terms_[i];
        V force{}, torque{};
        for (std::uint32_t m = contacts_of_start_[i]; m < contacts_of_start_[i + 1]; ++m) {
          const bondlaw::SphereLoads<double>& loads = sphere_loads_[contacts_of_[m] / 2];
          const bool second = contacts_of_[m] & 1;
          force += second ? loads.force2 : loads.force1;
          torque += second ? loads.torque2 : loads.torque1;
        }
        const double k = bondlaw::particle_normal_stiffness(Ep, s.radius);
        for (int axis = 0; axis < 3; ++axis) {
          const double x = component(s.x, axis);
          const double under = s.radius - (x - component(low, axis));
          const double over = s.radius - (component(high, axis) - x);
          double f = 0;
          t.wall_low[axis] = t.wall_high[axis] = t.touch_low[axis] = t.touch_high[axis] = 0;
          if (under > 0) f += k * under, t.wall_low[axis] = k * under, t.touch_low[axis] = 1;
          if (over > 0) f -= k * over, t.wall_high[axis] = k * over, t.touch_high[axis] = 1;
          t.wall_elastic[axis] = measure_energy ? 0.5 * k * (std::max(under, 0.0) * std::max(under, 0.0) +
                                                             std::max(over, 0.0) * std::max(over, 0.0))
                                                : 0.0;
          add(force, axis, f);
        }
        s.force = force;
        s.torque = torque;
        const auto advance = [&](double& v, double f, double mass, double& work) {
          const double fd = -damping * std::abs(f) * (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0);
          const double v_new = v + (f + fd) / mass * dt;
          work = fd * 0.5 * (v + v_new) * dt;
          v = v_new;
        };
        advance(s.v.x, s.force.x, s.mass, t.damping[0]);
        advance(s.v.y, s.force.y, s.mass, t.damping[1]);
        advance(s.v.z, s.force.z, s.mass, t.damping[2]);
        advance(s.w.x, s.torque.x, s.inertia, t.damping[3]);
        advance(s.w.y, s.torque.y, s.inertia, t.damping[4]);
        advance(s.w.z, s.torque.z, s.inertia, t.damping[5]);
        s.x += s.v * dt;
      }
    });
    wall_force_low = wall_force_high = V{};
    wall_contacts_low = wall_contacts_high = V{};
    double elastic = 0, work = 0;
    for (const SphereTerms& t : terms_) {  // in sphere order
      for (int axis = 0; axis < 3; ++axis) {
        add(wall_force_low, axis, t.wall_low[axis]);
        add(wall_contacts_low, axis, t.touch_low[axis]);
        add(wall_force_high, axis, t.wall_high[axis]);
        add(wall_contacts_high, axis, t.touch_high[axis]);
        elastic += t.wall_elastic[axis];
      }
      for (const double d : t.damping) work -= d;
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
    damping_work += work;
    measured_.damping = damping_work;
  }

  static void add(V& v, int axis, double value) { (axis == 0 ? v.x : axis == 1 ? v.y : v.z) += value; }

  double kinetic_energy() const {
    double e = 0;
    for (const Sphere& s : spheres) e += 0.5 * (s.mass * squared_norm(s.v) + s.inertia * squared_norm(s.w));
    return e;
  }

  void move_walls() {
    low += wall_velocity_low * dt;
    high += wall_velocity_high * dt;
  }

  std::size_t steps_ = 0, total_steps_ = 0;
  EnergyBudget measured_, start_, retired_;
  std::vector<double> elastic_;
  bool walls_seen_ = false;
  V low_before_{}, high_before_{};
  std::vector<V> reference_;
  bondlaw::KinematicsArrays<double> kinematics_;
  bondlaw::LoadArrays<double> loads_;
  std::vector<bondlaw::SphereLoads<double>> sphere_loads_;
  // What a sphere adds to the sums over spheres of one step (sphere_pass).
  struct SphereTerms {
    double wall_low[3], wall_high[3], touch_low[3], touch_high[3], wall_elastic[3];
    double damping[6];  // the damping's work on each velocity component
  };
  std::vector<SphereTerms> terms_;
  std::vector<std::uint8_t> flags_;  // step_batch's scratch
  std::vector<std::uint64_t> found_;  // rebuild(): the pairs found, as keys
  std::vector<std::size_t> from_;     // rebuild(): where each contact's history was
  std::vector<std::uint32_t> contacts_of_start_, contacts_of_;  // each sphere's contacts (2 c + side)
  std::vector<char> events_;
  std::vector<BreakageRecord> event_data_;
};

// Servo control of one axis (as in PFC), proportional-integral: both walls
// move apart at
//   v = p + u,  p = G (e - b p'),  u += G e / integral_steps,
//   e = stress - target (compression positive),  G = alpha A / (k N dt),  b = k N dt / A = alpha / G,
// clamped to a thousandth of the mean radius per step; p' is the last
// call's p (as clamped), u the learnt speed (Simulation::servo_states). G
// alone changes the wall force per step by alpha times the error (the wall
// springs of the N spheres on the wall) but leaves an error of (wall speed
// needed) / G while the sample dilates under shear (5-18 % of the confining
// stress at alpha 0.3); u learns that speed and removes the lag. The last
// speed set has moved the walls after the forces a call sees, so e - b p'
// is the error that move will leave: without it p rings (a period of 6
// steps at alpha 0.8, unstable at 1). u is not learnt on a clamped step (no
// wind-up) and starts from 0 at a new target or when the axis was not
// servoed at the previous step. integral_steps 0 and prediction false:
// proportional only.
constexpr double servo_alpha = 1.0, servo_integral_steps = 20;  // the best of 0.3-1 and 10-200 (docs/validation.md)
inline void servo(Simulation& s, int axis, double target, double alpha = servo_alpha,
                  double integral_steps = servo_integral_steps, bool prediction = true) {
  const auto pick = [axis](const V& v) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; };
  const V size = s.high - s.low;
  const double area = axis == 0 ? size.y * size.z : axis == 1 ? size.x * size.z : size.x * size.y;
  const double touching = std::max(1.0, 0.5 * (pick(s.wall_contacts_low) + pick(s.wall_contacts_high)));
  const double gain = alpha * area / (s.mean_contact_stiffness() * touching * s.dt);
  const double limit = 1e-3 * s.mean_radius() / s.dt;  // never faster than a thousandth of a radius per step
  Simulation::ServoState& state = s.servo_states[std::size_t(axis)];
  if (!state.active || state.target != target || state.step + 1 != s.total_steps()) state = {target, 0, 0, 0, true};
  state.step = s.total_steps();
  const double error = s.wall_stress(axis) - target;  // > 0: too much stress, open up
  const double proportional = gain * error - (prediction ? alpha * state.proportional : 0.0);
  if (integral_steps > 0) {
    const double learnt = state.speed + gain * error / integral_steps;
    if (std::abs(proportional + learnt) <= limit) state.speed = learnt;
  }
  const double v = std::clamp(proportional + state.speed, -limit, limit);
  state.proportional = v - state.speed;
  auto set = [axis](V& w, double value) { (axis == 0 ? w.x : axis == 1 ? w.y : w.z) = value; };
  set(s.wall_velocity_low, -v);
  set(s.wall_velocity_high, v);
}

}  // namespace dem
