#include "tooluse/io/fit_json.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

namespace sq = tooluse::superquadric;

TEST_CASE("fit JSON carries every field, row-major pose, zeros for absent deformations", "[io][json]") {
  sq::SuperquadricModel m;
  m.kind = sq::ModelKind::bent_superellipsoid;
  m.scale = Eigen::Vector3d(1, 2, 3);
  m.e1 = 0.5;
  m.e2 = 1.5;
  m.bend_curvature = 4.0;
  m.bend_angle = 0.25;
  m.world_T_shape.translation() = Eigen::Vector3d(7, 8, 9);
  const nlohmann::json j = m;
  CHECK(j.at("model") == "bent_superellipsoid");
  CHECK(j.at("scale") == nlohmann::json({1.0, 2.0, 3.0}));
  CHECK(j.at("exponents") == nlohmann::json({0.5, 1.5}));
  CHECK(j.at("taper") == nlohmann::json({0.0, 0.0}));
  CHECK(j.at("bend") == nlohmann::json({4.0, 0.25}));
  REQUIRE(j.at("world_T_shape").size() == 16);
  CHECK(j.at("world_T_shape")[3] == 7.0);
  CHECK(j.at("world_T_shape")[7] == 8.0);
  CHECK(j.at("world_T_shape")[15] == 1.0);
}

TEST_CASE("fit JSON reads back what it wrote, bit for bit", "[io][json]") {
  sq::SuperquadricModel m;
  m.kind = sq::ModelKind::tapered_superellipsoid;
  m.scale = Eigen::Vector3d(0.031, 0.0125, 0.2);
  m.e1 = 0.3;
  m.e2 = 1.7;
  m.taper_x = -0.4;
  m.taper_y = 0.15;
  m.world_T_shape = Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized());
  const auto back = nlohmann::json::parse(nlohmann::json(m).dump()).get<sq::SuperquadricModel>();
  CHECK(back.kind == m.kind);
  CHECK(back.scale == m.scale);
  CHECK(back.e1 == m.e1);
  CHECK(back.e2 == m.e2);
  CHECK(back.taper_x == m.taper_x);
  CHECK(back.taper_y == m.taper_y);
  CHECK(back.bend_curvature == 0.0);
  CHECK(back.world_T_shape.matrix() == m.world_T_shape.matrix());
}

TEST_CASE("fit JSON refuses a malformed model by name", "[io][json]") {
  const nlohmann::json good = sq::SuperquadricModel{};
  auto with = [&](const char* key, nlohmann::json value) {
    nlohmann::json j = good;
    j[key] = std::move(value);
    return j;
  };
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(with("model", "cone").get<sq::SuperquadricModel>(), Contains("unknown model 'cone'"));
  CHECK_THROWS_WITH(with("scale", {1.0, 2.0}).get<sq::SuperquadricModel>(), Contains("'scale' must be 3 numbers"));
  CHECK_THROWS_WITH(with("scale", {1.0, -2.0, 3.0}).get<sq::SuperquadricModel>(), Contains("'scale' must be positive"));
  CHECK_THROWS_WITH(with("exponents", {1.0, 2.5}).get<sq::SuperquadricModel>(), Contains("'exponents' must lie in (0, 2]"));
  CHECK_THROWS_WITH(with("bend", {"x", 0.0}).get<sq::SuperquadricModel>(), Contains("'bend' holds a value that is not a number"));
  nlohmann::json sheared = good;
  sheared["world_T_shape"][1] = 0.5;
  CHECK_THROWS_WITH(sheared.get<sq::SuperquadricModel>(), Contains("'world_T_shape' is not a rigid transform"));
  nlohmann::json missing = good;
  missing.erase("taper");
  CHECK_THROWS_WITH(missing.get<sq::SuperquadricModel>(), Contains("has no 'taper'"));
}
