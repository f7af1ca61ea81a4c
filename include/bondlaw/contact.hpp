// The contact law: one side-effect-free step per contact per time step, for
// unbonded contacts (Table 1), parallel bonds (Fig. 3a: unbonded contact and
// bond side by side) and serial bonds (Fig. 3b: particle and bond springs in
// series, locked while intact), with failure (Eq. 13) and the post-failure
// rules of Section 2.5. docs/contact-law.md is the manual.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "bond.hpp"
#include "config.hpp"
#include "failure.hpp"
#include "features.hpp"
#include "geometry.hpp"
#include "kinematics.hpp"
#include "parameters.hpp"
#include "post_failure.hpp"
#include "stiffness.hpp"
#include "strength.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"

namespace bondlaw {

// Which bond, if any, a contact carries now.
enum class BondState : std::uint8_t { none = 0, parallel = 1, serial = 2 };

// The mutable history of one contact. Zero-initialised it is a fresh
// unbonded contact. All loads are those sphere 1 exerts on sphere 2, in
// global coordinates; moments along the normal are stored as scalars.
template <class T, Features F = full_model>
struct ContactState {
  static_assert(F.consistent(), "inconsistent Features: modifications and serial bonds need bonds; "
                                "Modification 1 needs serial bonds");
  Vec3<T> shear_force{};                                                     // Fs,p [N]
  [[no_unique_address]] Maybe<F.rolling, Vec3<T>, 1> rolling_moment{};       // Mr,p [N m]
  [[no_unique_address]] Maybe<F.twisting, T, 2> twisting_moment{};           // Mt,p [N m]
  [[no_unique_address]] Maybe<F.bonds, Vec3<T>, 3> bond_shear_force{};       // Fs,b (serial: the series spring) [N]
  [[no_unique_address]] Maybe<F.bonds && F.rolling, Vec3<T>, 4> bond_rolling_moment{};  // Mr,b [N m]
  [[no_unique_address]] Maybe<F.bonds && F.twisting, T, 5> bond_twisting_moment{};      // Mt,b [N m]
  // Intact bond: the overlap at formation, where the bond springs carry no
  // load. Otherwise: un0 of Eq. 14 for the unbonded normal spring.
  [[no_unique_address]] Maybe<F.bonds, T, 6> reference_overlap{};            // [m]
  [[no_unique_address]] Maybe<F.modification2, T, 7> slip{};                 // S since breakage [m]
  [[no_unique_address]] Maybe<F.modification2, T, 8> initial_contact_radius{};  // Rb at breakage, 0: none [m]
  [[no_unique_address]] Maybe<F.bonds, BondState, 9> bond{};

  friend constexpr bool operator==(const ContactState&, const ContactState&) = default;  // field by field
};

// The constants of one bond, built once by ContactLaw::make_bond.
template <class T, Features F = full_model>
struct BondConstants {
  T normal_stiffness{};  // parallel: Kn,b (Eq. 3); serial: Kn,p Kn,b/(Kn,p + Kn,b) [N/m]
  T shear_stiffness{};   // parallel: Ks,b (Eq. 4); serial: in series with Ks,p [N/m]
  [[no_unique_address]] Maybe<F.rolling, T, 1> rolling_stiffness{};    // Kr,b (Eq. 7), or in series [N m/rad]
  [[no_unique_address]] Maybe<F.twisting, T, 2> twisting_stiffness{};  // Kt,b (Eq. 8), or in series [N m/rad]
  BondStrength<T> strength{};                                          // Eqs. 9-11
  [[no_unique_address]] Maybe<F.modification2, T, 3> radius{};         // Rb = Db/2 [m]
  BondType type = BondType::parallel;
  bool breakable = true;  // false: never checked for failure (the paper's Fig. 22 experiment)
};

// Loads carried by the bond at breakage (what the events report with diagnostics on).
template <class T>
struct BreakageDiagnostics {
  T fs2{}, fr2{}, ft2{};    // Eq. 13 terms at breakage (0 for compression and tension modes)
  T normal_force{};         // Fn,b, compression positive [N]
  Vec3<T> shear_force{};    // Fs,b [N]
  Vec3<T> rolling_moment{}; // Mr,b [N m]
  T twisting_moment{};      // Mt,b [N m]
};

template <class T, Features F = full_model>
struct BreakageEvent {
  FailureMode mode = FailureMode::intact;  // intact: no breakage this step
  BondType type = BondType::parallel;
  T fn{};                                  // dimensionless normal force at breakage
  [[no_unique_address]] Maybe<F.diagnostics, BreakageDiagnostics<T>, 1> diagnostics{};

  BONDLAW_HOST_DEVICE constexpr bool occurred() const noexcept { return mode != FailureMode::intact; }
};

template <class T, Features F = full_model>
struct StepResult {
  ContactState<T, F> state;
  ContactLoads<T> loads;
  BreakageEvent<T, F> event;
};

// Stiffness of a contact in each direction, for the time-step helper.
template <class T>
struct ContactStiffness {
  T normal{}, shear{}, rolling{}, twisting{};
};

// Elastic energy held by one set of springs, 0.5 load^2 / stiffness [J].
template <class T>
struct SpringEnergy {
  T normal{}, shear{}, rolling{}, twisting{};

  BONDLAW_HOST_DEVICE constexpr T total() const noexcept { return normal + shear + rolling + twisting; }
};

// The elastic energy of a contact now: the unbonded (particle) springs of
// Table 1 and the bond springs of Table 2. An intact serial bond's series
// springs carry one load each: 0.5 F^2/Kp in the particle spring and
// 0.5 F^2 (1/K - 1/Kp) in the bond spring, K the series stiffness.
template <class T>
struct ContactEnergy {
  SpringEnergy<T> particle, bond;

