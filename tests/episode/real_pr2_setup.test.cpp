// The episode's robot setup read from the real PR2 description gives the bundled model's numbers.
#include <catch2/catch.hpp>

#include "tooluse/episode/robot.hpp"

using namespace tooluse;

TEST_CASE("the robot setup from the real PR2 URDF equals the bundled one within 1 mm", "[episode][robot][assets]") {
  const episode::RobotSetup real =
      episode::make_robot_setup(kinematics::load_urdf(std::string(TOOLUSE_ASSETS_DIR) + "/robots/pr2/pr2.urdf"), episode::RobotConfig{});
  const episode::RobotSetup& bundled = episode::bundled_pr2();
  CHECK(real.arm_joints == bundled.arm_joints);
  CHECK((real.world_T_root.translation() - bundled.world_T_root.translation()).norm() < 1e-3);
  CHECK((real.world_p_shoulder - bundled.world_p_shoulder).norm() < 1e-3);
  CHECK((real.world_p_camera - bundled.world_p_camera).norm() < 1e-3);
  // the hand at the ready seed
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(bundled.config.ready_seed.data(), bundled.dof());
  kinematics::ChainData<double> a(real.chain), b(bundled.chain);
  kinematics::forward_kinematics(real.chain, q, a);
  kinematics::forward_kinematics(bundled.chain, q, b);
  CHECK((a.tip.world_p - b.tip.world_p).norm() < 1e-3);
}
