#pragma once
// What a container holds: the region that material poured in at its lowest inner point fills up
// to a level, found on the mesh's height map seen from above. Used to fill a container to a
// depth (so many grains) whatever its shape, rather than with one count for every container.
// The map alone sees no hollow under a jar's shoulder; given the mesh as well, that hidden part
// is found by flooding a voxel grid of the mesh's surface from the pool seen from above.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/mesh.hpp"

namespace tooluse {

/// The mesh's top surface on a square grid: the highest point of the mesh over each cell's centre.
struct HeightMap {
  double cell = 0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< centre of cell (0, 0)
  int nx = 0, ny = 0;
  std::vector<double> top;  ///< row-major (y major); -inf where the mesh is not over the cell

  double at(int i, int j) const { return top[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)]; }
  bool covered(int i, int j) const { return std::isfinite(at(i, j)); }
  Eigen::Vector2d centre(int i, int j) const { return origin + cell * Eigen::Vector2d(i, j); }
};

inline HeightMap height_map(const TriangleMesh& mesh, double cell) {
  if (mesh.faces.cols() == 0) throw Error("height map: the mesh has no faces");
  if (!mesh.vertices.allFinite()) throw Error("height map: the mesh has non-finite vertices");
  if (!(cell > 0)) throw Error("height map: the cell must be positive, not " + std::to_string(cell));
  const Eigen::Vector3d lo = mesh.vertices.rowwise().minCoeff(), hi = mesh.vertices.rowwise().maxCoeff();
  HeightMap map;
  map.cell = cell;
  map.origin = lo.head<2>();
  const double cells_x = std::ceil((hi.x() - lo.x()) / cell) + 1, cells_y = std::ceil((hi.y() - lo.y()) / cell) + 1;
  if (cells_x * cells_y > 4e6) throw Error("height map: " + std::to_string(cells_x * cells_y) + " cells; use a coarser cell");
  map.nx = static_cast<int>(cells_x);
  map.ny = static_cast<int>(cells_y);
  map.top.assign(static_cast<std::size_t>(map.nx) * static_cast<std::size_t>(map.ny), -std::numeric_limits<double>::infinity());
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)),
                          c = mesh.vertices.col(mesh.faces(2, f));
    // the edges first, sampled finer than a cell: a wall thinner than a cell (seen edge-on from
    // above) covers no cell centre, yet holds the material in
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const int samples = 1 + static_cast<int>(std::ceil(2.0 * (q - p).head<2>().norm() / cell));
      for (int k = 0; k <= samples; ++k) {
        const Eigen::Vector3d e = p + (q - p) * (static_cast<double>(k) / samples);
        const int i = static_cast<int>(std::lround((e.x() - map.origin.x()) / cell)), j = static_cast<int>(std::lround((e.y() - map.origin.y()) / cell));
        if (i < 0 || j < 0 || i >= map.nx || j >= map.ny) continue;
        double& t = map.top[static_cast<std::size_t>(j) * static_cast<std::size_t>(map.nx) + static_cast<std::size_t>(i)];
        t = std::max(t, e.z());
      }
    }
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(area) < 1e-16) continue;  // vertical: its edges were all there is to see
    const auto index = [&](double v, double o) { return (v - o) / cell; };
    const int i0 = std::max(0, static_cast<int>(std::ceil(index(std::min({a.x(), b.x(), c.x()}), map.origin.x()))));
    const int i1 = std::min(map.nx - 1, static_cast<int>(std::floor(index(std::max({a.x(), b.x(), c.x()}), map.origin.x()))));
    const int j0 = std::max(0, static_cast<int>(std::ceil(index(std::min({a.y(), b.y(), c.y()}), map.origin.y()))));
    const int j1 = std::min(map.ny - 1, static_cast<int>(std::floor(index(std::max({a.y(), b.y(), c.y()}), map.origin.y()))));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d p = map.centre(i, j);
        const double wa = ((b.x() - p.x()) * (c.y() - p.y()) - (c.x() - p.x()) * (b.y() - p.y())) / area;
        const double wb = ((c.x() - p.x()) * (a.y() - p.y()) - (a.x() - p.x()) * (c.y() - p.y())) / area;
        const double wc = 1.0 - wa - wb;
        if (wa < -1e-12 || wb < -1e-12 || wc < -1e-12) continue;  // a centre on a shared edge counts for both
        double& t = map.top[static_cast<std::size_t>(j) * static_cast<std::size_t>(map.nx) + static_cast<std::size_t>(i)];
        t = std::max(t, wa * a.z() + wb * b.z() + wc * c.z());
      }
  }
  return map;
}

