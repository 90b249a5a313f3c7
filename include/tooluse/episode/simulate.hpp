#pragma once
// One episode of any EpisodeTask: the tool scanned and perceived, the container (if the task has
// one) placed on the table and seen from the robot's head, the tool put in the hand at its
// perceived grasp, the task's material placed, the skill rehearsed and run at the control rate in
// Bullet, and the task's own verdict.
//
// The world frame is the robot's footprint; goals are in the chain's root frame. The container
// stands on the table in front of the arm; perception sees it from the head and reports it in
// the world frame (a calibrated camera), and sees the tool on its own from around.
#include <chrono>
#include <variant>

#include "tooluse/episode/perception_check.hpp"
#include "tooluse/episode/rehearsal.hpp"
#include "tooluse/episode/scan.hpp"
#include "tooluse/episode/settings.hpp"
#include "tooluse/episode/task.hpp"
#include "tooluse/geometry/collision_shapes.hpp"

namespace tooluse::episode {

namespace detail {

/// The trajectory to replay, checked against the arm; the problem in words, or nothing.
inline std::optional<std::string> replay_problem(const JointTrajectory& t, const std::vector<std::string>& joints) {
  if (t.joint_names != joints) return "the replayed trajectory's joints are not the arm's " + std::to_string(joints.size());
  if (t.times.empty() || t.times.size() != t.positions.size()) return "the replayed trajectory is empty or ragged";
  for (std::size_t k = 0; k < t.times.size(); ++k) {
    if (!std::isfinite(t.times[k]) || t.positions[k].size() != static_cast<Eigen::Index>(joints.size()) || !t.positions[k].allFinite())
      return "the replayed trajectory has a bad row " + std::to_string(k + 1);
    if (k > 0 && !(t.times[k] > t.times[k - 1])) return "the replayed trajectory's time does not increase at row " + std::to_string(k + 1);
  }
  return std::nullopt;
}

/// The container standing on the table with its footprint centre at `stage.place`, in the world
/// as a static mesh, and seen from the head.
inline ContainerInScene place_container(Stage& stage, const EpisodeObject& object) {
  const EpisodeOptions& options = stage.options;
  const TriangleMesh& cmesh = object.mesh;
  if (cmesh.faces.cols() == 0) throw Refusal("the container needs a mesh for the simulation");
  const Vector3 size = cmesh.vertices.rowwise().maxCoeff() - cmesh.vertices.rowwise().minCoeff();
  if (size.maxCoeff() > 2.0) throw Refusal("the container is " + metres(size.maxCoeff()) + " across: are its units metres?");
  const Vector3d table_top = stage.world.options().table_top_centre, half_table = 0.5 * stage.world.options().table_size;
  const Vector3d& place = stage.place;
  ContainerInScene c;
  c.world_T_container = standing_at(cmesh, place, stage.container_yaw);
  c.mesh = transformed(cmesh, Eigen::Affine3d(c.world_T_container.matrix()));
  const Vector3 lo = c.mesh.vertices.rowwise().minCoeff(), hi = c.mesh.vertices.rowwise().maxCoeff();
  if (std::abs(place.x() - table_top.x()) + 0.5 * (hi.x() - lo.x()) > half_table.x() ||
      std::abs(place.y() - table_top.y()) + 0.5 * (hi.y() - lo.y()) > half_table.y())
    throw Refusal("the container (" + metres(hi.x() - lo.x()) + " by " + metres(hi.y() - lo.y()) + ") does not stand on the table where it is placed (" +
                metres(place.x() - table_top.x()) + ", " + metres(place.y() - table_top.y()) + " from the table's centre)");
  // a dense scan gets the finest clustering (from 4 mm, growing by a quarter) within the budget
  TriangleMesh collision = cmesh;
  for (double cell = 0.004; collision.faces.cols() > options.container_triangle_budget && cell < 0.02; cell *= 1.25)
    collision = cluster_vertices(cmesh, cell);
  c.body = stage.world.add_static_mesh("container", collision, c.world_T_container, {0.5});
  c.top = hi.z();
  c.bottom = place.z();
  const Points3 cloud_world =
      object.cloud ? Points3(c.world_T_container * *object.cloud)
                   : scan_mesh(object.scanned ? transformed(*object.scanned, Eigen::Affine3d(c.world_T_container.matrix())) : c.mesh, stage.head_views,
                               options.scan.camera, options.seed + 1)
                         .points;
  auto seen = perception::perceive_container(cloud_world, table_container_perception(options.perception));
  stage.result.perception_ms += seen.time_ms;
  stage.result.warnings.insert(stage.result.warnings.end(), seen.warnings.begin(), seen.warnings.end());
  c.model = seen.model;
  stage.result.container_model = seen.model;
  return c;
}

/// The arm's joints at the ready pose: the hand above the table, the tool's task frame as the
/// first phase wants it, found kinematically from the config's seed.
template <int N>
Eigen::Matrix<double, N, 1> ready_pose(const Stage& stage) {
  const RobotSetup& robot = stage.robot;
  Eigen::Matrix<double, N, 1> q = Eigen::Map<const Eigen::Matrix<double, N, 1>>(robot.config.ready_seed.data());
  expr::Parameters ready;
  const Vector3d table_top = stage.world.options().table_top_centre;
  const Vector3d& hand = robot.config.ready_hand;
  const Vector3d ready_p = stage.root_T_world * Vector3d(hand.x(), hand.y(), table_top.z() + hand.z());
  const Matrix3d ready_R = rotation_from_axes(0, Vector3d::UnitX(), 2, Vector3d::UnitZ());
  skills::PhaseGoals g{ready.vector("target", ready_p), ready.rotation("rotation", ready_R)};
  auto phase = skills::goal_phase<N>(robot.chain, ready, "ready", robot.hand(), Vector3d::Zero(), Matrix3d::Identity(), g, {.position = 0.005},
                                     {.twist_threshold = 0.002});
  if (!settle_kinematically<N>(phase, q, 20.0)) throw Refusal("the ready pose above the table is out of the arm's reach");
  return q;
}

/// The task's material, everything still while it settles.
template <int N, class T>
void settle_material(T& task, Stage& stage, typename T::Material& material) {
  double settle = 1.0;
  if constexpr (requires { task.settle_seconds(stage, material); }) settle = task.settle_seconds(stage, material);
  for (int s = 0; s < static_cast<int>(settle / stage.world.dt()); ++s) {
    stage.robot_body->command_velocities(Eigen::VectorXd::Zero(N));
    stage.world.step();
  }
  if constexpr (requires { task.after_settle(stage, material); }) task.after_settle(stage, material);
}

/// The skill (or a replayed trajectory) in closed loop at the control rate, then the settling
/// time; fills the result's phases, trajectory and snapshots and returns the runner's status.
template <int N, class T, class Skill>
control::RunnerStatus run_skill(T& task, Stage& stage, typename T::Material& material, Skill skill) {
  const EpisodeOptions& options = stage.options;
  EpisodeResult& result = stage.result;
  sim::World& world = stage.world;
  sim::Robot& robot = *stage.robot_body;
  const std::string& hand = stage.robot.hand();
  result.goals = skill.goals;
  std::vector<const btCollisionObject*> tool_colliders{stage.tool_body};
  std::vector<const btCollisionObject*> target_colliders;
  if (skill.contact_with == "table") target_colliders.push_back(world.table());
  else if (stage.container) target_colliders.push_back(stage.container->body);
  const std::vector<const btCollisionObject*> arm_colliders = robot.colliders();
  std::vector<const btCollisionObject*> obstacles{world.table()};
  if (stage.container) obstacles.push_back(stage.container->body);
  std::vector<double> arm_contact(static_cast<std::size_t>(std::max(1, static_cast<int>(skill.sequence.log().size()))), 0.0);
  control::PhaseInput<N> in;
  control::PhaseOutput<N> out;
  sim::Recorder recorder(options.record_rate);
  const int steps_per_tick = std::max(1, static_cast<int>(std::lround(1.0 / (options.control_rate * world.dt()))));
  const double start = world.time();
  auto snapshot = [&](const std::string& phase, double time) {
    SceneSnapshot shot{phase, time, robot.world_T_link(hand) * stage.held.link_T_tool, {}, task.material_positions(material)};
    for (const auto& link : stage.robot.arm_links) shot.arm.push_back(robot.world_T_link(link).translation());
    result.snapshots.push_back(std::move(shot));
  };
  double physics_s = 0;
  auto step = [&] {
    if constexpr (requires { task.step(stage, material); }) task.step(stage, material);
    const auto t0 = std::chrono::steady_clock::now();
    world.step();
    physics_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double next_progress = 0;
  auto report_progress = [&](const std::string& phase, bool changed) {
    if (!options.on_progress || !(changed || world.time() - start >= next_progress)) return;
    options.on_progress(phase, world.time() - start);
    next_progress = std::floor(world.time() - start) + 1;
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
      report_progress("replay", false);
    } else {
      const int phase_before = skill.sequence.current_phase();
      if (world.touching(arm_colliders, obstacles, 0.002)) arm_contact[static_cast<std::size_t>(phase_before)] += period;
      skill.sequence.update(in, out);
      const bool changed = skill.sequence.current_phase() != phase_before;
      if (changed || skill.sequence.status() != control::RunnerStatus::running)
        snapshot(skill.sequence.log()[static_cast<std::size_t>(phase_before)].name, in.time);
      if (skill.sequence.status() == control::RunnerStatus::running)
        report_progress(skill.sequence.log()[static_cast<std::size_t>(skill.sequence.current_phase())].name, changed);
    }
    if (!out.command.allFinite()) out.command.setZero(N);
    robot.command_velocities(out.command);
    result.error_times.push_back(in.time);
    result.goal_distances.push_back(out.goal_distance);
    recorder.offer(in.time, in.q, robot.world_T_link(hand) * stage.held.link_T_tool, task.material_positions(material));
    for (int s = 0; s < steps_per_tick; ++s) step();
  }
  const auto status = options.replay ? control::RunnerStatus::finished : skill.sequence.status();
  // hold still while the material comes to rest
  for (int s = 0; s < static_cast<int>(options.settle_seconds / world.dt()); ++s) {
    report_progress("settle", s == 0);
    robot.command_velocities(Eigen::VectorXd::Zero(N));
    step();
    if (s % 10 == 0)
      recorder.offer(world.time() - start, robot.positions(), robot.world_T_link(hand) * stage.held.link_T_tool, task.material_positions(material));
  }
  result.trajectory = recorder.frames();
  result.sim_time_s = world.time() - start;
  result.physics_ms = 1e3 * physics_s;
  snapshot("settled", result.sim_time_s);
  for (std::size_t k = 0; k < skill.sequence.log().size(); ++k) {
    const auto& e = skill.sequence.log()[k];
    if (e.ticks == 0) continue;
    result.phases.push_back({e.name, e.start_time, e.end_time, e.end == control::PhaseEnd::running ? "not finished" : control::to_string(e.end),
                             control::reached_goal(e.end), e.final_goal_distance, e.ticks, arm_contact[k]});
  }
  return status;
}

/// `parameters` with the approach lowered as far as the arm needs, or why not. The approach
/// comes down to a half and a quarter of its height (a tall pitcher's rim is reachable, 20 cm
/// over it is not).
template <int N, class T>
std::variant<typename T::Parameters, Unreachable> with_reachable_approach(const T& task, const Stage& stage, const typename T::Material& material,
                                                                           typename T::Parameters parameters) {
  const double height = parameters.above_height;
  const Eigen::Matrix<double, N, 1> q = stage.robot_body->positions();
  std::optional<Unreachable> why;
  for (const double fraction : {1.0, 0.5, 0.25}) {
    parameters.above_height = fraction * height;
    why = out_of_reach<N>(task.template skill<N>(stage, material, parameters), q, stage.options.max_sim_seconds, stage.options.reach_margin);
    if (!why) {
      if (fraction < 1)
        stage.result.warnings.push_back("the approach goes " + metres(parameters.above_height) + " above the target, not " + metres(height) +
                                        ": higher is out of the arm's reach");
      return parameters;
    }
    if (why->phase != "above") break;
  }
  return *why;
}

/// The task's parameters as far as the arm needs them changed, or why not: a goal the arm cannot
/// reach is said before the material is touched, not found by a timeout. The task's choices (its
/// parameters alone if it has none) are rehearsed in order; each may lower its approach.
template <int N, class T>
std::variant<typename T::Parameters, std::string> reachable_parameters(const T& task, const Stage& stage, const typename T::Material& material) {
  const EpisodeOptions& options = stage.options;
  if (options.replay) return task.parameters();
  std::vector<std::pair<typename T::Parameters, std::string>> choices{{task.parameters(), ""}};
  if constexpr (requires { task.choices(stage, task.parameters()); }) choices = task.choices(stage, task.parameters());
  if (choices.empty()) throw Error(std::string(task.name()) + ": the task offers no choice of goals");
  if (!(options.reach_margin > 0)) return choices.front().first;
  std::optional<Unreachable> first;
  for (std::size_t k = 0; k < choices.size(); ++k) {
    auto chosen = with_reachable_approach<N>(task, stage, material, choices[k].first);
    if (auto* p = std::get_if<typename T::Parameters>(&chosen)) {
      if (first) stage.result.warnings.push_back("the skill uses " + choices[k].second + ": with the first choice, " + first->reason);
      return *p;
    }
    if (!first) first = std::get<Unreachable>(chosen);
  }
  stage.result.out_of_reach = true;
  if (choices.size() == 1) return first->reason;
  return first->reason + " (and so are the other " + std::to_string(choices.size() - 1) + " choices)";
}

/// The verdict in words: the metric against its threshold, or the phase that did not end.
inline std::string verdict_reason(const EpisodeResult& result, control::RunnerStatus status, bool has_container) {
  if (status != control::RunnerStatus::finished) {
    std::string why = "the skill did not finish";
    for (const auto& p : result.phases)
      if (!p.reached) {
        why = "phase '" + p.name + "' ended: " + p.reason + ", " + metres(p.final_distance) + " from its goal";
        if (p.arm_contact_seconds > 0) {
          char t[96];
          std::snprintf(t, sizeof t, ", the arm against the %s for %.1f s of it", has_container ? "container or the table" : "table",
                        p.arm_contact_seconds);
          why += t;
        }
      }
    return why;
  }
  char line[160];
  std::snprintf(line, sizeof line, "%s: %g (%s %g)", result.metric.name.c_str(), result.metric.value, result.metric.at_most ? "at most" : "at least",
                result.metric.threshold);
  return std::string(result.metric.success ? "succeeded, " : "failed, ") + line;
}

/// One episode where the base stands (`options.base_advance`); refusals end it with a reason.
template <int N, class T>
void simulate_here(T& task, const RobotSetup& robot, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                   const EpisodeOptions& options, EpisodeResult& result) {
  if (robot.dof() != N)
    throw Error("the arm's chain has " + std::to_string(robot.dof()) + " joints, the episode was compiled for " + std::to_string(N));
  result.joint_names = robot.arm_joints;
  if (options.replay)
    if (const auto problem = replay_problem(*options.replay, result.joint_names)) throw Refusal(*problem);
  check_episode_options(options);
  sim::WorldOptions world_options;
  if (options.physics.dt > 0) world_options.physics_dt = options.physics.dt;
  else if constexpr (requires { task.physics_dt(); }) world_options.physics_dt = task.physics_dt();
  world_options.solver_iterations = options.physics.solver_iterations;
  const sim::PhysicsOptions& physics = options.physics;
  if (physics.contact_breaking_threshold > 0) world_options.contact_breaking_threshold = physics.contact_breaking_threshold;
  else if constexpr (requires { task.contact_breaking_threshold(); })
    world_options.contact_breaking_threshold = task.contact_breaking_threshold();
  if (physics.broadphase_margin > 0) world_options.broadphase_margin = physics.broadphase_margin;
  else if constexpr (requires { task.broadphase_margin(); }) world_options.broadphase_margin = task.broadphase_margin();
  world_options.table_top_centre.x() -= options.base_advance;  // the robot stays at the origin
  sim::World world(world_options);
  Stage stage{.world = world, .robot = robot, .options = options, .result = result};
  const Vector3d table_top = world.options().table_top_centre;
  result.table_top_centre = table_top;
  result.table_size = world.options().table_size;
  const ContainerPlacement placement = container_placement(options);
  stage.place = table_top + placement.offset;  // container_place(options), in this world
  stage.container_yaw = placement.yaw;
  stage.root_T_world = robot.world_T_root.inverse();
  stage.head_views = options.scan.head(robot.world_p_camera, stage.place);
  stage.raised_head_views = options.scan.head(robot.world_p_camera_raised, stage.place);

  // -- the tool, seen on its own from around -------------------------------------------------------
  if (tool_object.mesh.faces.cols() == 0 && !tool_object.cloud) throw Refusal("the tool has neither a mesh nor a cloud");
  if (tool_object.mesh.faces.cols() == 0) throw Refusal("the tool needs a mesh for the simulation");
  const Points3 tool_cloud = tool_object.cloud ? *tool_object.cloud : options.scan.scan_tool(tool_object.seen_mesh(), options.seed);
  stage.tool = task.perceive_tool(tool_cloud, options.perception);
  result.perception_ms += stage.tool.time_ms;
  result.warnings = stage.tool.warnings;
  result.tool_features = stage.tool.features;
  if (!stage.tool.features.usable) throw Refusal("the tool has no part usable to " + std::string(task.name()) + ": " + stage.tool.features.reason);

  // -- the container on the table, seen from the head -----------------------------------------------
  if (task.needs_container()) {
    if (!container_object) throw Refusal(std::string(task.name()) + " needs a container");
    stage.container = place_container(stage, *container_object);
    result.world_T_container = stage.container->world_T_container;
  }

  // -- the robot at its ready pose, the tool in its hand --------------------------------------------
  stage.held.link = robot.hand();
  stage.held.features = stage.tool.features;
  if constexpr (requires { task.link_T_tool(stage.tool.features); }) stage.held.link_T_tool = task.link_T_tool(stage.tool.features);
  else stage.held.link_T_tool = skills::gripper_T_tool_from_grasp(stage.tool.features);
  const Eigen::Matrix<double, N, 1> q = ready_pose<N>(stage);
  sim::RobotOptions ro;
  ro.active_joints = robot.arm_joints;
  for (int i = 0; i < N; ++i) ro.initial_positions[ro.active_joints[static_cast<std::size_t>(i)]] = q[i];
  ro.locked_positions = robot.config.locked;
  sim::Robot body(world, *robot.model, ro);
  stage.robot_body = &body;
  double cell = options.tool_collision_cell;
  if constexpr (requires { task.collision_cell(stage.tool, cell); }) cell = task.collision_cell(stage.tool, cell);
  stage.tool_body = world.add_compound("tool", convex_cells(tool_object.mesh, cell), options.tool_mass,
                                       body.world_T_link(robot.hand()) * stage.held.link_T_tool, {0.5});
  body.attach(stage.tool_body, robot.hand());

  // -- the material, settled -------------------------------------------------------------------------
  typename T::Material material;
  task.place_material(stage, material);
  settle_material<N>(task, stage, material);

  // -- the skill, from the features, rehearsed then run ----------------------------------------------
  result.position_tolerance = task.parameters().tolerances.position;
  const auto rehearsal_start = std::chrono::steady_clock::now();
  const auto parameters = reachable_parameters<N>(task, stage, material);
  result.rehearsal_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - rehearsal_start).count();
  if (const auto* why = std::get_if<std::string>(&parameters)) throw Refusal(*why);
  if (options.rehearse_only) {
    result.reason = "every goal within reach";
    return;
  }
  const control::RunnerStatus status =
      run_skill<N>(task, stage, material, task.template skill<N>(stage, material, std::get<typename T::Parameters>(parameters)));
  result.metric = task.verdict(stage, material);
  result.success = result.metric.success && status == control::RunnerStatus::finished;
  result.reason = verdict_reason(result, status, stage.container.has_value());
}

/// simulate_here that never throws: a refusal or bad input ends the episode with its reason.
template <int N, class T>
EpisodeResult simulate_once(T& task, const RobotSetup& robot, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                            const EpisodeOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  EpisodeResult result;
  result.task = task.name();
  result.tool = tool_object.name;
  result.container = container_object ? container_object->name : "block";
  result.replayed = options.replay.has_value();
  result.base_advance = options.base_advance;
  result.metric.name = task.metric_name();
  try {
    simulate_here<N>(task, robot, tool_object, container_object, options, result);
  } catch (const std::exception& e) {
    result.success = false;
    result.reason = e.what();
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace detail

/// Runs one episode of `task` on `robot`. Never throws for bad objects or unreachable goals: the
/// result says why. A goal out of the arm's reach moves the base closer to the table
/// (`max_base_advance`) before the episode is refused.
template <int N, class T>
  requires EpisodeTask<T, N>
EpisodeResult simulate(T task, const RobotSetup& robot, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                       const EpisodeOptions& options = {}) {
  EpisodeResult result = detail::simulate_once<N>(task, robot, tool_object, container_object, options);
  if (options.replay || options.rehearse_only || !result.out_of_reach) return result;
  const std::string first_reason = result.reason;
  double wall = result.wall_time_s, rehearsal = result.rehearsal_ms;
  const double limit = options.base_advance + options.max_base_advance + 1e-9;
  EpisodeOptions closer = options;
  closer.rehearse_only = true;
  bool within_reach = false;
  while (!within_reach && closer.base_advance + 0.05 <= limit) {
    closer.base_advance += 0.05;
    EpisodeResult probe = detail::simulate_once<N>(task, robot, tool_object, container_object, closer);
    wall += probe.wall_time_s, rehearsal += probe.rehearsal_ms;
    within_reach = !probe.out_of_reach;
    if (!within_reach) result = std::move(probe);
  }
  if (!within_reach) {
    if (closer.base_advance > options.base_advance)
      result.reason += " (and so with the base driven up to " + metres(closer.base_advance - options.base_advance) + " closer)";
    result.wall_time_s = wall, result.rehearsal_ms = rehearsal;
    return result;
  }
  // one step beyond the first place within reach, unless that is too close: reach is not
  // monotonic (a tall pitcher's rim came within reach 5 cm closer and out of it again at 10)
  const double within = closer.base_advance;
  closer.rehearse_only = false;
  result.out_of_reach = true;
  if (within + 0.05 <= limit) {
    closer.base_advance = within + 0.05;
    result = detail::simulate_once<N>(task, robot, tool_object, container_object, closer);
    wall += result.wall_time_s, rehearsal += result.rehearsal_ms;
  }
  if (result.out_of_reach) {
    closer.base_advance = within;
    result = detail::simulate_once<N>(task, robot, tool_object, container_object, closer);
    wall += result.wall_time_s, rehearsal += result.rehearsal_ms;
  }
  result.wall_time_s = wall, result.rehearsal_ms = rehearsal;
  char replay[64];
  std::snprintf(replay, sizeof replay, "replay with --set episode.base_advance=%.2f", closer.base_advance);
  result.warnings.push_back("the base drove " + metres(closer.base_advance - options.base_advance) + " closer to the table (" + replay +
                            "): where it stood, " + first_reason);
  return result;
}

/// The same on the bundled PR2's right arm.
template <class T>
  requires EpisodeTask<T, pr2_arm_dof>
EpisodeResult simulate(T task, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                       const EpisodeOptions& options = {}) {
  return simulate<pr2_arm_dof>(std::move(task), bundled_pr2(), tool_object, container_object, options);
}

}  // namespace tooluse::episode
