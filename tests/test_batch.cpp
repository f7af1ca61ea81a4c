// The batched path equals the scalar step (batch_equality.hpp) for the
// named feature sets, and its storage; test_batch_features.cpp covers every
// feature set the library admits.
#include <doctest/doctest.h>

#include <algorithm>
#include <bondlaw/bondlaw.hpp>
#include <cstdint>
#include <vector>

#include "batch_equality.hpp"
#include "test_support.hpp"

TEST_CASE_TEMPLATE("batched path equals the scalar step, full model", T, float, double) {
  batch_test::compare_paths<T, bondlaw::full_model>();
}

TEST_CASE_TEMPLATE("batched path equals the scalar step, minimal bonded and unbonded-only models", T, float, double) {
  batch_test::compare_paths<T, bondlaw::minimal_bonded>();
  batch_test::compare_paths<T, bondlaw::unbonded_only>();
}

TEST_CASE_TEMPLATE("bond-only batched path equals step_bond, full and minimal bonded models", T, float, double) {
  batch_test::compare_paths<T, bondlaw::full_model, true>();
  batch_test::compare_paths<T, bondlaw::minimal_bonded, true>();
}

TEST_CASE("a state field left out of the comparison is found: the table lists every member") {
  // Two states differing in one field each: the comparison names exactly that field.
  using State = bondlaw::ContactState<double>;
  int fields = 0;
  bondlaw::for_each_state_field([&](const char*, const auto&) { ++fields; }, State{});
  CHECK(fields == 11);
  State a{}, b{};
  b.bond_twisting_moment = 1e-9;
  CHECK(batch_test::differing_fields(a, b) == "bond_twisting_moment");
  b = a;
  b.initial_contact_radius = 1e-5;
  CHECK(batch_test::differing_fields(a, b) == "initial_contact_radius");
  b = a;
  b.bond = bondlaw::BondKind::serial;
  CHECK(batch_test::differing_fields(a, b) == "bond");
  // sizeof: the struct holds what the table lists, nothing else (Vec3: 3 numbers).
  CHECK(sizeof(State) == (3 + 3 + 1 + 3 + 3 + 1 + 1 + 1 + 3 + 1 + 1) * sizeof(double));
  CHECK(sizeof(bondlaw::ContactState<double, bondlaw::unbonded_only>) == 7 * sizeof(double));
}

// The owning SoA storage: every enabled column its own zeroed range in one
// buffer; large columns one cache line apart along the 4 KiB page, so that
// the streams of a batch do not alias in L1 (docs/performance.md); disabled
// columns null; copies independent.
TEST_CASE_TEMPLATE("SoA storage: separate zeroed columns, staggered along the page", T, float, double) {
  const std::size_t n = 100000;  // 400-800 kB per column: large
  bondlaw::ContactArrays<T, bondlaw::full_model> contacts(n);
  bondlaw::LoadArrays<T> loads(n);
  bondlaw::KinematicsArrays<T> kinematics(n);
  const auto c = contacts.view();
  const auto l = loads.view();
  const auto k = kinematics.view();
  const auto& s = c.states;
  const auto& b = c.bonds;
  std::vector<const T*> columns = {s.shear_force[0], s.shear_force[1], s.shear_force[2], s.rolling_moment[0],
                                   s.twisting_moment, s.bond_shear_force[2], s.reference_overlap, s.slip,
                                   s.initial_contact_radius, b.normal_stiffness, b.strength[3], b.radius,
                                   l.force[0], l.moment[2], l.normal_force, k.normal[0], k.overlap, k.radius2};
  for (const T* column : columns) {
    REQUIRE(column != nullptr);
    CHECK(reinterpret_cast<std::uintptr_t>(column) % 64 == 0);
    for (std::size_t i = 0; i < n; i += 997) CHECK(column[i] == T(0));
  }
  // Line along the page: consecutive columns of a class one line apart.
  const auto line_of = [](const T* p) { return reinterpret_cast<std::uintptr_t>(p) % 4096 / 64; };
  CHECK((line_of(s.shear_force[1]) - line_of(s.shear_force[0])) % 64 == 1);
  CHECK((line_of(s.shear_force[2]) - line_of(s.shear_force[1])) % 64 == 1);
  CHECK((line_of(l.force[1]) - line_of(l.force[0])) % 64 == 1);
  CHECK((line_of(k.normal[1]) - line_of(k.normal[0])) % 64 == 1);
  // Columns do not overlap: writing one leaves its neighbours as they were.
  s.shear_force[1][n - 1] = T(7);
  s.shear_force[1][0] = T(5);
  CHECK(s.shear_force[0][n - 1] == T(0));
  CHECK(s.shear_force[2][0] == T(0));
  CHECK(std::uintptr_t(s.shear_force[1] + n) <= std::uintptr_t(s.shear_force[2]));
  // Copies own their storage.
  bondlaw::ContactArrays<T, bondlaw::full_model> copy = contacts;
  copy.view().states.shear_force[1][0] = T(9);
  CHECK(s.shear_force[1][0] == T(5));
  CHECK(copy.view().states.shear_force[1][n - 1] == T(7));
  // A disabled feature allocates nothing.
  bondlaw::ContactArrays<T, bondlaw::unbonded_only> unbonded(n);
  CHECK(unbonded.view().states.bond_shear_force[0] == nullptr);
  CHECK(unbonded.view().bonds.normal_stiffness == nullptr);
  CHECK(unbonded.view().states.shear_force[0] != nullptr);
  // Small columns: packed, an odd number of lines apart (no page per column).
  bondlaw::ContactArrays<T, bondlaw::full_model> small(10);
  CHECK(std::uintptr_t(small.view().states.shear_force[1]) - std::uintptr_t(small.view().states.shear_force[0]) ==
        (((10 * sizeof(T) + 63) / 64) | 1) * 64);
  // A block of 256 contacts (a whole number of lines, 32 for double): every
  // column of the block on a line of its own along the page.
  for (const std::size_t count : {std::size_t(256), std::size_t(512), std::size_t(1000), std::size_t(100000)}) {
    bondlaw::ContactArrays<T, bondlaw::full_model> block(count);
    const auto v = block.view();
    const auto& bs = v.states;
    const T* block_columns[] = {bs.shear_force[0], bs.shear_force[1], bs.shear_force[2], bs.rolling_moment[0],
                                bs.rolling_moment[1], bs.rolling_moment[2], bs.twisting_moment,
                                bs.bond_shear_force[0], bs.bond_shear_force[1], bs.bond_shear_force[2],
                                bs.reference_overlap, bs.slip, v.bonds.normal_stiffness, v.bonds.strength[3]};
    std::vector<std::uintptr_t> lines;
    for (const T* column : block_columns) lines.push_back(line_of(column));
    std::sort(lines.begin(), lines.end());
    INFO("count = ", count);
    CHECK(std::adjacent_find(lines.begin(), lines.end()) == lines.end());
  }
}

