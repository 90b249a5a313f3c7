#pragma once
// Independent checks of a QP solution: the KKT conditions of
//   min ½ xᵀ diag(h) x + gᵀx  s.t.  lower ≤ x ≤ upper, lower_A ≤ A x ≤ upper_A.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace qp_check {

struct KktError {
  double primal = 0;           ///< worst bound or row violation
  double stationarity = 0;     ///< |H x + g − y_b − Aᵀ y_r|∞
  double complementarity = 0;  ///< worst |y| · distance to the side its sign claims
  bool signs_ok = true;        ///< multipliers only on sides that are reachable
};

template <class Problem, class Solution>
KktError kkt_error(const Problem& p, const Solution& s) {
  KktError e;
  const Eigen::VectorXd x = s.x.template cast<double>();
  const Eigen::VectorXd Ax = p.A.template cast<double>() * x;
  for (int i = 0; i < x.size(); ++i) {
    e.primal = std::max({e.primal, p.lower[i] - x[i], x[i] - p.upper[i]});
    const double y = s.bound_multipliers[i];
    const double gap = y > 0 ? x[i] - p.lower[i] : (y < 0 ? p.upper[i] - x[i] : 0.0);
    if (!std::isfinite(gap)) e.signs_ok = false;
    else e.complementarity = std::max(e.complementarity, std::abs(y) * gap);
  }
  for (int k = 0; k < Ax.size(); ++k) {
    e.primal = std::max({e.primal, p.lower_A[k] - Ax[k], Ax[k] - p.upper_A[k]});
    const double y = s.row_multipliers[k];
    const double gap = y > 0 ? Ax[k] - p.lower_A[k] : (y < 0 ? p.upper_A[k] - Ax[k] : 0.0);
    if (!std::isfinite(gap)) e.signs_ok = false;
    else e.complementarity = std::max(e.complementarity, std::abs(y) * gap);
  }
  const Eigen::VectorXd residual = p.hessian_diagonal.template cast<double>().cwiseProduct(x) +
                                   p.gradient.template cast<double>() - s.bound_multipliers.template cast<double>() -
                                   p.A.template cast<double>().transpose() * s.row_multipliers.template cast<double>();
  e.stationarity = residual.lpNorm<Eigen::Infinity>();
  return e;
}

/// The same problem in another size representation (run-time sized → fixed, or back).
template <class To, class From>
To convert(const From& p) {
  To out(p.variables(), p.rows());
  out.hessian_diagonal = p.hessian_diagonal;
  out.gradient = p.gradient;
  out.lower = p.lower;
  out.upper = p.upper;
  out.A = p.A;
  out.lower_A = p.lower_A;
  out.upper_A = p.upper_A;
  return out;
}

}  // namespace qp_check
