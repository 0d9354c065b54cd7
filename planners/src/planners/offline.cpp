#include "guidefield/planners/offline.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include "guidefield/core/error.h"
#include "internal/stringprintf.h"
#include "lookahead_cost.h"

namespace gf {

namespace {

using detail::kResidualEpsilon;

// e = s_N − s_N^input = dt·Σ u_k (heading unwrapped).
void EndError(const double* x, int knots, double dt, double e[3]) {
  e[0] = e[1] = e[2] = 0.0;
  for (int k = 0; k < knots; ++k) {
    for (int c = 0; c < 3; ++c) e[c] += x[3 * k + c] * dt;
  }
}

// Where the penalty's dead zone ends: inside the tolerance by end_margin.
double DeadZoneM(const OfflineOptions& o) { return (1.0 - o.end_margin) * o.end_tolerance_m; }
double DeadZoneDeg(const OfflineOptions& o) { return (1.0 - o.end_margin) * o.end_tolerance_deg; }

// The dead-zone end penalty P as two residuals (½Σr² = P): position and
// heading, each √(2·w_end)·w_c·(excess over the tolerance).
class EndCostFunction final : public ceres::CostFunction {
 public:
  EndCostFunction(const OfflineOptions& options, int knots) : options_(options), knots_(knots) {
    set_num_residuals(2);
    mutable_parameter_block_sizes()->push_back(3 * knots_);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const int cols = 3 * knots_;
    const double dt = options_.dt_knot_s;
    const double a = std::sqrt(2.0 * options_.end_weight);
    double e[3];
    EndError(x, knots_, dt, e);
    const double distance = std::hypot(e[0], e[1]);
    const double excess_m = std::max(0.0, distance - DeadZoneM(options_));
    const double excess_deg = std::max(0.0, std::fabs(e[2]) - DeadZoneDeg(options_));
    const double sign = e[2] < 0.0 ? -1.0 : 1.0;
    residuals[0] = a * excess_m;
    residuals[1] = a * sign * excess_deg / options_.degrees_per_metre;
    double* jac = jacobians != nullptr ? jacobians[0] : nullptr;
    if (jac == nullptr) return true;
    std::fill(jac, jac + 2 * cols, 0.0);
    for (int k = 0; k < knots_; ++k) {
      if (excess_m > 0.0 && distance > 0.0) {
        jac[3 * k] = a * dt * e[0] / distance;
        jac[3 * k + 1] = a * dt * e[1] / distance;
      }
      if (excess_deg > 0.0) jac[cols + 3 * k + 2] = a * dt / options_.degrees_per_metre;
    }
    return true;
  }

 private:
  const OfflineOptions& options_;
  int knots_;
};

double EndPenalty(const OfflineOptions& o, const double* x, int knots) {
  double e[3];
  EndError(x, knots, o.dt_knot_s, e);
  const double excess_m = std::max(0.0, std::hypot(e[0], e[1]) - DeadZoneM(o));
  const double excess_m_theta = std::max(0.0, std::fabs(e[2]) - DeadZoneDeg(o)) / o.degrees_per_metre;
  return o.end_weight * (excess_m * excess_m + excess_m_theta * excess_m_theta);
}

std::vector<Pose> RolloutWithStart(const LookaheadProblem& problem, double dt, const std::vector<double>& x) {
  std::vector<Pose> states;
  detail::Rollout(problem, dt, x.data(), states);
  Pose start = problem.start;
  start.theta_deg = WrapDegrees(start.theta_deg);
  states.insert(states.begin(), start);
  return states;
}

bool Finite(const Velocity& v) {
  return std::isfinite(v.vx_mps) && std::isfinite(v.vy_mps) && std::isfinite(v.omega_dps);
}

bool Finite(const Pose& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_deg); }

}  // namespace

