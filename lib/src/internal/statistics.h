// Internal: order statistics of a sample, one implementation for the library.
#pragma once

#include <vector>

namespace gf::stats {

// The median (the mean of the two middle values for an even count);
// `if_empty` for an empty sample.
double Median(std::vector<double> values, double if_empty);

// The nearest-rank p-quantile, p in (0, 1]: the ⌈p·n⌉-th smallest value;
// `if_empty` for an empty sample.
double Percentile(std::vector<double> values, double p, double if_empty);

}  // namespace gf::stats
