#pragma once
// The robot as plain data: links, joints, limits. Immutable once built; chains and the
// simulation read it. No URDF library here: urdf.hpp builds a RobotModel from URDF text.
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "tooluse/core/error.hpp"

namespace tooluse::kinematics {

enum class JointType { fixed, revolute, continuous, prismatic };

inline const char* to_string(JointType type) {
  switch (type) {
    case JointType::fixed: return "fixed";
    case JointType::revolute: return "revolute";
    case JointType::continuous: return "continuous";
    case JointType::prismatic: return "prismatic";
  }
  return "unknown";
}

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();  ///< rad/s or m/s
  double effort = std::numeric_limits<double>::infinity();
  /// The safety controller's soft limits where the description has them, else the hard ones.
  double soft_lower = -std::numeric_limits<double>::infinity();
  double soft_upper = std::numeric_limits<double>::infinity();
  bool has_position_limits() const { return std::isfinite(lower) && std::isfinite(upper); }
};

/// value = multiplier * value(joint) + offset
struct Mimic {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

enum class ShapeType { box, cylinder, sphere, mesh };

/// A collision or visual shape in its link's frame. Cylinders are along their local z.
struct Shape {
  ShapeType type = ShapeType::box;
  Eigen::Isometry3d link_T_shape = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full extents; cylinder: (r, r, length); sphere: (r, r, r)
  std::string mesh_filename;                       ///< mesh only, as written in the description
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

struct Inertial {
  double mass = 0.0;
  Eigen::Isometry3d link_T_com = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centre of mass, in link_T_com's axes
};

struct Link {
  std::string name;
  std::optional<Inertial> inertial;  ///< links without inertia are allowed (frames, virtual links)
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
  int parent_joint = -1;  ///< index into RobotModel::joints; -1 for the root
  std::vector<int> child_joints;
};

struct Joint {
  std::string name;
  JointType type = JointType::fixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d parent_T_joint = Eigen::Isometry3d::Identity();  ///< the joint's origin
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();                   ///< unit, in the joint frame
  JointLimits limits;
  std::optional<Mimic> mimic;
  bool is_actuated() const { return type != JointType::fixed && !mimic; }
};

/// The whole robot. Build it with RobotModel::build (or parse_urdf), which checks it.
class RobotModel {
 public:
  RobotModel() = default;

  /// Checks the tree (one root, every joint's links exist, no link with two parents, no cycle),
  /// the numbers (finite origins, unit axes, lower <= upper), and mimic references.
  static RobotModel build(std::string name, std::vector<Link> links, std::vector<Joint> joints) {
    RobotModel model;
    model.name_ = std::move(name);
    model.links_ = std::move(links);
    model.joints_ = std::move(joints);
    model.index();
    return model;
  }

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int root_link() const { return root_; }

  /// Index of a link or joint by name; throws naming the missing one.
  int link_index(const std::string& link_name) const {
    const auto it = link_by_name_.find(link_name);
    if (it == link_by_name_.end())
      throw Error("robot '" + name_ + "' has no link named '" + link_name + "'");
    return it->second;
  }
  int joint_index(const std::string& joint_name) const {
    const auto it = joint_by_name_.find(joint_name);
    if (it == joint_by_name_.end())
      throw Error("robot '" + name_ + "' has no joint named '" + joint_name + "'");
    return it->second;
  }
  bool has_link(const std::string& link_name) const { return link_by_name_.count(link_name) != 0; }
  const Link& link(const std::string& link_name) const { return links_[link_index(link_name)]; }
  const Joint& joint(const std::string& joint_name) const { return joints_[joint_index(joint_name)]; }

