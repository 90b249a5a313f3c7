#include <catch2/catch.hpp>

#include "kinematics/test_support.hpp"
#include "tooluse/geometry/mesh_io.hpp"
#include "tooluse/sim/robot.hpp"

namespace sim = tooluse::sim;
namespace kin = tooluse::kinematics;

TEST_CASE("the real PR2 description with its meshes loads into the simulation", "[sim][assets]") {
  const std::string dir = std::string(TOOLUSE_ASSETS_DIR) + "/robots/pr2/";
  const kin::RobotModel robot_model = kin::load_urdf(dir + "pr2.urdf");
  sim::WorldOptions world_options;
  world_options.table = false;  // the robot alone: its meshes, masses and motors
  sim::World world(world_options);
  sim::RobotOptions o;
  o.active_joints = {"torso_lift_joint",   "r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint",
                     "r_elbow_flex_joint", "r_forearm_roll_joint", "r_wrist_flex_joint",    "r_wrist_roll_joint"};
  o.load_mesh = [&](const std::string& file) { return tooluse::load_mesh(dir + file); };
  o.initial_positions = {{"r_elbow_flex_joint", -1.0}, {"r_shoulder_lift_joint", 0.3}};
  sim::Robot robot(world, robot_model, o);
  CHECK(robot.dof() == 8);
  CHECK(robot.colliders().size() > 5);
  const kin::Chain chain = kin::Chain::build(robot_model, "base_footprint", "r_gripper_tool_frame");
  kin::ChainData<double> fk(chain);
  kin::forward_kinematics(chain, robot.positions(), fk);
  CHECK((robot.world_T_link("r_gripper_tool_frame").translation() - fk.tip.world_p).norm() < 1e-9);
  robot.hold_positions(robot.positions());
  const Eigen::VectorXd q0 = robot.positions();
  world.run_for(2.0);
  INFO("drift " << (robot.positions() - q0).transpose());
  CHECK((robot.positions() - q0).cwiseAbs().maxCoeff() < 5e-3);
}

TEST_CASE("mesh files that are missing or unreadable give clear errors", "[sim][assets]") {
  CHECK_THROWS_WITH(tooluse::load_mesh("/nonexistent/mesh.stl"), Catch::Contains("does not exist"));
  const std::string dir = std::string(TOOLUSE_ASSETS_DIR) + "/robots/pr2/";
  CHECK_THROWS_WITH(tooluse::load_mesh(dir + "pr2.urdf"), Catch::Contains("could not be read"));
  const tooluse::TriangleMesh m = tooluse::load_mesh(dir + "meshes/forearm_v0/forearm.stl");
  CHECK(m.faces.cols() > 100);
  CHECK(m.vertices.allFinite());
}
