#include "tooluse/core/math.hpp"

#include <ceres/jet.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using tooluse::signed_pow;
using tooluse::smooth_abs;
using tooluse::smooth_abs_pow;
using Jet = ceres::Jet<double, 1>;

TEST_CASE("smooth_abs equals |x| away from 0 and is smooth at 0", "[core][math]") {
  for (double x : {-3.0, -1e-3, 1e-6, 0.5, 7.0}) CHECK(smooth_abs(x) == Approx(std::abs(x)).epsilon(1e-12));
  const Jet at_zero = smooth_abs(Jet(0.0, 0));
  CHECK(std::isfinite(at_zero.v[0]));
  CHECK(at_zero.v[0] == Approx(0.0).margin(1e-12));
  CHECK(at_zero.a >= 0.0);
}

TEST_CASE("signed_pow matches sign(x)|x|^p and has finite derivatives at 0", "[core][math]") {
  for (double p : {0.05, 0.3, 1.0, 1.7, 2.0, 10.0}) {
    for (double x : {-2.0, -0.3, 0.01, 0.7, 1.5}) {
      const double expected = (x < 0 ? -1.0 : 1.0) * std::pow(std::abs(x), p);
      CHECK(signed_pow(x, p) == Approx(expected).epsilon(1e-10));
      // derivative against central differences
      const Jet j = signed_pow(Jet(x, 0), Jet(p));
      const double h = 1e-7 * std::max(1.0, std::abs(x));
      const double fd = (signed_pow(x + h, p) - signed_pow(x - h, p)) / (2 * h);
      CHECK(j.v[0] == Approx(fd).epsilon(1e-5));
    }
    const Jet zero = signed_pow(Jet(0.0, 0), Jet(p));
    CHECK(std::isfinite(zero.a));
    CHECK(std::isfinite(zero.v[0]));
  }
}

TEST_CASE("smooth_abs_pow keeps finite derivatives for exponents below 1", "[core][math]") {
  for (double p : {0.1, 0.5, 0.99}) {
    const Jet j = smooth_abs_pow(Jet(0.0, 0), p);
    CHECK(std::isfinite(j.v[0]));
    CHECK(smooth_abs_pow(0.25, p) == Approx(std::pow(0.25, p)).epsilon(1e-12));
  }
}

TEST_CASE("log_sum_exp does not overflow", "[core][math]") {
  CHECK(tooluse::log_sum_exp(1000.0, 1000.0) == Approx(1000.0 + std::log(2.0)));
  CHECK(tooluse::log_sum_exp(-1000.0, 0.0) == Approx(0.0).margin(1e-300));
  CHECK(tooluse::log_sum_exp(std::log(2.0), std::log(3.0)) == Approx(std::log(5.0)));
}
