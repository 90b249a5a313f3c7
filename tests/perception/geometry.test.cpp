// The pieces under perception: primitives are closed and outward (signed volume against closed
// forms), the depth scanner sees what a camera sees, the cavity measure holds what a bowl holds,
// the Rand index scores partitions, slicing cuts where the profile changes.
#include <catch2/catch.hpp>
#include <numbers>

#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/perception/cavity.hpp"
#include "tooluse/perception/rand_index.hpp"
#include "tooluse/perception/slicing.hpp"

using namespace tooluse;
using Eigen::Vector3d;

namespace {
double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f)
    v += m.vertices.col(m.faces(0, f)).dot(m.vertices.col(m.faces(1, f)).cross(m.vertices.col(m.faces(2, f)))) / 6.0;
  return v;
}
}  // namespace

TEST_CASE("primitives are closed, wound outwards, with the volumes of their solids", "[geometry]") {
  CHECK(signed_volume(make_box({0.1, 0.2, 0.3})) == Approx(0.006).epsilon(1e-12));
  CHECK(signed_volume(make_prism({{0, 0}, {0.1, 0}, {0, 0.1}}, 0.02)) == Approx(0.5 * 0.01 * 0.02).epsilon(1e-12));
  const double R = 0.03, r = 0.005;
  CHECK(signed_volume(make_tube_arc(R, r, 0, std::numbers::pi, 64, 32)) == Approx(std::numbers::pi * r * r * std::numbers::pi * R).epsilon(0.015));  // 32-gon section
  // a vessel: outer solid minus the cavity (cylinders here)
  const double inner = 0.04, depth = 0.09, wall = 0.004;
  const double expected = std::numbers::pi * std::pow(inner + wall, 2) * (depth + wall) - std::numbers::pi * inner * inner * depth;
  CHECK(signed_volume(make_vessel({{0, 0}, {inner, 0}, {inner, depth}}, wall, 256)) == Approx(expected).epsilon(0.01));
  const double a = 0.03, b = 0.02, c = 0.012, t = 0.0015;  // half ellipsoid shell, about the difference of two halves
  const double shell = 2.0 / 3.0 * std::numbers::pi * (a * b * c - (a - t) * (b - t * b / a) * (c - t));
  CHECK(signed_volume(make_shell(a, b, c, t, 48, 96)) == Approx(shell).epsilon(0.05));
  for (const auto& n : kitchen_tool_names()) CHECK(signed_volume(kitchen_tool(n).object.mesh()) > 0);
  for (const auto& n : kitchen_container_names()) CHECK(signed_volume(kitchen_container(n).object.mesh()) > 0);
  CHECK_THROWS_WITH(kitchen_tool("fork"), Catch::Contains("known: spatula_flat"));
  CHECK_THROWS_WITH(make_prism({{0, 0}, {0, 0.1}, {0.1, 0}}, 0.01), Catch::Contains("counter-clockwise"));
}

TEST_CASE("the depth scanner sees the near side, at the right depth, with its noise", "[geometry][scanner]") {
  const TriangleMesh box = make_box({0.2, 0.2, 0.2});
  DepthCamera camera;
  camera.noise_constant = 0.001;
  camera.noise_quadratic = 0;
  const Scan scan = scan_mesh(box, look_at({0, 0, 1.0}, {0, 0, 0}, Vector3d::UnitX()), camera, 3);
  REQUIRE(scan.points.cols() > 1000);
  // Looking straight down, only the top face (z = 0.1) is visible.
  const Eigen::ArrayXd z = scan.points.row(2).transpose().array();
  CHECK(z.mean() == Approx(0.1).margin(2e-4));
  const double sd = std::sqrt((z - z.mean()).square().mean());
  CHECK(sd == Approx(0.001).epsilon(0.1));
  CHECK((scan.points.row(0).array().abs() <= 0.1 + 0.005).all());
  // Bit-identical for a seed, different for another.
  CHECK(scan_mesh(box, look_at({0, 0, 1.0}, {0, 0, 0}, Vector3d::UnitX()), camera, 3).points == scan.points);
  CHECK(scan_mesh(box, look_at({0, 0, 1.0}, {0, 0, 0}, Vector3d::UnitX()), camera, 4).points != scan.points);
  // Projection: a point on the top face's corner ray appears where the pinhole model puts it.
  const double f = camera.focal();
  CHECK(scan.points.cols() == Approx(std::pow(0.2 * f / 0.9, 2)).epsilon(0.05));  // pixels covered by the face
  CHECK_THROWS_WITH(scan_mesh(TriangleMesh{}, Eigen::Isometry3d::Identity()), Catch::Contains("without faces"));
}

