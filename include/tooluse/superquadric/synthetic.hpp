#pragma once
// The synthetic recovery protocol of EMS (Liu et al., CVPR 2022) as a generator with fixed seeds,
// and its success measure, so that tests and benchmarks score fits the same way.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>
#include <string_view>
#include <vector>

#include "tooluse/core/random.hpp"
#include "tooluse/superquadric/model.hpp"
#include "tooluse/superquadric/sampling.hpp"

namespace tooluse::superquadric {

/// EMS's five conditions, then one of clutter as a scan's segmentation leaves it: stray points
/// crowded near the object rather than EMS's wide Gaussian around its centre.
enum class RecoveryCondition { complete, partial, partial_noise, partial_noise_outliers, complete_outliers, partial_noise_clutter };

inline std::string_view to_string(RecoveryCondition c) {
  switch (c) {
    case RecoveryCondition::complete: return "complete";
    case RecoveryCondition::partial: return "partial";
    case RecoveryCondition::partial_noise: return "partial+noise";
    case RecoveryCondition::partial_noise_outliers: return "partial+noise+outliers";
    case RecoveryCondition::complete_outliers: return "complete+outliers";
    case RecoveryCondition::partial_noise_clutter: return "partial+noise+clutter";
  }
  return "unknown";
}

/// How the protocol's surface is sampled: at equal arc length 0.2 (the project's sampler), or
/// densely and then thinned to the centroid of each occupied cell of a 0.2-unit grid, as a voxel
/// filter does (fewer, less regular points: a point's neighbours are 0.2 to 0.35 away), or on a
/// regular grid of the parametric form (η, ω) with as many points as the arc-length sampling has:
/// points crowd at a sharp shape's edges and corners and thin out on its flat sides.
enum class RecoverySampling { arc_length, grid, parametric_grid };

inline std::string_view to_string(RecoverySampling s) {
  switch (s) {
    case RecoverySampling::arc_length: return "arc-length";
    case RecoverySampling::grid: return "grid";
    case RecoverySampling::parametric_grid: return "parametric-grid";
  }
  return "unknown";
}

/// The surface of `m` at a regular (η, ω) grid: rings × segments points (η in [-π/2, π/2] by
/// `rings`, ω in [-π, π) by `segments`).
inline Points3 parametric_grid(const SuperquadricModel& m, int rings = 60, int segments = 120) {
  return visit(m, [&](const auto& posed) { return Points3(triangle_mesh(posed, rings - 1, segments).vertices); });
}

/// The centroid of the points in each occupied cube of side `cell`, in the order of the cells.
inline Points3 thin_on_grid(const Points3& points, double cell) {
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> cells;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector3d p = points.col(i);
    auto& [sum, count] = cells[{std::lround(std::floor(p.x() / cell)), std::lround(std::floor(p.y() / cell)),
                                std::lround(std::floor(p.z() / cell))}];
    if (count == 0) sum.setZero();
    sum += p;
    ++count;
  }
  Points3 out(3, static_cast<Eigen::Index>(cells.size()));
  Eigen::Index k = 0;
  for (const auto& [key, value] : cells) out.col(k++) = value.first / value.second;
  return out;
}

/// `points` and 40 % as many again, the i-th of them drawn by `draw(i)`.
template <class Draw>
Points3 with_stray_points(const Points3& points, Draw draw) {
  const auto extra = static_cast<Eigen::Index>(0.4 * static_cast<double>(points.cols()));
  Points3 with(3, points.cols() + extra);
  with.leftCols(points.cols()) = points;
  for (Eigen::Index i = 0; i < extra; ++i) with.col(points.cols() + i) = draw(i);
  return with;
}

struct RecoveryCase {
  SuperquadricModel truth;
  Points3 cloud;
};

