// Compile-time feature switches remove their state: proven by sizeof.
// The state and bond structs are plain data a host can keep in its own arrays.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cstddef>
#include <type_traits>

using bondlaw::BondConstants;
using bondlaw::ContactState;
using bondlaw::Features;

namespace {
constexpr Features no_rolling_twisting(Features f) {
  f.rolling = false;
  f.twisting = false;
  return f;
}
constexpr Features without_mod2(Features f) {
  f.modification2 = false;
  return f;
}
constexpr Features parallel_only(Features f) {
  f.serial = false;
  f.modification1 = false;
  return f;
}
constexpr Features unbonded_bare = no_rolling_twisting(bondlaw::unbonded_only);
}  // namespace

template <class T>
constexpr std::size_t v3 = 3 * sizeof(T);

TEST_CASE_TEMPLATE("state size follows the features", T, float, double) {
  // Unbonded only: Fs (+ Mr + Mt); nothing else, not even a status byte.
  static_assert(sizeof(ContactState<T, unbonded_bare>) == v3<T>);
  static_assert(sizeof(ContactState<T, bondlaw::unbonded_only>) == 2 * v3<T> + sizeof(T));
  // Rolling and twisting each remove one vector or scalar from the unbonded and the bond part.
  constexpr Features full = bondlaw::full_model;
  static_assert(sizeof(ContactState<T, full>) - sizeof(ContactState<T, no_rolling_twisting(full)>) ==
                2 * v3<T> + 2 * sizeof(T));
  // Modification 2 costs two scalars (S and the initial contact radius) and the displacement since breakage.
  static_assert(sizeof(ContactState<T, full>) - sizeof(ContactState<T, without_mod2(full)>) ==
                v3<T> + 2 * sizeof(T));
  // The full model: 5 vectors, 5 scalars and the status byte (padded).
  static_assert(sizeof(ContactState<T, full>) == 5 * v3<T> + 6 * sizeof(T));
  // Energy accounting: three dissipation scalars and the released energy, nothing when off.
  static_assert(sizeof(ContactState<T, bondlaw::full_model_with_energy>) - sizeof(ContactState<T, full>) ==
                4 * sizeof(T));
  static_assert(sizeof(bondlaw::BreakageEvent<T, bondlaw::full_model_with_energy>) >
                sizeof(bondlaw::BreakageEvent<T, full>));
  static_assert(sizeof(ContactState<T, bondlaw::minimal_bonded>) == 2 * v3<T> + 2 * sizeof(T));
  // Bond constants: rolling/twisting stiffness and the radius for Modification 2 go with their features.
  static_assert(sizeof(BondConstants<T, full>) - sizeof(BondConstants<T, no_rolling_twisting(without_mod2(full))>) ==
                3 * sizeof(T));
  static_assert(sizeof(BondConstants<T, parallel_only(full)>) == sizeof(BondConstants<T, full>));
  MESSAGE("bytes of state: full ", sizeof(ContactState<T, full>), ", minimal bonded ",
          sizeof(ContactState<T, bondlaw::minimal_bonded>), ", unbonded only ",
          sizeof(ContactState<T, bondlaw::unbonded_only>), ", unbonded bare ", sizeof(ContactState<T, unbonded_bare>),
          "; bond constants: full ", sizeof(BondConstants<T, full>), ", minimal ",
          sizeof(BondConstants<T, bondlaw::minimal_bonded>));
  CHECK(true);
}

TEST_CASE_TEMPLATE("state, bond and kinematics are trivially copyable standard-layout types", T, float, double) {
  static_assert(std::is_trivially_copyable_v<ContactState<T>>);
  static_assert(std::is_standard_layout_v<ContactState<T>>);
  static_assert(std::is_trivially_copyable_v<ContactState<T, unbonded_bare>>);
  static_assert(std::is_standard_layout_v<ContactState<T, bondlaw::minimal_bonded>>);
  static_assert(std::is_trivially_copyable_v<BondConstants<T>>);
  static_assert(std::is_standard_layout_v<BondConstants<T>>);
  static_assert(std::is_trivially_copyable_v<bondlaw::ContactKinematics<T>>);
  static_assert(std::is_trivially_copyable_v<bondlaw::StepResult<T>>);
  // Zero-initialised state is a fresh unbonded contact.
  const ContactState<T> s{};
  CHECK(s.bond == bondlaw::BondKind::none);
  CHECK(s.shear_force == bondlaw::Vec3<T>{});
}

