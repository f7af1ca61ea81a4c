// Bond geometry (Fig. 4, Eqs. 1 and 15): radii, the two dimensionless ratios
// m = Hb/Db and n = Ds/Db, and the volume of the concave-ended bond cylinder.
#pragma once

#include <cmath>
#include <numbers>

#include "config.hpp"

namespace bondlaw {

// R: harmonic mean of the particle radii (Table 1, Fig. 2); equals R1 for equal spheres.
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr T harmonic_mean_radius(T R1, T R2) noexcept {
  return R1 * (T(2) * R2 / (R1 + R2));  // exactly R1 when R1 == R2
}

// Ds = 2R: the particle diameter the bond geometry uses (Fig. 4).
template <class T>
BONDLAW_HOST_DEVICE constexpr T bond_particle_diameter(T R) noexcept { return T(2) * R; }

// Eq. 15: Db = beta_b Ds.
template <class T>
BONDLAW_HOST_DEVICE constexpr T bond_diameter(T beta_b, T Ds) noexcept { return beta_b * Ds; }

// m = Hb/Db, the bond slenderness ratio (Eq. 3).
template <class T>
BONDLAW_HOST_DEVICE constexpr T slenderness_ratio(T Hb, T Db) noexcept { return Hb / Db; }

// n = Ds/Db, the size ratio (Eq. 3); n >= 1 for a bond no wider than the grain.
template <class T>
BONDLAW_HOST_DEVICE constexpr T size_ratio(T Ds, T Db) noexcept { return Ds / Db; }

// Eq. 1: bond thickness at distance r from the bond axis, written without the
// cancellation of Ds - sqrt(Ds^2 - 4 r^2) for small r.
template <class T>
BONDLAW_HOST_DEVICE inline T bond_thickness(T r, T Hb, T Ds) noexcept {
  const T root = std::sqrt((Ds - T(2) * r) * (Ds + T(2) * r));
  return Hb + T(4) * r * r / (Ds + root);
}

// Volume of a sphere of radius R, 4/3 pi R^3: the solids of a packing (bond content Vb/Vs).
template <class T>
BONDLAW_HOST_DEVICE constexpr T sphere_volume(T R) noexcept {
  return T(4) / T(3) * std::numbers::pi_v<T> * R * R * R;
}

// Volume of bond material: Integral_0^{Db/2} 2 pi r h(r) dr
//   = pi Db^3 [ m/4 + d (3 - d^2)/24 ],  d = n - sqrt(n^2 - 1) = 1/(n + sqrt(n^2 - 1)).
// (Cylinder pi Rb^2 (Hb + Ds) minus the two sphere parts; the form above has
// the n/4 terms cancelled by hand, so it is exact for n -> inf: the lens
// volume pi Db^3/(16 n) between touching grains.)
template <class T>
BONDLAW_HOST_DEVICE inline T bond_volume(T Db, T Hb, T Ds) noexcept {
  const T m = Hb / Db;
  const T n = Ds / Db;
  const T d = T(1) / (n + std::sqrt((n - T(1)) * (n + T(1))));
  return std::numbers::pi_v<T> * Db * Db * Db * (m / T(4) + d * (T(3) - d * d) / T(24));
}

}  // namespace bondlaw