  BONDLAW_HOST_DEVICE constexpr T total() const noexcept { return particle.total() + bond.total(); }
};

namespace detail {

// dst = v, component by component: GCC copies a whole [[no_unique_address]]
// member through the stack instead.
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE void store(Vec3<T>& dst, const Vec3<T>& v) noexcept {
  dst.x = v.x;
  dst.y = v.y;
  dst.z = v.z;
}

// Advances a stored tangent-plane vector by one step: turns it with the
// contact frame (the Cayley rotation by the frame's rotation vector theta:
// exactly orthogonal, angle within |theta|^3/12 of |theta|), adds this step's
// increment `rate * scale` (a relative velocity times K dt) and projects the
// sum onto the new tangent plane, once: P (R v + rate scale) is the turned
// vector plus K times the tangential increment, with the increment's own
// projection saved. R = I + g M, M = H + H^2, H = [h]x, h = theta/2,
// g = 2 / (1 + |h|^2); M and g are built once per step and shared by all
// stored vectors, g applied last so that its division is off the path to
// M v. A vector along the new normal is projected to ~0: no NaN.
template <class T>
struct FrameTurn {
  Vec3<T> row_x, row_y, row_z;  // M by rows
  Vec3<T> normal;               // the new normal
  T gain;                       // g

  BONDLAW_HOST_DEVICE BONDLAW_INLINE Vec3<T> operator()(const Vec3<T>& v, const Vec3<T>& rate,
                                                        T scale) const noexcept {
    const Vec3<T> w = v + Vec3<T>{dot(row_x, v), dot(row_y, v), dot(row_z, v)} * gain + rate * scale;
    return w - normal * dot(w, normal);
  }
};

#if (defined(__GNUC__) || defined(__clang__)) && !defined(__CUDACC__) && !defined(BONDLAW_NO_PAIRED_TURN)
#define BONDLAW_PAIRED_TURN 1
// The widest vector register the build targets: four lanes of a type wider
// than it would go through memory (double without AVX: 2.6x slower).
#if defined(__AVX__)
#define BONDLAW_VECTOR_BYTES 32
#else
#define BONDLAW_VECTOR_BYTES 16
#endif
// A vector of `Lanes` values of T (GCC/Clang vector extension).
template <class T, int Lanes>
struct LanesOf {
  typedef T type __attribute__((vector_size(Lanes * sizeof(T))));
};

// FrameTurn's operations on the lanes of vectors (x, y, z: the components
// of several stored vectors; rate and scale: each lane's increment), in place.
template <class P, class T>
BONDLAW_INLINE void turn_lanes(const FrameTurn<T>& t, P& x, P& y, P& z, const P& rate_x, const P& rate_y,
                               const P& rate_z, const P& scale) noexcept {
  const P mx = t.row_x.x * x + t.row_x.y * y + t.row_x.z * z;
  const P my = t.row_y.x * x + t.row_y.y * y + t.row_y.z * z;
  const P mz = t.row_z.x * x + t.row_z.y * y + t.row_z.z * z;
  const P wx = x + mx * t.gain + rate_x * scale;
  const P wy = y + my * t.gain + rate_y * scale;
  const P wz = z + mz * t.gain + rate_z * scale;
  const P along = wx * t.normal.x + wy * t.normal.y + wz * t.normal.z;
  x = wx - t.normal.x * along;
  y = wy - t.normal.y * along;
  z = wz - t.normal.z * along;
}
#endif

// Two vectors advanced at once, lane by lane the same operations as
// FrameTurn's: on a CPU one 2-wide operation does the work of two scalar ones.
template <class T>
struct VectorPair {
  Vec3<T> first, second;
};

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE VectorPair<T> advance_pair(const FrameTurn<T>& t, const Vec3<T>& a,
                                                              const Vec3<T>& rate_a, T scale_a, const Vec3<T>& b,
                                                              const Vec3<T>& rate_b, T scale_b) noexcept {
#ifdef BONDLAW_PAIRED_TURN
  using P = typename LanesOf<T, 2>::type;
  P x{a.x, b.x}, y{a.y, b.y}, z{a.z, b.z};
  turn_lanes(t, x, y, z, P{rate_a.x, rate_b.x}, P{rate_a.y, rate_b.y}, P{rate_a.z, rate_b.z}, P{scale_a, scale_b});
  return {{x[0], y[0], z[0]}, {x[1], y[1], z[1]}};
#else
  return {t(a, rate_a, scale_a), t(b, rate_b, scale_b)};
#endif
}

// Four vectors at once (an intact parallel bond: the unbonded shear force
// and rolling moment, the bond's two), lane by lane FrameTurn's operations.
template <class T>
struct VectorQuad {
  Vec3<T> v[4];
};

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE VectorQuad<T> advance_quad(const FrameTurn<T>& t, const Vec3<T>& v0, const Vec3<T>& v1,
                                                              const Vec3<T>& v2, const Vec3<T>& v3,
                                                              const Vec3<T>& rate_even, const Vec3<T>& rate_odd, T scale0,
                                                              T scale1, T scale2, T scale3) noexcept {
#ifdef BONDLAW_PAIRED_TURN
  if constexpr (sizeof(T) * 4 > BONDLAW_VECTOR_BYTES) {  // the bond's two as a pair, as advance_bond_springs does
    const VectorPair<T> bond = advance_pair(t, v2, rate_even, scale2, v3, rate_odd, scale3);
    return {{t(v0, rate_even, scale0), t(v1, rate_odd, scale1), bond.first, bond.second}};
  } else {
    using Q = typename LanesOf<T, 4>::type;
    Q x{v0.x, v1.x, v2.x, v3.x}, y{v0.y, v1.y, v2.y, v3.y}, z{v0.z, v1.z, v2.z, v3.z};
    turn_lanes(t, x, y, z, Q{rate_even.x, rate_odd.x, rate_even.x, rate_odd.x},
               Q{rate_even.y, rate_odd.y, rate_even.y, rate_odd.y}, Q{rate_even.z, rate_odd.z, rate_even.z, rate_odd.z},
               Q{scale0, scale1, scale2, scale3});
    return {{{x[0], y[0], z[0]}, {x[1], y[1], z[1]}, {x[2], y[2], z[2]}, {x[3], y[3], z[3]}}};
  }
#else
  return {{t(v0, rate_even, scale0), t(v1, rate_odd, scale1), t(v2, rate_even, scale2), t(v3, rate_odd, scale3)}};
#endif
}

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE FrameTurn<T> frame_turn(const Vec3<T>& frame_rotation, const Vec3<T>& normal) noexcept {
  const Vec3<T> h = frame_rotation * T(0.5);
  const T hxy = h.x * h.y, hxz = h.x * h.z, hyz = h.y * h.z;
  const T hxx = h.x * h.x, hyy = h.y * h.y, hzz = h.z * h.z;
  const T g = T(2) / (T(1) + (hxx + hyy + hzz));  // |h|^2 from the squares M needs anyway
  return {{-(hyy + hzz), hxy - h.z, hxz + h.y},
          {hxy + h.z, -(hxx + hzz), hyz - h.x},
          {hxz - h.y, hyz + h.x, -(hxx + hyy)},
          normal,
          g};
}

// The same step vector by vector, without the matrix: cheaper where only
// the two unbonded vectors turn (no bonds in the feature set).
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE T frame_gain(const Vec3<T>& half_rotation) noexcept {
  return T(2) / (T(1) + squared_norm(half_rotation));
}

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE Vec3<T> turn_with_frame(Vec3<T> v, const Vec3<T>& half_rotation, T gain,
                                                           const Vec3<T>& normal, const Vec3<T>& rate,
                                                           T scale) noexcept {
  const Vec3<T> hv = cross(half_rotation, v);
  v += (hv + cross(half_rotation, hv)) * gain + rate * scale;
  return v - normal * dot(v, normal);
}

// The tangential part of a rate times dt: what Modification 2's slip adds.
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE Vec3<T> tangential_increment(const Vec3<T>& rate, const Vec3<T>& normal,
                                                                T dt) noexcept {
  return (rate - normal * dot(rate, normal)) * dt;
}

// Scales v back onto |v| <= limit (limit >= 0): the slider and the roller.
template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE Vec3<T> limit_magnitude(Vec3<T> v, T limit) noexcept {
  const T m2 = squared_norm(v);
  if (m2 > limit * limit) v *= limit / std::sqrt(m2);  // m2 > 0 here
  return v;
}

template <class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr T limit_value(T v, T limit) noexcept {
  return std::min(std::max(v, -limit), limit);
}

}  // namespace detail

template <class T, Features F = full_model, class ContactShrink = LinearContactShrink<T>>
class ContactLaw {
 public:
  using State = ContactState<T, F>;
  using Bond = BondConstants<T, F>;
  using Result = StepResult<T, F>;
  using Event = BreakageEvent<T, F>;
  static constexpr Features features = F;

