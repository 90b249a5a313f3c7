#pragma once
// Order statistics of a sample, for the robust thresholds of perception and fitting.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "tooluse/core/error.hpp"

namespace tooluse {

/// The sample's value at fraction q in [0, 1] of its sorted order (nearest rank: index
/// round(q (n - 1)), so q = 0.5 is the median, the upper one for an even count).
inline double percentile(std::vector<double> values, double q) {
  if (values.empty()) throw Error("percentile of an empty sample");
  if (!(q >= 0.0 && q <= 1.0)) throw Error("percentile fraction must lie in [0, 1]");
  const auto rank = static_cast<std::size_t>(std::lround(q * static_cast<double>(values.size() - 1)));
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(rank);
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

/// percentile(values, 0.5).
inline double median(std::vector<double> values) { return percentile(std::move(values), 0.5); }

}  // namespace tooluse
