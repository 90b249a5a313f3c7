#pragma once
// One episode: a tool and a container (meshes, and optionally their point clouds) → perception →
// the tool placed in the PR2's right gripper at the perceived grasp → the skill built from the
// perceived features → the Bullet simulation with its material → the automatic success measure.
//
// The world frame is the robot's base_footprint; the chain's root is base_link. The container
// stands on the table in front of the right arm; perception sees it from the robot's head and
// reports it in the world frame (a calibrated camera), and sees the tool on its own from around.
#include <chrono>
#include <map>
#include <set>
#include <optional>
#include <variant>

#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/pool.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/kinematics/urdf.hpp"
#include "tooluse/perception/pipeline.hpp"
#include "tooluse/robots/pr2.hpp"
#include "tooluse/sim/materials.hpp"
#include "tooluse/sim/recording.hpp"
#include "tooluse/sim/robot.hpp"
#include "tooluse/skills/cut.hpp"
#include "tooluse/skills/scoop.hpp"
#include "tooluse/skills/scrape.hpp"

namespace tooluse::skills {

inline constexpr int kArmDof = 8;

inline const std::vector<std::string>& pr2_right_arm_joints() {
  static const std::vector<std::string> names{"torso_lift_joint",       "r_shoulder_pan_joint", "r_shoulder_lift_joint",
                                              "r_upper_arm_roll_joint", "r_elbow_flex_joint",   "r_forearm_roll_joint",
                                              "r_wrist_flex_joint",     "r_wrist_roll_joint"};
  return names;
}

struct EpisodeObject {
  std::string name;
  TriangleMesh mesh;              ///< in the object's frame, metres
  std::optional<Points3> cloud;   ///< in the same frame; scanned from the mesh when absent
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
  perception::PerceptionOptions perception{};
  ScrapeParameters scrape{};
  ScoopParameters scoop{};
  CutParameters cut{};
  sim::GrainsOptions grains{.count = 160, .radius = 0.008};
  /// Grains fill the container to this fraction of the height between its inner bottom and its
  /// spill level, so many as that takes (poured loose: 58 % of the volume), at most
  /// `max_grains`; 0: `grains.count` whatever the container. One count for every container
  /// heaped the mugs and left a single layer in the pans.
  double grains_fill = 0.85;
  int max_grains = 600;
  int min_grains_held = 3;
  /// Triangles of the container's collision mesh at most (within 2 cm clustering): Bullet's cost
  /// grows with the triangles near a body, and scans come with tens of thousands.
  int container_triangle_budget = 2000;
  /// The block to cut. Friction 0.5, not the original's 0.1: the product with the table's 0.6 made
  /// 0.06, ice on steel, and a scanned knife's blade (10 mm thick) pushed the block across the
  /// table instead of parting it; 0.5 is food on a wooden board.
  sim::BlockOptions block{.nx = 8, .ny = 6, .nz = 2, .radius = 0.008, .friction = 0.5};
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
  Task task = Task::scrape;
  std::string tool, container;
  bool success = false;
  std::string reason;               ///< what decided the verdict, in words
  sim::Metric metric;
  std::vector<PhaseReport> phases;
  std::vector<Goal> goals;          ///< chain root frame
  double sim_time_s = 0, wall_time_s = 0, perception_ms = 0;
  std::vector<std::string> joint_names;
  std::vector<sim::Frame> trajectory;  ///< joints, tool pose, material
  std::vector<double> error_times;     ///< per control tick: time and the phase's goal distance
  std::vector<double> goal_distances;
  std::vector<SceneSnapshot> snapshots;  ///< one at the end of every phase that ran, and one settled
  Eigen::Isometry3d world_T_container = Eigen::Isometry3d::Identity();  ///< the container's mesh frame
  double material_radius = 0;          ///< of the grains or block spheres (butter: its half size)
  int grains_poured = 0;               ///< scoop: grains poured into the container
  int grains_settled_in = 0;           ///< scoop: of those, the grains in it once settled, before the skill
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

namespace detail {
/// Convex pieces for a concave tool: the surface, sampled finely, grouped by the cell of a grid
/// its points fall in, each group a convex piece (thin walls, like a ladle's bowl, stay thin and
/// open; a blade's two faces share cells and make thin slabs).
inline std::vector<Points3> convex_cells(const TriangleMesh& mesh, double cell) {
  std::map<std::array<long, 3>, std::vector<Vector3>> groups;
  auto add = [&](const Vector3& p) {
    groups[grid_cell(p, cell)].push_back(p);
  };
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Vector3 a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)), c = mesh.vertices.col(mesh.faces(2, f));
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::clamp(static_cast<int>(std::ceil(longest / (0.5 * cell))), 1, 200);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) add(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
  }
  std::vector<Points3> pieces;
  for (auto& [key, v] : groups) {
    std::sort(v.begin(), v.end(), [](const Vector3& x, const Vector3& y) { return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3); });
    v.erase(std::unique(v.begin(), v.end()), v.end());
    Vector3 lo = v.front(), hi = v.front();
    for (const auto& p : v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    if (v.size() < 4 || (hi - lo).maxCoeff() < 1e-4) continue;  // a sliver: its neighbours' pieces cover it
    // the extreme points along 26 directions: a hull of at most 26 vertices, within a small
    // fraction of the cell of the full one, keeps Bullet's support mapping cheap for dense scans
    std::vector<Vector3> kept;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Vector3 d(dx, dy, dz);
          const Vector3* best = &v.front();
          for (const auto& p : v)
            if (p.dot(d) > best->dot(d)) best = &p;
          if (std::find(kept.begin(), kept.end(), *best) == kept.end()) kept.push_back(*best);
        }
    if (kept.size() < 4) continue;
    Points3 p(3, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t i = 0; i < kept.size(); ++i) p.col(static_cast<Eigen::Index>(i)) = kept[i];
    pieces.push_back(std::move(p));
  }
  return pieces;
}

