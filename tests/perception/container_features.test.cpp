// Container perception against the procedural kitchen's ground truth: opening axis, rim centre
// and radius, edge points and depth, on complete clouds, single-view scans, moved and upside-down
// clouds; refusal of clouds that hold nothing.
#include "tooluse/perception/container.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/perception/pipeline.hpp"

#undef CHECK  // glog's, defined through Ceres; these tests use Catch's
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>
#include <numbers>

#include "perception_support.hpp"

namespace p = tooluse::perception;
using Eigen::Vector3d;

namespace {
struct Errors {
  double axis_deg = 0, centre = 0, radius = 0, edge = 0, depth_ratio = 0;
};

/// Errors of `m` against `c`'s truth moved by T; edge points for queries around the container.
Errors measure(const p::ContainerModel& m, const tooluse::ProceduralContainer& c, const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity()) {
  Errors e;
  const Vector3d axis = T.linear() * c.truth.opening_axis;
  e.axis_deg = std::atan2(m.rim.normal.cross(axis).norm(), m.rim.normal.dot(axis)) * 180 / std::numbers::pi;
  e.centre = (m.rim.centre - T * c.truth.rim_centre).norm();
  e.radius = std::abs(m.rim.radius() - c.truth.rim_radius);
  e.depth_ratio = std::abs(m.depth - c.truth.depth) / c.truth.depth;
  for (int k = 0; k < 8; ++k) {  // queries outside and above the rim, all around
    const double a = 2 * std::numbers::pi * k / 8 + 0.3;
    const Vector3d q_local = c.truth.rim_centre + Vector3d(0.3 * std::cos(a), 0.3 * std::sin(a), 0.05);
    const Vector3d truth_local = c.truth.rim_centre + c.truth.rim_radius * Vector3d(std::cos(a), std::sin(a), 0);
    e.edge = std::max(e.edge, (p::edge_point(m, T * q_local) - T * truth_local).norm());
  }
  return e;
}
void print_row(const std::string& name, const Errors& e) {
  std::printf("| %-16s | %5.1f | %5.1f | %5.1f | %5.1f | %5.1f %% |\n", name.c_str(), e.axis_deg, 1000 * e.centre, 1000 * e.radius,
              1000 * e.edge, 100 * e.depth_ratio);
}
}  // namespace

TEST_CASE("containers: complete clouds give rim, edge points and depth close to the truth", "[perception][container]") {
  std::printf("\ncomplete clouds (8000 points): axis in degrees, centre/radius/worst edge point in mm, depth error\n"
              "| container | axis | centre | radius | edge | depth |\n|---|---|---|---|---|---|\n");
  for (const auto& name : tooluse::kitchen_container_names()) {
    const auto c = tooluse::kitchen_container(name);
    const auto r = p::perceive_container(test_support::complete_cloud(c.object, 8000, 9).points);
    const Errors e = measure(r.model, c);
    print_row(name, e);
    INFO(name);
    CHECK(e.axis_deg < 2.0);
    CHECK(e.centre < 0.003);
    CHECK(e.radius < 0.003);
    CHECK(e.edge < 0.004);
    CHECK(e.depth_ratio < 0.05);
  }
}

TEST_CASE("containers: single-view scans from the robot's side", "[perception][container][scan]") {
  std::printf("\nsingle-view scans (0.7 m, 50 degrees above the table)\n"
              "| container | axis | centre | radius | edge | depth |\n|---|---|---|---|---|---|\n");
  for (const auto& name : tooluse::kitchen_container_names()) {
    const auto c = tooluse::kitchen_container(name);
    const auto cloud = test_support::scanned_cloud(c.object, Vector3d(-0.64, 0.0, 0.77), 3, 0.7);
    const auto r = p::perceive_container(cloud.points);
    const Errors e = measure(r.model, c);
    print_row(name, e);
    INFO(name);
    CHECK(e.axis_deg < 5.0);
    CHECK(e.centre < 0.008);
    CHECK(e.edge < 0.010);
    const bool bound = std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) { return w.find("lower bound") != std::string::npos; });
    CHECK(r.model.depth_is_lower_bound == bound);
    if (!bound) {
      CHECK(e.depth_ratio < 0.05);
    } else {  // the bottom is hidden behind the near wall or a narrow neck: said so, and a lower bound
      CHECK(r.model.depth < c.truth.depth + 0.002);  // a bound from single noisy points, the rim's among them
      CHECK(r.model.depth_confidence < 0.2);
      // and the outside seen bounds it from above: down to the table, past the inner bottom
      CHECK(p::depth_bound(r.model) > c.truth.depth);
    }
  }
}

