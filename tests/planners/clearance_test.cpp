#include "guidefield/planners/clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/core/random.h"
#include "guidefield/planners/lookahead.h"
#include "guidefield/sources/direct_field.h"
#include "scene_fixtures.h"
#include "test_fields.h"

namespace gf {
namespace {

// test::MakeBoxRoom: the room [0, 4]³ (walls facing inward), bounds
// [0.2, 3.8]², a pillar over x, y ∈ [2.6, 3.0]; eye height 1.5 m.
class BoxRoomClearance : public ::testing::Test {
 protected:
  BoxRoomClearance()
      : scene_(test::MakeBoxRoom(4, {test::Omni(1, 1, 1.5)}, test::SmallViewSettings(8, 6, 70))),
        raycaster_(scene_.GetMesh()),
        motion_(scene_, raycaster_),
        map_(motion_, 0.05) {}

  // free(x, y) of the room by its geometry: the nearest wall or the pillar,
  // less the body's reach (0.2 m + 1 mm skin), or the bounds' edge.
  static double FreeByHand(double x, double y) {
    const double dx = std::max({2.6 - x, 0.0, x - 3.0});
    const double dy = std::max({2.6 - y, 0.0, y - 3.0});
    // Inside the pillar, minus the way out.
    const double pillar = dx > 0.0 || dy > 0.0 ? std::hypot(dx, dy) : -std::min({x - 2.6, 3.0 - x, y - 2.6, 3.0 - y});
    const double surface = std::min({x, 4.0 - x, y, 4.0 - y, pillar});
    const double bounds = std::min({x - 0.2, 3.8 - x, y - 0.2, 3.8 - y});
    return std::min(surface - 0.201, bounds);
  }

