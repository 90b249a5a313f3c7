#pragma once
// ContainerModel and its features, measured from the cloud: the opening axis (the turn in which
// the container holds the most, so clouds stored upside down or rotated do not matter), the rim
// (the top band of points along that axis, fitted with a superellipse, not the top of a fitted
// superparaboloid, which tends to sit above the real rim), the aperture centre, the inner depth
// (rim to the inner bottom seen in the cloud, not assumed), and the rim point nearest a query.
#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/core/math.hpp"
#include "tooluse/core/random.hpp"
#include "tooluse/core/statistics.hpp"
#include "tooluse/geometry/pca.hpp"
#include "tooluse/perception/cavity.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/perception/types.hpp"
#include "tooluse/superquadric/fit.hpp"

namespace tooluse::perception {

namespace detail {

/// Circle through 2-D points: algebraic start, then Gauss-Newton on the geometric distance.
inline Eigen::Vector3d fit_circle(const std::vector<Eigen::Vector2d>& p) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(p.size()), 3);
  Eigen::VectorXd y(static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    A.row(static_cast<Eigen::Index>(i)) << 2 * p[i].x(), 2 * p[i].y(), 1;
    y(static_cast<Eigen::Index>(i)) = p[i].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(y);
  Eigen::Vector3d c(s(0), s(1), std::sqrt(std::max(1e-12, s(2) + s(0) * s(0) + s(1) * s(1))));
  for (int it = 0; it < 10; ++it) {
    Eigen::MatrixXd J(static_cast<Eigen::Index>(p.size()), 3);
    Eigen::VectorXd r(static_cast<Eigen::Index>(p.size()));
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d d = p[i] - c.head<2>();
      const double n = std::max(d.norm(), 1e-12);
      r(static_cast<Eigen::Index>(i)) = n - c(2);
      J.row(static_cast<Eigen::Index>(i)) << -d.x() / n, -d.y() / n, -1;
    }
    const Eigen::Vector3d step = J.colPivHouseholderQr().solve(-r);
    c += step;
    if (step.norm() < 1e-10) break;
  }
  return c;
}