TEST_CASE("containers: a plate's shallow bottom is read through the camera's noise at the head's range", "[perception][container][scan]") {
  // 15 mm deep, seen from 1.2 m: the scanner's depth noise there (about 2 mm along the ray) is the
  // size of the 15 % tolerance, and the highest point of a cell sits two of its sigmas high.
  tooluse::LabelledObject plate{"plate", {{"plate", tooluse::make_vessel({{0, 0}, {0.08, 0}, {0.11, 0.012}, {0.125, 0.015}}, 0.004, 64)}}};
  const double true_depth = 0.015;
  p::PerceptionOptions options;
  options.container.opening_within = {Vector3d::UnitZ(), 30.0 * std::numbers::pi / 180};
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const auto cloud = test_support::scanned_cloud(plate, Vector3d(-0.7, 0.1 * static_cast<double>(seed), 0.9), seed, 1.2);
    const auto r = p::perceive_container(cloud.points, options);
    INFO("seed " << seed << ": depth " << r.model.depth);
    REQUIRE_FALSE(r.model.depth_is_lower_bound);
    CHECK(std::abs(r.model.depth - true_depth) < 0.08 * true_depth);
    CHECK(std::abs(r.model.rim.centre.z() - true_depth) < 0.002);
  }
}

TEST_CASE("containers: a tall bucket's far wall seen past its near one is no bottom", "[perception][container][scan]") {
  // 30 cm deep, 22 cm across: from 50 degrees above, the near wall's shadow (25 cm) covers the floor.
  tooluse::LabelledObject bucket{"bucket", {{"bucket", tooluse::make_vessel({{0, 0}, {0.095, 0}, {0.11, 0.3}}, 0.004, 64)}}};
  p::PerceptionOptions options;
  options.container.opening_within = {Vector3d::UnitZ(), 30.0 * std::numbers::pi / 180};
  const auto cloud = test_support::scanned_cloud(bucket, Vector3d(-0.64, 0.0, 0.77), 2, 1.0);
  const auto r = p::perceive_container(cloud.points, options);
  INFO("depth " << r.model.depth);
  CHECK(r.model.depth_is_lower_bound);
  CHECK(r.model.depth < 1.05 * 0.3);  // a bound from the lowest single points seen, noise and all
  CHECK(p::depth_bound(r.model) > 0.3);
}

TEST_CASE("containers: moved and upside-down clouds give the moved rim", "[perception][container]") {
  const auto c = tooluse::kitchen_container("bowl");
  const auto cloud = test_support::complete_cloud(c.object, 8000, 5);
  for (const Eigen::Isometry3d& T :
       {Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.1, 1.0) * Eigen::AngleAxisd(std::numbers::pi, Vector3d::UnitY())),
        Eigen::Isometry3d(Eigen::Translation3d(-3.0, 0.5, 0.0) * Eigen::AngleAxisd(1.1, Vector3d(0.3, 1, -0.4).normalized()))}) {
    const auto r = p::perceive_container(test_support::transformed(cloud, T).points);
    const Errors e = measure(r.model, c, T);
    CHECK(e.axis_deg < 2.0);
    CHECK(e.centre < 0.003);
    CHECK(e.edge < 0.004);
    CHECK(e.depth_ratio < 0.05);
  }
}

TEST_CASE("containers: the rim height comes from the data, a superparaboloid is fitted for reference", "[perception][container]") {
  const auto c = tooluse::kitchen_container("bowl");
  const auto r = p::perceive_container(test_support::complete_cloud(c.object, 8000, 5).points);
  REQUIRE(r.model.shape.has_value());
  CHECK(r.model.shape->model.kind == tooluse::superquadric::ModelKind::superparaboloid);
  CHECK(std::abs(r.model.rim.centre.z() - c.truth.rim_centre.z()) < 0.002);
}