 private:
  void index() {
    auto where = [&](const Joint& j) { return "joint '" + j.name + "' of robot '" + name_ + "'"; };
    if (links_.empty()) throw Error("robot '" + name_ + "' has no links");
    for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
      links_[i].parent_joint = -1;
      links_[i].child_joints.clear();
      if (!link_by_name_.emplace(links_[i].name, i).second)
        throw Error("robot '" + name_ + "' has two links named '" + links_[i].name + "'");
    }
    for (int i = 0; i < static_cast<int>(joints_.size()); ++i) {
      Joint& j = joints_[i];
      if (!joint_by_name_.emplace(j.name, i).second)
        throw Error("robot '" + name_ + "' has two joints named '" + j.name + "'");
      if (j.parent_link < 0 || j.parent_link >= static_cast<int>(links_.size()) || j.child_link < 0 ||
          j.child_link >= static_cast<int>(links_.size()))
        throw Error(where(j) + " refers to a link that does not exist");
      if (j.parent_link == j.child_link) throw Error(where(j) + " connects link '" + links_[j.child_link].name + "' to itself");
      Link& child = links_[j.child_link];
      if (child.parent_joint >= 0)
        throw Error("link '" + child.name + "' of robot '" + name_ + "' has two parent joints ('" +
                    joints_[child.parent_joint].name + "' and '" + j.name + "')");
      child.parent_joint = i;
      links_[j.parent_link].child_joints.push_back(i);
      if (!j.parent_T_joint.matrix().allFinite()) throw Error(where(j) + " has a non-finite origin");
      const Eigen::Matrix3d R = j.parent_T_joint.linear();
      if (!(R.transpose() * R).isIdentity(1e-9)) throw Error(where(j) + " has an origin that is not a rotation");
      if (j.type != JointType::fixed) {
        const double n = j.axis.norm();
        if (!std::isfinite(n) || n < 1e-12) throw Error(where(j) + " has a zero or non-finite axis");
        j.axis /= n;
      }
      JointLimits& l = j.limits;
      if (std::isnan(l.lower) || std::isnan(l.upper) || std::isnan(l.velocity) || std::isnan(l.effort))
        throw Error(where(j) + " has a limit that is not a number");
      if (j.type == JointType::revolute || j.type == JointType::prismatic) {
        if (!(l.lower <= l.upper))
          throw Error(where(j) + " has lower limit " + std::to_string(l.lower) + " above upper limit " +
                      std::to_string(l.upper));
      }
      if (j.type == JointType::continuous) {
        l.lower = -std::numeric_limits<double>::infinity();
        l.upper = std::numeric_limits<double>::infinity();
      }
      if (!(l.velocity > 0)) throw Error(where(j) + " has a velocity limit that is not positive");
      // Soft limits never widen the hard ones.
      l.soft_lower = std::isfinite(l.soft_lower) ? std::max(l.soft_lower, l.lower) : l.lower;
      l.soft_upper = std::isfinite(l.soft_upper) ? std::min(l.soft_upper, l.upper) : l.upper;
      if (l.soft_lower > l.soft_upper) throw Error(where(j) + " has soft limits that leave no range");
    }
    for (const Joint& j : joints_) {
      if (!j.mimic) continue;
      if (j.type == JointType::fixed) throw Error(where(j) + " is fixed but mimics another joint");
      const auto it = joint_by_name_.find(j.mimic->joint);
      if (it == joint_by_name_.end())
        throw Error(where(j) + " mimics joint '" + j.mimic->joint + "', which does not exist");
      const Joint& master = joints_[it->second];
      if (!master.is_actuated())
        throw Error(where(j) + " mimics joint '" + master.name + "', which is not an actuated joint");
      if (!std::isfinite(j.mimic->multiplier) || !std::isfinite(j.mimic->offset))
        throw Error(where(j) + " has a non-finite mimic multiplier or offset");
    }
    root_ = -1;
    for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
      if (links_[i].parent_joint >= 0) continue;
      if (root_ >= 0)
        throw Error("robot '" + name_ + "' has two root links ('" + links_[root_].name + "' and '" +
                    links_[i].name + "'): every link but one needs a parent joint");
      root_ = i;
    }
    if (root_ < 0) throw Error("robot '" + name_ + "' has no root link: its joints form a cycle");
    // With one root and one parent each, a cycle would leave links unreachable from the root.
    std::vector<int> stack{root_};
    std::size_t reached = 0;
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      ++reached;
      for (int c : links_[l].child_joints) stack.push_back(joints_[c].child_link);
    }
    if (reached != links_.size()) throw Error("robot '" + name_ + "' has joints that form a cycle");
  }

  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::unordered_map<std::string, int> link_by_name_;
  std::unordered_map<std::string, int> joint_by_name_;
  int root_ = -1;
};

}  // namespace tooluse::kinematics
