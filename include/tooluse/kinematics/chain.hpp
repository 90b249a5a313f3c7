#pragma once
// Kinematic chains between two links of a RobotModel, forward kinematics and twist Jacobians.
//
// A Chain is immutable model data (double); ChainData<Scalar, N> is the workspace, allocated once,
// templated on the scalar (double, ceres::Jet) and on the number of chain variables N
// (Eigen::Dynamic for a run-time count). Frames are expressed in the chain's root link ("world"
// below means that root frame). Jacobians are 6 x N twists: rows 0-2 the linear velocity of the
// frame's origin (or of a given point), rows 3-5 the angular velocity, both in the root frame —
// the same convention as KDL's ChainJntToJacSolver.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/core/math.hpp"
#include "tooluse/kinematics/robot_model.hpp"

namespace tooluse::kinematics {

/// One moving joint along the chain: a fixed transform from the previous moving frame, then the
/// joint's motion by value = multiplier * q[variable] + offset about (or along) its axis.
struct ChainSegment {
  std::string joint_name;
  bool prismatic = false;
  Eigen::Isometry3d previous_T_joint = Eigen::Isometry3d::Identity();
  bool origin_rotation_is_identity = true;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit, in the joint frame
  int unit_axis = -1;                               ///< 0/1/2 when axis is ±x/±y/±z: a cheaper rotation
  double unit_axis_sign = 1.0;
  int variable = 0;
  double multiplier = 1.0;  ///< -1 for joints traversed from child to parent; the mimic factor
  double offset = 0.0;
};

/// Where a link sits on a chain: rigidly attached to the moving frame of `segment` (-1: the root).
struct ChainFrame {
  std::string link_name;
  int segment = -1;
  Eigen::Isometry3d segment_T_link = Eigen::Isometry3d::Identity();
};

/// The joints between two links, with their variables (the chain's q) and limits.
class Chain {
 public:
  Chain() = default;

  /// The chain from `root_link` to `tip_link`. The path may go up the tree and down again;
  /// mimic joints add to their master's column; fixed joints are folded into the transforms.
  static Chain build(const RobotModel& robot, const std::string& root_link, const std::string& tip_link) {
    Chain chain;
    chain.root_ = root_link;
    chain.tip_ = tip_link;
    const auto [up, down] = joint_path(robot, robot.link_index(root_link), robot.link_index(tip_link));
    Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed transform not yet used
    chain.frames_.push_back({root_link, -1, Eigen::Isometry3d::Identity()});
    for (int j : up) {  // child → parent: inverse of (origin · motion) = motion(−value) · origin⁻¹
      const Joint& joint = robot.joints()[j];
      if (joint.type != JointType::fixed) {
        chain.add_segment(robot, joint, pending, -1.0);
        pending = joint.parent_T_joint.inverse();
      } else {
        pending = pending * joint.parent_T_joint.inverse();
      }
      chain.frames_.push_back({robot.links()[joint.parent_link].name, chain.last_segment(), pending});
    }
    for (int j : down) {
      const Joint& joint = robot.joints()[j];
      if (joint.type != JointType::fixed) {
        chain.add_segment(robot, joint, pending * joint.parent_T_joint, 1.0);
        pending = Eigen::Isometry3d::Identity();
      } else {
        pending = pending * joint.parent_T_joint;
      }
      chain.frames_.push_back({robot.links()[joint.child_link].name, chain.last_segment(), pending});
    }
    chain.last_T_tip_ = pending;
    chain.add_fixed_branches(robot);
    return chain;
  }

  const std::string& root_link() const { return root_; }
  const std::string& tip_link() const { return tip_; }
  int dof() const { return static_cast<int>(variable_names_.size()); }
  int segment_count() const { return static_cast<int>(segments_.size()); }
  const std::vector<ChainSegment>& segments() const { return segments_; }
  /// The chain's variables in order: the actuated joints whose values make up q.
  const std::vector<std::string>& variable_names() const { return variable_names_; }
  const std::vector<JointLimits>& variable_limits() const { return variable_limits_; }
  const std::vector<JointType>& variable_types() const { return variable_types_; }
  const Eigen::Isometry3d& last_T_tip() const { return last_T_tip_; }
  const std::vector<ChainFrame>& frames() const { return frames_; }

