#pragma once
// Residuals for fitting: plain functors, no solver header. Each model maps a block of shape
// parameters to a shape; the residual of a point is the shape's radial distance.
//
// Two ways in:
//  - Ceres-style functors (`RadialResidual<Model>`), templated on the scalar, usable with
//    ceres::AutoDiffCostFunction or any other autodiff type;
//  - the analytic superellipsoid and superparaboloid residuals with their gradients, batched and
//    vectorised: the fast path of the native solver (the deformed models use Jets).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "tooluse/core/math.hpp"
#include "tooluse/superquadric/shapes.hpp"

namespace tooluse::superquadric {

/// The closed-form shape families the fitter knows, each a block of shape parameters.
enum class ModelKind { superellipsoid, superparaboloid, tapered_superellipsoid, bent_superellipsoid };

inline std::string_view to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::superellipsoid: return "superellipsoid";
    case ModelKind::superparaboloid: return "superparaboloid";
    case ModelKind::tapered_superellipsoid: return "tapered_superellipsoid";
    case ModelKind::bent_superellipsoid: return "bent_superellipsoid";
  }
  return "unknown";
}

/// Shape parameters: [a1 a2 a3 e1 e2] then the deformation's own.
struct SuperellipsoidModel {
  static constexpr ModelKind kind = ModelKind::superellipsoid;
  static constexpr int kShapeParameters = 5;
  template <class T>
  static Superellipsoid<T> make(const T* p) {
    return {Vec3<T>(p[0], p[1], p[2]), p[3], p[4]};
  }
};
struct SuperparaboloidModel {
  static constexpr ModelKind kind = ModelKind::superparaboloid;
  static constexpr int kShapeParameters = 5;
  template <class T>
  static Superparaboloid<T> make(const T* p) {
    return {Vec3<T>(p[0], p[1], p[2]), p[3], p[4]};
  }
};
struct TaperedSuperellipsoidModel {  // + kx ky
  static constexpr ModelKind kind = ModelKind::tapered_superellipsoid;
  static constexpr int kShapeParameters = 7;
  template <class T>
  static Deformed<Superellipsoid<T>, Taper<T>> make(const T* p) {
    return {SuperellipsoidModel::make(p), {Taper<T>{p[5], p[6]}}};
  }
};
struct BentSuperellipsoidModel {  // + curvature angle
  static constexpr ModelKind kind = ModelKind::bent_superellipsoid;
  static constexpr int kShapeParameters = 7;
  template <class T>
  static Deformed<Superellipsoid<T>, Bend<T>> make(const T* p) {
    return {SuperellipsoidModel::make(p), {Bend<T>{p[5], p[6]}}};
  }
};

/// Rotates p by the angle-axis vector aa (Rodrigues), smooth through aa = 0.
template <class T>
Vec3<T> rotate_angle_axis(const T* aa, const Vec3<T>& p) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Vec3<T> w(aa[0], aa[1], aa[2]);
  const T theta2 = w.squaredNorm();
  if (value_of(theta2) > 1e-16) {
    const T theta = sqrt(theta2);
    const Vec3<T> axis = w / theta;
    const T c = cos(theta), s = sin(theta);
    return p * c + axis.cross(p) * s + axis * (axis.dot(p) * (T(1) - c));
  }
  return p + w.cross(p);  // first order: exact derivative at 0
}

/// Ceres-style residual of one world point: parameters are the shape block (Model's layout) and
/// the pose block [tx ty tz | angle-axis of world_R_shape].
template <class Model>
struct RadialResidual {
  Eigen::Vector3d world_p;

  template <class T>
  bool operator()(const T* shape, const T* pose, T* residual) const {
    const Vec3<T> offset = world_p.cast<T>() - Vec3<T>(pose[0], pose[1], pose[2]);
    const T inverse_rotation[3] = {-pose[3], -pose[4], -pose[5]};
    residual[0] = Model::make(shape).radial_distance(rotate_angle_axis(inverse_rotation, offset));
    return true;
  }
};

