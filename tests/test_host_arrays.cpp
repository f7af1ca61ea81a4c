// The batched path on the host's own particle arrays (host_arrays.hpp):
// kinematics built from AoS records, interleaved triples and SoA columns equal
// contact_kinematics contact by contact, bit for bit; the loads added back
// equal sphere_loads contact by contact; a bonded chain stepped through
// ContactArrays + build_kinematics + step_batch + add_sphere_loads follows
// the scalar loop exactly.
#include <doctest/doctest.h>

#include <array>
#include <bondlaw/bondlaw.hpp>
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

template <class T>
struct SphereRecord {  // a host's AoS record, members of three kinds of 3-vector
  T x[3];
  std::array<T, 3> v;
  bondlaw::Vec3<T> w;
  T radius;
  T force[3], torque[3];
  int tag;  // a member the views skip
};

struct PairRecord {
  std::uint32_t i, j;
  double weight;  // a member the views skip
};

template <class T>
bool same_bits(const bondlaw::ContactKinematics<T>& a, const bondlaw::ContactKinematics<T>& b) {
  bool same = true;
  const auto check = [&](T p, T q) { same = same && std::memcmp(&p, &q, sizeof p) == 0; };
  const auto check3 = [&](const bondlaw::Vec3<T>& p, const bondlaw::Vec3<T>& q) {
    check(p.x, q.x);
    check(p.y, q.y);
    check(p.z, q.z);
  };
  check3(a.normal, b.normal);
  check(a.overlap, b.overlap);
  check3(a.contact_velocity, b.contact_velocity);
  check3(a.relative_angular_velocity, b.relative_angular_velocity);
  check3(a.frame_rotation, b.frame_rotation);
  check(a.radius1, b.radius1);
  check(a.radius2, b.radius2);
  check(a.dt, b.dt);
  return same;
}

// A random cloud of spheres in the three layouts, and pairs of neighbours.
template <class T>
struct Scene {
  static constexpr std::size_t spheres = 40;
  std::vector<SphereRecord<T>> records;
  std::vector<T> interleaved_x, interleaved_v, interleaved_w;
  std::vector<T> column[3][3];  // [quantity][component]
  std::vector<T> radius;
  std::vector<PairRecord> pairs;
  std::vector<int> sphere1, sphere2;

  Scene() {
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> u(-1, 1);
    records.resize(spheres);
    for (std::size_t i = 0; i < spheres; ++i) {
      auto& r = records[i];
      for (int c = 0; c < 3; ++c) {
        r.x[c] = T(1e-3 * u(random));
        r.v[std::size_t(c)] = T(1e-2 * u(random));
        r.force[c] = r.torque[c] = T(0);
      }
      r.w = {T(10 * u(random)), T(10 * u(random)), T(10 * u(random))};
      r.radius = T(1e-4 * (1.5 + 0.5 * u(random)));
      r.tag = int(i);
      const T q[3][3] = {{r.x[0], r.x[1], r.x[2]}, {r.v[0], r.v[1], r.v[2]}, {r.w.x, r.w.y, r.w.z}};
      for (int c = 0; c < 3; ++c) {
        interleaved_x.push_back(q[0][c]);
        interleaved_v.push_back(q[1][c]);
        interleaved_w.push_back(q[2][c]);
        for (int a = 0; a < 3; ++a) column[a][c].push_back(q[a][c]);
      }
      radius.push_back(r.radius);
    }
    for (std::uint32_t i = 0; i < spheres; ++i)
      for (std::uint32_t j = i + 1; j < spheres; j += 3) {
        pairs.push_back({i, j, 0.5});
        sphere1.push_back(int(i));
        sphere2.push_back(int(j));
      }
  }
  bondlaw::ContactKinematics<T> expected(std::size_t c, T dt) const {
    const auto& a = records[pairs[c].i];
    const auto& b = records[pairs[c].j];
    const auto v3 = [](const auto& p) { return bondlaw::Vec3<T>{p[0], p[1], p[2]}; };
    return bondlaw::contact_kinematics(v3(a.x), v3(a.v), a.w, a.radius, v3(b.x), v3(b.v), b.w, b.radius, dt);
  }
};

}  // namespace

