#pragma once
// Episode options by name ("scoop.sweep", "grains.count"), so that a skill's parameters can be
// changed from a command line or a configuration file without rebuilding: a sweep over a
// parameter, or one tool's adjustment, is then data.
#include <cmath>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/episode/scene.hpp"

namespace tooluse::episode {

/// One named option: how to read and write it, what it is.
struct EpisodeSetting {
  std::string name;
  std::string unit;         ///< "m", "rad", "s", "m/s", "count", "0/1", ...
  std::string description;
  std::function<double(const EpisodeOptions&)> get;
  std::function<void(EpisodeOptions&, double)> set;  ///< the value is checked before this is called
  bool integral = false;
  double min_value = -HUGE_VAL, max_value = HUGE_VAL;
};

namespace detail {

template <class Field>
EpisodeSetting setting(std::string name, std::string unit, std::string description, Field field, double lo = -HUGE_VAL,
                       double hi = HUGE_VAL) {
  EpisodeSetting s{std::move(name), std::move(unit), std::move(description), nullptr, nullptr, false, lo, hi};
  using T = std::remove_reference_t<decltype(field(std::declval<EpisodeOptions&>()))>;
  s.integral = std::is_integral_v<T>;
  if constexpr (std::is_same_v<T, bool>) s.min_value = 0, s.max_value = 1;
  s.get = [field](const EpisodeOptions& o) { return static_cast<double>(field(const_cast<EpisodeOptions&>(o))); };
  s.set = [field](EpisodeOptions& o, double v) {
    if constexpr (std::is_same_v<T, bool>) field(o) = v != 0;
    else field(o) = static_cast<T>(v);
  };
  return s;
}

template <class StopOf>
void add_stop_settings(std::vector<EpisodeSetting>& out, const std::string& prefix, StopOf stop) {
  out.push_back(setting(prefix + ".twist_threshold", "m/s, rad/s", "the phase ends when every twist component stays below this",
                        [stop](EpisodeOptions& o) -> double& { return stop(o).twist_threshold; }, 0.0));
  out.push_back(setting(prefix + ".activation_distance", "m", "the stillness stop counts only this close to the goal",
                        [stop](EpisodeOptions& o) -> double& { return stop(o).activation_distance; }, 0.0));
  out.push_back(setting(prefix + ".on_contact", "0/1", "the phase also ends on contact",
                        [stop](EpisodeOptions& o) -> bool& { return stop(o).on_contact; }));
  out.push_back(setting(prefix + ".timeout", "s", "the phase fails after this long",
                        [stop](EpisodeOptions& o) -> double& { return stop(o).timeout_seconds; }, 0.0));
  out.push_back(setting(prefix + ".blocked_seconds", "s", "0: off; else the phase ends, reached, when near the goal it comes no closer for this long",
                        [stop](EpisodeOptions& o) -> double& { return stop(o).blocked_seconds; }, 0.0));
}

template <class TolOf>
void add_tolerance_settings(std::vector<EpisodeSetting>& out, const std::string& prefix, TolOf tol) {
  out.push_back(setting(prefix + ".position_tolerance", "m", "the dead band around every position goal",
                        [tol](EpisodeOptions& o) -> double& { return tol(o).position; }, 0.0));
  out.push_back(setting(prefix + ".position_gain", "1/s", "the rate every position error closes at",
                        [tol](EpisodeOptions& o) -> double& { return tol(o).position_gain; }, 0.01, 100.0));
  out.push_back(setting(prefix + ".position_step", "m", "the cap on the position error the gain acts on (0: none)",
                        [tol](EpisodeOptions& o) -> double& { return tol(o).position_step; }, 0.0, 10.0));
  out.push_back(setting(prefix + ".rotation_gain", "1/s", "the rate every rotation error closes at",
                        [tol](EpisodeOptions& o) -> double& { return tol(o).rotation_gain; }, 0.01, 100.0));
  out.push_back(setting(prefix + ".rotation_step", "rad", "the cap on the rotation error the gain acts on",
                        [tol](EpisodeOptions& o) -> double& { return tol(o).rotation_step; }, 1e-3, 3.2));
}

}  // namespace detail

/// Every option `set_episode_option` knows, in a fixed order.
inline const std::vector<EpisodeSetting>& episode_settings() {
  static const std::vector<EpisodeSetting> all = [] {
    using detail::setting;
    std::vector<EpisodeSetting> s;
    s.push_back(setting("episode.control_rate", "Hz", "controller ticks per second", [](EpisodeOptions& o) -> double& { return o.control_rate; }, 1.0, 10000.0));
    s.push_back(setting("episode.max_sim_time", "s", "the whole skill at most", [](EpisodeOptions& o) -> double& { return o.max_sim_seconds; }, 0.0));
    s.push_back(setting("episode.settle_time", "s", "stillness after the skill, before the verdict", [](EpisodeOptions& o) -> double& { return o.settle_seconds; }, 0.0));
    s.push_back(setting("episode.record_rate", "Hz", "rows per second of the trajectory CSV", [](EpisodeOptions& o) -> double& { return o.record_rate; }, 1.0, 10000.0));
    s.push_back(setting("episode.tool_collision_cell", "m", "grid cell splitting the tool's mesh into convex pieces", [](EpisodeOptions& o) -> double& { return o.tool_collision_cell; }, 0.002, 0.05));
    s.push_back(setting("episode.tool_mass", "kg", "of the held tool in the simulation", [](EpisodeOptions& o) -> double& { return o.tool_mass; }, 0.001, 5.0));
    s.push_back(setting("physics.dt", "s", "per physics step (0: the step the task's material needs)", [](EpisodeOptions& o) -> double& { return o.physics.dt; }, 0.0, 0.01));
    s.push_back(setting("physics.solver_iterations", "count", "of Bullet's contact solver per step", [](EpisodeOptions& o) -> int& { return o.physics.solver_iterations; }, 1, 1000));
    s.push_back(setting("physics.contact_breaking_threshold", "m", "Bullet's: contacts kept this far apart, and every moving body's broadphase box grown by it (0: what the task's material needs)", [](EpisodeOptions& o) -> double& { return o.physics.contact_breaking_threshold; }, 0.0, 0.1));
    s.push_back(setting("physics.broadphase_margin", "m", "Bullet's: how far a moving body's broadphase box is fattened; bodies pair while their fat boxes overlap (0: what the task's material needs)", [](EpisodeOptions& o) -> double& { return o.physics.broadphase_margin; }, 0.0, 0.5));
    s.push_back(setting("episode.container_triangle_budget", "count", "triangles of the container's collision mesh at most", [](EpisodeOptions& o) -> int& { return o.container_triangle_budget; }, 12, 1e7));

    s.push_back(setting("episode.container_x", "m", "where the container stands: from the table's centre, away from the robot", [](EpisodeOptions& o) -> double& { return o.container_offset.x(); }, -0.5, 0.5));
    s.push_back(setting("episode.container_y", "m", "where the container stands: from the table's centre, to the robot's left", [](EpisodeOptions& o) -> double& { return o.container_offset.y(); }, -0.8, 0.8));
    s.push_back(setting("episode.container_yaw", "rad", "the container turned about the vertical from its mesh's frame", [](EpisodeOptions& o) -> double& { return o.container_yaw; }, -6.3, 6.3));
    s.push_back(setting("episode.container_yaw_spread", "rad", "the seed turns the container up to this much more either way (3.1416: any way)", [](EpisodeOptions& o) -> double& { return o.container_yaw_spread; }, 0.0, 3.1416));
    s.push_back(setting("episode.container_x_spread", "m", "the seed moves the container up to this far either way, away from the robot", [](EpisodeOptions& o) -> double& { return o.container_offset_spread.x(); }, 0.0, 0.5));
    s.push_back(setting("episode.container_y_spread", "m", "the seed moves the container up to this far either way, to the robot's left", [](EpisodeOptions& o) -> double& { return o.container_offset_spread.y(); }, 0.0, 0.8));
    s.push_back(setting("episode.base_advance", "m", "the base stands this much closer to the table", [](EpisodeOptions& o) -> double& { return o.base_advance; }, 0.0, 0.3));
    s.push_back(setting("episode.max_base_advance", "m", "the base may drive this much closer when a goal is out of reach", [](EpisodeOptions& o) -> double& { return o.max_base_advance; }, 0.0, 0.3));
    s.push_back(setting("episode.reach_margin", "m", "a rehearsed phase ending farther than this from its goal is out of reach (0: no rehearsal)", [](EpisodeOptions& o) -> double& { return o.reach_margin; }, 0.0, 10.0));

    s.push_back(setting("scrape.above_height", "m", "above the edge point", [](EpisodeOptions& o) -> double& { return o.scrape.above_height; }, 0.0, 2.0));
    s.push_back(setting("scrape.drag_length", "m", "the drag back over the rim at most", [](EpisodeOptions& o) -> double& { return o.scrape.drag_length; }, 0.0, 2.0));
    s.push_back(setting("scrape.drag_beyond", "m", "how far past the rim the drag carries the action centre", [](EpisodeOptions& o) -> double& { return o.scrape.drag_beyond; }, 0.0, 2.0));
    s.push_back(setting("scrape.tilt", "rad", "tip below heel, so the face meets the rim first", [](EpisodeOptions& o) -> double& { return o.scrape.tilt; }, -1.5, 1.5));
    s.push_back(setting("scrape.edge_turn", "rad", "about the rim's axis from the rim point nearest the tool to the one scraped on", [](EpisodeOptions& o) -> double& { return o.scrape.edge_turn; }, -3.15, 3.15));
    s.push_back(setting("scrape.flat_tilt", "rad", "the tilt when the tilted head would not fit the aperture", [](EpisodeOptions& o) -> double& { return o.scrape.flat_tilt; }, -1.5, 1.5));
    detail::add_tolerance_settings(s, "scrape", [](EpisodeOptions& o) -> skills::GoalTolerances& { return o.scrape.tolerances; });
    detail::add_stop_settings(s, "scrape.stop", [](EpisodeOptions& o) -> control::StopConditions& { return o.scrape.stop; });

    s.push_back(setting("scoop.above_height", "m", "above the aperture centre", [](EpisodeOptions& o) -> double& { return o.scoop.above_height; }, 0.0, 2.0));
    s.push_back(setting("scoop.insert_depth", "m", "below the rim at most (the measured bottom decides first)", [](EpisodeOptions& o) -> double& { return o.scoop.insert_depth; }, 0.0, 2.0));
    s.push_back(setting("scoop.bottom_clearance", "m", "kept between the level bowl's underside and the measured bottom", [](EpisodeOptions& o) -> double& { return o.scoop.bottom_clearance; }, 0.0, 1.0));
    s.push_back(setting("scoop.sweep", "m", "towards the far side while turning", [](EpisodeOptions& o) -> double& { return o.scoop.sweep; }, 0.0, 1.0));
    s.push_back(setting("scoop.lift_offset.far", "m", "the lift's goal from the rim centre, towards the far side", [](EpisodeOptions& o) -> double& { return o.scoop.lift.x(); }, -1.0, 1.0));
    s.push_back(setting("scoop.lift_offset.side", "m", "the lift's goal from the rim centre, sideways", [](EpisodeOptions& o) -> double& { return o.scoop.lift.y(); }, -1.0, 1.0));
    s.push_back(setting("scoop.lift_offset.up", "m", "the lift's goal from the rim centre, up", [](EpisodeOptions& o) -> double& { return o.scoop.lift.z(); }, 0.0, 2.0));
    s.push_back(setting("scoop.insert_pitch", "rad", "tip below horizontal going in", [](EpisodeOptions& o) -> double& { return o.scoop.insert_pitch; }, -1.6, 1.6));
    s.push_back(setting("scoop.scoop_pitch", "rad", "tip below horizontal when turned (negative: tip down)", [](EpisodeOptions& o) -> double& { return o.scoop.scoop_pitch; }, -1.6, 1.6));
    s.push_back(setting("scoop.lift_pitch", "rad", "tip below horizontal while lifting out", [](EpisodeOptions& o) -> double& { return o.scoop.lift_pitch; }, -1.6, 1.6));
    s.push_back(setting("scoop.immersion", "m", "how far below the contents' surface the bowl's centre goes", [](EpisodeOptions& o) -> double& { return o.scoop.immersion; }, 0.0, 1.0));
    s.push_back(setting("scoop.wall_clearance", "m", "kept between the head's ends and the rim (a narrow container shortens the sweep for it)", [](EpisodeOptions& o) -> double& { return o.scoop.wall_clearance; }, 0.0, 0.1));
    s.push_back(setting("scoop.min_sweep", "m", "sweep a narrow container must leave the head, or the scoop is refused", [](EpisodeOptions& o) -> double& { return o.scoop.min_sweep; }, 0.0, 1.0));
    s.push_back(setting("scoop.min_depth", "m", "insertion below which scooping is refused", [](EpisodeOptions& o) -> double& { return o.scoop.min_depth; }, 0.0, 1.0));
    s.push_back(setting("scoop.direction_turn", "rad", "about the vertical from away-from-the-shoulder to the way the scoop sweeps", [](EpisodeOptions& o) -> double& { return o.scoop.direction_turn; }, -3.15, 3.15));
    detail::add_tolerance_settings(s, "scoop", [](EpisodeOptions& o) -> skills::GoalTolerances& { return o.scoop.tolerances; });
    detail::add_stop_settings(s, "scoop.above", [](EpisodeOptions& o) -> control::StopConditions& { return o.scoop.above; });
    detail::add_stop_settings(s, "scoop.insert", [](EpisodeOptions& o) -> control::StopConditions& { return o.scoop.insert; });
    detail::add_stop_settings(s, "scoop.scoop", [](EpisodeOptions& o) -> control::StopConditions& { return o.scoop.scoop; });
    detail::add_stop_settings(s, "scoop.lift", [](EpisodeOptions& o) -> control::StopConditions& { return o.scoop.lift_stop; });
    s.push_back(setting("grains.fill", "", "fraction of the container's depth the grains fill (0: grains.count)", [](EpisodeOptions& o) -> double& { return o.grains_fill; }, 0.0, 1.0));
    s.push_back(setting("grains.max_count", "count", "grains poured at most when filling (the live ones, with a bed)", [](EpisodeOptions& o) -> int& { return o.max_grains; }, 1, 100000));
    s.push_back(setting("grains.bed", "", "a fill of more than grains.max_count rests them on one layer of static grains as deep as the rest would reach", [](EpisodeOptions& o) -> bool& { return o.grains_bed; }));
    s.push_back(setting("grains.count", "count", "grains poured when grains.fill is 0", [](EpisodeOptions& o) -> int& { return o.grains.count; }, 1, 100000));
    s.push_back(setting("grains.radius", "m", "of each grain", [](EpisodeOptions& o) -> double& { return o.grains.radius; }, 0.001, 0.1));
    s.push_back(setting("grains.mass", "kg", "of each grain", [](EpisodeOptions& o) -> double& { return o.grains.mass; }, 1e-6, 10.0));
    s.push_back(setting("grains.friction", "", "of each grain", [](EpisodeOptions& o) -> double& { return o.grains.friction; }, 0.0, 10.0));
    s.push_back(setting("grains.rest_speed", "m/s", "grains slower than this, away from the tool, are frozen (0: never)", [](EpisodeOptions& o) -> double& { return o.grains.rest_speed; }, 0.0, 1.0));
    s.push_back(setting("grains.rest_seconds", "s", "how long a grain rests before it is frozen", [](EpisodeOptions& o) -> double& { return o.grains.rest_seconds; }, 0.002, 10.0));
    s.push_back(setting("grains.wake_margin", "m", "a frozen grain wakes when the tool or the arm comes this near", [](EpisodeOptions& o) -> double& { return o.grains.wake_margin; }, 0.0, 1.0));
    s.push_back(setting("grains.wake_speed", "m/s", "a frozen grain wakes when a body faster than this touches it (0: grains.rest_speed)", [](EpisodeOptions& o) -> double& { return o.grains.wake_speed; }, 0.0, 10.0));
    s.push_back(setting("grains.min_held", "count", "grains above the rim after the lift for a success", [](EpisodeOptions& o) -> int& { return o.min_grains_held; }, 1, 100000));

    s.push_back(setting("cut.above_height", "m", "above the material", [](EpisodeOptions& o) -> double& { return o.cut.above_height; }, 0.0, 2.0));
    s.push_back(setting("cut.press", "m", "below the table top the cut aims at", [](EpisodeOptions& o) -> double& { return o.cut.press; }, 0.0, 0.2));
    s.push_back(setting("cut.pull_length", "m", "back along the blade", [](EpisodeOptions& o) -> double& { return o.cut.pull_length; }, 0.0, 2.0));
    s.push_back(setting("cut.overhang", "m", "the full-depth edge beyond the material's far end", [](EpisodeOptions& o) -> double& { return o.cut.overhang; }, -0.5, 0.5));
    s.push_back(setting("cut.handle_clearance", "m", "between the material's top and a pitched blade's back end", [](EpisodeOptions& o) -> double& { return o.cut.handle_clearance; }, 0.0, 0.5));
    detail::add_tolerance_settings(s, "cut", [](EpisodeOptions& o) -> skills::GoalTolerances& { return o.cut.tolerances; });
    detail::add_stop_settings(s, "cut.above", [](EpisodeOptions& o) -> control::StopConditions& { return o.cut.above; });
    detail::add_stop_settings(s, "cut.cut", [](EpisodeOptions& o) -> control::StopConditions& { return o.cut.cut; });
    detail::add_stop_settings(s, "cut.pull", [](EpisodeOptions& o) -> control::StopConditions& { return o.cut.pull; });
    s.push_back(setting("perception.voxels_per_diagonal", "count", "a tool's voxel grid: its cloud's diagonal over this", [](EpisodeOptions& o) -> double& { return o.perception.preprocess.voxels_per_diagonal; }, 10.0, 1000.0));
    s.push_back(setting("perception.max_voxels", "count", "a tool's voxels at most (0: no cap)", [](EpisodeOptions& o) -> int& { return o.perception.preprocess.max_voxels; }, 0, 1e6));
    s.push_back(setting("perception.container_voxels_per_diagonal", "count", "a container's voxel grid: its cloud's diagonal over this", [](EpisodeOptions& o) -> double& { return o.perception.container_preprocess.voxels_per_diagonal; }, 10.0, 1000.0));
    s.push_back(setting("perception.outlier_std_ratio", "", "a point farther than this many deviations from its neighbours is an outlier", [](EpisodeOptions& o) -> double& { return o.perception.preprocess.outlier_std_ratio; }, 0.5, 10.0));
    s.push_back(setting("perception.max_parts", "count", "parts a tool is segmented into at most", [](EpisodeOptions& o) -> int& { return o.perception.segment.max_parts; }, 1, 8));
    s.push_back(setting("perception.part_price", "", "a tool's segmentation: the score added per part beyond the first, times the cloud's diagonal", [](EpisodeOptions& o) -> double& { return o.perception.segment.part_price; }, 0.0, 0.1));
    s.push_back(setting("perception.min_task_score", "", "a part scored below this for the task leaves the tool unusable", [](EpisodeOptions& o) -> double& { return o.perception.tool_features.min_task_score; }, 0.0, 1.0));
    s.push_back(setting("perception.rim_band_voxels", "count", "voxels of the top band taken as a container's rim", [](EpisodeOptions& o) -> double& { return o.perception.container.rim_band_voxels; }, 0.25, 10.0));
    s.push_back(setting("block.friction", "", "of the block's spheres", [](EpisodeOptions& o) -> double& { return o.block.friction; }, 0.0, 10.0));
    s.push_back(setting("block.rest_speed", "m/s", "the block sleeps slower than this until touched (0: never)", [](EpisodeOptions& o) -> double& { return o.block.rest_speed; }, 0.0, 1.0));
    return s;
  }();
  return all;
}

namespace detail {
inline void check_range(const EpisodeSetting& s, double value) {
  if (!std::isfinite(value)) throw Error("setting '" + s.name + "': the value is not a finite number");
  if (s.integral && value != std::round(value)) throw Error("setting '" + s.name + "' takes a whole number, got " + std::to_string(value));
  if (value < s.min_value || value > s.max_value)
    throw Error("setting '" + s.name + "' = " + std::to_string(value) + " is outside [" + std::to_string(s.min_value) + ", " +
                std::to_string(s.max_value) + "] (" + s.description + ")");
}
}  // namespace detail

/// Every option within its range, or an error naming the first that is not: the ranges are
/// stated once, in `episode_settings`, for the command line and for C++ callers alike.
inline void check_episode_options(const EpisodeOptions& options) {
  for (const auto& s : episode_settings()) detail::check_range(s, s.get(options));
}

/// Sets one option by name; an unknown name, a value that is not a finite number, not a whole
/// number where one is needed, or out of the option's range is refused naming the option.
inline void set_episode_option(EpisodeOptions& options, std::string_view name, double value) {
  for (const auto& s : episode_settings()) {
    if (s.name != name) continue;
    detail::check_range(s, value);
    s.set(options, value);
    return;
  }
  throw Error("no setting '" + std::string(name) + "' (tooluse settings lists them)");
}

/// "name=value" as given on a command line.
inline void set_episode_option(EpisodeOptions& options, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) throw Error("a setting is NAME=VALUE, got '" + std::string(assignment) + "'");
  const std::string name(assignment.substr(0, eq)), text(assignment.substr(eq + 1));
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw Error("setting '" + name + "': '" + text + "' is not a number");
  set_episode_option(options, name, value);
}

}  // namespace tooluse::episode
