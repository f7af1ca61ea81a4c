// Table 1 (unbonded.hpp): the stiffnesses, the response by steps (slopes,
// then the slider, roller and twister hold their peaks), limit_magnitude.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>

#include "contact_rig.hpp"
#include "test_support.hpp"

using bondlaw::BondKind;
using bondlaw::FailureMode;
using bondlaw::Features;
using bondlaw::Vec3;
using rig::R0;
using rig::Rig;
using rig::tol;

TEST_CASE_TEMPLATE("unbonded normal: Fn = Kn,p un, no tension", T, float, double) {
  Rig<T> rig;
  auto r = rig.move(T(1e-7), {});
  CHECK(r.loads.normal_force == doctest::Approx(rig.Kn_p() * 1e-7).epsilon(tol<T>()));
  CHECK(r.loads.force.z == doctest::Approx(rig.Kn_p() * 1e-7).epsilon(tol<T>()));
  r = rig.move(T(-2e-7), {});
  CHECK(r.loads.normal_force == T(0));
  CHECK(r.loads.force == Vec3<T>{});
}


TEST_CASE_TEMPLATE("unbonded tangential, rolling and twisting: Table 1 slopes, then the peak holds", T, float,
                   double) {
  Rig<T> rig;
  const T un = T(1e-7);
  rig.move(un, {});
  const T Fn = rig.Kn_p() * un, Ks = rig.Kn_p() / T(5), Rc = rig.Rc();
  const T Kr = T(0.25) * rig.Kn_p() * Rc * Rc, Kt = T(0.5) * Ks * Rc * Rc;
  const T Fs_peak = T(0.5) * Fn, Mr_peak = T(0.25) * T(4) * Fn * Rc, Mt_peak = T(0.65) * T(0.5) * Fn * Rc;
  // Shear along x, rolling about y, twisting about z, all at once: each direction is independent.
  const T du = Fs_peak / Ks / T(100), dthr = Mr_peak / Kr / T(80), dtht = Mt_peak / Kt / T(60);
  for (int i = 1; i <= 200; ++i) {
    const auto r = rig.move(T(0), {du, 0, 0}, {0, dthr, dtht});
    INFO("step ", i);
    const T fs = r.state.shear_force.x, mr = r.state.rolling_moment.y, mt = r.state.twisting_moment;
    if (i < 100) CHECK(fs == doctest::Approx(Ks * du * T(i)).epsilon(tol<T>()));
    else CHECK(fs == doctest::Approx(Fs_peak).epsilon(tol<T>()));
    if (i < 80) CHECK(mr == doctest::Approx(Kr * dthr * T(i)).epsilon(tol<T>()));
    else CHECK(mr == doctest::Approx(Mr_peak).epsilon(tol<T>()));
    if (i < 60) CHECK(mt == doctest::Approx(Kt * dtht * T(i)).epsilon(tol<T>()));
    else CHECK(mt == doctest::Approx(Mt_peak).epsilon(tol<T>()));
    CHECK(std::abs(r.state.shear_force.y) == T(0));
    CHECK(r.loads.moment.y == mr);
    CHECK(r.loads.moment.z == mt);
  }
  // Reversal unloads elastically from the peak.
  const auto back = rig.move(T(0), {-du, 0, 0});
  CHECK(back.state.shear_force.x == doctest::Approx(Fs_peak - Ks * du).epsilon(tol<T>()));
}


