#pragma once
// Shared inputs of the kinematics and controller benchmarks: the bundled PR2's torso + right arm
// chain and a fixed-seed set of joint configurations inside the limits.
#include <vector>

#include "tooluse/core/random.hpp"
#include "tooluse/kinematics/chain.hpp"
#include "tooluse/kinematics/urdf.hpp"
#include "tooluse/robots/pr2.hpp"

namespace tooluse::bench {

inline const kinematics::RobotModel& pr2() {
  static const auto robot = kinematics::parse_urdf(robots::pr2_urdf);
  return robot;
}
inline const kinematics::Chain& pr2_right_arm() {
  static const auto chain = kinematics::Chain::build(pr2(), "base_link", "r_gripper_tool_frame");
  return chain;
}

/// `count` configurations, cycled through by the benchmarks so that no branch or cache is
/// trained on one q.
inline std::vector<Eigen::Matrix<double, 8, 1>> arm_configurations(int count = 64) {
  Rng rng(42);
  std::vector<Eigen::Matrix<double, 8, 1>> qs(count);
  const auto& chain = pr2_right_arm();
  for (auto& q : qs)
    for (int i = 0; i < 8; ++i) {
      const auto& l = chain.variable_limits()[i];
      q[i] = l.has_position_limits() ? rng.uniform(l.soft_lower, l.soft_upper) : rng.uniform(-3.14, 3.14);
    }
  return qs;
}

}  // namespace tooluse::bench