void OfflineOptions::Validate(const std::string& context) const {
  if (!std::isfinite(dt_knot_s) || dt_knot_s <= 0.0) {
    throw InputError(context + ": the knot spacing must be a number > 0 s");
  }
  const double weights[] = {lambda_dev, lambda_u, lambda_smooth, lambda_reversal, lambda_tube, lambda_wall, wall_margin_m};
  for (double w : weights) {
    if (!std::isfinite(w) || w < 0.0) throw InputError(context + ": the weights must be finite numbers >= 0");
  }
  if (!std::isfinite(end_weight) || end_weight <= 0.0) {
    throw InputError(context + ": the end weight must be a finite number > 0");
  }
  const double tolerances[] = {end_tolerance_m, end_tolerance_deg};
  for (double t : tolerances) {
    if (!std::isfinite(t) || t < 0.0) throw InputError(context + ": the end tolerances must be finite numbers >= 0");
  }
  const double bounds[] = {max_correction_mps, max_correction_dps};
  for (double b : bounds) {
    if (!std::isfinite(b) || b <= 0.0) throw InputError(context + ": the correction bounds must be finite numbers > 0");
  }
  if (!std::isfinite(degrees_per_metre) || degrees_per_metre <= 0.0) {
    throw InputError(context + ": degrees_per_metre must be a finite number > 0");
  }
  if (deviation_price != DeviationPrice::kSquared && deviation_price != DeviationPrice::kLinear) {
    throw InputError(context + ": unknown deviation price");
  }
  if (linear_price_solves < 1) throw InputError(context + ": linear_price_solves must be at least 1");
  if (!std::isfinite(deviation_reference_m) || deviation_reference_m <= 0.0 ||
      deviation_reference_m > kMaxDeviationReferenceM) {
    throw InputError(context +
                     StringPrintf(": the deviation reference must be a number in (0, %g] m", kMaxDeviationReferenceM));
  }
  if (!std::isfinite(end_margin) || end_margin < 0.0 || end_margin >= 1.0) {
    throw InputError(context + ": the end margin must be in [0, 1)");
  }
  if (max_iterations < 1) throw InputError(context + ": max_iterations must be >= 1");
}

LookaheadOptions OfflineOptions::CostOptions() const {
  LookaheadOptions o;
  o.solver = LookaheadSolver::kCeres;
  o.horizon_s = dt_knot_s;
  o.dt_plan_s = dt_knot_s;
  o.lambda_dev = lambda_dev;
  o.lambda_u = lambda_u;
  o.lambda_smooth = lambda_smooth;
  o.lambda_reversal = lambda_reversal;
  o.degrees_per_metre = degrees_per_metre;
  o.lambda_tube = lambda_tube;
  o.lambda_wall = lambda_wall;
  o.wall_margin_m = wall_margin_m;
  o.max_correction_mps = max_correction_mps;
  o.max_correction_dps = max_correction_dps;
  o.max_iterations = max_iterations;
  o.check_gradients = check_gradients;
  o.deviation_price = deviation_price;
  o.deviation_reference_m = deviation_reference_m;
  return o;
}

OfflineOptions OfflineOptions::WithCostOf(const LookaheadOptions& lookahead) const {
  OfflineOptions o = *this;
  o.lambda_dev = lookahead.lambda_dev;
  o.lambda_u = lookahead.lambda_u;
  o.lambda_smooth = lookahead.lambda_smooth;
  o.lambda_reversal = lookahead.lambda_reversal;
  o.degrees_per_metre = lookahead.degrees_per_metre;
  o.lambda_tube = lookahead.lambda_tube;
  o.lambda_wall = lookahead.lambda_wall;
  o.wall_margin_m = lookahead.wall_margin_m;
  o.max_correction_mps = lookahead.max_correction_mps;
  o.max_correction_dps = lookahead.max_correction_dps;
  o.deviation_price = lookahead.deviation_price;
  o.deviation_reference_m = lookahead.deviation_reference_m;
  return o;
}

