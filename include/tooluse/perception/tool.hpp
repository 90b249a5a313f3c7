#pragma once
// ToolModel (the segmented tool: parts, their superquadrics, what each part looks fit for) and
// the tool's features for a task: which part is held and which acts, grasp point and frame, tip,
// heel, action centre, blade, major axis, and the orientation to hold it in.
//
// Which part acts is decided from geometry alone, the same way for every tool: a part that holds
// water when turned some way is a scoop (a spoon's bowl, a ladle's, a mug's body), a wide flat
// part scrapes, a long flat part has a blade; the handle is long and round rather than flat.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "tooluse/core/statistics.hpp"
#include "tooluse/core/task.hpp"
#include "tooluse/geometry/frames.hpp"
#include "tooluse/geometry/pca.hpp"
#include "tooluse/geometry/points.hpp"
#include "tooluse/perception/cavity.hpp"
#include "tooluse/perception/point_index.hpp"
#include "tooluse/perception/slicing.hpp"
#include "tooluse/perception/types.hpp"
#include "tooluse/superquadric/fit.hpp"

namespace tooluse::perception {

namespace detail {
inline double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

inline void describe_part(ToolPart& part, const Points3& points, double voxel, const ToolModelOptions& options) {
  Points3 own(3, static_cast<Eigen::Index>(part.points.size()));
  for (std::size_t k = 0; k < part.points.size(); ++k) own.col(static_cast<Eigen::Index>(k)) = points.col(part.points[k]);
  part.axes = principal_axes(own);
  const Points3 local = part.axes.axes.transpose() * (own.colwise() - part.axes.centroid);
  // Ranges between the 1st and 99th percentiles: a few stray points of a neighbouring part do
  // not make a blade thick.
  Vector3 lo, hi;
  for (int k = 0; k < 3; ++k) {
    std::tie(lo(k), hi(k)) = trimmed_range({local.row(k).begin(), local.row(k).end()}, 0.01);
  }
  part.extent = hi - lo;
  part.box_centre = part.axes.centroid + part.axes.axes * (0.5 * (lo + hi));
  bool fitted = false;
  try {
    const auto fit = superquadric::fit(own, options.part_fit);
    // One side of a thin plate admits shapes far larger than the plate: those are not kept.
    if (fit.model.scale.maxCoeff() <= 0.75 * part.extent(0) + voxel) {
      part.shape = fit.model;
      part.fit_rms = fit.residuals.rms_radial;
      part.fit_inliers = fit.residuals.inlier_ratio;
      fitted = true;
    }
  } catch (const Error&) {  // a part too flat or thin to fit
  }
  if (!fitted) {  // its extent box stands in
    part.shape.world_T_shape = Eigen::Isometry3d::Identity();
    part.shape.world_T_shape.linear() = part.axes.axes;
    part.shape.world_T_shape.translation() = part.box_centre;
    part.shape.scale = (0.5 * part.extent).cwiseMax(1e-4);
    part.shape.e1 = part.shape.e2 = 0.1;
  }
  part.cavity = deepest_opening(own, part.axes.axes, options.cavity_cell_voxels * voxel);
  const double width = std::max(part.extent(1), 1e-9);
  const double elongation = part.extent(0) / width, roundness = part.extent(2) / width;
  part.handle_score = std::min(elongation, 6.0) / 6.0 + roundness;
  // A cavity deeper than a tenth of the part's width makes a full spoon (a real table spoon's
  // bowl is 3 to 8 mm deep).
  // A narrow well (a gap between sparse points seen end-on) is not a bowl: the water must cover
  // a fourteenth of the part's outline (a shallow spoon's bowl covers a tenth, a well a twentieth).
  const bool bowl = part.cavity.max_depth > voxel && part.cavity.wet_area > 0.07 * part.cavity.footprint;
  part.scoop_score = bowl ? clamp01(part.cavity.max_depth / (0.1 * width)) : 0.0;
  // A scraping face: flatter across than a handle (0.7 to 0.8 as thick as wide, where a scanned
  // steel blade reaches 0.57 and a fork's tines 0.27) and wide enough to carry the material.
  part.scrape_score = (1.0 - clamp01((roundness - 0.35) / 0.4)) * clamp01(width / 0.02);
  // A blade: flat as above and long for its width (a fork's head is 2.3 times, a knife's 4 to 6).
  part.cut_score = (1.0 - clamp01((roundness - 0.2) / 0.6)) * clamp01((elongation - 2.0) / 2.0);
}
}  // namespace detail

/// Builds the model from a cloud and part labels (from segment_parts, or given).
inline ToolModel build_tool_model(const Points3& points, Labels labels, double voxel_size, const ToolModelOptions& options = {}) {
  require_finite_points(points, "tool cloud");
  if (static_cast<Eigen::Index>(labels.size()) != points.cols()) throw Error("tool labels must have one entry per point");
  if (!(voxel_size > 0)) throw Error("tool model needs the cloud's voxel size");
  ToolModel model;
  model.points = points;
  model.voxel_size = voxel_size;
  model.diagonal = (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).norm();
  model.axes = principal_axes(points);
  int parts = 0;
  for (int l : labels) {
    if (l < 0) throw Error("tool labels must not be negative");
    parts = std::max(parts, l + 1);
  }
  model.parts.resize(static_cast<std::size_t>(parts));
  for (std::size_t i = 0; i < labels.size(); ++i) model.parts[static_cast<std::size_t>(labels[i])].points.push_back(static_cast<int>(i));
  for (const auto& p : model.parts)
    if (p.points.size() < 4) throw Error("every tool part needs at least 4 points (labels must be 0..k-1 without gaps)");
  model.labels = std::move(labels);
  for (auto& p : model.parts) detail::describe_part(p, model.points, voxel_size, options);
  // Parts touch when points of both share a cell of 2.5 voxels (or neighbouring cells).
  model.adjacency = Eigen::MatrixXi::Zero(parts, parts);
  const double cell = 2.5 * voxel_size;
  std::map<std::array<long, 3>, std::vector<int>> grid;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    auto& here = grid[grid_cell(points.col(i), cell)];
    const int l = model.labels[static_cast<std::size_t>(i)];
    if (std::find(here.begin(), here.end(), l) == here.end()) here.push_back(l);
  }
  for (const auto& [key, here] : grid)
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == grid.end()) continue;
          for (int a : here)
            for (int b : it->second)
              if (a != b) model.adjacency(a, b) = 1;
        }
  if (parts == 1) model.warnings.push_back("the tool was not split into parts: handle and head are guessed from its thinner end");
  return model;
}

