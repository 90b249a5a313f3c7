#include "tooluse/geometry/mesh.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>

namespace {
tooluse::TriangleMesh unit_square() {
  tooluse::TriangleMesh m;
  m.vertices.resize(3, 4);
  m.vertices << 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0;
  m.faces.resize(3, 2);
  m.faces << 0, 0, 1, 2, 2, 3;
  return m;
}
}  // namespace

TEST_CASE("mesh area and area-uniform sampling", "[geometry][mesh]") {
  const auto square = unit_square();
  CHECK(square.area() == Approx(1.0));
  const tooluse::Points3 samples = tooluse::sample_surface(square, 40000, 11);
  CHECK(samples.row(2).cwiseAbs().maxCoeff() == 0.0);
  CHECK(samples.row(0).minCoeff() >= 0.0);
  CHECK(samples.row(0).maxCoeff() <= 1.0);
  // uniform: a quarter of the samples in each quadrant
  int lower_left = 0;
  for (Eigen::Index i = 0; i < samples.cols(); ++i) lower_left += samples(0, i) < 0.5 && samples(1, i) < 0.5;
  CHECK(lower_left / 40000.0 == Approx(0.25).margin(0.01));
  // deterministic
  CHECK(tooluse::sample_surface(square, 100, 11) == tooluse::sample_surface(square, 100, 11));
}

TEST_CASE("mesh errors name the problem", "[geometry][mesh]") {
  tooluse::TriangleMesh empty;
  CHECK_THROWS_WITH(tooluse::sample_surface(empty, 10, 1), Catch::Contains("without faces"));
  CHECK_THROWS_WITH(tooluse::write_ply("/nonexistent-dir/x.ply", unit_square()), Catch::Contains("cannot open"));
}

TEST_CASE("write_ply writes a readable ASCII PLY", "[geometry][mesh]") {
  const std::string path = "mesh_test_square.ply";
  tooluse::write_ply(path, unit_square());
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.rfind("ply\nformat ascii 1.0\nelement vertex 4", 0) == 0);
  CHECK(text.find("element face 2") != std::string::npos);
  CHECK(text.find("3 0 1 2") != std::string::npos);
  std::remove(path.c_str());
}
