#include "tooluse/perception/cloud_io.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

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
  // PCL writes every format the parsers read: an independent writer for each
  REQUIRE(pcl::io::savePLYFileBinary("io_test.ply", cloud) == 0);
  REQUIRE(pcl::io::savePLYFileASCII("io_test_ascii.ply", cloud) == 0);
  REQUIRE(pcl::io::savePCDFileASCII("io_test.pcd", cloud) == 0);
  REQUIRE(pcl::io::savePCDFileBinary("io_test_binary.pcd", cloud) == 0);
  REQUIRE(pcl::io::savePCDFileBinaryCompressed("io_test_compressed.pcd", cloud) == 0);
  pcl::PointCloud<pcl::PointXYZRGBNormal> rich;  // more fields around x, y, z
  for (const auto& p : cloud) {
    pcl::PointXYZRGBNormal q;
    q.x = p.x, q.y = p.y, q.z = p.z, q.r = 10, q.normal_x = 1;
    rich.push_back(q);
  }
  REQUIRE(pcl::io::savePCDFileBinaryCompressed("io_test_rich.pcd", rich) == 0);
  REQUIRE(pcl::io::savePCDFileBinary("io_test_rich_binary.pcd", rich) == 0);
  REQUIRE(pcl::io::savePLYFileBinary("io_test_rich.ply", rich) == 0);
  write("io_test.xyz", "# x y z\n0.1 -1.0 0.0\n\n0.2, 0.5, 0.25\n0.3 2.0 -0.125  # last\n");
  for (const char* path : {"io_test.ply", "io_test_ascii.ply", "io_test.pcd", "io_test_binary.pcd", "io_test_compressed.pcd", "io_test_rich.pcd",
                           "io_test_rich_binary.pcd", "io_test_rich.ply", "io_test.xyz"}) {
    INFO(path);
    const tooluse::Points3 loaded = tooluse::load_point_cloud(path);
    REQUIRE(loaded.cols() == 3);
    CHECK((loaded - expected).cwiseAbs().maxCoeff() < 1e-6);
    std::remove(path);
  }
}

TEST_CASE("bad cloud files get errors that name the file and the problem", "[perception][io][errors]") {
  CHECK_THROWS_WITH(tooluse::load_point_cloud("no_such_cloud.ply"), Catch::Contains("does not exist"));
  write("io_bad.ply", "this is not a ply file\n");
  CHECK_THROWS_WITH(tooluse::load_point_cloud("io_bad.ply"), Catch::Contains("io_bad.ply") && Catch::Contains("not a PLY file"));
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

TEST_CASE("a header's counts are checked against the data before anything is allocated", "[perception][io][errors]") {
  const std::string ply_header = "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  CHECK_THROWS_WITH(tooluse::parse_point_cloud(ply_header + std::string(24, '\0'), ".ply", "a.ply"), Catch::Contains("more than its 24 bytes"));
  CHECK_THROWS_WITH(tooluse::parse_point_cloud("ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n", ".ply", "a.ply"),
                    Catch::Contains("more than the 100000000"));
  const std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000\nHEIGHT 1\nPOINTS 1000000\nDATA binary\n";
  CHECK_THROWS_WITH(tooluse::parse_point_cloud(pcd + std::string(12, '\0'), ".pcd", "a.pcd"), Catch::Contains("more than its 12 bytes"));
  CHECK_THROWS_WITH(tooluse::parse_point_cloud("VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n", ".pcd", "a.pcd"),
                    Catch::Contains("no x, y and z"));
  CHECK_THROWS_WITH(tooluse::parse_point_cloud("", ".pcd", "a.pcd"), Catch::Contains("no DATA line"));
  CHECK_THROWS_WITH(tooluse::parse_point_cloud("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n", ".pcd", "a.pcd"),
                    Catch::Contains("WIDTH x HEIGHT (4) is not its POINTS (3)"));
}
