// Must not compile: make_bond on a law without bonds. The test
// (tests/CMakeLists.txt, GCC) checks that the diagnostic names the feature
// set by its switches, e.g. "feature::bonds{false}", not by bare values.
#include <bondlaw/bondlaw.hpp>

int main() {
  const bondlaw::ContactLaw<double, bondlaw::unbonded_only> law;
  (void)law.make_bond(1e-4, 1e-4, 5.8e-5, 0.0);
}
