#pragma once
// Cut: a blade goes down through material lying on the table, until the table stops it, then is
// pulled back along its own axis, staying on the table, so that the edge slices the material.
//
// Beyond the published skill: the blade comes down where its edge, at full depth, reaches beyond
// the far end of the material (as far as perception saw the edge keep its depth towards the tip,
// `ToolFeatures::full_edge_end`), so that the pull cuts the whole length, not only what lies
// behind the blade's middle. A blade shallower than the material is tall (a table knife through
// a block) would rest its handle on the material: it cuts tip-down instead, pitched so that the
// blade's back end clears the material's top, and the pull drags the tip along the table through
// the whole length.
#include "tooluse/skills/skill.hpp"

namespace tooluse::skills {

struct CutScene {
  Vector3d target = Vector3d::Zero();  ///< the material's centre on the table top, chain root frame
  double length = 0;                   ///< the material's extent along the cut
  Vector3d direction = Vector3d::UnitX();  ///< horizontal: the blade points this way while cutting
  double height = 0;                   ///< the material's height above the table (0: unknown)
  double blade_depth = 0;              ///< the blade's extent from spine to edge (0: unknown)
};

/// The tip-down pitch a cut uses: 0 when the blade is deeper than the material is tall (or
/// either is unknown); otherwise the angle that lifts the blade's back end, `blade_length` behind
/// the tip, over the material with `p.handle_clearance` to spare.
inline double cut_pitch(const CutScene& scene, double blade_length, const CutParameters& p) {
  if (!(scene.height > 0) || !(scene.blade_depth > 0) || scene.blade_depth > scene.height + p.handle_clearance) return 0.0;
  if (!(blade_length > scene.height + p.handle_clearance))
    throw Error("cut: a blade " + std::to_string(blade_length) + " m long cannot reach through material " + std::to_string(scene.height) +
                " m tall");
  return std::asin((scene.height + p.handle_clearance) / blade_length);
}

template <int N>
auto make_cut(const kinematics::Chain& chain, const ToolInHand& tool, const CutScene& scene, const CutParameters& p = {}) {
  detail::require_usable(tool.features, Task::cut);
  detail::check_finite(scene.target, "cut: the target");
  detail::check_finite(tool.features.full_edge_end.value, "cut: the end of the blade's full-depth edge");
  const auto& f = tool.features;
  const Vector3d u = horizontal(scene.direction);
  const Vector3d up = Vector3d::UnitZ();
  if (!(p.pull_length > scene.length + p.overhang))
    throw Error("cut: a pull of " + std::to_string(p.pull_length) + " m cannot cross material " + std::to_string(scene.length) + " m long");
  const double pitch = cut_pitch(scene, std::abs((f.tip.value - f.heel.value).dot(f.blade_direction.value)), p);
  // blade along u (tip-down by the pitch), spine up, edge down
  const Matrix3d goal_R = rotation_from_axes(0, std::cos(pitch) * u - std::sin(pitch) * up, 2, up);
  // Flat, the edge's middle is driven and comes down where the full-depth edge reaches past the
  // far end; pitched, the tip is driven and comes down past the far end.
  const double reach = pitch > 0 ? 0.0 : std::max(0.0, (f.full_edge_end.value - f.blade_point.value).dot(f.blade_direction.value));
  const Vector3d down_at = scene.target + std::max(0.0, 0.5 * scene.length + p.overhang - reach) * u;
  const Vector3d driven = pitch > 0 ? f.tip.value : f.blade_point.value;
  std::vector<Goal> goals{{"above", down_at + p.above_height * up, goal_R},
                          {"cut", down_at - p.press * up, goal_R},
                          {"pull", down_at - p.press * up - p.pull_length * u, goal_R}};
  return goal_skill<N>(chain, tool, tool.link_p(driven), std::move(goals), p.tolerances, "table", p.above, p.cut, p.pull);
}

}  // namespace tooluse::skills