namespace detail {
/// The gaps of at least `gap` between the `values` ((from, to) each) that chance would
/// rarely leave: as wide as `expected` points at the density beside them (of the points within
/// 3 mm beyond either edge). Points scattered at random, as a cloud sampled from a mesh is, leave
/// a stretch that long empty with a probability of exp(-expected).
inline std::vector<std::pair<double, double>> unlikely_gaps_of(std::vector<double> values, double gap, double expected) {
  std::sort(values.begin(), values.end());
  constexpr double beside = 0.003;
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 1; k < values.size(); ++k) {
    const double from = values[k - 1], to = values[k];
    if (to - from < gap) continue;
    const auto first = std::lower_bound(values.begin(), values.end(), from - beside);
    const auto last = std::upper_bound(values.begin(), values.end(), to + beside);
    const double density = static_cast<double>(last - first) / (2 * beside);
    if ((to - from) * density >= expected) out.emplace_back(from, to);
  }
  return out;
}

/// Teeth across one end of `raw` along `along`: the gaps across `across` in six slices 3 to 18 mm
/// inside the end that hold in place along the band (a sparse or noisy end opens gaps too, but
/// not the same ones slice after slice), counted when at least two hold in 4 of the 6 slices and
/// one of them is open in the two slices nearest the end (as a fork's are and a slotted turner's
/// are not): then those gaps plus one, else 1. Only gaps as wide as `expected` points beside
/// them count (`unlikely_gaps_of`).
inline int teeth_at_end(const Points3& raw, const Vector3& along, const Vector3& across, double gap, double half_slice, double expected) {
  std::vector<double> t(static_cast<std::size_t>(raw.cols()));
  for (Eigen::Index i = 0; i < raw.cols(); ++i) t[static_cast<std::size_t>(i)] = along.dot(raw.col(i));
  const double end = percentile(t, 0.998);  // a stray point beyond the end is not it
  std::vector<std::vector<std::pair<double, double>>> slices;
  for (int slice = 1; slice <= 6; ++slice) {
    const double at = end - 0.003 * slice;
    std::vector<double> w;
    for (Eigen::Index i = 0; i < raw.cols(); ++i)
      if (std::abs(t[static_cast<std::size_t>(i)] - at) <= half_slice) w.push_back(across.dot(raw.col(i)));
    slices.push_back(unlikely_gaps_of(std::move(w), gap, expected));
  }
  const auto open_in = [](const std::vector<std::pair<double, double>>& gaps, double middle) {
    return std::any_of(gaps.begin(), gaps.end(), [&](const auto& g) { return g.first <= middle && middle <= g.second; });
  };
  const auto holds_in = [&](double middle) {
    return std::count_if(slices.begin(), slices.end(), [&](const auto& gaps) { return open_in(gaps, middle); });
  };
  std::vector<std::pair<double, double>> lasting;  // distinct gaps that hold, as first seen
  bool open_at_end = false;
  for (std::size_t k = 0; k < slices.size(); ++k)
    for (const auto& g : slices[k]) {
      const double middle = 0.5 * (g.first + g.second);
      if (holds_in(middle) < 4) continue;
      open_at_end = open_at_end || (k == 0 && open_in(slices[1], middle));
      if (std::none_of(lasting.begin(), lasting.end(), [&](const auto& seen) { return seen.first <= middle && middle <= seen.second; }))
        lasting.push_back(g);
    }
  return lasting.size() >= 2 && open_at_end ? static_cast<int>(lasting.size()) + 1 : 1;
}
}  // namespace detail

