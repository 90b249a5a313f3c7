#pragma once
// A simulated depth camera: renders a mesh's depth from a camera pose (a z-buffer, which is what
// casting one ray per pixel gives), adds depth-dependent noise and back-projects the pixels into
// a partial point cloud. Every point remembers the face it hit, so part labels carry over.
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/core/random.hpp"
#include "tooluse/geometry/frames.hpp"
#include "tooluse/geometry/mesh.hpp"

namespace tooluse {

/// Pinhole depth camera, optical frame: z forward, x right, y down. The noise model is the
/// usual structured-light one, sigma(z) = noise_constant + noise_quadratic z^2.
struct DepthCamera {
  int width = 320;
  int height = 240;
  double vertical_fov = 45.0 * std::numbers::pi / 180.0;
  double min_range = 0.05, max_range = 4.0;
  double noise_constant = 0.0003;   ///< metres
  double noise_quadratic = 0.0012;  ///< metres per square metre of range

  void check() const {
    if (width < 2 || height < 2 || width > 8192 || height > 8192) throw Error("depth camera size must be 2 to 8192 pixels");
    if (!(vertical_fov > 0 && vertical_fov < std::numbers::pi)) throw Error("depth camera field of view must be in (0, pi)");
    if (!(min_range > 0 && max_range > min_range)) throw Error("depth camera ranges must satisfy 0 < min < max");
    if (!(noise_constant >= 0 && noise_quadratic >= 0)) throw Error("depth camera noise must not be negative");
  }
  double focal() const { return 0.5 * height / std::tan(0.5 * vertical_fov); }
};

struct Scan {
  Points3 points;          ///< in the mesh's frame
  std::vector<int> faces;  ///< the face each point lies on
  Points3 viewpoints;      ///< camera centres, one column per view
};

/// The camera pose at `eye` looking at `target`, with image "up" as close to `up` as possible.
inline Eigen::Isometry3d look_at(const Vector3& eye, const Vector3& target, const Vector3& up = Vector3::UnitZ()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_axes(2, target - eye, 1, -up);  // image y points down
  T.translation() = eye;
  return T;
}

/// One view of `mesh` from `world_T_camera`. Deterministic for a seed.
inline Scan scan_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& world_T_camera, const DepthCamera& camera = {},
                      std::uint64_t seed = 0) {
  camera.check();
  if (mesh.faces.cols() == 0) throw Error("cannot scan a mesh without faces");
  if (!mesh.vertices.allFinite()) throw Error("cannot scan a mesh with non-finite vertices");
  const double f = camera.focal(), cx = 0.5 * camera.width, cy = 0.5 * camera.height;
  const Points3 camera_p = world_T_camera.inverse() * mesh.vertices;
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  std::vector<double> depth(pixels, std::numeric_limits<double>::infinity());
  std::vector<int> hit(pixels, -1);
  for (Eigen::Index k = 0; k < mesh.faces.cols(); ++k) {
    Eigen::Vector3d u[3];
    bool in_front = true;
    for (int i = 0; i < 3; ++i) {
      const Vector3 p = camera_p.col(mesh.faces(i, k));
      if (p.z() < camera.min_range) in_front = false;
      u[i] = {f * p.x() / p.z() + cx, f * p.y() / p.z() + cy, 1.0 / p.z()};
    }
    if (!in_front) continue;  // a triangle crossing the near plane is dropped whole
    const double area = (u[1].x() - u[0].x()) * (u[2].y() - u[0].y()) - (u[2].x() - u[0].x()) * (u[1].y() - u[0].y());
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({u[0].x(), u[1].x(), u[2].x()}))));
    const int x1 = std::min(camera.width - 1, static_cast<int>(std::ceil(std::max({u[0].x(), u[1].x(), u[2].x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({u[0].y(), u[1].y(), u[2].y()}))));
    const int y1 = std::min(camera.height - 1, static_cast<int>(std::ceil(std::max({u[0].y(), u[1].y(), u[2].y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((u[1].x() - px) * (u[2].y() - py) - (u[2].x() - px) * (u[1].y() - py)) / area;
        const double w1 = ((u[2].x() - px) * (u[0].y() - py) - (u[0].x() - px) * (u[2].y() - py)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = 1.0 / (w0 * u[0].z() + w1 * u[1].z() + w2 * u[2].z());  // 1/z is linear on screen
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(x);
        if (z < depth[i]) {
          depth[i] = z;
          hit[i] = static_cast<int>(k);
        }
      }
  }
  Rng rng(seed);
  std::vector<Vector3> points;
  Scan scan;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(x);
      if (hit[i] < 0 || depth[i] > camera.max_range) continue;
      const double z = depth[i] + (camera.noise_constant + camera.noise_quadratic * depth[i] * depth[i]) * rng.normal();
      points.push_back(world_T_camera * Vector3((x + 0.5 - cx) * z / f, (y + 0.5 - cy) * z / f, z));
      scan.faces.push_back(hit[i]);
    }
  scan.points = to_points(points);
  scan.viewpoints = world_T_camera.translation();
  return scan;
}

/// Several views merged into one cloud (a robot moving its head, or a turntable).
inline Scan scan_mesh(const TriangleMesh& mesh, const std::vector<Eigen::Isometry3d>& world_T_cameras,
                      const DepthCamera& camera = {}, std::uint64_t seed = 0) {
  if (world_T_cameras.empty()) throw Error("a scan needs at least one camera pose");
  Scan all;
  all.viewpoints.resize(3, static_cast<Eigen::Index>(world_T_cameras.size()));
  std::vector<Points3> parts;
  for (std::size_t v = 0; v < world_T_cameras.size(); ++v) {
    Scan one = scan_mesh(mesh, world_T_cameras[v], camera, seed + 7919 * v);
    all.faces.insert(all.faces.end(), one.faces.begin(), one.faces.end());
    all.viewpoints.col(static_cast<Eigen::Index>(v)) = one.viewpoints.col(0);
    parts.push_back(std::move(one.points));
  }
  all.points = concatenate(parts);
  return all;
}

/// How the episode's objects are scanned, the same for `tooluse run`, `tooluse features` and
/// the demo: the tool alone on a turntable, the scene on the table from the robot's head.
struct ScanPlan {
  DepthCamera camera{};
  double turntable_range = 0.5;  ///< m from the tool's box centre to the camera
  /// The head's views: the camera link's origin plus each of these (world frame), looking at the
  /// container; a second view from the side sees behind a tall rim.
  std::vector<Vector3> head_offsets{Vector3::Zero(), Vector3(0, -0.25, 0)};

  /// Six views around the box centre of `mesh`, alternately from below and above.
  std::vector<Eigen::Isometry3d> turntable(const TriangleMesh& mesh) const {
    const Vector3 centre = 0.5 * (mesh.vertices.rowwise().minCoeff() + mesh.vertices.rowwise().maxCoeff());
    std::vector<Eigen::Isometry3d> views;
    for (int k = 0; k < 6; ++k) {
      const double a = 2 * std::numbers::pi * k / 6, e = (k % 2 ? 0.6 : -0.4);
      const Vector3 eye = centre + turntable_range * Vector3(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
      views.push_back(look_at(eye, centre, std::abs(std::sin(e)) > 0.99 ? Vector3::UnitX() : Vector3::UnitZ()));
    }
    return views;
  }
  std::vector<Eigen::Isometry3d> head(const Vector3& eye, const Vector3& target) const {
    std::vector<Eigen::Isometry3d> views;
    for (const Vector3& offset : head_offsets) views.push_back(look_at(eye + offset, target));
    return views;
  }
  /// A tool's cloud as the episode sees it, in the mesh's frame.
  Points3 scan_tool(const TriangleMesh& mesh, std::uint64_t seed) const { return scan_mesh(mesh, turntable(mesh), camera, seed).points; }
};

}  // namespace tooluse
