#pragma once
// Surface sampling at (nearly) equal arc length, and triangle meshes, for superquadrics.
//
// Equal-angle sampling of sign(cos)|cos|^e crowds the points at the corners when e is small; here
// both the profile curve and the cross-section are traced densely and then resampled at equal
// arc length along the trace, which stays exact on the flat sides of box-like shapes.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/mesh.hpp"
#include "tooluse/superquadric/shapes.hpp"

namespace tooluse::superquadric {

namespace detail {

inline constexpr int kDenseTrace = 4096;

/// Cumulative arc length along a polyline of 2D points.
inline std::vector<double> cumulative_length(const std::vector<Eigen::Vector2d>& trace) {
  std::vector<double> length(trace.size(), 0.0);
  for (std::size_t i = 1; i < trace.size(); ++i) length[i] = length[i - 1] + (trace[i] - trace[i - 1]).norm();
  return length;
}

/// `count` points at equal arc length along the trace, both ends included (count >= 2).
inline std::vector<Eigen::Vector2d> resample(const std::vector<Eigen::Vector2d>& trace, int count) {
  const std::vector<double> length = cumulative_length(trace);
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(count));
  std::size_t segment = 1;
  for (int k = 0; k < count; ++k) {
    const double target = length.back() * k / (count - 1);
    while (segment + 1 < trace.size() && length[segment] < target) ++segment;
    const double span = length[segment] - length[segment - 1];
    const double t = span > 0.0 ? std::clamp((target - length[segment - 1]) / span, 0.0, 1.0) : 0.0;
    out.push_back(trace[segment - 1] + t * (trace[segment] - trace[segment - 1]));
  }
  return out;
}

/// The closed cross-section superellipse (a1 C^e2, a2 S^e2), traced once around.
inline std::vector<Eigen::Vector2d> cross_section_trace(double a1, double a2, double e2) {
  std::vector<Eigen::Vector2d> trace;
  trace.reserve(kDenseTrace + 1);
  for (int i = 0; i <= kDenseTrace; ++i) {
    const double omega = -std::numbers::pi + 2.0 * std::numbers::pi * i / kDenseTrace;
    trace.emplace_back(a1 * signed_pow(std::cos(omega), e2), a2 * signed_pow(std::sin(omega), e2));
  }
  return trace;
}

/// Rings of a surface of revolution-like shape: profile points (radial factor, z) at equal arc
/// length, each ring a scaled cross-section resampled at equal arc length.
inline Points3 sample_rings(const std::vector<Eigen::Vector2d>& profile_trace, double a1, double a2, double e2,
                            double arc_length) {
  if (!(arc_length > 0.0)) throw Error("sampling arc length must be positive");
  const double mean_radius = 0.5 * (a1 + a2);
  // The profile is traced with radial factor in [0, 1]; measure it in metres.
  std::vector<Eigen::Vector2d> metric = profile_trace;
  for (auto& p : metric) p.x() *= mean_radius;
  const double profile_length = cumulative_length(metric).back();
  const int rings = std::max(2, static_cast<int>(std::lround(profile_length / arc_length)) + 1);
  const std::vector<Eigen::Vector2d> ring_points = resample(metric, rings);
  const std::vector<Eigen::Vector2d> section = cross_section_trace(a1, a2, e2);
  const double perimeter = cumulative_length(section).back();
  std::vector<Eigen::Vector3d> points;
  for (const auto& ring : ring_points) {
    const double factor = ring.x() / mean_radius;
    const int count = static_cast<int>(std::lround(factor * perimeter / arc_length));
    if (count < 2) {
      points.emplace_back(0.0, 0.0, ring.y());
      continue;
    }
    const std::vector<Eigen::Vector2d> around = resample(section, count + 1);  // last repeats first
    for (int k = 0; k < count; ++k) points.emplace_back(factor * around[k].x(), factor * around[k].y(), ring.y());
  }
  return to_points(points);
}

}  // namespace detail

/// Points on the surface spaced about `arc_length` apart in both directions.
inline Points3 sample_surface(const Superellipsoid<double>& shape, double arc_length) {
  std::vector<Eigen::Vector2d> profile;
  profile.reserve(detail::kDenseTrace + 1);
  for (int i = 0; i <= detail::kDenseTrace; ++i) {
    const double eta = -std::numbers::pi / 2 + std::numbers::pi * i / detail::kDenseTrace;
    profile.emplace_back(signed_pow(std::cos(eta), shape.e1), shape.scale.z() * signed_pow(std::sin(eta), shape.e1));
  }
  return detail::sample_rings(profile, shape.scale.x(), shape.scale.y(), shape.e2, arc_length);
}

inline Points3 sample_surface(const Superparaboloid<double>& shape, double arc_length) {
  std::vector<Eigen::Vector2d> profile;
  profile.reserve(detail::kDenseTrace + 1);
  for (int i = 0; i <= detail::kDenseTrace; ++i) {
    const double s = static_cast<double>(i) / detail::kDenseTrace;
    profile.emplace_back(s, shape.scale.z() * std::pow(s, 2.0 / shape.e1));
  }
  return detail::sample_rings(profile, shape.scale.x(), shape.scale.y(), shape.e2, arc_length);
}

/// Deformed shapes: the base is sampled, then deformed (spacing stretches with the deformation).
template <class Base, class... D>
Points3 sample_surface(const Deformed<Base, D...>& shape, double arc_length) {
  Points3 points = sample_surface(shape.base, arc_length);
  for (Eigen::Index i = 0; i < points.cols(); ++i) points.col(i) = shape.from_base(points.col(i));
  return points;
}

template <class Shape>
Points3 sample_surface(const Posed<Shape>& posed, double arc_length) {
  const Points3 local = sample_surface(posed.shape, arc_length);
  return posed.world_T_shape * local;
}

/// A closed (superellipsoid) or open (superparaboloid) triangle mesh with `rings` latitude steps
/// and `segments` longitude steps, for export and pictures.
template <class Shape>
TriangleMesh triangle_mesh(const Shape& shape, int rings = 32, int segments = 64) {
  if (rings < 2 || segments < 3) throw Error("a superquadric mesh needs at least 2 rings and 3 segments");
  constexpr bool closed = requires { shape.support_point(Vec3<double>{}); } ||
                          requires { shape.base.support_point(Vec3<double>{}); };
  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>((rings + 1) * segments));
  for (int j = 0; j <= rings; ++j) {
    const double u = closed ? -std::numbers::pi / 2 + std::numbers::pi * j / rings : static_cast<double>(j) / rings;
    for (int k = 0; k < segments; ++k) {
      const double omega = -std::numbers::pi + 2.0 * std::numbers::pi * k / segments;
      mesh.vertices.col(j * segments + k) = shape.surface_point(u, omega);
    }
  }
  mesh.faces.resize(3, static_cast<Eigen::Index>(2 * rings * segments));
  Eigen::Index f = 0;
  for (int j = 0; j < rings; ++j) {
    for (int k = 0; k < segments; ++k) {
      const int a = j * segments + k, b = j * segments + (k + 1) % segments;
      const int c = a + segments, d = b + segments;
      mesh.faces.col(f++) = Eigen::Vector3i(a, b, d);
      mesh.faces.col(f++) = Eigen::Vector3i(a, d, c);
    }
  }
  return mesh;
}

template <class Shape>
TriangleMesh triangle_mesh(const Posed<Shape>& posed, int rings = 32, int segments = 64) {
  TriangleMesh mesh = triangle_mesh(posed.shape, rings, segments);
  mesh.vertices = posed.world_T_shape * mesh.vertices;
  return mesh;
}

}  // namespace tooluse::superquadric
