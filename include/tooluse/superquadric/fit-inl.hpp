#pragma once
// The definition of fit.hpp's `fit` and the machinery it runs on: included by fit.hpp in
// header-only use, compiled once into `tooluse::compiled` otherwise.
#include <ceres/ceres.h>
#include <ceres/jet.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <numeric>
#include <vector>

#include "tooluse/core/compiled.hpp"
#include "tooluse/core/error.hpp"
#include "tooluse/core/random.hpp"
#include "tooluse/core/statistics.hpp"
#include "tooluse/geometry/pca.hpp"
#include "tooluse/superquadric/estimator.hpp"
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/fit_options.hpp"
#include "tooluse/superquadric/model.hpp"
#include "tooluse/superquadric/residuals.hpp"

namespace tooluse::superquadric {

namespace detail {

/// Residual of the models without an analytic gradient, differentiated with ceres::Jet.
template <class Model>
struct JetShapeResidual {
  static constexpr int kShapeParameters = Model::kShapeParameters;
  using Jet = ceres::Jet<double, kShapeParameters + 3>;

  void evaluate(const double* shape, const Eigen::Ref<const Eigen::Matrix3Xd>& points, Eigen::VectorXd& residual,
                BatchJacobians<kShapeParameters>* jacobians) const {
    const Eigen::Index n = points.cols();
    residual.resize(n);
    if (jacobians == nullptr) {
      const auto typed = Model::make(shape);
      for (Eigen::Index i = 0; i < n; ++i) residual(i) = typed.radial_distance(Eigen::Vector3d(points.col(i)));
      return;
    }
    jacobians->J_r_shape.resize(kShapeParameters, n);
    jacobians->J_r_p.resize(3, n);
    std::array<Jet, kShapeParameters> jets;
    for (int k = 0; k < kShapeParameters; ++k) jets[static_cast<std::size_t>(k)] = Jet(shape[k], k);
    const auto typed = Model::make(jets.data());
    for (Eigen::Index i = 0; i < n; ++i) {
      const Vec3<Jet> p(Jet(points(0, i), kShapeParameters), Jet(points(1, i), kShapeParameters + 1),
                        Jet(points(2, i), kShapeParameters + 2));
      const Jet r = typed.radial_distance(p);
      residual(i) = r.a;
      jacobians->J_r_shape.col(i) = r.v.template head<kShapeParameters>();
      jacobians->J_r_p.col(i) = r.v.template tail<3>();
    }
  }
};

template <class Model>
struct ResidualFor {
  using type = JetShapeResidual<Model>;
};
template <>
struct ResidualFor<SuperellipsoidModel> {
  using type = SuperellipsoidAnalyticResidual;
};
template <>
struct ResidualFor<SuperparaboloidModel> {
  using type = SuperparaboloidAnalyticResidual;
};

/// A deterministic subsample of at most `count` columns (partial Fisher-Yates with a fixed seed).
inline Points3 subsample(const Eigen::Ref<const Points3>& points, Eigen::Index count, std::uint64_t seed) {
  if (points.cols() <= count) return points;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(points.cols()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  Rng rng(seed ^ 0x9e3779b97f4a7c15ULL);
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto j = static_cast<Eigen::Index>(i + static_cast<Eigen::Index>(rng.index(static_cast<std::uint64_t>(points.cols() - i))));
    std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
  }
  std::sort(order.begin(), order.begin() + count);  // keep the input's order: same cloud, same result
  Points3 out(3, count);
  for (Eigen::Index i = 0; i < count; ++i) out.col(i) = points.col(order[static_cast<std::size_t>(i)]);
  return out;
}

/// The frame every start is built from, robust to a minority of outliers.
struct RobustFrame {
  PrincipalAxes axes;
  Eigen::Vector3d low, high;  ///< 5th / 95th percentiles of the projections on the axes
  double extent = 0.0;        ///< largest 5-95 % range
  // The outlier densities (1/m^3). uniform_box: one over the volume of every point's box in the
  // principal frame (EMS's). box_and_gaussian: half uniform over the grown bounding box, half a
  // Gaussian with the whole cloud's mean and covariance.
  double box_density = 0.0;
  double grown_box_density = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_inverse = Eigen::Matrix3d::Identity();
  double gaussian_log_norm = 0.0;

