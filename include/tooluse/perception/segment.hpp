#pragma once
// Tool part segmentation: candidates from LCCP over a small fixed parameter grid and from slicing
// along the principal axes, each scored by how well one superquadric per part explains the cloud
// (mean radial distance, capped, plus a price per part). The best wins; everything is
// deterministic.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/perception/lccp.hpp"
#include "tooluse/perception/slicing.hpp"
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/perception/types.hpp"

namespace tooluse::perception {

namespace detail {
/// Renumbers labels 0..k-1 by first appearance; returns k.
inline int compact(Labels& labels) {
  std::map<int, int> to;
  for (int& l : labels) {
    const auto it = to.try_emplace(l, static_cast<int>(to.size())).first;
    l = it->second;
  }
  return static_cast<int>(to.size());
}
inline Points3 gather(const Points3& points, const std::vector<int>& index) {
  Points3 out(3, static_cast<Eigen::Index>(index.size()));
  for (std::size_t k = 0; k < index.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = points.col(index[k]);
  return out;
}
inline std::vector<std::vector<int>> members(const Labels& labels, int parts) {
  std::vector<std::vector<int>> out(static_cast<std::size_t>(parts));
  for (std::size_t i = 0; i < labels.size(); ++i) out[static_cast<std::size_t>(labels[i])].push_back(static_cast<int>(i));
  return out;
}
}  // namespace detail

inline Segmentation segment_parts(const PreparedCloud& cloud, const SegmentOptions& options = {}) {
  if (cloud.points.cols() < 10) throw Error("segmentation needs a prepared cloud of at least 10 points");
  if (options.max_parts < 1 || options.max_parts > 8) throw Error("segmentation max_parts must be 1 to 8");
  const Points3& points = cloud.points;
  const double n = static_cast<double>(points.cols());
  struct PartFit {
    double cost = 0;
    std::optional<superquadric::SuperquadricModel> model;
  };
  std::map<std::vector<int>, PartFit> part_fit;  // a part seen in several candidates is fitted once
  auto cost_of = [&](const std::vector<int>& index) {
    if (const auto it = part_fit.find(index); it != part_fit.end()) return it->second.cost;
    PartFit fitted;
    const Points3 part = detail::gather(points, index);
    const double cap = options.residual_cap * cloud.diagonal;
    double sum = 0;
    if (part.cols() < 12) {
      sum = cap * static_cast<double>(part.cols());
    } else {
      try {
        const auto fit = superquadric::fit(part, options.scoring_fit);
        for (Eigen::Index i = 0; i < part.cols(); ++i)
          sum += std::min(cap, std::abs(superquadric::radial_distance(fit.model, part.col(i))));
        fitted.model = fit.model;
      } catch (const Error&) {  // a degenerate piece (flat or a line) explains nothing
        sum = cap * static_cast<double>(part.cols());
      }
    }
    fitted.cost = sum;
    part_fit.emplace(index, fitted);
    return sum;
  };
  Segmentation out;
  auto consider = [&](Labels labels, std::string method) {
    SegmentationCandidate c;
    c.parts = detail::compact(labels);
    double total = 0;
    for (const auto& index : detail::members(labels, c.parts)) total += cost_of(index);
    c.score = total / n + options.part_price * cloud.diagonal * (c.parts - 1);
    c.labels = std::move(labels);
    c.method = std::move(method);
    out.candidates.push_back(std::move(c));
  };
  const PrincipalAxes axes = principal_axes(points);
  const double second = std::sqrt(axes.variances(1) / std::max(axes.variances(0), 1e-300));
  for (int k = 0; k < (second > 0.6 ? 2 : 1); ++k) {  // the second axis too when the shape is not clearly long
    const Vector3 along = axes.axes.col(k), a1 = axes.axes.col((k + 1) % 3), a2 = axes.axes.col((k + 2) % 3);
    for (auto& labels : slice_along(points, along, a1, a2, std::min(options.max_slices, options.max_parts), options.slicing))
      consider(std::move(labels), "slicing(axis " + std::to_string(k) + ")");
  }
  if (options.use_lccp) {
    for (const auto& p : options.lccp_grid) {
      Labels labels = lccp_segment(cloud, p, options.max_parts, options.min_part_fraction);
      char name[64];
      std::snprintf(name, sizeof name, "lccp(seed %.0f voxels, %.0f deg)", p.seed_voxels, p.concavity_degrees);
      consider(std::move(labels), name);
    }
  }
  auto best_candidate = [&] {
    std::size_t best = 0;
    for (std::size_t k = 1; k < out.candidates.size(); ++k)
      if (out.candidates[k].score < out.candidates[best].score) best = k;
    return best;
  };
  std::size_t best = best_candidate();
  // Nothing split the tool: LCCP's pieces are merged pairwise, cheapest merge first, down to two
  // parts, each step a candidate. A cup's inside breaks from its walls at a concave seam, and its
  // handle from its body; merging puts the cup back together and leaves the handle.
  if (out.candidates[best].parts == 1 && options.merge_when_unsplit) {
    const Neighbours near(points, std::min<int>(7, static_cast<int>(points.cols())));
    const std::size_t tried = out.candidates.size();
    for (std::size_t c = 0; c < tried; ++c) {
      if (out.candidates[c].method.rfind("lccp", 0) != 0 || out.candidates[c].parts < 3) continue;
      Labels labels = out.candidates[c].labels;
      int parts = out.candidates[c].parts;
      const std::string method = out.candidates[c].method + " merged";
      while (parts > 2) {
        const auto groups = detail::members(labels, parts);
        Eigen::MatrixXi touching = Eigen::MatrixXi::Zero(parts, parts);
        for (Eigen::Index i = 0; i < points.cols(); ++i)
          for (int j = 1; j < near.count(); ++j)
            touching(labels[static_cast<std::size_t>(i)], labels[static_cast<std::size_t>(near.index(i, j))]) = 1;
        double cheapest = std::numeric_limits<double>::infinity();
        int a_best = -1, b_best = -1;
        for (int a = 0; a < parts; ++a)
          for (int b = a + 1; b < parts; ++b) {
            if (!touching(a, b) && !touching(b, a)) continue;
            std::vector<int> both = groups[static_cast<std::size_t>(a)];
            both.insert(both.end(), groups[static_cast<std::size_t>(b)].begin(), groups[static_cast<std::size_t>(b)].end());
            std::sort(both.begin(), both.end());
            const double delta = cost_of(both) - cost_of(groups[static_cast<std::size_t>(a)]) - cost_of(groups[static_cast<std::size_t>(b)]);
            if (delta < cheapest) {
              cheapest = delta;
              a_best = a;
              b_best = b;
            }
          }
        if (a_best < 0) break;
        for (int& l : labels)
          if (l == b_best) l = a_best;
        parts = detail::compact(labels);
        consider(labels, method);
      }
    }
    best = best_candidate();
  }
  out.labels = out.candidates[best].labels;
  // Cuts fall on bin or supervoxel boundaries: move each point to the part whose superquadric
  // explains it clearly better, when that one passes within two voxels of it.
  if (out.candidates[best].parts > 1 && options.refine_boundaries) {
    std::vector<std::optional<superquadric::SuperquadricModel>> models;
    for (const auto& index : detail::members(out.labels, out.candidates[best].parts)) models.push_back(part_fit.at(index).model);
    Labels refined = out.labels;
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const int own = out.labels[static_cast<std::size_t>(i)];
      if (!models[static_cast<std::size_t>(own)]) continue;
      const double mine = std::abs(superquadric::radial_distance(*models[static_cast<std::size_t>(own)], points.col(i)));
      double best_r = mine;
      for (std::size_t k = 0; k < models.size(); ++k) {
        if (!models[k] || static_cast<int>(k) == own) continue;
        const double r = std::abs(superquadric::radial_distance(*models[k], points.col(i)));
        if (r < best_r - 0.5 * cloud.voxel_size && r < 2 * cloud.voxel_size) {
          best_r = r;
          refined[static_cast<std::size_t>(i)] = static_cast<int>(k);
        }
      }
    }
    std::vector<int> sizes(models.size(), 0);
    for (int l : refined) ++sizes[static_cast<std::size_t>(l)];
    if (*std::min_element(sizes.begin(), sizes.end()) >= options.min_part_fraction * n) out.labels = std::move(refined);
  }
  out.parts = out.candidates[best].parts;
  out.method = out.candidates[best].method;
  out.score = out.candidates[best].score;
  return out;
}

}  // namespace tooluse::perception