namespace {

// A state and bond constants whose every number says which contact and field it is.
template <class T, bondlaw::Features F>
struct Distinct {
  template <class V>
  static void fill(V& v, std::size_t contact, int& field) {
    const T base = T(contact) + T(field++) / T(64);
    if constexpr (std::is_same_v<V, T>) {
      v = base;
    } else if constexpr (std::is_same_v<V, bondlaw::Vec3<T>>) {
      v = {base, base + T(1) / T(256), base + T(2) / T(256)};
    } else if constexpr (std::is_same_v<V, bondlaw::BondKind>) {
      v = bondlaw::BondKind(1 + contact % 2);
    } else if constexpr (std::is_same_v<V, bool>) {
      v = contact % 3 != 0;
    } else {  // BondStrength
      v = {base, base + T(0.25), base + T(0.5), base + T(0.75)};
    }
  }
  static bondlaw::ContactState<T, F> state(std::size_t contact) {
    bondlaw::ContactState<T, F> s{};
    int field = 0;
    bondlaw::for_each_state_field([&](const char*, auto& v) { fill(v, contact, field); }, s);
    return s;
  }
  static bondlaw::BondConstants<T, F> bond(std::size_t contact) {
    bondlaw::BondConstants<T, F> b{};
    int field = 0;
    bondlaw::for_each_bond_field([&](const char*, auto& v) { fill(v, contact, field); }, b);
    return b;
  }
};

template <class T, bondlaw::Features F>
bool holds(const bondlaw::ContactArrays<T, F>& a, std::size_t i, std::size_t contact) {
  bool same = a.state(i) == Distinct<T, F>::state(contact);
  if constexpr (F.bonds) same = same && a.bond(i) == Distinct<T, F>::bond(contact);
  return same;
}

template <class T, bondlaw::Features F>
void check_storage_operations() {
  using Arrays = bondlaw::ContactArrays<T, F>;
  using D = Distinct<T, F>;
  const auto fill = [](Arrays& a, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (F.bonds) a.push_back(D::state(i), D::bond(i));
      else a.push_back(D::state(i));
    }
  };
  // push_back grows (several reallocations) and keeps every contact.
  Arrays a;
  fill(a, 1000);
  REQUIRE(a.size() == 1000);
  CHECK(a.capacity() >= 1000);
  for (std::size_t i = 0; i < 1000; ++i) REQUIRE(holds(a, i, i));
  // resize keeps the first contacts, the new ones are fresh (zero) contacts.
  a.resize(2500);
  for (std::size_t i = 0; i < 1000; i += 7) CHECK(holds(a, i, i));
  for (std::size_t i = 1000; i < 2500; i += 13) CHECK(a.state(i) == bondlaw::ContactState<T, F>{});
  a.resize(600);
  a.resize(700);  // shrunk then grown within the capacity: 600..699 zero again
  CHECK(holds(a, 599, 599));
  CHECK(a.state(650) == bondlaw::ContactState<T, F>{});
  a.resize(600);
  // erase_swap: the last moves into the hole.
  a.erase_swap(10);
  CHECK(a.size() == 599);
  CHECK(holds(a, 10, 599));
  CHECK(holds(a, 11, 11));
  // erase keeping the order.
  a.erase(20, 30);
  CHECK(a.size() == 589);
  CHECK(holds(a, 19, 19));
  CHECK(holds(a, 20, 30));
  CHECK(holds(a, 588, 598));
  a.erase(0);
  CHECK(holds(a, 0, 1));
  CHECK_THROWS_AS(a.erase(5, 4), std::out_of_range);
  CHECK_THROWS_AS(a.erase(a.size()), std::out_of_range);
  CHECK_THROWS_AS(a.erase_swap(a.size()), std::out_of_range);
  // permute: contact i becomes the one at order[i].
  Arrays p;
  fill(p, 300);
  std::vector<std::size_t> order(300);
  for (std::size_t i = 0; i < 300; ++i) order[i] = (i * 7 + 3) % 300;  // 7 and 300 coprime: a permutation
  p.permute(order);
  for (std::size_t i = 0; i < 300; ++i) REQUIRE(holds(p, i, order[i]));
  p.swap_contacts(0, 299);
  CHECK(holds(p, 0, order[299]));
  CHECK(holds(p, 299, order[0]));
  order[5] = order[6];
  CHECK_THROWS_WITH_AS(p.permute(order), doctest::Contains("repeated"), std::invalid_argument);
  order.pop_back();
  CHECK_THROWS_WITH_AS(p.permute(order), doctest::Contains("299 entries"), std::invalid_argument);
  // gather: the storage after a rebuild in one pass (kept, dropped, fresh, reordered).
  const std::size_t fresh = Arrays::fresh;
  Arrays g;
  fill(g, 100);
  g.gather({42, fresh, 7, 99, fresh, 0});
  CHECK(g.size() == 6);
  CHECK(holds(g, 0, 42));
  CHECK(g.state(1) == bondlaw::ContactState<T, F>{});
  CHECK(holds(g, 2, 7));
  CHECK(holds(g, 3, 99));
  CHECK(holds(g, 5, 0));
  CHECK_THROWS_WITH_AS(g.gather({1, 1}), doctest::Contains("repeated"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(g.gather({6}), doctest::Contains("not within [0, 6)"), std::invalid_argument);
  CHECK(holds(g, 0, 42));  // a refused gather changes nothing
  Arrays empty;
  empty.gather({fresh, fresh});
  CHECK(empty.size() == 2);
  CHECK(empty.state(1) == bondlaw::ContactState<T, F>{});
  // The view after all this still steps: its columns are the storage's.
  const auto v = p.view();
  CHECK(v.size == 300);
  CHECK(v.state(42) == p.state(42));
  p.clear();
  CHECK(p.size() == 0);
  CHECK(p.capacity() >= 300);
}

}  // namespace

TEST_CASE_TEMPLATE("SoA storage follows a neighbour list: grow, append, erase, permute", T, float, double) {
  check_storage_operations<T, bondlaw::full_model>();
  check_storage_operations<T, bondlaw::full_model_with_energy>();
  check_storage_operations<T, bondlaw::unbonded_only>();
  check_storage_operations<T, bondlaw::minimal_bonded>();
}

// A host with no contacts yet (a sample without bonds in LAMMPS: bond_style
// bondlaw's copy of an empty bond list) views and steps empty storage.
TEST_CASE_TEMPLATE("empty storage, never sized: views of null columns, a batch of none", T, float, double) {
  bondlaw::ContactArrays<T, bondlaw::full_model_with_energy> contacts;
  bondlaw::LoadArrays<T> loads;
  bondlaw::KinematicsArrays<T> kinematics;
  const auto c = contacts.view();
  CHECK(c.size == 0);
  CHECK(c.states.shear_force[0] == nullptr);
  CHECK(c.bonds.normal_stiffness == nullptr);
  CHECK(loads.view().force[0] == nullptr);
  CHECK(kinematics.view().overlap == nullptr);
  std::size_t events = 0;
  bondlaw::step_batch(bondlaw::ContactLaw<T, bondlaw::full_model_with_energy>{}, c, kinematics.view(), loads.view(),
                      nullptr, [&](std::size_t, const auto&) { ++events; });
  CHECK(events == 0);
  contacts.resize(3);  // and it grows from there
  CHECK(contacts.view().size == 3);
  CHECK(contacts.view().states.shear_force[0] != nullptr);
}

TEST_CASE_TEMPLATE("kinematics storage: one dt per batch, taken from the first contact and checked", T, float,
                   double) {
  bondlaw::KinematicsArrays<T> k(3);
  bondlaw::ContactKinematics<T> c{};
  c.dt = T(1e-7);
  k.set(0, c);
  CHECK(k.dt == T(1e-7));
  CHECK(k.view().dt == T(1e-7));
  k.set(1, c);
  c.dt = T(2e-7);
  CHECK_THROWS_WITH_AS(k.set(2, c), doctest::Contains("one time step per batch"), std::invalid_argument);
}
