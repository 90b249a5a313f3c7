#pragma once
// Collision shapes for a physics engine, made from triangle meshes: convex pieces of a concave
// tool, a lighter mesh for a dense scan, and spheres as one mesh for the scanner.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <vector>

#include "tooluse/geometry/mesh.hpp"
#include "tooluse/geometry/points.hpp"
#include "tooluse/geometry/primitives.hpp"

namespace tooluse {

/// Convex pieces for a concave tool: the surface, sampled finely, grouped by the cell of a grid
/// its points fall in, each group a convex piece (thin walls, like a ladle's bowl, stay thin and
/// open; a blade's two faces share cells and make thin slabs).
inline std::vector<Points3> convex_cells(const TriangleMesh& mesh, double cell) {
  std::map<std::array<long, 3>, std::vector<Vector3>> groups;
  auto add = [&](const Vector3& p) {
    groups[grid_cell(p, cell)].push_back(p);
  };
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Vector3 a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)), c = mesh.vertices.col(mesh.faces(2, f));
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::clamp(static_cast<int>(std::ceil(longest / (0.5 * cell))), 1, 200);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) add(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
  }
  std::vector<Points3> pieces;
  for (auto& [key, v] : groups) {
    std::sort(v.begin(), v.end(), [](const Vector3& x, const Vector3& y) { return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3); });
    v.erase(std::unique(v.begin(), v.end()), v.end());
    Vector3 lo = v.front(), hi = v.front();
    for (const auto& p : v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    if (v.size() < 4 || (hi - lo).maxCoeff() < 1e-4) continue;  // a sliver: its neighbours' pieces cover it
    // the extreme points along 26 directions: a hull of at most 26 vertices, within a small
    // fraction of the cell of the full one, keeps Bullet's support mapping cheap for dense scans
    std::vector<Vector3> kept;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Vector3 d(dx, dy, dz);
          const Vector3* best = &v.front();
          for (const auto& p : v)
            if (p.dot(d) > best->dot(d)) best = &p;
          if (std::find(kept.begin(), kept.end(), *best) == kept.end()) kept.push_back(*best);
        }
    if (kept.size() < 4) continue;
    Points3 p(3, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t i = 0; i < kept.size(); ++i) p.col(static_cast<Eigen::Index>(i)) = kept[i];
    pieces.push_back(std::move(p));
  }
  return pieces;
}

/// A lighter collision mesh for a dense scan: vertices merged cell by cell (each cell's mean),
/// triangles that collapse dropped. Bullet tests every triangle near a body; a 16k-triangle scan
/// of a bowl made each step tens of times slower than the bundled bowl.
inline TriangleMesh cluster_vertices(const TriangleMesh& mesh, double cell) {
  std::map<std::array<long, 3>, int> index;
  std::vector<Vector3> sums;
  std::vector<int> counts, remap(static_cast<std::size_t>(mesh.vertices.cols()));
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i) {
    const Vector3 p = mesh.vertices.col(i);
    const auto [it, fresh] = index.try_emplace(grid_cell(p, cell), static_cast<int>(sums.size()));
    if (fresh) sums.push_back(Vector3::Zero()), counts.push_back(0);
    sums[static_cast<std::size_t>(it->second)] += p;
    ++counts[static_cast<std::size_t>(it->second)];
    remap[static_cast<std::size_t>(i)] = it->second;
  }
  TriangleMesh out;
  out.vertices.resize(3, static_cast<Eigen::Index>(sums.size()));
  for (std::size_t k = 0; k < sums.size(); ++k) out.vertices.col(static_cast<Eigen::Index>(k)) = sums[k] / counts[k];
  std::vector<Eigen::Vector3i> faces;
  std::set<std::array<int, 3>> seen;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3i t(remap[static_cast<std::size_t>(mesh.faces(0, f))], remap[static_cast<std::size_t>(mesh.faces(1, f))],
                            remap[static_cast<std::size_t>(mesh.faces(2, f))]);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    std::array<int, 3> key{t[0], t[1], t[2]};
    std::sort(key.begin(), key.end());
    if (seen.insert(key).second) faces.push_back(t);
  }
  out.faces.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t k = 0; k < faces.size(); ++k) out.faces.col(static_cast<Eigen::Index>(k)) = faces[k];
  return out;
}

/// Spheres of one radius at the given centres, as one mesh (for the scanner: 48 triangles each).
inline TriangleMesh spheres_mesh(const std::vector<Vector3>& centres, double radius) {
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k <= 4; ++k) {
    const double a = std::numbers::pi * (k / 4.0 - 0.5);
    profile.emplace_back(k == 0 || k == 4 ? 0.0 : radius * std::cos(a), radius * std::sin(a));
  }
  const TriangleMesh one = make_revolved(profile, 8);
  TriangleMesh all;
  const Eigen::Index nv = one.vertices.cols(), nf = one.faces.cols(), n = static_cast<Eigen::Index>(centres.size());
  all.vertices.resize(3, nv * n);
  all.faces.resize(3, nf * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    all.vertices.middleCols(i * nv, nv) = one.vertices.colwise() + centres[static_cast<std::size_t>(i)];
    all.faces.middleCols(i * nf, nf) = one.faces.array() + static_cast<int>(i * nv);
  }
  return all;
}

}  // namespace tooluse
