// The CPU side of the CUDA test's timing: the batched path on the same
// contacts, built by the host compiler (nvcc does not see the batch kernel).
#include <bondlaw/batch.hpp>

#include <chrono>
#include <cstdint>

#include "scene.hpp"

namespace cuda_test {

double cpu_batch_contacts_per_second(int n, int steps) {
  const Law law;
  const Scene scene = make_scene(law, n);
  const auto count = std::size_t(n);
  bondlaw::ContactArrays<double> contacts(count);
  bondlaw::KinematicsArrays<double> kinematics(count);
  bondlaw::LoadArrays<double> loads(count);
  std::vector<std::uint8_t> flags(count);
  for (std::size_t i = 0; i < count; ++i) {
    contacts.set_state(i, scene.states[i]);
    contacts.set_bond(i, scene.bonds[i]);
    kinematics.set(i, scene.kinematics[i]);
  }
  const auto c = contacts.view();
  const auto k = kinematics.view();
  const auto l = loads.view();
  bondlaw::step_batch(law, c, k, l, flags.data());  // warm-up
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) bondlaw::step_batch(law, c, k, l, flags.data());
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  return double(n) * steps / took.count();
}

}  // namespace cuda_test
