#include "internal/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace gf::stats {

double Median(std::vector<double> values, double if_empty) {
  if (values.empty()) return if_empty;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid)));
}

double Percentile(std::vector<double> values, double p, double if_empty) {
  if (values.empty()) return if_empty;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p * static_cast<double>(values.size()));
  const std::size_t index = std::min(values.size() - 1, static_cast<std::size_t>(std::max(rank, 1.0)) - 1);
  return values[index];
}

}  // namespace gf::stats
