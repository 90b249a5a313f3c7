#pragma once
// Questions asked of a perceived container: the most its depth can be, how deep its contents lie
// in a new cloud, and the rim point nearest a point. Cheap geometry on a ContainerModel, apart
// from the fitting that builds it (container.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/core/statistics.hpp"
#include "tooluse/perception/types.hpp"

namespace tooluse::perception {

/// The most the container's depth can be: from the rim down to the lowest point of its cloud (an
/// inner bottom lies no lower than the outside seen). The bound that matters when the bottom was
/// hidden (`depth_is_lower_bound`).
inline double depth_bound(const ContainerModel& container) {
  const Vector3 up = container.rim.normal.normalized();
  double deepest = container.depth;
  for (Eigen::Index i = 0; i < container.points.cols(); ++i) deepest = std::max(deepest, -up.dot(container.points.col(i) - container.rim.centre));
  return deepest;
}

/// How far below the rim the contents' surface lies, from a cloud taken with the contents in
/// (the container's model and the cloud in one frame): the median height of the points seen
/// through the middle of the aperture (within `inner_fraction` of the rim's smaller semi-axis),
/// where only the contents or the bottom can be, never the wall. Through a narrow neck the head's
/// slant shows the contents off the middle; with fewer than `min_points` there, the points within
/// `neck_fraction` count (gen:jar:0 on scan seed 1: 1 point within 0.6, 33 within 0.85, their
/// median 4.35 cm down against 4.1–4.4 cm where the middle was seen). The bottom's depth when
/// the container is empty; negative when the contents are heaped above the rim; nullopt when
/// fewer than `min_points` are seen there too.
inline std::optional<double> contents_depth(const ContainerModel& container, const Points3& cloud, double inner_fraction = 0.6,
                                            int min_points = 10, double neck_fraction = 0.85) {
  if (!cloud.allFinite()) throw Error("contents_depth: the cloud has a non-finite point");
  if (!(inner_fraction > 0 && inner_fraction <= 1) || !(neck_fraction > 0 && neck_fraction <= 1))
    throw Error("contents_depth: inner_fraction and neck_fraction must be in (0, 1]");
  const Rim& r = container.rim;
  const Vector3 up = r.normal.normalized();
  // a hidden bottom gives only a lower bound on the depth: contents may lie below it
  const double deepest = container.depth_is_lower_bound ? depth_bound(container) : container.depth;
  for (const double fraction : {inner_fraction, std::max(inner_fraction, neck_fraction)}) {
    const double reach = fraction * std::min(r.a, r.b);
    std::vector<double> heights;
    for (Eigen::Index i = 0; i < cloud.cols(); ++i) {
      const Vector3 d = cloud.col(i) - r.centre;
      const double h = up.dot(d);
      // above the rim only as high as a heap could stand: the arm or a tool over the opening is not contents
      if ((d - h * up).norm() < reach && h > -(deepest + 3 * container.voxel_size) && h < r.radius()) heights.push_back(h);
    }
    if (static_cast<int>(heights.size()) >= min_points) return -percentile(std::move(heights), 0.5);
  }
  return std::nullopt;
}

/// The seen points that stand out beyond the rim at `edge` (a handle, a spout): farther out than
/// `clearance` past it, at most `reach`, within `half_width` to either side of the outward
/// direction and from `below` under the rim's plane to `above` over it. A wall up to 1 cm thick
/// and a flared lip stay within the 1.5 cm clearance; the outer wall of a belly wider than the
/// mouth lies lower than 1.5 cm.
struct BeyondRim {
  double clearance = 0.015, reach = 0.06, half_width = 0.03, below = 0.015, above = 0.03;
};
inline int points_beyond_rim(const ContainerModel& container, const Vector3& edge, const BeyondRim& box = {}) {
  if (!edge.allFinite()) throw Error("points_beyond_rim: the edge point must be finite");
  const Rim& r = container.rim;
  const Vector3 up = r.normal.normalized();
  Vector3 out = edge - r.centre;
  out -= out.dot(up) * up;
  if (out.norm() < 1e-9) return 0;
  out.normalize();
  const Vector3 side = up.cross(out);
  int count = 0;
  for (Eigen::Index i = 0; i < container.points.cols(); ++i) {
    const Vector3 d = container.points.col(i) - edge;
    const double along = d.dot(out), h = d.dot(up);
    count += along > box.clearance && along < box.reach && std::abs(d.dot(side)) < box.half_width && h > -box.below && h < box.above;
  }
  return count;
}

/// The rim point nearest `query` (measured in the rim's plane; any point works, inside or out).
inline Vector3 edge_point(const ContainerModel& container, const Vector3& query) {
  if (!query.allFinite()) throw Error("edge_point query must be finite");
  const Rim& r = container.rim;
  const Vector3 d = query - r.centre;
  const Vector3 in_plane = d - d.dot(r.normal) * r.normal;
  if (in_plane.norm() < 1e-9) return r.at(0.0);
  const Vector3 q = r.centre + in_plane;
  constexpr int kSamples = 720;
  double best_t = 0, best = 1e300;
  for (int k = 0; k < kSamples; ++k) {
    const double t = 2 * std::numbers::pi * k / kSamples;
    const double dist = (r.at(t) - q).squaredNorm();
    if (dist < best) {
      best = dist;
      best_t = t;
    }
  }
  double lo = best_t - 2 * std::numbers::pi / kSamples, hi = best_t + 2 * std::numbers::pi / kSamples;
  for (int it = 0; it < 40; ++it) {  // golden section on the bracketing interval
    const double m1 = hi - 0.618033988749895 * (hi - lo), m2 = lo + 0.618033988749895 * (hi - lo);
    if ((r.at(m1) - q).squaredNorm() < (r.at(m2) - q).squaredNorm()) hi = m2;
    else lo = m1;
  }
  return r.at(0.5 * (lo + hi));
}

}  // namespace tooluse::perception
