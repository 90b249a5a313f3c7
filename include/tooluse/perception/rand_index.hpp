#pragma once
// Agreement of two labellings of the same points, invariant to how the labels are numbered.
#include <map>
#include <utility>
#include <vector>

#include "tooluse/core/error.hpp"

namespace tooluse::perception {

/// Hubert and Arabie's adjusted Rand index: 1 for identical partitions, about 0 for chance.
inline double adjusted_rand_index(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size() || a.empty()) throw Error("adjusted Rand index needs two labellings of the same non-empty set");
  std::map<std::pair<int, int>, double> joint;
  std::map<int, double> rows, cols;
  for (std::size_t i = 0; i < a.size(); ++i) {
    joint[{a[i], b[i]}] += 1;
    rows[a[i]] += 1;
    cols[b[i]] += 1;
  }
  auto pairs = [](double n) { return 0.5 * n * (n - 1); };
  double index = 0, sum_rows = 0, sum_cols = 0;
  for (const auto& [key, n] : joint) index += pairs(n);
  for (const auto& [key, n] : rows) sum_rows += pairs(n);
  for (const auto& [key, n] : cols) sum_cols += pairs(n);
  const double expected = sum_rows * sum_cols / pairs(static_cast<double>(a.size()));
  const double maximum = 0.5 * (sum_rows + sum_cols);
  if (maximum == expected) return 1.0;  // both put everything in one part (or all apart)
  return (index - expected) / (maximum - expected);
}

}  // namespace tooluse::perception
