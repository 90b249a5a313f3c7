#pragma once
// A block of material lying on a table, from a cloud of it: where it is, which way it is long,
// how long, wide and tall. What a cut needs to know of its material.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>
#include <string>

#include "tooluse/core/error.hpp"
#include "tooluse/core/statistics.hpp"
#include "tooluse/geometry/points.hpp"

namespace tooluse::perception {

struct BlockModel {
  Vector3 centre = Vector3::Zero();       ///< the middle of its footprint, on the table
  Vector3 long_axis = Vector3::UnitX();   ///< horizontal, unit (its sign is the caller's choice)
  double length = 0, width = 0, height = 0;  ///< along the long axis, across it, above the table
  int points = 0;                         ///< of the cloud above the table
};

/// The block seen in `cloud` (any frame with z up): the points higher than `table_z + min_height`
/// and the smallest rectangle that holds their footprint (searched over headings in 0.5° steps;
/// sides from the 0.5 and 99.5 % quantiles, so a few noisy points do not widen it); the height is
/// the 99.5 % quantile above the table. Oblique views see the sides of the block too, and their
/// uneven sampling tilts principal axes by degrees; the rectangle does not depend on the density.
/// Refused naming the problem when too few points are above the table or one is not finite.
inline BlockModel perceive_block(const Eigen::Ref<const Points3>& cloud, double table_z, double min_height = 0.002) {
  std::vector<Eigen::Vector2d> footprint;
  std::vector<double> heights;
  for (Eigen::Index i = 0; i < cloud.cols(); ++i) {
    if (!cloud.col(i).allFinite()) throw Error("the block's cloud has a non-finite point (" + std::to_string(i) + ")");
    if (cloud(2, i) > table_z + min_height) footprint.push_back(cloud.col(i).head<2>()), heights.push_back(cloud(2, i) - table_z);
  }
  if (footprint.size() < 10) throw Error("the block is not seen: " + std::to_string(footprint.size()) + " points above the table");
  const double trim = 0.005;
  std::vector<double> along(footprint.size()), across(footprint.size());
  auto sides = [&](const Eigen::Vector2d& u, Eigen::Vector4d& out) {  // lo_u, hi_u, lo_v, hi_v
    const Eigen::Vector2d v(-u.y(), u.x());
    for (std::size_t k = 0; k < footprint.size(); ++k) along[k] = footprint[k].dot(u), across[k] = footprint[k].dot(v);
    out << percentile(along, trim), percentile(along, 1 - trim), percentile(across, trim), percentile(across, 1 - trim);
  };
  Eigen::Vector2d best_u = Eigen::Vector2d::UnitX();
  Eigen::Vector4d best;
  double best_area = HUGE_VAL;
  for (int step = 0; step < 180; ++step) {  // a rectangle repeats every 90°
    const double a = step * 0.5 * std::numbers::pi / 180;
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    Eigen::Vector4d r;
    sides(u, r);
    const double area = (r[1] - r[0]) * (r[3] - r[2]);
    if (area < best_area) best_area = area, best_u = u, best = r;
  }
  Eigen::Vector2d u = best_u, v(-u.y(), u.x());
  if (best[3] - best[2] > best[1] - best[0]) {  // the long side is across: turn by 90°
    std::swap(u, v);
    v = -v;
    sides(u, best);
  }
  BlockModel b;
  const Eigen::Vector2d middle = 0.5 * (best[0] + best[1]) * u + 0.5 * (best[2] + best[3]) * Eigen::Vector2d(-u.y(), u.x());
  b.centre = Vector3(middle.x(), middle.y(), table_z);
  b.long_axis = Vector3(u.x(), u.y(), 0);
  b.length = best[1] - best[0];
  b.width = best[3] - best[2];
  b.height = percentile(heights, 1 - trim);
  b.points = static_cast<int>(footprint.size());
  return b;
}

}  // namespace tooluse::perception
