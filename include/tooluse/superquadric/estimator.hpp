#pragma once
// Robust estimation of one superquadric from one start: expectation-maximisation over a
// Gaussian-on-the-surface / outlier mixture (as in EMS), each M-step a few bounded
// Levenberg-Marquardt iterations on the weighted radial residuals. Fixed-size normal equations;
// the workspace is sized once per point count, so iterations do not allocate.
//
// A ShapeResidual has a static constexpr int kShapeParameters (K) and
//   void evaluate(const double* shape, const Eigen::Ref<const Eigen::Matrix3Xd>& shape_points,
//                 Eigen::VectorXd& residual, BatchJacobians<K>* jacobians /*or null*/);
// (see residuals.hpp).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/points.hpp"
#include "tooluse/superquadric/residuals.hpp"

namespace tooluse::superquadric {

/// A shape's parameters and pose during estimation. world_p = world_R_shape * shape_p + world_t_shape.
template <int K>
struct ShapeState {
  Eigen::Matrix<double, K, 1> shape = Eigen::Matrix<double, K, 1>::Zero();
  Eigen::Matrix3d world_R_shape = Eigen::Matrix3d::Identity();
  Eigen::Vector3d world_t_shape = Eigen::Vector3d::Zero();
};

struct EstimatorOptions {
  int max_em_iterations = 40;
  int lm_iterations_per_em = 1;  ///< one Gauss-Newton step per E-step: measured faster and no less accurate than 2
  /// The prior share of outliers (EMS's w). Held fixed by default: on the recovery protocol's
  /// partial + noise + outlier clouds a fixed share recovered more shapes than an estimated one
  /// (docs/superquadric.md). An estimated share feeds back: a shape that calls more points
  /// inliers lowers it, which favours such shapes further. 0.3 recovered as many but fitted a clean
  /// tapered handle to 71 % of its points; 0.2 did not.
  double outlier_ratio = 0.2;
  bool estimate_outlier_ratio = false;  ///< re-estimate the share every E-step, starting from outlier_ratio
  double max_outlier_ratio = 0.5;  ///< when estimated: the surface explains at least half of the points
  double tolerance = 1e-6;  ///< stop when the log-likelihood per point changes less than this
  double min_sigma = 1e-9;  ///< floor of the inlier spread, in the cloud's units (fit() scales it)
  /// Semi-axes may not exceed this multiple of the inliers' extent along them: without it a large
  /// shape whose surface merely passes through a thin plate or a bent rod explains the points too.
  double max_scale_over_extent = 2.0;
  /// The first E-step's spread. false (the default): the mean squared residual at the start over
  /// 3. true: at most the median squared residual, so that the start explains about half of the
  /// points whatever the outliers (with the mean, 40 % of stray points far out make every point an
  /// inlier at first, and the first steps fit them); measured on the recovery protocol in
  /// docs/superquadric.md, not yet on perception's part and container fits.
  bool robust_initial_spread = false;
};

struct EstimatorReport {
  double negative_log_likelihood = std::numeric_limits<double>::infinity();
  double sigma = 0.0;          ///< inlier spread (metres)
  double outlier_ratio = 0.0;  ///< the mixture's outlier weight
  double inlier_rms = 0.0;     ///< weighted RMS radial residual
  int em_iterations = 0;
  int lm_iterations = 0;
};

template <class ShapeResidual>
class Estimator {
 public:
  static constexpr int K = ShapeResidual::kShapeParameters;
  static constexpr int N = K + 6;
  using ShapeVector = Eigen::Matrix<double, K, 1>;
  using State = ShapeState<K>;

  Estimator(ShapeResidual residual, ShapeVector lower, ShapeVector upper)
      : residual_(std::move(residual)), lower_(lower), upper_(upper), bound_(upper) {}

