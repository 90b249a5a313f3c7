#include "tooluse/superquadric/residuals.hpp"

#include <ceres/jet.h>

#include "tooluse/core/random.hpp"
#include "tooluse/superquadric/fit-inl.hpp"  // the Jet residual adaptor

#undef CHECK  // glog's, defined through Ceres; these tests use Catch's
#include <catch2/catch.hpp>

namespace sq = tooluse::superquadric;
using Eigen::Vector3d;

namespace {
tooluse::Points3 random_points(tooluse::Rng& rng, int n, double spread) {
  tooluse::Points3 p(3, n);
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal(), y = rng.normal(), x = rng.normal();  // sequenced: the same points from every compiler
    p.col(i) = spread * Vector3d(x, y, z);
  }
  p.col(0) = Vector3d(0.0, 0.3, -0.2);  // on a coordinate plane
  p.col(1) = Vector3d(0.0, 0.0, 0.4);   // on an axis
  return p;
}
}  // namespace

TEST_CASE("analytic superellipsoid residual matches central differences", "[superquadric][residuals]") {
  tooluse::Rng rng(21);
  sq::SuperellipsoidAnalyticResidual residual;
  for (int trial = 0; trial < 20; ++trial) {
    double shape[5] = {rng.uniform(0.2, 2.0), rng.uniform(0.2, 2.0), rng.uniform(0.2, 2.0), rng.uniform(0.1, 1.9),
                       rng.uniform(0.1, 1.9)};
    const tooluse::Points3 points = random_points(rng, 30, 1.0);
    Eigen::VectorXd r;
    sq::BatchJacobians<5> J;
    residual.evaluate(shape, points, r, &J);
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      CHECK(r(i) == Approx(sq::SuperellipsoidModel::make(shape).radial_distance(Vector3d(points.col(i)))).margin(1e-12));
      for (int k = 0; k < 5; ++k) {
        double plus[5], minus[5];
        std::copy(shape, shape + 5, plus);
        std::copy(shape, shape + 5, minus);
        const double h = 1e-6 * std::abs(shape[k]);
        plus[k] += h;
        minus[k] -= h;
        const double fd = (sq::superellipsoid_radial_residual(plus, points.col(i), nullptr, nullptr) -
                           sq::superellipsoid_radial_residual(minus, points.col(i), nullptr, nullptr)) / (2 * h);
        CHECK(J.J_r_shape(k, i) == Approx(fd).epsilon(1e-5).margin(1e-7));
      }
      for (int k = 0; k < 3; ++k) {
        Vector3d h = Vector3d::Zero();
        h(k) = 1e-6;
        const Vector3d p = points.col(i);
        const double fd = (sq::superellipsoid_radial_residual(shape, p + h, nullptr, nullptr) -
                           sq::superellipsoid_radial_residual(shape, p - h, nullptr, nullptr)) / 2e-6;
        CHECK(J.J_r_p(k, i) == Approx(fd).epsilon(1e-5).margin(1e-7));
      }
    }
  }
}

TEST_CASE("analytic superparaboloid residual matches the shape's distance and its Jet derivatives", "[superquadric][residuals]") {
  tooluse::Rng rng(33);
  sq::SuperparaboloidAnalyticResidual analytic;
  sq::detail::JetShapeResidual<sq::SuperparaboloidModel> jet;
  int below_apex = 0, in_between = 0, above_rim = 0;
  for (int trial = 0; trial < 20; ++trial) {
    double shape[5] = {rng.uniform(0.2, 2.0), rng.uniform(0.2, 2.0), rng.uniform(0.2, 2.0), rng.uniform(0.1, 1.9),
                       rng.uniform(0.1, 1.9)};
    tooluse::Points3 points = random_points(rng, 300, 1.0);  // more than one block of the batch
    points.row(2).array() += 0.5 * shape[2];
    Eigen::VectorXd r, r_jet;
    sq::BatchJacobians<5> J, J_jet;
    analytic.evaluate(shape, points, r, &J);
    jet.evaluate(shape, points, r_jet, &J_jet);
    Eigen::VectorXd r_only;
    analytic.evaluate(shape, points, r_only, nullptr);
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const double z = points(2, i);
      below_apex += z <= 0.0;
      in_between += z > 0.0 && z <= shape[2];
      above_rim += z > shape[2];
      const double truth = sq::SuperparaboloidModel::make(shape).radial_distance(Vector3d(points.col(i)));
      CHECK(r(i) == Approx(truth).epsilon(1e-10).margin(1e-12));
      CHECK(r_only(i) == r(i));
      for (int k = 0; k < 5; ++k) CHECK(J.J_r_shape(k, i) == Approx(J_jet.J_r_shape(k, i)).epsilon(1e-8).margin(1e-10));
      for (int k = 0; k < 3; ++k) CHECK(J.J_r_p(k, i) == Approx(J_jet.J_r_p(k, i)).epsilon(1e-8).margin(1e-10));
    }
  }
  CHECK(below_apex > 100);  // every branch of the distance is exercised
  CHECK(in_between > 100);
  CHECK(above_rim > 100);
}

