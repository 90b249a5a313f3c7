#pragma once
// How well the head camera and the container perception of an episode recover a container whose
// truth is known: the same placement, views, seed and options as the episode, the errors against
// the shape. `tooluse eval-perception` runs it over the generated corpus.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tooluse/episode/scan.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/perception/pipeline.hpp"

namespace tooluse::episode {

/// The perception options an episode gives a container standing on the table: its opening within
/// 30 degrees of up, give or take a tilted rim, unless the options already set a cone.
inline perception::PerceptionOptions table_container_perception(perception::PerceptionOptions options) {
  if (options.container.opening_within.half_angle >= std::numbers::pi)
    options.container.opening_within = {Vector3::UnitZ(), 30.0 * std::numbers::pi / 180};
  return options;
}

/// What the checks call right: the bounds for a container seen from the head.
struct PerceptionTolerance {
  double opening_deg = 10;       ///< between the perceived and the true opening axis
  double rim_centre = 0.01;      ///< m between the perceived and the true aperture centre
  double depth_fraction = 0.15;  ///< of the true depth
};

struct ContainerPerceptionCheck {
  std::string container;
  std::uint64_t seed = 0;
  bool perceived = false;  ///< perception gave a model; `error` says why not
  std::string error;
  double opening_error_deg = 0;
  double rim_centre_error = 0;    ///< m
  double rim_radius_error = 0;    ///< m, signed: perceived minus true
  double depth_error = 0;         ///< m, signed: perceived minus true
  double true_depth = 0, seen_depth = 0;
  bool bottom_seen = false;       ///< the inner bottom was seen (the depth is not only a lower bound)
  double depth_bound = 0;         ///< m: with the bottom hidden, the most the depth can be (`perception::depth_bound`)
  std::vector<std::string> warnings;

  /// The depth is right: within the tolerance of the truth when the bottom was seen; when it was
  /// hidden, the truth lies between the lower bound and `depth_bound`, give or take the tolerance.
  bool depth_holds(const PerceptionTolerance& t = {}) const {
    if (bottom_seen) return std::abs(depth_error) <= t.depth_fraction * true_depth;
    return seen_depth <= (1 + t.depth_fraction) * true_depth && true_depth <= (1 + t.depth_fraction) * depth_bound;
  }
  bool within(const PerceptionTolerance& t = {}) const {
    return perceived && opening_error_deg <= t.opening_deg && rim_centre_error <= t.rim_centre && depth_holds(t);
  }
};

/// `object` stood where an episode with `options` stands it, scanned from the head with
/// `options.seed`, perceived with the episode's options, and compared with `truth` (the object's
/// frame). Perception's refusals come back as `perceived = false`, never as an exception.
inline ContainerPerceptionCheck check_container_perception(const EpisodeObject& object, const ContainerTruth& truth, const RobotSetup& robot,
                                                           const EpisodeOptions& options) {
  ContainerPerceptionCheck check;
  check.container = object.name;
  check.seed = options.seed;
  check.true_depth = truth.depth;
  const Eigen::Isometry3d world_T_mesh = standing_at(object.mesh, container_place(options), container_placement(options).yaw);
  const Points3 cloud_world = world_T_mesh * head_scan(object, robot, options);
  try {
    const perception::ContainerPerception seen = perception::perceive_container(cloud_world, table_container_perception(options.perception));
    const perception::Rim& rim = seen.model.rim;
    const Vector3 true_axis = world_T_mesh.linear() * truth.opening_axis;
    check.perceived = true;
    check.opening_error_deg = std::acos(std::clamp(rim.normal.dot(true_axis), -1.0, 1.0)) * 180 / std::numbers::pi;
    check.rim_centre_error = (rim.centre - world_T_mesh * truth.rim_centre).norm();
    check.rim_radius_error = rim.radius() - truth.rim_radius;
    check.seen_depth = seen.model.depth;
    check.depth_error = seen.model.depth - truth.depth;
    check.bottom_seen = !seen.model.depth_is_lower_bound;
    check.depth_bound = perception::depth_bound(seen.model);
    check.warnings = seen.warnings;
  } catch (const Error& e) {
    check.error = e.what();
  }
  return check;
}

}  // namespace tooluse::episode
