#include "guidefield/sources/cache.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include "guidefield/core/error.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/store/fingerprint.h"
#include "internal/hash.h"
#include "test_util.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The embedding's radius, from its definition in cache.h.
const double kR = 180.0 / (kPi * kPoseMetricDegreesPerMetre);
double Radians(double degrees) { return degrees * kPi / 180.0; }


// A field given by a formula that counts its evaluations (thread-safe).
struct CountingField {
  static double Phi(const Pose& p) { return 1.0 + 0.5 * p.x_m - 0.25 * p.y_m + 0.01 * WrapDegrees(p.theta_deg); }
  std::atomic<int> calls{0};
  FormulaField field{"counting",
                      [this](const Pose& p) {
                        ++calls;
                        return Phi(p);
                      },
                      [](const Pose&) { return PoseGradient{}; }};
};

CacheOptions Tolerance(double metres) {
  CacheOptions options;
  options.tolerance_m = metres;
  return options;
}

// Runs `f`, expects a gf::InputError starting with `prefix`, returns its message.
template <typename F>
std::string InputErrorMessage(const std::string& prefix, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message does not start with " << prefix << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected gf::InputError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected gf::InputError, nothing was thrown";
  return "";
}

// ---- the embedding ------------------------------------------------------------

TEST(Embed, ThreeFiftyNineAndOneDegreeAreNeighbours) {
  float a[4], b[4];
  EmbedPose(Pose{1.0, 2.0, 359.0}, a);
  EmbedPose(Pose{1.0, 2.0, 1.0}, b);
  double d2 = 0.0;
  for (int i = 0; i < 4; ++i) d2 += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  // Two points 2° apart on a circle of radius R: chord 2R·sin(1°).
  const double expected = 2.0 * kR * std::sin(Radians(1.0));
  EXPECT_NEAR(std::sqrt(d2), expected, 1e-6);
  EXPECT_NEAR(expected, 0.02, 1e-5);  // ≈ 2° at 100°/m
  // The components, by the formula.
  EXPECT_FLOAT_EQ(a[0], 1.0f);
  EXPECT_FLOAT_EQ(a[1], 2.0f);
  EXPECT_NEAR(a[2], kR * std::cos(Radians(359.0)), 1e-6);
  EXPECT_NEAR(a[3], kR * std::sin(Radians(359.0)), 1e-6);
}

TEST(Embed, ThetaIsWrapped) {
  float a[4], b[4], c[4], d[4];
  EmbedPose(Pose{0.0, 0.0, -1.0}, a);
  EmbedPose(Pose{0.0, 0.0, 359.0}, b);
  EmbedPose(Pose{0.0, 0.0, 721.0}, c);
  EmbedPose(Pose{0.0, 0.0, 1.0}, d);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(a[i], b[i], 1e-6);
    EXPECT_NEAR(c[i], d[i], 1e-6);
  }
  EmbedPose(Pose{0.0, 0.0, 90.0}, a);
  EXPECT_NEAR(a[2], 0.0, 1e-6);
  EXPECT_NEAR(a[3], kR, 1e-6);
}

TEST(Embed, DistanceAlongOneAxis) {
  EXPECT_NEAR(EmbeddedDistance(Pose{1.0, 2.0, 123.0}, Pose{1.3, 2.0, 123.0}), 0.3, 1e-12);
  EXPECT_NEAR(EmbeddedDistance(Pose{1.0, 2.0, 123.0}, Pose{1.0, 1.7, 123.0}), 0.3, 1e-12);
  // Only θ, by 0.5°: chord 2R·sin(0.25°), ≈ 0.005 m.
  EXPECT_NEAR(EmbeddedDistance(Pose{1.0, 2.0, 10.0}, Pose{1.0, 2.0, 10.5}), 2.0 * kR * std::sin(Radians(0.25)),
              1e-12);
  // Both: Pythagoras in the embedding.
  const double chord = 2.0 * kR * std::sin(Radians(1.0));
  EXPECT_NEAR(EmbeddedDistance(Pose{0.0, 0.0, 359.0}, Pose{0.3, 0.4, 1.0}), std::sqrt(0.25 + chord * chord),
              1e-12);
  EXPECT_NEAR(EmbeddedDistance(Pose{5.0, 5.0, 10.0}, Pose{5.0, 5.0, 370.0}), 0.0, 1e-12);
  // Opposite headings: the diameter.
  EXPECT_NEAR(EmbeddedDistance(Pose{0.0, 0.0, 0.0}, Pose{0.0, 0.0, 180.0}), 2.0 * kR, 1e-12);
}

// ---- options ------------------------------------------------------------------

