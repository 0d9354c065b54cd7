#include "guidefield/planners/simulation.h"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/planners/guidance.h"
#include "guidefield/sources/cache.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/sources/finite_difference.h"
#include "guidefield/sources/global_surrogate.h"
#include "guidefield/sources/grid.h"
#include "guidefield/sources/local_surrogate.h"
#include "guidefield/sources/sampling.h"
#include "guidefield/store/fingerprint.h"
#include "scene_fixtures.h"
#include "test_fields.h"
#include "test_util.h"

namespace gf {
namespace {

using test::ConstantInput;

struct Room {
  Scene scene = test::MakeBoxRoom(6, {test::Omni(1.0, 1.0, 1.5), test::Omni(3.0, 1.2, 1.5), test::Omni(1.2, 3.2, 1.5)},
                                  test::SmallViewSettings(32, 24, 70));
  FieldEvaluator field{scene, [this] {
                         FieldOptions o = FieldOptions::FromScene(scene);
                         o.threads = 1;
                         return o;
                       }()};
  DirectField direct{field};
  MotionModel motion{scene, field.GetRaycaster()};
};

Room& GetRoom() {
  static Room room;
  return room;
}

TEST(Simulation, RowsStartAtZeroWithTheStartPoseAndFollowTheInput) {
  Room& room = GetRoom();
  NoGuidance none(room.direct);
  const ConstantInput input({1.0, 1.0, 0.0}, {0.5, 0.0, 10.0}, 1.0);
  SimulationOptions options;
  options.dt_s = 0.1;
  const Trajectory t = Simulate(input, none, room.motion, room.field, options);
  ASSERT_EQ(t.rows.size(), 11u);  // t = 0, 0.1, ..., 1.0
  EXPECT_EQ(t.rows[0].t_s, 0.0);
  EXPECT_EQ(t.rows[0].pose.x_m, 1.0);
  // Explicit Euler with no guidance: x = 1 + 0.5·t, θ = 10·t.
  EXPECT_NEAR(t.rows[10].pose.x_m, 1.5, 1e-9);
  EXPECT_NEAR(t.rows[10].pose.theta_deg, 10.0, 1e-9);
  // Φ of the rendered view is the selected texture's Φ_c.
  const FieldSample s = room.field.Evaluate(t.rows[4].pose);
  EXPECT_EQ(t.rows[4].phi, s.per_texture[t.rows[4].texture]);
  EXPECT_EQ(t.rows[4].texture, s.texture);
}

TEST(Simulation, UnguidedConditionUsesTheNearestTexture) {
  Room& room = GetRoom();
  NoGuidance none(room.direct);
  const ConstantInput input({1.5, 1.5, 30.0}, {0.2, 0.1, 0.0}, 0.5);
  SimulationOptions options;
  options.dt_s = 0.1;
  options.texture = TextureSelection::kNearest;
  const Trajectory t = Simulate(input, none, room.motion, room.field, options);
  for (const TrajectoryRow& row : t.rows) {
    const FieldSample s = room.field.Evaluate(row.pose);
    EXPECT_EQ(row.texture, s.nearest_texture);
    EXPECT_EQ(row.phi, s.phi_nearest);
  }
}

TEST(Simulation, AWallStopsTheUserAndTheBoundsHold) {
  Room& room = GetRoom();
  NoGuidance none(room.direct);
  // Straight at the wall x = 4 at 2 m/s for 2 s: would reach x = 5.
  const ConstantInput input({3.0, 1.0, 0.0}, {2.0, 0.0, 0.0}, 2.0);
  SimulationOptions options;
  const Trajectory t = Simulate(input, none, room.motion, room.field, options);
  bool blocked = false;
  for (const TrajectoryRow& row : t.rows) {
    EXPECT_LE(row.pose.x_m, room.scene.Settings().bounds.xmax);
    EXPECT_LE(row.pose.x_m, 4.0 - room.motion.Options().body_radius_m + 1e-9);
    blocked = blocked || row.blocked;
  }
  EXPECT_TRUE(blocked);
}

// A planner that pushes the visitor at a constant velocity and records the
// own path the simulator hands it.
class PushAndRecord final : public Planner {
 public:
  explicit PushAndRecord(Velocity push) : push_(push) {}
  std::string Name() const override { return "push"; }
  PlannerOutput Step(const PlannerState& state, const Velocity& input) override {
    seen.push_back(state);
    PlannerOutput out;
    out.correction = push_;
    out.output = {input.vx_mps + push_.vx_mps, input.vy_mps + push_.vy_mps, input.omega_dps + push_.omega_dps};
    return out;
  }
  std::vector<PlannerState> seen;