LookaheadProblem MakeOfflineProblem(const Scenario& scenario, const OfflineOptions& options) {
  options.Validate("offline");
  const std::string context = "offline: scenario " + scenario.Name();
  const double duration = scenario.DurationS();
  if (!std::isfinite(duration) || duration <= 0.0) throw InputError(context + ": the duration must be a number > 0 s");
  const double dt = options.dt_knot_s;
  if (duration / dt > kMaxOfflineKnots + 0.5) {
    throw InputError(context + ": more than " + std::to_string(kMaxOfflineKnots) +
                     " knots; use a coarser knot spacing");
  }
  const int knots = std::max(1, static_cast<int>(std::lround(duration / dt)));
  LookaheadProblem problem;
  problem.start = scenario.Start();
  if (!Finite(problem.start)) throw InputError(context + ": the start pose must be finite");
  problem.previous_correction = {};
  problem.input.resize(static_cast<std::size_t>(knots));
  Pose s = problem.start;
  s.theta_deg = WrapDegrees(s.theta_deg);
  for (int k = 0; k < knots; ++k) {
    const Velocity v = scenario.Input(k * dt, s);
    if (!Finite(v)) throw InputError(context + ": the input at t = " + std::to_string(k * dt) + " s is not finite");
    problem.input[static_cast<std::size_t>(k)] = v;
    s.x_m += v.vx_mps * dt;
    s.y_m += v.vy_mps * dt;
    s.theta_deg = WrapDegrees(s.theta_deg + v.omega_dps * dt);
  }
  return problem;
}

double OfflineCost(const FieldSource& field, const OfflineOptions& options, const LookaheadProblem& problem,
                   const std::vector<Velocity>& corrections) {
  return LookaheadCost(field, options.CostOptions(), problem, corrections);
}

std::vector<Velocity> ResampleCorrections(const std::vector<double>& times, const std::vector<Velocity>& corrections,
                                          double dt_s, int knots) {
  if (times.size() != corrections.size()) throw InputError("offline: resample: times and corrections differ in size");
  if (!std::isfinite(dt_s) || dt_s <= 0.0) throw InputError("offline: resample: dt must be a number > 0 s");
  if (knots < 1) throw InputError("offline: resample: knots must be >= 1");
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || (i > 0 && times[i] <= times[i - 1])) {
      throw InputError("offline: resample: times must be finite and increasing");
    }
  }
  std::vector<Velocity> out(static_cast<std::size_t>(knots));
  for (int k = 0; k < knots; ++k) {
    const double a = k * dt_s;
    const double b = (k + 1) * dt_s;
    Velocity sum;
    for (std::size_t i = 0; i < times.size(); ++i) {
      const double lo = std::max(a, times[i]);
      const double hi = std::min(b, i + 1 < times.size() ? times[i + 1] : b);
      if (hi <= lo) continue;
      const double w = (hi - lo) / dt_s;
      sum.vx_mps += w * corrections[i].vx_mps;
      sum.vy_mps += w * corrections[i].vy_mps;
      sum.omega_dps += w * corrections[i].omega_dps;
    }
    out[static_cast<std::size_t>(k)] = sum;
  }
  return out;
}

namespace {
// One solve of J + P over `problem` from `warm` (in the bounds, finite), never
// returning worse than the warm start: fills plan's warm-start and final
// costs, history, iterations, solver message and corrections.
void SolveOfflineOnce(const FieldSource& field, const OfflineOptions& options, const LookaheadProblem& problem,
                      const std::vector<Velocity>& warm, OfflinePlan& plan) {
  const LookaheadOptions cost_options = options.CostOptions();
  const int n = static_cast<int>(problem.input.size());
  plan.cost_history.clear();
  plan.cost_warm_start = LookaheadCost(field, cost_options, problem, warm);
  const std::vector<double> x_warm = detail::Flatten(warm);
  const double objective_warm = plan.cost_warm_start + EndPenalty(options, x_warm.data(), n);

  std::vector<double> x = x_warm;
  detail::LookaheadCostFunction cost_function(field, cost_options, problem);
  EndCostFunction end_function(options, n);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres_problem.AddResidualBlock(&cost_function, nullptr, x.data());
  ceres_problem.AddResidualBlock(&end_function, nullptr, x.data());
  detail::BoundCorrections(ceres_problem, x.data(), n, cost_options);
  // QR: a knot per 0.1 s of the whole walk and a deviation tube, where the
  // normal equations' squared condition number is not worth the risk.
  const ceres::Solver::Options solver_options =
      detail::CorrectionSolverOptions(options.max_iterations, options.check_gradients, ceres::DENSE_QR);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  plan.solver_message = summary.BriefReport();
  if (summary.termination_type == ceres::FAILURE) {
    throw RuntimeFailure("offline: scenario " + plan.scenario + ": Ceres failed: " + summary.message);
  }
  // Ceres' cost is ½Σr² = J + P + N·ε²/2 (the Φ residuals' ε).
  const double offset = 0.5 * n * kResidualEpsilon * kResidualEpsilon;
  for (std::size_t i = 0; i < summary.iterations.size(); ++i) {
    // A rejected step's cost is the trial point's, not the iterate's.
    const ceres::IterationSummary& it = summary.iterations[i];
    if (i == 0 || it.step_is_successful) plan.cost_history.push_back(it.cost - offset);
  }
  plan.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);