TEST(CacheOptions, ValidateRejectsNegativeAndNonFinite) {
  Tolerance(0.0).Validate("ctx");
  Tolerance(0.005).Validate("ctx");
  for (double bad : {-1e-9, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const std::string message = InputErrorMessage("ctx: ", [&] { Tolerance(bad).Validate("ctx"); });
    EXPECT_CONTAINS(message, "tolerance_m");
  }
  CountingField base;
  EXPECT_THROW(CachedField(base.field, 1, Tolerance(-1.0)), InputError);
}

// ---- Value ----------------------------------------------------------------------

TEST(Cache, FirstValueEvaluatesTheSamePoseAgainHits) {
  CountingField base;
  CachedField cache(base.field, 7, Tolerance(0.005));
  EXPECT_EQ(cache.Name(), "cached");
  EXPECT_EQ(cache.Fingerprint(), 7u);
  EXPECT_EQ(cache.Size(), 0u);
  const Pose p{1.0, 2.0, 30.0};

  const FieldValue first = cache.Value(p);
  EXPECT_EQ(base.calls.load(), 1);
  EXPECT_EQ(first.cost.evaluations, 1u);
  EXPECT_EQ(first.cost.cache_hits, 0u);
  EXPECT_EQ(first.phi, CountingField::Phi(p));
  EXPECT_EQ(cache.Size(), 1u);

  const FieldValue again = cache.Value(p);
  EXPECT_EQ(base.calls.load(), 1);
  EXPECT_EQ(again.cost.evaluations, 0u);
  EXPECT_EQ(again.cost.cache_hits, 1u);
  EXPECT_EQ(again.phi, first.phi);
  EXPECT_EQ(again.confidence, Confidence::kExact);  // distance 0
  EXPECT_EQ(cache.Size(), 1u);
}

TEST(Cache, HitWithinToleranceMissBeyond) {
  CountingField base;
  CachedField cache(base.field, 7, Tolerance(0.005));
  const Pose p{1.0, 2.0, 30.0};
  cache.Value(p);

  const Pose near{1.004, 2.0, 30.0};  // 0.004 m away
  ASSERT_NEAR(EmbeddedDistance(p, near), 0.004, 1e-12);
  ASSERT_NE(CountingField::Phi(near), CountingField::Phi(p));
  const FieldValue hit = cache.Value(near);
  EXPECT_EQ(base.calls.load(), 1);
  EXPECT_EQ(hit.cost.cache_hits, 1u);
  EXPECT_EQ(hit.cost.evaluations, 0u);
  EXPECT_EQ(hit.phi, CountingField::Phi(p));  // the stored value, reused
  EXPECT_EQ(hit.confidence, Confidence::kHigh);

  const Pose far{1.006, 2.0, 30.0};  // 0.006 m away
  const FieldValue miss = cache.Value(far);
  EXPECT_EQ(base.calls.load(), 2);
  EXPECT_EQ(miss.cost.evaluations, 1u);
  EXPECT_EQ(miss.cost.cache_hits, 0u);
  EXPECT_EQ(miss.phi, CountingField::Phi(far));
  EXPECT_EQ(cache.Size(), 2u);

  // Turning: 0.4° is a chord of 2R·sin(0.2°) < 0.005 m, 0.7° one of 2R·sin(0.35°) > 0.005 m.
  ASSERT_LT(2.0 * kR * std::sin(Radians(0.2)), 0.005);
  ASSERT_GT(2.0 * kR * std::sin(Radians(0.35)), 0.005);
  const Pose q{3.0, 3.0, 100.0};
  cache.Value(q);
  EXPECT_EQ(base.calls.load(), 3);
  EXPECT_EQ(cache.Value(Pose{3.0, 3.0, 100.4}).phi, CountingField::Phi(q));
  EXPECT_EQ(base.calls.load(), 3);
  cache.Value(Pose{3.0, 3.0, 100.7});
  EXPECT_EQ(base.calls.load(), 4);
}

TEST(Cache, ThetaWrapsAcrossZero) {
  CountingField base;
  CachedField cache(base.field, 7, Tolerance(0.005));
  const Pose stored{0.5, 0.5, 0.1};
  cache.Value(stored);
  const Pose query{0.5, 0.5, 359.9};
  // 0.2° apart across 0/360: a chord of 2R·sin(0.1°) ≈ 0.002 m.
  const double expected = 2.0 * kR * std::sin(Radians(0.1));
  ASSERT_LT(expected, 0.005);
  EXPECT_NEAR(EmbeddedDistance(stored, query), expected, 1e-12);
  ASSERT_NE(CountingField::Phi(query), CountingField::Phi(stored));
  const FieldValue hit = cache.Value(query);
  EXPECT_EQ(base.calls.load(), 1);
  EXPECT_EQ(hit.cost.cache_hits, 1u);
  EXPECT_EQ(hit.phi, CountingField::Phi(stored));
  // One turn more or less is the same pose.
  EXPECT_EQ(cache.Value(Pose{0.5, 0.5, 360.1}).cost.cache_hits, 1u);
  EXPECT_EQ(cache.Value(Pose{0.5, 0.5, -359.9}).cost.cache_hits, 1u);
  EXPECT_EQ(base.calls.load(), 1);
}

TEST(Cache, SamplesAreWrappedAndInInsertionOrder) {
  CountingField base;
  CachedField cache(base.field, 7);
  cache.Insert(Pose{1.0, 1.0, -10.0}, 3.0);
  cache.Insert(Pose{2.0, 1.0, 725.0}, 1.0);
  cache.Value(Pose{0.0, 0.0, 360.0});
  cache.Insert(Pose{0.5, 1.5, 90.0}, 2.0);
  const auto samples = cache.Samples();
  ASSERT_EQ(samples.size(), 4u);
  EXPECT_EQ(samples[0].pose.theta_deg, 350.0);
  EXPECT_EQ(samples[0].phi, 3.0);
  EXPECT_EQ(samples[1].pose.x_m, 2.0);
  EXPECT_EQ(samples[1].pose.theta_deg, 5.0);
  EXPECT_EQ(samples[2].pose.theta_deg, 0.0);
  EXPECT_EQ(samples[2].phi, CountingField::Phi(Pose{0.0, 0.0, 0.0}));
  EXPECT_EQ(samples[3].pose.y_m, 1.5);
  EXPECT_EQ(samples[3].phi, 2.0);
  // Inserted values are reused like computed ones.
  EXPECT_EQ(cache.Value(Pose{1.0, 1.0, 350.0}).phi, 3.0);
  EXPECT_EQ(base.calls.load(), 1);
}

TEST(Cache, ZeroToleranceReusesOnlyTheSamePose) {
  CountingField base;
  CachedField cache(base.field, 7, Tolerance(0.0));
  cache.Value(Pose{1.0, 1.0, 45.0});
  cache.Value(Pose{1.0, 1.0, 45.0});
  EXPECT_EQ(base.calls.load(), 1);
  cache.Value(Pose{1.0 + 1e-9, 1.0, 45.0});
  EXPECT_EQ(base.calls.load(), 2);
}

TEST(Cache, NonFiniteValuesAreNotStored) {
  std::atomic<int> calls{0};
  FormulaField nan_field(
      "nan",
      [&](const Pose&) {
        ++calls;
        return std::nan("");
      },
      [](const Pose&) { return PoseGradient{}; });
  CachedField cache(nan_field, 7);
  EXPECT_TRUE(std::isnan(cache.Value(Pose{1.0, 1.0, 0.0}).phi));
  EXPECT_TRUE(std::isnan(cache.Value(Pose{1.0, 1.0, 0.0}).phi));
  EXPECT_EQ(calls.load(), 2);
  EXPECT_EQ(cache.Size(), 0u);
  // A pose that is not finite goes to the base and is not stored either.
  CountingField base;
  CachedField other(base.field, 7);
  other.Value(Pose{std::nan(""), 0.0, 0.0});
  EXPECT_EQ(base.calls.load(), 1);
  EXPECT_EQ(other.Size(), 0u);
  EXPECT_TRUE(other.Nearest(Pose{std::nan(""), 0.0, 0.0}, 3).empty());
}

TEST(CacheDeathTest, InsertingNonFiniteValueIsABug) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  CountingField base;
  CachedField cache(base.field, 7);
  EXPECT_DEATH(cache.Insert(Pose{1.0, 1.0, 0.0}, std::nan("")), "internal check failed");
  EXPECT_DEATH(cache.Insert(Pose{1.0, 1.0, 0.0}, std::numeric_limits<double>::infinity()),
               "internal check failed");
}

