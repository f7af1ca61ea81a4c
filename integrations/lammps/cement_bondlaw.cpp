// bondlaw/cement (cement_bondlaw.h): Section 3 on a LAMMPS packing.
#include <mpi.h>

#include "lammps_fmt_compat.h"  // first: before any LAMMPS header

#include "cement_bondlaw.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "atom.h"
#include "bond_bondlaw.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "lammps_input.h"
#include "utils.h"

using namespace LAMMPS_NS;
using namespace bondlaw_lammps;

namespace {

constexpr const char *command_name = "bondlaw/cement";

struct Sphere {
  tagint tag;
  V x;
  double radius;
};

// The group's spheres of every rank, on every rank, in atom-ID order.
std::vector<Sphere> gather_spheres(LAMMPS *lmp, MPI_Comm world, int groupbit) {
  Atom *atom = lmp->atom;
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit)
      mine.insert(mine.end(), {double(atom->tag[i]), atom->x[i][0], atom->x[i][1], atom->x[i][2], atom->radius[i]});
  int ranks = 0;
  MPI_Comm_size(world, &ranks);
  const int count = int(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks));
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  long long total = 0;
  for (int r = 0; r < ranks; ++r) {
    offsets[std::size_t(r)] = int(total);
    total += counts[std::size_t(r)];
  }
  if (total > 2147483647LL)
    fail_all(lmp->error, std::string(command_name) + ": the group is too large to gather (" +
                             std::to_string(total / 5) + " spheres)");
  std::vector<double> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, world);
  std::vector<Sphere> spheres;
  spheres.reserve(all.size() / 5);
  for (std::size_t k = 0; k < all.size(); k += 5)
    spheres.push_back({tagint(all[k]), {all[k + 1], all[k + 2], all[k + 3]}, all[k + 4]});
  std::sort(spheres.begin(), spheres.end(), [](const Sphere &a, const Sphere &b) { return a.tag < b.tag; });
  return spheres;
}

// Every sphere with a finite centre and a finite radius > 0: cement_pair's
// gaps and the cell list below need them.
void check_spheres(Error *error, const std::vector<Sphere> &spheres) {
  for (const Sphere &s : spheres) {
    if (!std::isfinite(s.x.x) || !std::isfinite(s.x.y) || !std::isfinite(s.x.z))
      fail_all(error, std::string(command_name) + ": atom " + std::to_string(s.tag) + " is at (" + shortest(s.x.x) +
                          ", " + shortest(s.x.y) + ", " + shortest(s.x.z) + "); positions must be finite");
    if (!(std::isfinite(s.radius) && s.radius > 0))
      fail_all(error, std::string(command_name) + ": atom " + std::to_string(s.tag) + " has radius " +
                          shortest(s.radius) +
                          "; valid range: (0, inf), finite (leave point particles out of the group)");
  }
}

// Candidate pairs: every pair of spheres a < b (atom IDs) with gap <= m0 Ds,
// which covers every pair any beta_b <= 1 can bond; in (a, b) order.
struct Candidate {
  std::size_t a, b;  // indices into the gathered spheres
  bondlaw::CandidatePair<double> pair;
  double overlap;  // R1 + R2 - distance, as the bond style's kinematics give it
};

