#pragma once
// Shared inputs of the benchmarks: fixed-seed clouds of a given size.
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/sampling.hpp"
#include "tooluse/superquadric/synthetic.hpp"

namespace tooluse::bench {

/// Exactly `count` surface points of `model` (densely sampled, then a deterministic subsample).
inline Points3 cloud_of(const superquadric::SuperquadricModel& model, Eigen::Index count) {
  namespace sq = superquadric;
  Points3 dense = sq::visit(model, [&](const auto& posed) {
    double arc = 0.1 * model.scale.minCoeff();
    Points3 p = sq::sample_surface(posed, arc);
    while (p.cols() < 2 * count) {
      arc *= 0.7;
      p = sq::sample_surface(posed, arc);
    }
    return p;
  });
  return sq::detail::subsample(dense, count, 1);
}

/// A part the size of a tool handle, for each model family.
inline superquadric::SuperquadricModel part(superquadric::ModelKind kind) {
  superquadric::SuperquadricModel m;
  m.kind = kind;
  m.scale = Eigen::Vector3d(0.02, 0.012, 0.08);
  m.e1 = 0.5;
  m.e2 = 0.8;
  if (kind == superquadric::ModelKind::superparaboloid) m.scale = Eigen::Vector3d(0.08, 0.07, 0.06);
  if (kind == superquadric::ModelKind::tapered_superellipsoid) m.taper_x = 0.5, m.taper_y = 0.3;
  if (kind == superquadric::ModelKind::bent_superellipsoid) m.bend_curvature = 5.0, m.bend_angle = 0.4;
  m.world_T_shape = Eigen::Translation3d(0.4, 0.1, 0.8) * Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized());
  return m;
}

}  // namespace tooluse::bench
