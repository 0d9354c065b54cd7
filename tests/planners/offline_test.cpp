#include "guidefield/planners/offline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/planners/guidance.h"
#include "guidefield/planners/motion.h"
#include "guidefield/raycast/raycaster.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/scenes/bathhouse.h"
#include "scene_fixtures.h"
#include "test_fields.h"

namespace gf {
namespace {

FormulaField Constant() { return test::ConstantField(); }
FormulaField Bowl() { return test::BowlField(); }

// A shallower bowl with a heading term, smooth everywhere:
// Φ = 0.05·((x − 2)² + (y − 1)²) + 1e-5·(θ − 90)².
FormulaField Smooth() {
  return FormulaField(
      "smooth",
      [](const Pose& p) {
        const double dth = AngleDifferenceDegrees(p.theta_deg, 90.0);
        return 0.05 * ((p.x_m - 2.0) * (p.x_m - 2.0) + (p.y_m - 1.0) * (p.y_m - 1.0)) + 1e-5 * dth * dth;
      },
      [](const Pose& p) {
        const double dth = AngleDifferenceDegrees(p.theta_deg, 90.0);
        return PoseGradient{0.1 * (p.x_m - 2.0), 0.1 * (p.y_m - 1.0), 2e-5 * dth};
      });
}

// Φ = 1 − a·y: every metre north lowers Φ by a.
FormulaField Tilted(double a) {
  return FormulaField(
      "tilted", [a](const Pose& p) { return 1.0 - a * p.y_m; },
      [a](const Pose&) { return PoseGradient{0.0, -a, 0.0}; });
}

using test::ConstantInput;

// Walks along y = 0.5 from x = 0.03 to x = 4.03 in 8 s, passing 0.5 m from
// the bowl's centre, turning slowly (starting off x = 0 keeps the knots off
// x = 2, where a numeric Jacobian of Φ is rounding noise).
ConstantInput PastTheCentre() { return ConstantInput({0.03, 0.5, 60.0}, {0.5, 0.0, 5.0}, 8.0); }

double Norm(const Velocity& v) {
  return std::sqrt(v.vx_mps * v.vx_mps + v.vy_mps * v.vy_mps + v.omega_dps * v.omega_dps);
}

void ExpectNonIncreasing(const std::vector<double>& history) {
  ASSERT_GE(history.size(), 1u);
  for (std::size_t i = 1; i < history.size(); ++i) {
    EXPECT_LE(history[i], history[i - 1] + 1e-12 * std::max(1.0, std::fabs(history[i - 1]))) << "iteration " << i;
  }
}

// Euler integration of a planner's output, the scenario's input and nothing
// else (no walls): the motion loop of gf::Simulate without a MotionModel.
struct Walk {
  std::vector<double> times;
  std::vector<Pose> poses;  // at times, then the end
  std::vector<Velocity> corrections;
};

Walk WalkWith(Planner& planner, const Scenario& scenario, double dt) {
  Walk walk;
  Pose pose = scenario.Start();
  const int steps = static_cast<int>(std::lround(scenario.DurationS() / dt));
  for (int i = 0; i < steps; ++i) {
    const double t = i * dt;
    const Velocity input = scenario.Input(t, pose);
    const PlannerOutput out = planner.Step({pose, t}, input);
    walk.times.push_back(t);
    walk.poses.push_back(pose);
    walk.corrections.push_back(out.correction);
    pose.x_m += out.output.vx_mps * dt;
    pose.y_m += out.output.vy_mps * dt;
    pose.theta_deg = WrapDegrees(pose.theta_deg + out.output.omega_dps * dt);
  }
  walk.poses.push_back(pose);
  return walk;
}

TEST(OfflineOptions, TakesTheLookaheadCostAndGivesItBack) {
  LookaheadOptions lookahead;
  lookahead.lambda_dev = 0.7;
  lookahead.lambda_u = 0.6;
  lookahead.lambda_smooth = 0.5;
  lookahead.lambda_reversal = 40.0;
  lookahead.degrees_per_metre = 150.0;
  lookahead.max_correction_mps = 0.4;
  lookahead.max_correction_dps = 12.0;
  lookahead.deviation_price = DeviationPrice::kLinear;
  lookahead.deviation_reference_m = 0.25;
  OfflineOptions base;
  base.end_tolerance_m = 0.3;
  const OfflineOptions offline = base.WithCostOf(lookahead);
  EXPECT_EQ(offline.end_tolerance_m, 0.3);  // its own settings are kept
  const LookaheadOptions back = offline.CostOptions();
  EXPECT_EQ(back.lambda_dev, 0.7);
  EXPECT_EQ(back.lambda_u, 0.6);
  EXPECT_EQ(back.lambda_smooth, 0.5);
  EXPECT_EQ(back.lambda_reversal, 40.0);
  EXPECT_EQ(back.degrees_per_metre, 150.0);
  EXPECT_EQ(back.max_correction_mps, 0.4);
  EXPECT_EQ(back.max_correction_dps, 12.0);
  EXPECT_EQ(back.deviation_price, DeviationPrice::kLinear);
  EXPECT_EQ(back.deviation_reference_m, 0.25);
  EXPECT_EQ(back.horizon_s, offline.dt_knot_s);
}

TEST(OfflineOptions, RejectsBadSettings) {
  OfflineOptions o;
  EXPECT_NO_THROW(o.Validate("test"));
  o.dt_knot_s = 0.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.dt_knot_s = -0.1;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.lambda_dev = std::nan("");
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.lambda_smooth = INFINITY;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.lambda_u = -1.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.end_weight = INFINITY;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.end_margin = 1.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.end_weight = 0.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.end_tolerance_m = std::nan("");
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.max_correction_dps = 0.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.linear_price_solves = 0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.deviation_reference_m = 0.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o.deviation_reference_m = 2.0 * kMaxDeviationReferenceM;
  EXPECT_THROW(o.Validate("test"), InputError);
  o.deviation_reference_m = std::nan("");
  EXPECT_THROW(o.Validate("test"), InputError);
}

TEST(OfflineOptimizer, RejectsAZeroDurationAndAZeroKnotSpacing) {
  const FormulaField field = Bowl();
  const ConstantInput zero({0.0, 0.5, 0.0}, {0.5, 0.0, 0.0}, 0.0);
  EXPECT_THROW(OptimizeOffline(field, zero), InputError);
  OfflineOptions o;
  o.dt_knot_s = 0.0;
  EXPECT_THROW(OptimizeOffline(field, PastTheCentre(), o), InputError);
  o = {};
  o.lambda_dev = INFINITY;
  EXPECT_THROW(OptimizeOffline(field, PastTheCentre(), o), InputError);
  // A warm start of the wrong length.
  EXPECT_THROW(OptimizeOffline(field, PastTheCentre(), {}, std::vector<Velocity>(3)), InputError);
}

TEST(OfflineOptimizer, SamplesTheInputAtTheKnots) {
  const ConstantInput scenario({1.0, 2.0, 30.0}, {0.5, -0.2, 10.0}, 2.0);
  const LookaheadProblem problem = MakeOfflineProblem(scenario, {});
  ASSERT_EQ(problem.input.size(), 20u);
  EXPECT_DOUBLE_EQ(problem.input[7].vy_mps, -0.2);
  EXPECT_DOUBLE_EQ(problem.start.x_m, 1.0);
}

TEST(OfflineOptimizer, ConstantFieldGivesZeroCorrection) {
  const FormulaField field = Constant();
  const ConstantInput scenario({1.0, 2.0, 30.0}, {0.5, -0.2, 15.0}, 3.0);
  const OfflinePlan plan = OptimizeOffline(field, scenario);
  ASSERT_EQ(plan.corrections.size(), 30u);
  ASSERT_EQ(plan.knot_times.size(), 30u);
  ASSERT_EQ(plan.poses.size(), 31u);
  for (const Velocity& u : plan.corrections) EXPECT_LT(Norm(u), 1e-9);
  EXPECT_NEAR(plan.cost_after, plan.cost_before, 1e-12);
  EXPECT_NEAR(plan.cost_before, 0.05 * 3.0, 1e-12);  // Σ Φ·dt over 30 knots
  EXPECT_LT(plan.end_error_m, 1e-9);
  EXPECT_LT(plan.end_error_deg, 1e-9);
  EXPECT_NEAR(plan.poses.back().x_m, 1.0 + 0.5 * 3.0, 1e-9);
}

TEST(OfflineOptimizer, QuadraticBowlLowersJAndMeetsTheEndCondition) {
  const FormulaField field = Bowl();
  const ConstantInput scenario = PastTheCentre();
  const OfflineOptions o;
  const OfflinePlan plan = OptimizeOffline(field, scenario, o);
  EXPECT_GE(plan.iterations, 1) << plan.solver_message;
  EXPECT_LT(plan.cost_after, plan.cost_before - 0.05) << plan.cost_before << " -> " << plan.cost_after;
  ExpectNonIncreasing(plan.cost_history);
  // The history is J + P: it starts at J(0) and ends at J + P of the plan.
  EXPECT_NEAR(plan.cost_history.front(), plan.cost_before, 1e-9);
  EXPECT_NEAR(plan.cost_history.back(), plan.cost_after + plan.end_penalty, 1e-9);
  EXPECT_LE(plan.end_error_m, o.end_tolerance_m + 1e-9);
  EXPECT_LE(plan.end_error_deg, o.end_tolerance_deg + 1e-9);
  // The plan does something: it leans towards the centre on the way past.
  double largest = 0.0;
  for (const Velocity& u : plan.corrections) {
    largest = std::max(largest, std::fabs(u.vy_mps));
    EXPECT_LE(std::fabs(u.vx_mps), o.max_correction_mps + 1e-12);
    EXPECT_LE(std::fabs(u.vy_mps), o.max_correction_mps + 1e-12);
    EXPECT_LE(std::fabs(u.omega_dps), o.max_correction_dps + 1e-12);
  }
  EXPECT_GT(largest, 0.05);
  EXPECT_NEAR(OfflineCost(field, o, plan.problem, plan.corrections), plan.cost_after, 1e-12);
}

TEST(OfflineOptimizer, NeverWorseThanGreedyOnTheSameInput) {
  const FormulaField field = Smooth();
  const ConstantInput scenario = PastTheCentre();
  OfflineOptions o;
  GuidanceOptions g;
  g.alpha = 20.0;
  g.max_correction_mps = o.max_correction_mps;  // within the offline bounds
  g.max_correction_dps = o.max_correction_dps;
  GreedyGuidance greedy(field, g);
  const Walk walk = WalkWith(greedy, scenario, 1.0 / 90.0);
  const LookaheadProblem problem = MakeOfflineProblem(scenario, o);
  const int knots = static_cast<int>(problem.input.size());
  const std::vector<Velocity> greedy_knots = ResampleCorrections(walk.times, walk.corrections, o.dt_knot_s, knots);
  double greedy_correction = 0.0;
  for (const Velocity& u : greedy_knots) greedy_correction = std::max(greedy_correction, Norm(u));
  ASSERT_GT(greedy_correction, 0.01);  // greedy did act
  const double j_greedy = OfflineCost(field, o, problem, greedy_knots);

  // Like for like: greedy's own trajectory must be a feasible candidate, so
  // the end penalty's dead zone, (1 − end_margin)·tolerance, admits where
  // greedy's corrections end.
  double e[3] = {0.0, 0.0, 0.0};
  for (const Velocity& u : greedy_knots) {
    e[0] += u.vx_mps * o.dt_knot_s;
    e[1] += u.vy_mps * o.dt_knot_s;
    e[2] += u.omega_dps * o.dt_knot_s;
  }
  o.end_tolerance_m = std::max(o.end_tolerance_m, (std::hypot(e[0], e[1]) + 1e-6) / (1.0 - o.end_margin));
  o.end_tolerance_deg = std::max(o.end_tolerance_deg, (std::fabs(e[2]) + 1e-6) / (1.0 - o.end_margin));

  const OfflinePlan plan = OptimizeOffline(field, scenario, o, greedy_knots);
  EXPECT_NEAR(plan.cost_warm_start, j_greedy, 1e-12);
  EXPECT_LE(plan.cost_after, j_greedy) << "offline " << plan.cost_after << " vs greedy " << j_greedy;
  EXPECT_LT(plan.cost_after, plan.cost_before);
  ExpectNonIncreasing(plan.cost_history);
}

TEST(OfflineOptimizer, JacobiansMatchNumericOnes) {
  // Short, so that Ceres' gradient checker stays quick; a zero tolerance
  // keeps the end penalty active (away from its dead zone's kink) from the
  // non-zero warm start on. A Jacobian mismatch makes Ceres fail
  // (RuntimeFailure); the weak end weight then leaves it infeasible.
  const FormulaField field = Smooth();
  const ConstantInput scenario({0.5, 0.2, 60.0}, {0.5, 0.3, 5.0}, 1.0);
  OfflineOptions o;
  o.check_gradients = true;
  o.end_tolerance_m = 0.0;
  o.end_tolerance_deg = 0.0;
  o.end_weight = 0.1;
  o.max_iterations = 5;
  std::vector<Velocity> warm(10, Velocity{0.1, -0.05, 2.0});
  EXPECT_THROW(OptimizeOffline(field, scenario, o, warm), InputError);
}

TEST(OfflineOptimizer, InfeasibleEndFailsWithAClearError) {
  // Zero tolerance with a weak end penalty: the bowl pulls the end away from
  // where the input ends, and nothing pulls it back exactly.
  const FormulaField field = Bowl();
  OfflineOptions o;
  o.end_tolerance_m = 0.0;
  o.end_tolerance_deg = 0.0;
  o.end_weight = 1.0;
  try {
    OptimizeOffline(field, PastTheCentre(), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("infeasible"), std::string::npos) << e.what();
  }
}

TEST(OfflinePlanner, ReproducesThePlansRollout) {
  // Φ falls northward only, so the plan corrects along y alone, within the
  // visitor's cap as a vector (a diagonal knot beyond it is not played as
  // planned: HoldsAPlansDiagonalKnotToTheVisitorsCap).
  const FormulaField field = Tilted(0.1);
  const ConstantInput scenario = PastTheCentre();
  const OfflinePlan plan = OptimizeOffline(field, scenario);
  for (const Velocity& u : plan.corrections) {
    ASSERT_LE(std::hypot(u.vx_mps, u.vy_mps), plan.options.max_correction_mps * (1.0 + 1e-12));
    ASSERT_NEAR(u.vx_mps, 0.0, 1e-12);
  }
  ASSERT_GT(plan.corrections[2].vy_mps, 0.0);  // it does correct
  OfflinePlanner planner(field, plan);
  EXPECT_EQ(planner.Name(), "offline");
  // Ten motion steps per knot: Euler steps of a piecewise-constant velocity
  // land on the knots' rollout exactly (up to rounding).
  const Walk walk = WalkWith(planner, scenario, plan.dt_s / 10.0);
  ASSERT_EQ(walk.poses.size(), 10 * (plan.poses.size() - 1) + 1);
  for (std::size_t k = 0; k < plan.poses.size(); ++k) {
    const Pose& a = walk.poses[10 * k];
    const Pose& b = plan.poses[k];
    EXPECT_NEAR(a.x_m, b.x_m, 1e-9) << "knot " << k;
    EXPECT_NEAR(a.y_m, b.y_m, 1e-9) << "knot " << k;
    EXPECT_NEAR(AngleDifferenceDegrees(a.theta_deg, b.theta_deg), 0.0, 1e-7) << "knot " << k;
  }
  // Piecewise constant in t, zero after the plan.
  EXPECT_DOUBLE_EQ(planner.CorrectionAt(0.25).vy_mps, plan.corrections[2].vy_mps);
  EXPECT_DOUBLE_EQ(planner.CorrectionAt(0.2).vy_mps, plan.corrections[2].vy_mps);
  EXPECT_DOUBLE_EQ(Norm(planner.CorrectionAt(100.0)), 0.0);
  const PlannerOutput out = planner.Step({{2.0, 1.0, 0.0}, 0.25}, {0.5, 0.0, 5.0});
  EXPECT_DOUBLE_EQ(out.output.vy_mps, plan.corrections[2].vy_mps);
  EXPECT_DOUBLE_EQ(out.phi, 1.0 - 0.1 * 1.0);
}

TEST(OfflinePlanner, ResamplesAPiecewiseConstantSignal) {
  // 0.05 s steps: 1 for the first 0.15 s, then 3; knots of 0.1 s.
  const std::vector<double> times{0.0, 0.05, 0.1, 0.15, 0.2, 0.25};
  const std::vector<Velocity> u{{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {3, 0, 0}, {3, 0, 0}, {3, 0, 0}};
  const std::vector<Velocity> k = ResampleCorrections(times, u, 0.1, 3);
  ASSERT_EQ(k.size(), 3u);
  EXPECT_NEAR(k[0].vx_mps, 1.0, 1e-12);
  EXPECT_NEAR(k[1].vx_mps, 2.0, 1e-12);
  EXPECT_NEAR(k[2].vx_mps, 3.0, 1e-12);  // the last value holds
  EXPECT_THROW(ResampleCorrections(times, u, 0.0, 3), InputError);
  EXPECT_THROW(ResampleCorrections({0.0, 0.0}, {{}, {}}, 0.1, 3), InputError);
}

TEST(OfflineOptimizer, RefusesAGoalNoVisitorCanReachBeforeSolving) {
  // test::MakeBoxRoom: room [0, 4]², walkable bounds [0.2, 3.8]², a pillar
  // over [2.6, 3.0]². From (1, 1) along +x at 0.5 m/s the input alone ends at
  // x = 1 + 0.5·t: t = 2 s ends at (2, 1), open floor; t = 8 s at (5, 1),
  // beyond the wall; t = 1 s from (2.3, 2.8) ends at (2.8, 2.8), in the pillar.
  const Scene scene = test::MakeBoxRoom(4, {test::Omni(1, 1, 1.5)}, test::SmallViewSettings(8, 6, 70));
  const Raycaster raycaster(scene.GetMesh());
  const MotionModel motion(scene, raycaster);
  const FormulaField field = Constant();
  OfflineOptions options;
  options.max_iterations = 5;
  const ConstantInput open({1.0, 1.0, 0.0}, {0.5, 0.0, 0.0}, 2.0);
  const OfflinePlan plan = OptimizeOffline(field, open, motion, options);
  EXPECT_NEAR(plan.input_poses.back().x_m, 2.0, 1e-9);
  for (const ConstantInput& blocked : {ConstantInput({1.0, 1.0, 0.0}, {0.5, 0.0, 0.0}, 8.0),
                                       ConstantInput({2.3, 2.8, 0.0}, {0.5, 0.0, 0.0}, 1.0)}) {
    try {
      OptimizeOffline(field, blocked, motion, options);
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("scenario constant-input: infeasible"), std::string::npos) << message;
      EXPECT_EQ(message.find("--"), std::string::npos) << "a library message names no flag: " << message;
    }
  }
  // Where the walk ends is named to the centimetre in an ordinary scene
  // (1 + 0.5·8 = 5; 1 + 6172.3·2 = 12345.6), and a goal 2e150 m away as
  // "2e+150", not as 151 digits.
  const std::pair<ConstantInput, std::string> named[] = {
      {ConstantInput({1.0, 1.0, 0.0}, {0.5, 0.0, 0.0}, 8.0), "ends at (5.00, 1.00)"},
      {ConstantInput({1.0, 1.0, 0.0}, {6172.3, 0.0, 0.0}, 2.0), "ends at (12345.60, 1.00)"},
      {ConstantInput({1.0, 1.0, 0.0}, {1e150, 0.0, 0.0}, 2.0), "ends at (2e+150, 1.00)"}};
  for (const auto& [input, expected] : named) {
    try {
      RequireReachableGoal(input, motion, options);
      ADD_FAILURE() << "expected InputError for " << expected;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(expected), std::string::npos) << message;
      EXPECT_LT(message.size(), 200u) << message;
    }
  }
}

}  // namespace
}  // namespace gf

