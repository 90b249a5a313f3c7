#include "tooluse/control/controller.hpp"

#include <catch2/catch.hpp>

#include "kinematics/test_support.hpp"
#include "tooluse/control/phase.hpp"

namespace ctl = tooluse::control;
namespace ex = tooluse::expr;
namespace kin = tooluse::kinematics;
using Eigen::Vector3d;
using Vector8 = Eigen::Matrix<double, 8, 1>;

namespace {

const kin::Chain& arm() {
  static const kin::Chain chain = kin::Chain::build(test_support::pr2(), "base_link", "r_gripper_tool_frame");
  return chain;
}

Vector8 start_q() {
  Vector8 q;
  q << 0.1, -0.6, 0.3, -1.2, -1.4, 0.3, -0.9, 0.2;
  return q;
}

/// A position goal (dead band ± tol, weight 10) and an orientation goal (gain 3, capped at
/// 0.1 rad, weight 1) for the tool frame, as in the original controller.
struct GoalSetup {
  ex::Parameters params;
  ex::Parameters::VectorSlot target = params.vector("target");
  ex::Parameters::RotationSlot goal_R = params.rotation("goal_R");
  ex::LinkPoint tool = ex::world_p(arm(), "r_gripper_tool_frame");
  ex::LinkRotation tool_R = ex::world_R_link(arm(), "r_gripper_tool_frame");

  auto soft_blocks(double tol) const {
    return std::make_tuple(ctl::soft(ex::parameter(target) - tool, Vector3d::Constant(-tol), Vector3d::Constant(tol), 10.0),
                           ctl::soft(ex::rotation_error(tool_R, ex::parameter(goal_R)), Vector3d::Zero(), Vector3d::Zero(),
                                     1.0, 3.0, 0.1));
  }
};

struct Run {
  Vector8 q;
  double worst_limit_violation = 0;
  double worst_velocity_ratio = 0;
  bool all_finite = true;
  Eigen::VectorXd last_commands_norm;
};

/// Integrates q += q̇ dt, checking limits every tick.
template <class Controller>
Run integrate(Controller& controller, Vector8 q, int ticks, double dt = 0.01) {
  Run run;
  typename Controller::Input in;
  typename Controller::Output out;
  run.last_commands_norm.setZero(std::min(ticks, 200));
  for (int t = 0; t < ticks; ++t) {
    in.q = q;
    controller.update(in, out);
    run.all_finite = run.all_finite && out.command.allFinite();
    for (int i = 0; i < 8; ++i)
      run.worst_velocity_ratio = std::max(run.worst_velocity_ratio, std::abs(out.command[i]) / controller.velocity_limits()[i]);
    q += out.command * dt;
    for (int i = 0; i < 8; ++i) {
      const auto& l = arm().variable_limits()[i];
      run.worst_limit_violation = std::max({run.worst_limit_violation, l.soft_lower - q[i], q[i] - l.soft_upper});
    }
    const int k = t - (ticks - static_cast<int>(run.last_commands_norm.size()));
    if (k >= 0) run.last_commands_norm[k] = out.command.norm();
  }
  run.q = q;
  return run;
}

Vector3d tool_position(const Vector8& q) {
  kin::ChainData<double, 8> fk(arm());
  kin::forward_kinematics(arm(), q, fk);
  return fk.tip.world_p;
}
Eigen::Matrix3d tool_rotation(const Vector8& q) {
  kin::ChainData<double, 8> fk(arm());
  kin::forward_kinematics(arm(), q, fk);
  return fk.tip.world_R;
}

}  // namespace

