#pragma once
// Tool part segmentation: candidates from LCCP over a small fixed parameter grid and from slicing
// along the principal axes, each scored by how well one superquadric per part explains the cloud
// (mean radial distance, capped, plus a price per part). The best wins; everything is
// deterministic.
#include <algorithm>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/perception/lccp.hpp"
#include "tooluse/perception/preprocess.hpp"
#include "tooluse/perception/slicing.hpp"
#include "tooluse/perception/types.hpp"
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/sampling.hpp"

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

namespace detail {

/// How badly one superquadric explains a part: its points' radial distances, each capped, summed
/// (a piece too small or too degenerate to fit costs the cap per point). Memoised: a part seen in
/// several candidates is fitted once.
class PartCosts {
 public:
  PartCosts(const PreparedCloud& cloud, const SegmentOptions& options) : cloud_(cloud), options_(options) {}

  double operator()(const std::vector<int>& index) { return fitted(index).cost; }
  /// The part's superquadric, when it could be fitted.
  const std::optional<superquadric::SuperquadricModel>& model(const std::vector<int>& index) { return fitted(index).model; }

  /// A candidate's score: the mean cost per point plus a price per part beyond the first.
  SegmentationCandidate candidate(Labels labels, std::string method) {
    SegmentationCandidate c;
    c.parts = compact(labels);
    double total = 0;
    for (const auto& index : members(labels, c.parts)) total += (*this)(index);
    c.score = total / static_cast<double>(cloud_.points.cols()) + options_.part_price * cloud_.diagonal * (c.parts - 1);
    c.labels = std::move(labels);
    c.method = std::move(method);
    return c;
  }