// ---- Nearest ------------------------------------------------------------------

// Brute force: every sample ordered by (embedded distance, insertion index).
std::vector<std::size_t> BruteForceOrder(const std::vector<CachedSample>& samples, const Pose& query) {
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < samples.size(); ++i) order.push_back({EmbeddedDistance(query, samples[i].pose), i});
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> indices;
  for (const auto& entry : order) indices.push_back(entry.second);
  return indices;
}

// Checks cache.Nearest(query, k) against brute force, for several k.
void ExpectNearestExact(const CachedField& cache, const Pose& query) {
  const auto samples = cache.Samples();
  const auto order = BruteForceOrder(samples, query);
  for (std::size_t k : {std::size_t{1}, std::size_t{2}, std::size_t{5}, std::size_t{10}, std::size_t{40}}) {
    const auto nearest = cache.Nearest(query, k);
    ASSERT_EQ(nearest.size(), std::min(k, samples.size()));
    for (std::size_t j = 0; j < nearest.size(); ++j) {
      const CachedSample& expected = samples[order[j]];
      EXPECT_EQ(nearest[j].phi, expected.phi) << "k " << k << " rank " << j << " query (" << query.x_m << ", "
                                              << query.y_m << ", " << query.theta_deg << ")";
      EXPECT_EQ(nearest[j].pose.x_m, expected.pose.x_m);
      EXPECT_EQ(nearest[j].pose.y_m, expected.pose.y_m);
      EXPECT_EQ(nearest[j].pose.theta_deg, expected.pose.theta_deg);
    }
  }
}

