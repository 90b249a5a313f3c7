// A block on a table from a depth camera's cloud, against the box it was scanned from.
#include "tooluse/perception/block.hpp"

#include <catch2/catch.hpp>
#include <numbers>

#include "tooluse/geometry/primitives.hpp"
#include "tooluse/geometry/scanner.hpp"

using namespace tooluse;

TEST_CASE("a block's centre, long axis and extent come from its scan", "[perception][block]") {
  const double table_z = 0.72;
  const double yaw = GENERATE(0.0, 30.0, 55.0, 90.0, 125.0) * std::numbers::pi / 180;
  INFO("yaw " << yaw);
  const Eigen::Vector3d size(0.128, 0.096, 0.032), centre(0.78, -0.2, table_z);
  Eigen::Affine3d pose = Eigen::Affine3d::Identity();
  pose.translate(centre + Eigen::Vector3d(0, 0, 0.5 * size.z()));
  pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const TriangleMesh box = transformed(make_box(size), pose);
  const Points3 cloud = scan_mesh(box, ScanPlan{}.head(Eigen::Vector3d(0.02, 0, 1.44), centre), DepthCamera{}, 3).points;
  const perception::BlockModel b = perception::perceive_block(cloud, table_z);
  const Eigen::Vector3d truth_axis(std::cos(yaw), std::sin(yaw), 0);
  CHECK(std::abs(b.long_axis.dot(truth_axis)) > std::cos(3.0 * std::numbers::pi / 180));
  CHECK((b.centre - centre).norm() < 0.006);
  CHECK(b.length == Approx(size.x()).margin(0.008));
  CHECK(b.width == Approx(size.y()).margin(0.008));
  CHECK(b.height == Approx(size.z()).margin(0.003));
  CHECK(b.centre.z() == table_z);
}

TEST_CASE("a block that is not seen is refused naming the problem", "[perception][block][errors]") {
  Points3 flat(3, 20);
  flat.setZero();
  CHECK_THROWS_WITH(perception::perceive_block(flat, 0.0), Catch::Contains("not seen: 0 points above the table"));
  flat(0, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(perception::perceive_block(flat, 0.0), Catch::Contains("non-finite point (3)"));
}