 private:
  struct Fit {
    double cost = 0;
    std::optional<superquadric::SuperquadricModel> model;
  };
  const Fit& fitted(const std::vector<int>& index) {
    if (const auto it = fits_.find(index); it != fits_.end()) return it->second;
    Fit fit;
    const Points3 part = gather(cloud_.points, index);
    const double cap = options_.residual_cap * cloud_.diagonal;
    fit.cost = cap * static_cast<double>(part.cols());
    if (part.cols() >= 12) {
      try {
        const auto result = superquadric::fit(part, options_.scoring_fit);
        fit.cost = result.model.scale.minCoeff() < options_.thin_part_voxels * cloud_.voxel_size ? surface_cost(result.model, part, cap)
                                                                                               : radial_cost(result.model, part, cap);
        fit.model = result.model;
      } catch (const Error&) {  // a degenerate piece (flat or a line) explains nothing
      }
    }
    return fits_.emplace(index, std::move(fit)).first->second;
  }
  static double radial_cost(const superquadric::SuperquadricModel& model, const Points3& part, double cap) {
    double sum = 0;
    for (Eigen::Index i = 0; i < part.cols(); ++i) sum += std::min(cap, std::abs(superquadric::radial_distance(model, part.col(i))));
    return sum;
  }
  /// The points' distances to the shape's surface, each capped, summed; measured to a sampling
  /// of the surface a voxel apart. Used for a shape thinner than `thin_part_voxels` (a blade)
  /// instead of the distance along the ray through the centre: that ray runs almost along the
  /// faces, so a blade's radial distances are its in-plane depths and it would always look
  /// badly explained.
  double surface_cost(const superquadric::SuperquadricModel& model, const Points3& part, double cap) const {
    const double spacing = cloud_.voxel_size;
    const Points3 surface = superquadric::visit(model, [&](const auto& posed) { return superquadric::sample_surface(posed, spacing); });
    if (surface.cols() == 0 || surface.cols() > 400000) return cap * static_cast<double>(part.cols());  // a shape far larger than the tool
    const PointIndex index(surface);
    double sum = 0;
    for (Eigen::Index i = 0; i < part.cols(); ++i) {
      Eigen::Index nearest = 0;
      double squared = 0;
      index.nearest(part.col(i), 1, &nearest, &squared);
      sum += std::min(cap, std::sqrt(squared));
    }
    return sum;
  }
  const PreparedCloud& cloud_;
  const SegmentOptions& options_;
  std::map<std::vector<int>, Fit> fits_;
};

/// From an LCCP candidate of three or more parts: its touching pieces merged pairwise, cheapest
/// merge first, down to two parts, each step a candidate. A cup's inside breaks from its walls at
/// a concave seam, and its handle from its body; merging puts the cup back together and leaves
/// the handle.
inline std::vector<SegmentationCandidate> merged_candidates(const SegmentationCandidate& start, const Neighbours& near, PartCosts& cost) {
  std::vector<SegmentationCandidate> out;
  Labels labels = start.labels;
  int parts = start.parts;
  const std::string method = start.method + " merged";
  const auto points = static_cast<Eigen::Index>(labels.size());
  while (parts > 2) {
    const auto groups = members(labels, parts);
    Eigen::MatrixXi touching = Eigen::MatrixXi::Zero(parts, parts);
    for (Eigen::Index i = 0; i < points; ++i)
      for (int j = 1; j < near.count(); ++j) touching(labels[static_cast<std::size_t>(i)], labels[static_cast<std::size_t>(near.index(i, j))]) = 1;
    double cheapest = std::numeric_limits<double>::infinity();
    int a_best = -1, b_best = -1;
    for (int a = 0; a < parts; ++a)
      for (int b = a + 1; b < parts; ++b) {
        if (!touching(a, b) && !touching(b, a)) continue;
        std::vector<int> both = groups[static_cast<std::size_t>(a)];
        both.insert(both.end(), groups[static_cast<std::size_t>(b)].begin(), groups[static_cast<std::size_t>(b)].end());
        std::sort(both.begin(), both.end());
        const double delta = cost(both) - cost(groups[static_cast<std::size_t>(a)]) - cost(groups[static_cast<std::size_t>(b)]);
        if (delta < cheapest) {
          cheapest = delta;
          a_best = a;
          b_best = b;
        }
      }
    if (a_best < 0) break;
    for (int& l : labels)
      if (l == b_best) l = a_best;
    parts = compact(labels);
    out.push_back(cost.candidate(labels, method));
  }
  return out;
}

/// Cuts fall on bin or supervoxel boundaries: each point moves to the part whose superquadric
/// explains it clearly better, when that one passes within two voxels of it. The labels are kept
/// when a part would shrink below `min_part_fraction`.
inline Labels refined_labels(const Labels& labels, int parts, const PreparedCloud& cloud, const SegmentOptions& options, PartCosts& cost) {
  std::vector<std::optional<superquadric::SuperquadricModel>> models;
  for (const auto& index : members(labels, parts)) models.push_back(cost.model(index));
  Labels refined = labels;
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const int own = labels[static_cast<std::size_t>(i)];
    if (!models[static_cast<std::size_t>(own)]) continue;
    double best_r = std::abs(superquadric::radial_distance(*models[static_cast<std::size_t>(own)], cloud.points.col(i)));
    for (std::size_t k = 0; k < models.size(); ++k) {
      if (!models[k] || static_cast<int>(k) == own) continue;
      const double r = std::abs(superquadric::radial_distance(*models[k], cloud.points.col(i)));
      if (r < best_r - 0.5 * cloud.voxel_size && r < 2 * cloud.voxel_size) {
        best_r = r;
        refined[static_cast<std::size_t>(i)] = static_cast<int>(k);
      }
    }
  }
  std::vector<int> sizes(models.size(), 0);
  for (int l : refined) ++sizes[static_cast<std::size_t>(l)];
  const bool kept = *std::min_element(sizes.begin(), sizes.end()) >= options.min_part_fraction * static_cast<double>(cloud.points.cols());
  return kept ? refined : labels;
}

inline std::size_t best_candidate(const std::vector<SegmentationCandidate>& candidates) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < candidates.size(); ++k)
    if (candidates[k].score < candidates[best].score) best = k;
  return best;
}

}  // namespace detail

