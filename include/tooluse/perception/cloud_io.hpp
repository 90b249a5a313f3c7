#pragma once
// Point clouds from files: PLY (ASCII and binary, either byte order), PCD (ascii, binary and
// binary_compressed, organized or not) and plain-text XYZ (one "x y z" per line, '#' comments).
// Coordinates are metres. Errors name the file and what is wrong with it.
//
// The PLY and PCD parsers are the project's own, strict and bounded: PCL 1.13's readers crash on
// malformed headers (an empty .pcd is a segmentation fault) and print to the console. PCL still
// decompresses binary_compressed PCD data (its LZF). Every count a header declares is checked
// against the bytes that follow before anything is allocated, so memory stays within a small
// multiple of the file's size; a file may hold at most `max_cloud_points` points.
#include <pcl/io/lzf.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/ply.hpp"
#include "tooluse/geometry/points.hpp"

namespace tooluse {

/// The most points a cloud file may hold (2.4 GB as a Points3).
inline constexpr std::uint64_t max_cloud_points = 100'000'000;
/// The largest cloud file read, in bytes.
inline constexpr std::uint64_t max_cloud_file_bytes = 4ull << 30;

/// Copies a pcl::PointCloud of any point type with x, y, z members into a 3xN matrix.
template <class PointT>
Points3 to_points(const pcl::PointCloud<PointT>& cloud) {
  Points3 out(3, static_cast<Eigen::Index>(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i)
    out.col(static_cast<Eigen::Index>(i)) = Vector3(cloud[i].x, cloud[i].y, cloud[i].z);
  return out;
}

namespace detail {
inline void check_point_count(std::uint64_t points, const std::string& source) {
  if (points > max_cloud_points)
    throw Error("point cloud '" + source + "' declares " + std::to_string(points) + " points, more than the " +
                std::to_string(max_cloud_points) + " a cloud may have");
}

inline std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// ---- PCD ----------------------------------------------------------------------------------
struct PcdField {
  std::string name;
  ScalarType type;
  std::uint64_t count = 1;
};

/// The points of a PCD file (v0.5 to v0.7): its x, y, z fields, of any type.
inline Points3 parse_pcd(std::string_view bytes, const std::string& source) {
  const std::string where = "point cloud '" + source + "'";
  std::vector<std::string_view> names, sizes, types, counts;
  std::optional<std::uint64_t> width, height, declared_points;
  std::string data_format;
  std::size_t pos = 0;
  for (int number = 1; data_format.empty(); ++number) {
    const auto line = next_line(bytes, pos);
    if (!line) throw Error(where + " is not a PCD file: its header has no DATA line");
    const auto w = split_words(*line);
    const std::string at = where + " header line " + std::to_string(number) + ": ";
    if (w.empty() || w[0].front() == '#') continue;
    const std::vector<std::string_view> rest(w.begin() + 1, w.end());
    auto one_count = [&]() {
      const auto v = rest.size() == 1 ? parse_count(rest[0]) : std::nullopt;
      if (!v) throw Error(at + std::string(w[0]) + " takes one whole number");
      return *v;
    };
    if (w[0] == "VERSION" || w[0] == "VIEWPOINT") continue;
    if (w[0] == "FIELDS" || w[0] == "COLUMNS") names = rest;
    else if (w[0] == "SIZE") sizes = rest;
    else if (w[0] == "TYPE") types = rest;
    else if (w[0] == "COUNT") counts = rest;
    else if (w[0] == "WIDTH") width = one_count();
    else if (w[0] == "HEIGHT") height = one_count();
    else if (w[0] == "POINTS") declared_points = one_count();
    else if (w[0] == "DATA") {
      if (rest.size() != 1 || (rest[0] != "ascii" && rest[0] != "binary" && rest[0] != "binary_compressed"))
        throw Error(at + "DATA is ascii, binary or binary_compressed");
      data_format = std::string(rest[0]);
    } else {
      throw Error(where + " is not a PCD file: header line " + std::to_string(number) + " starts with an unknown keyword");
    }
  }
  if (names.empty()) throw Error(where + ": the PCD header has no FIELDS");
  if (sizes.size() != names.size() || types.size() != names.size() || (!counts.empty() && counts.size() != names.size()))
    throw Error(where + ": the PCD header's FIELDS, SIZE, TYPE and COUNT differ in length");
  if (!width) throw Error(where + ": the PCD header has no WIDTH");
  const std::uint64_t h = height.value_or(1);
  if (h != 0 && *width > max_cloud_points / h)
    throw Error(where + ": the PCD header's WIDTH x HEIGHT is more than the " + std::to_string(max_cloud_points) + " points a cloud may have");
  const std::uint64_t points_count = declared_points.value_or(*width * h);
  if (points_count != *width * h)
    throw Error(where + ": the PCD header's WIDTH x HEIGHT (" + std::to_string(*width * h) + ") is not its POINTS (" +
                std::to_string(points_count) + ")");
  check_point_count(points_count, source);
  std::vector<PcdField> fields;
  std::uint64_t point_bytes = 0, point_values = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto size = parse_count(sizes[k]);
    const auto count = counts.empty() ? std::optional<std::uint64_t>(1) : parse_count(counts[k]);
    const char type = types[k].size() == 1 ? types[k][0] : '?';
    if (!size || (*size != 1 && *size != 2 && *size != 4 && *size != 8) || (type != 'F' && type != 'I' && type != 'U') ||
        (type == 'F' && *size != 4 && *size != 8) || !count || *count == 0 || *count > 1'000'000)
      throw Error(where + ": PCD field '" + std::string(names[k]) + "' has an unusable SIZE, TYPE or COUNT");
    fields.push_back({std::string(names[k]), ScalarType{static_cast<int>(*size), type == 'F', type != 'U'}, *count});
    point_bytes += *size * *count;
    point_values += *count;
    if (point_bytes > (1u << 20)) throw Error(where + ": a PCD point of more than 1 MiB");
  }
  int axis_field[3] = {-1, -1, -1};
  for (std::size_t k = 0; k < fields.size(); ++k)
    for (int a = 0; a < 3; ++a)
      if (fields[k].name == std::string(1, static_cast<char>('x' + a)) && fields[k].count == 1) axis_field[a] = static_cast<int>(k);
  if (*std::min_element(axis_field, axis_field + 3) < 0) throw Error(where + ": the PCD file has no x, y and z fields");

  const std::string_view data = bytes.substr(pos);
  Points3 points;
  if (data_format == "ascii") {
    if (points_count > data.size() / (2 * point_values) + 1)
      throw Error(where + " declares " + std::to_string(points_count) + " points, more than its data holds");
    points.resize(3, static_cast<Eigen::Index>(points_count));
    Tokens tokens(data);
    for (std::uint64_t i = 0; i < points_count; ++i) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        for (std::uint64_t c = 0; c < fields[k].count; ++c) {
          const auto token = tokens.next();
          if (!token) throw Error(where + " holds " + std::to_string(i) + " of the " + std::to_string(points_count) + " points its header declares");
          const auto value = parse_number(*token);
          if (!value) throw Error(where + ": '" + std::string(*token) + "' in point " + std::to_string(i + 1) + " is not a number");
          for (int a = 0; a < 3; ++a)
            if (axis_field[a] == static_cast<int>(k)) points(a, static_cast<Eigen::Index>(i)) = *value;
        }
      }
    }
    return points;
  }
  std::vector<std::uint64_t> field_offset(fields.size(), 0);  // within a point (binary) or the block (compressed)
  std::string decompressed;
  std::string_view block = data;
  if (data_format == "binary") {
    if (points_count > data.size() / point_bytes)
      throw Error(where + " declares " + std::to_string(points_count) + " points of " + std::to_string(point_bytes) + " bytes, more than its " +
                  std::to_string(data.size()) + " bytes of data hold");
    for (std::size_t k = 1; k < fields.size(); ++k) field_offset[k] = field_offset[k - 1] + static_cast<std::uint64_t>(fields[k - 1].type.size) * fields[k - 1].count;
  } else {
    std::uint32_t compressed = 0, uncompressed = 0;
    if (data.size() < 8) throw Error(where + ": its binary_compressed data has no sizes");
    std::memcpy(&compressed, data.data(), 4);
    std::memcpy(&uncompressed, data.data() + 4, 4);
    if (compressed > data.size() - 8) throw Error(where + ": its compressed data runs past the end of the file");
    if (uncompressed != points_count * point_bytes)
      throw Error(where + ": its compressed data unpacks to " + std::to_string(uncompressed) + " bytes, not the " +
                  std::to_string(points_count * point_bytes) + " its header declares");
    // LZF packs at most 264 bytes into 3: a larger ratio is a corrupt file, not one to allocate for
    if (uncompressed > 100ull * compressed + 1024) throw Error(where + ": its compressed data claims an impossible ratio");
    decompressed.resize(uncompressed);
    if (uncompressed > 0 &&
        pcl::lzfDecompress(data.data() + 8, compressed, decompressed.data(), uncompressed) != uncompressed)
      throw Error(where + ": its compressed data is corrupt");
    block = decompressed;
    for (std::size_t k = 1; k < fields.size(); ++k)
      field_offset[k] = field_offset[k - 1] + static_cast<std::uint64_t>(fields[k - 1].type.size) * fields[k - 1].count * points_count;
  }
  points.resize(3, static_cast<Eigen::Index>(points_count));
  const bool compressed = data_format == "binary_compressed";
  for (std::uint64_t i = 0; i < points_count; ++i)
    for (int a = 0; a < 3; ++a) {
      const PcdField& f = fields[static_cast<std::size_t>(axis_field[a])];
      const std::uint64_t at = compressed ? field_offset[static_cast<std::size_t>(axis_field[a])] + i * static_cast<std::uint64_t>(f.type.size)
                                          : i * point_bytes + field_offset[static_cast<std::size_t>(axis_field[a])];
      points(a, static_cast<Eigen::Index>(i)) = read_scalar(block.data() + at, f.type, false);
    }
  return points;
}

