// The EMS synthetic protocol (see ANCHORS in the docs): success rates per condition on fixed
// seeds, asserted at the level tooluse reaches, which is at or above EMS's published row.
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
constexpr int kCases = 30;
#endif

double success_rate(sq::RecoveryCondition condition, sq::RecoverySampling sampling = sq::RecoverySampling::arc_length) {
  int successes = 0;
  for (int k = 0; k < kCases; ++k) {
    const auto c = sq::make_recovery_case(condition, 1000 + static_cast<std::uint64_t>(k), sampling);
    successes += sq::recovery_error(c.truth, sq::fit(c.cloud).model) < 0.05;
  }
  const double rate = static_cast<double>(successes) / kCases;
  std::printf("recovery %-24s %-10s %d/%d\n", std::string(sq::to_string(condition)).c_str(), std::string(sq::to_string(sampling)).c_str(),
              successes, kCases);
  return rate;
}
}  // namespace

TEST_CASE("recovery: complete clouds (EMS 100 %)", "[superquadric][recovery]") {
  CHECK(success_rate(sq::RecoveryCondition::complete) >= 1.0);
}
TEST_CASE("recovery: 60 % partial clouds (EMS 100 %)", "[superquadric][recovery]") {
  CHECK(success_rate(sq::RecoveryCondition::partial) >= (kCases == 30 ? 1.0 : 0.9));
}
TEST_CASE("recovery: partial + noise (EMS 73 %)", "[superquadric][recovery]") {
  CHECK(success_rate(sq::RecoveryCondition::partial_noise) >= (kCases == 30 ? 0.85 : 0.73));
}
TEST_CASE("recovery: partial + noise + 40 % outliers (EMS 70 %)", "[superquadric][recovery]") {
  CHECK(success_rate(sq::RecoveryCondition::partial_noise_outliers) >= (kCases == 30 ? 0.76 : 0.70));
}
TEST_CASE("recovery: complete + 40 % outliers (EMS 90 %)", "[superquadric][recovery]") {
  CHECK(success_rate(sq::RecoveryCondition::complete_outliers) >= (kCases == 30 ? 0.96 : 0.90));
}

TEST_CASE("recovery: every condition on clouds thinned on a grid (EMS 100, 100, 73, 70, 90 %)", "[superquadric][recovery]") {
  // floors: the successes measured on these 30 seeds
  using C = sq::RecoveryCondition;
  for (const auto& [condition, successes] : {std::pair{C::complete, 30}, std::pair{C::partial, 29}, std::pair{C::partial_noise, 25},
                                             std::pair{C::partial_noise_outliers, 24}, std::pair{C::complete_outliers, 29}}) {
    INFO(sq::to_string(condition));
    CHECK(success_rate(condition, sq::RecoverySampling::grid) >= (kCases == 30 ? successes / 30.0 : 0.7));
  }
}
