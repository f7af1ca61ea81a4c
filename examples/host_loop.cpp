// The law inside a host code's time loop: two bonded spheres pulled apart at
// constant speed until the bond breaks. This is the 30-line embedding shown
// in docs/contact-law.md; everything else a host has (neighbour search,
// integration, walls) stays the host's own.
#include <bondlaw/bondlaw.hpp>
#include <cstdio>

int main() {
  using V = bondlaw::Vec3<double>;
  const bondlaw::ContactLaw<double> law;                      // paper's basic set (validated)
  const double R = 1e-4, Db = 0.29 * 2 * R, dt = 1e-8;
  V x1{}, x2{0, 0, 2 * R}, v1{}, v2{0, 0, 1e-3}, w1{}, w2{};  // sphere 2 moves away along z
  const auto bond = law.make_bond(R, R, Db, /*Hb=*/0.0);      // once, when the bond forms
  auto state = law.form_bond({}, bond, /*overlap=*/0.0);
  for (int step = 0; step < 100000; ++step) {
    const auto k = bondlaw::contact_kinematics(x1, v1, w1, R, x2, v2, w2, R, dt);
    const auto r = law.step(state, bond, k);                  // pure: new state, loads, event
    state = r.state;
    const auto on = bondlaw::sphere_loads(r.loads, k);        // force and torque on each sphere
    if (r.event.occurred()) {
      std::printf("bond broke (%s) at step %d, gap %.4g m, fn = %.3g; force on sphere 2 before: %.4g N\n",
                  bondlaw::to_string(r.event.mode), step, -k.overlap, r.event.fn,
                  r.event.diagnostics.normal_force);
      return 0;
    }
    (void)on;  // a host adds on.force1/torque1 to sphere 1 and on.force2/torque2 to sphere 2
    x1 += v1 * dt;  // imposed motion here; a host integrates its equations of motion
    x2 += v2 * dt;
  }
  std::printf("no breakage\n");
  return 1;
}