// ---- XYZ text -----------------------------------------------------------------------------
inline Points3 parse_xyz(std::string_view bytes, const std::string& source) {
  std::vector<Vector3> points;
  std::size_t pos = 0;
  for (int number = 1;; ++number) {
    const auto raw = next_line(bytes, pos);
    if (!raw) break;
    std::string line(*raw);
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::vector<double> values;
    for (const auto token : split_words(line)) {
      const auto v = parse_number(token);
      if (!v) throw Error("point cloud '" + source + "' line " + std::to_string(number) + ": '" + std::string(token) + "' is not a number");
      values.push_back(*v);
    }
    if (values.empty()) continue;  // blank or comment line
    if (values.size() < 3) throw Error("point cloud '" + source + "' line " + std::to_string(number) + ": expected three numbers 'x y z'");
    points.emplace_back(values[0], values[1], values[2]);  // further columns (normals, colour) are ignored
  }
  return to_points(points);
}

inline std::string read_cloud_file(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error("cannot read point cloud '" + path + "': " + ec.message());
  if (size > max_cloud_file_bytes)
    throw Error("point cloud '" + path + "' is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_cloud_file_bytes) + " read");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open point cloud '" + path + "'");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) throw Error("cannot read point cloud '" + path + "'");
  return bytes;
}
}  // namespace detail

