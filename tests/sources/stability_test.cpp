// Every gradient method at every hard pose of the reference set: finite,
// bounded, and honest about confidence where it is asked outside its data.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/scenes/bathhouse.h"
#include "guidefield/sources/cache.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/sources/finite_difference.h"
#include "guidefield/sources/global_surrogate.h"
#include "guidefield/sources/grid.h"
#include "guidefield/sources/local_surrogate.h"
#include "guidefield/sources/sampling.h"
#include "guidefield/store/fingerprint.h"
#include "guidefield/study/reference.h"

namespace gf {
namespace {

TEST(GradientStability, EveryMethodIsFiniteAndBoundedAtEveryHardPose) {
  const ReferenceSet reference = LoadReferenceJson(std::string(GF_TEST_DATA) + "/reference_bathhouse.json");
  const Scene scene = MakeBathhouse();
  FieldOptions options = FieldOptions::FromScene(scene);
  options.view.width = 80;  // small: this test is about behaviour, not accuracy
  options.view.height = 60;
  const FieldEvaluator field(scene, options);
  const std::uint64_t fingerprint = FieldFingerprint(scene, options);
  const DirectField direct(field);
  const CachedField cache(direct, fingerprint);
  FdOptions forward_options, ridders_options;
  forward_options.scheme = FdScheme::kForward;
  ridders_options.scheme = FdScheme::kRidders;
  ridders_options.step_m = 0.05;
  ridders_options.step_deg = 5.0;
  const FiniteDifference forward(direct, forward_options), ridders(cache, ridders_options);
  const LocalSurrogate local(cache, LocalSurrogateOptions{});
  GridOptions grid_options;
  grid_options.columns = grid_options.rows = 12;
  grid_options.headings = 12;
  grid_options.spacing_m = 0.5;
  const SampledGrid grid(direct, scene.Settings().bounds, grid_options, fingerprint);
  GlobalSurrogateOptions global_options;
  global_options.coarse = {0.6, 60.0};
  global_options.max_levels = 1;
  const GlobalSurrogate global = GlobalSurrogate::Fit(
      SampleField(cache, RandomWalkablePoses(scene, field.GetRaycaster(), 3000, 5), "samples", {}),
      scene.Settings().bounds, global_options, fingerprint);
  const FieldSource* sources[] = {&direct, &cache, &forward, &ridders, &local, &grid, &global};
  // Φ ≤ π²/2 everywhere (Eq. 2, acos(−n·v̂_c) < π/2 where visible) and
  // C_invisible = 0.25 elsewhere, so no honest difference over 2 cm can
  // exceed 5 / 0.02 = 250 per metre.
  constexpr double kBound = 250.0;
  const Bounds& b = scene.Settings().bounds;
  for (const ReferencePose& r : reference.poses) {
    if (!IsHard(r.kind)) continue;
    for (const FieldSource* source : sources) {
      const FieldGradient g = source->Gradient(r.pose);
      const double values[] = {g.phi, g.gradient.d_dx, g.gradient.d_dy, g.gradient.d_dtheta};
      for (double v : values) {
        ASSERT_TRUE(std::isfinite(v)) << source->Name() << " at a " << PoseKindName(r.kind) << " pose";
      }
      EXPECT_LT(std::fabs(g.gradient.d_dx), kBound) << source->Name();
      EXPECT_LT(std::fabs(g.gradient.d_dy), kBound) << source->Name();
      EXPECT_LT(std::fabs(g.gradient.d_dtheta) * kPoseMetricDegreesPerMetre, kBound) << source->Name();
      const bool outside_box = !b.Contains(r.pose.x_m, r.pose.y_m);
      if (source == &global && outside_box) {
        // Asked outside its data, the surrogate says so instead of extrapolating.
        EXPECT_EQ(g.confidence, Confidence::kOutsideData);
      }
    }
  }
}

}  // namespace
}  // namespace gf
