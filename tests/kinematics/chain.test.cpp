#include "tooluse/kinematics/chain.hpp"

#include <ceres/jet.h>
#undef CHECK
#include <catch2/catch.hpp>

#include "kdl_oracle.hpp"
#include "test_support.hpp"
#include "tooluse/kinematics/urdf.hpp"

namespace kin = tooluse::kinematics;
using oracle::compare_with_kdl;
using test_support::pr2;
using test_support::random_q;


TEST_CASE("the bundled PR2 has the published torso + arm chains", "[kinematics]") {
  const kin::Chain right = kin::Chain::build(pr2(), "base_link", "r_gripper_tool_frame");
  const std::vector<std::string> expected{"torso_lift_joint",     "r_shoulder_pan_joint", "r_shoulder_lift_joint",
                                          "r_upper_arm_roll_joint", "r_elbow_flex_joint", "r_forearm_roll_joint",
                                          "r_wrist_flex_joint",   "r_wrist_roll_joint"};
  CHECK(right.variable_names() == expected);
  CHECK(right.variable_limits()[0].soft_lower == Approx(0.0115));
  CHECK(right.variable_limits()[4].soft_upper == Approx(-0.15));
  CHECK(std::isinf(right.variable_limits()[5].upper));  // forearm roll is continuous
  // At q = 0 the arm points forward: tool frame 0.1 + 0.4 + 0.321 + 0.18 m ahead of the shoulder.
  kin::ChainData<double, 8> data(right);
  kin::forward_kinematics(right, Eigen::Matrix<double, 8, 1>::Zero(), data);
  CHECK((data.tip.world_p - Eigen::Vector3d(-0.05 + 1.001, -0.188, 0.739675)).norm() < 1e-12);
  // a chain of fixed joints only is their transform: base_link stands 0.051 m over the footprint,
  // and the footprint's chain is the base_link's one behind it
  const kin::Chain footing = kin::Chain::build(pr2(), "base_footprint", "base_link");
  CHECK(footing.dof() == 0);
  CHECK((footing.last_T_tip().matrix() - Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.051)).matrix()).norm() < 1e-15);
  const kin::Chain from_footprint = kin::Chain::build(pr2(), "base_footprint", "r_gripper_tool_frame");
  kin::ChainData<double, 8> data_footprint(from_footprint);
  Eigen::Matrix<double, 8, 1> q;
  q << 0.2, -0.5, 0.1, -1.4, -1.2, 0.0, -0.6, 0.0;
  kin::forward_kinematics(right, q, data);
  kin::forward_kinematics(from_footprint, q, data_footprint);
  CHECK((data_footprint.tip.world_p - footing.last_T_tip() * data.tip.world_p).norm() < 1e-12);
}

TEST_CASE("FK and Jacobian agree with KDL on the bundled PR2", "[kinematics][kdl]") {
  const std::string text(tooluse::robots::pr2_urdf);
  compare_with_kdl(text, pr2(), "base_link", "r_gripper_tool_frame", 200);
  compare_with_kdl(text, pr2(), "base_footprint", "l_gripper_tool_frame", 200);
  compare_with_kdl(text, pr2(), "torso_lift_link", "head_plate_frame", 50);
}

TEST_CASE("fixed-size and run-time-sized chains give bit-identical results", "[kinematics]") {
  const kin::Chain chain = kin::Chain::build(pr2(), "base_link", "r_gripper_tool_frame");
  kin::ChainData<double, 8> fixed(chain);
  kin::ChainData<double> dynamic(chain);
  tooluse::Rng rng(3);
  for (int t = 0; t < 20; ++t) {
    const Eigen::VectorXd q = random_q(chain, rng);
    kin::forward_kinematics_and_jacobian(chain, q, fixed);
    kin::forward_kinematics_and_jacobian(chain, q, dynamic);
    CHECK(fixed.tip.world_p == dynamic.tip.world_p);
    CHECK(fixed.J_tip == dynamic.J_tip);
  }
  using Data7 = kin::ChainData<double, 7>;
  CHECK_THROWS_WITH(Data7(chain), Catch::Contains("8 variables"));
}