  explicit ContactLaw(const ParticleParameters<T>& particle = ParticleParameters<T>{},
                      const BondMaterial<T>& material = BondMaterial<T>{}, const FailureFit<T>& fit = FailureFit<T>{},
                      const PostFailureParameters<T>& post_failure = PostFailureParameters<T>{},
                      ContactShrink shrink = ContactShrink{})
      : particle_(particle), material_(material), fit_(fit), post_failure_(post_failure), shrink_(shrink) {}

  BONDLAW_HOST_DEVICE const ParticleParameters<T>& particle() const noexcept { return particle_; }
  BONDLAW_HOST_DEVICE const BondMaterial<T>& material() const noexcept { return material_; }
  BONDLAW_HOST_DEVICE const FailureFit<T>& fit() const noexcept { return fit_; }
  BONDLAW_HOST_DEVICE const PostFailureParameters<T>& post_failure() const noexcept { return post_failure_; }
  BONDLAW_HOST_DEVICE const ContactShrink& contact_shrink() const noexcept { return shrink_; }

  // Once per bond: all constants from geometry (sphere radii, bond diameter Db,
  // gap Hb; Hb = 0 makes a parallel bond) and material. Throws
  // std::invalid_argument on bad geometry.
  Bond make_bond(T R1, T R2, T Db, T Hb, bool breakable = true) const
    requires(F.bonds)
  {
    const BondProperties<T> p = make_bond_properties(R1, R2, Db, Hb, material_, fit_);
    if constexpr (!F.serial)
      detail::require(p.type == BondType::parallel, "bond geometry: Hb (serial bonds are switched off)", Hb, "0");
    Bond b;
    b.type = p.type;
    b.breakable = breakable;
    b.strength = p.strength;
    if constexpr (F.modification2) b.radius = Db / T(2);
    T Kn = p.Kn, Ks = p.Ks, Kr = p.Kr, Kt = p.Kt;
    if (p.type == BondType::serial) {
      const ContactStiffness<T> particle_k = particle_stiffness(harmonic_mean_radius(R1, R2), T(0));
      Kn = series_stiffness(particle_k.normal, Kn);
      Ks = series_stiffness(particle_k.shear, Ks);
      Kr = series_stiffness(particle_k.rolling, Kr);
      Kt = series_stiffness(particle_k.twisting, Kt);
    }
    b.normal_stiffness = Kn;
    b.shear_stiffness = Ks;
    if constexpr (F.rolling) b.rolling_stiffness = Kr;
    if constexpr (F.twisting) b.twisting_stiffness = Kt;
    require_representable(b, R1, R2, Db, Hb);
    return b;
  }

