// The controller on the bundled PR2, in pure kinematic simulation: the right arm's tool frame
// reaches a point 10 cm in front of and 15 cm below where it starts, turning 30° about the
// vertical on the way. Prints one line per 0.5 s of motion and the phase log at the end.
#include <tooluse/control/phase.hpp>
#include <tooluse/expr.hpp>
#include <tooluse/kinematics/urdf.hpp>
#include <tooluse/robots/pr2.hpp>

#include <cstdio>

int main() {
  namespace ctl = tooluse::control;
  namespace ex = tooluse::expr;
  using Eigen::Vector3d;
  const auto robot = tooluse::kinematics::parse_urdf(tooluse::robots::pr2_urdf);
  const auto arm = tooluse::kinematics::Chain::build(robot, "base_link", "r_gripper_tool_frame");

  Eigen::Matrix<double, 8, 1> q;
  q << 0.1, -0.6, 0.3, -1.2, -1.4, 0.3, -0.9, 0.2;
  tooluse::kinematics::ChainData<double, 8> fk(arm);
  tooluse::kinematics::forward_kinematics(arm, q, fk);

  // The goal lives in run-time parameters, as a perceived feature would.
  ex::Parameters params;
  const auto target = params.vector("target", fk.tip.world_p + Vector3d(0.10, 0.0, -0.15));
  const auto goal_R = params.rotation("goal_R", Eigen::AngleAxisd(0.52, Vector3d::UnitZ()) * fk.tip.world_R);

  const auto tool = ex::world_p(arm, "r_gripper_tool_frame");
  const auto tool_R = ex::world_R_link(arm, "r_gripper_tool_frame");
  auto soft = std::make_tuple(
      ctl::soft(ex::parameter(target) - tool, Vector3d::Constant(-0.005), Vector3d::Constant(0.005), 10.0),
      ctl::soft(ex::rotation_error(tool_R, ex::parameter(goal_R)), Vector3d::Zero(), Vector3d::Zero(), 1.0, 3.0, 0.1));
  auto controller = ctl::make_controller<8>(arm, &params, std::tuple<>{}, soft);

  ctl::PhaseRunner<8> runner;
  runner.add(ctl::make_phase<8>("reach", std::move(controller), ex::distance(tool, ex::parameter(target)),
                                ex::world_T_link(arm, "r_gripper_tool_frame")));

  ctl::PhaseInput<8> in;
  ctl::PhaseOutput<8> out;
  in.q = q;
  in.q_dot_measured.setZero();
  const double dt = 0.01;
  for (int tick = 0; runner.update(in, out) == ctl::RunnerStatus::running; ++tick) {
    if (tick % 50 == 0)
      std::printf("t = %4.2f s   distance to goal %.4f m   tick took %.2f us\n", in.time, out.goal_distance,
                  1e6 * out.compute_seconds);
    in.q_dot_measured = out.command;  // a perfect velocity-controlled robot
    in.q += dt * out.command;
    in.time += dt;
  }
  for (const auto& entry : runner.log())
    std::printf("phase '%s': %s after %.2f s, %d ticks, final distance %.4f m, slowest tick %.2f us\n",
                entry.name.c_str(), ctl::to_string(entry.end), entry.end_time - entry.start_time, entry.ticks,
                entry.final_goal_distance, 1e6 * entry.max_compute_seconds);
  return runner.status() == ctl::RunnerStatus::finished ? 0 : 1;
}