  Eigen::VectorXd log_outlier_density(const Eigen::Ref<const Points3>& points, OutlierModel model) const {
    Eigen::VectorXd out(points.cols());
    if (model == OutlierModel::uniform_box) {
      out.setConstant(std::log(box_density));
      return out;
    }
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const Eigen::Vector3d d = points.col(i) - mean;
      const double gaussian = std::exp(gaussian_log_norm - 0.5 * d.dot(covariance_inverse * d));
      out(i) = std::log(0.5 * grown_box_density + 0.5 * gaussian);
    }
    return out;
  }
};

inline RobustFrame robust_frame(const Eigen::Ref<const Points3>& points) {
  const Eigen::Index n = points.cols();
  // Geometric median (Weiszfeld): robust like the coordinate-wise median, and unlike it,
  // moves with the cloud under rotations. One contiguous array per coordinate, so that the
  // distances vectorise.
  const Eigen::MatrixX3d by_axis = points.transpose();
  const auto distances_to = [&](const Eigen::Vector3d& c) {
    return ((by_axis.col(0).array() - c.x()).square() + (by_axis.col(1).array() - c.y()).square() +
            (by_axis.col(2).array() - c.z()).square()).sqrt();
  };
  // Stops once a step is below 1e-7 of the mean distance: the centre only picks the core.
  Eigen::Vector3d centre = points.rowwise().mean();
  Eigen::ArrayXd distance_to_centre = distances_to(centre);
  const double tolerance = 1e-7 * distance_to_centre.mean();
  for (int it = 0; it < 50; ++it) {
    distance_to_centre = distance_to_centre.max(1e-12).inverse();  // Weiszfeld's weights, in place
    const Eigen::Vector3d next = by_axis.transpose() * distance_to_centre.matrix() / distance_to_centre.sum();
    const bool done = (next - centre).norm() <= tolerance;
    centre = next;
    distance_to_centre = distances_to(centre);
    if (done) break;
  }
  std::vector<double> distance(distance_to_centre.data(), distance_to_centre.data() + n);
  const double cut = 2.5 * median(distance);
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < n; ++i)
    if (distance[static_cast<std::size_t>(i)] <= cut) kept.push_back(i);
  Points3 core(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) core.col(static_cast<Eigen::Index>(i)) = points.col(kept[i]);
  RobustFrame frame;
  frame.axes = principal_axes(core);
  for (int k = 0; k < 3; ++k) {
    std::vector<double> projection(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i)
      projection[i] = frame.axes.axes.col(k).dot(core.col(static_cast<Eigen::Index>(i)) - frame.axes.centroid);
    frame.low(k) = percentile(projection, 0.05);
    frame.high(k) = percentile(projection, 0.95);
  }
  frame.extent = (frame.high - frame.low).maxCoeff();
  // Every point lies in this box, so 1/volume is a density over all of them; each side is at
  // least a thousandth of the extent, so that a nearly flat cloud keeps a finite density.
  const Points3 in_frame = frame.axes.axes.transpose() * (points.colwise() - frame.axes.centroid);
  const Eigen::Vector3d sides =
      (in_frame.rowwise().maxCoeff() - in_frame.rowwise().minCoeff()).cwiseMax(1e-3 * frame.extent).cwiseMax(1e-12);
  frame.box_density = 1.0 / sides.prod();
  // The grown box: the axis-aligned bounding box at twice its size (at least the core's size in
  // each axis), so that on a clean cloud declaring surface points outliers does not pay.
  const Eigen::Vector3d box =
      (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).cwiseMax(0.5 * frame.extent).cwiseMax(1e-9);
  frame.grown_box_density = 1.0 / (2.0 * box).prod();
  frame.mean = points.rowwise().mean();
  const Points3 centred = points.colwise() - frame.mean;
  const Eigen::Matrix3d covariance = centred * centred.transpose() / static_cast<double>(n) +
                                     Eigen::Matrix3d::Identity() * (1e-6 * frame.extent * frame.extent);
  frame.covariance_inverse = covariance.inverse();
  frame.gaussian_log_norm = -0.5 * std::log(std::pow(2.0 * std::numbers::pi, 3) * covariance.determinant());
  return frame;
}

