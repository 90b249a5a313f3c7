#pragma once
// Procedural containers with known dimensions: surfaces of revolution with a wall thickness,
// open at the top. Used as simulation props and test fixtures.
#include <cmath>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/mesh.hpp"

namespace tooluse {

/// An open bowl or pot: a flat bottom of radius `bottom_radius`, walls flaring linearly to
/// `rim_radius` at height `depth` (inner surface), of thickness `wall`. The frame is at the centre
/// of the inner bottom, z up; the outer bottom sits at z = −wall.
struct BowlDimensions {
  double rim_radius = 0.08;
  double bottom_radius = 0.05;
  double depth = 0.06;
  double wall = 0.004;
  int segments = 48;

  void check() const {
    if (!(rim_radius > 0 && bottom_radius > 0 && depth > 0 && wall > 0) || !std::isfinite(rim_radius + bottom_radius + depth + wall))
      throw Error("bowl dimensions must be positive and finite");
    if (wall >= bottom_radius) throw Error("bowl wall thicker than its bottom radius");
    if (segments < 8 || segments > 4096) throw Error("bowl needs 8 to 4096 segments");
  }
  /// Inner radius at height z (0 ≤ z ≤ depth).
  double inner_radius(double z) const { return bottom_radius + (rim_radius - bottom_radius) * std::clamp(z / depth, 0.0, 1.0); }
  /// Inside the cavity: below the rim, above the bottom, inside the inner wall.
  bool contains(const Eigen::Vector3d& bowl_p) const {
    return bowl_p.z() >= 0 && bowl_p.z() <= depth && bowl_p.head<2>().norm() <= inner_radius(bowl_p.z());
  }
};

/// The bowl's closed surface: inner wall and bottom, rim, outer wall and bottom.
inline TriangleMesh make_bowl(const BowlDimensions& d) {
  d.check();
  // profile (r, z) from the inner bottom centre, up the inner wall, over the rim, down the outside
  const std::vector<Eigen::Vector2d> profile{{0.0, 0.0},
                                             {d.bottom_radius, 0.0},
                                             {d.rim_radius, d.depth},
                                             {d.rim_radius + d.wall, d.depth},
                                             {d.bottom_radius + d.wall, -d.wall},
                                             {0.0, -d.wall}};
  const int s = d.segments, rings = static_cast<int>(profile.size());
  TriangleMesh mesh;
  mesh.vertices.resize(3, rings * s);
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < s; ++k) {
      const double a = 2 * M_PI * k / s;
      mesh.vertices.col(r * s + k) = Eigen::Vector3d(profile[r].x() * std::cos(a), profile[r].x() * std::sin(a), profile[r].y());
    }
  std::vector<Eigen::Vector3i> faces;
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < s; ++k) {
      const int a = r * s + k, b = r * s + (k + 1) % s, c = (r + 1) * s + k, e = (r + 1) * s + (k + 1) % s;
      // the inner side faces the cavity, the outer side faces out: one winding serves both;
      // at the axis (radius 0) one of the two triangles would have no area
      if (profile[r].x() > 0) faces.emplace_back(a, c, b);
      if (profile[r + 1].x() > 0) faces.emplace_back(b, c, e);
    }
  mesh.faces.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t i = 0; i < faces.size(); ++i) mesh.faces.col(static_cast<Eigen::Index>(i)) = faces[i];
  return mesh;
}

/// The bowl as convex pieces, for simulators: one prism per wall segment (inner and outer wall
/// between two angles) and the bottom slab. 16 segments stay within 1.6 mm of an 8 cm circle;
/// each piece near a link is a GJK query every step, so fewer pieces collide faster.
inline std::vector<Points3> bowl_convex_pieces(const BowlDimensions& d, int segments = 16) {
  d.check();
  if (segments < 8 || segments > 4096) throw Error("bowl pieces need 8 to 4096 segments");
  std::vector<Points3> pieces;
  const int s = segments;
  Points3 bottom(3, 2 * s);
  for (int k = 0; k < s; ++k) {
    const double a0 = 2 * M_PI * k / s, a1 = 2 * M_PI * (k + 1) / s;
    Points3 wall(3, 8);
    int c = 0;
    for (double a : {a0, a1}) {
      const Eigen::Vector2d u(std::cos(a), std::sin(a));
      wall.col(c++) << d.bottom_radius * u, 0.0;                 // inner bottom
      wall.col(c++) << d.rim_radius * u, d.depth;                // inner rim
      wall.col(c++) << (d.rim_radius + d.wall) * u, d.depth;     // outer rim
      wall.col(c++) << (d.bottom_radius + d.wall) * u, -d.wall;  // outer bottom
    }
    pieces.push_back(wall);
    const Eigen::Vector2d u(std::cos(a0), std::sin(a0));
    bottom.col(2 * k) << (d.bottom_radius + d.wall) * u, -d.wall;
    bottom.col(2 * k + 1) << d.bottom_radius * u, 0.0;
  }
  pieces.push_back(bottom);
  return pieces;
}

}  // namespace tooluse
