#pragma once
// How much a surface holds when it is turned so that `up` points up: the points' highest surface
// is rasterised into a height field across `up`, and water is poured in and let run off the edges
// (priority flood). A bowl, a spoon and a mug hold water opening up and nothing upside down; a
// flat blade holds only its noise. This one measure finds a container's opening, a scoop's bowl
// and the "creative" use of a mug as a scoop, on complete and on partial clouds.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/core/statistics.hpp"
#include "tooluse/geometry/points.hpp"
#include "tooluse/perception/types.hpp"

namespace tooluse::perception {

namespace detail {

/// The highest point of a cloud over each cell of a grid across z, with two empty cells of margin
/// each side; -inf where no point lies.
struct HeightField {
  int nx = 0, ny = 0;
  double size = 0;                ///< the cell's side
  std::vector<double> top;        ///< highest z over the 3 x 3 neighbourhood (closes one-cell gaps)
  std::vector<int> top_point;     ///< the point that gave it
  std::vector<char> occupied;     ///< a point lies in the cell itself
};

/// `local` has z along the direction that is up. The top surface of a sparse cloud has gaps
/// through which the underside shows; a 3 x 3 maximum closes gaps of one cell (and costs a cell
/// of the cavity's width). At most 400 x 400 cells.
inline HeightField height_field(const Points3& local, double cell) {
  const Eigen::Vector3d lo = local.rowwise().minCoeff(), hi = local.rowwise().maxCoeff();
  HeightField f;
  f.size = std::max(cell, std::max(hi.x() - lo.x(), hi.y() - lo.y()) / 400.0);
  f.nx = static_cast<int>(std::floor((hi.x() - lo.x()) / f.size)) + 5;
  f.ny = static_cast<int>(std::floor((hi.y() - lo.y()) / f.size)) + 5;
  const int nx = f.nx, ny = f.ny;
  constexpr double kEmpty = -std::numeric_limits<double>::infinity();
  std::vector<double> raw(static_cast<std::size_t>(nx * ny), kEmpty);
  std::vector<int> raw_point(static_cast<std::size_t>(nx * ny), -1);
  for (Eigen::Index i = 0; i < local.cols(); ++i) {
    const int x = static_cast<int>(std::floor((local(0, i) - lo.x()) / f.size)) + 2;
    const int y = static_cast<int>(std::floor((local(1, i) - lo.y()) / f.size)) + 2;
    const std::size_t c = static_cast<std::size_t>(y * nx + x);
    if (local(2, i) > raw[c]) {
      raw[c] = local(2, i);
      raw_point[c] = static_cast<int>(i);
    }
  }
  f.top.assign(raw.size(), kEmpty);
  f.top_point.assign(raw.size(), -1);
  f.occupied.resize(raw.size());
  for (std::size_t c = 0; c < raw.size(); ++c) f.occupied[c] = raw_point[c] >= 0;
  for (int y = 1; y + 1 < ny; ++y)
    for (int x = 1; x + 1 < nx; ++x)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::size_t from = static_cast<std::size_t>((y + dy) * nx + x + dx), to = static_cast<std::size_t>(y * nx + x);
          if (raw[from] > f.top[to]) {
            f.top[to] = raw[from];
            f.top_point[to] = raw_point[from];
          }
        }
  return f;
}

/// Priority flood from the border: a cell's water level is the lowest rim over which water from
/// it could escape. Empty cells are at -inf: water runs through them when they connect to the
/// border, and fills them when they are enclosed.
inline std::vector<double> water_levels(const HeightField& f) {
  const int nx = f.nx, ny = f.ny;
  std::vector<double> level(f.top.size(), std::numeric_limits<double>::infinity());
  std::vector<char> done(f.top.size(), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      if (x == 0 || y == 0 || x == nx - 1 || y == ny - 1) {
        const int c = y * nx + x;
        level[static_cast<std::size_t>(c)] = f.top[static_cast<std::size_t>(c)];
        done[static_cast<std::size_t>(c)] = 1;
        queue.push({f.top[static_cast<std::size_t>(c)], c});
      }
  while (!queue.empty()) {
    const auto [water, c] = queue.top();
    queue.pop();
    const int x = c % nx, y = c / nx;
    const int neighbours[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& n : neighbours) {
      if (n[0] < 0 || n[1] < 0 || n[0] >= nx || n[1] >= ny) continue;
      const std::size_t m = static_cast<std::size_t>(n[1] * nx + n[0]);
      if (done[m]) continue;
      done[m] = 1;
      level[m] = std::max(water, f.top[m]);
      queue.push({level[m], static_cast<int>(m)});
    }
  }
  return level;
}

}  // namespace detail

/// `cell` is the raster size (a few times the point spacing). Cells without points inside the
/// surface's outline hold water down to the lowest point seen: a hole in a partial scan does not
/// drain a bowl, only an open edge does.
inline Cavity cavity_along(const Eigen::Ref<const Points3>& points, const Vector3& up_direction, double cell) {
  require_finite_points(points, "cloud for the cavity");
  if (!(cell > 0) || !std::isfinite(cell)) throw Error("cavity raster cell must be positive");
  if (!(up_direction.norm() > 0) || !up_direction.allFinite()) throw Error("cavity direction must be a non-zero vector");
  Cavity out;
  out.up = up_direction.normalized();
  const Vector3 e1 = out.up.unitOrthogonal(), e2 = out.up.cross(e1);
  Eigen::Matrix<double, 3, 3> R;
  R.row(0) = e1.transpose();
  R.row(1) = e2.transpose();
  R.row(2) = out.up.transpose();
  const Points3 local = R * points;
  const detail::HeightField f = detail::height_field(local, cell);
  const std::vector<double> level = detail::water_levels(f);
  const double floor = local.row(2).minCoeff(), area = f.size * f.size;
  double deepest = 0;
  std::vector<double> depth(f.top.size(), 0.0);
  for (std::size_t c = 0; c < f.top.size(); ++c) {
    if (f.occupied[c]) out.footprint += area;
    if (!std::isfinite(level[c])) continue;
    depth[c] = level[c] - std::max(f.top[c], floor);
    if (!(depth[c] > 0)) continue;
    out.volume += depth[c] * area;
    if (depth[c] > deepest && f.top_point[c] >= 0) {
      deepest = depth[c];
      out.spill_height = level[c];
      out.deepest = points.col(f.top_point[c]);
    }
  }
  out.max_depth = deepest;
  for (double d : depth)
    if (d > deepest / 3) out.wet_area += area;
  return out;
}

/// The points on the crest of the wall around `inside` (a point within the opening), across `up`:
/// rays out every 2.5 degrees over the cloud's height map climb the wall to its first top, where
/// the height next falls by more than `drop` or the cloud ends; the point that gave each top is
/// the crest's (duplicates dropped). Cells without points are passed over: the floor behind a
/// near wall that the camera could not see is unknown, not low. A ray that reaches much farther
/// or nearer than the rays within 18 degrees of it (along a handle, however high it rises, or to
/// a bump inside) is left out, and the crest is found whether the rim is level across `up` or not.
inline std::vector<int> crest_points(const Eigen::Ref<const Points3>& points, const Vector3& up_direction, const Vector3& inside, double cell, double drop) {
  require_finite_points(points, "cloud for the crest");
  if (!(cell > 0) || !(drop > 0) || !inside.allFinite()) throw Error("the crest needs a positive cell and drop and a finite point inside");
  const Vector3 up = up_direction.normalized(), e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  Eigen::Matrix<double, 3, 3> R;
  R.row(0) = e1.transpose();
  R.row(1) = e2.transpose();
  R.row(2) = up.transpose();
  const Points3 local = R * points;
  const detail::HeightField f = detail::height_field(local, cell);
  const Vector3 lo = local.rowwise().minCoeff(), start = R * inside;
  const double cx = (start.x() - lo.x()) / f.size + 2, cy = (start.y() - lo.y()) / f.size + 2;
  if (!(cx >= 0 && cy >= 0 && cx < f.nx && cy < f.ny)) return {};  // a start off the cloud's footprint is inside nothing
  std::vector<int> ray_point(144, -1);  // one point a ray: a handle's broad top weighs no more than the rim's rays
  std::vector<double> ray_reach(144, 0.0);
  for (int ray = 0; ray < 144; ++ray) {
    const double a = 2 * std::numbers::pi * ray / 144, dx = std::cos(a), dy = std::sin(a);
    double highest = -std::numeric_limits<double>::infinity(), reach = 0;
    int highest_cell = -1;
    for (double t = 0;; t += 0.5) {
      const int x = static_cast<int>(std::floor(cx + t * dx)), y = static_cast<int>(std::floor(cy + t * dy));
      if (x < 0 || y < 0 || x >= f.nx || y >= f.ny) break;
      const std::size_t c = static_cast<std::size_t>(y * f.nx + x);
      if (!std::isfinite(f.top[c])) continue;
      if (f.top[c] > highest) {
        highest = f.top[c];
        highest_cell = static_cast<int>(c);
        reach = t;
      } else if (f.top[c] < highest - drop) {
        break;
      }
    }
    if (highest_cell >= 0 && f.top_point[static_cast<std::size_t>(highest_cell)] >= 0) {
      ray_point[static_cast<std::size_t>(ray)] = f.top_point[static_cast<std::size_t>(highest_cell)];
      ray_reach[static_cast<std::size_t>(ray)] = reach;
    }
  }
  // A ray whose top lies much farther or nearer than its neighbours' (within 18 degrees either
  // side) ran along a handle or stopped on a bump: a rim's reach changes slowly with the angle.
  std::vector<int> out;
  for (int ray = 0; ray < 144; ++ray) {
    if (ray_point[static_cast<std::size_t>(ray)] < 0) continue;
    std::vector<double> around;
    for (int k = ray - 7; k <= ray + 7; ++k)
      if (const std::size_t m = static_cast<std::size_t>((k + 144) % 144); ray_point[m] >= 0) around.push_back(ray_reach[m]);
    const double typical = percentile(around, 0.5);
    if (std::abs(ray_reach[static_cast<std::size_t>(ray)] - typical) <= 0.15 * typical + 1.0) out.push_back(ray_point[static_cast<std::size_t>(ray)]);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// The turn in which the cloud holds the most: the best of `candidates` (and their opposites),
/// then a local search of a few degrees around it. `candidates` are directions, one per column.
/// Only directions within `within` are tried (the cone's axis always is): a container known to
/// stand upright is not read as the half-shell of its scanned front lying on its back.
inline Cavity deepest_opening(const Eigen::Ref<const Points3>& points, const Eigen::Ref<const Points3>& candidates, double cell,
                              const DirectionCone& within = {}) {
  if (!(std::abs(within.axis.norm() - 1) < 1e-6) || !(within.half_angle >= 0))
    throw Error("deepest_opening: the cone of directions needs a unit axis and a half-angle of at least 0");
  Cavity best;
  best.volume = -1;
  for (Eigen::Index k = 0; k < candidates.cols(); ++k)
    for (double sign : {1.0, -1.0}) {
      const Vector3 d = sign * candidates.col(k);
      if (!within.admits(d)) continue;
      const Cavity c = cavity_along(points, d, cell);
      if (c.volume > best.volume) best = c;
    }
  if (within.half_angle < std::numbers::pi) {
    const Cavity c = cavity_along(points, within.axis, cell);
    if (c.volume > best.volume) best = c;
  }
  for (double degrees : {12.0, 6.0, 3.0}) {
    bool moved = true;
    for (int round = 0; moved && round < 4; ++round) {
      moved = false;
      const Vector3 t1 = best.up.unitOrthogonal(), t2 = best.up.cross(t1);
      const double a = degrees * std::numbers::pi / 180.0;
      for (const Vector3& t : {t1, Vector3(-t1), t2, Vector3(-t2)}) {
        const Vector3 d = std::cos(a) * best.up + std::sin(a) * t;
        if (!within.admits(d)) continue;
        const Cavity c = cavity_along(points, d, cell);
        if (c.volume > best.volume * (1 + 1e-9)) {
          best = c;
          moved = true;
        }
      }
    }
  }
  best.volume = std::max(best.volume, 0.0);
  return best;
}

/// The 13 directions through a cube's faces, edges and corners (their opposites are implied).
inline Points3 cube_directions() {
  Points3 d(3, 13);
  int k = 0;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const Vector3 v(x, y, z);
        if (v.isZero() || x < 0 || (x == 0 && y < 0) || (x == 0 && y == 0 && z < 0)) continue;
        d.col(k++) = v.normalized();
      }
  return d;
}

}  // namespace tooluse::perception
