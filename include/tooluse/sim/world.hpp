#pragma once
// The simulated world: Bullet (double precision) with multibody support, gravity, a table, rigid
// bodies from primitives and meshes, breakable constraints, contact queries. Stepping is fixed
// and single-threaded: the same calls in the same order give bit-identical states.
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/mesh.hpp"
#include "tooluse/sim/material_options.hpp"

namespace tooluse::sim {

template <class Derived>
  requires(Derived::RowsAtCompileTime == 3 && Derived::ColsAtCompileTime == 1)
btVector3 to_bt(const Eigen::MatrixBase<Derived>& v) {
  return {v.x(), v.y(), v.z()};
}
inline Eigen::Vector3d to_eigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
inline btMatrix3x3 to_bt_basis(const Eigen::Matrix3d& R) {
  return {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
}
inline btTransform to_bt(const Eigen::Isometry3d& T) {
  return btTransform(to_bt_basis(Eigen::Matrix3d(T.linear())), to_bt(T.translation()));
}
inline Eigen::Isometry3d to_eigen(const btTransform& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = T.getBasis()[r][c];
  out.translation() = to_eigen(T.getOrigin());
  return out;
}
/// An object's axis-aligned bounding box in the world, as Bullet's broadphase sees it.
inline Eigen::AlignedBox3d bounding_box(const btCollisionObject* object) {
  btVector3 lo, hi;
  object->getCollisionShape()->getAabb(object->getWorldTransform(), lo, hi);
  return {to_eigen(lo), to_eigen(hi)};
}
/// Appends the world boxes of an object's pieces to `boxes`: one per child of a compound (a long
/// tool's box would take in everything around its head), else its bounding box. Appending lets a
/// caller reuse one vector every step.
inline void append_piece_boxes(const btCollisionObject* object, std::vector<Eigen::AlignedBox3d>& boxes) {
  const auto* compound = dynamic_cast<const btCompoundShape*>(object->getCollisionShape());
  if (compound == nullptr) {
    boxes.push_back(bounding_box(object));
    return;
  }
  for (int i = 0; i < compound->getNumChildShapes(); ++i) {
    btVector3 lo, hi;
    compound->getChildShape(i)->getAabb(object->getWorldTransform() * compound->getChildTransform(i), lo, hi);
    boxes.emplace_back(to_eigen(lo), to_eigen(hi));
  }
}

struct WorldOptions {
  /// s per physics step. 500 Hz keeps the materials stable (1 g butter, 8 mm grains) and a scrape
  /// episode 2.5× faster than 1 kHz (fewer steps, and fewer solver rows per contact per second).
  double physics_dt = 2e-3;
  Eigen::Vector3d gravity{0, 0, -9.81};
  bool table = true;
  Eigen::Vector3d table_size{1.0, 1.6, 0.05};  ///< a slab
  Eigen::Vector3d table_top_centre{0.95, 0, 0.72};  ///< front edge 0.45 m ahead of a robot at the origin
  double table_friction = 0.6;
  int solver_iterations = PhysicsOptions{}.solver_iterations;
  /// Collision margin of convex shapes. Bullet's default (4 cm) inflates every bounding box and
  /// makes shapes near a container's triangles cost many tests; 2 mm keeps contacts crisp.
  double collision_margin = 0.002;
  /// Bullet's contact-breaking threshold, m (its default 0.02): contacts are kept this far apart
  /// and every moving body's broadphase box is grown by it. Bullet keeps it for the whole
  /// process: a World sets it when it is built. The butter needs Bullet's 2 cm (at 5 mm, 168 of
  /// 180 held-out scrapes against 175); grains and the block do not (docs/sim.md).
  double contact_breaking_threshold = 0.02;
  /// How far the broadphase's tree fattens a moving body's box (Bullet's gDbvtMargin, its default
  /// 5 cm), so that it need not update the tree each step. Two bodies pair while their fat boxes
  /// overlap, and a pair, once made, stays until one of them leaves its fat box: at 5 cm every
  /// 8 mm grain of a resting pile stays paired with the grains 10 cm around it. Process-wide,
  /// like the threshold.
  double broadphase_margin = 0.002;
};

/// Surface properties of a body.
struct Surface {
  double friction = 0.5;
  double rolling_friction = 0.0;
  double restitution = 0.0;
};

class World {
 public:
  explicit World(WorldOptions options = {}) : options_(options) {
    if (!(options_.physics_dt > 0) || options_.physics_dt > 0.05) throw Error("physics time step must be in (0, 0.05] s");
    if (!options_.gravity.allFinite()) throw Error("gravity must be finite");
    if (!(options_.contact_breaking_threshold > 0) || options_.contact_breaking_threshold > 0.1)
      throw Error("the contact-breaking threshold must be in (0, 0.1] m");
    if (!(options_.broadphase_margin > 0) || options_.broadphase_margin > 0.5)
      throw Error("the broadphase margin must be in (0, 0.5] m");
    gContactBreakingThreshold = options_.contact_breaking_threshold;
    gDbvtMargin = options_.broadphase_margin;
    configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(configuration_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btMultiBodyConstraintSolver>();
    world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                        configuration_.get());
    world_->setGravity(to_bt(options_.gravity));
    world_->getSolverInfo().m_numIterations = options_.solver_iterations;
    if (options_.table) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = options_.table_top_centre - Eigen::Vector3d(0, 0, options_.table_size.z() / 2);
      table_ = add_box("table", options_.table_size / 2, 0.0, T, {options_.table_friction});
    }
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  ~World() {
    // Bullet objects refer to each other: remove everything from the world before freeing.
    for (auto it = constraints_.rbegin(); it != constraints_.rend(); ++it) world_->removeConstraint(it->get());
    for (auto it = multibody_constraints_.rbegin(); it != multibody_constraints_.rend(); ++it)
      world_->removeMultiBodyConstraint(it->get());
    for (auto it = bodies_.rbegin(); it != bodies_.rend(); ++it) world_->removeRigidBody(it->get());
    for (auto it = link_colliders_.rbegin(); it != link_colliders_.rend(); ++it) world_->removeCollisionObject(it->get());
    for (auto it = multibodies_.rbegin(); it != multibodies_.rend(); ++it) world_->removeMultiBody(it->get());
  }

  btMultiBodyDynamicsWorld& bullet() { return *world_; }
  const WorldOptions& options() const { return options_; }
  double time() const { return time_; }
  double dt() const { return options_.physics_dt; }
  btRigidBody* table() const { return table_; }

  /// One fixed physics step (the pre-step hooks first: motors' feed-forward, gravity compensation).
  void step() {
    for (const auto& hook : pre_step_) hook();
    world_->stepSimulation(options_.physics_dt, 0, options_.physics_dt);
    time_ += options_.physics_dt;
  }
  void step(int count) {
    for (int i = 0; i < count; ++i) step();
  }
  /// Steps for `seconds` of simulated time (rounded to whole steps).
  void run_for(double seconds) { step(static_cast<int>(std::lround(seconds / options_.physics_dt))); }

  /// The name a body was added under ("" for objects that are not the world's bodies).
  const std::string& body_name(const btCollisionObject* object) const {
    static const std::string none;
    for (std::size_t i = 0; i < bodies_.size(); ++i)
      if (bodies_[i].get() == object) return names_[i];
    return none;
  }

  /// Called before every physics step, in the order added.
  void add_pre_step(std::function<void()> hook) { pre_step_.push_back(std::move(hook)); }

  // -- bodies ---------------------------------------------------------------------------------
  /// mass 0: static.
  btRigidBody* add_box(const std::string& name, const Eigen::Vector3d& half_extents, double mass,
                       const Eigen::Isometry3d& world_T_body, Surface surface = {}) {
    if (!half_extents.allFinite() || (half_extents.array() <= 0).any()) throw Error("box '" + name + "' needs positive half extents");
    return add_body(name, own(std::make_unique<btBoxShape>(to_bt(half_extents))), mass, world_T_body, surface);
  }
  btRigidBody* add_sphere(const std::string& name, double radius, double mass, const Eigen::Isometry3d& world_T_body,
                          Surface surface = {}) {
    if (!(radius > 0) || !std::isfinite(radius)) throw Error("sphere '" + name + "' needs a positive radius");
    return add_body(name, own(std::make_unique<btSphereShape>(radius)), mass, world_T_body, surface);
  }
  /// A dynamic body shaped as the convex hull of a mesh (tools, material lumps). The mesh is in
  /// the body's frame; mass from `density` (kg/m³) and the hull's volume when mass is 0.
  btRigidBody* add_convex_hull(const std::string& name, const TriangleMesh& mesh, double mass,
                               const Eigen::Isometry3d& world_T_body, Surface surface = {}) {
    return add_body(name, own(convex_hull_shape(mesh, name)), mass, world_T_body, surface);
  }
  /// A dynamic body from a closed mesh of uniform density (kg/m³): mass, centre and inertia from
  /// the mesh itself, collision by its convex hull. The body's frame is the mesh's frame; Bullet
  /// needs it at the centre of mass, so the shape is offset inside a compound.
  btRigidBody* add_mesh_body(const std::string& name, const TriangleMesh& mesh, double density,
                             const Eigen::Isometry3d& world_T_mesh, Surface surface = {}) {
    check_mesh(mesh, name);
    const MassProperties m = mass_properties(mesh, density);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.inertia);
    Eigen::Matrix3d V = eig.eigenvectors();
    if (V.determinant() < 0) V.col(2) = -V.col(2);
    Eigen::Isometry3d mesh_T_principal = Eigen::Isometry3d::Identity();
    mesh_T_principal.linear() = V;
    mesh_T_principal.translation() = m.centre;
    auto compound = std::make_unique<btCompoundShape>(false, 1);
    compound->addChildShape(to_bt(mesh_T_principal.inverse()), own(convex_hull_shape(mesh, name)));
    btRigidBody* body = add_body(name, own(std::move(compound)), m.mass, world_T_mesh * mesh_T_principal, surface);
    body->setMassProps(m.mass, to_bt(Eigen::Vector3d(eig.eigenvalues().cwiseMax(1e-12))));
    body->updateInertiaTensor();
    return body;
  }
  /// A static concave body (containers): the mesh's triangles, cavity kept open.
  btRigidBody* add_static_mesh(const std::string& name, const TriangleMesh& mesh, const Eigen::Isometry3d& world_T_body,
                               Surface surface = {}) {
    check_mesh(mesh, name);
    auto triangles = std::make_unique<btTriangleMesh>(true, false);
    for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
      triangles->addTriangle(to_bt(mesh.vertices.col(mesh.faces(0, f))), to_bt(mesh.vertices.col(mesh.faces(1, f))),
                             to_bt(mesh.vertices.col(mesh.faces(2, f))), false);
    auto shape = std::make_unique<btBvhTriangleMeshShape>(triangles.get(), true);
    triangle_meshes_.push_back(std::move(triangles));
    return add_body(name, own(std::move(shape)), 0.0, world_T_body, surface);
  }
  /// A static body made of convex pieces (vertex sets in the body's frame): a concave container
  /// as a convex decomposition, much cheaper to collide with than its triangles.
  btRigidBody* add_static_compound(const std::string& name, const std::vector<Points3>& pieces,
                                   const Eigen::Isometry3d& world_T_body, Surface surface = {}) {
    return add_compound(name, pieces, 0.0, world_T_body, surface);
  }
  /// A body made of convex pieces (a tool as compound hulls, one per part); mass 0: static.
  /// The body's frame is the pieces' frame (inertia from the pieces' bounding box, Bullet's way).
  btRigidBody* add_compound(const std::string& name, const std::vector<Points3>& pieces, double mass,
                            const Eigen::Isometry3d& world_T_body, Surface surface = {}) {
    if (pieces.empty()) throw Error("compound '" + name + "' has no pieces");
    auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(pieces.size()));
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      TriangleMesh piece;
      piece.vertices = pieces[i];
      piece.faces = Eigen::Matrix3Xi::Zero(3, 1);  // a hull needs only the vertices
      btCollisionShape* hull = own(convex_hull_shape(piece, name + " piece " + std::to_string(i)));
      compound->addChildShape(btTransform::getIdentity(), hull);
    }
    return add_body(name, own(std::move(compound)), mass, world_T_body, surface);
  }
  /// Any shape the caller made; the world keeps it alive.
  btRigidBody* add_shape(const std::string& name, std::unique_ptr<btCollisionShape> shape, double mass,
                         const Eigen::Isometry3d& world_T_body, Surface surface = {}) {
    return add_body(name, own(std::move(shape)), mass, world_T_body, surface);
  }

  /// The convex hull of a mesh as a shape (checked: non-empty, finite, not flat to a point).
  static std::unique_ptr<btConvexHullShape> convex_hull_shape(const TriangleMesh& mesh, const std::string& name) {
    check_mesh(mesh, name);
    auto hull = std::make_unique<btConvexHullShape>();
    for (Eigen::Index v = 0; v < mesh.vertices.cols(); ++v) hull->addPoint(to_bt(mesh.vertices.col(v)), false);
    hull->recalcLocalAabb();
    hull->optimizeConvexHull();
    return hull;
  }

  // -- constraints ------------------------------------------------------------------------------
  /// Glues b to a at their current relative pose; breaks when one step's impulse exceeds
  /// `breaking_impulse` (N·s; infinity: never).
  btTypedConstraint* glue(btRigidBody* a, btRigidBody* b, double breaking_impulse = std::numeric_limits<double>::infinity()) {
    const btTransform a_T_b = a->getWorldTransform().inverse() * b->getWorldTransform();
    auto c = std::make_unique<btFixedConstraint>(*a, *b, a_T_b, btTransform::getIdentity());
    c->setBreakingImpulseThreshold(std::isfinite(breaking_impulse) ? breaking_impulse : SIMD_INFINITY);
    world_->addConstraint(c.get(), true);
    constraints_.push_back(std::move(c));
    return constraints_.back().get();
  }
  btMultiBodyConstraint* add(std::unique_ptr<btMultiBodyConstraint> c) {
    world_->addMultiBodyConstraint(c.get());
    multibody_constraints_.push_back(std::move(c));
    return multibody_constraints_.back().get();
  }

  // -- contacts ---------------------------------------------------------------------------------
  /// Whether any object of `a` touches (within `margin`) any object of `b` after the last step.
  bool touching(const std::vector<const btCollisionObject*>& a, const std::vector<const btCollisionObject*>& b,
                double margin = 0.001) const {
    auto in = [](const std::vector<const btCollisionObject*>& set, const btCollisionObject* o) {
      return std::find(set.begin(), set.end(), o) != set.end();
    };
    const int manifolds = dispatcher_->getNumManifolds();
    for (int i = 0; i < manifolds; ++i) {
      const btPersistentManifold* m = dispatcher_->getManifoldByIndexInternal(i);
      const btCollisionObject* o0 = m->getBody0();
      const btCollisionObject* o1 = m->getBody1();
      if (!((in(a, o0) && in(b, o1)) || (in(a, o1) && in(b, o0)))) continue;
      for (int k = 0; k < m->getNumContacts(); ++k)
        if (m->getContactPoint(k).getDistance() < margin) return true;
    }
    return false;
  }

  // -- for the robot builder --------------------------------------------------------------------
  btCollisionShape* own(std::unique_ptr<btCollisionShape> shape) {
    if (shape->isConvex() && shape->getShapeType() != SPHERE_SHAPE_PROXYTYPE) {
      shape->setMargin(options_.collision_margin);
      // a hull caches its box with the margin it had (Bullet's 4 cm): left stale, every piece of
      // a tool would query the container's triangles 4 cm around it
      if (auto* cached = dynamic_cast<btPolyhedralConvexAabbCachingShape*>(shape.get())) cached->recalcLocalAabb();
    }
    shapes_.push_back(std::move(shape));
    return shapes_.back().get();
  }
  btMultiBody* own(std::unique_ptr<btMultiBody> mb) {
    multibodies_.push_back(std::move(mb));
    world_->addMultiBody(multibodies_.back().get());
    return multibodies_.back().get();
  }
  btMultiBodyLinkCollider* own(std::unique_ptr<btMultiBodyLinkCollider> collider, int group, int mask) {
    link_colliders_.push_back(std::move(collider));
    world_->addCollisionObject(link_colliders_.back().get(), group, mask);
    return link_colliders_.back().get();
  }

 private:
  static void check_mesh(const TriangleMesh& mesh, const std::string& name) {
    if (mesh.vertices.cols() < 4 || mesh.faces.cols() == 0) throw Error("mesh of '" + name + "' is empty or has fewer than 4 vertices");
    if (!mesh.vertices.allFinite()) throw Error("mesh of '" + name + "' has non-finite vertices");
    if ((mesh.faces.array() < 0).any() || (mesh.faces.array() >= mesh.vertices.cols()).any())
      throw Error("mesh of '" + name + "' has faces that index vertices it does not have");
    const Eigen::Vector3d extent = mesh.vertices.rowwise().maxCoeff() - mesh.vertices.rowwise().minCoeff();
    if (extent.maxCoeff() > 100.0)
      throw Error("mesh of '" + name + "' is " + std::to_string(extent.maxCoeff()) + " m across: units are metres (millimetres?)");
    if (!(extent.maxCoeff() > 1e-5)) throw Error("mesh of '" + name + "' has no extent");
  }

  btRigidBody* add_body(const std::string& name, btCollisionShape* shape, double mass, const Eigen::Isometry3d& world_T_body,
                        const Surface& surface) {
    if (!(mass >= 0) || !std::isfinite(mass)) throw Error("body '" + name + "' needs a mass that is zero (static) or positive");
    if (!world_T_body.matrix().allFinite()) throw Error("body '" + name + "' has a non-finite pose");
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform = to_bt(world_T_body);
    info.m_friction = surface.friction;
    info.m_rollingFriction = surface.rolling_friction;
    info.m_restitution = surface.restitution;
    auto body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);  // sleeping would make runs depend on history
    world_->addRigidBody(body.get());
    bodies_.push_back(std::move(body));
    names_.push_back(name);
    return bodies_.back().get();
  }

  WorldOptions options_;
  std::unique_ptr<btDefaultCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btTriangleMesh>> triangle_meshes_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> multibody_constraints_;
  std::vector<std::unique_ptr<btMultiBody>> multibodies_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> link_colliders_;
  std::vector<std::function<void()>> pre_step_;
  btRigidBody* table_ = nullptr;
  double time_ = 0;
};

}  // namespace tooluse::sim
