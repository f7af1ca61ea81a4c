// Contact kinematics: the inputs of one step, computed from two spheres'
// states as the 2015 unbonded model defines them (normal from sphere 1 to
// sphere 2, rates from w1 - w2, lever arms R - un/2), and the helper that
// turns a contact's loads into each sphere's force and torque.
//
// Both structs are described once by a field table (FIELD(name, value type,
// kept)); their structure-of-arrays views (batch.hpp) derive from it.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "config.hpp"
#include "parameters.hpp"
#include "vec3.hpp"

namespace bondlaw {

// One step's kinematics of a contact (dt is one per step: a batch keeps it once).
#define BONDLAW_KINEMATICS_FIELDS(FIELD)                                                                   \
  FIELD(normal, Vec3<T>, true)                     /* unit normal, from sphere 1 to sphere 2 */            \
  FIELD(overlap, T, true)                          /* un = R1 + R2 - distance [m]; > 0 in contact */       \
  FIELD(contact_velocity, Vec3<T>, true)           /* of sphere 1's contact point relative to 2's [m/s] */ \
  FIELD(relative_angular_velocity, Vec3<T>, true)  /* w1 - w2 [rad/s] */                                   \
  FIELD(frame_rotation, Vec3<T>, true)             /* of the contact frame over this step [rad] */         \
  FIELD(radius1, T, true)                          /* [m] */                                               \
  FIELD(radius2, T, true)                          /* [m] */

// The loads of a contact: what sphere 1 exerts on sphere 2. Sphere 1 gets the opposite.
#define BONDLAW_LOADS_FIELDS(FIELD)                                         \
  FIELD(force, Vec3<T>, true)      /* total force on sphere 2 [N] */        \
  FIELD(moment, Vec3<T>, true)     /* rolling + twisting moment [N m] */    \
  FIELD(normal_force, T, true)     /* compression positive [N] (unbonded + bond parts) */

#define BONDLAW_PLAIN_MEMBER(name, type, kept) type name{};

template <class T>
struct ContactKinematics {
  using scalar_type = T;
  BONDLAW_KINEMATICS_FIELDS(BONDLAW_PLAIN_MEMBER)
  T dt{};  // [s]
};

template <class T>
struct ContactLoads {
  using scalar_type = T;
  BONDLAW_LOADS_FIELDS(BONDLAW_PLAIN_MEMBER)
};

#undef BONDLAW_PLAIN_MEMBER

// From the branch vector x2 - x1 between the centres, the velocity
// difference v2 - v1, the angular velocities w and the radii R: what a host
// that gathers the pair's differences has (and what contact_kinematics
// computes through). frame_rotation is the pair's rigid rotation over dt:
// the rate of the normal (n x dn/dt) plus the mean spin of the two spheres
// about n.
template <class T>
BONDLAW_HOST_DEVICE inline ContactKinematics<T> relative_contact_kinematics(const Vec3<T>& branch,
                                                                            const Vec3<T>& relative_velocity,
                                                                            const Vec3<T>& w1, T R1,
                                                                            const Vec3<T>& w2, T R2, T dt) noexcept {
  ContactKinematics<T> k;
  const T distance = norm(branch);
  k.normal = branch * (T(1) / distance);
  k.overlap = R1 + R2 - distance;
  const T arm1 = R1 - k.overlap / T(2), arm2 = R2 - k.overlap / T(2);
  // v1 + w1 x (arm1 n) - (v2 + w2 x (-arm2 n)): each sphere's velocity at the contact point.
  k.contact_velocity = cross(w1 * arm1 + w2 * arm2, k.normal) - relative_velocity;
  k.relative_angular_velocity = w1 - w2;
  const Vec3<T> normal_rate = (relative_velocity - k.normal * dot(relative_velocity, k.normal)) * (T(1) / distance);
  const T mean_spin = dot(w1 + w2, k.normal) / T(2);
  k.frame_rotation = (cross(k.normal, normal_rate) + k.normal * mean_spin) * dt;
  k.radius1 = R1;
  k.radius2 = R2;
  k.dt = dt;
  return k;
}

// From the two spheres' positions x, velocities v, angular velocities w and radii R.
template <class T>
BONDLAW_HOST_DEVICE inline ContactKinematics<T> contact_kinematics(const Vec3<T>& x1, const Vec3<T>& v1,
                                                                   const Vec3<T>& w1, T R1, const Vec3<T>& x2,
                                                                   const Vec3<T>& v2, const Vec3<T>& w2, T R2,
                                                                   T dt) noexcept {
  return relative_contact_kinematics(x2 - x1, v2 - v1, w1, R1, w2, R2, dt);
}

namespace detail {
// (Messages built by appending: GCC 12's false -Wrestrict on "x" + std::string, its PR 105329.)
[[noreturn]] inline void invalid_spheres(const std::string& what) {
  std::string message = "bondlaw: contact_kinematics: ";
  message += what;
  throw std::invalid_argument(message);
}
inline std::string vector_text(double x, double y, double z) {
  std::string text = "(";
  text += shortest_text(x);
  text += ", ";
  text += shortest_text(y);
  text += ", ";
  text += shortest_text(z);
  text += ")";
  return text;
}
}  // namespace detail

// contact_kinematics for a host's own input, checked (the per-step form
// above is not: NaN in, NaN state out, from then on): throws
// std::invalid_argument naming a non-finite position, velocity or angular
// velocity, a radius not in (0, inf), a dt not in (0, inf), or centres that
// coincide (no normal).
template <class T>
ContactKinematics<T> checked_contact_kinematics(const Vec3<T>& x1, const Vec3<T>& v1, const Vec3<T>& w1, T R1,
                                                const Vec3<T>& x2, const Vec3<T>& v2, const Vec3<T>& w2, T R2, T dt) {
  const struct {
    const char* name;
    const Vec3<T>& v;
  } vectors[] = {{"x1", x1}, {"v1", v1}, {"w1", w1}, {"x2", x2}, {"v2", v2}, {"w2", w2}};
  for (const auto& [name, v] : vectors)
    if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) {
      std::string what = name;
      what += " = ";
      what += detail::vector_text(double(v.x), double(v.y), double(v.z));
      what += " is not finite";
      detail::invalid_spheres(what);
    }
  const struct {
    const char* name;
    T value;
  } scalars[] = {{"R1", R1}, {"R2", R2}, {"dt", dt}};
  for (const auto& [name, value] : scalars)
    if (!(std::isfinite(value) && value > T(0))) {
      std::string what = name;
      what += " = ";
      what += detail::shortest_text(value);
      what += " is out of range (0, inf)";
      detail::invalid_spheres(what);
    }
  const ContactKinematics<T> k = contact_kinematics(x1, v1, w1, R1, x2, v2, w2, R2, dt);
  if (!(std::isfinite(k.normal.x) && std::isfinite(k.normal.y) && std::isfinite(k.normal.z) &&
        std::isfinite(k.overlap))) {
    std::string what = "the centres x1 = ";
    what += detail::vector_text(double(x1.x), double(x1.y), double(x1.z));
    what += " and x2 = ";
    what += detail::vector_text(double(x2.x), double(x2.y), double(x2.z));
    what += " coincide (or are too close for a normal in this precision)";
    detail::invalid_spheres(what);
  }
  return k;
}

template <class T>
struct SphereLoads {
  Vec3<T> force1{}, torque1{}, force2{}, torque2{};
};

// Each sphere's force and torque about its own centre (lever arms R - un/2).
template <class T>
BONDLAW_HOST_DEVICE inline SphereLoads<T> sphere_loads(const ContactLoads<T>& loads,
                                                      const ContactKinematics<T>& k) noexcept {
  const T arm1 = k.radius1 - k.overlap / T(2), arm2 = k.radius2 - k.overlap / T(2);
  const Vec3<T> n_cross_f = cross(k.normal, loads.force);
  SphereLoads<T> s;
  s.force2 = loads.force;
  s.force1 = -loads.force;
  s.torque1 = -(n_cross_f * arm1) - loads.moment;  // contact point x1 + arm1 n, force -F
  s.torque2 = -(n_cross_f * arm2) + loads.moment;  // contact point x2 - arm2 n, force +F
  return s;
}

}  // namespace bondlaw
