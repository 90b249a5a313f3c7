#pragma once
// Scrape: material stuck to the tool's face is wiped off on a container's rim. The tool's heel
// (or, for a head longer than the container is wide, a point nearer its tip) goes above the rim
// point nearest to it (or one turned from it about the rim's axis), down onto the rim, then is
// dragged back along the tool's own major axis so that the face slides over the rim and the rim
// pushes the material off towards the tip, into the container.
//
// Beyond the published skill: the edge point is on the rim the container perception measured
// (not the top of a fitted superparaboloid), the drag follows the tool's axis as it points
// across the rim, not a fixed direction of the robot's base, and a head that would meet the
// container's wall when tilted into it (a spatula over a mug) goes in flat instead: the face
// then lies on the rim and the material under it meets the near rim's inner side on the drag.
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/skills/skill.hpp"

namespace tooluse::skills {

/// The scene in the chain's root frame: the rim the tool scrapes on.
struct ScrapeScene {
  perception::Rim rim;      ///< centre, opening axis and shape, chain root frame
  double head_width = 0;    ///< the tool head's width across its face (0: unknown, the tilt is kept)
  double depth = 0;         ///< from the rim down to the inner bottom (0: unknown, the tilt is kept)
};

/// The tilt the scrape uses: `p.tilt` when the head, its heel on the near rim and tilted, has its
/// far corners inside the rim shrunk by the depth they reach (a wall no steeper than 45°, which
/// holds for bowls and pans and errs on the safe side for straight pots); `p.flat_tilt` otherwise.
/// A head that, tilted so, would reach below the inner bottom `depth` under the rim (a long
/// blade over a plate: its tip would land first and hold the heel above the rim) is tilted no
/// more than puts its tip on the bottom.
inline double scrape_tilt(const perception::Rim& rim, double head_length, double head_width, const ScrapeParameters& p,
                          double depth = 0) {
  if (!(head_length > 0)) return p.tilt;
  const double tilt = depth > 0 ? std::min(p.tilt, std::asin(std::min(1.0, depth / head_length))) : p.tilt;
  if (!(head_width > 0)) return tilt;
  const double r = std::min(rim.a, rim.b);
  const double reach = head_length * std::cos(tilt), tip_depth = head_length * std::sin(tilt);
  const double corner = std::hypot(r - reach, 0.5 * head_width);
  return corner < r - tip_depth ? tilt : p.flat_tilt;
}

/// How far from the heel, along the tool's axis, the point that goes onto the near rim lies: the
/// heel itself while the material (`material_reach` from the heel) starts over the aperture's
/// nearer half (`half_chord`: the rim's centre from the near rim point); otherwise the point
/// that puts the material over the aperture's centre, so a blade longer than the container is
/// wide does not carry it past the far rim, where that rim wipes it off outside.
inline double scrape_contact_offset(double material_reach, double half_chord, double tilt) {
  const double over = material_reach * std::cos(tilt) - half_chord;
  return over > 0 ? over / std::cos(tilt) : 0.0;
}

/// The turns from the nearest rim point an episode tries when that one is out of reach: `step`
/// either way, then twice as far, round to the far side (30°: ±30°, ±60° … 180°).
inline std::vector<double> scrape_edge_turns(double step = std::numbers::pi / 6) {
  std::vector<double> turns;
  if (!(step > 0) || !std::isfinite(step)) throw Error("scrape: the step between rim points must be positive");
  for (double t = step; t < std::numbers::pi - 1e-9; t += step) turns.insert(turns.end(), {t, -t});
  turns.push_back(std::numbers::pi);
  return turns;
}

/// The rim point the scrape goes to: the one nearest the heel, turned by `edge_turn` about the
/// rim's axis (any one frame for all three).
inline Vector3d scrape_edge(const perception::Rim& rim, const Vector3d& p_heel, double edge_turn) {
  perception::ContainerModel container;
  container.rim = rim;
  return perception::edge_point(container, rim.centre + Eigen::AngleAxisd(edge_turn, rim.normal.normalized()) * (p_heel - rim.centre));
}

template <int N>
auto make_scrape(const kinematics::Chain& chain, const ToolInHand& tool, const ScrapeScene& scene,
                 const Vector3d& root_p_heel_now, const ScrapeParameters& p = {}) {
  detail::require_usable(tool.features, Task::scrape);
  detail::check_finite(scene.rim.centre, "scrape: the rim centre");
  detail::check_finite(root_p_heel_now, "scrape: the heel's position");
  if (!(scene.rim.radius() > 0)) throw Error("scrape: the container's rim has no radius");

  const Vector3d edge = scrape_edge(scene.rim, root_p_heel_now, p.edge_turn);
  const Vector3d inwards = horizontal(scene.rim.centre - edge);
  const auto& f = tool.features;
  const double tilt = scrape_tilt(scene.rim, head_length(f), scene.head_width, p, scene.depth);
  // x: the tool's axis, pointing across the rim into the container and tilted tip-down; z: the
  // face's normal, up; the material sits on the face below.
  const Vector3d x = std::cos(tilt) * inwards - std::sin(tilt) * Vector3d::UnitZ();
  const Matrix3d goal_R = rotation_from_axes(0, x, 2, Vector3d::UnitZ());

  const Vector3d heel_to_tip = (f.tip.value - f.heel.value).dot(f.major_axis.value) >= 0 ? f.major_axis.value : Vector3d(-f.major_axis.value);
  const double material_reach = std::abs((f.action_centre.value - f.heel.value).dot(f.major_axis.value));
  const Vector3d half_chord = scene.rim.centre - edge;
  const double offset = scrape_contact_offset(material_reach, std::hypot(half_chord.x(), half_chord.y()), tilt);
  const double drag = std::min(p.drag_length, material_reach - offset + p.drag_beyond);
  // onto the rim and along it: aimed a dead band beneath it, so the band ends at the rim and a
  // flat face comes down onto it instead of stopping as much above it
  const Vector3d on_rim = edge - p.tolerances.position * Vector3d::UnitZ();
  std::vector<Goal> goals{{"above", edge + p.above_height * Vector3d::UnitZ(), goal_R},
                          {"edge contact", on_rim, goal_R},
                          {"scrape off", on_rim - drag * x, goal_R}};
  control::StopConditions contact = p.stop;
  contact.on_contact = true;
  // on the material's own line along the axis (a knife's blade centre lies off its heel's), so
  // that the material is dragged across the rim's centre
  const Vector3d on_axis = f.action_centre.value - (material_reach - offset) * heel_to_tip.normalized();
  return goal_skill<N>(chain, tool, tool.link_p(on_axis), std::move(goals), p.tolerances, "container", p.stop,
                       contact, p.stop);
}

}  // namespace tooluse::skills
