// Microbenchmarks of one Φ evaluation (Eq. 3, all 44 textures) against the
// Embree cast of the same rays, on the reference bathhouse scene.
//
//   build/bin/guidefield_bench --benchmark_filter='BM_(BareCast|RawCast|FieldEval)'
//
// All walk the same seeded list of walkable poses, at the same resolution and
// thread count: FieldEval / RawCast is the cost of the quality model over the
// project's cast, FieldEval / BareCast its cost over the fastest cast of the
// same rays that Embree offers here (issue 10). The *Robust variants are the
// same casts with RTC_SCENE_FLAG_ROBUST.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "guidefield/field/field.h"
#include "guidefield/scenes/bathhouse.h"
#include "guidefield/sources/sampling.h"

namespace {

// The reference scene, or the scene file GF_BENCH_SCENE names (how
// docs/performance.md times the large town).
gf::Scene BenchScene() {
  const char* path = std::getenv("GF_BENCH_SCENE");
  return path && *path ? gf::Scene::Load(path) : gf::MakeBathhouse();
}

struct Fixture {
  gf::Scene scene = BenchScene();
  std::unique_ptr<gf::FieldEvaluator> field;
  std::unique_ptr<gf::Raycaster> robust_raycaster;  // the view cast with the robust flag
  std::vector<gf::Pose> poses;
  Fixture() {
    field = std::make_unique<gf::FieldEvaluator>(scene, gf::FieldOptions::FromScene(scene));
    gf::RaycasterOptions robust;
    robust.robust_view_cast = true;
    robust_raycaster = std::make_unique<gf::Raycaster>(scene.GetMesh(), robust);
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

// The project's cast: the same packets, tiles and thread split as FieldEvaluator.
void RawCast(benchmark::State& state, const gf::Raycaster& raycaster) {
  Fixture& f = GetFixture();
  const gf::FieldOptions options = Options(f, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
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

void BM_RawCast(benchmark::State& state) { RawCast(state, GetFixture().field->GetRaycaster()); }
void BM_RawCastRobust(benchmark::State& state) { RawCast(state, *GetFixture().robust_raycaster); }

// An independent minimal packet cast of the same rays, written directly
// against Embree and sharing no code with gf::Raycaster: its own device and
// scene (build quality high), 4 × 4 tiles, rtcIntersect16 with the coherent
// flag, the constant ray fields set once, directions in float from per-frame
// column and row terms. The yardstick of issue 10.
class BareCaster {
 public:
  BareCaster(const gf::Mesh& mesh, bool robust) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("BareCaster: no Embree device");
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(scene_, robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_HIGH);
    const auto& vs = mesh.Vertices();
    const auto& ts = mesh.Triangles();
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), vs.size() + 1));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), ts.size()));
    for (std::size_t k = 0; k < vs.size(); ++k) {
      v[3 * k] = vs[k].x, v[3 * k + 1] = vs[k].y, v[3 * k + 2] = vs[k].z;
    }
    v[3 * vs.size()] = v[3 * vs.size() + 1] = v[3 * vs.size() + 2] = 0.0f;
    for (std::size_t k = 0; k < ts.size(); ++k) {
      t[3 * k] = ts[k].x, t[3 * k + 1] = ts[k].y, t[3 * k + 2] = ts[k].z;
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene_, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene_);
  }
  ~BareCaster() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  BareCaster(const BareCaster&) = delete;
  BareCaster& operator=(const BareCaster&) = delete;

  // Per-frame float terms: column i's forward + a_i·right, row j's b_j·up.
  struct Terms {
    std::vector<float> cx, cy, cz, rx, ry, rz;
  };
  static void MakeTerms(const gf::ViewFrame& fr, Terms* t) {
    const int w = fr.width, h = fr.height;
    t->cx.resize(w), t->cy.resize(w), t->cz.resize(w), t->rx.resize(h), t->ry.resize(h), t->rz.resize(h);
    for (int i = 0; i < w; ++i) {
      const float a = static_cast<float>(((i + 0.5) / w * 2.0 - 1.0) * fr.half_extent_x);
      t->cx[i] = static_cast<float>(fr.forward.x) + a * static_cast<float>(fr.right.x);
      t->cy[i] = static_cast<float>(fr.forward.y) + a * static_cast<float>(fr.right.y);
      t->cz[i] = static_cast<float>(fr.forward.z) + a * static_cast<float>(fr.right.z);
    }
    for (int j = 0; j < h; ++j) {
      const float b = static_cast<float>((1.0 - (j + 0.5) / h * 2.0) * fr.half_extent_y);
      t->rx[j] = b * static_cast<float>(fr.up.x);
      t->ry[j] = b * static_cast<float>(fr.up.y);
      t->rz[j] = b * static_cast<float>(fr.up.z);
    }
  }

  // Tile rows [r0, r1); width and height multiples of 4 (the benchmark's sizes).
  void Cast(const gf::ViewFrame& fr, const Terms& t, int r0, int r1, std::uint32_t* ids) const {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 p;
    alignas(64) int valid[16];
    for (int l = 0; l < 16; ++l) {
      valid[l] = -1;
      p.ray.org_x[l] = static_cast<float>(fr.eye.x);
      p.ray.org_y[l] = static_cast<float>(fr.eye.y);
      p.ray.org_z[l] = static_cast<float>(fr.eye.z);
      p.ray.tnear[l] = 0.0f;
      p.ray.time[l] = 0.0f;
      p.ray.mask[l] = 0xFFFFFFFFu;
      p.ray.id[l] = static_cast<unsigned>(l);
      p.ray.flags[l] = 0;
    }
    const int w = fr.width;
    for (int tr = r0; tr < r1; ++tr) {
      const int j0 = 4 * tr;
      for (int i0 = 0; i0 < w; i0 += 4) {
        for (int l = 0; l < 16; ++l) {
          const int i = i0 + (l & 3), j = j0 + (l >> 2);
          p.ray.dir_x[l] = t.cx[i] + t.rx[j];
          p.ray.dir_y[l] = t.cy[i] + t.ry[j];
          p.ray.dir_z[l] = t.cz[i] + t.rz[j];
          p.ray.tfar[l] = std::numeric_limits<float>::infinity();
          p.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
          p.hit.primID[l] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene_, &context, &p);
        for (int r = 0; r < 4; ++r) {
          std::copy_n(&p.hit.primID[4 * r], 4, ids + static_cast<std::size_t>(j0 + r) * w + i0);
        }
      }
    }
  }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

