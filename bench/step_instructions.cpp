// Steps one benchmark scene a given number of times, for instruction counts
// under valgrind --tool=callgrind (repeatable where timings are not):
//   step_instructions --case CASE --features FEATURES --scalar SCALAR --contacts N --sweeps N
// CASE: unbonded_sliding | parallel_intact | serial_intact; FEATURES: full | minimal | unbonded_only |
// bond_share (the full model's step_bond_in_place, the bond's share only);
// SCALAR: double | float. Instructions per contact-step = (Ir(SWEEPS) - Ir(0)) / (CONTACTS * SWEEPS).
#include <cstdio>
#include <string>

#include "cli/options.hpp"
#include "cli/output.hpp"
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
  if (features == "energy") return run<T, bondlaw::full_model_with_energy>(c, contacts, sweeps);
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
  return cli::run_program("step_instructions", [&] {
    std::string name, features, scalar = "double";
    long long contacts = 0, sweeps = 0;
    cli::OptionParser p("step_instructions",
                        "Steps a benchmark scene SWEEPS times (for valgrind --tool=callgrind); instructions per "
                        "contact-step = (Ir(SWEEPS) - Ir(0)) / (CONTACTS SWEEPS).");
    p.choice("--case", name, "scene", {"unbonded_sliding", "parallel_intact", "serial_intact"})
        .choice("--features", features,
                "feature set (bond_share: full model, the bond's share only; energy: full model with energy accounting)",
                {"full", "energy", "minimal", "unbonded_only", "bond_share"})
        .choice("--scalar", scalar, "number type", {"double", "float"})
        .integer("--contacts", contacts, "", "contacts in the scene", 1LL, 100000000LL)
        .integer("--sweeps", sweeps, "", "sweeps over the scene", 0LL, 1000000LL);
    if (!p.parse(argc, argv)) return 0;
    if (name.empty() || features.empty() || contacts == 0) throw cli::UsageError("--case, --features and --contacts are required");
    const scenes::Case c = name == "unbonded_sliding" ? scenes::Case::unbonded_sliding
                           : name == "parallel_intact" ? scenes::Case::parallel_intact
                                                       : scenes::Case::serial_intact;
    const int status = scalar == "float" ? dispatch<float>(c, features, std::size_t(contacts), int(sweeps))
                                         : dispatch<double>(c, features, std::size_t(contacts), int(sweeps));
    if (status == 2) throw cli::UsageError("--features " + features + " has no " + name + " scene");
    return status;
  });
}