std::vector<Candidate> candidate_pairs(Error *error, Domain *domain, const std::vector<Sphere> &spheres, double m0) {
  std::vector<Candidate> out;
  if (spheres.empty()) return out;
  double rmax = 0;
  for (const Sphere &s : spheres) rmax = std::max(rmax, s.radius);
  // The largest centre distance of a candidate (gap <= m0 Ds (1 + 1e-12), Ds
  // <= 2 rmax), with room for the rounding of the binning.
  const double reach = 2 * rmax * (1 + m0) * (1 + 1e-9);
  // Cells of side >= reach: over the box in periodic directions (positions
  // wrapped for binning only), over the spheres' extent in the others; at most
  // 2^20 a side, so that a cell's three indices make one 64-bit key. Only the
  // occupied cells exist (the spheres sorted by key): memory goes with the
  // sphere count, whatever the box or a stray sphere spans.
  constexpr std::int64_t max_cells = std::int64_t(1) << 20;
  std::array<double, 3> low{}, length{};
  std::array<std::int64_t, 3> cells{};
  std::array<bool, 3> periodic{};
  const auto component = [](const V &x, int d) { return d == 0 ? x.x : d == 1 ? x.y : x.z; };
  for (int d = 0; d < 3; ++d) {
    periodic[std::size_t(d)] = domain->periodicity[d] != 0;
    if (periodic[std::size_t(d)]) {
      low[std::size_t(d)] = domain->boxlo[d];
      length[std::size_t(d)] = domain->prd[d];
    } else {
      double lo = component(spheres[0].x, d), hi = lo;
      for (const Sphere &s : spheres) {
        lo = std::min(lo, component(s.x, d));
        hi = std::max(hi, component(s.x, d));
      }
      low[std::size_t(d)] = lo;
      length[std::size_t(d)] = std::max(hi - lo, reach);
    }
    const double n = length[std::size_t(d)] / reach;  // NaN where both are infinite: one cell
    cells[std::size_t(d)] = !(n >= 1) ? 1 : n >= double(max_cells) ? max_cells : std::int64_t(n);
  }
  const auto cell_of = [&](const V &x, int d) {
    double p = component(x, d) - low[std::size_t(d)];
    if (periodic[std::size_t(d)]) p -= length[std::size_t(d)] * std::floor(p / length[std::size_t(d)]);
    const std::int64_t n = cells[std::size_t(d)];
    const double q = p / length[std::size_t(d)] * double(n);
    return !(q > 0) ? std::int64_t(0) : q >= double(n - 1) ? n - 1 : std::int64_t(q);
  };
  const auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(z) << 40) | (std::uint64_t(y) << 20) | std::uint64_t(x);
  };
  std::vector<std::pair<std::uint64_t, std::size_t>> binned(spheres.size());  // (cell, sphere), sorted
  for (std::size_t k = 0; k < spheres.size(); ++k)
    binned[k] = {key(cell_of(spheres[k].x, 0), cell_of(spheres[k].x, 1), cell_of(spheres[k].x, 2)), k};
  std::sort(binned.begin(), binned.end());

  std::vector<std::uint64_t> near;
  std::vector<std::size_t> partners;
  for (std::size_t a = 0; a < spheres.size(); ++a) {
    const Sphere &s = spheres[a];
    const std::int64_t c[3] = {cell_of(s.x, 0), cell_of(s.x, 1), cell_of(s.x, 2)};
    near.clear();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          std::int64_t index[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
          bool inside = true;
          for (int d = 0; d < 3; ++d) {
            const std::int64_t n = cells[std::size_t(d)];
            if (periodic[std::size_t(d)]) index[d] = (index[d] % n + n) % n;
            else inside = inside && index[d] >= 0 && index[d] < n;
          }
          if (inside) near.push_back(key(index[0], index[1], index[2]));
        }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());  // a grid of 1 or 2 cells: each once
    partners.clear();
    for (std::uint64_t cell : near)
      for (auto it = std::lower_bound(binned.begin(), binned.end(), std::pair<std::uint64_t, std::size_t>{cell, 0});
           it != binned.end() && it->first == cell; ++it)
        if (it->second > a) partners.push_back(it->second);
    std::sort(partners.begin(), partners.end());
    for (std::size_t b : partners) {
      const Sphere &t = spheres[b];
      V branch = t.x - s.x;
      domain->minimum_image(branch.x, branch.y, branch.z);
      const double distance = bondlaw::norm(branch);
      if (distance == 0)  // no line of centres: its normal would be NaN
        fail_all(error, std::string(command_name) + ": atoms " + std::to_string(s.tag) + " and " +
                            std::to_string(t.tag) + " have the same centre (" + shortest(s.x.x) + ", " +
                            shortest(s.x.y) + ", " + shortest(s.x.z) +
                            "); a bond needs distinct centres: move one or leave it out of the group");
      const double gap = distance - s.radius - t.radius;
      const double Ds = 2 * bondlaw::harmonic_mean_radius(s.radius, t.radius);
      if (gap > m0 * Ds * (1 + 1e-12)) continue;
      out.push_back({a, b, {std::uint64_t(s.tag - 1), std::uint64_t(t.tag - 1), s.radius, t.radius, gap},
                     s.radius + t.radius - distance});
    }
  }
  return out;
}

}  // namespace

