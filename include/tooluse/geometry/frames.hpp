#pragma once
// Right-handed rotations from one axis given exactly and another given roughly: the tool's, the
// grasp's and the camera's frames are all built this way.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tooluse/core/error.hpp"

namespace tooluse {

/// The rotation whose column `exact` is `axis` (normalised) and whose column `hinted` is the unit
/// part of `hint` orthogonal to it (any orthogonal direction when `hint` is parallel to `axis`);
/// the third column completes a right-handed frame.
inline Eigen::Matrix3d rotation_from_axes(int exact, const Eigen::Vector3d& axis, int hinted, const Eigen::Vector3d& hint) {
  if (exact < 0 || exact > 2 || hinted < 0 || hinted > 2 || exact == hinted) throw Error("rotation_from_axes needs two different columns in 0..2");
  if (!(axis.norm() > 0.0) || !axis.allFinite()) throw Error("rotation_from_axes: the exact axis is zero or not finite");
  const Eigen::Vector3d a = axis.normalized();
  Eigen::Vector3d b = hint - hint.dot(a) * a;
  if (!(b.norm() >= 1e-9)) b = a.unitOrthogonal();
  b.normalize();
  const int third = 3 - exact - hinted;
  Eigen::Matrix3d R;
  R.col(exact) = a;
  R.col(hinted) = b;
  // (exact, hinted, third) in cyclic order: third = exact x hinted; otherwise hinted x exact
  R.col(third) = hinted == (exact + 1) % 3 ? a.cross(b) : b.cross(a);
  return R;
}

}  // namespace tooluse
