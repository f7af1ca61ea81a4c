// The batched path: one call steps many contacts stored as structure of
// arrays (SoA), so that the compiler vectorizes the common case across
// contacts. Results equal those of ContactLaw::step bit for bit (without FMA
// contraction; tests/test_batch.cpp): both run the one contact-step of
// step.hpp.
//
// Two passes. Pass 1 runs the step branch-free over every contact; each
// bonded contact that Eq. 13's fast bound cannot prove intact is left
// untouched and flagged. Pass 2 runs the scalar step on the flagged contacts
// (exact failure check, breakage, events).
//
// Every view and storage class here is derived from the field tables of the
// state (state.hpp), the bond constants (bond.hpp), the kinematics and the
// loads (kinematics.hpp): one column per scalar component, in table order.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "contact.hpp"

namespace bondlaw {

namespace detail {

// How a field of value type V is laid out as columns: its pointer(s) (P: T or
// const T), how many scalar columns, whether they are bytes, and the gather
// and scatter of one element.
template <class V, class P>
struct Columns;

template <class P>
struct Columns<std::remove_const_t<P>, P> {  // a scalar of the number type
  using T = std::remove_const_t<P>;
  using Pointer = P*;
  static constexpr int count = 1;
  static constexpr bool bytes = false;
  BONDLAW_INLINE static T load(const Pointer& p, std::size_t i) noexcept { return p[i]; }
  BONDLAW_INLINE static void store(const Pointer& p, std::size_t i, const T& v) noexcept { p[i] = v; }
};

template <class P>
struct Columns<Vec3<std::remove_const_t<P>>, P> {
  using T = std::remove_const_t<P>;
  using Pointer = std::array<P*, 3>;
  static constexpr int count = 3;
  static constexpr bool bytes = false;
  BONDLAW_INLINE static Vec3<T> load(const Pointer& p, std::size_t i) noexcept { return {p[0][i], p[1][i], p[2][i]}; }
  BONDLAW_INLINE static void store(const Pointer& p, std::size_t i, const Vec3<T>& v) noexcept {
    p[0][i] = v.x;
    p[1][i] = v.y;
    p[2][i] = v.z;
  }
};

template <class P>
struct Columns<BondStrength<std::remove_const_t<P>>, P> {  // Rnc, Rnt, 1/(Rnc + Rnt), 2/((Rnc + Rnt) Db)
  using T = std::remove_const_t<P>;
  using Pointer = std::array<P*, 4>;
  static constexpr int count = 4;
  static constexpr bool bytes = false;
  BONDLAW_INLINE static BondStrength<T> load(const Pointer& p, std::size_t i) noexcept {
    return {p[0][i], p[1][i], p[2][i], p[3][i]};
  }
  BONDLAW_INLINE static void store(const Pointer& p, std::size_t i, const BondStrength<T>& v) noexcept {
    p[0][i] = v.Rnc;
    p[1][i] = v.Rnt;
    p[2][i] = v.inv_normal_range;
    p[3][i] = v.inv_moment_range;
  }
};

// Enumerations and flags: one byte each.
template <class V, class P>
  requires(std::is_enum_v<V> || std::is_same_v<V, bool>)
struct Columns<V, P> {
  using Pointer = std::conditional_t<std::is_const_v<P>, const std::uint8_t*, std::uint8_t*>;
  static constexpr int count = 1;
  static constexpr bool bytes = true;
  BONDLAW_INLINE static V load(const Pointer& p, std::size_t i) noexcept { return static_cast<V>(p[i]); }
  BONDLAW_INLINE static void store(const Pointer& p, std::size_t i, const V& v) noexcept {
    p[i] = static_cast<std::uint8_t>(v);
  }
};

template <class V, class P>
using ColumnPointer = typename Columns<V, P>::Pointer;

// Whether a step in `Mode` reads and advances the springs of `part`.
template <StepMode Mode>
constexpr bool steps(StatePart part) noexcept {
  return Mode == StepMode::whole_contact || (Mode == StepMode::bond_only) == (part == StatePart::bond);
}

// A column pointer, or a field's set of them, moved along by `by` elements; null stays null.
template <class Pointer>
void shift_columns(Pointer& p, std::size_t by) noexcept {
  if constexpr (requires { p.size(); }) {
    for (auto& c : p)
      if (c) c += by;
  } else if (p) {
    p += by;
  }
}

}  // namespace detail

// The columns of the contact states: one pointer per scalar component of each
// field of BONDLAW_CONTACT_STATE_FIELDS; a field the features leave out has
// null pointers. `get`/`set` gather and scatter one contact's state.
template <class T, Features F = full_model>
struct StateColumns {
  using State = ContactState<T, F>;
#define BONDLAW_COLUMN(name, type, enabled, part, change) detail::ColumnPointer<type, T> name{};
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_COLUMN)
#undef BONDLAW_COLUMN