/// Counts the teeth across both ends of the tool on its raw cloud (the voxels close a fork's 3-6
/// mm gaps) into `model.end_teeth`: the more of the two. Slices 3 mm thick (at least one point
/// spacing each side) hold enough points of a sparse scan to tell a fork's gaps from chance. A gap
/// counts from 1.5 times the raw points' median spacing and 1.2 mm, and from 5 points' width at the
/// density beside it. Measured on gen:all:0-199 (3 scan seeds) and on clouds sampled at random
/// (gen:all:0-99, 5 000 points, 5 seeds), against 1.5 mm slices, 2 spacings and 1.5 mm and 4
/// points: fork scans with teeth 581 → 589 of 600, other scans 0 → 0 of 6 600; sampled forks
/// 500 → 500 of 500, sampled knives with teeth 194 → 21 of 2 500, sampled spatulas, turners and
/// scrapers 206 → 12 of 1 500.
inline void count_end_teeth(ToolModel& model, const Eigen::Ref<const Points3>& raw) {
  require_finite_points(raw, "tool cloud");
  if (raw.cols() < 8) throw Error("counting a tool's teeth needs its raw cloud (at least 8 points)");
  const Points3 cloud = raw;
  const PointIndex index(cloud);
  std::vector<double> spacing;
  for (Eigen::Index i = 0; i < cloud.cols(); i += std::max<Eigen::Index>(1, cloud.cols() / 2000)) {
    std::array<Eigen::Index, 2> nearest{};
    std::array<double, 2> squared{};
    index.nearest(cloud.col(i), 2, nearest.data(), squared.data());
    spacing.push_back(std::sqrt(squared[1]));
  }
  const double step = median(spacing);
  const Vector3 along = model.axes.axes.col(0), across = model.axes.axes.col(1);
  const double gap = std::max(1.5 * step, 0.0012), half_slice = std::max(step, 0.0015);
  constexpr double expected = 5;
  model.end_teeth = std::max(detail::teeth_at_end(cloud, along, across, gap, half_slice, expected),
                             detail::teeth_at_end(cloud, -along, across, gap, half_slice, expected));
}

