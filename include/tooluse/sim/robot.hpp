#pragma once
// A robot in the simulated world: a RobotModel turned into a btMultiBody. Joints that are not
// active are locked at a position and, with the fixed joints, merged into their parent body, so
// the multibody has one link per active joint (fast: the skills' torso + arm is 8 links). Active
// joints have velocity motors with the joint's effort limit and limit constraints; mimic joints of
// active joints follow them through gear constraints. Links without inertia get a tiny mass.
// Inertias are diagonalised into principal axes, as Bullet needs.
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <filesystem>
#include <functional>
#include <map>

#include "tooluse/kinematics/robot_model.hpp"
#include "tooluse/sim/world.hpp"

namespace tooluse::sim {

struct RobotOptions {
  /// Joints driven by motors; empty: every actuated joint. Others are locked.
  std::vector<std::string> active_joints;
  /// Positions of locked joints (default: 0, moved inside the joint's limits).
  std::map<std::string, double> locked_positions;
  /// Start positions of active joints (default as for locked ones).
  std::map<std::string, double> initial_positions;
  Eigen::Isometry3d world_T_root = Eigen::Isometry3d::Identity();
  bool fixed_base = true;
  /// Collisions between links that are not parent and child. Off by default: simple shapes (and
  /// the convex hulls of meshes) of neighbouring links overlap at some joint angles.
  bool self_collision = false;
  /// The PR2 carries its arms' weight on passive counterbalance springs; its motors alone cannot.
  /// On: the weight of the robot's own links is cancelled each step (not that of held objects).
  bool gravity_compensation = true;
  double massless_link_mass = 1e-3;
  Surface surface{0.8};
  /// Loads the triangle mesh behind a <mesh> shape (file name as written in the URDF). Without
  /// it a mesh shape is an error that names the link.
  std::function<TriangleMesh(const std::string& filename)> load_mesh;
};

class Robot {
 public:
  Robot(World& world, const kinematics::RobotModel& model, RobotOptions options = {})
      : world_(&world), model_(&model), options_(std::move(options)) {
    choose_joints();
    group_links();
    build_multibody();
    if (options_.gravity_compensation) {
      btMultiBody* mb = mb_;
      const btVector3 g = to_bt(world.options().gravity);
      world.add_pre_step([mb, g] {
        if (!mb->hasFixedBase()) mb->addBaseForce(-g * mb->getBaseMass());
        for (int i = 0; i < mb->getNumLinks(); ++i) mb->addLinkForce(i, -g * mb->getLinkMass(i));
      });
    }
  }

  int dof() const { return static_cast<int>(active_.size()); }
  const std::vector<std::string>& joint_names() const { return active_names_; }
  btMultiBody* multibody() const { return mb_; }

  Eigen::VectorXd positions() const {
    Eigen::VectorXd q(dof());
    for (int i = 0; i < dof(); ++i) q[i] = mb_->getJointPos(active_[i].link);
    return q;
  }
  Eigen::VectorXd velocities() const {
    Eigen::VectorXd v(dof());
    for (int i = 0; i < dof(); ++i) v[i] = mb_->getJointVel(active_[i].link);
    return v;
  }
  /// Velocity targets for the motors, clamped to each joint's velocity limit (NaN → 0).
  void command_velocities(const Eigen::VectorXd& q_dot) {
    if (q_dot.size() != dof()) throw Error("robot velocity command has " + std::to_string(q_dot.size()) + " values for " + std::to_string(dof()) + " joints");
    for (int i = 0; i < dof(); ++i) {
      const double v = std::isfinite(q_dot[i]) ? std::clamp(q_dot[i], -active_[i].velocity_limit, active_[i].velocity_limit) : 0.0;
      active_[i].motor->setPositionTarget(0, 0);
      active_[i].motor->setVelocityTarget(v, 1.0);
    }
  }
  /// Motors servo to positions (holding a pose).
  void hold_positions(const Eigen::VectorXd& q, double kp = 0.2) {
    for (int i = 0; i < dof(); ++i) {
      active_[i].motor->setVelocityTarget(0, 1.0);
      active_[i].motor->setPositionTarget(q[i], kp);
    }
  }
  /// Teleports the joints (state reset), velocities zero.
  void set_positions(const Eigen::VectorXd& q) {
    for (int i = 0; i < dof(); ++i) {
      mb_->setJointPos(active_[i].link, q[i]);
      mb_->setJointVel(active_[i].link, 0);
    }
    sync_colliders();
  }

