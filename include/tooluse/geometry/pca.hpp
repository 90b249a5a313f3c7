#pragma once
// Principal axes of a point set, with a sign convention that follows the data (third moment),
// so that the axes of a rotated cloud are the rotated axes.
#include <Eigen/Eigenvalues>

#include "tooluse/geometry/points.hpp"

namespace tooluse {

struct PrincipalAxes {
  Vector3 centroid = Vector3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns, largest variance first, right-handed
  Vector3 variances = Vector3::Zero();                  ///< matching the columns
};

inline PrincipalAxes principal_axes(const Eigen::Ref<const Points3>& points) {
  require_finite_points(points, "point set for PCA");
  PrincipalAxes out;
  const double n = static_cast<double>(points.cols());
  out.centroid = points.rowwise().sum() / n;
  const Points3 centred = points.colwise() - out.centroid;
  const Eigen::Matrix3d covariance = centred * centred.transpose() / n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  for (int k = 0; k < 3; ++k) {  // Eigen sorts ascending; we want descending
    out.axes.col(k) = solver.eigenvectors().col(2 - k);
    out.variances(k) = std::max(0.0, solver.eigenvalues()(2 - k));
  }
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd projection = out.axes.col(k).transpose() * centred;
    if (projection.array().cube().sum() < 0.0) out.axes.col(k) = -out.axes.col(k);
  }
  out.axes.col(2) = out.axes.col(0).cross(out.axes.col(1));
  return out;
}

}  // namespace tooluse