TEST_CASE("the controller reaches position and orientation goals within tolerance and limits", "[control]") {
  tooluse::Rng rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    GoalSetup s;
    // a reachable goal: the pose at another configuration inside the limits
    Vector8 q_goal;
    for (int i = 0; i < 8; ++i) {
      const auto& l = arm().variable_limits()[i];
      q_goal[i] = l.has_position_limits() ? rng.uniform(0.7 * l.soft_lower + 0.3 * l.soft_upper, 0.3 * l.soft_lower + 0.7 * l.soft_upper)
                                          : rng.uniform(-1, 1);
    }
    s.params.set(s.target, tool_position(q_goal));
    s.params.set(s.goal_R, tool_rotation(q_goal));
    const double tol = 0.005;
    auto controller = ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, s.soft_blocks(tol));
    const Run run = integrate(controller, start_q(), 4000);
    INFO("trial " << trial);
    const double position_error = (tool_position(run.q) - tool_position(q_goal)).lpNorm<Eigen::Infinity>();
    const Eigen::AngleAxisd orientation_error(tool_rotation(run.q).transpose() * tool_rotation(q_goal));
    CHECK(position_error < tol + 1e-3);
    CHECK(orientation_error.angle() < 0.02);
    CHECK(run.worst_limit_violation < 1e-6);
    CHECK(run.worst_velocity_ratio <= 1.0);
    CHECK(run.all_finite);
  }
}

TEST_CASE("an unreachable goal ends in a stable stop, not oscillation", "[control]") {
  GoalSetup s;
  s.params.set(s.target, Vector3d(2.5, -1.0, 0.8));  // far out of the arm's reach
  s.params.set(s.goal_R, Eigen::Matrix3d::Identity());
  auto controller = ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, s.soft_blocks(0.005));
  const Run run = integrate(controller, start_q(), 3000);
  CHECK(run.all_finite);
  CHECK(run.worst_limit_violation < 1e-6);
  CHECK(run.worst_velocity_ratio <= 1.0);
  CHECK(run.last_commands_norm.maxCoeff() < 1e-3);  // settled, not swinging
}

TEST_CASE("a stalled phase reports that its goal is out of reach", "[control][phase]") {
  GoalSetup s;
  s.params.set(s.target, Vector3d(2.5, -1.0, 0.8));
  s.params.set(s.goal_R, Eigen::Matrix3d::Identity());
  auto controller = ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, s.soft_blocks(0.005));
  ctl::PhaseRunner<8> runner;
  runner.add(ctl::make_phase<8>("reach", std::move(controller), ex::distance(s.tool, ex::parameter(s.target)),
                                ex::world_T_link(arm(), "r_gripper_tool_frame")));
  ctl::PhaseInput<8> in;
  ctl::PhaseOutput<8> out;
  in.q = start_q();
  in.q_dot_measured.setZero();
  ctl::RunnerStatus status = ctl::RunnerStatus::running;
  for (int t = 0; t < 6000 && status == ctl::RunnerStatus::running; ++t) {
    in.time = 0.01 * t;
    status = runner.update(in, out);
    in.q_dot_measured = out.command;
    in.q += out.command * 0.01;
  }
  CHECK(status == ctl::RunnerStatus::failed);
  CHECK(runner.log()[0].end == ctl::PhaseEnd::stalled);
  CHECK(runner.log()[0].final_goal_distance > 1.0);
}