/// The circle through the most points within `gate` or a fifth of the least-squares circle's
/// radius of it (an oval rim's points all are), of 256 circles through three of them (drawn with
/// a fixed seed), refitted to those points: a start that a handle's points, a fifth of them or
/// more, do not pull off the rim.
inline Eigen::Vector3d consensus_circle(const std::vector<Eigen::Vector2d>& p, double gate) {
  if (p.size() < 8) return fit_circle(p);
  Rng rng(1);
  Eigen::Vector3d best = fit_circle(p);
  std::size_t best_count = 0;
  const double within = std::max(gate, 0.2 * best(2));  // one scale for all: a wider circle earns no wider gate
  auto inliers = [&](const Eigen::Vector3d& c) {
    std::vector<Eigen::Vector2d> in;
    for (const auto& q : p)
      if (std::abs((q - c.head<2>()).norm() - c(2)) <= within) in.push_back(q);
    return in;
  };
  for (int trial = 0; trial < 256; ++trial) {
    const Eigen::Vector2d a = p[rng.index(p.size())], b = p[rng.index(p.size())], c = p[rng.index(p.size())];
    const Eigen::Vector2d ab = b - a, ac = c - a;
    const double det = 2 * (ab.x() * ac.y() - ab.y() * ac.x());
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector2d centre = a + Eigen::Vector2d(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm(), ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / det;
    const Eigen::Vector3d circle(centre.x(), centre.y(), (a - centre).norm());
    const std::size_t count = inliers(circle).size();
    if (count > best_count) {
      best_count = count;
      best = circle;
    }
  }
  const std::vector<Eigen::Vector2d> in = inliers(best);
  return in.size() >= 8 ? fit_circle(in) : best;
}

/// The signed distance of p from a superellipse s = (cx, cy, a, b, angle, exponent) along the ray
/// from its centre (negative inside).
template <class T>
T superellipse_residual(const Eigen::Vector2d& p, const T* s) {
  using std::cos;
  using std::pow;
  using std::sin;
  using std::sqrt;
  const T dx = T(p.x()) - s[0], dy = T(p.y()) - s[1];
  const T c = cos(s[4]), sn = sin(s[4]);
  const T u = c * dx + sn * dy, v = -sn * dx + c * dy;
  const T rho = sqrt(u * u + v * v);
  const T a = smooth_abs(s[2]), b = smooth_abs(s[3]);
  if (value_of(rho) < 1e-12) return -(value_of(a) < value_of(b) ? a : b);
  const T F = pow(smooth_abs_pow(u / a, T(2) / s[5]) + smooth_abs_pow(v / b, T(2) / s[5]), s[5] / T(2));
  return rho * (T(1) - T(1) / F);
}
inline double superellipse_residual(const Eigen::Vector2d& p, const Eigen::Matrix<double, 6, 1>& s) {
  return superellipse_residual(p, s.data());
}

/// The residuals of the rim points for TinySolver, over (cx, cy, a, b, angle, t): the exponent is
/// 1 + 0.8 tanh(t), kept within (0.2, 1.8) (a rhombus to a near-rectangle) without bounds.
struct SuperellipseCost {
  const std::vector<Eigen::Vector2d>* points;
  int NumResiduals() const { return static_cast<int>(points->size()); }
  template <class T>
  bool operator()(const T* x, T* residuals) const {
    using std::tanh;
    const T s[6] = {x[0], x[1], x[2], x[3], x[4], T(1) + T(0.8) * tanh(x[5])};
    for (std::size_t i = 0; i < points->size(); ++i) residuals[i] = superellipse_residual((*points)[i], s);
    return true;
  }
};

/// The least-squares superellipse through 2-D points from the start s (Ceres' TinySolver,
/// Levenberg-Marquardt with automatic derivatives).
inline Eigen::Matrix<double, 6, 1> fit_superellipse(const std::vector<Eigen::Vector2d>& p, const Eigen::Matrix<double, 6, 1>& start) {
  const SuperellipseCost cost{&p};
  using Function = ceres::TinySolverAutoDiffFunction<SuperellipseCost, Eigen::Dynamic, 6>;
  const Function function(cost);
  ceres::TinySolver<Function> solver;
  solver.options.max_num_iterations = 40;
  Eigen::Matrix<double, 6, 1> x = start;
  x(5) = std::atanh(std::clamp((start(5) - 1.0) / 0.8, -0.999, 0.999));
  solver.Solve(function, &x);
  Eigen::Matrix<double, 6, 1> s = x;
  s(2) = std::max(std::abs(x(2)), 1e-4);
  s(3) = std::max(std::abs(x(3)), 1e-4);
  s(5) = 1.0 + 0.8 * std::tanh(x(5));
  if (!s.allFinite()) return start;  // a degenerate rim keeps its circle
  return s;
}
}  // namespace detail

