// The elastic energy of a contact (energy.hpp): spring by spring by hand,
// and the work of the loads on elastic and sliding paths.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <random>
#include <string>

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



TEST_CASE_TEMPLATE("energy budget: work in = elastic energy + dissipation + released, on random paths", T, float,
                   double) {
  // With the energy feature each contact keeps what its slider, roller and
  // twister dissipated and what breakage released. On a random path through
  // sliding, rolling, twisting, breakage and Modification 2's wear, the
  // trapezoidal work of the loads on the imposed motion equals the change of
  // elastic_energy() plus those terms, step by step (exact for the linear
  // springs and the discrete sliders). At a breakage step the springs reach
  // the loads the event reports, then let go: the step's work is taken to
  // them (the bond's loads of BreakageDiagnostics beside the unbonded ones).
  constexpr Features F = bondlaw::full_model_with_energy;
  using Law = bondlaw::ContactLaw<T, F>;
  const std::string names[3] = {"unbonded (Rc worn from Rb)", "parallel bond", "serial bond"};
  for (int kind = 0; kind < 3; ++kind) {
    Rig<T, F> rig;
    const T Db = T(0.58) * R0<T>, Hb = kind == 2 ? T(0.05) * Db : T(0);
    if (kind > 0) {
      rig.form(Db, Hb);
    } else {  // as a parallel bond of radius 0.29 R leaves the contact
      rig.s.initial_contact_radius = Db / T(2);
      rig.k.overlap = T(0);
    }
    const auto energy = [&] { return rig.law.elastic_energy(rig.s, rig.bonded ? &rig.bond : nullptr, rig.k.overlap, R0<T>, R0<T>).total(); };
    const auto dissipated = [&](const typename Law::State& s) {
      return (long double)s.sliding_dissipation + s.rolling_dissipation + s.twisting_dissipation + s.released_energy;
    };
    const long double E0 = energy();
    std::mt19937 random(1234 + kind);
    std::uniform_real_distribution<double> u(-1, 1);
    long double work = 0, trapezoid_work = 0, largest_step_error = 0, energy_before = E0;
    typename Law::Result previous{};
    previous.state = rig.s;
    int breakages = 0;
    const int n = 3000;
    for (int i = 0; i < n; ++i) {
      // Loading with a drift (the bond breaks part way), then back and forth.
      const T dn = T(Hb > T(0) && i == 0 ? 0 : 4e-11 * (u(random) + 0.6));
      const Vec3<T> ds{T(2e-8 * (u(random) + (i < n / 2 ? 0.5 : 0))), T(2e-8 * u(random)), T(0)};
      const Vec3<T> dr{T(4e-5 * u(random)), T(4e-5 * u(random)), T(6e-5 * u(random))};
      const T overlap_before = rig.k.overlap;
      const auto r = rig.move(dn, ds, dr);
      const long double dn_exact = (long double)rig.k.overlap - overlap_before;
      // The loads at the end of the step, before a breakage lets go.
      Vec3<T> force = r.loads.force, moment = r.loads.moment;
      T normal = r.loads.normal_force;
      if (r.event.occurred()) {
        ++breakages;
        const auto& b = r.event.diagnostics;
        const Vec3<T> bond_force = b.shear_force + rig.k.normal * b.normal_force;
        const Vec3<T> bond_moment = b.rolling_moment + rig.k.normal * b.twisting_moment;
        if (r.event.kind == BondKind::serial) {
          force = bond_force;
          moment = bond_moment;
          normal = b.normal_force;
        } else {
          force = force + bond_force;
          moment = moment + bond_moment;
          normal += b.normal_force;
        }
      }
      // Modification 2 wears Rc at the start of the step and the moments
      // keep their elastic rotation: on the law's path the moments start
      // the step scaled by the stiffness ratio. (The trapezoid on the
      // reported moments differs by 0.5 (1 - ratio) M.dtheta a step, which
      // vanishes with dt: `trapezoid_work`.)
      T ratio = T(1);
      if (previous.state.bond == BondKind::none && previous.state.initial_contact_radius > T(0))
        ratio = rig.law.stiffness(r.state, nullptr, R0<T>, R0<T>).rolling /
                rig.law.stiffness(previous.state, nullptr, R0<T>, R0<T>).rolling;
      const auto& l0 = previous.loads;
      const auto work_with = [&](T moment_scale) {
        return 0.5L * ((long double)l0.force.x + force.x) * ds.x + 0.5L * ((long double)l0.force.y + force.y) * ds.y +
               0.5L * ((long double)l0.normal_force + normal) * dn_exact +
               0.5L * ((long double)moment_scale * l0.moment.x + moment.x) * dr.x +
               0.5L * ((long double)moment_scale * l0.moment.y + moment.y) * dr.y +
               0.5L * ((long double)moment_scale * l0.moment.z + moment.z) * dr.z;
      };
      const long double step_work = work_with(ratio);
      work += step_work;
      trapezoid_work += work_with(T(1));
      const long double energy_now = energy();
      const long double step_error =
          step_work - (energy_now - energy_before) - (dissipated(r.state) - dissipated(previous.state));
      largest_step_error = std::max(largest_step_error, std::fabs(step_error));
      energy_before = energy_now;
      previous = r;
    }
    const long double E1 = energy(), D = dissipated(rig.s);
    const long double residual = work - (E1 - E0) - D;
    INFO(names[kind], ": work ", (double)work, " J, elastic change ", (double)(E1 - E0), " J, sliding ",
         (double)rig.s.sliding_dissipation, ", rolling ", (double)rig.s.rolling_dissipation, ", twisting ",
         (double)rig.s.twisting_dissipation, ", released ", (double)rig.s.released_energy, " J; residual ",
         (double)residual, ", largest step error ", (double)largest_step_error);
    CHECK(breakages == (kind > 0 ? 1 : 0));
    CHECK(rig.s.sliding_dissipation > T(0));
    CHECK(rig.s.rolling_dissipation > T(0));
    CHECK(rig.s.twisting_dissipation > T(0));
    if (kind > 0) CHECK(rig.s.released_energy > T(0));
    const long double scale = (long double)rig.s.sliding_dissipation + rig.s.rolling_dissipation + rig.s.twisting_dissipation;
    CHECK(std::fabs(residual) < (sizeof(T) == 4 ? 1e-5L : 1e-12L) * scale);
    CHECK(largest_step_error < (sizeof(T) == 4 ? 1e-5L : 1e-13L) * scale);
    // The plain trapezoid on the reported loads: off by a term of order dt.
    const long double trapezoid_residual = trapezoid_work - (E1 - E0) - D;
    CHECK(std::fabs(trapezoid_residual) < 1e-5L * scale);
    MESSAGE(names[kind], ": residual / dissipated ", (double)(residual / scale), "; with the plain trapezoid ",
            (double)(trapezoid_residual / scale));
  }
}

TEST_CASE("energy feature: off, the state holds no energy fields") {
  using Off = bondlaw::ContactState<double, bondlaw::full_model>;
  using On = bondlaw::ContactState<double, bondlaw::full_model_with_energy>;
  CHECK(sizeof(On) == sizeof(Off) + 4 * sizeof(double));
  CHECK(sizeof(bondlaw::BreakageEvent<double, bondlaw::full_model_with_energy>) >
        sizeof(bondlaw::BreakageEvent<double, bondlaw::full_model>));
}
