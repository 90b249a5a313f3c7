#pragma once
// The bundled tasks as EpisodeTask types: scrape butter off a tool into a container, scoop grains
// out of one, cut a block on the table.
#include <limits>
#include <numbers>

#include "tooluse/episode/rehearsal.hpp"
#include "tooluse/episode/task.hpp"
#include "tooluse/geometry/collision_shapes.hpp"
#include "tooluse/geometry/pool.hpp"
#include "tooluse/perception/block.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/skills/cut.hpp"
#include "tooluse/skills/scoop.hpp"
#include "tooluse/skills/scrape.hpp"

namespace tooluse::episode {

namespace detail {
inline Vector3d shoulder_in(const Stage& stage, const Eigen::Isometry3d& frame_T_world) {
  return frame_T_world * stage.robot.world_p_shoulder;
}
}  // namespace detail

/// Butter stuck to the tool's face comes off on the container's rim. Success: it ends inside.
struct Scrape {
  struct Material {
    std::optional<sim::Butter> butter;
  };
  using Parameters = ScrapeParameters;
  Parameters settings{};

  std::string name() const { return "scrape"; }
  std::string metric_name() const { return "material inside the container"; }
  bool needs_container() const { return true; }
  const Parameters& parameters() const { return settings; }
  perception::ToolPerception perceive_tool(const Points3& cloud, const perception::PerceptionOptions& options) const {
    return perception::perceive_tool(cloud, Task::scrape, options);
  }
  void place_material(Stage& stage, Material& material) const {
    // on the face that meets the rim: opposite the task frame's z, just clear of the surface
    const auto& f = stage.tool.features;
    const Eigen::Isometry3d& tool_T_task = f.tool_T_task.value;
    const double half_thickness = 0.5 * stage.action_part().extent(2);
    const Vector3d z = tool_T_task.linear().col(2);
    Eigen::Isometry3d tool_T_butter = tool_T_task;
    tool_T_butter.translation() = f.action_centre.value - (half_thickness + 0.0055) * z;
    const Eigen::Isometry3d world_T_tool = stage.robot_body->world_T_link(stage.robot.hand()) * stage.held.link_T_tool;
    material.butter.emplace(stage.world, stage.tool_body, world_T_tool * tool_T_butter);
    stage.result.material_radius = 0.5 * sim::ButterOptions{}.size.maxCoeff();
  }
  template <int N>
  auto skill(const Stage& stage, const Material&, const Parameters& p) const {
    skills::ScrapeScene scene;
    scene.rim = stage.rim_in_root();
    scene.head_width = stage.action_part().extent(1);
    return skills::make_scrape<N>(stage.robot.chain, stage.held, scene, stage.root_T_hand() * stage.held.features.heel.value, p);
  }
  void step(Stage& stage, Material& material) const { material.butter->update(stage.world); }
  std::vector<Vector3d> material_positions(const Material& material) const { return {material.butter->position()}; }
  sim::Metric verdict(const Stage& stage, const Material& material) const {
    const ContainerInScene& c = *stage.container;
    const Vector3d centre = stage.place;
    return material.butter->inside([&](const Vector3d& p) {
      return Vector3d(p.x() - centre.x(), p.y() - centre.y(), 0).norm() < c.radius && p.z() > c.bottom && p.z() < c.top + 0.005;
    });
  }
};

/// Grains poured into the container are scooped out with the tool's hollow. Success: at least
/// `min_grains_held` are above the rim after the lift.
struct Scoop {
  struct Material {
    std::optional<sim::Grains> grains;
    std::optional<double> contents_depth;  ///< the material's level below the rim, seen from the head
  };
  using Parameters = ScoopParameters;
  Parameters settings{};

