#pragma once
// Cut: a blade goes down through material lying on the table, until the table stops it, then is
// pulled back along its own axis, staying on the table, so that the edge slices the material.
//
// Beyond the published skill: the blade comes down where its edge, at full depth, reaches beyond
// the far end of the material (read from the perceived blade point and tip), so that the pull
// cuts the whole length, not only what lies behind the blade's middle.
#include "tooluse/skills/skill.hpp"

namespace tooluse::skills {

struct CutParameters {
  double above_height = 0.30;
  double press = 0.01;        ///< m below the table top the cut aims at: the table stops the blade
  double pull_length = 0.30;  ///< m back along the blade
  double overhang = 0.01;     ///< m the full-depth edge reaches beyond the material's far end
  /// How far towards the tip, as a fraction of the blade point's distance to it, the edge keeps
  /// its full depth (a chef's knife's edge curves up over its last half).
  double full_edge_fraction = 0.5;
  GoalTolerances tolerances{.position = 0.005};
  control::StopConditions above{.twist_threshold = 0.02, .activation_distance = 0.15, .timeout_seconds = 30.0};
  control::StopConditions cut{.twist_threshold = 0.002, .activation_distance = 0.15, .on_contact = true, .timeout_seconds = 20.0};
  control::StopConditions pull{.twist_threshold = 0.02, .activation_distance = 0.15, .timeout_seconds = 20.0};
};

struct CutScene {
  Vector3d target = Vector3d::Zero();  ///< the material's centre on the table top, chain root frame
  double length = 0;                   ///< the material's extent along the cut
  Vector3d direction = Vector3d::UnitX();  ///< horizontal: the blade points this way while cutting
};

template <int N>
auto make_cut(const kinematics::Chain& chain, const ToolInHand& tool, const CutScene& scene, const CutParameters& p = {}) {
  detail::require_usable(tool.features, Task::cut);
  detail::check_finite(scene.target, "cut: the target");
  const auto& f = tool.features;
  const Vector3d u = horizontal(scene.direction);
  const Vector3d up = Vector3d::UnitZ();
  const Matrix3d goal_R = rotation_from_x_z(u, up);  // blade along u, spine up, edge down
  if (!(p.pull_length > scene.length + p.overhang))
    throw Error("cut: a pull of " + std::to_string(p.pull_length) + " m cannot cross material " + std::to_string(scene.length) + " m long");
  const double tip_ahead = (f.tip.value - f.blade_point.value).dot(f.blade_direction.value);
  const double reach = p.full_edge_fraction * std::max(0.0, tip_ahead);
  const Vector3d down_at = scene.target + std::max(0.0, 0.5 * scene.length + p.overhang - reach) * u;
  std::vector<Goal> goals{{"above", down_at + p.above_height * up, goal_R},
                          {"cut", down_at - p.press * up, goal_R},
                          {"pull", down_at - p.press * up - p.pull_length * u, goal_R}};
  return goal_skill<N>(chain, tool, tool.link_p(f.blade_point.value), std::move(goals), p.tolerances, "table", p.above, p.cut, p.pull);
}

}  // namespace tooluse::skills
