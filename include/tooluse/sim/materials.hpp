#pragma once
// The materials a skill works on, and how success is measured on them.
//   Butter: a small box stuck to the tool by a constraint that breaks above a force (after a grace
//     period in which the arm gets going), then falls freely. Success: it ends in the container.
//   Grains: spheres settled in a container before the skill. Success: the fraction held by the
//     tool after the lift. Below a live layer, a GrainBed stands for grains packed deeper.
//   A cuttable block: a lattice of spheres glued to their neighbours by breakable constraints.
//     Success: the blade's plane splits it, no unbroken glue crossing it.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <vector>

#include "tooluse/sim/material_options.hpp"
#include "tooluse/sim/world.hpp"

namespace tooluse::sim {

class Butter {
 public:
  /// A lump at world_T_butter, glued to `tool` where it is.
  Butter(World& world, btRigidBody* tool, const Eigen::Isometry3d& world_T_butter, ButterOptions options = {})
      : options_(options), start_time_(world.time()), dt_(world.dt()) {
    if (!(options.breaking_force > 0)) throw Error("butter breaking force must be positive");
    body_ = world.add_box("butter", options.size / 2, options.mass, world_T_butter, {options.friction});
    glue_ = world.glue(tool, body_);  // unbreakable during the grace period
  }
  /// Call once per step or tick: arms the breaking threshold after the grace period.
  void update(const World& world) {
    if (!armed_ && world.time() - start_time_ >= options_.grace_seconds) {
      glue_->setBreakingImpulseThreshold(options_.breaking_force * dt_);
      armed_ = true;
    }
  }
  bool attached() const { return glue_->isEnabled(); }
  Eigen::Vector3d position() const { return to_eigen(body_->getWorldTransform().getOrigin()); }
  btRigidBody* body() const { return body_; }

  /// Success: detached and its centre inside the container's cavity.
  Metric inside(const std::function<bool(const Eigen::Vector3d&)>& in_container) const {
    const bool in = !attached() && in_container(position());
    return {"butter in container", in ? 1.0 : 0.0, 0.5, in};
  }

 private:
  ButterOptions options_;
  double start_time_;
  double dt_;
  btRigidBody* body_ = nullptr;
  btTypedConstraint* glue_ = nullptr;
  bool armed_ = false;
};

class Grains {
 public:
  /// Spawns grains on a hexagonal-ish grid of layers above `world_p_centre` within `radius` of
  /// the vertical through it, then lets them fall.
  Grains(World& world, const Eigen::Vector3d& world_p_centre, double spawn_radius, GrainsOptions options = {}) : options_(options) {
    if (options.count < 1 || options.count > 100000) throw Error("grain count must be 1 to 100000");
    if (!(options.radius > 0) || !(spawn_radius > options.radius)) throw Error("grains must be smaller than the area they are spawned in");
    const double pitch = 2.1 * options.radius;
    std::vector<Eigen::Vector2d> ring;
    const int n = static_cast<int>(std::floor((spawn_radius - options.radius) / pitch));
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j) {
        const Eigen::Vector2d p(i * pitch, j * pitch);
        if (p.norm() <= spawn_radius - options.radius) ring.push_back(p);
      }
    for (int k = 0; k < options.count; ++k) {
      const int layer = k / static_cast<int>(ring.size());
      // odd layers shifted by a quarter pitch so that they nest into the layer below
      const Eigen::Vector2d shift = (layer % 2) ? Eigen::Vector2d(0.25 * pitch, 0.25 * pitch) : Eigen::Vector2d(0.0, 0.0);
      const Eigen::Vector2d xy = ring[k % ring.size()] + shift;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = world_p_centre + Eigen::Vector3d(xy.x(), xy.y(), options.radius + layer * pitch);
      bodies_.push_back(world.add_sphere("grain", options.radius, options.mass, T,
                                         {options.friction, options.rolling_friction}));
      bodies_.back()->setDamping(0.0, options.angular_damping);
      bodies_.back()->setUserIndex(k);  // which grain a contact manifold's body is
    }
    still_seconds_.assign(bodies_.size(), 0.0);
    frozen_.assign(bodies_.size(), false);
  }