TEST_CASE_TEMPLATE("kinematics from AoS records, interleaved triples and SoA columns equal contact_kinematics",
                   T, float, double) {
  const Scene<T> s;
  const T dt = T(1e-7);
  const std::size_t n = s.pairs.size();
  REQUIRE(n > 200);
  const SphereRecord<T>* r = s.records.data();
  const bondlaw::SphereArrays<T> aos{bondlaw::record_vectors(r, &SphereRecord<T>::x),
                                     bondlaw::record_vectors(r, &SphereRecord<T>::v),
                                     bondlaw::record_vectors(r, &SphereRecord<T>::w),
                                     bondlaw::record_scalars(r, &SphereRecord<T>::radius)};
  CHECK(aos.position.stride == std::ptrdiff_t(sizeof(SphereRecord<T>) / sizeof(T)));
  const bondlaw::SphereArrays<T> triples{bondlaw::interleaved(s.interleaved_x.data()),
                                         bondlaw::interleaved(s.interleaved_v.data()),
                                         bondlaw::interleaved(s.interleaved_w.data()), bondlaw::column(s.radius.data())};
  const auto columns = [&](int a) {
    return bondlaw::column_vectors(s.column[a][0].data(), s.column[a][1].data(), s.column[a][2].data());
  };
  const bondlaw::SphereArrays<T> soa{columns(0), columns(1), columns(2), bondlaw::column(s.radius.data())};

  bondlaw::KinematicsArrays<T> from_records, from_triples, from_columns(3);
  const PairRecord* p = s.pairs.data();
  bondlaw::build_kinematics(from_records, aos, bondlaw::record_scalars(p, &PairRecord::i),
                            bondlaw::record_scalars(p, &PairRecord::j), n, dt);
  bondlaw::build_kinematics(from_triples, triples, s.sphere1.data(), s.sphere2.data(), n, dt);
  bondlaw::build_kinematics(from_columns, soa, s.sphere1.data(), s.sphere2.data(), n, dt);
  for (const auto* k : {&from_records, &from_triples, &from_columns}) {
    REQUIRE(k->size() == n);
    CHECK(k->dt == dt);
    std::size_t differing = 0;
    for (std::size_t c = 0; c < n; ++c) differing += !same_bits(k->get(c), s.expected(c, dt));
    CHECK(differing == 0);
  }
  // No records at all (an empty vector's data()): null views, and nothing to build.
  const std::vector<SphereRecord<T>> none;
  const auto empty = bondlaw::record_vectors(none.data(), &SphereRecord<T>::x);
  CHECK(empty.component[0] == nullptr);
  CHECK(bondlaw::record_scalars(none.data(), &SphereRecord<T>::radius).value == nullptr);
  bondlaw::KinematicsArrays<T> nothing;
  bondlaw::build_kinematics(nothing, bondlaw::SphereArrays<T>{empty, empty, empty, {}}, s.sphere1.data(),
                            s.sphere2.data(), 0, dt);
  CHECK(nothing.size() == 0);
  // The next step's kinematics replace the batch's dt (it is one per step).
  bondlaw::build_kinematics(from_triples, triples, s.sphere1.data(), s.sphere2.data(), n, T(2) * dt);
  CHECK(from_triples.dt == T(2) * dt);
  CHECK(same_bits(from_triples.get(n - 1), s.expected(n - 1, T(2) * dt)));

  // By ranges, as threads would split the contacts: [100, 229) is one 128-contact block and one more, an empty one too.
  bondlaw::KinematicsArrays<T> by_ranges(n);
  by_ranges.dt = dt;
  for (const auto& [first, last] : {std::pair<std::size_t, std::size_t>{0, 100}, {100, 100}, {100, 229}, {229, n}})
    bondlaw::build_kinematics_range(by_ranges.columns(), soa, bondlaw::column(s.sphere1.data()),
                                    bondlaw::column(s.sphere2.data()), first, last, dt);
  std::size_t differing = 0;
  for (std::size_t c = 0; c < n; ++c) differing += !same_bits(by_ranges.get(c), s.expected(c, dt));
  CHECK(differing == 0);
}

