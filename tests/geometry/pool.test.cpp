#include "tooluse/geometry/pool.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "tooluse/geometry/primitives.hpp"

using tooluse::Pool;
using tooluse::TriangleMesh;

namespace {
constexpr double kPi = std::numbers::pi;
// the volume of a cone's frustum between radii r0 and r1, h high
double frustum(double r0, double r1, double h) { return kPi * h / 3 * (r0 * r0 + r0 * r1 + r1 * r1); }
}  // namespace

TEST_CASE("a pool fills a pot and a bowl as their shapes say", "[geometry][pool]") {
  SECTION("a straight pot, 10 cm radius, 16 cm deep, half full") {
    const TriangleMesh pot = tooluse::make_vessel({{0, 0}, {0.10, 0}, {0.10, 0.16}}, 0.003, 64);
    const Pool half = tooluse::pool_filled(pot, 0.5);
    CHECK(half.bottom == Approx(0.0).margin(1e-9));
    CHECK(half.spill == Approx(0.16).margin(0.004));
    CHECK(half.level == Approx(0.08).margin(0.002));
    // the cells along the wall are the wall's: a cell's width less radius, at most
    CHECK(half.volume == Approx(kPi * 0.01 * 0.08).epsilon(0.06));
    CHECK(half.area == Approx(kPi * 0.01).epsilon(0.06));
    CHECK(half.centroid.norm() < 0.002);
  }
  SECTION("a bowl widening from 5 to 8 cm over 6 cm, filled to 3 cm") {
    const TriangleMesh bowl = tooluse::make_vessel({{0, 0}, {0.05, 0}, {0.08, 0.06}}, 0.004, 64);
    const Pool pool = tooluse::pool_up_to(tooluse::height_map(bowl, 0.004), 0.03);
    CHECK(pool.level == Approx(0.03));
    CHECK(pool.volume == Approx(frustum(0.05, 0.065, 0.03)).epsilon(0.06));
    CHECK(tooluse::pool_filled(bowl, 1.0).volume == Approx(frustum(0.05, 0.08, 0.06)).epsilon(0.06));
    CHECK(tooluse::pool_filled(bowl, 0.0).volume == 0.0);
  }
}

TEST_CASE("a pool lies in the hollow, not at the footprint's centre, and spills at the lowest rim", "[geometry][pool]") {
  const TriangleMesh pan = tooluse::make_vessel({{0, 0}, {0.09, 0}, {0.12, 0.045}}, 0.004, 64);
  TriangleMesh with_handle = tooluse::merged(
      pan, tooluse::transformed(tooluse::make_box({0.18, 0.025, 0.015}), Eigen::Affine3d(Eigen::Translation3d(0.198, 0, 0.025))));
  const Pool plain = tooluse::pool_filled(pan, 0.5), handled = tooluse::pool_filled(with_handle, 0.5);
  CHECK(handled.centroid.norm() < 0.002);  // the footprint's centre is 8 cm towards the handle
  CHECK(handled.volume == Approx(plain.volume).epsilon(1e-9));

  // tilted 15 degrees about x: it spills at the rim's lowest point, r sin(15°) below the rim
  const TriangleMesh cup = tooluse::make_vessel({{0, 0}, {0.05, 0}, {0.05, 0.10}}, 0.003, 64);
  const double tilt = 15 * kPi / 180;
  const TriangleMesh tilted = tooluse::transformed(cup, Eigen::Affine3d(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX())));
  const Pool brim = tooluse::pool_up_to(tooluse::height_map(tilted, 0.002), std::numeric_limits<double>::infinity());
  const double lowest_rim = 0.10 * std::cos(tilt) - 0.05 * std::sin(tilt);
  const double lowest_inside = -0.05 * std::sin(tilt);
  CHECK(brim.spill == Approx(lowest_rim).margin(0.003));
  CHECK(brim.bottom == Approx(lowest_inside).margin(0.003));
}

