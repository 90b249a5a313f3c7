#pragma once
// A block of material lying on a table, from a cloud of it: where it is, which way it is long,
// how long, wide and tall. What a cut needs to know of its material.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <string>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/points.hpp"

namespace tooluse::perception {

struct BlockModel {
  Vector3 centre = Vector3::Zero();       ///< the middle of its footprint, on the table
  Vector3 long_axis = Vector3::UnitX();   ///< horizontal, unit (its sign is the caller's choice)
  double length = 0, width = 0, height = 0;  ///< along the long axis, across it, above the table
  int points = 0;                         ///< of the cloud above the table
};

/// The block seen in `cloud` (any frame with z up): the points higher than `table_z + min_height`,
/// their horizontal principal axes and their ranges along them. Refused naming the problem when
/// too few points are above the table or they are not finite.
inline BlockModel perceive_block(const Eigen::Ref<const Points3>& cloud, double table_z, double min_height = 0.002) {
  std::vector<Eigen::Index> above;
  for (Eigen::Index i = 0; i < cloud.cols(); ++i) {
    if (!cloud.col(i).allFinite()) throw Error("the block's cloud has a non-finite point (" + std::to_string(i) + ")");
    if (cloud(2, i) > table_z + min_height) above.push_back(i);
  }
  if (above.size() < 10) throw Error("the block is not seen: " + std::to_string(above.size()) + " points above the table");
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto i : above) mean += cloud.col(i).head<2>();
  mean /= static_cast<double>(above.size());
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double top = table_z;
  for (const auto i : above) {
    const Eigen::Vector2d d = cloud.col(i).head<2>() - mean;
    covariance += d * d.transpose();
    top = std::max(top, cloud(2, i));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  const Eigen::Vector2d major = eigen.eigenvectors().col(1), minor(-major.y(), major.x());
  double lo_major = HUGE_VAL, hi_major = -HUGE_VAL, lo_minor = HUGE_VAL, hi_minor = -HUGE_VAL;
  for (const auto i : above) {
    const Eigen::Vector2d d = cloud.col(i).head<2>() - mean;
    lo_major = std::min(lo_major, d.dot(major)), hi_major = std::max(hi_major, d.dot(major));
    lo_minor = std::min(lo_minor, d.dot(minor)), hi_minor = std::max(hi_minor, d.dot(minor));
  }
  BlockModel b;
  const Eigen::Vector2d middle = mean + 0.5 * (lo_major + hi_major) * major + 0.5 * (lo_minor + hi_minor) * minor;
  b.centre = Vector3(middle.x(), middle.y(), table_z);
  b.long_axis = Vector3(major.x(), major.y(), 0);
  b.length = hi_major - lo_major;
  b.width = hi_minor - lo_minor;
  b.height = top - table_z;
  b.points = static_cast<int>(above.size());
  return b;
}

}  // namespace tooluse::perception