void BareCast(benchmark::State& state, bool robust) {
  Fixture& f = GetFixture();
  static const BareCaster plain(f.scene.GetMesh(), false);
  static const BareCaster robust_caster(f.scene.GetMesh(), true);
  const BareCaster& caster = robust ? robust_caster : plain;
  const gf::FieldOptions options = Options(f, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(options.view.width) * options.view.height);
  BareCaster::Terms terms;
  tbb::task_arena arena(options.threads);
  std::size_t n = 0;
  for (auto _ : state) {
    const gf::ViewFrame frame =
        gf::MakeViewFrame(f.poses[n++ % f.poses.size()], f.scene.Settings().eye_height_m, options.view);
    BareCaster::MakeTerms(frame, &terms);
    const int rows = frame.height / 4;
    if (options.threads == 1) {
      caster.Cast(frame, terms, 0, rows, ids.data());
    } else {
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, rows, 1), [&](const tbb::blocked_range<int>& r) {
          caster.Cast(frame, terms, r.begin(), r.end(), ids.data());
        });
      });
    }
    benchmark::DoNotOptimize(ids.data());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(ids.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_BareCast(benchmark::State& state) { BareCast(state, false); }
void BM_BareCastRobust(benchmark::State& state) { BareCast(state, true); }

// Walks the fixture's poses through `evaluate(field, pose, workspace, sample)`
// on an evaluator at the benchmark's size and thread count.
template <typename Evaluate>
void EvaluateAlongPoses(benchmark::State& state, const Evaluate& evaluate) {
  Fixture& f = GetFixture();
  const auto field = f.field->WithOptions(Options(f, static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  gf::FieldEvaluator::Workspace workspace;
  gf::FieldSample sample;
  std::size_t n = 0;
  for (auto _ : state) {
    evaluate(*field, f.poses[n++ % f.poses.size()], workspace, &sample);
    benchmark::DoNotOptimize(sample.phi);
    benchmark::DoNotOptimize(sample.gradient.d_dx);
  }
}

void BM_FieldEval(benchmark::State& state) {
  EvaluateAlongPoses(state, [](const gf::FieldEvaluator& field, const gf::Pose& pose,
                               gf::FieldEvaluator::Workspace& workspace,
                               gf::FieldSample* sample) { field.Evaluate(pose, workspace, sample); });
}

// Φ and its exact gradient (the argmin texture's) from the same cast:
// against BM_FieldEval, the price of ∇Φ.
void BM_FieldEvalGradient(benchmark::State& state) {
  EvaluateAlongPoses(state, [](const gf::FieldEvaluator& field, const gf::Pose& pose,
                               gf::FieldEvaluator::Workspace& workspace, gf::FieldSample* sample) {
    field.EvaluateWithGradient(pose, gf::GradientRequest{}, workspace, sample);
  });
}

// Arguments: view width (height = 3/4 of it), threads inside one evaluation.
void ViewSizes(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2}) {
    for (int width : {160, 320}) b->Args({width, threads});
  }
  b->ArgNames({"width", "threads"})->Unit(benchmark::kMicrosecond)->UseRealTime();
}

BENCHMARK(BM_BareCast)->Apply(ViewSizes);
BENCHMARK(BM_BareCastRobust)->Apply(ViewSizes);
BENCHMARK(BM_RawCast)->Apply(ViewSizes);
BENCHMARK(BM_RawCastRobust)->Apply(ViewSizes);
BENCHMARK(BM_FieldEval)->Apply(ViewSizes);
BENCHMARK(BM_FieldEvalGradient)->Apply(ViewSizes);

}  // namespace

BENCHMARK_MAIN();
