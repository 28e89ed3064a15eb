#pragma once

#include <algorithm>
#include <vector>

namespace omninav {

// The q-quantile (q in [0, 1]) of `values` by the nearest rank below: q = 0.5 the median,
// 0.95 the 95th percentile. 0 for no values. Takes a copy: the caller's order stays.
inline double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(q * values.size()));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

}  // namespace omninav