  bool has_frame(const std::string& link_name) const {
    return std::any_of(frames_.begin(), frames_.end(), [&](const ChainFrame& f) { return f.link_name == link_name; });
  }
  /// A link on the chain (or fixed to it); throws naming the link and the chain otherwise.
  const ChainFrame& frame(const std::string& link_name) const {
    for (const ChainFrame& f : frames_)
      if (f.link_name == link_name) return f;
    throw Error("link '" + link_name + "' is not on the chain from '" + root_ + "' to '" + tip_ +
                "' nor fixed to it");
  }
  int variable_index(const std::string& joint_name) const {
    for (int i = 0; i < dof(); ++i)
      if (variable_names_[i] == joint_name) return i;
    throw Error("joint '" + joint_name + "' is not a variable of the chain from '" + root_ + "' to '" + tip_ + "'");
  }

 private:
  /// The joints from `root` up to the common ancestor (child to parent) and from there down to
  /// `tip` (parent to child).
  static std::pair<std::vector<int>, std::vector<int>> joint_path(const RobotModel& robot, int root, int tip) {
    auto path_to_root = [&](int link) {
      std::vector<int> joints;  // joints from link up to the tree's root
      while (robot.links()[link].parent_joint >= 0) {
        const int j = robot.links()[link].parent_joint;
        joints.push_back(j);
        link = robot.joints()[j].parent_link;
      }
      return joints;
    };
    std::vector<int> up = path_to_root(root), down = path_to_root(tip);
    while (!up.empty() && !down.empty() && up.back() == down.back()) {  // drop the common part
      up.pop_back();
      down.pop_back();
    }
    std::reverse(down.begin(), down.end());
    return {up, down};
  }

  int last_segment() const { return static_cast<int>(segments_.size()) - 1; }

  /// A moving joint as the next segment; a mimic joint drives its master's variable.
  void add_segment(const RobotModel& robot, const Joint& joint, const Eigen::Isometry3d& before, double direction) {
    ChainSegment s;
    s.joint_name = joint.name;
    s.prismatic = joint.type == JointType::prismatic;
    s.previous_T_joint = before;
    s.origin_rotation_is_identity = before.linear().isIdentity(0.0);
    s.axis = joint.axis;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(s.axis[k]) - 1.0) == 0.0) {
        s.unit_axis = k;
        s.unit_axis_sign = s.axis[k] > 0 ? 1.0 : -1.0;
      }
    }
    const Joint* master = &joint;
    s.multiplier = direction;
    s.offset = 0.0;
    if (joint.mimic) {
      master = &robot.joint(joint.mimic->joint);
      s.multiplier = direction * joint.mimic->multiplier;
      s.offset = direction * joint.mimic->offset;
    }
    s.variable = variable_for(*master);
    segments_.push_back(s);
  }

  /// Links hanging off the path by fixed joints (tool frames, sensor frames) are reachable too.
  void add_fixed_branches(const RobotModel& robot) {
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const ChainFrame on_path = frames_[i];
      std::vector<std::pair<int, Eigen::Isometry3d>> stack{{robot.link_index(on_path.link_name), on_path.segment_T_link}};
      while (!stack.empty()) {
        auto [link, T] = stack.back();
        stack.pop_back();
        for (int c : robot.links()[link].child_joints) {
          const Joint& joint = robot.joints()[c];
          if (joint.type != JointType::fixed) continue;
          const std::string& child = robot.links()[joint.child_link].name;
          if (has_frame(child)) continue;
          const Eigen::Isometry3d Tc = T * joint.parent_T_joint;
          frames_.push_back({child, on_path.segment, Tc});
          stack.push_back({joint.child_link, Tc});
        }
      }
    }
  }

  int variable_for(const Joint& master) {
    for (int i = 0; i < dof(); ++i)
      if (variable_names_[i] == master.name) return i;
    variable_names_.push_back(master.name);
    variable_limits_.push_back(master.limits);
    variable_types_.push_back(master.type);
    return dof() - 1;
  }

  std::string root_, tip_;
  std::vector<ChainSegment> segments_;
  std::vector<std::string> variable_names_;
  std::vector<JointLimits> variable_limits_;
  std::vector<JointType> variable_types_;
  std::vector<ChainFrame> frames_;
  Eigen::Isometry3d last_T_tip_ = Eigen::Isometry3d::Identity();
};