  /// World pose of any link (merged links included).
  Eigen::Isometry3d world_T_link(const std::string& link_name) const {
    const int l = model_->link_index(link_name);
    const Body& body = bodies_[body_of_link_[l]];
    const btTransform world_T_inertial = body.mb_link < 0 ? mb_->getBaseWorldTransform() : mb_->getLink(body.mb_link).m_cachedWorldTransform;
    return to_eigen(world_T_inertial) * body.body_T_inertial.inverse() * link_in_body_[l];
  }
  /// The collision objects of the robot, for contact queries.
  std::vector<const btCollisionObject*> colliders() const { return colliders_; }
  /// The collider of the body that carries `link_name`.
  const btCollisionObject* collider(const std::string& link_name) const {
    const Body& body = bodies_[body_of_link_[model_->link_index(link_name)]];
    return body.collider;
  }

  /// Holds `object` rigidly at its current pose relative to `link_name` (a grasp): contact forces
  /// on the object reach the arm. The object no longer collides with the body that holds it nor
  /// with that body's parent (the fingers and palm it sits in).
  btMultiBodyConstraint* attach(btRigidBody* object, const std::string& link_name, double max_impulse = 1e3) {
    const int l = model_->link_index(link_name);
    const Body& body = bodies_[body_of_link_[l]];
    const std::array<const Body*, 2> holders{&body, body.parent_body >= 0 ? &bodies_[body.parent_body] : nullptr};
    for (const Body* b : holders)
      if (b != nullptr && b->collider != nullptr) {
        object->setIgnoreCollisionCheck(b->collider, true);
        b->collider->setIgnoreCollisionCheck(object, true);
      }
    const btTransform world_T_inertial = body.mb_link < 0 ? mb_->getBaseWorldTransform() : mb_->getLink(body.mb_link).m_cachedWorldTransform;
    const btTransform inertial_T_object = world_T_inertial.inverse() * object->getWorldTransform();
    auto c = std::make_unique<btMultiBodyFixedConstraint>(mb_, body.mb_link, object, inertial_T_object.getOrigin(), btVector3(0, 0, 0),
                                                          inertial_T_object.getBasis(), btMatrix3x3::getIdentity());
    c->setMaxAppliedImpulse(max_impulse);
    return world_->add(std::move(c));
  }

 private:
  struct Member {
    int link;
    Eigen::Isometry3d body_T_link;
  };
  struct Body {
    int root_link = -1;
    int parent_body = -1;
    int joint = -1;  ///< the active joint between the parent body and this one
    std::vector<Member> members;
    double mass = 0;
    Eigen::Vector3d inertia_diagonal = Eigen::Vector3d::Zero();
    Eigen::Isometry3d body_T_inertial = Eigen::Isometry3d::Identity();
    int mb_link = -1;  ///< -1: the base
    btCollisionObject* collider = nullptr;
  };
  struct Active {
    int joint;
    int link;  ///< multibody link index
    double velocity_limit;
    btMultiBodyJointMotor* motor = nullptr;
  };

  static double clamp_into(const kinematics::Joint& j, double v) {
    if (j.limits.has_position_limits()) return std::clamp(v, j.limits.lower, j.limits.upper);
    return v;
  }

