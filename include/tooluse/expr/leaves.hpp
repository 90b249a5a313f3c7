#pragma once
// Leaves of constraint expressions: joint values, constants, run-time parameters, and frames,
// points and directions of links on the chain (read from the workspace's forward kinematics).
#include <cmath>

#include "tooluse/expr/core.hpp"
#include "tooluse/geometry/frames.hpp"

namespace tooluse::expr {

namespace detail {
inline void check_parameter(const Parameters::Slot& slot, const Parameters* parameters, const char* what) {
  if (parameters == nullptr) throw Error(std::string(what) + " parameter used, but the workspace has no parameters");
  if (slot.offset < 0 || slot.offset + slot.size > parameters->size())
    throw Error(std::string(what) + " parameter refers to a slot outside its parameter set");
}
}  // namespace detail

/// A constant M-vector (M = 1: a number, M = 3: a point or direction).
template <int M>
struct Constant {
  using kind = expr::kind::vector;
  static constexpr int rows = M;
  Eigen::Matrix<double, M, 1> constant;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    Value<context_scalar<Ctx>, M, context_dof<Ctx>> v;
    v.value = constant.template cast<context_scalar<Ctx>>();
    v.J_value_q.setZero(M, ctx.workspace().dof());
    return v;
  }
  void check(const kinematics::Chain&, const Parameters*) const {}
};

inline Constant<1> constant(double value) { return {Eigen::Matrix<double, 1, 1>(value)}; }
inline Constant<3> constant(const Eigen::Vector3d& value) { return {value}; }

/// The value of chain variable `index`.
struct JointValue {
  using kind = expr::kind::vector;
  static constexpr int rows = 1;
  int index = 0;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    Value<context_scalar<Ctx>, 1, context_dof<Ctx>> v;
    v.value[0] = ctx.workspace().q()[index];
    v.J_value_q.setZero(1, ctx.workspace().dof());
    v.J_value_q(0, index) = context_scalar<Ctx>(1);
    return v;
  }
  void check(const kinematics::Chain& chain, const Parameters*) const {
    if (index < 0 || index >= chain.dof())
      throw Error("joint_value(" + std::to_string(index) + ") on a chain with " + std::to_string(chain.dof()) + " variables");
  }
};
inline JointValue joint_value(const kinematics::Chain& chain, const std::string& joint_name) {
  return {chain.variable_index(joint_name)};
}

/// A scalar or 3-vector run-time parameter (a feature bound at run time).
template <int M>
struct Parameter {
  using kind = expr::kind::vector;
  static constexpr int rows = M;
  Parameters::Slot slot;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    Value<context_scalar<Ctx>, M, context_dof<Ctx>> v;
    for (int i = 0; i < M; ++i) v.value[i] = context_scalar<Ctx>(ctx.workspace().parameter(slot.offset + i));
    v.J_value_q.setZero(M, ctx.workspace().dof());
    return v;
  }
  void check(const kinematics::Chain&, const Parameters* p) const { detail::check_parameter(slot, p, "a vector or scalar"); }
};
inline Parameter<1> parameter(const Parameters::ScalarSlot& slot) { return {slot}; }
inline Parameter<3> parameter(const Parameters::VectorSlot& slot) { return {slot}; }

/// A rotation read from the parameters (a goal orientation from perception).
struct RotationParameter {
  using kind = expr::kind::rotation;
  static constexpr int rows = 3;
  Parameters::Slot slot;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using S = context_scalar<Ctx>;
    RotationValue<S, context_dof<Ctx>> v;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) v.value(r, c) = S(ctx.workspace().parameter(slot.offset + 3 * c + r));
    v.J_omega_q.setZero(3, ctx.workspace().dof());
    return v;
  }
  void check(const kinematics::Chain&, const Parameters* p) const { detail::check_parameter(slot, p, "a rotation"); }
};
inline RotationParameter parameter(const Parameters::RotationSlot& slot) { return {slot}; }

/// A constant rotation.
struct ConstantRotation {
  using kind = expr::kind::rotation;
  static constexpr int rows = 3;
  Eigen::Matrix3d rotation;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    RotationValue<context_scalar<Ctx>, context_dof<Ctx>> v;
    v.value = rotation.cast<context_scalar<Ctx>>();
    v.J_omega_q.setZero(3, ctx.workspace().dof());
    return v;
  }
  void check(const kinematics::Chain&, const Parameters*) const {}
};
inline ConstantRotation constant_rotation(const Eigen::Matrix3d& R) {
  if (!(R.transpose() * R).isIdentity(1e-9) || R.determinant() < 0)
    throw Error("constant_rotation() given a matrix that is not a rotation");
  return {R};
}

namespace detail {
/// What a link leaf needs: which segment it moves with, and where it sits on it.
struct LinkAnchor {
  const kinematics::Chain* chain = nullptr;
  std::string link_name;
  int segment = -1;
  Eigen::Isometry3d segment_T_link = Eigen::Isometry3d::Identity();

