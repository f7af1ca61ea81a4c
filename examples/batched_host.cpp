// A host with its own array-of-structures particle records, on the batched
// path: a 4 x 4 x 4 simple-cubic lattice of bonded spheres, the bottom layer
// held, the top layer pulled up at constant speed, the rest integrated by
// leapfrog. Per step the host builds the kinematics straight from its records
// (build_kinematics), steps every contact at once (step_batch over
// ContactArrays) and adds the loads back into its records (add_sphere_loads):
// no AoS copy of kinematics or states anywhere.
#include <bondlaw/bondlaw.hpp>
#include <cstdio>
#include <vector>

namespace {

struct Particle {  // the host's record
  double x[3], v[3], w[3], force[3], torque[3];
  double radius, mass, inertia;
  int layer;
};

struct Pair {
  int i, j;
};

}  // namespace

int main() {
  constexpr int side = 4;
  const double R = 1e-4, pull_speed = 0.05;
  const bondlaw::ContactLaw<double> law;  // the paper's basic set
  std::vector<Particle> particles;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const bondlaw::SphereBody<double> body = bondlaw::solid_sphere(R, law.particle()->density);
        particles.push_back(
            {{2 * R * x, 2 * R * y, 2 * R * z}, {}, {}, {}, {}, R, body.mass, body.moment_of_inertia, z});
      }
  const auto index = [](int x, int y, int z) { return (z * side + y) * side + x; };
  std::vector<Pair> pairs;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        if (x + 1 < side) pairs.push_back({index(x, y, z), index(x + 1, y, z)});
        if (y + 1 < side) pairs.push_back({index(x, y, z), index(x, y + 1, z)});
        if (z + 1 < side) pairs.push_back({index(x, y, z), index(x, y, z + 1)});
      }

  // One bond per pair (Db = 0.3 Ds, touching spheres), and the time step:
  // 0.2 of the smallest critical step over the contacts (docs/contact-law.md).
  bondlaw::ContactArrays<double> contacts;
  double dt = 1.0;
  for (const Pair& p : pairs) {
    const auto bond = law.make_bond_from_ratio(R, R, 0.3, 0.0);
    const auto state = law.form_bond({}, bond, 0.0);
    const std::size_t c = contacts.push_back(state);
    contacts.set_bond(c, bond);
    const auto body = [&](const Particle& q) { return bondlaw::SphereBody<double>{q.radius, q.mass, q.inertia}; };
    dt = std::min(dt, 0.2 * law.critical_time_step(state, &bond, 0.0, body(particles[std::size_t(p.i)]),
                                                   body(particles[std::size_t(p.j)]))
                            .min());
  }
  for (Particle& q : particles)
    if (q.layer == side - 1) q.v[2] = pull_speed;

  const std::size_t n = pairs.size();
  bondlaw::KinematicsArrays<double> kinematics;
  bondlaw::LoadArrays<double> loads(n);
  std::vector<std::uint8_t> flags(n);
  const Particle* read = particles.data();
  const bondlaw::SphereArrays<double> spheres{
      bondlaw::record_vectors(read, &Particle::x), bondlaw::record_vectors(read, &Particle::v),
      bondlaw::record_vectors(read, &Particle::w), bondlaw::record_scalars(read, &Particle::radius)};
  const bondlaw::SphereLoadArrays<double> sphere_loads{bondlaw::record_vectors(particles.data(), &Particle::force),
                                                      bondlaw::record_vectors(particles.data(), &Particle::torque)};
  const auto sphere1 = bondlaw::record_scalars(static_cast<const Pair*>(pairs.data()), &Pair::i);
  const auto sphere2 = bondlaw::record_scalars(static_cast<const Pair*>(pairs.data()), &Pair::j);

  int broken = 0, first_breakage = -1;
  double peak_pull = 0;
  const int steps = 20000;
  for (int step = 0; step < steps && broken < side * side; ++step) {
    for (Particle& q : particles)
      for (int d = 0; d < 3; ++d) q.force[d] = q.torque[d] = 0;
    bondlaw::build_kinematics(kinematics, spheres, sphere1, sphere2, n, dt);
    bondlaw::step_batch(law, contacts.view(), kinematics.view(), loads.view(), flags.data(),
                        [&](std::size_t, const auto&) {
                          ++broken;
                          if (first_breakage < 0) first_breakage = step;
                        });
    bondlaw::add_sphere_loads(sphere_loads, sphere1, sphere2, loads.view(), kinematics.view());
    double pull = 0;  // the force the top layer's bonds exert on it, along z
    for (Particle& q : particles) {
      if (q.layer == side - 1) pull -= q.force[2];
      if (q.layer == 0 || q.layer == side - 1) {  // held and pulled layers move as imposed
        for (int d = 0; d < 3; ++d) q.x[d] += q.v[d] * dt;
        continue;
      }
      for (int d = 0; d < 3; ++d) {  // leapfrog
        q.v[d] += q.force[d] / q.mass * dt;
        q.w[d] += q.torque[d] / q.inertia * dt;
        q.x[d] += q.v[d] * dt;
      }
    }
    peak_pull = std::max(peak_pull, pull);
  }
  std::printf("%zu bonds, dt = %.3g s; first breakage at step %d, %d bonds broken, peak pull %.4g N\n", n, dt,
              first_breakage, broken, peak_pull);
  return broken > 0 ? 0 : 1;
}
