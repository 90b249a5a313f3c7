#pragma once
// A KDL tree built straight from urdfdom's parse, not from tooluse's RobotModel, so that a
// mistake in tooluse's conversion or chains cannot hide. Used by tests and benchmarks.
#include <kdl/chain.hpp>
#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include <stdexcept>
#include <string>

namespace oracle {

inline KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

inline void add_children(KDL::Tree& tree, const urdf::LinkConstSharedPtr& link) {
  for (const auto& child : link->child_links) {
    const auto& j = child->parent_joint;
    const KDL::Frame F = to_kdl(j->parent_to_joint_origin_transform);
    const KDL::Vector axis(j->axis.x, j->axis.y, j->axis.z);
    KDL::Joint joint(j->name + "_fixed", KDL::Joint::Fixed);
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS)
      joint = KDL::Joint(j->name, F.p, F.M * axis, KDL::Joint::RotAxis);
    else if (j->type == urdf::Joint::PRISMATIC)
      joint = KDL::Joint(j->name, F.p, F.M * axis, KDL::Joint::TransAxis);
    if (!tree.addSegment(KDL::Segment(child->name, joint, F), link->name)) throw std::runtime_error("KDL tree");
    add_children(tree, child);
  }
}

inline KDL::Chain chain_from_urdf(const std::string& urdf_text, const std::string& root, const std::string& tip) {
  const auto model = urdf::parseURDF(urdf_text);
  if (!model) throw std::runtime_error("oracle: URDF did not parse");
  KDL::Tree tree(model->getRoot()->name);
  add_children(tree, model->getRoot());
  KDL::Chain chain;
  if (!tree.getChain(root, tip, chain)) throw std::runtime_error("oracle: no chain " + root + " -> " + tip);
  return chain;
}

}  // namespace oracle
