#pragma once
// Closed triangle meshes of simple solids, the parts procedural objects are made of: boxes,
// extruded convex polygons, surfaces of revolution (optionally stretched into ellipses), tubes
// along circular arcs; and the operations to place and merge them.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/mesh.hpp"

namespace tooluse {

namespace detail {
inline TriangleMesh mesh_from(const std::vector<Vector3>& vertices, const std::vector<Eigen::Vector3i>& faces) {
  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i) mesh.vertices.col(static_cast<Eigen::Index>(i)) = vertices[i];
  mesh.faces.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t i = 0; i < faces.size(); ++i) mesh.faces.col(static_cast<Eigen::Index>(i)) = faces[i];
  return mesh;
}
}  // namespace detail

/// The mesh moved by `T` (a rigid motion or any affine map that keeps orientation).
inline TriangleMesh transformed(TriangleMesh mesh, const Eigen::Affine3d& T) {
  mesh.vertices = T * mesh.vertices;
  return mesh;
}

/// `a` and `b` in one mesh (no boolean union: faces of both are kept).
inline TriangleMesh merged(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh out;
  out.vertices.resize(3, a.vertices.cols() + b.vertices.cols());
  out.vertices << a.vertices, b.vertices;
  out.faces.resize(3, a.faces.cols() + b.faces.cols());
  out.faces << a.faces, (b.faces.array() + static_cast<int>(a.vertices.cols())).matrix();
  return out;
}

/// A convex polygon (counter-clockwise in xy) extruded from z = -thickness/2 to +thickness/2.
inline TriangleMesh make_prism(const std::vector<Eigen::Vector2d>& polygon, double thickness) {
  const int n = static_cast<int>(polygon.size());
  if (n < 3) throw Error("a prism needs a polygon of at least 3 corners");
  if (!(thickness > 0) || !std::isfinite(thickness)) throw Error("a prism needs a positive thickness");
  double twice_area = 0;
  for (int i = 0; i < n; ++i) {
    const auto& p = polygon[static_cast<std::size_t>(i)];
    const auto& q = polygon[static_cast<std::size_t>((i + 1) % n)];
    twice_area += p.x() * q.y() - q.x() * p.y();
  }
  if (!(twice_area > 0)) throw Error("a prism's polygon must be counter-clockwise with positive area");
  std::vector<Vector3> v;
  for (int i = 0; i < n; ++i) v.emplace_back(polygon[static_cast<std::size_t>(i)].x(), polygon[static_cast<std::size_t>(i)].y(), -thickness / 2);
  for (int i = 0; i < n; ++i) v.emplace_back(polygon[static_cast<std::size_t>(i)].x(), polygon[static_cast<std::size_t>(i)].y(), thickness / 2);
  std::vector<Eigen::Vector3i> f;
  for (int i = 1; i + 1 < n; ++i) {
    f.emplace_back(0, i + 1, i);          // bottom, seen from below
    f.emplace_back(n, n + i, n + i + 1);  // top
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    f.emplace_back(i, j, n + j);
    f.emplace_back(i, n + j, n + i);
  }
  return detail::mesh_from(v, f);
}

/// An axis-aligned box of the given edge lengths, centred at the origin.
inline TriangleMesh make_box(const Vector3& size) {
  if (!(size.array() > 0).all() || !size.allFinite()) throw Error("a box needs positive finite edge lengths");
  const double x = size.x() / 2, y = size.y() / 2;
  return make_prism({{-x, -y}, {x, -y}, {x, y}, {-x, y}}, size.z());
}

/// The surface swept by a profile of (radius, z) points turned about the z axis, stretched by
/// `stretch_x`, `stretch_y` (an elliptic cross-section). Closed when the profile starts and ends
/// on the axis; the profile runs so that the solid lies to its right, seen from outside
/// (inner bottom centre up the inside, then down the outside, for a vessel).
inline TriangleMesh make_revolved(const std::vector<Eigen::Vector2d>& profile, int segments, double stretch_x = 1.0,
                                  double stretch_y = 1.0) {
  if (profile.size() < 2) throw Error("a surface of revolution needs at least 2 profile points");
  if (segments < 3 || segments > 4096) throw Error("a surface of revolution needs 3 to 4096 segments");
  for (const auto& p : profile)
    if (!(p.x() >= 0) || !p.allFinite()) throw Error("profile radii must be finite and not negative");
  const int s = segments, rings = static_cast<int>(profile.size());
  std::vector<Vector3> v;
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < s; ++k) {
      const double a = 2 * std::numbers::pi * k / s;
      const auto& p = profile[static_cast<std::size_t>(r)];
      v.emplace_back(stretch_x * p.x() * std::cos(a), stretch_y * p.x() * std::sin(a), p.y());
    }
  std::vector<Eigen::Vector3i> f;
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < s; ++k) {
      const int a = r * s + k, b = r * s + (k + 1) % s, c = (r + 1) * s + k, e = (r + 1) * s + (k + 1) % s;
      // at the axis (radius 0) one of the two triangles would have no area
      if (profile[static_cast<std::size_t>(r)].x() > 0) f.emplace_back(a, c, b);
      if (profile[static_cast<std::size_t>(r + 1)].x() > 0) f.emplace_back(b, c, e);
    }
  return detail::mesh_from(v, f);
}