  BONDLAW_INLINE State get(std::size_t i) const noexcept {
    State s;
#define BONDLAW_GET(name, type, enabled, part, change) \
  if constexpr (enabled) s.name = detail::Columns<type, T>::load(name, i);
    BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_GET)
#undef BONDLAW_GET
    return s;
  }
  BONDLAW_INLINE void set(std::size_t i, const State& s) const noexcept {
#define BONDLAW_SET(name, type, enabled, part, change) \
  if constexpr (enabled) detail::Columns<type, T>::store(name, i, s.name);
    BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_SET)
#undef BONDLAW_SET
  }
  // The batched pass's gather and scatter: the number-type fields of the
  // springs `Mode` steps (the byte-wide ones go through lane-wide scratch,
  // docs/performance.md); the scatter writes only what a step changes, and
  // keeps the stored value where its springs' `keep` says (LaneKeeps).
  template <StepMode Mode>
  BONDLAW_INLINE void get_numbers(std::size_t i, State& s) const noexcept {
#define BONDLAW_GET(name, type, enabled, part, change)                                                  \
  if constexpr ((enabled) && !detail::Columns<type, T>::bytes && detail::steps<Mode>(StatePart::part)) \
    s.name = detail::Columns<type, T>::load(name, i);
    BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_GET)
#undef BONDLAW_GET
  }
  template <StepMode Mode>
  BONDLAW_INLINE void set_numbers_unless(std::size_t i, const State& s, bool keep_unbonded,
                                         bool keep_bond) const noexcept {
#define BONDLAW_SET(name, type, enabled, part, change)                                                      \
  if constexpr ((enabled) && !detail::Columns<type, T>::bytes && detail::steps<Mode>(StatePart::part) &&   \
                StateChange::change == StateChange::each_step)                                              \
    detail::Columns<type, T>::store(                                                                        \
        name, i,                                                                                            \
        detail::pick(StatePart::part == StatePart::unbonded ? keep_unbonded : keep_bond,                   \
                     detail::Columns<type, T>::load(name, i), type(s.name)));
    BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_SET)
#undef BONDLAW_SET
  }
  // Calls f(pointer) for every column pointer, in table order (storage, slices).
  template <class Each>
  constexpr void for_each_column(Each&& f) {
#define BONDLAW_EACH(name, type, enabled, part, change) f(name);
    BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_EACH)
#undef BONDLAW_EACH
  }
};

// The columns of the bond constants (BONDLAW_BOND_CONSTANT_FIELDS), as StateColumns.
template <class T, Features F = full_model>
struct BondColumns {
  using Bond = BondConstants<T, F>;
#define BONDLAW_COLUMN(name, type, enabled, initial) detail::ColumnPointer<type, T> name{};
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_COLUMN)
#undef BONDLAW_COLUMN

  BONDLAW_INLINE Bond get(std::size_t i) const noexcept {
    Bond b;
#define BONDLAW_GET(name, type, enabled, initial) \
  if constexpr (enabled) b.name = detail::Columns<type, T>::load(name, i);
    BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_GET)
#undef BONDLAW_GET
    return b;
  }
  BONDLAW_INLINE void set(std::size_t i, const Bond& b) const noexcept {
#define BONDLAW_SET(name, type, enabled, initial) \
  if constexpr (enabled) detail::Columns<type, T>::store(name, i, b.name);
    BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_SET)
#undef BONDLAW_SET
  }
  BONDLAW_INLINE void get_numbers(std::size_t i, Bond& b) const noexcept {
#define BONDLAW_GET(name, type, enabled, initial) \
  if constexpr ((enabled) && !detail::Columns<type, T>::bytes) b.name = detail::Columns<type, T>::load(name, i);
    BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_GET)
#undef BONDLAW_GET
  }
  template <class Each>
  constexpr void for_each_column(Each&& f) {
#define BONDLAW_EACH(name, type, enabled, initial) f(name);
    BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_EACH)