TEST_CASE("containers: a cone of directions keeps the opening facing where it may face", "[perception][container]") {
  // A trough lying along x, open towards +y: with no prior its opening is +y; told the opening
  // faces within 30 degrees of z, the best it can do is at that cone's edge, never sideways.
  std::vector<Vector3d> points;
  for (int i = 0; i < 60; ++i)
    for (int k = 0; k <= 40; ++k) {
      const double t = std::numbers::pi * k / 40;
      points.emplace_back(-0.1 + 0.2 * i / 59.0, -0.05 * std::sin(t), 0.05 * std::cos(t));
    }
  for (double x : {-0.1, 0.1})  // its two end walls, half discs
    for (double y = -0.05; y <= 0; y += 0.003)
      for (double z = -0.05; z <= 0.05; z += 0.003)
        if (std::hypot(y, z) < 0.05) points.emplace_back(x, y, z);
  tooluse::Points3 trough(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) trough.col(static_cast<Eigen::Index>(i)) = points[i];
  const auto free = p::deepest_opening(trough, p::cube_directions(), 0.005);
  CHECK(free.up.dot(Vector3d::UnitY()) > std::cos(5.0 * std::numbers::pi / 180));
  const p::DirectionCone up_cone{Vector3d::UnitZ(), 30.0 * std::numbers::pi / 180};
  const auto held = p::deepest_opening(trough, p::cube_directions(), 0.005, up_cone);
  CHECK(held.up.dot(Vector3d::UnitZ()) >= std::cos(30.0 * std::numbers::pi / 180) - 1e-9);
  CHECK(held.up.dot(Vector3d::UnitY()) > 0.3);  // tipped as far towards the opening as allowed
  CHECK(held.volume < free.volume);
  CHECK_THROWS_WITH(p::deepest_opening(trough, p::cube_directions(), 0.005, {Vector3d(0, 0, 2), 0.5}), Catch::Contains("unit axis"));

  // A jug whose scan is closed 1.5 cm under its rim (as a reconstructed scan of a narrow, deep
  // jug is), seen from the robot's side: told it stands upright, its rim is found at the top.
  const double radius = 0.06, height = 0.24;
  const tooluse::TriangleMesh jug = tooluse::make_revolved(
      {{0, 0}, {radius, 0}, {radius, height}, {radius - 0.005, height}, {radius - 0.005, height - 0.015}, {0, height - 0.015}}, 64);
  const tooluse::LabelledObject object{"jug", {{"body", jug}}};
  const auto cloud = test_support::scanned_cloud(object, Vector3d(-0.64, 0.0, 0.77), 3, 0.7);
  p::PerceptionOptions upright;
  upright.container.opening_within = up_cone;
  const auto r = p::perceive_container(cloud.points, upright);
  const double tilt = std::acos(std::clamp(r.model.rim.normal.z(), -1.0, 1.0)) * 180 / std::numbers::pi;
  std::printf("\nclosed jug, upright prior: rim tilt %.1f deg, centre %.1f mm off, rim height %.1f mm off, radius %.1f mm off\n", tilt,
              1000 * r.model.rim.centre.head<2>().norm(), 1000 * (r.model.rim.centre.z() - height),
              1000 * (r.model.rim.radius() - (radius - 0.0025)));
  CHECK(tilt < 5.0);
  CHECK(std::abs(r.model.rim.centre.z() - height) < 0.005);
  CHECK(r.model.rim.centre.head<2>().norm() < 0.008);
  CHECK(std::abs(r.model.rim.radius() - (radius - 0.0025)) < 0.008);
}

TEST_CASE("containers: clouds that hold nothing are refused with a reason", "[perception][container][errors]") {
  using Catch::Contains;
  const auto plate = tooluse::sample_surface(tooluse::make_box({0.2, 0.2, 0.004}), 4000, 1);
  CHECK_THROWS_WITH(p::perceive_container(plate), Contains("holds nothing"));
  const auto ball = tooluse::sample_surface(tooluse::make_revolved({{0, -0.05}, {0.035, -0.035}, {0.05, 0}, {0.035, 0.035}, {0, 0.05}}, 32), 4000, 1);
  CHECK_THROWS_WITH(p::perceive_container(ball), Contains("holds nothing"));
  CHECK_THROWS_WITH(p::perceive_container(tooluse::Points3(3, 0)), Contains("empty"));
  CHECK_THROWS_WITH(p::edge_point(p::perceive_container(test_support::complete_cloud(tooluse::kitchen_container("mug").object, 4000, 1).points).model,
                                  Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0)),
                    Contains("finite"));
}

