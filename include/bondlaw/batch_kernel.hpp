// Implementation of step_batch (included by batch.hpp): the loops around the
// one contact-step of step.hpp. No physics here; why each loop is written as
// it is (aliasing, index widths, GCC's scheduling) is in docs/performance.md,
// "The batched pass".
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "batch.hpp"

// The loop's iterations are independent (each contact its own columns):
// said to each compiler, so that it needs no alias checks between ~45 columns.
// (Clang's pragma also asks it to vectorize; where it cannot, at the x86-64
// baseline, the loop stays scalar: -Wpass-failed is silenced for the kernel.)
#if defined(__clang__)
#define BONDLAW_VECTORIZE _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define BONDLAW_VECTORIZE _Pragma("GCC ivdep")
#else
#define BONDLAW_VECTORIZE
#endif

// Pass 1 for several instruction sets in one build: a host built for a
// baseline target may define, before including bondlaw,
// #define BONDLAW_KERNEL_TARGETS __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "avx2", "default")))
// (GCC's function multiversioning; the loader picks the first clone the
// machine runs). Default: the build's own target only.
#ifdef BONDLAW_KERNEL_TARGETS
#define BONDLAW_KERNEL_CLONED 1  // the preprocessor sees the baseline, not the clones' targets (LaneBin)
#else
#define BONDLAW_KERNEL_TARGETS
#endif

// GCC's first scheduling pass, for the kernel only (docs/performance.md).
#if defined(__GNUC__) && !defined(__clang__) && !defined(__CUDACC__)
#define BONDLAW_KERNEL_SCHEDULING __attribute__((optimize("schedule-insns", "sched-pressure")))
#else
#define BONDLAW_KERNEL_SCHEDULING
#endif

#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace bondlaw {

