// The median of repeated measurements (benchmark runs): the middle value, or the mean of the two
// middle values of an even count; 0 for none.
#pragma once

#include <algorithm>
#include <vector>

namespace choreo::util {

inline double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace choreo::util
