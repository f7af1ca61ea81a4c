// Device compilation of the per-step code: a kernel steps an array of
// contacts with ContactLaw::step_in_place. Built by nvcc when CUDA is found.
// Where a GPU is present the test also runs the kernel, compares its loads
// with the CPU's scalar step (4096 contacts, 100 steps), and reports contacts
// per second against the CPU batched path on one core (2^20 contacts, 20
// steps); otherwise it reports that it only compiled.
#include <cmath>
#include <cstdio>
#include <vector>

#include "scene.hpp"

using namespace cuda_test;

__global__ void step_contacts(Law law, State* states, const Bond* bonds, const Kinematics* kinematics, Loads* loads,
                              int count) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= count) return;
  law.step_in_place(states[i], bonds[i], kinematics[i], loads[i]);  // the CPU reference below uses step()
}

namespace {

bool ok(cudaError_t status, const char* what) {
  if (status == cudaSuccess) return true;
  std::printf("CUDA error in %s: %s\n", what, cudaGetErrorString(status));
  return false;
}

// A scene's arrays on the device.
struct DeviceScene {
  int count = 0;
  State* states = nullptr;
  Bond* bonds = nullptr;
  Kinematics* kinematics = nullptr;
  Loads* loads = nullptr;

  DeviceScene() = default;
  DeviceScene(const DeviceScene&) = delete;
  DeviceScene& operator=(const DeviceScene&) = delete;
  ~DeviceScene() {
    cudaFree(states);
    cudaFree(bonds);
    cudaFree(kinematics);
    cudaFree(loads);
  }

  bool upload(const Scene& s) {
    count = int(s.states.size());
    const std::size_t n = s.states.size();
    return ok(cudaMalloc(&states, n * sizeof(State)), "cudaMalloc") &&
           ok(cudaMalloc(&bonds, n * sizeof(Bond)), "cudaMalloc") &&
           ok(cudaMalloc(&kinematics, n * sizeof(Kinematics)), "cudaMalloc") &&
           ok(cudaMalloc(&loads, n * sizeof(Loads)), "cudaMalloc") &&
           ok(cudaMemcpy(states, s.states.data(), n * sizeof(State), cudaMemcpyHostToDevice), "cudaMemcpy") &&
           ok(cudaMemcpy(bonds, s.bonds.data(), n * sizeof(Bond), cudaMemcpyHostToDevice), "cudaMemcpy") &&
           ok(cudaMemcpy(kinematics, s.kinematics.data(), n * sizeof(Kinematics), cudaMemcpyHostToDevice),
              "cudaMemcpy");
  }

  // Launches `steps` steps of every contact (asynchronous).
  bool launch(const Law& law, int steps) {
    for (int s = 0; s < steps; ++s)
      step_contacts<<<(count + 255) / 256, 256>>>(law, states, bonds, kinematics, loads, count);
    return ok(cudaGetLastError(), "kernel launch");
  }
};

}  // namespace

int main() {
  const Law law;
  int devices = 0;
  if (cudaGetDeviceCount(&devices) != cudaSuccess || devices == 0) {
    std::printf("compiled for the device; no GPU here, kernel not run\n");
    return 0;
  }
  cudaDeviceProp properties{};
  if (!ok(cudaGetDeviceProperties(&properties, 0), "cudaGetDeviceProperties")) return 1;

  // Results: the GPU's loads against the CPU's scalar step.
  const int n = 4096, steps = 100;
  Scene scene = make_scene(law, n);
  DeviceScene device;
  if (!device.upload(scene) || !device.launch(law, steps) || !ok(cudaDeviceSynchronize(), "kernel")) return 1;
  std::vector<Loads> gpu(static_cast<std::size_t>(n)), cpu(static_cast<std::size_t>(n));
  if (!ok(cudaMemcpy(gpu.data(), device.loads, gpu.size() * sizeof(Loads), cudaMemcpyDeviceToHost), "cudaMemcpy"))
    return 1;
  for (int s = 0; s < steps; ++s)
    for (std::size_t i = 0; i < cpu.size(); ++i) {
      const auto r = law.step(scene.states[i], scene.bonds[i], scene.kinematics[i]);
      scene.states[i] = r.state;
      cpu[i] = r.loads;
    }
  double worst = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    worst = std::fmax(worst, bondlaw::norm(gpu[i].force - cpu[i].force) / (bondlaw::norm(cpu[i].force) + 1e-30));
    worst = std::fmax(worst, bondlaw::norm(gpu[i].moment - cpu[i].moment) / (bondlaw::norm(cpu[i].moment) + 1e-30));
  }
  std::printf("%s: GPU vs CPU, %d contacts x %d steps: worst relative difference of forces and moments %.3g\n",
              properties.name, n, steps, worst);

  // Speed: the kernel against the CPU's batched path.
  const int timed_contacts = 1 << 20, timed_steps = 20;
  DeviceScene timed;
  if (!timed.upload(make_scene(law, timed_contacts)) || !timed.launch(law, 1) ||
      !ok(cudaDeviceSynchronize(), "kernel"))
    return 1;
  cudaEvent_t begin{}, end{};
  float milliseconds = 0;
  if (!ok(cudaEventCreate(&begin), "cudaEventCreate") || !ok(cudaEventCreate(&end), "cudaEventCreate") ||
      !ok(cudaEventRecord(begin), "cudaEventRecord") || !timed.launch(law, timed_steps) ||
      !ok(cudaEventRecord(end), "cudaEventRecord") || !ok(cudaEventSynchronize(end), "kernel") ||
      !ok(cudaEventElapsedTime(&milliseconds, begin, end), "cudaEventElapsedTime"))
    return 1;
  const double gpu_rate = double(timed_contacts) * timed_steps / (1e-3 * milliseconds);
  const double cpu_rate = cpu_batch_contacts_per_second(timed_contacts, timed_steps);
  std::printf("%d contacts x %d steps: GPU %.3g contacts/s (%.2f ns each), CPU batched path on one core %.3g "
              "contacts/s (%.2f ns): GPU / CPU = %.1f\n",
              timed_contacts, timed_steps, gpu_rate, 1e9 / gpu_rate, cpu_rate, 1e9 / cpu_rate, gpu_rate / cpu_rate);
  return worst < 1e-12 ? 0 : 1;
}