// 2,000 random poses, θ drawn from [−360°, 720°) so that wrapping is used,
// each with its insertion index as its value (a label).
void FillRandom(const CachedField& cache, std::size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(0.0, 4.0), theta(-360.0, 720.0);
  for (std::size_t i = 0; i < count; ++i) {
    const Pose p{xy(rng), xy(rng), theta(rng)};
    cache.Insert(p, static_cast<double>(cache.Size()));
  }
}

TEST(CacheNearest, MatchesBruteForce) {
  CountingField base;
  CachedField cache(base.field, 7);
  FillRandom(cache, 2000, 12345);
  ASSERT_EQ(cache.Size(), 2000u);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> xy(-0.5, 4.5), theta(0.0, 360.0);
  for (int q = 0; q < 200; ++q) ExpectNearestExact(cache, Pose{xy(rng), xy(rng), theta(rng)});
  // A stored pose is its own nearest neighbour.
  const CachedSample s = cache.Samples()[777];
  EXPECT_EQ(cache.Nearest(s.pose, 1)[0].phi, 777.0);
  // Far outside the samples.
  ExpectNearestExact(cache, Pose{100.0, -50.0, 10.0});
  // Asking for more than there are: all of them, nearest first.
  const auto all = cache.Nearest(Pose{2.0, 2.0, 0.0}, 5000);
  ASSERT_EQ(all.size(), 2000u);
  for (std::size_t j = 1; j < all.size(); ++j) {
    EXPECT_LE(EmbeddedDistance(Pose{2.0, 2.0, 0.0}, all[j - 1].pose),
              EmbeddedDistance(Pose{2.0, 2.0, 0.0}, all[j].pose));
  }
}

TEST(CacheNearest, AcrossThetaZero) {
  CountingField base;
  CachedField cache(base.field, 7);
  FillRandom(cache, 2000, 4242);
  // A cluster around (2, 2) with headings on both sides of 0/360.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01), heading(-2.0, 2.0);
  for (int i = 0; i < 40; ++i) {
    cache.Insert(Pose{2.0 + jitter(rng), 2.0 + jitter(rng), heading(rng)}, static_cast<double>(cache.Size()));
  }
  for (double theta : {359.5, 1.0}) ExpectNearestExact(cache, Pose{2.0, 2.0, theta});
  // Right at 0/360 the ten nearest of the cluster lie on both sides.
  for (double theta : {0.0, 0.05, 359.95}) {
    const Pose query{2.0, 2.0, theta};
    ExpectNearestExact(cache, query);
    const auto nearest = cache.Nearest(query, 10);
    ASSERT_EQ(nearest.size(), 10u);
    bool below = false, above = false;
    for (const CachedSample& s : nearest) {
      below = below || s.pose.theta_deg < 10.0;
      above = above || s.pose.theta_deg > 350.0;
    }
    EXPECT_TRUE(below && above) << "theta " << theta;
  }
}

TEST(CacheNearest, EmptyCacheAndZeroK) {
  CountingField base;
  CachedField cache(base.field, 7);
  EXPECT_TRUE(cache.Nearest(Pose{0.0, 0.0, 0.0}, 5).empty());
  cache.Insert(Pose{1.0, 1.0, 1.0}, 1.0);
  EXPECT_TRUE(cache.Nearest(Pose{0.0, 0.0, 0.0}, 0).empty());
  ASSERT_EQ(cache.Nearest(Pose{0.0, 0.0, 0.0}, 5).size(), 1u);
}

