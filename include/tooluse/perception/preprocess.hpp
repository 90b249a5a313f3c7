#pragma once
// Cleaning a raw cloud before anything is fitted to it: a scale sanity check (clouds in
// millimetres, or ten times off), a voxel grid (PCL), statistical outlier removal and normals on
// the voxels (nearest neighbours by nanoflann).
// Sizes default to fractions of the cloud's extent, so a mis-scaled cloud is processed in its own
// units and flagged rather than ground to dust by a voxel size meant for metres.
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/core/statistics.hpp"
#include "tooluse/geometry/points.hpp"
#include "tooluse/perception/point_index.hpp"
#include "tooluse/perception/types.hpp"

namespace tooluse::perception {

/// Everyday objects handled by a robot are 1 cm to 1.5 m across. Returns a warning for clouds
/// that look like millimetres or are off by ten; throws for sizes no unit mistake explains.
inline std::optional<std::string> scale_warning(double diagonal) {
  if (!(diagonal > 0) || !std::isfinite(diagonal)) throw Error("cloud has no extent: all its points coincide");
  if (diagonal > 1e4 || diagonal < 1e-5) throw Error("cloud is " + std::to_string(diagonal) + " across: no unit explains that size");
  if (diagonal > 5.0 && diagonal / 1000.0 < 1.5)
    return "cloud is " + std::to_string(diagonal) + " across: it looks like millimetres (scale it by 0.001)";
  if (diagonal > 1.5) return "cloud is " + std::to_string(diagonal) + " m across: larger than a kitchen object; is it 10x off?";
  if (diagonal < 0.01) return "cloud is " + std::to_string(diagonal) + " m across: smaller than a kitchen object; is it 10x off?";
  return std::nullopt;
}

/// The k nearest neighbours of every point of a cloud (itself first).
class Neighbours {
 public:
  Neighbours(const Points3& points, int k) : k_(k), index_(static_cast<std::size_t>(points.cols() * k)), distance_(index_.size()) {
    const PointIndex tree(points);
    for (Eigen::Index i = 0; i < points.cols(); ++i)
      tree.nearest(points.col(i), k, &index_[static_cast<std::size_t>(i * k)], &distance_[static_cast<std::size_t>(i * k)]);
  }
  int count() const { return k_; }
  Eigen::Index index(Eigen::Index point, int j) const { return index_[static_cast<std::size_t>(point * k_ + j)]; }
  double squared_distance(Eigen::Index point, int j) const { return distance_[static_cast<std::size_t>(point * k_ + j)]; }