  std::vector<Velocity> corrections = detail::Unflatten(x.data(), n);
  double cost_after = LookaheadCost(field, cost_options, problem, corrections);
  double penalty = EndPenalty(options, x.data(), n);
  if (cost_after + penalty > objective_warm) {  // never return worse than the warm start
    corrections = warm;
    x = x_warm;
    cost_after = plan.cost_warm_start;
    penalty = EndPenalty(options, x.data(), n);
  }
  plan.corrections = std::move(corrections);
  plan.cost_after = cost_after;
  plan.end_penalty = penalty;
}

}  // namespace

OfflinePlan OptimizeOffline(const FieldSource& field, const Scenario& scenario, const OfflineOptions& options,
                            const std::vector<Velocity>& warm_start, const std::vector<double>& deviation_limit_m,
                            const ClearanceMap* walls) {
  OfflinePlan plan;
  plan.problem = MakeOfflineProblem(scenario, options);  // validates the options
  plan.problem.walls = walls;
  if (!deviation_limit_m.empty()) {
    if (deviation_limit_m.size() != plan.problem.input.size()) {
      throw InputError("offline: " + std::to_string(deviation_limit_m.size()) + " deviation limits for " +
                       std::to_string(plan.problem.input.size()) + " knots");
    }
    for (double d : deviation_limit_m) {
      if (!std::isfinite(d) || d < 0.0) throw InputError("offline: the deviation limits must be finite and >= 0 m");
    }
    plan.problem.deviation_limit_m = deviation_limit_m;
  }
  plan.scenario = scenario.Name();
  plan.options = options;
  plan.dt_s = options.dt_knot_s;
  const LookaheadOptions cost_options = options.CostOptions();
  const LookaheadProblem& problem = plan.problem;
  const int n = static_cast<int>(problem.input.size());
  const double dt = options.dt_knot_s;
  for (int k = 0; k < n; ++k) plan.knot_times.push_back(k * dt);

  std::vector<Velocity> warm(static_cast<std::size_t>(n));
  if (!warm_start.empty()) {
    if (warm_start.size() != warm.size()) {
      throw InputError("offline: the warm start has " + std::to_string(warm_start.size()) + " corrections for " +
                       std::to_string(n) + " knots");
    }
    for (std::size_t k = 0; k < warm.size(); ++k) {
      const Velocity& u = warm_start[k];
      if (!Finite(u)) throw InputError("offline: the warm start must be finite");
      warm[k] = {std::clamp(u.vx_mps, -options.max_correction_mps, options.max_correction_mps),
                 std::clamp(u.vy_mps, -options.max_correction_mps, options.max_correction_mps),
                 std::clamp(u.omega_dps, -options.max_correction_dps, options.max_correction_dps)};
    }
  }
  plan.cost_before = LookaheadCost(field, cost_options, problem, std::vector<Velocity>(warm.size()));
  if (options.deviation_price == DeviationPrice::kLinear && options.lambda_dev > 0.0) {
    // Reweighted least squares (OfflineOptions::deviation_price): the first
    // solve weighted at the warm start, each next at the plan before, until
    // the deviations settle.
    std::vector<Velocity> start = warm;
    auto before = detail::PositionDeviations(cost_options, plan.problem, detail::Flatten(start).data());
    for (int solve = 0; solve < options.linear_price_solves; ++solve) {
      plan.problem.position_deviation_weight = detail::LinearPriceWeights(cost_options, before);
      SolveOfflineOnce(field, options, plan.problem, start, plan);
      const auto after = detail::PositionDeviations(cost_options, plan.problem, detail::Flatten(plan.corrections).data());
      double moved_m = 0.0;
      for (std::size_t k = 0; k < before.size(); ++k) {
        moved_m = std::max(moved_m, std::hypot(after[k][0] - before[k][0], after[k][1] - before[k][1]));
      }
      if (moved_m <= kLinearPriceSettledM) break;
      start = plan.corrections;
      before = after;
    }
  } else {
    SolveOfflineOnce(field, options, plan.problem, warm, plan);
  }
  const std::vector<double> x = detail::Flatten(plan.corrections);
  plan.poses = RolloutWithStart(problem, dt, x);
  plan.input_poses = RolloutWithStart(problem, dt, std::vector<double>(x.size(), 0.0));
  const Pose& end = plan.poses.back();
  const Pose& target = plan.input_poses.back();
  plan.end_error_m = std::hypot(end.x_m - target.x_m, end.y_m - target.y_m);
  plan.end_error_deg = std::fabs(AngleDifferenceDegrees(end.theta_deg, target.theta_deg));
  const double slack = 1e-9;
  if (plan.end_error_m > options.end_tolerance_m + slack || plan.end_error_deg > options.end_tolerance_deg + slack) {
    std::ostringstream message;
    message << "offline: scenario " << plan.scenario << ": infeasible: the optimised trajectory ends "
            << plan.end_error_m << " m and " << plan.end_error_deg << " deg from where the input ends (tolerance "
            << options.end_tolerance_m << " m, " << options.end_tolerance_deg
            << " deg); raise end_weight or the tolerance, or widen the correction bounds";
    throw InputError(message.str());
  }
  return plan;
}