#undef BONDLAW_EACH
  }
};

// Views over structure-of-arrays buffers the host owns: one pointer per
// component, no copies. A disabled feature's pointers may be null. Unbonded
// contacts keep zero bond constants. The owning containers below
// (ContactArrays, KinematicsArrays, LoadArrays) hand out such views.
template <class T, Features F = full_model>
struct ContactView {
  using State = ContactState<T, F>;
  using Bond = BondConstants<T, F>;

  std::size_t size = 0;
  StateColumns<T, F> states;
  BondColumns<T, F> bonds;

  // Contacts [begin, begin + count) of this view.
  ContactView slice(std::size_t begin, std::size_t count) const noexcept {
    ContactView v = *this;
    v.size = count;
    const auto shift = [begin](auto& pointer) { detail::shift_columns(pointer, begin); };
    v.states.for_each_column(shift);
    v.bonds.for_each_column(shift);
    return v;
  }

  State state(std::size_t i) const noexcept { return states.get(i); }
  void set_state(std::size_t i, const State& s) const noexcept { states.set(i, s); }
  Bond bond(std::size_t i) const noexcept
    requires(bool(F.bonds))
  {
    return bonds.get(i);
  }
  void set_bond(std::size_t i, const Bond& b) const noexcept
    requires(bool(F.bonds))
  {
    bonds.set(i, b);
  }
};

// The columns of contact kinematics (BONDLAW_KINEMATICS_FIELDS), of T or const T.
template <class P>
struct KinematicsColumns {
  using T = std::remove_const_t<P>;
#define BONDLAW_COLUMN(name, type, kept) detail::ColumnPointer<type, P> name{};
  BONDLAW_KINEMATICS_FIELDS(BONDLAW_COLUMN)
#undef BONDLAW_COLUMN

  // One contact's kinematics, dt set by the caller.
  BONDLAW_INLINE ContactKinematics<T> get(std::size_t i) const noexcept {
    ContactKinematics<T> k;
#define BONDLAW_GET(name, type, kept) k.name = detail::Columns<type, P>::load(name, i);
    BONDLAW_KINEMATICS_FIELDS(BONDLAW_GET)
#undef BONDLAW_GET
    return k;
  }
  BONDLAW_INLINE void set(std::size_t i, const ContactKinematics<T>& k) const noexcept
    requires(!std::is_const_v<P>)
  {
#define BONDLAW_SET(name, type, kept) detail::Columns<type, P>::store(name, i, k.name);
    BONDLAW_KINEMATICS_FIELDS(BONDLAW_SET)
#undef BONDLAW_SET
  }
  template <class Each>
  constexpr void for_each_column(Each&& f) {
#define BONDLAW_EACH(name, type, kept) f(name);
    BONDLAW_KINEMATICS_FIELDS(BONDLAW_EACH)
#undef BONDLAW_EACH
  }
};

// SoA kinematics: the columns and one dt for the batch.
template <class T>
struct KinematicsView : KinematicsColumns<const T> {
  std::size_t size = 0;
  T dt{};

  KinematicsView slice(std::size_t begin, std::size_t count) const noexcept {
    KinematicsView v = *this;
    v.size = count;
    v.for_each_column([begin](auto& pointer) { detail::shift_columns(pointer, begin); });
    return v;
  }
  BONDLAW_INLINE ContactKinematics<T> get(std::size_t i) const noexcept {
    ContactKinematics<T> k = KinematicsColumns<const T>::get(i);
    k.dt = dt;
    return k;
  }
};

// SoA loads (BONDLAW_LOADS_FIELDS).
template <class T>
struct LoadsView {
  std::size_t size = 0;
#define BONDLAW_COLUMN(name, type, kept) detail::ColumnPointer<type, T> name{};
  BONDLAW_LOADS_FIELDS(BONDLAW_COLUMN)
#undef BONDLAW_COLUMN