  void choose_joints() {
    const auto& joints = model_->joints();
    is_active_.assign(joints.size(), false);
    if (options_.active_joints.empty()) {
      for (std::size_t j = 0; j < joints.size(); ++j) is_active_[j] = joints[j].is_actuated();
    } else {
      for (const std::string& name : options_.active_joints) {
        const int j = model_->joint_index(name);
        if (!joints[j].is_actuated())
          throw Error("joint '" + name + "' cannot be active in the simulation: it is " +
                      (joints[j].mimic ? std::string("a mimic joint") : std::string(kinematics::to_string(joints[j].type))));
        is_active_[j] = true;
      }
    }
    for (const auto& [name, v] : options_.locked_positions) {
      if (!std::isfinite(v)) throw Error("locked position of joint '" + name + "' is not finite");
      if (is_active_[model_->joint_index(name)]) throw Error("joint '" + name + "' is both active and locked");
    }
    for (const auto& [name, v] : options_.initial_positions) {
      if (!std::isfinite(v)) throw Error("initial position of joint '" + name + "' is not finite");
      if (!is_active_[model_->joint_index(name)]) throw Error("joint '" + name + "' has an initial position but is not active");
    }
    // mimic joints follow their master: moving (gear) if it is active, locked otherwise
    is_follower_.assign(joints.size(), false);
    for (std::size_t j = 0; j < joints.size(); ++j)
      if (joints[j].mimic && is_active_[model_->joint_index(joints[j].mimic->joint)]) is_follower_[j] = true;
  }

  double position_of(int j) const {
    const kinematics::Joint& joint = model_->joints()[j];
    if (joint.type == kinematics::JointType::fixed) return 0;
    if (joint.mimic) {
      const int m = model_->joint_index(joint.mimic->joint);
      return joint.mimic->multiplier * position_of(m) + joint.mimic->offset;
    }
    const auto& map = is_active_[j] ? options_.initial_positions : options_.locked_positions;
    const auto it = map.find(joint.name);
    return clamp_into(joint, it != map.end() ? it->second : 0.0);
  }

  static Eigen::Isometry3d motion(const kinematics::Joint& j, double q) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (j.type == kinematics::JointType::prismatic) T.translation() = j.axis * q;
    else if (j.type != kinematics::JointType::fixed) T.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
    return T;
  }

