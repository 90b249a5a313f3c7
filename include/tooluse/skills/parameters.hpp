#pragma once
// What the skills take and give, apart from how they run: the parameters of scrape, scoop and cut
// and a resolved goal. Code that stores, sets or records them (the episode's options, the
// settings registry, the JSON record) includes this, not the skills and their controllers.
#include <Eigen/Core>
#include <numbers>
#include <string>

#include "tooluse/control/stop_conditions.hpp"

namespace tooluse::skills {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct GoalTolerances {
  double position = 0.005;   ///< m, the dead band around a position goal
  double position_weight = 10.0;
  /// 1/s: the rate the position error closes at. With a `position_step` (the cap on the error
  /// the gain acts on, m; 0: none) a higher gain reaches the goal in bounded time: at most
  /// gain × step m/s far away, exponential within a step of the goal.
  double position_gain = 1.0;
  double position_step = 0.0;
  double rotation_weight = 1.0;
  double rotation_gain = 3.0;
  double rotation_step = 0.1;  ///< rad, the cap on the rotation error the gain acts on
};

/// One goal of a skill, resolved: what the tool point should reach and how the tool is turned.
struct Goal {
  std::string phase;
  Vector3d target = Vector3d::Zero();   ///< chain root frame
  Matrix3d goal_R = Matrix3d::Identity();
};

struct ScrapeParameters {
  double above_height = 0.20;  ///< m above the edge point
  double drag_length = 0.30;   ///< m along the tool's axis, back over the rim, at most
  /// m the drag carries the tool's action centre (where the material sits) past the rim: a
  /// longer drag only pulls the tool's tip over the rim, where a spoon's curved bowl catches
  double drag_beyond = 0.06;
  double tilt = 15.0 * std::numbers::pi / 180;  ///< tip below heel, so the face meets the rim first
  /// Used instead of `tilt` when the tilted head would not fit the aperture (see scrape_tilt).
  double flat_tilt = 0.0;
  /// rad about the rim's axis, from the rim point nearest the tool to the one it scrapes on
  /// (positive counter-clockwise seen from above). An episode tries other turns when this one
  /// is out of the arm's reach (`scrape_edge_turns`).
  double edge_turn = 0.0;
  GoalTolerances tolerances{.position = 0.007};
  /// A drag held against the rim jitters and never stays still: after 3 s no closer (the
  /// scoop's rule) it ends as reached and the butter decides. Generated tools and containers
  /// turned any way, 3 seeds: 160 of 180 without it, 169 with it; YCB 48 and 51 of 52.
  control::StopConditions stop{.twist_threshold = 0.002, .activation_distance = 0.15, .timeout_seconds = 30.0, .blocked_seconds = 3.0};
};

struct ScoopParameters {
  double above_height = 0.20;
  double insert_depth = 0.20;      ///< m below the rim at most; the measured bottom decides first
  /// m kept between the bowl's underside, level, and the measured bottom: half the grains' 8 mm
  /// radius, so that in a shallow container the bowl goes under the single layer on the bottom
  /// rather than over it, and more than the pans' depth error (p95 2.8 mm, perception-dev)
  double bottom_clearance = 0.004;
  double sweep = 0.05;             ///< m towards the far side while turning
  Vector3d lift{0.04, 0.0, 0.20};  ///< from the rim centre: along the far direction, sideways, up
  double insert_pitch = 55.0 * std::numbers::pi / 180;  ///< tip below horizontal going in
  double scoop_pitch = -20.0 * std::numbers::pi / 180;  ///< tip below horizontal when turned: the handle clears the rim
  double lift_pitch = -20.0 * std::numbers::pi / 180;   ///< tip below horizontal while lifting out
  /// m of insertion below which scooping is refused: the ladle lifted 11 grains from bowl_small
  /// with 1.35 cm (refused at the earlier 2 cm) and 1 from frying_pan with 1.15 cm
  double min_depth = 0.0125;
  double immersion = 0.03;         ///< m the bowl's centre goes below the contents' surface, when it is seen
  double wall_clearance = 0.005;   ///< m kept between the head's ends and the rim
  /// m of sweep a narrow container must leave: the least measured (generated spoons in generated
  /// mugs and cups, 3 seeds: 13 of 13 held 3 or more grains with 7.5 to 25 mm, 8 of 11 with more)
  double min_sweep = 0.0075;
  /// rad about the vertical, from away-from-the-shoulder to the way the scoop sweeps (positive
  /// counter-clockwise seen from above). An episode tries other turns when this one is out of
  /// the arm's reach.
  double direction_turn = 0.0;
  GoalTolerances tolerances{.position = 0.005};
  control::StopConditions above{.twist_threshold = 0.02, .activation_distance = 0.15, .on_contact = true, .timeout_seconds = 30.0};
  // the published 0.03 ends a unit-gain approach 3 cm short, above a shallow material
  // the insertion aims near the bottom, which may stop it short, jostling among grains too much
  // to stay still: held 3 s no closer, it ends there (gen:serving_spoon:0 in gen:bowl:1 timed out
  // 1 cm short on every seed, and lifted 13-16 grains with it)
  control::StopConditions insert{.twist_threshold = 0.005, .activation_distance = 0.20, .timeout_seconds = 20.0, .blocked_seconds = 3.0};
  // the turn ends where the material stops it, anywhere along the sweep: the published 1 cm
  // activation (and 3 cm after it) timed out the bundled spoon held 4-6 cm short by the grains
  // in the bowls, its bowl already under them; ending there, it lifts 6
  // in a narrow mug the grains and the wall jostle the bowl so that neither window stays still: a
  // turn no 2 mm closer for 3 s ends there too (the YCB mug timed out 1.8 cm from its goal)
  control::StopConditions scoop{.twist_threshold = 0.01, .activation_distance = 0.08, .timeout_seconds = 20.0, .blocked_seconds = 3.0};
  control::StopConditions lift_stop{.twist_threshold = 0.02, .activation_distance = 0.15, .timeout_seconds = 20.0};
};

struct CutParameters {
  double above_height = 0.30;
  double press = 0.01;        ///< m below the table top the cut aims at: the table stops the blade
  double pull_length = 0.30;  ///< m back along the blade
  double overhang = 0.01;     ///< m the full-depth edge reaches beyond the material's far end
  /// m kept between the material's top and the blade's back end when a shallow blade is pitched
  double handle_clearance = 0.015;
  GoalTolerances tolerances{.position = 0.005};
  control::StopConditions above{.twist_threshold = 0.02, .activation_distance = 0.15, .timeout_seconds = 30.0};
  control::StopConditions cut{.twist_threshold = 0.002, .activation_distance = 0.15, .on_contact = true, .timeout_seconds = 20.0};
  control::StopConditions pull{.twist_threshold = 0.02, .activation_distance = 0.15, .timeout_seconds = 20.0};
};

}  // namespace tooluse::skills
