// RunComparison hands every walk to the caller's true-error measure and
// reports it beside mean Φ: checked with a measure whose answer is known
// from the walk itself (its row count), on the reference scene's geometry.

#include "guidefield/planners/comparison.h"

#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "guidefield/raycast/raycaster.h"
#include "guidefield/scenes/bathhouse.h"
#include "test_fields.h"

namespace gf {
namespace {

// Every view Φ = 0.05 with texture 0.
class ConstantJudge final : public ViewJudge {
 public:
  ViewScore JudgeView(const Pose&, TextureSelection) const override { return ViewScore{0.05, 0, 0.05}; }
};

TEST(Comparison, TrueErrorOfEveryWalkIsReportedBesideMeanPhi) {
  const Scene scene = MakeBathhouse();
  const Raycaster raycaster(scene.GetMesh());
  const MotionModel motion(scene, raycaster);
  const FormulaField field = test::ConstantField();
  const ConstantJudge judge;
  std::vector<GuidanceMethod> methods = {
      {"also_none", [&](const Scenario&) { return std::unique_ptr<Planner>(new NoGuidance(field)); }}};
  ComparisonOptions options;
  options.walks = 2;
  // A measure known from the walk alone: a thousandth of its row count.
  options.true_error = [](const Trajectory& walk) -> std::optional<double> { return 1e-3 * walk.rows.size(); };
  const ComparisonResult result = RunComparison(methods, field, motion, judge, options);
  for (const char* scenario : {"scene1", "scene2"}) {
    const std::size_t rows = result.walks.at(scenario).at(kUnguidedMethod).rows.size();
    for (const char* method : {kUnguidedMethod, "also_none"}) {
      const WalkComparison& c = result.table.at(scenario).at(method);
      ASSERT_TRUE(c.mean_true_error.has_value()) << scenario << " " << method;
      EXPECT_DOUBLE_EQ(*c.mean_true_error, 1e-3 * rows);
      EXPECT_DOUBLE_EQ(*c.mean_true_error_unguided, 1e-3 * rows);
    }
  }
  // The batch: the mean over its walks of each walk's measure, all present.
  ASSERT_TRUE(result.table.at("batch").at("also_none").mean_true_error.has_value());
  EXPECT_GT(*result.table.at("batch").at("also_none").mean_true_error, 0.0);
  EXPECT_DOUBLE_EQ(*result.table.at("batch").at("also_none").mean_true_error,
                   *result.table.at("batch").at(kUnguidedMethod).mean_true_error);

  // Without a measure, nothing is reported.
  options.true_error = nullptr;
  const ComparisonResult plain = RunComparison(methods, field, motion, judge, options);
  EXPECT_FALSE(plain.table.at("scene1").at("also_none").mean_true_error.has_value());
  EXPECT_FALSE(plain.table.at("batch").at("also_none").mean_true_error.has_value());
}

}  // namespace
}  // namespace gf
