// The batched path: one call steps many contacts stored as structure of
// arrays (SoA), so that the compiler vectorizes the common case across
// contacts. Results equal those of ContactLaw::step to a few ulps (tested).
//
// Two passes. Pass 1, branch-free and vectorizable, advances every contact
// whose bond (if any) the tabulated envelope bounds prove intact; it leaves
// untouched, and flags, each bonded contact that might break. Pass 2 runs the
// scalar step on the flagged contacts (exact failure check, breakage, events).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "contact.hpp"

namespace bondlaw {

// Views over structure-of-arrays buffers the host owns: one pointer per
// component, no copies. A disabled feature's pointers may be null. Unbonded
// contacts keep zero bond constants. The owning containers below
// (ContactArrays, KinematicsArrays, LoadArrays) hand out such views.
template <class T, Features F = full_model>
struct ContactView {
  using State = ContactState<T, F>;
  using Bond = BondConstants<T, F>;
  static constexpr std::uint8_t serial_flag = 1, breakable_flag = 2;

  std::size_t size = 0;
  // State components.
  T* shear_force[3]{};
  T* rolling_moment[3]{};
  T* twisting_moment{};
  T* bond_shear_force[3]{};
  T* bond_rolling_moment[3]{};
  T* bond_twisting_moment{};
  T* reference_overlap{};
  T* slip{};
  T* initial_contact_radius{};
  std::uint8_t* bond_state{};
  // Bond constants.
  T* normal_stiffness{};
  T* shear_stiffness{};
  T* rolling_stiffness{};
  T* twisting_stiffness{};
  T* compressive_strength{};
  T* tensile_strength{};
  T* inv_normal_range{};
  T* inv_moment_range{};
  T* bond_radius{};
  std::uint8_t* bond_flags{};  // serial_flag | breakable_flag

  // Contacts [begin, begin + count) of this view.
  ContactView slice(std::size_t begin, std::size_t count) const noexcept {
    ContactView v = *this;
    v.size = count;
    const auto shift = [begin](auto*& ptr) {
      if (ptr) ptr += begin;
    };
    for (int c = 0; c < 3; ++c) {
      shift(v.shear_force[c]);
      shift(v.rolling_moment[c]);
      shift(v.bond_shear_force[c]);
      shift(v.bond_rolling_moment[c]);
    }
    for (T** ptr : {&v.twisting_moment, &v.bond_twisting_moment, &v.reference_overlap, &v.slip,
                    &v.initial_contact_radius, &v.normal_stiffness, &v.shear_stiffness, &v.rolling_stiffness,
                    &v.twisting_stiffness, &v.compressive_strength, &v.tensile_strength, &v.inv_normal_range,
                    &v.inv_moment_range, &v.bond_radius})
      shift(*ptr);
    shift(v.bond_state);
    shift(v.bond_flags);
    return v;
  }

  State state(std::size_t i) const noexcept {
    State s;
    s.shear_force = {shear_force[0][i], shear_force[1][i], shear_force[2][i]};
    if constexpr (F.rolling) s.rolling_moment = {rolling_moment[0][i], rolling_moment[1][i], rolling_moment[2][i]};
    if constexpr (F.twisting) s.twisting_moment = twisting_moment[i];
    if constexpr (F.bonds) {
      s.bond_shear_force = {bond_shear_force[0][i], bond_shear_force[1][i], bond_shear_force[2][i]};
      if constexpr (F.rolling)
        s.bond_rolling_moment = {bond_rolling_moment[0][i], bond_rolling_moment[1][i], bond_rolling_moment[2][i]};
      if constexpr (F.twisting) s.bond_twisting_moment = bond_twisting_moment[i];
      s.reference_overlap = reference_overlap[i];
      s.bond = static_cast<BondState>(bond_state[i]);
    }
    if constexpr (F.modification2) {
      s.slip = slip[i];
      s.initial_contact_radius = initial_contact_radius[i];
    }
    return s;
  }

  void set_state(std::size_t i, const State& s) const noexcept {
    store(shear_force, i, s.shear_force);
    if constexpr (F.rolling) store(rolling_moment, i, s.rolling_moment);
    if constexpr (F.twisting) twisting_moment[i] = s.twisting_moment;
    if constexpr (F.bonds) {
      store(bond_shear_force, i, s.bond_shear_force);
      if constexpr (F.rolling) store(bond_rolling_moment, i, s.bond_rolling_moment);
      if constexpr (F.twisting) bond_twisting_moment[i] = s.bond_twisting_moment;
      reference_overlap[i] = s.reference_overlap;
      bond_state[i] = static_cast<std::uint8_t>(s.bond);
    }
    if constexpr (F.modification2) {
      slip[i] = s.slip;
      initial_contact_radius[i] = s.initial_contact_radius;
    }
  }

