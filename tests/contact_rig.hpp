// The imposed-motion rig shared by the contact-law tests: one contact with a
// fixed normal (+z), stepped by the law as a host would.
#pragma once

#include <bondlaw/bondlaw.hpp>

#include "test_support.hpp"

namespace rig {

template <class T>
constexpr T R0 = T(1e-4);  // sphere radius of the tests [m]

// Imposes relative motion on one contact with a fixed normal (+z) and steps the law.
template <class T, bondlaw::Features F = bondlaw::full_model>
struct Rig {
  using Law = bondlaw::ContactLaw<T, F>;
  Law law;
  typename Law::State s{};
  typename Law::Bond bond{};
  bool bonded = false;
  bondlaw::ContactKinematics<T> k{};

  explicit Rig(Law l = Law{}) : law(l) {
    k.normal = {0, 0, 1};
    k.radius1 = k.radius2 = R0<T>;
    k.dt = T(1e-7);
  }

  void form(T Db, T Hb, bool breakable = true) {
    bond = law.make_bond(R0<T>, R0<T>, Db, Hb, breakable);
    k.overlap = -Hb;
    s = law.form_bond(s, bond, k.overlap);
    bonded = true;
  }

  // Overlap change, relative shear displacement of the contact points, relative rotation (w1 - w2) dt.
  typename Law::Result move(T d_overlap, bondlaw::Vec3<T> d_shear, bondlaw::Vec3<T> d_rotation = {}) {
    k.overlap += d_overlap;
    k.contact_velocity = d_shear * (T(1) / k.dt) + bondlaw::Vec3<T>{0, 0, d_overlap / k.dt};
    k.relative_angular_velocity = d_rotation * (T(1) / k.dt);
    auto r = bonded ? law.step(s, bond, k) : law.step(s, k);
    s = r.state;
    return r;
  }

  T Kn_p() const { return T(2) * law.particle()->youngs_modulus * R0<T>; }
  T Rc() const { return law.particle()->contact_size_factor * R0<T>; }
};

template <class T>
T tol() {
  return sizeof(T) == 4 ? T(2e-5) : T(1e-12);
}

}  // namespace rig
