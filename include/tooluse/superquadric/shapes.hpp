#pragma once
// Superquadric shapes in their own frame, composable deformations, and posed shapes.
//
// Every shape is a template on Scalar (double, ceres::Jet, Eigen::AutoDiffScalar) and offers
//   level(p)            a function whose zero set is the surface and whose gradient points out,
//   inside_outside(p)   the classical function (< 1 or < 0 inside, see each shape),
//   radial_distance(p)  a signed distance approximation in metres (> 0 outside),
//   surface_point(u, v) the parametrisation used for sampling and meshing.
// Points are in the shape frame; Posed<Shape> adds world_T_shape.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <tuple>
#include <utility>

#include "tooluse/core/math.hpp"

namespace tooluse::superquadric {

template <class Scalar>
using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

namespace detail {
template <class T, class Scalar>
Vec3<T> cast_vector(const Vec3<Scalar>& v) {
  return {scalar_cast<T>(v.x()), scalar_cast<T>(v.y()), scalar_cast<T>(v.z())};
}
template <class Scalar>
Scalar smooth_norm(const Vec3<Scalar>& p) {
  using std::sqrt;
  return sqrt(p.squaredNorm() + Scalar(kSmoothEpsilon * kSmoothEpsilon));
}
// log((c/a)^2) with the smoothing of smooth_abs: finite at c = 0.
template <class Scalar>
Scalar log_square_ratio(const Scalar& c, const Scalar& a) {
  using std::log;
  return log(c * c + Scalar(kSmoothEpsilon * kSmoothEpsilon)) - Scalar(2) * log(a);
}
}  // namespace detail

/// Closed superquadric: F(x,y,z) = ((x/a1)^(2/e2) + (y/a2)^(2/e2))^(e2/e1) + (z/a3)^(2/e1),
/// F < 1 inside. e1 shapes the profile along z, e2 the cross-section in the xy plane.
template <class Scalar>
struct Superellipsoid {
  using ScalarType = Scalar;
  static constexpr int kShapeParameters = 5;  ///< a1 a2 a3 e1 e2

  Vec3<Scalar> scale = Vec3<Scalar>::Ones();
  Scalar e1 = Scalar(1);
  Scalar e2 = Scalar(1);

  template <class T>
  Superellipsoid<T> cast() const {
    return {detail::cast_vector<T>(scale), scalar_cast<T>(e1), scalar_cast<T>(e2)};
  }

  /// log F: finite for far points and sharp exponents where F itself would overflow.
  Scalar log_inside_outside(const Vec3<Scalar>& p) const {
    const Scalar lu = detail::log_square_ratio(p.x(), scale.x());
    const Scalar lv = detail::log_square_ratio(p.y(), scale.y());
    const Scalar lw = detail::log_square_ratio(p.z(), scale.z());
    const Scalar log_xy = log_sum_exp(Scalar(lu / e2), Scalar(lv / e2));
    return log_sum_exp(Scalar(e2 / e1 * log_xy), Scalar(lw / e1));
  }
  Scalar inside_outside(const Vec3<Scalar>& p) const {
    using std::exp;
    return exp(log_inside_outside(p));
  }
  Scalar level(const Vec3<Scalar>& p) const { return log_inside_outside(p); }

  /// |p| (1 - F^(-e1/2)): the distance from the surface along the ray through the centre.
  Scalar radial_distance(const Vec3<Scalar>& p) const {
    using std::exp;
    return detail::smooth_norm(p) * (Scalar(1) - exp(-e1 / Scalar(2) * log_inside_outside(p)));
  }

  /// eta in [-pi/2, pi/2] (latitude), omega in [-pi, pi] (longitude).
  Vec3<Scalar> surface_point(const Scalar& eta, const Scalar& omega) const {
    using std::cos;
    using std::sin;
    const Scalar ce = signed_pow(cos(eta), e1);
    return {scale.x() * ce * signed_pow(cos(omega), e2), scale.y() * ce * signed_pow(sin(omega), e2),
            scale.z() * signed_pow(sin(eta), e1)};
  }

  /// The surface point farthest along `direction` (closed form through the dual shape's
  /// parametrisation: the normal at (eta, omega) is (C^(2-e1)C^(2-e2)/a1, C^(2-e1)S^(2-e2)/a2, S^(2-e1)/a3)).
  Vec3<Scalar> support_point(const Vec3<Scalar>& direction) const {
    using std::atan2;
    using std::pow;
    const Scalar p2 = Scalar(1) / (Scalar(2) - e2), p1 = Scalar(1) / (Scalar(2) - e1);
    const Scalar mx = scale.x() * direction.x(), my = scale.y() * direction.y(), mz = scale.z() * direction.z();
    const Scalar omega = atan2(signed_pow(my, p2), signed_pow(mx, p2));
    const Scalar radial = pow(smooth_abs_pow(mx, Scalar(2) * p2) + smooth_abs_pow(my, Scalar(2) * p2),
                              (Scalar(2) - e2) / Scalar(2));
    const Scalar eta = atan2(signed_pow(mz, p1), pow(radial, p1));
    return surface_point(eta, omega);
  }
};

/// Open superquadric for containers: ((x/a1)^(2/e2) + (y/a2)^(2/e2))^(e2/e1) - z/a3 = 0 for
/// 0 <= z <= a3. The cavity opens towards +z; the rim is the superellipse (a1, a2, e2) at z = a3.
template <class Scalar>
struct Superparaboloid {
  using ScalarType = Scalar;
  static constexpr int kShapeParameters = 5;  ///< a1 a2 a3 e1 e2

