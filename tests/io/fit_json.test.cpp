#include "tooluse/io/fit_json.hpp"

#include <catch2/catch.hpp>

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
  const nlohmann::json j = sq::to_json(m);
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