  void group_links() {
    const auto& links = model_->links();
    const auto& joints = model_->joints();
    body_of_link_.assign(links.size(), -1);
    link_in_body_.assign(links.size(), Eigen::Isometry3d::Identity());
    std::vector<int> stack{model_->root_link()};
    Body root;
    root.root_link = model_->root_link();
    bodies_.push_back(root);
    bodies_[0].members.push_back({model_->root_link(), Eigen::Isometry3d::Identity()});
    body_of_link_[model_->root_link()] = 0;
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      for (int c : links[l].child_joints) {
        const kinematics::Joint& j = joints[c];
        const int child = j.child_link;
        if (is_active_[c] || is_follower_[c]) {
          Body b;
          b.root_link = child;
          b.parent_body = body_of_link_[l];
          b.joint = c;
          b.members.push_back({child, Eigen::Isometry3d::Identity()});
          body_of_link_[child] = static_cast<int>(bodies_.size());
          bodies_.push_back(b);
        } else {
          const int body = body_of_link_[l];
          link_in_body_[child] = link_in_body_[l] * j.parent_T_joint * motion(j, position_of(c));
          bodies_[body].members.push_back({child, link_in_body_[child]});
          body_of_link_[child] = body;
        }
        stack.push_back(child);
      }
    }
    for (Body& b : bodies_) mass_properties(b);
  }

  void mass_properties(Body& b) const {
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (const Member& m : b.members) {
      const auto& in = model_->links()[m.link].inertial;
      if (!in || in->mass <= 0) continue;
      mass += in->mass;
      com += in->mass * (m.body_T_link * in->link_T_com).translation();
    }
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    if (mass > 0) {
      com /= mass;
      for (const Member& m : b.members) {
        const auto& in = model_->links()[m.link].inertial;
        if (!in || in->mass <= 0) continue;
        const Eigen::Isometry3d body_T_com = m.body_T_link * in->link_T_com;
        const Eigen::Matrix3d R = body_T_com.linear();
        const Eigen::Vector3d d = body_T_com.translation() - com;
        I += R * in->inertia * R.transpose() + in->mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
    } else {
      mass = options_.massless_link_mass;
      I = Eigen::Matrix3d::Identity() * mass * 1e-4;  // a 1 cm-ish point mass
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
    Eigen::Matrix3d V = eig.eigenvectors();
    if (V.determinant() < 0) V.col(2) = -V.col(2);
    b.mass = mass;
    b.inertia_diagonal = eig.eigenvalues().cwiseMax(mass * 1e-6);  // never singular
    b.body_T_inertial.linear() = V;
    b.body_T_inertial.translation() = com;
  }

  std::unique_ptr<btCollisionShape> link_shape(const kinematics::Shape& s, const std::string& link) const {
    switch (s.type) {
      case kinematics::ShapeType::box: return std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(s.size / 2)));
      case kinematics::ShapeType::cylinder:
        return std::make_unique<btCylinderShapeZ>(btVector3(s.size.x(), s.size.y(), s.size.z() / 2));
      case kinematics::ShapeType::sphere: return std::make_unique<btSphereShape>(s.size.x());
      case kinematics::ShapeType::mesh: {
        if (!options_.load_mesh)
          throw Error("link '" + link + "' has a mesh shape ('" + s.mesh_filename + "') and no mesh loader was given");
        TriangleMesh mesh = options_.load_mesh(s.mesh_filename);
        mesh.vertices = s.mesh_scale.asDiagonal() * mesh.vertices;
        return World::convex_hull_shape(mesh, "link '" + link + "' (" + s.mesh_filename + ")");
      }
    }
    throw Error("link '" + link + "' has an unknown shape type");
  }

  void build_multibody() {
    const auto& joints = model_->joints();
    const int links = static_cast<int>(bodies_.size()) - 1;
    const Body& base = bodies_[0];
    auto mb = std::make_unique<btMultiBody>(links, options_.fixed_base ? 0.0 : base.mass, to_bt(base.inertia_diagonal),
                                            options_.fixed_base, false);
    mb->setBaseWorldTransform(to_bt(options_.world_T_root * base.body_T_inertial));
    // bodies are in tree order (parents first): multibody link i is body i + 1
    for (int i = 1; i <= links; ++i) {
      Body& b = bodies_[i];
      b.mb_link = i - 1;
      const Body& parent = bodies_[b.parent_body];
      const kinematics::Joint& j = joints[b.joint];
      const Eigen::Isometry3d parent_T_joint = link_in_body_[j.parent_link] * j.parent_T_joint;
      const btTransform offset_a = to_bt(parent.body_T_inertial.inverse() * parent_T_joint);
      const btTransform offset_b = to_bt(b.body_T_inertial.inverse());
      const btQuaternion parent_to_this = offset_b.getRotation() * offset_a.inverse().getRotation();
      const btVector3 axis = quatRotate(offset_b.getRotation(), to_bt(j.axis));
      if (j.type == kinematics::JointType::prismatic)
        mb->setupPrismatic(b.mb_link, b.mass, to_bt(b.inertia_diagonal), parent.mb_link, parent_to_this, axis,
                           offset_a.getOrigin(), -offset_b.getOrigin(), true);
      else
        mb->setupRevolute(b.mb_link, b.mass, to_bt(b.inertia_diagonal), parent.mb_link, parent_to_this, axis,
                          offset_a.getOrigin(), -offset_b.getOrigin(), true);
    }
    mb->finalizeMultiDof();
    mb->setHasSelfCollision(options_.self_collision);
    mb->setLinearDamping(0.0);
    mb->setAngularDamping(0.0);
    mb_ = world_->own(std::move(mb));
    add_colliders();
    add_motors();
    sync_colliders();
  }

  /// Each body's collision shapes as one compound; a fixed base is static and meets nothing static.
  void add_colliders() {
    for (Body& b : bodies_) {
      auto compound = std::make_unique<btCompoundShape>();
      for (const Member& m : b.members)
        for (const kinematics::Shape& s : model_->links()[m.link].collisions) {
          btCollisionShape* child = world_->own(link_shape(s, model_->links()[m.link].name));
          compound->addChildShape(to_bt(b.body_T_inertial.inverse() * m.body_T_link * s.link_T_shape), child);
        }
      if (compound->getNumChildShapes() == 0) continue;
      btCollisionShape* shape = world_->own(std::move(compound));
      auto collider = std::make_unique<btMultiBodyLinkCollider>(mb_, b.mb_link);
      collider->setCollisionShape(shape);
      collider->setFriction(options_.surface.friction);
      collider->setRestitution(options_.surface.restitution);
      const bool is_static = b.mb_link < 0 && options_.fixed_base;
      collider->setCollisionFlags(is_static ? btCollisionObject::CF_STATIC_OBJECT : 0);
      const int group = is_static ? int(btBroadphaseProxy::StaticFilter) : int(btBroadphaseProxy::DefaultFilter);
      const int mask = is_static ? int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter) : int(btBroadphaseProxy::AllFilter);
      btMultiBodyLinkCollider* c = world_->own(std::move(collider), group, mask);
      if (b.mb_link < 0) mb_->setBaseCollider(c);
      else mb_->getLink(b.mb_link).m_collider = c;
      b.collider = c;
      colliders_.push_back(c);
    }
  }

  /// A motor and the position limits for each driven joint; a mimic joint follows its master
  /// through a gear constraint.
  void add_motors() {
    const auto& joints = model_->joints();
    const double dt = world_->dt();
    for (std::size_t i = 1; i < bodies_.size(); ++i) {
      const Body& b = bodies_[i];
      const kinematics::Joint& j = joints[b.joint];
      mb_->setJointPos(b.mb_link, position_of(b.joint));
      if (is_follower_[b.joint]) {
        const int master_body = body_of_link_[joints[model_->joint_index(j.mimic->joint)].child_link];
        auto gear = std::make_unique<btMultiBodyGearConstraint>(mb_, b.mb_link, mb_, bodies_[master_body].mb_link, btVector3(0, 0, 0),
                                                                btVector3(0, 0, 0), btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
        gear->setGearRatio(-j.mimic->multiplier);  // q̇_mimic − multiplier · q̇_master = 0
        gear->setRelativePositionTarget(j.mimic->offset);
        gear->setErp(0.2);
        gear->setMaxAppliedImpulse(std::isfinite(j.limits.effort) ? j.limits.effort * dt * 10 : 1e3);
        world_->add(std::move(gear));
        continue;
      }
      Active a;
      a.joint = b.joint;
      a.link = b.mb_link;
      a.velocity_limit = j.limits.velocity;
      const double impulse = (std::isfinite(j.limits.effort) ? j.limits.effort : 1e4) * dt;
      auto motor = std::make_unique<btMultiBodyJointMotor>(mb_, b.mb_link, 0, 0.0, impulse);
      a.motor = static_cast<btMultiBodyJointMotor*>(world_->add(std::move(motor)));
      if (j.limits.has_position_limits())
        world_->add(std::make_unique<btMultiBodyJointLimitConstraint>(mb_, b.mb_link, j.limits.lower, j.limits.upper));
      active_.push_back(a);
      active_names_.push_back(j.name);
    }
  }


  void sync_colliders() {
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    mb_->forwardKinematics(world_to_local, local_origin);
    mb_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  }

  World* world_;
  const kinematics::RobotModel* model_;
  RobotOptions options_;
  std::vector<bool> is_active_, is_follower_;
  std::vector<Body> bodies_;
  std::vector<int> body_of_link_;
  std::vector<Eigen::Isometry3d> link_in_body_;
  btMultiBody* mb_ = nullptr;
  std::vector<Active> active_;
  std::vector<std::string> active_names_;
  std::vector<const btCollisionObject*> colliders_;
};

}  // namespace tooluse::sim