/// A lighter collision mesh for a dense scan: vertices merged cell by cell (each cell's mean),
/// triangles that collapse dropped. Bullet tests every triangle near a body; a 16k-triangle scan
/// of a bowl made each step tens of times slower than the bundled bowl.
inline TriangleMesh clustered(const TriangleMesh& mesh, double cell) {
  std::map<std::array<long, 3>, int> index;
  std::vector<Vector3> sums;
  std::vector<int> counts, remap(static_cast<std::size_t>(mesh.vertices.cols()));
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i) {
    const Vector3 p = mesh.vertices.col(i);
    const auto [it, fresh] = index.try_emplace(grid_cell(p, cell), static_cast<int>(sums.size()));
    if (fresh) sums.push_back(Vector3::Zero()), counts.push_back(0);
    sums[static_cast<std::size_t>(it->second)] += p;
    ++counts[static_cast<std::size_t>(it->second)];
    remap[static_cast<std::size_t>(i)] = it->second;
  }
  TriangleMesh out;
  out.vertices.resize(3, static_cast<Eigen::Index>(sums.size()));
  for (std::size_t k = 0; k < sums.size(); ++k) out.vertices.col(static_cast<Eigen::Index>(k)) = sums[k] / counts[k];
  std::vector<Eigen::Vector3i> faces;
  std::set<std::array<int, 3>> seen;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3i t(remap[static_cast<std::size_t>(mesh.faces(0, f))], remap[static_cast<std::size_t>(mesh.faces(1, f))],
                            remap[static_cast<std::size_t>(mesh.faces(2, f))]);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    std::array<int, 3> key{t[0], t[1], t[2]};
    std::sort(key.begin(), key.end());
    if (seen.insert(key).second) faces.push_back(t);
  }
  out.faces.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t k = 0; k < faces.size(); ++k) out.faces.col(static_cast<Eigen::Index>(k)) = faces[k];
  return out;
}

inline Eigen::Isometry3d translation(const Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  return T;
}

/// Views of an object from around it (a turntable), at `range` from its centre.
inline std::vector<Eigen::Isometry3d> views_around(const Vector3d& centre, double range) {
  std::vector<Eigen::Isometry3d> views;
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * std::numbers::pi * k / 6, e = (k % 2 ? 0.6 : -0.4);
    const Vector3d eye = centre + range * Vector3d(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
    views.push_back(look_at(eye, centre, std::abs(std::sin(e)) > 0.99 ? Vector3d::UnitX() : Vector3d::UnitZ()));
  }
  return views;
}

/// Runs a goal phase kinematically (a perfect velocity-controlled arm) to find a start pose.
template <class Phase>
bool settle_kinematically(Phase& phase, Eigen::Matrix<double, kArmDof, 1>& q, double seconds) {
  control::PhaseInput<kArmDof> in;
  control::PhaseOutput<kArmDof> out;
  in.q = q;
  in.q_dot_measured.setZero();
  phase.start(0);
  for (double t = 0; t < seconds; t += 0.01) {
    in.time = t;
    const auto end = phase.update(in, out);
    if (end != control::PhaseEnd::running) {
      q = in.q;
      return control::reached_goal(end);
    }
    in.q_dot_measured = out.command;
    in.q += 0.01 * out.command;
  }
  q = in.q;
  return false;
}

inline std::string metres(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f m", v);
  return b;
}

/// A phase a perfect arm cannot complete, and why.
struct Unreachable {
  std::string phase;
  std::string reason;
};

