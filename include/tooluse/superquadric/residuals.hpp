#pragma once
// Residuals for fitting: plain functors, no solver header. Each model maps a block of shape
// parameters to a shape; the residual of a point is the shape's radial distance.
//
// Two ways in:
//  - Ceres-style functors (`RadialResidual<Model>`), templated on the scalar, usable with
//    ceres::AutoDiffCostFunction or any other autodiff type;
//  - the analytic superellipsoid residual with its gradient, the fast path of the native solver.
#include <Eigen/Core>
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

/// The analytic superellipsoid residual over Eigen arrays (vectorised log/exp).
class SuperellipsoidAnalyticResidual {
 public:
  static constexpr int kShapeParameters = 5;

  void evaluate(const double* shape, const Eigen::Ref<const Eigen::Matrix3Xd>& points, Eigen::VectorXd& residual,
                BatchJacobians<5>* jacobians) {
    using Array = Eigen::ArrayXd;
    const Eigen::Index n = points.cols();
    const double a1 = shape[0], a2 = shape[1], a3 = shape[2], e1 = shape[3], e2 = shape[4];
    constexpr double eps2 = kSmoothEpsilon * kSmoothEpsilon;
    resize(n);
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
    auto& J_p = jacobians->J_r_p;
    auto& J_s = jacobians->J_r_shape;
    J_p.resize(3, n);
    J_s.resize(5, n);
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

 private:
  void resize(Eigen::Index n) {
    for (Eigen::ArrayXd* a : {&x2_, &y2_, &z2_, &pu_, &pv_, &qw_, &t_, &log_a_, &big_, &small_, &mu_, &nu_, &qa_,
                              &log_f_, &alpha_, &beta_, &g_, &norm_, &k_, &radial_})
      a->resize(n);
  }
  Eigen::ArrayXd x2_, y2_, z2_, pu_, pv_, qw_, t_, log_a_, big_, small_, mu_, nu_, qa_, log_f_, alpha_, beta_, g_,
      norm_, k_, radial_;
};

}  // namespace tooluse::superquadric