  LoadsView slice(std::size_t begin, std::size_t count) const noexcept {
    LoadsView v = *this;
    v.size = count;
    v.for_each_column([begin](auto& pointer) { detail::shift_columns(pointer, begin); });
    return v;
  }
  BONDLAW_INLINE void set(std::size_t i, const ContactLoads<T>& l) const noexcept {
#define BONDLAW_SET(name, type, kept) detail::Columns<type, T>::store(name, i, l.name);
    BONDLAW_LOADS_FIELDS(BONDLAW_SET)
#undef BONDLAW_SET
  }
  BONDLAW_INLINE ContactLoads<T> get(std::size_t i) const noexcept {
    ContactLoads<T> l;
#define BONDLAW_GET(name, type, kept) l.name = detail::Columns<type, T>::load(name, i);
    BONDLAW_LOADS_FIELDS(BONDLAW_GET)
#undef BONDLAW_GET
    return l;
  }
  template <class Each>
  constexpr void for_each_column(Each&& f) {
#define BONDLAW_EACH(name, type, kept) f(name);
    BONDLAW_LOADS_FIELDS(BONDLAW_EACH)
#undef BONDLAW_EACH
  }
};

namespace detail {

// Storage sizes, overflow-checked: a corrupt or absurd count is a
// std::length_error naming what was being sized, never a wrapped size.
inline std::size_t checked_sum(std::size_t a, std::size_t b, const char* what) {
  if (b > ~std::size_t(0) - a)
    throw std::length_error(std::string("bondlaw: ") + what + ": the size overflows std::size_t");
  return a + b;
}
inline std::size_t checked_product(std::size_t a, std::size_t b, const char* what) {
  if (a != 0 && b > ~std::size_t(0) / a)
    throw std::length_error(std::string("bondlaw: ") + what + ": the size overflows std::size_t");
  return a * b;
}

// Cache-line aligned storage for the SoA columns.
template <class T>
struct LineAllocator {
  using value_type = T;
  static constexpr std::align_val_t alignment{64};
  LineAllocator() = default;
  template <class U>
  constexpr LineAllocator(const LineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), alignment)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, alignment); }
  friend bool operator==(const LineAllocator&, const LineAllocator&) noexcept { return true; }
};

// One allocation for all the columns of a storage class. Large columns
// start one 64-byte line further along the 4 KiB page than the one before
// (each class from its own first line): separate large allocations all start
// at the same page offset, so their streams would share L1 sets and alias
// each other's loads and stores (docs/performance.md). Small columns follow
// each other an odd number of lines apart: up to 64 of them, all of one size,
// then start on 64 different lines of the page.
template <class T>
class StaggeredColumns {
 public:
  StaggeredColumns() = default;
  // sizes[c] elements for column c (0: not allocated, a null column).
  StaggeredColumns(const std::vector<std::size_t>& sizes, int first_line) { place(sizes, first_line); }
  // Null for a column not allocated, and for every column of a storage never placed (empty arrays).
  T* column(std::size_t c) noexcept {
    return c >= offset_.size() || offset_[c] == none ? nullptr : storage_.data() + offset_[c];
  }
  const T* column(std::size_t c) const noexcept {
    return c >= offset_.size() || offset_[c] == none ? nullptr : storage_.data() + offset_[c];
  }
  std::size_t columns() const noexcept { return offset_.size(); }
  // Calls f(column) for each allocated column (elements of T), in order.
  template <class Each>
  void for_each(Each&& f) {
    for (std::size_t c = 0; c < offset_.size(); ++c)
      if (offset_[c] != none) f(storage_.data() + offset_[c]);
  }
  // Calls f(this column, the other's column) for each allocated column of
  // two placements of one table (the other's: null where it has none).
  template <class Each>
  void for_each_with(StaggeredColumns& other, Each&& f) {
    for (std::size_t c = 0; c < offset_.size(); ++c)
      if (offset_[c] != none)
        f(storage_.data() + offset_[c], c < other.offset_.size() && other.offset_[c] != none
                                            ? other.storage_.data() + other.offset_[c]
                                            : nullptr);
  }

 private:
  static constexpr std::size_t none = ~std::size_t(0);
  std::vector<T, LineAllocator<T>> storage_;
  std::vector<std::size_t> offset_;

