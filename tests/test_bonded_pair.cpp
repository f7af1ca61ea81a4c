// Runs examples/bonded_pair on every path and both bond types and checks the
// breaking displacement or rotation against hand values of Eqs. 3-13,
// computed here from the formulas (not from the library's bond constants).
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#ifndef BONDED_PAIR_EXE
#error "BONDED_PAIR_EXE must name the bonded_pair executable"
#endif

namespace {

struct Broken {
  std::string mode;
  double at = 0, fn = 0, fs2 = 0, fr2 = 0, ft2 = 0;
};

Broken run(const std::string& args) {
  const std::string command = std::string(BONDED_PAIR_EXE) + " --csv /dev/null " + args;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  REQUIRE(pipe);
  char line[512];
  Broken b;
  while (std::fgets(line, sizeof line, pipe.get())) {
    char mode[32];
    if (std::sscanf(line, "broken mode=%31s at=%lf fn=%lf fs2=%lf fr2=%lf ft2=%lf", mode, &b.at, &b.fn, &b.fs2, &b.fr2,
                    &b.ft2) == 6)
      b.mode = mode;
  }
  return b;
}

// The paper's basic set, R = 0.1 mm, beta_b = 0.29, by hand.
struct Hand {
  double Kn, Ks, Kr, Kt, Rnc, Rnt, Db;
  explicit Hand(bool serial) {
    const double Ep = 0.7e9, Eb = 0.05 * Ep, R = 1e-4, Ds = 2 * R;
    Db = 0.29 * Ds;
    const double Hb = serial ? 0.05 * Db : 0.0, m = Hb / Db, n = Ds / Db;
    Kn = bondlaw::bond_normal_stiffness(Eb, Db, std::max(m, 0.01), n);  // Eq. 3 with the 1 % floor
    Ks = Kn / (2 * 1.2);                                               // Eq. 4
    Kr = bondlaw::bond_rolling_stiffness(Eb, Db, m, n);                // Eq. 7
    Kt = Kr / 1.2;                                                     // Eq. 8
    if (serial) {  // Fig. 3b: in series with Table 1's springs
      const double Knp = 2 * Ep * R, Ksp = Knp / 5, Rc = 0.15 * R;
      const auto series = [](double a, double b) { return a * b / (a + b); };
      Kn = series(Knp, Kn);
      Ks = series(Ksp, Ks);
      Kr = series(0.25 * Knp * Rc * Rc, Kr);
      Kt = series(0.5 * Ksp * Rc * Rc, Kt);
    }
    const double area = 3.14159265358979323846 * Db * Db / 4;
    Rnc = 1.444 * std::exp(0.702 * m) * std::pow(n, 0.168) * 80e6 * area;  // Eqs. 9a, 10a
    Rnt = 7e6 * area;                                                       // Eqs. 9b, 10b
  }
  static double S(double fn, double k1, double k2, double k3) { return fn * (k1 + k2 * std::pow(-std::log(fn), k3)); }
};

}  // namespace

TEST_CASE("bonded_pair breaks every path at the hand value") {
  for (bool serial : {false, true}) {
    const Hand h(serial);
    const double range = h.Rnc + h.Rnt, fn0 = h.Rnt / range;
    const double Rs = Hand::S(fn0, 0.055, 0.439, 0.696) * range;
    const double Rr = Hand::S(fn0, 0.0, 0.324, 0.757) * range * h.Db / 2;
    const double Rt = Hand::S(fn0, 0.031, 0.327, 0.692) * range * h.Db / 2;
    const double turn = 2 / h.Db;
    const auto combined = [&](double K2, double R2) {
      const double x = h.Ks / Rs, y = K2 * turn / R2;
      return 1 / std::sqrt(x * x + y * y);
    };
    struct Case {
      const char* path;
      const char* mode;
      double at;
    };
    const Case cases[] = {{"tension", "tension", h.Rnt / h.Kn},
                          {"compression", "compression", h.Rnc / h.Kn},
                          {"shear", "coupled", Rs / h.Ks},
                          {"rolling", "coupled", Rr / h.Kr},
                          {"twisting", "coupled", Rt / h.Kt},
                          {"shear+rolling", "coupled", combined(h.Kr, Rr)},
                          {"shear+twisting", "coupled", combined(h.Kt, Rt)}};
    for (const Case& c : cases) {
      const Broken b = run(std::string("--bond ") + (serial ? "serial" : "parallel") + " --path " + c.path);
      INFO(c.path, serial ? " serial" : " parallel", ": at = ", b.at, ", hand = ", c.at);
      CHECK(b.mode == c.mode);
      // Within one increment (1/2000 of the estimate) past the hand value.
      CHECK(b.at >= c.at * (1 - 1e-9));
      CHECK(b.at <= c.at * (1 + 1.0 / 2000 + 1e-9));
      if (std::string(c.mode) == "coupled") {
        CHECK(b.fn == doctest::Approx(fn0).epsilon(1e-9));
        CHECK(b.fs2 + b.fr2 + b.ft2 >= 1.0);
        CHECK(b.fs2 + b.fr2 + b.ft2 <= 1.0011);
      }
    }
  }
}

TEST_CASE("bonded_pair holds a normal force: shear strength follows Eq. 12 at the new fn") {
  const Hand h(false);
  const double F = 0.1, Knp = 2 * 0.7e9 * 1e-4;
  const double Fn_b = h.Kn * F / (Knp + h.Kn);  // the parallel bond's share of the held force
  const double range = h.Rnc + h.Rnt, fn = (Fn_b + h.Rnt) / range;
  const double at = Hand::S(fn, 0.055, 0.439, 0.696) * range / h.Ks;
  const Broken b = run("--bond parallel --path shear --normal-force 0.1");
  CHECK(b.mode == "coupled");
  CHECK(b.fn == doctest::Approx(fn).epsilon(1e-9));
  CHECK(b.at >= at * (1 - 1e-9));
  CHECK(b.at <= at * (1 + 1.0 / 2000 + 1e-9));
}
