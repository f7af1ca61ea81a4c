// Steps one benchmark scene a given number of times, for instruction counts
// under valgrind --tool=callgrind (repeatable where timings are not):
//   step_instructions CASE FEATURES SCALAR CONTACTS SWEEPS
// CASE: unbonded_sliding | parallel_intact | serial_intact; FEATURES: full | minimal | unbonded_only |
// bond_share (the full model's step_bond_in_place, the bond's share only);
// SCALAR: double | float. Instructions per contact-step = (Ir(SWEEPS) - Ir(0)) / (CONTACTS * SWEEPS).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scenes.hpp"

namespace {

template <class T, bondlaw::Features F, bool BondOnly = false>
int run(scenes::Case c, std::size_t contacts, int sweeps) {
  scenes::Scene<T, F> scene(c, contacts);
  std::vector<bondlaw::ContactLoads<T>> loads(contacts);
  std::size_t breaks = 0;
  for (int s = 0; s < sweeps; ++s) breaks += scenes::scalar_sweep<T, F, BondOnly>(scene, loads, s & 1);
  std::printf("%zu contacts x %d sweeps, %zu breakages, checksum %.6g\n", contacts, sweeps, breaks,
              static_cast<double>(loads[contacts / 2].force.x));
  return breaks ? 1 : 0;
}

template <class T>
int dispatch(scenes::Case c, const std::string& features, std::size_t contacts, int sweeps) {
  if (features == "full") return run<T, bondlaw::full_model>(c, contacts, sweeps);
  if (features == "bond_share" && c != scenes::Case::unbonded_sliding)
    return run<T, bondlaw::full_model, true>(c, contacts, sweeps);
  if (features == "unbonded_only") return run<T, bondlaw::unbonded_only>(c, contacts, sweeps);
  if (features == "minimal") {
    if (c == scenes::Case::unbonded_sliding) return run<T, scenes::unbonded_minimal>(c, contacts, sweeps);
    if (c == scenes::Case::parallel_intact) return run<T, scenes::parallel_minimal>(c, contacts, sweeps);
    return run<T, bondlaw::minimal_bonded>(c, contacts, sweeps);
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s CASE FEATURES SCALAR CONTACTS SWEEPS\n", argv[0]);
    return 2;
  }
  const std::string name = argv[1];
  const scenes::Case c = name == "unbonded_sliding" ? scenes::Case::unbonded_sliding
                         : name == "parallel_intact" ? scenes::Case::parallel_intact
                                                     : scenes::Case::serial_intact;
  const std::size_t contacts = std::strtoul(argv[4], nullptr, 10);
  const int sweeps = std::atoi(argv[5]);
  return std::string(argv[3]) == "float" ? dispatch<float>(c, argv[2], contacts, sweeps)
                                         : dispatch<double>(c, argv[2], contacts, sweeps);
}