 private:
  int k_;
  std::vector<Eigen::Index> index_;
  std::vector<double> distance_;
};

namespace detail {
inline pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const Eigen::Ref<const Points3>& points) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(static_cast<std::size_t>(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    (*cloud)[static_cast<std::size_t>(i)] = pcl::PointXYZ(static_cast<float>(points(0, i)), static_cast<float>(points(1, i)),
                                                          static_cast<float>(points(2, i)));
  return cloud;
}
inline double diagonal_of(const Eigen::Ref<const Points3>& points) {
  return (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).norm();
}
}  // namespace detail

/// Robust size of a cloud: the diagonal of the box between the 0.5th and 99.5th percentiles of
/// each coordinate, so a few far outliers do not set the scale.
inline double robust_diagonal(const Eigen::Ref<const Points3>& points) {
  Vector3 span;
  for (int k = 0; k < 3; ++k) {
    const auto [low, high] = trimmed_range({points.row(k).begin(), points.row(k).end()}, 0.005);
    span(k) = high - low;
  }
  return span.norm();
}

namespace detail {

/// PCL's voxel grid over the centred cloud; one coarser pass when it leaves more than
/// `max_voxels` (a surface's voxel count goes with 1 / leaf^2). `voxel_size` is updated.
inline Points3 voxelise(const Points3& centred, double& voxel_size, const PreprocessOptions& options) {
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(to_pcl(centred));
  pcl::PointCloud<pcl::PointXYZ> voxels;
  for (int pass = 0; pass < 2; ++pass) {
    const float leaf = static_cast<float>(voxel_size);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(voxels);
    if (options.voxel_size > 0 || options.max_voxels <= 0 || static_cast<int>(voxels.size()) <= options.max_voxels) break;
    voxel_size *= std::sqrt(static_cast<double>(voxels.size()) / options.max_voxels);
  }
  Points3 points(3, static_cast<Eigen::Index>(voxels.size()));
  for (std::size_t i = 0; i < voxels.size(); ++i) points.col(static_cast<Eigen::Index>(i)) = voxels[i].getVector3fMap().cast<double>();
  return points;
}

/// Statistical outlier removal: a point whose mean distance to its `neighbours` nearest is more
/// than `std_ratio` standard deviations above the cloud's mean of it is a stray.
inline Points3 without_outliers(const Points3& points, int neighbours, double std_ratio) {
  const int m = std::min<int>(neighbours, static_cast<int>(points.cols()) - 1);
  const Neighbours near(points, m + 1);
  Eigen::VectorXd mean_distance(points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    double sum = 0;
    for (int j = 1; j <= m; ++j) sum += std::sqrt(near.squared_distance(i, j));
    mean_distance(i) = sum / m;
  }
  const double mu = mean_distance.mean();
  const double sigma = std::sqrt((mean_distance.array() - mu).square().mean());
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    if (mean_distance(i) <= mu + std_ratio * sigma) kept.push_back(i);
  return points(Eigen::all, kept);
}

/// Normals from the k nearest neighbours; oriented away from the centre of a neighbourhood twice
/// as wide (which sits inside thin plates and convex pieces), from the cloud's centroid where that
/// is flat, or towards `viewpoint` (in the points' frame) when one is given.
inline Points3 oriented_normals(const Points3& points, int k, double voxel_size, const std::optional<Vector3>& viewpoint) {
  const Neighbours near(points, std::min<int>(2 * k + 1, static_cast<int>(points.cols())));
  const Vector3 centroid = points.rowwise().mean();
  Points3 normals(3, points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    Vector3 mean = Vector3::Zero(), wide = Vector3::Zero();
    for (int j = 0; j <= k; ++j) mean += points.col(near.index(i, j));
    mean /= (k + 1);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int j = 0; j <= k; ++j) {
      const Vector3 d = points.col(near.index(i, j)) - mean;
      cov += d * d.transpose();
    }
    for (int j = 0; j < near.count(); ++j) wide += points.col(near.index(i, j));
    wide /= near.count();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Vector3 normal = eig.eigenvectors().col(0);
    if (!normal.allFinite()) normal = Vector3::UnitZ();
    const Vector3 p = points.col(i);
    double side;
    if (viewpoint) {
      side = normal.dot(*viewpoint - p);
    } else {
      side = normal.dot(p - wide);
      if (std::abs(side) < 0.05 * voxel_size) side = normal.dot(p - centroid);
    }
    normals.col(i) = side < 0 ? Vector3(-normal) : normal;
  }
  return normals;
}

}  // namespace detail

/// The cloud voxelised, cleaned of strays and given oriented normals; its scale checked.
inline PreparedCloud preprocess(const Eigen::Ref<const Points3>& raw, const PreprocessOptions& options = {}) {
  require_finite_points(raw, "cloud");
  if (raw.cols() < options.min_points)
    throw Error("cloud has " + std::to_string(raw.cols()) + " points; at least " + std::to_string(options.min_points) + " are needed");
  PreparedCloud out;
  out.input_points = raw.cols();
  // Work relative to the cloud's centre: PCL stores floats, and absolute coordinates far from the
  // origin would cost precision.
  const Vector3 offset = 0.5 * (raw.rowwise().maxCoeff() + raw.rowwise().minCoeff());
  const Points3 centred = raw.colwise() - offset;
  out.diagonal = robust_diagonal(centred);
  if (auto w = scale_warning(out.diagonal)) out.warnings.push_back(*w);
  out.voxel_size = options.voxel_size > 0 ? options.voxel_size : out.diagonal / options.voxels_per_diagonal;
  Points3 points = detail::voxelise(centred, out.voxel_size, options);
  if (points.cols() < options.min_points)
    throw Error("cloud has only " + std::to_string(points.cols()) + " voxels of " + std::to_string(out.voxel_size) +
                " (too small or too sparse for its size)");
  if (options.remove_outliers) {
    Points3 clean = detail::without_outliers(points, options.outlier_neighbours, options.outlier_std_ratio);
    out.outliers_removed = points.cols() - clean.cols();
    points = std::move(clean);
    if (points.cols() < options.min_points) throw Error("cloud has too few points left after outlier removal");
  }
  const int k = std::min<int>(options.normal_neighbours, static_cast<int>(points.cols()) - 1);
  const std::optional<Vector3> viewpoint = options.viewpoint ? std::optional<Vector3>(*options.viewpoint - offset) : std::nullopt;
  out.normals = detail::oriented_normals(points, k, out.voxel_size, viewpoint);
  out.points = points.colwise() + offset;
  return out;
}

}  // namespace tooluse::perception