TEST_CASE_TEMPLATE("memory layout of the full-model state, as documented in docs/contact-law.md", T, float, double) {
  using S = ContactState<T>;
  constexpr std::size_t t = sizeof(T);
  static_assert(offsetof(S, shear_force) == 0);
  static_assert(offsetof(S, rolling_moment) == 3 * t);
  static_assert(offsetof(S, twisting_moment) == 6 * t);
  static_assert(offsetof(S, bond_shear_force) == 7 * t);
  static_assert(offsetof(S, bond_rolling_moment) == 10 * t);
  static_assert(offsetof(S, bond_twisting_moment) == 13 * t);
  static_assert(offsetof(S, reference_overlap) == 14 * t);
  static_assert(offsetof(S, slip) == 15 * t);
  static_assert(offsetof(S, slip_displacement) == 16 * t);
  static_assert(offsetof(S, initial_contact_radius) == 19 * t);
  static_assert(offsetof(S, bond) == 20 * t);
  static_assert(sizeof(S) == 21 * t && alignof(S) == alignof(T));
  CHECK(true);
}

TEST_CASE("feature switches: one named type each, written and read as bool") {
  static_assert(std::is_same_v<decltype(Features{}.rolling), bondlaw::feature::rolling>);
  static_assert(std::is_same_v<decltype(Features{}.energy), bondlaw::feature::energy>);
  static_assert(sizeof(Features) == 8);  // one bool each
  constexpr Features f{.twisting = false, .energy = true};
  static_assert(f.rolling && !f.twisting && f.energy);
  const bool bits[8] = {f.rolling, f.twisting, f.bonds, f.serial, f.modification1, f.modification2, f.diagnostics,
                        f.energy};
  CHECK(bits[0]);
  CHECK_FALSE(bits[1]);
  CHECK(bits[7]);
  Features g;  // a run-time set reads the same
  g.serial = false;
  g.modification1 = false;
  CHECK_FALSE(bool(g.serial));
  CHECK(g.consistent());
}

TEST_CASE("inconsistent feature sets are rejected at compile time") {
  static_assert(bondlaw::full_model.consistent());
  static_assert(bondlaw::unbonded_only.consistent());
  static_assert(bondlaw::minimal_bonded.consistent());
  static_assert(!Features{.bonds = false}.consistent());          // serial and modifications need bonds
  static_assert(!Features{.serial = false, .modification1 = true}.consistent());
  CHECK(true);
}

TEST_CASE_TEMPLATE("a reduced model gives the same loads as the full model on its own directions", T, float, double) {
  // Normal + shear path on a parallel bond: minimal_bonded must match the full model exactly.
  bondlaw::ContactLaw<T> full;
  bondlaw::ContactLaw<T, bondlaw::minimal_bonded> minimal;
  const auto b_full = full.make_bond(T(1e-4), T(1e-4), T(5.8e-5), T(0));
  const auto b_min = minimal.make_bond(T(1e-4), T(1e-4), T(5.8e-5), T(0));
  auto s_full = full.form_bond({}, b_full, T(0));
  auto s_min = minimal.form_bond({}, b_min, T(0));
  bondlaw::ContactKinematics<T> k;
  k.normal = {0, 0, 1};
  k.radius1 = k.radius2 = T(1e-4);
  k.dt = T(1e-7);
  for (int i = 0; i < 500; ++i) {
    k.overlap = T(1e-8) * T(i % 50);
    k.contact_velocity = {T(1e-3), T(-2e-3), 0};
    const auto rf = full.step(s_full, b_full, k);
    const auto rm = minimal.step(s_min, b_min, k);
    s_full = rf.state;
    s_min = rm.state;
    REQUIRE(rf.loads.force == rm.loads.force);
    REQUIRE(rf.event.mode == rm.event.mode);
  }
}
