// Microbenchmarks of one Φ evaluation (Eq. 3, all 44 textures) against the
// bare Embree cast of the same rays, on the reference bathhouse scene.
//
//   build/bin/guidefield_bench --benchmark_filter='BM_(RawCast|FieldEval)'
//
// All benchmarks walk the same seeded list of walkable poses, at the same
// resolution and thread count, so FieldEval / RawCast is the cost of the
// quality model over the cast itself.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "guidefield/field/field.h"
#include "guidefield/scenes/bathhouse.h"
#include "guidefield/sources/sampling.h"

namespace {

struct Fixture {
  gf::Scene scene = gf::MakeBathhouse();
  std::unique_ptr<gf::FieldEvaluator> field;
  std::vector<gf::Pose> poses;
  Fixture() {
    field = std::make_unique<gf::FieldEvaluator>(scene, gf::FieldOptions::FromScene(scene));
    poses = gf::RandomWalkablePoses(scene, field->GetRaycaster(), 64, 42);
  }
};

Fixture& GetFixture() {
  static Fixture fixture;
  return fixture;
}

gf::FieldOptions Options(const Fixture& f, int width, int threads) {
  gf::FieldOptions options = gf::FieldOptions::FromScene(f.scene);
  options.view.width = width;
  options.view.height = width * 3 / 4;
  options.threads = threads;
  return options;
}

// The bare cast: the same packets, tiles and thread split as FieldEvaluator.
void BM_RawCast(benchmark::State& state) {
  Fixture& f = GetFixture();
  const gf::FieldOptions options = Options(f, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const gf::Raycaster& raycaster = f.field->GetRaycaster();
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(options.view.width) * options.view.height);
  tbb::task_arena arena(options.threads);
  std::size_t n = 0;
  for (auto _ : state) {
    const gf::ViewFrame frame =
        gf::MakeViewFrame(f.poses[n++ % f.poses.size()], f.scene.Settings().eye_height_m, options.view);
    const int rows = gf::Raycaster::TileRows(frame.height);
    if (options.threads == 1) {
      raycaster.CastView(frame, ids.data());
    } else {
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, rows, 1), [&](const tbb::blocked_range<int>& r) {
          raycaster.CastTileRows(frame, r.begin(), r.end(), ids.data());
        });
      });
    }
    benchmark::DoNotOptimize(ids.data());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(ids.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_FieldEval(benchmark::State& state) {
  Fixture& f = GetFixture();
  const auto field = f.field->WithOptions(Options(f, static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  gf::FieldEvaluator::Workspace workspace;
  gf::FieldSample sample;
  std::size_t n = 0;
  for (auto _ : state) {
    field->Evaluate(f.poses[n++ % f.poses.size()], workspace, &sample);
    benchmark::DoNotOptimize(sample.phi);
  }
}

// Φ and its exact gradient (the argmin texture's) from the same cast:
// against BM_FieldEval, the price of ∇Φ.
void BM_FieldEvalGradient(benchmark::State& state) {
  Fixture& f = GetFixture();
  const auto field = f.field->WithOptions(Options(f, static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  gf::FieldEvaluator::Workspace workspace;
  gf::FieldSample sample;
  std::size_t n = 0;
  for (auto _ : state) {
    field->EvaluateWithGradient(f.poses[n++ % f.poses.size()], gf::GradientRequest{}, workspace, &sample);
    benchmark::DoNotOptimize(sample.gradient.d_dx);
  }
}

// Arguments: view width (height = 3/4 of it), threads inside one evaluation.
void ViewSizes(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2}) {
    for (int width : {160, 320}) b->Args({width, threads});
  }
  b->ArgNames({"width", "threads"})->Unit(benchmark::kMicrosecond)->UseRealTime();
}

BENCHMARK(BM_RawCast)->Apply(ViewSizes);
BENCHMARK(BM_FieldEval)->Apply(ViewSizes);
BENCHMARK(BM_FieldEvalGradient)->Apply(ViewSizes);

}  // namespace

BENCHMARK_MAIN();