  Scene scene_;
  Raycaster raycaster_;
  MotionModel motion_;
  ClearanceMap map_;
};

TEST_F(BoxRoomClearance, MatchesTheRoomsGeometryWithinTheSpacing) {
  SeededRandom random(7);
  double worst = 0.0;
  for (int i = 0; i < 500; ++i) {
    const double x = 0.2 + 3.6 * random.Uniform(), y = 0.2 + 3.6 * random.Uniform();
    worst = std::max(worst, std::fabs(map_.Free(x, y) - FreeByHand(x, y)));
  }
  // Bilinear interpolation of a distance sampled every 5 cm; the 64 rays
  // see a corner up to a chord's error later.
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(map_.Free(1.5, 1.5), 1.0);
}

TEST_F(BoxRoomClearance, IsZeroWhereTheMotionModelStopsTheVisitor) {
  // Walk east into the pillar's west face, and south into the bounds.
  for (const auto& [start, velocity] : {std::pair<Pose, Velocity>{{1.5, 2.8, 0.0}, {1.0, 0.0, 0.0}},
                                        std::pair<Pose, Velocity>{{1.0, 1.0, 0.0}, {0.0, -1.0, 0.0}}}) {
    Pose p = start;
    ASSERT_GT(map_.Free(p.x_m, p.y_m), 0.3);
    for (int i = 0; i < 300; ++i) p = motion_.Step(p, velocity, 0.01).pose;
    EXPECT_NEAR(map_.Free(p.x_m, p.y_m), 0.0, 0.02) << "stopped at " << p.x_m << ", " << p.y_m;
  }
}

TEST_F(BoxRoomClearance, SlopePointsAwayFromWallsAndBackIntoTheGrid) {
  double gx = 0.0, gy = 0.0;
  map_.Free(2.2, 2.8, &gx, &gy);  // west of the pillar: free grows westward
  EXPECT_LT(gx, -0.5);
  const double outside = map_.Free(-1.0, 2.0, &gx, &gy);
  EXPECT_LT(outside, -1.0);
  EXPECT_EQ(gx, 1.0);
  // The slope is the derivative of the value (central differences inside a cell).
  const double h = 1e-5;
  double sx = 0.0, sy = 0.0;
  map_.Free(1.012, 0.537, &sx, &sy);
  EXPECT_NEAR(sx, (map_.Free(1.012 + h, 0.537) - map_.Free(1.012 - h, 0.537)) / (2 * h), 1e-6);
  EXPECT_NEAR(sy, (map_.Free(1.012, 0.537 + h) - map_.Free(1.012, 0.537 - h)) / (2 * h), 1e-6);
}

TEST_F(BoxRoomClearance, RejectsABadSpacing) {
  EXPECT_THROW(ClearanceMap(motion_, 0.0), InputError);
  EXPECT_THROW(ClearanceMap(motion_, std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW(ClearanceMap(motion_, 1e-4), InputError);  // 36,000² cells
}

// Φ = a·|(x, y) − (2.8, 2.8)|², lowest inside the pillar: a planner without
// walls plans into it.
FormulaField PillarPull(double a = 2.0) {
  return FormulaField(
      "pillar", [a](const Pose& p) { return a * ((p.x_m - 2.8) * (p.x_m - 2.8) + (p.y_m - 2.8) * (p.y_m - 2.8)); },
      [a](const Pose& p) { return PoseGradient{2 * a * (p.x_m - 2.8), 2 * a * (p.y_m - 2.8), 0.0}; });
}

// The deepest the plan's rollout reaches past the free space (m, ≥ 0).
double DeepestReach(const ClearanceMap& map, const LookaheadDiagnostics& d, double dt) {
  Pose s = d.problem.start;
  double deepest = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < d.plan.size(); ++k) {
    s.x_m += (d.problem.input[k].vx_mps + d.plan[k].vx_mps) * dt;
    s.y_m += (d.problem.input[k].vy_mps + d.plan[k].vy_mps) * dt;
    deepest = std::max(deepest, -map.Free(s.x_m, s.y_m));
  }
  return deepest;
}

TEST_F(BoxRoomClearance, TheBarrierKeepsTheRolloutOutOfThePillar) {
  const FormulaField field = PillarPull();
  LookaheadOptions o;
  o.lambda_reversal = 0.0;
  o.horizon_s = 2.0;
  o.max_correction_mps = 0.5;
  o.max_iterations = 50;
  // Standing 0.25 m west of where the body would stop at the pillar, pulled
  // toward its centre.
  const PlannerState state{{2.149, 2.8, 0.0}, 0.0};
  LookaheadPlanner free_planner(field, nullptr, nullptr, o);
  LookaheadPlanner walled(field, nullptr, &map_, o);
  free_planner.Step(state, {});
  walled.Step(state, {});
  EXPECT_GT(DeepestReach(map_, free_planner.Diagnostics(), 0.1), 0.2);  // plans into the pillar
  // The barrier's balance: 2·λ_wall·p = ∂Φ/∂x·dt, at most 4·0.65·0.1 (summed
  // over the knots behind, at most 10×): p ≤ 13 cm into the 5 cm margin is
  // the worst case; the test asks for less than the margin's far side + 8 cm.
  EXPECT_LT(DeepestReach(map_, walled.Diagnostics(), 0.1), 0.08);
}

TEST_F(BoxRoomClearance, CostGradientMatchesDifferencesOfTheCostWithTheBarrier) {
  const FormulaField field = PillarPull();
  LookaheadOptions o;
  o.lambda_reversal = 0.0;
  o.max_correction_mps = 0.5;
  // Walking north-east toward the pillar's south-west corner (free has a
  // slope in x and y there), the own path 0.1 m behind on each axis. Knots
  // 2 cm apart per axis from (2.253, 2.2545): none on a cell line of the
  // 5 cm grid, where the bilinear map has a kink.
  LookaheadProblem problem;
  problem.start = {2.253, 2.2545, 0.0};
  problem.input.assign(10, {0.2, 0.2, 0.0});
  problem.own_input = problem.input;
  problem.start_deviation = {0.1, 0.1, 0.0};
  problem.walls = &map_;
  std::vector<Velocity> u(10);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = {0.05 + 0.01 * k, 0.02 * k, 0.0};
  LookaheadProblem open = problem;
  open.walls = nullptr;
  // The barrier is live: J with the walls exceeds J without.
  ASSERT_GT(LookaheadCost(field, o, problem, u), LookaheadCost(field, o, open, u) + 1e-4);
  test::ExpectCostGradientMatchesDifferences(field, o, problem, u, 1e-6, 1e-6);
}

}  // namespace
}  // namespace gf
