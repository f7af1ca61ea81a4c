// One contact-step, written once: the composition of Fig. 3. The unbonded
// contact of Table 1 alone; beside an intact parallel bond (Fig. 3a, Table
// 2's springs added); or an intact serial bond, whose particle and bond
// springs act in series and are locked (Fig. 3b). Failure by Eq. 13; on
// breakage the post-failure rules of Section 2.5 hand the contact over.
//
// The same function serves the scalar step (ContactLaw::step and friends,
// a CUDA thread) and the batched pass (batch.hpp): evaluated with branches
// and early exits for one contact, or branch-free with selects for a loop
// over contacts that vectorizes. Both do the same arithmetic, so they agree
// bit for bit (without FMA contraction; tests/test_batch.cpp, every feature
// set). The branch-free form stops short of breakage: it reports the
// contacts that Eq. 13's fast bound cannot prove intact, and the batched
// pass steps those with the scalar step.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "bond.hpp"
#include "config.hpp"
#include "energy.hpp"
#include "failure.hpp"
#include "features.hpp"
#include "frame_turn.hpp"
#include "kinematics.hpp"
#include "parameters.hpp"
#include "post_failure.hpp"
#include "state.hpp"
#include "strength.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"

namespace bondlaw {

// What a step covers: the whole contact (ContactLaw::step); the bond's share
// only, for a host whose own contact model supplies the unbonded contact
// (step_bond); or a contact without bond constants (never bonded, or its
// bond gone).
enum class StepMode { whole_contact, bond_only, unbonded_contact };

namespace detail {

template <class V>
inline constexpr bool is_vec3 = false;
template <class T>
inline constexpr bool is_vec3<Vec3<T>> = true;

// The parameters one step reads. By value for a loop over contacts (it keeps
// them in registers: loads through a reference could alias its stores); by
// reference for the scalar step (a copy into a temporary, read back field by
// field, stalls on store forwarding: docs/performance.md).
template <class T, class Shrink>
struct StepParameters {
  typename ParticleParameters<T>::Values particle;
  const FailureFit<T>* fit;
  typename PostFailureParameters<T>::Values post;  // Section 2.5's rules
  Shrink shrink;                                    // Modification 2's wear of the contact radius
};
template <class T, class Shrink>
struct StepParameterReferences {
  const typename ParticleParameters<T>::Values& particle;
  const FailureFit<T>* fit;
  const typename PostFailureParameters<T>::Values& post;
  const Shrink& shrink;
};

// Energy accounting: the work a spring's peak dissipated this step, from the
// turned spring before (`before`), after (`after`) and its elastic trial
// (`trial`): the trapezoidal work of the load on the step's increment less
// the change of 0.5 load^2/K, which is (before + after).(trial - after)/(2K)
// (0 where the peak did not act).
template <class V, class T>
BONDLAW_HOST_DEVICE BONDLAW_INLINE T dissipated(const V& before, const V& after, const V& trial, T stiffness) noexcept {
  T work;
  if constexpr (is_vec3<V>) work = dot(before + after, trial - after);
  else work = (before + after) * (trial - after);
  return stiffness > T(0) ? work / (T(2) * stiffness) : T(0);
}

// dst = value: a Vec3 component by component (frame_turn.hpp).
template <class V>
BONDLAW_HOST_DEVICE BONDLAW_INLINE void commit(V& dst, const V& value) noexcept {
  if constexpr (is_vec3<V>) store(dst, value);
  else dst = value;
}

// What a branch-free step leaves to its caller, lane by lane (written to
// plain bools: GCC keeps a struct of them in memory and will not vectorize):
// the bond must go to the exact check (the step returns it: discard the
// whole step); the unbonded springs stay as they were (an intact serial bond
// locks them); the bond springs stay as they were (a contact without a bond
// keeps its zeros).
struct LaneKeeps {
  bool& unbonded;
  bool& bond;
};

// The breakage event, with the exact Eq. 13 terms when diagnostics are on,
// from the bond springs in `s` as this step left them. Cold: by reference,
// so that the hot path builds nothing for it.
template <class T, Features F>
BONDLAW_HOST_DEVICE BONDLAW_COLD BreakageEvent<T, F> breakage_event(
    [[maybe_unused]] const FailureFit<T>& fit, [[maybe_unused]] const BondConstants<T, F>& bond, BondKind kind,
    FailureDiagnostics<T> f, [[maybe_unused]] T normal_force, [[maybe_unused]] const ContactState<T, F>& s) noexcept {
  BreakageEvent<T, F> e;
  e.mode = f.mode;
  e.kind = kind;
  e.fn = f.fn;
  if constexpr (F.diagnostics) {
    auto& out = e.diagnostics;
    out.normal_force = normal_force;
    out.shear_force = s.bond_shear_force;
    if constexpr (F.rolling) out.rolling_moment = s.bond_rolling_moment;
    if constexpr (F.twisting) out.twisting_moment = s.bond_twisting_moment;
    const FailureDiagnostics<T> d =
        evaluate_failure(fit, bond.strength, normal_force, squared_norm(out.shear_force),
                         squared_norm(out.rolling_moment), out.twisting_moment * out.twisting_moment);
    out.fs2 = d.fs2;
    out.fr2 = d.fr2;
    out.ft2 = d.ft2;
  }
  return e;
}

// Energy accounting at breakage: the elastic energy the breakage took from
// the contact's springs, the bond's before less what the hand-over left
// (`whole`: the unbonded springs' change counts too; the energy fields of
// the state carry on through the hand-over).
template <class T, Features F, class Parameters>
BONDLAW_HOST_DEVICE BONDLAW_COLD void record_released_energy(BreakageEvent<T, F>& event, ContactState<T, F>& s,
                                                             const ContactState<T, F>& before,
                                                             const BondConstants<T, F>* bond, const Parameters& law,
                                                             const ContactKinematics<T>& k, bool whole) noexcept {
  if constexpr (F.energy && F.bonds) {
    const ContactEnergy<T> e0 = elastic_energy(law.particle, law.shrink, before, bond, k.overlap, k.radius1, k.radius2);
    const ContactEnergy<T> e1 = elastic_energy(law.particle, law.shrink, s, bond, k.overlap, k.radius1, k.radius2);
    const T released = whole ? e0.total() - e1.total() : e0.bond.total() - e1.bond.total();
    event.released_energy = released;
    s.sliding_dissipation = before.sliding_dissipation;
    s.rolling_dissipation = before.rolling_dissipation;
    s.twisting_dissipation = before.twisting_dissipation;
    s.released_energy = before.released_energy + released;
  }
}

// One step of one contact. `state` is advanced where it lies (nothing else
// the step reads may alias it), `loads_out` overwritten. Branching: returns
// the breakage event and, on breakage, leaves the post-failure state.
// Branch-free: returns whether the bond must go to the exact check (then the
// caller discards the step and steps the contact with the branching form);
// `state` takes every new value and `keeps` says which to keep; `bin_of`
// maps fn to the fast bound's bin in the caller's index type.
// Branch-free, the bond's kind comes as `lane_kind`, an integer as wide as T
// (a byte-wide value in the loop makes GCC step twice the contacts a vector
// holds, and spill: docs/performance.md); `state.bond` is not read.
template <StepMode Mode, Evaluation E, class T, Features F, class Parameters, class BinOf = IntBin,
          class LaneKind = BondKind>
BONDLAW_HOST_DEVICE BONDLAW_INLINE auto contact_step(const Parameters& law, ContactState<T, F>& state,
                                                     const BondConstants<T, F>* __restrict bond,
                                                     const ContactKinematics<T>& kinematics, ContactLoads<T>& loads_out,
                                                     [[maybe_unused]] BinOf bin_of = {},
                                                     [[maybe_unused]] LaneKind lane_kind = {},
                                                     [[maybe_unused]] LaneKeeps* keeps = nullptr) noexcept {
  constexpr bool branching = E == Evaluation::branching;
  constexpr bool with_bond = Mode != StepMode::unbonded_contact && F.bonds;
  constexpr bool with_unbonded = Mode != StepMode::bond_only;
  const auto& p = law.particle;
  const ContactKinematics<T> k = kinematics;  // a local: stores to the state cannot alias it
  ContactState<T, F>* __restrict state_pointer = &state;  // from here on the state is reached only through this
  ContactState<T, F>& s = *state_pointer;
  [[maybe_unused]] BreakageEvent<T, F> event{};
  [[maybe_unused]] bool must_check = false;
  const Vec3<T> n = k.normal;

  [[maybe_unused]] LaneKind kind = LaneKind(BondKind::none);
  if constexpr (with_bond) kind = branching ? LaneKind(s.bond) : lane_kind;
  [[maybe_unused]] const bool serial = kind == LaneKind(BondKind::serial);
  [[maybe_unused]] const bool parallel = kind == LaneKind(BondKind::parallel);
  [[maybe_unused]] const bool bonded = kind != LaneKind(BondKind::none);

  // Objectivity: stored vectors turn with the contact frame, then take this
  // step's increment (Tables 1 and 2: u_s dt, w_r dt, w_t dt), the sum
  // projected onto the new tangent plane (frame_turn.hpp). With bonds by one
  // matrix for up to four vectors, kept as plain locals (a loop over
  // contacts does not vectorize with the struct alive across it); without,
  // vector by vector. Turning a zero vector gives exactly zero.
  [[maybe_unused]] Vec3<T> row_x{}, row_y{}, row_z{}, half_rotation{};
  [[maybe_unused]] T gain{};
  if constexpr (F.bonds) {
    const FrameTurn<T> t = frame_turn(k.frame_rotation, n);
    row_x = t.row_x;
    row_y = t.row_y;
    row_z = t.row_z;
    gain = t.gain;
  } else {
    half_rotation = k.frame_rotation * T(0.5);
    gain = frame_gain(half_rotation);
  }
  [[maybe_unused]] const auto turn = [&]() BONDLAW_LAMBDA_INLINE { return FrameTurn<T>{row_x, row_y, row_z, n, gain}; };
  const auto advance = [&](const Vec3<T>& v, const Vec3<T>& rate, T scale) BONDLAW_LAMBDA_INLINE {
    if constexpr (F.bonds) return turn()(v, rate, scale);
    else return turn_with_frame(v, half_rotation, gain, n, rate, scale);
  };
  const Vec3<T>& shear_rate = k.contact_velocity;             // its normal part is projected away
  const Vec3<T>& rolling_rate = k.relative_angular_velocity;  // likewise
  [[maybe_unused]] const T twist_increment = dot(k.relative_angular_velocity, n) * k.dt;
  [[maybe_unused]] const T R = harmonic_mean_radius(k.radius1, k.radius2);
  [[maybe_unused]] const T Kn_p = particle_normal_stiffness(p.youngs_modulus, R);

  // The loads, summed over the springs in use and assembled once: F = Fn n + Fs, M = Mr + Mt n.
  T Fn = T(0), Mt = T(0);
  Vec3<T> Fs{}, Mr{};
  const auto assemble = [&]() BONDLAW_LAMBDA_INLINE {
    ContactLoads<T> l{n * Fn + Fs, {}, Fn};
    if constexpr (F.rolling) l.moment = Mr;
    if constexpr (F.twisting) l.moment = l.moment + n * Mt;
    return l;
  };

  // The bond springs (Table 2, or in series), from their two stored vectors
  // turned and incremented; stored back.
  [[maybe_unused]] const auto turn_bond = [&]() BONDLAW_LAMBDA_INLINE -> VectorPair<T> {
    VectorPair<T> v{};
    if constexpr (with_bond) {
      if constexpr (branching && F.rolling) {  // as a 2-wide pair (the same operations, lane by lane)
        v = advance_pair(turn(), s.bond_shear_force, shear_rate, bond->shear_stiffness * k.dt,
                         s.bond_rolling_moment, rolling_rate, bond->rolling_stiffness * k.dt);
      } else {
        v.first = advance(s.bond_shear_force, shear_rate, bond->shear_stiffness * k.dt);
        if constexpr (F.rolling) v.second = advance(s.bond_rolling_moment, rolling_rate, bond->rolling_stiffness * k.dt);
      }
    }
    return v;
  };
  [[maybe_unused]] const auto bond_springs = [&](const VectorPair<T>& turned) BONDLAW_LAMBDA_INLINE {
    BondSpringLoads<T> b{};
    if constexpr (with_bond) {
      T twisting_before = T(0);
      if constexpr (F.twisting) twisting_before = s.bond_twisting_moment;
      b = bond_spring_loads(*bond, k.overlap, s.reference_overlap, turned.first, turned.second, twisting_before,
                            twist_increment);
      commit(s.bond_shear_force, b.shear_force);
      if constexpr (F.rolling) commit(s.bond_rolling_moment, b.rolling_moment);
      if constexpr (F.twisting) commit(s.bond_twisting_moment, b.twisting_moment);
    }
    return b;
  };

  // Serial bond, intact (branching: the whole contact, returned here; the
  // branch-free form picks the same loads at the end).
  if constexpr (with_bond && F.serial && branching) {
    if (serial) {
      const BondSpringLoads<T> b = bond_springs(turn_bond());
      Fn = b.normal_force;
      Fs = b.shear_force;
      Mr = b.rolling_moment;
      Mt = b.twisting_moment;
      // The loads go straight to loads_out (docs/performance.md: through a
      // local the cold path may replace, GCC copied them via the stack).
      if (bond->breakable) {
        const FailureDiagnostics<T> f =
            check_failure(*law.fit, bond->strength, Fn, squared_norm(Fs), squared_norm(Mr), Mt * Mt);
        if (!f.intact()) {
          event = breakage_event(*law.fit, *bond, BondKind::serial, f, Fn, s);
          [[maybe_unused]] const ContactState<T, F> before = s;
          const SerialBondHistory<T> history{s.reference_overlap, Fs, Mr, Mt};
          hand_over_serial_bond(s, loads_out, history, *bond, p, law.post, f.fn, Fn, n, k.overlap,
                                contact_radius(p.contact_size_factor, R), Kn_p);
          if constexpr (F.energy)  // the whole contact was the series springs: all of it is this step's
            record_released_energy(event, s, before, bond, law, k, true);
          return event;
        }
      }
      loads_out = assemble();
      return event;
    }
  }

  // Unbonded contact, Table 1 (alone, or beside an intact parallel bond).
  // Branch-free, a serial bond's lanes compute it too and keep it locked
  // (LaneKeeps::unbonded).
  // With a bond and rolling, the scalar step turns the four tangent-plane
  // vectors (the bond's two too) as one 4-wide set: the same operations.
  constexpr bool turn_four = branching && with_unbonded && with_bond && F.rolling;
  [[maybe_unused]] VectorPair<T> bond_turned{};
  if constexpr (with_unbonded) {
    T un0 = T(0);
    if constexpr (F.bonds) un0 = bonded ? T(0) : s.reference_overlap;
    const T Fn_p = particle_normal_force(Kn_p, k.overlap, un0);
    const T Ks_p = particle_tangential_stiffness(Kn_p, p.stiffness_ratio);
    [[maybe_unused]] T Rc = contact_radius(p.contact_size_factor, R);
    // The stored moments, before this step's increment (Modification 2 may scale them).
    [[maybe_unused]] Vec3<T> rolling_before{};
    [[maybe_unused]] T twisting_before = T(0), stiffness_ratio = T(1);
    if constexpr (F.rolling) rolling_before = s.rolling_moment;
    if constexpr (F.twisting) twisting_before = s.twisting_moment;
    if constexpr (F.modification2 && (F.rolling || F.twisting)) {  // Rc matters to the roller and twister only
      if (!branching || s.initial_contact_radius > T(0)) {          // Modification 2: wears from Rb down
        T slip = s.slip;
        Vec3<T> slip_displacement = s.slip_displacement;
        const Wear<T> wear = worn_contact_radius<E>(
            slip, slip_displacement, advance(s.slip_displacement, shear_rate, k.dt),
            norm(tangential_increment(shear_rate, n, k.dt)), s.initial_contact_radius, Rc, law.post.slip_measure,
            law.shrink);
        commit(s.slip, slip);
        commit(s.slip_displacement, slip_displacement);
        Rc = wear.contact_radius;
        if (law.post.shrinking_moments == ShrinkingMoments::scale_with_stiffness) stiffness_ratio = wear.stiffness_ratio;
        rolling_before = rolling_before * stiffness_ratio;  // the elastic rotation kept: M = K theta
        twisting_before = twisting_before * stiffness_ratio;
      }
    }
    [[maybe_unused]] const T Kr_p = particle_rolling_stiffness(Kn_p, Rc);
    Vec3<T> shear_turned, rolling_turned{};
    if constexpr (turn_four) {
      const VectorQuad<T> q = advance_quad(turn(), s.shear_force, rolling_before, s.bond_shear_force,
                                           s.bond_rolling_moment, shear_rate, rolling_rate, Ks_p * k.dt, Kr_p * k.dt,
                                           bond->shear_stiffness * k.dt, bond->rolling_stiffness * k.dt);
      shear_turned = q.v[0];
      rolling_turned = q.v[1];
      bond_turned = {q.v[2], q.v[3]};
    } else {
      shear_turned = advance(s.shear_force, shear_rate, Ks_p * k.dt);
      if constexpr (F.rolling) rolling_turned = advance(rolling_before, rolling_rate, Kr_p * k.dt);
    }
    const UnbondedSpringLoads<T> u = unbonded_spring_loads<E, F.rolling, F.twisting>(
        p, Fn_p, Ks_p, Rc, shear_turned, rolling_turned, twisting_before, twist_increment);
    if constexpr (F.energy) {  // what the slider, roller and twister dissipate, and what wear took
      const Vec3<T> shear_old = shear_turned - tangential_increment(shear_rate, n, Ks_p * k.dt);
      commit(s.sliding_dissipation, s.sliding_dissipation + dissipated(shear_old, u.shear_force, shear_turned, Ks_p));
      // Wear: 0.5 M^2/K before less 0.5 (r M)^2/(r K) after = 0.5 (1 - r)/r |M|^2/K with M and K after.
      const T worn = T(0.5) * (T(1) - stiffness_ratio) / stiffness_ratio;
      if constexpr (F.rolling) {
        const Vec3<T> rolling_old = rolling_turned - tangential_increment(rolling_rate, n, Kr_p * k.dt);
        commit(s.rolling_dissipation,
               s.rolling_dissipation + dissipated(rolling_old, u.rolling_moment, rolling_turned, Kr_p) +
                   (Kr_p > T(0) ? worn * squared_norm(rolling_before) / Kr_p : T(0)));
      }
      if constexpr (F.twisting) {
        const T Kt_p = particle_twisting_stiffness(Ks_p, Rc);
        commit(s.twisting_dissipation,
               s.twisting_dissipation +
                   dissipated(twisting_before, u.twisting_moment, twisting_before + twist_increment * Kt_p, Kt_p) +
                   (Kt_p > T(0) ? worn * twisting_before * twisting_before / Kt_p : T(0)));
      }
    }
    commit(s.shear_force, u.shear_force);
    if constexpr (F.rolling) commit(s.rolling_moment, u.rolling_moment);
    if constexpr (F.twisting) commit(s.twisting_moment, u.twisting_moment);
    Fn = Fn_p;
    Fs = u.shear_force;
    Mr = u.rolling_moment;
    Mt = u.twisting_moment;
  }

  // The bond springs beside the unbonded contact: an intact parallel bond
  // (branch-free: every lane, picked by its kind).
  if constexpr (with_bond) {
    if (!branching || parallel) {
      BondSpringLoads<T> b;
      if constexpr (turn_four) b = bond_springs(bond_turned);
      else b = bond_springs(turn_bond());
      const T Fs2 = squared_norm(b.shear_force), Mr2 = squared_norm(b.rolling_moment);
      const T Mt2 = b.twisting_moment * b.twisting_moment;
      if constexpr (branching) {
        FailureDiagnostics<T> f;
        if (bond->breakable) f = check_failure(*law.fit, bond->strength, b.normal_force, Fs2, Mr2, Mt2);
        if (f.intact()) {
          Fn += b.normal_force;
          Fs += b.shear_force;
          Mr += b.rolling_moment;
          Mt += b.twisting_moment;
        } else {  // breakage removes the bond loads at once; the physical contact goes on
          event = breakage_event(*law.fit, *bond, BondKind::parallel, f, b.normal_force, s);
          [[maybe_unused]] const ContactState<T, F> before = s;
          hand_over_parallel_bond(s, *bond, contact_radius(p.contact_size_factor, R));
          if constexpr (F.energy)  // bond_only: the unbonded springs are the host's
            record_released_energy(event, s, before, bond, law, k, with_unbonded);
        }
      } else {
        // Eq. 13's fast bound alone: what it cannot prove intact goes to the exact check (the caller's).
        const T fn = (b.normal_force + bond->strength.Rnt) * bond->strength.inv_normal_range;
        const bool proven = bound_proves_intact(*law.fit, bond->strength, fn, Fs2, Mr2, Mt2, bin_of);
        must_check = bonded & bond->breakable & !proven;  // & not &&: no branches
        Fn = pick(serial, b.normal_force, pick(parallel, Fn + b.normal_force, Fn));
        Fs = pick(serial, b.shear_force, pick(parallel, Fs + b.shear_force, Fs));
        if constexpr (F.rolling) Mr = pick(serial, b.rolling_moment, pick(parallel, Mr + b.rolling_moment, Mr));
        if constexpr (F.twisting) Mt = pick(serial, b.twisting_moment, pick(parallel, Mt + b.twisting_moment, Mt));
      }
    }
  }
  loads_out = assemble();
  if constexpr (branching) {
    return event;
  } else {
    keeps->unbonded = bool(must_check | serial);
    keeps->bond = bool(must_check | !bonded);
    return must_check;
  }
}

}  // namespace detail
}  // namespace bondlaw