namespace detail {

/// The turn in which the cloud holds the most, within `options.opening_within` when anything
/// opens there; a warning says how far off the one taken faces when nothing does.
inline Cavity opening_of(const Points3& points, double voxel_size, const ContainerOptions& options, std::vector<std::string>& warnings) {
  const PrincipalAxes axes = principal_axes(points);
  const double cell = options.cavity_cell_voxels * voxel_size;
  Points3 candidates(3, 16);
  candidates << axes.axes, cube_directions();
  Cavity cavity = deepest_opening(points, candidates, cell, options.opening_within);
  // It holds something when the water would stand two voxels deep over a tenth of its outline
  // (water over unseen cells counts: a narrow neck seen from the side hides its inside).
  const auto holds = [&](const Cavity& c) { return c.volume > 0.2 * voxel_size * c.footprint; };
  if (!holds(cavity) && options.opening_within.half_angle < std::numbers::pi) {
    // nothing opens within the cone (a far container seen at a grazing angle): take what the
    // cloud holds in any direction, and say how far that is from where the opening was expected
    const Cavity any = deepest_opening(points, candidates, cell);
    if (holds(any)) {
      cavity = any;
      const double off = std::acos(std::clamp(any.up.dot(options.opening_within.axis), -1.0, 1.0)) * 180 / std::numbers::pi;
      warnings.push_back("no opening found within " + std::to_string(static_cast<int>(std::lround(options.opening_within.half_angle * 180 / std::numbers::pi))) +
                         " degrees of the expected direction: the one taken faces " + std::to_string(static_cast<int>(std::lround(off))) +
                         " degrees from it");
    }
  }
  if (!holds(cavity))
    throw Error("the container cloud holds nothing in any orientation: no opening found (is it a container, or a cloud of its outside only?)");
  return cavity;
}

struct RimBand {
  Vector3 up;              ///< the opening axis, refined by the band's plane
  std::vector<int> points; ///< the cloud's columns in the band
};

/// The top band along the opening axis; the band's plane refines the axis once (an opening found
/// within the cone stays within it).
inline RimBand rim_band(const Points3& points, const Vector3& opening_up, double band, const DirectionCone& opening_within) {
  RimBand out{opening_up, {}};
  Vector3& up = out.up;
  std::vector<int>& rim = out.points;
  for (int round = 0; round < 2; ++round) {
    std::vector<double> h(static_cast<std::size_t>(points.cols()));
    for (Eigen::Index i = 0; i < points.cols(); ++i) h[static_cast<std::size_t>(i)] = up.dot(points.col(i));
    const double top = percentile(h, 0.995);
    rim.clear();
    for (Eigen::Index i = 0; i < points.cols(); ++i)
      if (h[static_cast<std::size_t>(i)] >= top - band && h[static_cast<std::size_t>(i)] <= top + band) rim.push_back(static_cast<int>(i));
    if (rim.size() < 8) throw Error("too few points at the top of the container to find its rim");
    if (round == 1) break;
    Points3 r(3, static_cast<Eigen::Index>(rim.size()));
    for (std::size_t k = 0; k < rim.size(); ++k) r.col(static_cast<Eigen::Index>(k)) = points.col(rim[k]);
    Vector3 normal = principal_axes(r).axes.col(2);
    if (normal.dot(up) < 0) normal = -normal;
    const bool keep_in_cone = opening_within.admits(opening_up);
    if (normal.dot(up) > std::cos(20.0 * std::numbers::pi / 180) && (!keep_in_cone || opening_within.admits(normal))) up = normal;
  }
  return out;
}

/// The rim through the band's points, in the plane across `band.up`: a robust circle (the
/// consensus circle, then three rounds of 3-MAD rejection: handles, spills, outliers drop out),
/// then a superellipse when the
/// rim is seen on 70 % of its circumference and fits clearly better.
inline Rim fit_rim(const Points3& points, const RimBand& band, double voxel_size) {
  const Vector3& up = band.up;
  const Vector3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  std::vector<Eigen::Vector2d> flat;
  std::vector<double> heights;
  for (int i : band.points) {
    flat.emplace_back(e1.dot(points.col(i)), e2.dot(points.col(i)));
    heights.push_back(up.dot(points.col(i)));
  }
  std::vector<char> inlier(flat.size(), 1);
  Eigen::Vector3d circle = consensus_circle(flat, std::max(2 * voxel_size, 0.004));
  for (int round = 0; round < 3; ++round) {
    std::vector<double> dev;
    for (const auto& p : flat) dev.push_back(std::abs((p - circle.head<2>()).norm() - circle(2)));
    const double mad = 1.4826 * percentile(dev, 0.5);
    const double gate = std::max(3 * mad, voxel_size);
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t k = 0; k < flat.size(); ++k) {
      inlier[k] = dev[k] <= gate;
      if (inlier[k]) kept.push_back(flat[k]);
    }
    if (kept.size() < 8) break;
    circle = fit_circle(kept);
  }
  std::vector<Eigen::Vector2d> kept;
  std::vector<double> kept_heights;
  std::array<int, 36> sectors{};
  for (std::size_t k = 0; k < flat.size(); ++k) {
    if (!inlier[k]) continue;
    kept.push_back(flat[k]);
    kept_heights.push_back(heights[k]);
    const Eigen::Vector2d d = flat[k] - circle.head<2>();
    const int sector = static_cast<int>((std::atan2(d.y(), d.x()) + std::numbers::pi) / (2 * std::numbers::pi) * 36) % 36;
    sectors[static_cast<std::size_t>(sector)] = 1;
  }
  Rim r;
  r.points = static_cast<int>(kept.size());
  r.coverage = static_cast<double>(std::count(sectors.begin(), sectors.end(), 1)) / 36.0;
  Eigen::Matrix<double, 6, 1> s;
  s << circle(0), circle(1), circle(2), circle(2), 0.0, 1.0;
  auto rms = [&](const Eigen::Matrix<double, 6, 1>& x) {
    double sum = 0;
    for (const auto& p : kept) sum += std::pow(superellipse_residual(p, x), 2);
    return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(kept.size(), 1)));
  };
  r.rms = rms(s);
  // From half the circumference on (where the warning below stops), measured on the generated
  // corpus: 0.7 left oval dishes seen on one side fitted as circles, their centres 2-5 cm off.
  if (r.coverage >= 0.5 && kept.size() >= 24) {
    // Start the superellipse along the rim points' principal axis, so a and b need not swap.
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : kept) cov += (p - circle.head<2>()) * (p - circle.head<2>()).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    s(4) = std::atan2(eig.eigenvectors()(1, 1), eig.eigenvectors()(0, 1));
    const Eigen::Matrix<double, 6, 1> fitted = fit_superellipse(kept, s);
    const double fitted_rms = rms(fitted);
    if (fitted_rms < 0.85 * r.rms) {  // only a clearly better fit earns four more parameters
      s = fitted;
      r.rms = fitted_rms;
      r.circle = false;
    }
  }
  const double rim_height = percentile(kept_heights, 0.8);  // the rim's top, not the walls below it
  r.normal = up;
  r.a = s(2);
  r.b = s(3);
  r.exponent = s(5);
  r.major_direction = std::cos(s(4)) * e1 + std::sin(s(4)) * e2;
  r.centre = s(0) * e1 + s(1) * e2 + rim_height * up;
  return r;
}

