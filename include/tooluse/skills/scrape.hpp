#pragma once
// Scrape: material stuck to the tool's face is wiped off on a container's rim. The tool's heel
// goes above the rim point nearest to it, down onto the rim, then is dragged back along the
// tool's own major axis so that the face slides over the rim and the rim pushes the material
// off towards the tip, into the container.
//
// Beyond the published skill: the edge point is on the rim the container perception measured
// (not the top of a fitted superparaboloid), and the drag follows the tool's axis as it points
// across the rim, not a fixed direction of the robot's base.
#include "tooluse/perception/container.hpp"
#include "tooluse/skills/skill.hpp"

namespace tooluse::skills {

struct ScrapeParameters {
  double above_height = 0.20;  ///< m above the edge point
  double drag_length = 0.30;   ///< m along the tool's axis, back over the rim
  double tilt = 15.0 * std::numbers::pi / 180;  ///< tip below heel, so the face meets the rim first
  GoalTolerances tolerances{.position = 0.007};
  control::StopConditions stop{.twist_threshold = 0.002, .activation_distance = 0.15, .timeout_seconds = 30.0};
};

/// The scene in the chain's root frame: the rim the tool scrapes on.
struct ScrapeScene {
  perception::Rim rim;  ///< centre, opening axis and shape, chain root frame
};

template <int N>
auto make_scrape(const kinematics::Chain& chain, const ToolInHand& tool, const ScrapeScene& scene,
                 const Vector3d& root_p_heel_now, const ScrapeParameters& p = {}) {
  detail::require_usable(tool.features, Task::scrape);
  detail::check_finite(scene.rim.centre, "scrape: the rim centre");
  detail::check_finite(root_p_heel_now, "scrape: the heel's position");
  if (!(scene.rim.radius() > 0)) throw Error("scrape: the container's rim has no radius");

  perception::ContainerModel container;
  container.rim = scene.rim;
  const Vector3d edge = perception::edge_point(container, root_p_heel_now);
  const Vector3d inwards = horizontal(scene.rim.centre - edge);
  // x: the tool's axis, pointing across the rim into the container and tilted tip-down; z: the
  // face's normal, up; the material sits on the face below.
  const Vector3d x = std::cos(p.tilt) * inwards - std::sin(p.tilt) * Vector3d::UnitZ();
  const Matrix3d goal_R = rotation_from_x_z(x, Vector3d::UnitZ());

  std::vector<Goal> goals{{"above", edge + p.above_height * Vector3d::UnitZ(), goal_R},
                          {"edge contact", edge, goal_R},
                          {"scrape off", edge - p.drag_length * x, goal_R}};
  control::StopConditions contact = p.stop;
  contact.on_contact = true;
  return goal_skill<N>(chain, tool, tool.link_p(tool.features.heel.value), std::move(goals), p.tolerances, "container", p.stop,
                       contact, p.stop);
}

}  // namespace tooluse::skills