namespace gf {
namespace {

// A walk that applied `u` (per knot of 0.1 s) on top of `input`, as rows.
Trajectory WalkApplying(const std::vector<Velocity>& u, const Velocity& input, double duration_s) {
  Trajectory walk;
  walk.dt_s = 0.05;
  for (int i = 0; i * walk.dt_s <= duration_s + 1e-9; ++i) {
    TrajectoryRow row;
    row.t_s = i * walk.dt_s;
    const std::size_t k = std::min(u.size() - 1, static_cast<std::size_t>(std::floor(row.t_s / 0.1 + 1e-9)));
    row.input = input;
    row.output = {input.vx_mps + u[k].vx_mps, input.vy_mps + u[k].vy_mps, input.omega_dps + u[k].omega_dps};
    walk.rows.push_back(row);
  }
  return walk;
}

TEST(OfflineWarmStart, TakesTheWalkWithTheLowestCostOrZero) {
  const FormulaField field = Bowl();
  const ConstantInput scenario = PastTheCentre();
  OfflineOptions options;
  const LookaheadProblem problem = MakeOfflineProblem(scenario, options);
  const std::size_t knots = problem.input.size();
  // Toward the centre (y + 0.1 m/s for 4 s, then back) and away from it.
  std::vector<Velocity> toward(knots), away(knots);
  for (std::size_t k = 0; k < knots; ++k) {
    toward[k] = {0.0, k < 40 ? 0.1 : -0.1, 0.0};
    away[k] = {0.0, -0.1, 0.0};
  }
  const std::vector<Trajectory> walks = {WalkApplying(away, problem.input[0], scenario.DurationS()),
                                         WalkApplying(toward, problem.input[0], scenario.DurationS())};
  const std::vector<Velocity> none(knots);
  ASSERT_LT(OfflineCost(field, options, problem, toward), OfflineCost(field, options, problem, none));
  ASSERT_GT(OfflineCost(field, options, problem, away), OfflineCost(field, options, problem, none));
  const std::vector<Velocity> best = BestWarmStart(field, scenario, options, walks);
  ASSERT_EQ(best.size(), knots);
  for (std::size_t k = 0; k < knots; ++k) EXPECT_NEAR(best[k].vy_mps, toward[k].vy_mps, 1e-9) << "knot " << k;
  // Only the walk away, worse than no correction: zero.
  for (const Velocity& u : BestWarmStart(field, scenario, options, {walks[0]})) EXPECT_EQ(u.vy_mps, 0.0);
}

// Two walks that step north at once and hold: `near` 0.0625 m, `far` 0.15 m
// from the own path at every knot. With Φ = 1 − 0.5·y (a·dt = 0.05 per m
// per knot) and only the deviation priced, each knot costs
//   squared, λ_dev 0.4:  −0.05·d + 0.4·d²   near −0.0015625, far +0.0015;
//   linear, d_ref 0.1:   (−0.05 + 0.04)·d   near −0.000625,  far −0.0015;
// so the square takes near and the linear price far (zero costs 0).
TEST(OfflineWarmStart, ScoresTheCandidatesByTheDeviationPriceAskedFor) {
  const FormulaField field = Tilted(0.5);
  const ConstantInput scenario({0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}, 2.0);
  OfflineOptions options;
  options.lambda_dev = 0.4;
  options.lambda_u = 0.0;
  options.lambda_smooth = 0.0;
  options.lambda_reversal = 0.0;
  options.max_correction_mps = 2.0;  // the step north in one knot
  const LookaheadProblem problem = MakeOfflineProblem(scenario, options);
  const std::size_t knots = problem.input.size();
  std::vector<Velocity> near(knots), far(knots);
  near[0].vy_mps = 0.0625 / options.dt_knot_s;
  far[0].vy_mps = 0.15 / options.dt_knot_s;
  const std::vector<Trajectory> walks = {WalkApplying(near, problem.input[0], scenario.DurationS()),
                                         WalkApplying(far, problem.input[0], scenario.DurationS())};
  EXPECT_NEAR(BestWarmStart(field, scenario, options, walks)[0].vy_mps, near[0].vy_mps, 1e-9);
  options.deviation_price = DeviationPrice::kLinear;
  EXPECT_NEAR(BestWarmStart(field, scenario, options, walks)[0].vy_mps, far[0].vy_mps, 1e-9);
}

}  // namespace
}  // namespace gf

