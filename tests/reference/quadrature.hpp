// Independent reference for the closed forms: adaptive Gauss-Kronrod (7, 15)
// quadrature in long double, applied to the integrals exactly as the paper
// writes them (Eqs. 1, 2, 6), on panels graded geometrically towards both ends.
#pragma once

#include <cmath>
#include <vector>

namespace reference {

using Real = long double;

// Gauss-Kronrod 15-point nodes and weights on [-1, 1] (QUADPACK qk15);
// tests/test_reference.cpp checks them on polynomials.
inline constexpr Real gk15_nodes[8] = {
    0.991455371120812639206854697526329L, 0.949107912342758524526189684047851L,
    0.864864423359769072789712788640926L, 0.741531185599394439863864773280788L,
    0.586087235467691130294144845693013L, 0.405845151377397166906606412076961L,
    0.207784955007898467600689403773245L, 0.000000000000000000000000000000000L};
inline constexpr Real gk15_weights[8] = {
    0.022935322010529224963732008058970L, 0.063092092629978553290700663189204L,
    0.104790010322250183839876322541518L, 0.140653259715525918745189590510238L,
    0.169004726639267902826583426598550L, 0.190350578064785409913256402421014L,
    0.204432940075298892414161999234649L, 0.209482141084727828012999174891714L};
inline constexpr Real gauss7_weights[4] = {
    0.129484966168869693270611432679082L, 0.279705391489276667901467771423780L,
    0.381830050505118944950369775488975L, 0.417959183673469387755102040816327L};

struct Estimate {
  Real kronrod, gauss;
};

template <class F>
Estimate gauss_kronrod15(const F& f, Real a, Real b) {
  const Real c = (a + b) / 2, h = (b - a) / 2;
  const Real fc = f(c);
  Real k = fc * gk15_weights[7], g = fc * gauss7_weights[3];
  for (int i = 0; i < 7; ++i) {
    const Real s = f(c - h * gk15_nodes[i]) + f(c + h * gk15_nodes[i]);
    k += gk15_weights[i] * s;
    if (i % 2 == 1) g += gauss7_weights[i / 2] * s;
  }
  return {k * h, g * h};
}

template <class F>
Real adaptive(const F& f, Real a, Real b, Real rel_tol, int depth) {
  const Estimate e = gauss_kronrod15(f, a, b);
  if (depth <= 0 || std::fabs(e.kronrod - e.gauss) <= rel_tol * std::fabs(e.kronrod)) return e.kronrod;
  const Real mid = (a + b) / 2;
  return adaptive(f, a, mid, rel_tol, depth - 1) + adaptive(f, mid, b, rel_tol, depth - 1);
}

// Integral of f over [a, b], graded towards both ends (where the bond
// integrands have their near-singular behaviour).
template <class F>
Real integrate(const F& f, Real a, Real b, Real rel_tol = 1e-18L) {
  std::vector<Real> cuts{a};
  const Real half = (b - a) / 2;
  for (int k = 48; k >= 1; --k) cuts.push_back(a + half * std::ldexp(Real(1), -k));
  cuts.push_back(a + half);
  for (int k = 1; k <= 48; ++k) cuts.push_back(b - half * std::ldexp(Real(1), -k));
  cuts.push_back(b);
  Real sum = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) sum += adaptive(f, cuts[i], cuts[i + 1], rel_tol, 40);
  return sum;
}

// Eq. 1 in units of Db, at rho = r/Db: h/Db = m + n - sqrt(n^2 - 4 rho^2),
// with the difference taken without cancellation.
inline Real thickness(Real rho, Real m, Real n) {
  return m + 4 * rho * rho / (n + std::sqrt((n - 2 * rho) * (n + 2 * rho)));
}

// Eq. 2: Kn,b / (pi Eb Db) = Integral_0^{1/2} 2 rho / (h/Db) d rho.
inline Real normal_stiffness(Real m, Real n) {
  return integrate([&](Real rho) { return 2 * rho / thickness(rho, m, n); }, 0, 0.5L);
}

// Eq. 6: Kr,b / (pi Eb Db^3) = Integral_0^{1/2} rho^3 / (h/Db) d rho.
inline Real rolling_stiffness(Real m, Real n) {
  return integrate([&](Real rho) { return rho * rho * rho / thickness(rho, m, n); }, 0, 0.5L);
}

// Bond volume / Db^3 = Integral_0^{1/2} 2 pi rho (h/Db) d rho.
inline Real bond_volume(Real m, Real n) {
  const Real pi = 3.141592653589793238462643383279502884L;
  return integrate([&](Real rho) { return 2 * pi * rho * thickness(rho, m, n); }, 0, 0.5L);
}

}  // namespace reference