TEST_CASE("a phase held short of its goal ends as blocked only when it asks to", "[control][phase]") {
  // A wall 2 cm before the goal holds the arm; the arm shakes against it, so neither twist
  // window stays still: without the blocked stop the phase times out, with it the phase ends
  // there, reached, `blocked_seconds` after its last progress.
  for (const double blocked_seconds : {0.0, 1.0}) {
    GoalSetup s;
    const Vector3d target = tool_position(start_q()) + Vector3d(0.06, 0.0, -0.03);
    s.params.set(s.target, target);
    s.params.set(s.goal_R, tool_rotation(start_q()));
    ctl::StopConditions stop{.twist_threshold = 0.002, .activation_distance = 0.08, .timeout_seconds = 10.0, .blocked_seconds = blocked_seconds};
    ctl::PhaseRunner<8> runner;
    runner.add(ctl::make_phase<8>("push", ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, s.soft_blocks(0.005)),
                                  ex::distance(s.tool, ex::parameter(s.target)), ex::world_T_link(arm(), "r_gripper_tool_frame"), stop));
    ctl::PhaseInput<8> in;
    ctl::PhaseOutput<8> out;
    in.q = start_q();
    in.q_dot_measured.setZero();
    ctl::RunnerStatus status = ctl::RunnerStatus::running;
    double held_since = -1;
    for (int t = 0; t < 2000 && status == ctl::RunnerStatus::running; ++t) {
      in.time = 0.01 * t;
      status = runner.update(in, out);
      const Eigen::Matrix<double, 8, 1> next = in.q + out.command * 0.01;
      if ((tool_position(next) - target).norm() > 0.02) {
        in.q = next;
        in.q_dot_measured = out.command;
      } else {
        if (held_since < 0) held_since = in.time;
        in.q_dot_measured.setConstant(t % 2 ? 0.05 : -0.05);
      }
    }
    INFO("blocked_seconds " << blocked_seconds);
    REQUIRE(held_since > 0);
    REQUIRE(runner.log().size() == 1);
    const auto& e = runner.log()[0];
    CHECK(e.final_goal_distance == Approx(0.02).margin(0.003));
    if (blocked_seconds == 0) {
      CHECK(e.end == ctl::PhaseEnd::timeout);
      CHECK(status == ctl::RunnerStatus::failed);
    } else {
      CHECK(e.end == ctl::PhaseEnd::blocked);
      CHECK(ctl::reached_goal(e.end));
      CHECK(status == ctl::RunnerStatus::finished);
      CHECK(e.end_time > held_since + 0.5 * blocked_seconds);
      CHECK(e.end_time < held_since + blocked_seconds + 0.1);
    }
  }
  GoalSetup s;
  s.params.set(s.target, Vector3d(0.5, 0, 0.8));
  s.params.set(s.goal_R, Eigen::Matrix3d::Identity());
  CHECK_THROWS_WITH(ctl::make_phase<8>("bad", ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, s.soft_blocks(0.005)),
                                       ex::distance(s.tool, ex::parameter(s.target)), ex::world_T_link(arm(), "r_gripper_tool_frame"),
                                       ctl::StopConditions{.blocked_seconds = 1.0, .blocked_progress = 0.0}),
                    Catch::Contains("blocked stop"));
}

TEST_CASE("the phase runner sequences phases and logs why each ended", "[control][phase]") {
  GoalSetup above, down;
  const Vector3d target = tool_position(start_q()) + Vector3d(0.1, 0.05, -0.15);
  above.params.set(above.target, target + Vector3d(0, 0, 0.1));
  above.params.set(above.goal_R, tool_rotation(start_q()));
  down.params.set(down.target, target);
  down.params.set(down.goal_R, tool_rotation(start_q()));
  ctl::PhaseRunner<8> runner;
  ctl::StopConditions stop;
  stop.twist_threshold = 0.002;
  runner.add(ctl::make_phase<8>("above", ctl::make_controller<8>(arm(), &above.params, std::tuple<>{}, above.soft_blocks(0.007)),
                                ex::distance(above.tool, ex::parameter(above.target)),
                                ex::world_T_link(arm(), "r_gripper_tool_frame"), stop));
  stop.on_contact = true;
  runner.add(ctl::make_phase<8>("down", ctl::make_controller<8>(arm(), &down.params, std::tuple<>{}, down.soft_blocks(0.005)),
                                ex::distance(down.tool, ex::parameter(down.target)),
                                ex::world_T_link(arm(), "r_gripper_tool_frame"), stop));
  ctl::PhaseInput<8> in;
  ctl::PhaseOutput<8> out;
  in.q = start_q();
  in.q_dot_measured.setZero();
  ctl::RunnerStatus status = ctl::RunnerStatus::running;
  int t = 0;
  for (; t < 20000 && status == ctl::RunnerStatus::running; ++t) {
    in.time = 0.01 * t;
    // a table 10 mm above the second goal: the tool touches it before it gets there
    in.contact = tool_position(in.q).z() < target.z() + 0.010;
    status = runner.update(in, out);
    in.q_dot_measured = out.command;
    in.q += out.command * 0.01;
  }
  REQUIRE(status == ctl::RunnerStatus::finished);
  const auto& log = runner.log();
  REQUIRE(log.size() == 2);
  CHECK(log[0].name == "above");
  CHECK(ctl::reached_goal(log[0].end));
  // inside the ±7 mm dead band per component, give or take what the 2 mm/s threshold lets pass
  CHECK(log[0].final_goal_distance < std::sqrt(3.0) * (0.007 + 0.002));
  CHECK(log[1].end == ctl::PhaseEnd::contact);
  CHECK(log[1].start_time > log[0].end_time);
  CHECK(log[1].ticks > 0);
  CHECK(out.command.isZero());
  CHECK(runner.update(in, out) == ctl::RunnerStatus::finished);  // stays finished, commands nothing
}

