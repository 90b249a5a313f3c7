#include "tooluse/perception/cloud_io.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

namespace {
tooluse::Points3 three_points() {
  tooluse::Points3 p(3, 3);
  p << 0.1, 0.2, 0.3, -1.0, 0.5, 2.0, 0.0, 0.25, -0.125;
  return p;
}
void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST_CASE("clouds load from PLY, PCD and XYZ text alike", "[perception][io]") {
  const tooluse::Points3 expected = three_points();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (Eigen::Index i = 0; i < expected.cols(); ++i)
    cloud.push_back(pcl::PointXYZ(static_cast<float>(expected(0, i)), static_cast<float>(expected(1, i)),
                                  static_cast<float>(expected(2, i))));
  REQUIRE(pcl::io::savePLYFileBinary("io_test.ply", cloud) == 0);
  REQUIRE(pcl::io::savePCDFileASCII("io_test.pcd", cloud) == 0);
  write("io_test.xyz", "# x y z\n0.1 -1.0 0.0\n\n0.2, 0.5, 0.25\n0.3 2.0 -0.125  # last\n");
  for (const char* path : {"io_test.ply", "io_test.pcd", "io_test.xyz"}) {
    const tooluse::Points3 loaded = tooluse::load_point_cloud(path);
    REQUIRE(loaded.cols() == 3);
    CHECK((loaded - expected).cwiseAbs().maxCoeff() < 1e-6);
    std::remove(path);
  }
}

TEST_CASE("bad cloud files get errors that name the file and the problem", "[perception][io][errors]") {
  CHECK_THROWS_WITH(tooluse::load_point_cloud("no_such_cloud.ply"), Catch::Contains("does not exist"));
  write("io_bad.ply", "this is not a ply file\n");
  CHECK_THROWS_WITH(tooluse::load_point_cloud("io_bad.ply"), Catch::Contains("io_bad.ply") && Catch::Contains("not a readable"));
  write("io_bad.xyz", "0 0 0\n1 2\n");
  CHECK_THROWS_WITH(tooluse::load_point_cloud("io_bad.xyz"), Catch::Contains("line 2"));
  write("io_nan.xyz", "0 0 0\nnan 1 2\n");
  CHECK_THROWS_WITH(tooluse::load_point_cloud("io_nan.xyz"), Catch::Contains("non-finite"));
  write("io_empty.xyz", "# nothing\n");
  CHECK_THROWS_WITH(tooluse::load_point_cloud("io_empty.xyz"), Catch::Contains("no points"));
  write("io_cloud.obj", "v 0 0 0\n");
  CHECK_THROWS_WITH(tooluse::load_point_cloud("io_cloud.obj"), Catch::Contains("unknown extension"));
  for (const char* p : {"io_bad.ply", "io_bad.xyz", "io_nan.xyz", "io_empty.xyz", "io_cloud.obj"}) std::remove(p);
}
