#pragma once
// The bundled scrape as an EpisodeTask type: butter stuck to the tool comes off on the rim.
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

#include "tooluse/episode/task.hpp"
#include "tooluse/geometry/pool.hpp"
#include "tooluse/skills/scrape.hpp"

namespace tooluse::episode {

/// Butter stuck to the tool's face comes off on the container's rim. Success: it ends inside.
struct Scrape {
  struct Material {
    std::optional<sim::Butter> butter;
  };
  using Parameters = ScrapeParameters;
  Parameters settings{};

  /// Nothing of the scrape rests in a pile: Bullet's 5 cm spares the tree the moving arm's
  /// updates, and the bundled scrape's steps take 1.31 s against 1.40 s at 2 mm (docs/sim.md).
  double broadphase_margin() const { return 0.05; }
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
    scene.depth = stage.container->model.depth;  // a hidden bottom's lower bound tilts less
    return skills::make_scrape<N>(stage.robot.chain, stage.held, scene, stage.root_T_hand() * stage.held.features.heel.value, p);
  }
  /// Seen points beyond a rim point that make it no place to scrape on: a handle there takes the
  /// drag. Of 11 016 rim points of gen:all:0-33 seen from the head (3 seeds, any yaw), 0.3 % of
  /// those with nothing beyond reach 5; those with a handle beyond have a median of 25.
  int min_points_beyond = 5;

  /// The rim points to scrape on, in order: the parameters' own, then round the rim either way;
  /// those with a handle (or anything the camera saw) just beyond them last.
  std::vector<std::pair<Parameters, std::string>> choices(const Stage& stage, const Parameters& p) const {
    const perception::ContainerModel& seen = stage.container->model;  // world frame
    const Vector3d heel = stage.robot_body->world_T_link(stage.robot.hand()) * stage.held.link_T_tool * stage.held.features.heel.value;
    std::vector<double> turns{0.0};
    for (const double t : skills::scrape_edge_turns()) turns.push_back(t);
    std::vector<std::pair<Parameters, std::string>> clear, blocked;
    for (const double turn : turns) {
      Parameters other = p;
      other.edge_turn = p.edge_turn + turn;
      const int beyond = perception::points_beyond_rim(seen, skills::scrape_edge(seen.rim, heel, other.edge_turn));
      char what[128];
      std::snprintf(what, sizeof what, "the rim point %+.0f° round the rim from %s", turn * 180 / std::numbers::pi,
                    p.edge_turn == 0 ? "the nearest" : "the one set");
      (beyond < min_points_beyond ? clear : blocked).emplace_back(other, what);
    }
    if (!blocked.empty() && !clear.empty())
      stage.result.warnings.push_back("the camera saw something just beyond " + std::to_string(blocked.size()) + " of the " + std::to_string(turns.size()) +
                                      " rim points (a handle?): they come last, the first is " + clear.front().second);
    clear.insert(clear.end(), blocked.begin(), blocked.end());
    return clear;
  }
  void step(Stage& stage, Material& material) const { material.butter->update(stage.world); }
  std::vector<Vector3d> material_positions(const Material& material) const { return {material.butter->position()}; }
  /// Inside: over what the container would hold poured to the brim (its simulated mesh, however
  /// it is turned; a pan's handle is not inside), within a cell of 4 mm, and not above its top.
  sim::Metric verdict(const Stage& stage, const Material& material) const {
    const ContainerInScene& c = *stage.container;
    const HeightMap map = height_map(c.mesh, 0.004);
    std::optional<Pool> brim;
    try {
      brim = pool_up_to(map, std::numeric_limits<double>::infinity());
    } catch (const Error&) {  // holds nothing (a board): over its footprint
    }
    const Vector3d lo = c.mesh.vertices.rowwise().minCoeff(), hi = c.mesh.vertices.rowwise().maxCoeff();
    return material.butter->inside([&](const Vector3d& p) {
      const bool over = brim ? brim->covers(map, p.head<2>(), 1) : (p.head<2>().array() > lo.head<2>().array()).all() && (p.head<2>().array() < hi.head<2>().array()).all();
      return over && p.z() > c.bottom && p.z() < c.top + 0.005;
    });
  }
};

}  // namespace tooluse::episode