TEST(CacheNearest, EqualDistancesGoToTheOlderSampleAlsoWithDenormalsAsZero) {
  // A thread that has cast rays runs with flush-to-zero and
  // denormals-are-zero (Embree asks for them): the tie-break must not rely
  // on a subnormal distance. This failed whenever a ray test ran first.
  const unsigned saved = _mm_getcsr();
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  CountingField base;
  CachedField cache(base.field, 7);
  for (int i = 0; i < 300; ++i) cache.Insert(Pose{1.0, 1.0, 10.0}, i);
  const auto nearest = cache.Nearest(Pose{1.0, 1.0, 10.0}, 5);
  _mm_setcsr(saved);
  ASSERT_EQ(nearest.size(), 5u);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(nearest[j].phi, j);
}

TEST(CacheNearest, EqualDistancesGoToTheOlderSample) {
  CountingField base;
  CachedField cache(base.field, 7);
  // The same pose many times (more than one buffer's worth), labelled.
  for (int i = 0; i < 300; ++i) cache.Insert(Pose{1.0, 1.0, 10.0}, i);
  const auto nearest = cache.Nearest(Pose{1.0, 1.0, 10.0}, 5);
  ASSERT_EQ(nearest.size(), 5u);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(nearest[j].phi, j);
}

// ---- threads ------------------------------------------------------------------

TEST(CacheConcurrency, ValuesAreRightAndEachPoseEvaluatedOnce) {
  CountingField base;
  CachedField cache(base.field, 7, Tolerance(0.005));
  // 300 distinct poses, 0.1 m apart (far beyond the tolerance).
  std::vector<Pose> poses;
  for (int i = 0; i < 300; ++i) poses.push_back(Pose{0.1 * (i % 20), 0.1 * (i / 20), 12.0 * (i % 30)});
  constexpr int kThreads = 4, kCalls = 5000;
  std::atomic<bool> go{false};
  std::atomic<int> wrong{0}, unsorted{0};
  std::atomic<std::size_t> evaluations{0}, hits{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937 rng(1000 + t);
      std::uniform_int_distribution<int> pick(0, static_cast<int>(poses.size()) - 1);
      while (!go) std::this_thread::yield();
      for (int i = 0; i < kCalls; ++i) {
        const Pose& p = poses[pick(rng)];
        const FieldValue v = cache.Value(p);
        if (v.phi != CountingField::Phi(p)) ++wrong;
        evaluations += v.cost.evaluations;
        hits += v.cost.cache_hits;
        if (i % 16 == 0) {  // searches while others insert
          const auto nearest = cache.Nearest(p, 3);
          for (std::size_t j = 1; j < nearest.size(); ++j) {
            if (EmbeddedDistance(p, nearest[j - 1].pose) > EmbeddedDistance(p, nearest[j].pose)) ++unsorted;
          }
          if (nearest.empty() || EmbeddedDistance(p, nearest[0].pose) != 0.0) ++wrong;
        }
      }
    });
  }
  go = true;
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(unsorted.load(), 0);
  EXPECT_EQ(evaluations.load() + hits.load(), std::size_t{kThreads * kCalls});
  EXPECT_EQ(evaluations.load(), static_cast<std::size_t>(base.calls.load()));
  // Every pose is evaluated at least once, and (the brief's bound) at most a
  // race per thread more; this cache waits for a pose another thread is
  // computing, so in fact exactly once.
  EXPECT_LE(base.calls.load(), static_cast<int>(poses.size()) + kThreads);
  EXPECT_EQ(base.calls.load(), static_cast<int>(poses.size()));
  EXPECT_EQ(cache.Size(), poses.size());
}

TEST(CacheConcurrency, ConcurrentInsertsAndSearchesStayExact) {
  CountingField base;
  CachedField cache(base.field, 7);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&cache, t] {
      std::mt19937 rng(77 + t);
      std::uniform_real_distribution<double> xy(0.0, 4.0), theta(0.0, 360.0);
      for (int i = 0; i < 1500; ++i) {
        cache.Insert(Pose{xy(rng), xy(rng), theta(rng)}, t * 10000 + i);
        if (i % 50 == 0) cache.Nearest(Pose{xy(rng), xy(rng), theta(rng)}, 4);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  ASSERT_EQ(cache.Size(), 6000u);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(0.0, 4.0), theta(0.0, 360.0);
  for (int q = 0; q < 30; ++q) ExpectNearestExact(cache, Pose{xy(rng), xy(rng), theta(rng)});
}

// ---- files ----------------------------------------------------------------------

// The container's checksum (internal/hash.h, tested against FNV's published vectors).
std::uint64_t Fnv1a(const std::string& bytes) { return Fnv1a64(bytes.data(), bytes.size()); }

std::uint64_t ReadU64(const std::string& bytes, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}
double ReadF64(const std::string& bytes, std::size_t at) {
  const std::uint64_t bits = ReadU64(bytes, at);
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}
void AppendU64(std::string& bytes, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void AppendF64(std::string& bytes, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  AppendU64(bytes, bits);
}

void ExpectSameSamples(const std::vector<CachedSample>& a, const std::vector<CachedSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.x_m, b[i].pose.x_m) << i;
    EXPECT_EQ(a[i].pose.y_m, b[i].pose.y_m) << i;
    EXPECT_EQ(a[i].pose.theta_deg, b[i].pose.theta_deg) << i;
    EXPECT_EQ(a[i].phi, b[i].phi) << i;
  }
}

