#pragma once
// Point sets as 3xN matrices: contiguous, column per point, cheap to view with Eigen::Ref.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "tooluse/core/error.hpp"

namespace tooluse {

using Points3 = Eigen::Matrix3Xd;
using Vector3 = Eigen::Vector3d;

/// The cell of a regular grid of spacing `cell` that holds p (a key for hashing points by cell).
inline std::array<long, 3> grid_cell(const Vector3& p, double cell) {
  return {std::lround(std::floor(p.x() / cell)), std::lround(std::floor(p.y() / cell)), std::lround(std::floor(p.z() / cell))};
}

/// Copies a std::vector of points into a 3xN matrix.
inline Points3 to_points(const std::vector<Vector3>& points) {
  Points3 out(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = points[i];
  return out;
}

/// The point sets one after the other.
inline Points3 concatenate(const std::vector<Points3>& sets) {
  Eigen::Index total = 0;
  for (const auto& p : sets) total += p.cols();
  Points3 out(3, total);
  Eigen::Index at = 0;
  for (const auto& p : sets) {
    out.middleCols(at, p.cols()) = p;
    at += p.cols();
  }
  return out;
}

/// Throws tooluse::Error naming `what` when the cloud is empty or holds a NaN or infinity.
inline void require_finite_points(const Eigen::Ref<const Points3>& points, const char* what) {
  if (points.cols() == 0) throw Error(std::string(what) + " is empty");
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if (!points.col(i).allFinite()) {
      throw Error(std::string(what) + " has a non-finite coordinate at point " + std::to_string(i));
    }
  }
}

}  // namespace tooluse