TEST_CASE("Jet residuals of deformed models agree with central differences", "[superquadric][residuals]") {
  tooluse::Rng rng(4);
  sq::detail::JetShapeResidual<sq::TaperedSuperellipsoidModel> tapered;
  sq::detail::JetShapeResidual<sq::BentSuperellipsoidModel> bent;
  sq::detail::JetShapeResidual<sq::SuperparaboloidModel> paraboloid;
  const tooluse::Points3 points = random_points(rng, 20, 0.5);
  auto check = [&](auto& residual, const auto model, std::vector<double> shape) {
    constexpr int K = decltype(model)::kShapeParameters;
    Eigen::VectorXd r;
    sq::BatchJacobians<K> J;
    residual.evaluate(shape.data(), points, r, &J);
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      for (int k = 0; k < K; ++k) {
        auto plus = shape, minus = shape;
        plus[k] += 1e-6;
        minus[k] -= 1e-6;
        const Vector3d p = points.col(i);
        const double fd = (decltype(model)::make(plus.data()).radial_distance(p) -
                           decltype(model)::make(minus.data()).radial_distance(p)) / 2e-6;
        CHECK(J.J_r_shape(k, i) == Approx(fd).epsilon(1e-4).margin(1e-6));
      }
    }
  };
  check(tapered, sq::TaperedSuperellipsoidModel{}, {0.4, 0.3, 0.6, 0.7, 1.2, 0.3, -0.2});
  check(bent, sq::BentSuperellipsoidModel{}, {0.4, 0.3, 0.6, 0.7, 1.2, 0.8, 0.4});
  check(paraboloid, sq::SuperparaboloidModel{}, {0.4, 0.3, 0.6, 0.7, 1.2});
}

TEST_CASE("the Ceres-style functor is the posed radial distance", "[superquadric][residuals]") {
  const double shape[5] = {0.3, 0.2, 0.5, 0.6, 1.1};
  const double pose[6] = {0.1, -0.2, 0.3, 0.2, -0.4, 0.9};
  const Vector3d world_p(0.4, 0.1, -0.2);
  sq::RadialResidual<sq::SuperellipsoidModel> functor{world_p};
  double r = 0.0;
  REQUIRE(functor(shape, pose, &r));
  const Vector3d w(pose[3], pose[4], pose[5]);
  sq::Posed<sq::Superellipsoid<double>> posed{sq::SuperellipsoidModel::make(shape), Eigen::Isometry3d::Identity()};
  posed.world_T_shape = Eigen::Translation3d(pose[0], pose[1], pose[2]) * Eigen::AngleAxisd(w.norm(), w.normalized());
  CHECK(r == Approx(posed.radial_distance(world_p)).epsilon(1e-12));
  // and it differentiates with Jets
  using Jet = ceres::Jet<double, 11>;
  Jet js[5], jp[6], jr;
  for (int k = 0; k < 5; ++k) js[k] = Jet(shape[k], k);
  for (int k = 0; k < 6; ++k) jp[k] = Jet(pose[k], 5 + k);
  REQUIRE(functor(js, jp, &jr));
  CHECK(jr.a == Approx(r));
  CHECK(jr.v.allFinite());
}