void RequireReachableGoal(const Scenario& scenario, const MotionModel& motion, const OfflineOptions& options) {
  // The goal is where the input alone ends (the same rollout as the plan's
  // input_poses); one inside geometry or out of bounds cannot be reached by a
  // walking visitor.
  const LookaheadProblem problem = MakeOfflineProblem(scenario, options);
  const Pose goal = RolloutWithStart(problem, options.dt_knot_s, std::vector<double>(3 * problem.input.size(), 0.0)).back();
  if (!motion.IsWalkable(goal.x_m, goal.y_m)) {
    // Centimetres for a coordinate of an ordinary scene, four significant
    // digits beyond 1e6 m: a goal at 1e200 m reads 1e+200, not 200 digits.
    const auto coordinate = [](double v) { return StringPrintf(std::fabs(v) < 1e6 ? "%.2f" : "%.4g", v); };
    throw InputError("scenario " + scenario.Name() + ": infeasible: the input's own walk ends at (" +
                     coordinate(goal.x_m) + ", " + coordinate(goal.y_m) +
                     "), inside geometry or outside the walkable bounds");
  }
}

namespace {
// The pose of `walk` at time t (rows linearly interpolated by time; clamped
// to the first and last rows).
std::pair<double, double> PositionAt(const Trajectory& walk, double t) {
  const std::vector<TrajectoryRow>& rows = walk.rows;
  if (t <= rows.front().t_s) return {rows.front().pose.x_m, rows.front().pose.y_m};
  if (t >= rows.back().t_s) return {rows.back().pose.x_m, rows.back().pose.y_m};
  const auto after = std::lower_bound(rows.begin(), rows.end(), t,
                                      [](const TrajectoryRow& r, double time) { return r.t_s < time; });
  const TrajectoryRow& b = *after;
  const TrajectoryRow& a = *(after - 1);
  const double f = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0.0;
  return {a.pose.x_m + f * (b.pose.x_m - a.pose.x_m), a.pose.y_m + f * (b.pose.y_m - a.pose.y_m)};
}
}  // namespace

