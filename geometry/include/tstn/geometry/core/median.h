// The median of a sample: the middle value, or the mean of the two middle values of an even count.
// Benchmarks and the evaluation protocol's time row report it.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace tstn::geometry {

// NaN for an empty sample.
inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const std::size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h), v.end());
  if (v.size() % 2) return v[h];
  const double upper = v[h];
  return 0.5 * (*std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h)) + upper);
}

}  // namespace tstn::geometry
