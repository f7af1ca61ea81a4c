// Per-contact cost of the step: step/<path>/<case>/<features>/<scalar>/<contacts>.
//   path:     scalar (ContactLaw::step over arrays of structs) or batched (step_batch over SoA)
//   case:     unbonded_sliding (slider active), parallel_intact, serial_intact
//   features: full (the paper's model) or minimal (the cheapest set that runs the case);
//             unbonded_only is also measured for the unbonded case
// step_bond/<path>/<case>/full/<scalar>/<contacts>: the bond's share only
// (step_bond_in_place, step_batch_bonds), for hosts with their own contact model.
// Each iteration steps every contact once. States, bond constants and loads
// are per contact (1e6: out of cache, as in a host); kinematics come from an
// in-cache pool of 1024 records (a host derives them from particle arrays),
// with the motion reversed every other iteration so that loads stay bounded.
#include <benchmark/benchmark.h>

#include <bondlaw/bondlaw.hpp>
#include <string>
#include <vector>

#include "scenes.hpp"

namespace {

using bondlaw::Features;
using scenes::Case;
using scenes::Scene;
using scenes::pool_size;

template <class T, Features F, bool BondOnly = false>
void scalar_path(benchmark::State& bm, Case c) {
  const std::size_t n = static_cast<std::size_t>(bm.range(0));
  Scene<T, F> scene(c, n);
  std::vector<bondlaw::ContactLoads<T>> loads(n);
  const bool bonded = !scene.bonds.empty();
  std::size_t breaks = 0, iteration = 0;
  for (auto _ : bm) {
    breaks += scenes::scalar_sweep<T, F, BondOnly>(scene, loads, iteration++ & 1);
    benchmark::ClobberMemory();
  }
  if (breaks) bm.SkipWithError("a bond broke: the benchmark must stay intact");
  bm.SetItemsProcessed(static_cast<std::int64_t>(bm.iterations() * n));
  bm.counters["state_bytes"] = double(sizeof(typename Scene<T, F>::Law::State));
  bm.counters["bond_bytes"] = bonded ? double(sizeof(typename Scene<T, F>::Law::Bond)) : 0.0;
  bm.counters["scalar_pass_share"] = 1.0;
}

template <class T, Features F, bool BondOnly = false>
void batched_path(benchmark::State& bm, Case c) {
  const std::size_t n = static_cast<std::size_t>(bm.range(0));
  Scene<T, F> scene(c, n);
  bondlaw::ContactArrays<T, F> contacts(n);
  for (std::size_t i = 0; i < n; ++i) {
    contacts.set_state(i, scene.states[i]);
    if constexpr (F.bonds)
      if (!scene.bonds.empty()) contacts.set_bond(i, scene.bonds[i]);
  }
  bondlaw::KinematicsArrays<T> forward(pool_size), backward(pool_size);
  for (std::size_t j = 0; j < pool_size; ++j) {
    forward.set(j, scene.forward[j]);
    backward.set(j, scene.backward[j]);
  }
  bondlaw::LoadArrays<T> loads(n);
  std::vector<std::uint8_t> flags(n);
  const auto view = contacts.view();
  const auto loads_view = loads.view();
  std::size_t slow = 0, iteration = 0;
  for (auto _ : bm) {
    const auto k = ((iteration++ & 1) ? backward : forward).view();
    // The in-cache kinematics pool serves each run of pool_size contacts.
    for (std::size_t begin = 0; begin < n; begin += pool_size) {
      const std::size_t count = std::min(pool_size, n - begin);
      const auto contacts_now = view.slice(begin, count);
      const auto k_now = k.slice(0, count);
      const auto loads_now = loads_view.slice(begin, count);
      if constexpr (BondOnly)
        slow += bondlaw::step_batch_bonds(scene.law, contacts_now, k_now, loads_now, flags.data() + begin);
      else
        slow += bondlaw::step_batch(scene.law, contacts_now, k_now, loads_now, flags.data() + begin);
    }
    benchmark::ClobberMemory();
  }
  bm.SetItemsProcessed(static_cast<std::int64_t>(bm.iterations() * n));
  bm.counters["scalar_pass_share"] = double(slow) / double(bm.iterations() * n);
  bm.counters["state_bytes"] = double(sizeof(typename Scene<T, F>::Law::State));
  bm.counters["bond_bytes"] = scene.bonds.empty() ? 0.0 : double(sizeof(typename Scene<T, F>::Law::Bond));
}

template <class T>
const char* scalar_name() {
  return sizeof(T) == 8 ? "double" : "float";
}

template <class T, Features F, bool BondOnly = false>
void register_case(Case c, const char* case_name, const char* features_name) {
  for (const std::string path : {"scalar", "batched"}) {
    const std::string name = std::string(BondOnly ? "step_bond/" : "step/") + path + "/" + case_name + "/" +
                             features_name + "/" + scalar_name<T>();
    auto* b = path == "scalar" ? benchmark::RegisterBenchmark(
                                     name.c_str(), [c](benchmark::State& s) { scalar_path<T, F, BondOnly>(s, c); })
                               : benchmark::RegisterBenchmark(
                                     name.c_str(), [c](benchmark::State& s) { batched_path<T, F, BondOnly>(s, c); });
    b->Arg(1000)->Arg(1000000)->Unit(benchmark::kNanosecond);
  }
}

template <class T>
void register_all() {
  register_case<T, bondlaw::full_model>(Case::unbonded_sliding, "unbonded_sliding", "full");
  register_case<T, bondlaw::full_model_with_energy>(Case::unbonded_sliding, "unbonded_sliding", "energy");
  register_case<T, scenes::unbonded_minimal>(Case::unbonded_sliding, "unbonded_sliding", "minimal");
  register_case<T, bondlaw::unbonded_only>(Case::unbonded_sliding, "unbonded_sliding", "unbonded_only");
  register_case<T, bondlaw::full_model>(Case::parallel_intact, "parallel_intact", "full");
  register_case<T, bondlaw::full_model_with_energy>(Case::parallel_intact, "parallel_intact", "energy");
  register_case<T, scenes::parallel_minimal>(Case::parallel_intact, "parallel_intact", "minimal");
  register_case<T, bondlaw::full_model>(Case::serial_intact, "serial_intact", "full");
  register_case<T, bondlaw::minimal_bonded>(Case::serial_intact, "serial_intact", "minimal");
  register_case<T, bondlaw::full_model, true>(Case::parallel_intact, "parallel_intact", "full");
  register_case<T, bondlaw::full_model, true>(Case::serial_intact, "serial_intact", "full");
}

const bool registered = [] {
  register_all<double>();
  register_all<float>();
  return true;
}();

}  // namespace
