// guidefield — tests of Ranks, SpearmanRho and Sparsification against hand-
// computed cases and brute-force references written here.
#include "guidefield/study/rank_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"

namespace gf {
namespace {

// A small deterministic generator (64-bit LCG, top bits), independent of the
// library's random.h.
struct Lcg {
  std::uint64_t state;
  explicit Lcg(std::uint64_t seed) : state(seed) {}
  std::uint32_t Next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>(state >> 33);
  }
  double Uniform() { return static_cast<double>(Next()) / 2147483648.0; }  // [0, 1)
};

// Rank by definition: 1 + (number smaller) + (number equal, excluding self) / 2.
std::vector<double> BruteRanks(const std::vector<double>& v) {
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    int smaller = 0, equal = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (v[k] < v[i]) ++smaller;
      if (v[k] == v[i]) ++equal;
    }
    r[i] = smaller + (equal + 1) / 2.0;
  }
  return r;
}

double BrutePearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sa += a[i];
    sb += b[i];
    saa += a[i] * a[i];
    sbb += b[i] * b[i];
    sab += a[i] * b[i];
  }
  return (n * sab - sa * sb) / std::sqrt((n * saa - sa * sa) * (n * sbb - sb * sb));
}

TEST(RankStatistics, RanksAverageTies) {
  EXPECT_EQ(Ranks({10, 20, 20, 5}), (std::vector<double>{2, 3.5, 3.5, 1}));
  // 1 → 1, 2 → 2, the three 3s share ranks 3, 4, 5 → 4.
  EXPECT_EQ(Ranks({3, 1, 3, 3, 2}), (std::vector<double>{4, 1, 4, 4, 2}));
  EXPECT_EQ(Ranks({7, 7, 7}), (std::vector<double>{2, 2, 2}));
  EXPECT_EQ(Ranks({42}), (std::vector<double>{1}));
  EXPECT_TRUE(Ranks({}).empty());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Ranks({inf, -inf, 0.0}), (std::vector<double>{3, 1, 2}));
}

TEST(RankStatistics, RanksMatchTheDefinitionOnRandomValuesWithTies) {
  Lcg rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> v(1 + rng.Next() % 40);
    for (double& x : v) x = static_cast<double>(rng.Next() % 6);  // many ties
    EXPECT_EQ(Ranks(v), BruteRanks(v));
  }
}

TEST(RankStatistics, RanksRejectNaN) {
  EXPECT_THROW(Ranks({1.0, std::nan(""), 2.0}), InputError);
}

TEST(RankStatistics, SpearmanIsOneForMonotoneAndMinusOneForReversed) {
  const std::vector<double> x = {0.3, -2.0, 5.0, 1.0, 4.0};
  std::vector<double> increasing, decreasing;
  for (double v : x) {
    increasing.push_back(std::exp(v));  // non-linear but strictly increasing
    decreasing.push_back(-v * v * v);
  }
  ASSERT_TRUE(SpearmanRho(x, increasing).has_value());
  EXPECT_DOUBLE_EQ(*SpearmanRho(x, increasing), 1.0);
  ASSERT_TRUE(SpearmanRho(x, decreasing).has_value());
  EXPECT_DOUBLE_EQ(*SpearmanRho(x, decreasing), -1.0);
}

TEST(RankStatistics, SpearmanHandComputedCases) {
  // No ties: ρ = 1 − 6 Σd² / (n (n² − 1)); d = {−1, 1, −1, 1, 0}, Σd² = 4,
  // ρ = 1 − 24 / 120 = 0.8.
  EXPECT_NEAR(*SpearmanRho({1, 2, 3, 4, 5}, {2, 1, 4, 3, 5}), 0.8, 1e-15);
  // Ties: ranks x = {1, 2.5, 2.5, 4}, y = {1, 3, 2, 4}, both mean 2.5;
  // Σ dx dy = 2.25 + 0 + 0 + 2.25 = 4.5, Σ dx² = 4.5, Σ dy² = 5,
  // ρ = 4.5 / sqrt(4.5 · 5) = sqrt(0.9).
  EXPECT_NEAR(*SpearmanRho({1, 2, 2, 3}, {1, 3, 2, 4}), std::sqrt(0.9), 1e-15);
}