inline void check_input(const Eigen::Ref<const Points3>& points, int parameters) {
  require_finite_points(points, "point cloud to fit");
  if (points.cols() < parameters) {
    throw Error("point cloud to fit has " + std::to_string(points.cols()) + " points, fewer than the model's " +
                std::to_string(parameters) + " parameters");
  }
  const PrincipalAxes axes = principal_axes(points);
  const double largest = axes.variances(0);
  if (!(largest > 0.0)) throw Error("point cloud to fit is degenerate: all points coincide");
  if (axes.variances(1) <= 1e-12 * largest) throw Error("point cloud to fit is degenerate: the points are collinear");
  if (axes.variances(2) <= 1e-14 * largest) throw Error("point cloud to fit is degenerate: the points are coplanar");
}

inline Eigen::Matrix3d rotation_about(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

struct Candidate {
  ShapeState<7> state;  // shape block padded to 7 (deformation parameters last)
  EstimatorReport report;
  ModelKind kind = ModelKind::superellipsoid;
};

template <class Model>
class ModelFitter {
 public:
  static constexpr int K = Model::kShapeParameters;
  using Residual = typename ResidualFor<Model>::type;
  using State = ShapeState<K>;

  ModelFitter(const RobustFrame& frame, const FitOptions& options) : frame_(frame), options_(options) {
    Eigen::Matrix<double, K, 1> lower, upper;
    const double smallest = std::max(1e-4 * frame.extent, 1e-6), largest = 3.0 * frame.extent;
    lower.template head<5>() << smallest, smallest, smallest, options.exponent_min, options.exponent_min;
    upper.template head<5>() << largest, largest, largest, options.exponent_max, options.exponent_max;
    if constexpr (Model::kind == ModelKind::tapered_superellipsoid) {
      lower.template tail<2>().setConstant(-0.95);
      upper.template tail<2>().setConstant(0.95);
    }
    if constexpr (Model::kind == ModelKind::bent_superellipsoid) {
      lower.template tail<2>() << -1.0 / frame.extent, -4.0 * std::numbers::pi;
      upper.template tail<2>() << 1.0 / frame.extent, 4.0 * std::numbers::pi;
    }
    lower_ = lower;
    upper_ = upper;
  }

  Candidate run(const Eigen::Ref<const Points3>& points, const State& start, int& iterations, int& runs,
                bool refine = false, int max_em_iterations = 0) {
    State state = start;
    EstimatorOptions settings = refine ? options_.refine_estimator : options_.explore_estimator;
    if (max_em_iterations > 0) settings.max_em_iterations = max_em_iterations;
    settings.min_sigma = options_.min_sigma_over_extent * frame_.extent;  // unit-free
    Workspace& w = workspace_for(points);
    const EstimatorReport report = w.estimator->run(points, state, w.log_outlier_density, settings);
    last_ = w.estimator.get();
    iterations += report.lm_iterations;
    ++runs;
    Candidate c;
    c.kind = Model::kind;
    c.report = report;
    c.state.shape.setZero();
    c.state.shape.template head<K>() = state.shape;
    c.state.world_R_shape = state.world_R_shape;
    c.state.world_t_shape = state.world_t_shape;
    return c;
  }

  static State from(const Candidate& c) {
    State s;
    s.shape = c.state.shape.template head<K>();
    s.world_R_shape = c.state.world_R_shape;
    s.world_t_shape = c.state.world_t_shape;
    return s;
  }

  /// The estimator of the last run (its weights are that run's posteriors).
  Estimator<Residual>& estimator() { return *last_; }

 private:
  // One estimator per point set (explore, probe, refine): each keeps its buffers at its own size
  // and the set's outlier densities, so alternating runs neither reallocate nor recompute them.
  struct Workspace {
    const double* data = nullptr;
    Eigen::Index cols = 0, stride = 0;
    std::unique_ptr<Estimator<Residual>> estimator;
    Eigen::VectorXd log_outlier_density;
  };
  Workspace& workspace_for(const Eigen::Ref<const Points3>& points) {
    for (auto& w : workspaces_)
      if (w.data == points.data() && w.cols == points.cols() && w.stride == points.outerStride()) return w;
    Workspace& w = workspaces_.emplace_back();
    w.data = points.data();
    w.cols = points.cols();
    w.stride = points.outerStride();
    w.estimator = std::make_unique<Estimator<Residual>>(Residual{}, lower_, upper_);
    w.log_outlier_density = frame_.log_outlier_density(points, options_.outlier_model);
    return w;
  }

  const RobustFrame& frame_;
  const FitOptions& options_;
  Eigen::Matrix<double, K, 1> lower_, upper_;
  std::vector<Workspace> workspaces_;
  Estimator<Residual>* last_ = nullptr;
};

/// Starts for closed shapes: each principal axis as z, sphere-like exponents, PCA extents.
inline std::vector<ShapeState<5>> closed_starts(const RobustFrame& frame) {
  std::vector<ShapeState<5>> starts;
  const Eigen::Vector3d half = 0.5 * (frame.high - frame.low).cwiseMax(1e-3 * frame.extent);
  const Eigen::Vector3d mid = 0.5 * (frame.high + frame.low);
  const Eigen::Vector3d centre = frame.axes.centroid + frame.axes.axes * mid;
  for (int z = 0; z < 3; ++z) {
    const int x = (z + 1) % 3, y = (z + 2) % 3;
    ShapeState<5> s;
    s.world_R_shape.col(0) = frame.axes.axes.col(x);
    s.world_R_shape.col(1) = frame.axes.axes.col(y);
    s.world_R_shape.col(2) = frame.axes.axes.col(z);
    s.world_t_shape = centre;
    s.shape << half(x), half(y), half(z), 1.0, 1.0;
    starts.push_back(s);
  }
  return starts;
}

/// Starts for the open superparaboloid: each principal axis, both signs, as the opening axis.
inline std::vector<ShapeState<5>> open_starts(const RobustFrame& frame) {
  std::vector<ShapeState<5>> starts;
  const Eigen::Vector3d half = 0.5 * (frame.high - frame.low).cwiseMax(1e-3 * frame.extent);
  for (int z = 0; z < 3; ++z) {
    for (const double sign : {1.0, -1.0}) {
      const int x = (z + 1) % 3, y = (z + 2) % 3;
      ShapeState<5> s;
      s.world_R_shape.col(0) = frame.axes.axes.col(x);
      s.world_R_shape.col(1) = sign * frame.axes.axes.col(y);
      s.world_R_shape.col(2) = sign * frame.axes.axes.col(z);
      Eigen::Vector3d apex_local = 0.5 * (frame.high + frame.low);
      apex_local(z) = sign > 0 ? frame.low(z) : frame.high(z);
      s.world_t_shape = frame.axes.centroid + frame.axes.axes * apex_local;
      s.shape << half(x), half(y), 2.0 * half(z), 1.0, 1.0;
      starts.push_back(s);
    }
  }
  return starts;
}

/// Semi-axes from the extent of the (inlier-weighted) points along the state's axes: the vertex
/// of a superellipse lies on its axis whatever the exponent, so this holds for boxes and diamonds.
inline void scales_from_extent(ShapeState<5>& s, const Eigen::Ref<const Points3>& points, const Eigen::VectorXd& weights) {
  for (int k = 0; k < 3; ++k) {
    std::vector<double> extent;
    extent.reserve(static_cast<std::size_t>(points.cols()));
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      if (weights(i) < 0.5) continue;
      extent.push_back(std::abs(s.world_R_shape.col(k).dot(points.col(i) - s.world_t_shape)));
    }
    if (extent.size() >= 8) s.shape(k) = std::max(percentile(extent, 0.98), 1e-3 * s.shape.head<3>().maxCoeff());
  }
}

