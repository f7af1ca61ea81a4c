// libFuzzer target: arbitrary kinematics and bond geometry drive the contact
// law through a sequence of steps; after every step the invariants of
// docs/contact-law.md must hold:
//   - loads and state are finite;
//   - the unbonded tangential force stays within mu Fn,p, the rolling and
//     twisting moments within their peaks (Table 1);
//   - a broken bond carries no load;
//   - an intact bond's loads are inside the failure surface (0 < fn < 1, sum < 1).
// Built with clang -fsanitize=fuzzer,address,undefined (BONDLAW_BUILD_FUZZERS);
// fuzz/replay.cpp runs the same checks over the committed corpus in every build.
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cstring>

namespace {

using Law = bondlaw::ContactLaw<double>;
using V = bondlaw::Vec3<double>;

struct Bytes {  // a tiny FuzzedDataProvider that never runs dry
  const std::uint8_t* data;
  std::size_t size, at = 0;
  double unit() {  // in [0, 1]
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | (at < size ? data[at++] : 0x5a);
    return double(v) / 4294967295.0;
  }
  double range(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double log_range(double lo, double hi) { return lo * std::pow(hi / lo, unit()); }  // lo, hi > 0
  bool flag() { return unit() < 0.5; }
};

[[noreturn]] void fail(const char* what, double a, double b) {
  std::fprintf(stderr, "invariant violated: %s (%.17g vs %.17g)\n", what, a, b);
  std::abort();
}

bool finite(const V& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check(const Law& law, const Law::State& s, const Law::Bond* bond, const bondlaw::ContactKinematics<double>& k,
           const Law::Result& r) {
  const auto& p = law.particle().values();
  if (!finite(r.loads.force) || !finite(r.loads.moment) || !std::isfinite(r.loads.normal_force))
    fail("finite loads", r.loads.force.x, r.loads.moment.x);
  if (!finite(s.shear_force) || !finite(s.rolling_moment) || !std::isfinite(s.twisting_moment) ||
      !finite(s.bond_shear_force) || !finite(s.bond_rolling_moment) || !std::isfinite(s.bond_twisting_moment) ||
      !std::isfinite(s.reference_overlap) || !std::isfinite(s.slip) || !std::isfinite(s.initial_contact_radius))
    fail("finite state", s.shear_force.x, s.bond_shear_force.x);
  const double R = bondlaw::harmonic_mean_radius(k.radius1, k.radius2);
  const double Kn_p = bondlaw::particle_normal_stiffness(p.youngs_modulus, R);
  const bool intact = s.bond != bondlaw::BondKind::none;
  const double un0 = intact ? 0.0 : s.reference_overlap;
  const double Fn_p = std::max(0.0, Kn_p * (k.overlap - un0));
  const double Rc = std::max(p.contact_size_factor * R, s.initial_contact_radius);
  const double slack = 1 + 1e-9, floor = 1e-300;
  if (s.bond != bondlaw::BondKind::serial) {
    if (bondlaw::norm(s.shear_force) > p.friction * Fn_p * slack + floor) fail("slider", bondlaw::norm(s.shear_force), p.friction * Fn_p);
    if (bondlaw::norm(s.rolling_moment) > 0.25 * p.crushing_factor * Fn_p * Rc * slack + floor)
      fail("roller", bondlaw::norm(s.rolling_moment), 0.25 * p.crushing_factor * Fn_p * Rc);
    if (std::abs(s.twisting_moment) > 0.65 * p.friction * Fn_p * Rc * slack + floor)
      fail("twister", std::abs(s.twisting_moment), 0.65 * p.friction * Fn_p * Rc);
  }
  if (!intact) {
    if (bondlaw::squared_norm(s.bond_shear_force) != 0 || bondlaw::squared_norm(s.bond_rolling_moment) != 0 ||
        s.bond_twisting_moment != 0)
      fail("a broken bond carries no load", bondlaw::norm(s.bond_shear_force), 0);
  } else if (bond && bond->breakable) {
    const double Fn = bond->normal_stiffness * (k.overlap - s.reference_overlap);
    const auto d = bondlaw::evaluate_failure(law.fit(), bond->strength, Fn, bondlaw::squared_norm(s.bond_shear_force),
                                             bondlaw::squared_norm(s.bond_rolling_moment),
                                             s.bond_twisting_moment * s.bond_twisting_moment);
    if (!d.intact()) fail("intact bond inside the failure surface", d.fn, d.fs2 + d.fr2 + d.ft2);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Law law;
  Bytes in{data, size};
  const double R1 = in.log_range(1e-6, 1e-2), R2 = R1 * in.log_range(0.1, 10);
  const double Ds = 2 * bondlaw::harmonic_mean_radius(R1, R2);
  const int kind = int(in.unit() * 2.999);  // 0 unbonded, 1 parallel, 2 serial
  Law::Bond bond{};
  Law::State s{};
  bondlaw::ContactKinematics<double> k;
  k.radius1 = R1;
  k.radius2 = R2;
  k.overlap = in.range(-0.01, 0.01) * R1;
  if (kind > 0) {
    const double Db = Ds * in.range(0.01, 1.0);
    const double Hb = kind == 2 ? Db * in.range(1e-6, 0.2) : 0.0;
    bond = law.make_bond(R1, R2, Db, Hb, in.unit() < 0.9);
    k.overlap = kind == 2 ? -Hb : k.overlap;
    s = law.form_bond(s, bond, k.overlap);
  }
  const int steps = 1 + int(in.unit() * 63);
  for (int i = 0; i < steps; ++i) {
    V n{in.range(-1, 1), in.range(-1, 1), in.range(-1, 1)};
    const double length = bondlaw::norm(n);
    k.normal = length > 1e-3 ? n * (1 / length) : V{0, 0, 1};
    if (in.unit() < 0.05) k.normal = -k.normal;  // the normal flips between steps
    k.dt = in.log_range(1e-12, 1e-5);
    const double scale = in.log_range(1e-12, 10);  // m/s of relative motion
    k.overlap = std::clamp(k.overlap + in.range(-1, 1) * scale * k.dt, -0.5 * R1, 0.5 * std::min(R1, R2));
    k.contact_velocity = V{in.range(-1, 1), in.range(-1, 1), in.range(-1, 1)} * scale;
    k.relative_angular_velocity = V{in.range(-1, 1), in.range(-1, 1), in.range(-1, 1)} * (scale / R1);
    k.frame_rotation = V{in.range(-1, 1), in.range(-1, 1), in.range(-1, 1)} * in.log_range(1e-12, 1.0);
    const auto r = kind > 0 ? law.step(s, bond, k) : law.step(s, k);
    s = r.state;
    check(law, s, kind > 0 ? &bond : nullptr, k, r);
  }
  return 0;
}
