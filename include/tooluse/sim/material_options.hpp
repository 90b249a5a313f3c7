#pragma once
// What the materials take and how they are judged (materials.hpp builds them in a World): types
// only, so a header that stores options or verdicts does not include Bullet.
#include <Eigen/Core>
#include <string>

namespace tooluse::sim {

/// A success measure: its value, the threshold it is judged by, and the verdict.
struct Metric {
  std::string name;
  double value = 0;
  double threshold = 0;
  bool success = false;
  bool at_most = false;  ///< the value must stay at or below the threshold (else reach it)
};

struct ButterOptions {
  Eigen::Vector3d size{0.03, 0.02, 0.01};  ///< m
  double mass = 0.001;                     ///< kg
  double friction = 0.2;
  double breaking_force = 5.0;  ///< N
  double grace_seconds = 1.0;   ///< the glue cannot break before this
};

/// How an episode's world steps and keeps contacts, copied into sim::WorldOptions (whose
/// solver and contact defaults are these; its step is its own).
struct PhysicsOptions {
  double dt = 0;  ///< s per step; 0: the step the task's material needs (EpisodeTask's physics_dt)
  int solver_iterations = 10;
  /// m, Bullet's; 0: what the task's material needs (EpisodeTask's contact_breaking_threshold,
  /// else sim::WorldOptions's 2 cm)
  double contact_breaking_threshold = 0;
  /// m, Bullet's gDbvtMargin; 0: what the task's material needs (EpisodeTask's
  /// broadphase_margin, else sim::WorldOptions's 2 mm)
  double broadphase_margin = 0;
};

struct GrainsOptions {
  int count = 100;
  double radius = 0.015;  ///< the original's 15 mm; smaller grains suit smaller containers
  double mass = 0.001;
  double friction = 0.4;
  double rolling_friction = 0.0;  ///< > 0 adds three solver rows per contact; damping is cheaper
  double angular_damping = 0.2;
  /// Grains at rest away from the tool are frozen (see Grains::freeze_at_rest): slower than this
  /// (m/s, and the same at their surface from spinning) for `rest_seconds`, farther than
  /// `wake_margin` from every moving body. 0: never.
  double rest_speed = 0.0;
  double rest_seconds = 0.25;
  double wake_margin = 0.03;
  /// m/s: a frozen grain wakes when a body faster than this touches it (0: `rest_speed`). Above
  /// `rest_speed`, a grain creeping down a pile comes to rest against frozen ones instead of
  /// waking them, one after another, across the whole pile.
  double wake_speed = 0.0;
};

struct BlockOptions {
  int nx = 8, ny = 8, nz = 2;
  double radius = 0.01;
  double total_mass = 0.5;
  double friction = 0.1;
  double breaking_force = 2.0;  ///< N per glue joint
  /// m/s: spheres slower than this (and spinning slower than this at their surface) for Bullet's
  /// 2 s sleep as one island, solved by nothing, until something that moves touches the block;
  /// 0: never.
  double rest_speed = 0.0;
};

}  // namespace tooluse::sim