TEST(CacheFile, LayoutIsTheDocumentedOne) {
  const std::string dir = test::ScratchDir();
  CountingField base;
  CachedField cache(base.field, 0x0123456789abcdefull, Tolerance(0.0075));
  cache.Insert(Pose{1.5, -2.25, 370.0}, 0.125);
  cache.Insert(Pose{-3.0, 4.0, 90.0}, 7.5);
  const std::string path = dir + "/cache.bin";
  cache.Save(path);
  const std::string bytes = test::ReadFile(path);
  ASSERT_EQ(bytes.size(), 8u + 4 + 8 + 8 + 8 + 2 * 32 + 8);
  EXPECT_EQ(bytes.substr(0, 8), std::string("GFCACHE\0", 8));
  EXPECT_EQ(bytes.substr(8, 4), std::string("\x01\x00\x00\x00", 4));
  EXPECT_EQ(ReadU64(bytes, 12), 0x0123456789abcdefull);
  EXPECT_EQ(static_cast<unsigned char>(bytes[12]), 0xefu);  // little-endian
  EXPECT_EQ(ReadF64(bytes, 20), 0.0075);
  EXPECT_EQ(ReadU64(bytes, 28), 2u);
  const double expected[2][4] = {{1.5, -2.25, 10.0, 0.125}, {-3.0, 4.0, 90.0, 7.5}};
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_EQ(ReadF64(bytes, 36 + 32 * r + 8 * c), expected[r][c]) << r << "," << c;
  }
  EXPECT_EQ(ReadU64(bytes, bytes.size() - 8), Fnv1a(bytes.substr(0, bytes.size() - 8)));
}

TEST(CacheFile, SaveThenLoadGivesTheSameSamples) {
  const std::string dir = test::ScratchDir();
  CountingField base;
  CachedField cache(base.field, 42);
  FillRandom(cache, 700, 31);
  cache.Value(Pose{9.0, 9.0, 9.0});
  const std::string path = dir + "/cache.bin";
  cache.Save(path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  CountingField other_base;
  CachedField loaded(other_base.field, 42);
  loaded.Load(path);
  ExpectSameSamples(loaded.Samples(), cache.Samples());
  // The loaded samples are searched and reused.
  for (int q = 0; q < 20; ++q) ExpectNearestExact(loaded, Pose{0.2 * q, 4.0 - 0.2 * q, 17.0 * q});
  EXPECT_EQ(loaded.Value(Pose{9.0, 9.0, 9.0}).cost.cache_hits, 1u);
  EXPECT_EQ(other_base.calls.load(), 0);

  // Load adds to what is there; saving again overwrites the file.
  CachedField added(other_base.field, 42);
  added.Insert(Pose{-1.0, -1.0, 0.0}, -1.0);
  added.Load(path);
  ASSERT_EQ(added.Size(), cache.Size() + 1);
  EXPECT_EQ(added.Samples()[0].phi, -1.0);
  EXPECT_EQ(added.Samples()[1].phi, cache.Samples()[0].phi);
  added.Save(path);
  CachedField again(other_base.field, 42);
  again.Load(path);
  ExpectSameSamples(again.Samples(), added.Samples());

  // An empty cache round-trips too.
  CachedField empty(other_base.field, 42);
  empty.Save(dir + "/empty.bin");
  CachedField empty_loaded(other_base.field, 42);
  empty_loaded.Load(dir + "/empty.bin");
  EXPECT_EQ(empty_loaded.Size(), 0u);
}

class CacheFileErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::ScratchDir();
    CachedField cache(base_.field, 42);
    FillRandom(cache, 500, 8);
    path_ = dir_ + "/cache.bin";
    cache.Save(path_);
    bytes_ = test::ReadFile(path_);
  }
  // Writes `bytes` as a file and returns the message of loading it.
  std::string LoadError(const std::string& name, const std::string& bytes) {
    const std::string path = test::WriteFile(dir_, name, bytes);
    CachedField cache(base_.field, 42);
    const std::string message = InputErrorMessage(path + ": ", [&] { cache.Load(path); });
    EXPECT_EQ(cache.Size(), 0u) << "a failed Load must add nothing";
    return message;
  }
  CountingField base_;
  std::string dir_, path_, bytes_;
};