  Bond bond(std::size_t i) const noexcept
    requires(F.bonds)
  {
    Bond b;
    b.normal_stiffness = normal_stiffness[i];
    b.shear_stiffness = shear_stiffness[i];
    if constexpr (F.rolling) b.rolling_stiffness = rolling_stiffness[i];
    if constexpr (F.twisting) b.twisting_stiffness = twisting_stiffness[i];
    b.strength = {compressive_strength[i], tensile_strength[i], inv_normal_range[i], inv_moment_range[i]};
    if constexpr (F.modification2) b.radius = bond_radius[i];
    b.type = (bond_flags[i] & serial_flag) ? BondType::serial : BondType::parallel;
    b.breakable = (bond_flags[i] & breakable_flag) != 0;
    return b;
  }

  void set_bond(std::size_t i, const Bond& b) const noexcept
    requires(F.bonds)
  {
    normal_stiffness[i] = b.normal_stiffness;
    shear_stiffness[i] = b.shear_stiffness;
    if constexpr (F.rolling) rolling_stiffness[i] = b.rolling_stiffness;
    if constexpr (F.twisting) twisting_stiffness[i] = b.twisting_stiffness;
    compressive_strength[i] = b.strength.Rnc;
    tensile_strength[i] = b.strength.Rnt;
    inv_normal_range[i] = b.strength.inv_normal_range;
    inv_moment_range[i] = b.strength.inv_moment_range;
    if constexpr (F.modification2) bond_radius[i] = b.radius;
    bond_flags[i] = static_cast<std::uint8_t>((b.type == BondType::serial ? serial_flag : 0) |
                                              (b.breakable ? breakable_flag : 0));
  }

  static void store(T* const (&a)[3], std::size_t i, const Vec3<T>& v) noexcept {
    a[0][i] = v.x;
    a[1][i] = v.y;
    a[2][i] = v.z;
  }
};

// SoA kinematics (same meaning as ContactKinematics; one dt for the batch).
template <class T>
struct KinematicsView {
  std::size_t size = 0;
  const T* normal[3]{};
  const T* overlap{};
  const T* contact_velocity[3]{};
  const T* relative_angular_velocity[3]{};
  const T* frame_rotation[3]{};
  const T* radius1{};
  const T* radius2{};
  T dt{};

  KinematicsView slice(std::size_t begin, std::size_t count) const noexcept {
    KinematicsView v = *this;
    v.size = count;
    for (int c = 0; c < 3; ++c) {
      v.normal[c] += begin;
      v.contact_velocity[c] += begin;
      v.relative_angular_velocity[c] += begin;
      v.frame_rotation[c] += begin;
    }
    v.overlap += begin;
    v.radius1 += begin;
    v.radius2 += begin;
    return v;
  }

  ContactKinematics<T> get(std::size_t i) const noexcept {
    ContactKinematics<T> k;
    k.normal = {normal[0][i], normal[1][i], normal[2][i]};
    k.overlap = overlap[i];
    k.contact_velocity = {contact_velocity[0][i], contact_velocity[1][i], contact_velocity[2][i]};
    k.relative_angular_velocity = {relative_angular_velocity[0][i], relative_angular_velocity[1][i],
                                   relative_angular_velocity[2][i]};
    k.frame_rotation = {frame_rotation[0][i], frame_rotation[1][i], frame_rotation[2][i]};
    k.radius1 = radius1[i];
    k.radius2 = radius2[i];
    k.dt = dt;
    return k;
  }
};

// SoA loads (same meaning as ContactLoads).
template <class T>
struct LoadsView {
  std::size_t size = 0;
  T* force[3]{};
  T* moment[3]{};
  T* normal_force{};

