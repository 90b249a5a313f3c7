#pragma once
// Where the episode stands a container and how its head camera sees it, for callers outside an
// episode too (`tooluse features`, the demo): the same views, the same seed, the same cloud.
#include "tooluse/episode/robot.hpp"
#include "tooluse/episode/scene.hpp"
#include "tooluse/geometry/primitives.hpp"
#include "tooluse/sim/world.hpp"

namespace tooluse::episode {

/// The pose that stands `mesh` on the table: its footprint's centre at `place`, its lowest point
/// on the table top.
inline Eigen::Isometry3d standing_at(const TriangleMesh& mesh, const Vector3d& place) {
  const Vector3 lo = mesh.vertices.rowwise().minCoeff(), hi = mesh.vertices.rowwise().maxCoeff();
  Eigen::Isometry3d world_T_mesh = Eigen::Isometry3d::Identity();
  world_T_mesh.translation() = place - Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z());
  return world_T_mesh;
}

/// Where the container stands in an episode with these options: the table's top centre plus
/// `options.container_offset`, the table `options.base_advance` closer.
inline Vector3d container_place(const EpisodeOptions& options) {
  Vector3d table_top = sim::WorldOptions{}.table_top_centre;
  table_top.x() -= options.base_advance;
  return table_top + options.container_offset;
}

/// A container's cloud as the robot's head camera sees it in an episode, in the object's frame:
/// it stands where its simulated mesh would, and the camera sees `object.seen_mesh()`.
inline Points3 head_scan(const EpisodeObject& object, const RobotSetup& robot = bundled_pr2(), const EpisodeOptions& options = {}) {
  const TriangleMesh& seen_mesh = object.seen_mesh();
  if (object.mesh.faces.cols() == 0 || seen_mesh.faces.cols() == 0) throw Error("the container's mesh has no faces to scan");
  const Vector3d place = container_place(options);
  const Eigen::Isometry3d world_T_mesh = standing_at(object.mesh, place);
  const TriangleMesh in_world = transformed(seen_mesh, Eigen::Affine3d(world_T_mesh.matrix()));
  const Points3 seen = scan_mesh(in_world, options.scan.head(robot.world_p_camera, place), options.scan.camera, options.seed + 1).points;
  return world_T_mesh.inverse() * seen;
}
inline Points3 head_scan(const TriangleMesh& mesh, const RobotSetup& robot = bundled_pr2(), const EpisodeOptions& options = {}) {
  return head_scan(EpisodeObject{"", mesh, std::nullopt, std::nullopt}, robot, options);
}

}  // namespace tooluse::episode
