// Error against run time: verification problems with analytic answers, run
// at several time-step fractions of critical_time_step, in float and double,
// with the full and a reduced feature set. Prints a Markdown table and writes
// DIR/accuracy.csv (plotted by tools/accuracy.gp).
//   (a) free normal vibration of a serial-bonded pair: period and amplitude
//   (b) free rolling and twisting vibration (antisymmetric spin): periods
//   (c) a pair sheared at constant rate to breakage: breakage time
//   (d) a chain of 8 bonded spheres pulled slowly: force at first breakage
// The library offers no approximate path: check_failure decides exactly as
// the exact evaluation (tests/test_failure.cpp), so there is none to compare.
// Usage: accuracy_study [DIR]
#include <bondlaw/bondlaw.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/options.hpp"
#include "cli/output.hpp"
#include "dem/pair.hpp"

namespace {

using bondlaw::Features;
constexpr double pi = 3.14159265358979323846;

template <class T>
using V = bondlaw::Vec3<T>;

template <class T, Features>
using Body = dem::Body<T>;

struct Outcome {
  double error = 0, seconds = 0, contact_steps = 0;
};

template <class T, Features F>
struct PairSetup {
  bondlaw::ContactLaw<T, F> law;
  typename bondlaw::ContactLaw<T, F>::Bond bond{};
  Body<T, F> a, b;
  T Hb{};
  double dt_crit = 0;