TEST_CASE_TEMPLATE("build_kinematics: periodic images through wrap, a bad dt refused", T, float, double) {
  const T box = T(1e-3), R = T(1e-4);
  // Two spheres 0.05 R apart across the periodic face x = 0 / x = box.
  const T x[6] = {T(0.5) * R, 0, 0, box - T(1.45) * R, 0, 0}, zero[6] = {}, radius[2] = {R, R};
  const bondlaw::SphereArrays<T> spheres{bondlaw::interleaved(x), bondlaw::interleaved(zero), bondlaw::interleaved(zero),
                                         bondlaw::column(radius)};
  const int i[1] = {0}, j[1] = {1};
  bondlaw::KinematicsArrays<T> k;
  const auto minimum_image = [box](std::size_t, const bondlaw::Vec3<T>& x1, bondlaw::Vec3<T> x2) {
    x2.x -= box * std::round((x2.x - x1.x) / box);
    return x2;
  };
  bondlaw::build_kinematics(k, spheres, i, j, 1, T(1e-7), minimum_image);
  const auto image = k.get(0);
  CHECK(image.overlap == doctest::Approx(double(T(0.05) * R)).epsilon(1e-4));
  CHECK(image.normal.x == doctest::Approx(-1.0));
  bondlaw::build_kinematics(k, spheres, i, j, 1, T(1e-7));  // without wrap: a box apart, no contact
  CHECK(k.get(0).overlap < -T(0.5) * box);
  for (const T bad : {T(0), T(-1e-7), std::numeric_limits<T>::quiet_NaN()}) {
    try {
      bondlaw::build_kinematics(k, spheres, i, j, 1, bad);
      FAIL("a bad dt was accepted");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find("dt") != std::string::npos);
      CHECK(std::string(e.what()).find("is out of range (0, inf)") != std::string::npos);
    }
  }
}

TEST_CASE_TEMPLATE("build_kinematics refuses a non-finite position or coincident centres, naming contact and spheres", T,
                   float, double) {
  const T R = T(1e-4), nan = std::numeric_limits<T>::quiet_NaN();
  // Spheres 0-3 along x, touching; contacts (0, 1), (1, 2), (2, 3).
  T x[12] = {0, 0, 0, T(2) * R, 0, 0, T(4) * R, 0, 0, T(6) * R, 0, 0};
  const T zero[12] = {}, radius[4] = {R, R, R, R};
  const int i[3] = {0, 1, 2}, j[3] = {1, 2, 3};
  const auto build = [&] {
    bondlaw::KinematicsArrays<T> k;
    const bondlaw::SphereArrays<T> spheres{bondlaw::interleaved(static_cast<const T*>(x)), bondlaw::interleaved(zero),
                                           bondlaw::interleaved(zero), bondlaw::column(radius)};
    bondlaw::build_kinematics(k, spheres, i, j, 3, T(1e-7));
    return k;
  };
  CHECK(bondlaw::first_invalid_kinematics(build().view(), 0, 3) == 3);
  x[7] = nan;  // sphere 2's y
  CHECK_THROWS_WITH_AS(build(), doctest::Contains("contact 1 (spheres 1 and 2) has no finite kinematics"),
                       std::invalid_argument);
  x[7] = 0;
  x[9] = x[6];  // sphere 3 on sphere 2
  CHECK_THROWS_WITH_AS(build(), doctest::Contains("contact 2 (spheres 2 and 3)"), std::invalid_argument);
  // The unchecked range form, and the host's check after it.
  bondlaw::KinematicsArrays<T> k(3);
  const bondlaw::SphereArrays<T> spheres{bondlaw::interleaved(static_cast<const T*>(x)), bondlaw::interleaved(zero),
                                         bondlaw::interleaved(zero), bondlaw::column(radius)};
  bondlaw::build_kinematics_range(k.columns(), spheres, bondlaw::column(i), bondlaw::column(j), 0, 3, T(1e-7));
  CHECK(bondlaw::first_invalid_kinematics(k.view(), 0, 3) == 2);
  CHECK(bondlaw::first_invalid_kinematics(k.view(), 0, 2) == 2);
}

