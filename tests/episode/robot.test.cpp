// The robot as data: the frames the episode reads from the URDF, checked against the joint
// origins written in the URDF itself, and the config's mistakes refused by name.
#include "tooluse/episode/robot.hpp"

#include <catch2/catch.hpp>

using namespace tooluse;

TEST_CASE("the bundled PR2's setup reads its frames from the URDF", "[episode][robot]") {
  const episode::RobotSetup& pr2 = episode::bundled_pr2();
  const kinematics::RobotModel& m = *pr2.model;
  REQUIRE(pr2.dof() == episode::pr2_arm_dof);
  CHECK(pr2.arm_joints.front() == "torso_lift_joint");
  CHECK(pr2.arm_joints.back() == "r_wrist_roll_joint");
  // base_link over the footprint, then the torso, then the shoulder: the URDF's joint origins
  const Eigen::Vector3d base = m.joint("base_footprint_joint").parent_T_joint.translation();
  const Eigen::Vector3d torso = m.joint("torso_lift_joint").parent_T_joint.translation();
  const Eigen::Vector3d shoulder = m.joint("r_shoulder_pan_joint").parent_T_joint.translation();
  CHECK((pr2.world_T_root.translation() - base).norm() < 1e-12);
  CHECK((pr2.world_p_shoulder - (base + torso + shoulder)).norm() < 1e-12);
  // the camera at the config's torso height: higher than the shoulder by the head's offset
  const Eigen::Vector3d pan = m.joint("head_pan_joint").parent_T_joint.translation();
  const Eigen::Vector3d tilt = m.joint("head_tilt_joint").parent_T_joint.translation();
  const Eigen::Vector3d plate = m.joint("head_plate_frame_joint").parent_T_joint.translation();
  const Eigen::Vector3d lift(0, 0, pr2.config.camera_joints.at("torso_lift_joint"));
  CHECK((pr2.world_p_camera - (base + torso + lift + pan + tilt + plate + pr2.config.camera_offset)).norm() < 1e-12);
  // raised: the torso at its URDF upper limit
  const Eigen::Vector3d top(0, 0, m.joint("torso_lift_joint").limits.upper);
  CHECK(top.z() > lift.z());
  CHECK((pr2.world_p_camera_raised - (base + torso + top + pan + tilt + plate + pr2.config.camera_offset)).norm() < 1e-12);
  CHECK(pr2.arm_links.back() == "r_gripper_tool_frame");
}

TEST_CASE("a robot config that does not match the URDF is refused naming what is wrong", "[episode][robot]") {
  const auto model = kinematics::parse_urdf(robots::pr2_urdf);
  episode::RobotConfig c;
  c.hand_link = "r_hand";
  CHECK_THROWS_WITH(episode::make_robot_setup(model, c), Catch::Contains("r_hand"));
  c = {};
  c.ready_seed.pop_back();
  CHECK_THROWS_WITH(episode::make_robot_setup(model, c), Catch::Contains("7 values for the 8 joints"));
  c = {};
  c.locked["r_elbow_flex_joint"] = 0.0;
  CHECK_THROWS_WITH(episode::make_robot_setup(model, c), Catch::Contains("on the arm's chain"));
  c = {};
  c.locked["no_such_joint"] = 0.0;
  CHECK_THROWS_WITH(episode::make_robot_setup(model, c), Catch::Contains("no_such_joint"));
}