TEST_CASE("infeasible hard rows are relaxed, reported, and still give a safe command", "[control]") {
  GoalSetup s;
  s.params.set(s.target, tool_position(start_q()));
  const auto tool_z = ex::z(s.tool);
  // z must be 3 m higher within one second of gain: impossible within the velocity limits
  auto hard = std::make_tuple(ctl::hard(tool_z, Eigen::Matrix<double, 1, 1>(3.0), Eigen::Matrix<double, 1, 1>(3.0)));
  auto controller = ctl::make_controller<8>(arm(), &s.params, hard, std::make_tuple(std::get<0>(s.soft_blocks(0.005))));
  decltype(controller)::Input in;
  decltype(controller)::Output out;
  in.q = start_q();
  CHECK(controller.update(in, out) == ctl::ControllerStatus::relaxed);
  CHECK(out.command.allFinite());
  for (int i = 0; i < 8; ++i) CHECK(std::abs(out.command[i]) <= controller.velocity_limits()[i]);
  // it pushes the tool up as hard as it can
  kin::ChainData<double, 8> fk(arm());
  kin::forward_kinematics_and_jacobian(arm(), start_q(), fk);
  CHECK((fk.J_tip * out.command)[2] > 0.05);
}

TEST_CASE("bad joint values give a zero command and a status, never NaN", "[control]") {
  GoalSetup s;
  auto controller = ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, s.soft_blocks(0.005));
  decltype(controller)::Input in;
  decltype(controller)::Output out;
  in.q = start_q();
  in.q[3] = std::nan("");
  CHECK(controller.update(in, out) == ctl::ControllerStatus::bad_input);
  CHECK(out.command.isZero());
}

TEST_CASE("a joint beyond its limit is brought back and never pushed further out", "[control]") {
  GoalSetup s;
  Vector8 q = start_q();
  q[4] = -0.05;  // elbow flex above its soft upper limit of -0.15
  s.params.set(s.target, tool_position(q) + Vector3d(0.3, 0, 0));  // a goal that would stretch the elbow
  s.params.set(s.goal_R, tool_rotation(q));
  auto controller = ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, s.soft_blocks(0.005));
  decltype(controller)::Input in;
  decltype(controller)::Output out;
  double previous = q[4];
  bool monotone = true;
  for (int t = 0; t < 1000; ++t) {
    in.q = q;
    controller.update(in, out);
    q += out.command * 0.01;
    monotone = monotone && q[4] <= previous + 1e-12;
    previous = q[4];
  }
  CHECK(monotone);
  CHECK(q[4] <= -0.15 + 1e-4);  // back inside, at the limit gain's 1/s rate
}

TEST_CASE("setup refuses constraint blocks that make no sense", "[control]") {
  GoalSetup s;
  auto bad = std::make_tuple(ctl::soft(ex::z(s.tool), Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>(0.0), 1.0));
  CHECK_THROWS_WITH(ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, bad), Catch::Contains("lower > upper"));
  auto zero_weight = std::make_tuple(ctl::soft(ex::z(s.tool), Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(0.0), 0.0));
  CHECK_THROWS_WITH(ctl::make_controller<8>(arm(), &s.params, std::tuple<>{}, zero_weight), Catch::Contains("weight"));
  auto needs_params = std::make_tuple(ctl::soft(ex::parameter(s.target) - s.tool, Vector3d::Zero(), Vector3d::Zero(), 1.0));
  CHECK_THROWS_WITH(ctl::make_controller<8>(arm(), nullptr, std::tuple<>{}, needs_params), Catch::Contains("no parameters"));
}