/// An open vessel's closed surface: the inner profile (radius, z) from the inner bottom centre
/// (0, 0) up to the rim, a flat rim of width `wall`, and the outside `wall` further out.
inline TriangleMesh make_vessel(const std::vector<Eigen::Vector2d>& inner_profile, double wall, int segments,
                                double stretch_x = 1.0, double stretch_y = 1.0) {
  if (inner_profile.size() < 2 || inner_profile.front().x() != 0.0)
    throw Error("a vessel profile starts at the inner bottom centre (0, 0) and has at least 2 points");
  if (!(wall > 0) || !std::isfinite(wall)) throw Error("a vessel needs a positive wall thickness");
  const std::size_t n = inner_profile.size();
  std::vector<Eigen::Vector2d> outer(n);
  auto normal_of = [&](std::size_t from) {  // outward normal of the segment from -> from + 1
    const Eigen::Vector2d d = inner_profile[from + 1] - inner_profile[from];
    return Eigen::Vector2d(d.y(), -d.x()).normalized();
  };
  for (std::size_t i = 1; i + 1 < n; ++i) {  // mitred offset: the wall keeps its thickness at corners
    const Eigen::Vector2d a = normal_of(i - 1), b = normal_of(i);
    outer[i] = inner_profile[i] + wall * (a + b) / std::max(1.0 + a.dot(b), 1e-3);
  }
  outer.front() = {0.0, -wall};
  outer.back() = {inner_profile.back().x() + wall, inner_profile.back().y()};  // a flat rim
  std::vector<Eigen::Vector2d> profile(inner_profile.begin(), inner_profile.end());
  for (std::size_t i = n; i-- > 0;) profile.push_back(outer[i]);
  return make_revolved(profile, segments, stretch_x, stretch_y);
}

/// A half shell of an ellipsoid open at z = 0 (semi-axes a, b across, depth c below), of wall
/// `thickness`: a spoon's or ladle's bowl. The opening faces +z.
inline TriangleMesh make_shell(double a, double b, double c, double thickness, int rings = 12, int segments = 32) {
  if (!(a > thickness && b > thickness && c > thickness && thickness > 0)) throw Error("a shell needs a, b, c > thickness > 0");
  std::vector<Eigen::Vector2d> profile;  // unit radius, stretched by a and b afterwards
  for (int i = 0; i <= rings; ++i) {      // inner surface from the bottom up
    const double t = 0.5 * std::numbers::pi * i / rings;
    profile.emplace_back((1.0 - thickness / a) * std::sin(t), -(c - thickness) * std::cos(t));
  }
  for (int i = rings; i >= 0; --i) {  // outer surface from the rim down
    const double t = 0.5 * std::numbers::pi * i / rings;
    profile.emplace_back(std::sin(t), -c * std::cos(t));
  }
  return make_revolved(profile, segments, a, b);
}

/// A tube of radius `r` along a circular arc of radius `R` in the xz plane, centred at the origin,
/// from angle `from` to `to` (radians from +x towards +z), with flat end caps: a mug's handle.
inline TriangleMesh make_tube_arc(double R, double r, double from, double to, int rings = 24, int segments = 12) {
  if (!(R > r && r > 0) || !(to > from)) throw Error("a tube arc needs R > r > 0 and to > from");
  std::vector<Vector3> v;
  for (int i = 0; i <= rings; ++i) {
    const double t = from + (to - from) * i / rings;
    const Vector3 centre(R * std::cos(t), 0, R * std::sin(t)), radial(std::cos(t), 0, std::sin(t)), side(0, 1, 0);
    for (int k = 0; k < segments; ++k) {
      const double a = 2 * std::numbers::pi * k / segments;
      v.push_back(centre + r * (std::cos(a) * radial + std::sin(a) * side));
    }
  }
  const int first_cap = static_cast<int>(v.size());
  v.emplace_back(R * std::cos(from), 0, R * std::sin(from));
  v.emplace_back(R * std::cos(to), 0, R * std::sin(to));
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < rings; ++i)
    for (int k = 0; k < segments; ++k) {
      const int a = i * segments + k, b = i * segments + (k + 1) % segments, c = a + segments, e = b + segments;
      f.emplace_back(a, b, c);
      f.emplace_back(b, e, c);
    }
  for (int k = 0; k < segments; ++k) {
    f.emplace_back(first_cap, (k + 1) % segments, k);
    f.emplace_back(first_cap + 1, rings * segments + k, rings * segments + (k + 1) % segments);
  }
  return detail::mesh_from(v, f);
}

}  // namespace tooluse