/// EMS-style similarity candidates of a superellipsoid: e -> 2 - e with a 45 degree turn about the
/// axis whose cross-section the exponent shapes (a box and a diamond look alike to a local
/// method), with the semi-axes read off the inliers along the turned axes.
inline std::vector<ShapeState<5>> similar_shapes(const ShapeState<5>& s, const Eigen::Ref<const Points3>& points,
                                                 const Eigen::VectorXd& weights) {
  std::vector<ShapeState<5>> out;
  {  // cross-section in xy: e2 -> 2 - e2, turn about z
    ShapeState<5> c = s;
    c.shape(4) = 2.0 - s.shape(4);
    c.world_R_shape = s.world_R_shape * rotation_about(2, std::numbers::pi / 4);
    scales_from_extent(c, points, weights);
    out.push_back(c);
  }
  for (int axis : {0, 1}) {  // profile: e1 -> 2 - e1, turn about x or y
    ShapeState<5> c = s;
    c.shape(3) = 2.0 - s.shape(3);
    c.world_R_shape = s.world_R_shape * rotation_about(axis, std::numbers::pi / 4);
    scales_from_extent(c, points, weights);
    out.push_back(c);
  }
  return out;
}

/// A superparaboloid's surface is unchanged by a1,a2 -> l a1,a2 and a3 -> l^(2/e1) a3; only its
/// rim height a3 moves, and distances do not pin it from above (nothing penalises surface that
/// no point lies on). So the rim is put where the data ends: at the highest inlier.
inline void rim_at_data(Candidate& c, const Eigen::Ref<const Points3>& points, const Eigen::VectorXd& weights) {
  double top = 0.0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    if (weights(i) <= 0.5) continue;
    top = std::max(top, c.state.world_R_shape.col(2).dot(points.col(i) - c.state.world_t_shape));
  }
  const double a3 = c.state.shape(2), e1 = c.state.shape(3);
  if (!(top > 0.0) || !(a3 > 0.0)) return;
  const double lambda = std::pow(top / a3, e1 / 2.0);
  c.state.shape(0) *= lambda;
  c.state.shape(1) *= lambda;
  c.state.shape(2) = top;
}

