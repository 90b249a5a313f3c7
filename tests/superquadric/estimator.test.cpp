#include "tooluse/superquadric/estimator.hpp"

#include <cmath>
#include <numbers>

#include "tooluse/superquadric/synthetic.hpp"

#include <catch2/catch.hpp>

namespace sq = tooluse::superquadric;

// The estimator sums the mixture's log-likelihood as logarithms of products of 64 factors; here it
// is summed point by point in long double, from the residuals, spread and share the run reports.
TEST_CASE("the estimator's likelihood and weights are the mixture's, point by point", "[superquadric][estimator]") {
  for (const auto condition : {sq::RecoveryCondition::complete_outliers, sq::RecoveryCondition::partial_noise_outliers}) {
    for (std::uint64_t seed : {3u, 4u}) {
      const sq::RecoveryCase c = sq::make_recovery_case(condition, seed);
      const Eigen::Index n = c.cloud.cols();
      REQUIRE(n > 200);  // several products of 64, and a partial last one
      sq::ShapeState<5> start;
      start.shape << 1.2 * c.truth.scale(0), 0.9 * c.truth.scale(1), c.truth.scale(2), 1.0, 1.0;
      start.world_R_shape = c.truth.world_T_shape.linear();
      start.world_t_shape = c.truth.world_T_shape.translation();
      Eigen::Matrix<double, 5, 1> lower, upper;
      lower << 0.01, 0.01, 0.01, 0.1, 0.1;
      upper << 10.0, 10.0, 10.0, 1.9, 1.9;
      sq::Estimator<sq::SuperellipsoidAnalyticResidual> estimator({}, lower, upper);
      const Eigen::VectorXd log_outlier_density = Eigen::VectorXd::Constant(n, std::log(1.0 / 1000.0));
      sq::EstimatorOptions options;
      options.max_em_iterations = 6;
      const sq::EstimatorReport report = estimator.run(c.cloud, start, log_outlier_density, options);

      const long double sigma2 = static_cast<long double>(report.sigma) * report.sigma;
      const long double w = report.outlier_ratio;
      long double nll = 0.0L;
      for (Eigen::Index i = 0; i < n; ++i) {
        const long double r = estimator.residuals()(i);
        const long double inlier = (1.0L - w) * std::exp(-r * r / (2.0L * sigma2)) / std::pow(2.0L * std::numbers::pi_v<long double> * sigma2, 1.5L);
        const long double outlier = w * std::exp(static_cast<long double>(log_outlier_density(i)));
        nll -= std::log(inlier + outlier);
        CHECK(estimator.weights()(i) == Approx(static_cast<double>(inlier / (inlier + outlier))).margin(1e-12));
      }
      CHECK(report.negative_log_likelihood == Approx(static_cast<double>(nll)).epsilon(1e-12));
    }
  }
}