TEST(RankStatistics, SpearmanMatchesBrutePearsonOfRanks) {
  Lcg rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 3 + rng.Next() % 30;
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = static_cast<double>(rng.Next() % 8);
      y[i] = x[i] + static_cast<double>(rng.Next() % 5);  // correlated, with ties
    }
    const std::vector<double> rx = BruteRanks(x), ry = BruteRanks(y);
    if (std::all_of(x.begin(), x.end(), [&](double v) { return v == x[0]; }) ||
        std::all_of(y.begin(), y.end(), [&](double v) { return v == y[0]; })) {
      EXPECT_FALSE(SpearmanRho(x, y).has_value());
      continue;
    }
    ASSERT_TRUE(SpearmanRho(x, y).has_value());
    EXPECT_NEAR(*SpearmanRho(x, y), BrutePearson(rx, ry), 1e-12);
  }
}

TEST(RankStatistics, SpearmanUndefinedCases) {
  EXPECT_FALSE(SpearmanRho({}, {}).has_value());
  EXPECT_FALSE(SpearmanRho({1.0}, {2.0}).has_value());
  EXPECT_FALSE(SpearmanRho({3, 3, 3}, {1, 2, 3}).has_value());
  EXPECT_FALSE(SpearmanRho({1, 2, 3}, {5, 5, 5}).has_value());
  EXPECT_THROW(SpearmanRho({1, 2, 3}, {1, 2}), InputError);
  EXPECT_THROW(SpearmanRho({1, std::nan("")}, {1, 2}), InputError);
}

TEST(RankStatistics, SparsificationOfThePerfectPredictorIsTheOracle) {
  const std::vector<double> error = {0.5, 2.0, 0.1, 2.0, 3.0, 0.0, 1.5};
  const SparsificationCurve c = Sparsification(error, error, 5);
  EXPECT_EQ(c.predicted, c.oracle);
  EXPECT_EQ(c.ause, 0.0);
  ASSERT_EQ(c.predicted.size(), 5u);
  EXPECT_DOUBLE_EQ(c.predicted[0], 1.0);
}

TEST(RankStatistics, SparsificationOfAReversedPredictorByHand) {
  // error {1, 2, 3, 4}, mean 2.5; steps 4 → removed m = 0, 1, 2, 3.
  // Predicted removes errors 1, 2, 3 in turn: kept means 2.5, 3, 3.5, 4 →
  // {1, 1.2, 1.4, 1.6}. Oracle removes 4, 3, 2: 2.5, 2, 1.5, 1 →
  // {1, 0.8, 0.6, 0.4}. Difference {0, 0.4, 0.8, 1.2}; trapezoids of width
  // 0.25: 0.25 · (0.2 + 0.6 + 1.0) = 0.45.
  const SparsificationCurve c = Sparsification({4, 3, 2, 1}, {1, 2, 3, 4}, 4);
  const std::vector<double> fraction = {0, 0.25, 0.5, 0.75}, predicted = {1, 1.2, 1.4, 1.6},
                            oracle = {1, 0.8, 0.6, 0.4};
  ASSERT_EQ(c.fraction_removed.size(), 4u);
  ASSERT_EQ(c.predicted.size(), 4u);
  ASSERT_EQ(c.oracle.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(c.fraction_removed[k], fraction[k]);
    EXPECT_NEAR(c.predicted[k], predicted[k], 1e-12);
    EXPECT_NEAR(c.oracle[k], oracle[k], 1e-12);
  }
  EXPECT_NEAR(c.ause, 0.45, 1e-12);
}

TEST(RankStatistics, SparsificationBreaksPredictorTiesByRemovingTheLargerIndexFirst) {
  // A constant predictor removes index 3, 2, 1 in turn.
  EXPECT_NEAR(Sparsification({0, 0, 0, 0}, {4, 3, 2, 1}, 4).ause, 0.45, 1e-12);  // reversed, as above
  EXPECT_EQ(Sparsification({0, 0, 0, 0}, {1, 2, 3, 4}, 4).ause, 0.0);  // the oracle's order
}

TEST(RankStatistics, SparsificationRoundsHalfUpAndAlwaysKeepsOneSample) {
  // n = 2, steps = 4: m = round(0, 0.5, 1, 1.5) = 0, 1, 1, 2 → capped at 1.
  // error {1, 3}, mean 2; the predictor removes error 1 first:
  // predicted {1, 1.5, 1.5, 1.5}, oracle {1, 0.5, 0.5, 0.5};
  // ause = 0.25 · (0.5 + 1 + 1) = 0.625.
  const SparsificationCurve c = Sparsification({1, 0}, {1, 3}, 4);
  EXPECT_EQ(c.predicted, (std::vector<double>{1, 1.5, 1.5, 1.5}));
  EXPECT_EQ(c.oracle, (std::vector<double>{1, 0.5, 0.5, 0.5}));
  EXPECT_NEAR(c.ause, 0.625, 1e-15);
  // One sample: nothing can be removed; every value is 1.
  const SparsificationCurve one = Sparsification({5}, {2}, 20);
  EXPECT_EQ(one.predicted, std::vector<double>(20, 1.0));
  EXPECT_EQ(one.oracle, std::vector<double>(20, 1.0));
  EXPECT_EQ(one.ause, 0.0);
}

