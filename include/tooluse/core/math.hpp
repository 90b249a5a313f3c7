#pragma once
// Smooth scalar helpers that stay differentiable where the textbook formulas are not
// (|x|, sign(x)|x|^p, norms at 0). Written with ADL-friendly calls so ceres::Jet flows through.
#include <cmath>
#include <type_traits>

namespace tooluse {

/// The plain value of a Scalar (double stays double; a Jet gives its real part).
template <class Scalar>
constexpr double value_of(const Scalar& x) {
  if constexpr (std::is_arithmetic_v<Scalar>) {
    return static_cast<double>(x);
  } else if constexpr (requires { x.a; }) {
    return value_of(x.a);  // ceres::Jet
  } else {
    return value_of(x.value());  // Eigen::AutoDiffScalar
  }
}

/// Converts between scalar types; from an autodiff type to a plain one it keeps the value.
template <class To, class From>
To scalar_cast(const From& x) {
  if constexpr (std::is_arithmetic_v<To> && !std::is_arithmetic_v<From>) {
    return static_cast<To>(value_of(x));
  } else {
    return To(x);
  }
}

/// Default smoothing width: far below any physical length tooluse deals with (metres), far
/// above the underflow of x*x.
inline constexpr double kSmoothEpsilon = 1e-12;

/// sqrt(x^2 + eps^2): equals |x| to 1e-24 relative for |x| >= 1e-6, smooth at 0, derivative 0 there.
template <class Scalar>
Scalar smooth_abs(const Scalar& x, double eps = kSmoothEpsilon) {
  using std::sqrt;
  return sqrt(x * x + Scalar(eps * eps));
}

/// (x^2 + eps^2)^(p/2): |x|^p with a finite derivative at 0 for every p > 0.
template <class Scalar, class Exponent>
Scalar smooth_abs_pow(const Scalar& x, const Exponent& p, double eps = kSmoothEpsilon) {
  using std::exp;
  using std::log;
  return exp(Scalar(0.5) * p * log(x * x + Scalar(eps * eps)));
}

/// sign(x)|x|^p, smooth at 0 (the superquadric parametrisation's C^e and S^e).
template <class Scalar, class Exponent>
Scalar signed_pow(const Scalar& x, const Exponent& p, double eps = kSmoothEpsilon) {
  // x * |x|^(p-1) keeps the sign without a branch; for p < 1 the smoothing bounds the slope.
  return x * smooth_abs_pow(x, p - Exponent(1), eps);
}

/// log(exp(a) + exp(b)) without overflow.
template <class Scalar>
Scalar log_sum_exp(const Scalar& a, const Scalar& b) {
  using std::exp;
  using std::log;
  if (value_of(a) > value_of(b)) return a + log(Scalar(1) + exp(b - a));
  return b + log(Scalar(1) + exp(a - b));
}

template <class Scalar>
constexpr Scalar square(const Scalar& x) {
  return x * x;
}

}  // namespace tooluse
