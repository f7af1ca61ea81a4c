// Section 3: which candidate pairs of a packing get a bond and how large, the
// mean size ratio beta_0 for a bond content, and the bonds made from the sites.
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

int main() {
  using T = double;
  const T R = 1e-4;
  // The host's candidate pairs: ids, radii, gaps (<= 0 touching, > 0 a gap).
  std::vector<bondlaw::CandidatePair<T>> pairs;
  for (std::uint64_t p = 0; p < 200; ++p) pairs.push_back({p, p + 1, R, R, T(p % 4) * 2e-6});
  const T solids = T(201) * 4 / 3 * std::numbers::pi * R * R * R;  // Vs [m^3]

  bondlaw::CementationParameters<T>::Values cement;  // beta_0 0.29, w 0.2, m0 0.1, seed 1
  cement.beta_0 = bondlaw::bond_size_for_content(T(0.01), cement, pairs, solids);  // Vb/Vs = 1 %
  const bondlaw::CementationParameters<T> parameters(cement);
  std::printf("beta_0 = %.4f for a bond content of %.4f\n", parameters->beta_0,
              bondlaw::bond_content(parameters, pairs, solids));

  const bondlaw::ContactLaw<T> law;
  int parallel = 0, serial = 0;
  for (const auto& pair : pairs) {
    const bondlaw::BondSite<T> site = bondlaw::cement_pair(parameters, pair);
    if (!site.bonded) continue;
    const auto bond = law.make_bond(pair.radius1, pair.radius2, site.Db, site.Hb);
    const auto state = law.form_bond({}, bond, -site.Hb);  // a serial bond forms across its gap
    (state.bond == bondlaw::BondKind::serial ? serial : parallel)++;
  }
  std::printf("%d parallel and %d serial bonds of %zu pairs\n", parallel, serial, pairs.size());
  return std::abs(bondlaw::bond_content(parameters, pairs, solids) - T(0.01)) < 1e-6 && parallel > 0 && serial > 0 ? 0 : 1;
}
