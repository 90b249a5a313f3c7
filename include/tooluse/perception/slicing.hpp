#pragma once
// Part segmentation by slicing along an axis: the cross-section's width and thickness are
// profiled in bins along the axis and cut where they change (an optimal piecewise-constant fit by
// dynamic programming). Handles, blades and bowls of tools lined up along the tool's length are
// told apart this way even when they meet smoothly, where convexity-based methods see one piece.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "tooluse/geometry/pca.hpp"
#include "tooluse/perception/types.hpp"

namespace tooluse::perception {

/// For each part count 1..max_parts, the best cut of `points` along `axis` (through the
/// centroid). Fewer results when the cloud cannot be cut into that many parts of the minimum size.
inline std::vector<Labels> slice_along(const Eigen::Ref<const Points3>& points, const Vector3& axis, const Vector3& across1,
                                       const Vector3& across2, int max_parts, const SlicingOptions& options = {}) {
  const Eigen::Index n = points.cols();
  const int B = options.bins;
  const Eigen::RowVectorXd t = axis.transpose() * points, u = across1.transpose() * points, v = across2.transpose() * points;
  const double t0 = t.minCoeff(), t1 = t.maxCoeff();
  const double width = std::max(t1 - t0, 1e-12) / B;
  std::vector<int> bin(static_cast<std::size_t>(n));
  std::vector<double> ulo(B, 1e300), uhi(B, -1e300), vlo(B, 1e300), vhi(B, -1e300);
  std::vector<int> count(static_cast<std::size_t>(B), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int b = std::clamp(static_cast<int>((t(i) - t0) / width), 0, B - 1);
    bin[static_cast<std::size_t>(i)] = b;
    ++count[static_cast<std::size_t>(b)];
    ulo[b] = std::min(ulo[b], u(i));
    uhi[b] = std::max(uhi[b], u(i));
    vlo[b] = std::min(vlo[b], v(i));
    vhi[b] = std::max(vhi[b], v(i));
  }
  // The profile: cross-section extents (empty bins copy their neighbour), scaled to the largest.
  std::vector<Eigen::Vector2d> profile(static_cast<std::size_t>(B), Eigen::Vector2d::Zero());
  for (int b = 0; b < B; ++b)
    if (count[static_cast<std::size_t>(b)] > 0) profile[static_cast<std::size_t>(b)] = {uhi[b] - ulo[b], vhi[b] - vlo[b]};
  for (int b = 1; b < B; ++b)
    if (count[static_cast<std::size_t>(b)] == 0) profile[static_cast<std::size_t>(b)] = profile[static_cast<std::size_t>(b - 1)];
  for (int b = B - 2; b >= 0; --b)
    if (count[static_cast<std::size_t>(b)] == 0 && count[static_cast<std::size_t>(b + 1)] > 0)
      profile[static_cast<std::size_t>(b)] = profile[static_cast<std::size_t>(b + 1)];
  double largest = 1e-12;
  for (const auto& p : profile) largest = std::max(largest, p.maxCoeff());
  for (auto& p : profile) p /= largest;
  std::vector<int> cumulative(static_cast<std::size_t>(B + 1), 0);
  for (int b = 0; b < B; ++b) cumulative[static_cast<std::size_t>(b + 1)] = cumulative[static_cast<std::size_t>(b)] + count[static_cast<std::size_t>(b)];

  // cost(i, j): squared deviation of bins [i, j) from their mean; inf when the piece is too small.
  const double min_points = options.min_part_fraction * static_cast<double>(n);
  auto cost = [&](int i, int j) {
    if (j - i < options.min_bins_per_part || cumulative[static_cast<std::size_t>(j)] - cumulative[static_cast<std::size_t>(i)] < min_points)
      return std::numeric_limits<double>::infinity();
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int b = i; b < j; ++b) mean += profile[static_cast<std::size_t>(b)];
    mean /= (j - i);
    double c = 0;
    for (int b = i; b < j; ++b) c += (profile[static_cast<std::size_t>(b)] - mean).squaredNorm();
    return c;
  };
  const double inf = std::numeric_limits<double>::infinity();
  // best[k][j]: the cheapest cut of bins [0, j) into k pieces; from[k][j] the start of the last piece
  std::vector<std::vector<double>> best(static_cast<std::size_t>(max_parts + 1), std::vector<double>(static_cast<std::size_t>(B + 1), inf));
  std::vector<std::vector<int>> from(static_cast<std::size_t>(max_parts + 1), std::vector<int>(static_cast<std::size_t>(B + 1), -1));
  best[0][0] = 0;
  for (int k = 1; k <= max_parts; ++k)
    for (int j = 1; j <= B; ++j)
      for (int i = k - 1; i < j; ++i) {
        if (!std::isfinite(best[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(i)])) continue;
        const double c = best[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(i)] + cost(i, j);
        if (c < best[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)]) {
          best[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] = c;
          from[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] = i;
        }
      }
  std::vector<Labels> out;
  for (int k = 1; k <= max_parts; ++k) {
    if (!std::isfinite(best[static_cast<std::size_t>(k)][static_cast<std::size_t>(B)])) break;
    std::vector<int> part_of_bin(static_cast<std::size_t>(B));
    for (int j = B, piece = k - 1; piece >= 0; --piece) {
      const int i = from[static_cast<std::size_t>(piece + 1)][static_cast<std::size_t>(j)];
      for (int b = i; b < j; ++b) part_of_bin[static_cast<std::size_t>(b)] = piece;
      j = i;
    }
    Labels labels(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) labels[static_cast<std::size_t>(i)] = part_of_bin[static_cast<std::size_t>(bin[static_cast<std::size_t>(i)])];
    out.push_back(std::move(labels));
  }
  return out;
}

}  // namespace tooluse::perception