/// The skill rehearsed on a perfect velocity-controlled arm with nothing to collide with, from
/// q: the first phase that fails there, or ends more than `margin` from its goal, or nothing.
/// What fails here is out of the arm's reach whatever the material does.
template <class Skill>
std::optional<Unreachable> out_of_reach(Skill skill, Eigen::Matrix<double, kArmDof, 1> q, double seconds, double margin) {
  control::PhaseInput<kArmDof> in;
  control::PhaseOutput<kArmDof> out;
  in.q = q;
  in.q_dot_measured.setZero();
  in.contact = false;
  for (in.time = 0; in.time < seconds && skill.sequence.status() == control::RunnerStatus::running; in.time += 0.01) {
    skill.sequence.update(in, out);
    if (!out.command.allFinite()) out.command.setZero();
    in.q_dot_measured = out.command;
    in.q += 0.01 * out.command;
  }
  for (const auto& e : skill.sequence.log()) {
    if (e.ticks == 0) break;
    const std::string d = metres(e.final_goal_distance), lead = "phase '" + e.name + "' is out of the arm's reach: rehearsed on a perfect arm with nothing in its way it ";
    if (e.end == control::PhaseEnd::running || !control::reached_goal(e.end))
      return Unreachable{e.name, lead + "ended " + (e.end == control::PhaseEnd::running ? std::string("unfinished") : std::string(control::to_string(e.end))) +
                                     ", " + d + " from its goal"};
    if (e.final_goal_distance > margin) return Unreachable{e.name, lead + "got no nearer than " + d + " to its goal"};
  }
  return std::nullopt;
}

/// Spheres of one radius at the given centres, as one mesh (for the scanner: 48 triangles each).
inline TriangleMesh spheres_mesh(const std::vector<Vector3d>& centres, double radius) {
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k <= 4; ++k) {
    const double a = std::numbers::pi * (k / 4.0 - 0.5);
    profile.emplace_back(k == 0 || k == 4 ? 0.0 : radius * std::cos(a), radius * std::sin(a));
  }
  const TriangleMesh one = make_revolved(profile, 8);
  TriangleMesh all;
  const Eigen::Index nv = one.vertices.cols(), nf = one.faces.cols(), n = static_cast<Eigen::Index>(centres.size());
  all.vertices.resize(3, nv * n);
  all.faces.resize(3, nf * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    all.vertices.middleCols(i * nv, nv) = one.vertices.colwise() + centres[static_cast<std::size_t>(i)];
    all.faces.middleCols(i * nf, nf) = one.faces.array() + static_cast<int>(i * nv);
  }
  return all;
}

}  // namespace detail

/// The bundled procedural objects as episode inputs.
inline EpisodeObject kitchen_tool_object(const std::string& name) { return {name, kitchen_tool(name).object.mesh(), std::nullopt}; }
inline EpisodeObject kitchen_container_object(const std::string& name) {
  return {name, kitchen_container(name).object.mesh(), std::nullopt};
}

/// The scene each task runs on by default.
struct DefaultScene {
  std::string tool, container;
};
inline DefaultScene default_scene(Task task) {
  switch (task) {
    case Task::scrape: return {"spatula_flat", "bowl"};
    case Task::scoop: return {"ladle", "bowl"};
    case Task::cut: return {"chef_knife", "block"};
  }
  return {};
}

