// The umbrella header (bondlaw.hpp) alone gives a host every part of the
// law: formulas, the law, the batched path and the time step.
#include <bondlaw/bondlaw.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

TEST_CASE("bondlaw.hpp alone: a bond formed, stepped scalar and batched, and its time step") {
  const bondlaw::ContactLaw<double> law;
  const auto bond = law.make_bond(1e-4, 1e-4, 5.8e-5, 0.0);
  auto k = bondlaw::contact_kinematics<double>({0, 0, 0}, {}, {}, 1e-4, {0, 0, 2e-4 - 1e-9}, {0.01, 0, 0}, {}, 1e-4,
                                               1e-8);
  const auto r = law.step(law.form_bond({}, bond, k.overlap), bond, k);
  CHECK(std::isfinite(r.loads.force.x));
  bondlaw::ContactArrays<double> c(1);
  bondlaw::KinematicsArrays<double> kin(1);
  bondlaw::LoadArrays<double> loads(1);
  c.set_state(0, law.form_bond({}, bond, k.overlap));
  c.set_bond(0, bond);
  kin.set(0, k);
  kin.dt = k.dt;
  std::uint8_t flag = 0;
  bondlaw::step_batch(law, c.view(), kin.view(), loads.view(), &flag);
  CHECK(loads.get(0).force == r.loads.force);
  const auto stiffness = law.stiffness(r.state, &bond, 1e-4, 1e-4);
  const double m = 2650 * 4.0 / 3 * 3.14159265358979 * 1e-12;
  const auto dt = bondlaw::critical_time_step(stiffness.normal, stiffness.shear, stiffness.rolling,
                                              stiffness.twisting, {m, 0.4 * m * 1e-8, 1e-4}, {m, 0.4 * m * 1e-8, 1e-4});
  CHECK(dt.min() > 0);
  CHECK(bondlaw::bond_normal_stiffness(3.5e7, 5.8e-5, 0.01, 2e-4 / 5.8e-5) > 0);
}
