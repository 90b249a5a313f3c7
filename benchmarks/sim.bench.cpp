// Physics steps (at the world's default 500 Hz) of the bundled PR2 (torso + right arm active,
// the rest locked), alone and with
// 100 grains in a bowl, and a whole scrape-like episode (a spatula held in the gripper with
// butter on it, the constraint controller at 100 Hz moving it above a bowl's rim, onto it and
// across it) with its real-time factor.
#include <benchmark/benchmark.h>

#include <chrono>

#include "robot_fixtures.hpp"
#include "tooluse/control/controller.hpp"
#include "tooluse/geometry/procedural.hpp"
#include "tooluse/sim/materials.hpp"
#include "tooluse/sim/robot.hpp"

namespace {
namespace sim = tooluse::sim;
namespace ctl = tooluse::control;
namespace ex = tooluse::expr;
using Eigen::Vector3d;

const std::vector<std::string>& arm_joints() {
  static const std::vector<std::string> names{"torso_lift_joint",     "r_shoulder_pan_joint", "r_shoulder_lift_joint",
                                              "r_upper_arm_roll_joint", "r_elbow_flex_joint", "r_forearm_roll_joint",
                                              "r_wrist_flex_joint",   "r_wrist_roll_joint"};
  return names;
}
sim::RobotOptions arm_options() {
  sim::RobotOptions o;
  o.active_joints = arm_joints();
  const double q[8] = {0.1, -0.6, 0.3, -1.2, -1.4, 0.3, -0.9, 0.2};
  for (int i = 0; i < 8; ++i) o.initial_positions[arm_joints()[i]] = q[i];
  o.locked_positions = {{"l_shoulder_pan_joint", 1.5}, {"l_shoulder_lift_joint", 1.2}, {"l_elbow_flex_joint", -2.0},
                        {"r_gripper_l_finger_joint", 0.1}};
  return o;
}
Eigen::Isometry3d at(const Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  return T;
}

void BM_Step_PR2(benchmark::State& state) {
  sim::World world;
  sim::Robot robot(world, tooluse::bench::pr2(), arm_options());
  Eigen::VectorXd command = Eigen::VectorXd::Zero(8);
  int step = 0;
  for (auto _ : state) {
    command[2] = 0.2 * std::sin(0.001 * step);
    command[4] = 0.2 * std::cos(0.001 * step);
    robot.command_velocities(command);
    world.step();
    ++step;
  }
  state.counters["steps_per_second"] = benchmark::Counter(step, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Step_PR2);

void BM_Step_PR2_100Grains(benchmark::State& state) {
  sim::World world;
  sim::Robot robot(world, tooluse::bench::pr2(), arm_options());
  const tooluse::BowlDimensions bowl{0.09, 0.06, 0.07, 0.004};
  const Vector3d origin = world.options().table_top_centre + Vector3d(-0.25, -0.2, bowl.wall);
  world.add_static_compound("bowl", tooluse::bowl_convex_pieces(bowl), at(origin));
  sim::GrainsOptions g;
  g.radius = 0.008;
  sim::Grains grains(world, origin + Vector3d(0, 0, 0.01), bowl.bottom_radius, g);
  world.run_for(1.5);  // settled before timing
  Eigen::VectorXd command = Eigen::VectorXd::Zero(8);
  int step = 0;
  for (auto _ : state) {
    command[4] = 0.2 * std::cos(0.001 * step);
    robot.command_velocities(command);
    world.step();
    ++step;
  }
  state.counters["steps_per_second"] = benchmark::Counter(step, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Step_PR2_100Grains);

/// One scrape-like episode per iteration: 8 s of simulated time at 100 Hz control, the tool's
/// heel driven to 15 cm above the rim, onto it, and 20 cm across it; physics at `physics_dt`.
void episode(benchmark::State& state, double physics_dt) {
  double simulated = 0, wall = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    sim::WorldOptions world_options;
    world_options.physics_dt = physics_dt;
    sim::World world(world_options);
    sim::Robot robot(world, tooluse::bench::pr2(), arm_options());
    const tooluse::BowlDimensions bowl;
    const Vector3d origin = world.options().table_top_centre + Vector3d(-0.3, -0.25, bowl.wall);
    world.add_static_compound("bowl", tooluse::bowl_convex_pieces(bowl), at(origin));
    // a spatula blade held 12 cm beyond the tool frame
    const Eigen::Isometry3d world_T_tool = robot.world_T_link("r_gripper_tool_frame");
    Eigen::Isometry3d tool_T_spatula = at(Vector3d(0.12, 0, 0));
    btRigidBody* spatula = world.add_box("spatula", Vector3d(0.14, 0.03, 0.002), 0.08, world_T_tool * tool_T_spatula, {0.5});
    robot.attach(spatula, "r_gripper_tool_frame");
    sim::Butter butter(world, spatula, world_T_tool * tool_T_spatula * at(Vector3d(0.1, 0, -0.007)));

    const auto& chain = tooluse::bench::pr2_right_arm();
    ex::Parameters params;
    const auto target = params.vector("target");
    const auto goal_R = params.rotation("goal_R", world_T_tool.linear());
    const auto heel = ex::world_p(chain, "r_gripper_tool_frame", Vector3d(0.0, 0, 0));
    auto soft = std::make_tuple(
        ctl::soft(ex::parameter(target) - heel, Vector3d::Constant(-0.007), Vector3d::Constant(0.007), 10.0),
        ctl::soft(ex::rotation_error(ex::world_R_link(chain, "r_gripper_tool_frame"), ex::parameter(goal_R)),
                  Vector3d::Zero(), Vector3d::Zero(), 1.0, 3.0, 0.1));
    auto controller = ctl::make_controller<8>(chain, &params, std::tuple<>{}, soft);
    decltype(controller)::Input in;
    decltype(controller)::Output out;
    const Vector3d rim = origin + Vector3d(0, bowl.rim_radius, bowl.depth);
    // chain positions are in base_link; the world is at base_footprint, 5.1 cm below
    const Vector3d base_link_offset(0, 0, 0.051);
    const Vector3d goals[3] = {rim + Vector3d(0, 0, 0.15), rim + Vector3d(0, 0, 0.02), rim + Vector3d(0, 0.2, 0.02)};
    for (int tick = 0; tick < 800; ++tick) {
      params.set(target, goals[std::min(tick / 270, 2)] - base_link_offset);
      in.q = robot.positions();
      controller.update(in, out);
      robot.command_velocities(out.command);
      for (int s = 0; s < static_cast<int>(std::lround(0.01 / world.dt())); ++s) {
        butter.update(world);
        world.step();
      }
    }
    benchmark::DoNotOptimize(butter.position());
    simulated += world.time();
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["real_time_factor"] = simulated / wall;
}
void BM_Episode_ScrapeLike(benchmark::State& state) { episode(state, sim::WorldOptions{}.physics_dt); }
void BM_Episode_ScrapeLike_1kHz(benchmark::State& state) { episode(state, 1e-3); }
BENCHMARK(BM_Episode_ScrapeLike)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Episode_ScrapeLike_1kHz)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