TEST(RankStatistics, SparsificationMatchesABruteForceReference) {
  Lcg rng(3);
  const std::size_t n = 37;
  const int steps = 10;
  // A predictor with distinct values (a shuffled 0 .. n − 1) and noisy errors.
  std::vector<double> predictor(n), error(n);
  for (std::size_t i = 0; i < n; ++i) predictor[i] = static_cast<double>(i);
  for (std::size_t i = n - 1; i > 0; --i) std::swap(predictor[i], predictor[rng.Next() % (i + 1)]);
  for (std::size_t i = 0; i < n; ++i) error[i] = 0.1 * predictor[i] + 3.0 * rng.Uniform();
  double mean = 0.0;
  for (double e : error) mean += e / n;

  const SparsificationCurve c = Sparsification(predictor, error, steps);
  ASSERT_EQ(c.predicted.size(), static_cast<std::size_t>(steps));
  double ause = 0.0;
  for (int k = 0; k < steps; ++k) {
    const std::size_t m = std::min<std::size_t>(static_cast<std::size_t>(std::round(k * double(n) / steps)), n - 1);
    const std::size_t keep = n - m;
    // Predicted: keep the samples whose predictor is among the `keep` smallest,
    // i.e. below `keep` (the predictor is a permutation of 0 .. n − 1).
    double kept = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (predictor[i] < static_cast<double>(keep)) kept += error[i];
    EXPECT_NEAR(c.predicted[k], kept / keep / mean, 1e-12) << "k = " << k;
    // Oracle: the `keep` smallest errors.
    std::vector<double> sorted = error;
    std::sort(sorted.begin(), sorted.end());
    double best = 0.0;
    for (std::size_t i = 0; i < keep; ++i) best += sorted[i];
    EXPECT_NEAR(c.oracle[k], best / keep / mean, 1e-12) << "k = " << k;
    EXPECT_LE(c.oracle[k], c.predicted[k] + 1e-12);
    if (k > 0) {
      EXPECT_LE(c.oracle[k], c.oracle[k - 1] + 1e-12) << "oracle increased at k = " << k;
      const double d0 = c.predicted[k - 1] - c.oracle[k - 1], d1 = c.predicted[k] - c.oracle[k];
      ause += 0.5 * (d0 + d1) / steps;
    }
  }
  EXPECT_NEAR(c.ause, ause, 1e-12);
  EXPECT_GT(c.ause, 0.0);
}

TEST(RankStatistics, SparsificationIsScaleFreeAndZeroForZeroError) {
  const std::vector<double> predictor = {0.2, 0.9, 0.4, 0.1, 0.7, 0.3};
  const std::vector<double> error = {1.0, 0.5, 2.0, 0.25, 1.5, 3.0};
  std::vector<double> scaled_error, warped_predictor;
  for (double e : error) scaled_error.push_back(1e3 * e);
  for (double p : predictor) warped_predictor.push_back(std::exp(5.0 * p));  // same order
  const SparsificationCurve a = Sparsification(predictor, error, 6);
  const SparsificationCurve b = Sparsification(warped_predictor, scaled_error, 6);
  for (std::size_t k = 0; k < a.predicted.size(); ++k) {
    EXPECT_NEAR(a.predicted[k], b.predicted[k], 1e-12);
    EXPECT_NEAR(a.oracle[k], b.oracle[k], 1e-12);
  }
  EXPECT_NEAR(a.ause, b.ause, 1e-12);

  const SparsificationCurve zero = Sparsification(predictor, std::vector<double>(6, 0.0), 6);
  EXPECT_EQ(zero.predicted, std::vector<double>(6, 0.0));
  EXPECT_EQ(zero.oracle, std::vector<double>(6, 0.0));
  EXPECT_EQ(zero.ause, 0.0);
}

TEST(RankStatistics, SparsificationRejectsBadInput) {
  EXPECT_THROW(Sparsification({1, 2}, {1, 2, 3}), InputError);
  EXPECT_THROW(Sparsification({}, {}), InputError);
  EXPECT_THROW(Sparsification({1, 2}, {1, 2}, 1), InputError);
  EXPECT_THROW(Sparsification({1, std::nan("")}, {1, 2}), InputError);
  EXPECT_THROW(Sparsification({1, 2}, {1, -0.5}), InputError);
  EXPECT_THROW(Sparsification({1, 2}, {1, std::numeric_limits<double>::infinity()}), InputError);
}

}  // namespace
}  // namespace gf