  /// Runs EM from `state` (updated in place) on `points`; `log_outlier_density` holds, per point,
  /// the log of the outlier component's density (1/m^3) there. Returns the final mixture statistics.
  EstimatorReport run(const Eigen::Ref<const Points3>& points, State& state,
                      const Eigen::Ref<const Eigen::VectorXd>& log_outlier_density, const EstimatorOptions& options) {
    const Eigen::Index n = points.cols();
    weights_.resize(n);
    bound_ = upper_;
    state.shape = state.shape.cwiseMax(lower_).cwiseMin(bound_);
    EstimatorReport report;
    if (!(options.outlier_ratio > 0.0 && options.outlier_ratio < 1.0)) {
      throw Error("estimator options: outlier_ratio must lie in (0, 1)");
    }
    double outlier_ratio = options.outlier_ratio;
    // residuals_, jacobians_ and shape_points_ always hold the values at `state`: an accepted LM
    // step evaluates its trial with derivatives and keeps them, so the next step evaluates nothing.
    evaluate(points, state, residuals_, &jacobians_);
    double sigma2 = std::max(initial_spread2(options.robust_initial_spread), square(options.min_sigma));
    double previous_nll = std::numeric_limits<double>::infinity();
    double lambda = 1e-3;
    int stalled = 0;
    for (int em = 0; em < options.max_em_iterations; ++em) {
      const double nll = expectation(sigma2, outlier_ratio, log_outlier_density);
      report.em_iterations = em + 1;
      // Absolute change per point: units only shift the likelihood by a constant.
      if (std::abs(previous_nll - nll) <= options.tolerance * static_cast<double>(n)) break;
      previous_nll = nll;
      const double total = weights_.sum();
      if (!(total > 1e-9)) break;  // everything looks like an outlier: nothing to fit
      if (options.estimate_outlier_ratio) {
        outlier_ratio = std::clamp(1.0 - total / static_cast<double>(n), 1e-3, options.max_outlier_ratio);
      }
      bound_scales_by_extent(points, state, options.max_scale_over_extent);
      bool moved = false;
      for (int it = 0; it < options.lm_iterations_per_em; ++it) {
        ++report.lm_iterations;
        if (!levenberg_marquardt_step(points, state, lambda)) break;
        moved = true;
      }
      // On an exact fit only the spread keeps shrinking towards its floor: the shape is done.
      if (!moved && ++stalled >= 2) break;
      if (moved) stalled = 0;
      sigma2 = std::max((weights_.array() * residuals_.array().square()).sum() / (3.0 * total),
                        square(options.min_sigma));
    }
    report.negative_log_likelihood = expectation(sigma2, outlier_ratio, log_outlier_density);
    report.sigma = std::sqrt(sigma2);
    report.outlier_ratio = outlier_ratio;
    const double total = weights_.sum();
    report.inlier_rms =
        total > 0.0 ? std::sqrt((weights_.array() * residuals_.array().square()).sum() / total) : 0.0;
    return report;
  }

  /// Posterior inlier weights and residuals of the last run (one per point).
  const Eigen::VectorXd& weights() const { return weights_; }
  const Eigen::VectorXd& residuals() const { return residuals_; }

 private:
  static double square(double x) { return x * x; }

  // sigma^2 for the first E-step from residuals_ at the start.
  double initial_spread2(bool robust) {
    const Eigen::Index n = residuals_.size();
    const double mean_based = residuals_.squaredNorm() / (3.0 * static_cast<double>(n));
    if (!robust || n == 0) return mean_based;
    squared_.assign(residuals_.data(), residuals_.data() + n);
    for (double& r : squared_) r *= r;
    std::nth_element(squared_.begin(), squared_.begin() + n / 2, squared_.end());
    return std::min(mean_based, squared_[static_cast<std::size_t>(n / 2)]);
  }

  void evaluate(const Eigen::Ref<const Points3>& points, const State& state, Eigen::VectorXd& out,
                BatchJacobians<K>* jacobians) {
    shape_points_.noalias() = state.world_R_shape.transpose() * (points.colwise() - state.world_t_shape);
    residual_.evaluate(state.shape.data(), shape_points_, out, jacobians);
  }

  // Tightens the upper bounds of the semi-axes (the first three shape parameters of every model)
  // to `factor` times the extent of the likely inliers along the shape's axes.
  void bound_scales_by_extent(const Eigen::Ref<const Points3>& points, State& state, double factor) {
    if (!(factor > 0.0)) return;
    // shape_points_ holds the points in the frame of `state` (kept by every evaluation).
    Eigen::Vector3d extent = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < points.cols(); ++i)
      if (weights_(i) > 0.5) extent = extent.cwiseMax(shape_points_.col(i).cwiseAbs());
    bound_.template head<3>() = (factor * extent).cwiseMax(lower_.template head<3>()).cwiseMin(upper_.template head<3>());
    const Eigen::Vector3d clamped = state.shape.template head<3>().cwiseMin(bound_.template head<3>());
    if (clamped != state.shape.template head<3>()) {
      state.shape.template head<3>() = clamped;
      evaluate(points, state, residuals_, &jacobians_);  // the shape moved: its residuals with it
    }
  }

  // Fills weights_ from residuals_; returns the mixture's negative log-likelihood.
  double expectation(double sigma2, double outlier_ratio, const Eigen::Ref<const Eigen::VectorXd>& log_outlier_density) {
    const double log_norm = -1.5 * std::log(2.0 * std::numbers::pi * sigma2) + std::log(1.0 - outlier_ratio);
    log_in_ = log_norm - 0.5 / sigma2 * residuals_.array().square();
    log_out_ = std::log(outlier_ratio) + log_outlier_density.array();
    // log(exp(a) + exp(b)) = max + log(1 + t), t = exp(-|a - b|); the posterior exp(a - total) is
    // 1/(1 + t) or t/(1 + t) from the same t.
    t_ = (-(log_in_ - log_out_).abs()).exp();
    weights_ = (log_in_ >= log_out_).select(Eigen::ArrayXd::Ones(t_.size()), t_).matrix();
    t_ += 1.0;
    weights_.array() /= t_;
    // The sum of log(1 + t) as the logarithms of products of 64 factors, each in (1, 2], so that
    // no product overflows: one logarithm per 64 points rather than one per point.
    double log_sum = log_in_.max(log_out_).sum();
    const Eigen::Index n = t_.size();
    for (Eigen::Index first = 0; first < n; first += 64)
      log_sum += std::log(t_.segment(first, std::min<Eigen::Index>(64, n - first)).prod());
    return -log_sum;
  }

