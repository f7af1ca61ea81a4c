// The batched pass's two passes (batch_kernel.hpp): the lane-wide bin index
// equals FailureFit::bin_of; pass 1 flags exactly the bonded contacts the
// fast bound cannot prove intact, and pass 2 steps only those.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cstdint>
#include <vector>

#include "test_support.hpp"

TEST_CASE_TEMPLATE("the lane-wide bin of the fast bound is FailureFit::bin_of", T, float, double) {
  const bondlaw::detail::LaneBin<T> lane;
  for (int i = 0; i <= 4096; ++i) {
    const T fn = T(i) / T(4096);
    CHECK(static_cast<long>(lane(fn)) == static_cast<long>(bondlaw::FailureFit<T>::bin_of(fn)));
  }
}

TEST_CASE_TEMPLATE("pass 1 flags the contacts the bound cannot prove intact; pass 2 steps those", T, float, double) {
  const bondlaw::ContactLaw<T> law;
  const T R = T(1e-4), Db = T(5.8e-5);
  // 0: unbonded; 1: a bond at rest; 2: a bond pulled past its tensile strength;
  // 3: the same bond, unbreakable; 4: a serial bond at rest.
  const std::size_t n = 5;
  bondlaw::ContactArrays<T> c(n);
  bondlaw::KinematicsArrays<T> kin(n);
  bondlaw::LoadArrays<T> loads(n);
  std::vector<std::uint8_t> flags(n, 7);
  const T pull = T(-1e-6);  // overlap change: ~20x the tensile strength's stretch
  for (std::size_t i = 0; i < n; ++i) {
    bondlaw::ContactKinematics<T> k;
    k.normal = {0, 0, 1};
    k.radius1 = k.radius2 = R;
    k.dt = T(1e-8);
    if (i > 0) {
      const T Hb = i == 4 ? T(0.05) * Db : T(0);
      const auto bond = law.make_bond(R, R, Db, Hb, i != 3);
      c.set_bond(i, bond);
      c.set_state(i, law.form_bond({}, bond, -Hb));
      k.overlap = (i == 2 || i == 3) ? pull : -Hb;
    }
    kin.set(i, k);
  }
  kin.dt = T(1e-8);
  std::vector<std::size_t> broken;
  const std::size_t flagged = bondlaw::step_batch(law, c.view(), kin.view(), loads.view(), flags.data(),
                                                  [&](std::size_t i, const auto& e) {
                                                    CHECK(e.mode == bondlaw::FailureMode::tension);
                                                    broken.push_back(i);
                                                  });
  CHECK(flagged == 1);
  CHECK(flags[0] == 0);
  CHECK(flags[1] == 0);
  CHECK(flags[2] == 1);
  CHECK(flags[3] == 0);  // unbreakable: never checked
  CHECK(flags[4] == 0);
  CHECK(broken == std::vector<std::size_t>{2});
  CHECK(c.state(2).bond == bondlaw::BondKind::none);
  CHECK(c.state(3).bond == bondlaw::BondKind::parallel);
}
