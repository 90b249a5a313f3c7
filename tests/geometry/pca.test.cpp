#include "tooluse/geometry/pca.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "tooluse/core/random.hpp"

TEST_CASE("principal axes of an anisotropic Gaussian cloud follow its rotation", "[geometry][pca]") {
  tooluse::Rng rng(3);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  tooluse::Points3 points(3, 20000);
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    // skewed along the first two axes so that the sign convention has something to follow
    const double u = rng.normal(), v = rng.normal();
    points.col(i) = R * Eigen::Vector3d(3.0 * u + 0.8 * u * u, 1.5 * v + 0.3 * v * v, 0.5 * rng.normal()) +
                    Eigen::Vector3d(1, 2, 3);
  }
  const auto axes = tooluse::principal_axes(points);
  CHECK(axes.variances(0) > axes.variances(1));
  CHECK(axes.variances(1) > axes.variances(2));
  CHECK(std::abs(axes.axes.col(0).dot(R.col(0))) > 0.99);
  CHECK(std::abs(axes.axes.col(2).dot(R.col(2))) > 0.99);
  CHECK(axes.axes.determinant() == Approx(1.0));
  // The same cloud rotated gives the rotated axes (signs included).
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, 0.4, -1).normalized()).toRotationMatrix();
  const auto turned = tooluse::principal_axes(Q * points);
  for (int k = 0; k < 3; ++k) CHECK((turned.axes.col(k) - Q * axes.axes.col(k)).norm() < 1e-9);
}

TEST_CASE("principal axes reject empty and non-finite clouds", "[geometry][pca]") {
  CHECK_THROWS_WITH(tooluse::principal_axes(tooluse::Points3(3, 0)), Catch::Contains("empty"));
  tooluse::Points3 bad = tooluse::Points3::Ones(3, 4);
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(tooluse::principal_axes(bad), Catch::Contains("non-finite") && Catch::Contains("point 2"));
}