  /// Grains that have rested for `rest_seconds` farther than `wake_margin` from every box in
  /// `movers` (world frame: the tool's, the arm's) are frozen: made static until woken, so that
  /// Bullet pairs them with nothing else static and solves no contact among them. A frozen grain
  /// wakes when a mover's box comes within the margin, or when a body faster than `wake_speed`
  /// touches it. Call before every physics step; does nothing when `rest_speed` is 0. Decisions
  /// follow from the simulation's state alone, so a run stays deterministic.
  void freeze_at_rest(World& world, const std::vector<Eigen::AlignedBox3d>& movers) {
    if (!(options_.rest_speed > 0)) return;
    const double reach = options_.wake_margin + options_.radius;
    const double wake_speed = options_.wake_speed > 0 ? options_.wake_speed : options_.rest_speed;
    auto near_mover = [&](const Eigen::Vector3d& p) {
      for (const auto& box : movers)
        if (box.exteriorDistance(p) < reach) return true;
      return false;
    };
    to_wake_.clear();
    btDispatcher& dispatcher = *world.bullet().getDispatcher();
    for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
      if (manifold->getNumContacts() == 0) continue;
      const btCollisionObject* a = manifold->getBody0();
      const btCollisionObject* b = manifold->getBody1();
      for (const auto& [grain, other] : {std::pair{a, b}, std::pair{b, a}}) {
        const std::size_t i = index_of(grain);
        if (i < bodies_.size() && frozen_[i] && !other->isStaticObject() && moving(other, wake_speed)) to_wake_.push_back(i);
      }
    }
    for (const std::size_t i : to_wake_)
      if (frozen_[i]) wake(world, i);
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const bool near = near_mover(to_eigen(bodies_[i]->getWorldTransform().getOrigin()));
      if (frozen_[i]) {
        if (near) wake(world, i);
        continue;
      }
      still_seconds_[i] = near || moving(bodies_[i], options_.rest_speed) ? 0.0 : still_seconds_[i] + world.dt();
      if (still_seconds_[i] >= options_.rest_seconds) freeze(world, i);
    }
  }
  int frozen_count() const { return static_cast<int>(std::count(frozen_.begin(), frozen_.end(), true)); }
  int count() const { return static_cast<int>(bodies_.size()); }
  std::vector<Eigen::Vector3d> positions() const {
    std::vector<Eigen::Vector3d> out;
    for (const btRigidBody* b : bodies_) out.push_back(to_eigen(b->getWorldTransform().getOrigin()));
    return out;
  }
  int count_where(const std::function<bool(const Eigen::Vector3d&)>& predicate) const {
    int n = 0;
    for (const btRigidBody* b : bodies_) n += predicate(to_eigen(b->getWorldTransform().getOrigin()));
    return n;
  }
  /// Success: the fraction of grains the predicate says are held (e.g. above the container and
  /// resting on the tool) reaches `threshold`.
  Metric held(const std::function<bool(const Eigen::Vector3d&)>& in_tool, double threshold = 0.05) const {
    const double f = static_cast<double>(count_where(in_tool)) / count();
    return {"fraction of grains held", f, threshold, f >= threshold};
  }
  const std::vector<btRigidBody*>& bodies() const { return bodies_; }

 private:
  std::size_t index_of(const btCollisionObject* object) const {
    const int k = object->getUserIndex();
    return k >= 0 && static_cast<std::size_t>(k) < bodies_.size() && bodies_[static_cast<std::size_t>(k)] == object ? static_cast<std::size_t>(k)
                                                                                                                    : bodies_.size();
  }
  bool moving(const btCollisionObject* object, double speed) const {
    const btRigidBody* body = btRigidBody::upcast(object);
    if (body == nullptr) return true;  // a robot link: it moves with the arm
    return body->getLinearVelocity().length() > speed || body->getAngularVelocity().length() * options_.radius > speed;
  }
  // Out of the world and back in: Bullet sorts a body into static or dynamic when it is added.
  void freeze(World& world, std::size_t i) {
    btRigidBody* body = bodies_[i];
    world.bullet().removeRigidBody(body);
    body->setLinearVelocity(btVector3(0, 0, 0));
    body->setAngularVelocity(btVector3(0, 0, 0));
    body->setMassProps(0.0, btVector3(0, 0, 0));
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    body->updateInertiaTensor();
    world.bullet().addRigidBody(body);
    frozen_[i] = true;
  }
  void wake(World& world, std::size_t i) {
    btRigidBody* body = bodies_[i];
    world.bullet().removeRigidBody(body);
    btVector3 inertia(0, 0, 0);
    body->getCollisionShape()->calculateLocalInertia(options_.mass, inertia);
    body->setCollisionFlags(body->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT);
    body->setMassProps(options_.mass, inertia);
    body->updateInertiaTensor();
    world.bullet().addRigidBody(body);
    body->forceActivationState(DISABLE_DEACTIVATION);
    frozen_[i] = false;
    still_seconds_[i] = 0.0;
  }

  GrainsOptions options_;
  std::vector<btRigidBody*> bodies_;
  std::vector<double> still_seconds_;
  std::vector<bool> frozen_;
  std::vector<std::size_t> to_wake_;  // kept between steps: no allocation once warm
};

