#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "tooluse/core/statistics.hpp"

TEST_CASE("percentile is the nearest-rank order statistic of the sorted sample", "[core][statistics]") {
  std::vector<double> sample(101);
  std::iota(sample.begin(), sample.end(), 0.0);
  std::reverse(sample.begin(), sample.end());  // order must not matter
  CHECK(tooluse::percentile(sample, 0.0) == 0.0);
  CHECK(tooluse::percentile(sample, 1.0) == 100.0);
  CHECK(tooluse::percentile(sample, 0.05) == 5.0);
  CHECK(tooluse::percentile(sample, 0.995) == 100.0);  // rank 99.5 rounds up
  CHECK(tooluse::percentile(sample, 0.994) == 99.0);
  // against a full sort, on an irregular sample of even size
  std::vector<double> odd{3.5, -1.0, 7.25, 0.0, 2.0, 9.0, -4.5, 1.0};
  std::vector<double> sorted = odd;
  std::sort(sorted.begin(), sorted.end());
  for (double q : {0.0, 0.1, 0.3, 0.5, 0.8, 1.0})
    CHECK(tooluse::percentile(odd, q) == sorted[static_cast<std::size_t>(std::lround(q * 7))]);
  CHECK(tooluse::median(odd) == sorted[4]);  // the upper median of an even count
}

TEST_CASE("percentile refuses an empty sample and a fraction outside [0, 1]", "[core][statistics]") {
  CHECK_THROWS_WITH(tooluse::percentile({}, 0.5), "tooluse: percentile of an empty sample");
  CHECK_THROWS_WITH(tooluse::percentile({1.0}, 1.5), "tooluse: percentile fraction must lie in [0, 1]");
  CHECK_THROWS(tooluse::percentile({1.0}, std::nan("")));
}

TEST_CASE("trimmed_range cuts the same count from both ends of the sorted sample", "[core][statistics]") {
  std::vector<double> sample(201);
  for (std::size_t i = 0; i < sample.size(); ++i) sample[i] = static_cast<double>((i * 37) % 201);  // 0..200, shuffled
  const auto [low, high] = tooluse::trimmed_range(sample, 0.01);  // floor(0.01 * 200) = 2 from each end
  CHECK(low == 2.0);
  CHECK(high == 198.0);
  const auto [all_low, all_high] = tooluse::trimmed_range(sample, 0.0);
  CHECK(all_low == 0.0);
  CHECK(all_high == 200.0);
  CHECK_THROWS_WITH(tooluse::trimmed_range({}, 0.1), "tooluse: trimmed range of an empty sample");
  CHECK_THROWS_WITH(tooluse::trimmed_range({1.0}, 0.6), "tooluse: trimmed range fraction must lie in [0, 0.5]");
}
