// Section 3: cementing a packing. Every candidate pair (the host's
// neighbour-list pairs: touching, or across a small gap) draws a bond size
// ratio beta_b from Eq. 16 (normal, mean beta_0, standard deviation w/3,
// truncated at beta_0 +- w), Db = beta_b Ds (Eq. 15, Ds = 2 R, R the
// harmonic mean radius); the pair is bonded if its slenderness m = Hb/Db is
// at most m0, parallel where the spheres touch (Hb = 0), serial across a gap
// (Hb = gap). A fraction of the eligible pairs may be left unbonded
// (defects, Section 5: Fig. 19b). beta_0 for a target bond content Vb/Vs is
// found by bisection (bond_size_for_content).
//
// Each pair's draws come from (seed, its two sphere ids) alone, by a
// counter-based hash: the result is the same whatever the order, the number
// or the distribution over ranks of the pairs it is given, and the same
// pair keeps its draw when beta_0 changes (so the content grows
// monotonically with beta_0 and the bisection converges).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geometry.hpp"
#include "parameters.hpp"

namespace bondlaw {

template <class T>
class CementationParameters {
 public:
  struct Values {
    T beta_0 = T(0.29);  // mean bond size ratio Db/Ds (Eq. 16; the paper's 1 % content at e0 = 0.82)
    T w = T(0.2);        // half-width of the truncated distribution, 3 sigma (Eq. 16); 0: every bond at beta_0
    T m0 = T(0.1);       // largest slenderness Hb/Db that is bonded
    T defects = T(0);    // fraction of the eligible pairs left without a bond, [0, 1)
    std::uint64_t seed = 1;
  };
  explicit CementationParameters(const Values& v = Values{}) : values_(v) {
    detail::require(std::isfinite(v.w) && v.w >= T(0) && v.w < T(1), "cementation.w", v.w, "[0, 1)");
    detail::require(std::isfinite(v.beta_0) && v.beta_0 - v.w > T(0) && v.beta_0 + v.w <= T(1),
                    "cementation.beta_0", v.beta_0, "(w, 1 - w] (beta_b in (0, 1]: 0 < Db <= Ds)");
    detail::require(std::isfinite(v.m0) && v.m0 >= T(0), "cementation.m0", v.m0, "[0, inf), finite");
    detail::require(std::isfinite(v.defects) && v.defects >= T(0) && v.defects < T(1), "cementation.defects",
                    v.defects, "[0, 1)");
  }
  const Values& values() const noexcept { return values_; }
  const Values* operator->() const noexcept { return &values_; }