TEST_CASE("with the mesh, a pool fills the hollow under a jar's shoulder; through a hole it adds nothing", "[geometry][pool]") {
  // a body 4.5 cm in radius and 9 cm high, a shoulder narrowing to a 3 cm neck at 11 cm, the mouth at 13 cm
  const TriangleMesh jar = tooluse::make_vessel({{0, 0}, {0.045, 0}, {0.045, 0.09}, {0.03, 0.11}, {0.03, 0.13}}, 0.003, 64);
  const tooluse::HeightMap map = tooluse::height_map(jar, 0.004);
  const double level = 0.10;  // halfway up the shoulder
  const double truth = kPi * 0.045 * 0.045 * 0.09 + frustum(0.045, 0.0375, 0.01);
  const Pool seen = tooluse::pool_up_to(map, level), whole = tooluse::pool_up_to(jar, map, level);
  // the grid loses up to a cell along every wall: the truth, and the same shape a cell smaller all round
  const double cell = 0.004;
  const double truth_less_a_cell = kPi * std::pow(0.045 - cell, 2) * (0.09 - cell) + frustum(0.045 - cell, 0.0375 - cell, 0.01);
  CHECK(seen.hidden_volume == 0.0);
  // from above, only the neck's column
  CHECK(seen.volume <= kPi * 0.03 * 0.03 * level);
  CHECK(seen.volume >= kPi * std::pow(0.03 - cell, 2) * (level - cell));
  CHECK(whole.volume <= truth);
  CHECK(whole.volume >= truth_less_a_cell);
  CHECK(whole.hidden_volume == Approx(whole.volume - seen.volume).margin(1e-12));
  CHECK(whole.level == seen.level);
  CHECK(whole.area == seen.area);  // the surface poured onto is still the one seen

  // nothing overhangs a pot or a bowl: the mesh adds nothing, to the bit
  for (const TriangleMesh& open : {tooluse::make_vessel({{0, 0}, {0.10, 0}, {0.10, 0.16}}, 0.003, 64),
                                   tooluse::make_vessel({{0, 0}, {0.05, 0}, {0.08, 0.06}}, 0.004, 64)}) {
    const tooluse::HeightMap m = tooluse::height_map(open, 0.004);
    const Pool a = tooluse::pool_up_to(m, 0.04), b = tooluse::pool_up_to(open, m, 0.04);
    CHECK(b.hidden_volume == 0.0);
    CHECK(b.volume == a.volume);
  }

  // a hole through both sides of the body's wall: the flood runs out of it, and only what is
  // seen from above counts
  TriangleMesh holed = jar;
  std::vector<int> kept;
  for (Eigen::Index f = 0; f < jar.faces.cols(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += jar.vertices.col(jar.faces(k, f)) / 3;
    if (!(c.z() > 0.01 && c.z() < 0.085 && c.x() > 0.04)) kept.push_back(static_cast<int>(f));
  }
  REQUIRE(kept.size() < static_cast<std::size_t>(jar.faces.cols()));
  holed.faces.resize(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) holed.faces.col(static_cast<Eigen::Index>(k)) = jar.faces.col(kept[k]);
  const Pool leaking = tooluse::pool_up_to(holed, tooluse::height_map(holed, 0.004), level);
  CHECK(leaking.hidden_volume == 0.0);
  CHECK(leaking.volume == Approx(seen.volume).epsilon(1e-9));
}

TEST_CASE("a lattice over a pool leaves no hole a sphere of its radius could pass, and stays off the walls", "[geometry][pool]") {
  const double inner = 0.10, r = 0.008, pitch = 1.8 * r;
  const TriangleMesh pot = tooluse::make_vessel({{0, 0}, {inner, 0}, {inner, 0.16}}, 0.003, 64);
  const tooluse::HeightMap map = tooluse::height_map(pot, 0.004);
  const Pool pool = tooluse::pool_up_to(map, 0.08);
  const std::vector<Eigen::Vector2d> lattice = tooluse::lattice_over(map, pool, pitch, r);
  // a 64-gon's inner wall lies within 0.12 % of the radius; the map's cells put 4 mm on that
  double farthest = 0;
  for (const Eigen::Vector2d& p : lattice) farthest = std::max(farthest, p.norm());
  CHECK(farthest + r <= inner + 0.004);
  CHECK(static_cast<double>(lattice.size()) == Approx(kPi * (inner - r) * (inner - r) / (pitch * pitch)).epsilon(0.15));
  // a sphere of radius r anywhere inside, at the lattice's height, overlaps a sphere of it or the wall
  int free_places = 0;
  for (double x = -inner; x <= inner; x += 0.002)
    for (double y = -inner; y <= inner; y += 0.002) {
      const Eigen::Vector2d q(x, y);
      if (q.norm() > inner - r) continue;  // against the wall already
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& p : lattice) nearest = std::min(nearest, (p - q).norm());
      free_places += nearest >= 2 * r;
    }
  CHECK(free_places == 0);
  CHECK(tooluse::lattice_over(map, Pool{}, pitch, r).empty());
  CHECK_THROWS_WITH(tooluse::lattice_over(map, pool, 0.0, r), Catch::Contains("pitch"));
  CHECK_THROWS_WITH(tooluse::lattice_over(map, pool, pitch, 0.0), Catch::Contains("margin"));
}

TEST_CASE("a pool refuses what holds nothing and bad input, naming it", "[geometry][pool]") {
  const TriangleMesh slab = tooluse::make_box({0.2, 0.2, 0.02});
  CHECK_THROWS_WITH(tooluse::pool_filled(slab, 0.5), Catch::Contains("holds nothing"));
  TriangleMesh bad = slab;
  bad.vertices(2, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(tooluse::pool_filled(bad, 0.5), Catch::Contains("non-finite"));
  CHECK_THROWS_WITH(tooluse::pool_filled(TriangleMesh{}, 0.5), Catch::Contains("no faces"));
  const TriangleMesh bowl = tooluse::make_vessel({{0, 0}, {0.05, 0}, {0.08, 0.06}}, 0.004, 32);
  CHECK_THROWS_WITH(tooluse::pool_filled(bowl, 1.5), Catch::Contains("fill fraction"));
  CHECK_THROWS_WITH(tooluse::height_map(bowl, 0.0), Catch::Contains("cell"));
}
