// One bond (Table 2): its constants, built once from the bond's geometry and
// material (Eqs. 3-11; a serial bond's springs in series with Table 1's,
// Fig. 3b), and its springs' loads in a step.
//
// The constants are described once by BONDLAW_BOND_CONSTANT_FIELDS (as the
// contact state by its table in state.hpp): the struct and the
// structure-of-arrays columns derive from it.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "config.hpp"
#include "features.hpp"
#include "geometry.hpp"
#include "parameters.hpp"
#include "state.hpp"
#include "stiffness.hpp"
#include "strength.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"

namespace bondlaw {

// FIELD(name, value type, the features that keep it, initial value).
#define BONDLAW_BOND_CONSTANT_FIELDS(FIELD)                                                                      \
  FIELD(normal_stiffness, T, true, {})    /* parallel: Kn,b (Eq. 3); serial: Kn,p Kn,b/(Kn,p + Kn,b) [N/m] */    \
  FIELD(shear_stiffness, T, true, {})     /* parallel: Ks,b (Eq. 4); serial: in series with Ks,p [N/m] */        \
  FIELD(rolling_stiffness, T, F.rolling, {})    /* Kr,b (Eq. 7), or in series [N m/rad] */                       \
  FIELD(twisting_stiffness, T, F.twisting, {})  /* Kt,b (Eq. 8), or in series [N m/rad] */                       \
  FIELD(strength, BondStrength<T>, true, {})    /* Eqs. 9-11 */                                                  \
  FIELD(radius, T, F.modification2, {})         /* Rb = Db/2 [m] */                                              \
  FIELD(kind, BondKind, true, BondKind::none)   /* parallel (Hb = 0) or serial; none: no bond */                 \
  FIELD(breakable, bool, true, true)            /* false: never checked for failure (Fig. 22's experiment) */

namespace detail {
enum class BondField : int {
#define BONDLAW_ENUMERATE(name, type, enabled, initial) name,
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_ENUMERATE)
#undef BONDLAW_ENUMERATE
};
}  // namespace detail

template <class T, Features F = full_model>
struct BondConstants {
  using scalar_type = T;
  static constexpr Features features = F;
#define BONDLAW_MEMBER(name, type, enabled, initial) \
  [[no_unique_address]] Maybe<(enabled), type, int(detail::BondField::name)> name = initial;
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_MEMBER)
#undef BONDLAW_MEMBER

  friend constexpr bool operator==(const BondConstants&, const BondConstants&) = default;  // field by field
};

// Calls visit("name", b.name...) for each constant the features keep, in table order.
template <class Visit, class Bond, class... More>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr void for_each_bond_field(Visit&& visit, Bond&& b, More&&... more) {
  using T = typename std::remove_cvref_t<Bond>::scalar_type;
  constexpr Features F = std::remove_cvref_t<Bond>::features;
  (void)sizeof(T);
#define BONDLAW_VISIT(name, type, enabled, initial) \
  if constexpr (enabled) visit(#name, b.name, more.name...);
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_VISIT)
#undef BONDLAW_VISIT
}