std::vector<double> DeviationLimits(const Trajectory& unguided, const std::vector<Trajectory>& walks,
                                    double dt_knot_s, int knots) {
  if (unguided.rows.empty()) throw InputError("offline: deviation limits: the unguided walk has no rows");
  if (!std::isfinite(dt_knot_s) || dt_knot_s <= 0.0) throw InputError("offline: deviation limits: dt must be > 0 s");
  if (knots < 1) throw InputError("offline: deviation limits: knots must be >= 1");
  std::vector<double> limit(static_cast<std::size_t>(knots), 0.0);
  for (const Trajectory& walk : walks) {
    if (walk.rows.empty()) continue;
    for (int k = 1; k <= knots; ++k) {
      const double t = k * dt_knot_s;
      const auto [gx, gy] = PositionAt(walk, t);
      const auto [ux, uy] = PositionAt(unguided, t);
      double& l = limit[static_cast<std::size_t>(k - 1)];
      l = std::max(l, std::hypot(gx - ux, gy - uy));
    }
  }
  return limit;
}

namespace {
// J of `corrections` under the options' deviation price. The linear price is
// λ_dev·d_ref·|d| per knot exactly: twice LinearPriceWeights at these
// corrections makes the weighted square equal to it (above
// kLinearPriceFloorM; below, the quadratic that meets it there).
double PricedCost(const FieldSource& field, const OfflineOptions& options, LookaheadProblem problem,
                  const std::vector<Velocity>& corrections) {
  if (options.deviation_price == DeviationPrice::kLinear && options.lambda_dev > 0.0) {
    const LookaheadOptions cost_options = options.CostOptions();
    problem.position_deviation_weight = detail::LinearPriceWeights(
        cost_options, detail::PositionDeviations(cost_options, problem, detail::Flatten(corrections).data()));
    for (double& w : problem.position_deviation_weight) w *= 2.0;
  }
  return OfflineCost(field, options, problem, corrections);
}
}  // namespace

namespace {
// The problem OptimizeOffline solves for these limits and walls, checked as
// it checks them.
LookaheadProblem SolvedProblem(const Scenario& scenario, const OfflineOptions& options,
                               const std::vector<double>& deviation_limit_m, const ClearanceMap* walls) {
  LookaheadProblem problem = MakeOfflineProblem(scenario, options);
  if (!deviation_limit_m.empty() && deviation_limit_m.size() != problem.input.size()) {
    throw InputError("offline: " + std::to_string(deviation_limit_m.size()) + " deviation limits for " +
                     std::to_string(problem.input.size()) + " knots");
  }
  problem.deviation_limit_m = deviation_limit_m;
  problem.walls = walls;
  return problem;
}

// The places an offline solve may start from, knowing `walks`: zero, then
// the corrections each walk with rows applied (output − input, resampled to
// the knots, clipped to the bounds), in the walks' order.
std::vector<std::vector<Velocity>> WarmStartCandidates(const OfflineOptions& options, int knots,
                                                       const std::vector<Trajectory>& walks) {
  std::vector<std::vector<Velocity>> candidates = {std::vector<Velocity>(static_cast<std::size_t>(knots))};
  for (const Trajectory& walk : walks) {
    if (walk.rows.empty()) continue;
    std::vector<double> times;
    std::vector<Velocity> applied;
    for (const TrajectoryRow& r : walk.rows) {
      times.push_back(r.t_s);
      applied.push_back({r.output.vx_mps - r.input.vx_mps, r.output.vy_mps - r.input.vy_mps,
                         r.output.omega_dps - r.input.omega_dps});
    }
    std::vector<Velocity> warm = ResampleCorrections(times, applied, options.dt_knot_s, knots);
    for (Velocity& u : warm) {
      u.vx_mps = std::clamp(u.vx_mps, -options.max_correction_mps, options.max_correction_mps);
      u.vy_mps = std::clamp(u.vy_mps, -options.max_correction_mps, options.max_correction_mps);
      u.omega_dps = std::clamp(u.omega_dps, -options.max_correction_dps, options.max_correction_dps);
    }
    candidates.push_back(std::move(warm));
  }
  return candidates;
}
}  // namespace