  // The state of a contact whose bond forms now, at the given overlap (a serial
  // bond forms across its gap: overlap = -Hb). Bond material is deposited
  // stress-free; a parallel bond keeps the unbonded loads the contact carries.
  BONDLAW_HOST_DEVICE State form_bond(const State& before, const Bond& bond, T overlap_at_formation) const noexcept
    requires(F.bonds)
  {
    State s = before;
    s.bond_shear_force = {};
    if constexpr (F.rolling) s.bond_rolling_moment = {};
    if constexpr (F.twisting) s.bond_twisting_moment = T(0);
    s.reference_overlap = overlap_at_formation;
    if constexpr (F.modification2) {
      s.slip = T(0);
      s.initial_contact_radius = T(0);
    }
    if (bond.type == BondType::serial) {  // the gap carried no unbonded load
      s.shear_force = {};
      if constexpr (F.rolling) s.rolling_moment = {};
      if constexpr (F.twisting) s.twisting_moment = T(0);
    }
    s.bond = bond.type == BondType::serial ? BondState::serial : BondState::parallel;
    return s;
  }

  // One step of a bonded (or formerly bonded) contact.
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Result step(const State& state, const Bond& bond,
                                                const ContactKinematics<T>& k) const noexcept
    requires(F.bonds)
  {
    return pure_step<true, true>(state, &bond, k);
  }

  // The bond's share only, for a host whose own contact model supplies the
  // unbonded contact (LAMMPS pair granular, say): a parallel bond gives its
  // Table 2 springs alone (the unbonded history in `state` is left as it is);
  // an intact serial bond is the whole contact, as in step(). On breakage the
  // state is the post-failure one, as in step(): a parallel bond is gone with
  // zero loads; a serial bond's loads are those of the post-failure contact
  // (Modification 1), which step(state, k) carries on.
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Result step_bond(const State& state, const Bond& bond,
                                                     const ContactKinematics<T>& k) const noexcept
    requires(F.bonds)
  {
    return pure_step<true, false>(state, &bond, k);
  }

  // One step of a contact that has no bond constants (never bonded, or its
  // bond is gone). A state still marked bonded is stepped as unbonded.
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Result step(const State& state, const ContactKinematics<T>& k) const noexcept {
    return pure_step<false, true>(state, nullptr, k);
  }

  // The same three steps in place, for hosts that keep the state in their own
  // arrays: `state` is updated where it lies, `loads` overwritten, the event
  // returned. Same numbers as step() and step_bond(), bit for bit, without the
  // copies of the state in and out of a Result.
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Event step_in_place(State& state, const Bond& bond, const ContactKinematics<T>& k,
                                                        ContactLoads<T>& loads) const noexcept
    requires(F.bonds)
  {
    return step_impl<true, true>(state, state, &bond, k, loads);
  }
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Event step_bond_in_place(State& state, const Bond& bond,
                                                             const ContactKinematics<T>& k,
                                                             ContactLoads<T>& loads) const noexcept
    requires(F.bonds)
  {
    return step_impl<true, false>(state, state, &bond, k, loads);
  }
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Event step_in_place(State& state, const ContactKinematics<T>& k,
                                                        ContactLoads<T>& loads) const noexcept {
    return step_impl<false, true>(state, state, nullptr, k, loads);
  }

  // Table 1 stiffnesses of the unbonded contact at harmonic radius R; Rc from
  // Modification 2 when `contact_radius` > 0, else beta_c R.
  BONDLAW_HOST_DEVICE ContactStiffness<T> particle_stiffness(T R, T contact_radius_now) const noexcept {
    const auto& p = particle_.values();
    const T Rc = contact_radius_now > T(0) ? contact_radius_now : bondlaw::contact_radius(p.contact_size_factor, R);
    const T Kn = particle_normal_stiffness(p.youngs_modulus, R);
    const T Ks = particle_tangential_stiffness(Kn, p.stiffness_ratio);
    return {Kn, Ks, particle_rolling_stiffness(Kn, Rc), particle_twisting_stiffness(Ks, Rc)};
  }

  // The stiffness a contact presents now in each direction (unbonded: Table 1;
  // parallel: Table 1 + bond; serial: the series springs).
  BONDLAW_HOST_DEVICE ContactStiffness<T> stiffness(const State& s, const Bond* bond, T R1, T R2) const noexcept {
    T Rc0 = T(0);
    if constexpr (F.modification2)
      Rc0 = s.initial_contact_radius > T(0) ? shrink_(s.initial_contact_radius, unbonded_radius(R1, R2), s.slip) : T(0);
    ContactStiffness<T> k = particle_stiffness(harmonic_mean_radius(R1, R2), Rc0);
    if constexpr (F.bonds) {
      if (bond != nullptr && s.bond != BondState::none) {
        T Kr = T(0), Kt = T(0);
        if constexpr (F.rolling) Kr = bond->rolling_stiffness;
        if constexpr (F.twisting) Kt = bond->twisting_stiffness;
        if (s.bond == BondState::serial) return {bond->normal_stiffness, bond->shear_stiffness, Kr, Kt};
        k.normal += bond->normal_stiffness;
        k.shear += bond->shear_stiffness;
        k.rolling += Kr;
        k.twisting += Kt;
      }
    }
    return k;
  }

