// guidefield — rank statistics: ranks, Spearman's ρ, sparsification / AUSE.
//
// Everything here is a pure function of its inputs; orders are made total
// (ties broken by index) so that results do not depend on the sort
// implementation.
#include "guidefield/study/rank_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <string>

#include "guidefield/core/error.h"
#include "internal/check.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

void RequireNoNaN(const std::vector<double>& values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) {
      throw InputError(std::string(what) + ": value " + std::to_string(i) + " is NaN");
    }
  }
}

// Indices of `key` from the one removed first to the one removed last:
// largest key first, among equal keys the larger index first.
std::vector<std::size_t> RemovalOrder(const std::vector<double>& key) {
  std::vector<std::size_t> order(key.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&key](std::size_t a, std::size_t b) {
    return key[a] > key[b] || (key[a] == key[b] && a > b);
  });
  return order;
}

// Mean of the kept samples relative to the mean of all, for each number
// removed in `removed`, removing in `order`. `error` is scaled to max 1 and
// `total` is its sum (> 0).
std::vector<double> RelativeCurve(const std::vector<double>& error, const std::vector<std::size_t>& order,
                                  const std::vector<std::size_t>& removed, double total) {
  const std::size_t n = error.size();
  // kept_sum[m]: sum of the errors left after removing order[0 .. m − 1],
  // summed from the last removed towards the first (no cancellation).
  std::vector<double> kept_sum(n + 1, 0.0);
  for (std::size_t m = n; m-- > 0;) kept_sum[m] = kept_sum[m + 1] + error[order[m]];
  std::vector<double> curve;
  curve.reserve(removed.size());
  for (std::size_t m : removed) {
    GF_CHECK_LT(m, n);
    // (kept_sum / (n − m)) / (total / n), ordered so nothing can overflow:
    // kept_sum ≤ total.
    curve.push_back(kept_sum[m] / total * (static_cast<double>(n) / static_cast<double>(n - m)));
  }
  return curve;
}

}  // namespace

std::vector<double> Ranks(const std::vector<double>& values) {
  RequireNoNaN(values, "Ranks");
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&values](std::size_t a, std::size_t b) {
    return values[a] < values[b] || (values[a] == values[b] && a < b);
  });
  std::vector<double> ranks(n, 0.0);
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin + 1;
    while (end < n && values[order[end]] == values[order[begin]]) ++end;
    // Positions begin .. end − 1 hold 1-based ranks begin + 1 .. end.
    const double rank = 0.5 * (static_cast<double>(begin + 1) + static_cast<double>(end));
    for (std::size_t p = begin; p < end; ++p) ranks[order[p]] = rank;
    begin = end;
  }
  return ranks;
}

std::optional<double> SpearmanRho(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) {
    throw InputError("SpearmanRho: x has " + std::to_string(x.size()) + " values but y has " +
                     std::to_string(y.size()));
  }
  const std::vector<double> rx = Ranks(x), ry = Ranks(y);
  const std::size_t n = rx.size();
  if (n < 2) return std::nullopt;
  // Both rank vectors have mean (n + 1) / 2 exactly (they sum to n (n + 1) / 2).
  const double mean = 0.5 * (static_cast<double>(n) + 1.0);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = rx[i] - mean, dy = ry[i] - mean;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  // Ranks are multiples of 1/2, so the deviations and their squares are
  // exact: a sum of squares is 0 exactly when every rank is the same.
  if (sxx == 0.0 || syy == 0.0) return std::nullopt;
  const double rho = sxy / std::sqrt(sxx * syy);
  return std::clamp(rho, -1.0, 1.0);
}

SparsificationCurve Sparsification(const std::vector<double>& predictor, const std::vector<double>& error,
                                   int steps) {
  if (predictor.size() != error.size()) {
    throw InputError("Sparsification: predictor has " + std::to_string(predictor.size()) +
                     " values but error has " + std::to_string(error.size()));
  }
  if (error.empty()) throw InputError("Sparsification: no samples");
  if (steps < 2) throw InputError("Sparsification: steps is " + std::to_string(steps) + ", must be at least 2");
  RequireNoNaN(predictor, "Sparsification: predictor");
  double max_error = 0.0;
  for (std::size_t i = 0; i < error.size(); ++i) {
    if (!std::isfinite(error[i]) || error[i] < 0.0) {
      throw InputError("Sparsification: error " + std::to_string(i) + " is " + StringPrintf("%g", error[i]) +
                       ", must be finite and non-negative");
    }
    max_error = std::max(max_error, error[i]);
  }

  const std::size_t n = error.size();
  const auto steps_u = static_cast<std::uint64_t>(steps);
  SparsificationCurve curve;
  std::vector<std::size_t> removed;
  for (std::uint64_t k = 0; k < steps_u; ++k) {
    curve.fraction_removed.push_back(static_cast<double>(k) / static_cast<double>(steps));
    // round(k · n / steps), half up, in integers.
    const std::uint64_t m = (2 * k * static_cast<std::uint64_t>(n) + steps_u) / (2 * steps_u);
    removed.push_back(static_cast<std::size_t>(std::min<std::uint64_t>(m, n - 1)));
  }

  if (max_error == 0.0) {
    curve.predicted.assign(removed.size(), 0.0);
    curve.oracle.assign(removed.size(), 0.0);
    curve.ause = 0.0;
    return curve;
  }
  // Scaled to max 1 so no sum can overflow; the curves are scale-free.
  std::vector<double> scaled(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    scaled[i] = error[i] / max_error;
    total += scaled[i];
  }
  GF_CHECK(total > 0.0);
  curve.predicted = RelativeCurve(scaled, RemovalOrder(predictor), removed, total);
  curve.oracle = RelativeCurve(scaled, RemovalOrder(error), removed, total);

  const double h = 1.0 / static_cast<double>(steps);
  double area = 0.0;
  for (std::size_t k = 0; k + 1 < removed.size(); ++k) {
    const double d0 = curve.predicted[k] - curve.oracle[k];
    const double d1 = curve.predicted[k + 1] - curve.oracle[k + 1];
    area += 0.5 * (d0 + d1) * h;
  }
  curve.ause = area;
  return curve;
}

}  // namespace gf