/// The same superellipsoid re-labelled so that its longest semi-axis is z (right-handed frame).
inline ShapeState<5> longest_axis_as_z(const ShapeState<5>& s) {
  int z = 0;
  s.shape.head<3>().maxCoeff(&z);
  if (z == 2) return s;
  const int x = (z + 1) % 3, y = (z + 2) % 3;
  ShapeState<5> out = s;
  out.world_R_shape.col(0) = s.world_R_shape.col(x);
  out.world_R_shape.col(1) = s.world_R_shape.col(y);
  out.world_R_shape.col(2) = s.world_R_shape.col(z);
  out.shape.head<3>() << s.shape(x), s.shape(y), s.shape(z);
  out.shape(3) = 1.0;  // the profile exponent belongs to the old z: restart it round
  out.shape(4) = s.shape(4);
  return out;
}

inline SuperquadricModel to_model(const Candidate& c) {
  SuperquadricModel m;
  m.kind = c.kind;
  m.scale = c.state.shape.head<3>();
  m.e1 = c.state.shape(3);
  m.e2 = c.state.shape(4);
  if (c.kind == ModelKind::tapered_superellipsoid) {
    m.taper_x = c.state.shape(5);
    m.taper_y = c.state.shape(6);
  } else if (c.kind == ModelKind::bent_superellipsoid) {
    m.bend_curvature = c.state.shape(5);
    m.bend_angle = std::remainder(c.state.shape(6), 2.0 * std::numbers::pi);
  }
  m.world_T_shape.linear() = c.state.world_R_shape;
  m.world_T_shape.translation() = c.state.world_t_shape;
  return m;
}

inline bool better(const Candidate& a, const Candidate& b) {
  return a.report.negative_log_likelihood < b.report.negative_log_likelihood;
}

/// Every other point of `points` (a strided view, no copy): the set short probes run on.
inline Eigen::Map<const Points3, 0, Eigen::OuterStride<>> probe_view(const Points3& points) {
  return {points.data(), 3, (points.cols() + 1) / 2, Eigen::OuterStride<>(6)};
}

/// The best of several starts on `explore`: each start first gets a short probe on every other
/// point, and only those within `probe_margin` nats per point of the best probe run on. Starts
/// in a wrong basin spend most of their EM steps going nowhere; a probe tells them apart.
template <class Model>
Candidate best_of_starts(ModelFitter<Model>& fitter, const std::vector<ShapeState<Model::kShapeParameters>>& starts,
                         const Points3& explore, const FitOptions& options, int& iterations, int& runs) {
  const auto probe = probe_view(explore);
  std::vector<Candidate> probed;
  double best_probe = std::numeric_limits<double>::infinity();
  for (const auto& start : starts) {
    probed.push_back(fitter.run(probe, start, iterations, runs, false, options.probe_iterations));
    best_probe = std::min(best_probe, probed.back().report.negative_log_likelihood);
  }
  Candidate best;
  bool first = true;
  for (const auto& p : probed) {
    if ((p.report.negative_log_likelihood - best_probe) / static_cast<double>(probe.cols()) > options.probe_margin) continue;
    Candidate c = fitter.run(explore, ModelFitter<Model>::from(p), iterations, runs);
    if (first || better(c, best)) best = c;
    first = false;
  }
  return best;
}

inline int parameter_count(ModelKind kind) {
  return kind == ModelKind::tapered_superellipsoid || kind == ModelKind::bent_superellipsoid ? 13 : 11;
}