TEST_F(CacheFileErrors, FlippedByteIsAChecksumMismatch) {
  std::string corrupt = bytes_;
  corrupt[corrupt.size() / 2] = static_cast<char>(corrupt[corrupt.size() / 2] ^ 0x10);
  EXPECT_CONTAINS(LoadError("flipped.bin", corrupt), "checksum");
  // A flipped bit in the checksum itself, too.
  corrupt = bytes_;
  corrupt.back() = static_cast<char>(corrupt.back() ^ 0x01);
  EXPECT_CONTAINS(LoadError("flipped_sum.bin", corrupt), "checksum");
}

TEST_F(CacheFileErrors, TruncatedFile) {
  EXPECT_CONTAINS(LoadError("short.bin", bytes_.substr(0, bytes_.size() - 13)), "truncated");
  EXPECT_CONTAINS(LoadError("half.bin", bytes_.substr(0, bytes_.size() / 2)), "truncated");
  EXPECT_CONTAINS(LoadError("header.bin", bytes_.substr(0, 20)), "truncated");
  EXPECT_CONTAINS(LoadError("magic.bin", bytes_.substr(0, 5)), "truncated");
}

TEST_F(CacheFileErrors, TrailingBytes) {
  EXPECT_CONTAINS(LoadError("long.bin", bytes_ + "x"), "corrupt");
}

TEST_F(CacheFileErrors, AnotherFingerprint) {
  CachedField other(base_.field, 43);
  other.Insert(Pose{1.0, 1.0, 1.0}, 1.0);
  other.Save(dir_ + "/other.bin");
  const std::string message = LoadError("other_copy.bin", test::ReadFile(dir_ + "/other.bin"));
  EXPECT_CONTAINS(message, "another scene");
  EXPECT_CONTAINS(message, FingerprintHex(43));
  EXPECT_CONTAINS(message, FingerprintHex(42));
}

TEST_F(CacheFileErrors, NotACacheFile) {
  EXPECT_CONTAINS(LoadError("notes.txt", "these are notes, not a cache\nsecond line\n"), "not a guidefield cache");
  EXPECT_CONTAINS(LoadError("tiny.txt", "hi"), "not a guidefield cache");
  CachedField cache(base_.field, 42);
  EXPECT_CONTAINS(InputErrorMessage(dir_ + "/missing.bin: ", [&] { cache.Load(dir_ + "/missing.bin"); }),
                  "cannot open");
}

TEST_F(CacheFileErrors, OtherVersion) {
  std::string other = bytes_;
  other[8] = 2;
  EXPECT_CONTAINS(LoadError("v2.bin", other), "version 2, expected 1");
}

TEST_F(CacheFileErrors, NonFiniteValue) {
  // A well-formed file (right checksum) whose second sample's phi is NaN.
  std::string bytes("GFCACHE\0", 8);
  bytes.append("\x01\x00\x00\x00", 4);
  AppendU64(bytes, 42);
  AppendF64(bytes, 0.005);
  AppendU64(bytes, 2);
  for (double v : {1.0, 1.0, 10.0, 0.5, 2.0, 2.0, 20.0, std::nan("")}) AppendF64(bytes, v);
  AppendU64(bytes, Fnv1a(bytes));
  EXPECT_CONTAINS(LoadError("nan.bin", bytes), "non-finite");
}

TEST(CacheFile, SaveFailureThrowsAndLeavesNothing) {
  const std::string dir = test::ScratchDir();
  CountingField base;
  CachedField cache(base.field, 42);
  cache.Insert(Pose{1.0, 1.0, 1.0}, 1.0);
  const std::string path = dir + "/no/such/folder/cache.bin";
  EXPECT_THROW(cache.Save(path), RuntimeFailure);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  // A directory in the way of the rename: the old contents survive, no temporary remains.
  std::filesystem::create_directories(dir + "/taken/inside");
  EXPECT_THROW(cache.Save(dir + "/taken"), RuntimeFailure);
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/taken/inside"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/taken.tmp"));
}

// ---- gradient (through FiniteDifference) -------------------------------------------

