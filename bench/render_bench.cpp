// Benchmarks of what the visitor sees, side by side in one run: the cast of
// a view's rays alone (the limit), the same view textured from one photo
// (the cast, one occlusion ray per pixel toward the photo's camera, the
// projection and a bilinear sample), and the true view at 3 × 3 rays per
// pixel. docs/performance.md has the figures and the command:
//   guidefield_render_bench --benchmark_enable_random_interleaving=true
#include <cstdint>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "guidefield/raycast/raycaster.h"
#include "guidefield/raycast/walkable.h"
#include "guidefield/render/texture_renderer.h"
#include "guidefield/render/truth_view.h"
#include "guidefield/scenes/bathhouse.h"
#include "guidefield/scene/view.h"

namespace {

struct Fixture {
  gf::Scene scene = gf::MakeBathhouse();
  gf::Mesh true_mesh = gf::MakeBathhouseTrueMesh();
  gf::Raycaster raycaster{scene.GetMesh()};
  gf::Raycaster true_raycaster{true_mesh};
  std::unique_ptr<gf::TextureRenderer> renderer;
  std::vector<gf::Pose> poses;
  Fixture() {
    // 2048 × 1024 photos with detail everywhere (the renderer's cost does not
    // depend on what they show).
    std::vector<gf::Photo> photos;
    for (std::size_t c = 0; c < scene.Cameras().size(); ++c) {
      gf::RgbImage image(2048, 1024);
      for (int j = 0; j < 1024; ++j) {
        for (int i = 0; i < 2048; ++i) {
          image.Set(i, j, gf::Rgb{static_cast<std::uint8_t>(i * 7 + c), static_cast<std::uint8_t>(j * 3),
                                  static_cast<std::uint8_t>(i ^ j)});
        }
      }
      photos.emplace_back(std::move(image));
    }
    renderer = std::make_unique<gf::TextureRenderer>(scene, raycaster, std::move(photos));
    poses = gf::RandomWalkablePoses(scene, raycaster, 64, 42);
  }
};

Fixture& GetFixture() {
  static Fixture fixture;
  return fixture;
}

gf::CameraRays Rays(const Fixture& f, std::size_t n, int width) {
  gf::ViewSettings view = f.scene.Settings().view;
  view.width = width;
  view.height = width * 3 / 4;
  const gf::Camera camera = gf::PoseCamera(f.poses[n % f.poses.size()], f.scene.Settings().eye_height_m, view);
  return gf::MakeCameraRays(camera, view.width, view.height);
}

// The view's rays cast, nothing else: the limit of the two below.
void BM_ViewRaysCast(benchmark::State& state) {
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  Fixture& f = GetFixture();
  std::size_t n = 0;
  std::vector<std::uint32_t> faces;
  std::vector<float> distances;
  for (auto _ : state) {
    state.PauseTiming();
    const gf::CameraRays rays = Rays(f, n++, static_cast<int>(state.range(0)));
    faces.resize(static_cast<std::size_t>(rays.width) * rays.height);
    distances.resize(faces.size());
    state.ResumeTiming();
    f.raycaster.CastRays(rays, 0, gf::Raycaster::TileRows(rays.height), faces.data(), distances.data());
    benchmark::DoNotOptimize(faces.data());
  }
}

// Cast + texture from the nearest camera's photo.
void BM_TextureView(benchmark::State& state) {
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  Fixture& f = GetFixture();
  std::size_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const gf::CameraRays rays = Rays(f, n++, static_cast<int>(state.range(0)));
    state.ResumeTiming();
    const gf::RenderedView view = f.renderer->Render(rays, static_cast<int>(n % f.scene.Cameras().size()));
    benchmark::DoNotOptimize(view.rgb.data());
  }
}

// The true view, 3 × 3 rays per pixel and the procedural albedo at each.
void BM_TrueView(benchmark::State& state) {
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  Fixture& f = GetFixture();
  gf::ViewSettings view = f.scene.Settings().view;
  view.width = static_cast<int>(state.range(0));
  view.height = view.width * 3 / 4;
  std::size_t n = 0;
  for (auto _ : state) {
    const gf::Camera camera = gf::PoseCamera(f.poses[n++ % f.poses.size()], f.scene.Settings().eye_height_m, view);
    const gf::RenderedView truth =
        gf::RenderTrueView(f.true_raycaster, f.true_mesh, gf::BathhouseAlbedo, camera, view.width, view.height, 3);
    benchmark::DoNotOptimize(truth.rgb.data());
  }
}

BENCHMARK(BM_ViewRaysCast)->Arg(160)->Arg(320)->ArgName("width")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TextureView)->Arg(160)->Arg(320)->ArgName("width")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TrueView)->Arg(160)->Arg(320)->ArgName("width")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
