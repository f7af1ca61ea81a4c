// The contacts the CUDA test steps, on the GPU and on the CPU: intact
// parallel and serial bonds (every third serial) of varied diameter, each
// with its own constant kinematics.
#pragma once

#include <bondlaw/contact.hpp>
#include <bondlaw/kinematics.hpp>

#include <vector>

namespace cuda_test {

using Law = bondlaw::ContactLaw<double>;
// Namespace-scope aliases: nvcc 13's host pass mis-translates the nested
// aliases (State) of a class template with a class-type template argument.
using State = bondlaw::ContactState<double>;
using Bond = bondlaw::BondConstants<double>;
using Kinematics = bondlaw::ContactKinematics<double>;
using Loads = bondlaw::ContactLoads<double>;

struct Scene {
  std::vector<State> states;
  std::vector<Bond> bonds;
  std::vector<Kinematics> kinematics;
};

inline Scene make_scene(const Law& law, int n) {
  Scene s;
  s.states.resize(std::size_t(n));
  s.bonds.resize(std::size_t(n));
  s.kinematics.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    const auto e = std::size_t(i);
    const bool serial = i % 3 == 0;
    s.bonds[e] = law.make_bond(1e-4, 1e-4, 5.8e-5 * (0.5 + 0.5 * (i % 7) / 7.0), serial ? 1e-6 : 0.0);
    s.states[e] = law.form_bond({}, s.bonds[e], serial ? -1e-6 : 0.0);
    Kinematics& k = s.kinematics[e];
    k.normal = {0, 0, 1};
    k.overlap = serial ? -1e-6 : 1e-8 * (i % 5);
    k.contact_velocity = {1e-3 * (i % 11), -1e-3, 0};
    k.relative_angular_velocity = {1.0, 0.5 * (i % 4), 0.2};
    k.frame_rotation = {1e-9, 0, 2e-9};
    k.radius1 = k.radius2 = 1e-4;
    k.dt = 1e-8;
  }
  return s;
}

// Contacts per second of the CPU batched path (step_batch over
// structure-of-arrays storage) on the scene, `steps` steps (cpu_batch.cpp,
// built by the host compiler for this machine).
double cpu_batch_contacts_per_second(int n, int steps);

}  // namespace cuda_test