/// The points of `indices` within 15 % of the radius (and a voxel) of the circle, across its axis.
inline std::vector<Vector3> near_circle(const Points3& points, const std::vector<int>& indices, const Rim& circle, double voxel_size) {
  std::vector<Vector3> near;
  for (int i : indices) {
    const Vector3 d = points.col(i) - circle.centre;
    if (std::abs((d - d.dot(circle.normal) * circle.normal).norm() - circle.radius()) < 0.15 * circle.radius() + voxel_size) near.push_back(points.col(i));
  }
  return near;
}

/// The normal of the plane through `near`, refitted without the points more than three MADs (and
/// a voxel) off it: a notch in the rim (a hole, a chip) drops its points below the plane and
/// would tilt a least-squares one.
inline Vector3 trimmed_plane_normal(std::vector<Vector3> near, double voxel_size) {
  PrincipalAxes plane = principal_axes(to_points(near));
  for (int round = 0; round < 3; ++round) {
    std::vector<double> off;
    for (const Vector3& q : near) off.push_back(std::abs(plane.axes.col(2).dot(q - plane.centroid)));
    const double gate = std::max(3 * 1.4826 * median(off), voxel_size);
    std::vector<Vector3> kept;
    for (std::size_t k = 0; k < near.size(); ++k)
      if (off[k] <= gate) kept.push_back(near[k]);
    if (kept.size() < 8 || kept.size() == near.size()) break;
    near = std::move(kept);
    plane = principal_axes(to_points(near));
  }
  return plane.axes.col(2);
}

/// The crest again across the plane through its points near `circle`, until the axis settles
/// (a crest across a wrong axis still lies mostly on the rim), at most 20 degrees from
/// `opening_up` and within the cone when that is.
inline RimBand settled_crest(const Points3& points, RimBand crest, Rim circle, const Vector3& opening_up, double cell, double voxel_size,
                             const DirectionCone& opening_within) {
  const bool keep_in_cone = opening_within.admits(opening_up);
  for (int round = 0; round < 4; ++round) {
    const std::vector<Vector3> near = near_circle(points, crest.points, circle, voxel_size);
    if (near.size() < 8) break;
    Vector3 normal = trimmed_plane_normal(near, voxel_size);
    if (normal.dot(crest.up) < 0) normal = -normal;
    if (!(normal.dot(opening_up) > std::cos(20.0 * std::numbers::pi / 180) && (!keep_in_cone || opening_within.admits(normal)))) break;
    const bool settled = normal.dot(crest.up) > std::cos(0.5 * std::numbers::pi / 180);
    RimBand next{normal, crest_points(points, normal, circle.centre, cell, cell)};
    if (next.points.size() < 8) break;
    crest = std::move(next);
    circle = fit_rim(points, crest, voxel_size);
    if (settled) break;
  }
  return crest;
}

