#pragma once
// Rehearsal on a perfect velocity-controlled arm with nothing in its way: where a phase ends
// kinematically (a start pose), and which phase of a skill the arm cannot reach.
#include <cstdio>
#include <optional>
#include <string>

#include "tooluse/control/phase.hpp"

namespace tooluse::episode {

/// Runs a goal phase kinematically (a perfect velocity-controlled arm) to find a start pose.
template <int N, class Phase>
bool settle_kinematically(Phase& phase, Eigen::Matrix<double, N, 1>& q, double seconds) {
  control::PhaseInput<N> in;
  control::PhaseOutput<N> out;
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
template <int N, class Skill>
std::optional<Unreachable> out_of_reach(Skill skill, Eigen::Matrix<double, N, 1> q, double seconds, double margin) {
  control::PhaseInput<N> in;
  control::PhaseOutput<N> out;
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

}  // namespace tooluse::episode