struct Pool {
  double bottom = 0;   ///< the lowest inner point, where the pouring starts
  double level = 0;    ///< the surface reached (lowered to the spill level when asked higher)
  double spill = 0;    ///< the highest level held without overflowing, to the map's resolution
  double volume = 0;   ///< m^3 between the inner surface and `level` (the hidden part included)
  double hidden_volume = 0;  ///< m^3 of it under an overhang, not seen from above (0 from the map alone)
  double area = 0;     ///< m^2 of the surface at `level`
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  ///< of that surface
  std::vector<int> cells;  ///< the height map's cells (j·nx + i) under that surface

  /// Whether (x, y) lies over the surface, or within `margin` cells of it (a point not finite
  /// never does).
  bool covers(const HeightMap& map, const Eigen::Vector2d& xy, int margin = 0) const {
    if (!xy.allFinite()) return false;
    const int i = static_cast<int>(std::lround((xy.x() - map.origin.x()) / map.cell)), j = static_cast<int>(std::lround((xy.y() - map.origin.y()) / map.cell));
    for (const int c : cells)
      if (std::abs(c % map.nx - i) <= margin && std::abs(c / map.nx - j) <= margin) return true;
    return false;
  }
};

namespace detail {
// The cells a pour from `seed` covers up to `level`, or none if it runs off the mesh.
inline bool flood(const HeightMap& map, int seed, double level, std::vector<int>& cells, std::vector<char>& seen) {
  cells.clear();
  seen.assign(map.top.size(), 0);
  cells.push_back(seed);
  seen[static_cast<std::size_t>(seed)] = 1;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int i = cells[k] % map.nx, j = cells[k] / map.nx;
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int a = i + di[d], b = j + dj[d];
      if (a < 0 || b < 0 || a >= map.nx || b >= map.ny || !map.covered(a, b)) return false;  // runs off the mesh
      const int n = b * map.nx + a;
      if (seen[static_cast<std::size_t>(n)] || map.at(a, b) >= level) continue;
      seen[static_cast<std::size_t>(n)] = 1;
      cells.push_back(n);
    }
  }
  return true;
}
// Where the pour starts: the lowest covered cell in the middle half of the footprint (a handle
// moves the footprint's centre off the hollow's, but not out of it); -1 if none is covered.
inline int pool_seed(const HeightMap& map) {
  int seed = -1;
  for (int j = map.ny / 4; j <= (3 * map.ny) / 4; ++j)
    for (int i = map.nx / 4; i <= (3 * map.nx) / 4; ++i)
      if (map.covered(i, j) && (seed < 0 || map.at(i, j) < map.top[static_cast<std::size_t>(seed)])) seed = j * map.nx + i;
  return seed;
}
}  // namespace detail

/// Material poured onto the height map of a container standing upright, at its lowest point near
/// the middle of its footprint, up to `level` (world z), or to its spill level if that is lower.
/// Throws when nothing can be held (no hollow near the middle).
inline Pool pool_up_to(const HeightMap& map, double level) {
  const double cell = map.cell;
  const int seed = detail::pool_seed(map);
  if (seed < 0) throw Error("pool: the mesh does not cover the middle of its footprint");
  Pool pool;
  pool.bottom = map.top[static_cast<std::size_t>(seed)];
  std::vector<int> cells;
  std::vector<char> seen;
  // the spill level by bisection: below it the pour stays on the mesh
  double held = pool.bottom, spilled = *std::max_element(map.top.begin(), map.top.end()) + cell;
  if (detail::flood(map, seed, spilled, cells, seen)) held = spilled;  // closed above: cannot spill
  else
    for (int k = 0; k < 40 && spilled - held > 1e-5; ++k) {
      const double mid = 0.5 * (held + spilled);
      (detail::flood(map, seed, mid, cells, seen) ? held : spilled) = mid;
    }
  pool.spill = held;
  if (!(held > pool.bottom + cell)) throw Error("pool: the mesh holds nothing (it spills " + std::to_string(held - pool.bottom) + " m above its lowest point)");
  pool.level = std::clamp(level, pool.bottom, held);
  detail::flood(map, seed, pool.level, cells, seen);
  const double cell_area = cell * cell;
  for (const int c : cells) {
    const int i = c % map.nx, j = c / map.nx;
    pool.volume += (pool.level - map.at(i, j)) * cell_area;
    pool.area += cell_area;
    pool.centroid += cell_area * map.centre(i, j);
  }
  pool.centroid /= pool.area;
  pool.cells = std::move(cells);
  return pool;
}