  // The elastic energy in the contact's springs as the state holds them, at
  // `overlap` (the kinematics' un); `bond` may be null for an unbonded contact.
  BONDLAW_HOST_DEVICE ContactEnergy<T> elastic_energy(const State& s, const Bond* bond, T overlap, T R1,
                                                      T R2) const noexcept {
    ContactEnergy<T> e;
    const T R = harmonic_mean_radius(R1, R2);
    // No load, no energy: also where a stiffness is 0 (beta_c -> 0) or a direction is switched off.
    const auto half_squared_over = [](T load_squared, T stiffness) {
      return load_squared > T(0) ? T(0.5) * load_squared / stiffness : T(0);
    };
    Vec3<T> rolling_p{}, rolling_b{};
    T twisting_p = T(0), twisting_b = T(0);
    if constexpr (F.rolling) rolling_p = s.rolling_moment;
    if constexpr (F.twisting) twisting_p = s.twisting_moment;
    if constexpr (F.bonds) {
      if constexpr (F.rolling) rolling_b = s.bond_rolling_moment;
      if constexpr (F.twisting) twisting_b = s.bond_twisting_moment;
      if (bond != nullptr && s.bond == BondState::serial) {  // locked series springs, one load each
        const ContactStiffness<T> kp = particle_stiffness(R, T(0));
        const T Fn = bond->normal_stiffness * (overlap - s.reference_overlap);
        const T loads_squared[4] = {Fn * Fn, squared_norm(s.bond_shear_force), squared_norm(rolling_b),
                                    twisting_b * twisting_b};
        const T series[4] = {bond->normal_stiffness, bond->shear_stiffness, rolling_stiffness_of(*bond),
                             twisting_stiffness_of(*bond)};
        const T particle_k[4] = {kp.normal, kp.shear, kp.rolling, kp.twisting};
        T* particle_out[4] = {&e.particle.normal, &e.particle.shear, &e.particle.rolling, &e.particle.twisting};
        T* bond_out[4] = {&e.bond.normal, &e.bond.shear, &e.bond.rolling, &e.bond.twisting};
        for (int d = 0; d < 4; ++d) {
          if (!(loads_squared[d] > T(0))) continue;
          *particle_out[d] = half_squared_over(loads_squared[d], particle_k[d]);
          *bond_out[d] = half_squared_over(loads_squared[d], series[d]) - *particle_out[d];
        }
        return e;
      }
    }
    T un0 = T(0), Rc_now = T(0);
    if constexpr (F.bonds) un0 = s.bond == BondState::none ? s.reference_overlap : T(0);
    if constexpr (F.modification2)
      Rc_now = s.initial_contact_radius > T(0) ? shrink_(s.initial_contact_radius, unbonded_radius(R1, R2), s.slip)
                                                : T(0);
    const ContactStiffness<T> kp = particle_stiffness(R, Rc_now);
    const T Fn_p = std::max(T(0), kp.normal * (overlap - un0));
    e.particle.normal = half_squared_over(Fn_p * Fn_p, kp.normal);
    e.particle.shear = half_squared_over(squared_norm(s.shear_force), kp.shear);
    if constexpr (F.rolling) e.particle.rolling = half_squared_over(squared_norm(rolling_p), kp.rolling);
    if constexpr (F.twisting) e.particle.twisting = half_squared_over(twisting_p * twisting_p, kp.twisting);
    if constexpr (F.bonds) {
      if (bond != nullptr && s.bond == BondState::parallel) {
        const T stretch = overlap - s.reference_overlap;
        e.bond.normal = T(0.5) * bond->normal_stiffness * stretch * stretch;
        e.bond.shear = half_squared_over(squared_norm(s.bond_shear_force), bond->shear_stiffness);
        if constexpr (F.rolling) e.bond.rolling = half_squared_over(squared_norm(rolling_b), bond->rolling_stiffness);
        if constexpr (F.twisting)
          e.bond.twisting = half_squared_over(twisting_b * twisting_b, bond->twisting_stiffness);
      }
    }
    return e;
  }

  // Eq. 13 for an intact bond as the state holds it, at `overlap`: fn and the
  // exact fs^2, fr^2, ft^2 of its loads (how close it is to breaking); mode
  // is what the next check would find. For a contact without an intact bond:
  // an empty result (mode intact, every term 0).
  BONDLAW_HOST_DEVICE FailureDiagnostics<T> bond_failure(const State& s, const Bond& bond, T overlap) const noexcept
    requires(F.bonds)
  {
    if (s.bond == BondState::none) return {};
    Vec3<T> rolling{};
    T twisting = T(0);
    if constexpr (F.rolling) rolling = s.bond_rolling_moment;
    if constexpr (F.twisting) twisting = s.bond_twisting_moment;
    return evaluate_failure(fit_, bond.strength, bond.normal_stiffness * (overlap - s.reference_overlap),
                            squared_norm(s.bond_shear_force), squared_norm(rolling), twisting * twisting);
  }

 private:
  BONDLAW_HOST_DEVICE static T rolling_stiffness_of([[maybe_unused]] const Bond& b) noexcept {
    if constexpr (F.rolling) return b.rolling_stiffness;
    else return T(1);  // never used: no rolling load
  }
  BONDLAW_HOST_DEVICE static T twisting_stiffness_of([[maybe_unused]] const Bond& b) noexcept {
    if constexpr (F.twisting) return b.twisting_stiffness;
    else return T(1);
  }

  // What the step can hold without inf or NaN. It squares the strengths and
  // their inverses (Eq. 13) and loads up to them: those must have a finite,
  // normal square. Stiffnesses only scale increments and must not be so
  // large that a load near the strength would need an overflowing stiffness
  // times displacement: at most sqrt(max); the rolling and twisting ones may
  // be 0 (beta_c -> 0 leaves Table 1 without them), the normal and shear ones
  // not. E.g. exp(C2 m) of Eq. 10a overflows for m = Hb/Db >~ 1000 in double.
  void require_representable(const Bond& b, T R1, T R2, T Db, T Hb) const {
    const T R = harmonic_mean_radius(R1, R2);
    const ContactStiffness<T> at_beta_c = particle_stiffness(R, T(0));
    const ContactStiffness<T> at_bond = particle_stiffness(R, std::max(Db / T(2), unbonded_radius(R1, R2)));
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
          << (c.lower == normal_square ? "[" : c.lower == positive ? "(" : "[")
          << (c.lower == normal_square ? low : T(0)) << ", " << high
          << "], where the step's squares of loads and strengths stay finite (rescale the units, or use double)";
      throw std::invalid_argument(msg.str());
    }
  }