 private:
  Values values_;
};

// A candidate pair as the host sees it.
template <class T>
struct CandidatePair {
  std::uint64_t sphere1 = 0, sphere2 = 0;  // the spheres' ids (their order does not matter)
  T radius1{}, radius2{};                  // [m]
  T gap{};                                 // |x2 - x1| - R1 - R2: <= 0 touching, > 0 a gap [m]
};

// What Section 3 makes of one pair.
template <class T>
struct BondSite {
  bool bonded = false;
  bool defect = false;  // eligible (m <= m0) but left unbonded as a defect
  T beta_b{};  // the drawn size ratio (also where not bonded)
  T Db{};      // Eq. 15 [m]
  T Hb{};      // max(gap, 0): 0 parallel, > 0 serial [m]
  T volume{};  // bond_volume(Db, Hb, Ds) where bonded, else 0 [m^3]
};

namespace detail {

// SplitMix64: a counter-based generator (one 64-bit state per draw).
constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
inline double unit_interval(std::uint64_t bits) noexcept {  // (0, 1)
  return (double(bits >> 11) + 0.5) * 0x1.0p-53;
}
// The stream of one pair: seed, the two ids in increasing order, a purpose.
inline std::uint64_t pair_stream(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t purpose) noexcept {
  if (b < a) std::swap(a, b);
  return mix64(mix64(mix64(seed ^ 0x6A09E667F3BCC909ull) ^ a) ^ (b + 0x3C6EF372FE94F82Bull * (purpose + 1)));
}

}  // namespace detail

// The standard-normal draw of a pair, truncated at three standard
// deviations (Box-Muller, redrawn outside): beta_b = beta_0 + w z / 3.
inline double pair_standard_normal(std::uint64_t seed, std::uint64_t sphere1, std::uint64_t sphere2) noexcept {
  const std::uint64_t stream = detail::pair_stream(seed, sphere1, sphere2, 0);
  for (std::uint64_t k = 0;; k += 2) {
    const double u1 = detail::unit_interval(detail::mix64(stream + k));
    const double u2 = detail::unit_interval(detail::mix64(stream + k + 1));
    const double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
    if (std::abs(z) <= 3) return z;  // 99.7 % of the draws
  }
}

// Whether an eligible pair is a defect (left unbonded), with probability `defects`.
inline bool pair_is_defect(std::uint64_t seed, std::uint64_t sphere1, std::uint64_t sphere2, double defects) noexcept {
  return defects > 0 && detail::unit_interval(detail::mix64(detail::pair_stream(seed, sphere1, sphere2, 1))) < defects;
}

// Section 3 for one pair. Throws std::invalid_argument for a radius not in
// (0, inf), a gap not finite, or a gap of -(R1 + R2) or less (centres that
// coincide: no pair), naming the pair's ids.
template <class T>
BondSite<T> cement_pair(const CementationParameters<T>& c, const CandidatePair<T>& p) {
  if (!(std::isfinite(p.radius1) && p.radius1 > T(0) && std::isfinite(p.radius2) && p.radius2 > T(0) &&
        std::isfinite(p.gap) && p.gap > -(p.radius1 + p.radius2)))
    throw std::invalid_argument(
        "bondlaw: cement_pair: spheres " + std::to_string(p.sphere1) + " and " + std::to_string(p.sphere2) +
        ": radii " + detail::shortest_text(p.radius1) + ", " + detail::shortest_text(p.radius2) + " and gap " +
        detail::shortest_text(p.gap) +
        ": the radii must be in (0, inf) and the gap finite and above -(R1 + R2) (the centres apart)");
  const auto& v = c.values();
  BondSite<T> site;
  site.beta_b = v.beta_0 + v.w * T(pair_standard_normal(v.seed, p.sphere1, p.sphere2)) / T(3);  // Eq. 16
  // The radii in the order of the ids: harmonic_mean_radius rounds differently with its arguments swapped.
  const bool swapped = p.sphere2 < p.sphere1;
  const T Ds = T(2) * harmonic_mean_radius(swapped ? p.radius2 : p.radius1, swapped ? p.radius1 : p.radius2);
  site.Db = bond_diameter(site.beta_b, Ds);  // Eq. 15
  site.Hb = p.gap > T(0) ? p.gap : T(0);
  const bool eligible = site.Hb <= v.m0 * site.Db;
  site.defect = eligible && pair_is_defect(v.seed, p.sphere1, p.sphere2, double(v.defects));
  site.bonded = eligible && !site.defect;
  site.volume = site.bonded ? bond_volume(site.Db, site.Hb, Ds) : T(0);
  return site;
}

template <class T>
std::vector<BondSite<T>> cement(const CementationParameters<T>& c, const std::vector<CandidatePair<T>>& pairs) {
  std::vector<BondSite<T>> sites(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) sites[k] = cement_pair(c, pairs[k]);
  return sites;
}

// The bond content Vb/Vs of cementing `pairs` with c, for solids of volume Vs.
template <class T>
T bond_content(const CementationParameters<T>& c, const std::vector<CandidatePair<T>>& pairs, T solids_volume) {
  T bonds = T(0);
  for (const CandidatePair<T>& p : pairs) bonds += cement_pair(c, p).volume;
  return bonds / solids_volume;
}

// beta_0 giving the bond content Vb/Vs = `content` (a fraction: 0.01 for 1 %),
// by bisection within the range the parameters allow (beta_0 in (w, 1 - w]):
// each pair keeps its draw, so the content grows with beta_0. Throws
// std::invalid_argument naming the reachable range when `content` is out of
// it (too few candidate pairs, or m0 too small).
template <class T>
T bond_size_for_content(T content, typename CementationParameters<T>::Values base,
                        const std::vector<CandidatePair<T>>& pairs, T solids_volume) {
  detail::require(std::isfinite(content) && content > T(0), "cementation content (Vb/Vs)", content, "(0, inf)");
  detail::require_positive("cementation solids_volume (Vs)", solids_volume);
  const auto content_at = [&](T beta_0) {
    base.beta_0 = beta_0;
    return bond_content(CementationParameters<T>(base), pairs, solids_volume);
  };
  T lo = base.w + T(1e-9) * (T(1) - base.w), hi = T(1) - base.w;
  while (hi + base.w > T(1)) hi = std::nextafter(hi, T(0));  // 1 - w rounded up: beta_0 + w must stay <= 1
  const T low = content_at(lo), high = content_at(hi);
  if (!(content >= low && content <= high))
    throw std::invalid_argument("bondlaw: bond content " + detail::shortest_text(content) +
                                " cannot be reached with these candidate pairs, w = " + detail::shortest_text(base.w) +
                                " and m0 = " + detail::shortest_text(base.m0) + "; reachable: [" +
                                detail::shortest_text(low) + ", " + detail::shortest_text(high) + "]");
  for (int it = 0; it < 60 && hi - lo > T(4) * std::numeric_limits<T>::epsilon(); ++it) {
    const T mid = T(0.5) * (lo + hi);
    (content_at(mid) < content ? lo : hi) = mid;
  }
  return T(0.5) * (lo + hi);
}

}  // namespace bondlaw