/// The top of grains packed below a live layer: one layer of static spheres of the grains' own
/// radius and friction, centred a radius below `top` at `centres`. On a square lattice of pitch
/// under two radii no grain passes between them, so what lies beneath needs no bodies at all.
class GrainBed {
 public:
  GrainBed(World& world, const std::vector<Eigen::Vector2d>& centres, double top, const GrainsOptions& options) {
    if (!(options.radius > 0)) throw Error("grain bed: the grains' radius must be positive");
    if (!std::isfinite(top)) throw Error("grain bed: its top must be finite");
    for (const Eigen::Vector2d& xy : centres) {
      if (!xy.allFinite()) throw Error("grain bed: a sphere's centre is not finite");
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(xy.x(), xy.y(), top - options.radius);
      bodies_.push_back(world.add_sphere("grain bed", options.radius, 0.0, T, {options.friction, options.rolling_friction}));
    }
  }
  int count() const { return static_cast<int>(bodies_.size()); }
  std::vector<Eigen::Vector3d> positions() const {
    std::vector<Eigen::Vector3d> out;
    for (const btRigidBody* b : bodies_) out.push_back(to_eigen(b->getWorldTransform().getOrigin()));
    return out;
  }

 private:
  std::vector<btRigidBody*> bodies_;
};

class CuttableBlock {
 public:
  /// Resting with its bottom centre at world_p_bottom_centre, rows along x and y.
  CuttableBlock(World& world, const Eigen::Vector3d& world_p_bottom_centre, BlockOptions options = {}) : options_(options) {
    if (options.nx < 1 || options.ny < 1 || options.nz < 1 || options.nx * options.ny * options.nz > 20000)
      throw Error("block lattice must have 1 to 20000 spheres");
    if (!(options.radius > 0) || !(options.total_mass > 0) || !(options.breaking_force > 0))
      throw Error("block radius, mass and breaking force must be positive");
    const double d = 2 * options.radius;
    const double m = options.total_mass / (options.nx * options.ny * options.nz);
    auto index = [&](int i, int j, int k) { return (k * options.ny + j) * options.nx + i; };
    for (int k = 0; k < options.nz; ++k)
      for (int j = 0; j < options.ny; ++j)
        for (int i = 0; i < options.nx; ++i) {
          Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
          T.translation() = world_p_bottom_centre + Eigen::Vector3d((i - (options.nx - 1) / 2.0) * d, (j - (options.ny - 1) / 2.0) * d,
                                                                    options.radius + k * d);
          spheres_.push_back(world.add_sphere("block", options.radius, m, T, {options.friction}));
          if (options.rest_speed > 0) {
            spheres_.back()->setSleepingThresholds(options.rest_speed, options.rest_speed / options.radius);
            spheres_.back()->forceActivationState(ACTIVE_TAG);  // the world's bodies never sleep otherwise
          }
        }
    const double impulse = options.breaking_force * world.dt();
    for (int k = 0; k < options.nz; ++k)
      for (int j = 0; j < options.ny; ++j)
        for (int i = 0; i < options.nx; ++i) {
          const int a = index(i, j, k);
          if (i + 1 < options.nx) add_glue(world, a, index(i + 1, j, k), impulse);
          if (j + 1 < options.ny) add_glue(world, a, index(i, j + 1, k), impulse);
          if (k + 1 < options.nz) add_glue(world, a, index(i, j, k + 1), impulse);
        }
  }

