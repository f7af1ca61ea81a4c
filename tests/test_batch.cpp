// The batched SoA path gives the scalar step's results (a few ulps) on a
// mixture of unbonded, parallel and serial contacts, some of them breaking:
// step_batch those of step(), step_batch_bonds those of step_bond().
#include <doctest/doctest.h>

#include <algorithm>
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "test_support.hpp"

using bondlaw::Vec3;

namespace {

// Both paths do the same operations, so they agree to a few ulps per step;
// the histories carry those differences on, step after step. Where the
// compiler contracts a * b + c into one FMA in one path and not in the other
// (-march with FMA and the default -ffp-contract=fast), the difference after
// the 300 steps here was measured at 17-32 eps: that build sets a wider bound.
#ifndef BONDLAW_TEST_BATCH_EPS
#define BONDLAW_TEST_BATCH_EPS 16
#endif

template <class T>
bool close_enough(const Vec3<T>& a, const Vec3<T>& b, T scale) {
  return bondlaw::norm(a - b) <= BONDLAW_TEST_BATCH_EPS * test::eps<T> * scale;
}
template <class T>
bool close_enough(T a, T b, T scale) {
  return std::abs(a - b) <= BONDLAW_TEST_BATCH_EPS * test::eps<T> * scale;
}

// BondOnly: step_batch_bonds against step_bond, with an unbonded history
// that neither may touch.
template <class T, bondlaw::Features F, bool BondOnly = false>
void compare_paths() {
  using Law = bondlaw::ContactLaw<T, F>;
  const Law law;
  const std::size_t n = 3000;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  bondlaw::ContactArrays<T, F> arrays(n);
  std::vector<typename Law::State> states(n);
  std::vector<typename Law::Bond> bonds(n);
  std::vector<T> overlap(n), load_scale(n);
  const T R = T(1e-4);
  for (std::size_t i = 0; i < n; ++i) {
    const double kind = u(rng);
    overlap[i] = T(1e-7 * u(rng));
    load_scale[i] = T(std::pow(10.0, 3 * u(rng) - 1));  // some bonds break within the run, most do not
    if constexpr (F.bonds) {
      if (kind >= 0.3) {
        const T Db = T((0.15 + 0.3 * u(rng)) * 2e-4);
        const bool serial = F.serial && kind > 0.65;
        const T Hb = serial ? T(0.05 * u(rng)) * Db : T(0);
        bonds[i] = law.make_bond(R, R, Db, Hb, u(rng) > 0.05);
        if (serial) overlap[i] = -Hb;
        states[i] = law.form_bond({}, bonds[i], overlap[i]);
        arrays.set_bond(i, bonds[i]);
      }
    }
    (void)kind;
    if (BondOnly) states[i].shear_force = {T(1e-3 * u(rng)), T(-2e-3), T(0)};
    arrays.set_state(i, states[i]);
  }
  bondlaw::KinematicsArrays<T> kin(n);
  bondlaw::LoadArrays<T> loads(n);
  std::vector<std::uint8_t> flags(n);
  kin.dt = T(2e-8);
  std::size_t scalar_breaks = 0, batch_breaks = 0, flagged = 0;
  for (int step = 0; step < 300; ++step) {
    for (std::size_t i = 0; i < n; ++i) {
      bondlaw::ContactKinematics<T> k;
      const double a = u(rng) * 6.283185, b = std::acos(2 * u(rng) - 1);
      k.normal = {T(std::sin(b) * std::cos(a) * 0.01), T(std::sin(b) * std::sin(a) * 0.01), T(1)};
      k.normal = k.normal * (T(1) / bondlaw::norm(k.normal));
      overlap[i] += T(2e-10 * (u(rng) - 0.5));
      k.overlap = overlap[i];
      const T g = load_scale[i];
      k.contact_velocity = {T(0.05 * (u(rng) - 0.3)) * g, T(0.05 * (u(rng) - 0.5)) * g, T(0.01 * (u(rng) - 0.5))};
      k.relative_angular_velocity = {T(300 * (u(rng) - 0.3)) * g, T(300 * (u(rng) - 0.5)) * g,
                                     T(300 * (u(rng) - 0.4)) * g};
      k.frame_rotation = {T(1e-4 * (u(rng) - 0.5)), T(1e-4 * (u(rng) - 0.5)), T(1e-4 * (u(rng) - 0.5))};
      k.radius1 = k.radius2 = R;
      k.dt = kin.dt;
      kin.set(i, k);
      typename Law::Result r;
      if constexpr (BondOnly) r = law.step_bond(states[i], bonds[i], k);
      else if constexpr (F.bonds) r = law.step(states[i], bonds[i], k);
      else r = law.step(states[i], k);
      states[i] = r.state;
      scalar_breaks += r.event.occurred();
      // Reference loads of this step, kept for the comparison below.
      if (step == 299 || i % 97 == 0) loads.set(i, r.loads);
    }
    bondlaw::LoadArrays<T> batch_loads(n);
    const auto count_breaks = [&](std::size_t, const auto& e) { batch_breaks += e.occurred(); };
    if constexpr (BondOnly)
      flagged += bondlaw::step_batch_bonds(law, arrays.view(), kin.view(), batch_loads.view(), flags.data(),
                                           count_breaks);
    else
      flagged += bondlaw::step_batch(law, arrays.view(), kin.view(), batch_loads.view(), flags.data(), count_breaks);
    for (std::size_t i = 0; i < n; i += (step == 299 ? 1 : 97)) {
      const auto a = batch_loads.get(i), b = loads.get(i);
      const T scale = bondlaw::norm(b.force) + T(1e-30);
      INFO("contact ", i, " step ", step);
      REQUIRE(close_enough(a.force, b.force, scale));
      REQUIRE(close_enough(a.moment, b.moment, bondlaw::norm(b.moment) + T(1e-30)));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = arrays.state(i);
    const auto& b = states[i];
    INFO("contact ", i);
    CHECK(close_enough(a.shear_force, b.shear_force, bondlaw::norm(b.shear_force) + T(1e-30)));
    if constexpr (F.rolling)
      CHECK(close_enough(a.rolling_moment, b.rolling_moment, bondlaw::norm(b.rolling_moment) + T(1e-30)));
    if constexpr (F.twisting)
      CHECK(close_enough(a.twisting_moment, b.twisting_moment, std::abs(b.twisting_moment) + T(1e-30)));
    if constexpr (F.bonds) {
      CHECK(a.bond == b.bond);
      CHECK(a.reference_overlap == b.reference_overlap);
      CHECK(close_enough(a.bond_shear_force, b.bond_shear_force, bondlaw::norm(b.bond_shear_force) + T(1e-30)));
      if constexpr (F.rolling)
        CHECK(close_enough(a.bond_rolling_moment, b.bond_rolling_moment,
                           bondlaw::norm(b.bond_rolling_moment) + T(1e-30)));
    }
    if constexpr (F.modification2) {
      CHECK(a.initial_contact_radius == b.initial_contact_radius);
      CHECK(close_enough(a.slip, b.slip, std::abs(b.slip) + T(1e-30)));
    }
  }
  MESSAGE("breakages scalar ", scalar_breaks, " batched ", batch_breaks, "; contact-steps sent to pass 2: ", flagged);
  CHECK(scalar_breaks == batch_breaks);
  if constexpr (F.bonds) CHECK(scalar_breaks > 10);
}

}  // namespace

TEST_CASE_TEMPLATE("batched path equals the scalar step, full model", T, float, double) {
  compare_paths<T, bondlaw::full_model>();
}

TEST_CASE_TEMPLATE("batched path equals the scalar step, minimal bonded and unbonded-only models", T, float, double) {
  compare_paths<T, bondlaw::minimal_bonded>();
  compare_paths<T, bondlaw::unbonded_only>();
}

TEST_CASE_TEMPLATE("bond-only batched path equals step_bond, full and minimal bonded models", T, float, double) {
  compare_paths<T, bondlaw::full_model, true>();
  compare_paths<T, bondlaw::minimal_bonded, true>();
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
  std::vector<const T*> columns = {c.shear_force[0], c.shear_force[1], c.shear_force[2], c.rolling_moment[0],
                                   c.twisting_moment, c.bond_shear_force[2], c.reference_overlap, c.slip,
                                   c.initial_contact_radius, c.normal_stiffness, c.inv_moment_range, c.bond_radius,
                                   l.force[0], l.moment[2], l.normal_force, k.normal[0], k.overlap, k.radius2};
  for (const T* column : columns) {
    REQUIRE(column != nullptr);
    CHECK(reinterpret_cast<std::uintptr_t>(column) % 64 == 0);
    for (std::size_t i = 0; i < n; i += 997) CHECK(column[i] == T(0));
  }
  // Line along the page: consecutive columns of a class one line apart.
  const auto line_of = [](const T* p) { return reinterpret_cast<std::uintptr_t>(p) % 4096 / 64; };
  CHECK((line_of(c.shear_force[1]) - line_of(c.shear_force[0])) % 64 == 1);
  CHECK((line_of(c.shear_force[2]) - line_of(c.shear_force[1])) % 64 == 1);
  CHECK((line_of(l.force[1]) - line_of(l.force[0])) % 64 == 1);
  CHECK((line_of(k.normal[1]) - line_of(k.normal[0])) % 64 == 1);
  // Columns do not overlap: writing one leaves its neighbours as they were.
  c.shear_force[1][n - 1] = T(7);
  c.shear_force[1][0] = T(5);
  CHECK(c.shear_force[0][n - 1] == T(0));
  CHECK(c.shear_force[2][0] == T(0));
  CHECK(std::uintptr_t(c.shear_force[1] + n) <= std::uintptr_t(c.shear_force[2]));
  // Copies own their storage.
  bondlaw::ContactArrays<T, bondlaw::full_model> copy = contacts;
  copy.view().shear_force[1][0] = T(9);
  CHECK(c.shear_force[1][0] == T(5));
  CHECK(copy.view().shear_force[1][n - 1] == T(7));
  // A disabled feature allocates nothing.
  bondlaw::ContactArrays<T, bondlaw::unbonded_only> unbonded(n);
  CHECK(unbonded.view().bond_shear_force[0] == nullptr);
  CHECK(unbonded.view().shear_force[0] != nullptr);
  // Small columns: packed, an odd number of lines apart (no page per column).
  bondlaw::ContactArrays<T, bondlaw::full_model> small(10);
  CHECK(std::uintptr_t(small.view().shear_force[1]) - std::uintptr_t(small.view().shear_force[0]) ==
        (((10 * sizeof(T) + 63) / 64) | 1) * 64);
  // A block of 256 contacts (a whole number of lines, 32 for double): every
  // column of the block on a line of its own along the page.
  for (const std::size_t count : {std::size_t(256), std::size_t(512), std::size_t(1000), std::size_t(100000)}) {
    bondlaw::ContactArrays<T, bondlaw::full_model> block(count);
    const auto b = block.view();
    const T* block_columns[] = {b.shear_force[0], b.shear_force[1], b.shear_force[2], b.rolling_moment[0],
                                b.rolling_moment[1], b.rolling_moment[2], b.twisting_moment,
                                b.bond_shear_force[0], b.bond_shear_force[1], b.bond_shear_force[2],
                                b.reference_overlap, b.slip, b.normal_stiffness, b.inv_moment_range};
    std::vector<std::uintptr_t> lines;
    for (const T* column : block_columns) lines.push_back(line_of(column));
    std::sort(lines.begin(), lines.end());
    INFO("count = ", count);
    CHECK(std::adjacent_find(lines.begin(), lines.end()) == lines.end());
  }
}
