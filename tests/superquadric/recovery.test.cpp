// The EMS synthetic protocol (see ANCHORS in the docs): success rates per condition on 100 fixed
// seeds, both samplings, asserted at EMS's published row plus 5 points (at least 90 % where EMS
// is at 100 %).
#include <cstdio>

#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/synthetic.hpp"

#undef CHECK  // glog's, defined through Ceres; these tests use Catch's
#include <catch2/catch.hpp>

namespace sq = tooluse::superquadric;

namespace {
#if defined(__SANITIZE_ADDRESS__)
constexpr int kCases = 10;  // the sanitizer stage checks memory, not statistics
#else
constexpr int kCases = 100;
#endif

double success_rate(sq::RecoveryCondition condition, sq::RecoverySampling sampling = sq::RecoverySampling::arc_length,
                    sq::RecoveryScoring scoring = sq::RecoveryScoring::arc_length) {
  int successes = 0;
  for (int k = 0; k < kCases; ++k) {
    const auto c = sq::make_recovery_case(condition, 1000 + static_cast<std::uint64_t>(k), sampling);
    successes += sq::recovery_error(c.truth, sq::fit(c.cloud).model, scoring) < 0.05;
  }
  const double rate = static_cast<double>(successes) / kCases;
  std::printf("recovery %-24s %-16s scored %-16s %d/%d\n", std::string(sq::to_string(condition)).c_str(),
              std::string(sq::to_string(sampling)).c_str(), std::string(sq::to_string(scoring)).c_str(), successes, kCases);
  return rate;
}

// EMS (published): 100, 100, 73, 70 and 90 %. Floors: EMS + 5 points where that is below 100 %,
// else 95 % for complete clouds and 90 % for partial ones.
struct Target {
  sq::RecoveryCondition condition;
  double floor;
};
constexpr Target kTargets[] = {{sq::RecoveryCondition::complete, 0.95},
                               {sq::RecoveryCondition::partial, 0.90},
                               {sq::RecoveryCondition::partial_noise, 0.78},
                               {sq::RecoveryCondition::partial_noise_outliers, 0.75},
                               {sq::RecoveryCondition::complete_outliers, 0.95},
                               // no EMS figure: stray points near the object should cost no more than the noise
                               {sq::RecoveryCondition::partial_noise_clutter, 0.78}};

void check_every_condition(sq::RecoverySampling sampling) {
  for (const Target& t : kTargets) {
    INFO(sq::to_string(t.condition));
    CHECK(success_rate(t.condition, sampling) >= (kCases == 100 ? t.floor : 0.6));
  }
}
}  // namespace

TEST_CASE("recovery: every condition, surface sampled at equal arc length", "[superquadric][recovery]") {
  check_every_condition(sq::RecoverySampling::arc_length);
}

TEST_CASE("recovery: every condition, surface thinned on a grid", "[superquadric][recovery]") {
  check_every_condition(sq::RecoverySampling::grid);
}

// Sharp shapes sampled on their parametric grid (points crowd at edges and corners) among 40 %
// outliers, scored where the corners count: a rounded corner or a wrong basin shows here.
TEST_CASE("recovery: complete + outliers on a parametric-grid cloud, scored on the parametric grid", "[superquadric][recovery]") {
  CHECK(success_rate(sq::RecoveryCondition::complete_outliers, sq::RecoverySampling::parametric_grid, sq::RecoveryScoring::parametric_grid) >=
        (kCases == 100 ? 0.92 : 0.6));
}

TEST_CASE("the parametric-grid score is near 0 for the truth and grows with a rounded corner", "[superquadric][recovery]") {
  sq::SuperquadricModel box;
  box.kind = sq::ModelKind::superellipsoid;
  box.scale = Eigen::Vector3d(1.0, 0.8, 0.6);
  box.e1 = box.e2 = 0.1;
  sq::SuperquadricModel rounded = box;
  rounded.e1 = rounded.e2 = 0.5;
  CHECK(sq::recovery_error(box, box, sq::RecoveryScoring::parametric_grid) < 1e-12);
  const double arc = sq::recovery_error(box, rounded), grid = sq::recovery_error(box, rounded, sq::RecoveryScoring::parametric_grid);
  CHECK(grid > 0.05);
  CHECK(grid > arc);  // the grid's samples crowd at the corners the rounded box misses
}

TEST_CASE("the hashed nearest-neighbour mean equals the brute-force one", "[superquadric][recovery]") {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const auto c = sq::make_recovery_case(sq::RecoveryCondition::complete_outliers, seed);
    const tooluse::Points3 grid = sq::parametric_grid(c.truth, 20, 40);
    CHECK(sq::detail::mean_nearest_distance_hashed(c.cloud, grid) == Approx(sq::detail::mean_nearest_distance(c.cloud, grid)).epsilon(1e-12));
    CHECK(sq::detail::mean_nearest_distance_hashed(grid, c.cloud) == Approx(sq::detail::mean_nearest_distance(grid, c.cloud)).epsilon(1e-12));
  }
}