TEST_CASE("a chain that goes up the tree and down again matches composed FK and finite differences",
          "[kinematics]") {
  // From the right tool frame over the torso to the left one: 14 joints, 7 of them inverted.
  const kin::Chain across = kin::Chain::build(pr2(), "r_gripper_tool_frame", "l_gripper_tool_frame");
  const kin::Chain right = kin::Chain::build(pr2(), "base_link", "r_gripper_tool_frame");
  const kin::Chain left = kin::Chain::build(pr2(), "base_link", "l_gripper_tool_frame");
  REQUIRE(across.dof() == 14);  // the torso cancels out
  kin::ChainData<double> d_across(across), d_right(right), d_left(left);
  tooluse::Rng rng(11);
  for (int t = 0; t < 50; ++t) {
    const Eigen::VectorXd q = random_q(across, rng);
    Eigen::VectorXd q_right = Eigen::VectorXd::Zero(8), q_left = Eigen::VectorXd::Zero(8);
    for (int i = 0; i < across.dof(); ++i) {
      const std::string& name = across.variable_names()[i];
      if (name[0] == 'r') q_right[right.variable_index(name)] = q[i];
      if (name[0] == 'l') q_left[left.variable_index(name)] = q[i];
    }
    kin::forward_kinematics_and_jacobian(across, q, d_across);
    kin::forward_kinematics(right, q_right, d_right);
    kin::forward_kinematics(left, q_left, d_left);
    const Eigen::Matrix3d R = d_right.tip.world_R.transpose() * d_left.tip.world_R;
    const Eigen::Vector3d p = d_right.tip.world_R.transpose() * (d_left.tip.world_p - d_right.tip.world_p);
    CHECK((d_across.tip.world_R - R).norm() < 1e-12);
    CHECK((d_across.tip.world_p - p).norm() < 1e-12);
    // Jacobian against central differences of the tip position and orientation
    const double h = 1e-6;
    for (int i = 0; i < across.dof(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      kin::ChainData<double> dp(across), dm(across);
      kin::forward_kinematics(across, qp, dp);
      kin::forward_kinematics(across, qm, dm);
      const Eigen::Vector3d v = (dp.tip.world_p - dm.tip.world_p) / (2 * h);
      const Eigen::Matrix3d Rdot = (dp.tip.world_R - dm.tip.world_R) / (2 * h);
      const Eigen::Matrix3d W = Rdot * d_across.tip.world_R.transpose();  // [ω]×
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      CHECK((d_across.J_tip.col(i).head<3>() - v).norm() < 1e-7);
      CHECK((d_across.J_tip.col(i).tail<3>() - w).norm() < 1e-7);
    }
  }
}

TEST_CASE("mimic joints add to their master's column", "[kinematics]") {
  // Palm to the right finger tip: two joints, both driven by r_gripper_l_finger_joint.
  const kin::Chain chain = kin::Chain::build(pr2(), "r_gripper_palm_link", "r_gripper_r_finger_tip_link");
  REQUIRE(chain.dof() == 1);
  CHECK(chain.variable_names()[0] == "r_gripper_l_finger_joint");
  REQUIRE(chain.segment_count() == 2);
  kin::ChainData<double> data(chain), dp(chain), dm(chain);
  const double q0 = 0.3, h = 1e-6;
  kin::forward_kinematics_and_jacobian(chain, Eigen::VectorXd::Constant(1, q0), data);
  kin::forward_kinematics(chain, Eigen::VectorXd::Constant(1, q0 + h), dp);
  kin::forward_kinematics(chain, Eigen::VectorXd::Constant(1, q0 - h), dm);
  CHECK((data.J_tip.col(0).head<3>() - (dp.tip.world_p - dm.tip.world_p) / (2 * h)).norm() < 1e-8);
  // the finger turns by −q, its tip by +q about the same z: the tip's orientation is constant
  CHECK(data.J_tip.col(0).tail<3>().norm() < 1e-12);
  CHECK((data.tip.world_R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
}

TEST_CASE("FK through ceres::Jet gives the analytic Jacobian as its derivative", "[kinematics][jet]") {
  using Jet = ceres::Jet<double, 8>;
  const kin::Chain chain = kin::Chain::build(pr2(), "base_link", "r_gripper_tool_frame");
  kin::ChainData<double, 8> data(chain);
  kin::ChainData<Jet, 8> jet_data(chain);
  tooluse::Rng rng(5);
  for (int t = 0; t < 20; ++t) {
    const Eigen::VectorXd q = random_q(chain, rng);
    Eigen::Matrix<Jet, 8, 1> qj;
    for (int i = 0; i < 8; ++i) qj[i] = Jet(q[i], i);
    kin::forward_kinematics_and_jacobian(chain, q, data);
    kin::forward_kinematics(chain, qj, jet_data);
    for (int r = 0; r < 3; ++r) {
      CHECK(std::abs(jet_data.tip.world_p[r].a - data.tip.world_p[r]) < 1e-14);
      CHECK((jet_data.tip.world_p[r].v - data.J_tip.row(r).transpose()).norm() < 1e-12);
    }
  }
}
