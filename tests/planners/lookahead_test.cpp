#include "guidefield/planners/lookahead.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "guidefield/sources/direct_field.h"
#include "test_fields.h"

namespace gf {
namespace {

FormulaField Constant() { return test::ConstantField(); }
FormulaField Bowl() { return test::BowlField(); }

// Φ with a heading term too, so that every component of the correction matters:
// Φ = 0.1·(x − 1)² + 0.05·(y + 0.5)² + 1e-5·(θ − 90)² near θ = 90.
FormulaField Tilted() {
  return FormulaField(
      "tilted",
      [](const Pose& p) {
        const double dth = AngleDifferenceDegrees(p.theta_deg, 90.0);
        return 0.1 * (p.x_m - 1.0) * (p.x_m - 1.0) + 0.05 * (p.y_m + 0.5) * (p.y_m + 0.5) + 1e-5 * dth * dth;
      },
      [](const Pose& p) {
        const double dth = AngleDifferenceDegrees(p.theta_deg, 90.0);
        return PoseGradient{0.2 * (p.x_m - 1.0), 0.1 * (p.y_m + 0.5), 2e-5 * dth};
      });
}

LookaheadOptions WithSolver(LookaheadSolver solver) {
  LookaheadOptions o;
  o.solver = solver;
  o.lambda_reversal = 0.0;
  return o;
}

double Norm(const Velocity& v) { return std::sqrt(v.vx_mps * v.vx_mps + v.vy_mps * v.vy_mps + v.omega_dps * v.omega_dps); }

std::vector<Velocity> Zeros(std::size_t n) { return std::vector<Velocity>(n); }

TEST(LookaheadOptions, RejectsAnAnchorRadiusThatReachesTheHeadingWrap) {
  LookaheadOptions o;
  o.anchor_radius_m = kMaxAnchorRadiusM;  // 1.8 m: 180° in the pose metric
  EXPECT_THROW(o.Validate("t"), InputError);
  o.anchor_radius_m = 1.7;
  EXPECT_NO_THROW(o.Validate("t"));
}

TEST(LookaheadOptions, RejectsABadHorizonAndBadWeights) {
  LookaheadOptions o;
  EXPECT_NO_THROW(o.Validate("test"));
  EXPECT_EQ(o.Knots(), 10);
  o.horizon_s = 0.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  const FormulaField field = Constant();
  EXPECT_THROW(LookaheadPlanner(field, o), InputError);
  o = {};
  o.horizon_s = -1.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.lambda_dev = std::nan("");
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.lambda_smooth = INFINITY;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.lambda_u = -0.1;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.max_correction_mps = 0.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.dt_plan_s = 2.0;  // longer than the horizon
  EXPECT_THROW(o.Validate("test"), InputError);
}

// One knot of 0.5 s from (0, 0, 0) with input (1, 0, 10): λ_dev 2, λ_u 3,
// λ_smooth 5, no reversal term, 100° per metre.
LookaheadOptions OneKnotOptions() {
  LookaheadOptions o;
  o.horizon_s = 0.5;
  o.dt_plan_s = 0.5;
  o.lambda_dev = 2.0;
  o.lambda_u = 3.0;
  o.lambda_smooth = 5.0;
  o.lambda_reversal = 0.0;
  o.degrees_per_metre = 100.0;
  return o;
}
LookaheadProblem OneKnotProblem() {
  LookaheadProblem problem;
  problem.start = {0.0, 0.0, 0.0};
  problem.input = {{1.0, 0.0, 10.0}};
  return problem;
}

TEST(LookaheadCost, MatchesTheFormulaByHand) {
  // OneKnotProblem with correction (0.2, −0.4, 20): s_1 = (0.6, −0.2, 15);
  // deviation dt·u = (0.1, −0.2, 10°).
  const LookaheadOptions o = OneKnotOptions();
  const FormulaField bowl = Bowl();
  LookaheadProblem problem = OneKnotProblem();
  problem.previous_correction = {0.1, 0.0, 0.0};
  const double phi = (0.6 - 2.0) * (0.6 - 2.0) + (-0.2 - 1.0) * (-0.2 - 1.0);
  const double theta_m = 1.0 / 100.0;
  const double dev2 = 0.01 + 0.04 + (10.0 * theta_m) * (10.0 * theta_m);
  const double u2 = 0.04 + 0.16 + (20.0 * theta_m) * (20.0 * theta_m);
  const double du2 = 0.01 + 0.16 + (20.0 * theta_m) * (20.0 * theta_m);
  const double expected = phi * 0.5 + 2.0 * dev2 + 3.0 * u2 + 5.0 * du2;
  EXPECT_NEAR(LookaheadCost(bowl, o, problem, {{0.2, -0.4, 20.0}}), expected, 1e-12);
  EXPECT_THROW(LookaheadCost(bowl, o, problem, Zeros(2)), InputError);
}

TEST(LookaheadCost, OwnPathDeviationAndReversalByHand) {
  // Two knots of 0.5 s. The visitor stands 0.3 m east and 6° left of their own
  // path (start_deviation), walks (1, 0, 0) where the own path walks
  // (0.8, 0, 0), and is corrected by u_0 = (0, 0.2, 0), u_1 = (−0.2, 0, 12).
  LookaheadOptions o;
  o.horizon_s = 1.0;
  o.dt_plan_s = 0.5;
  o.lambda_dev = 2.0;
  o.lambda_u = 0.0;
  o.lambda_smooth = 0.0;
  o.lambda_reversal = 7.0;
  o.degrees_per_metre = 300.0;
  const FormulaField bowl = Bowl();  // Φ = (x − 2)² + (y − 1)²
  LookaheadProblem problem;
  problem.start = {1.3, 0.0, 6.0};
  problem.start_deviation = {0.3, 0.0, 6.0};
  problem.input = {{1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  problem.own_input = {{0.8, 0.0, 0.0}, {0.8, 0.0, 0.0}};
  // Rollout: s_1 = (1.8, 0.1, 6), s_2 = (2.2, 0.1, 12).
  // Own path from (1.0, 0, 0): (1.4, 0, 0), (1.8, 0, 0).
  // Deviations: d_1 = (0.3 + 0.5·0.2, 0 + 0.1, 6) = (0.4, 0.1, 6);
  //             d_2 = (0.4 + 0.5·(0.2 − 0.2), 0.1, 6 + 6) = (0.4, 0.1, 12).
  const double phi1 = 0.2 * 0.2 + 0.9 * 0.9;
  const double phi2 = 0.2 * 0.2 + 0.9 * 0.9;
  const double own1 = 0.6 * 0.6 + 1.0;
  const double own2 = 0.2 * 0.2 + 1.0;
  const double d1 = 0.16 + 0.01 + (6.0 / 300.0) * (6.0 / 300.0);
  const double d2 = 0.16 + 0.01 + (12.0 / 300.0) * (12.0 / 300.0);
  const double worse1 = std::max(0.0, phi1 - own1);  // 0: better than the own path
  const double worse2 = phi2 - own2;                 // 0.81 + 0.04 − 1.04 < 0 too
  ASSERT_EQ(worse1, 0.0);
  const double expected = (phi1 + phi2) * 0.5 + 2.0 * (d1 + d2) + 7.0 * std::max(0.0, worse2) * std::max(0.0, worse2);
  const std::vector<Velocity> u = {{0.0, 0.2, 0.0}, {-0.2, 0.0, 12.0}};
  EXPECT_NEAR(LookaheadCost(bowl, o, problem, u), expected, 1e-12);
  // Where the rollout's view is worse than the own path's, the hinge charges:
  // the own path now runs through the bowl's minimum (2, 1).
  problem.start_deviation = {-0.7, -1.0, 6.0};  // own path from (2.0, 1.0, 0)
  problem.own_input = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  // Deviations: d_1 = (−0.7 + 0.5·1.0, −1.0 + 0.1, 6) = (−0.2, −0.9, 6);
  //             d_2 = (−0.2 + 0.5·0.8, −0.9, 12) = (0.2, −0.9, 12).
  const double e1 = 0.04 + 0.81 + (6.0 / 300.0) * (6.0 / 300.0);
  const double e2 = 0.04 + 0.81 + (12.0 / 300.0) * (12.0 / 300.0);
  const double hinge = 7.0 * (phi1 * phi1 + phi2 * phi2);  // Φ on the own path is 0
  EXPECT_NEAR(LookaheadCost(bowl, o, problem, u), (phi1 + phi2) * 0.5 + 2.0 * (e1 + e2) + hinge, 1e-12);
  problem.own_input = {{0.0, 0.0, 0.0}};  // one own input for two knots
  EXPECT_THROW(LookaheadCost(bowl, o, problem, u), InputError);
}

TEST(LookaheadCost, PositionDeviationWeightsByHand) {
  // MatchesTheFormulaByHand's knot with a weight of 3 on the position
  // deviation (0.1, −0.2): the heading's (10°) keeps weight 1.
  LookaheadOptions o = OneKnotOptions();
  o.lambda_u = 0.0;
  o.lambda_smooth = 0.0;
  const FormulaField bowl = Bowl();
  LookaheadProblem problem = OneKnotProblem();
  const double phi = (0.6 - 2.0) * (0.6 - 2.0) + (-0.2 - 1.0) * (-0.2 - 1.0);
  const double theta2 = (10.0 / 100.0) * (10.0 / 100.0);
  const std::vector<Velocity> u = {{0.2, -0.4, 20.0}};
  problem.position_deviation_weight = {3.0};
  EXPECT_NEAR(LookaheadCost(bowl, o, problem, u), phi * 0.5 + 2.0 * (3.0 * (0.01 + 0.04) + theta2), 1e-12);
  test::ExpectCostGradientMatchesDifferences(bowl, o, problem, u, 1e-6, 1e-6);
  problem.position_deviation_weight = {3.0, 1.0};  // two weights for one knot
  EXPECT_THROW(LookaheadCost(bowl, o, problem, u), InputError);
  problem.position_deviation_weight = {-1.0};
  EXPECT_THROW(LookaheadCost(bowl, o, problem, u), InputError);
}

TEST(LookaheadPlanner, LinearPriceWeighsEachKnotByTheWarmStartsDeviation) {
  // A constant field; the visitor 0.05 m north of their own path, which
  // walks 0.1 m/s further north than the visitor's input. The first Step's
  // warm start (no correction) is then d_k = 0.05 − 0.1·k·dt_plan off at
  // knot k = 1 … N (0.04, 0.03, …, then through 0 and south), and each weight
  // is d_ref / (2·max(|d_k|, floor)).
  const FormulaField field = Constant();
  LookaheadOptions o = WithSolver(LookaheadSolver::kCeres);
  o.deviation_price = DeviationPrice::kLinear;
  o.deviation_reference_m = 0.1;
  const Velocity input{0.5, 0.0, 0.0}, own_input{0.5, 0.1, 0.0};
  LookaheadPlanner planner(field, o);
  planner.Step({{1.0, 2.05, 0.0}, 0.0, OwnPath{{1.0, 2.0, 0.0}, own_input}}, input);
  const std::vector<double>& weights = planner.Diagnostics().problem.position_deviation_weight;
  ASSERT_EQ(weights.size(), static_cast<std::size_t>(o.Knots()));
  for (int k = 1; k <= o.Knots(); ++k) {
    const double d = std::fabs(0.05 - 0.1 * k * o.dt_plan_s);
    EXPECT_NEAR(weights[static_cast<std::size_t>(k - 1)], 0.1 / (2.0 * std::max(d, kLinearPriceFloorM)), 1e-9)
        << "knot " << k;
  }
  // Squared (the default): no weights.
  LookaheadPlanner squared(field, WithSolver(LookaheadSolver::kCeres));
  squared.Step({{1.0, 2.05, 0.0}, 0.0, OwnPath{{1.0, 2.0, 0.0}, own_input}}, input);
  EXPECT_TRUE(squared.Diagnostics().problem.position_deviation_weight.empty());
  for (double bad : {0.0, -1.0, 1e300}) {
    o.deviation_reference_m = bad;
    EXPECT_THROW(LookaheadPlanner(field, o), InputError) << bad;
  }
}

TEST(LookaheadPlanner, SteersBackTowardTheOwnPathOnAConstantField) {
  // Nothing to gain from Φ: the only reason to correct is the 0.4 m the
  // visitor has already been led east of their own path.
  const FormulaField field = Constant();
  const OwnPath own{{1.0, 2.0, 30.0}, {0.5, 0.0, 0.0}};
  for (LookaheadSolver solver : {LookaheadSolver::kCeres, LookaheadSolver::kSampling}) {
    SCOPED_TRACE(LookaheadSolverName(solver));
    LookaheadPlanner planner(field, WithSolver(solver));
    const PlannerOutput out = planner.Step({{1.4, 2.0, 30.0}, 0.0, own}, {0.5, 0.0, 0.0});
    EXPECT_LT(out.correction.vx_mps, -0.05);  // westward, back toward the own path
    EXPECT_NEAR(out.correction.vy_mps, 0.0, 0.05);
    const LookaheadDiagnostics& d = planner.Diagnostics();
    EXPECT_DOUBLE_EQ(d.problem.start_deviation.dx_m, 0.4 + 0.0);
    EXPECT_LT(LookaheadCost(field, planner.Options(), d.problem, d.plan),
              LookaheadCost(field, planner.Options(), d.problem, Zeros(10)));
    // Without the anchor, the deviation already made is sunk: no correction.
    LookaheadOptions free = WithSolver(solver);
    free.anchor_to_own_path = false;
    LookaheadPlanner unanchored(field, free);
    EXPECT_LT(Norm(unanchored.Step({{1.4, 2.0, 30.0}, 0.0, own}, {0.5, 0.0, 0.0}).correction), 1e-9);
  }
}

TEST(LookaheadPlanner, DeviationWeightScalesWithTheOwnViewsPhi) {
  const FormulaField bowl = Bowl();  // Φ = (x − 2)² + (y − 1)²
  LookaheadOptions o = WithSolver(LookaheadSolver::kCeres);
  // Own path at (2, 0): Φ = 1 there; the visitor at the minimum (Φ = 0).
  const OwnPath own{{2.0, 0.0, 0.0}, {}};
  const std::pair<double, double> reference_and_scale[] = {{0.5, 0.5}, {2.0, 2.0}, {100.0, 4.0}, {0.01, 0.25}};
  for (const auto& [reference, scale] : reference_and_scale) {
    o.deviation_phi_reference = reference;
    LookaheadPlanner planner(bowl, o);
    planner.Step({{2.0, 1.0, 0.0}, 0.0, own}, {});
    EXPECT_DOUBLE_EQ(planner.Diagnostics().problem.deviation_weight_scale, scale) << reference;
  }
  // Without an own path, the Φ at the pose decides: 0.25 at (2.5, 1).
  o.deviation_phi_reference = 0.5;
  LookaheadPlanner planner(bowl, o);
  planner.Step({{2.5, 1.0, 0.0}, 0.0}, {});
  EXPECT_DOUBLE_EQ(planner.Diagnostics().problem.deviation_weight_scale, 2.0);
  o.deviation_phi_reference = 0.0;  // off: λ_dev as given
  LookaheadPlanner fixed(bowl, o);
  fixed.Step({{2.5, 1.0, 0.0}, 0.0, own}, {});
  EXPECT_DOUBLE_EQ(fixed.Diagnostics().problem.deviation_weight_scale, 1.0);
}

TEST(LookaheadPlanner, ConstantFieldGivesNoCorrection) {
  const FormulaField field = Constant();
  const Velocity input{0.5, -0.2, 15.0};
  for (LookaheadSolver solver : {LookaheadSolver::kCeres, LookaheadSolver::kSampling}) {
    SCOPED_TRACE(LookaheadSolverName(solver));
    LookaheadPlanner planner(field, WithSolver(solver));
    double t = 0.0;
    for (int step = 0; step < 5; ++step, t += 1.0 / 90.0) {
      const PlannerOutput out = planner.Step({{1.0, 2.0, 30.0}, t}, input);
      EXPECT_LT(Norm(out.correction), 1e-9);
      EXPECT_NEAR(out.output.vx_mps, input.vx_mps, 1e-9);
      EXPECT_NEAR(out.output.omega_dps, input.omega_dps, 1e-9);
      EXPECT_DOUBLE_EQ(out.phi, 0.05);
      const LookaheadDiagnostics& d = planner.Diagnostics();
      ASSERT_EQ(d.plan.size(), 10u);
      EXPECT_LE(LookaheadCost(field, planner.Options(), d.problem, d.plan),
                LookaheadCost(field, planner.Options(), d.problem, Zeros(10)) + 1e-15);
    }
  }
}

// Zero input; Euler integration of the planner's output at 30 Hz.
Pose WalkTheBowl(LookaheadSolver solver, double seconds) {
  const FormulaField field = Bowl();
  LookaheadOptions o = WithSolver(solver);
  o.max_correction_mps = 1.0;
  o.max_correction_dps = 30.0;
  LookaheadPlanner planner(field, o);
  const double dt = 1.0 / 30.0;
  Pose pose{0.0, 0.0, 0.0};
  for (double t = 0.0; t < seconds; t += dt) {
    const PlannerOutput out = planner.Step({pose, t}, {});
    pose.x_m += out.output.vx_mps * dt;
    pose.y_m += out.output.vy_mps * dt;
    pose.theta_deg = WrapDegrees(pose.theta_deg + out.output.omega_dps * dt);
  }
  return pose;
}

TEST(LookaheadPlanner, CeresReachesTheMinimumOfABowl) {
  const Pose end = WalkTheBowl(LookaheadSolver::kCeres, 15.0);
  EXPECT_LT(std::hypot(end.x_m - 2.0, end.y_m - 1.0), 0.1) << end.x_m << ", " << end.y_m;
}

TEST(LookaheadPlanner, SamplingReachesTheMinimumOfABowl) {
  const Pose end = WalkTheBowl(LookaheadSolver::kSampling, 15.0);
  EXPECT_LT(std::hypot(end.x_m - 2.0, end.y_m - 1.0), 0.1) << end.x_m << ", " << end.y_m;
}

TEST(LookaheadPlanner, CeresCostDoesNotIncreaseOverItsIterations) {
  const FormulaField field = Tilted();
  LookaheadPlanner planner(field, WithSolver(LookaheadSolver::kCeres));
  Pose pose{-0.5, 1.0, 60.0};
  const Velocity input{0.4, 0.1, -5.0};
  bool improved = false;
  for (int step = 0; step < 10; ++step) {
    const double t = step / 30.0;
    const PlannerOutput out = planner.Step({pose, t}, input);
    const LookaheadDiagnostics& d = planner.Diagnostics();
    ASSERT_GE(d.cost_history.size(), 2u);
    for (std::size_t i = 1; i < d.cost_history.size(); ++i) {
      EXPECT_LE(d.cost_history[i], d.cost_history[i - 1] + 1e-12) << "step " << step << " iteration " << i;
    }
    // The recorded cost is J of the returned plan, as LookaheadCost computes it.
    EXPECT_NEAR(d.cost_history.back(), LookaheadCost(field, planner.Options(), d.problem, d.plan), 1e-9);
    improved = improved || d.cost_history.back() < d.cost_history.front() - 1e-6;
    pose.x_m += out.output.vx_mps / 30.0;
    pose.y_m += out.output.vy_mps / 30.0;
    pose.theta_deg = WrapDegrees(pose.theta_deg + out.output.omega_dps / 30.0);
  }
  EXPECT_TRUE(improved);
}

TEST(LookaheadPlanner, CeresJacobiansMatchNumericOnes) {
  const FormulaField field = Tilted();
  LookaheadOptions o = WithSolver(LookaheadSolver::kCeres);
  o.check_gradients = true;
  LookaheadPlanner planner(field, o);
  // A pose away from the minimum, turning through the heading term's wrap.
  planner.Step({{-0.5, 1.0, 268.0}, 0.0}, {0.4, 0.1, -5.0});
  EXPECT_FALSE(planner.Diagnostics().solver_failed) << planner.Diagnostics().solver_message;
  EXPECT_GE(planner.Diagnostics().iterations, 1);
}

TEST(LookaheadPlanner, CeresJacobiansMatchNumericOnesWithTheOwnPathAndReversal) {
  const FormulaField field = Tilted();
  LookaheadOptions o = WithSolver(LookaheadSolver::kCeres);
  o.check_gradients = true;
  o.lambda_reversal = 50.0;
  o.max_iterations = 2;  // checked where the hinge is surely active, not at iterates near its kink
  // Bounds wide enough that the iterates stay off the cap on the applied
  // correction, which is a kink too (at the default 0.2 m/s the second
  // iterate reaches it and the numeric derivative straddles it).
  o.max_correction_mps = 0.5;
  o.max_correction_dps = 30.0;
  LookaheadPlanner planner(field, o);
  // The own path passes nearer the minimum (1, −0.5) than the visitor, so
  // every knot's view is worse than the own path's and the hinge is active
  // (away from its kink, where numeric derivatives would disagree).
  const OwnPath own{{0.2, 0.0, 80.0}, {0.3, -0.1, 2.0}};
  planner.Step({{-0.5, 1.0, 268.0}, 0.0, own}, {0.4, 0.1, -5.0});
  const LookaheadDiagnostics& d = planner.Diagnostics();
  EXPECT_FALSE(d.solver_failed) << d.solver_message;
  EXPECT_GE(d.iterations, 1);
  ASSERT_EQ(d.problem.own_input.size(), 10u);
  EXPECT_DOUBLE_EQ(d.problem.start_deviation.dx_m, -0.7);
  EXPECT_DOUBLE_EQ(d.problem.start_deviation.dtheta_deg, -172.0);  // 268 − 80 wrapped
}

TEST(LookaheadPlanner, SamplingCostDoesNotIncreaseAndBeatsTheWarmStart) {
  const FormulaField field = Tilted();
  LookaheadPlanner planner(field, WithSolver(LookaheadSolver::kSampling));
  const PlannerOutput out = planner.Step({{-0.5, 1.0, 60.0}, 0.0}, {0.4, 0.1, -5.0});
  const LookaheadDiagnostics& d = planner.Diagnostics();
  ASSERT_EQ(d.cost_history.size(), 4u);  // warm start + 3 iterations
  for (std::size_t i = 1; i < d.cost_history.size(); ++i) EXPECT_LE(d.cost_history[i], d.cost_history[i - 1]);
  EXPECT_LT(d.cost_history.back(), d.cost_history.front());
  EXPECT_NEAR(d.cost_history.back(), LookaheadCost(field, planner.Options(), d.problem, d.plan), 1e-12);
  EXPECT_GT(Norm(out.correction), 0.0);
}

std::vector<Velocity> SamplingOutputs(std::uint64_t seed) {
  const FormulaField field = Tilted();
  LookaheadOptions o = WithSolver(LookaheadSolver::kSampling);
  o.seed = seed;
  LookaheadPlanner planner(field, o);
  std::vector<Velocity> outputs;
  Pose pose{-0.5, 1.0, 60.0};
  for (int step = 0; step < 5; ++step) {
    const PlannerOutput out = planner.Step({pose, step / 30.0}, {0.4, 0.1, -5.0});
    outputs.push_back(out.output);
    pose.x_m += out.output.vx_mps / 30.0;
    pose.y_m += out.output.vy_mps / 30.0;
  }
  return outputs;
}

TEST(LookaheadPlanner, SamplingIsDeterministicForASeed) {
  const std::vector<Velocity> a = SamplingOutputs(7), b = SamplingOutputs(7), c = SamplingOutputs(8);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].vx_mps, b[i].vx_mps);
    EXPECT_EQ(a[i].vy_mps, b[i].vy_mps);
    EXPECT_EQ(a[i].omega_dps, b[i].omega_dps);
    differs = differs || a[i].vx_mps != c[i].vx_mps || a[i].vy_mps != c[i].vy_mps || a[i].omega_dps != c[i].omega_dps;
  }
  EXPECT_TRUE(differs);
}

TEST(LookaheadPlanner, ResetRestartsTheSamplingSequence) {
  const FormulaField field = Tilted();
  LookaheadPlanner planner(field, WithSolver(LookaheadSolver::kSampling));
  const PlannerOutput first = planner.Step({{-0.5, 1.0, 60.0}, 0.0}, {0.4, 0.1, -5.0});
  planner.Step({{-0.4, 1.0, 60.0}, 0.1}, {0.4, 0.1, -5.0});
  planner.Reset();
  const PlannerOutput again = planner.Step({{-0.5, 1.0, 60.0}, 0.0}, {0.4, 0.1, -5.0});
  EXPECT_EQ(first.output.vx_mps, again.output.vx_mps);
  EXPECT_EQ(first.output.omega_dps, again.output.omega_dps);
}

TEST(LookaheadPlanner, CorrectionNeverExceedsTheBounds) {
  // A steep bowl far away pushes both solvers against the bounds.
  const FormulaField field = Bowl();
  for (LookaheadSolver solver : {LookaheadSolver::kCeres, LookaheadSolver::kSampling}) {
    SCOPED_TRACE(LookaheadSolverName(solver));
    LookaheadOptions o = WithSolver(solver);
    o.max_correction_mps = 0.3;
    o.max_correction_dps = 10.0;
    o.lambda_dev = 0.0;
    o.lambda_u = 0.0;
    o.lambda_smooth = 0.0;
    LookaheadPlanner planner(field, o);
    Pose pose{-8.0, 9.0, 0.0};
    bool capped = false;
    for (int step = 0; step < 30; ++step) {
      const Velocity input{0.2, 0.0, 40.0};
      const PlannerOutput out = planner.Step({pose, step / 30.0}, input);
      EXPECT_LE(std::hypot(out.correction.vx_mps, out.correction.vy_mps), 0.3 + 1e-12);
      EXPECT_LE(std::fabs(out.correction.omega_dps), 10.0 + 1e-12);
      EXPECT_NEAR(out.output.vx_mps - input.vx_mps, out.correction.vx_mps, 1e-12);
      for (const Velocity& u : planner.Diagnostics().plan) {
        EXPECT_LE(std::fabs(u.vx_mps), 0.3 + 1e-12);
        EXPECT_LE(std::fabs(u.vy_mps), 0.3 + 1e-12);
        EXPECT_LE(std::fabs(u.omega_dps), 10.0 + 1e-12);
      }
      capped = capped || out.capped;
      pose.x_m += out.output.vx_mps / 30.0;
      pose.y_m += out.output.vy_mps / 30.0;
      pose.theta_deg = WrapDegrees(pose.theta_deg + out.output.omega_dps / 30.0);
    }
    EXPECT_TRUE(capped);
  }
}

TEST(LookaheadPlanner, WarmStartsFromTheLastPlanShiftedByTheElapsedTime) {
  const FormulaField field = Tilted();
  for (LookaheadSolver solver : {LookaheadSolver::kCeres, LookaheadSolver::kSampling}) {
    SCOPED_TRACE(LookaheadSolverName(solver));
    LookaheadPlanner planner(field, WithSolver(solver));
    const Velocity input{0.4, 0.1, -5.0};
    const PlannerOutput applied = planner.Step({{-0.5, 1.0, 60.0}, 0.0}, input);
    const std::vector<Velocity> first = planner.Diagnostics().plan;
    ASSERT_EQ(first.size(), 10u);
    // One knot (0.1 s) later: the warm start is the plan moved up by one knot, the last held.
    planner.Step({{-0.45, 1.0, 59.5}, 0.1}, input);
    std::vector<Velocity> shifted(first.begin() + 1, first.end());
    shifted.push_back(first.back());
    const LookaheadDiagnostics& d = planner.Diagnostics();
    EXPECT_NEAR(d.cost_history.front(), LookaheadCost(field, planner.Options(), d.problem, shifted), 1e-9);
    // u_{−1} of the smoothness term is the correction applied at the last Step.
    EXPECT_EQ(d.problem.previous_correction.vx_mps, applied.correction.vx_mps);
    EXPECT_EQ(d.problem.previous_correction.omega_dps, applied.correction.omega_dps);
    // Half a knot later: halfway between neighbouring knots.
    const std::vector<Velocity> second = d.plan;
    planner.Step({{-0.43, 1.0, 59.0}, 0.15}, input);
    std::vector<Velocity> half(10);
    for (std::size_t k = 0; k < 10; ++k) {
      const Velocity& a = second[k];
      const Velocity& b = second[std::min<std::size_t>(k + 1, 9)];
      half[k] = {0.5 * (a.vx_mps + b.vx_mps), 0.5 * (a.vy_mps + b.vy_mps), 0.5 * (a.omega_dps + b.omega_dps)};
    }
    const LookaheadDiagnostics& e = planner.Diagnostics();
    EXPECT_NEAR(e.cost_history.front(), LookaheadCost(field, planner.Options(), e.problem, half), 1e-9);
  }
}

TEST(LookaheadPlanner, UsesThePredictorForTheInputAhead) {
  const FormulaField field = Tilted();
  // The user is predicted to slow down linearly to a stop over the horizon.
  LookaheadPlanner planner(field, {}, [](const PlannerState&, const Velocity& now, double ahead_s) {
    return Velocity{now.vx_mps * (1.0 - ahead_s), now.vy_mps * (1.0 - ahead_s), now.omega_dps};
  });
  const PlannerOutput out = planner.Step({{0.0, 0.0, 90.0}, 0.0}, {0.5, 0.2, 3.0});
  const LookaheadDiagnostics& d = planner.Diagnostics();
  ASSERT_EQ(d.problem.input.size(), 10u);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_NEAR(d.problem.input[k].vx_mps, 0.5 * (1.0 - 0.1 * static_cast<double>(k)), 1e-12);
    EXPECT_EQ(d.problem.input[k].omega_dps, 3.0);
  }
  // The output adds the correction to the input now, not to a predicted one.
  EXPECT_NEAR(out.output.vx_mps, 0.5 + out.correction.vx_mps, 1e-15);
}

