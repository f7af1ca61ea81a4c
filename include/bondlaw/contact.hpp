// The contact law (Fig. 3): what a host calls once per contact per time
// step. The unbonded contact of Table 1 (unbonded.hpp), the parallel and
// serial bonds of Table 2 (bond.hpp), failure by Eq. 13 (failure.hpp) and the
// post-failure rules of Section 2.5 (post_failure.hpp), composed by the one
// contact-step of step.hpp, which the batched path (batch.hpp) shares.
// docs/contact-law.md is the manual.
#pragma once

#include <algorithm>
#include <cmath>

#include "bond.hpp"
#include "config.hpp"
#include "energy.hpp"
#include "failure.hpp"
#include "features.hpp"
#include "geometry.hpp"
#include "kinematics.hpp"
#include "parameters.hpp"
#include "post_failure.hpp"
#include "state.hpp"
#include "step.hpp"
#include "strength.hpp"
#include "timestep.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"

namespace bondlaw {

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

  // What the one contact-step reads (step.hpp): by value, for the batched pass.
  BONDLAW_HOST_DEVICE detail::StepParameters<T, ContactShrink> step_parameters() const noexcept {
    return {particle_.values(), &fit_, post_failure_.values(), shrink_};
  }

  // Once per bond: all constants from geometry (sphere radii, bond diameter Db,
  // gap Hb; Hb = 0 makes a parallel bond) and material (bond.hpp). Throws
  // std::invalid_argument on bad or unrepresentable geometry.
  Bond make_bond(T R1, T R2, T Db, T Hb, bool breakable = true) const
    requires(bool(F.bonds))
  {
    return make_bond_constants<T, F>(R1, R2, Db, Hb, particle_, material_, fit_, breakable);
  }
  // The same from the bond size ratio beta_b = Db/Ds (Eqs. 15-16: Ds = 2 R, R the harmonic mean radius).
  Bond make_bond_from_ratio(T R1, T R2, T beta_b, T Hb, bool breakable = true) const
    requires(bool(F.bonds))
  {
    return make_bond(R1, R2, bond_diameter(beta_b, T(2) * harmonic_mean_radius(R1, R2)), Hb, breakable);
  }

  // The state of a contact whose bond forms now, at the given overlap (a serial
  // bond forms across its gap: overlap = -Hb). Bond material is deposited
  // stress-free; a parallel bond keeps the unbonded loads the contact carries.
  BONDLAW_HOST_DEVICE State form_bond(const State& before, const Bond& bond, T overlap_at_formation) const noexcept
    requires(bool(F.bonds))
  {
    State s = before;
    s.bond_shear_force = {};
    if constexpr (F.rolling) s.bond_rolling_moment = {};
    if constexpr (F.twisting) s.bond_twisting_moment = T(0);
    s.reference_overlap = overlap_at_formation;
    if constexpr (F.modification2) {
      s.slip = T(0);
      s.slip_displacement = {};
      s.initial_contact_radius = T(0);
    }
    if (bond.kind == BondKind::serial) {  // the gap carried no unbonded load
      s.shear_force = {};
      if constexpr (F.rolling) s.rolling_moment = {};
      if constexpr (F.twisting) s.twisting_moment = T(0);
    }
    s.bond = bond.kind == BondKind::serial ? BondKind::serial : BondKind::parallel;
    return s;
  }

