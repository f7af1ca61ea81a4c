// Parameter sets of the model (Section 4.1 of the paper), validated when built.
// The failure fit (Eqs. 10, 12) is FailureFit in <bondlaw/strength.hpp>.
//
// Each set is a small class around a plain `Values` aggregate whose defaults
// are the paper's basic parameter set. The constructor checks every field and
// throws std::invalid_argument naming the parameter, its value and the valid
// range, so an object of these types is always valid and the per-step code
// never re-checks it.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "config.hpp"

namespace bondlaw {

namespace detail {

// The shortest decimal text that reads back as `value` (0.7, not 0.69999999999999996).
template <class T>
std::string shortest_text(T value) {
  std::ostringstream out;
  for (int digits = 1; digits <= 17; ++digits) {
    out.str("");
    out.precision(digits);
    out << value;
    std::istringstream back(out.str());
    T read{};
    if ((back >> read) && read == value) break;
  }
  return out.str();
}

// NaN fails every comparison, so `ok` written as a positive condition rejects it.
template <class T>
void require(bool ok, const char* name, T value, const char* valid_range) {
  if (ok) return;
  throw std::invalid_argument(std::string("bondlaw: parameter ") + name + " = " + shortest_text(value) +
                              " is invalid; valid range: " + valid_range);
}

template <class T>
bool finite_positive(T v) { return std::isfinite(v) && v > T(0); }

template <class T>
void require_positive(const char* name, T v) { require(finite_positive(v), name, v, "(0, inf), finite"); }

template <class T>
void require_finite(const char* name, T v) { require(std::isfinite(v), name, v, "finite"); }

template <class T>
void require_non_negative(const char* name, T v) {
  require(std::isfinite(v) && v >= T(0), name, v, "[0, inf), finite");
}

}  // namespace detail

// Unbonded (particle-particle) contact, Table 1.
template <class T>
class ParticleParameters {
 public:
  struct Values {
    T youngs_modulus = T(0.7e9);     // Ep [Pa]
    T stiffness_ratio = T(5);        // xi = Kn,p / Ks,p (printed as "n" in the paper)
    T friction = T(0.5);             // mu
    T contact_size_factor = T(0.15); // beta_c: Rc = beta_c R
    T crushing_factor = T(4);        // f_c (4: local crushing ignored)
    // rho [kg/m^3]: the paper states none; quartz sand, as the examples use.
    // The law does not use it: it is for the host's masses (solid_sphere) and time step.
    T density = T(2650);
  };

  explicit ParticleParameters(const Values& v = Values{}) : values_(v) {
    detail::require_positive("particle.youngs_modulus (Ep)", v.youngs_modulus);
    detail::require_positive("particle.stiffness_ratio (xi)", v.stiffness_ratio);
    detail::require_non_negative("particle.friction (mu)", v.friction);
    detail::require(std::isfinite(v.contact_size_factor) && v.contact_size_factor > T(0) &&
                        v.contact_size_factor <= T(1),
                    "particle.contact_size_factor (beta_c)", v.contact_size_factor, "(0, 1]");
    detail::require_positive("particle.crushing_factor (f_c)", v.crushing_factor);
    detail::require_positive("particle.density (rho)", v.density);
  }

  BONDLAW_HOST_DEVICE const Values& values() const noexcept { return values_; }
  BONDLAW_HOST_DEVICE const Values* operator->() const noexcept { return &values_; }

 private:
  Values values_;
};

// Bond material, Table 2 and Eqs. 3-9, plus the parallel-bond regularization.
template <class T>
class BondMaterial {
 public:
  struct Values {
    T youngs_modulus = T(0.05 * 0.7e9);  // Eb [Pa]; basic set Eb/Ep = 0.05
    T poisson_ratio = T(0.2);            // nu_b
    T compressive_strength = T(80e6);    // sigma_c [Pa]
    T tensile_strength = T(7e6);         // sigma_t [Pa]
    // Regularization of Eq. 3 (and so Eq. 4): Kn,b is evaluated at
    // max(m, min_slenderness). The paper's rigid-grain integral diverges like
    // ln(1/m) at a parallel bond (m = 0); a floor on the bond thickness at the
    // axis, h(0) >= min_slenderness * Db, stands for the grains' surface
    // roughness (1 % of Db is ~0.6 um on 0.2 mm grains with beta_b = 0.29).
    // Eq. 7 is finite at m = 0 and is not regularized. See docs/formulas.md.
    T min_slenderness = T(0.01);
  };

  explicit BondMaterial(const Values& v = Values{}) : values_(v) {
    detail::require_positive("bond.youngs_modulus (Eb)", v.youngs_modulus);
    detail::require(std::isfinite(v.poisson_ratio) && v.poisson_ratio > T(-1) && v.poisson_ratio < T(0.5),
                    "bond.poisson_ratio (nu_b)", v.poisson_ratio, "(-1, 0.5)");
    detail::require_positive("bond.compressive_strength (sigma_c)", v.compressive_strength);
    detail::require_positive("bond.tensile_strength (sigma_t)", v.tensile_strength);
    detail::require(std::isfinite(v.min_slenderness) && v.min_slenderness > T(0) && v.min_slenderness <= T(1),
                    "bond.min_slenderness", v.min_slenderness, "(0, 1]");
  }

  BONDLAW_HOST_DEVICE const Values& values() const noexcept { return values_; }
  BONDLAW_HOST_DEVICE const Values* operator->() const noexcept { return &values_; }

 private:
  Values values_;
};

}  // namespace bondlaw