/// Ceres backend: bounded Levenberg-Marquardt with a Cauchy loss from the same starts.
template <class Model>
Candidate refine_with_ceres(const Eigen::Ref<const Points3>& points, const ShapeState<Model::kShapeParameters>& start,
                            const RobustFrame& frame, const FitOptions& options, int& iterations) {
  constexpr int K = Model::kShapeParameters;
  double shape[K];
  for (int k = 0; k < K; ++k) shape[k] = start.shape(k);
  double pose[6];
  for (int k = 0; k < 3; ++k) pose[k] = start.world_t_shape(k);
  const Eigen::AngleAxisd aa(start.world_R_shape);
  for (int k = 0; k < 3; ++k) pose[3 + k] = aa.angle() * aa.axis()(k);
  ceres::Problem problem;
  const double scale = 0.05 * frame.extent;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<RadialResidual<Model>, 1, K, 6>(
        new RadialResidual<Model>{points.col(i)});
    problem.AddResidualBlock(cost, new ceres::CauchyLoss(scale), shape, pose);
  }
  const double smallest = std::max(1e-4 * frame.extent, 1e-6), largest = 3.0 * frame.extent;
  for (int k = 0; k < 3; ++k) {
    problem.SetParameterLowerBound(shape, k, smallest);
    problem.SetParameterUpperBound(shape, k, largest);
  }
  for (int k = 3; k < 5; ++k) {
    problem.SetParameterLowerBound(shape, k, options.exponent_min);
    problem.SetParameterUpperBound(shape, k, options.exponent_max);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 100;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  iterations += static_cast<int>(summary.iterations.size());
  Candidate c;
  c.kind = Model::kind;
  c.state.shape.setZero();
  for (int k = 0; k < K; ++k) c.state.shape(k) = shape[k];
  c.state.world_t_shape = Eigen::Vector3d(pose[0], pose[1], pose[2]);
  const Eigen::Vector3d w(pose[3], pose[4], pose[5]);
  c.state.world_R_shape = w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                                       : Eigen::Matrix3d::Identity();
  c.report.negative_log_likelihood = summary.final_cost;
  return c;
}

/// Every closed start on the exploration set, then similarity switches (EMS-style) from every
/// result still improving, each one probed for a few EM steps first; the best candidate found.
inline Candidate explore_closed(ModelFitter<SuperellipsoidModel>& fitter, const RobustFrame& frame, const Points3& explore,
                                const FitOptions& options, int& iterations, int& runs) {
  struct Explored {
    Candidate candidate;
    Eigen::VectorXd weights;
  };
  std::vector<Explored> pool;
  for (const auto& start : closed_starts(frame)) {
    Candidate c = fitter.run(explore, start, iterations, runs);
    pool.push_back({c, fitter.estimator().weights()});
  }
  Candidate best = pool.front().candidate;
  for (const auto& e : pool)
    if (better(e.candidate, best)) best = e.candidate;
  // Starts that ended in the same solution (same likelihood, same semi-axes as a set) switch once.
  auto same_solution = [&](const Candidate& a, const Candidate& b) {
    Eigen::Vector3d sa = a.state.shape.head<3>(), sb = b.state.shape.head<3>();
    std::sort(sa.data(), sa.data() + 3);
    std::sort(sb.data(), sb.data() + 3);
    return std::abs(a.report.negative_log_likelihood - b.report.negative_log_likelihood) < 1e-3 * static_cast<double>(explore.cols()) &&
           (sa - sb).norm() < 1e-2 * sa.norm();
  };
  std::vector<Explored> distinct;
  for (const auto& e : pool) {
    bool seen = false;
    for (const auto& d : distinct) seen = seen || same_solution(d.candidate, e.candidate);
    if (!seen) distinct.push_back(e);
  }
  pool = std::move(distinct);
  const auto probe_points = probe_view(explore);
  for (int round = 0; options.similarity_switching && round < options.switch_rounds && !pool.empty(); ++round) {
    std::vector<Explored> improved;
    for (const auto& e : pool) {
      if (e.candidate.report.negative_log_likelihood - best.report.negative_log_likelihood >
          options.switch_source_margin * static_cast<double>(explore.cols()))
        continue;
      const double margin = 1e-6 * static_cast<double>(explore.cols());
      for (const auto& similar : similar_shapes(ModelFitter<SuperellipsoidModel>::from(e.candidate), explore, e.weights)) {
        // A short probe first: switches that are far behind after a few EM steps are dropped.
        Candidate c = fitter.run(probe_points, similar, iterations, runs, false, options.probe_iterations);
        const double behind = c.report.negative_log_likelihood / static_cast<double>(probe_points.cols()) -
                              e.candidate.report.negative_log_likelihood / static_cast<double>(explore.cols());
        if (behind > options.probe_margin) continue;
        c = fitter.run(explore, ModelFitter<SuperellipsoidModel>::from(c), iterations, runs);
        if (c.report.negative_log_likelihood < e.candidate.report.negative_log_likelihood - margin) {
          if (better(c, best)) best = c;
          improved.push_back({c, fitter.estimator().weights()});
        }
      }
    }
    pool = std::move(improved);
  }
  return best;
}

