// Device compilation of the per-step code: a kernel steps an array of
// contacts with ContactLaw::step_in_place. Built by nvcc when CUDA is found; where a
// GPU is present the test also runs the kernel and compares it with the CPU
// path, otherwise it reports that it only compiled.
#include <bondlaw/contact.hpp>
#include <bondlaw/kinematics.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

using Law = bondlaw::ContactLaw<double>;
// Namespace-scope aliases: nvcc 13's host pass mis-translates the nested
// aliases (State) of a class template with a class-type template argument.
using State = bondlaw::ContactState<double>;
using Bond = bondlaw::BondConstants<double>;

__global__ void step_contacts(Law law, State* states, const Bond* bonds,
                              const bondlaw::ContactKinematics<double>* kinematics, bondlaw::ContactLoads<double>* loads,
                              int count) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= count) return;
  law.step_in_place(states[i], bonds[i], kinematics[i], loads[i]);  // the CPU reference below uses step()
}

int main() {
  const Law law;
  const int n = 4096;
  std::vector<State> states(n);
  std::vector<Bond> bonds(n);
  std::vector<bondlaw::ContactKinematics<double>> kin(n);
  for (int i = 0; i < n; ++i) {
    bonds[i] = law.make_bond(1e-4, 1e-4, 5.8e-5 * (0.5 + 0.5 * (i % 7) / 7.0), (i % 3 == 0) ? 1e-6 : 0.0);
    states[i] = law.form_bond({}, bonds[i], (i % 3 == 0) ? -1e-6 : 0.0);
    kin[i].normal = {0, 0, 1};
    kin[i].overlap = (i % 3 == 0) ? -1e-6 : 1e-8 * (i % 5);
    kin[i].contact_velocity = {1e-3 * (i % 11), -1e-3, 0};
    kin[i].relative_angular_velocity = {1.0, 0.5 * (i % 4), 0.2};
    kin[i].frame_rotation = {1e-9, 0, 2e-9};
    kin[i].radius1 = kin[i].radius2 = 1e-4;
    kin[i].dt = 1e-8;
  }
  int devices = 0;
  if (cudaGetDeviceCount(&devices) != cudaSuccess || devices == 0) {
    std::printf("compiled for the device; no GPU here, kernel not run\n");
    return 0;
  }
  State* d_states;
  Bond* d_bonds;
  bondlaw::ContactKinematics<double>* d_kin;
  bondlaw::ContactLoads<double>* d_loads;
  cudaMalloc(&d_states, n * sizeof(State));
  cudaMalloc(&d_bonds, n * sizeof(Bond));
  cudaMalloc(&d_kin, n * sizeof(kin[0]));
  cudaMalloc(&d_loads, n * sizeof(bondlaw::ContactLoads<double>));
  cudaMemcpy(d_states, states.data(), n * sizeof(State), cudaMemcpyHostToDevice);
  cudaMemcpy(d_bonds, bonds.data(), n * sizeof(Bond), cudaMemcpyHostToDevice);
  cudaMemcpy(d_kin, kin.data(), n * sizeof(kin[0]), cudaMemcpyHostToDevice);
  const int steps = 100;
  for (int s = 0; s < steps; ++s) step_contacts<<<(n + 255) / 256, 256>>>(law, d_states, d_bonds, d_kin, d_loads, n);
  std::vector<bondlaw::ContactLoads<double>> gpu(n);
  cudaMemcpy(gpu.data(), d_loads, n * sizeof(gpu[0]), cudaMemcpyDeviceToHost);
  std::vector<bondlaw::ContactLoads<double>> cpu(n);
  for (int s = 0; s < steps; ++s)
    for (int i = 0; i < n; ++i) {
      const auto r = law.step(states[i], bonds[i], kin[i]);
      states[i] = r.state;
      cpu[i] = r.loads;
    }
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double scale = bondlaw::norm(cpu[i].force) + 1e-30;
    worst = std::fmax(worst, bondlaw::norm(gpu[i].force - cpu[i].force) / scale);
  }
  std::printf("GPU vs CPU, %d contacts x %d steps: worst relative force difference %.3g\n", n, steps, worst);
  return worst < 1e-12 ? 0 : 1;
}
