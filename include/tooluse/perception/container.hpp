#pragma once
// ContainerModel and its features, measured from the cloud: the opening axis (the turn in which
// the container holds the most, so clouds stored upside down or rotated do not matter), the rim
// (the top band of points along that axis, fitted with a superellipse, not the top of a fitted
// superparaboloid, which tends to sit above the real rim), the aperture centre, the inner depth
// (rim to the inner bottom seen in the cloud, not assumed), and the rim point nearest a query.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/geometry/pca.hpp"
#include "tooluse/perception/cavity.hpp"
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/perception/types.hpp"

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

inline double superellipse_residual(const Eigen::Vector2d& p, const Eigen::Matrix<double, 6, 1>& s) {
  // s = (cx, cy, a, b, angle, exponent); the radial distance along the ray from the centre
  const Eigen::Vector2d d = p - s.head<2>();
  const double c = std::cos(s(4)), sn = std::sin(s(4));
  const double u = c * d.x() + sn * d.y(), v = -sn * d.x() + c * d.y();
  const double rho = std::hypot(u, v);
  if (rho < 1e-12) return -std::min(s(2), s(3));
  const double e = s(5);
  const double F = std::pow(std::pow(std::abs(u) / s(2), 2 / e) + std::pow(std::abs(v) / s(3), 2 / e), e / 2);
  return rho * (1 - 1 / F);
}

/// Levenberg-Marquardt with forward differences on the six superellipse parameters.
inline Eigen::Matrix<double, 6, 1> fit_superellipse(const std::vector<Eigen::Vector2d>& p, Eigen::Matrix<double, 6, 1> s) {
  const Eigen::Index n = static_cast<Eigen::Index>(p.size());
  auto residuals = [&](const Eigen::Matrix<double, 6, 1>& x) {
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) r(i) = superellipse_residual(p[static_cast<std::size_t>(i)], x);
    return r;
  };
  double lambda = 1e-3;
  Eigen::VectorXd r = residuals(s);
  for (int it = 0; it < 40; ++it) {
    Eigen::MatrixXd J(n, 6);
    for (int k = 0; k < 6; ++k) {
      Eigen::Matrix<double, 6, 1> x = s;
      const double h = 1e-7 * std::max(1.0, std::abs(s(k)));
      x(k) += h;
      J.col(k) = (residuals(x) - r) / h;
    }
    const Eigen::Matrix<double, 6, 6> H = J.transpose() * J;
    const Eigen::Matrix<double, 6, 1> g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> damped = H;
      damped.diagonal() += lambda * (H.diagonal().array() + 1e-12).matrix();
      Eigen::Matrix<double, 6, 1> x = s - damped.ldlt().solve(g);
      x(2) = std::max(x(2), 1e-4);
      x(3) = std::max(x(3), 1e-4);
      x(5) = std::clamp(x(5), 0.2, 1.8);
      const Eigen::VectorXd rx = residuals(x);
      if (rx.squaredNorm() < r.squaredNorm()) {
        s = x;
        r = rx;
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
  }
  return s;
}
}  // namespace detail