/// The median of each coordinate.
inline Vector3 coordinate_median(const Points3& points) {
  Vector3 median;
  std::vector<double> coordinate(static_cast<std::size_t>(points.cols()));
  for (int i = 0; i < 3; ++i) {
    for (Eigen::Index k = 0; k < points.cols(); ++k) coordinate[static_cast<std::size_t>(k)] = points(i, k);
    median(i) = percentile(coordinate, 0.5);
  }
  return median;
}

/// The rim's points: the crest of the wall around the opening (`crest_points`), however high a
/// handle beside it rises. The rays start from each of `starts` (points likely inside the
/// opening); of those crests and the top bands along the axis and along `band_up`, the one whose
/// circle has points along the greatest length of it is taken.
inline RimBand rim_crest(const Points3& points, const Vector3& opening_up, const std::vector<Vector3>& starts, const Vector3& band_up, double cell, double band,
                         double voxel_size, const DirectionCone& opening_within) {
  RimBand best{opening_up, {}};
  Rim best_circle;
  std::size_t best_kept = 0;
  double best_score = 0;
  bool best_is_band = false;
  std::vector<RimBand> candidates;
  for (const Vector3& inside : starts) candidates.push_back({opening_up, crest_points(points, opening_up, inside, cell, cell)});
  const std::size_t first_band = candidates.size();
  for (const Vector3& up : {opening_up, band_up}) {
    try {
      candidates.push_back(rim_band(points, up, band, opening_within));  // a scan closed under the rim has no crest inside
    } catch (const Error&) {  // too few points at the top: the crests may still do
    }
  }
  // A rim lies within the cloud: a circle wider than it, through a short arc (a handle's edge),
  // is no rim, however long the arc its radius makes of it.
  const double widest = 0.5 * (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).norm() + voxel_size;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    RimBand& candidate = candidates[k];
    if (candidate.points.size() < 8) continue;
    const Rim circle = fit_rim(points, candidate, voxel_size);
    if (!(circle.radius() <= widest)) continue;
    const std::vector<Vector3> near = near_circle(points, candidate.points, circle, voxel_size);
    // the rim is the widest circle seen all around the opening: the length of its arcs with points
    const Vector3 e1 = circle.normal.unitOrthogonal(), e2 = circle.normal.cross(e1);
    std::array<char, 36> sectors{};
    for (const Vector3& q : near) {
      const Vector3 d = q - circle.centre;
      sectors[static_cast<std::size_t>(static_cast<int>((std::atan2(e2.dot(d), e1.dot(d)) + std::numbers::pi) / (2 * std::numbers::pi) * 36) % 36)] = 1;
    }
    const std::size_t kept = near.size();
    const double score = static_cast<double>(std::count(sectors.begin(), sectors.end(), 1)) * circle.radius();
    if (kept >= 8 && score > best_score) {
      best_score = score;
      best_is_band = k >= first_band;
      best_kept = kept;
      best = std::move(candidate);
      best_circle = circle;
    }
  }
  if (best_kept < 8) return rim_band(points, opening_up, band, opening_within);  // throws, naming the problem, when nothing will do
  return best_is_band ? best : settled_crest(points, std::move(best), best_circle, opening_up, cell, voxel_size, opening_within);
}

struct InnerBottom {
  double depth = 0, confidence = 0;
};

using CellKey = std::pair<long, long>;
using CellGrid = std::map<CellKey, double>;

/// Each cell's `pick` (a max or a min) over its 3 x 3 neighbourhood.
template <class Pick>
CellGrid over_neighbours(const CellGrid& grid, Pick pick) {
  CellGrid out;
  for (const auto& [key, h] : grid) {
    double v = h;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        if (const auto it = grid.find({key.first + dx, key.second + dy}); it != grid.end()) v = pick(v, it->second);
    out[key] = v;
  }
  return out;
}

