#pragma once
// The robot an episode runs on, as data: what its URDF says (the chain from the base to the hand,
// the base's height, the shoulder, the head camera) read from the model, and a small config for
// what a URDF does not say (which arm, the ready pose, the joints held still).
#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/kinematics/chain.hpp"
#include "tooluse/kinematics/urdf.hpp"
#include "tooluse/robots/pr2.hpp"

namespace tooluse::episode {

using Eigen::Vector3d;

/// What a URDF does not say about using a robot for these tasks.
struct RobotConfig {
  std::string footprint_link = "base_footprint";  ///< the world frame: the floor under the base
  std::string root_link = "base_link";            ///< the controlled chain's root
  std::string hand_link = "r_gripper_tool_frame"; ///< the chain's tip; the tool is held here
  std::string shoulder_link = "r_shoulder_pan_link";  ///< the arm's base: a cut and a scoop aim away from it
  std::string camera_link = "head_plate_frame";   ///< the link the head camera is mounted on
  /// The camera's eye in that link's frame: the bundled URDF has no sensor frames, and the
  /// episode's scans were measured with the eye 2.6 cm ahead of and 1.3 cm above the head plate.
  Vector3d camera_offset{0.02587, 0, 0.013375};
  /// Joint positions the camera's eye is read at (others at 0, clamped to their limits).
  std::map<std::string, double> camera_joints{{"torso_lift_joint", 0.2}};
  /// The ready pose's seed, one value per chain variable in the chain's order.
  std::vector<double> ready_seed{0.2, -0.5, 0.1, -1.4, -1.2, 0.0, -0.6, 0.0};
  /// The hand at the ready pose: x and y in the world (footprint) frame, z above the table top.
  Vector3d ready_hand{0.52, -0.22, 0.28};
  /// Joints off the chain, held at these positions (the other arm out of the way, the gripper open).
  std::map<std::string, double> locked{{"l_shoulder_pan_joint", 1.5}, {"l_shoulder_lift_joint", 1.2},
                                       {"l_elbow_flex_joint", -2.0}, {"r_gripper_l_finger_joint", 0.1}};
};

/// A robot ready for episodes: its model, the chain it is controlled through and the frames the
/// episode reads from the URDF. Build it with `make_robot_setup`.
struct RobotSetup {
  std::shared_ptr<const kinematics::RobotModel> model;
  RobotConfig config;
  kinematics::Chain chain;                    ///< root_link → hand_link
  std::vector<std::string> arm_joints;        ///< the chain's variables, in order
  std::vector<std::string> arm_links;         ///< a link at every moving joint and the hand (pictures)
  Eigen::Isometry3d world_T_root = Eigen::Isometry3d::Identity();  ///< footprint → chain root
  Vector3d world_p_shoulder = Vector3d::Zero();  ///< the shoulder link's origin, joints at 0
  Vector3d world_p_camera = Vector3d::Zero();    ///< the camera's eye at `camera_joints`
  /// The eye as high as `camera_joints` take it: each at its URDF upper limit (a joint without
  /// limits keeps its value). A second look from here sees down a narrow mouth.
  Vector3d world_p_camera_raised = Vector3d::Zero();

  int dof() const { return chain.dof(); }
  const std::string& hand() const { return config.hand_link; }
};

namespace detail {
/// A point of a link (its origin by default) in the footprint frame with the named joints at the
/// given positions.
inline Vector3d origin_at(const kinematics::RobotModel& model, const std::string& from, const std::string& link,
                          const std::map<std::string, double>& joints, const Vector3d& link_p = Vector3d::Zero()) {
  const kinematics::Chain c = kinematics::Chain::build(model, from, link);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    const auto& name = c.variable_names()[static_cast<std::size_t>(i)];
    const auto it = joints.find(name);
    const auto& limits = model.joint(name).limits;
    const double v = it == joints.end() ? 0.0 : it->second;
    q[i] = limits.has_position_limits() ? std::clamp(v, limits.lower, limits.upper) : v;
  }
  kinematics::ChainData<double> fk(c);
  kinematics::forward_kinematics(c, q, fk);
  return fk.tip.world_p + fk.tip.world_R * link_p;
}
}  // namespace detail

/// Reads the frames the episode needs from the model; an unknown link or joint, a seed of the
/// wrong length or a locked joint on the chain is refused naming it.
inline RobotSetup make_robot_setup(kinematics::RobotModel model, RobotConfig config) {
  RobotSetup s;
  auto shared = std::make_shared<const kinematics::RobotModel>(std::move(model));
  const kinematics::RobotModel& m = *shared;
  for (const std::string* link : {&config.footprint_link, &config.root_link, &config.hand_link, &config.shoulder_link, &config.camera_link})
    m.link_index(*link);  // throws naming a missing link
  s.chain = kinematics::Chain::build(m, config.root_link, config.hand_link);
  s.arm_joints = s.chain.variable_names();
  if (static_cast<int>(config.ready_seed.size()) != s.chain.dof())
    throw Error("the ready seed has " + std::to_string(config.ready_seed.size()) + " values for the " + std::to_string(s.chain.dof()) +
                " joints from " + config.root_link + " to " + config.hand_link);
  for (const auto& [joint, value] : config.locked) {
    m.joint_index(joint);
    if (std::find(s.arm_joints.begin(), s.arm_joints.end(), joint) != s.arm_joints.end()) throw Error("joint '" + joint + "' is on the arm's chain and cannot be locked");
  }
  for (const auto& [joint, value] : config.camera_joints) m.joint_index(joint);
  int last_segment = -2;
  for (const auto& f : s.chain.frames())
    if (f.segment != last_segment && f.segment >= 0) {
      s.arm_links.push_back(f.link_name);
      last_segment = f.segment;
    }
  s.arm_links.push_back(config.hand_link);
  s.world_T_root = kinematics::Chain::build(m, config.footprint_link, config.root_link).last_T_tip();
  s.world_p_shoulder = detail::origin_at(m, config.footprint_link, config.shoulder_link, {});
  s.world_p_camera = detail::origin_at(m, config.footprint_link, config.camera_link, config.camera_joints, config.camera_offset);
  std::map<std::string, double> raised = config.camera_joints;
  for (auto& [joint, value] : raised)
    if (const auto& limits = m.joint(joint).limits; limits.has_position_limits()) value = limits.upper;
  s.world_p_camera_raised = detail::origin_at(m, config.footprint_link, config.camera_link, raised, config.camera_offset);
  s.model = std::move(shared);
  s.config = std::move(config);
  return s;
}

/// The bundled PR2 (robots/pr2.hpp) with its right arm and torso: 8 joints.
inline const RobotSetup& bundled_pr2() {
  static const RobotSetup setup = make_robot_setup(kinematics::parse_urdf(robots::pr2_urdf), RobotConfig{});
  return setup;
}
inline constexpr int pr2_arm_dof = 8;  ///< torso and the seven joints of one arm

}  // namespace tooluse::episode
