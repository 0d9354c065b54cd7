// guidefield — offline trajectory optimisation.
//
// Given a whole scenario, the best any planner could do knowing the user's
// future input: a bound for the online planners (greedy, look-ahead). The
// scenario's input is sampled at N = max(1, round(DurationS() / dt_knot))
// knots t_k = k·dt_knot along the input-only rollout (v_k = Input(t_k,
// s_k^input), so a scripted input, which ignores the pose, is sampled
// exactly, and a waypoint follower is sampled along its own unguided path),
// and the whole sequence of corrections u_0 … u_{N−1} is optimised with
// Ceres under the look-ahead planner's cost J (lookahead.h: the same terms,
// weights, units and bounds per component; the same code, planners/src/
// lookahead_cost.h), with u_{−1} = 0, plus an end condition:
//
//   minimise  J(u) + P(u),
//   P(u) = w_end·[ max(0, |e_xy| − z_m)² + (max(0, |e_θ| − z_deg) / degrees_per_metre)² ]
//   z = (1 − end_margin)·tolerance
//
// where e = s_N − s_N^input = dt·Σ u_k is where the optimised rollout ends
// relative to where the input alone ends (e_θ unwrapped). The penalty is a
// dead zone: inside z (the tolerance less a small margin, so that the
// finite weight's residual overshoot, about ∂J/∂e / 2w_end, still lands
// inside the tolerance) it is exactly zero, so the optimiser then minimises
// J itself. Hence the guarantee: if the warm start (e.g. greedy's
// corrections resampled to the knots, ResampleCorrections) ends within z,
// the plan's J is never above the warm start's J (Ceres' trust
// region only accepts steps that lower J + P, and the warm start is kept if
// it is still better). After the solve the achieved end error (|e_xy| in
// metres and the wrapped heading difference in degrees) is reported, and
// OptimizeOffline throws InputError ("infeasible") if it is still outside
// the tolerance.
//
// Walls and bounds are the motion model's business, as for the look-ahead
// planner: the rollout ignores them. Only the goal is checked, and only by
// the overload that is given the MotionModel: an input whose own walk ends
// inside geometry or out of bounds asks for a goal no visitor can reach. Played back through a MotionModel
// (OfflinePlanner in gf::Simulate) a blocked step makes the walk depart
// from the plan's rollout.
//
// Cost of a solve: the cost function is the look-ahead's, one dense
// parameter block of 3N corrections and 10N residuals (dense QR), so time
// and memory grow as N³ and N²; N is limited to kMaxOfflineKnots.
#pragma once

#include <string>
#include <vector>

#include "guidefield/planners/clearance.h"
#include "guidefield/planners/lookahead.h"
#include "guidefield/planners/motion.h"
#include "guidefield/planners/planner.h"
#include "guidefield/planners/scenario.h"
#include "guidefield/planners/simulation.h"

