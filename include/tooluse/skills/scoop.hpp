#pragma once
// Scoop: material is taken out of a container. The tool goes above the aperture centre, into
// the material with the bowl of the tool facing forwards, then the bowl turns towards horizontal
// while moving towards the far side, and the tool lifts out.
//
// Beyond the published skill: the point driven is the centre of the tool's bowl, not its tip,
// and it goes down to the container's measured bottom (less a clearance and half the bowl's
// depth) rather than 6.5 cm whatever the container; the bowl tilts tip-down when turned so that
// the handle clears the near rim, but no further than a shallow bowl can tilt without spilling;
// a container whose contents are seen is scooped from their surface down by `immersion`;
// the turn ends where the bowl is stopped within a few centimetres of its goal (by the material
// or the far wall); a container too shallow or too narrow for the tool's head is refused with the
// numbers that decide it.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "tooluse/perception/container_queries.hpp"
#include "tooluse/skills/skill.hpp"

namespace tooluse::skills {

struct ScoopScene {
  perception::Rim rim;                 ///< chain root frame
  double depth = 0;                    ///< measured from the rim to the inner bottom
  Vector3d far_direction = Vector3d::UnitX();  ///< horizontal, from the robot across the container
  double head_depth = 0;               ///< the tool head's depth along its opening: raised by it when turned
  double bowl_depth = 0;               ///< the hollow's depth (0: unknown, the pitches as given)
  /// How far below the rim the contents' surface lies (perception::contents_depth; negative:
  /// heaped above the rim); unknown: the bowl goes to the bottom.
  std::optional<double> contents_depth;
  /// The depth is only a lower bound: the bottom was not seen through the mouth.
  bool depth_is_lower_bound = false;
  /// With a lower-bound depth, the most it can be (perception::depth_bound: down to the lowest
  /// point seen of the outside); contents seen in such a container are scooped from their surface
  /// with this as the bottom's limit.
  std::optional<double> depth_bound;
};

/// The most the opening of a bowl `bowl_depth` deep and `head_length` long may tilt while it
/// carries material: half the mean slope of its wall (2·depth/length), a margin for grains
/// resting on the wall rather than at the bottom. A ladle (36 mm deep, 87 mm long) may tilt 22°,
/// a scanned spoon's 3 mm hollow 3°.
inline double max_bowl_tilt(double bowl_depth, double head_length) {
  if (!(bowl_depth > 0) || !(head_length > 0)) return std::numbers::pi / 2;
  return std::atan(bowl_depth / head_length);
}

template <int N>
auto make_scoop(const kinematics::Chain& chain, const ToolInHand& tool, const ScoopScene& scene, const ScoopParameters& p = {}) {
  detail::require_usable(tool.features, Task::scoop);
  detail::check_finite(scene.rim.centre, "scoop: the rim centre");
  const auto& f = tool.features;
  const double head = head_length(f);
  const double aperture = 2 * std::min(scene.rim.a, scene.rim.b);
  const Vector3d u = horizontal(scene.far_direction);
  const Vector3d up = Vector3d::UnitZ();
  const Matrix3d insert_R = rotation_from_axes(0, std::cos(p.insert_pitch) * u - std::sin(p.insert_pitch) * up, 2, u);
  const double tilt = max_bowl_tilt(scene.bowl_depth, head);
  const double scoop_pitch = std::clamp(p.scoop_pitch, -tilt, tilt), lift_pitch = std::clamp(p.lift_pitch, -tilt, tilt);
  const Matrix3d scoop_R = rotation_from_axes(0, std::cos(scoop_pitch) * u + std::sin(scoop_pitch) * up, 2, up);
  const Matrix3d lift_R = rotation_from_axes(0, std::cos(lift_pitch) * u + std::sin(lift_pitch) * up, 2, up);
  // The bowl's centre sweeps from half the sweep behind the rim centre to half of it ahead. In a
  // narrow container (a mug, a jar's neck) the head must fit: going in tip-down its heel stays
  // clear of the near rim, and turned almost level its tip stays clear of the far rim, the lift
  // going straight up from there. Pushed on to the full sweep, the YCB spoon's tip ran into a
  // mug's far wall and dragged along it on the way up, and it lifted nothing.
  const double tip_ahead = std::abs((f.tip.value - f.action_centre.value).dot(f.major_axis.value));
  const double heel_behind = std::abs((f.action_centre.value - f.heel.value).dot(f.major_axis.value));
  const double room = 0.5 * aperture - p.wall_clearance;  // how far from the rim centre a tip or heel may be
  const double sweep_start = std::max(-0.5 * p.sweep, -(room - std::cos(p.insert_pitch) * heel_behind));
  const double sweep_end = std::min(0.5 * p.sweep, room - std::cos(scoop_pitch) * tip_ahead);
  if (!(sweep_start + std::cos(p.insert_pitch) * tip_ahead <= room) || !(sweep_end - sweep_start >= p.min_sweep))
    throw Error("scoop: the aperture (" + std::to_string(aperture) + " m) is too narrow for a head " + std::to_string(head) +
                " m long: going in " + std::to_string(std::lround(p.insert_pitch * 180 / std::numbers::pi)) +
                " degrees tip-down and turned towards level, " + std::to_string(p.wall_clearance) + " m clear of the rim, it has " +
                std::to_string(std::max(sweep_end - sweep_start, 0.0)) + " m to sweep (at least " + std::to_string(p.min_sweep) + ")");
  // The depth after the width: a mouth too narrow for the head refuses it however deep. A hidden
  // bottom with the contents seen: the contents say where to go, the outside how deep it may be.
  const bool bottom_from_bound = scene.depth_is_lower_bound && scene.contents_depth && scene.depth_bound;
  const double bottom = bottom_from_bound ? std::max(scene.depth, *scene.depth_bound) : scene.depth;
  const double depth = std::min(p.insert_depth, bottom - p.bottom_clearance - 0.5 * scene.head_depth);
  if (!(depth >= p.min_depth))
    throw Error("scoop: the container is too shallow (" + std::to_string(scene.depth) + " m deep; the tool's head needs " +
                std::to_string(p.min_depth + p.bottom_clearance + 0.5 * scene.head_depth) + " m: " + std::to_string(p.min_depth) +
                " in the material, " + std::to_string(p.bottom_clearance) + " above the bottom, half its own depth)" +
                (scene.depth_is_lower_bound && !scene.contents_depth
                     ? "; that depth is only a lower bound: the camera saw neither the bottom nor the contents through the mouth"
                     : ""));
  // into the material, not through it: a full container is scooped from its top
  const double insertion = scene.contents_depth ? std::min(depth, std::max(*scene.contents_depth, 0.0) + p.immersion) : depth;
  const double lift_ahead = sweep_end < 0.5 * p.sweep ? sweep_end : p.lift.x();
  const Vector3d in = scene.rim.centre - insertion * up + sweep_start * u;
  std::vector<Goal> goals{{"above", scene.rim.centre + p.above_height * up + sweep_start * u, insert_R},
                          {"insert", in, insert_R},
                          {"scoop", in + (sweep_end - sweep_start) * u + 0.5 * scene.head_depth * up, scoop_R},
                          {"lift", scene.rim.centre + lift_ahead * u + p.lift.y() * up.cross(u) + p.lift.z() * up, lift_R}};
  return goal_skill<N>(chain, tool, tool.link_p(f.action_centre.value), std::move(goals), p.tolerances, "container", p.above,
                       p.insert, p.scoop, p.lift_stop);
}

}  // namespace tooluse::skills
