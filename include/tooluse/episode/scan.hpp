#pragma once
// Where the episode stands a container and how its head camera sees it, for callers outside an
// episode too (`tooluse features`, the demo): the same views, the same seed, the same cloud.
#include "tooluse/core/random.hpp"
#include "tooluse/episode/robot.hpp"
#include "tooluse/episode/scene.hpp"
#include "tooluse/geometry/primitives.hpp"
#include "tooluse/sim/world.hpp"

namespace tooluse::episode {

/// The pose that stands `mesh` on the table turned by `yaw` about the vertical: its footprint's
/// centre (once turned) at `place`, its lowest point on the table top.
inline Eigen::Isometry3d standing_at(const TriangleMesh& mesh, const Vector3d& place, double yaw = 0) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3Xd turned = R * mesh.vertices;
  const Vector3 lo = turned.rowwise().minCoeff(), hi = turned.rowwise().maxCoeff();
  Eigen::Isometry3d world_T_mesh = Eigen::Isometry3d::Identity();
  world_T_mesh.linear() = R;
  world_T_mesh.translation() = place - Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z());
  return world_T_mesh;
}

/// How the container stands in an episode: its footprint centre's offset from the table top's
/// centre and its turn about the vertical, the options' own plus the seed's draw within their
/// spreads.
struct ContainerPlacement {
  Vector3d offset = Vector3d::Zero();
  double yaw = 0;
};
inline ContainerPlacement container_placement(const EpisodeOptions& options) {
  ContainerPlacement p{options.container_offset, options.container_yaw};
  if (options.container_yaw_spread > 0 || (options.container_offset_spread.array() > 0).any()) {
    Rng rng(options.seed ^ 0x5ce7e5ce7e5ce7eULL);  // a stream of its own: the scans draw as they did
    p.yaw += rng.uniform(-options.container_yaw_spread, options.container_yaw_spread);
    p.offset.x() += rng.uniform(-options.container_offset_spread.x(), options.container_offset_spread.x());
    p.offset.y() += rng.uniform(-options.container_offset_spread.y(), options.container_offset_spread.y());
  }
  return p;
}

/// Where the container stands in an episode with these options: the table's top centre plus
/// its placement's offset, the table `options.base_advance` closer.
inline Vector3d container_place(const EpisodeOptions& options) {
  Vector3d table_top = sim::WorldOptions{}.table_top_centre;
  table_top.x() -= options.base_advance;
  return table_top + container_placement(options).offset;
}

/// A container's cloud as the robot's head camera sees it in an episode, in the object's frame:
/// it stands where its simulated mesh would, and the camera sees `object.seen_mesh()`.
inline Points3 head_scan(const EpisodeObject& object, const RobotSetup& robot = bundled_pr2(), const EpisodeOptions& options = {}) {
  const TriangleMesh& seen_mesh = object.seen_mesh();
  if (object.mesh.faces.cols() == 0 || seen_mesh.faces.cols() == 0) throw Error("the container's mesh has no faces to scan");
  const Vector3d place = container_place(options);
  const Eigen::Isometry3d world_T_mesh = standing_at(object.mesh, place, container_placement(options).yaw);
  const TriangleMesh in_world = transformed(seen_mesh, Eigen::Affine3d(world_T_mesh.matrix()));
  const Points3 seen = scan_mesh(in_world, options.scan.head(robot.world_p_camera, place), options.scan.camera, options.seed + 1).points;
  return world_T_mesh.inverse() * seen;
}
inline Points3 head_scan(const TriangleMesh& mesh, const RobotSetup& robot = bundled_pr2(), const EpisodeOptions& options = {}) {
  return head_scan(EpisodeObject{"", mesh, std::nullopt, std::nullopt}, robot, options);
}

}  // namespace tooluse::episode
