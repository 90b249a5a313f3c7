#pragma once
// Point clouds from files: PLY and PCD through PCL, plain-text XYZ (one "x y z" per line, '#'
// comments) read here. Coordinates are metres. Errors name the file and what is wrong with it.
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/points.hpp"

namespace tooluse {

/// Copies a pcl::PointCloud of any point type with x, y, z members into a 3xN matrix.
template <class PointT>
Points3 to_points(const pcl::PointCloud<PointT>& cloud) {
  Points3 out(3, static_cast<Eigen::Index>(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i)
    out.col(static_cast<Eigen::Index>(i)) = Vector3(cloud[i].x, cloud[i].y, cloud[i].z);
  return out;
}

namespace detail {
inline std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

inline Points3 load_xyz(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open point cloud '" + path + "'");
  std::vector<Vector3> points;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::vector<double> values;
    for (std::string token; fields >> token;) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);  // reads nan and inf too, so they can be reported
      if (end == token.c_str() || *end != '\0') {
        throw Error("point cloud '" + path + "' line " + std::to_string(number) + ": '" + token + "' is not a number");
      }
      values.push_back(v);
    }
    if (values.empty()) continue;  // blank or comment line
    if (values.size() < 3) {
      throw Error("point cloud '" + path + "' line " + std::to_string(number) + ": expected three numbers 'x y z'");
    }
    points.emplace_back(values[0], values[1], values[2]);  // further columns (normals, colour) are ignored
  }
  return to_points(points);
}
}  // namespace detail

/// Loads a cloud by extension: .ply, .pcd, or .xyz/.txt/.csv. Throws tooluse::Error when the file
/// is missing, unreadable, empty, or holds a non-finite coordinate.
inline Points3 load_point_cloud(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error("point cloud '" + path + "' does not exist");
  const std::string ext = detail::lower_extension(path);
  Points3 points;
  if (ext == ".ply" || ext == ".pcd") {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    const int status = ext == ".ply" ? pcl::io::loadPLYFile(path, cloud) : pcl::io::loadPCDFile(path, cloud);
    if (status < 0) throw Error("point cloud '" + path + "' is not a readable " + ext.substr(1) + " file");
    points = to_points(cloud);
  } else if (ext == ".xyz" || ext == ".txt" || ext == ".csv") {
    points = detail::load_xyz(path);
  } else {
    throw Error("point cloud '" + path + "': unknown extension '" + ext + "' (use .ply, .pcd, .xyz, .txt or .csv)");
  }
  if (points.cols() == 0) throw Error("point cloud '" + path + "' has no points");
  require_finite_points(points, ("point cloud '" + path + "'").c_str());
  return points;
}

}  // namespace tooluse
