// The scalar path: a law built from its parameters, one parallel bond pulled
// apart step by step until it breaks in tension, the loads on each sphere,
// the in-place and bond-only forms, the critical time step.
#include <bondlaw/bondlaw.hpp>
#include <cstdio>
#include <string>

int main() {
  using T = double;
  using V = bondlaw::Vec3<T>;  // the library's 3-vector: x, y, z

  // Each parameter set is a Values aggregate (defaults: the paper's basic
  // set), checked once when its class is built (std::invalid_argument).
  bondlaw::ParticleParameters<T>::Values particle;
  particle.friction = 0.5;
  bondlaw::BondMaterial<T>::Values material;
  material.tensile_strength = 7e6;  // [Pa]
  const bondlaw::ContactLaw<T> law{bondlaw::ParticleParameters<T>(particle), bondlaw::BondMaterial<T>(material)};
  // particle() is the validated class; -> and values() read its Values.
  std::printf("Ep = %g Pa, rho = %g kg/m^3\n", law.particle().values().youngs_modulus, law.particle()->density);

  const T R = 1e-4;                                        // [m]
  const auto bond = law.make_bond(R, R, 0.29 * 2 * R, 0);  // Db = 0.29 Ds, Hb = 0: a parallel bond
  const T opening = bondlaw::tensile_breaking_opening(bond);
  std::printf("Kn,b = %.3g N/m, Rnt = %.3g N, Rnc = %.3g N: breaks at an opening of %.3g m\n",
              bond.normal_stiffness, bond.strength.Rnt, bond.strength.Rnc, opening);
  // The host's coordinates reach 0.01 m: can they resolve that opening?
  const std::string warning = bondlaw::breaking_opening_warning(opening, T(0.01));
  if (!warning.empty()) std::printf("warning: %s\n", warning.c_str());

  auto state = law.form_bond({}, bond, 0);  // stress-free at formation, overlap 0
  const bondlaw::SphereBody<T> sphere = bondlaw::solid_sphere(R, law.particle()->density);
  const T dt = 0.2 * law.critical_time_step(state, &bond, 0, sphere, sphere).min();  // [s]

  // Sphere 2 pulled away along z at 0.01 m/s; sphere 1 held at the origin.
  const V v2{0, 0, 0.01};
  V x2{0, 0, 2 * R};
  bondlaw::ContactLaw<T>::Event event;
  int steps = 0;
  while (!event.occurred() && steps < 100000) {
    const auto k = bondlaw::checked_contact_kinematics(V{}, V{}, V{}, R, x2, v2, V{}, R, dt);
    // The in-place form gives the same numbers as the pure step, bit for bit.
    auto copy = state;
    bondlaw::ContactLoads<T> loads;
    const auto in_place = law.step_in_place(copy, bond, k, loads);
    const auto r = law.step(state, bond, k);
    if (!(copy == r.state) || in_place.mode != r.event.mode || loads.normal_force != r.loads.normal_force) return 1;
    const auto on = bondlaw::sphere_loads(r.loads, k);  // force and torque on each sphere
    if (on.force1.z != -on.force2.z) return 1;
    state = r.state;
    event = r.event;
    x2 += v2 * dt;
    ++steps;
  }
  std::printf("after %d steps: %s bond broke in %s, fn = %.3g, Fn,b = %.3g N\n", steps, bondlaw::to_string(event.kind),
              bondlaw::to_string(event.mode), event.fn, event.diagnostics.normal_force);
  if (event.mode != bondlaw::FailureMode::tension || state.bond != bondlaw::BondKind::none) return 1;

  // The bond is gone: the contact goes on without bond constants (apart: zero loads).
  const auto k = bondlaw::contact_kinematics(V{}, V{}, V{}, R, x2, v2, V{}, R, dt);
  const auto after = law.step(state, k);
  std::printf("then unbonded: Fn = %g N\n", after.loads.normal_force);

  // A host with its own unbonded contact model steps the bond's share only.
  const auto fresh = law.form_bond({}, bond, 0);
  const auto share = law.step_bond(fresh, bond, bondlaw::contact_kinematics(V{}, V{}, V{}, R, V{0, 0, 2 * R - 1e-9}, V{}, V{}, R, dt));
  std::printf("the bond's share at 1 nm of compression: Fn,b = %.3g N\n", share.loads.normal_force);
  return share.loads.normal_force > 0 ? 0 : 1;
}