/// World frame of one moving segment or of the tip, in the chain's root frame.
template <class Scalar>
struct FramePose {
  Eigen::Matrix<Scalar, 3, 3> world_R;
  Eigen::Matrix<Scalar, 3, 1> world_p;
};

/// The workspace of forward kinematics. N: chain variables known at compile time, or Dynamic.
template <class Scalar, int N = Eigen::Dynamic>
struct ChainData {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Jacobian = Eigen::Matrix<Scalar, 6, N>;
  static constexpr int compile_time_dof = N;

  ChainData() = default;
  explicit ChainData(const Chain& chain) { resize(chain); }
  void resize(const Chain& chain) {
    if (N != Eigen::Dynamic && chain.dof() != N)
      throw Error("ChainData<" + std::to_string(N) + "> for a chain with " + std::to_string(chain.dof()) +
                  " variables (from '" + chain.root_link() + "' to '" + chain.tip_link() + "')");
    segments.resize(chain.segment_count());
    world_axis.resize(chain.segment_count());
    J_tip.setZero(6, chain.dof());
  }

  std::vector<FramePose<Scalar>> segments;  ///< world frame of each joint after its motion
  std::vector<Vector3> world_axis;          ///< each joint's axis times its multiplier, in the world
  FramePose<Scalar> tip;
  Jacobian J_tip;
};

namespace detail {
template <class Scalar>
void rotate_about_unit_axis(Eigen::Matrix<Scalar, 3, 3>& R, int axis, const Scalar& c, const Scalar& s) {
  // R · Rot_axis(θ): only the two columns orthogonal to the axis change.
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  const Eigen::Matrix<Scalar, 3, 1> ca = R.col(a), cb = R.col(b);
  R.col(a) = c * ca + s * cb;
  R.col(b) = c * cb - s * ca;
}
}  // namespace detail

/// Frames of every joint and of the tip for joint values q (the chain's variables, in order).
template <class Scalar, int N, class QDerived>
void forward_kinematics(const Chain& chain, const Eigen::MatrixBase<QDerived>& q, ChainData<Scalar, N>& data) {
  using std::cos;
  using std::sin;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();
  const auto& segments = chain.segments();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const ChainSegment& s = segments[k];
    p += R * s.previous_T_joint.translation().cast<Scalar>();
    if (!s.origin_rotation_is_identity) R = (R * s.previous_T_joint.linear().cast<Scalar>()).eval();
    const Scalar value = Scalar(s.multiplier) * Scalar(q[s.variable]) + Scalar(s.offset);
    if (s.prismatic) {
      const Vector3 axis_world = R * s.axis.cast<Scalar>();
      p += axis_world * value;
      data.world_axis[k] = axis_world * Scalar(s.multiplier);
    } else if (s.unit_axis >= 0) {
      data.world_axis[k] = R.col(s.unit_axis) * Scalar(s.multiplier * s.unit_axis_sign);
      const Scalar angle = Scalar(s.unit_axis_sign) * value;
      detail::rotate_about_unit_axis(R, s.unit_axis, Scalar(cos(angle)), Scalar(sin(angle)));
    } else {
      const Vector3 axis_world = R * s.axis.cast<Scalar>();
      data.world_axis[k] = axis_world * Scalar(s.multiplier);
      R = (R * Eigen::AngleAxis<Scalar>(value, s.axis.cast<Scalar>()).toRotationMatrix()).eval();
    }
    data.segments[k].world_R = R;
    data.segments[k].world_p = p;
  }
  data.tip.world_p = p + R * chain.last_T_tip().translation().cast<Scalar>();
  data.tip.world_R = R * chain.last_T_tip().linear().cast<Scalar>();
}

