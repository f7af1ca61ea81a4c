// One-off and per-step costs of the formulas: building one bond (all constants
// from geometry and material) and one failure check, in float and double.
#include <benchmark/benchmark.h>

#include <bondlaw/bondlaw.hpp>
#include <random>
#include <vector>

namespace {

template <class T>
struct BondInputs {
  std::vector<T> Db, Hb;
  explicit BondInputs(std::size_t count) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> beta(0.09, 0.49), gap(0.0, 0.1);
    for (std::size_t i = 0; i < count; ++i) {
      Db.push_back(T(beta(rng) * 2e-4));
      Hb.push_back(i % 2 ? T(0) : T(gap(rng)) * Db.back());
    }
  }
};

template <class T>
void build_bond(benchmark::State& state) {
  const bondlaw::ParticleParameters<T> particle;
  const bondlaw::BondMaterial<T> material;
  const bondlaw::FailureFit<T> fit;
  const BondInputs<T> in(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    auto b = bondlaw::make_bond_constants<T>(T(1e-4), T(1e-4), in.Db[i], in.Hb[i], particle, material, fit);
    benchmark::DoNotOptimize(b);
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Loads spread over a realistic range: `load_scale` 0.3 keeps every bond far
// from failure (the fast path), 1.5 puts most of them near or past it (exact path).
template <class T, bool exact>
void failure_check(benchmark::State& state, double load_scale) {
  const bondlaw::FailureFit<T> fit;
  const bondlaw::BondStrength<T> s{T(0.38), T(0.018), T(1) / T(0.398), T(2) / (T(0.398) * T(5.8e-5))};
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> fn(0.05, 0.95), u(0.0, 1.0);
  struct Load { T Fn, Fs2, Mr2, Mt2; };
  std::vector<Load> loads;
  for (int i = 0; i < 1024; ++i) {
    const double Fn = fn(rng) * 0.398 - 0.018;
    const double fs = load_scale * u(rng) * 0.1 * 0.398, fr = load_scale * u(rng) * 0.06 * 0.398 * 2.9e-5;
    loads.push_back({T(Fn), T(fs * fs), T(fr * fr), T(fr * fr * 0.25)});
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const Load& l = loads[i];
    auto r = exact ? bondlaw::evaluate_failure(fit, s, l.Fn, l.Fs2, l.Mr2, l.Mt2)
                   : bondlaw::check_failure(fit, s, l.Fn, l.Fs2, l.Mr2, l.Mt2);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

BENCHMARK_TEMPLATE(build_bond, double)->Name("formulas/build_bond/double");
BENCHMARK_TEMPLATE(build_bond, float)->Name("formulas/build_bond/float");
// Google Benchmark's macros take plain names: one alias per variant.
void check_far_double(benchmark::State& s) { failure_check<double, false>(s, 0.3); }
void check_far_float(benchmark::State& s) { failure_check<float, false>(s, 0.3); }
void check_near_double(benchmark::State& s) { failure_check<double, false>(s, 1.5); }
void check_near_float(benchmark::State& s) { failure_check<float, false>(s, 1.5); }
void exact_far_double(benchmark::State& s) { failure_check<double, true>(s, 0.3); }
void exact_far_float(benchmark::State& s) { failure_check<float, true>(s, 0.3); }
BENCHMARK(check_far_double)->Name("formulas/check_failure/far/double");
BENCHMARK(check_far_float)->Name("formulas/check_failure/far/float");
BENCHMARK(check_near_double)->Name("formulas/check_failure/near/double");
BENCHMARK(check_near_float)->Name("formulas/check_failure/near/float");
BENCHMARK(exact_far_double)->Name("formulas/evaluate_failure/far/double");
BENCHMARK(exact_far_float)->Name("formulas/evaluate_failure/far/float");