/// Analytic radial distance of a shape-frame point to a superellipsoid, with its gradient with
/// respect to the shape parameters [a1 a2 a3 e1 e2] and to the point. Everything runs in the log
/// domain, so far points and sharp exponents neither overflow nor lose the derivative.
/// `log_scale` holds log a1, log a2, log a3 (computed once per parameter set, not per point).
inline double superellipsoid_radial_residual(const double* params, const double* log_scale, const Eigen::Vector3d& p,
                                             double* J_r_params, double* J_r_p) {
  const double a1 = params[0], a2 = params[1], a3 = params[2], e1 = params[3], e2 = params[4];
  constexpr double eps2 = kSmoothEpsilon * kSmoothEpsilon;
  const double x2 = p.x() * p.x() + eps2, y2 = p.y() * p.y() + eps2, z2 = p.z() * p.z() + eps2;
  const double pu = (std::log(x2) - 2.0 * log_scale[0]) / e2;
  const double pv = (std::log(y2) - 2.0 * log_scale[1]) / e2;
  const double qw = (std::log(z2) - 2.0 * log_scale[2]) / e1;
  // log A = lse(pu, pv) with mu = u^(1/e2)/A, nu = 1 - mu from the same exponential.
  const double t_xy = std::exp(-std::abs(pu - pv));
  const double log_a = std::max(pu, pv) + std::log1p(t_xy);
  const double big_xy = 1.0 / (1.0 + t_xy), small_xy = t_xy * big_xy;
  const double mu = pu >= pv ? big_xy : small_xy, nu = pu >= pv ? small_xy : big_xy;
  const double qa = e2 / e1 * log_a;
  // log F = lse(qa, qw) with alpha = A^(e2/e1)/F, beta = 1 - alpha.
  const double t_f = std::exp(-std::abs(qa - qw));
  const double log_f = std::max(qa, qw) + std::log1p(t_f);
  const double big_f = 1.0 / (1.0 + t_f), small_f = t_f * big_f;
  const double alpha = qa >= qw ? big_f : small_f, beta = qa >= qw ? small_f : big_f;
  const double g = std::exp(-0.5 * e1 * log_f);
  const double norm = std::sqrt(x2 + y2 + z2 - 2.0 * eps2);
  const double residual = norm * (1.0 - g);
  if (J_r_params != nullptr) {
    // r = |p| (1 - g), g = F^(-e1/2): dr = (1 - g) d|p| + |p| g (e1 dlogF + logF de1) / 2.
    const double k = 0.5 * norm * g;
    const double radial = norm > 0.0 ? (1.0 - g) / norm : 0.0;
    J_r_p[0] = radial * p.x() + k * 2.0 * alpha * mu * p.x() / x2;
    J_r_p[1] = radial * p.y() + k * 2.0 * alpha * nu * p.y() / y2;
    J_r_p[2] = radial * p.z() + k * 2.0 * beta * p.z() / z2;
    J_r_params[0] = -k * 2.0 * alpha * mu / a1;
    J_r_params[1] = -k * 2.0 * alpha * nu / a2;
    J_r_params[2] = -k * 2.0 * beta / a3;
    J_r_params[3] = k * (log_f - (alpha * qa + beta * qw));
    J_r_params[4] = k * alpha * (log_a - (mu * pu + nu * pv));
  }
  return residual;
}

inline double superellipsoid_radial_residual(const double* params, const Eigen::Vector3d& p, double* J_r_params,
                                             double* J_r_p) {
  const double log_scale[3] = {std::log(params[0]), std::log(params[1]), std::log(params[2])};
  return superellipsoid_radial_residual(params, log_scale, p, J_r_params, J_r_p);
}

