// A free pair of spheres joined by one contact, advanced by the same leapfrog
// scheme as dem.hpp: shared by the stability test and the accuracy study.
#pragma once

#include <bondlaw/bondlaw.hpp>

namespace dem {

template <class T>
struct Body {
  bondlaw::Vec3<T> x{}, v{}, w{};  // position, velocity, angular velocity
  T R{}, m{}, I{};                 // radius, mass, moment of inertia
};

// One step: the law on the pair's kinematics, then leapfrog (no damping).
// Returns the kinematics the law saw.
template <class Law, class T>
bondlaw::ContactKinematics<T> leapfrog_pair(const Law& law, typename Law::State& state, const typename Law::Bond& bond,
                                            Body<T>& a, Body<T>& b, T dt) {
  const auto k = bondlaw::contact_kinematics(a.x, a.v, a.w, a.R, b.x, b.v, b.w, b.R, dt);
  const auto r = law.step(state, bond, k);
  state = r.state;
  const auto l = bondlaw::sphere_loads(r.loads, k);
  a.v += l.force1 * (dt / a.m);
  b.v += l.force2 * (dt / b.m);
  a.w += l.torque1 * (dt / a.I);
  b.w += l.torque2 * (dt / b.I);
  a.x += a.v * dt;
  b.x += b.v * dt;
  return k;
}

}  // namespace dem
