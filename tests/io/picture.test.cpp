#include "tooluse/io/picture.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "tooluse/superquadric/sampling.hpp"

namespace sq = tooluse::superquadric;

TEST_CASE("pictures show the mesh where it is and the background elsewhere", "[io][picture]") {
  const sq::Superellipsoid<double> sphere{Eigen::Vector3d::Constant(0.5), 1.0, 1.0};
  tooluse::Picture picture(200, 100, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Constant(-1),
                           Eigen::Vector3d::Constant(1));
  picture.draw_mesh(sq::triangle_mesh(sphere), {200, 0, 0});
  const tooluse::Rgb centre = picture.pixel(100, 50), corner = picture.pixel(2, 2);
  CHECK(centre[0] > 100);
  CHECK(centre[1] == 0);
  CHECK(corner == tooluse::Rgb{255, 255, 255});
  // points in front of the mesh cover it; behind it they are hidden
  tooluse::Points3 front(3, 1), back(3, 1);
  front.col(0) = Eigen::Vector3d(-0.9, 0.0, 0.0);
  back.col(0) = Eigen::Vector3d(0.9, 0.0, 0.3);
  picture.draw_points(front, {0, 0, 255}, 1);
  picture.draw_points(back, {0, 255, 0}, 1);
  CHECK(picture.pixel(100, 50) == tooluse::Rgb{0, 0, 255});
  const std::string path = "picture_test.png";
  picture.save_png(path);
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  CHECK(std::string(magic + 1, 3) == "PNG");
  std::remove(path.c_str());
  CHECK_THROWS_WITH(picture.save_png("/nonexistent-dir/p.png"), Catch::Contains("cannot write"));
}