/// Batch residuals: the interface of the native solver. evaluate() fills the residuals of all
/// shape-frame points and, when asked, their gradients (one column per point). Workspace lives in
/// the object and is sized on first use, so repeated calls do not allocate.
template <int K>
struct BatchJacobians {
  Eigen::Matrix<double, K, Eigen::Dynamic> J_r_shape;
  Eigen::Matrix3Xd J_r_p;
};

/// Sizes the outputs, then hands `evaluate_block(points, residuals, first column)` the points in
/// blocks of `block` columns, so that a block's temporaries stay in the first-level cache.
template <int K, class EvaluateBlock>
void in_blocks(Eigen::Index block, const Eigen::Ref<const Eigen::Matrix3Xd>& points, Eigen::VectorXd& residual,
               BatchJacobians<K>* jacobians, EvaluateBlock&& evaluate_block) {
  const Eigen::Index n = points.cols();
  residual.resize(n);
  if (jacobians != nullptr) {
    jacobians->J_r_p.resize(3, n);
    jacobians->J_r_shape.resize(K, n);
  }
  for (Eigen::Index first = 0; first < n; first += block) {
    const Eigen::Index count = std::min(block, n - first);
    evaluate_block(points.middleCols(first, count), residual.segment(first, count), first);
  }
}

/// The analytic superellipsoid residual over Eigen arrays (vectorised log/exp), in blocks of points
/// whose temporaries live on the stack and in the first-level cache.
class SuperellipsoidAnalyticResidual {
  static constexpr Eigen::Index kBlock = 128;
  using Array = Eigen::Array<double, Eigen::Dynamic, 1, 0, kBlock, 1>;  // on the stack, never allocated

 public:
  static constexpr int kShapeParameters = 5;

  void evaluate(const double* shape, const Eigen::Ref<const Eigen::Matrix3Xd>& points, Eigen::VectorXd& residual,
                BatchJacobians<5>* jacobians) {
    in_blocks(kBlock, points, residual, jacobians, [&](const auto& block, auto r, Eigen::Index first) {
      evaluate_block(shape, block, r, jacobians, first);
    });
  }

 private:
  void evaluate_block(const double* shape, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                      Eigen::Ref<Eigen::VectorXd> residual, BatchJacobians<5>* jacobians, Eigen::Index first) {
    const Eigen::Index n = points.cols();
    const double a1 = shape[0], a2 = shape[1], a3 = shape[2], e1 = shape[3], e2 = shape[4];
    constexpr double eps2 = kSmoothEpsilon * kSmoothEpsilon;
    x2_ = points.row(0).transpose().array().square() + eps2;
    y2_ = points.row(1).transpose().array().square() + eps2;
    z2_ = points.row(2).transpose().array().square() + eps2;
    pu_ = (x2_.log() - 2.0 * std::log(a1)) / e2;
    pv_ = (y2_.log() - 2.0 * std::log(a2)) / e2;
    qw_ = (z2_.log() - 2.0 * std::log(a3)) / e1;
    // log A = lse(pu, pv); mu = u^(1/e2)/A and nu = 1 - mu from the same exponential.
    t_ = (-(pu_ - pv_).abs()).exp();
    log_a_ = pu_.max(pv_) + (1.0 + t_).log();
    big_ = (1.0 + t_).inverse();
    small_ = t_ * big_;
    mu_ = (pu_ >= pv_).select(big_, small_);
    nu_ = (pu_ >= pv_).select(small_, big_);
    qa_ = (e2 / e1) * log_a_;
    // log F = lse(qa, qw); alpha = A^(e2/e1)/F, beta = 1 - alpha.
    t_ = (-(qa_ - qw_).abs()).exp();
    log_f_ = qa_.max(qw_) + (1.0 + t_).log();
    big_ = (1.0 + t_).inverse();
    small_ = t_ * big_;
    alpha_ = (qa_ >= qw_).select(big_, small_);
    beta_ = (qa_ >= qw_).select(small_, big_);
    g_ = (-0.5 * e1 * log_f_).exp();
    norm_ = (x2_ + y2_ + z2_ - 2.0 * eps2).sqrt();
    residual = (norm_ * (1.0 - g_)).matrix();
    if (jacobians == nullptr) return;
    // r = |p| (1 - g), g = F^(-e1/2): dr = (1 - g) d|p| + |p| g (e1 dlogF + logF de1) / 2.
    k_ = 0.5 * norm_ * g_;
    radial_ = (norm_ > 0.0).select((1.0 - g_) / norm_, Array::Zero(n));
    auto J_p = jacobians->J_r_p.middleCols(first, n);
    auto J_s = jacobians->J_r_shape.middleCols(first, n);
    const Array px = points.row(0).transpose().array(), py = points.row(1).transpose().array(),
                pz = points.row(2).transpose().array();
    J_p.row(0) = (px * (radial_ + 2.0 * k_ * alpha_ * mu_ / x2_)).transpose();
    J_p.row(1) = (py * (radial_ + 2.0 * k_ * alpha_ * nu_ / y2_)).transpose();
    J_p.row(2) = (pz * (radial_ + 2.0 * k_ * beta_ / z2_)).transpose();
    J_s.row(0) = (-2.0 / a1 * k_ * alpha_ * mu_).transpose();
    J_s.row(1) = (-2.0 / a2 * k_ * alpha_ * nu_).transpose();
    J_s.row(2) = (-2.0 / a3 * k_ * beta_).transpose();
    J_s.row(3) = (k_ * (log_f_ - (alpha_ * qa_ + beta_ * qw_))).transpose();
    J_s.row(4) = (k_ * alpha_ * (log_a_ - (mu_ * pu_ + nu_ * pv_))).transpose();
  }