  // One damped Gauss-Newton step with bounds by projection; returns false once it stalls.
  bool levenberg_marquardt_step(const Eigen::Ref<const Points3>& points, State& state, double& lambda) {
    const Eigen::Index n = points.cols();
    // The full Jacobian, one row per point (columns: shape, translation, rotation), so that each
    // entry of the normal equations is one contiguous dot product over the points.
    // shape_p = R^T (p - t): d/dt = -R^T; a right perturbation R Exp(d) gives d shape_p = shape_p x d.
    rows_.resize(n, N);
    rows_.template leftCols<K>() = jacobians_.J_r_shape.transpose();
    rows_.template middleCols<3>(K).noalias() = -(jacobians_.J_r_p.transpose() * state.world_R_shape.transpose());
    const auto& Jp = jacobians_.J_r_p;
    const auto& X = shape_points_;
    rows_.col(K + 3) = (Jp.row(1).cwiseProduct(X.row(2)) - Jp.row(2).cwiseProduct(X.row(1))).transpose();
    rows_.col(K + 4) = (Jp.row(2).cwiseProduct(X.row(0)) - Jp.row(0).cwiseProduct(X.row(2))).transpose();
    rows_.col(K + 5) = (Jp.row(0).cwiseProduct(X.row(1)) - Jp.row(1).cwiseProduct(X.row(0))).transpose();
    weighted_rows_ = weights_.asDiagonal() * rows_;
    Eigen::Matrix<double, N, N> jtj;
    for (int a = 0; a < N; ++a)  // symmetric: the lower triangle, mirrored
      for (int b = 0; b <= a; ++b) jtj(a, b) = jtj(b, a) = weighted_rows_.col(a).dot(rows_.col(b));
    const Eigen::Matrix<double, N, 1> jtr = weighted_rows_.transpose() * residuals_;
    const double cost = weights_.dot(residuals_.cwiseProduct(residuals_));
    const Eigen::Matrix<double, N, 1> diagonal = jtj.diagonal().cwiseMax(1e-12);
    for (int attempt = 0; attempt < 8; ++attempt) {
      Eigen::Matrix<double, N, N> damped = jtj;
      damped.diagonal() += lambda * diagonal;
      const Eigen::Matrix<double, N, 1> step = -damped.ldlt().solve(jtr);
      if (!step.allFinite()) {
        lambda *= 10.0;
        continue;
      }
      State candidate = state;
      candidate.shape = (state.shape + step.template head<K>()).cwiseMax(lower_).cwiseMin(bound_);
      candidate.world_t_shape += step.template segment<3>(K);
      const Eigen::Vector3d rotation = step.template segment<3>(K + 3);
      const double angle = rotation.norm();
      if (angle > 1e-15) {
        candidate.world_R_shape = state.world_R_shape * Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix();
      }
      // Trials are evaluated with their derivatives: most are accepted, and the next step starts
      // from them.
      trial_points_.swap(shape_points_);
      evaluate(points, candidate, trial_, &trial_jacobians_);
      trial_points_.swap(shape_points_);
      const double new_cost = weights_.dot(trial_.cwiseProduct(trial_));
      if (new_cost < cost) {
        const bool progress = (cost - new_cost) > 1e-10 * cost;
        state = candidate;
        residuals_.swap(trial_);
        shape_points_.swap(trial_points_);
        std::swap(jacobians_, trial_jacobians_);
        lambda = std::max(lambda * 0.3, 1e-9);
        return progress;
      }
      lambda = std::min(lambda * 10.0, 1e9);
    }
    return false;
  }

  ShapeResidual residual_;
  ShapeVector lower_, upper_, bound_;  // bound_: upper_ tightened by the inliers' extent
  BatchJacobians<K> jacobians_, trial_jacobians_;
  Points3 shape_points_, trial_points_;
  Eigen::Matrix<double, Eigen::Dynamic, N> rows_, weighted_rows_;
  Eigen::VectorXd residuals_, trial_, weights_;
  Eigen::ArrayXd log_in_, log_out_, t_;
  std::vector<double> squared_;  // the start's squared residuals, for their median
};

}  // namespace tooluse::superquadric