TEST_CASE("a bowl holds its volume opening up and nothing upside down", "[perception][cavity]") {
  const auto bowl = kitchen_container("bowl");
  const Points3 cloud = sample_surface(bowl.object.mesh(), 20000, 2);
  const double r0 = 0.05, r1 = 0.08, h = 0.06;
  const double frustum = std::numbers::pi * h / 3 * (r0 * r0 + r0 * r1 + r1 * r1);
  const auto up = perception::cavity_along(cloud, Vector3d::UnitZ(), 0.003);
  // The 3 x 3 closing of the height field costs about a cell along the walls: a known underestimate.
  CHECK(up.volume < frustum);
  CHECK(up.volume > 0.8 * frustum);
  CHECK(up.max_depth == Approx(h).epsilon(0.05));
  CHECK(perception::cavity_along(cloud, -Vector3d::UnitZ(), 0.003).volume < 0.01 * frustum);
  CHECK(perception::cavity_along(cloud, Vector3d::UnitX(), 0.003).volume < 0.05 * frustum);
  const auto best = perception::deepest_opening(cloud, perception::cube_directions(), 0.003);
  CHECK(best.up.dot(Vector3d::UnitZ()) > std::cos(3 * std::numbers::pi / 180));
  const Points3 plate = sample_surface(make_box({0.2, 0.2, 0.003}), 8000, 1);
  CHECK(perception::cavity_along(plate, Vector3d::UnitZ(), 0.006).max_depth < 0.001);
}

TEST_CASE("adjusted Rand index: 1 for the same partition under any names, about 0 for chance", "[perception]") {
  const std::vector<int> a{0, 0, 0, 1, 1, 2, 2, 2};
  CHECK(perception::adjusted_rand_index(a, a) == Approx(1.0));
  CHECK(perception::adjusted_rand_index(a, {5, 5, 5, 9, 9, 1, 1, 1}) == Approx(1.0));
  // by hand: contingency [[2,1],[1,2]]: index 2, expected 6 * 6 / 15 = 2.4, maximum 6 -> -0.4 / 3.6
  CHECK(perception::adjusted_rand_index({0, 0, 0, 1, 1, 1}, {0, 0, 1, 1, 1, 0}) == Approx(-1.0 / 9.0));
  std::vector<int> x, y;
  Rng rng(1);
  for (int i = 0; i < 5000; ++i) {
    x.push_back(static_cast<int>(rng.index(3)));
    y.push_back(static_cast<int>(rng.index(3)));
  }
  CHECK(std::abs(perception::adjusted_rand_index(x, y)) < 0.01);
  CHECK_THROWS(perception::adjusted_rand_index({0, 1}, {0}));
}

TEST_CASE("slicing cuts a handle from a head where the cross-section changes", "[perception][segment]") {
  const auto tool = kitchen_tool("spatula_flat");
  const Points3 handle = sample_surface(tool.object.parts[0].mesh, 1500, 1), blade = sample_surface(tool.object.parts[1].mesh, 2500, 2);
  Points3 cloud(3, 4000);
  cloud << handle, blade;
  const auto cuts = perception::slice_along(cloud, Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ(), 3);
  REQUIRE(cuts.size() == 3);
  std::vector<int> truth(1500, 0);
  truth.insert(truth.end(), 2500, 1);
  CHECK(perception::adjusted_rand_index(truth, cuts[1]) > 0.9);  // the cut falls on a bin edge: 6.5 mm bins here
}