  BONDLAW_HOST_DEVICE T unbonded_radius(T R1, T R2) const noexcept {
    return contact_radius(particle_->contact_size_factor, harmonic_mean_radius(R1, R2));
  }

  // The pure steps: the state, loads and event in a Result.
  template <bool WithBond, bool WithUnbonded>
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Result pure_step(const State& state, const Bond* bond,
                                                     const ContactKinematics<T>& k) const noexcept {
    Result r;
    r.event = step_impl<WithBond, WithUnbonded>(state, r.state, bond, k, r.loads);
    return r;
  }

  // The step itself. `before` and `after` may be the same object: the state
  // is worked on where `after` lies, through a restrict pointer (nothing else
  // the step reads can alias it, so values stay in registers between uses);
  // the kinematics are a local copy, the cold paths take and return values.
  template <bool WithBond, bool WithUnbonded>
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Event step_impl(const State& before, State& after, const Bond* __restrict bond,
                                                     const ContactKinematics<T>& kinematics,
                                                     ContactLoads<T>& loads_out) const noexcept;

  // The loads of the bond springs (Table 2, or the series springs) after this
  // step's increments; the springs themselves are in the state.
  struct BondLoads {
    T normal_force;          // Fn,b, compression positive
    Vec3<T> rolling_moment;  // Mr,b
    T twisting_moment;       // Mt,b
    T Mr2, Mt2;              // |Mr,b|^2, Mt,b^2 for Eq. 13
  };

  BONDLAW_HOST_DEVICE BONDLAW_INLINE BondLoads advance_bond_springs(State& s, const Bond& bond,
                                                                    const ContactKinematics<T>& k,
                                                                    const detail::FrameTurn<T>& turn,
                                                                    [[maybe_unused]] T twist_increment) const noexcept {
    if constexpr (F.rolling)
      return store_bond_springs(
          s, bond, k,
          detail::advance_pair(turn, s.bond_shear_force, k.contact_velocity, bond.shear_stiffness * k.dt,
                               s.bond_rolling_moment, k.relative_angular_velocity, bond.rolling_stiffness * k.dt),
          twist_increment);
    else
      return store_bond_springs(
          s, bond, k, {turn(s.bond_shear_force, k.contact_velocity, bond.shear_stiffness * k.dt), {}},
          twist_increment);
  }

  // The bond springs' new shear force and rolling moment (turned, with this
  // step's increment) into the state; the twisting spring; the loads. New
  // values are stored once (component by component) and used from the
  // locals; GCC otherwise keeps copies of them on the stack and reads them back.
  BONDLAW_HOST_DEVICE BONDLAW_INLINE BondLoads store_bond_springs(State& s, const Bond& bond,
                                                                  const ContactKinematics<T>& k,
                                                                  const detail::VectorPair<T>& turned,
                                                                  [[maybe_unused]] T twist_increment) const noexcept {
    Vec3<T> rolling{};
    T twisting = T(0), Mr2 = T(0), Mt2 = T(0);
    detail::store(s.bond_shear_force, turned.first);
    if constexpr (F.rolling) {
      rolling = turned.second;
      detail::store(s.bond_rolling_moment, rolling);
      Mr2 = squared_norm(rolling);
    }
    if constexpr (F.twisting) {
      twisting = s.bond_twisting_moment + twist_increment * bond.twisting_stiffness;
      s.bond_twisting_moment = twisting;
      Mt2 = twisting * twisting;
    }
    return {bond.normal_stiffness * (k.overlap - s.reference_overlap), rolling, twisting, Mr2, Mt2};
  }

  // The breakage event (with the exact Eq. 13 terms when diagnostics are on),
  // from the bond springs in `s` as this step left them. The state comes by
  // reference (it is in memory anyway), so the hot path builds nothing for
  // this cold call.
  BONDLAW_HOST_DEVICE BONDLAW_COLD Event breakage_event([[maybe_unused]] const Bond& bond, BondType type,
                                                      FailureDiagnostics<T> f, [[maybe_unused]] T normal_force,
                                                      [[maybe_unused]] const State& s) const noexcept {
    Event e;
    e.mode = f.mode;
    e.type = type;
    e.fn = f.fn;
    if constexpr (F.diagnostics) {
      auto& out = e.diagnostics;
      out.normal_force = normal_force;
      out.shear_force = s.bond_shear_force;
      if constexpr (F.rolling) out.rolling_moment = s.bond_rolling_moment;
      if constexpr (F.twisting) out.twisting_moment = s.bond_twisting_moment;
      const FailureDiagnostics<T> d =
          evaluate_failure(fit_, bond.strength, normal_force, squared_norm(out.shear_force),
                           squared_norm(out.rolling_moment), out.twisting_moment * out.twisting_moment);
      out.fs2 = d.fs2;
      out.fr2 = d.fr2;
      out.ft2 = d.ft2;
    }
    return e;
  }

  // Breakage of a serial bond: Modification 1 and the hand-over of the bond's
  // loads to the unbonded contact (then limited by its peaks). The history it
  // needs comes by value, so that the hot path's state stays in registers.
  struct SerialBondHistory {
    T reference_overlap;     // overlap at formation
    Vec3<T> shear_force;     // Fs,b
    Vec3<T> rolling_moment;  // Mr,b (zero without rolling)
    T twisting_moment;       // Mt,b (zero without twisting)
  };

  // The post-failure contact of a broken serial bond: its state (in r.state)
  // and loads; r.event is left empty. The unbonded history of an intact
  // serial bond is zero (locked), so the new state follows from the bond's.
  BONDLAW_HOST_DEVICE BONDLAW_COLD Result break_serial(SerialBondHistory h, const Bond& bond, T fn, T Fn,
                                                      Vec3<T> n, T overlap, T R1, T R2, T Kn_p) const noexcept;

