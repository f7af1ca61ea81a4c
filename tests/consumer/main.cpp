// A host code that only knows the installed package.
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdio>

int main() {
  const bondlaw::ContactLaw<double> law;
  const auto bond = law.make_bond(1e-4, 1e-4, 5.8e-5, 0.0);
  std::printf("Kn,b = %.6g N/m\n", bond.normal_stiffness);
  return std::isfinite(bond.normal_stiffness) && bond.normal_stiffness > 0 ? 0 : 1;
}