namespace detail {
/// The centroid of the points near the part's far end along `direction`, within `band` of the
/// extreme. Stray points of another part beyond the end are skipped: among the outermost 2 % of
/// the points, the extreme is taken below the last gap wider than `gap`.
inline Vector3 band_centroid(const ToolModel& model, const ToolPart& part, const Vector3& direction, double band, double gap,
                             int* count) {
  std::vector<double> t;
  t.reserve(part.points.size());
  for (int i : part.points) t.push_back(direction.dot(model.points.col(i)));
  std::vector<double> sorted = t;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  const std::size_t outer = std::max<std::size_t>(2, sorted.size() / 50);
  double extreme = sorted.front();
  for (std::size_t j = 0; j + 1 < std::min(outer, sorted.size()); ++j)
    if (sorted[j] - sorted[j + 1] > gap) extreme = sorted[j + 1];
  Vector3 sum = Vector3::Zero();
  int n = 0;
  for (std::size_t j = 0; j < t.size(); ++j)
    if (t[j] <= extreme && t[j] >= extreme - band) {
      sum += model.points.col(part.points[j]);
      ++n;
    }
  if (count != nullptr) *count = n;
  return sum / std::max(n, 1);
}
inline Eigen::Isometry3d frame_from(const Vector3& origin, const Vector3& z_axis, const Vector3& x_hint) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_axes(2, z_axis, 0, x_hint);
  T.translation() = origin;
  return T;
}
}  // namespace detail

