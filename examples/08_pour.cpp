// 08: a task written outside the library: pour grains from a held mug into a bowl.
// `Pour` satisfies tooluse::episode::EpisodeTask: it perceives the held mug as a container (its
// opening, rim and depth), holds it from the side, fills it with grains, carries its lip over the
// bowl the head camera saw and turns it about the gripper's axis. Its verdict: the grains that
// land in the bowl. `episode::simulate` runs it like the bundled tasks, with no library edit.
#include <cstdio>

#include "tooluse/episode/json.hpp"
#include "tooluse/episode/picture.hpp"
#include "tooluse/episode/simulate.hpp"

namespace ep = tooluse::episode;
namespace sk = tooluse::skills;
using Eigen::Vector3d;

struct Pour {
  struct Material {
    std::optional<tooluse::sim::Grains> grains;
    int in_mug = 0;  ///< grains in the mug once settled, before the skill
  };
  struct Parameters {
    double above_height = 0.08;   ///< m: the lip above the bowl's rim while pouring
    double tilt = 2.1;            ///< rad the mug turns about the gripper's axis
    int grains = 30;
    double min_fraction = 0.5;    ///< of the grains in the mug that must land in the bowl
    sk::GoalTolerances tolerances{.position = 0.01};
    tooluse::control::StopConditions stop{.twist_threshold = 0.003, .activation_distance = 0.15, .timeout_seconds = 20.0};
  };
  Parameters settings{};

  std::string name() const { return "pour"; }
  std::string metric_name() const { return "grains poured into the bowl"; }
  bool needs_container() const { return true; }
  const Parameters& parameters() const { return settings; }

