// The batched path: contacts stored as structure of arrays (ContactArrays),
// their kinematics and loads as columns (KinematicsArrays, LoadArrays), one
// call steps them all (step_batch); the storage follows a neighbour-list
// rebuild (gather, push_back, erase_swap, permute).
#include <bondlaw/bondlaw.hpp>
#include <cstdio>
#include <vector>

int main() {
  using T = double;
  using V = bondlaw::Vec3<T>;
  const bondlaw::ContactLaw<T> law;
  const T R = 1e-4, dt = 1e-8;

  // Four contacts along x: pair c between a sphere at the origin and one at
  // x = 2R + opening[c]; contacts 0-2 bonded, 3 unbonded (zero constants).
  const T opening[] = {1e-12, 1e-9, 1e-6, -1e-7};  // [m]; the third breaks at once (Rnt/Kn,b: 6e-7 m)
  bondlaw::ContactArrays<T> contacts;
  bondlaw::KinematicsArrays<T> kinematics(4);
  std::vector<bondlaw::ContactKinematics<T>> k(4);
  for (std::size_t c = 0; c < 4; ++c) {
    k[c] = bondlaw::contact_kinematics(V{}, V{}, V{}, R, V{2 * R + opening[c], 0, 0}, V{}, V{}, R, dt);
    kinematics.set(c, k[c]);  // the first set() fixes the batch's dt
    if (c < 3) {
      const auto bond = law.make_bond(R, R, 0.3 * 2 * R, 0);
      contacts.push_back(law.form_bond({}, bond, 0), bond);
    } else {
      contacts.push_back({});
    }
  }
  bondlaw::LoadArrays<T> loads(contacts.size());
  std::vector<std::uint8_t> flags(contacts.size());  // the passes' scratch, a byte per contact

  // What each contact would get from the scalar step, to compare.
  std::vector<bondlaw::StepResult<T, bondlaw::full_model>> scalar;
  for (std::size_t c = 0; c < 4; ++c)
    scalar.push_back(c < 3 ? law.step(contacts.state(c), contacts.bond(c), k[c]) : law.step(contacts.state(c), k[c]));

  std::size_t broken = 0;
  const std::size_t rechecked = bondlaw::step_batch(
      law, contacts.view(), kinematics.view(), loads.view(), flags.data(),
      [&](std::size_t c, const bondlaw::ContactLaw<T>::Event& e) {
        std::printf("contact %zu: %s bond broke in %s\n", c, bondlaw::to_string(e.kind), bondlaw::to_string(e.mode));
        ++broken;
      });
  std::printf("%zu contacts stepped, %zu by the scalar pass, %zu broken\n", contacts.size(), rechecked, broken);
  for (std::size_t c = 0; c < 4; ++c) {
    const bondlaw::ContactLoads<T> l = loads.get(c);
    std::printf("contact %zu: Fn = %.3g N, bond %s\n", c, l.normal_force, bondlaw::to_string(contacts.state(c).bond));
    if (!(contacts.state(c) == scalar[c].state) || l.normal_force != scalar[c].loads.normal_force) return 1;
  }

  // A host with its own unbonded model: the bonds' share of contacts [0, 2) only.
  bondlaw::step_batch_bonds(law, contacts.view().slice(0, 2), kinematics.view().slice(0, 2), loads.view().slice(0, 2),
                            flags.data());

  // The neighbour list is rebuilt: new contact 0 is old 3, then a fresh
  // contact, then old 0; the others are dropped.
  const auto kept = contacts.state(0);
  contacts.gather({3, bondlaw::ContactArrays<T>::fresh, 0});
  if (contacts.size() != 3 || !(contacts.state(2) == kept) || !(contacts.state(1) == bondlaw::ContactState<T>{}))
    return 1;
  contacts.push_back(kept, contacts.bond(2));  // index 3
  contacts.erase_swap(0);                      // old 3 moves into 0
  contacts.permute({2, 1, 0});                 // reversed
  std::printf("after the rebuild: %zu contacts, the first bonded: %s\n", contacts.size(),
              bondlaw::to_string(contacts.state(0).bond));
  return broken == 1 && contacts.size() == 3 ? 0 : 1;
}
