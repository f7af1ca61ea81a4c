// Building one bond: every constant of Table 2 and Eqs. 3-11 from the bond's
// geometry and material. Called once per bond, when it forms.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "failure.hpp"
#include "geometry.hpp"
#include "parameters.hpp"
#include "stiffness.hpp"
#include "strength.hpp"

namespace bondlaw {

// Fig. 2: a parallel bond sits at a physical contact (Hb = 0), a serial bond
// bridges a gap Hb > 0.
enum class BondType : std::uint8_t { parallel = 0, serial = 1 };

template <class T>
struct BondProperties {
  BondType type = BondType::parallel;
  T Db{};  // bond diameter [m]
  T Hb{};  // minimum bond thickness = gap at formation [m]
  T m{};   // Hb/Db as built
  T n{};   // Ds/Db
  T Kn{};  // Eq. 3 [N/m], at max(m, min_slenderness)
  T Ks{};  // Eq. 4 [N/m]
  T Kr{};  // Eq. 7 [N m/rad], at m (finite at m = 0: no regularization needed)
  T Kt{};  // Eq. 8 [N m/rad]
  BondStrength<T> strength;  // Eqs. 9-10, at the unregularized m
};

// Validates the geometry (throws std::invalid_argument naming the parameter)
// and evaluates Eqs. 3-4, 7-10. Hb = 0 gives a parallel bond, Hb > 0 a serial one.
template <class T>
BondProperties<T> make_bond_properties(T R1, T R2, T Db, T Hb, const BondMaterial<T>& material,
                                       const FailureFit<T>& fit) {
  detail::require_positive("bond geometry: R1", R1);
  detail::require_positive("bond geometry: R2", R2);
  detail::require_positive("bond geometry: Db", Db);
  detail::require_non_negative("bond geometry: Hb", Hb);
  const T R = harmonic_mean_radius(R1, R2);
  const T Ds = bond_particle_diameter(R);
  detail::require(Db <= Ds, "bond geometry: Db (bond diameter)", Db, "(0, Ds] with Ds = 2R = 4 R1 R2/(R1 + R2)");

  const auto& mat = material.values();
  BondProperties<T> b;
  b.type = Hb > T(0) ? BondType::serial : BondType::parallel;
  b.Db = Db;
  b.Hb = Hb;
  b.m = slenderness_ratio(Hb, Db);
  b.n = std::max(size_ratio(Ds, Db), T(1));  // Db <= Ds, guard the rounding of Ds/Db
  // Only Eq. 3 diverges at m = 0; Eq. 7 is finite there and keeps the paper's value.
  b.Kn = bond_normal_stiffness(mat.youngs_modulus, Db, std::max(b.m, mat.min_slenderness), b.n);
  b.Ks = bond_tangential_stiffness(b.Kn, mat.poisson_ratio);
  b.Kr = bond_rolling_stiffness(mat.youngs_modulus, Db, b.m, b.n);
  b.Kt = bond_twisting_stiffness(b.Kr, mat.poisson_ratio);
  b.strength = bond_strength(b.m, b.n, Db, mat.compressive_strength, mat.tensile_strength, fit.values());
  return b;
}

}  // namespace bondlaw
