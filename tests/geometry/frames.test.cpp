#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/frames.hpp"

using Eigen::Vector3d;

TEST_CASE("rotation_from_axes is a right-handed rotation with the exact axis and the hint's side", "[geometry][frames]") {
  const int exact = GENERATE(0, 1, 2);
  const int hinted = GENERATE(0, 1, 2);
  if (exact == hinted) return;
  const Vector3d axis(0.3, -1.2, 0.5), hint(1.0, 0.4, 2.0);
  const Eigen::Matrix3d R = tooluse::rotation_from_axes(exact, axis, hinted, hint);
  CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(std::abs(R.determinant() - 1.0) < 1e-12);
  CHECK((R.col(exact) - axis.normalized()).norm() < 1e-12);
  // the hinted column is the hint with its part along the axis removed, scaled to unit length
  const Vector3d a = axis.normalized();
  CHECK((R.col(hinted) - (hint - hint.dot(a) * a).normalized()).norm() < 1e-12);
}

TEST_CASE("rotation_from_axes matches the cross-product construction and survives a parallel hint", "[geometry][frames]") {
  // x exact, z hinted: the frame Eigen builds from x and the cross products
  const Vector3d x = Vector3d(1, 1, 0).normalized(), z_hint = Vector3d::UnitZ();
  const Eigen::Matrix3d R = tooluse::rotation_from_axes(0, x, 2, z_hint);
  Eigen::Matrix3d expected;
  expected << x, z_hint.cross(x), z_hint;
  CHECK((R - expected).norm() < 1e-12);
  const Eigen::Matrix3d parallel = tooluse::rotation_from_axes(2, Vector3d::UnitZ(), 0, Vector3d(0, 0, 3));
  CHECK(std::abs(parallel.determinant() - 1.0) < 1e-12);
  CHECK((parallel.col(2) - Vector3d::UnitZ()).norm() < 1e-12);
  CHECK_THROWS_AS(tooluse::rotation_from_axes(1, Vector3d::Zero(), 2, z_hint), tooluse::Error);
  CHECK_THROWS_AS(tooluse::rotation_from_axes(1, x, 1, z_hint), tooluse::Error);
}