namespace detail {
// Voxels (nx by ny by nz, the map's cells in x and y) the mesh's surface passes through or near:
// each triangle sampled at a third of a cell and every sample thickened by 0.3 cell along each
// axis, so that a wall thinner than a cell, or a scan's pinhole, still closes the grid.
inline std::vector<char> surface_voxels(const TriangleMesh& mesh, const HeightMap& map, double z0, int nz) {
  const double cell = map.cell;
  const std::size_t nx = static_cast<std::size_t>(map.nx), ny = static_cast<std::size_t>(map.ny);
  std::vector<char> solid(nx * ny * static_cast<std::size_t>(nz), 0);
  const Eigen::Vector3d origin(map.origin.x(), map.origin.y(), z0);
  auto mark = [&](const Eigen::Vector3d& p) {
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d q = p + 0.3 * cell * Eigen::Vector3d(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
      const Eigen::Vector3d v = ((q - origin) / cell).array().round();
      if (v.x() < 0 || v.y() < 0 || v.z() < 0 || v.x() >= map.nx || v.y() >= map.ny || v.z() >= nz) continue;
      solid[(static_cast<std::size_t>(v.z()) * ny + static_cast<std::size_t>(v.y())) * nx + static_cast<std::size_t>(v.x())] = 1;
    }
  };
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)),
                          c = mesh.vertices.col(mesh.faces(2, f));
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = 1 + static_cast<int>(std::ceil(3.0 * longest / cell));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) mark(a + (b - a) * (static_cast<double>(i) / n) + (c - a) * (static_cast<double>(j) / n));
  }
  return solid;
}
}  // namespace detail

/// As pool_up_to(map, level), with the part under an overhang (a jar's shoulder) added: the pool
/// seen from above floods on through a voxel grid of the mesh, and what it reaches more than a
/// cell below the map's surface is hidden volume. A flood that escapes the mesh's box (through a
/// hole in a scan) adds nothing: then only what is seen from above counts, as before.
inline Pool pool_up_to(const TriangleMesh& mesh, const HeightMap& map, double level) {
  Pool pool = pool_up_to(map, level);
  const double cell = map.cell;
  const double z0 = mesh.vertices.row(2).minCoeff();
  const int nz = static_cast<int>(std::ceil((pool.level - z0) / cell)) + 1;
  if (nz < 3 || static_cast<double>(map.nx) * map.ny * nz > 3e7) return pool;  // too flat to overhang, or a grid too big: as seen
  const std::vector<char> solid = detail::surface_voxels(mesh, map, z0, nz);
  const std::size_t nx = static_cast<std::size_t>(map.nx), ny = static_cast<std::size_t>(map.ny);
  auto index = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * ny + static_cast<std::size_t>(j)) * nx + static_cast<std::size_t>(i); };
  auto below_level = [&](int k) { return z0 + k * cell < pool.level; };
  // the seeds: the free voxels over the seen pool's cells, between its floor and its surface
  std::vector<char> reached(solid.size(), 0);
  std::vector<std::array<int, 3>> frontier;
  for (const int c : pool.cells) {
    const int i = c % map.nx, j = c / map.nx;
    for (int k = 0; k < nz && below_level(k); ++k)
      if (z0 + k * cell > map.at(i, j) + cell && !solid[index(i, j, k)]) {
        reached[index(i, j, k)] = 1;
        frontier.push_back({i, j, k});
      }
  }
  double hidden = 0;
  for (std::size_t n = 0; n < frontier.size(); ++n) {
    const auto [i, j, k] = frontier[n];
    if (z0 + k * cell < map.at(i, j) - cell) hidden += cell * cell * cell;
    const int di[6] = {1, -1, 0, 0, 0, 0}, dj[6] = {0, 0, 1, -1, 0, 0}, dk[6] = {0, 0, 0, 0, 1, -1};
    for (int d = 0; d < 6; ++d) {
      const int a = i + di[d], b = j + dj[d], c = k + dk[d];
      if (c >= nz || !below_level(c)) continue;
      if (a <= 0 || b <= 0 || c <= 0 || a >= map.nx - 1 || b >= map.ny - 1) return pool;  // out of the mesh: a hole
      const std::size_t v = index(a, b, c);
      if (solid[v] || reached[v]) continue;
      reached[v] = 1;
      frontier.push_back({a, b, c});
    }
  }
  pool.hidden_volume = hidden;
  pool.volume += hidden;
  return pool;
}

