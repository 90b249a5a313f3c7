#pragma once
// What every skill is made of: a tool held in a link of the chain, features of that tool read
// from perception, and phases that each drive one point of the tool to a goal while holding the
// tool in a goal orientation (soft rows: a ±tol dead band of weight 10 on the position, gain 1
// by default; three rows of weight 1 on the rotation, gain 3, steps capped at 0.1 rad, as in the
// original).
//
// Every goal is a run-time parameter: a skill is built once for a chain and its goals are filled
// in from the scene, so the same compiled skill serves any tool and container.
#include <limits>
#include <memory>
#include <string>

#include "tooluse/control/sequence.hpp"
#include "tooluse/core/error.hpp"
#include "tooluse/expr.hpp"
#include "tooluse/geometry/frames.hpp"
#include "tooluse/perception/types.hpp"
#include "tooluse/skills/parameters.hpp"

namespace tooluse::skills {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// A tool rigidly held by a link of the chain.
struct ToolInHand {
  std::string link = "r_gripper_tool_frame";
  Eigen::Isometry3d link_T_tool = Eigen::Isometry3d::Identity();  ///< the tool's (cloud) frame in the link
  perception::ToolFeatures features;                              ///< in the tool's frame

  Vector3d link_p(const Vector3d& tool_p) const { return link_T_tool * tool_p; }
  /// The task frame's orientation in the link (perception's tool_T_task).
  Matrix3d link_R_task() const { return link_T_tool.linear() * features.tool_T_task.value.linear(); }
};

/// Where the hand holds a tool so that the perceived grasp frame sits in the gripper: the handle
/// along the gripper's x (towards the head), the fingers closing across the handle's thickness.
inline Eigen::Isometry3d gripper_T_tool_from_grasp(const perception::ToolFeatures& f) {
  Eigen::Isometry3d gripper_T_grasp = Eigen::Isometry3d::Identity();
  // grasp frame: z along the handle, x across its width, y across its thickness
  gripper_T_grasp.linear() << 0, 0, 1,  //
      0, 1, 0,                          //
      -1, 0, 0;
  return gripper_T_grasp * f.grasp_frame.value.inverse();
}

/// The acting part's length from heel to tip along the tool's major axis.
inline double head_length(const perception::ToolFeatures& f) { return std::abs((f.tip.value - f.heel.value).dot(f.major_axis.value)); }

/// The horizontal unit vector along `v` (world z is up); `fallback` when v is vertical.
inline Vector3d horizontal(const Vector3d& v, const Vector3d& fallback = Vector3d::UnitX()) {
  Vector3d h(v.x(), v.y(), 0);
  return h.norm() > 1e-9 ? Vector3d(h.normalized()) : fallback;
}

/// The goals a phase drives: a point of the tool to `target`, the task frame to `goal_R`.
struct PhaseGoals {
  expr::Parameters::VectorSlot target;
  expr::Parameters::RotationSlot goal_R;
};

/// A phase that drives `link_p_point` (a point of the tool, in the link) to the target and the
/// link's frame times `link_R_task` to the goal orientation.
template <int N>
auto goal_phase(const kinematics::Chain& chain, expr::Parameters& parameters, const std::string& name,
                const std::string& link, const Vector3d& link_p_point, const Matrix3d& link_R_task, const PhaseGoals& goals,
                const GoalTolerances& tol, const control::StopConditions& stop, const control::ControllerOptions& options = {}) {
  namespace ex = tooluse::expr;
  const auto point = ex::world_p(chain, link, link_p_point);
  const auto task_R = ex::world_R_link(chain, link, link_R_task);
  auto soft = std::make_tuple(
      control::soft(ex::parameter(goals.target) - point, Vector3d::Constant(-tol.position), Vector3d::Constant(tol.position),
                    tol.position_weight, tol.position_gain, tol.position_step > 0 ? tol.position_step : std::numeric_limits<double>::infinity()),
      control::soft(ex::rotation_error(task_R, ex::parameter(goals.goal_R)), Vector3d::Zero(), Vector3d::Zero(),
                    tol.rotation_weight, tol.rotation_gain, tol.rotation_step));
  auto controller = control::make_controller<N>(chain, &parameters, std::tuple<>{}, soft, options);
  Eigen::Isometry3d link_T_frame = Eigen::Isometry3d::Identity();
  link_T_frame.linear() = link_R_task;
  link_T_frame.translation() = link_p_point;
  auto distance = ex::distance(point, ex::parameter(goals.target));
  return control::Phase<N, decltype(controller), decltype(distance)>(name, std::move(controller), distance,
                                                                    ex::world_T_link(chain, link, link_T_frame), stop);
}

/// A skill built for a chain: the parameters its phases read (kept at a fixed address, since
/// the controllers point at them), the resolved goals, and the compiled phase sequence.
template <class Sequence>
struct Skill {
  std::unique_ptr<expr::Parameters> parameters;
  std::vector<Goal> goals;
  Sequence sequence;
  std::string contact_with;  ///< what "contact" means for the phases that stop on it
  Vector3d link_p_point = Vector3d::Zero();  ///< the tool point the goals' targets are for, in the held link
};

/// A skill whose phases each drive one tool point (`link_p_point`, in the held link) and the task
/// frame to a goal: one phase per goal, stopped by the matching entry of `stops`. The goals
/// become run-time parameters, so a caller can move them without rebuilding the skill.
template <int N, class... Stops>
auto goal_skill(const kinematics::Chain& chain, const ToolInHand& tool, const Vector3d& link_p_point, std::vector<Goal> goals,
                const GoalTolerances& tolerances, std::string contact_with, const Stops&... stops) {
  static_assert((std::is_same_v<Stops, control::StopConditions> && ...), "one StopConditions per phase");
  if (goals.size() != sizeof...(Stops))
    throw Error("a skill of " + std::to_string(sizeof...(Stops)) + " phases got " + std::to_string(goals.size()) + " goals");
  for (const auto& g : goals)
    if (!g.target.allFinite() || !g.goal_R.allFinite()) throw Error("the goal of phase '" + g.phase + "' is not finite");
  auto parameters = std::make_unique<expr::Parameters>();
  std::vector<PhaseGoals> slots;
  for (const auto& g : goals)
    slots.push_back({parameters->vector(g.phase + " target", g.target), parameters->rotation(g.phase + " rotation", g.goal_R)});
  const Matrix3d link_R_task = tool.link_R_task();
  std::size_t k = 0;
  auto phase = [&](const control::StopConditions& stop) {
    const std::size_t i = k++;
    return goal_phase<N>(chain, *parameters, goals[i].phase, tool.link, link_p_point, link_R_task, slots[i], tolerances, stop);
  };
  // braced initialisation: the phases are built in order, so phase i reads goals[i]
  using S = control::PhaseSequence<N, decltype(goal_phase<N>(chain, *parameters, "", tool.link, link_p_point, link_R_task, slots[0],
                                                             tolerances, std::declval<const Stops&>()))...>;
  S sequence{phase(stops)...};
  return Skill<S>{std::move(parameters), std::move(goals), std::move(sequence), std::move(contact_with), link_p_point};
}

namespace detail {
inline void check_finite(const Vector3d& v, const std::string& what) {
  if (!v.allFinite()) throw Error(what + " is not finite");
}
inline void require_usable(const perception::ToolFeatures& f, Task task) {
  if (f.task != task) throw Error("tool features were extracted for " + std::string(to_string(f.task)) + ", not " + std::string(to_string(task)));
  if (!f.usable) throw Error("the tool has no part usable to " + std::string(to_string(task)) + ": " + f.reason);
}
}  // namespace detail

}  // namespace tooluse::skills
