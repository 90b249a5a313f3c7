#pragma once
// PLY files (ASCII and binary, either byte order) parsed strictly and within bounds: every count
// the header declares is checked against the bytes that follow before anything is allocated, so
// memory stays within a small multiple of the file's size. Used for point clouds
// (perception/cloud_io.hpp) and meshes (geometry/mesh_io.hpp). Also the small text helpers the
// cloud formats share.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/points.hpp"

namespace tooluse {

/// The most vertices and triangles read from one PLY file.
inline constexpr std::uint64_t max_ply_vertices = 100'000'000;
inline constexpr std::size_t max_ply_triangles = 10'000'000;

/// What a PLY file holds of use here: its vertices and, when asked for, its faces as triangles.
struct PlyContents {
  Points3 vertices;
  Eigen::Matrix3Xi triangles;  ///< polygons split into fans; vertex indices checked
};

namespace detail {

/// A scalar of a binary cloud: its byte size, whether it is a float, whether signed.
struct ScalarType {
  int size = 0;
  bool floating = false, is_signed = false;
};

inline double read_scalar(const char* at, ScalarType type, bool big_endian) {
  unsigned char bytes[8];
  std::memcpy(bytes, at, static_cast<std::size_t>(type.size));
  if (big_endian) std::reverse(bytes, bytes + type.size);
  auto as = [&](auto value) {
    std::memcpy(&value, bytes, sizeof value);
    return static_cast<double>(value);
  };
  if (type.floating) return type.size == 4 ? as(float{}) : as(double{});
  switch (type.size) {
    case 1: return type.is_signed ? as(std::int8_t{}) : as(std::uint8_t{});
    case 2: return type.is_signed ? as(std::int16_t{}) : as(std::uint16_t{});
    case 4: return type.is_signed ? as(std::int32_t{}) : as(std::uint32_t{});
    default: return type.is_signed ? as(std::int64_t{}) : as(std::uint64_t{});
  }
}

/// Whitespace-separated tokens of the text after a header.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  std::optional<std::string_view> next() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    if (pos_ == text_.size()) return std::nullopt;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

/// A number as text ("nan" and "inf" too, so that they can be reported as non-finite).
inline std::optional<double> parse_number(std::string_view token) {
  double value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

inline std::optional<std::uint64_t> parse_count(std::string_view token) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

inline std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  Tokens tokens(line);
  while (const auto w = tokens.next()) words.push_back(*w);
  return words;
}

/// Reads the next header line from `bytes` at `pos` (without its '\n' or "\r\n").
inline std::optional<std::string_view> next_line(std::string_view bytes, std::size_t& pos) {
  if (pos >= bytes.size()) return std::nullopt;
  const auto newline = bytes.find('\n', pos);
  const std::size_t end = newline == std::string_view::npos ? bytes.size() : newline;
  std::string_view line = bytes.substr(pos, end - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = newline == std::string_view::npos ? bytes.size() : newline + 1;
  return line;
}

struct PlyProperty {
  std::string name;
  ScalarType type;
  bool list = false;
  ScalarType count_type;  ///< a list's length
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

inline std::optional<ScalarType> ply_scalar_type(std::string_view name) {
  if (name == "char" || name == "int8") return ScalarType{1, false, true};
  if (name == "uchar" || name == "uint8") return ScalarType{1, false, false};
  if (name == "short" || name == "int16") return ScalarType{2, false, true};
  if (name == "ushort" || name == "uint16") return ScalarType{2, false, false};
  if (name == "int" || name == "int32") return ScalarType{4, false, true};
  if (name == "uint" || name == "uint32") return ScalarType{4, false, false};
  if (name == "float" || name == "float32") return ScalarType{4, true, true};
  if (name == "double" || name == "float64") return ScalarType{8, true, true};
  return std::nullopt;
}

/// The `vertex` element's x, y, z (of any scalar type) and, with `faces`, the `face` element's
/// vertex_indices (or vertex_index) list. `what` names the file in errors ("point cloud 'a.ply'").
inline PlyContents parse_ply(std::string_view bytes, const std::string& what, bool faces) {
  const std::string& where = what;
  std::size_t pos = 0;
  const auto magic = next_line(bytes, pos);
  if (!magic || *magic != "ply") throw Error(where + " is not a PLY file: it does not start with 'ply'");
  enum class Format { none, ascii, little, big } format = Format::none;
  std::vector<PlyElement> elements;
  bool ended = false;
  for (int number = 2; !ended; ++number) {
    const auto line = next_line(bytes, pos);
    if (!line) throw Error(where + ": the PLY header has no 'end_header'");
    const auto w = split_words(*line);
    const std::string at = where + " header line " + std::to_string(number) + ": ";
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
    } else if (w[0] == "format") {
      if (w.size() != 3) throw Error(at + "'format' takes a format and a version");
      if (w[1] == "ascii") format = Format::ascii;
      else if (w[1] == "binary_little_endian") format = Format::little;
      else if (w[1] == "binary_big_endian") format = Format::big;
      else throw Error(at + "unknown format '" + std::string(w[1]) + "'");
    } else if (w[0] == "element") {
      const auto count = w.size() == 3 ? parse_count(w[2]) : std::nullopt;
      if (!count) throw Error(at + "'element' takes a name and a count");
      elements.push_back({std::string(w[1]), *count, {}});
    } else if (w[0] == "property") {
      if (elements.empty()) throw Error(at + "a property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        const auto count_type = ply_scalar_type(w[2]), item_type = ply_scalar_type(w[3]);
        if (!count_type || !item_type || count_type->floating) throw Error(at + "a list property takes an integer count type and an item type");
        p = {std::string(w[4]), *item_type, true, *count_type};
      } else if (w.size() == 3) {
        const auto type = ply_scalar_type(w[1]);
        if (!type) throw Error(at + "unknown property type '" + std::string(w[1]) + "'");
        p = {std::string(w[2]), *type, false, {}};
      } else {
        throw Error(at + "a property is 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE NAME'");
      }
      elements.back().properties.push_back(p);
    } else {
      throw Error(at + "unknown keyword '" + std::string(w[0]) + "'");
    }
  }
  if (format == Format::none) throw Error(where + ": the PLY header has no 'format'");
  const auto vertex = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) throw Error(where + ": the PLY file has no 'vertex' element");
  int axis_property[3] = {-1, -1, -1};
  for (std::size_t k = 0; k < vertex->properties.size(); ++k)
    for (int a = 0; a < 3; ++a)
      if (!vertex->properties[k].list && vertex->properties[k].name == std::string(1, static_cast<char>('x' + a)))
        axis_property[a] = static_cast<int>(k);
  if (*std::min_element(axis_property, axis_property + 3) < 0) throw Error(where + ": the PLY vertices have no x, y and z properties");
  if (vertex->count > max_ply_vertices)
    throw Error(where + " declares " + std::to_string(vertex->count) + " vertices, more than the " + std::to_string(max_ply_vertices) + " read");
  auto last = vertex;  // the elements read: up to the vertices, and on to the faces when asked for
  int index_property = -1;
  if (faces) {
    const auto face = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "face"; });
    if (face == elements.end()) throw Error(where + ": the PLY file has no 'face' element");
    for (std::size_t k = 0; k < face->properties.size(); ++k)
      if (face->properties[k].list && !face->properties[k].type.floating &&
          (face->properties[k].name == "vertex_indices" || face->properties[k].name == "vertex_index"))
        index_property = static_cast<int>(k);
    if (index_property < 0) throw Error(where + ": the PLY faces have no integer vertex_indices list");
    last = std::max(last, face);
  }
  const auto face_element = faces ? std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "face"; }) : elements.end();
  PlyContents out;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<double> list;
  // a polygon's vertex indices, checked, split into a fan
  auto add_polygon = [&]() {
    for (const double v : list)
      if (v < 0 || v >= static_cast<double>(vertex->count)) throw Error(where + ": a face names vertex " + std::to_string(v) + " of " + std::to_string(vertex->count));
    for (std::size_t k = 2; k < list.size(); ++k)
      triangles.emplace_back(static_cast<int>(list[0]), static_cast<int>(list[k - 1]), static_cast<int>(list[k]));
    if (triangles.size() > max_ply_triangles) throw Error(where + " has more than " + std::to_string(max_ply_triangles) + " triangles");
  };

  const std::string_view data = bytes.substr(pos);
  Points3& points = out.vertices;
  std::vector<double> values;
  auto finish = [&]() {
    out.triangles.resize(3, static_cast<Eigen::Index>(triangles.size()));
    for (std::size_t t = 0; t < triangles.size(); ++t) out.triangles.col(static_cast<Eigen::Index>(t)) = triangles[t];
    return out;
  };
  if (format == Format::ascii) {
    Tokens tokens(data);
    auto number = [&](const std::string& what) {
      const auto token = tokens.next();
      if (!token) throw Error(where + " ends before the " + what + " its header declares");
      const auto value = parse_number(*token);
      if (!value) throw Error(where + ": '" + std::string(*token) + "' in the " + what + " is not a number");
      return *value;
    };
    for (auto e = elements.begin(); e <= last; ++e) {
      // every value takes at least one character and a separator: a count past that is a lie
      if (e->count > tokens.remaining() / (2 * std::max<std::size_t>(1, e->properties.size())) + 1)
        throw Error(where + " declares " + std::to_string(e->count) + " " + e->name + " elements, more than its data holds");
      if (e == vertex) points.resize(3, static_cast<Eigen::Index>(e->count));
      for (std::uint64_t i = 0; i < e->count; ++i) {
        values.assign(e->properties.size(), 0.0);
        for (std::size_t k = 0; k < e->properties.size(); ++k) {
          const PlyProperty& p = e->properties[k];
          if (!p.list) {
            values[k] = number(e->name + " elements");
            continue;
          }
          const double length = number(e->name + " elements");
          if (!(length >= 0) || length != std::floor(length) || length > static_cast<double>(tokens.remaining()))
            throw Error(where + ": a list length of " + std::to_string(length) + " in the " + e->name + " elements");
          const bool indices = e == face_element && static_cast<int>(k) == index_property;
          if (indices) list.clear();
          for (std::uint64_t n = 0; n < static_cast<std::uint64_t>(length); ++n) {
            const double item = number(e->name + " elements");
            if (indices) list.push_back(item);
          }
          if (indices) add_polygon();
        }
        if (e == vertex)
          for (int a = 0; a < 3; ++a) points(a, static_cast<Eigen::Index>(i)) = values[static_cast<std::size_t>(axis_property[a])];
      }
    }
    return finish();
  }
  const bool big = format == Format::big;
  std::size_t offset = 0;
  for (auto e = elements.begin(); e <= last; ++e) {
    std::uint64_t least = 0;  // bytes of one element at the least (lists empty)
    for (const PlyProperty& p : e->properties) least += static_cast<std::uint64_t>(p.list ? p.count_type.size : p.type.size);
    if (least == 0 && e->count > 0) throw Error(where + ": the " + e->name + " element has no properties");
    if (e->count > (data.size() - offset) / std::max<std::uint64_t>(1, least))
      throw Error(where + " declares " + std::to_string(e->count) + " " + e->name + " elements, more than its " +
                  std::to_string(data.size() - offset) + " bytes of data hold");
    if (e == vertex) points.resize(3, static_cast<Eigen::Index>(e->count));
    for (std::uint64_t i = 0; i < e->count; ++i) {
      values.assign(e->properties.size(), 0.0);
      for (std::size_t k = 0; k < e->properties.size(); ++k) {
        const PlyProperty& p = e->properties[k];
        const ScalarType first = p.list ? p.count_type : p.type;
        if (data.size() - offset < static_cast<std::size_t>(first.size)) throw Error(where + " ends inside its " + e->name + " elements");
        const double value = read_scalar(data.data() + offset, first, big);
        offset += static_cast<std::size_t>(first.size);
        if (!p.list) {
          values[k] = value;
          continue;
        }
        if (value < 0 || value * p.type.size > static_cast<double>(data.size() - offset))
          throw Error(where + ": a list in its " + e->name + " elements runs past the end of the file");
        const std::size_t length = static_cast<std::size_t>(value);
        if (e == face_element && static_cast<int>(k) == index_property) {
          list.resize(length);
          for (std::size_t n = 0; n < length; ++n) list[n] = read_scalar(data.data() + offset + n * static_cast<std::size_t>(p.type.size), p.type, big);
          add_polygon();
        }
        offset += length * static_cast<std::size_t>(p.type.size);
      }
      if (e == vertex)
        for (int a = 0; a < 3; ++a) points(a, static_cast<Eigen::Index>(i)) = values[static_cast<std::size_t>(axis_property[a])];
    }
  }
  return finish();
}

}  // namespace detail

/// A PLY mesh's vertices and triangles from the file's bytes; `source` names it in errors.
inline PlyContents parse_ply_mesh(std::string_view bytes, const std::string& source) {
  return detail::parse_ply(bytes, "mesh file '" + source + "'", true);
}

}  // namespace tooluse