/// The tool's parts: every candidate (slicing along the principal axes, LCCP over
/// `options.lccp_grid`, and merges of LCCP's pieces when nothing split it) scored, the best one's
/// boundaries refined.
inline Segmentation segment_parts(const PreparedCloud& cloud, const SegmentOptions& options = {}) {
  if (cloud.points.cols() < 10) throw Error("segmentation needs a prepared cloud of at least 10 points");
  if (options.max_parts < 1 || options.max_parts > 8) throw Error("segmentation max_parts must be 1 to 8");
  const Points3& points = cloud.points;
  detail::PartCosts cost(cloud, options);
  Segmentation out;
  const PrincipalAxes axes = principal_axes(points);
  const double second = std::sqrt(axes.variances(1) / std::max(axes.variances(0), 1e-300));
  for (int k = 0; k < (second > 0.6 ? 2 : 1); ++k) {  // the second axis too when the shape is not clearly long
    const Vector3 along = axes.axes.col(k), a1 = axes.axes.col((k + 1) % 3), a2 = axes.axes.col((k + 2) % 3);
    for (auto& labels : slice_along(points, along, a1, a2, std::min(options.max_slices, options.max_parts), options.slicing))
      out.candidates.push_back(cost.candidate(std::move(labels), "slicing(axis " + std::to_string(k) + ")"));
  }
  if (options.use_lccp) {
    for (const auto& p : options.lccp_grid) {
      char name[64];
      std::snprintf(name, sizeof name, "lccp(seed %.0f voxels, %.0f deg)", p.seed_voxels, p.concavity_degrees);
      out.candidates.push_back(cost.candidate(lccp_segment(cloud, p, options.max_parts, options.min_part_fraction), name));
    }
  }
  std::size_t best = detail::best_candidate(out.candidates);
  if (out.candidates[best].parts == 1 && options.merge_when_unsplit) {
    const Neighbours near(points, std::min<int>(7, static_cast<int>(points.cols())));
    const std::size_t tried = out.candidates.size();
    for (std::size_t c = 0; c < tried; ++c) {
      if (out.candidates[c].method.rfind("lccp", 0) != 0 || out.candidates[c].parts < 3) continue;
      auto merged = detail::merged_candidates(out.candidates[c], near, cost);
      std::move(merged.begin(), merged.end(), std::back_inserter(out.candidates));
    }
    best = detail::best_candidate(out.candidates);
  }
  const SegmentationCandidate& chosen = out.candidates[best];
  out.labels = chosen.parts > 1 && options.refine_boundaries ? detail::refined_labels(chosen.labels, chosen.parts, cloud, options, cost) : chosen.labels;
  out.parts = chosen.parts;
  out.method = chosen.method;
  out.score = chosen.score;
  return out;
}

/// The other candidates that explain the cloud as well as the chosen one: scored within the
/// price of one part of it (what decides between one part more or less), best first, their
/// boundaries refined. A cleaver's blade and handle, one box for both, score 0.00208 together and
/// 0.00229 apart on one scan (the price: 0.00058): which wins is the scan's noise.
inline std::vector<Segmentation> equally_good_segmentations(const PreparedCloud& cloud, const Segmentation& chosen, const SegmentOptions& options = {}) {
  detail::PartCosts cost(cloud, options);
  const double price = options.part_price * cloud.diagonal;
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < chosen.candidates.size(); ++k) {
    const SegmentationCandidate& c = chosen.candidates[k];
    const bool same = c.method == chosen.method && c.parts == chosen.parts && c.score == chosen.score;
    if (!same && c.score <= chosen.score + price) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return chosen.candidates[a].score < chosen.candidates[b].score; });
  std::vector<Segmentation> out;
  for (const std::size_t k : order) {
    const SegmentationCandidate& c = chosen.candidates[k];
    Segmentation s;
    s.labels = c.parts > 1 && options.refine_boundaries ? detail::refined_labels(c.labels, c.parts, cloud, options, cost) : c.labels;
    s.parts = c.parts;
    s.method = c.method;
    s.score = c.score;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace tooluse::perception