std::vector<Velocity> BestWarmStart(const FieldSource& field, const Scenario& scenario, const OfflineOptions& options,
                                    const std::vector<Trajectory>& walks, const std::vector<double>& deviation_limit_m,
                                    const ClearanceMap* walls) {
  const LookaheadProblem problem = SolvedProblem(scenario, options, deviation_limit_m, walls);
  std::vector<std::vector<Velocity>> candidates =
      WarmStartCandidates(options, static_cast<int>(problem.input.size()), walks);
  std::size_t best = 0;
  double best_cost = PricedCost(field, options, problem, candidates[0]);
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    const double cost = PricedCost(field, options, problem, candidates[i]);
    if (cost < best_cost) {
      best_cost = cost;
      best = i;
    }
  }
  return std::move(candidates[best]);
}

OfflinePlan OptimizeOfflineBound(const FieldSource& field, const Scenario& scenario,
                                 const std::vector<Trajectory>& earlier, const OfflineOptions& options,
                                 const ClearanceMap* walls, BoundDeviation deviation, BoundStarts starts,
                                 const BoundPlayback* playback) {
  if (earlier.size() < 2) throw InputError("offline bound: needs the unguided walk and at least one guided walk");
  if (starts == BoundStarts::kEvery && playback != nullptr &&
      (playback->motion == nullptr || playback->judge == nullptr)) {
    throw InputError("offline bound: the playback needs a motion model and a judge");
  }
  // Deviation is limited by the tube (or, kPriced, priced at λ_dev). Φ is sampled at the knots
  // only, and between them the ray-cast Φ has kinks at the centimetre
  // scale (docs/method.md): knots kOfflineBoundKnotS apart (2.8 cm at
  // 0.83 m/s) keep the plan from finding low Φ at the knots and high Φ
  // between them.
  OfflineOptions bound = options;
  if (deviation == BoundDeviation::kTube) bound.lambda_dev = 0.0;
  bound.dt_knot_s = std::min(options.dt_knot_s,
                             std::max(kOfflineBoundKnotS, scenario.DurationS() / kMaxOfflineKnots * (1.0 + 1e-9)));
  bound.end_tolerance_m = 1e6;
  bound.end_tolerance_deg = 180.0;
  const std::vector<Trajectory> guided(earlier.begin() + 1, earlier.end());
  const int knots = static_cast<int>(MakeOfflineProblem(scenario, bound).input.size());
  const std::vector<double> limits = deviation == BoundDeviation::kTube
                                         ? DeviationLimits(earlier.front(), guided, bound.dt_knot_s, knots)
                                         : std::vector<double>{};
  // The start is scored without the tube and the walls. Replayed open loop
  // (on inputs sampled along the unguided path, without walls), a walk's
  // corrections leave the tube where the walk itself met walls. Scored with
  // the tube, no correction at all wins too often. Measured on the reference
  // batch (20 walks): bound 0.0717 scored so, 0.0685 scored without.
  if (starts == BoundStarts::kBest) {
    const std::vector<Velocity> warm = BestWarmStart(field, scenario, bound, guided);
    return OptimizeOffline(field, scenario, bound, warm, limits, walls);
  }
  // Every start, judged by its walk's mean Φ played back (within the tube,
  // mean Φ is what the bound is for), or else on the problem the solves
  // share (tube and walls included): what each solve minimises. Priced,
  // the price is the point: mean Φ alone would take the most deviation.
  const LookaheadProblem solved = SolvedProblem(scenario, bound, limits, walls);
  const bool played_back = playback != nullptr && deviation == BoundDeviation::kTube;
  const auto score = [&](const OfflinePlan& plan) {
    if (!played_back) return PricedCost(field, bound, solved, plan.corrections);
    OfflinePlanner planner(field, plan, kOfflineBoundTrackingGainPerS);
    const Trajectory walk = Simulate(scenario, planner, *playback->motion, *playback->judge, playback->simulation);
    return CompareWalks(walk, earlier.front()).mean_phi;
  };
  std::optional<OfflinePlan> best;
  double best_cost = 0.0;
  for (const std::vector<Velocity>& warm : WarmStartCandidates(bound, knots, guided)) {
    OfflinePlan plan = OptimizeOffline(field, scenario, bound, warm, limits, walls);
    const double cost = score(plan);
    if (!best || cost < best_cost) {
      best_cost = cost;
      best = std::move(plan);
    }
  }
  return std::move(*best);
}