  void place(const std::vector<std::size_t>& sizes, int first_line) {
    constexpr std::size_t line = 64 / sizeof(T) > 0 ? 64 / sizeof(T) : 1, page = 4096 / sizeof(T),
                          small = 16 * page;
    constexpr const char* what = "column storage";
    offset_.assign(sizes.size(), none);
    std::size_t end = 0, slot = std::size_t(first_line);
    for (std::size_t c = 0; c < sizes.size(); ++c) {
      if (sizes[c] == 0) continue;
      const std::size_t lines = sizes[c] / line + (sizes[c] % line != 0);
      if (sizes[c] >= small) {
        const std::size_t wanted = slot++ * line % page;  // this column's place along the page
        offset_[c] = checked_sum(end, (wanted + page - end % page) % page, what);
        end = checked_sum(offset_[c], checked_product(lines, line, what), what);
      } else {
        // An odd number of lines from one column to the next (a column of 256
        // doubles is 32 lines: packed tight, every other column would start
        // at the same page offset).
        offset_[c] = end;
        end = checked_sum(end, checked_product(lines | 1, line, what), what);
      }
    }
    if (end > storage_.max_size())
      throw std::length_error("bondlaw: column storage of " + std::to_string(end) + " elements of " +
                              std::to_string(sizeof(T)) + " bytes exceeds the largest allocation");
    storage_.assign(end, T(0));
  }
};

// The columns of one table, placed: every number-type column in one
// staggered buffer, the byte-wide ones in another.
template <class T>
struct PlacedColumns {
  StaggeredColumns<T> numbers;
  StaggeredColumns<std::uint8_t> bytes;
};

// Sizes every column of `columns` (a StateColumns, BondColumns, KinematicsView
// or LoadsView): `count` elements where its field is kept, 0 where not.
template <class T, class ColumnSet, class Kept>
PlacedColumns<T> place_columns(ColumnSet& columns, std::size_t count, Kept&& kept, int first_line) {
  std::vector<std::size_t> numbers, bytes;
  int field = 0;
  columns.for_each_column([&](auto& pointer) {
    using Pointer = std::remove_reference_t<decltype(pointer)>;
    const std::size_t size = kept(field++) ? count : 0;
    constexpr bool is_bytes = std::is_same_v<Pointer, std::uint8_t*> || std::is_same_v<Pointer, const std::uint8_t*>;
    std::size_t n = 1;
    if constexpr (requires { pointer.size(); }) n = pointer.size();
    for (std::size_t c = 0; c < n; ++c) (is_bytes ? bytes : numbers).push_back(size);
  });
  return {StaggeredColumns<T>(numbers, first_line), StaggeredColumns<std::uint8_t>(bytes, 0)};
}

// Points every column of `columns` into `placed`, in the order place_columns sized them.
template <class T, class ColumnSet>
void bind_columns(ColumnSet& columns, PlacedColumns<T>& placed) {
  std::size_t number = 0, byte = 0;
  columns.for_each_column([&](auto& pointer) {
    const auto assign = [&](auto& c) {
      using Column = std::remove_reference_t<decltype(c)>;
      if constexpr (std::is_same_v<std::remove_const_t<std::remove_pointer_t<Column>>, std::uint8_t>)
        c = placed.bytes.column(byte++);
      else
        c = placed.numbers.column(number++);
    };
    if constexpr (requires { pointer.size(); }) {
      for (auto& c : pointer) assign(c);
    } else {
      assign(pointer);
    }
  });
}

// The features that keep field number `field` of each table.
template <class T, Features F>
constexpr bool state_field_kept(int field) noexcept {
  int index = 0;
  bool kept = false;
#define BONDLAW_KEPT(name, type, enabled, part, change) \
  if (index++ == field) kept = (enabled);
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_KEPT)
#undef BONDLAW_KEPT
  return kept;
}
template <class T, Features F>
constexpr bool bond_field_kept(int field) noexcept {
  int index = 0;
  bool kept = false;
#define BONDLAW_KEPT(name, type, enabled, initial) \
  if (index++ == field) kept = (enabled);
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_KEPT)
#undef BONDLAW_KEPT
  return kept;
}

// The first 64-byte line along the page of each storage class's columns
// (26 + 7 + 15 columns: each stream of a batch on a line of its own).
inline constexpr int contact_first_line = 0, load_first_line = 26, kinematics_first_line = 33;

// Two column sets as one (a contact's state and bond constants share one buffer).
template <class A, class B>
struct JoinedColumns {
  A& first;
  B& second;
  template <class Each>
  constexpr void for_each_column(Each&& f) {
    first.for_each_column(f);
    second.for_each_column(f);
  }
};
template <class A, class B>
JoinedColumns(A&, B&) -> JoinedColumns<A, B>;

// How many fields a column set has.
template <class ColumnSet>
constexpr int field_count() {
  ColumnSet columns{};
  int n = 0;
  columns.for_each_column([&](auto&) { ++n; });
  return n;
}

}  // namespace detail