/// Each cell's median over its (2 `half` + 1)^2 neighbourhood.
inline CellGrid median_over(const CellGrid& grid, long half) {
  CellGrid out;
  for (const auto& [key, h] : grid) {
    std::vector<double> around;
    for (long dx = -half; dx <= half; ++dx)
      for (long dy = -half; dy <= half; ++dy)
        if (const auto it = grid.find({key.first + dx, key.second + dy}); it != grid.end()) around.push_back(it->second);
    out[key] = median(std::move(around));
  }
  return out;
}

/// The points under the aperture within `reach` of its radius, by cell across the axis: (x, y,
/// height over the rim).
inline std::map<CellKey, std::vector<Vector3>> cells_under_aperture(const Points3& points, const Rim& r, double cell, double reach) {
  const Vector3& up = r.normal;
  const Vector3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  std::map<CellKey, std::vector<Vector3>> cells;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Vector3 d = points.col(i) - r.centre;
    const double x = e1.dot(d), y = e2.dot(d);
    if (std::hypot(x, y) > reach * r.radius()) continue;
    cells[{static_cast<long>(std::floor(x / cell)), static_cast<long>(std::floor(y / cell))}].emplace_back(x, y, up.dot(d));
  }
  return cells;
}

/// The height of the top surface under the aperture, cell by cell, smoothed.
/// - A cell's own: the median of its points within a voxel of its highest, so that neither the
///   noise (the highest point sits about two sigmas above the surface) nor the outside seen through
///   a gap below it moves it.
/// - A closing (the 3 x 3 highest, then the 3 x 3 lowest of that) fills a gap up to two cells
///   wide and keeps a bowl's wide low end.
/// - The 5 x 5 medians of that: from the head a cell's sigma is about a millimetre, the size of a
///   plate's tolerance.
inline CellGrid top_surface(const std::map<CellKey, std::vector<Vector3>>& cells, double voxel_size) {
  CellGrid top;
  for (const auto& [key, inside] : cells) {
    double highest = -std::numeric_limits<double>::infinity();
    for (const Vector3& q : inside) highest = std::max(highest, q.z());
    std::vector<double> surface;
    for (const Vector3& q : inside)
      if (q.z() >= highest - voxel_size) surface.push_back(q.z());
    top[key] = median(std::move(surface));
  }
  const CellGrid closed = over_neighbours(over_neighbours(top, [](double p, double q) { return std::max(p, q); }),
                                          [](double p, double q) { return std::min(p, q); });
  return median_over(closed, 2);
}

/// Whether the points of the cell's 3 x 3 neighbourhood lie on a surface flatter than 45 degrees:
/// only that is a bottom (seen past a tall near wall, the far wall's foot may be all there is
/// under the aperture).
inline bool flat_around(const std::map<CellKey, std::vector<Vector3>>& cells, const CellKey& key) {
  std::vector<Vector3> around;
  for (long dx = -1; dx <= 1; ++dx)
    for (long dy = -1; dy <= 1; ++dy)
      if (const auto it = cells.find({key.first + dx, key.second + dy}); it != cells.end()) around.insert(around.end(), it->second.begin(), it->second.end());
  return around.size() < 4 || std::abs(principal_axes(to_points(around)).axes.col(2).z()) >= std::cos(std::numbers::pi / 4);
}

/// The inner bottom: the top surface under the aperture's middle (the inside, not the outside
/// underneath), flat enough to be one. Its height under the aperture centre, as the model states
/// it, when enough of the middle (a quarter of the radius) is seen: a rim tilted by a few degrees
/// would put a flat bottom's low end at one side. Else the low end of what is seen. A cell counts
/// for its points: a sparse one at a gap's edge is a noisy one. The confidence is the share of the
/// aperture's middle seen. Nothing when too little under the aperture is seen.
inline std::optional<InnerBottom> inner_bottom(const Points3& points, const Rim& r, double cell, double voxel_size) {
  const double middle = 0.25 * r.radius();
  const auto in_middle = [&](const CellKey& key) {
    return std::hypot((static_cast<double>(key.first) + 0.5) * cell, (static_cast<double>(key.second) + 0.5) * cell) <= middle;
  };
  for (double reach : {0.5, 0.8}) {
    const auto cells = cells_under_aperture(points, r, cell, reach);
    if (cells.size() < 3) continue;
    std::vector<double> tops, central;
    std::size_t flat_cells = 0, central_cells = 0;
    for (const auto& [key, h] : top_surface(cells, voxel_size)) {
      if (!flat_around(cells, key)) continue;
      const std::size_t n = cells.at(key).size();
      ++flat_cells;
      tops.insert(tops.end(), n, h);
      if (in_middle(key)) {
        central.insert(central.end(), n, h);
        ++central_cells;
      }
    }
    if (flat_cells < 3) continue;
    const double area = static_cast<double>(flat_cells) * cell * cell, disc = std::numbers::pi * std::pow(reach * r.radius(), 2);
    const bool centre_seen = static_cast<double>(central_cells) * cell * cell >= 0.3 * std::numbers::pi * middle * middle;
    return InnerBottom{centre_seen ? -median(central) : -percentile(tops, 0.1), std::clamp(area / disc, 0.0, 1.0) * (reach == 0.5 ? 1.0 : 0.6)};
  }
  return std::nullopt;
}

