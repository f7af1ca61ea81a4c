// The batched path on the host's own particle arrays: kinematics built from
// its records (build_kinematics), the loads added back to them
// (add_sphere_loads). The same spheres as records (AoS) and as columns
// (SoA) give the same kinematics.
#include <bondlaw/bondlaw.hpp>
#include <array>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

struct Sphere {  // the host's record; any 3-scalar member works (T[3], std::array, Vec3, Eigen)
  std::array<double, 3> x, v, w, force, torque;
  double radius;
};

struct Pair {  // the host's neighbour list
  std::uint32_t i, j;
};

}  // namespace

int main() {
  const double R = 1e-4, dt = 1e-8;
  const bondlaw::ContactLaw<double> law;
  // A chain of three touching spheres along x, the last moving away.
  std::vector<Sphere> spheres(3);
  for (std::size_t s = 0; s < 3; ++s) spheres[s] = {{2 * R * double(s), 0, 0}, {}, {}, {}, {}, R};
  spheres[2].v = {1e-3, 0, 0};
  const std::vector<Pair> pairs{{0, 1}, {1, 2}};

  const Sphere* read = spheres.data();
  const bondlaw::SphereArrays<double> in{bondlaw::record_vectors(read, &Sphere::x), bondlaw::record_vectors(read, &Sphere::v),
                                         bondlaw::record_vectors(read, &Sphere::w),
                                         bondlaw::record_scalars(read, &Sphere::radius)};
  const bondlaw::SphereLoadArrays<double> out{bondlaw::record_vectors(spheres.data(), &Sphere::force),
                                              bondlaw::record_vectors(spheres.data(), &Sphere::torque)};
  const Pair* list = pairs.data();
  const auto first = bondlaw::record_scalars(list, &Pair::i), second = bondlaw::record_scalars(list, &Pair::j);

  bondlaw::ContactArrays<double> contacts;
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const auto bond = law.make_bond(R, R, 0.3 * 2 * R, 0);
    contacts.push_back(law.form_bond({}, bond, 0), bond);
  }
  bondlaw::KinematicsArrays<double> kinematics;
  bondlaw::LoadArrays<double> loads(pairs.size());
  std::vector<std::uint8_t> flags(pairs.size());
  for (int step = 0; step < 10; ++step) {
    for (Sphere& s : spheres) s.force = s.torque = {};
    bondlaw::build_kinematics(kinematics, in, first, second, pairs.size(), dt);
    bondlaw::step_batch(law, contacts.view(), kinematics.view(), loads.view(), flags.data());
    bondlaw::add_sphere_loads(out, first, second, loads.view(), kinematics.view());
    spheres[2].x[0] += spheres[2].v[0] * dt;  // the host's integration (one sphere moves)
  }
  std::printf("forces along x: %.3g %.3g %.3g N\n", spheres[0].force[0], spheres[1].force[0], spheres[2].force[0]);
  const double sum = spheres[0].force[0] + spheres[1].force[0] + spheres[2].force[0];
  if (!(spheres[2].force[0] < 0) || std::abs(sum) > 1e-12 * std::abs(spheres[2].force[0])) return 1;

  // The same spheres as columns (SoA), with plain index arrays.
  std::vector<double> x(3), y(3), z(3), zero(3), radius(3, R);
  for (std::size_t s = 0; s < 3; ++s) x[s] = spheres[s].x[0];
  std::vector<double> vx{0, 0, 1e-3};
  const bondlaw::SphereArrays<double> columns{bondlaw::column_vectors<const double>(x.data(), y.data(), z.data()),
                                              bondlaw::column_vectors<const double>(vx.data(), zero.data(), zero.data()),
                                              bondlaw::column_vectors<const double>(zero.data(), zero.data(), zero.data()),
                                              bondlaw::column<const double>(radius.data())};
  const std::uint32_t i[] = {0, 1}, j[] = {1, 2};
  bondlaw::KinematicsArrays<double> again;
  bondlaw::build_kinematics(again, columns, i, j, 2, dt);
  build_kinematics(kinematics, in, first, second, pairs.size(), dt);
  for (std::size_t c = 0; c < 2; ++c)
    if (again.get(c).overlap != kinematics.get(c).overlap) return 1;
  std::printf("contact 1's overlap: %.3g m from records and from columns\n", again.get(1).overlap);
  return 0;
}