inline ContainerModel build_container_model(const Points3& points, double voxel_size, const ContainerOptions& options = {}) {
  require_finite_points(points, "container cloud");
  if (points.cols() < 30) throw Error("container cloud needs at least 30 points");
  if (!(voxel_size > 0)) throw Error("container model needs the cloud's voxel size");
  ContainerModel m;
  m.points = points;
  m.voxel_size = voxel_size;
  m.diagonal = (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).norm();
  const PrincipalAxes axes = principal_axes(points);
  const double cell = options.cavity_cell_voxels * voxel_size;
  Points3 candidates(3, 16);
  candidates << axes.axes, cube_directions();
  m.cavity = deepest_opening(points, candidates, cell, options.opening_within);
  // It holds something when the water would stand two voxels deep over a tenth of its outline
  // (water over unseen cells counts: a narrow neck seen from the side hides its inside).
  const auto holds = [&](const Cavity& c) { return c.volume > 0.2 * voxel_size * c.footprint; };
  if (!holds(m.cavity) && options.opening_within.half_angle < std::numbers::pi) {
    // nothing opens within the cone (a far container seen at a grazing angle): take what the
    // cloud holds in any direction, and say how far that is from where the opening was expected
    const Cavity any = deepest_opening(points, candidates, cell);
    if (holds(any)) {
      m.cavity = any;
      const double off = std::acos(std::clamp(any.up.dot(options.opening_within.axis), -1.0, 1.0)) * 180 / std::numbers::pi;
      m.warnings.push_back("no opening found within " + std::to_string(static_cast<int>(std::lround(options.opening_within.half_angle * 180 / std::numbers::pi))) +
                           " degrees of the expected direction: the one taken faces " + std::to_string(static_cast<int>(std::lround(off))) +
                           " degrees from it");
    }
  }
  if (!holds(m.cavity))
    throw Error("the container cloud holds nothing in any orientation: no opening found (is it a container, or a cloud of its outside only?)");

  // The rim: the top band along the axis; the band's plane refines the axis once.
  Vector3 up = m.cavity.up;
  const double band = options.rim_band_voxels * voxel_size;
  std::vector<int> rim;
  for (int round = 0; round < 2; ++round) {
    std::vector<double> h(static_cast<std::size_t>(points.cols()));
    for (Eigen::Index i = 0; i < points.cols(); ++i) h[static_cast<std::size_t>(i)] = up.dot(points.col(i));
    const double top = detail::percentile_of(h, 0.995);
    rim.clear();
    for (Eigen::Index i = 0; i < points.cols(); ++i)
      if (h[static_cast<std::size_t>(i)] >= top - band && h[static_cast<std::size_t>(i)] <= top + band) rim.push_back(static_cast<int>(i));
    if (rim.size() < 8) throw Error("too few points at the top of the container to find its rim");
    if (round == 1) break;
    Points3 r(3, static_cast<Eigen::Index>(rim.size()));
    for (std::size_t k = 0; k < rim.size(); ++k) r.col(static_cast<Eigen::Index>(k)) = points.col(rim[k]);
    Vector3 normal = principal_axes(r).axes.col(2);
    if (normal.dot(up) < 0) normal = -normal;
    // an opening found within the cone stays within it (a fallback's opening is refined freely)
    const bool keep_in_cone = options.opening_within.admits(m.cavity.up);
    if (normal.dot(up) > std::cos(20.0 * std::numbers::pi / 180) && (!keep_in_cone || options.opening_within.admits(normal))) up = normal;
  }
  const Vector3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  std::vector<Eigen::Vector2d> flat;
  std::vector<double> heights;
  for (int i : rim) {
    flat.emplace_back(e1.dot(points.col(i)), e2.dot(points.col(i)));
    heights.push_back(up.dot(points.col(i)));
  }
  // Robust circle: refit on the points within 3 robust sigmas (handles, spills, outliers).
  std::vector<char> inlier(flat.size(), 1);
  Eigen::Vector3d circle = detail::fit_circle(flat);
  for (int round = 0; round < 3; ++round) {
    std::vector<double> dev;
    for (const auto& p : flat) dev.push_back(std::abs((p - circle.head<2>()).norm() - circle(2)));
    const double mad = 1.4826 * detail::percentile_of(dev, 0.5);
    const double gate = std::max(3 * mad, voxel_size);
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t k = 0; k < flat.size(); ++k) {
      inlier[k] = dev[k] <= gate;
      if (inlier[k]) kept.push_back(flat[k]);
    }
    if (kept.size() < 8) break;
    circle = detail::fit_circle(kept);
  }
  std::vector<Eigen::Vector2d> kept;
  std::vector<double> kept_heights;
  std::array<int, 36> sectors{};
  for (std::size_t k = 0; k < flat.size(); ++k) {
    if (!inlier[k]) continue;
    kept.push_back(flat[k]);
    kept_heights.push_back(heights[k]);
    const Eigen::Vector2d d = flat[k] - circle.head<2>();
    const int s = static_cast<int>((std::atan2(d.y(), d.x()) + std::numbers::pi) / (2 * std::numbers::pi) * 36) % 36;
    sectors[static_cast<std::size_t>(s)] = 1;
  }
  Rim& r = m.rim;
  r.points = static_cast<int>(kept.size());
  r.coverage = static_cast<double>(std::count(sectors.begin(), sectors.end(), 1)) / 36.0;
  Eigen::Matrix<double, 6, 1> s;
  s << circle(0), circle(1), circle(2), circle(2), 0.0, 1.0;
  auto rms = [&](const Eigen::Matrix<double, 6, 1>& x) {
    double sum = 0;
    for (const auto& p : kept) sum += std::pow(detail::superellipse_residual(p, x), 2);
    return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(kept.size(), 1)));
  };
  r.rms = rms(s);
  if (r.coverage >= 0.7 && kept.size() >= 24) {
    // Start the superellipse along the rim points' principal axis, so a and b need not swap.
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : kept) cov += (p - circle.head<2>()) * (p - circle.head<2>()).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    s(4) = std::atan2(eig.eigenvectors()(1, 1), eig.eigenvectors()(0, 1));
    const Eigen::Matrix<double, 6, 1> fitted = detail::fit_superellipse(kept, s);
    const double fitted_rms = rms(fitted);
    if (fitted_rms < 0.85 * r.rms) {  // only a clearly better fit earns four more parameters
      s = fitted;
      r.rms = fitted_rms;
      r.circle = false;
    }
  }
  const double rim_height = detail::percentile_of(kept_heights, 0.8);  // the rim's top, not the walls below it
  r.normal = up;
  r.a = s(2);
  r.b = s(3);
  r.exponent = s(5);
  r.major_direction = std::cos(s(4)) * e1 + std::sin(s(4)) * e2;
  r.centre = s(0) * e1 + s(1) * e2 + rim_height * up;
  m.cavity = cavity_along(points, up, cell);

  // The inner bottom: the highest surface under the aperture's middle (the inside, not the
  // outside underneath), its low end.
  for (double reach : {0.5, 0.8}) {
    std::map<std::pair<long, long>, double> top;
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const Vector3 d = points.col(i) - r.centre;
      const double x = e1.dot(d), y = e2.dot(d);
      if (std::hypot(x, y) > reach * r.radius()) continue;
      const std::pair<long, long> key{static_cast<long>(std::floor(x / cell)), static_cast<long>(std::floor(y / cell))};
      const double h = up.dot(d);
      const auto it = top.find(key);
      if (it == top.end() || h > it->second) top[key] = h;
    }
    if (top.size() < 3) continue;
    std::vector<double> tops;  // each cell's top over its 3 x 3 neighbourhood: gaps in the inner bottom do not show the outer one
    for (const auto& [key, h] : top) {
      double highest = h;
      for (long dx = -1; dx <= 1; ++dx)
        for (long dy = -1; dy <= 1; ++dy)
          if (const auto it = top.find({key.first + dx, key.second + dy}); it != top.end()) highest = std::max(highest, it->second);
      tops.push_back(highest);
    }
    m.depth = -detail::percentile_of(tops, 0.1);
    const double area = static_cast<double>(top.size()) * cell * cell, disc = std::numbers::pi * std::pow(reach * r.radius(), 2);
    m.depth_confidence = std::clamp(area / disc, 0.0, 1.0) * (reach == 0.5 ? 1.0 : 0.6);
    break;
  }
  if (m.depth_confidence == 0) {
    // Through a narrow mouth seen from the side the bottom is hidden: the lowest point seen inside
    // the rim's cylinder bounds the depth from below.
    double lowest = 0;
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const Vector3 d = points.col(i) - r.centre;
      if (std::hypot(e1.dot(d), e2.dot(d)) < 0.9 * r.radius()) lowest = std::min(lowest, up.dot(d));
    }
    m.depth = std::max(-lowest, m.cavity.max_depth);
    m.depth_confidence = 0.1;
    m.depth_is_lower_bound = true;
    m.warnings.push_back("the inner bottom is not seen under the aperture: the depth " + std::to_string(m.depth) +
                         " m is only a lower bound (scan from higher above)");
  }
  m.bottom = r.centre - m.depth * up;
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