  int sphere_count() const { return static_cast<int>(spheres_.size()); }
  int intact_glue() const {
    return static_cast<int>(std::count_if(glue_.begin(), glue_.end(), [](const Glue& g) { return g.constraint->isEnabled(); }));
  }
  int glue_count() const { return static_cast<int>(glue_.size()); }
  Eigen::Vector3d position(int i) const { return to_eigen(spheres_[i]->getWorldTransform().getOrigin()); }

  /// Connected groups of spheres over unbroken glue.
  int groups() const {
    std::vector<int> parent(spheres_.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
    for (const Glue& g : glue_)
      if (g.constraint->isEnabled()) parent[find(g.a)] = find(g.b);
    int n = 0;
    for (int i = 0; i < static_cast<int>(parent.size()); ++i) n += find(i) == i;
    return n;
  }
  /// The sphere pairs of unbroken glue joints that lie on both sides of a plane (the blade's path).
  std::vector<std::pair<int, int>> glue_pairs_across(const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal) const {
    std::vector<std::pair<int, int>> pairs;
    for (int k : joints_across(plane_point, plane_normal)) pairs.emplace_back(glue_[static_cast<std::size_t>(k)].a, glue_[static_cast<std::size_t>(k)].b);
    return pairs;
  }
  int glue_across(const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal) const {
    return static_cast<int>(joints_across(plane_point, plane_normal).size());
  }
  /// The intact joints whose spheres lie on either side of the plane now (glue indices).
  std::vector<int> joints_across(const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal) const {
    std::vector<int> out;
    for (std::size_t k = 0; k < glue_.size(); ++k) {
      const Glue& g = glue_[k];
      if (!g.constraint->isEnabled()) continue;
      const double sa = (position(g.a) - plane_point).dot(plane_normal), sb = (position(g.b) - plane_point).dot(plane_normal);
      if ((sa > 0) != (sb > 0)) out.push_back(static_cast<int>(k));
    }
    return out;
  }
  /// Success: none of `joints` (taken with joints_across while the block lay still, so that a
  /// block pushed or turned by the blade is judged where it was cut) is intact, and the block is
  /// in at least two groups.
  Metric cut(const std::vector<int>& joints) const {
    int left = 0;
    for (int k : joints) {
      if (k < 0 || k >= static_cast<int>(glue_.size())) throw Error("cut: no glue joint " + std::to_string(k));
      left += glue_[static_cast<std::size_t>(k)].constraint->isEnabled() ? 1 : 0;
    }
    const bool ok = left == 0 && groups() >= 2;
    return {"glue joints left across the cut", static_cast<double>(left), 0.0, ok, true};
  }
  /// The same, for the joints across the plane where the spheres are now.
  Metric cut(const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal) const {
    return cut(joints_across(plane_point, plane_normal));
  }
  const std::vector<btRigidBody*>& spheres() const { return spheres_; }
  std::vector<Eigen::Vector3d> positions() const {
    std::vector<Eigen::Vector3d> out;
    for (const btRigidBody* b : spheres_) out.push_back(to_eigen(b->getWorldTransform().getOrigin()));
    return out;
  }

 private:
  struct Glue {
    int a, b;
    btTypedConstraint* constraint;
  };
  void add_glue(World& world, int a, int b, double impulse) { glue_.push_back({a, b, world.glue(spheres_[a], spheres_[b], impulse)}); }

  BlockOptions options_;
  std::vector<btRigidBody*> spheres_;
  std::vector<Glue> glue_;
};

}  // namespace tooluse::sim
