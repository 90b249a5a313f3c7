#include "tooluse/kinematics/chain.hpp"

#include <catch2/catch.hpp>

#include "kdl_oracle.hpp"
#include "test_support.hpp"
#include "tooluse/kinematics/urdf.hpp"

namespace kin = tooluse::kinematics;
using oracle::compare_with_kdl;
using test_support::pr2;
using test_support::random_q;

TEST_CASE("the real PR2 description gives the same torso + arm kinematics", "[kinematics][assets]") {
  const std::string path = std::string(TOOLUSE_ASSETS_DIR) + "/robots/pr2/pr2.urdf";
  const kin::RobotModel real = kin::load_urdf(path);
  for (const char* tip : {"r_gripper_tool_frame", "l_gripper_tool_frame"}) {
    const kin::Chain a = kin::Chain::build(pr2(), "base_link", tip);
    const kin::Chain b = kin::Chain::build(real, "base_link", tip);
    REQUIRE(a.variable_names() == b.variable_names());
    kin::ChainData<double> da(a), db(b);
    tooluse::Rng rng(13);
    for (int t = 0; t < 100; ++t) {
      const Eigen::VectorXd q = random_q(a, rng);
      kin::forward_kinematics_and_jacobian(a, q, da);
      kin::forward_kinematics_and_jacobian(b, q, db);
      CHECK((da.tip.world_p - db.tip.world_p).norm() < 1e-9);
      CHECK((da.tip.world_R - db.tip.world_R).norm() < 1e-9);
      CHECK((da.J_tip - db.J_tip).norm() < 1e-9);
    }
    for (int i = 0; i < a.dof(); ++i) {
      CHECK(a.variable_limits()[i].soft_lower == Approx(b.variable_limits()[i].soft_lower));
      CHECK(a.variable_limits()[i].soft_upper == Approx(b.variable_limits()[i].soft_upper));
    }
  }
  compare_with_kdl(oracle::read(path), real, "base_link", "r_gripper_tool_frame", 100);
}
