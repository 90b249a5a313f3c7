// Varied scenes: where and how the container stands, drawn from the seed, and what the camera
// saw beyond a rim point.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "tooluse/episode/scan.hpp"
#include "tooluse/geometry/primitives.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/skills/scrape.hpp"

using namespace tooluse;

TEST_CASE("a container turned about the vertical stands with its footprint's centre at the place and its lowest point on the table",
          "[episode][scene]") {
  // a 30 x 10 x 5 cm box off its frame's origin, as a pan's handle puts the mesh's origin off its footprint
  Eigen::Affine3d off = Eigen::Affine3d::Identity();
  off.translation() = Vector3(0.10, 0.02, 0.3);
  const TriangleMesh box = transformed(make_box(Vector3(0.30, 0.10, 0.05)), off);
  const Eigen::Vector3d place(0.6, -0.2, 0.7);
  for (const double yaw : {0.0, 0.5, std::numbers::pi / 2, -2.0}) {
    const Eigen::Isometry3d world_T_mesh = episode::standing_at(box, place, yaw);
    const Eigen::Matrix3Xd v = world_T_mesh * box.vertices;
    const Eigen::Vector3d lo = v.rowwise().minCoeff(), hi = v.rowwise().maxCoeff();
    CHECK(0.5 * (lo.x() + hi.x()) == Approx(place.x()).margin(1e-12));
    CHECK(0.5 * (lo.y() + hi.y()) == Approx(place.y()).margin(1e-12));
    CHECK(lo.z() == Approx(place.z()).margin(1e-12));
    // the box's long side turned by yaw: its footprint is the turned rectangle's bounding box
    CHECK(hi.x() - lo.x() == Approx(0.30 * std::abs(std::cos(yaw)) + 0.10 * std::abs(std::sin(yaw))).margin(1e-12));
    const Eigen::Vector3d long_side = world_T_mesh.linear() * Eigen::Vector3d::UnitX();
    CHECK(std::atan2(long_side.y(), long_side.x()) == Approx(yaw).margin(1e-12));
  }
}

TEST_CASE("the scene drawn from the seed stays within its spreads, and the same seed draws the same scene", "[episode][scene][determinism]") {
  episode::EpisodeOptions o;
  const episode::ContainerPlacement fixed = episode::container_placement(o);
  CHECK(fixed.offset == o.container_offset);  // no spread: the options' own place, never a draw
  CHECK(fixed.yaw == 0);
  o.container_yaw = 0.3;
  o.container_yaw_spread = 1.0;
  o.container_offset_spread = {0.05, 0.10};
  double yaw_lo = 1e9, yaw_hi = -1e9;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    o.seed = seed;
    const episode::ContainerPlacement p = episode::container_placement(o), again = episode::container_placement(o);
    CHECK(p.yaw == again.yaw);
    CHECK(p.offset == again.offset);
    CHECK(std::abs(p.yaw - 0.3) <= 1.0);
    CHECK(std::abs(p.offset.x() - o.container_offset.x()) <= 0.05);
    CHECK(std::abs(p.offset.y() - o.container_offset.y()) <= 0.10);
    CHECK(p.offset.z() == o.container_offset.z());
    yaw_lo = std::min(yaw_lo, p.yaw), yaw_hi = std::max(yaw_hi, p.yaw);
  }
  CHECK(yaw_hi - yaw_lo > 1.8);  // the draws cover the spread, not one corner of it
}

TEST_CASE("points the camera saw beyond a rim point mark a handle there, and nowhere else", "[perception][scene]") {
  perception::ContainerModel pan;
  pan.rim.centre = Vector3(0, 0, 0.05);
  pan.rim.normal = Vector3::UnitZ();
  pan.rim.major_direction = Vector3::UnitX();
  pan.rim.a = pan.rim.b = 0.12;
  // the rim itself, its wall 5 mm out, and a handle 2 cm wide leaving the rim along +x
  std::vector<Vector3> seen;
  for (int k = 0; k < 360; ++k) {
    const double t = 2 * std::numbers::pi * k / 360;
    for (const double r : {0.12, 0.125}) seen.emplace_back(r * std::cos(t), r * std::sin(t), 0.05 - 0.01 * (r - 0.12) / 0.005);
  }
  for (double x = 0.12; x < 0.30; x += 0.004)
    for (double y = -0.01; y <= 0.01; y += 0.004) seen.emplace_back(x, y, 0.055);
  pan.points.resize(3, static_cast<Eigen::Index>(seen.size()));
  for (std::size_t i = 0; i < seen.size(); ++i) pan.points.col(static_cast<Eigen::Index>(i)) = seen[i];
  CHECK(perception::points_beyond_rim(pan, pan.rim.at(0.0)) > 50);
  for (const double t : {std::numbers::pi / 3, std::numbers::pi / 2, std::numbers::pi, -std::numbers::pi / 2})
    CHECK(perception::points_beyond_rim(pan, pan.rim.at(t)) == 0);
  // the scrape's rim points: the nearest to the heel, turned about the rim's axis
  const Vector3 heel(0.5, 0, 0.3);
  CHECK((skills::scrape_edge(pan.rim, heel, 0) - Vector3(0.12, 0, 0.05)).norm() < 1e-6);
  CHECK((skills::scrape_edge(pan.rim, heel, std::numbers::pi / 2) - Vector3(0, 0.12, 0.05)).norm() < 1e-6);
  const auto turns = skills::scrape_edge_turns();
  CHECK(turns.size() == 11);  // ±30° … ±150°, 180°
  CHECK(turns.front() == Approx(std::numbers::pi / 6));
  CHECK(turns.back() == Approx(std::numbers::pi));
}