  Vec3<Scalar> scale = Vec3<Scalar>::Ones();
  Scalar e1 = Scalar(1);
  Scalar e2 = Scalar(1);

  template <class T>
  Superparaboloid<T> cast() const {
    return {detail::cast_vector<T>(scale), scalar_cast<T>(e1), scalar_cast<T>(e2)};
  }

  /// The surface height above the apex at (x, y): a3 ((x/a1)^(2/e2) + (y/a2)^(2/e2))^(e2/e1).
  Scalar height(const Scalar& x, const Scalar& y) const {
    using std::exp;
    const Scalar log_xy =
        log_sum_exp(Scalar(detail::log_square_ratio(x, scale.x()) / e2), Scalar(detail::log_square_ratio(y, scale.y()) / e2));
    return scale.z() * exp(e2 / e1 * log_xy);
  }
  /// h(x, y) - z/a3: < 0 in the cavity (above the surface), > 0 below and around it.
  Scalar inside_outside(const Vec3<Scalar>& p) const { return height(p.x(), p.y()) / scale.z() - p.z() / scale.z(); }
  Scalar level(const Vec3<Scalar>& p) const { return height(p.x(), p.y()) - p.z(); }

  /// Distance to the surface from two exact one-dimensional ones: d_v, vertical (exact where the
  /// surface is flat), and d_h, horizontal towards the axis (exact where it is steep). For a
  /// locally planar surface at slope theta, d_v d_h / hypot(d_v, d_h) = d_v cos(theta) is the true
  /// distance, whatever the slope, with no gradient whose first-order estimate fails on steep,
  /// sharp-exponent walls. > 0 below/outside the surface; points above the rim height add their
  /// overshoot.
  Scalar radial_distance(const Vec3<Scalar>& p) const {
    using std::exp;
    using std::log;
    using std::sqrt;
    constexpr double eps2 = kSmoothEpsilon * kSmoothEpsilon;
    const Scalar log_xy =
        log_sum_exp(Scalar(detail::log_square_ratio(p.x(), scale.x()) / e2), Scalar(detail::log_square_ratio(p.y(), scale.y()) / e2));
    // rho = A^(e2/2) is the superelliptic radius (degree 1 in x, y); the surface is z = a3 rho^(2/e1).
    const Scalar log_rho = e2 / Scalar(2) * log_xy;
    const Scalar d_v = scale.z() * exp(Scalar(2) / e1 * log_rho) - p.z();
    const Scalar planar = sqrt(p.x() * p.x() + p.y() * p.y() + Scalar(eps2));
    Scalar d = d_v;  // at or below the apex height no horizontal ray meets the surface
    if (value_of(p.z()) > 0.0) {
      const Scalar log_rho_surface = e1 / Scalar(2) * (log(p.z()) - log(scale.z()));
      const Scalar d_h = planar * (Scalar(1) - exp(log_rho_surface - log_rho));
      // d_v and d_h share their sign (both compare rho with the surface's rho at this height);
      // the product of two negatives must stay negative, hence |d_h|.
      d = d_v * sqrt(d_h * d_h + Scalar(eps2)) / sqrt(d_v * d_v + d_h * d_h + Scalar(eps2));
    }
    if (value_of(p.z()) > value_of(scale.z())) {
      const Scalar over = p.z() - scale.z();
      d = (value_of(d) < 0 ? Scalar(-1) : Scalar(1)) * sqrt(d * d + over * over);
    }
    return d;
  }

  /// s in [0, 1] (0 at the apex, 1 at the rim), omega in [-pi, pi].
  Vec3<Scalar> surface_point(const Scalar& s, const Scalar& omega) const {
    using std::cos;
    using std::sin;
    return {scale.x() * s * signed_pow(cos(omega), e2), scale.y() * s * signed_pow(sin(omega), e2),
            scale.z() * smooth_abs_pow(s, Scalar(2) / e1)};
  }
  Vec3<Scalar> rim_point(const Scalar& omega) const { return surface_point(Scalar(1), omega); }
};

/// Linear tapering along z: x' = x (kx z/a3 + 1), y' = y (ky z/a3 + 1), |k| < 1.
template <class Scalar>
struct Taper {
  static constexpr int kParameters = 2;
  Scalar kx = Scalar(0);
  Scalar ky = Scalar(0);