namespace detail {

// What the step can hold without inf or NaN. It squares the strengths and
// their inverses (Eq. 13) and loads up to them: those must have a finite,
// normal square. Stiffnesses only scale increments and must not be so large
// that a load near the strength needs an overflowing stiffness times
// displacement: at most sqrt(max); the rolling and twisting ones may be 0
// (beta_c -> 0 leaves Table 1 without them), the normal and shear ones not.
// E.g. exp(C2 m) of Eq. 10a overflows for m = Hb/Db >~ 1000 in double.
template <class T, Features F>
void require_representable(const BondConstants<T, F>& b, const typename ParticleParameters<T>::Values& p, T R1, T R2,
                           T Db, T Hb) {
  const T R = harmonic_mean_radius(R1, R2);
  const ContactStiffness<T> at_beta_c = particle_stiffness(p, R, contact_radius(p.contact_size_factor, R));
  const ContactStiffness<T> at_bond = particle_stiffness(p, R, std::max(Db / T(2), contact_radius(p.contact_size_factor, R)));
  T Kr = T(0), Kt = T(0);
  if constexpr (F.rolling) Kr = b.rolling_stiffness;
  if constexpr (F.twisting) Kt = b.twisting_stiffness;
  enum Lower { normal_square, positive, non_negative };
  const struct {
    const char* name;
    T value;
    Lower lower;
  } constants[] = {{"Rnc (Eqs. 9a, 10a: C1 exp(C2 m) n^C3)", b.strength.Rnc, normal_square},
                   {"Rnt (Eq. 9b)", b.strength.Rnt, normal_square},
                   {"1/(Rnc + Rnt) (Eq. 13)", b.strength.inv_normal_range, normal_square},
                   {"2/((Rnc + Rnt) Db) (Eq. 13)", b.strength.inv_moment_range, normal_square},
                   {"Kn,b (Eq. 3, or in series)", b.normal_stiffness, positive},
                   {"Ks,b (Eq. 4, or in series)", b.shear_stiffness, positive},
                   {"Kr,b (Eq. 7, or in series)", Kr, non_negative},
                   {"Kt,b (Eq. 8, or in series)", Kt, non_negative},
                   {"Kn,p (Table 1)", at_beta_c.normal, positive},
                   {"Ks,p (Table 1)", at_beta_c.shear, positive},
                   {"Kr,p (Table 1, Rc = beta_c R)", at_beta_c.rolling, non_negative},
                   {"Kt,p (Table 1, Rc = beta_c R)", at_beta_c.twisting, non_negative},
                   {"Kr,p (Table 1, Rc = Rb)", at_bond.rolling, non_negative},
                   {"Kt,p (Table 1, Rc = Rb)", at_bond.twisting, non_negative}};
  const T low = std::sqrt(std::numeric_limits<T>::min()), high = std::sqrt(std::numeric_limits<T>::max());
  for (const auto& c : constants) {
    const bool above = c.lower == normal_square ? c.value >= low : c.lower == positive ? c.value > T(0) : c.value >= T(0);
    if (above && c.value <= high) continue;  // false for NaN
    std::ostringstream msg;
    msg.precision(6);
    msg << "bondlaw: bond geometry R1 = " << R1 << ", R2 = " << R2 << ", Db = " << Db << ", Hb = " << Hb
        << " (m = Hb/Db = " << Hb / Db << ") gives " << c.name << " = " << c.value << "; valid range: "
        << (c.lower == positive ? "(" : "[") << (c.lower == normal_square ? low : T(0)) << ", " << high
        << "], where the step's squares of loads and strengths stay finite (rescale the units, or use double)";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace detail

// All constants of one bond from its geometry (sphere radii R1, R2, bond
// diameter Db, gap Hb: 0 makes a parallel bond, > 0 a serial one) and
// material: Eqs. 3-4 and 7-10, in series with Table 1 for a serial bond.
// Throws std::invalid_argument naming a bad or unrepresentable geometry.
template <class T, Features F = full_model>
BondConstants<T, F> make_bond_constants(T R1, T R2, T Db, T Hb, const ParticleParameters<T>& particle,
                                        const BondMaterial<T>& material, const FailureFit<T>& fit,
                                        bool breakable = true) {
  detail::require_positive("bond geometry: R1", R1);
  detail::require_positive("bond geometry: R2", R2);
  detail::require_positive("bond geometry: Db", Db);
  detail::require_non_negative("bond geometry: Hb", Hb);
  const T R = harmonic_mean_radius(R1, R2);
  const T Ds = bond_particle_diameter(R);
  detail::require(Db <= Ds, "bond geometry: Db (bond diameter)", Db, "(0, Ds] with Ds = 2R = 4 R1 R2/(R1 + R2)");
  const bool serial = Hb > T(0);
  if constexpr (!F.serial)
    detail::require(!serial, "bond geometry: Hb (serial bonds are switched off)", Hb, "0");

  const auto& mat = material.values();
  const T m = slenderness_ratio(Hb, Db);
  const T n = std::max(size_ratio(Ds, Db), T(1));  // Db <= Ds, guard the rounding of Ds/Db
  // Only Eq. 3 diverges at m = 0 (the regularization, parameters.hpp); Eq. 7 keeps the paper's value.
  T Kn = bond_normal_stiffness(mat.youngs_modulus, Db, std::max(m, mat.min_slenderness), n);
  T Ks = bond_tangential_stiffness(Kn, mat.poisson_ratio);
  T Kr = bond_rolling_stiffness(mat.youngs_modulus, Db, m, n);
  T Kt = bond_twisting_stiffness(Kr, mat.poisson_ratio);
  if (serial) {  // Fig. 3b: in series with Table 1's springs (Rc = beta_c R)
    const auto& p = particle.values();
    const ContactStiffness<T> kp = particle_stiffness(p, R, contact_radius(p.contact_size_factor, R));
    Kn = series_stiffness(kp.normal, Kn);
    Ks = series_stiffness(kp.shear, Ks);
    Kr = series_stiffness(kp.rolling, Kr);
    Kt = series_stiffness(kp.twisting, Kt);
  }
  BondConstants<T, F> b;
  b.kind = serial ? BondKind::serial : BondKind::parallel;
  b.breakable = breakable;
  b.strength = bond_strength(m, n, Db, mat.compressive_strength, mat.tensile_strength, fit.values());
  if constexpr (F.modification2) b.radius = Db / T(2);
  b.normal_stiffness = Kn;
  b.shear_stiffness = Ks;
  if constexpr (F.rolling) b.rolling_stiffness = Kr;
  if constexpr (F.twisting) b.twisting_stiffness = Kt;
  detail::require_representable(b, particle.values(), R1, R2, Db, Hb);
  return b;
}

// The normal opening from formation at which an intact bond breaks in pure
// tension: Eq. 13's tension mode, Fn,b = Kn,b (un - un,ref) = -Rnt (Eq. 9b;
// Kn,b the series spring for a serial bond) [m].
template <class T, Features F>
BONDLAW_HOST_DEVICE inline T tensile_breaking_opening(const BondConstants<T, F>& b) noexcept {
  return b.strength.Rnt / b.normal_stiffness;
}

// The spacing of T's values at `coordinate` (one ulp of the positions a host
// stores): the finest opening its coordinates there can resolve [m].
template <class T>
T coordinate_resolution(T coordinate) noexcept {
  const T x = std::abs(coordinate);
  return std::nextafter(x, std::numeric_limits<T>::infinity()) - x;
}

// A warning (empty: none) where a bond's breaking opening is within 1000 ulps
// of what coordinates of magnitude `coordinate` resolve in T: the opening is
// then the difference of two nearly equal positions and breaks the bond on
// round-off (float: ~1e-10 m at 1 mm, against 3e-14 m for Eb/Ep = 1e6).
template <class T>
std::string breaking_opening_warning(T opening, T coordinate) {
  const T resolution = coordinate_resolution(coordinate);
  if (opening >= T(1000) * resolution) return {};
  std::ostringstream msg;
  msg.precision(3);
  msg << "the smallest bond breaking opening (Rnt/Kn,b) " << opening << " m is within 1000 ulps of what the "
      << (sizeof(T) == sizeof(float) ? "float" : sizeof(T) == sizeof(double) ? "double" : "long double")
      << " coordinates resolve at |x| = " << coordinate << " m (" << resolution << " m a ulp): bonds may break on "
      << "round-off; use " << (sizeof(T) < sizeof(double) ? "double" : "a higher precision")
      << ", coordinates closer to 0, or softer bonds";
  return msg.str();
}

// The loads of the bond springs (Table 2, or the series springs) after this
// step: the normal spring from the overlap since formation, the twisting
// spring advanced by its increment; the shear force and rolling moment come
// turned and incremented (frame_turn.hpp).
template <class T>
struct BondSpringLoads {
  T normal_force;          // Fn,b, compression positive
  Vec3<T> shear_force;     // Fs,b
  Vec3<T> rolling_moment;  // Mr,b (zero without rolling)
  T twisting_moment;       // Mt,b (zero without twisting)
};

template <class T, Features F>
BONDLAW_HOST_DEVICE BONDLAW_INLINE BondSpringLoads<T> bond_spring_loads(const BondConstants<T, F>& b, T overlap,
                                                                        T reference_overlap, const Vec3<T>& shear,
                                                                        const Vec3<T>& rolling,
                                                                        [[maybe_unused]] T twisting_before,
                                                                        [[maybe_unused]] T twist_increment) noexcept {
  BondSpringLoads<T> l{b.normal_stiffness * (overlap - reference_overlap), shear, {}, T(0)};
  if constexpr (F.rolling) l.rolling_moment = rolling;
  if constexpr (F.twisting) l.twisting_moment = twisting_before + twist_increment * b.twisting_stiffness;
  return l;
}

}  // namespace bondlaw