  /// The mug seen as a container: its rim, opening and depth are the features the pour needs.
  /// The task frame: z the opening, x across it, the origin on the lip that goes down first.
  tooluse::perception::ToolPerception perceive_tool(const tooluse::Points3& cloud, const tooluse::perception::PerceptionOptions& options) const {
    const auto seen = tooluse::perception::perceive_container(cloud, options);
    tooluse::perception::ToolPerception out;
    out.time_ms = seen.time_ms;
    out.warnings = seen.warnings;
    const auto& rim = seen.model.rim;
    auto& f = out.features;
    f.task = tooluse::Task::scoop;
    f.action_part = 0;
    tooluse::perception::ToolPart part;
    part.extent = Vector3d(2 * rim.radius(), 2 * rim.radius(), seen.model.depth);
    part.cavity.max_depth = seen.model.depth;
    out.model.parts.push_back(part);
    if (!(seen.model.depth > 0.02) || !(rim.radius() > 0.015)) {
      f.reason = "its hollow is too small to carry grains";
      return out;
    }
    const Vector3d z = rim.normal.normalized(), x = z.unitOrthogonal(), y = z.cross(x);
    f.usable = true;
    f.action_centre.value = rim.centre - 0.5 * seen.model.depth * z;
    f.grasp_point.value = f.action_centre.value - rim.radius() * x;  // on the wall, half way down
    f.tip.value = rim.centre - rim.radius() * y;                      // the lip: down first as it turns about x
    f.heel.value = rim.centre + rim.radius() * y;
    f.major_axis.value = x;
    f.scoop_up.value = z;
    f.tool_T_task.value.linear() << x, y, z;
    f.tool_T_task.value.translation() = f.tip.value;
    return out;
  }
  /// Held from the side: the gripper's x points at the mug's axis, its z along the opening.
  Eigen::Isometry3d link_T_tool(const tooluse::perception::ToolFeatures& f) const {
    Eigen::Isometry3d link_T_tool = Eigen::Isometry3d::Identity();
    link_T_tool.linear() = f.tool_T_task.value.linear().transpose();
    link_T_tool.translation() = -(link_T_tool.linear() * f.grasp_point.value);
    return link_T_tool;
  }
  /// Grains poured into the held mug while the arm holds still.
  void place_material(ep::Stage& stage, Material& material) const {
    const auto& f = stage.tool.features;
    const Eigen::Isometry3d world_T_tool = stage.robot_body->world_T_link(stage.robot.hand()) * stage.held.link_T_tool;
    const double radius = 0.5 * stage.action_part().extent.x();
    tooluse::sim::GrainsOptions grains = stage.options.grains;
    grains.count = settings.grains;
    const Vector3d rim_centre = world_T_tool * (f.action_centre.value + 0.5 * stage.action_part().extent.z() * f.scoop_up.value);
    material.grains.emplace(stage.world, rim_centre + Vector3d(0, 0, 0.01), 0.6 * radius, grains);
    stage.result.material_radius = grains.radius;
  }
  double settle_seconds(const ep::Stage&, const Material&) const { return 2.0; }
  void after_settle(ep::Stage& stage, Material& material) const {
    const Eigen::Isometry3d tool_T_world = (stage.robot_body->world_T_link(stage.robot.hand()) * stage.held.link_T_tool).inverse();
    const auto& f = stage.tool.features;
    const double radius = 0.5 * stage.action_part().extent.x();
    material.in_mug = material.grains->count_where([&](const Vector3d& p) {
      const Vector3d q = tool_T_world * p - f.action_centre.value;
      const double along = q.dot(f.scoop_up.value);
      return (q - along * f.scoop_up.value).norm() < radius && std::abs(along) < 0.5 * stage.action_part().extent.z() + 0.01;
    });
    if (material.in_mug == 0) throw ep::Refusal("no grain stayed in the mug");
  }
  /// The lip over the bowl's perceived rim centre, upright; then the mug turned about the
  /// gripper's axis, the lip held in place.
  template <int N>
  auto skill(const ep::Stage& stage, const Material&, const Parameters& p) const {
    const auto rim = stage.rim_in_root();
    const Vector3d over = rim.centre + p.above_height * Vector3d::UnitZ();
    const Eigen::Matrix3d upright = tooluse::rotation_from_axes(0, Vector3d::UnitX(), 2, Vector3d::UnitZ());
    const Eigen::Matrix3d turned = Eigen::AngleAxisd(p.tilt, Vector3d::UnitX()).toRotationMatrix() * upright;
    std::vector<sk::Goal> goals{{"over", over, upright}, {"pour", over, turned}};
    return sk::goal_skill<N>(stage.robot.chain, stage.held, stage.held.link_p(stage.tool.features.tip.value), std::move(goals), p.tolerances,
                             "", p.stop, p.stop);
  }
  std::vector<Vector3d> material_positions(const Material& material) const { return material.grains->positions(); }
  tooluse::sim::Metric verdict(const ep::Stage& stage, const Material& material) const {
    const ep::ContainerInScene& bowl = *stage.container;
    const Vector3d lo = bowl.mesh.vertices.rowwise().minCoeff(), hi = bowl.mesh.vertices.rowwise().maxCoeff();
    const int landed = material.grains->count_where([&](const Vector3d& q) {
      return q.x() > lo.x() && q.x() < hi.x() && q.y() > lo.y() && q.y() < hi.y() && q.z() < bowl.top;
    });
    const double needed = std::ceil(settings.min_fraction * material.in_mug);
    return {metric_name(), static_cast<double>(landed), needed, landed >= needed};
  }
};
static_assert(ep::EpisodeTask<Pour, ep::pr2_arm_dof>);

int main() {
  const ep::EpisodeObject mug = ep::kitchen_container_object("mug");
  const ep::EpisodeObject bowl = ep::kitchen_container_object("bowl");
  const ep::EpisodeResult r = ep::simulate(Pour{}, mug, bowl);
  for (const auto& p : r.phases) std::printf("  %-6s %5.2f s to %5.2f s: %s\n", p.name.c_str(), p.start_time, p.end_time, p.reason.c_str());
  std::printf("pour: %s (%s)\n", r.success ? "SUCCESS" : "FAILURE", r.reason.c_str());
  const auto pictures = ep::save_phase_pictures("08_pour", r, mug.mesh, &bowl.mesh);
  ep::save_error_plot("08_pour/goal_distance.png", r);
  std::printf("pictures: 08_pour/ (%zu scenes and goal_distance.png)\n", pictures.size());
  return r.success ? 0 : 3;
}