  Array x2_, y2_, z2_, pu_, pv_, qw_, t_, log_a_, big_, small_, mu_, nu_, qa_, log_f_, alpha_, beta_, g_, norm_, k_,
      radial_;
};

/// The analytic superparaboloid residual (Superparaboloid::radial_distance with its gradient) over
/// Eigen arrays, in stack-sized blocks like the superellipsoid's. Its branches (below the apex
/// height, above the rim) are selects, so every point runs the same vectorised code.
class SuperparaboloidAnalyticResidual {
  static constexpr Eigen::Index kBlock = 128;
  using Array = Eigen::Array<double, Eigen::Dynamic, 1, 0, kBlock, 1>;
  using Mask = Eigen::Array<bool, Eigen::Dynamic, 1, 0, kBlock, 1>;

 public:
  static constexpr int kShapeParameters = 5;

  void evaluate(const double* shape, const Eigen::Ref<const Eigen::Matrix3Xd>& points, Eigen::VectorXd& residual,
                BatchJacobians<5>* jacobians) const {
    in_blocks(kBlock, points, residual, jacobians, [&](const auto& block, auto r, Eigen::Index first) {
      evaluate_block(shape, block, r, jacobians, first);
    });
  }

 private:
  static void evaluate_block(const double* shape, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                             Eigen::Ref<Eigen::VectorXd> residual, BatchJacobians<5>* jacobians, Eigen::Index first) {
    const Eigen::Index n = points.cols();
    const double a1 = shape[0], a2 = shape[1], a3 = shape[2], e1 = shape[3], e2 = shape[4];
    const double log_a3 = std::log(a3);
    constexpr double eps2 = kSmoothEpsilon * kSmoothEpsilon;
    const Array px = points.row(0).transpose().array(), py = points.row(1).transpose().array(),
                pz = points.row(2).transpose().array();
    const Array x2 = px.square() + eps2, y2 = py.square() + eps2;
    const Array u = (x2.log() - 2.0 * std::log(a1)) / e2, v = (y2.log() - 2.0 * std::log(a2)) / e2;
    // L = log of the superelliptic term = lse(u, v); mu = exp(u - L), nu = 1 - mu.
    const Array t = (-(u - v).abs()).exp();
    const Array L = u.max(v) + (1.0 + t).log();
    const Array big = (1.0 + t).inverse(), small = t * big;
    const Mask u_larger = u >= v;
    const Array mu = u_larger.select(big, small), nu = u_larger.select(small, big);
    const Array H = ((e2 / e1) * L).exp();  // the surface height over a3
    const Array d_v = a3 * H - pz;
    const Array planar = (px.square() + py.square() + eps2).sqrt();
    const Mask above_apex = pz > 0.0, above_rim = pz > a3;
    const Array log_height = above_apex.select(pz, Array::Ones(n)).log() - log_a3;  // log(z/a3) where z > 0
    const Array R = (0.5 * e1 * log_height - 0.5 * e2 * L).exp();  // the surface's rho at z over the point's
    const Array d_h = planar * (1.0 - R);
    const Array s = (d_h.square() + eps2).sqrt(), q = (d_v.square() + d_h.square() + eps2).sqrt();
    const Array d_inner = above_apex.select(d_v * s / q, d_v);
    const Array over = pz - a3;
    const Array hyp = (d_inner.square() + over.square()).sqrt();
    const Array sign = (d_inner < 0.0).select(Array::Constant(n, -1.0), Array::Ones(n));
    residual = above_rim.select(sign * hyp, d_inner).matrix();
    if (jacobians == nullptr) return;
    // d = d_v s/q: dd/dd_v = (s/q)^3, dd/dd_h = d_v^3 d_h/(s q^3). Above the rim d' = sign hyp:
    // dd' = |d|/hyp dd + sign over/hyp dover.
    const Array q3 = q * q * q;
    const Array c_v = above_apex.select(s * s * s / q3, Array::Ones(n));
    const Array c_h = above_apex.select(d_v * d_v * d_v * d_h / (s * q3), Array::Zero(n));
    const Array c_d = above_rim.select(d_inner.abs() / hyp, Array::Ones(n));
    const Array c_over = above_rim.select(sign * over / hyp, Array::Zero(n));
    const Array P = c_d * c_v, Q = c_d * c_h;
    // Derivatives of L, and of d_v = a3 H - z and d_h = planar (1 - R) through it.
    const Array L_x = 2.0 / e2 * mu * px / x2, L_y = 2.0 / e2 * nu * py / y2;
    const Array L_a1 = -2.0 / (a1 * e2) * mu, L_a2 = -2.0 / (a2 * e2) * nu;
    const Array L_e2 = -(mu * u + nu * v) / e2;
    const Array G = a3 * H * (e2 / e1);  // dd_v/dL
    const Array K = 0.5 * e2 * planar * R;  // dd_h/dL
    auto J_p = jacobians->J_r_p.middleCols(first, n);
    auto J_s = jacobians->J_r_shape.middleCols(first, n);
    J_p.row(0) = (P * G * L_x + Q * ((1.0 - R) * px / planar + K * L_x)).transpose();
    J_p.row(1) = (P * G * L_y + Q * ((1.0 - R) * py / planar + K * L_y)).transpose();
    J_p.row(2) = (-P - Q * (0.5 * e1) * planar * R / above_apex.select(pz, Array::Ones(n)) + c_over).transpose();
    J_s.row(0) = ((P * G + Q * K) * L_a1).transpose();
    J_s.row(1) = ((P * G + Q * K) * L_a2).transpose();
    J_s.row(2) = (P * H + Q * (0.5 * e1 / a3) * planar * R - c_over).transpose();
    J_s.row(3) = (-P * a3 * H * (e2 / (e1 * e1)) * L - Q * 0.5 * planar * R * log_height).transpose();
    J_s.row(4) = (P * (a3 * H / e1 * L + G * L_e2) + Q * planar * R * (0.5 * L + 0.5 * e2 * L_e2)).transpose();
  }
};

}  // namespace tooluse::superquadric