/// A uniformly random rotation (normalised Gaussian quaternion).
/// Components are drawn in sequenced statements, last first: arguments of one call have no
/// evaluation order, so compilers would otherwise draw different cases from the same seed.
inline Eigen::Matrix3d random_rotation(Rng& rng) {
  const double z = rng.normal(), y = rng.normal(), x = rng.normal(), w = rng.normal();
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

/// Uniform in [lo, hi]^3, drawn last component first (see random_rotation).
inline Eigen::Vector3d uniform_vector(Rng& rng, double lo, double hi) {
  const double z = rng.uniform(lo, hi), y = rng.uniform(lo, hi), x = rng.uniform(lo, hi);
  return {x, y, z};
}

/// One case of the protocol: e ~ U[0.004, 2.004], a ~ U[0.5, 2.5], random rotation,
/// t ~ U[-0.1, 0.1]^3, surface sampled at arc length 0.2 (or thinned on a 0.2 grid, or on a
/// parametric grid of as many points); partial = the 60 % of points nearest a
/// random surface point; noise = U[-0.05 a1, 0.05 a1] per coordinate; outliers = N(t, 2 I), 40 %
/// of the point count added. Clutter: 40 % added too, half uniform in the points' bounding box grown
/// by half on each side, half from a Gaussian with the points' own mean and covariance.
inline RecoveryCase make_recovery_case(RecoveryCondition condition, std::uint64_t seed,
                                       RecoverySampling sampling = RecoverySampling::arc_length) {
  Rng rng(seed);
  RecoveryCase out;
  SuperquadricModel& m = out.truth;
  m.kind = ModelKind::superellipsoid;
  m.e1 = rng.uniform(0.004, 2.004);
  m.e2 = rng.uniform(0.004, 2.004);
  m.scale = uniform_vector(rng, 0.5, 2.5);
  m.world_T_shape.linear() = random_rotation(rng);
  m.world_T_shape.translation() = uniform_vector(rng, -0.1, 0.1);
  const Superellipsoid<double> shape{m.scale, m.e1, m.e2};
  constexpr double kSpacing = 0.2;
  Points3 points;
  if (sampling == RecoverySampling::grid) {
    points = thin_on_grid(m.world_T_shape * sample_surface(shape, kSpacing / 8), kSpacing);
  } else {
    points = m.world_T_shape * sample_surface(shape, kSpacing);
    if (sampling == RecoverySampling::parametric_grid) {
      const int rings = std::max(4, static_cast<int>(std::lround(std::sqrt(static_cast<double>(points.cols()) / 2.0))));
      points = parametric_grid(m, rings, 2 * rings);
    }
  }

  const bool partial = condition == RecoveryCondition::partial || condition == RecoveryCondition::partial_noise ||
                       condition == RecoveryCondition::partial_noise_outliers || condition == RecoveryCondition::partial_noise_clutter;
  if (partial) {
    const Eigen::Vector3d seed_point = points.col(static_cast<Eigen::Index>(rng.index(static_cast<std::uint64_t>(points.cols()))));
    std::vector<Eigen::Index> order(static_cast<std::size_t>(points.cols()));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    const auto keep = static_cast<Eigen::Index>(0.6 * static_cast<double>(points.cols()));
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return (points.col(a) - seed_point).squaredNorm() < (points.col(b) - seed_point).squaredNorm();
    });
    Points3 kept(3, keep);
    for (Eigen::Index i = 0; i < keep; ++i) kept.col(i) = points.col(order[static_cast<std::size_t>(i)]);
    points = kept;
  }
  if (condition == RecoveryCondition::partial_noise || condition == RecoveryCondition::partial_noise_outliers ||
      condition == RecoveryCondition::partial_noise_clutter) {
    const double amplitude = 0.05 * m.scale.x();
    for (Eigen::Index i = 0; i < points.cols(); ++i)
      for (int d = 0; d < 3; ++d) points(d, i) += rng.uniform(-amplitude, amplitude);
  }
  if (condition == RecoveryCondition::partial_noise_outliers || condition == RecoveryCondition::complete_outliers) {
    const Eigen::Vector3d t = m.world_T_shape.translation();
    points = with_stray_points(points, [&](Eigen::Index) {
      Eigen::Vector3d p;
      for (int d = 0; d < 3; ++d) p(d) = t(d) + std::sqrt(2.0) * rng.normal();
      return p;
    });
  }
  if (condition == RecoveryCondition::partial_noise_clutter) {
    const Eigen::Vector3d low = points.rowwise().minCoeff(), high = points.rowwise().maxCoeff();
    const Eigen::Vector3d mean = points.rowwise().mean();
    const Points3 centred = points.colwise() - mean;
    const Eigen::Matrix3d spread = (centred * centred.transpose() / static_cast<double>(points.cols())).llt().matrixL();
    points = with_stray_points(points, [&](Eigen::Index i) -> Eigen::Vector3d {
      if (i % 2 == 0) return low + uniform_vector(rng, -0.5, 1.5).cwiseProduct(high - low);
      const double z = rng.normal(), y = rng.normal(), x = rng.normal();
      return mean + spread * Eigen::Vector3d(x, y, z);
    });
  }
  out.cloud = points;
  return out;
}

namespace detail {
inline double square_of(double x) { return x * x; }

inline double mean_nearest_distance(const Points3& from, const Points3& to) {
  double total = 0.0;
  for (Eigen::Index i = 0; i < from.cols(); ++i) total += std::sqrt((to.colwise() - from.col(i)).colwise().squaredNorm().minCoeff());
  return total / static_cast<double>(from.cols());
}
}  // namespace detail

