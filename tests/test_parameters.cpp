// Bad input is refused where parameters are built, with a message naming the
// parameter, its value and the valid range.
#include <doctest/doctest.h>

#include <bondlaw/bondlaw.hpp>
#include <limits>
#include <string>

namespace {
template <class F>
std::string message_of(F&& build) {
  try {
    build();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool mentions(const std::string& msg, const std::string& name, const std::string& range) {
  return msg.find(name) != std::string::npos && msg.find(range) != std::string::npos;
}
}  // namespace

TEST_CASE_TEMPLATE("the defaults are the paper's basic set (Section 4.1)", T, float, double) {
  const bondlaw::ParticleParameters<T> p;
  CHECK(p->youngs_modulus == T(0.7e9));
  CHECK(p->stiffness_ratio == T(5));
  CHECK(p->friction == T(0.5));
  CHECK(p->contact_size_factor == T(0.15));
  CHECK(p->crushing_factor == T(4));
  CHECK(p->density == T(2650));  // not in the paper: quartz, stated by the library
  const bondlaw::BondMaterial<T> b;
  CHECK(b->youngs_modulus == T(0.05 * 0.7e9));
  CHECK(b->poisson_ratio == T(0.2));
  CHECK(b->compressive_strength == T(80e6));
  CHECK(b->tensile_strength == T(7e6));
  const bondlaw::FailureFit<T> f;
  CHECK(f->C1 == T(1.444));
  CHECK(f->shear.k2 == T(0.439));
  CHECK(f->rolling.k1 == T(0));
  CHECK(f->twisting.k3 == T(0.692));
}

TEST_CASE_TEMPLATE("invalid particle and bond parameters throw with name, value and range", T, float, double) {
  using P = bondlaw::ParticleParameters<T>;
  using B = bondlaw::BondMaterial<T>;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK(mentions(message_of([] { P({.youngs_modulus = T(-1)}); }), "youngs_modulus (Ep)", "(0, inf)"));
  CHECK(message_of([] { P({.youngs_modulus = T(-1)}); }).find("= -1") != std::string::npos);
  CHECK(mentions(message_of([&] { P({.youngs_modulus = nan}); }), "youngs_modulus (Ep)", "finite"));
  CHECK(mentions(message_of([] { P({.stiffness_ratio = T(0)}); }), "stiffness_ratio (xi)", "(0, inf)"));
  CHECK(mentions(message_of([] { P({.friction = T(-0.1)}); }), "friction (mu)", "[0, inf)"));
  CHECK(mentions(message_of([] { P({.contact_size_factor = T(1.5)}); }), "contact_size_factor (beta_c)", "(0, 1]"));
  CHECK(mentions(message_of([] { P({.crushing_factor = T(0)}); }), "crushing_factor (f_c)", "(0, inf)"));
  CHECK(mentions(message_of([] { P({.density = T(-1)}); }), "particle.density (rho)", "(0, inf)"));
  CHECK(mentions(message_of([] { B({.youngs_modulus = T(0)}); }), "bond.youngs_modulus (Eb)", "(0, inf)"));
  CHECK(mentions(message_of([] { B({.poisson_ratio = T(0.5)}); }), "poisson_ratio (nu_b)", "(-1, 0.5)"));
  CHECK(mentions(message_of([] { B({.poisson_ratio = T(-1)}); }), "poisson_ratio (nu_b)", "(-1, 0.5)"));
  CHECK(mentions(message_of([&] { B({.poisson_ratio = nan}); }), "poisson_ratio (nu_b)", "(-1, 0.5)"));
  CHECK(mentions(message_of([] { B({.tensile_strength = T(0)}); }), "tensile_strength (sigma_t)", "(0, inf)"));
  CHECK(mentions(message_of([] { B({.compressive_strength = T(-5)}); }), "compressive_strength (sigma_c)", "(0, inf)"));
  CHECK(mentions(message_of([] { B({.min_slenderness = T(0)}); }), "min_slenderness", "(0, 1]"));
  CHECK(message_of([] { P(); }).empty());
  CHECK(message_of([] { B({.poisson_ratio = T(-0.5)}); }).empty());
}

TEST_CASE_TEMPLATE("invalid failure fits throw", T, float, double) {
  using F = bondlaw::FailureFit<T>;
  CHECK(mentions(message_of([] { F({.C1 = T(0)}); }), "fit.C1", "(0, inf)"));
  CHECK(mentions(message_of([] { F({.C2 = std::numeric_limits<T>::infinity()}); }), "fit.C2", "finite"));
  CHECK(mentions(message_of([] { F({.shear = {T(-1), T(0.4), T(0.7)}}); }), "fit.shear (ms).k1", "[0, inf)"));
  CHECK(mentions(message_of([] { F({.rolling = {T(0), T(0.3), T(0)}}); }), "fit.rolling (mr).k3", "(0, 16]"));
  CHECK(mentions(message_of([] { F({.twisting = {T(0), T(0), T(0.7)}}); }), "fit.twisting (mt).k1 + k2", "(0, inf)"));
  // Negative exponents in Eq. 10a (the other reading of the garbled text) are accepted.
  CHECK(message_of([] { F({.C2 = T(-0.702), .C3 = T(-0.168)}); }).empty());
}

TEST_CASE_TEMPLATE("invalid bond geometry throws where the bond is built", T, float, double) {
  const bondlaw::BondMaterial<T> mat;
  const bondlaw::FailureFit<T> fit;
  const T R = T(1e-4);
  CHECK(mentions(message_of([&] { bondlaw::make_bond_constants<T>(T(-R), R, T(5e-5), T(0), bondlaw::ParticleParameters<T>{}, mat, fit); }), "R1",
                 "(0, inf)"));
  CHECK(mentions(message_of([&] { bondlaw::make_bond_constants<T>(R, T(0), T(5e-5), T(0), bondlaw::ParticleParameters<T>{}, mat, fit); }), "R2",
                 "(0, inf)"));
  CHECK(mentions(message_of([&] { bondlaw::make_bond_constants<T>(R, R, T(2.5e-4), T(0), bondlaw::ParticleParameters<T>{}, mat, fit); }),
                 "Db (bond diameter)", "(0, Ds]"));
  CHECK(mentions(message_of([&] { bondlaw::make_bond_constants<T>(R, R, T(5e-5), T(-1e-6), bondlaw::ParticleParameters<T>{}, mat, fit); }), "Hb",
                 "[0, inf)"));
  CHECK(message_of([&] { bondlaw::make_bond_constants<T>(R, R, T(2e-4), T(0), bondlaw::ParticleParameters<T>{}, mat, fit); }).empty());
}
