// Checkpoints: contact storage saved and loaded back bit for bit (binary and
// text); a checkpoint of another layout (number type, features) is refused.
#include <bondlaw/bondlaw.hpp>
#include <cstdio>
#include <sstream>
#include <stdexcept>

int main() {
  using V = bondlaw::Vec3<double>;
  const bondlaw::ContactLaw<double> law;
  const double R = 1e-4, dt = 1e-8;
  bondlaw::ContactArrays<double> contacts;
  for (int c = 0; c < 3; ++c) {
    const auto bond = law.make_bond(R, R, 0.3 * 2 * R, 0);
    // Each contact sheared a little so that its state is not all zero.
    const auto k = bondlaw::contact_kinematics(V{}, V{0, 1e-3 * c, 0}, V{}, R, V{2 * R, 0, 0}, V{}, V{}, R, dt);
    contacts.push_back(law.step(law.form_bond({}, bond, 0), bond, k).state, bond);
  }
  std::printf("layout: %s\n", bondlaw::layout_tag<double, bondlaw::full_model>().c_str());

  for (const auto format : {bondlaw::CheckpointFormat::binary, bondlaw::CheckpointFormat::text}) {
    std::stringstream file;
    bondlaw::save_contacts(file, contacts, format);
    bondlaw::ContactArrays<double> loaded;
    bondlaw::load_contacts(file, loaded);
    for (std::size_t c = 0; c < contacts.size(); ++c)
      if (!(loaded.state(c) == contacts.state(c)) || !(loaded.bond(c) == contacts.bond(c))) return 1;
    std::printf("%s: %zu contacts back bit for bit\n", format == bondlaw::CheckpointFormat::binary ? "binary" : "text",
                loaded.size());
  }

  std::stringstream file;
  bondlaw::save_contacts(file, contacts);
  bondlaw::ContactArrays<double, bondlaw::minimal_bonded> other;
  try {
    bondlaw::load_contacts(file, other);
    return 1;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    std::printf("another feature set: %s\n", message.substr(0, message.find('\n')).c_str());
  }
  return 0;
}