/// The protocol's error: symmetric mean nearest-neighbour distance between densely sampled
/// surfaces, divided by the mean semi-axis of `truth`. Success is below 0.05.
/// Each direction measures from about `samples` points to a four times denser sampling of the
/// other surface, so that two samplings of one surface score near 0 rather than at their spacing.
inline double recovery_error(const SuperquadricModel& truth, const SuperquadricModel& fitted, int samples = 1500) {
  auto dense = [&](const SuperquadricModel& m, int count) {
    return visit(m, [&](const auto& posed) {
      const double area_guess = 4.0 * std::numbers::pi * std::pow(m.scale.prod(), 2.0 / 3.0);
      return sample_surface(posed, std::sqrt(area_guess / count));
    });
  };
  const double to_fitted = detail::mean_nearest_distance(dense(truth, samples), dense(fitted, 4 * samples));
  const double to_truth = detail::mean_nearest_distance(dense(fitted, samples), dense(truth, 4 * samples));
  return 0.5 * (to_fitted + to_truth) / truth.scale.mean();
}

/// How a fit is scored against the truth: both surfaces sampled at equal arc length (each point
/// stands for the same area), or on a regular grid of the parametric form, as EMS's own scripts
/// score (η in [-π/2, π/2] by `rings`, ω in [-π, π) by `segments`). The grid puts far more points
/// on a sharp shape's edges and corners, so a fit that rounds them off scores worse there.
enum class RecoveryScoring { arc_length, parametric_grid };

inline std::string_view to_string(RecoveryScoring s) { return s == RecoveryScoring::parametric_grid ? "parametric-grid" : "arc-length"; }

namespace detail {
/// The mean distance from each point of `from` to its nearest point of `to`, found through a
/// hash of cubic cells (side: 1/64 of the diagonal of `to`), searched ring by ring outwards until
/// no nearer point can lie beyond the rings searched.
inline double mean_nearest_distance_hashed(const Points3& from, const Points3& to) {
  const Eigen::Vector3d low = to.rowwise().minCoeff(), high = to.rowwise().maxCoeff();
  const double cell = std::max((high - low).norm() / 64.0, 1e-12);
  using Key = std::tuple<long, long, long>;
  auto key_of = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = ((p - low) / cell).array().floor();
    return Key{static_cast<long>(c.x()), static_cast<long>(c.y()), static_cast<long>(c.z())};
  };
  std::map<Key, std::vector<Eigen::Index>> cells;
  for (Eigen::Index j = 0; j < to.cols(); ++j) cells[key_of(to.col(j))].push_back(j);
  const long span = 66;  // every cell of `to` lies within this many of any cell inside its box
  double total = 0.0;
  for (Eigen::Index i = 0; i < from.cols(); ++i) {
    const Eigen::Vector3d p = from.col(i);
    const auto [cx, cy, cz] = key_of(p);
    double best2 = std::numeric_limits<double>::infinity();
    for (long ring = 0;; ++ring) {
      for (long x = cx - ring; x <= cx + ring; ++x)
        for (long y = cy - ring; y <= cy + ring; ++y)
          for (long z = cz - ring; z <= cz + ring; ++z) {
            if (std::max({std::abs(x - cx), std::abs(y - cy), std::abs(z - cz)}) != ring) continue;  // the ring's shell only
            const auto it = cells.find(Key{x, y, z});
            if (it == cells.end()) continue;
            for (const Eigen::Index j : it->second) best2 = std::min(best2, (to.col(j) - p).squaredNorm());
          }
      // a point beyond this ring is at least ring * cell away
      if (best2 <= square_of(static_cast<double>(ring) * cell) || ring > span + std::abs(cx) + std::abs(cy) + std::abs(cz)) break;
    }
    total += std::sqrt(best2);
  }
  return total / static_cast<double>(from.cols());
}
}  // namespace detail

/// recovery_error with the chosen scoring: arc length as above, or the mean of the two directed
/// mean nearest-neighbour distances between the two 60 × 120 parametric grids, over the mean
/// semi-axis of `truth`. Success is below 0.05 either way.
inline double recovery_error(const SuperquadricModel& truth, const SuperquadricModel& fitted, RecoveryScoring scoring) {
  if (scoring == RecoveryScoring::arc_length) return recovery_error(truth, fitted);
  const Points3 a = parametric_grid(truth), b = parametric_grid(fitted);
  return 0.5 * (detail::mean_nearest_distance_hashed(a, b) + detail::mean_nearest_distance_hashed(b, a)) / truth.scale.mean();
}

}  // namespace tooluse::superquadric
