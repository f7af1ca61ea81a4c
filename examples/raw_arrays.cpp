// A host code with its own plain arrays (no bondlaw or Eigen types in its
// data): a bonded chain of three spheres pulled apart at one end. The law's
// state and bond constants live in the host's own per-contact arrays; the
// adapters of <bondlaw/eigen.hpp> read and write the host's buffers in place.
#include <bondlaw/bondlaw.hpp>
#include <bondlaw/eigen.hpp>
#include <cstdio>
#include <cstring>

int main() {
  constexpr int spheres = 3, contacts = 2;
  double x[3 * spheres] = {0, 0, 0, 0, 0, 2e-4, 0, 0, 4e-4};  // x, y, z of each sphere
  double v[3 * spheres] = {0, 0, 0, 0, 0, 0, 0, 0, 1e-3};      // the last sphere moves away
  double omega[3 * spheres] = {}, force[3 * spheres] = {}, torque[3 * spheres] = {};
  const double radius[spheres] = {1e-4, 1e-4, 1e-4};
  const int pair_i[contacts] = {0, 1}, pair_j[contacts] = {1, 2};

  // Per-contact storage as raw bytes, as a host would keep it (documented layout, trivially copyable).
  using State = bondlaw::ContactState<double>;
  using Bond = bondlaw::BondConstants<double>;
  alignas(State) unsigned char state_bytes[contacts][sizeof(State)];
  alignas(Bond) unsigned char bond_bytes[contacts][sizeof(Bond)];

  const bondlaw::ContactLaw<double> law;
  for (int c = 0; c < contacts; ++c) {
    const Bond bond = law.make_bond(radius[pair_i[c]], radius[pair_j[c]], 5.8e-5, 0.0);
    const State state = law.form_bond({}, bond, 0.0);
    std::memcpy(bond_bytes[c], &bond, sizeof bond);
    std::memcpy(state_bytes[c], &state, sizeof state);
  }
  const double dt = 1e-8;
  for (int step = 0; step < 100000; ++step) {
    std::memset(force, 0, sizeof force);
    std::memset(torque, 0, sizeof torque);
    for (int c = 0; c < contacts; ++c) {
      State state;
      Bond bond;
      std::memcpy(&state, state_bytes[c], sizeof state);
      std::memcpy(&bond, bond_bytes[c], sizeof bond);
      const auto k = bondlaw::contact_kinematics(x, v, omega, radius, std::size_t(pair_i[c]), std::size_t(pair_j[c]), dt);
      const auto r = law.step(state, bond, k);
      std::memcpy(state_bytes[c], &r.state, sizeof r.state);
      bondlaw::add_sphere_loads(force, torque, std::size_t(pair_i[c]), std::size_t(pair_j[c]), r.loads, k);
      if (r.event.occurred()) {
        std::printf("contact %d (spheres %d-%d) broke by %s at step %d, bond force %.4g N\n", c, pair_i[c], pair_j[c],
                    bondlaw::to_string(r.event.mode), step, r.event.diagnostics.normal_force);
        return 0;
      }
    }
    for (int d = 0; d < 3 * spheres; ++d) x[d] += v[d] * dt;  // imposed motion; a host integrates
  }
  std::printf("no breakage\n");
  return 1;
}