  static LinkAnchor on(const kinematics::Chain& chain, const std::string& link, const Eigen::Isometry3d& link_T_x) {
    const kinematics::ChainFrame& f = chain.frame(link);
    return {&chain, link, f.segment, f.segment_T_link * link_T_x};
  }
  void check(const kinematics::Chain& c) const {
    if (&c != chain)
      throw Error("an expression on link '" + link_name + "' was built for another chain than the one it is evaluated with");
  }
  template <class Ctx>
  kinematics::FramePose<context_scalar<Ctx>> pose(const Ctx& ctx) const {
    return kinematics::link_pose(segment, segment_T_link, ctx.workspace().fk());
  }
};
}  // namespace detail

/// world_T_link: the pose of a link (times a fixed offset) and its twist Jacobian.
struct LinkFrame {
  using kind = expr::kind::frame;
  static constexpr int rows = 6;
  detail::LinkAnchor anchor;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using S = context_scalar<Ctx>;
    FrameValue<S, context_dof<Ctx>> v;
    const auto pose = anchor.pose(ctx);
    v.world_R = pose.world_R;
    v.world_p = pose.world_p;
    v.J_twist_q.setZero(6, ctx.workspace().dof());
    kinematics::point_jacobian(ctx.workspace().chain(), ctx.workspace().fk(), anchor.segment, v.world_p, v.J_twist_q);
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters*) const { anchor.check(c); }
};
inline LinkFrame world_T_link(const kinematics::Chain& chain, const std::string& link,
                              const Eigen::Isometry3d& link_T_frame = Eigen::Isometry3d::Identity()) {
  return {detail::LinkAnchor::on(chain, link, link_T_frame)};
}

/// world_p: a point fixed in a link, in the chain's root frame.
struct LinkPoint {
  using kind = expr::kind::vector;
  static constexpr int rows = 3;
  detail::LinkAnchor anchor;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using S = context_scalar<Ctx>;
    Value<S, 3, context_dof<Ctx>> v;
    v.value = anchor.pose(ctx).world_p;
    const auto& ws = ctx.workspace();
    v.J_value_q.resize(3, ws.dof());
    kinematics::linear_jacobian(ws.chain(), ws.fk(), anchor.segment, v.value, v.J_value_q);
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters*) const { anchor.check(c); }
};
inline LinkPoint world_p(const kinematics::Chain& chain, const std::string& link,
                         const Eigen::Vector3d& link_p = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = link_p;
  return {detail::LinkAnchor::on(chain, link, T)};
}

/// A direction fixed in a link (an axis of the tool), in the chain's root frame.
struct LinkDirection {
  using kind = expr::kind::vector;
  static constexpr int rows = 3;
  detail::LinkAnchor anchor;  ///< segment_T_link's x axis is the direction
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using S = context_scalar<Ctx>;
    Value<S, 3, context_dof<Ctx>> v;
    v.value = anchor.pose(ctx).world_R.col(0);
    const auto& ws = ctx.workspace();
    v.J_value_q.setZero(3, ws.dof());
    const auto& segments = ws.chain().segments();
    for (int k = 0; k <= anchor.segment; ++k)
      if (!segments[k].prismatic) v.J_value_q.col(segments[k].variable) += ws.fk().world_axis[k].cross(v.value);
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters*) const { anchor.check(c); }
};
inline LinkDirection world_direction(const kinematics::Chain& chain, const std::string& link,
                                     const Eigen::Vector3d& link_direction) {
  const double n = link_direction.norm();
  if (!std::isfinite(n) || n < 1e-12) throw Error("world_direction() on link '" + link + "' given a zero or non-finite direction");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d x = link_direction / n;
  // any rotation whose x axis is the direction (Eigen's FromTwoVectors would instantiate an SVD
  // in every file that includes this, 2.5 s of compiling each)
  T.linear() = rotation_from_axes(0, x, 1, Eigen::Vector3d::UnitY());
  return {detail::LinkAnchor::on(chain, link, T)};
}

/// The orientation of a link (times a fixed rotation) and its angular-velocity Jacobian.
struct LinkRotation {
  using kind = expr::kind::rotation;
  static constexpr int rows = 3;
  detail::LinkAnchor anchor;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using S = context_scalar<Ctx>;
    RotationValue<S, context_dof<Ctx>> v;
    v.value = anchor.pose(ctx).world_R;
    const auto& ws = ctx.workspace();
    v.J_omega_q.resize(3, ws.dof());
    kinematics::angular_jacobian(ws.chain(), ws.fk(), anchor.segment, v.J_omega_q);
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters*) const { anchor.check(c); }
};
inline LinkRotation world_R_link(const kinematics::Chain& chain, const std::string& link,
                                 const Eigen::Matrix3d& link_R_frame = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = link_R_frame;
  return {detail::LinkAnchor::on(chain, link, T)};
}

}  // namespace tooluse::expr