void CementBondlaw::command(int narg, char **arg) {
  const std::string where = command_name;
  if (narg < 2) fail_all(error, where + ": expected 'bondlaw/cement group-ID bond-type [keyword value ...]'");
  if (!domain->box_exist) fail_all(error, where + ": no box yet (read_data or create_box first)");
  if (atom->molecular != Atom::MOLECULAR) fail_all(error, where + ": needs an atom style with bonds");
  if (!atom->radius_flag) fail_all(error, where + ": needs spheres with a radius (atom_style hybrid sphere bond)");
  if (domain->triclinic) fail_all(error, where + ": a triclinic box is not supported");
  auto *style = dynamic_cast<BondBondlaw *>(force->bond);
  if (!style) fail_all(error, where + ": needs 'bond_style bondlaw' with its bond_coeff first");
  const int igroup = group->find(arg[0]);
  if (igroup < 0) fail_all(error, where + ": no group '" + std::string(arg[0]) + "'");
  const int type = int(integer(error, where, "bond type", arg[1], 1, std::max(1, atom->nbondtypes)));

  bondlaw::CementationParameters<double>::Values values;
  double content_percent = -1;
  bool beta0_given = false;
  std::string geometry_file;
  for (int k = 2; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg) fail_all(error, where + ": keyword " + key + " needs a value");
    const char *value = arg[k + 1];
    if (key == "beta0") {
      values.beta_0 = number(error, where, "beta0", value);
      beta0_given = true;
    } else if (key == "content") {
      content_percent = number(error, where, "content", value);
      if (!(content_percent > 0 && content_percent < 100))
        fail_all(error, where + ": content = " + std::string(value) + " is out of range; valid range: (0, 100) %");
    } else if (key == "w") {
      values.w = number(error, where, "w", value);
    } else if (key == "m0") {
      values.m0 = number(error, where, "m0", value);
    } else if (key == "defects") {
      values.defects = number(error, where, "defects", value);
    } else if (key == "seed") {
      values.seed = std::uint64_t(integer(error, where, "seed", value, 0, 4294967295LL));
    } else if (key == "geometry") {
      geometry_file = value;
    } else {
      fail_all(error, where + ": unknown keyword '" + key +
                          "' (expected beta0, content, w, m0, defects, seed or geometry)");
    }
  }
  if (beta0_given && content_percent > 0) fail_all(error, where + ": give beta0 or content, not both");

  // The style's laws and records exist after its init (bond_coeff checked there).
  style->store_records();
  force->bond->init();
  if (style->is_post_failure_type(type))
    fail_all(error, where + ": bond type " + std::to_string(type) + " is a post_failure type");
  if (force->special_lj[1] != 1.0 || force->special_lj[2] != 1.0 || force->special_lj[3] != 1.0 ||
      force->special_coul[1] != 1.0 || force->special_coul[2] != 1.0 || force->special_coul[3] != 1.0)
    fail_all(error, where + ": needs 'special_bonds lj/coul 1 1 1' first (bonded spheres keep their pair contact, "
                            "and the new bonds need no special lists)");

  // Validated parameters (beta_0 for the content by bisection over the candidates, on every rank alike).
  std::vector<Sphere> spheres = gather_spheres(lmp, world, group->bitmask[igroup]);
  check_spheres(error, spheres);
  // Once per packing: a second call would find the bonded pairs again, draw
  // them new Db and count their volume again, and its log and geometry file
  // would not describe the bonds there are.
  {
    const int groupbit = group->bitmask[igroup];
    const auto in_group = [&](tagint tag) {
      const auto it = std::lower_bound(spheres.begin(), spheres.end(), tag,
                                       [](const Sphere &s, tagint t) { return s.tag < t; });
      return it != spheres.end() && it->tag == tag;
    };
    long long count = 0;
    tagint first[2] = {MAXTAGINT, MAXTAGINT};  // the bond of the smallest IDs
    for (int i = 0; i < atom->nlocal; ++i)
      for (int m = 0; m < atom->num_bond[i]; ++m) {
        const tagint own = atom->tag[i], partner = atom->bond_atom[i][m];
        if (!(atom->mask[i] & groupbit) && !in_group(partner)) continue;
        if (!force->newton_bond && own > partner) continue;  // counted with the copy on the partner
        ++count;
        const tagint lo = std::min(own, partner), hi = std::max(own, partner);
        if (lo < first[0] || (lo == first[0] && hi < first[1])) first[0] = lo, first[1] = hi;
      }
    long long total = 0;
    tagint lowest[2] = {0, 0};
    MPI_Allreduce(&count, &total, 1, MPI_LONG_LONG, MPI_SUM, world);
    MPI_Allreduce(&first[0], &lowest[0], 1, MPI_LMP_TAGINT, MPI_MIN, world);
    if (first[0] != lowest[0]) first[1] = MAXTAGINT;
    MPI_Allreduce(&first[1], &lowest[1], 1, MPI_LMP_TAGINT, MPI_MIN, world);
    if (total > 0)
      fail_all(error, where + ": " + std::to_string(total) + " bonds already join atoms of group '" + arg[0] +
                          "' (the first: atoms " + std::to_string(lowest[0]) + "-" + std::to_string(lowest[1]) +
                          "); bondlaw/cement cements a packing once, all of its bonds in one call: read the "
                          "packing without bonds (a data file with no Bonds section) and cement that");
  }
  if (!std::isfinite(values.m0) || values.m0 < 0)
    fail_all(error, where + ": m0 = " + shortest(values.m0) + " is out of range; valid range: [0, inf), finite");
  const std::vector<Candidate> candidates = candidate_pairs(error, domain, spheres, values.m0);
  std::vector<bondlaw::CandidatePair<double>> pairs;
  pairs.reserve(candidates.size());
  for (const Candidate &c : candidates) pairs.push_back(c.pair);
  double solids = 0;
  for (const Sphere &s : spheres) solids += bondlaw::sphere_volume(s.radius);
  bondlaw::CementationParameters<double> parameters;
  if (content_percent > 0) {
    try {
      values.beta_0 = bondlaw::bond_size_for_content(content_percent / 100, values, pairs, solids);
    } catch (const std::invalid_argument &ex) {  // the library speaks of Vb/Vs as a fraction
      fail_all(error, where + ": content " + shortest(content_percent) + " % (Vb/Vs = " +
                          shortest(content_percent / 100) + "): " + ex.what());
    }
  }
  try {
    parameters = bondlaw::CementationParameters<double>(values);
  } catch (const std::invalid_argument &ex) {
    fail_all(error, where + ": " + ex.what());
  }

  // The bonds: stored with the atom of the smaller ID (newton_bond on) or with both (off), records formed now.
  const bool newton_bond = force->newton_bond;
  long long mine[3] = {0, 0, 0};  // added, parallel, serial (counted where the smaller ID is)
  long long bonded = 0, defects = 0;
  double volume = 0;
  std::vector<std::pair<std::size_t, bondlaw::BondSite<double>>> sites;
  const auto add_bond = [&](int i, tagint partner, const Candidate &c, const bondlaw::BondSite<double> &site,
                            bool counted) {
    const int slot = atom->num_bond[i];
    if (slot >= atom->bond_per_atom)
      fail_one(error, where + ": atom " + std::to_string(atom->tag[i]) + " needs more than " +
                          std::to_string(atom->bond_per_atom) +
                          " bonds: give more room ('extra bond per atom' in the data file, extra/bond/per/atom in "
                          "create_box)");
    atom->bond_type[i][slot] = type;
    atom->bond_atom[i][slot] = partner;
    atom->num_bond[i] = slot + 1;
    style->form_record(i, slot, type, c.pair.radius1, c.pair.radius2, site.Db, site.Hb, c.overlap);
    if (counted) {
      ++mine[0];
      ++mine[site.Hb > 0 ? 2 : 1];
    }
  };
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Candidate &c = candidates[k];
    const bondlaw::BondSite<double> site = bondlaw::cement_pair(parameters, c.pair);
    defects += site.defect;
    if (!site.bonded) continue;
    ++bonded;
    volume += site.volume;
    sites.emplace_back(k, site);
    const tagint first = spheres[c.a].tag, second = spheres[c.b].tag;
    const int i = atom->map(first), j = atom->map(second);
    if (i >= 0 && i < atom->nlocal) add_bond(i, second, c, site, true);
    if (!newton_bond && j >= 0 && j < atom->nlocal) add_bond(j, first, c, site, false);
  }
  long long added[3] = {0, 0, 0};
  MPI_Allreduce(mine, added, 3, MPI_LONG_LONG, MPI_SUM, world);
  atom->nbonds += bigint(added[0]);

  if (!geometry_file.empty() && comm->me == 0) {  // what make_sample's sample.geometry holds, every write checked
    FILE *out = std::fopen(geometry_file.c_str(), "w");
    if (!out) fail_one(error, where + ": cannot write geometry file " + geometry_file + ": " + std::strerror(errno));
    bool ok = std::fprintf(out, "# atom1 atom2 Db Hb [m]\n") > 0;
    for (const auto &[k, site] : sites)
      ok = ok && std::fprintf(out, "%lld %lld %.17g %.17g\n", (long long)spheres[candidates[k].a].tag,
                              (long long)spheres[candidates[k].b].tag, site.Db, site.Hb) > 0;
    ok = std::fflush(out) == 0 && ok;
    const int error_number = errno;
    ok = std::fclose(out) == 0 && ok;
    if (!ok)
      fail_one(error, where + ": error writing geometry file " + geometry_file + ": " + std::strerror(error_number));
  }
  if (comm->me == 0) {
    std::string text = where + ": " + std::to_string(spheres.size()) + " spheres, " +
                       std::to_string(candidates.size()) + " candidate pairs, " + std::to_string(bonded + defects) +
                       " with m <= m0, " + std::to_string(defects) + " left as defects; " +
                       std::to_string(added[0]) + " bonds added (" + std::to_string(added[1]) + " parallel, " +
                       std::to_string(added[2]) + " serial)";
    text += "; beta_0 = " + shortest(values.beta_0) + ", bond content " + shortest(100 * volume / solids) +
            " % of the solids";
    utils::logmesg(lmp, text + "\n");
  }
}