  ParticleParameters<T> particle_;
  BondMaterial<T> material_;
  FailureFit<T> fit_;
  PostFailureParameters<T> post_failure_;
  ContactShrink shrink_;
};

template <class T, Features F, class ContactShrink>
template <bool WithBond, bool WithUnbonded>
BONDLAW_HOST_DEVICE BONDLAW_INLINE auto ContactLaw<T, F, ContactShrink>::step_impl(
    const State& before, State& after, const Bond* __restrict bond, const ContactKinematics<T>& kinematics,
    ContactLoads<T>& loads_out) const noexcept -> Event {
  const auto& p = particle_.values();
  const ContactKinematics<T> k = kinematics;  // a local: stores to the state cannot alias it
  if (&before != &after) after = before;
  State* __restrict state = &after;  // from here on the state is reached only through this pointer
  State& s = *state;
  Event event{};
  const Vec3<T> n = k.normal;

  [[maybe_unused]] BondState bond_state = BondState::none;
  if constexpr (F.bonds && WithBond) bond_state = s.bond;

  // Objectivity: stored vectors turn with the contact frame, then take this
  // step's increment (Tables 1 and 2: u_s dt, w_r dt, w_t dt), the sum
  // projected onto the new tangent plane. Only the vectors in use turn: the
  // bond's are zero without a bond, the unbonded ones zero while a serial
  // bond holds (turning a zero vector gives exactly zero). With bonds up to
  // four vectors turn, by one matrix: with rolling all four as one 4-wide
  // set (an intact serial bond: the bond's two as a 2-wide pair); without
  // bonds the two unbonded ones are cheaper turned one by one.
  [[maybe_unused]] detail::FrameTurn<T> turn{};
  [[maybe_unused]] Vec3<T> half_rotation{};
  [[maybe_unused]] T gain{};
  if constexpr (F.bonds) {
    turn = detail::frame_turn(k.frame_rotation, n);
  } else {
    half_rotation = k.frame_rotation * T(0.5);
    gain = detail::frame_gain(half_rotation);
  }
  const auto advance = [&](const Vec3<T>& v, const Vec3<T>& rate, T scale) {
    if constexpr (F.bonds)
      return turn(v, rate, scale);
    else
      return detail::turn_with_frame(v, half_rotation, gain, n, rate, scale);
  };
  const Vec3<T>& shear_rate = k.contact_velocity;             // its normal part is projected away
  const Vec3<T>& rolling_rate = k.relative_angular_velocity;  // likewise
  [[maybe_unused]] const T twist_increment = dot(k.relative_angular_velocity, n) * k.dt;

  [[maybe_unused]] const T R = harmonic_mean_radius(k.radius1, k.radius2);
  [[maybe_unused]] const T Kn_p = particle_normal_stiffness(p.youngs_modulus, R);

  // The loads, summed over the springs in use (normal force, shear force,
  // rolling and twisting moments) and assembled once: F = Fn n + Fs,
  // M = Mr + Mt n.
  T Fn = T(0), Mt = T(0);
  Vec3<T> Fs{}, Mr{};
  const auto assemble = [&] {
    ContactLoads<T> l{n * Fn + Fs, {}, Fn};
    if constexpr (F.rolling) l.moment = Mr;
    if constexpr (F.twisting) l.moment = l.moment + n * Mt;
    return l;
  };

  // Serial bond, intact: one set of series springs, locked (no slider,
  // roller or twister), tension transmitted.
  if constexpr (F.serial && WithBond) {
    if (bond_state == BondState::serial) {
      const BondLoads b = advance_bond_springs(s, *bond, k, turn, twist_increment);
      Fn = b.normal_force;
      Fs = s.bond_shear_force;
      Mr = b.rolling_moment;
      Mt = b.twisting_moment;
      // The loads go straight to loads_out: through a local that the cold
      // path may replace, GCC copied them via the stack in 32-byte blocks,
      // each waiting on the scalar stores just made (the minimal serial
      // step ran at 18 ns instead of 10).
      if (bond->breakable) {
        const FailureDiagnostics<T> f =
            check_failure(fit_, bond->strength, Fn, squared_norm(s.bond_shear_force), b.Mr2, b.Mt2);
        if (!f.intact()) {
          event = breakage_event(*bond, BondType::serial, f, Fn, s);
          SerialBondHistory history{s.reference_overlap, s.bond_shear_force, {}, T(0)};
          if constexpr (F.rolling) history.rolling_moment = s.bond_rolling_moment;
          if constexpr (F.twisting) history.twisting_moment = s.bond_twisting_moment;
          const Result broken = break_serial(history, *bond, f.fn, Fn, n, k.overlap, k.radius1, k.radius2, Kn_p);
          s = broken.state;
          loads_out = broken.loads;
          return event;
        }
      }
      loads_out = assemble();
      return event;
    }
  }

  // With a bond and rolling, the four tangent-plane vectors turn as one
  // 4-wide set; the bond's two are used only if the bond is an intact
  // parallel one (a serial bond returned above).
  constexpr bool turn_four = WithUnbonded && WithBond && F.bonds && F.rolling;
  [[maybe_unused]] detail::VectorPair<T> bond_turned{};

  // Unbonded contact, Table 1 (alone, or beside an intact parallel bond).
  if constexpr (WithUnbonded) {
    T un0 = T(0);
    if constexpr (F.bonds) un0 = bond_state == BondState::none ? s.reference_overlap : T(0);
    const T Fn_p = std::max(T(0), Kn_p * (k.overlap - un0));
    const T Ks_p = particle_tangential_stiffness(Kn_p, p.stiffness_ratio);
    [[maybe_unused]] T Rc = contact_radius(p.contact_size_factor, R);
    if constexpr (F.modification2 && (F.rolling || F.twisting)) {  // Rc matters to the roller and twister only
      if (s.initial_contact_radius > T(0)) {  // Modification 2: wears from Rb down to beta_c R
        s.slip += norm(detail::tangential_increment(shear_rate, n, k.dt));
        Rc = std::max(Rc, shrink_(s.initial_contact_radius, Rc, s.slip));
      }
    }
    Vec3<T> shear_turned, rolling_turned{};
    if constexpr (turn_four) {
      const detail::VectorQuad<T> q = detail::advance_quad(
          turn, s.shear_force, s.rolling_moment, s.bond_shear_force, s.bond_rolling_moment, shear_rate, rolling_rate,
          Ks_p * k.dt, particle_rolling_stiffness(Kn_p, Rc) * k.dt, bond->shear_stiffness * k.dt,
          bond->rolling_stiffness * k.dt);
      shear_turned = q.v[0];
      rolling_turned = q.v[1];
      bond_turned = {q.v[2], q.v[3]};
    } else {
      shear_turned = advance(s.shear_force, shear_rate, Ks_p * k.dt);
      if constexpr (F.rolling)
        rolling_turned = advance(s.rolling_moment, rolling_rate, particle_rolling_stiffness(Kn_p, Rc) * k.dt);
    }
    s.shear_force = detail::limit_magnitude(shear_turned, sliding_limit(p.friction, Fn_p));
    Fn = Fn_p;
    Fs = s.shear_force;
    if constexpr (F.rolling) {
      s.rolling_moment = detail::limit_magnitude(rolling_turned, rolling_limit(p.crushing_factor, Fn_p, Rc));
      Mr = s.rolling_moment;
    }
    if constexpr (F.twisting) {
      s.twisting_moment = detail::limit_value(s.twisting_moment + twist_increment * particle_twisting_stiffness(Ks_p, Rc),
                                              twisting_limit(p.friction, Fn_p, Rc));
      Mt = s.twisting_moment;
    }
  }

  // Parallel bond, intact: Table 2 springs beside the unbonded contact.
  if constexpr (F.bonds && WithBond) {
    if (bond_state == BondState::parallel) {
      BondLoads b;
      if constexpr (turn_four)
        b = store_bond_springs(s, *bond, k, bond_turned, twist_increment);
      else
        b = advance_bond_springs(s, *bond, k, turn, twist_increment);
      FailureDiagnostics<T> f;
      if (bond->breakable)
        f = check_failure(fit_, bond->strength, b.normal_force, squared_norm(s.bond_shear_force), b.Mr2, b.Mt2);
      if (f.intact()) {
        Fn += b.normal_force;
        Fs += s.bond_shear_force;
        Mr += b.rolling_moment;
        Mt += b.twisting_moment;
      } else {  // breakage removes the bond loads at once; the physical contact goes on
        event = breakage_event(*bond, BondType::parallel, f, b.normal_force, s);
        s.bond = BondState::none;
        s.reference_overlap = T(0);  // a parallel bond uses no Modification 1
        s.bond_shear_force = {};
        if constexpr (F.rolling) s.bond_rolling_moment = {};
        if constexpr (F.twisting) s.bond_twisting_moment = T(0);
        if constexpr (F.modification2) {
          s.slip = T(0);
          s.initial_contact_radius = bond->radius > unbonded_radius(k.radius1, k.radius2) ? bond->radius : T(0);
        }
      }
    }
  }
  loads_out = assemble();
  return event;
}

