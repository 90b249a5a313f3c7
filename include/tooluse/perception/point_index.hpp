#pragma once
// Nearest neighbours among the columns of a point set (a nanoflann kd-tree), without the PCL
// that preprocessing brings.
#include <nanoflann.hpp>

#include <functional>

#include "tooluse/geometry/points.hpp"

namespace tooluse::perception {

/// A kd-tree (nanoflann) over the columns of a point set; the set must outlive it.
class PointIndex {
 public:
  explicit PointIndex(const Points3& points) : tree_(3, std::cref(points), 10) {}
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;
  /// The `count` columns nearest to q, nearest first, with their squared distances.
  void nearest(const Vector3& q, int count, Eigen::Index* index, double* squared_distance) const {
    nanoflann::KNNResultSet<double, Eigen::Index> result(static_cast<std::size_t>(count));
    result.init(index, squared_distance);
    tree_.index->findNeighbors(result, q.data(), nanoflann::SearchParams());
  }
  /// The column nearest to q.
  Eigen::Index nearest(const Vector3& q) const {
    Eigen::Index index = 0;
    double squared_distance = 0;
    nearest(q, 1, &index, &squared_distance);
    return index;
  }

 private:
  nanoflann::KDTreeEigenMatrixAdaptor<Points3, 3, nanoflann::metric_L2_Simple, false> tree_;
};

}  // namespace tooluse::perception
