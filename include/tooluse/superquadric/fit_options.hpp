#pragma once
// What a superquadric fit takes and gives (FitOptions, FitResult), apart from the fitter: a
// header that stores or passes fits includes this, not the fitter and Ceres.
#include <cstdint>

#include "tooluse/superquadric/estimator.hpp"
#include "tooluse/superquadric/model.hpp"

namespace tooluse::superquadric {

enum class ModelChoice {
  automatic,  ///< every closed-form family, chosen by BIC
  superellipsoid,
  superparaboloid,
  tapered_superellipsoid,
  bent_superellipsoid,
  closed_automatic,  ///< superellipsoid, tapered or bent (for tool parts)
};

enum class FitBackend { native, ceres };

/// Where the mixture expects stray points.
enum class OutlierModel {
  /// Uniform over the cloud's bounding box in its principal frame (EMS's). Chosen by measurement
  /// on the recovery protocol's outlier and clutter conditions (docs/superquadric.md).
  uniform_box,
  /// Half uniform over the cloud's axis-aligned bounding box grown to twice its size, half a
  /// Gaussian with the cloud's mean and covariance: more density near the object, less far out.
  box_and_gaussian,
};

struct FitOptions {
  ModelChoice model = ModelChoice::superellipsoid;
  FitBackend backend = FitBackend::native;
  OutlierModel outlier_model = OutlierModel::uniform_box;
  int max_explore_points = 200;   ///< subsample for the starts and switches
  int max_final_points = 1500;    ///< subsample for the final refinement
  double exponent_min = 0.05;  ///< below the usual 0.1: the log-domain residual stays exact for box-like parts
  double exponent_max = 2.0;
  bool similarity_switching = true;
  int switch_rounds = 1;          ///< rounds of similarity switches
  int probe_iterations = 6;     ///< EM steps a start or a switch gets before it must show promise
  double probe_margin = 0.5;    ///< how far behind (nats per point) a probed start or switch may be
  /// Only starts that ended within this many nats per point of the best are switched from:
  /// skipping the others changed none of the 500 results of the recovery sweep.
  double switch_source_margin = 1.0;
  std::uint64_t seed = 0;         ///< of the subsampling permutation
  /// EM settings for the starts and switches (coarse) and for the final refinement.
  EstimatorOptions explore_estimator{.max_em_iterations = 20, .tolerance = 1e-3};
  EstimatorOptions refine_estimator{.max_em_iterations = 30, .tolerance = 1e-5};
  double min_sigma_over_extent = 1e-6;  ///< floor of the inlier spread relative to the cloud's size
};

/// The outlier settings before the uniform box became the default (the mixture's Gaussian near the
/// object, a share estimated from the cloud, starting at 0.1). Perception's part and container fits
/// keep them: the stray points of a segmented part gather next to it.
inline FitOptions clutter_outliers(FitOptions options) {
  options.outlier_model = OutlierModel::box_and_gaussian;
  for (EstimatorOptions* e : {&options.explore_estimator, &options.refine_estimator}) {
    e->outlier_ratio = 0.1;
    e->estimate_outlier_ratio = true;
  }
  return options;
}

enum class FitStatus { converged, iteration_limit };

struct FitStatistics {
  double rms_radial = 0.0;      ///< RMS radial distance over the inliers (metres)
  double mean_abs_radial = 0.0; ///< over the inliers
  double inlier_ratio = 0.0;    ///< points whose posterior inlier weight is above 0.5
  double sigma = 0.0;           ///< the mixture's inlier spread
  double bic = 0.0;             ///< 2 NLL + k ln n on the refinement subsample
};

struct FitResult {
  SuperquadricModel model;
  FitStatistics residuals;
  int iterations = 0;  ///< Levenberg-Marquardt iterations over all starts
  int starts = 0;      ///< estimator runs (starts + switches + refinements)
  double time_ms = 0.0;
  FitStatus status = FitStatus::converged;
};

}  // namespace tooluse::superquadric