namespace detail {

// The fast bound's bin as wide as the number type where the vector units
// convert to it, from the bits where they can only round (docs/performance.md).
// A cloned kernel is compiled for targets its macros do not name: from the
// bits, which every clone that vectorizes can do (a 32-bit bin there made
// GCC step 16 contacts at a time and spill).
template <class T>
struct LaneBin {
  using Lane = std::conditional_t<sizeof(T) >= 8, std::int64_t, std::int32_t>;
#if (!defined(__AVX512DQ__) && defined(__SSE4_1__)) || defined(BONDLAW_KERNEL_CLONED)
  static constexpr bool from_bits = sizeof(T) == 8;
#else
  static constexpr bool from_bits = false;
#endif
#if defined(__AVX512DQ__) || defined(__SSE4_1__) || !(defined(__x86_64__) || defined(__i386__))
  using Index = Lane;
#elif defined(BONDLAW_KERNEL_CLONED)  // not a continued #if: compile_batch_vectorized reads this file as lines
  using Index = Lane;
#else
  using Index = int;
#endif
  BONDLAW_INLINE Index operator()(T fn_in_range) const noexcept {
    if constexpr (from_bits) return FailureFit<T>::wide_bin_of(fn_in_range);
    else return FailureFit<T>::template bin_of<Index>(fn_in_range);
  }
};

// Pass 1: the branch-free step over every contact, in blocks whose lane-wide
// scratch (the byte-wide fields, the flags) stays in L1. A function of its
// own, its arguments by value, so that its vectorization does not depend on
// where step_batch is called from. Returns how many contacts it flagged.
template <StepMode Mode, class T, Features F, class Shrink>
BONDLAW_NOINLINE BONDLAW_KERNEL_SCHEDULING BONDLAW_KERNEL_TARGETS std::size_t step_batch_pass1(
    const StepParameters<T, Shrink> law, const ContactView<T, F> c, const KinematicsView<T> kinematics,
    const LoadsView<T> out, std::uint8_t* const flags) noexcept {
  using Lane = typename LaneBin<T>::Lane;
  constexpr std::size_t block = 512;
  alignas(64) Lane lane_bond[block], lane_breakable[block], lane_check[block];
  std::size_t flagged = 0;  // pass 2 has nothing to look for if this stays 0
  const std::size_t n = c.size;
  for (std::size_t start = 0; start < n; start += block) {
    const std::size_t stop = std::min(n, start + block);
    if constexpr (F.bonds)
      for (std::size_t i = start; i < stop; ++i) {
        lane_bond[i - start] = c.states.bond[i];
        lane_breakable[i - start] = c.bonds.breakable[i] != 0;
      }

    BONDLAW_VECTORIZE
    for (std::size_t i = start; i < stop; ++i) {
      const ContactKinematics<T> k = kinematics.get(i);
      ContactState<T, F> s;
      c.states.template get_numbers<Mode>(i, s);
      BondConstants<T, F> b;
      if constexpr (F.bonds) {
        c.bonds.get_numbers(i, b);
        b.breakable = lane_breakable[i - start] != 0;
      }
      ContactLoads<T> loads;
      bool keep_unbonded = false, keep_bond = false;
      LaneKeeps keeps{keep_unbonded, keep_bond};
      const bool must_check = contact_step<Mode, Evaluation::branch_free>(law, s, &b, k, loads, LaneBin<T>{},
                                                                           lane_bond[i - start], &keeps);
      // A flagged contact waits for pass 2 untouched.
      c.states.template set_numbers_unless<Mode>(i, s, keep_unbonded, keep_bond);
      out.set(i, loads);
      if constexpr (F.bonds) lane_check[i - start] = must_check ? 1 : 0;
    }
    if constexpr (F.bonds)  // without bonds nothing is ever flagged: flags stay untouched
      for (std::size_t i = start; i < stop; ++i) {
        flags[i] = static_cast<std::uint8_t>(lane_check[i - start]);
        flagged += static_cast<std::size_t>(lane_check[i - start]);
      }
  }
  return flagged;
}

// Both passes: pass 1 over all contacts, then the scalar step (the same mode)
// on those pass 1 flagged.
template <StepMode Mode, class T, Features F, class Shrink, class OnBreakage>
std::size_t step_batch_passes(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c,
                              const KinematicsView<T>& k, const LoadsView<T>& out, std::uint8_t* flags,
                              OnBreakage& on_breakage) noexcept {
  const std::size_t flagged = step_batch_pass1<Mode>(law.step_parameters(), c, k, out, flags);
  if constexpr (F.bonds) {
    // Eight flags at a time: most words are all zero.
    std::size_t left = flagged;
    for (std::size_t word = 0; left != 0 && word < c.size; word += 8) {
      std::uint64_t any = 0;
      if (word + 8 <= c.size) std::memcpy(&any, flags + word, 8);
      else any = 1;
      if (any == 0) continue;
      for (std::size_t i = word; i < std::min(c.size, word + 8); ++i) {
        if (!flags[i]) continue;
        --left;
        ContactState<T, F> state = c.state(i);
        const BondConstants<T, F> bond = c.bond(i);
        ContactLoads<T> loads;
        const auto event = law.template advance<Mode>(state, &bond, k.get(i), loads);
        c.set_state(i, state);
        out.set(i, loads);
        if (event.occurred()) on_breakage(i, event);
      }
    }
  }
  return flagged;
}

}  // namespace detail

template <class T, Features F, class Shrink, class OnBreakage>
std::size_t step_batch(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c, const KinematicsView<T>& k,
                       const LoadsView<T>& out, std::uint8_t* flags, OnBreakage&& on_breakage) noexcept {
  return detail::step_batch_passes<StepMode::whole_contact>(law, c, k, out, flags, on_breakage);
}

template <class T, Features F, class Shrink, class OnBreakage>
  requires(bool(F.bonds))
std::size_t step_batch_bonds(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c,
                             const KinematicsView<T>& k, const LoadsView<T>& out, std::uint8_t* flags,
                             OnBreakage&& on_breakage) noexcept {
  return detail::step_batch_passes<StepMode::bond_only>(law, c, k, out, flags, on_breakage);
}

}  // namespace bondlaw

#if defined(__clang__)
#pragma clang diagnostic pop
#endif