OfflinePlan OptimizeOffline(const FieldSource& field, const Scenario& scenario, const MotionModel& motion,
                            const OfflineOptions& options, const std::vector<Velocity>& warm_start) {
  RequireReachableGoal(scenario, motion, options);
  return OptimizeOffline(field, scenario, options, warm_start);
}

OfflinePlanner::OfflinePlanner(const FieldSource& field, OfflinePlan plan, double tracking_gain_per_s)
    : field_(field), plan_(std::move(plan)), tracking_gain_per_s_(tracking_gain_per_s) {
  plan_.options.Validate("offline planner");
  if (!std::isfinite(tracking_gain_per_s) || tracking_gain_per_s < 0.0) {
    throw InputError("offline planner: the tracking gain must be a finite number >= 0 per s");
  }
  if (!std::isfinite(plan_.dt_s) || plan_.dt_s <= 0.0) {
    throw InputError("offline planner: the plan's knot spacing must be a number > 0 s");
  }
}

Velocity OfflinePlanner::CorrectionAt(double t_s) const {
  if (!std::isfinite(t_s) || t_s < 0.0 || plan_.corrections.empty()) return {};
  // The small slack keeps t = k·dt, accumulated in floating point, on knot k.
  const double at = t_s / plan_.dt_s + 1e-9;
  if (at >= static_cast<double>(plan_.corrections.size())) return {};
  return plan_.corrections[static_cast<std::size_t>(std::floor(at))];
}

PlannerOutput OfflinePlanner::Step(const PlannerState& state, const Velocity& input) {
  const double given[] = {state.pose.x_m, state.pose.y_m, state.pose.theta_deg, state.t_s,
                          input.vx_mps,   input.vy_mps,   input.omega_dps};
  for (double v : given) {
    if (!std::isfinite(v)) throw InputError("offline planner: the pose, time and input must be finite");
  }
  PlannerOutput out;
  const FieldValue here = field_.Value(state.pose);
  out.phi = here.phi;
  out.cost = here.cost;
  out.confidence = here.confidence;
  Velocity u = CorrectionAt(state.t_s);
  const double at = state.t_s / plan_.dt_s;
  if (tracking_gain_per_s_ > 0.0 && plan_.poses.size() >= 2 && at >= 0.0 &&
      at < static_cast<double>(plan_.poses.size() - 1)) {
    const auto k = static_cast<std::size_t>(std::floor(at));
    const double f = at - static_cast<double>(k);
    const Pose& a = plan_.poses[k];
    const Pose& b = plan_.poses[k + 1];
    const double x = a.x_m + f * (b.x_m - a.x_m), y = a.y_m + f * (b.y_m - a.y_m);
    const double theta = a.theta_deg + f * AngleDifferenceDegrees(b.theta_deg, a.theta_deg);
    u.vx_mps += tracking_gain_per_s_ * (x - state.pose.x_m);
    u.vy_mps += tracking_gain_per_s_ * (y - state.pose.y_m);
    u.omega_dps += tracking_gain_per_s_ * AngleDifferenceDegrees(theta, state.pose.theta_deg);
  }
  // The visitor's cap, as greedy guidance and the look-ahead apply theirs.
  // The plan's bounds are per component, so a diagonal knot asks for up to
  // √2 × the cap.
  const CappedCorrection capped = CapCorrection(u, plan_.options.max_correction_mps, plan_.options.max_correction_dps);
  out.correction = capped.correction;
  out.output = {input.vx_mps + out.correction.vx_mps, input.vy_mps + out.correction.vy_mps,
                input.omega_dps + out.correction.omega_dps};
  out.capped = capped.reached;
  return out;
}

}  // namespace gf