namespace gf {

inline constexpr int kMaxOfflineKnots = 600;
// The linear price's reweighted solves stop when no knot's deviation moved
// more than this in one solve, metres (OfflineOptions::deviation_price).
inline constexpr double kLinearPriceSettledM = 1e-3;

struct OfflineOptions {
  double dt_knot_s = 0.1;  // knot spacing
  // J's weights and the bounds on each component of the correction, with
  // the look-ahead planner's meaning and defaults (LookaheadOptions).
  double lambda_dev = LookaheadOptions{}.lambda_dev;
  double lambda_u = LookaheadOptions{}.lambda_u;
  double lambda_smooth = LookaheadOptions{}.lambda_smooth;
  double lambda_reversal = LookaheadOptions{}.lambda_reversal;
  double max_correction_mps = LookaheadOptions{}.max_correction_mps;
  double max_correction_dps = LookaheadOptions{}.max_correction_dps;
  double degrees_per_metre = LookaheadOptions{}.degrees_per_metre;
  double lambda_tube = LookaheadOptions{}.lambda_tube;  // with deviation limits (OptimizeOffline)
  double lambda_wall = LookaheadOptions{}.lambda_wall;  // with walls (OptimizeOffline)
  double wall_margin_m = LookaheadOptions{}.wall_margin_m;
  // How deviation is priced, as LookaheadOptions::deviation_price. With
  // kLinear (and λ_dev > 0) OptimizeOffline solves reweighted problems in
  // turn: the first weighted at the warm start's deviations, each next at
  // the plan of the one before and warm-started from it (LookaheadOptions
  // documents the weights), until no knot's deviation moved more than
  // kLinearPriceSettledM in a solve, or after linear_price_solves solves.
  DeviationPrice deviation_price = LookaheadOptions{}.deviation_price;
  double deviation_reference_m = LookaheadOptions{}.deviation_reference_m;  // d_ref, metres
  int linear_price_solves = 20;
  // The end condition: within end_tolerance_m (position) and
  // end_tolerance_deg (heading) of where the input alone ends, enforced by
  // the dead-zone penalty P above with weight end_weight per m² (heading in
  // metres through degrees_per_metre).
  double end_tolerance_m = 0.1;
  double end_tolerance_deg = 5.0;
  double end_weight = 1e4;
  double end_margin = 0.05;  // the dead zone ends at (1 − end_margin)·tolerance
  int max_iterations = 100;  // Levenberg–Marquardt iterations
  // Compare the analytic Jacobians with numeric ones (slow; for tests).
  bool check_gradients = false;
  // Throws InputError naming `context` for a knot spacing that is not finite
  // and > 0, a weight that is not finite and ≥ 0, an end weight that is not
  // finite and > 0, a tolerance that is not finite and ≥ 0, a bound that is
  // not finite and > 0 (degrees_per_metre too), an end margin outside
  // [0, 1), max_iterations or linear_price_solves < 1, an unknown
  // deviation price, or a deviation reference outside (0,
  // kMaxDeviationReferenceM].
  void Validate(const std::string& context) const;
  // The same weights, bounds and deviation price as LookaheadOptions
  // (horizon = dt = dt_knot), for LookaheadCost.
  LookaheadOptions CostOptions() const;
  // These options with J's weights, degrees_per_metre, the correction
  // bounds and the deviation price (and d_ref) taken from `lookahead` (the
  // inverse of CostOptions), so that the
  // offline optimum minimises the same J as a look-ahead planner.
  OfflineOptions WithCostOf(const LookaheadOptions& lookahead) const;
};

struct OfflinePlan {
  std::string scenario;
  OfflineOptions options;
  double dt_s = 0.0;                // knot spacing
  std::vector<double> knot_times;   // N: t_k = k·dt; u_k holds over [t_k, t_k + dt)
  LookaheadProblem problem;         // start, the input at the knots, u_{−1} = 0
  std::vector<Velocity> corrections;  // N: the optimised u_k
  std::vector<Pose> poses;          // N + 1: the rollout s_0 … s_N under input + corrections
  std::vector<Pose> input_poses;    // N + 1: the rollout of the input alone
  double cost_before = 0.0;         // J at zero correction
  double cost_warm_start = 0.0;     // J at the warm start (= cost_before without one; see below)
  double cost_after = 0.0;          // J at the plan
  double end_penalty = 0.0;         // P at the plan
  // J + P at the warm start, then after each Ceres iteration (never increasing).
  // With DeviationPrice::kLinear, cost_warm_start, cost_after, end_penalty,
  // this, iterations and solver_message are those of the last reweighted
  // solve (its J: problem keeps its weights; its warm start: the plan of
  // the solve before), so cost_warm_start is then not cost_before.
  std::vector<double> cost_history;
  double end_error_m = 0.0;    // |position of s_N − that of s_N^input|
  double end_error_deg = 0.0;  // |heading difference|, wrapped to [0, 180]
  int iterations = 0;
  std::string solver_message;  // Ceres' one-line report
};

// The offline problem of `scenario`: the start pose and the input sampled at
// the knots along the input-only rollout. Throws InputError for invalid
// options, a duration that is not finite and > 0, more than
// kMaxOfflineKnots knots, or a non-finite start or input.
LookaheadProblem MakeOfflineProblem(const Scenario& scenario, const OfflineOptions& options);

// J of `corrections` for `problem` (LookaheadCost with options.CostOptions()).
double OfflineCost(const FieldSource& field, const OfflineOptions& options, const LookaheadProblem& problem,
                   const std::vector<Velocity>& corrections);

// A piecewise-constant correction signal (corrections[i] holding over
// [times[i], times[i+1]), the last one until the end) averaged over each
// knot interval [k·dt, (k+1)·dt), k < knots — e.g. what a planner applied in
// gf::Simulate (output − input of each row), resampled to the knots. Time
// before times[0] counts as zero correction. Throws InputError for sizes
// that differ, times not increasing, dt not finite and > 0, or knots < 1.
std::vector<Velocity> ResampleCorrections(const std::vector<double>& times, const std::vector<Velocity>& corrections,
                                          double dt_s, int knots);

// Optimises the corrections of `scenario` over `field` (any gradient
// source), warm-started from `warm_start` (N knots, clipped to the bounds)
// or, if it is empty, from zero. Throws InputError for what
// MakeOfflineProblem rejects, a warm start of the wrong size or with a
// non-finite value, or an end error still outside the tolerance after the
// solve ("infeasible"); RuntimeFailure if Ceres fails.
//
// With `deviation_limit_m` (N values, metres; empty: none) the plan's
// position may lie at most that far from the input's own rollout at each
// knot, enforced by the tube term (LookaheadOptions::lambda_tube) — the
// offline bound limits deviation so rather than pricing it (DeviationLimits).
//
// With `walls` (not null) the rollout pays the look-ahead planner's wall
// barrier (LookaheadOptions::lambda_wall, ClearanceMap), so that the plan,
// played back through the motion model, is not one that walks through them.
OfflinePlan OptimizeOffline(const FieldSource& field, const Scenario& scenario, const OfflineOptions& options = {},
                            const std::vector<Velocity>& warm_start = {},
                            const std::vector<double>& deviation_limit_m = {}, const ClearanceMap* walls = nullptr);

// Per knot k = 1 … `knots` (at t = k·dt_knot_s), the largest position
// deviation (metres) any of `walks` had from `unguided` at that time (rows
// matched by time, linearly interpolated; a walk that ends earlier counts
// its last row): the tube within which the offline bound may move, so that
// it deviates at no time more than the online methods did. Throws
// InputError for an empty unguided walk, dt not finite and > 0, or knots < 1.
std::vector<double> DeviationLimits(const Trajectory& unguided, const std::vector<Trajectory>& walks,
                                    double dt_knot_s, int knots);

// The best place to start the offline solve from, knowing how other
// methods walked `scenario`: zero, or the corrections one of `walks`
// applied (output − input of its rows, resampled to the knots by
// ResampleCorrections and clipped to the bounds), whichever has the lowest
// J over `field` under the options' deviation price (the linear price
// exactly, λ_dev·d_ref·|d| per knot). Warm-started so, OptimizeOffline's
// plan is never worse under the squared price's J than any of those walks'
// corrections (open loop); under the linear price each reweighted solve is
// never worse than its own warm start under its own weights.
// With `deviation_limit_m` and `walls` the candidates are scored on the
// problem OptimizeOffline will solve with them (tube and barrier included).
std::vector<Velocity> BestWarmStart(const FieldSource& field, const Scenario& scenario, const OfflineOptions& options,
                                    const std::vector<Trajectory>& walks,
                                    const std::vector<double>& deviation_limit_m = {},
                                    const ClearanceMap* walls = nullptr);

// How firmly the offline bound's playback holds the visitor on its plan
// (OfflinePlanner's tracking gain, per second).
inline constexpr double kOfflineBoundTrackingGainPerS = 2.0;
// The offline bound's knot spacing, seconds (see OptimizeOfflineBound); a
// walk longer than kMaxOfflineKnots of them gets the spacing that fits.
inline constexpr double kOfflineBoundKnotS = 1.0 / 30.0;

// The offline bound of a comparison: the best mean Φ any planner could
// reach on `field` (the exact source) knowing the whole input, at no more
// deviation than the online methods used. Given their walks of `scenario`
// (`earlier`: the unguided walk first, then each method's guided walk), it
// optimises J with λ_dev = 0 and no end condition, within the deviation
// tube of those walks (DeviationLimits: at no knot further from the own
// path than the furthest of them, measured between the simulated walks,
// through the walls, and applied to the plan's open-loop rollout), on knots
// at most kOfflineBoundKnotS apart, paying the walls when given, warm-
// started from the best of them under J without the tube and walls
// (BestWarmStart; offline.cpp says why). So its J, tube and walls included,
// is never above that warm start's, but it is not guaranteed below every
// walk's. Play it back with OfflinePlanner(field, plan,
// kOfflineBoundTrackingGainPerS). Throws InputError for fewer than two
// walks, or what OptimizeOffline rejects.
//
// With BoundDeviation::kPriced the deviation is priced instead, at
// options.lambda_dev·|d|² per knot, or λ_dev·d_ref·|d| with
// options.deviation_price kLinear (so at 30 knots a second it weighs about
// 3× what the same λ_dev weighs in a planner's 0.1 s knots), and there is no
// tube: swept over λ_dev, the bound's mean Φ against its mean deviation is
// a front a method's (Φ, deviation) point can be set against
// (docs/planning.md). It is the best this local solve finds per price, not
// a proven optimum per mean deviation; the linear price is the one whose
// Lagrangian matches a budget on mean deviation.
//
// With BoundStarts::kEvery the local solve starts from every candidate
// BestWarmStart weighs (zero, then each guided walk's corrections), not
// only from the best of them, at 1 + (walks) solves instead of one; each
// solve is deterministic, so kBest's plan is among those made. Of them it
// keeps, the first on a tie:
// - within the tube, with `playback`: the plan whose walk, played back as
//   the comparison plays it (OfflinePlanner with
//   kOfflineBoundTrackingGainPerS through gf::Simulate with playback's
//   motion, judge and options), has the least mean Φ, so that walk's mean Φ
//   is never above kBest's. Least J is not least mean Φ: J is summed on the
//   open-loop rollout, through the wall barrier instead of the motion
//   model's walls (docs/planning.md).
// - without `playback`, or priced (BoundDeviation::kPriced: the price is
//   the point, and mean Φ alone would take the most deviation): the plan of
//   least J on the problem solved (the options' deviation price, tube and
//   walls included), so its J is never above kBest's.
// A solve that stalls in the basin its start lies in, as a start scored
// best without the tube can, is then outvoted by one that does not. With
// kEvery, a `playback` whose motion or judge is null is refused
// (InputError); with kBest it is not used.
enum class BoundDeviation { kTube, kPriced };
enum class BoundStarts { kBest, kEvery };
// How a comparison plays a bound's plan back (RunComparison's guided walks).
struct BoundPlayback {
  const MotionModel* motion = nullptr;  // not owned; outlives the call
  const ViewJudge* judge = nullptr;     // not owned; judges the played-back views
  SimulationOptions simulation;         // e.g. GuidedSimulationOptions (comparison.h)
};
OfflinePlan OptimizeOfflineBound(const FieldSource& field, const Scenario& scenario,
                                 const std::vector<Trajectory>& earlier, const OfflineOptions& options,
                                 const ClearanceMap* walls = nullptr, BoundDeviation deviation = BoundDeviation::kTube,
                                 BoundStarts starts = BoundStarts::kBest, const BoundPlayback* playback = nullptr);

// Throws InputError "scenario NAME: infeasible: the input's own walk ends at
// (x, y), inside geometry or outside the walkable bounds" if the input alone
// (sampled as MakeOfflineProblem samples it) ends where no visitor can stand
// in `motion`'s scene (MotionModel::IsWalkable); InputError for what
// MakeOfflineProblem rejects.
void RequireReachableGoal(const Scenario& scenario, const MotionModel& motion, const OfflineOptions& options = {});

// OptimizeOffline for a visitor walking through `motion`'s scene:
// RequireReachableGoal first, before any solve.
OfflinePlan OptimizeOffline(const FieldSource& field, const Scenario& scenario, const MotionModel& motion,
                            const OfflineOptions& options = {}, const std::vector<Velocity>& warm_start = {});

// Plays an OfflinePlan back as a Planner: at Step(state at t, input) the
// output is the input plus the plan's correction at t, piecewise constant
// (u_k for t ∈ [t_k, t_k + dt); zero before 0 and from N·dt on). The plan
// is open loop: the pose is used only for Φ. phi, cost and confidence come
// from FieldSource::Value at the pose. So it plugs into gf::Simulate like
// the other planners.
//
// With tracking_gain_per_s > 0 the playback is closed loop: the correction
// is the plan's u(t) plus tracking_gain_per_s × (the plan's pose at t − the
// visitor's pose) (m/s per m, °/s per °; the planned poses linearly
// interpolated between knots), so that a visitor whose input or walls took
// them off the plan is steered back onto it.
//
// Either way the visitor's cap then holds, as greedy guidance and the
// look-ahead apply theirs: the translation scaled down as a vector to
// max_correction_mps (keeping its direction), the rotation clamped to
// ±max_correction_dps. The plan's bounds are per component, so a diagonal
// knot may ask for up to √2 × the cap; such a knot is played at the cap
// along its direction, and the walk then lies off the plan. capped is set
// when the translation reaches the cap or the rotation its bound.
class OfflinePlanner final : public Planner {
 public:
  // `field` must outlive the planner. Throws InputError for a gain that is
  // not finite and >= 0.
  OfflinePlanner(const FieldSource& field, OfflinePlan plan, double tracking_gain_per_s = 0.0);
  std::string Name() const override { return "offline"; }
  PlannerOutput Step(const PlannerState& state, const Velocity& input) override;
  const OfflinePlan& Plan() const { return plan_; }
  Velocity CorrectionAt(double t_s) const;

 private:
  const FieldSource& field_;
  OfflinePlan plan_;
  double tracking_gain_per_s_ = 0.0;
};

}  // namespace gf