/// Centres for a layer of spheres of radius `margin` over the pool's surface that reach no
/// further than its edge and leave no hole a sphere that size passes: a square lattice of `pitch`
/// (world x and y, one point on the pool's centroid; under two radii) where the spheres clear the
/// edge, then, along the line where they just clear it, a point wherever none lies within
/// 1.5 radii.
inline std::vector<Eigen::Vector2d> lattice_over(const HeightMap& map, const Pool& pool, double pitch, double margin) {
  if (!(pitch > 0) || !(margin > 0)) throw Error("pool lattice: the pitch and the margin must be positive");
  const std::size_t nx = static_cast<std::size_t>(map.nx);
  std::vector<char> in(map.top.size(), 0);
  for (const int c : pool.cells) in[static_cast<std::size_t>(c)] = 1;
  // clear: every cell within `margin` (a square of cells) is under the surface
  const int reach = static_cast<int>(std::ceil(margin / map.cell - 1e-9));
  std::vector<char> clear(map.top.size(), 0);
  for (const int c : pool.cells) {
    const int i = c % map.nx, j = c / map.nx;
    bool all = true;
    for (int b = j - reach; b <= j + reach && all; ++b)
      for (int a = i - reach; a <= i + reach && all; ++a)
        all = a >= 0 && b >= 0 && a < map.nx && b < map.ny && in[static_cast<std::size_t>(b) * nx + static_cast<std::size_t>(a)];
    clear[static_cast<std::size_t>(c)] = all;
  }
  auto clear_at = [&](int i, int j) { return i >= 0 && j >= 0 && i < map.nx && j < map.ny && clear[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)]; };
  std::vector<Eigen::Vector2d> out;
  if (pool.cells.empty()) return out;
  Eigen::AlignedBox2d box;
  for (const int c : pool.cells) box.extend(map.centre(c % map.nx, c / map.nx));
  const Eigen::Vector2i lo = ((box.min() - pool.centroid) / pitch).array().floor().cast<int>();
  const Eigen::Vector2i hi = ((box.max() - pool.centroid) / pitch).array().ceil().cast<int>();
  for (int v = lo.y(); v <= hi.y(); ++v)
    for (int u = lo.x(); u <= hi.x(); ++u) {
      const Eigen::Vector2d p = pool.centroid + pitch * Eigen::Vector2d(u, v);
      if (clear_at(static_cast<int>(std::lround((p.x() - map.origin.x()) / map.cell)), static_cast<int>(std::lround((p.y() - map.origin.y()) / map.cell))))
        out.push_back(p);
    }
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i) {
      if (!clear_at(i, j) || (clear_at(i + 1, j) && clear_at(i - 1, j) && clear_at(i, j + 1) && clear_at(i, j - 1))) continue;
      const Eigen::Vector2d p = map.centre(i, j);
      bool covered = false;
      for (std::size_t k = 0; k < out.size() && !covered; ++k) covered = (out[k] - p).norm() < 1.5 * margin;
      if (!covered) out.push_back(p);
    }
  return out;
}

/// The container filled to `fraction` of the height between its lowest inner point and its spill
/// level (0: empty, 1: to the brim).
inline Pool pool_filled(const TriangleMesh& mesh, double fraction, double cell = 0.004) {
  if (!(fraction >= 0 && fraction <= 1)) throw Error("pool: the fill fraction must be 0 to 1, not " + std::to_string(fraction));
  const HeightMap map = height_map(mesh, cell);
  const Pool brim = pool_up_to(map, std::numeric_limits<double>::infinity());
  return pool_up_to(map, brim.bottom + fraction * (brim.spill - brim.bottom));
}

}  // namespace tooluse
