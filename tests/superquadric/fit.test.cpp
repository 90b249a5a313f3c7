#include "tooluse/superquadric/fit.hpp"

#undef CHECK  // glog's, defined through Ceres; these tests use Catch's
#include <catch2/catch.hpp>
#include <algorithm>
#include <limits>

#include "tooluse/core/random.hpp"
#include "tooluse/superquadric/sampling.hpp"
#include "tooluse/superquadric/synthetic.hpp"

namespace sq = tooluse::superquadric;
using Eigen::Vector3d;

namespace {
sq::SuperquadricModel box_model() {
  sq::SuperquadricModel m;
  m.scale = Vector3d(0.05, 0.03, 0.015);
  m.e1 = 0.4;
  m.e2 = 0.7;
  m.world_T_shape = Eigen::Translation3d(0.3, -0.1, 0.7) * Eigen::AngleAxisd(0.9, Vector3d(1, 1, 0).normalized());
  return m;
}
tooluse::Points3 sample(const sq::SuperquadricModel& m, double arc) {
  return sq::visit(m, [&](const auto& posed) { return sq::sample_surface(posed, arc); });
}
}  // namespace

TEST_CASE("fit recovers a clean box-like part", "[superquadric][fit]") {
  const auto truth = box_model();
  const sq::FitResult result = sq::fit(sample(truth, 0.003));
  CHECK(result.model.kind == sq::ModelKind::superellipsoid);
  // exact up to the order of the axes (x and y swapped here, which keeps e1 and e2)
  Eigen::Vector3d sorted = result.model.scale, expected = truth.scale;
  std::sort(sorted.data(), sorted.data() + 3);
  std::sort(expected.data(), expected.data() + 3);
  CHECK((sorted - expected).norm() < 1e-4 * expected.norm());
  CHECK(sq::recovery_error(truth, result.model) < 0.015);  // the metric's floor on two samplings of one surface
  CHECK(result.residuals.rms_radial < 1e-4);
  CHECK(result.residuals.inlier_ratio > 0.95);
  CHECK(result.iterations > 0);
  CHECK(result.time_ms > 0.0);
}

TEST_CASE("fit is deterministic to the bit", "[superquadric][fit]") {
  const auto c = sq::make_recovery_case(sq::RecoveryCondition::partial_noise_outliers, 77);
  const sq::FitResult a = sq::fit(c.cloud), b = sq::fit(c.cloud);
  CHECK(a.model.scale == b.model.scale);
  CHECK(a.model.e1 == b.model.e1);
  CHECK(a.model.e2 == b.model.e2);
  CHECK(a.model.world_T_shape.matrix() == b.model.world_T_shape.matrix());
  CHECK(a.iterations == b.iterations);
}

TEST_CASE("the fit of a moved cloud is the moved fit", "[superquadric][fit]") {
  for (std::uint64_t seed : {3u, 8u, 13u}) {
    const auto c = sq::make_recovery_case(sq::RecoveryCondition::partial_noise, seed);
    const sq::FitResult original = sq::fit(c.cloud);
    const Eigen::Isometry3d motion =
        Eigen::Translation3d(5.0, -3.0, 2.0) * Eigen::AngleAxisd(2.2, Vector3d(0.2, -1.0, 0.4).normalized());
    const sq::FitResult moved = sq::fit(motion * c.cloud);
    sq::SuperquadricModel expected = original.model;
    expected.world_T_shape = motion * original.model.world_T_shape;
    CHECK(sq::recovery_error(expected, moved.model) < 0.02);
  }
}

TEST_CASE("fit is unit-free: a cloud in millimetres gives the same shape in millimetres", "[superquadric][fit]") {
  const auto truth = box_model();
  const tooluse::Points3 metres = sample(truth, 0.003);
  const sq::FitResult m = sq::fit(metres), mm = sq::fit(1000.0 * metres);
  // the box is symmetric under swapping x and y, so compare the semi-axes as a set
  Eigen::Vector3d in_mm = mm.model.scale, in_m = 1000.0 * m.model.scale;
  std::sort(in_mm.data(), in_mm.data() + 3);
  std::sort(in_m.data(), in_m.data() + 3);
  CHECK((in_mm - in_m).norm() < 1e-3 * in_mm.norm());
  CHECK(mm.model.e1 == Approx(m.model.e1).epsilon(1e-3));
  CHECK(mm.model.e2 == Approx(m.model.e2).epsilon(1e-3));
}

TEST_CASE("thin parts (a knife blade) are recovered", "[superquadric][fit][heavy]") {
  sq::SuperquadricModel blade;
  blade.scale = Vector3d(0.1, 0.015, 0.0015);
  blade.e1 = 0.1;
  blade.e2 = 0.3;
  const sq::FitResult result = sq::fit(sample(blade, 0.002));
  CHECK(result.model.scale.maxCoeff() == Approx(0.1).epsilon(0.05));
  CHECK(result.model.scale.minCoeff() == Approx(0.0015).epsilon(0.3));
  CHECK(sq::recovery_error(blade, result.model) < 0.05);
}

