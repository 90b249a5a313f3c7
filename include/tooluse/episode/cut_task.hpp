#pragma once
// The bundled cut as an EpisodeTask type: a block on the table, seen from the head, is cut.
#include "tooluse/episode/task.hpp"
#include "tooluse/geometry/collision_shapes.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/perception/block.hpp"
#include "tooluse/skills/cut.hpp"

namespace tooluse::episode {

/// A block of glued spheres on the table, seen from the head and cut along its long axis, away
/// from the shoulder. Success: no glue joint left across the blade's plane.
struct Cut {
  struct Material {
    std::optional<sim::CuttableBlock> block;
    perception::BlockModel seen;          ///< as the head camera saw it at rest, world frame
    Vector3d direction = Vector3d::UnitX();  ///< the cut's, world: the long axis away from the shoulder
    std::vector<int> joints_to_cut;       ///< across the cut's plane while the block rested
  };
  using Parameters = CutParameters;
  Parameters settings{};

  /// At 5 mm against Bullet's 2 cm the bundled cut's physics takes 1.6 s against 2.2 s, and the
  /// cut sweeps end as they did (docs/sim.md).
  double contact_breaking_threshold() const { return 0.005; }
  std::string name() const { return "cut"; }
  std::string metric_name() const { return "glue joints left across the cut"; }
  bool needs_container() const { return false; }
  const Parameters& parameters() const { return settings; }
  perception::ToolPerception perceive_tool(const Points3& cloud, const perception::PerceptionOptions& options) const {
    return perception::perceive_tool(cloud, Task::cut, options);
  }
  void place_material(Stage& stage, Material& material) const {
    material.block.emplace(stage.world, stage.place, stage.options.block);
    stage.result.material_radius = stage.options.block.radius;
  }
  /// The block as the head sees it once it rests: where it is and which way it is long come
  /// from the cloud, not from where it was put.
  void after_settle(Stage& stage, Material& material) const {
    const TriangleMesh spheres = spheres_mesh(material.block->positions(), stage.options.block.radius);
    const Points3 cloud = scan_mesh(spheres, stage.head_views, stage.options.scan.camera, stage.options.seed + 1).points;
    material.seen = perception::perceive_block(cloud, stage.world.options().table_top_centre.z());
    const Vector3d away = material.seen.centre - stage.shoulder_in(Eigen::Isometry3d::Identity());
    material.direction = material.seen.long_axis.dot(away) >= 0 ? material.seen.long_axis : Vector3d(-material.seen.long_axis);
    const Vector3d normal = Vector3d::UnitZ().cross(material.direction).normalized();
    material.joints_to_cut = material.block->joints_across(material.seen.centre, normal);
  }
  template <int N>
  auto skill(const Stage& stage, const Material& material, const Parameters& p) const {
    skills::CutScene scene;
    scene.target = stage.root_T_world * material.seen.centre;
    scene.length = material.seen.length;
    scene.direction = material.direction;
    scene.height = material.seen.height;
    scene.blade_depth = stage.action_part().extent(1);
    return skills::make_cut<N>(stage.robot.chain, stage.held, scene, p);
  }
  std::vector<Vector3d> material_positions(const Material& material) const { return material.block->positions(); }
  sim::Metric verdict(const Stage&, const Material& material) const { return material.block->cut(material.joints_to_cut); }
};

}  // namespace tooluse::episode