  LoadsView slice(std::size_t begin, std::size_t count) const noexcept {
    LoadsView v = *this;
    v.size = count;
    for (int c = 0; c < 3; ++c) {
      v.force[c] += begin;
      v.moment[c] += begin;
    }
    v.normal_force += begin;
    return v;
  }
  void set(std::size_t i, const ContactLoads<T>& l) const noexcept {
    force[0][i] = l.force.x;
    force[1][i] = l.force.y;
    force[2][i] = l.force.z;
    moment[0][i] = l.moment.x;
    moment[1][i] = l.moment.y;
    moment[2][i] = l.moment.z;
    normal_force[i] = l.normal_force;
  }
  ContactLoads<T> get(std::size_t i) const noexcept {
    return {{force[0][i], force[1][i], force[2][i]}, {moment[0][i], moment[1][i], moment[2][i]}, normal_force[i]};
  }
};

namespace detail {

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

// One allocation for all the components of a storage class. Large columns
// start one 64-byte line further along the 4 KiB page than the one before
// (each class from its own first line): separate large allocations all start
// at the same page offset, so their streams would share L1 sets and alias
// each other's loads and stores (docs/performance.md). Small columns follow
// each other an odd number of lines apart: up to 64 of them, all of one size,
// then start on 64 different lines of the page.
template <class T, int Components>
class StaggeredColumns {
 public:
  StaggeredColumns() = default;
  // sizes[c] elements for component c (0: not allocated, a null column).
  StaggeredColumns(const std::size_t (&sizes)[Components], int first_line) { place(sizes, first_line); }
  // Every component `count` elements.
  StaggeredColumns(std::size_t count, int first_line) {
    std::size_t sizes[Components];
    std::fill(std::begin(sizes), std::end(sizes), count);
    place(sizes, first_line);
  }
  T* column(int c) noexcept { return offset_[c] == none ? nullptr : storage_.data() + offset_[c]; }
  const T* column(int c) const noexcept { return offset_[c] == none ? nullptr : storage_.data() + offset_[c]; }

 private:
  static constexpr std::size_t none = ~std::size_t(0);
  std::vector<T, LineAllocator<T>> storage_;
  std::array<std::size_t, Components> offset_ = make_none();

  void place(const std::size_t* sizes, int first_line) {
    constexpr std::size_t line = 64 / sizeof(T), page = 4096 / sizeof(T), small = 16 * page;
    std::size_t end = 0, slot = std::size_t(first_line);
    for (int c = 0; c < Components; ++c) {
      if (sizes[c] == 0) continue;
      const std::size_t lines = (sizes[c] + line - 1) / line;
      if (sizes[c] >= small) {
        const std::size_t wanted = slot++ * line % page;  // this column's place along the page
        offset_[c] = end + (wanted + page - end % page) % page;
        end = offset_[c] + lines * line;
      } else {
        // An odd number of lines from one column to the next (a column of 256
        // doubles is 32 lines: packed tight, every other column would start
        // at the same page offset).
        offset_[c] = end;
        end += (lines | 1) * line;
      }
    }
    storage_.assign(end, T(0));
  }
  static constexpr std::array<std::size_t, Components> make_none() {
    std::array<std::size_t, Components> a{};
    a.fill(none);
    return a;
  }
};

// The first 64-byte line along the page of each storage class's columns
// (26 + 7 + 15 columns: each stream of a batch on a line of its own).
inline constexpr int contact_first_line = 0, load_first_line = 26, kinematics_first_line = 33;

}  // namespace detail

// Owning SoA storage of states and bond constants (only enabled components
// are allocated).
template <class T, Features F = full_model>
class ContactArrays {
 public:
  explicit ContactArrays(std::size_t count = 0) { resize(count); }
  std::size_t size() const noexcept { return size_; }

  void resize(std::size_t count) {
    size_ = count;
    const auto on = [count](bool enabled) { return enabled ? count : std::size_t(0); };
    const std::size_t b = on(F.bonds);
    const std::size_t sizes[components] = {count, count, count, on(F.rolling), on(F.rolling), on(F.rolling),
                                           on(F.twisting), b, b, b, on(F.bonds && F.rolling),
                                           on(F.bonds && F.rolling), on(F.bonds && F.rolling),
                                           on(F.bonds && F.twisting), b, on(F.modification2), on(F.modification2),
                                           b, b, on(F.bonds && F.rolling), on(F.bonds && F.twisting), b, b, b, b,
                                           on(F.modification2)};
    data_ = detail::StaggeredColumns<T, components>(sizes, detail::contact_first_line);
    bond_state_.assign(b, 0);
    bond_flags_.assign(b, 0);
  }