  std::string name() const { return "scoop"; }
  std::string metric_name() const { return "grains held after the lift"; }
  bool needs_container() const { return true; }
  const Parameters& parameters() const { return settings; }
  perception::ToolPerception perceive_tool(const Points3& cloud, const perception::PerceptionOptions& options) const {
    return perception::perceive_tool(cloud, Task::scoop, options);
  }
  /// The hollow must stay open in the collision shape: the 12 mm cell filled the scanned YCB
  /// spoon's 3 mm hollow in, and it held 2 grains out of the YCB bowl; at 6 mm it held 4.
  double collision_cell(const perception::ToolPerception& tool, double cell) const {
    const double hollow = tool.model.parts[static_cast<std::size_t>(tool.features.action_part)].cavity.max_depth;
    return hollow > 0 ? std::clamp(2 * hollow, std::min(0.004, cell), cell) : cell;
  }
  /// Poured from above the rim, over the middle of the container's mouth.
  void place_material(Stage& stage, Material& material) const {
    const ContainerInScene& c = *stage.container;
    const EpisodeOptions& options = stage.options;
    const HeightMap map = height_map(c.mesh, 0.004);
    Pool brim;
    try {
      brim = pool_up_to(map, std::numeric_limits<double>::infinity());
    } catch (const Error& e) {
      throw Refusal(std::string("nothing can be poured into the container: ") + e.what());
    }
    sim::GrainsOptions go = options.grains;
    if (options.grains_fill > 0) {
      // the hollow under a jar's shoulder counts too, though it is not seen from above
      const Pool fill = pool_up_to(c.mesh, map, brim.bottom + options.grains_fill * (brim.spill - brim.bottom));
      const double grain_volume = 4.0 / 3.0 * std::numbers::pi * std::pow(go.radius, 3);
      go.count = std::clamp(static_cast<int>(std::lround(0.58 * fill.volume / grain_volume)), 1, options.max_grains);
    }
    const double mouth_radius = std::sqrt(brim.area / std::numbers::pi);
    if (!(0.7 * mouth_radius > go.radius))
      throw Refusal("the container's mouth (" + metres(2 * mouth_radius) + " across) is too narrow to pour grains of " + metres(2 * go.radius) +
                  " into");
    material.grains.emplace(stage.world, Vector3d(brim.centroid.x(), brim.centroid.y(), c.top + 0.005), 0.7 * mouth_radius, go);
    stage.result.material_radius = go.radius;
    stage.result.grains_poured = go.count;
  }
  /// Poured grains first fall from their column's top (a narrow mouth stacks them high).
  double settle_seconds(const Stage& stage, const Material& material) const {
    const double bottom = stage.container->bottom;
    double highest = bottom;
    for (const Vector3d& p : material.grains->positions()) highest = std::max(highest, p.z());
    return 1.5 + std::sqrt(2 * (highest - bottom) / 9.81);
  }
  void after_settle(Stage& stage, Material& material) const {
    const ContainerInScene& c = *stage.container;
    // what the pour left in the container: inside its footprint's box, not above its top
    const Vector3d lo = c.mesh.vertices.rowwise().minCoeff(), hi = c.mesh.vertices.rowwise().maxCoeff();
    const sim::Grains& grains = *material.grains;
    stage.result.grains_settled_in = grains.count_where([&](const Vector3d& p) {
      return p.x() > lo.x() && p.x() < hi.x() && p.y() > lo.y() && p.y() < hi.y() && p.z() < c.top;
    });
    if (stage.result.grains_settled_in < grains.count() * 19 / 20)
      stage.result.warnings.push_back(std::to_string(grains.count() - stage.result.grains_settled_in) + " of the " +
                                      std::to_string(grains.count()) + " grains poured did not settle in the container");
    // the contents' level, seen from the head once the grains have settled: the scoop goes into
    // the material, wherever it lies, not to a bottom under a full container
    const TriangleMesh seen = merged(c.mesh, spheres_mesh(grains.positions(), stage.options.grains.radius));
    material.contents_depth =
        perception::contents_depth(c.model, scan_mesh(seen, stage.head_views, stage.options.scan.camera, stage.options.seed + 2).points);
  }
  template <int N>
  auto skill(const Stage& stage, const Material& material, const Parameters& p) const {
    const perception::ContainerModel& seen = stage.container->model;
    skills::ScoopScene scene;
    scene.rim = stage.rim_in_root();
    // a mouth that hides the bottom gives only a lower bound; contents seen deeper raise it
    scene.depth = std::max(seen.depth, material.contents_depth.value_or(0.0));
    scene.contents_depth = material.contents_depth;
    scene.depth_is_lower_bound = seen.depth_is_lower_bound;
    if (scene.depth_is_lower_bound) scene.depth_bound = perception::depth_bound(seen);
    scene.head_depth = stage.action_part().extent(2);
    scene.bowl_depth = stage.action_part().cavity.max_depth;
    scene.far_direction = skills::horizontal(scene.rim.centre - detail::shoulder_in(stage, stage.root_T_world));
    return skills::make_scoop<N>(stage.robot.chain, stage.held, scene, p);
  }
  std::vector<Vector3d> material_positions(const Material& material) const { return material.grains->positions(); }
  sim::Metric verdict(const Stage& stage, const Material& material) const {
    const double top = stage.container->top;
    const int held = material.grains->count_where([&](const Vector3d& p) { return p.z() > top + 0.03; });
    const int needed = stage.options.min_grains_held;
    return {metric_name(), static_cast<double>(held), static_cast<double>(needed), held >= needed};
  }
};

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
    const Vector3d away = material.seen.centre - detail::shoulder_in(stage, Eigen::Isometry3d::Identity());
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
