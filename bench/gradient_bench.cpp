// Microbenchmarks of ∇Φ by every method, cold (nothing cached, nothing
// fitted near the pose) and warm (the same pose again), and of the FLANN
// cache itself, on the reference bathhouse scene at 160 × 120, one thread.
//
//   build/bin/guidefield_gradient_bench
//
// Models that take long to build (the 40 × 40 × 36 grid: 57,600 Φ
// evaluations; the global surrogate's samples and fit) are built once, the
// first time their benchmark runs, outside the timed loop.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench_fixtures.h"
#include "guidefield/core/random.h"
#include "guidefield/field/field.h"
#include "guidefield/scenes/bathhouse.h"
#include "guidefield/sources/cache.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/sources/finite_difference.h"
#include "guidefield/sources/global_surrogate.h"
#include "guidefield/sources/grid.h"
#include "guidefield/sources/local_surrogate.h"
#include "guidefield/sources/sampling.h"
#include "guidefield/store/fingerprint.h"

namespace {

struct Fixture {
  gf::Scene scene = gf::MakeBathhouse();
  std::unique_ptr<gf::FieldEvaluator> field;
  std::unique_ptr<gf::DirectField> direct;
  std::uint64_t fingerprint = 0;
  std::vector<gf::Pose> poses;
  std::unique_ptr<gf::SampledGrid> grid;
  std::unique_ptr<gf::GlobalSurrogate> global;
  Fixture() {
    field = gf::bench::OneThreadField(scene);
    direct = std::make_unique<gf::DirectField>(*field);
    fingerprint = gf::FieldFingerprint(scene, field->Options());
    poses = gf::RandomWalkablePoses(scene, field->GetRaycaster(), 256, 7);
  }
  const gf::SampledGrid& Grid() {
    if (!grid) {
      gf::GridOptions options;
      grid = std::make_unique<gf::SampledGrid>(*direct, scene.Settings().bounds, options, fingerprint);
    }
    return *grid;
  }
  const gf::GlobalSurrogate& Global() {
    if (!global) global = gf::bench::FitGlobal(scene, *field, *direct, fingerprint);
    return *global;
  }
};

Fixture& Get() {
  static Fixture fixture;
  return fixture;
}

// Warm: the same source answers every pose of the list over and over, so a
// cache or surrogate has seen each pose before (after the first lap, which
// the warm-up iterations absorb).
void RunWarm(benchmark::State& state, const gf::FieldSource& source) {
  Fixture& f = Get();
  for (const gf::Pose& p : f.poses) source.Gradient(p);  // warm-up lap
  std::size_t n = 0;
  for (auto _ : state) {
    const gf::FieldGradient g = source.Gradient(f.poses[n++ % f.poses.size()]);
    benchmark::DoNotOptimize(g.gradient.d_dx);
  }
}

gf::FdOptions Fd(gf::FdScheme scheme) {
  gf::FdOptions o;
  o.scheme = scheme;
  if (scheme == gf::FdScheme::kRidders) {
    o.step_m = 0.05;
    o.step_deg = 5.0;
  }
  return o;
}

void BM_Gradient_DirectCentral(benchmark::State& state) {
  Fixture& f = Get();
  RunWarm(state, gf::FiniteDifference(*f.direct, Fd(gf::FdScheme::kCentral)));  // no cache: cold = warm
}
void BM_Gradient_DirectForward(benchmark::State& state) {
  Fixture& f = Get();
  RunWarm(state, gf::FiniteDifference(*f.direct, Fd(gf::FdScheme::kForward)));
}
void BM_Gradient_DirectRidders(benchmark::State& state) {
  Fixture& f = Get();
  RunWarm(state, gf::FiniteDifference(*f.direct, Fd(gf::FdScheme::kRidders)));
}

// Cold through a cache: a fresh cache for every gradient.
void BM_Gradient_CachedCentral_Cold(benchmark::State& state) {
  Fixture& f = Get();
  std::size_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto cache = std::make_unique<gf::CachedField>(*f.direct, f.fingerprint);
    state.ResumeTiming();
    benchmark::DoNotOptimize(cache->Gradient(f.poses[n++ % f.poses.size()]).gradient.d_dx);
    state.PauseTiming();
    cache.reset();
    state.ResumeTiming();
  }
}
void BM_Gradient_CachedCentral_Warm(benchmark::State& state) {
  Fixture& f = Get();
  gf::CachedField cache(*f.direct, f.fingerprint);
  RunWarm(state, cache);
}
void BM_Gradient_Local_Cold(benchmark::State& state) {
  Fixture& f = Get();
  std::size_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto cache = std::make_unique<gf::CachedField>(*f.direct, f.fingerprint);
    auto local = std::make_unique<gf::LocalSurrogate>(*cache, gf::LocalSurrogateOptions{});
    state.ResumeTiming();
    benchmark::DoNotOptimize(local->Gradient(f.poses[n++ % f.poses.size()]).gradient.d_dx);
    state.PauseTiming();
    local.reset();
    cache.reset();
    state.ResumeTiming();
  }
}
void BM_Gradient_Local_Warm(benchmark::State& state) {
  Fixture& f = Get();
  gf::CachedField cache(*f.direct, f.fingerprint);
  gf::LocalSurrogate local(cache, gf::LocalSurrogateOptions{});
  RunWarm(state, local);
}
void BM_Gradient_Grid_Warm(benchmark::State& state) { RunWarm(state, Get().Grid()); }
void BM_Gradient_Global_Warm(benchmark::State& state) { RunWarm(state, Get().Global()); }

// The FLANN cache itself: inserts into, and hits on, a cache of N samples.
void BM_Cache_Insert(benchmark::State& state) {
  Fixture& f = Get();
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  gf::SeededRandom random(3);
  std::vector<gf::Pose> poses(count);
  for (gf::Pose& p : poses) p = {random.Uniform(0, 6), random.Uniform(0, 6), random.Uniform(0, 360)};
  for (auto _ : state) {
    gf::CachedField cache(*f.direct, f.fingerprint);
    for (const gf::Pose& p : poses) cache.Insert(p, 0.1);
    benchmark::DoNotOptimize(cache.Size());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}
void BM_Cache_QueryHit(benchmark::State& state) {
  Fixture& f = Get();
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  gf::SeededRandom random(3);
  gf::CachedField cache(*f.direct, f.fingerprint);
  std::vector<gf::Pose> poses(count);
  for (gf::Pose& p : poses) {
    p = {random.Uniform(0, 6), random.Uniform(0, 6), random.Uniform(0, 360)};
    cache.Insert(p, 0.1);
  }
  std::size_t n = 0;
  for (auto _ : state) benchmark::DoNotOptimize(cache.Value(poses[n++ % count]).phi);
}

BENCHMARK(BM_Gradient_DirectForward)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_DirectCentral)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_DirectRidders)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_CachedCentral_Cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_CachedCentral_Warm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_Local_Cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_Local_Warm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_Grid_Warm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gradient_Global_Warm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cache_Insert)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cache_QueryHit)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
