// The exact gradient against the independent reference: central and
// one-sided differences of the pixel mean at 1280 × 960
// (tests/data/reference_bathhouse_hires.json), per kind of pose.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/field/field.h"
#include "guidefield/scenes/bathhouse.h"
#include "guidefield/study/reference.h"

namespace gf {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

TEST(AnalyticGradientAccuracy, MatchesTheHighResolutionReferencePerKindOfPose) {
  const ReferenceSet reference = LoadReferenceJson(std::string(GF_TEST_DATA) + "/reference_bathhouse_hires.json");
  const Scene scene = MakeBathhouse();
  FieldOptions options = FieldOptions::FromScene(scene);
  options.view.width = 320;
  options.view.height = 240;
  options.threads = 2;
  const FieldEvaluator field(scene, options);
  std::map<PoseKind, std::vector<double>> errors;
  for (const ReferencePose& r : reference.poses) {
    // The reference differentiates Φ_c of the texture chosen at 1280 × 960;
    // at a texture switch 320 × 240 may choose its neighbour, so the
    // gradient compared is that texture's (the side of the switch the
    // reference is on).
    GradientRequest request;
    request.texture = r.texture;
    const FieldSample s = field.EvaluateWithGradient(r.pose, request);
    for (const PoseGradient& g : {s.gradient, s.gradient_texture}) {
      EXPECT_TRUE(std::isfinite(g.d_dx) && std::isfinite(g.d_dy) && std::isfinite(g.d_dtheta)) << PoseKindName(r.kind);
    }
    errors[r.kind].push_back(ReferenceError(r, s.gradient_texture));
  }
  // Measured 2.9 %, 4.9 % and 5.9 % (docs/gradients.md); the bounds leave
  // room for the kernel's other instruction sets and for rounding.
  EXPECT_LT(Median(errors[PoseKind::kOpen]), 0.04);
  EXPECT_LT(Median(errors[PoseKind::kSilhouette]), 0.10);
  EXPECT_LT(Median(errors[PoseKind::kTextureSwitch]), 0.10);
}

}  // namespace
}  // namespace gf