TEST_CASE("containers: the contents' level is the surface seen through the aperture", "[perception][container][contents]") {
  // A flat layer of contents `fill` above the bundled bowl's inner bottom (inner wall: radius
  // 0.05 at the bottom to 0.08 at the rim, 0.06 up), seen from where the robot's head sees it.
  const auto c = tooluse::kitchen_container("bowl");
  const tooluse::TriangleMesh bowl = c.object.mesh();
  const Vector3d eye = c.truth.rim_centre + Vector3d(-0.55, 0.2, 0.75);
  const auto view = tooluse::look_at(eye, c.truth.rim_centre);
  const p::ContainerModel empty = p::perceive_container(tooluse::scan_mesh(bowl, view, tooluse::DepthCamera{}, 1).points).model;
  const double bottom = c.truth.rim_centre.z() - c.truth.depth;
  for (double fill : {0.0, 0.015, 0.03, 0.045}) {
    INFO("fill " << fill);
    tooluse::TriangleMesh seen = bowl;
    if (fill > 0) {
      const double r = 0.05 + 0.03 * fill / 0.06 - 0.002;
      seen = tooluse::merged(bowl, tooluse::make_revolved({{0, bottom + fill}, {r, bottom + fill}}, 48));
    }
    const auto level = p::contents_depth(empty, tooluse::scan_mesh(seen, view, tooluse::DepthCamera{}, 2).points);
    REQUIRE(level.has_value());
    CHECK(std::abs(*level - (c.truth.depth - fill)) < 0.004);
  }
  // heaped above the rim: negative
  const auto heap = tooluse::merged(bowl, tooluse::make_revolved({{0, c.truth.rim_centre.z() + 0.01}, {0.07, c.truth.rim_centre.z() + 0.01}}, 48));
  const auto above = p::contents_depth(empty, tooluse::scan_mesh(heap, view, tooluse::DepthCamera{}, 3).points);
  REQUIRE(above.has_value());
  CHECK(std::abs(*above + 0.01) < 0.004);
  // through a jar's narrow neck the head's slant shows the contents off the middle only: a patch
  // 2.3-2.9 cm off its axis, 5 cm down
  const tooluse::TriangleMesh jar = tooluse::make_vessel({{0, 0}, {0.048, 0}, {0.048, 0.07}, {0.035, 0.085}, {0.035, 0.118}}, 0.003, 64);
  const Vector3d mouth(0, 0, 0.118);
  const auto slant = tooluse::look_at(mouth + Vector3d(-0.55, 0.2, 0.75), mouth);
  const p::ContainerModel neck = p::perceive_container(tooluse::scan_mesh(jar, slant, tooluse::DepthCamera{}, 1).points).model;
  REQUIRE(std::min(neck.rim.a, neck.rim.b) == Approx(0.035).margin(0.004));
  tooluse::Points3 patch(3, 44);
  for (int k = 0; k < 44; ++k) patch.col(k) = Vector3d(0.023 + 0.002 * (k % 4), -0.01 + 0.002 * (k / 4), 0.068);
  CHECK_FALSE(p::contents_depth(neck, patch, 0.6, 10, 0.6).has_value());  // the middle alone sees nothing
  const auto low = p::contents_depth(neck, patch);
  REQUIRE(low.has_value());
  CHECK(std::abs(*low - 0.05) < 0.004);
  // nothing seen through the aperture, and bad input
  const tooluse::Points3 beside = empty.points.colwise() + Vector3d(1.0, 0, 0);
  CHECK_FALSE(p::contents_depth(empty, beside).has_value());
  tooluse::Points3 bad = empty.points;
  bad(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(p::contents_depth(empty, bad), Catch::Contains("non-finite"));
}
