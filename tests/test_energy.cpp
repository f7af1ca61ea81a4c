// The elastic energy of a contact (energy.hpp): spring by spring by hand,
// and the work of the loads on elastic and sliding paths.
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

TEST_CASE_TEMPLATE("elastic_energy: the work done on an elastic path is the energy stored, spring by spring", T, float,
                   double) {
  // Unbonded, parallel and serial contacts loaded along a path that stays
  // elastic (below every slider and strength): the trapezoidal work of the
  // loads on the imposed increments (exact for linear springs) against the
  // change of elastic_energy().
  for (int kind = 0; kind < 3; ++kind) {
    Rig<T> rig;
    const T Db = T(0.29) * T(2) * R0<T>, Hb = kind == 2 ? T(0.05) * Db : T(0);
    if (kind > 0) rig.form(Db, Hb);
    else rig.k.overlap = T(0);
    const auto energy = [&] {
      return rig.law.elastic_energy(rig.s, kind > 0 ? &rig.bond : nullptr, rig.k.overlap, R0<T>, R0<T>);
    };
    const T E0 = energy().total();
    long double work = 0;
    auto previous = rig.move(T(0), {});
    const int n = 200;
    for (int i = 1; i <= n; ++i) {
      const T du = T(i <= n / 2 ? 1e-11 : -0.5e-11), dr = T(i <= n / 2 ? 1e-7 : -0.3e-7);
      const T overlap_before = rig.k.overlap;
      const auto r = rig.move(T(2e-10), {du, T(0.5) * du, 0}, {dr, 0, T(0.7) * dr});
      const long double dn = (long double)rig.k.overlap - overlap_before;  // as rounded into the overlap
      REQUIRE(!r.event.occurred());
      work += 0.5L * ((long double)previous.loads.force.x + r.loads.force.x) * du +
              0.5L * ((long double)previous.loads.force.y + r.loads.force.y) * (0.5L * du) +
              0.5L * ((long double)previous.loads.normal_force + r.loads.normal_force) * dn +
              0.5L * ((long double)previous.loads.moment.x + r.loads.moment.x) * dr +
              0.5L * ((long double)previous.loads.moment.z + r.loads.moment.z) * (0.7L * dr);
      previous = r;
    }
    const auto e = energy();
    INFO("kind ", kind, ": work ", (double)work, ", energy change ", (double)(e.total() - E0));
    CHECK(test::relative_error(e.total() - E0, work) < (sizeof(T) == 4 ? 1e-4 : 1e-10));
    // Each spring by hand: 0.5 load^2 / stiffness.
    const T Kn_p = rig.Kn_p(), Ks_p = Kn_p / T(5), Rc = rig.Rc();
    const T Kr_p = T(0.25) * Kn_p * Rc * Rc, Kt_p = T(0.5) * Ks_p * Rc * Rc;
    const T t = sizeof(T) == 4 ? T(1e-5) : T(1e-13);
    if (kind == 2) {  // series: one load per direction, shared by both springs
      const T Fn = rig.bond.normal_stiffness * (rig.k.overlap + Hb);
      CHECK(test::relative_error(e.particle.normal, T(0.5) * Fn * Fn / Kn_p) < t);
      CHECK(test::relative_error(e.particle.normal + e.bond.normal, T(0.5) * Fn * Fn / rig.bond.normal_stiffness) < t);
      const T Ms = squared_norm(rig.s.bond_shear_force), Mr = squared_norm(rig.s.bond_rolling_moment);
      CHECK(test::relative_error(e.particle.shear, T(0.5) * Ms / Ks_p) < t);
      CHECK(test::relative_error(e.particle.rolling, T(0.5) * Mr / Kr_p) < t);
      CHECK(test::relative_error(e.particle.twisting + e.bond.twisting,
                                 T(0.5) * rig.s.bond_twisting_moment * rig.s.bond_twisting_moment /
                                     rig.bond.twisting_stiffness) < t);
    } else {
      CHECK(test::relative_error(e.particle.normal, T(0.5) * Kn_p * rig.k.overlap * rig.k.overlap) < t);
      CHECK(test::relative_error(e.particle.shear, T(0.5) * squared_norm(rig.s.shear_force) / Ks_p) < t);
      CHECK(test::relative_error(e.particle.rolling, T(0.5) * squared_norm(rig.s.rolling_moment) / Kr_p) < t);
      CHECK(test::relative_error(e.particle.twisting, T(0.5) * rig.s.twisting_moment * rig.s.twisting_moment / Kt_p) <
            t);
      if (kind == 1) {
        const T d = rig.k.overlap;
        CHECK(test::relative_error(e.bond.normal, T(0.5) * rig.bond.normal_stiffness * d * d) < t);
        CHECK(test::relative_error(e.bond.rolling, T(0.5) * squared_norm(rig.s.bond_rolling_moment) /
                                                       rig.bond.rolling_stiffness) < t);
      } else {
        CHECK(e.bond.total() == T(0));
      }
    }
  }
}


TEST_CASE_TEMPLATE("energy: a closed elastic cycle returns its work; sliding dissipates", T, float, double) {
  const auto work_of_cycle = [](bool slide) {
    Rig<T> rig;
    rig.form(T(0.29) * T(2) * R0<T>, T(0));
    rig.move(T(2e-7), {});
    const T amplitude = slide ? T(4e-7) : T(2e-10);
    long double work = 0;
    auto previous = rig.move(T(0), {});
    const int n = 400;
    for (int i = 1; i <= n; ++i) {
      const long double phase = 2 * 3.14159265358979323846L * i / n;
      const long double prev_phase = 2 * 3.14159265358979323846L * (i - 1) / n;
      const T du = amplitude * T(std::sin(phase) - std::sin(prev_phase));
      const T dn = T(0.3) * amplitude * T(std::cos(phase) - std::cos(prev_phase));
      const T dr = T(5e3) * amplitude * T(std::sin(2 * phase) - std::sin(2 * prev_phase));
      const auto r = rig.move(dn, {du, 0, 0}, {0, dr, dr});
      // Trapezoidal work of the loads on the imposed motion.
      work += 0.5L * (static_cast<long double>(previous.loads.force.x) + r.loads.force.x) * du +
              0.5L * (static_cast<long double>(previous.loads.normal_force) + r.loads.normal_force) * dn +
              0.5L * (static_cast<long double>(previous.loads.moment.y) + r.loads.moment.y) * dr +
              0.5L * (static_cast<long double>(previous.loads.moment.z) + r.loads.moment.z) * dr;
      previous = r;
    }
    const long double scale = static_cast<long double>(rig.Kn_p()) * amplitude * amplitude;
    return work / scale;
  };
  const long double elastic = work_of_cycle(false), sliding = work_of_cycle(true);
  MESSAGE("cycle work / (Kn,p a^2): elastic ", static_cast<double>(elastic), ", sliding ", static_cast<double>(sliding));
  CHECK(std::fabs(elastic) <= (sizeof(T) == 4 ? 1e-3L : 1e-9L));
  CHECK(sliding > 1e-3L);
}