/// Through a narrow mouth seen from the side the bottom is hidden: the lowest point seen inside
/// the rim's cylinder bounds the depth from below.
inline double depth_below_mouth(const Points3& points, const Rim& r, const Cavity& cavity) {
  const Vector3& up = r.normal;
  const Vector3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  double lowest = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Vector3 d = points.col(i) - r.centre;
    if (std::hypot(e1.dot(d), e2.dot(d)) < 0.9 * r.radius()) lowest = std::min(lowest, up.dot(d));
  }
  return std::max(-lowest, cavity.max_depth);
}

}  // namespace detail

/// The container's model from its cloud (any frame, any turn): the opening, the rim, the inner
/// depth and, if asked, a superparaboloid. Throws when the cloud holds nothing or is too shallow.
inline ContainerModel build_container_model(const Points3& points, double voxel_size, const ContainerOptions& options = {}) {
  require_finite_points(points, "container cloud");
  if (points.cols() < 30) throw Error("container cloud needs at least 30 points");
  if (!(voxel_size > 0)) throw Error("container model needs the cloud's voxel size");
  ContainerModel m;
  m.points = points;
  m.voxel_size = voxel_size;
  m.diagonal = (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).norm();
  m.cavity = detail::opening_of(points, voxel_size, options, m.warnings);
  const double cell = options.cavity_cell_voxels * voxel_size;
  // Upright within a cone (a container on a table): the crest is looked for across the cone's
  // axis, not the turn that holds the most, which leans towards what the near wall hides.
  const bool upright = options.opening_within.half_angle < std::numbers::pi && options.opening_within.admits(m.cavity.up);
  // the cloud's median lies inside the opening of most containers seen from above, handles and all
  const std::vector<Vector3> starts{m.cavity.deepest, detail::coordinate_median(points)};
  const detail::RimBand band = detail::rim_crest(points, upright ? options.opening_within.axis : m.cavity.up, starts, m.cavity.up, cell,
                                                 options.rim_band_voxels * voxel_size, voxel_size, options.opening_within);
  m.rim = detail::fit_rim(points, band, voxel_size);
  const Rim& r = m.rim;
  m.cavity = cavity_along(points, r.normal, cell);
  if (const auto bottom = detail::inner_bottom(points, r, cell, voxel_size); bottom && bottom->confidence > 0) {
    m.depth = bottom->depth;
    m.depth_confidence = bottom->confidence;
  } else {
    m.depth = detail::depth_below_mouth(points, r, m.cavity);
    m.depth_confidence = 0.1;
    m.depth_is_lower_bound = true;
    m.warnings.push_back("the inner bottom is not seen under the aperture: the depth " + std::to_string(m.depth) +
                         " m is only a lower bound (scan from higher above)");
  }
  m.bottom = r.centre - m.depth * r.normal;
  if (m.depth_confidence > 0.5 && !(m.depth > 2 * voxel_size)) throw Error("the container is too shallow to hold anything (depth " + std::to_string(m.depth) + " m)");
  if (r.coverage < 0.5) m.warnings.push_back("the rim is seen on less than half its circumference: a circle was fitted to the visible arc");
  if (options.fit_shape) {
    try {
      m.shape = superquadric::fit(points, options.shape_fit);
    } catch (const Error& e) {
      m.warnings.push_back(std::string("no superparaboloid fitted: ") + e.what());
    }
  }
  return m;
}

}  // namespace tooluse::perception
