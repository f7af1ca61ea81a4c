// A neighbour-list rebuild of the SoA storage: storage/<method>/<contacts>.
// 10 % of the contacts leave, as many new ones arrive, and the host reorders
// its pairs (a shuffle of 64-contact blocks, as a cell-list sort moves
// them). gather: ContactArrays::gather, the whole rebuild in one pass;
// in_place: ContactArrays::erase_swap, push_back and permute; copy_out:
// the host's way before them, every state and bond copied out to its own
// array of structs, rebuilt there and copied back. Time per contact kept.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <bondlaw/bondlaw.hpp>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

namespace {

using Arrays = bondlaw::ContactArrays<double>;

struct Rebuild {
  std::vector<std::size_t> leaving;  // descending, so erase_swap never moves one still to erase
  std::vector<std::size_t> order;    // the new order, a permutation of the kept and new contacts
};

Rebuild make_rebuild(std::size_t n) {
  std::mt19937_64 rng(7);
  Rebuild r;
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  std::shuffle(all.begin(), all.end(), rng);
  r.leaving.assign(all.begin(), all.begin() + std::ptrdiff_t(n / 10));
  std::sort(r.leaving.rbegin(), r.leaving.rend());
  std::vector<std::size_t> blocks((n + 63) / 64);
  std::iota(blocks.begin(), blocks.end(), 0);
  std::shuffle(blocks.begin(), blocks.end(), rng);
  for (const std::size_t b : blocks)
    for (std::size_t i = b * 64; i < std::min(n, b * 64 + 64); ++i) r.order.push_back(i);
  return r;
}

Arrays filled(std::size_t n) {
  Arrays a(n);
  const bondlaw::ContactLaw<double> law;
  const auto bond = law.make_bond(1e-4, 1e-4, 5.8e-5, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    auto s = law.form_bond({}, bond, 1e-7);
    s.shear_force = {double(i), 0, 0};
    a.set_state(i, s);
    a.set_bond(i, bond);
  }
  return a;
}

void in_place(benchmark::State& bm) {
  const std::size_t n = std::size_t(bm.range(0));
  const Rebuild r = make_rebuild(n);
  Arrays a = filled(n);
  const auto fresh_state = a.state(0);
  const auto fresh_bond = a.bond(0);
  for (auto _ : bm) {
    for (const std::size_t i : r.leaving) a.erase_swap(i);
    for (std::size_t k = 0; k < r.leaving.size(); ++k) a.push_back(fresh_state, fresh_bond);
    a.permute(r.order);
    benchmark::ClobberMemory();
  }
  bm.SetItemsProcessed(std::int64_t(bm.iterations()) * std::int64_t(n));
}

void gather(benchmark::State& bm) {
  const std::size_t n = std::size_t(bm.range(0));
  const Rebuild r = make_rebuild(n);
  Arrays a = filled(n);
  // from[i]: the old contact at the new place i, fresh where one left.
  std::vector<std::size_t> from = r.order;
  std::vector<bool> left(n, false);
  for (const std::size_t i : r.leaving) left[i] = true;
  for (std::size_t& k : from)
    if (left[k]) k = Arrays::fresh;
  for (auto _ : bm) {
    a.gather(from);
    benchmark::ClobberMemory();
  }
  bm.SetItemsProcessed(std::int64_t(bm.iterations()) * std::int64_t(n));
}

void copy_out(benchmark::State& bm) {
  const std::size_t n = std::size_t(bm.range(0));
  const Rebuild r = make_rebuild(n);
  Arrays a = filled(n);
  using Record = std::pair<bondlaw::ContactState<double>, bondlaw::BondConstants<double>>;
  std::vector<Record> records(n), rebuilt(n);
  const Record fresh{a.state(0), a.bond(0)};
  for (auto _ : bm) {
    for (std::size_t i = 0; i < n; ++i) records[i] = {a.state(i), a.bond(i)};
    for (const std::size_t i : r.leaving) {
      records[i] = records.back();
      records.pop_back();
    }
    records.resize(n, fresh);
    for (std::size_t i = 0; i < n; ++i) rebuilt[i] = records[r.order[i]];
    for (std::size_t i = 0; i < n; ++i) {
      a.set_state(i, rebuilt[i].first);
      a.set_bond(i, rebuilt[i].second);
    }
    benchmark::ClobberMemory();
  }
  bm.SetItemsProcessed(std::int64_t(bm.iterations()) * std::int64_t(n));
}

}  // namespace

BENCHMARK(gather)->Name("storage/gather")->Arg(1000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(in_place)->Name("storage/in_place")->Arg(1000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(copy_out)->Name("storage/copy_out")->Arg(1000)->Arg(1000000)->Unit(benchmark::kMillisecond);