  // One step of a bonded (or formerly bonded) contact: the whole contact.
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Result step(const State& state, const Bond& bond,
                                                const ContactKinematics<T>& k) const noexcept
    requires(bool(F.bonds))
  {
    return pure_step<StepMode::whole_contact>(state, &bond, k);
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
    requires(bool(F.bonds))
  {
    return pure_step<StepMode::bond_only>(state, &bond, k);
  }

  // One step of a contact that has no bond constants (never bonded, or its
  // bond is gone). A state still marked bonded is stepped as unbonded.
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Result step(const State& state, const ContactKinematics<T>& k) const noexcept {
    return pure_step<StepMode::unbonded_contact>(state, nullptr, k);
  }

  // The same three steps in place, for hosts that keep the state in their own
  // arrays: `state` is updated where it lies, `loads` overwritten, the event
  // returned. Same numbers as step() and step_bond(), bit for bit, without the
  // copies of the state in and out of a Result.
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Event step_in_place(State& state, const Bond& bond, const ContactKinematics<T>& k,
                                                        ContactLoads<T>& loads) const noexcept
    requires(bool(F.bonds))
  {
    return advance<StepMode::whole_contact>(state, &bond, k, loads);
  }
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Event step_bond_in_place(State& state, const Bond& bond,
                                                             const ContactKinematics<T>& k,
                                                             ContactLoads<T>& loads) const noexcept
    requires(bool(F.bonds))
  {
    return advance<StepMode::bond_only>(state, &bond, k, loads);
  }
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Event step_in_place(State& state, const ContactKinematics<T>& k,
                                                        ContactLoads<T>& loads) const noexcept {
    return advance<StepMode::unbonded_contact>(state, nullptr, k, loads);
  }

  // Any mode by name, in place (bond may be null for unbonded_contact).
  template <StepMode Mode>
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Event advance(State& state, const Bond* bond, const ContactKinematics<T>& k,
                                                  ContactLoads<T>& loads) const noexcept {
    const detail::StepParameterReferences<T, ContactShrink> parameters{particle_.values(), &fit_,
                                                                      post_failure_.values(), shrink_};
    return detail::contact_step<Mode, detail::Evaluation::branching>(parameters, state, bond, k, loads);
  }

  // Table 1 stiffnesses of the unbonded contact at harmonic radius R; Rc from
  // Modification 2 when `contact_radius_now` > 0, else beta_c R.
  BONDLAW_HOST_DEVICE ContactStiffness<T> particle_stiffness(T R, T contact_radius_now) const noexcept {
    const auto& p = particle_.values();
    return bondlaw::particle_stiffness(
        p, R, contact_radius_now > T(0) ? contact_radius_now : bondlaw::contact_radius(p.contact_size_factor, R));
  }

  // The critical time step of one contact now (timestep.hpp): its stiffness,
  // the two spheres, the lever arms R - un/2 of the overlap un.
  BONDLAW_HOST_DEVICE CriticalTimeStep<T> critical_time_step(const State& s, const Bond* bond, T overlap,
                                                             const SphereBody<T>& sphere1,
                                                             const SphereBody<T>& sphere2) const noexcept {
    return bondlaw::critical_time_step(stiffness(s, bond, sphere1.radius, sphere2.radius),
                                       contact_inertia(sphere1, overlap), contact_inertia(sphere2, overlap));
  }

  // The stiffness a contact presents now in each direction (unbonded: Table 1;
  // parallel: Table 1 + bond; serial: the series springs).
  BONDLAW_HOST_DEVICE ContactStiffness<T> stiffness(const State& s, const Bond* bond, T R1, T R2) const noexcept {
    T Rc0 = T(0);
    if constexpr (F.modification2)
      if (s.initial_contact_radius > T(0)) {  // as the step wears it (post_failure.hpp)
        const T Rc_min = unbonded_radius(R1, R2);
        Rc0 = std::max(Rc_min, shrink_(s.initial_contact_radius, Rc_min, s.slip));
      }
    ContactStiffness<T> k = particle_stiffness(harmonic_mean_radius(R1, R2), Rc0);
    if constexpr (F.bonds) {
      if (bond != nullptr && s.bond != BondKind::none) {
        T Kr = T(0), Kt = T(0);
        if constexpr (F.rolling) Kr = bond->rolling_stiffness;
        if constexpr (F.twisting) Kt = bond->twisting_stiffness;
        if (s.bond == BondKind::serial) return {bond->normal_stiffness, bond->shear_stiffness, Kr, Kt};
        k.normal += bond->normal_stiffness;
        k.shear += bond->shear_stiffness;
        k.rolling += Kr;
        k.twisting += Kt;
      }
    }
    return k;
  }

  // The elastic energy in the contact's springs as the state holds them, at
  // `overlap` (the kinematics' un); `bond` may be null for an unbonded
  // contact (energy.hpp).
  BONDLAW_HOST_DEVICE ContactEnergy<T> elastic_energy(const State& s, const Bond* bond, T overlap, T R1,
                                                      T R2) const noexcept {
    return detail::elastic_energy(particle_.values(), shrink_, s, bond, overlap, R1, R2);
  }

  // Eq. 13 for an intact bond as the state holds it, at `overlap`: fn and the
  // exact fs^2, fr^2, ft^2 of its loads (how close it is to breaking); mode
  // is what the next check would find. For a contact without an intact bond:
  // an empty result (mode intact, every term 0).
  BONDLAW_HOST_DEVICE FailureDiagnostics<T> bond_failure(const State& s, const Bond& bond, T overlap) const noexcept
    requires(bool(F.bonds))
  {
    if (s.bond == BondKind::none) return {};
    Vec3<T> rolling{};
    T twisting = T(0);
    if constexpr (F.rolling) rolling = s.bond_rolling_moment;
    if constexpr (F.twisting) twisting = s.bond_twisting_moment;
    return evaluate_failure(fit_, bond.strength, bond.normal_stiffness * (overlap - s.reference_overlap),
                            squared_norm(s.bond_shear_force), squared_norm(rolling), twisting * twisting);
  }

 private:
  BONDLAW_HOST_DEVICE T unbonded_radius(T R1, T R2) const noexcept {
    return contact_radius(particle_->contact_size_factor, harmonic_mean_radius(R1, R2));
  }

  // The pure steps: the state, loads and event in a Result.
  template <StepMode Mode>
  BONDLAW_HOST_DEVICE BONDLAW_INLINE Result pure_step(const State& state, const Bond* bond,
                                                     const ContactKinematics<T>& k) const noexcept {
    Result r;
    r.state = state;
    r.event = advance<Mode>(r.state, bond, k, r.loads);
    return r;
  }

  ParticleParameters<T> particle_;
  BondMaterial<T> material_;
  FailureFit<T> fit_;
  PostFailureParameters<T> post_failure_;
  ContactShrink shrink_;
};

}  // namespace bondlaw
