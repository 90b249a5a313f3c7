#pragma once
// Outward unit normals of any superquadric shape (deformed ones included): the normalised
// gradient of the shape's level function, differentiated with Eigen's forward-mode AutoDiff.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "tooluse/superquadric/shapes.hpp"

namespace tooluse::superquadric {

/// Outward unit normal at (or near) the shape-frame point p.
template <class Shape>
Eigen::Vector3d outward_normal(const Shape& shape, const Eigen::Vector3d& p) {
  using AD = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  const auto typed = shape.template cast<AD>();
  const Vec3<AD> q(AD(p.x(), 3, 0), AD(p.y(), 3, 1), AD(p.z(), 3, 2));
  const Eigen::Vector3d gradient = typed.level(q).derivatives();
  const double norm = gradient.norm();
  return norm > 0.0 ? Eigen::Vector3d(gradient / norm) : Eigen::Vector3d::Zero();
}

/// World-frame version for posed shapes.
template <class Shape>
Eigen::Vector3d outward_normal(const Posed<Shape>& posed, const Eigen::Vector3d& world_p) {
  return posed.world_T_shape.linear() * outward_normal(posed.shape, posed.shape_p(world_p));
}

}  // namespace tooluse::superquadric