/// The closed models' finals on the refinement set: the superellipsoid explored, and the tapered
/// and bent ones started from it with its longest axis as z (they act along z), as asked.
inline void closed_finals(const RobustFrame& frame, const Points3& explore, const Points3& refine, const FitOptions& options, int& iterations,
                          int& runs, std::vector<Candidate>& finals) {
  ModelFitter<SuperellipsoidModel> fitter(frame, options);
  const Candidate base = explore_closed(fitter, frame, explore, options, iterations, runs);
  if (options.model != ModelChoice::tapered_superellipsoid && options.model != ModelChoice::bent_superellipsoid) {
    finals.push_back(fitter.run(refine, ModelFitter<SuperellipsoidModel>::from(base), iterations, runs, true));
  }
  const bool any_closed = options.model == ModelChoice::automatic || options.model == ModelChoice::closed_automatic;
  const bool taper = any_closed || options.model == ModelChoice::tapered_superellipsoid;
  const bool bend = any_closed || options.model == ModelChoice::bent_superellipsoid;
  const ShapeState<5> along = longest_axis_as_z(ModelFitter<SuperellipsoidModel>::from(base));
  if (taper) {
    ModelFitter<TaperedSuperellipsoidModel> tapered(frame, options);
    std::vector<ShapeState<7>> starts;
    for (int k = 0; k < 3; ++k) {  // no taper, and tapering either way
      ShapeState<7>& s = starts.emplace_back();
      s.shape << along.shape, 0.3 * (k - 1), 0.3 * (k - 1);
      s.world_R_shape = along.world_R_shape;
      s.world_t_shape = along.world_t_shape;
    }
    const Candidate best_tapered = best_of_starts(tapered, starts, explore, options, iterations, runs);
    finals.push_back(tapered.run(refine, ModelFitter<TaperedSuperellipsoidModel>::from(best_tapered), iterations, runs, true));
  }
  if (bend) {
    ModelFitter<BentSuperellipsoidModel> bent(frame, options);
    std::vector<ShapeState<7>> starts;
    for (int k = 0; k < 4; ++k) {  // a slight bend towards each side
      ShapeState<7>& s = starts.emplace_back();
      s.shape << along.shape, 0.3 / along.shape(2), k * std::numbers::pi / 2;
      s.world_R_shape = along.world_R_shape;
      s.world_t_shape = along.world_t_shape;
    }
    const Candidate best_bent = best_of_starts(bent, starts, explore, options, iterations, runs);
    finals.push_back(bent.run(refine, ModelFitter<BentSuperellipsoidModel>::from(best_bent), iterations, runs, true));
  }
}

/// The comparison path: Ceres from each closed start on the refinement set, best final cost.
inline Candidate ceres_final(const RobustFrame& frame, const Points3& refine, const FitOptions& options, int& iterations, int& runs) {
  if (options.model != ModelChoice::superellipsoid) throw Error("the Ceres backend fits superellipsoids only");
  Candidate best;
  best.report.negative_log_likelihood = std::numeric_limits<double>::infinity();
  for (const auto& start : closed_starts(frame)) {
    Candidate c = refine_with_ceres<SuperellipsoidModel>(refine, start, frame, options, iterations);
    ++runs;
    if (better(c, best)) best = c;
  }
  return best;
}

