#pragma once
// KDL as an independent oracle for FK and Jacobians.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "kdl_tree.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace oracle {

struct KdlResult {
  Eigen::Isometry3d T;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
};

inline KdlResult kdl_fk_jacobian(const KDL::Chain& chain, const Eigen::VectorXd& q) {
  KDL::JntArray jq(chain.getNrOfJoints());
  for (int i = 0; i < q.size(); ++i) jq(i) = q[i];
  KDL::Frame F;
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::Jacobian J(chain.getNrOfJoints());
  REQUIRE(fk.JntToCart(jq, F) >= 0);
  REQUIRE(jac.JntToJac(jq, J) >= 0);
  KdlResult r;
  r.T.setIdentity();
  for (int i = 0; i < 3; ++i) {
    r.T.translation()[i] = F.p[i];
    for (int j = 0; j < 3; ++j) r.T.linear()(i, j) = F.M(i, j);
  }
  r.J = J.data;
  return r;
}

inline void compare_with_kdl(const std::string& urdf_text, const tooluse::kinematics::RobotModel& robot, const std::string& root,
                      const std::string& tip, int trials) {
  const KDL::Chain kdl_chain = oracle::chain_from_urdf(urdf_text, root, tip);
  const tooluse::kinematics::Chain chain = tooluse::kinematics::Chain::build(robot, root, tip);
  REQUIRE(static_cast<int>(kdl_chain.getNrOfJoints()) == chain.dof());
  tooluse::kinematics::ChainData<double> data(chain);
  tooluse::Rng rng(7);
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q = test_support::random_q(chain, rng);
    tooluse::kinematics::forward_kinematics_and_jacobian(chain, q, data);
    const KdlResult truth = kdl_fk_jacobian(kdl_chain, q);
    CHECK((data.tip.world_p - truth.T.translation()).norm() < 1e-9);
    CHECK((data.tip.world_R - truth.T.linear()).norm() < 1e-9);
    CHECK((data.J_tip - truth.J).norm() < 1e-9);
  }
}

inline std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace oracle
