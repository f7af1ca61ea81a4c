// Snapshots of a cemented sample for Sections 5-6: the clusters of spheres
// joined by surviving bonds (union-find, Fig. 11), the sizes of the bonds
// that survive (Fig. 15c), and VTK files of the spheres and the bonds that
// ParaView (or Python's vtk) reads.
//
// <prefix>_spheres.vtp: one vertex per sphere: radius, velocity, cluster (0 the largest).
// <prefix>_bonds.vtp:   one line per bond formed (intact or broken) between
//                       sphere centres: kind (1 parallel, 2 serial), intact
//                       (1/0), fn, fs2, fr2, ft2 and their sum fs2 + fr2 + ft2
//                       (Eq. 13's left side: 1 at breakage), 0 for broken bonds.
// Plain XML PolyData (ASCII), every write checked (cli::OutputFile).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "../cli/output.hpp"
#include "dem.hpp"

namespace dem {

// The cluster of each sphere: spheres joined by intact bonds, directly or
// through others. Clusters are numbered by decreasing size (ties: by their
// smallest sphere index), so cluster 0 is the largest; a sphere without an
// intact bond is a cluster of its own.
inline std::vector<int> bond_clusters(const Simulation& s) {
  std::vector<std::size_t> parent(s.spheres.size());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  const auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];  // path halving
    return i;
  };
  for (std::size_t c = 0; c < s.pairs.size(); ++c)
    if (s.intact_bond(c)) {
      const std::size_t a = root(s.pairs[c].i), b = root(s.pairs[c].j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::size_t> size(s.spheres.size(), 0);
  for (std::size_t i = 0; i < s.spheres.size(); ++i) ++size[root(i)];
  std::vector<std::size_t> roots;
  for (std::size_t i = 0; i < s.spheres.size(); ++i)
    if (root(i) == i) roots.push_back(i);
  std::stable_sort(roots.begin(), roots.end(), [&](std::size_t a, std::size_t b) { return size[a] > size[b]; });
  std::vector<int> id_of_root(s.spheres.size(), -1), id(s.spheres.size());
  for (std::size_t k = 0; k < roots.size(); ++k) id_of_root[roots[k]] = int(k);
  for (std::size_t i = 0; i < s.spheres.size(); ++i) id[i] = id_of_root[root(i)];
  return id;
}

// (cluster size, how many clusters of that size), by increasing size.
inline std::vector<std::pair<std::size_t, std::size_t>> cluster_size_histogram(const std::vector<int>& cluster) {
  std::vector<std::size_t> members;
  for (int c : cluster) {
    if (std::size_t(c) >= members.size()) members.resize(std::size_t(c) + 1, 0);
    ++members[std::size_t(c)];
  }
  std::sort(members.begin(), members.end());
  std::vector<std::pair<std::size_t, std::size_t>> histogram;
  for (std::size_t m : members) {
    if (histogram.empty() || histogram.back().first != m) histogram.push_back({m, 0});
    ++histogram.back().second;
  }
  return histogram;
}

// beta_b = Db/Ds of every intact bond (Fig. 15c: which sizes survive), in pair order.
inline std::vector<double> intact_bond_size_ratios(const Simulation& s) {
  std::vector<double> out;
  for (std::size_t c = 0; c < s.pairs.size(); ++c)
    if (const Pair& p = s.pairs[c]; s.intact_bond(c))
      out.push_back(s.bonds[std::size_t(p.bond)].radius /
                    bondlaw::harmonic_mean_radius(s.spheres[p.i].radius, s.spheres[p.j].radius));
  return out;
}

namespace detail {

inline void vtk_header(cli::OutputFile& f, std::size_t points, std::size_t vertices, std::size_t lines) {
  f.print("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
          "<PolyData>\n<Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"%zu\" "
          "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
          points, vertices, lines);
}

template <class Each>
void vtk_array(cli::OutputFile& f, const char* type, const char* name, int components, std::size_t count, Each&& each) {
  f.print("<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"ascii\">\n", type, name, components);
  for (std::size_t k = 0; k < count; ++k) each(k);
  f.print("</DataArray>\n");
}

inline void vtk_points(cli::OutputFile& f, const Simulation& s) {
  f.print("<Points>\n");
  vtk_array(f, "Float64", "position", 3, s.spheres.size(),
            [&](std::size_t i) { f.print("%.9g %.9g %.9g\n", s.spheres[i].x.x, s.spheres[i].x.y, s.spheres[i].x.z); });
  f.print("</Points>\n");
}

}  // namespace detail

// Writes <prefix>_spheres.vtp and <prefix>_bonds.vtp (above).
inline void write_vtk(const std::string& prefix, const Simulation& s, const std::vector<int>& cluster) {
  const std::size_t n = s.spheres.size();
  {
    cli::OutputFile f(prefix + "_spheres.vtp");
    detail::vtk_header(f, n, n, 0);
    detail::vtk_points(f, s);
    f.print("<PointData Scalars=\"radius\">\n");
    detail::vtk_array(f, "Float64", "radius", 1, n, [&](std::size_t i) { f.print("%.9g\n", s.spheres[i].radius); });
    detail::vtk_array(f, "Float64", "velocity", 3, n, [&](std::size_t i) {
      f.print("%.9g %.9g %.9g\n", s.spheres[i].v.x, s.spheres[i].v.y, s.spheres[i].v.z);
    });
    detail::vtk_array(f, "Int32", "cluster", 1, n, [&](std::size_t i) { f.print("%d\n", cluster[i]); });
    f.print("</PointData>\n<Verts>\n");
    detail::vtk_array(f, "Int64", "connectivity", 1, n, [&](std::size_t i) { f.print("%zu\n", i); });
    detail::vtk_array(f, "Int64", "offsets", 1, n, [&](std::size_t i) { f.print("%zu\n", i + 1); });
    f.print("</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    f.close();
  }
  struct Line {
    std::size_t i, j;
    int kind, intact;
    bondlaw::FailureDiagnostics<double> failure;
  };
  std::vector<Line> lines;
  for (std::size_t c = 0; c < s.pairs.size(); ++c) {
    const Pair& p = s.pairs[c];
    if (p.bond < 0) continue;
    const auto& bond = s.bonds[std::size_t(p.bond)];
    Line l{p.i, p.j, int(bond.kind), s.intact_bond(c) ? 1 : 0, {}};
    if (l.intact) {
      const Sphere &a = s.spheres[p.i], &b = s.spheres[p.j];
      const double overlap = a.radius + b.radius - bondlaw::norm(b.x - a.x);
      l.failure = s.law_.bond_failure(s.state(c), bond, overlap);
    }
    lines.push_back(l);
  }
  cli::OutputFile f(prefix + "_bonds.vtp");
  detail::vtk_header(f, n, 0, lines.size());
  detail::vtk_points(f, s);
  f.print("<CellData Scalars=\"sum\">\n");
  detail::vtk_array(f, "Int32", "kind", 1, lines.size(), [&](std::size_t k) { f.print("%d\n", lines[k].kind); });
  detail::vtk_array(f, "Int32", "intact", 1, lines.size(), [&](std::size_t k) { f.print("%d\n", lines[k].intact); });
  const auto terms = [&](const char* name, auto value) {
    detail::vtk_array(f, "Float64", name, 1, lines.size(),
                      [&](std::size_t k) { f.print("%.6g\n", value(lines[k].failure)); });
  };
  terms("fn", [](const auto& d) { return d.fn; });
  terms("fs2", [](const auto& d) { return d.fs2; });
  terms("fr2", [](const auto& d) { return d.fr2; });
  terms("ft2", [](const auto& d) { return d.ft2; });
  terms("sum", [](const auto& d) { return d.fs2 + d.fr2 + d.ft2; });
  f.print("</CellData>\n<Lines>\n");
  detail::vtk_array(f, "Int64", "connectivity", 1, lines.size(),
                    [&](std::size_t k) { f.print("%zu %zu\n", lines[k].i, lines[k].j); });
  detail::vtk_array(f, "Int64", "offsets", 1, lines.size(), [&](std::size_t k) { f.print("%zu\n", 2 * (k + 1)); });
  f.print("</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  f.close();
}

}  // namespace dem
