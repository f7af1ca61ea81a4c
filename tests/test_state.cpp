// The contact state and its one description (state.hpp): the field table
// lists every member once, in layout order, with the features that keep it;
// the visitor reaches each field; events and results.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "test_support.hpp"

TEST_CASE_TEMPLATE("the state's table: every member once, in order, only the features' members", T, float, double) {
  using Full = bondlaw::ContactState<T>;
  std::vector<std::string> names;
  std::vector<std::ptrdiff_t> offsets;
  Full s{};
  bondlaw::for_each_state_field(
      [&](const char* name, const auto& field) {
        names.push_back(name);
        offsets.push_back(reinterpret_cast<const char*>(&field) - reinterpret_cast<const char*>(&s));
      },
      s);
  CHECK(names == std::vector<std::string>{"shear_force", "rolling_moment", "twisting_moment", "bond_shear_force",
                                          "bond_rolling_moment", "bond_twisting_moment", "reference_overlap", "slip",
                                          "slip_displacement", "initial_contact_radius", "bond"});
  for (std::size_t i = 1; i < offsets.size(); ++i) CHECK(offsets[i] > offsets[i - 1]);  // layout follows the table
  // The unbonded-only state keeps the three unbonded springs alone.
  names.clear();
  bondlaw::for_each_state_field([&](const char* name, const auto&) { names.push_back(name); },
                                bondlaw::ContactState<T, bondlaw::unbonded_only>{});
  CHECK(names == std::vector<std::string>{"shear_force", "rolling_moment", "twisting_moment"});
  // Several states at once (the tests' comparison, a select): each field of each.
  Full a{}, b{};
  b.slip = T(2);
  int differing = 0;
  bondlaw::for_each_state_field([&](const char*, const auto& x, const auto& y) { differing += !(x == y); }, a, b);
  CHECK(differing == 1);
}

TEST_CASE("bond kinds and events") {
  CHECK(std::string(bondlaw::to_string(bondlaw::BondKind::none)) == "none");
  CHECK(std::string(bondlaw::to_string(bondlaw::BondKind::parallel)) == "parallel");
  CHECK(std::string(bondlaw::to_string(bondlaw::BondKind::serial)) == "serial");
  bondlaw::BreakageEvent<double> e;
  CHECK(!e.occurred());
  e.mode = bondlaw::FailureMode::tension;
  CHECK(e.occurred());
  CHECK(sizeof(bondlaw::BreakageEvent<double, bondlaw::minimal_bonded>) < sizeof(e));  // no diagnostics
}