namespace detail {
inline EpisodeResult run_episode_here(Task task, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                                      const EpisodeOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  EpisodeResult result;
  result.task = task;
  result.tool = tool_object.name;
  result.container = container_object ? container_object->name : "block";
  result.replayed = options.replay.has_value();
  result.base_advance = options.base_advance;
  result.metric.name = task == Task::scrape ? "material inside the container" : task == Task::scoop ? "grains held after the lift" : "glue joints left across the cut";
  auto finish = [&](std::string reason) {
    result.reason = std::move(reason);
    result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return result;
  };
  try {
    static const kinematics::RobotModel robot_model = kinematics::parse_urdf(robots::pr2_urdf);
    static const kinematics::Chain chain = kinematics::Chain::build(robot_model, "base_link", "r_gripper_tool_frame");
    const std::string hand = "r_gripper_tool_frame";
    result.joint_names = pr2_right_arm_joints();
    if (options.replay) {
      const JointTrajectory& t = *options.replay;
      if (t.joint_names != result.joint_names) return finish("the replayed trajectory's joints are not the right arm's " + std::to_string(kArmDof));
      if (t.times.empty() || t.times.size() != t.positions.size()) return finish("the replayed trajectory is empty or ragged");
      for (std::size_t k = 0; k < t.times.size(); ++k) {
        if (!std::isfinite(t.times[k]) || t.positions[k].size() != kArmDof || !t.positions[k].allFinite())
          return finish("the replayed trajectory has a bad row " + std::to_string(k + 1));
        if (k > 0 && !(t.times[k] > t.times[k - 1])) return finish("the replayed trajectory's time does not increase at row " + std::to_string(k + 1));
      }
    }

    if (!(options.tool_collision_cell >= 0.002 && options.tool_collision_cell <= 0.05))
      return finish("the tool's collision cell must be 2 to 50 mm, not " + detail::metres(options.tool_collision_cell));
    if (!(options.base_advance >= 0 && options.base_advance <= 0.3))
      return finish("the base's advance towards the table must be 0 to 0.3 m, not " + detail::metres(options.base_advance));
    sim::WorldOptions world_options;
    world_options.table_top_centre.x() -= options.base_advance;  // the robot stays at the origin
    sim::World world(world_options);
    const Vector3d table_top = world.options().table_top_centre;
    result.table_top_centre = table_top;
    result.table_size = world.options().table_size;
    const Vector3d place = table_top + options.container_offset;

    // -- perception of the tool, seen on its own from around ------------------------------------
    if (tool_object.mesh.faces.cols() == 0 && !tool_object.cloud) return finish("the tool has neither a mesh nor a cloud");
    if (tool_object.mesh.faces.cols() == 0) return finish("the tool needs a mesh for the simulation");
    Points3 tool_cloud;
    if (tool_object.cloud) {
      tool_cloud = *tool_object.cloud;
    } else {
      const Vector3d c = 0.5 * (tool_object.mesh.vertices.rowwise().minCoeff() + tool_object.mesh.vertices.rowwise().maxCoeff());
      tool_cloud = scan_mesh(tool_object.mesh, detail::views_around(c, 0.5), DepthCamera{}, options.seed).points;
    }
    auto tool_seen = perception::perceive_tool(tool_cloud, task, options.perception);
    result.perception_ms += tool_seen.time_ms;
    result.warnings = tool_seen.warnings;
    result.tool_features = tool_seen.features;
    if (!tool_seen.features.usable) return finish("the tool has no part usable to " + std::string(to_string(task)) + ": " + tool_seen.features.reason);

    // -- the container (or the material to cut) on the table, seen from the head ----------------
    static const Eigen::Isometry3d world_T_base = kinematics::Chain::build(robot_model, "base_footprint", "base_link").last_T_tip();
    const Eigen::Isometry3d base_T_world = world_T_base.inverse();
    Eigen::Isometry3d world_T_container = Eigen::Isometry3d::Identity();
    btRigidBody* container_body = nullptr;
    double container_top = 0, container_radius = 0, container_bottom = 0;
    TriangleMesh container_in_world;
    // the head camera: above and behind the table's front edge, looking down at the container
    const Vector3d eye(0.05, 0.0, 1.45);
    const std::vector<Eigen::Isometry3d> head_views{look_at(eye, place), look_at(eye + Vector3d(0, -0.25, 0), place)};
    std::optional<perception::ContainerModel> seen_container;
    if (task != Task::cut) {
      if (!container_object) return finish(std::string(to_string(task)) + " needs a container");
      const TriangleMesh& cmesh = container_object->mesh;
      if (cmesh.faces.cols() == 0) return finish("the container needs a mesh for the simulation");
      const Vector3 lo = cmesh.vertices.rowwise().minCoeff(), hi = cmesh.vertices.rowwise().maxCoeff();
      if ((hi - lo).maxCoeff() > 2.0) return finish("the container is " + detail::metres((hi - lo).maxCoeff()) + " across: are its units metres?");
      // stands on the table with its footprint centre at `place`
      const Vector3d half_table = 0.5 * world.options().table_size;
      if (std::abs(place.x() - table_top.x()) + 0.5 * (hi.x() - lo.x()) > half_table.x() ||
          std::abs(place.y() - table_top.y()) + 0.5 * (hi.y() - lo.y()) > half_table.y())
        return finish("the container (" + detail::metres(hi.x() - lo.x()) + " by " + detail::metres(hi.y() - lo.y()) +
                      ") does not stand on the table where it is placed (" + detail::metres(options.container_offset.x()) + ", " +
                      detail::metres(options.container_offset.y()) + " from the table's centre)");
      world_T_container = detail::translation(place - Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z()));
      // a dense scan gets the finest clustering (from 4 mm, growing by a quarter) within the budget
      TriangleMesh collision = cmesh;
      for (double cell = 0.004; collision.faces.cols() > options.container_triangle_budget && cell < 0.02; cell *= 1.25)
        collision = detail::clustered(cmesh, cell);
      container_body = world.add_static_mesh("container", collision, world_T_container, {0.5});
      result.world_T_container = world_T_container;
      container_top = place.z() + (hi.z() - lo.z());
      container_bottom = place.z();
      container_radius = 0.5 * std::min(hi.x() - lo.x(), hi.y() - lo.y());
      container_in_world = transformed(cmesh, Eigen::Affine3d(world_T_container.matrix()));
      Points3 cloud_world;
      if (container_object->cloud) cloud_world = world_T_container * *container_object->cloud;
      else cloud_world = scan_mesh(container_in_world, head_views, DepthCamera{}, options.seed + 1).points;
      // it stands on the table: its opening faces up, give or take a tilted rim
      perception::PerceptionOptions container_perception = options.perception;
      if (container_perception.container.opening_within.half_angle >= std::numbers::pi)
        container_perception.container.opening_within = {Vector3::UnitZ(), 30.0 * std::numbers::pi / 180};
      auto container_seen = perception::perceive_container(cloud_world, container_perception);
      result.perception_ms += container_seen.time_ms;
      result.warnings.insert(result.warnings.end(), container_seen.warnings.begin(), container_seen.warnings.end());
      seen_container = container_seen.model;
      result.container_model = container_seen.model;
    }

    // -- the robot at a ready pose, the tool in its hand -----------------------------------------
    ToolInHand held;
    held.link = hand;
    held.features = tool_seen.features;
    held.link_T_tool = gripper_T_tool_from_grasp(tool_seen.features);
    Eigen::Matrix<double, kArmDof, 1> q;
    q << 0.2, -0.5, 0.1, -1.4, -1.2, 0.0, -0.6, 0.0;
    {
      // ready: the hand 25 cm above the table, the tool's task frame as the first phase wants it
      expr::Parameters ready;
      const Vector3d ready_p = base_T_world * Vector3d(0.52, -0.22, table_top.z() + 0.28);
      Matrix3d ready_R = rotation_from_x_z(Vector3d::UnitX(), Vector3d::UnitZ());
      PhaseGoals g{ready.vector("target", ready_p), ready.rotation("rotation", ready_R)};
      auto phase = goal_phase<kArmDof>(chain, ready, "ready", hand, Vector3d::Zero(), Matrix3d::Identity(), g, {.position = 0.005},
                                       {.twist_threshold = 0.002});
      if (!detail::settle_kinematically(phase, q, 20.0)) return finish("the ready pose above the table is out of the arm's reach");
    }
    sim::RobotOptions ro;
    ro.active_joints = pr2_right_arm_joints();
    for (int i = 0; i < kArmDof; ++i) ro.initial_positions[ro.active_joints[i]] = q[i];
    ro.locked_positions = {{"l_shoulder_pan_joint", 1.5}, {"l_shoulder_lift_joint", 1.2}, {"l_elbow_flex_joint", -2.0},
                           {"r_gripper_l_finger_joint", 0.1}};
    sim::Robot robot(world, robot_model, ro);
    const Eigen::Isometry3d world_T_hand = robot.world_T_link(hand);
    // a scoop's hollow must stay open in the collision shape: the 12 mm cell filled the scanned
    // YCB spoon's 3 mm hollow in, and it held 2 grains out of the YCB bowl; at 6 mm it held 4
    double cell = options.tool_collision_cell;
    if (task == Task::scoop) {
      const double hollow = tool_seen.model.parts[static_cast<std::size_t>(tool_seen.features.action_part)].cavity.max_depth;
      if (hollow > 0) cell = std::clamp(2 * hollow, std::min(0.004, cell), cell);
    }
    btRigidBody* tool_body = world.add_compound("tool", detail::convex_cells(tool_object.mesh, cell), 0.12,
                                                world_T_hand * held.link_T_tool, {0.5});
    robot.attach(tool_body, hand);

    // -- the material ----------------------------------------------------------------------------
    std::optional<sim::Butter> butter;
    std::optional<sim::Grains> grains;
    std::optional<sim::CuttableBlock> block;
    const auto& f = tool_seen.features;
    const perception::ToolPart& action_part = tool_seen.model.parts[static_cast<std::size_t>(f.action_part)];
    const Eigen::Isometry3d world_T_tool = world_T_hand * held.link_T_tool;
    Vector3d cut_centre = Vector3d::Zero(), cut_direction = Vector3d::UnitX();
    if (task == Task::scrape) {
      // on the face that meets the rim: opposite the task frame's z, just clear of the surface
      const Eigen::Isometry3d& tool_T_task = f.tool_T_task.value;
      const double half_thickness = 0.5 * action_part.extent(2);
      const Vector3d z = tool_T_task.linear().col(2);
      Eigen::Isometry3d tool_T_butter = tool_T_task;
      tool_T_butter.translation() = f.action_centre.value - (half_thickness + 0.0055) * z;
      butter.emplace(world, tool_body, world_T_tool * tool_T_butter);
      result.material_radius = 0.5 * sim::ButterOptions{}.size.maxCoeff();
    } else if (task == Task::scoop) {
      // poured from above the rim, over the middle of the container's mouth
      const HeightMap map = height_map(container_in_world, 0.004);
      Pool brim;
      try {
        brim = pool_up_to(map, std::numeric_limits<double>::infinity());
      } catch (const Error& e) {
        return finish(std::string("nothing can be poured into the container: ") + e.what());
      }
      sim::GrainsOptions go = options.grains;
      if (options.grains_fill > 0) {
        // the hollow under a jar's shoulder counts too, though it is not seen from above
        const Pool fill = pool_up_to(container_in_world, map, brim.bottom + options.grains_fill * (brim.spill - brim.bottom));
        const double grain_volume = 4.0 / 3.0 * std::numbers::pi * std::pow(go.radius, 3);
        go.count = std::clamp(static_cast<int>(std::lround(0.58 * fill.volume / grain_volume)), 1, options.max_grains);
      }
      const double mouth_radius = std::sqrt(brim.area / std::numbers::pi);
      if (!(0.7 * mouth_radius > go.radius))
        return finish("the container's mouth (" + detail::metres(2 * mouth_radius) + " across) is too narrow to pour grains of " +
                      detail::metres(2 * go.radius) + " into");
      grains.emplace(world, Vector3d(brim.centroid.x(), brim.centroid.y(), container_top + 0.005), 0.7 * mouth_radius, go);
      result.material_radius = go.radius;
      result.grains_poured = go.count;
    } else {
      cut_centre = place;
      cut_direction = horizontal(place - Vector3d(0, -0.19, 0));
      sim::BlockOptions bo = options.block;
      // rows along the cut: the lattice's x follows the blade
      block.emplace(world, place, bo);
      result.material_radius = bo.radius;
    }
    // robot still while the material settles; poured grains first fall from their column's top
    // (a narrow mouth stacks them high) to the bottom
    double settle = 1.0;
    if (grains) {
      settle = 1.5;
      double highest = container_bottom;
      for (const Vector3d& p : grains->positions()) highest = std::max(highest, p.z());
      settle += std::sqrt(2 * (highest - container_bottom) / 9.81);
    }
    for (int s = 0; s < static_cast<int>(settle / world.dt()); ++s) {
      robot.command_velocities(Eigen::VectorXd::Zero(kArmDof));
      world.step();
    }
    if (grains) {
      // what the pour left in the container: inside its footprint's box, not above its top
      const Vector3d lo = container_in_world.vertices.rowwise().minCoeff(), hi = container_in_world.vertices.rowwise().maxCoeff();
      result.grains_settled_in = grains->count_where([&](const Vector3d& p) {
        return p.x() > lo.x() && p.x() < hi.x() && p.y() > lo.y() && p.y() < hi.y() && p.z() < container_top;
      });
      if (result.grains_settled_in < grains->count() * 19 / 20)
        result.warnings.push_back(std::to_string(grains->count() - result.grains_settled_in) + " of the " + std::to_string(grains->count()) +
                                  " grains poured did not settle in the container");
    }
    // the contents' level, seen from the head once the grains have settled: the scoop goes into
    // the material, wherever it lies, not to a bottom under a full container
    std::optional<double> contents_depth;
    if (grains) {
      const TriangleMesh seen = merged(container_in_world, detail::spheres_mesh(grains->positions(), options.grains.radius));
      contents_depth = perception::contents_depth(*seen_container, scan_mesh(seen, head_views, DepthCamera{}, options.seed + 2).points);
    }
    const Vector3d cut_normal = Vector3d::UnitZ().cross(cut_direction).normalized();
    const std::vector<int> joints_to_cut = block ? block->joints_across(cut_centre, cut_normal) : std::vector<int>{};

    // -- the skill, from the features ------------------------------------------------------------
    const Eigen::Isometry3d base_T_hand = base_T_world * robot.world_T_link(hand);
    auto run = [&](auto skill) {
      result.goals = skill.goals;
      std::vector<const btCollisionObject*> tool_colliders{tool_body};
      std::vector<const btCollisionObject*> target_colliders;
      if (skill.contact_with == "table") target_colliders.push_back(world.table());
      else if (container_body) target_colliders.push_back(container_body);
      const std::vector<const btCollisionObject*> arm_colliders = robot.colliders();
      std::vector<const btCollisionObject*> obstacles{world.table()};
      if (container_body) obstacles.push_back(container_body);
      std::vector<double> arm_contact(static_cast<std::size_t>(std::max(1, static_cast<int>(skill.sequence.log().size()))), 0.0);
      control::PhaseInput<kArmDof> in;
      control::PhaseOutput<kArmDof> out;
      sim::Recorder recorder(options.record_rate);
      const int steps_per_tick = std::max(1, static_cast<int>(std::lround(1.0 / (options.control_rate * world.dt()))));
      const double start = world.time();
      auto material = [&] {
        std::vector<Vector3d> m;
        if (butter) m.push_back(butter->position());
        if (grains) m = grains->positions();
        if (block) m = block->positions();
        return m;
      };
      static const std::array<const char*, 7> arm_links{"torso_lift_link",  "r_shoulder_pan_link", "r_upper_arm_roll_link",
                                                        "r_elbow_flex_link", "r_forearm_roll_link", "r_wrist_flex_link",
                                                        "r_gripper_tool_frame"};
      auto snapshot = [&](const std::string& phase, double time) {
        SceneSnapshot shot{phase, time, robot.world_T_link(hand) * held.link_T_tool, {}, material()};
        for (const char* link : arm_links) shot.arm.push_back(robot.world_T_link(link).translation());
        result.snapshots.push_back(std::move(shot));
      };
      const double period = 1.0 / options.control_rate;
      auto running = [&] {
        if (options.replay) return world.time() - start <= options.replay->times.back() + 0.5 * period;
        return skill.sequence.status() == control::RunnerStatus::running && world.time() - start < options.max_sim_seconds;
      };
      while (running()) {
        in.q = robot.positions();
        in.q_dot_measured = robot.velocities();
        in.time = world.time() - start;
        in.contact = world.touching(tool_colliders, target_colliders, 0.002);
        if (options.replay) {
          const Eigen::VectorXd q_ref = options.replay->at(in.time), q_next = options.replay->at(in.time + period);
          out.command = (q_next - q_ref) / period + options.replay_gain * (q_ref - in.q);
          out.goal_distance = (q_ref - in.q).norm();
        } else {
          const int phase_before = skill.sequence.current_phase();
          if (world.touching(arm_colliders, obstacles, 0.002)) arm_contact[static_cast<std::size_t>(phase_before)] += period;
          skill.sequence.update(in, out);
          if (skill.sequence.current_phase() != phase_before || skill.sequence.status() != control::RunnerStatus::running)
            snapshot(skill.sequence.log()[static_cast<std::size_t>(phase_before)].name, in.time);
        }
        if (!out.command.allFinite()) out.command.setZero(kArmDof);
        robot.command_velocities(out.command);
        result.error_times.push_back(in.time);
        result.goal_distances.push_back(out.goal_distance);
        recorder.offer(in.time, in.q, robot.world_T_link(hand) * held.link_T_tool, material());
        for (int s = 0; s < steps_per_tick; ++s) {
          if (butter) butter->update(world);
          world.step();
        }
      }
      const auto status = options.replay ? control::RunnerStatus::finished : skill.sequence.status();
      // hold still while the material comes to rest
      for (int s = 0; s < static_cast<int>(options.settle_seconds / world.dt()); ++s) {
        robot.command_velocities(Eigen::VectorXd::Zero(kArmDof));
        if (butter) butter->update(world);
        world.step();
        if (s % 10 == 0) recorder.offer(world.time() - start, robot.positions(), robot.world_T_link(hand) * held.link_T_tool, material());
      }
      result.trajectory = recorder.frames();
      result.sim_time_s = world.time() - start;
      snapshot("settled", result.sim_time_s);
      for (std::size_t k = 0; k < skill.sequence.log().size(); ++k) {
        const auto& e = skill.sequence.log()[k];
        if (e.ticks == 0) continue;
        result.phases.push_back({e.name, e.start_time, e.end_time, e.end == control::PhaseEnd::running ? "not finished" : control::to_string(e.end),
                                 control::reached_goal(e.end), e.final_goal_distance, e.ticks, arm_contact[k]});
      }
      return status;
    };

    control::RunnerStatus status = control::RunnerStatus::running;
    // A goal the arm cannot reach is said before the material is touched, not found by a
    // timeout. Only the approach above the target is a free choice: it comes down to a half and
    // a quarter of its height before the skill is refused (a tall pitcher's rim is reachable,
    // 20 cm over it is not).
    auto reachable = [&](auto parameters, auto build) -> std::variant<decltype(parameters), std::string> {
      if (options.replay || !(options.reach_margin > 0)) return parameters;
      const double height = parameters.above_height;
      std::optional<detail::Unreachable> why;
      for (const double fraction : {1.0, 0.5, 0.25}) {
        parameters.above_height = fraction * height;
        why = detail::out_of_reach(build(parameters), robot.positions(), options.max_sim_seconds, options.reach_margin);
        if (!why) {
          if (fraction < 1)
            result.warnings.push_back("the approach goes " + detail::metres(parameters.above_height) + " above the target, not " +
                                      detail::metres(height) + ": higher is out of the arm's reach");
          return parameters;
        }
        if (why->phase != "above") break;
      }
      result.out_of_reach = true;
      return why->reason;
    };
    result.position_tolerance = task == Task::scrape  ? options.scrape.tolerances.position
                                : task == Task::scoop ? options.scoop.tolerances.position
                                                      : options.cut.tolerances.position;
    if (task == Task::scrape) {
      ScrapeScene scene;
      scene.rim = seen_container->rim;
      scene.rim.centre = base_T_world * scene.rim.centre;
      scene.rim.normal = base_T_world.linear() * scene.rim.normal;
      scene.rim.major_direction = base_T_world.linear() * scene.rim.major_direction;
      scene.head_width = action_part.extent(1);
      auto build = [&](const ScrapeParameters& p) { return make_scrape<kArmDof>(chain, held, scene, base_T_hand * held.features.heel.value, p); };
      const auto parameters = reachable(options.scrape, build);
      if (const auto* why = std::get_if<std::string>(&parameters)) return finish(*why);
      if (options.rehearse_only) return finish("every goal within reach");
      status = run(build(std::get<ScrapeParameters>(parameters)));
    } else if (task == Task::scoop) {
      ScoopScene scene;
      scene.rim = seen_container->rim;
      scene.rim.centre = base_T_world * scene.rim.centre;
      scene.rim.normal = base_T_world.linear() * scene.rim.normal;
      scene.rim.major_direction = base_T_world.linear() * scene.rim.major_direction;
      // a mouth that hides the bottom gives only a lower bound; contents seen deeper raise it
      scene.depth = std::max(seen_container->depth, contents_depth.value_or(0.0));
      scene.contents_depth = contents_depth;
      scene.depth_is_lower_bound = seen_container->depth_is_lower_bound;
      if (scene.depth_is_lower_bound) scene.depth_bound = perception::depth_bound(*seen_container);
      scene.head_depth = action_part.extent(2);
      scene.bowl_depth = action_part.cavity.max_depth;
      scene.far_direction = horizontal(scene.rim.centre - Vector3d(0, -0.19, 0));
      auto build = [&](const ScoopParameters& p) { return make_scoop<kArmDof>(chain, held, scene, p); };
      const auto parameters = reachable(options.scoop, build);
      if (const auto* why = std::get_if<std::string>(&parameters)) return finish(*why);
      if (options.rehearse_only) return finish("every goal within reach");
      status = run(build(std::get<ScoopParameters>(parameters)));
    } else {
      CutScene scene;
      scene.target = base_T_world * cut_centre;
      scene.length = 2 * options.block.radius * options.block.nx;
      scene.direction = cut_direction;
      scene.height = 2 * options.block.radius * options.block.nz;
      scene.blade_depth = action_part.extent(1);
      auto build = [&](const CutParameters& p) { return make_cut<kArmDof>(chain, held, scene, p); };
      const auto parameters = reachable(options.cut, build);
      if (const auto* why = std::get_if<std::string>(&parameters)) return finish(*why);
      if (options.rehearse_only) return finish("every goal within reach");
      status = run(build(std::get<CutParameters>(parameters)));
    }

    // -- the verdict -----------------------------------------------------------------------------
    if (task == Task::scrape) {
      const Vector3d centre = place;
      result.metric = butter->inside([&](const Vector3d& p) {
        return Vector3d(p.x() - centre.x(), p.y() - centre.y(), 0).norm() < container_radius && p.z() > container_bottom &&
               p.z() < container_top + 0.005;
      });
    } else if (task == Task::scoop) {
      const int held_count = grains->count_where([&](const Vector3d& p) { return p.z() > container_top + 0.03; });
      result.metric = {"grains held after the lift", static_cast<double>(held_count), static_cast<double>(options.min_grains_held),
                       held_count >= options.min_grains_held};
    } else {
      result.metric = block->cut(joints_to_cut);
    }
    result.success = result.metric.success && status == control::RunnerStatus::finished;
    if (status != control::RunnerStatus::finished) {
      std::string why = "the skill did not finish";
      for (const auto& p : result.phases)
        if (!p.reached) {
          why = "phase '" + p.name + "' ended: " + p.reason + ", " + detail::metres(p.final_distance) + " from its goal";
          if (p.arm_contact_seconds > 0) {
            char t[96];
            std::snprintf(t, sizeof t, ", the arm against the %s for %.1f s of it", task == Task::cut ? "table" : "container or the table",
                          p.arm_contact_seconds);
            why += t;
          }
        }
      return finish(why);
    }
    char line[160];
    std::snprintf(line, sizeof line, "%s: %g (%s %g)", result.metric.name.c_str(), result.metric.value,
                  task == Task::cut ? "at most" : "at least", result.metric.threshold);
    return finish(std::string(result.metric.success ? "succeeded, " : "failed, ") + line);
  } catch (const std::exception& e) {
    result.success = false;
    return finish(e.what());
  }
}
}  // namespace detail

