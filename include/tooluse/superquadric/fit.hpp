#pragma once
// fit(cloud, options) -> FitResult: deterministic, robust recovery of one superquadric.
//
// Strategy (every step deterministic; the same cloud gives bit-identical output):
//  1. checks: finite, enough points, not collinear or planar;
//  2. a robust frame: coordinate-wise median, trimmed PCA;
//  3. multi-start on a fixed subsample: each principal axis as the shape's z axis (and, for the
//     open superparaboloid, both signs), each run through EM with an outlier component;
//  4. similarity switches from the best start (e -> 2 - e with a 45 degree turn, EMS-style),
//     kept when they raise the likelihood;
//  5. deformed models (tapered, bent) start from the best superellipsoid;
//  6. a final EM on up to `max_final_points`, model selection by BIC.
// Its definition (fit-inl.hpp) includes Ceres: for the Jet derivatives of the models without an
// analytic residual, and for the Ceres-solver backend kept for comparison. With TOOLUSE_COMPILED
// this header only declares `fit`.
#include "tooluse/core/compiled.hpp"
#include "tooluse/superquadric/fit_options.hpp"
#include "tooluse/superquadric/model.hpp"

namespace tooluse::superquadric {

/// Fits one superquadric to `cloud` (3 x N, metres). Throws tooluse::Error on empty, non-finite,
/// too small or degenerate clouds.
TOOLUSE_INLINE FitResult fit(const Eigen::Ref<const Points3>& cloud, const FitOptions& options = {});

}  // namespace tooluse::superquadric

#ifndef TOOLUSE_COMPILED
#include "tooluse/superquadric/fit-inl.hpp"
#endif