TEST(InputPrediction, ConstantTurnRotatesTheTranslationAndHoldsTheRotation) {
  const Velocity v = PredictConstantTurn({1.0, 0.0, 7.0}, 90.0, 1.0);  // a quarter turn
  EXPECT_NEAR(v.vx_mps, 0.0, 1e-12);
  EXPECT_NEAR(v.vy_mps, 1.0, 1e-12);
  EXPECT_EQ(v.omega_dps, 7.0);
  const Velocity back = PredictConstantTurn({0.3, 0.4, 0.0}, -45.0, 2.0);  // −90°
  EXPECT_NEAR(back.vx_mps, 0.4, 1e-12);
  EXPECT_NEAR(back.vy_mps, -0.3, 1e-12);
}

TEST(InputPrediction, TurnRateOfTheTranslationWrapsAndIgnoresStandingStill) {
  const double a = 10.0 * kPi / 180.0;
  EXPECT_NEAR(TranslationTurnRateDps({1.0, 0.0, 0.0}, {std::cos(a), std::sin(a), 0.0}, 0.1), 100.0, 1e-9);
  // From 175° to −175° is +10°, not −350°.
  const double from = 175.0 * kPi / 180.0, to = -175.0 * kPi / 180.0;
  EXPECT_NEAR(TranslationTurnRateDps({std::cos(from), std::sin(from), 0.0}, {std::cos(to), std::sin(to), 0.0}, 0.5),
              20.0, 1e-9);
  EXPECT_EQ(TranslationTurnRateDps({0.0, 0.0, 30.0}, {1.0, 0.0, 30.0}, 0.1), 0.0);
  EXPECT_EQ(TranslationTurnRateDps({1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.0), 0.0);
  // A scripted input that turns 90° between two steps 1/90 s apart: 8100 °/s,
  // clamped to 90° over the horizon (1 s: 90 °/s; 0.5 s: 180 °/s).
  const double jump = TranslationTurnRateDps({1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 1.0 / 90.0);
  EXPECT_NEAR(jump, 8100.0, 1e-6);
  EXPECT_EQ(ClampTurnRateDps(jump, 1.0), 90.0);
  EXPECT_EQ(ClampTurnRateDps(-jump, 0.5), -180.0);
  EXPECT_EQ(ClampTurnRateDps(20.0, 1.0), 20.0);
}

// A visitor walking a circle: speed 0.8 m/s, the direction turning at 20 °/s.
Velocity CircleInput(double t_s) {
  const double heading = (90.0 + 20.0 * t_s) * kPi / 180.0;
  return {0.8 * std::cos(heading), 0.8 * std::sin(heading), 20.0};
}

TEST(LookaheadPlanner, ConstantTurnPredictsACircleWalkExactly) {
  const FormulaField field = Tilted();
  for (InputPrediction prediction : {InputPrediction::kConstant, InputPrediction::kConstantTurn}) {
    LookaheadOptions o;
    o.input_prediction = prediction;
    LookaheadPlanner planner(field, o);
    const double dt = 1.0 / 90.0;
    planner.Step({{0.0, 0.0, 90.0}, 0.0}, CircleInput(0.0));
    planner.Step({{0.0, 0.01, 90.2}, dt}, CircleInput(dt));
    const LookaheadDiagnostics& d = planner.Diagnostics();
    double worst = 0.0;
    for (std::size_t k = 0; k < d.problem.input.size(); ++k) {
      const Velocity truth = CircleInput(dt + 0.1 * static_cast<double>(k));
      worst = std::max(worst, std::hypot(d.problem.input[k].vx_mps - truth.vx_mps,
                                         d.problem.input[k].vy_mps - truth.vy_mps));
    }
    if (prediction == InputPrediction::kConstantTurn) {
      EXPECT_LT(worst, 1e-9);
    } else {
      // Held constant, the input is 0.9 s × 20 °/s = 18° off by the last knot: 2·0.8·sin 9° m/s.
      EXPECT_NEAR(worst, 2.0 * 0.8 * std::sin(9.0 * kPi / 180.0), 1e-9);
    }
  }
}

TEST(InputPrediction, MeasuredOnACircleWalkConstantTurnIsExactAndConstantIsOffByTheChord) {
  Trajectory walk;
  walk.dt_s = 1.0 / 90.0;
  for (int i = 0; i <= 360; ++i) {  // 4 s
    TrajectoryRow row;
    row.t_s = i * walk.dt_s;
    row.input = CircleInput(row.t_s);
    walk.rows.push_back(row);
  }
  const PredictionError turn = MeasurePrediction(walk, InputPrediction::kConstantTurn, 1.0, 0.1);
  const PredictionError held = MeasurePrediction(walk, InputPrediction::kConstant, 1.0, 0.1);
  // Every row predicts knots 1..9 that lie within the walk: 9 per row up to
  // t = 3.1 s, fewer after.
  EXPECT_EQ(turn.pairs, held.pairs);
  EXPECT_GT(turn.pairs, 9u * 270u);
  // Row 0 has no history (rate 0): its 9 pairs are the constant model's,
  // the only error the constant-turn model makes (interpolation between
  // rows 1/90 s apart is exact to ~1e-5 m/s).
  double row0 = 0.0, all_held = 0.0;
  std::size_t counted = 0;
  for (int i = 0; i <= 360; ++i) {
    for (int k = 1; k < 10; ++k) {
      const double tau = 0.1 * k;
      if (i / 90.0 + tau > 4.0 + 1e-12) break;
      const double chord = 2.0 * 0.8 * std::sin(DegreesToRadians(20.0 * tau) / 2.0);  // |v(t+τ) − v(t)|
      all_held += chord;
      if (i == 0) row0 += chord;
      ++counted;
    }
  }
  ASSERT_EQ(counted, held.pairs);
  EXPECT_NEAR(held.translation_mps, all_held / counted, 2e-4);
  EXPECT_NEAR(turn.translation_mps, row0 / counted, 2e-4);
  EXPECT_EQ(turn.rotation_dps, 0.0);  // ω is held and constant
}

TEST(LookaheadPlanner, ConstantTurnHoldsTheInputOnTheFirstStepAndAfterReset) {
  const FormulaField field = Tilted();
  LookaheadPlanner planner(field);  // constant-turn is the default
  planner.Step({{0.0, 0.0, 90.0}, 0.0}, CircleInput(0.0));
  EXPECT_NEAR(planner.Diagnostics().problem.input.back().vx_mps, CircleInput(0.0).vx_mps, 1e-12);
  planner.Step({{0.0, 0.01, 90.2}, 0.1}, CircleInput(0.1));
  planner.Reset();
  planner.Step({{0.0, 0.02, 90.4}, 0.2}, CircleInput(0.2));
  EXPECT_NEAR(planner.Diagnostics().problem.input.back().vx_mps, CircleInput(0.2).vx_mps, 1e-12);
}

TEST(LookaheadPlanner, AnchoredToAnExactSourceItFollowsTheExactSlope) {
  // The fast source is flat (no slope at all); the exact one is the bowl.
  // Without the anchor the planner sees nothing to gain; with it, its first
  // correction points down the bowl's gradient where the visitor stands.
  const FormulaField flat = Constant();
  const FormulaField bowl = Bowl();
  LookaheadOptions o = WithSolver(LookaheadSolver::kCeres);
  o.anchor_radius_m = 1.0;
  LookaheadPlanner plain(flat, o);
  LookaheadPlanner anchored(flat, &bowl, nullptr, o);
  const PlannerState state{{1.5, 1.0, 0.0}, 0.0};  // ∇Φ = (−1, 0): the minimum lies in +x
  const PlannerOutput p = plain.Step(state, {});
  const PlannerOutput a = anchored.Step(state, {});
  EXPECT_NEAR(std::hypot(p.correction.vx_mps, p.correction.vy_mps), 0.0, 1e-9);
  EXPECT_GT(a.correction.vx_mps, 0.05);
  EXPECT_NEAR(a.correction.vy_mps, 0.0, 1e-9);
  EXPECT_NEAR(a.phi, 0.25, 1e-12);  // the exact Φ at the pose, (1.5 − 2)²
  EXPECT_GE(a.cost.evaluations, 1u);  // the exact answer is counted
}

// Counts the calls a source answers.
class CountingSource final : public FieldSource {
 public:
  explicit CountingSource(const FieldSource& inner) : inner_(inner) {}
  std::string Name() const override { return inner_.Name(); }
  FieldValue Value(const Pose& p) const override {
    ++calls;
    return inner_.Value(p);
  }
  FieldGradient Gradient(const Pose& p) const override {
    ++calls;
    return inner_.Gradient(p);
  }
  mutable int calls = 0;

 private:
  const FieldSource& inner_;
};

TEST(LookaheadPlanner, AsksTheExactSourceAtMostOncePerInterval) {
  const FormulaField flat = Constant();
  const FormulaField bowl = Bowl();
  const CountingSource exact(bowl);
  LookaheadOptions o = WithSolver(LookaheadSolver::kCeres);
  o.exact_interval_s = 0.05;
  LookaheadPlanner planner(flat, &exact, nullptr, o);
  for (int i = 0; i < 9; ++i) planner.Step({{1.5, 1.0, 0.0}, i / 90.0}, {});
  EXPECT_EQ(exact.calls, 2);  // at t = 0 and t = 5/90 s (the first ≥ 0.05 s later)
  o.exact_interval_s = 0.0;
  const CountingSource every(bowl);
  LookaheadPlanner each_step(flat, &every, nullptr, o);
  for (int i = 0; i < 9; ++i) each_step.Step({{1.5, 1.0, 0.0}, i / 90.0}, {});
  EXPECT_EQ(every.calls, 9);
  // Every other step at 90 Hz: t = k/90 accumulated in floating point must
  // not slip a step past 1/45 s.
  o.exact_interval_s = 1.0 / 45.0;
  const CountingSource half(bowl);
  LookaheadPlanner every_other(flat, &half, nullptr, o);
  double t = 0.0;
  for (int i = 0; i < 90; ++i, t += 1.0 / 90.0) every_other.Step({{1.5, 1.0, 0.0}, t}, {});
  EXPECT_EQ(half.calls, 45);
}

// Φ = x, trusted only for x < 1.
class EdgeField final : public FieldSource {
 public:
  std::string Name() const override { return "edge"; }
  FieldValue Value(const Pose& p) const override {
    FieldValue v;
    v.phi = std::fabs(p.x_m);
    v.cost.evaluations = 1;
    v.confidence = p.x_m < 1.0 ? Confidence::kHigh : Confidence::kOutsideData;
    return v;
  }
  FieldGradient Gradient(const Pose& p) const override {
    FieldGradient g;
    g.phi = std::fabs(p.x_m);
    g.gradient.d_dx = p.x_m < 0.0 ? -1.0 : 1.0;
    g.cost.evaluations = 1;
    g.confidence = p.x_m < 1.0 ? Confidence::kHigh : Confidence::kOutsideData;
    return g;
  }
};

TEST(LookaheadPlanner, ReportsTheCostAndTheWorstConfidenceOfTheSolve) {
  const EdgeField field;
  LookaheadPlanner sampling(field, WithSolver(LookaheadSolver::kSampling));
  const PlannerOutput a = sampling.Step({{0.5, 0.0, 0.0}, 0.0}, {});
  EXPECT_EQ(a.confidence, Confidence::kHigh);
  // 1 at the pose + 10 knots × (warm start + 64 × 3 samples + 3 elite means).
  EXPECT_EQ(a.cost.evaluations, 1u + 10u * (1u + 64u * 3u + 3u));
  // Walking toward x = 1 at 1 m/s: the rollout leaves the trusted region.
  const PlannerOutput b = sampling.Step({{0.5, 0.0, 0.0}, 1.0}, {1.0, 0.0, 0.0});
  EXPECT_EQ(b.confidence, Confidence::kOutsideData);
  LookaheadPlanner ceres(field, WithSolver(LookaheadSolver::kCeres));
  const PlannerOutput c = ceres.Step({{0.5, 0.0, 0.0}, 0.0}, {1.0, 0.0, 0.0});
  EXPECT_EQ(c.confidence, Confidence::kOutsideData);
  EXPECT_GT(c.cost.evaluations, 10u);
}

TEST(LookaheadPlanner, RejectsANonFiniteStateOrInput) {
  const FormulaField field = Constant();
  LookaheadPlanner planner(field);
  EXPECT_THROW(planner.Step({{std::nan(""), 0.0, 0.0}, 0.0}, {}), InputError);
  EXPECT_THROW(planner.Step({{0.0, 0.0, 0.0}, 0.0}, {INFINITY, 0.0, 0.0}), InputError);
}

TEST(LookaheadPlanner, NamesItsSolver) {
  const FormulaField field = Constant();
  EXPECT_EQ(LookaheadPlanner(field, WithSolver(LookaheadSolver::kCeres)).Name(), "planned-ceres");
  EXPECT_EQ(LookaheadPlanner(field, WithSolver(LookaheadSolver::kSampling)).Name(), "planned-sampling");
}

}  // namespace
}  // namespace gf