/// Runs one episode. Never throws for bad objects or unreachable goals: the result says why.
/// A goal out of the arm's reach moves the base closer to the table (`max_base_advance`) before
/// the episode is refused.
inline EpisodeResult run_episode(Task task, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                                 const EpisodeOptions& options = {}) {
  EpisodeResult result = detail::run_episode_here(task, tool_object, container_object, options);
  if (options.replay || options.rehearse_only || !result.out_of_reach) return result;
  const std::string first_reason = result.reason;
  double wall = result.wall_time_s;
  const double limit = options.base_advance + options.max_base_advance + 1e-9;
  EpisodeOptions closer = options;
  closer.rehearse_only = true;
  bool within_reach = false;
  while (!within_reach && closer.base_advance + 0.05 <= limit) {
    closer.base_advance += 0.05;
    EpisodeResult probe = detail::run_episode_here(task, tool_object, container_object, closer);
    wall += probe.wall_time_s;
    within_reach = !probe.out_of_reach;
    if (!within_reach) result = std::move(probe);
  }
  if (!within_reach) {
    if (closer.base_advance > options.base_advance)
      result.reason += " (and so with the base driven up to " + detail::metres(closer.base_advance - options.base_advance) + " closer)";
    result.wall_time_s = wall;
    return result;
  }
  // one step beyond the first place within reach, unless that is too close: reach is not
  // monotonic (a tall pitcher's rim came within reach 5 cm closer and out of it again at 10)
  const double within = closer.base_advance;
  closer.rehearse_only = false;
  result.out_of_reach = true;
  if (within + 0.05 <= limit) {
    closer.base_advance = within + 0.05;
    result = detail::run_episode_here(task, tool_object, container_object, closer);
    wall += result.wall_time_s;
  }
  if (result.out_of_reach) {
    closer.base_advance = within;
    result = detail::run_episode_here(task, tool_object, container_object, closer);
    wall += result.wall_time_s;
  }
  result.wall_time_s = wall;
  char replay[64];
  std::snprintf(replay, sizeof replay, "replay with --set episode.base_advance=%.2f", closer.base_advance);
  result.warnings.push_back("the base drove " + detail::metres(closer.base_advance - options.base_advance) + " closer to the table (" + replay +
                            "): where it stood, " + first_reason);
  return result;
}

}  // namespace tooluse::skills
