#pragma once
// Clouds with ground-truth part labels from the procedural kitchen: complete (area-uniform
// samples of every part) and single-view scans (the simulated depth camera).
#include <Eigen/Geometry>
#include <cstdio>
#include <vector>

#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/scanner.hpp"

namespace test_support {

struct LabelledCloud {
  tooluse::Points3 points;
  std::vector<int> labels;
};

inline LabelledCloud complete_cloud(const tooluse::LabelledObject& object, Eigen::Index count, std::uint64_t seed) {
  const double area = object.mesh().area();
  std::vector<tooluse::Points3> parts;
  LabelledCloud out;
  for (std::size_t k = 0; k < object.parts.size(); ++k) {
    const Eigen::Index n = static_cast<Eigen::Index>(static_cast<double>(count) * object.parts[k].mesh.area() / area) + 1;
    parts.push_back(tooluse::sample_surface(object.parts[k].mesh, n, seed + k));
    out.labels.insert(out.labels.end(), static_cast<std::size_t>(n), static_cast<int>(k));
  }
  out.points = tooluse::concatenate(parts);
  return out;
}

/// One view from `direction` (from the object's centre towards the camera), 0.5 m away.
inline LabelledCloud scanned_cloud(const tooluse::LabelledObject& object, const Eigen::Vector3d& direction, std::uint64_t seed,
                                   double distance = 0.5) {
  const tooluse::TriangleMesh mesh = object.mesh();
  const Eigen::Vector3d centre = 0.5 * (mesh.vertices.rowwise().maxCoeff() + mesh.vertices.rowwise().minCoeff());
  const Eigen::Vector3d eye = centre + distance * direction.normalized();
  const Eigen::Vector3d up = std::abs(direction.normalized().z()) > 0.95 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  const tooluse::Scan scan = tooluse::scan_mesh(mesh, tooluse::look_at(eye, centre, up), tooluse::DepthCamera{}, seed);
  const std::vector<int> face_labels = object.face_labels();
  LabelledCloud out;
  out.points = scan.points;
  for (int f : scan.faces) out.labels.push_back(face_labels[static_cast<std::size_t>(f)]);
  return out;
}

/// The label of the nearest labelled point, for every query point (brute force: tests only).
inline std::vector<int> transfer_labels(const LabelledCloud& from, const tooluse::Points3& to) {
  std::vector<int> out(static_cast<std::size_t>(to.cols()));
  for (Eigen::Index i = 0; i < to.cols(); ++i) {
    Eigen::Index best = 0;
    (from.points.colwise() - to.col(i)).colwise().squaredNorm().minCoeff(&best);
    out[static_cast<std::size_t>(i)] = from.labels[static_cast<std::size_t>(best)];
  }
  return out;
}

inline LabelledCloud transformed(const LabelledCloud& c, const Eigen::Isometry3d& T) { return {T * c.points, c.labels}; }

}  // namespace test_support
