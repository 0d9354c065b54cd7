// Guidance is stable by default on every kind of scene the suite has: the
// reference bathhouse (omnidirectional cameras, Φ → 0 on a camera), the same
// room seen by pinhole cameras and brought in by ImportReconstruction (Φ
// never near 0: pixels outside every photo count C_invisible), each walked
// with the default GuidanceOptions at the paper's α and at the field-scaled
// α the tools choose. No step's correction exceeds the default caps, and no
// step moves the visitor farther than its own speed plus the cap allows.

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/field/field.h"
#include "guidefield/planners/guidance.h"
#include "guidefield/planners/motion.h"
#include "guidefield/planners/scenario.h"
#include "guidefield/planners/simulation.h"
#include "guidefield/raycast/walkable.h"
#include "guidefield/scene/import.h"
#include "guidefield/scenes/bathhouse.h"
#include "guidefield/sources/analytic_field.h"
#include "scene_fixtures.h"

namespace gf {
namespace {

Scene PinholeImportedBathhouse() {
  const Scene bathhouse = MakeBathhouse();
  const std::vector<Camera> cameras = test::PinholeBathhouseCameras(1.6, 64, 48);
  ImportOptions options;
  options.camera_height_m = 1.6;
  ImportReport report;
  return ImportReconstruction(bathhouse.GetMesh(), cameras, options, SceneSettings{}, "pinhole bathhouse", &report);
}

void ExpectCappedWalks(const Scene& scene) {
  FieldOptions field_options = FieldOptions::FromScene(scene);
  field_options.view.width = 80;  // a coarser view: the cap does not depend on it
  field_options.view.height = 60;
  const FieldEvaluator field(scene, field_options);
  const AnalyticField source(field);
  const MotionModel motion(scene, field.GetRaycaster());
  const std::vector<Pose> starts = RandomWalkablePoses(scene, field.GetRaycaster(), 2, 11);
  ASSERT_EQ(starts.size(), 2u);
  GuidanceOptions defaults;  // the paper's α, capped
  GuidanceOptions scaled = defaults;
  scaled.alpha = FieldScaledAlpha(source, RandomWalkablePoses(scene, field.GetRaycaster(), 32, 3), defaults, 0.1);
  SimulationOptions sim;
  sim.dt_s = 1.0 / 30.0;
  for (const GuidanceOptions& options : {defaults, scaled}) {
    for (std::size_t w = 0; w < starts.size(); ++w) {
      GreedyGuidance guidance(source, options);
      const auto walk = MakeRandomWalk(starts[w], 100 + w, 3.0);
      const Trajectory t = Simulate(*walk, guidance, motion, field, sim);
      for (std::size_t k = 0; k + 1 < t.rows.size(); ++k) {
        const TrajectoryRow& r = t.rows[k];
        const double dx = r.output.vx_mps - r.input.vx_mps, dy = r.output.vy_mps - r.input.vy_mps;
        EXPECT_LE(std::hypot(dx, dy), options.max_correction_mps + 1e-9) << scene.Source() << " row " << k;
        EXPECT_LE(std::fabs(r.output.omega_dps - r.input.omega_dps), options.max_correction_dps + 1e-9);
        const double step = std::hypot(t.rows[k + 1].pose.x_m - r.pose.x_m, t.rows[k + 1].pose.y_m - r.pose.y_m);
        const double allowed = (std::hypot(r.input.vx_mps, r.input.vy_mps) + options.max_correction_mps) * sim.dt_s;
        EXPECT_LE(step, allowed + 1e-9) << scene.Source() << " alpha " << options.alpha << " row " << k;
      }
    }
  }
}

TEST(CappedWalks, ReferenceScene) { ExpectCappedWalks(MakeBathhouse()); }

TEST(CappedWalks, ImportedPinholeScene) { ExpectCappedWalks(PinholeImportedBathhouse()); }

}  // namespace
}  // namespace gf