// Points each scalar column of a kinematics or loads view (number columns
// only) at next(), in table order: a host's own buffers (LAMMPS, say).
// column_count<View>() of them: 15 for kinematics, 7 for loads.
template <class ColumnSet, class Next>
constexpr void assign_columns(ColumnSet& columns, Next&& next) {
  columns.for_each_column([&](auto& pointer) {
    if constexpr (requires { pointer.size(); }) {
      for (auto& c : pointer) c = next();
    } else {
      pointer = next();
    }
  });
}
template <class ColumnSet>
constexpr int column_count() {
  ColumnSet columns{};
  int n = 0;
  assign_columns(columns, [&] {
    ++n;
    return nullptr;
  });
  return n;
}

// Owning SoA storage of states and bond constants (only enabled components
// are allocated), with the operations a host needs when its neighbour list
// is rebuilt: growth that keeps the states (new contacts are zero: fresh
// unbonded states, empty bond constants), append, erase (swap with the last,
// or keeping the order), a permutation. Each works column by column on the
// placed buffers, so it follows the field tables without naming a field.
template <class T, Features F = full_model>
class ContactArrays {
 public:
  using State = ContactState<T, F>;
  using Bond = BondConstants<T, F>;

  explicit ContactArrays(std::size_t count = 0) { resize(count); }
  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return capacity_; }

  // Contacts [0, min(size, count)) keep their states and constants; those
  // added are zero. The storage is reallocated only when count > capacity.
  void resize(std::size_t count) {
    if (count > capacity_) reallocate(count);
    if (count > size_) clear_range(size_, count);
    size_ = count;
  }
  void reserve(std::size_t count) {
    if (count > capacity_) reallocate(count);
  }
  // Zero contacts, the storage kept.
  void clear() noexcept { size_ = 0; }

  // Appends one contact (amortized constant time); returns its index.
  std::size_t push_back(const State& s) {
    grow_for_one();
    clear_range(size_, size_ + 1);
    set_state(size_, s);
    return size_++;
  }
  std::size_t push_back(const State& s, const Bond& b)
    requires(bool(F.bonds))
  {
    const std::size_t i = push_back(s);
    set_bond(i, b);
    return i;
  }

  // Removes contact i by moving the last one into its place (O(1); the order changes).
  void erase_swap(std::size_t i) {
    check_index("ContactArrays::erase_swap", i);
    const std::size_t last = size_ - 1;
    each_column([&](auto* c) { c[i] = c[last]; });
    --size_;
  }
  // Removes contacts [first, last), the others keeping their order (O(size)).
  void erase(std::size_t first, std::size_t last) {
    if (first > last || last > size_)
      throw std::out_of_range("ContactArrays::erase: range [" + std::to_string(first) + ", " + std::to_string(last) +
                              ") is not within [0, " + std::to_string(size_) + ")");
    const std::size_t n = last - first;
    each_column([&](auto* c) { std::copy(c + last, c + size_, c + first); });
    size_ -= n;
  }
  void erase(std::size_t i) {
    check_index("ContactArrays::erase", i);
    erase(i, i + 1);
  }
  void swap_contacts(std::size_t i, std::size_t j) {
    check_index("ContactArrays::swap_contacts", i);
    check_index("ContactArrays::swap_contacts", j);
    each_column([&](auto* c) { std::swap(c[i], c[j]); });
  }
  // Marks a new contact in gather(): zero state and constants.
  static constexpr std::size_t fresh = ~std::size_t(0);

  // The storage after a neighbour-list rebuild, in one pass: contact i
  // becomes the one that was at from[i], or a fresh contact where from[i] ==
  // fresh; contacts not named are dropped. Each old index at most once
  // (checked: a contact's history cannot be in two places).
  void gather(const std::vector<std::size_t>& from) {
    std::vector<bool> taken(size_, false);
    for (std::size_t i = 0; i < from.size(); ++i) {
      const std::size_t k = from[i];
      if (k == fresh) continue;
      if (k >= size_ || taken[k])
        throw std::invalid_argument("ContactArrays::gather: entry " + std::to_string(i) + " names contact " +
                                    std::to_string(k) +
                                    (k >= size_ ? ", not within [0, " + std::to_string(size_) + ")"
                                                : ", already named by an earlier entry (repeated)"));
      taken[k] = true;
    }
    const std::size_t n = from.size();
    if (n > capacity_) reallocate(n);
    // Column by column through one scratch column (kept between calls: no
    // allocation of the whole storage per rebuild).
    const auto copy = [&](auto* column, auto& scratch) {
      using V = std::remove_pointer_t<decltype(column)>;
      scratch.resize(n);
      for (std::size_t i = 0; i < n; ++i) scratch[i] = from[i] == fresh ? V(0) : column[from[i]];
      std::copy(scratch.begin(), scratch.end(), column);
    };
    columns_.numbers.for_each([&](T* c) { copy(c, scratch_numbers_); });
    columns_.bytes.for_each([&](std::uint8_t* c) { copy(c, scratch_bytes_); });
    size_ = n;
  }

  // Contact i becomes the one that was at order[i]: `order` must be a
  // permutation of [0, size) (e.g. the host's sort of its pairs); checked.
  void permute(const std::vector<std::size_t>& order) {
    if (order.size() != size_)
      throw std::invalid_argument("ContactArrays::permute: order has " + std::to_string(order.size()) +
                                  " entries, the storage " + std::to_string(size_) + " contacts");
    for (const std::size_t k : order)
      if (k == fresh) throw std::invalid_argument("ContactArrays::permute: order names a fresh contact (use gather)");
    gather(order);
  }

  ContactView<T, F> view() noexcept {
    ContactView<T, F> v;
    v.size = size_;
    detail::JoinedColumns joined{v.states, v.bonds};
    detail::bind_columns(joined, columns_);
    return v;
  }

  State state(std::size_t i) const noexcept { return const_cast<ContactArrays&>(*this).view().state(i); }
  void set_state(std::size_t i, const State& s) noexcept { view().set_state(i, s); }
  Bond bond(std::size_t i) const noexcept
    requires(bool(F.bonds))
  {
    return const_cast<ContactArrays&>(*this).view().bond(i);  // reads only
  }
  void set_bond(std::size_t i, const Bond& b) noexcept
    requires(bool(F.bonds))
  {
    view().set_bond(i, b);
  }

  // The placed buffers, column by column (checkpoint.hpp).
  template <class Each>
  void for_each_column_buffer(Each&& numbers, auto&& bytes) const {
    auto& placed = const_cast<detail::PlacedColumns<T>&>(columns_);
    placed.numbers.for_each([&](T* c) { numbers(static_cast<const T*>(c)); });
    placed.bytes.for_each([&](std::uint8_t* c) { bytes(static_cast<const std::uint8_t*>(c)); });
  }
  template <class Each>
  void for_each_column_buffer(Each&& numbers, auto&& bytes) {
    columns_.numbers.for_each(numbers);
    columns_.bytes.for_each(bytes);
  }

 private:
  std::size_t size_ = 0, capacity_ = 0;
  detail::PlacedColumns<T> columns_;  // the states' columns, then the bonds', in one buffer, capacity_ long
  std::vector<T> scratch_numbers_;    // gather()'s one column
  std::vector<std::uint8_t> scratch_bytes_;

  detail::PlacedColumns<T> place(std::size_t count) const {
    ContactView<T, F> v;
    detail::JoinedColumns joined{v.states, v.bonds};
    constexpr int state_fields = detail::field_count<StateColumns<T, F>>();
    return detail::place_columns<T>(
        joined, count,
        [](int f) {
          return f < state_fields ? detail::state_field_kept<T, F>(f)
                                  : F.bonds && detail::bond_field_kept<T, F>(f - state_fields);
        },
        detail::contact_first_line);
  }
  void reallocate(std::size_t count) {
    detail::PlacedColumns<T> bigger = place(count);
    const auto keep = [&](auto* to, auto* from) {
      if (from) std::copy(from, from + size_, to);
    };
    bigger.numbers.for_each_with(columns_.numbers, keep);
    bigger.bytes.for_each_with(columns_.bytes, keep);
    columns_ = std::move(bigger);
    capacity_ = count;
  }
  void grow_for_one() {
    if (size_ == capacity_)
      reallocate(capacity_ < 8 ? 16 : detail::checked_product(capacity_, 2, "ContactArrays::push_back"));
  }
  // f(column) for every allocated column, the number type's and the byte-wide ones.
  template <class Each>
  void each_column(Each&& f) {
    columns_.numbers.for_each(f);
    columns_.bytes.for_each(f);
  }
  void clear_range(std::size_t first, std::size_t last) noexcept {
    each_column([&](auto* c) { std::fill(c + first, c + last, std::remove_pointer_t<decltype(c)>(0)); });
  }
  void check_index(const char* where, std::size_t i) const {
    if (i >= size_)
      throw std::out_of_range(std::string(where) + ": contact " + std::to_string(i) + " is not within [0, " +
                              std::to_string(size_) + ")");
  }
};

