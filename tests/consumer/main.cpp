// A host code that only knows the installed package.
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdio>

int main() {
  const bondlaw::BondMaterial<double> material;
  const bondlaw::FailureFit<double> fit;
  const auto bond = bondlaw::make_bond_properties(1e-4, 1e-4, 5.8e-5, 0.0, material, fit);
  std::printf("Kn,b = %.6g N/m\n", bond.Kn);
  return std::isfinite(bond.Kn) && bond.Kn > 0 ? 0 : 1;
}