TEST(CacheGradient, CentralDifferenceThroughTheCache) {
  std::atomic<int> calls{0};
  FormulaField linear(
      "linear",
      [&](const Pose& p) {
        ++calls;
        return 2.0 * p.x_m - 3.0 * p.y_m + 0.5 * p.theta_deg;
      },
      [](const Pose&) { return PoseGradient{2.0, -3.0, 0.5}; });
  CachedField cache(linear, 7);
  const Pose p{1.0, 1.0, 90.0};
  const FieldGradient first = cache.Gradient(p);
  EXPECT_NEAR(first.gradient.d_dx, 2.0, 1e-9);
  EXPECT_NEAR(first.gradient.d_dy, -3.0, 1e-9);
  EXPECT_NEAR(first.gradient.d_dtheta, 0.5, 1e-9);
  EXPECT_GE(calls.load(), 6);  // the stencil's six points are further apart than the tolerance
  EXPECT_EQ(first.cost.evaluations, static_cast<std::size_t>(calls.load()));
  const int after_first = calls;
  const FieldGradient second = cache.Gradient(p);
  EXPECT_EQ(calls.load(), after_first);  // all reused
  EXPECT_EQ(second.cost.evaluations, 0u);
  EXPECT_GE(second.cost.cache_hits, 6u);
  EXPECT_NEAR(second.gradient.d_dx, 2.0, 1e-9);
}

// ---- a cache that keeps gradients (cached-analytic) -----------------------------

// A linear field whose gradient is known: (0.5, −0.25, 0.01 per degree).
struct GradientCountingField {
  std::atomic<int> calls{0};
  FormulaField field{"gradient counting", [](const Pose& p) { return CountingField::Phi(p); },
                     [this](const Pose&) {
                       ++calls;
                       return PoseGradient{0.5, -0.25, 0.01};
                     }};
};

CacheOptions KeepsGradients() {
  CacheOptions options;
  options.store_gradients = true;
  return options;
}

TEST(CacheGradients, AHitReturnsTheStoredValueAndGradientWithoutEvaluating) {
  GradientCountingField base;
  CachedField cache(base.field, 7, KeepsGradients());
  EXPECT_EQ(cache.Name(), "cached-analytic");
  const Pose pose{1.0, 2.0, 30.0};
  const FieldGradient miss = cache.Gradient(pose);
  EXPECT_EQ(base.calls.load(), 1);
  EXPECT_EQ(miss.cost.evaluations, 1u);
  EXPECT_DOUBLE_EQ(miss.phi, CountingField::Phi(pose));
  // Within the tolerance (5 mm): the same answer, no evaluation.
  const FieldGradient hit = cache.Gradient({1.003, 2.0, 30.0});
  EXPECT_EQ(base.calls.load(), 1);
  EXPECT_EQ(hit.cost.evaluations, 0u);
  EXPECT_EQ(hit.cost.cache_hits, 1u);
  EXPECT_EQ(hit.phi, miss.phi);
  EXPECT_EQ(hit.gradient.d_dx, 0.5);
  EXPECT_EQ(hit.gradient.d_dy, -0.25);
  EXPECT_EQ(hit.gradient.d_dtheta, 0.01);
  // A value query is a hit too; a miss through Value stores a gradient.
  EXPECT_EQ(cache.Value({1.0, 2.0, 30.2}).cost.cache_hits, 1u);
  cache.Value({3.0, 1.0, 100.0});
  EXPECT_EQ(base.calls.load(), 2);
  EXPECT_EQ(cache.Gradient({3.0, 1.0, 100.0}).cost.evaluations, 0u);
}

TEST(CacheGradients, FilesRoundTripAndNeverLoadIntoAValueCache) {
  GradientCountingField base;
  CachedField cache(base.field, 7, KeepsGradients());
  for (int i = 0; i < 40; ++i) cache.Gradient({0.1 * i, 0.05 * i, 9.0 * i});
  cache.Insert({9.0, 9.0, 9.0}, 4.0);  // a value without a gradient
  const std::string dir = test::ScratchDir();
  const std::string path = dir + "/gradients.bin";
  cache.Save(path);
  GradientCountingField other;
  CachedField loaded(other.field, 7, KeepsGradients());
  loaded.Load(path);
  ASSERT_EQ(loaded.Size(), 41u);
  const auto a = cache.Samples(), b = loaded.Samples();
  for (std::size_t n = 0; n < a.size(); ++n) {
    EXPECT_EQ(a[n].phi, b[n].phi);
    EXPECT_EQ(a[n].has_gradient, b[n].has_gradient);
    EXPECT_EQ(a[n].gradient.d_dtheta, b[n].gradient.d_dtheta);
  }
  EXPECT_FALSE(b.back().has_gradient);
  EXPECT_EQ(loaded.Gradient({0.1, 0.05, 9.0}).cost.evaluations, 0u);
  EXPECT_EQ(other.calls.load(), 0);
  CountingField plain;
  CachedField value_cache(plain.field, 7);
  EXPECT_THROW(value_cache.Load(path), InputError);
  value_cache.Save(dir + "/values.bin");
  EXPECT_THROW(loaded.Load(dir + "/values.bin"), InputError);
}

}  // namespace
}  // namespace gf
