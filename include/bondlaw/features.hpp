// Compile-time feature switches. A feature switched off removes both its
// per-contact state (the member becomes an empty type that takes no space)
// and its work (the code is behind `if constexpr`).
#pragma once

#include <type_traits>

namespace bondlaw {

struct Features {
  bool rolling = true;        // rolling resistance (Table 1 roller, Table 2 Kr,b)
  bool twisting = true;       // torsional resistance (Table 1 twister, Table 2 Kt,b)
  bool bonds = true;          // bonded contacts at all; false: the unbonded law only
  bool serial = true;         // serial bonds (Fig. 3b); false: parallel bonds only
  bool modification1 = true;  // Eq. 14 un0 rule after a serial bond breaks (Section 2.5.1)
  bool modification2 = true;  // contact radius from Rb down to beta_c R after breakage (Section 2.5.2)
  bool diagnostics = true;    // fs^2, fr^2, ft^2 and the loads in breakage events
  bool energy = false;        // energy accounting: dissipated work of slider, roller, twister; released at breakage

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