TEST_CASE("model selection picks the family the cloud came from", "[superquadric][fit]") {
  sq::FitOptions automatic;
  automatic.model = sq::ModelChoice::automatic;
  SECTION("superparaboloid (a bowl)") {
    sq::SuperquadricModel bowl;
    bowl.kind = sq::ModelKind::superparaboloid;
    bowl.scale = Vector3d(0.08, 0.07, 0.06);
    bowl.e1 = 0.7;
    bowl.e2 = 1.0;
    bowl.world_T_shape = Eigen::Translation3d(0.1, 0.2, 0.3) * Eigen::AngleAxisd(0.4, Vector3d::UnitX());
    const sq::FitResult r = sq::fit(sample(bowl, 0.003), automatic);
    CHECK(r.model.kind == sq::ModelKind::superparaboloid);
    CHECK(sq::recovery_error(bowl, r.model) < 0.03);
    CHECK(r.model.scale.z() == Approx(0.06).epsilon(1e-3));  // the rim is where the data ends, not above
  }
  SECTION("tapered superellipsoid (a handle that narrows)") {
    sq::SuperquadricModel tapered = box_model();
    tapered.kind = sq::ModelKind::tapered_superellipsoid;
    tapered.scale = Vector3d(0.02, 0.015, 0.08);
    tapered.taper_x = 0.5;
    tapered.taper_y = 0.3;
    const sq::FitResult r = sq::fit(sample(tapered, 0.002), automatic);
    CHECK(r.model.kind == sq::ModelKind::tapered_superellipsoid);
    CHECK(sq::recovery_error(tapered, r.model) < 0.03);
  }
  SECTION("bent superellipsoid (a curved handle)") {
    sq::SuperquadricModel bent;
    bent.kind = sq::ModelKind::bent_superellipsoid;
    bent.scale = Vector3d(0.015, 0.01, 0.1);
    bent.e1 = 0.5;
    bent.e2 = 0.8;
    bent.bend_curvature = 3.0;
    bent.bend_angle = 0.5;
    const sq::FitResult r = sq::fit(sample(bent, 0.002), automatic);
    CHECK(r.model.kind == sq::ModelKind::bent_superellipsoid);
    CHECK(sq::recovery_error(bent, r.model) < 0.05);
  }
  SECTION("a plain superellipsoid is not over-fitted") {
    const sq::FitResult r = sq::fit(sample(box_model(), 0.003), automatic);
    CHECK(r.model.kind == sq::ModelKind::superellipsoid);
  }
}

TEST_CASE("the Ceres backend reaches the same shape on a clean cloud", "[superquadric][fit][ceres]") {
  const auto truth = box_model();
  sq::FitOptions options;
  options.backend = sq::FitBackend::ceres;
  const sq::FitResult r = sq::fit(sample(truth, 0.004), options);
  CHECK(sq::recovery_error(truth, r.model) < 0.03);
}

TEST_CASE("bad clouds get errors that name the problem", "[superquadric][fit][errors]") {
  CHECK_THROWS_WITH(sq::fit(tooluse::Points3(3, 0)), Catch::Contains("empty"));
  tooluse::Points3 nan = sample(box_model(), 0.01);
  nan(2, 5) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(sq::fit(nan), Catch::Contains("non-finite"));
  CHECK_THROWS_WITH(sq::fit(tooluse::Points3::Random(3, 8)), Catch::Contains("fewer than"));
  tooluse::Points3 line(3, 50), plane(3, 50), same(3, 50);
  for (int i = 0; i < 50; ++i) {
    line.col(i) = Vector3d(1, 2, 3) * i;
    plane.col(i) = Vector3d(i % 7, i / 7, 0.0);
    same.col(i) = Vector3d(1, 1, 1);
  }
  CHECK_THROWS_WITH(sq::fit(line), Catch::Contains("collinear"));
  CHECK_THROWS_WITH(sq::fit(plane), Catch::Contains("coplanar"));
  CHECK_THROWS_WITH(sq::fit(same), Catch::Contains("coincide"));
  sq::FitOptions bad;
  bad.exponent_min = 1.5;
  bad.exponent_max = 1.0;
  CHECK_THROWS_WITH(sq::fit(sample(box_model(), 0.01), bad), Catch::Contains("exponent"));
  sq::FitOptions no_outliers;
  no_outliers.refine_estimator.outlier_ratio = 0.0;
  CHECK_THROWS_WITH(sq::fit(sample(box_model(), 0.01), no_outliers), Catch::Contains("outlier_ratio"));
}

TEST_CASE("either outlier model recovers a part among stray points", "[superquadric][fit]") {
  const auto truth = box_model();
  const tooluse::Points3 surface = sample(truth, 0.003);
  // 30 % as many points again, uniform in a box twice the part's size around its centre.
  const Eigen::Index stray = surface.cols() * 3 / 10;
  tooluse::Points3 cloud(3, surface.cols() + stray);
  cloud.leftCols(surface.cols()) = surface;
  tooluse::Rng rng(7);
  for (Eigen::Index i = 0; i < stray; ++i) {
    const double z = rng.uniform(-2, 2), y = rng.uniform(-2, 2), x = rng.uniform(-2, 2);
    cloud.col(surface.cols() + i) = truth.world_T_shape * Vector3d(x * truth.scale.x(), y * truth.scale.y(), z * truth.scale.z());
  }
  const sq::FitResult uniform = sq::fit(cloud);
  const sq::FitResult clutter = sq::fit(cloud, sq::clutter_outliers({}));
  CHECK(sq::recovery_error(truth, uniform.model) < 0.03);
  CHECK(sq::recovery_error(truth, clutter.model) < 0.03);
  // The stray points are outliers for both: the inlier share is the surface's, within 5 points.
  const double surface_share = static_cast<double>(surface.cols()) / static_cast<double>(cloud.cols());
  CHECK(uniform.residuals.inlier_ratio == Approx(surface_share).margin(0.05));
  CHECK(clutter.residuals.inlier_ratio == Approx(surface_share).margin(0.05));
}
