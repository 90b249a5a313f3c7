#pragma once
// Shared by the kinematics and expression tests: the default robot, random joint values.
#include <Eigen/Core>
#include <cmath>
#include <string>

#include "tooluse/core/random.hpp"
#include "tooluse/kinematics/chain.hpp"
#include "tooluse/kinematics/urdf.hpp"
#include "tooluse/robots/pr2.hpp"

namespace test_support {

inline const tooluse::kinematics::RobotModel& pr2() {
  static const auto robot = tooluse::kinematics::parse_urdf(tooluse::robots::pr2_urdf, "the bundled PR2");
  return robot;
}

/// Joint values inside the limits (continuous joints in [-π, π]).
inline Eigen::VectorXd random_q(const tooluse::kinematics::Chain& chain, tooluse::Rng& rng) {
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const auto& l = chain.variable_limits()[i];
    q[i] = l.has_position_limits() ? rng.uniform(l.lower, l.upper) : rng.uniform(-M_PI, M_PI);
  }
  return q;
}

}  // namespace test_support