  ContactView<T, F> view() noexcept {
    ContactView<T, F> v;
    v.size = size_;
    int c = 0;
    const auto next = [&]() { return data_.column(c++); };
    for (auto& ptr : v.shear_force) ptr = next();
    for (auto& ptr : v.rolling_moment) ptr = next();
    v.twisting_moment = next();
    for (auto& ptr : v.bond_shear_force) ptr = next();
    for (auto& ptr : v.bond_rolling_moment) ptr = next();
    v.bond_twisting_moment = next();
    v.reference_overlap = next();
    v.slip = next();
    v.initial_contact_radius = next();
    v.normal_stiffness = next();
    v.shear_stiffness = next();
    v.rolling_stiffness = next();
    v.twisting_stiffness = next();
    v.compressive_strength = next();
    v.tensile_strength = next();
    v.inv_normal_range = next();
    v.inv_moment_range = next();
    v.bond_radius = next();
    v.bond_state = bond_state_.empty() ? nullptr : bond_state_.data();
    v.bond_flags = bond_flags_.empty() ? nullptr : bond_flags_.data();
    return v;
  }

  ContactState<T, F> state(std::size_t i) noexcept { return view().state(i); }
  void set_state(std::size_t i, const ContactState<T, F>& s) noexcept { view().set_state(i, s); }
  BondConstants<T, F> bond(std::size_t i) noexcept
    requires(F.bonds)
  {
    return view().bond(i);
  }
  void set_bond(std::size_t i, const BondConstants<T, F>& b) noexcept
    requires(F.bonds)
  {
    view().set_bond(i, b);
  }

 private:
  static constexpr int components = 26;
  std::size_t size_ = 0;
  detail::StaggeredColumns<T, components> data_;
  std::vector<std::uint8_t> bond_state_, bond_flags_;
};

template <class T>
class KinematicsArrays {
 public:
  T dt{};

  explicit KinematicsArrays(std::size_t count = 0) { resize(count); }
  void resize(std::size_t count) {
    size_ = count;
    data_ = detail::StaggeredColumns<T, components>(count, detail::kinematics_first_line);
  }
  std::size_t size() const noexcept { return size_; }

  KinematicsView<T> view() const noexcept {
    KinematicsView<T> v;
    v.size = size_;
    v.dt = dt;
    int c = 0;
    for (auto& ptr : v.normal) ptr = data_.column(c++);
    v.overlap = data_.column(c++);
    for (auto& ptr : v.contact_velocity) ptr = data_.column(c++);
    for (auto& ptr : v.relative_angular_velocity) ptr = data_.column(c++);
    for (auto& ptr : v.frame_rotation) ptr = data_.column(c++);
    v.radius1 = data_.column(c++);
    v.radius2 = data_.column(c++);
    return v;
  }

  ContactKinematics<T> get(std::size_t i) const noexcept { return view().get(i); }
  void set(std::size_t i, const ContactKinematics<T>& k) noexcept {
    const T values[components] = {k.normal.x, k.normal.y, k.normal.z, k.overlap,
                                  k.contact_velocity.x, k.contact_velocity.y, k.contact_velocity.z,
                                  k.relative_angular_velocity.x, k.relative_angular_velocity.y,
                                  k.relative_angular_velocity.z, k.frame_rotation.x, k.frame_rotation.y,
                                  k.frame_rotation.z, k.radius1, k.radius2};
    for (int c = 0; c < components; ++c) data_.column(c)[i] = values[c];
    dt = k.dt;
  }

 private:
  static constexpr int components = 15;
  std::size_t size_ = 0;
  detail::StaggeredColumns<T, components> data_;
};

template <class T>
class LoadArrays {
 public:
  explicit LoadArrays(std::size_t count = 0) { resize(count); }
  void resize(std::size_t count) {
    size_ = count;
    data_ = detail::StaggeredColumns<T, components>(count, detail::load_first_line);
  }
  std::size_t size() const noexcept { return size_; }

  LoadsView<T> view() noexcept {
    LoadsView<T> v;
    v.size = size_;
    for (int c = 0; c < 3; ++c) {
      v.force[c] = data_.column(c);
      v.moment[c] = data_.column(3 + c);
    }
    v.normal_force = data_.column(6);
    return v;
  }
  ContactLoads<T> get(std::size_t i) noexcept { return view().get(i); }
  void set(std::size_t i, const ContactLoads<T>& l) noexcept { view().set(i, l); }

 private:
  static constexpr int components = 7;
  std::size_t size_ = 0;
  detail::StaggeredColumns<T, components> data_;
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
  requires(F.bonds)
std::size_t step_batch_bonds(const ContactLaw<T, F, Shrink>& law, const ContactView<T, F>& c,
                             const KinematicsView<T>& k, const LoadsView<T>& out, std::uint8_t* flags,
                             OnBreakage&& on_breakage = OnBreakage{}) noexcept;

}  // namespace bondlaw

#include "batch_kernel.hpp"