namespace gf {
namespace {

Trajectory StraightWalk(double y_m, double speed_mps, double duration_s) {
  Trajectory walk;
  walk.dt_s = 0.05;
  for (int i = 0; i * walk.dt_s <= duration_s + 1e-9; ++i) {
    TrajectoryRow row;
    row.t_s = i * walk.dt_s;
    row.pose = {speed_mps * row.t_s, y_m, 0.0};
    walk.rows.push_back(row);
  }
  return walk;
}

TEST(OfflineBound, DeviationLimitsAreTheLargestDeviationOfAnyWalkAtEachKnot) {
  const Trajectory unguided = StraightWalk(0.0, 1.0, 1.0);
  Trajectory a = StraightWalk(0.0, 1.0, 1.0), b = StraightWalk(0.0, 1.0, 1.0);
  for (TrajectoryRow& r : a.rows) r.pose.y_m = 0.1 * r.t_s;           // drifting off at 0.1 m/s
  for (TrajectoryRow& r : b.rows) r.pose.y_m = r.t_s < 0.5 ? 0.2 : 0.0;  // 0.2 m off, then back
  const std::vector<double> limits = DeviationLimits(unguided, {a, b}, 0.1, 10);
  ASSERT_EQ(limits.size(), 10u);
  for (int k = 1; k <= 10; ++k) {
    const double t = 0.1 * k;
    const double expected = std::max(0.1 * t, t < 0.5 - 1e-9 ? 0.2 : 0.0);  // b is back on the row at t = 0.5
    EXPECT_NEAR(limits[static_cast<std::size_t>(k - 1)], expected, 1e-9) << "knot " << k;
  }
  EXPECT_THROW(DeviationLimits(Trajectory{}, {a}, 0.1, 10), InputError);
}

TEST(OfflineBound, TheTubeHoldsThePlanWithinTheLimits) {
  // The bowl pulls the walk along y = 0.5 toward y = 1; a 5 cm tube holds it.
  const FormulaField field = Bowl();
  const ConstantInput scenario = PastTheCentre();
  OfflineOptions options;
  options.lambda_dev = 0.0;
  options.end_tolerance_m = 1e6;
  options.end_tolerance_deg = 180.0;
  const OfflinePlan free_plan = OptimizeOffline(field, scenario, options);
  const std::size_t knots = free_plan.corrections.size();
  const OfflinePlan tube = OptimizeOffline(field, scenario, options, {}, std::vector<double>(knots, 0.05));
  double free_worst = 0.0, tube_worst = 0.0;
  for (std::size_t k = 1; k < free_plan.poses.size(); ++k) {
    const Pose& own = free_plan.input_poses[k];
    free_worst = std::max(free_worst, std::hypot(free_plan.poses[k].x_m - own.x_m, free_plan.poses[k].y_m - own.y_m));
    tube_worst = std::max(tube_worst, std::hypot(tube.poses[k].x_m - own.x_m, tube.poses[k].y_m - own.y_m));
  }
  EXPECT_GT(free_worst, 0.2);
  // λ_tube = 1000 against a pull of at most |∇Φ|·dt ≈ 0.2 per knot: a
  // residual overshoot of about 0.2 / (2·1000) = 0.1 mm per knot.
  EXPECT_LT(tube_worst, 0.05 + 0.002);
  EXPECT_GT(tube_worst, 0.045);  // and the plan uses the room it has
  EXPECT_THROW(OptimizeOffline(field, scenario, options, {}, std::vector<double>(knots + 1, 0.05)), InputError);
}

TEST(OfflineBound, TubeGradientMatchesDifferencesOfTheCost) {
  const FormulaField field = Bowl();
  LookaheadOptions o;
  o.lambda_reversal = 0.0;
  LookaheadProblem problem;
  problem.start = {0.3, 0.2, 10.0};
  problem.input.assign(10, {0.4, 0.1, 2.0});
  problem.deviation_limit_m.assign(10, 0.01);
  std::vector<Velocity> u(10);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = {0.1, 0.05 - 0.01 * k, 1.0};
  LookaheadProblem open = problem;
  open.deviation_limit_m.clear();
  ASSERT_GT(LookaheadCost(field, o, problem, u), LookaheadCost(field, o, open, u) + 1e-3);  // the tube is live
  test::ExpectCostGradientMatchesDifferences(field, o, problem, u, 1e-7, 1e-5);
}

}  // namespace
}  // namespace gf