/// A cloud from the bytes of a file of the given extension (".ply", ".pcd", ".xyz", ".txt" or
/// ".csv"); `source` names it in errors. Throws tooluse::Error when it is malformed, empty, or
/// holds a non-finite coordinate.
inline Points3 parse_point_cloud(std::string_view bytes, const std::string& extension, const std::string& source) {
  Points3 points;
  if (extension == ".ply") {
    points = detail::parse_ply(bytes, "point cloud '" + source + "'", false).vertices;
    detail::check_point_count(static_cast<std::uint64_t>(points.cols()), source);
  }
  else if (extension == ".pcd") points = detail::parse_pcd(bytes, source);
  else if (extension == ".xyz" || extension == ".txt" || extension == ".csv") points = detail::parse_xyz(bytes, source);
  else throw Error("point cloud '" + source + "': unknown extension '" + extension + "' (use .ply, .pcd, .xyz, .txt or .csv)");
  if (points.cols() == 0) throw Error("point cloud '" + source + "' has no points");
  require_finite_points(points, ("point cloud '" + source + "'").c_str());
  return points;
}

/// Loads a cloud by extension: .ply, .pcd, or .xyz/.txt/.csv. Throws tooluse::Error when the file
/// is missing, unreadable, malformed, empty, or holds a non-finite coordinate.
inline Points3 load_point_cloud(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error("point cloud '" + path + "' does not exist");
  const std::string ext = detail::lower_extension(path);
  if (ext != ".ply" && ext != ".pcd" && ext != ".xyz" && ext != ".txt" && ext != ".csv")
    throw Error("point cloud '" + path + "': unknown extension '" + ext + "' (use .ply, .pcd, .xyz, .txt or .csv)");
  return parse_point_cloud(detail::read_cloud_file(path), ext, path);
}

}  // namespace tooluse