template <class T, Features F, class ContactShrink>
BONDLAW_HOST_DEVICE BONDLAW_COLD auto ContactLaw<T, F, ContactShrink>::break_serial(
    [[maybe_unused]] SerialBondHistory h, [[maybe_unused]] const Bond& bond, [[maybe_unused]] T fn,
    [[maybe_unused]] T Fn, [[maybe_unused]] Vec3<T> n, [[maybe_unused]] T overlap, [[maybe_unused]] T R1,
    [[maybe_unused]] T R2, [[maybe_unused]] T Kn_p) const noexcept -> Result {
  Result r{};
  if constexpr (F.serial) {
    State& s = r.state;  // zero: bond springs and unbonded history alike
    const auto& p = particle_.values();
    T un0 = T(0);
    if constexpr (F.modification1)
      un0 = reference_overlap_after_breakage(fn, Fn, overlap, h.reference_overlap, Kn_p, post_failure_->crushed_fn);
    s.reference_overlap = un0;
    s.bond = BondState::none;
    const T Fn_p = std::max(T(0), Kn_p * (overlap - un0));
    [[maybe_unused]] T Rc = unbonded_radius(R1, R2);
    if constexpr (F.modification2) {
      s.slip = T(0);
      s.initial_contact_radius = bond.radius > Rc ? bond.radius : T(0);
      Rc = std::max(Rc, T(s.initial_contact_radius));
    }
    // The bond's tangential loads pass to the unbonded contact, limited by its peaks.
    s.shear_force = detail::limit_magnitude(h.shear_force, sliding_limit(p.friction, Fn_p));
    r.loads = {n * Fn_p + s.shear_force, Vec3<T>{}, Fn_p};
    if constexpr (F.rolling) {
      s.rolling_moment = detail::limit_magnitude(h.rolling_moment, rolling_limit(p.crushing_factor, Fn_p, Rc));
      r.loads.moment = s.rolling_moment;
    }
    if constexpr (F.twisting) {
      s.twisting_moment = detail::limit_value(h.twisting_moment, twisting_limit(p.friction, Fn_p, Rc));
      r.loads.moment += n * s.twisting_moment;
    }
  }
  return r;
}

}  // namespace bondlaw
