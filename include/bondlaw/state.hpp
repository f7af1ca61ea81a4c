// What one contact carries from step to step, and what a step reports: the
// contact state (Fig. 3: the unbonded springs of Table 1, the bond springs of
// Table 2, the post-failure history of Section 2.5), the breakage event and
// the step's result.
//
// The state's fields are listed once, in BONDLAW_CONTACT_STATE_FIELDS: the
// struct, the structure-of-arrays columns and views (batch.hpp), the gather
// and scatter between them, the field-by-field comparison of the tests and
// the record a host stores all derive from the table. A new history field is
// one line here plus its physics.
#pragma once

#include <cstdint>
#include <type_traits>

#include "config.hpp"
#include "failure.hpp"
#include "features.hpp"
#include "kinematics.hpp"
#include "vec3.hpp"

namespace bondlaw {

// The kind of bond: what a contact carries now (state), what a bond is
// (constants, events). Fig. 2: a parallel bond sits at a physical contact
// (Hb = 0), a serial bond bridges a gap Hb > 0.
enum class BondKind : std::uint8_t { none = 0, parallel = 1, serial = 2 };

// The largest value a byte-wide field may hold (a kind: serial; a flag: 1):
// what a loaded checkpoint or a host's column is checked against.
template <class V>
constexpr int largest_byte_value() noexcept {
  static_assert(std::is_same_v<V, bool> || std::is_same_v<V, BondKind>,
                "a new byte-wide field: give its largest value here");
  return std::is_same_v<V, bool> ? 1 : int(BondKind::serial);
}

inline const char* to_string(BondKind kind) noexcept {
  switch (kind) {
    case BondKind::none: return "none";
    case BondKind::parallel: return "parallel";
    case BondKind::serial: return "serial";
  }
  return "unknown";
}

// The contact state: FIELD(name, value type, the features that keep it,
// the springs it belongs to: unbonded (Table 1) or bond (Table 2), when a
// step changes it: each_step or at_events (formation, breakage)).
// All loads are those sphere 1 exerts on sphere 2, in global coordinates;
// moments along the normal are stored as scalars. Zero is a fresh unbonded contact.
#define BONDLAW_CONTACT_STATE_FIELDS(FIELD)                                                                  \
  FIELD(shear_force, Vec3<T>, true, unbonded, each_step)                /* Fs,p [N] */                        \
  FIELD(rolling_moment, Vec3<T>, F.rolling, unbonded, each_step)        /* Mr,p [N m] */                      \
  FIELD(twisting_moment, T, F.twisting, unbonded, each_step)            /* Mt,p [N m] */                      \
  FIELD(bond_shear_force, Vec3<T>, F.bonds, bond, each_step)            /* Fs,b (serial: series spring) [N] */ \
  FIELD(bond_rolling_moment, Vec3<T>, F.bonds && F.rolling, bond, each_step)   /* Mr,b [N m] */               \
  FIELD(bond_twisting_moment, T, F.bonds && F.twisting, bond, each_step)       /* Mt,b [N m] */               \
  /* Intact bond: the overlap at formation, where the bond springs carry no load. */                           \
  /* Otherwise: un0 of Eq. 14 for the unbonded normal spring [m]. */                                           \
  FIELD(reference_overlap, T, F.bonds, bond, at_events)                                                       \
  /* Modification 2: S, the tangential displacement measure since breakage (the largest |slip_displacement| */ \
  /* reached, or the path length: SlipMeasure) [m]; the displacement itself, turned with the frame [m]. */       \
  FIELD(slip, T, F.modification2, unbonded, each_step)                                                        \
  FIELD(slip_displacement, Vec3<T>, F.modification2, unbonded, each_step)                                    \
  FIELD(initial_contact_radius, T, F.modification2, unbonded, at_events)  /* Rb at breakage, 0: none [m] */  \
  FIELD(bond, BondKind, F.bonds, bond, at_events)                       /* the intact bond, if any */        \
  /* Energy accounting: work dissipated by the slider, the roller (and Modification 2's wear of Rc), the */   \
  /* twister, cumulative [J]; elastic energy released by this contact's bond breaking [J]. */                  \
  FIELD(sliding_dissipation, T, F.energy, unbonded, each_step)                                               \
  FIELD(rolling_dissipation, T, F.energy, unbonded, each_step)                                               \
  FIELD(twisting_dissipation, T, F.energy, unbonded, each_step)                                              \
  FIELD(released_energy, T, F.energy && F.bonds, bond, at_events)

// The springs a state field belongs to, and when a step changes it.
enum class StatePart { unbonded, bond };
enum class StateChange { each_step, at_events };

namespace detail {
enum class StateField : int {
#define BONDLAW_ENUMERATE(name, type, enabled, part, change) name,
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_ENUMERATE)
#undef BONDLAW_ENUMERATE
};
}  // namespace detail

template <class T, Features F = full_model>
struct ContactState {
  static_assert(F.consistent(), "inconsistent Features: modifications and serial bonds need bonds; "
                                "Modification 1 needs serial bonds");
  using scalar_type = T;
  static constexpr Features features = F;
#define BONDLAW_MEMBER(name, type, enabled, part, change) \
  [[no_unique_address]] Maybe<(enabled), type, int(detail::StateField::name)> name{};
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_MEMBER)
#undef BONDLAW_MEMBER

  friend constexpr bool operator==(const ContactState&, const ContactState&) = default;  // field by field
};

// Calls visit("name", s.name...) for each field the features keep, in table
// order, on one or several states of one type (a comparison, a select).
template <class Visit, class State, class... More>
BONDLAW_HOST_DEVICE BONDLAW_INLINE constexpr void for_each_state_field(Visit&& visit, State&& s, More&&... more) {
  using T = typename std::remove_cvref_t<State>::scalar_type;
  constexpr Features F = std::remove_cvref_t<State>::features;
  (void)sizeof(T);
#define BONDLAW_VISIT(name, type, enabled, part, change) \
  if constexpr (enabled) visit(#name, s.name, more.name...);
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_VISIT)
#undef BONDLAW_VISIT
}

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
  BondKind kind = BondKind::none;          // the bond that broke
  T fn{};                                  // dimensionless normal force at breakage
  [[no_unique_address]] Maybe<F.diagnostics, BreakageDiagnostics<T>, 1> diagnostics{};
  // Energy accounting: the elastic energy the breakage took from the contact's springs [J]
  // (bond springs, and the changes of the hand-over; negative where a rule creates energy).
  [[no_unique_address]] Maybe<F.energy, T, 2> released_energy{};

  BONDLAW_HOST_DEVICE constexpr bool occurred() const noexcept { return mode != FailureMode::intact; }
};

template <class T, Features F = full_model>
struct StepResult {
  ContactState<T, F> state;
  ContactLoads<T> loads;
  BreakageEvent<T, F> event;
};

}  // namespace bondlaw