 private:
  Velocity push_;
};

TEST(Simulation, HandsThePlannerTheUnguidedOwnPath) {
  Room& room = GetRoom();
  // Own input (0.3, 0, 5) from (1, 1, 0); the planner adds (0, 0.2, 0), so the
  // guided walk drifts 0.2 m/s in y while the own path stays on y = 1.
  PushAndRecord planner({0.0, 0.2, 0.0});
  const ConstantInput input({1.0, 1.0, 0.0}, {0.3, 0.0, 5.0}, 1.0);
  SimulationOptions options;
  options.dt_s = 0.1;
  const Trajectory t = Simulate(input, planner, room.motion, room.field, options);
  ASSERT_EQ(planner.seen.size(), t.rows.size());
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const PlannerState& s = planner.seen[k];
    ASSERT_TRUE(s.own_path.has_value());
    const double time = 0.1 * static_cast<double>(k);
    EXPECT_NEAR(s.own_path->pose.x_m, 1.0 + 0.3 * time, 1e-9);
    EXPECT_NEAR(s.own_path->pose.y_m, 1.0, 1e-9);
    EXPECT_NEAR(s.own_path->pose.theta_deg, 5.0 * time, 1e-9);
    EXPECT_NEAR(s.own_path->input.vx_mps, 0.3, 1e-12);
    EXPECT_NEAR(s.pose.y_m - s.own_path->pose.y_m, 0.2 * time, 1e-9);  // the guided walk's drift
  }
}

// Into the wall x = 4 at 2 m/s: the own path meets the same wall as the walk.
TEST(Simulation, TheOwnPathStopsAtWallsToo) {
  Room& room = GetRoom();
  PushAndRecord planner({0.0, 0.0, 0.0});
  const ConstantInput input({3.0, 1.0, 0.0}, {2.0, 0.0, 0.0}, 1.0);
  const Trajectory t = Simulate(input, planner, room.motion, room.field, {});
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    EXPECT_LE(planner.seen[k].own_path->pose.x_m, 4.0 - room.motion.Options().body_radius_m + 1e-9);
    EXPECT_EQ(planner.seen[k].own_path->pose.x_m, t.rows[k].pose.x_m);  // no guidance: the same walk
  }
}