/// The residual statistics over the whole cloud with the chosen model: an inlier is within 3
/// sigma of the surface (or, without a mixture's sigma, within 5 % of the size).
inline void residual_statistics(const Eigen::Ref<const Points3>& cloud, const SuperquadricModel& model, double sigma, double extent,
                                FitStatistics& out) {
  double sum2 = 0.0, sum_abs = 0.0;
  Eigen::Index inliers = 0;
  const double gate = sigma > 0.0 ? 3.0 * sigma : 0.05 * extent;
  Eigen::VectorXd radial(cloud.cols());
  if (model.kind == ModelKind::superellipsoid) {  // the vectorised residual
    const Points3 shape_points = model.world_T_shape.inverse() * cloud;
    const double shape[5] = {model.scale.x(), model.scale.y(), model.scale.z(), model.e1, model.e2};
    SuperellipsoidAnalyticResidual().evaluate(shape, shape_points, radial, nullptr);
  } else {
    visit(model, [&](const auto& posed) {
      for (Eigen::Index i = 0; i < cloud.cols(); ++i) radial(i) = posed.radial_distance(cloud.col(i));
    });
  }
  for (const double r : radial) {
    if (std::abs(r) <= gate) {
      ++inliers;
      sum2 += r * r;
      sum_abs += std::abs(r);
    }
  }
  out.inlier_ratio = static_cast<double>(inliers) / static_cast<double>(cloud.cols());
  out.rms_radial = inliers > 0 ? std::sqrt(sum2 / static_cast<double>(inliers)) : 0.0;
  out.mean_abs_radial = inliers > 0 ? sum_abs / static_cast<double>(inliers) : 0.0;
  out.sigma = sigma;
}

}  // namespace detail

TOOLUSE_INLINE FitResult fit(const Eigen::Ref<const Points3>& cloud, const FitOptions& options) {
  using namespace detail;
  const auto started = std::chrono::steady_clock::now();
  const bool wants_deformed = options.model == ModelChoice::automatic || options.model == ModelChoice::closed_automatic ||
                              options.model == ModelChoice::tapered_superellipsoid ||
                              options.model == ModelChoice::bent_superellipsoid;
  check_input(cloud, wants_deformed ? 13 : 11);
  if (!(options.exponent_min > 0.0 && options.exponent_min < options.exponent_max && options.exponent_max <= 2.0)) {
    throw Error("fit options: exponents must satisfy 0 < exponent_min < exponent_max <= 2");
  }
  if (options.max_explore_points < 20 || options.max_final_points < options.max_explore_points) {
    throw Error("fit options: need max_explore_points >= 20 and max_final_points >= max_explore_points");
  }
  const RobustFrame frame = robust_frame(cloud);
  const Points3 explore = subsample(cloud, options.max_explore_points, options.seed);
  const Points3 refine = subsample(cloud, options.max_final_points, options.seed + 1);

  int iterations = 0, runs = 0;
  std::vector<Candidate> finals;
  if (options.backend == FitBackend::ceres) {
    finals.push_back(ceres_final(frame, refine, options, iterations, runs));
  } else {
    if (options.model != ModelChoice::superparaboloid) closed_finals(frame, explore, refine, options, iterations, runs, finals);
    if (options.model == ModelChoice::superparaboloid || options.model == ModelChoice::automatic) {
      ModelFitter<SuperparaboloidModel> fitter(frame, options);
      const Candidate best = best_of_starts(fitter, open_starts(frame), explore, options, iterations, runs);
      Candidate open = fitter.run(refine, ModelFitter<SuperparaboloidModel>::from(best), iterations, runs, true);
      rim_at_data(open, refine, fitter.estimator().weights());
      finals.push_back(open);
    }
  }

  // Model selection: BIC on the refinement set (the same points for every candidate).
  const double log_n = std::log(static_cast<double>(refine.cols()));
  const Candidate* chosen = nullptr;
  double chosen_bic = std::numeric_limits<double>::infinity();
  for (const auto& c : finals) {
    const double bic = 2.0 * c.report.negative_log_likelihood + parameter_count(c.kind) * log_n;
    if (chosen == nullptr || bic < chosen_bic) {
      chosen = &c;
      chosen_bic = bic;
    }
  }
  FitResult result;
  result.model = to_model(*chosen);
  result.iterations = iterations;
  result.starts = runs;
  result.status = chosen->report.em_iterations >= options.refine_estimator.max_em_iterations ? FitStatus::iteration_limit
                                                                                      : FitStatus::converged;
  const double sigma = options.backend == FitBackend::native ? chosen->report.sigma : 0.0;
  residual_statistics(cloud, result.model, sigma, frame.extent, result.residuals);
  result.residuals.bic = chosen_bic;
  result.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace tooluse::superquadric