template <class T>
class KinematicsArrays {
 public:
  T dt{};  // one for the batch: the first set() takes it from its kinematics, later ones must agree

  explicit KinematicsArrays(std::size_t count = 0) { resize(count); }
  void resize(std::size_t count) {
    size_ = count;
    KinematicsColumns<T> c;
    data_ = detail::place_columns<T>(c, count, [](int) { return true; }, detail::kinematics_first_line);
  }
  std::size_t size() const noexcept { return size_; }

  KinematicsView<T> view() const noexcept {
    KinematicsView<T> v;
    v.size = size_;
    v.dt = dt;
    detail::bind_columns(v, data_);
    return v;
  }

  ContactKinematics<T> get(std::size_t i) const noexcept { return view().get(i); }
  // The columns, written contact by contact without the dt check (the
  // caller sets dt once: build_kinematics of host_arrays.hpp).
  KinematicsColumns<T> columns() noexcept {
    KinematicsColumns<T> c;
    detail::bind_columns(c, data_);
    return c;
  }
  // Throws std::invalid_argument when k.dt differs from the batch's dt (the
  // batched pass steps every contact with one dt).
  void set(std::size_t i, const ContactKinematics<T>& k) {
    if (dt == T(0)) dt = k.dt;
    if (!(k.dt == dt))
      throw std::invalid_argument("KinematicsArrays::set: contact " + std::to_string(i) + " has dt = " +
                                  std::to_string(double(k.dt)) + " s, the batch dt = " + std::to_string(double(dt)) +
                                  " s: one time step per batch");
    columns().set(i, k);
  }

