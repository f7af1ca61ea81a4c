// The one contact-step (step.hpp) in its two evaluations, contact by
// contact: where the fast bound proves the bond intact, the branch-free form
// leaves exactly the state and loads of the branching one (bit for bit), and
// its keeps say what a caller must leave alone: an intact serial bond's
// locked unbonded springs, a bondless contact's zero bond springs, and the
// whole contact when the exact check is needed.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>
#include <string>

#include "batch_equality.hpp"
#include "test_support.hpp"

namespace {

template <class T, bondlaw::StepMode Mode>
void compare_one_contact(bondlaw::BondKind kind, T load_scale) {
  using Law = bondlaw::ContactLaw<T>;
  using bondlaw::detail::Evaluation;
  const Law law;
  const T R = T(1e-4), Db = T(0.29) * T(2) * R;
  typename Law::Bond bond{};
  typename Law::State state{};
  T overlap = T(1e-8);
  if (kind != bondlaw::BondKind::none) {
    const T Hb = kind == bondlaw::BondKind::serial ? T(0.05) * Db : T(0);
    bond = law.make_bond(R, R, Db, Hb);
    overlap = -Hb;
    state = law.form_bond({}, bond, overlap);
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int flagged = 0, compared = 0;
  for (int step = 0; step < 400; ++step) {
    bondlaw::ContactKinematics<T> k;
    k.normal = {T(0.01 * u(rng)), T(0.01 * u(rng)), T(1)};
    k.normal = k.normal * (T(1) / bondlaw::norm(k.normal));
    overlap += T(1e-10 * u(rng));
    k.overlap = overlap;
    k.contact_velocity = bondlaw::Vec3<T>{T(0.01 * (1 + u(rng))), T(0.02 * u(rng)), T(0)} * load_scale;  // shear grows
    k.relative_angular_velocity = bondlaw::Vec3<T>{T(100 * u(rng)), T(100 * u(rng)), T(100 * u(rng))} * load_scale;
    k.frame_rotation = {T(1e-5 * u(rng)), T(1e-5 * u(rng)), T(1e-5 * u(rng))};
    k.radius1 = k.radius2 = R;
    k.dt = T(1e-8);
    typename Law::State scalar = state, lanes = state;
    bondlaw::ContactLoads<T> scalar_loads, lane_loads;
    const auto event = law.template advance<Mode>(scalar, &bond, k, scalar_loads);
    bool keep_unbonded = false, keep_bond = false;
    bondlaw::detail::LaneKeeps keeps{keep_unbonded, keep_bond};
    const bool check = bondlaw::detail::contact_step<Mode, Evaluation::branch_free>(
        law.step_parameters(), lanes, &bond, k, lane_loads, bondlaw::detail::IntBin{}, state.bond, &keeps);
    if (check) {  // the exact check decides: the caller steps this one with the branching form
      ++flagged;
      state = scalar;
      continue;
    }
    REQUIRE(!event.occurred());  // what the bound proves intact does not break
    CHECK(keep_unbonded == (state.bond == bondlaw::BondKind::serial));
    CHECK(keep_bond == (state.bond == bondlaw::BondKind::none));  // (after a breakage: none)
    // What the caller keeps is the state as it was.
    if (keep_unbonded) {
      lanes.shear_force = state.shear_force;
      lanes.rolling_moment = state.rolling_moment;
      lanes.twisting_moment = state.twisting_moment;
      lanes.slip = state.slip;
    }
    if (keep_bond) {
      lanes.bond_shear_force = state.bond_shear_force;
      lanes.bond_rolling_moment = state.bond_rolling_moment;
      lanes.bond_twisting_moment = state.bond_twisting_moment;
    }
    INFO("step ", step, ": fields that differ: ", batch_test::differing_fields(lanes, scalar));
    REQUIRE(batch_test::differing_fields(lanes, scalar).empty());
    REQUIRE(lane_loads.force == scalar_loads.force);
    REQUIRE(lane_loads.moment == scalar_loads.moment);
    REQUIRE(lane_loads.normal_force == scalar_loads.normal_force);
    ++compared;
    state = scalar;
  }
  INFO("compared ", compared, ", flagged ", flagged);
  CHECK(compared > 100);
  if (load_scale > T(10) && kind != bondlaw::BondKind::none) CHECK(flagged > 0);  // sheared to breakage
}

}  // namespace

TEST_CASE_TEMPLATE("branch-free and branching evaluations agree bit for bit where the bound decides", T, float,
                   double) {
  using bondlaw::BondKind;
  using bondlaw::StepMode;
  for (const BondKind kind : {BondKind::none, BondKind::parallel, BondKind::serial})
    for (const T scale : {T(1), T(100)}) {
      INFO("kind ", std::string(bondlaw::to_string(kind)), ", load scale ", scale);
      compare_one_contact<T, StepMode::whole_contact>(kind, scale);
      if (kind != BondKind::none) compare_one_contact<T, StepMode::bond_only>(kind, scale);
    }
}

TEST_CASE_TEMPLATE("step modes: bond_only leaves the unbonded history alone; unbonded_contact ignores the bond", T,
                   float, double) {
  const bondlaw::ContactLaw<T> law;
  const T R = T(1e-4);
  const auto bond = law.make_bond(R, R, T(5.8e-5), T(0));
  auto s = law.form_bond({}, bond, T(1e-8));
  s.shear_force = {T(1e-3), T(2e-3), T(0)};
  bondlaw::ContactKinematics<T> k;
  k.normal = {0, 0, 1};
  k.overlap = T(2e-8);
  k.contact_velocity = {T(0.01), 0, 0};
  k.radius1 = k.radius2 = R;
  k.dt = T(1e-8);
  bondlaw::ContactLoads<T> loads;
  auto a = s;
  law.template advance<bondlaw::StepMode::bond_only>(a, &bond, k, loads);
  CHECK(a.shear_force == s.shear_force);          // the host's contact model owns it
  CHECK(!(a.bond_shear_force == s.bond_shear_force));
  auto b = s;
  law.template advance<bondlaw::StepMode::unbonded_contact>(b, nullptr, k, loads);
  CHECK(b.bond_shear_force == s.bond_shear_force);  // no bond constants: the bond springs are not stepped
  CHECK(!(b.shear_force == s.shear_force));
}