  template <class T>
  Taper<T> cast() const {
    return {scalar_cast<T>(kx), scalar_cast<T>(ky)};
  }
  template <class Base>
  Vec3<Scalar> forward(const Vec3<Scalar>& p, const Base& base) const {
    const Scalar t = p.z() / base.scale.z();
    return {p.x() * (kx * t + Scalar(1)), p.y() * (ky * t + Scalar(1)), p.z()};
  }
  template <class Base>
  Vec3<Scalar> inverse(const Vec3<Scalar>& p, const Base& base) const {
    const Scalar t = p.z() / base.scale.z();
    return {p.x() / (kx * t + Scalar(1)), p.y() / (ky * t + Scalar(1)), p.z()};
  }
};

/// Circular bending of the z axis in the plane at `angle` from x, with curvature `curvature` (1/m).
template <class Scalar>
struct Bend {
  static constexpr int kParameters = 2;
  Scalar curvature = Scalar(0);
  Scalar angle = Scalar(0);

  template <class T>
  Bend<T> cast() const {
    return {scalar_cast<T>(curvature), scalar_cast<T>(angle)};
  }
  static constexpr double kStraight = 1e-9;  // below this |curvature| the bend is the identity

  template <class Base>
  Vec3<Scalar> forward(const Vec3<Scalar>& p, const Base&) const {
    using std::cos;
    using std::sin;
    if (std::abs(value_of(curvature)) < kStraight) return p;
    const Scalar ca = cos(angle), sa = sin(angle);
    const Scalar r = p.x() * ca + p.y() * sa;
    const Scalar gamma = p.z() * curvature;
    const Scalar radius = Scalar(1) / curvature - r;
    const Scalar half = sin(gamma / Scalar(2));
    const Scalar shift = radius * Scalar(2) * half * half;  // R - r without cancellation
    return {p.x() + ca * shift, p.y() + sa * shift, sin(gamma) * radius};
  }
  template <class Base>
  Vec3<Scalar> inverse(const Vec3<Scalar>& p, const Base&) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    if (std::abs(value_of(curvature)) < kStraight) return p;
    const Scalar ca = cos(angle), sa = sin(angle);
    const Scalar big_r = p.x() * ca + p.y() * sa;
    const Scalar inv_k = Scalar(1) / curvature;
    const Scalar towards_centre = inv_k - big_r;
    // For negative curvature the centre of the bend lies on the other side.
    const Scalar side = value_of(curvature) < 0 ? Scalar(-1) : Scalar(1);
    const Scalar gamma = atan2(side * p.z(), side * towards_centre);
    const Scalar r = inv_k - side * sqrt(p.z() * p.z() + towards_centre * towards_centre);
    const Scalar shift = big_r - r;
    return {p.x() - ca * shift, p.y() - sa * shift, gamma * inv_k};
  }
};

/// A base shape under a chain of deformations, applied in the order given (first is innermost).
template <class Base, class... Deformations>
struct Deformed {
  using ScalarType = typename Base::ScalarType;
  using Scalar = ScalarType;
  static constexpr int kShapeParameters = Base::kShapeParameters + (Deformations::kParameters + ... + 0);

  Base base;
  std::tuple<Deformations...> deformations;

  template <class T>
  auto cast() const {
    return std::apply(
        [&](const auto&... d) {
          return Deformed<decltype(base.template cast<T>()), decltype(d.template cast<T>())...>{
              base.template cast<T>(), {d.template cast<T>()...}};
        },
        deformations);
  }

  Vec3<Scalar> to_base(Vec3<Scalar> p) const {
    inverse_from<sizeof...(Deformations)>(p);
    return p;
  }
  Vec3<Scalar> from_base(Vec3<Scalar> p) const {
    std::apply([&](const auto&... d) { ((p = d.forward(p, base)), ...); }, deformations);
    return p;
  }

  Scalar level(const Vec3<Scalar>& p) const { return base.level(to_base(p)); }
  Scalar inside_outside(const Vec3<Scalar>& p) const { return base.inside_outside(to_base(p)); }
  Scalar radial_distance(const Vec3<Scalar>& p) const { return base.radial_distance(to_base(p)); }
  Vec3<Scalar> surface_point(const Scalar& u, const Scalar& v) const { return from_base(base.surface_point(u, v)); }

 private:
  template <std::size_t I>
  void inverse_from(Vec3<Scalar>& p) const {
    if constexpr (I > 0) {
      p = std::get<I - 1>(deformations).inverse(p, base);
      inverse_from<I - 1>(p);
    }
  }
};

/// A shape placed in the world: world_p = world_T_shape * shape_p.
template <class Shape>
struct Posed {
  using Scalar = typename Shape::ScalarType;
  using Isometry = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  Shape shape;
  Isometry world_T_shape = Isometry::Identity();

  Vec3<Scalar> shape_p(const Vec3<Scalar>& world_p) const { return world_T_shape.inverse() * world_p; }
  Scalar radial_distance(const Vec3<Scalar>& world_p) const { return shape.radial_distance(shape_p(world_p)); }
  Scalar inside_outside(const Vec3<Scalar>& world_p) const { return shape.inside_outside(shape_p(world_p)); }
  Vec3<Scalar> surface_point(const Scalar& u, const Scalar& v) const { return world_T_shape * shape.surface_point(u, v); }
};

}  // namespace tooluse::superquadric