namespace detail {

struct PartChoice {
  int handle = 0, action = 0;
  double task_score = 0;
};

/// Where the handle's line runs across a flat head: the distance of the handle's axis from the
/// middle of the head's width (in the head's plane, across the handle), as a share of that width.
/// 0 for a spatula's or a spoon's centred handle; a chef's knife's, a bread knife's and a
/// cleaver's handle runs along the spine, about 0.35 to 0.45 of the way from the middle.
inline double handle_offset(const ToolModel& model, const ToolPart& handle, const ToolPart& head) {
  const Vector3 across = head.axes.axes.col(2).cross(handle.axes.axes.col(0));
  if (across.norm() < 1e-6) return 0.0;  // the handle stands across the head's face
  const Vector3 w = across.normalized();
  std::vector<double> at;
  at.reserve(head.points.size());
  for (int i : head.points) at.push_back(w.dot(model.points.col(i)));
  const auto [lo, hi] = trimmed_range(std::move(at), 0.01);
  if (hi - lo <= model.voxel_size) return 0.0;
  return std::abs(w.dot(handle.axes.centroid) - 0.5 * (lo + hi)) / (hi - lo);
}

/// A blade hung from its handle: a flat head (as for `cut_score`) with the handle's line at
/// least a fifth of its width from the middle, so the edge faces away from the hand; a cleaver
/// as wide as half its length qualifies. Over 0-33 of every generated tool kind, 3 scan seeds,
/// the offset of flat non-blades (spatulas, turners, scrapers, spoons, ladles) stays below 0.04
/// on 95 % of scans and that of every knife kind but the table knife above 0.18.
inline double hung_blade_score(const ToolModel& model, const ToolPart& handle, const ToolPart& head) {
  const double width = std::max(head.extent(1), 1e-9);
  const double flat = 1.0 - clamp01((head.extent(2) / width - 0.2) / 0.6);
  return flat * clamp01((handle_offset(model, handle, head) - 0.1) / 0.1);
}

/// Whether a hand can hold part `h` while part `a` acts. A hand closes round a part at least
/// twice as long as it is wide (a spoon's or a ladle's bowl is 1.2 to 1.5 times), with no head
/// behind it: a part whose middle lies behind its own, wider than it by a fifth and more than
/// stray points or a cap (a quarter of its points), makes it a neck (the rest of a long handle
/// may lie behind). The acting part is the tool's working end: a part whose middle lies beyond
/// its own, wider by a fifth or with more points, makes it a neck or a strip of the head (a
/// spoon's neck before its bowl, a scraper's edge before the handle); a blade's tip that
/// segmentation cut off is narrower and smaller than the blade.
inline bool holdable(const ToolModel& model, int h, int a) {
  const ToolPart& handle = model.parts[static_cast<std::size_t>(h)];
  if (handle.extent(0) < 2.0 * handle.extent(1)) return false;
  if (h == a) return true;
  const ToolPart& head = model.parts[static_cast<std::size_t>(a)];
  Vector3 axis = model.axes.axes.col(0);
  if (axis.dot(head.box_centre - handle.box_centre) < 0) axis = -axis;
  const double at_handle = axis.dot(handle.box_centre), at_head = axis.dot(head.box_centre);
  for (std::size_t k = 0; k < model.parts.size(); ++k) {
    if (static_cast<int>(k) == h || static_cast<int>(k) == a) continue;
    const ToolPart& other = model.parts[k];
    const double at = axis.dot(other.box_centre);
    if (at < at_handle && 4 * other.points.size() > handle.points.size() && other.extent(1) > 1.2 * handle.extent(1)) return false;
    if (at > at_head && (other.extent(1) > 1.2 * head.extent(1) || other.points.size() > head.points.size())) return false;
  }
  return true;
}

/// The handle and the acting part: the pair that makes the best handle and the best tool for the
/// task among those a hand can hold (`holdable`; all pairs when none is); a handle is held at the
/// far end from the head (of a handle and its neck, the handle).
inline PartChoice choose_parts(const ToolModel& model, Task task) {
  const int parts = static_cast<int>(model.parts.size());
  // A blade or a scraping face is about as wide as its handle or wider (a spoon's or a ladle's
  // flat handle is neither for its bowl) ...
  auto pair_task_score = [&](int h, int a) {
    const ToolPart& head = model.parts[static_cast<std::size_t>(a)];
    double s = head.task_score(task);
    if (task == Task::cut && h != a) {
      const ToolPart& handle = model.parts[static_cast<std::size_t>(h)];
      // A blade's length runs along its handle, a wide scraper's edge across it: over 0-33 of
      // every generated kind (3 scan seeds) the chef's, paring, table and bread knives' heads lie
      // within 0.88 (|cos|) of their handles' line, the median scraper's at 0.01.
      const double along = clamp01((std::abs(head.axes.axes.col(0).dot(handle.axes.axes.col(0))) - 0.5) / 0.3);
      s = std::max(s * along, hung_blade_score(model, handle, head));
    }
    if (task != Task::scoop && h != a) {
      const ToolPart& handle = model.parts[static_cast<std::size_t>(h)];
      const double as_wide = clamp01((head.extent(1) / std::max(handle.extent(1), 1e-9) - 0.5) / 0.3);
      // ... or, like a table knife's blade, much thinner than a handle that is long for its width
      // (a spoon's bowl is at most 1.7 times as long as wide, a table knife's handle 3 or more)
      const double handle_like = clamp01((handle.extent(0) / std::max(handle.extent(1), 1e-9) - 2.0) / 1.0);
      const double thinner = clamp01((handle.extent(2) / std::max(head.extent(2), 1e-9) - 1.5) / 1.0) * handle_like;
      s *= std::max(as_wide, thinner);
    }
    return s;
  };
  // A blade or a scraping face is thinner than the handle that holds it: of a table knife's flat
  // handle and its blade, both long and flat, the thinner one acts.
  auto thinner_head = [&](int h, int a) {
    if (task == Task::scoop || h == a) return 0.0;
    const double handle_thickness = model.parts[static_cast<std::size_t>(h)].extent(2), head_thickness = model.parts[static_cast<std::size_t>(a)].extent(2);
    return 0.5 * clamp01((handle_thickness - head_thickness) / (2 * model.voxel_size));
  };
  std::vector<char> can_hold(static_cast<std::size_t>(parts * parts), 0);
  bool any_holdable = false;
  for (int h = 0; h < parts; ++h)
    for (int a = 0; a < parts; ++a)
      if (a != h || parts == 1) {
        can_hold[static_cast<std::size_t>(h * parts + a)] = holdable(model, h, a);
        any_holdable = any_holdable || can_hold[static_cast<std::size_t>(h * parts + a)];
      }
  PartChoice choice;
  double best = -1e300;
  for (int h = 0; h < parts; ++h)
    for (int a = 0; a < parts; ++a) {
      if (a == h && parts > 1) continue;
      if (any_holdable && !can_hold[static_cast<std::size_t>(h * parts + a)]) continue;
      const double apart = parts > 1 ? (model.parts[static_cast<std::size_t>(h)].box_centre - model.parts[static_cast<std::size_t>(a)].box_centre).norm() /
                                           model.diagonal
                                     : 0.0;
      const double score = model.parts[static_cast<std::size_t>(h)].handle_score + 2.0 * pair_task_score(h, a) + 0.5 * apart + thinner_head(h, a);
      if (score > best) {
        best = score;
        choice.handle = h;
        choice.action = a;
      }
    }
  choice.task_score = pair_task_score(choice.handle, choice.action);
  return choice;
}

struct Grasp {
  Vector3 axis;   ///< the tool's major axis, from the handle towards the head
  Vector3 point;
  double confidence = 0;
};

/// Where the hand holds and which way the tool points. With a handle part: along it the middle
/// of its extent; across it the fitted shape's centre, which a one-sided scan does not pull
/// towards the camera the way the points' box does. A single part is held at the end whose outer
/// third is narrower.
inline Grasp grasp_of(const ToolModel& model, const ToolPart& handle, const ToolPart& head) {
  Grasp g{model.axes.axes.col(0), handle.box_centre, clamp01(handle.handle_score / 1.5)};
  if (model.parts.size() > 1) {
    if (g.axis.dot(head.box_centre - handle.box_centre) < 0) g.axis = -g.axis;
    const Vector3 local = handle.axes.axes.transpose() * (handle.shape.world_T_shape.translation() - handle.box_centre);
    const bool fit_ok = handle.fit_inliers > 0.5 && (local.array().abs() <= 0.6 * handle.extent.array() + model.voxel_size).all();
    if (fit_ok)
      for (int k = 1; k < 3; ++k) g.point += handle.axes.axes.col(k) * std::clamp(local(k), -0.5 * handle.extent(k), 0.5 * handle.extent(k));
    return g;
  }
  const Eigen::RowVectorXd t = g.axis.transpose() * model.points;
  const double lo = t.minCoeff(), hi = t.maxCoeff();
  auto spread = [&](bool low_end) {
    std::vector<int> idx;
    for (Eigen::Index i = 0; i < t.size(); ++i)
      if (low_end ? t(i) < lo + (hi - lo) / 3 : t(i) > hi - (hi - lo) / 3) idx.push_back(static_cast<int>(i));
    Points3 p(3, static_cast<Eigen::Index>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k) p.col(static_cast<Eigen::Index>(k)) = model.points.col(idx[k]);
    return std::pair{p.rowwise().mean().eval(), p.cols() > 2 ? principal_axes(p).variances(1) : 0.0};
  };
  const auto [low_centre, low_spread] = spread(true);
  const auto [high_centre, high_spread] = spread(false);
  if (low_spread > high_spread) g.axis = -g.axis;
  g.point = low_spread > high_spread ? high_centre : low_centre;
  g.confidence *= 0.5;
  return g;
}

struct Blade {
  Vector3 along, across;  ///< the blade's length (away from the handle) and the way its edge faces
  Vector3 point;          ///< the edge in the middle of the blade's length
  int edge_points = 0;
};

/// The blade: the head's long in-plane axis; the edge on the side away from the handle's line,
/// or on the thinner side when the handle is centred; its point among the extreme points across
/// within a slice around the middle of its length.
inline Blade blade_of(const ToolModel& model, const ToolPart& head, const Vector3& axis, const Vector3& grasp, double band) {
  Blade b;
  b.along = head.axes.axes.col(0);
  if (b.along.dot(axis) < 0) b.along = -b.along;
  const Vector3& along = b.along;
  Vector3& across = b.across;
  across = head.axes.axes.col(2).cross(along).normalized();
  const Eigen::RowVectorXd w = [&] {
    Eigen::RowVectorXd out(static_cast<Eigen::Index>(head.points.size()));
    for (std::size_t k = 0; k < head.points.size(); ++k) out(static_cast<Eigen::Index>(k)) = across.dot(model.points.col(head.points[k]) - head.box_centre);
    return out;
  }();
  const double half = 0.5 * head.extent(1);
  const double offset = across.dot(grasp - head.box_centre);
  if (std::abs(offset) > 0.15 * head.extent(1)) {
    if (offset > 0) across = -across;
  } else {
    auto thickness = [&](double side) {
      double lo = 1e300, hi = -1e300;
      for (std::size_t k = 0; k < head.points.size(); ++k)
        if (side * w(static_cast<Eigen::Index>(k)) > 0.5 * half) {
          const double d = head.axes.axes.col(2).dot(model.points.col(head.points[k]));
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
      return hi > lo ? hi - lo : 0.0;
    };
    if (thickness(-1.0) < thickness(1.0)) across = -across;
  }
  b.point = head.box_centre;
  double t_lo = 1e300, t_hi = -1e300;
  for (int i : head.points) {
    t_lo = std::min(t_lo, along.dot(model.points.col(i)));
    t_hi = std::max(t_hi, along.dot(model.points.col(i)));
  }
  const double middle = 0.5 * (t_lo + t_hi), slice = std::max(band, 0.05 * (t_hi - t_lo));
  double extreme = -1e300;
  for (int i : head.points)
    if (std::abs(along.dot(model.points.col(i)) - middle) <= slice) extreme = std::max(extreme, across.dot(model.points.col(i)));
  Vector3 sum = Vector3::Zero();
  for (int i : head.points)
    if (std::abs(along.dot(model.points.col(i)) - middle) <= slice && across.dot(model.points.col(i)) >= extreme - 1.5 * band) {
      sum += model.points.col(i);
      ++b.edge_points;
    }
  if (b.edge_points > 0) b.point = sum / b.edge_points;
  return b;
}

/// On the edge's line through `blade.point`, the farthest point towards the tip up to which the
/// edge of `points` (the head and what lies beyond it) stays within `band` of where it is at the
/// blade point, read in steps of `2 band` along the blade (the edge: the points' extreme across
/// in a step). A step without points (a hole in the scan) neither extends nor ends it.
inline Vector3 full_edge_end(const ToolModel& model, const std::vector<int>& points, const Blade& blade, double band) {
  const double t0 = blade.along.dot(blade.point), step = 2 * band;
  struct Step {
    double edge, farthest;  // the edge's extreme across in the step, the farthest point along
  };
  std::map<long, Step> steps;  // by index beyond the blade point
  for (int i : points) {
    const double t = blade.along.dot(model.points.col(i)) - t0;
    if (t < 0) continue;
    const double w = blade.across.dot(model.points.col(i));
    const auto [it, fresh] = steps.try_emplace(static_cast<long>(std::floor(t / step)), Step{w, t});
    if (!fresh) it->second = {std::max(it->second.edge, w), std::max(it->second.farthest, t)};
  }
  const auto at_point = steps.find(0);
  if (at_point == steps.end()) return blade.point;
  const double depth = at_point->second.edge;
  double reach = 0;
  for (const auto& [k, s] : steps) {
    if (s.edge < depth - band) break;
    reach = s.farthest;
  }
  return blade.point + reach * blade.along;
}

}  // namespace detail

/// The features of a segmented tool for a task: which part is held and which acts, the grasp,
/// tip, heel, face, bowl and blade, and the task frame; `usable` false (with the reason) when no
/// part looks fit for the task.
inline ToolFeatures tool_features(const ToolModel& model, Task task, const ToolFeatureOptions& options = {}) {
  if (model.parts.empty()) throw Error("tool model has no parts");
  ToolFeatures f;
  f.task = task;
  const int parts = static_cast<int>(model.parts.size());
  const detail::PartChoice choice = detail::choose_parts(model, task);
  f.handle_part = choice.handle;
  f.action_part = choice.action;
  f.task_score = choice.task_score;
  const ToolPart& handle = model.parts[static_cast<std::size_t>(f.handle_part)];
  const ToolPart& head = model.parts[static_cast<std::size_t>(f.action_part)];
  f.usable = f.task_score >= options.min_task_score;
  if (!f.usable)
    f.reason = "no part looks fit to " + std::string(to_string(task)) + " (best score " + std::to_string(f.task_score) + ", needs " +
               std::to_string(options.min_task_score) + ")";
  // Tines are no edge. They still push butter along (the YCB fork scrapes in all 13 containers of
  // the YCB sweep), so scraping is left to the face's score.
  if (task == Task::cut && model.end_teeth >= 3) {
    f.usable = false;
    f.reason = "the tool ends in " + std::to_string(model.end_teeth) + " tines (a fork): no edge to cut with";
  }
  const double band = options.band_voxels * model.voxel_size;

  const detail::Grasp g = detail::grasp_of(model, handle, head);
  const Vector3& axis = g.axis;
  const Vector3& grasp = g.point;
  f.major_axis = {axis, g.confidence, -1};
  f.grasp_point = {grasp, g.confidence, f.handle_part};
  Vector3 handle_axis = handle.axes.axes.col(0);
  if (handle_axis.dot(axis) < 0) handle_axis = -handle_axis;
  f.grasp_frame = {detail::frame_from(grasp, handle_axis, handle.axes.axes.col(1)), g.confidence, f.handle_part};

  const double head_confidence = detail::clamp01(f.task_score);
  // The tip is the far end of the head and of whatever lies beyond it (a blade's point that
  // segmentation cut off as a part of its own).
  ToolPart far_side;
  for (const auto& p : model.parts)
    if (&p == &head || (parts > 1 && axis.dot(p.box_centre - head.box_centre) > 0 && axis.dot(p.box_centre - grasp) > 0))
      far_side.points.insert(far_side.points.end(), p.points.begin(), p.points.end());
  int tip_count = 0, heel_count = 0;
  const Vector3 tip = detail::band_centroid(model, far_side, axis, band, 2 * model.voxel_size, &tip_count);
  const Vector3 heel = detail::band_centroid(model, head, -axis, band, 2 * model.voxel_size, &heel_count);
  f.tip = {tip, head_confidence * detail::clamp01(tip_count / 3.0), f.action_part};
  f.heel = {heel, head_confidence * detail::clamp01(heel_count / 3.0), f.action_part};
  f.action_centre = {head.box_centre, head_confidence, f.action_part};

  // The head's face: its thinnest axis, turned so the handle lies on its positive side.
  Vector3 normal = head.axes.axes.col(2);
  const double handle_side = normal.dot(grasp - head.box_centre);
  if (std::abs(handle_side) > 0.5 * model.voxel_size ? handle_side < 0 : normal.dot(head.cavity.up) < 0) normal = -normal;
  f.face_normal = {normal, detail::clamp01(head.scrape_score), f.action_part};
  f.scoop_up = {head.cavity.up, detail::clamp01(head.scoop_score), f.action_part};

  const detail::Blade blade = detail::blade_of(model, head, axis, grasp, band);
  const double blade_confidence = detail::clamp01(head.cut_score) * detail::clamp01(blade.edge_points / 5.0);
  f.blade_point = {blade.point, blade_confidence, f.action_part};
  f.blade_direction = {blade.along, blade_confidence, f.action_part};
  f.edge_down = {blade.across, blade_confidence, f.action_part};
  f.full_edge_end = {detail::full_edge_end(model, far_side.points, blade, band), blade_confidence, f.action_part};

  switch (task) {
    case Task::scoop: f.tool_T_task = {detail::frame_from(head.box_centre, head.cavity.up, axis), f.scoop_up.confidence, f.action_part}; break;
    case Task::scrape: f.tool_T_task = {detail::frame_from(head.box_centre, normal, axis), f.face_normal.confidence, f.action_part}; break;
    case Task::cut: f.tool_T_task = {detail::frame_from(blade.point, -blade.across, blade.along), blade_confidence, f.action_part}; break;
  }
  return f;
}

}  // namespace tooluse::perception
