// Compile-time feature switches. A feature switched off removes both its
// per-contact state (the member becomes an empty type that takes no space)
// and its work (the code is behind `if constexpr`).
#pragma once

#include <type_traits>

#include "config.hpp"

namespace bondlaw {

// One switch per feature, each its own type, so that a compiler message names
// what is on: GCC prints a feature set as
//   Features{feature::rolling{true}, feature::twisting{false}, ...}
// (Clang prints the values only). Each converts from and to bool, so a set
// is written `Features{.rolling = false}` and read `if constexpr (F.rolling)`
// (a requires-clause, which takes bool only, reads `requires(bool(F.bonds))`).
namespace feature {
#define BONDLAW_FEATURE_SWITCH(name)                                                              \
  struct name {                                                                                   \
    bool on;                                                                                      \
    BONDLAW_HOST_DEVICE constexpr name(bool enabled) noexcept : on(enabled) {} /* NOLINT: implicit */ \
    BONDLAW_HOST_DEVICE constexpr operator bool() const noexcept { return on; } /* NOLINT: implicit */ \
  };
BONDLAW_FEATURE_SWITCH(rolling)
BONDLAW_FEATURE_SWITCH(twisting)
BONDLAW_FEATURE_SWITCH(bonds)
BONDLAW_FEATURE_SWITCH(serial)
BONDLAW_FEATURE_SWITCH(modification1)
BONDLAW_FEATURE_SWITCH(modification2)
BONDLAW_FEATURE_SWITCH(diagnostics)
BONDLAW_FEATURE_SWITCH(energy)
#undef BONDLAW_FEATURE_SWITCH
}  // namespace feature

struct Features {
  feature::rolling rolling = true;              // rolling resistance (Table 1 roller, Table 2 Kr,b)
  feature::twisting twisting = true;            // torsional resistance (Table 1 twister, Table 2 Kt,b)
  feature::bonds bonds = true;                  // bonded contacts at all; false: the unbonded law only
  feature::serial serial = true;                // serial bonds (Fig. 3b); false: parallel bonds only
  feature::modification1 modification1 = true;  // Eq. 14 un0 rule after a serial bond breaks (Section 2.5.1)
  feature::modification2 modification2 = true;  // Rc from Rb down to beta_c R after breakage (Section 2.5.2)
  feature::diagnostics diagnostics = true;      // fs^2, fr^2, ft^2 and the loads in breakage events
  feature::energy energy = false;               // dissipated work of slider, roller, twister; released at breakage

  // Modifications 1 and 2 and serial bonds need bonds; Modification 1 needs serial bonds.
  constexpr bool consistent() const noexcept {
    return (bonds || (!serial && !modification1 && !modification2 && !diagnostics)) && (serial || !modification1);
  }
};

// The paper's full model (the default everywhere).
inline constexpr Features full_model{};

// The full model with its energy budget kept contact by contact (energy.hpp).
inline constexpr Features full_model_with_energy{.energy = true};

// No cement: Table 1 only, with rolling and twisting resistance.
inline constexpr Features unbonded_only{.rolling = true, .twisting = true, .bonds = false, .serial = false,
                                        .modification1 = false, .modification2 = false, .diagnostics = false};

// The cheapest bonded model: normal and tangential springs only, both bond
// types, no post-failure modifications, breakage mode without diagnostics.
inline constexpr Features minimal_bonded{.rolling = false, .twisting = false, .bonds = true, .serial = true,
                                         .modification1 = false, .modification2 = false, .diagnostics = false};

// An empty stand-in for a switched-off member; Tag keeps the stand-ins of one
// struct distinct so that [[no_unique_address]] can fold all of them away.
template <int Tag>
struct Absent {
  friend constexpr bool operator==(Absent, Absent) = default;
};

template <bool Enabled, class V, int Tag>
using Maybe = std::conditional_t<Enabled, V, Absent<Tag>>;

}  // namespace bondlaw