 private:
  std::size_t size_ = 0;
  mutable detail::PlacedColumns<T> data_;  // view() of a const storage still points into it
};

template <class T>
class LoadArrays {
 public:
  explicit LoadArrays(std::size_t count = 0) { resize(count); }
  void resize(std::size_t count) {
    size_ = count;
    LoadsView<T> v;
    data_ = detail::place_columns<T>(v, count, [](int) { return true; }, detail::load_first_line);
  }
  std::size_t size() const noexcept { return size_; }

  LoadsView<T> view() noexcept {
    LoadsView<T> v;
    v.size = size_;
    detail::bind_columns(v, data_);
    return v;
  }
  ContactLoads<T> get(std::size_t i) noexcept { return view().get(i); }
  void set(std::size_t i, const ContactLoads<T>& l) noexcept { view().set(i, l); }

 private:
  std::size_t size_ = 0;
  detail::PlacedColumns<T> data_;
};

struct NoBreakageHandler {
  template <class Event>
  void operator()(std::size_t, const Event&) const noexcept {}
};

// Steps contacts [0, c.size) once; k and out must hold as many. `flags` is
// scratch space of one byte per contact (left untouched without F.bonds).
// `on_breakage(index, event)` is called for each bond that breaks (from pass
// 2, in index order). Returns the number of contacts stepped by the scalar pass.
template <class T, Features F, class Shrink, class OnBreakage = NoBreakageHandler>
std::size_t step_batch(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c, const KinematicsView<T>& k,
                       const LoadsView<T>& out, std::uint8_t* flags, OnBreakage&& on_breakage = OnBreakage{}) noexcept;

// The bond's share only, contact by contact what ContactLaw::step_bond gives,
// for a host whose own contact model supplies the unbonded contact (LAMMPS
// pair granular, say). Pass 1 neither reads nor writes the unbonded
// components of the state; pass 2 copies whole states, so their arrays must
// exist all the same. Same flags, passes and breakage calls as step_batch.
template <class T, Features F, class Shrink, class OnBreakage = NoBreakageHandler>
  requires(bool(F.bonds))
std::size_t step_batch_bonds(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c,
                             const KinematicsView<T>& k, const LoadsView<T>& out, std::uint8_t* flags,
                             OnBreakage&& on_breakage = OnBreakage{}) noexcept;

}  // namespace bondlaw

#include "batch_kernel.hpp"
