#pragma once
// Order statistics of a sample, for the robust thresholds of perception and fitting.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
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

/// The range left when floor(fraction (n - 1)) values are cut from each end of the sorted sample
/// (the same count from both: a symmetric trim), as (low, high).
inline std::pair<double, double> trimmed_range(std::vector<double> values, double fraction) {
  if (values.empty()) throw Error("trimmed range of an empty sample");
  if (!(fraction >= 0.0 && fraction <= 0.5)) throw Error("trimmed range fraction must lie in [0, 0.5]");
  const std::size_t last = values.size() - 1, cut = static_cast<std::size_t>(fraction * static_cast<double>(last));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(cut), values.end());
  const double low = values[cut];
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(last - cut), values.end());
  return {low, values[last - cut]};
}

}  // namespace tooluse