/// Linear-velocity Jacobian (3 x N) of a point moving rigidly with segment `last_segment`
/// (-1: the root, all zero): J.col(v) = Σ over segments k ≤ last_segment of variable v of
/// ω_k × (point − p_k) for revolute joints, the axis for prismatic ones.
template <class Scalar, int N, class JDerived>
void linear_jacobian(const Chain& chain, const ChainData<Scalar, N>& data, int last_segment,
                     const Eigen::Matrix<Scalar, 3, 1>& world_p_point, const Eigen::MatrixBase<JDerived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<JDerived>&>(J_out);
  J.setZero();
  const auto& segments = chain.segments();
  for (int k = 0; k <= last_segment; ++k) {
    const auto& w = data.world_axis[k];
    if (segments[k].prismatic)
      J.col(segments[k].variable) += w;
    else
      J.col(segments[k].variable) += w.cross(world_p_point - data.segments[k].world_p);
  }
}

/// Angular-velocity Jacobian (3 x N) of segment `last_segment`'s frame: Σ ω_k over revolute k.
template <class Scalar, int N, class JDerived>
void angular_jacobian(const Chain& chain, const ChainData<Scalar, N>& data, int last_segment,
                      const Eigen::MatrixBase<JDerived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<JDerived>&>(J_out);
  J.setZero();
  const auto& segments = chain.segments();
  for (int k = 0; k <= last_segment; ++k)
    if (!segments[k].prismatic) J.col(segments[k].variable) += data.world_axis[k];
}

/// Twist Jacobian (6 x N: linear rows, then angular) of a point moving rigidly with a segment.
template <class Scalar, int N, class JDerived>
void point_jacobian(const Chain& chain, const ChainData<Scalar, N>& data, int last_segment,
                    const Eigen::Matrix<Scalar, 3, 1>& world_p_point, const Eigen::MatrixBase<JDerived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<JDerived>&>(J_out);
  linear_jacobian(chain, data, last_segment, world_p_point, J.template topRows<3>());
  angular_jacobian(chain, data, last_segment, J.template bottomRows<3>());
}

/// FK and the tip's Jacobian in one call (data.tip, data.J_tip).
template <class Scalar, int N, class QDerived>
void forward_kinematics_and_jacobian(const Chain& chain, const Eigen::MatrixBase<QDerived>& q, ChainData<Scalar, N>& data) {
  forward_kinematics(chain, q, data);
  point_jacobian(chain, data, chain.segment_count() - 1, data.tip.world_p, data.J_tip);
}

/// World pose of a frame fixed to the moving frame of `segment` (-1: the root).
template <class Scalar, int N>
FramePose<Scalar> link_pose(int segment, const Eigen::Isometry3d& segment_T_link, const ChainData<Scalar, N>& data) {
  FramePose<Scalar> out;
  if (segment < 0) {
    out.world_R = segment_T_link.linear().cast<Scalar>();
    out.world_p = segment_T_link.translation().cast<Scalar>();
  } else {
    const FramePose<Scalar>& s = data.segments[segment];
    out.world_R = s.world_R * segment_T_link.linear().cast<Scalar>();
    out.world_p = s.world_p + s.world_R * segment_T_link.translation().cast<Scalar>();
  }
  return out;
}
/// World pose of any link on the chain (see Chain::frame) after forward_kinematics.
template <class Scalar, int N>
FramePose<Scalar> link_pose(const ChainFrame& frame, const ChainData<Scalar, N>& data) {
  return link_pose(frame.segment, frame.segment_T_link, data);
}

}  // namespace tooluse::kinematics