TEST_CASE_TEMPLATE("a bonded chain stepped batched on the host's arrays follows the scalar loop exactly", T, float,
                   double) {
  // Five spheres in a row, bonded, the last pulled away, the first spinning:
  // records (AoS) for the batched run, a copy for the scalar run.
  constexpr std::size_t spheres = 5, contacts = 4;
  const T R = T(1e-4), dt = T(1e-8);
  std::vector<SphereRecord<T>> batched(spheres);
  for (std::size_t i = 0; i < spheres; ++i) {
    auto& r = batched[i];
    r = {};
    r.x[2] = T(2) * R * T(i) * T(0.999);
    r.radius = R;
  }
  batched[spheres - 1].v[2] = T(0.5);
  batched[spheres - 1].v[0] = T(0.1);
  batched[0].w = {T(0), T(0), T(5)};
  auto scalar = batched;
  std::vector<PairRecord> pairs;
  for (std::uint32_t c = 0; c < contacts; ++c) pairs.push_back({c, c + 1, 0});

  const bondlaw::ContactLaw<T> law;
  bondlaw::ContactArrays<T> stored(contacts);
  std::vector<bondlaw::ContactState<T>> scalar_states(contacts);
  std::vector<bondlaw::BondConstants<T>> bonds;
  for (std::size_t c = 0; c < contacts; ++c) {
    bonds.push_back(law.make_bond(R, R, T(0.3) * T(2) * R, T(0)));
    scalar_states[c] = law.form_bond({}, bonds[c], T(2) * R * T(0.001));
    stored.set_state(c, scalar_states[c]);
    stored.set_bond(c, bonds[c]);
  }
  bondlaw::KinematicsArrays<T> kinematics;
  bondlaw::LoadArrays<T> loads(contacts);
  std::vector<std::uint8_t> flags(contacts);
  const auto pair1 = bondlaw::record_scalars(static_cast<const PairRecord*>(pairs.data()), &PairRecord::i);
  const auto pair2 = bondlaw::record_scalars(static_cast<const PairRecord*>(pairs.data()), &PairRecord::j);
  int batched_breakages = 0, scalar_breakages = 0;
  for (int step = 0; step < 3000; ++step) {
    for (auto* spheres_now : {&batched, &scalar})
      for (auto& r : *spheres_now)
        for (int c = 0; c < 3; ++c) r.force[c] = r.torque[c] = T(0);
    SphereRecord<T>* r = batched.data();
    const SphereRecord<T>* read = r;
    const bondlaw::SphereArrays<T> in{bondlaw::record_vectors(read, &SphereRecord<T>::x),
                                      bondlaw::record_vectors(read, &SphereRecord<T>::v),
                                      bondlaw::record_vectors(read, &SphereRecord<T>::w),
                                      bondlaw::record_scalars(read, &SphereRecord<T>::radius)};
    bondlaw::build_kinematics(kinematics, in, pair1, pair2, contacts, dt);
    bondlaw::step_batch(law, stored.view(), kinematics.view(), loads.view(), flags.data(),
                        [&](std::size_t, const auto&) { ++batched_breakages; });
    const bondlaw::SphereLoadArrays<T> out{bondlaw::record_vectors(r, &SphereRecord<T>::force),
                                           bondlaw::record_vectors(r, &SphereRecord<T>::torque)};
    bondlaw::add_sphere_loads(out, pair1, pair2, loads.view(), kinematics.view());

    for (std::size_t c = 0; c < contacts; ++c) {  // the scalar loop over the copy
      const auto& a = scalar[pairs[c].i];
      const auto& b = scalar[pairs[c].j];
      const auto v3 = [](const auto& p) { return bondlaw::Vec3<T>{p[0], p[1], p[2]}; };
      const auto k = bondlaw::contact_kinematics(v3(a.x), v3(a.v), a.w, a.radius, v3(b.x), v3(b.v), b.w, b.radius, dt);
      const auto result = law.step(scalar_states[c], bonds[c], k);
      scalar_states[c] = result.state;
      scalar_breakages += result.event.occurred();
      const auto l = bondlaw::sphere_loads(result.loads, k);
      auto& s1 = scalar[pairs[c].i];
      auto& s2 = scalar[pairs[c].j];
      for (int d = 0; d < 3; ++d) {
        const T f1[3] = {l.force1.x, l.force1.y, l.force1.z}, t1[3] = {l.torque1.x, l.torque1.y, l.torque1.z};
        const T f2[3] = {l.force2.x, l.force2.y, l.force2.z}, t2[3] = {l.torque2.x, l.torque2.y, l.torque2.z};
        s1.force[d] += f1[d];
        s1.torque[d] += t1[d];
        s2.force[d] += f2[d];
        s2.torque[d] += t2[d];
      }
    }
    bool same_loads = true;
    for (std::size_t i = 0; i < spheres; ++i)
      same_loads = same_loads && std::memcmp(batched[i].force, scalar[i].force, sizeof scalar[i].force) == 0 &&
                   std::memcmp(batched[i].torque, scalar[i].torque, sizeof scalar[i].torque) == 0;
    REQUIRE(same_loads);
    for (auto* spheres_now : {&batched, &scalar})  // imposed motion: positions only
      for (auto& s : *spheres_now)
        for (int d = 0; d < 3; ++d) s.x[d] += s.v[std::size_t(d)] * dt;
  }
  for (std::size_t c = 0; c < contacts; ++c) CHECK(stored.state(c) == scalar_states[c]);
  CHECK(batched_breakages == scalar_breakages);
  CHECK(batched_breakages >= 1);  // the pulled end's bond broke: pass 2 and the post-failure contact ran too
  CHECK(std::abs(batched[0].torque[2]) > T(0));  // the spin loaded the first bond
}
