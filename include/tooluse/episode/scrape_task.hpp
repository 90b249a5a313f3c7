#pragma once
// The bundled scrape as an EpisodeTask type: butter stuck to the tool comes off on the rim.
#include "tooluse/episode/task.hpp"
#include "tooluse/skills/scrape.hpp"

namespace tooluse::episode {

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

}  // namespace tooluse::episode