namespace gf {
namespace {

TEST(OfflinePlanner, ClosedLoopPlaybackSteersBackOntoThePlan) {
  const FormulaField field = Constant();
  const ConstantInput scenario = PastTheCentre();  // x from 0.03 at 0.5 m/s, heading 60° + 5 °/s
  OfflinePlan plan = OptimizeOffline(field, scenario);  // a constant field: zero corrections
  OfflinePlanner open(field, plan);
  OfflinePlanner closed(field, plan, 2.0);
  // At t = 1.05 s the plan is at x = 0.03 + 0.525, y = 0.5, θ = 60 + 5.25;
  // the visitor is 5 cm below and 2° to the left of it.
  const Pose off{0.555, 0.45, 67.25};
  const Velocity input{0.5, 0.0, 5.0};
  const PlannerOutput o = open.Step({off, 1.05}, input);
  const PlannerOutput c = closed.Step({off, 1.05}, input);
  EXPECT_NEAR(o.correction.vy_mps, 0.0, 1e-12);
  EXPECT_NEAR(c.correction.vx_mps, 0.0, 1e-9);
  EXPECT_NEAR(c.correction.vy_mps, 2.0 * 0.05, 1e-9);
  EXPECT_NEAR(c.correction.omega_dps, 2.0 * -2.0, 1e-9);
  // Far off, the correction is held to the bounds (0.2 m/s).
  const PlannerOutput far = closed.Step({{0.555, -1.5, 65.25}, 1.05}, input);
  EXPECT_NEAR(far.correction.vy_mps, plan.options.max_correction_mps, 1e-12);
  EXPECT_TRUE(far.capped);
  // Far off along a diagonal, 1.5 m behind and 2 m below the plan: the
  // tracking asks for 2/s × (1.5, 2) m = (3, 4) m/s. The visitor's cap holds
  // it to 0.2 m/s as a vector in that direction, as greedy guidance's does:
  // 0.2·(3, 4)/5 = (0.12, 0.16), not a clamp per component to (0.2, 0.2),
  // 0.28 m/s along another direction.
  const PlannerOutput diagonal = closed.Step({{0.555 - 1.5, 0.5 - 2.0, 65.25}, 1.05}, input);
  EXPECT_NEAR(diagonal.correction.vx_mps, 0.12, 1e-12);
  EXPECT_NEAR(diagonal.correction.vy_mps, 0.16, 1e-12);
  EXPECT_TRUE(diagonal.capped);
  EXPECT_THROW(OfflinePlanner(field, plan, -1.0), InputError);
}

TEST(OfflinePlanner, HoldsAPlansDiagonalKnotToTheVisitorsCap) {
  // A plan whose bounds are per component may ask for (0.2, −0.2) m/s at a
  // knot; played open loop, the visitor is given 0.2 m/s along that
  // diagonal, (0.2, −0.2)/√2, and the rotation as planned.
  const FormulaField field = Constant();
  OfflinePlan plan = OptimizeOffline(field, PastTheCentre());
  ASSERT_GE(plan.corrections.size(), 3u);
  plan.corrections[2] = {0.2, -0.2, 10.0};
  OfflinePlanner open(field, plan);
  const PlannerOutput out = open.Step({{0.5, 0.5, 60.0}, 2.5 * plan.dt_s}, {0.5, 0.0, 5.0});
  EXPECT_NEAR(out.correction.vx_mps, 0.2 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(out.correction.vy_mps, -0.2 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(out.correction.omega_dps, 10.0, 1e-12);
  EXPECT_NEAR(out.output.vx_mps, 0.5 + 0.2 / std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(out.capped);
  // Within the cap, the knot is played as planned.
  plan.corrections[2] = {0.1, -0.1, 0.0};
  const PlannerOutput within = OfflinePlanner(field, plan).Step({{0.5, 0.5, 60.0}, 2.5 * plan.dt_s}, {0.5, 0.0, 5.0});
  EXPECT_NEAR(within.correction.vx_mps, 0.1, 1e-12);
  EXPECT_NEAR(within.correction.vy_mps, -0.1, 1e-12);
  EXPECT_FALSE(within.capped);
}

}  // namespace
}  // namespace gf

namespace gf {
namespace {

// The walk of `scenario`'s constant input plus corrections `u` (per 0.1 s
// knot), integrated exactly at 20 Hz rows (no walls).
Trajectory Integrated(const ConstantInput& scenario, const std::vector<Velocity>& u) {
  Trajectory walk;
  walk.dt_s = 0.05;
  Pose p = scenario.Start();
  const Velocity v = scenario.Input(0.0, p);
  for (int i = 0; i * walk.dt_s <= scenario.DurationS() + 1e-9; ++i) {
    TrajectoryRow row;
    row.t_s = i * walk.dt_s;
    row.pose = p;
    const std::size_t k = std::min(u.size() - 1, static_cast<std::size_t>(std::floor(row.t_s / 0.1 + 1e-9)));
    row.input = v;
    row.output = {v.vx_mps + u[k].vx_mps, v.vy_mps + u[k].vy_mps, v.omega_dps + u[k].omega_dps};
    walk.rows.push_back(row);
    p.x_m += row.output.vx_mps * walk.dt_s;
    p.y_m += row.output.vy_mps * walk.dt_s;
    p.theta_deg = WrapDegrees(p.theta_deg + row.output.omega_dps * walk.dt_s);
  }
  return walk;
}

TEST(OfflineBound, StaysInTheTubeOfTheWalksAndBeatsTheBestOfThem) {
  const FormulaField field = Bowl();
  // 2 s along y = 0.5 up to the bowl's centre line x = 2 (60 bound knots: the
  // dense solve grows as N³, and the 8 s walk took 21 s).
  const ConstantInput scenario({1.03, 0.5, 60.0}, {0.5, 0.0, 5.0}, 2.0);
  const OfflineOptions options;
  const std::size_t knots = MakeOfflineProblem(scenario, options).input.size();
  std::vector<Velocity> toward(knots), none(knots);
  for (std::size_t k = 0; k < knots; ++k) toward[k] = {0.0, k < 10 ? 0.05 : -0.05, 0.0};
  const std::vector<Trajectory> walks = {Integrated(scenario, none), Integrated(scenario, toward)};
  const OfflinePlan plan = OptimizeOfflineBound(field, scenario, walks, options);
  // On the bound's own knots (kOfflineBoundKnotS apart).
  EXPECT_NEAR(plan.dt_s, kOfflineBoundKnotS, 1e-15);
  const std::vector<double> limits =
      DeviationLimits(walks[0], {walks[1]}, plan.dt_s, static_cast<int>(plan.corrections.size()));
  for (std::size_t k = 1; k < plan.poses.size(); ++k) {
    const double d = std::hypot(plan.poses[k].x_m - plan.input_poses[k].x_m, plan.poses[k].y_m - plan.input_poses[k].y_m);
    // The tube is a penalty (λ_tube = 1000): it yields about ∂Φ/∂d·dt / 2λ_tube,
    // with the bowl's slope up to 4 per m, ≤ 2e-4 m per knot, summed over the
    // knots that push: a few millimetres.
    EXPECT_LT(d, limits[k - 1] + 3e-3) << "knot " << k;
  }
  // Its J (λ_dev = 0, the tube) is below that of every walk's corrections on
  // the same problem: the guided walk's (resampled) and no correction.
  OfflineOptions bound = options;
  bound.lambda_dev = 0.0;
  bound.dt_knot_s = plan.dt_s;
  const int n = static_cast<int>(plan.corrections.size());
  std::vector<double> times;
  std::vector<Velocity> applied;
  for (const TrajectoryRow& r : walks[1].rows) {
    times.push_back(r.t_s);
    applied.push_back({r.output.vx_mps - r.input.vx_mps, r.output.vy_mps - r.input.vy_mps, 0.0});
  }
  const double j_walk = LookaheadCost(field, bound.CostOptions(), plan.problem,
                                      ResampleCorrections(times, applied, plan.dt_s, n));
  const double j_none = LookaheadCost(field, bound.CostOptions(), plan.problem, std::vector<Velocity>(n));
  EXPECT_LT(plan.cost_after, j_walk);
  EXPECT_LT(plan.cost_after, j_none);
  EXPECT_LT(j_walk, j_none);  // the walk toward the centre was the better start
  EXPECT_THROW(OptimizeOfflineBound(field, scenario, {walks[0]}, options), InputError);
}

// Priced, the bound has no tube and pays options.lambda_dev: free (λ_dev 0)
// it leaves the walks' 2.5 cm tube for the bowl's centre, and priced high it
// stays on the own path.
TEST(OfflineBound, PricedHasNoTubeAndPaysTheDeviationWeight) {
  const FormulaField field = Bowl();
  const ConstantInput scenario({1.03, 0.5, 60.0}, {0.5, 0.0, 5.0}, 2.0);
  OfflineOptions options;
  const std::size_t knots = MakeOfflineProblem(scenario, options).input.size();
  std::vector<Velocity> toward(knots), none(knots);
  for (std::size_t k = 0; k < knots; ++k) toward[k] = {0.0, k < 10 ? 0.05 : -0.05, 0.0};
  const std::vector<Trajectory> walks = {Integrated(scenario, none), Integrated(scenario, toward)};
  auto worst_deviation = [](const OfflinePlan& plan) {
    double worst = 0.0;
    for (std::size_t k = 1; k < plan.poses.size(); ++k) {
      worst = std::max(worst, std::hypot(plan.poses[k].x_m - plan.input_poses[k].x_m,
                                         plan.poses[k].y_m - plan.input_poses[k].y_m));
    }
    return worst;
  };
  options.lambda_dev = 0.0;
  const OfflinePlan free_plan = OptimizeOfflineBound(field, scenario, walks, options, nullptr, BoundDeviation::kPriced);
  EXPECT_TRUE(free_plan.problem.deviation_limit_m.empty());
  // The toward walk is at most 10 knots × 0.05 m/s × 0.1 s = 5 cm off; the
  // bowl's minimum (2, 1) lies 0.5 m north of the walk's line y = 0.5, and
  // 2 s at the 0.2 m/s bound reach 0.4 m.
  EXPECT_GT(worst_deviation(free_plan), 0.1);
  options.lambda_dev = 1e4;
  const OfflinePlan priced = OptimizeOfflineBound(field, scenario, walks, options, nullptr, BoundDeviation::kPriced);
  EXPECT_DOUBLE_EQ(priced.options.lambda_dev, 1e4);
  // A pull of at most |∇Φ|·dt (|∇Φ| ≤ 2.3 per m on the walk) × 1/30 s per
  // knot against a stiffness of 2·λ_dev = 2e4 per m, summed over 60 knots:
  // below 1 mm.
  EXPECT_LT(worst_deviation(priced), 1e-3);
}

// Φ = 1 − Σ depth·exp(−((y − centre)/width)²): wells across a walk along x
// (a negative depth is a ridge).
struct Well {
  double centre_m, width_m, depth;
};
FormulaField Wells(std::vector<Well> wells) {
  return FormulaField(
      "wells",
      [wells](const Pose& p) {
        double phi = 1.0;
        for (const Well& w : wells) {
          const double z = (p.y_m - w.centre_m) / w.width_m;
          phi -= w.depth * std::exp(-z * z);
        }
        return phi;
      },
      [wells](const Pose& p) {
        PoseGradient g{};
        for (const Well& w : wells) {
          const double z = (p.y_m - w.centre_m) / w.width_m;
          g.d_dy += w.depth * std::exp(-z * z) * 2.0 * z / w.width_m;
        }
        return g;
      });
}

// Two wells across a walk along y = 0, on a plateau Φ = 1: a shallow one
// 5 cm north (depth 0.02, width 3 cm) and a deep one 0.3 m south (depth 0.5,
// width 5 cm).
FormulaField TwoWells() { return Wells({{0.05, 0.03, 0.02}, {-0.3, 0.05, 0.5}}); }

// The bound's starts, made by hand: zero, then each guided walk's applied
// corrections (output − input; walks[0] is the unguided one) resampled to
// `knots` knots `dt_s` apart.
std::vector<std::vector<Velocity>> StartsOf(const std::vector<Trajectory>& walks, double dt_s, int knots) {
  std::vector<std::vector<Velocity>> starts = {std::vector<Velocity>(static_cast<std::size_t>(knots))};
  for (std::size_t w = 1; w < walks.size(); ++w) {
    std::vector<double> times;
    std::vector<Velocity> applied;
    for (const TrajectoryRow& r : walks[w].rows) {
      times.push_back(r.t_s);
      applied.push_back({r.output.vx_mps - r.input.vx_mps, r.output.vy_mps - r.input.vy_mps, 0.0});
    }
    starts.push_back(ResampleCorrections(times, applied, dt_s, knots));
  }
  return starts;
}

// Started from every walk, the bound keeps the plan of least J among the
// solves from each start, made here one by one. The walk into the shallow
// well is the best-scored start (Φ 0.98 from 0.5 s on, against 0.99 at
// −0.2 m from 1 s on, and 0.9988 for none), but a local solve's end depends
// on where it starts (Levenberg–Marquardt's trial steps reach the deep well
// from all three): the solve from it ends above another start's, so the
// best start alone is not the best plan.
TEST(OfflineBound, EveryStartKeepsTheLeastCostOfTheSolvesFromEachStart) {
  const FormulaField field = TwoWells();
  const ConstantInput scenario({0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}, 2.0);
  OfflineOptions options;
  options.lambda_dev = 0.0;
  const std::size_t knots = MakeOfflineProblem(scenario, options).input.size();
  std::vector<Velocity> none(knots), north(knots), south(knots);
  for (std::size_t k = 0; k < knots; ++k) {
    north[k].vy_mps = k < 5 ? 0.1 : 0.0;     // to +0.05 m by 0.5 s
    south[k].vy_mps = k < 10 ? -0.2 : 0.0;  // to −0.2 m by 1 s
  }
  const std::vector<Trajectory> walks = {Integrated(scenario, none), Integrated(scenario, north),
                                         Integrated(scenario, south)};
  const OfflinePlan best = OptimizeOfflineBound(field, scenario, walks, options, nullptr, BoundDeviation::kPriced);
  const OfflinePlan every = OptimizeOfflineBound(field, scenario, walks, options, nullptr, BoundDeviation::kPriced,
                                                 BoundStarts::kEvery);

  // The reference: the same solve (the bound's options) from each start:
  // zero, then each guided walk's corrections resampled to the knots.
  const OfflineOptions bound = every.options;
  ASSERT_NEAR(bound.dt_knot_s, kOfflineBoundKnotS, 1e-12);
  const std::vector<std::vector<Velocity>> starts =
      StartsOf(walks, bound.dt_knot_s, static_cast<int>(every.corrections.size()));
  std::vector<double> warm_cost, solved_cost;
  for (const std::vector<Velocity>& start : starts) {
    const OfflinePlan plan = OptimizeOffline(field, scenario, bound, start);
    warm_cost.push_back(plan.cost_warm_start);
    solved_cost.push_back(plan.cost_after);
  }
  // The premise: the north walk scores best, and its solve is not the least.
  ASSERT_LT(warm_cost[1], std::min(warm_cost[0], warm_cost[2]));
  const double least = *std::min_element(solved_cost.begin(), solved_cost.end());
  ASSERT_GT(solved_cost[1], least);

  EXPECT_DOUBLE_EQ(best.cost_after, solved_cost[1]);
  EXPECT_DOUBLE_EQ(every.cost_after, least);
  EXPECT_LT(every.cost_after, best.cost_after);
}

// What the view shows: `field`'s Φ for every texture (one camera).
class FieldJudge final : public ViewJudge {
 public:
  explicit FieldJudge(const FieldSource& field) : field_(field) {}
  ViewScore JudgeView(const Pose& pose, TextureSelection) const override {
    const double phi = field_.Value(pose).phi;
    return ViewScore{phi, 0, phi};
  }

 private:
  const FieldSource& field_;
};

// Played back, the bound from every start keeps the walk of least mean Φ as
// the judge sees it, within the tube of the walks, which need not be the
// plan of least J. The field it plans on has a deep well 0.3 m south,
// behind a ridge, that the judge does not see (as a surrogate's error
// would be): the solves that cross the ridge have the least J and the worst
// walks. The walk along x = 2.5 … 3.5,
// y = 3 crosses open floor of the bathhouse (checked).
TEST(OfflineBound, EveryStartPlayedBackKeepsTheWalkOfLeastMeanPhi) {
  const Scene scene = MakeBathhouse();
  const Raycaster raycaster(scene.GetMesh());
  const MotionModel motion(scene, raycaster);
  for (double x = 2.4; x <= 3.61; x += 0.1) {
    for (double y = 2.5; y <= 3.51; y += 0.1) ASSERT_TRUE(motion.IsWalkable(x, y)) << x << ", " << y;
  }
  const double y0 = 3.0;
  const FormulaField planned = Wells({{y0 + 0.05, 0.03, 0.02}, {y0 - 0.3, 0.08, 0.5}, {y0 - 0.04, 0.025, -0.05}});
  const FormulaField seen = Wells({{y0 + 0.05, 0.03, 0.02}, {y0 - 0.04, 0.025, -0.05}});
  const FieldJudge judge(seen);
  const ConstantInput scenario({2.5, y0, 0.0}, {0.5, 0.0, 0.0}, 2.0);
  const OfflineOptions options;
  const std::size_t knots = MakeOfflineProblem(scenario, options).input.size();
  std::vector<Velocity> none(knots), north(knots), south(knots);
  for (std::size_t k = 0; k < knots; ++k) {
    north[k].vy_mps = k < 5 ? 0.1 : 0.0;    // to +0.05 m by 0.5 s
    south[k].vy_mps = k < 15 ? -0.2 : 0.0;  // over the ridge to the deep well, −0.3 m, by 1.5 s
  }
  BoundPlayback playback{&motion, &judge, SimulationOptions{}};
  NoGuidance unguided_planner(planned);
  SimulationOptions unguided_options = playback.simulation;
  unguided_options.texture = TextureSelection::kNearest;
  const Trajectory unguided = Simulate(scenario, unguided_planner, motion, judge, unguided_options);
  const std::vector<Trajectory> walks = {unguided, Integrated(scenario, north), Integrated(scenario, south)};
  auto played_back_phi = [&](const OfflinePlan& plan) {
    OfflinePlanner planner(planned, plan, kOfflineBoundTrackingGainPerS);
    return CompareWalks(Simulate(scenario, planner, motion, judge, playback.simulation), unguided).mean_phi;
  };

  // The reference: each start solved (the bound's options) and played back.
  const OfflinePlan best = OptimizeOfflineBound(planned, scenario, walks, options);
  const OfflineOptions bound = best.options;
  const std::vector<std::vector<Velocity>> starts =
      StartsOf(walks, bound.dt_knot_s, static_cast<int>(best.corrections.size()));
  std::vector<double> cost, phi;
  for (const std::vector<Velocity>& start : starts) {
    const OfflinePlan plan = OptimizeOffline(planned, scenario, bound, start, best.problem.deviation_limit_m);
    cost.push_back(plan.cost_after);
    phi.push_back(played_back_phi(plan));
  }
  const auto least_cost = std::min_element(cost.begin(), cost.end()) - cost.begin();
  const auto least_phi = std::min_element(phi.begin(), phi.end()) - phi.begin();
  // The premise: the plan of least J is not the walk of least mean Φ.
  ASSERT_NE(least_cost, least_phi);

  const OfflinePlan by_cost =
      OptimizeOfflineBound(planned, scenario, walks, options, nullptr, BoundDeviation::kTube, BoundStarts::kEvery);
  const OfflinePlan by_phi = OptimizeOfflineBound(planned, scenario, walks, options, nullptr, BoundDeviation::kTube,
                                                  BoundStarts::kEvery, &playback);
  EXPECT_DOUBLE_EQ(by_cost.cost_after, cost[static_cast<std::size_t>(least_cost)]);
  EXPECT_DOUBLE_EQ(played_back_phi(by_phi), phi[static_cast<std::size_t>(least_phi)]);
  EXPECT_LT(played_back_phi(by_phi), played_back_phi(best));
  EXPECT_LT(played_back_phi(by_phi), played_back_phi(by_cost));
  // Priced, the playback is not used: the price decides.
  const OfflinePlan priced = OptimizeOfflineBound(planned, scenario, walks, options, nullptr,
                                                  BoundDeviation::kPriced, BoundStarts::kEvery, &playback);
  const OfflinePlan priced_by_cost =
      OptimizeOfflineBound(planned, scenario, walks, options, nullptr, BoundDeviation::kPriced, BoundStarts::kEvery);
  EXPECT_DOUBLE_EQ(priced.cost_after, priced_by_cost.cost_after);
  // A playback without a judge is refused.
  BoundPlayback blind{&motion, nullptr, SimulationOptions{}};
  EXPECT_THROW(OptimizeOfflineBound(planned, scenario, walks, options, nullptr, BoundDeviation::kTube,
                                    BoundStarts::kEvery, &blind),
               InputError);
}

// Φ = 1 − a·y: every metre north is worth a·dt of J per knot. A squared price
// λ_dev·d² meets that slope at d = a·dt/(2λ_dev) at every knot; a linear
// price λ_dev·d_ref·|d| never meets it: below a·dt/d_ref it pays to go as far
// as the bounds allow, above it not at all (down to the 1 cm where the price
// turns quadratic: d = a·dt·kLinearPriceFloorM/(λ_dev·d_ref)).
TEST(OfflineOptimizer, LinearPriceGoesAllTheWayOrNotAtAll) {
  const double a = 0.5;  // per metre
  const FormulaField field = Tilted(a);
  const ConstantInput scenario({0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}, 2.0);
  OfflineOptions options;
  options.end_tolerance_m = 1e6;  // no end condition
  options.end_tolerance_deg = 180.0;
  const double a_dt = a * options.dt_knot_s;  // 0.05 per knot
  auto final_deviation = [&](DeviationPrice price, double lambda_dev) {
    OfflineOptions o = options;
    o.deviation_price = price;
    o.lambda_dev = lambda_dev;
    const OfflinePlan plan = OptimizeOffline(field, scenario, o);
    return plan.poses.back().y_m - plan.input_poses.back().y_m;
  };
  // λ_dev = 1: the linear price's slope λ·d_ref = 0.1 is above a·dt = 0.05.
  EXPECT_NEAR(final_deviation(DeviationPrice::kSquared, 1.0), a_dt / 2.0, 0.005);
  EXPECT_LT(final_deviation(DeviationPrice::kLinear, 1.0), kLinearPriceFloorM);
  EXPECT_GT(final_deviation(DeviationPrice::kLinear, 1.0), 0.0);
  // λ_dev = 0.2: the linear slope 0.02 is below a·dt; the square stops at
  // a·dt/0.4 = 0.125 m, the linear price goes as far as the bound allows:
  // 2 s at 0.2 m/s.
  EXPECT_NEAR(final_deviation(DeviationPrice::kSquared, 0.2), a_dt / 0.4, 0.02);
  EXPECT_NEAR(final_deviation(DeviationPrice::kLinear, 0.2), 2.0 * options.max_correction_mps, 0.005);
}

}  // namespace
}  // namespace gf
