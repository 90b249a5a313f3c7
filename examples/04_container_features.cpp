// 04: the features of a container: opening, rim, depth and the rim point nearest a tool.
// A procedural bowl, stored upside down, is scanned from the robot's side; the rim is read from
// the points (not from a fitted shape) and the depth is measured, not assumed.
#include <cstdio>
#include <numbers>

#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/io/features_picture.hpp"
#include "tooluse/perception/pipeline.hpp"

int main() {
  const tooluse::ProceduralContainer bowl = tooluse::kitchen_container("bowl");
  const Eigen::Isometry3d world_T_bowl(Eigen::Translation3d(0.8, 0.1, 0.9) * Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 1, 0).normalized()));
  const tooluse::TriangleMesh mesh = tooluse::transformed(bowl.object.mesh(), Eigen::Affine3d(world_T_bowl.matrix()));
  const Eigen::Vector3d rim = world_T_bowl * bowl.truth.rim_centre, axis = world_T_bowl.linear() * bowl.truth.opening_axis;
  const tooluse::Scan scan = tooluse::scan_mesh(mesh, tooluse::look_at(rim + 0.7 * (axis + 0.5 * axis.unitOrthogonal()).normalized(), rim),
                                                tooluse::DepthCamera{}, 1);

  const auto r = tooluse::perception::perceive_container(scan.points);
  const auto& m = r.model;
  std::printf("%ld scanned points in %.1f ms\n", static_cast<long>(scan.points.cols()), r.time_ms);
  std::printf("  opening axis  %.3f %.3f %.3f (truth %.3f %.3f %.3f)\n", m.rim.normal.x(), m.rim.normal.y(), m.rim.normal.z(), axis.x(),
              axis.y(), axis.z());
  std::printf("  rim centre    error %.1f mm, radius %.1f mm (truth %.1f)\n", 1000 * (m.rim.centre - rim).norm(), 1000 * m.rim.radius(),
              1000 * bowl.truth.rim_radius);
  std::printf("  depth         %.1f mm (truth %.1f)\n", 1000 * m.depth, 1000 * bowl.truth.depth);
  const Eigen::Vector3d tool_tip = rim + 0.3 * axis.unitOrthogonal() + 0.1 * axis;
  const Eigen::Vector3d edge = tooluse::perception::edge_point(m, tool_tip);
  std::printf("  rim point nearest a tool tip 30 cm away: %.3f %.3f %.3f\n", edge.x(), edge.y(), edge.z());
  tooluse::perception::draw_container_features("04_container_features.png", m, tool_tip);
  std::printf("picture: 04_container_features.png\n");
  return 0;
}
