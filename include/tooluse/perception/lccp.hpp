#pragma once
// Part segmentation by local convexity (PCL's supervoxels + LCCP): parts meet at concave seams.
// Our own oriented normals are handed to the supervoxels, so complete clouds without a single
// viewpoint get consistent convexity too.
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <map>
#include <numbers>
#include <vector>

#include "tooluse/perception/preprocess.hpp"
#include "tooluse/perception/slicing.hpp"
#include "tooluse/perception/types.hpp"

namespace tooluse::perception {

/// Labels 0..k-1 (by decreasing size) from LCCP, with pieces below `min_part_fraction` merged into
/// their nearest larger neighbour and at most `max_parts` kept the same way.
inline Labels lccp_segment(const PreparedCloud& cloud, const LccpParameters& parameters, int max_parts,
                           double min_part_fraction = 0.05) {
  const Eigen::Index n = cloud.points.cols();
  const Vector3 offset = cloud.points.rowwise().mean();
  auto points = detail::to_pcl(cloud.points.colwise() - offset);
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  normals->resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    auto& m = (*normals)[static_cast<std::size_t>(i)];
    m.normal_x = static_cast<float>(cloud.normals(0, i));
    m.normal_y = static_cast<float>(cloud.normals(1, i));
    m.normal_z = static_cast<float>(cloud.normals(2, i));
  }
  const float voxel = static_cast<float>(cloud.voxel_size * 1.01), seed = static_cast<float>(cloud.voxel_size * parameters.seed_voxels);
  pcl::SupervoxelClustering<pcl::PointXYZ> supervoxels(voxel, seed);
  supervoxels.setUseSingleCameraTransform(false);
  supervoxels.setInputCloud(points);
  supervoxels.setNormalCloud(normals);
  supervoxels.setColorImportance(0.0f);
  supervoxels.setSpatialImportance(1.0f);
  supervoxels.setNormalImportance(static_cast<float>(parameters.normal_importance));
  std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZ>::Ptr> clusters;
  supervoxels.extract(clusters);
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  supervoxels.getSupervoxelAdjacency(adjacency);
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = supervoxels.getLabeledCloud();
  if (clusters.size() > 1) {
    pcl::LCCPSegmentation<pcl::PointXYZ> lccp;
    lccp.setConcavityToleranceThreshold(static_cast<float>(parameters.concavity_degrees));
    lccp.setSanityCheck(true);
    lccp.setSmoothnessCheck(true, voxel, seed, 0.1f);
    lccp.setKFactor(0);
    lccp.setInputSupervoxels(clusters, adjacency);
    lccp.setMinSegmentSize(2);
    lccp.segment();
    lccp.relabelCloud(*labelled);
  }
  // Raw segment ids → sizes; unlabelled points (id 0) join their nearest labelled neighbour.
  std::map<std::uint32_t, int> size;
  for (Eigen::Index i = 0; i < n; ++i) ++size[(*labelled)[static_cast<std::size_t>(i)].label];
  std::vector<std::pair<int, std::uint32_t>> order;  // (−size, id): largest first, ties by id
  for (const auto& [id, s] : size)
    if (id != 0) order.push_back({-s, id});
  std::sort(order.begin(), order.end());
  const double min_points = min_part_fraction * static_cast<double>(n);
  std::map<std::uint32_t, int> keep;
  for (const auto& [minus, id] : order)
    if (static_cast<int>(keep.size()) < max_parts && (-minus >= min_points || keep.empty())) keep[id] = static_cast<int>(keep.size());
  Labels labels(static_cast<std::size_t>(n), -1);
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto it = keep.find((*labelled)[static_cast<std::size_t>(i)].label);
    if (it == keep.end()) continue;
    labels[static_cast<std::size_t>(i)] = it->second;
    kept.push_back(i);
  }
  if (kept.empty()) return Labels(static_cast<std::size_t>(n), 0);
  // the rest join the part of the nearest kept point
  const Points3 kept_points = cloud.points(Eigen::all, kept);
  const PointIndex tree(kept_points);
  for (Eigen::Index i = 0; i < n; ++i)
    if (labels[static_cast<std::size_t>(i)] < 0)
      labels[static_cast<std::size_t>(i)] = labels[static_cast<std::size_t>(kept[static_cast<std::size_t>(tree.nearest(cloud.points.col(i)))])];
  return labels;
}

}  // namespace tooluse::perception
