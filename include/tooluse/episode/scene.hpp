#pragma once
// What an episode takes and gives: the objects, the options, how objects are scanned, and the
// result with its phases, snapshots and trajectory.
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/geometry/corpus.hpp"
#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/perception/types.hpp"
#include "tooluse/sim/material_options.hpp"
#include "tooluse/sim/recording.hpp"
#include "tooluse/skills/parameters.hpp"

namespace tooluse::episode {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using skills::CutParameters;
using skills::Goal;
using skills::ScoopParameters;
using skills::ScrapeParameters;

struct EpisodeObject {
  std::string name;
  TriangleMesh mesh;              ///< in the object's frame, metres
  std::optional<Points3> cloud;   ///< in the same frame; scanned from the mesh when absent
  /// What the camera scans when it differs from the simulated body: a generated object's mesh
  /// with its scan defects (holes, a missing underside) on a body that has none; `mesh` when absent.
  std::optional<TriangleMesh> scanned;
  const TriangleMesh& seen_mesh() const { return scanned ? *scanned : mesh; }
};

/// Joint positions over time (a recorded episode's trajectory, read back from its CSV).
struct JointTrajectory {
  std::vector<std::string> joint_names;
  std::vector<double> times;
  std::vector<Eigen::VectorXd> positions;

  /// Linear interpolation, held at the ends.
  Eigen::VectorXd at(double t) const {
    if (times.empty()) throw Error("the trajectory is empty");
    if (t <= times.front()) return positions.front();
    if (t >= times.back()) return positions.back();
    const auto k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    const double w = (t - times[k - 1]) / (times[k] - times[k - 1]);
    return (1 - w) * positions[k - 1] + w * positions[k];
  }
};

struct EpisodeOptions {
  std::uint64_t seed = 0;
  double control_rate = 100.0;     ///< Hz
  double max_sim_seconds = 60.0;   ///< the whole skill
  double settle_seconds = 1.0;     ///< after the skill, before the verdict
  double record_rate = 50.0;       ///< Hz of the recorded trajectory
  Vector3d container_offset{-0.17, -0.20, 0};  ///< from the table top centre (right of the robot)
  double container_yaw = 0;  ///< rad the container is turned about the vertical from its mesh's frame
  /// A scene drawn from the seed: the container turned by up to this much more either way (rad;
  /// π: any way) and moved by up to `container_offset_spread` (m, x and y) either way.
  double container_yaw_spread = 0;
  Eigen::Vector2d container_offset_spread = Eigen::Vector2d::Zero();
  perception::PerceptionOptions perception{};
  ScrapeParameters scrape{};
  ScoopParameters scoop{};
  CutParameters cut{};
  /// Grains at rest away from the tool and the arm freeze (2 cm/s for 0.25 s) and wake when those
  /// come within 3 cm or a body faster than 10 cm/s hits them: a scoop from a pot of 600 grains
  /// costs a quarter of its wall time (docs/sim.md).
  sim::GrainsOptions grains{.count = 160, .radius = 0.008, .rest_speed = 0.02, .wake_speed = 0.1};
  sim::PhysicsOptions physics{};
  /// Grains fill the container to this fraction of the height between its inner bottom and its
  /// spill level, so many as that takes (poured loose: 58 % of the volume), at most
  /// `max_grains`; 0: `grains.count` whatever the container. One count for every container
  /// heaped the mugs and left a single layer in the pans.
  double grains_fill = 0.85;
  /// Live grains at most. A fill that needs more rests them on a bed (`grains_bed`): one layer of
  /// static grains, as deep as the rest would reach. Without it they are the bottom's `max_grains`.
  int max_grains = 600;
  bool grains_bed = true;
  int min_grains_held = 3;
  /// Triangles of the container's collision mesh at most (within 2 cm clustering): Bullet's cost
  /// grows with the triangles near a body, and scans come with tens of thousands.
  int container_triangle_budget = 2000;
  /// The block to cut. Friction 0.5, not the original's 0.1: the product with the table's 0.6 made
  /// 0.06, ice on steel, and a scanned knife's blade (10 mm thick) pushed the block across the
  /// table instead of parting it; 0.5 is food on a wooden board.
  /// It sleeps until the blade comes (rest speed 5 mm/s): the cut's steps cost half as much, and
  /// generated and bundled blades and the YCB knife cut as they did awake (37 trials).
  sim::BlockOptions block{.nx = 8, .ny = 6, .nz = 2, .radius = 0.008, .friction = 0.5, .rest_speed = 0.005};
  double tool_mass = 0.12;  ///< kg, of the held tool in the simulation
  ScanPlan scan{};
  /// Cell of the grid that splits the tool's mesh into convex pieces for the simulation: smaller
  /// keeps shallower hollows (a spoon's bowl) open, at more pieces to collide. A scoop's cell is
  /// at most twice its perceived hollow's depth (not below 4 mm).
  double tool_collision_cell = 0.012;
  /// Replays these joint positions instead of running the skill (same scene, same seed): the arm
  /// tracks them with velocity commands, feed-forward plus `replay_gain` times the position error.
  std::optional<JointTrajectory> replay;
  double replay_gain = 10.0;  ///< 1/s
  /// Before it runs, the skill is rehearsed kinematically (a perfect arm, nothing in its way):
  /// a phase that fails there, or ends farther than this from its goal, refuses the episode as
  /// out of reach. 0 turns the rehearsal off.
  double reach_margin = 0.05;  ///< m
  /// m the robot's base stands closer to the table than its usual place (0.45 m from the front
  /// edge); a replay needs the value its recording had.
  double base_advance = 0;
  /// When the rehearsal finds a goal out of reach, the base drives towards the table in steps of
  /// 5 cm, up to this far in all, to the first place where every goal is within reach and one
  /// step beyond (goals at the edge of reach were reached there but the skill failed; back to
  /// the first place if the step beyond is out of reach again), and the episode starts again
  /// from there (0: it never moves).
  double max_base_advance = 0.15;
  bool rehearse_only = false;  ///< end once the rehearsal has passed (the search for the base's place)
  /// Called while the skill runs: at every change of phase and once per simulated second, with
  /// the phase ("settle" after the skill) and the simulated seconds since the skill began. For a
  /// progress line; it must not throw.
  std::function<void(const std::string& phase, double sim_seconds)> on_progress;
};

struct PhaseReport {
  std::string name;
  double start_time = 0, end_time = 0;
  std::string reason;   ///< why it ended
  bool reached = false;
  double final_distance = 0;
  int ticks = 0;
  double arm_contact_seconds = 0;  ///< how long the arm (not the tool) touched the container or the table
};

/// The scene at the end of a phase, for pictures: where the tool, the arm and the material were.
struct SceneSnapshot {
  std::string phase;
  double time = 0;
  Eigen::Isometry3d world_T_tool = Eigen::Isometry3d::Identity();
  std::vector<Vector3d> arm;       ///< link origins from the torso to the gripper, world frame
  std::vector<Vector3d> material;  ///< butter, grains or block spheres
};

struct EpisodeResult {
  std::string task;                 ///< the task type's name
  std::string tool, container;
  bool success = false;
  std::string reason;               ///< what decided the verdict, in words
  sim::Metric metric;
  std::vector<PhaseReport> phases;
  std::vector<Goal> goals;          ///< chain root frame
  double sim_time_s = 0, wall_time_s = 0, perception_ms = 0;
  double rehearsal_ms = 0;  ///< wall time of the kinematic rehearsals before the skill
  double physics_ms = 0;    ///< wall time of Bullet's steps while the skill ran and settled
  std::vector<std::string> joint_names;
  std::vector<sim::Frame> trajectory;  ///< joints, tool pose, material
  std::vector<double> error_times;     ///< per control tick: time and the phase's goal distance
  std::vector<double> goal_distances;
  std::vector<SceneSnapshot> snapshots;  ///< one at the end of every phase that ran, and one settled
  Eigen::Isometry3d world_T_container = Eigen::Isometry3d::Identity();  ///< the container's mesh frame
  double material_radius = 0;          ///< of the grains or block spheres (butter: its half size)
  int grains_poured = 0;               ///< scoop: grains poured into the container
  int grains_settled_in = 0;           ///< scoop: of those, the grains in it once settled, before the skill
  int grains_bed = 0;                  ///< scoop: static grains of the bed the live ones rest on (0: none)
  double grains_bed_depth = 0;         ///< scoop: m from the container's top down to the bed's top
  double base_advance = 0;             ///< m the base stood closer to the table than usual
  bool out_of_reach = false;           ///< refused: the rehearsal found a goal the arm cannot reach
  Vector3d table_top_centre = Vector3d::Zero();
  Vector3d table_size = Vector3d::Zero();
  double position_tolerance = 0;       ///< the goal dead band of the skill's phases
  bool replayed = false;               ///< a recorded trajectory was played instead of the skill
  std::vector<std::string> warnings;
  perception::ToolFeatures tool_features;  ///< tool frame
  std::optional<perception::ContainerModel> container_model;  ///< world frame
};

/// The bundled procedural objects as episode inputs (a generated one by its `gen:` name).
inline EpisodeObject kitchen_tool_object(const std::string& name) {
  if (const auto gen = parse_corpus_name(name)) {
    GeneratedTool g = corpus_tool(*gen);
    return {name, g.shape.object.mesh(), std::nullopt, std::move(g.scanned)};
  }
  return {name, kitchen_tool(name).object.mesh(), std::nullopt, std::nullopt};
}
inline EpisodeObject kitchen_container_object(const std::string& name) {
  if (const auto gen = parse_corpus_name(name)) {
    GeneratedContainer g = corpus_container(*gen);
    return {name, g.shape.object.mesh(), std::nullopt, std::move(g.scanned)};
  }
  return {name, kitchen_container(name).object.mesh(), std::nullopt, std::nullopt};
}

}  // namespace tooluse::episode