  PairSetup() {
    const T R = T(1e-4), m = T(2650 * 4.0 / 3 * pi * 1e-12);
    a = {{}, {}, {}, R, m, T(0.4) * m * R * R};
    b = a;
    const T Db = T(0.29) * T(2) * R;
    Hb = T(0.05) * Db;
    b.x = {0, 0, T(2) * R + Hb};
    bond = law.make_bond(R, R, Db, Hb, false);
    typename bondlaw::ContactLaw<T, F>::State s = law.form_bond({}, bond, -Hb);
    const auto k = law.stiffness(s, &bond, R, R);
    dt_crit = double(bondlaw::critical_time_step(k.normal, k.shear, k.rolling, k.twisting, {a.m, a.I, R + Hb / 2},
                                                 {b.m, b.I, R + Hb / 2})
                         .min());
  }
};

// Leapfrog of a free pair; `observe(step, relative overlap change, relative spin)`.
template <class T, Features F, class Observe>
double integrate_pair(PairSetup<T, F>& p, Body<T, F> a, Body<T, F> b, T dt, long steps, Observe&& observe) {
  auto s = p.law.form_bond({}, p.bond, -p.Hb);
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) {
    const auto k = dem::leapfrog_pair(p.law, s, p.bond, a, b, dt);
    observe(i, double(k.overlap + p.Hb), double(a.w.x - b.w.x), double(a.w.z - b.w.z));
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Period from the upward zero crossings of a signal sampled every dt (linear interpolation).
struct PeriodMeter {
  double dt, last = 0, first_crossing = -1, last_crossing = -1, peak = 0;
  int crossings = 0;
  void add(long i, double value) {
    if (i > 0 && last < 0 && value >= 0) {
      const double t = (double(i - 1) + last / (last - value)) * dt;
      if (first_crossing < 0) first_crossing = t;
      last_crossing = t;
      ++crossings;
    }
    peak = std::max(peak, std::abs(value));
    last = value;
  }
  double period() const { return crossings > 1 ? (last_crossing - first_crossing) / (crossings - 1) : 0; }
};

template <class T, Features F>
Outcome normal_vibration(double fraction) {
  PairSetup<T, F> p;
  const double mu = double(p.a.m) / 2, K = double(p.bond.normal_stiffness), omega = std::sqrt(K / mu);
  const double v0 = 1e-3, period = 2 * pi / omega, amplitude = v0 / omega;
  const T dt = T(fraction * p.dt_crit);
  const long steps = long(20 * period / double(dt)) + 1;
  auto b = p.b;
  b.v = {0, 0, T(-v0)};  // towards sphere 1: overlap grows from 0 like a sine
  PeriodMeter m{double(dt)};
  Outcome o;
  o.seconds = integrate_pair(p, p.a, b, dt, steps, [&](long i, double dn, double, double) { m.add(i, dn); });
  o.contact_steps = double(steps);
  o.error = std::max(std::abs(m.period() / period - 1), std::abs(m.peak / amplitude - 1));
  return o;
}

template <class T, Features F>
Outcome rotational_vibration(double fraction) {
  PairSetup<T, F> p;
  const double I = double(p.a.I);
  const double wr = std::sqrt(2 * double(p.bond.rolling_stiffness) / I);
  const double wt = std::sqrt(2 * double(p.bond.twisting_stiffness) / I);
  const T dt = T(fraction * p.dt_crit);
  const long steps = long(20 * 2 * pi / std::min(wr, wt) / double(dt)) + 1;
  auto a = p.a, b = p.b;
  a.w = {T(10), 0, T(10)};
  b.w = {T(-10), 0, T(-10)};  // antisymmetric: no shear at the contact point
  PeriodMeter roll{double(dt)}, twist{double(dt)};
  Outcome o;
  o.seconds = integrate_pair(p, a, b, dt, steps, [&](long i, double, double spin_roll, double spin_twist) {
    roll.add(i, spin_roll);
    twist.add(i, spin_twist);
  });
  o.contact_steps = double(steps);
  o.error = std::max(std::abs(roll.period() / (2 * pi / wr) - 1), std::abs(twist.period() / (2 * pi / wt) - 1));
  return o;
}

template <class T, Features F>
Outcome sheared_to_breakage(double fraction) {
  PairSetup<T, F> p;
  p.bond = p.law.make_bond(p.a.R, p.a.R, T(0.29) * T(2) * p.a.R, p.Hb, true);
  const auto& fit = p.law.fit();
  const double range = double(p.bond.strength.Rnc + p.bond.strength.Rnt), fn0 = double(p.bond.strength.Rnt) / range;
  const double Rs = double(fit->shear(T(fn0))) * range, speed = 1e-3;
  const double t_hand = Rs / double(p.bond.shear_stiffness) / speed;
  // Imposed kinematics (the pair does not move by itself): one contact, shear at `speed`.
  const T dt = T(fraction * p.dt_crit);
  auto s = p.law.form_bond({}, p.bond, -p.Hb);
  bondlaw::ContactKinematics<T> k;
  k.normal = {0, 0, 1};
  k.overlap = -p.Hb;
  k.radius1 = k.radius2 = p.a.R;
  k.dt = dt;
  k.contact_velocity = {T(speed), 0, 0};
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  long i = 0;
  for (; i < 100000000; ++i) {
    const auto r = p.law.step(s, p.bond, k);
    s = r.state;
    if (r.event.occurred()) break;
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.contact_steps = double(i + 1);
  o.error = std::abs(double(i + 1) * double(dt) / t_hand - 1);
  return o;
}

template <class T, Features F>
Outcome chain_to_breakage(double fraction) {
  // 8 equal spheres on the z axis, serial-bonded neighbours, ends pulled apart slowly.
  PairSetup<T, F> p;
  const int n = 8;
  std::vector<Body<T, F>> s(n, p.a);
  for (int i = 0; i < n; ++i) s[i].x = {0, 0, T(i) * (T(2) * p.a.R + p.Hb)};
  std::vector<typename bondlaw::ContactLaw<T, F>::Bond> bonds(n - 1);
  std::vector<typename bondlaw::ContactLaw<T, F>::State> states(n - 1);
  for (int c = 0; c < n - 1; ++c) {
    bonds[c] = p.law.make_bond(p.a.R, p.a.R, T(0.29) * T(2) * p.a.R, p.Hb, true);
    states[c] = p.law.form_bond({}, bonds[c], -p.Hb);
  }
  const double Rnt = double(bonds[0].strength.Rnt);
  const T dt = T(fraction * p.dt_crit), speed = T(2e-4);  // end speed: quasi-static for this chain
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  double force_at_break = 0;
  long steps = 0;
  std::vector<V<T>> f(n);
  for (; steps < 50000000 && force_at_break == 0; ++steps) {
    for (auto& x : f) x = {};
    for (int c = 0; c < n - 1; ++c) {
      const auto k = bondlaw::contact_kinematics(s[c].x, s[c].v, s[c].w, s[c].R, s[c + 1].x, s[c + 1].v, s[c + 1].w,
                                                 s[c + 1].R, dt);
      // The bond's force this step (Table 2, total form), known before the step is taken.
      const double Fn = double(bonds[c].normal_stiffness) * double(k.overlap - states[c].reference_overlap);
      const auto r = p.law.step(states[c], bonds[c], k);
      states[c] = r.state;
      f[c] += r.loads.force * T(-1);
      f[c + 1] += r.loads.force;
      if (r.event.occurred()) force_at_break = -Fn;
    }
    s[0].v = {0, 0, -speed};
    s[n - 1].v = {0, 0, speed};
    for (int i = 1; i < n - 1; ++i) s[i].v += f[i] * (dt / s[i].m);
    for (auto& b : s) b.x += b.v * dt;
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.contact_steps = double(steps) * (n - 1);
  o.error = std::abs(force_at_break / Rnt - 1);
  return o;
}

constexpr Features reduced = bondlaw::minimal_bonded;

template <Features F>
struct FeatureTag {
  static constexpr Features value = F;
};

template <class T>
const char* name() { return sizeof(T) == 8 ? "double" : "float"; }

int study(const std::string& dir) {
  cli::require_writable_directory(dir);
  cli::OutputFile csv(dir + "/accuracy.csv");
  csv.print("problem,scalar,features,dt_fraction,relative_error,ns_per_contact_step,total_seconds\n");
  std::printf("| problem | scalar | features | dt/dt_crit | relative error | ns per contact-step | total s |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const auto report = [&](const char* problem, const char* scalar, const char* features, double fraction, Outcome o) {
    const double ns = 1e9 * o.seconds / o.contact_steps;
    std::printf("| %s | %s | %s | %.2f | %.2e | %.1f | %.3f |\n", problem, scalar, features, fraction, o.error, ns, o.seconds);
    csv.print("%s,%s,%s,%.2f,%.6e,%.3f,%.6f\n", problem, scalar, features, fraction, o.error, ns, o.seconds);
  };
  const auto all = [&](auto scalar_tag, auto features_tag, const char* features) {
    using T = decltype(scalar_tag);
    constexpr Features F = decltype(features_tag)::value;
    for (double fraction : {0.05, 0.1, 0.2, 0.5, 0.9}) {
      report("a_normal_vibration", name<T>(), features, fraction, normal_vibration<T, F>(fraction));
      if constexpr (F.rolling && F.twisting)  // the reduced set has no rotational springs
        report("b_rotational_vibration", name<T>(), features, fraction, rotational_vibration<T, F>(fraction));
      report("c_shear_to_breakage", name<T>(), features, fraction, sheared_to_breakage<T, F>(fraction));
      report("d_chain_to_breakage", name<T>(), features, fraction, chain_to_breakage<T, F>(fraction));
    }
  };
  all(double{}, FeatureTag<bondlaw::full_model>{}, "full");
  all(float{}, FeatureTag<bondlaw::full_model>{}, "full");
  all(double{}, FeatureTag<reduced>{}, "reduced");
  all(float{}, FeatureTag<reduced>{}, "reduced");
  csv.close();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run_program("accuracy_study", [&] {
    std::string dir = ".";
    cli::OptionParser p("accuracy_study",
                        "Error against run time of the law on four problems (docs/accuracy.md); writes "
                        "DIR/accuracy.csv and prints the table.");
    p.positional("DIR", dir, "output directory (default: .)", false);
    return p.parse(argc, argv) ? study(dir) : 0;
  });
}
