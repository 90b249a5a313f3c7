#pragma once
// The bundled scoop as an EpisodeTask type: grains poured into a container are scooped out.
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "tooluse/episode/rehearsal.hpp"
#include "tooluse/episode/task.hpp"
#include "tooluse/geometry/collision_shapes.hpp"
#include "tooluse/geometry/pool.hpp"
#include "tooluse/geometry/primitives.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/skills/scoop.hpp"

namespace tooluse::episode {

/// Grains poured into the container are scooped out with the tool's hollow. Success: at least
/// `min_grains_held` are above the rim after the lift.
struct Scoop {
  struct Material {
    std::optional<sim::Grains> grains;
    std::optional<sim::GrainBed> bed;  ///< the top of what the fill packs below the live grains
    std::optional<double> contents_depth;  ///< the material's level below the rim, seen from the head
    std::vector<Eigen::AlignedBox3d> movers;  ///< the tool's pieces and the arm's links, refilled each step
  };
  using Parameters = ScoopParameters;
  Parameters settings{};

  /// 8 mm grains need no finer step: ycb-scoop at 5 ms held 3 or more grains in 8 of 52 trials
  /// (5 at 2 ms), in under half the wall time.
  double physics_dt() const { return 5e-3; }
  /// Bullet's 2 cm keeps contacts among grains that do not touch: at 5 mm the bundled scoop's
  /// physics takes 1.9 s against 2.6 s, and the scoop sweeps end as they did (docs/sim.md).
  double contact_breaking_threshold() const { return 0.005; }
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
      const double fill_level = brim.bottom + options.grains_fill * (brim.spill - brim.bottom);
      const Pool fill = pool_up_to(c.mesh, map, fill_level);
      const double grain_volume = 4.0 / 3.0 * std::numbers::pi * std::pow(go.radius, 3);
      const auto grains_between = [&](double below) { return 0.58 * (fill.volume - pool_up_to(c.mesh, map, below).volume) / grain_volume; };
      const double wanted = grains_between(brim.bottom);
      go.count = std::clamp(static_cast<int>(std::lround(wanted)), 1, options.max_grains);
      if (options.grains_bed && wanted > options.max_grains) {
        // the live grains fill the top down to the level where `max_grains` of them fit
        double deep = brim.bottom, shallow = fill_level;
        for (int k = 0; k < 40 && shallow - deep > 1e-4; ++k) {
          const double mid = 0.5 * (deep + shallow);
          (grains_between(mid) > options.max_grains ? deep : shallow) = mid;
        }
        const Pool bed = pool_up_to(map, shallow);
        material.bed.emplace(stage.world, lattice_over(map, bed, 1.8 * go.radius, go.radius), shallow, go);
        stage.result.grains_bed = material.bed->count();
        stage.result.grains_bed_depth = c.top - shallow;
      }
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
    const double bottom = material.bed ? stage.container->top - stage.result.grains_bed_depth : stage.container->bottom;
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
    std::vector<Vector3d> spheres = grains.positions();
    if (material.bed) {
      const std::vector<Vector3d> bed = material.bed->positions();
      spheres.insert(spheres.end(), bed.begin(), bed.end());
    }
    const TriangleMesh seen = merged(c.mesh, spheres_mesh(spheres, stage.options.grains.radius));
    material.contents_depth =
        perception::contents_depth(c.model, scan_mesh(seen, stage.head_views, stage.options.scan.camera, stage.options.seed + 2).points);
    // Neither the bottom nor the contents seen through the mouth: the head looks again from as
    // high as the torso goes, down a narrow neck (gen:jar:1 on seed 3: nothing within the mouth
    // from the usual height).
    const double raise = stage.robot.world_p_camera_raised.z() - stage.robot.world_p_camera.z();
    if (!material.contents_depth && c.model.depth_is_lower_bound && raise > 0) {
      material.contents_depth = perception::contents_depth(
          c.model, scan_mesh(seen, stage.raised_head_views, stage.options.scan.camera, stage.options.seed + 3).points);
      if (material.contents_depth)
        stage.result.warnings.push_back("the contents were seen only from the head raised as high as it goes, " + metres(raise) + " higher");
    }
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
    scene.far_direction = Eigen::AngleAxisd(p.direction_turn, Vector3d::UnitZ()) * skills::horizontal(scene.rim.centre - stage.shoulder_in(stage.root_T_world));
    return skills::make_scoop<N>(stage.robot.chain, stage.held, scene, p);
  }
  /// The ways to sweep, in order: away from the shoulder (turned by the parameters' own), then
  /// 30° steps either way up to a right angle (a pan's handle or the arm's reach in the way).
  std::vector<std::pair<Parameters, std::string>> choices(const Stage&, const Parameters& p) const {
    std::vector<std::pair<Parameters, std::string>> out{{p, "the sweep away from the shoulder"}};
    for (const double degrees : {30.0, -30.0, 60.0, -60.0, 90.0, -90.0}) {
      Parameters other = p;
      other.direction_turn = p.direction_turn + degrees * std::numbers::pi / 180;
      char what[96];
      std::snprintf(what, sizeof what, "the sweep turned %+.0f° from away from the shoulder", degrees);
      out.emplace_back(other, what);
    }
    return out;
  }
  /// Grains at rest away from the tool and the arm are frozen until those come near
  /// (grains.rest_speed > 0; Grains::freeze_at_rest).
  void step(Stage& stage, Material& material) const {
    if (!(stage.options.grains.rest_speed > 0)) return;
    material.movers.clear();
    sim::append_piece_boxes(stage.tool_body, material.movers);
    for (const btCollisionObject* link : stage.robot_body->colliders()) material.movers.push_back(sim::bounding_box(link));
    material.grains->freeze_at_rest(stage.world, material.movers);
  }
  std::vector<Vector3d> material_positions(const Material& material) const { return material.grains->positions(); }
  sim::Metric verdict(const Stage& stage, const Material& material) const {
    const double top = stage.container->top;
    const int held = material.grains->count_where([&](const Vector3d& p) { return p.z() > top + 0.03; });
    const int needed = stage.options.min_grains_held;
    return {metric_name(), static_cast<double>(held), static_cast<double>(needed), held >= needed};
  }
};

}  // namespace tooluse::episode