// Every gradient source, every time step from 1/30 to 1/240 s: the guided
// walk stays finite, inside the bounds, and each step's correction finite.
TEST(SimulationStability, FiniteAndBoundedForEverySourceAndTimeStep) {
  Room& room = GetRoom();
  const std::uint64_t fingerprint = FieldFingerprint(room.scene, room.field.Options());
  CachedField cache(room.direct, fingerprint);
  FdOptions ridders_options;
  ridders_options.scheme = FdScheme::kRidders;
  ridders_options.step_m = 0.05;
  ridders_options.step_deg = 5.0;
  FiniteDifference ridders(cache, ridders_options);
  LocalSurrogate local(cache, LocalSurrogateOptions{});
  GridOptions grid_options;
  grid_options.columns = grid_options.rows = 10;
  grid_options.headings = 12;
  grid_options.spacing_m = 0.4;
  SampledGrid grid(room.direct, room.scene.Settings().bounds, grid_options, fingerprint);
  GlobalSurrogateOptions global_options;
  global_options.coarse = {1.0, 60.0};
  global_options.max_levels = 1;
  const GlobalSurrogate global = GlobalSurrogate::Fit(
      SampleField(cache, RandomWalkablePoses(room.scene, room.field.GetRaycaster(), 1500, 3), "samples", {}),
      room.scene.Settings().bounds, global_options, fingerprint);
  const FieldSource* sources[] = {&room.direct, &cache, &ridders, &local, &grid, &global};
  const Bounds& b = room.scene.Settings().bounds;
  for (const FieldSource* source : sources) {
    for (double dt : {1.0 / 30, 1.0 / 90, 1.0 / 240}) {
      GreedyGuidance greedy(*source);  // the paper's constants
      const ConstantInput input({1.2, 1.4, 45.0}, {0.4, 0.3, -20.0}, 0.5);
      SimulationOptions options;
      options.dt_s = dt;
      const Trajectory t = Simulate(input, greedy, room.motion, room.field, options);
      for (const TrajectoryRow& row : t.rows) {
        ASSERT_TRUE(std::isfinite(row.pose.x_m) && std::isfinite(row.pose.y_m) && std::isfinite(row.pose.theta_deg))
            << source->Name() << " dt " << dt;
        ASSERT_TRUE(std::isfinite(row.output.vx_mps) && std::isfinite(row.output.vy_mps) &&
                    std::isfinite(row.output.omega_dps));
        EXPECT_TRUE(b.Contains(row.pose.x_m, row.pose.y_m)) << source->Name();
        EXPECT_GE(row.pose.theta_deg, 0.0);
        EXPECT_LT(row.pose.theta_deg, 360.0);
      }
    }
  }
}

TEST(Simulation, DeterministicForASeed) {
  Room& room = GetRoom();
  GreedyGuidance greedy(room.direct);
  const auto walk = MakeRandomWalk({1.5, 1.5, 0.0}, 42, 1.0);
  SimulationOptions options;
  const Trajectory a = Simulate(*walk, greedy, room.motion, room.field, options);
  const Trajectory b = Simulate(*walk, greedy, room.motion, room.field, options);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    EXPECT_EQ(a.rows[k].pose.x_m, b.rows[k].pose.x_m);
    EXPECT_EQ(a.rows[k].pose.y_m, b.rows[k].pose.y_m);
    EXPECT_EQ(a.rows[k].pose.theta_deg, b.rows[k].pose.theta_deg);
    EXPECT_EQ(a.rows[k].phi, b.rows[k].phi);
  }
}

TEST(WalkComparison, MeasuresByHand) {
  Trajectory guided, unguided;
  guided.dt_s = unguided.dt_s = 0.5;
  for (int k = 0; k < 3; ++k) {
    TrajectoryRow g, u;
    g.t_s = u.t_s = 0.5 * k;
    u.pose = {static_cast<double>(k), 0.0, 0.0};
    g.pose = {static_cast<double>(k), 0.1 * k, 10.0 * k};
    g.phi = 0.01 * (k + 1);   // 0.01, 0.02, 0.03
    u.phi = 0.015;            // guided is worse at k = 1, 2
    g.input = {1.0, 0.0, 0.0};
    g.output = {1.0, k % 2 ? -0.2 : 0.2, 0.0};  // y correction +0.2, −0.2, +0.2: two flips
    guided.rows.push_back(g);
    unguided.rows.push_back(u);
  }
  const WalkComparison c = CompareWalks(guided, unguided);
  EXPECT_NEAR(c.mean_phi, 0.02, 1e-15);
  EXPECT_NEAR(c.mean_phi_unguided, 0.015, 1e-15);
  EXPECT_NEAR(c.reversal_fraction, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(c.mean_deviation_m, 0.1, 1e-15);  // (0 + 0.1 + 0.2) / 3
  EXPECT_NEAR(c.final_deviation_m, 0.2, 1e-15);
  EXPECT_NEAR(c.final_heading_difference_deg, 20.0, 1e-12);
  EXPECT_NEAR(c.chatter_per_s, 2.0 / 1.0, 1e-12);  // two flips in 1 s
  EXPECT_NEAR(c.max_step_correction_m, 0.2 * 0.5, 1e-15);
}

}  // namespace
}  // namespace gf
