#include "guidefield/planners/lookahead.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "guidefield/field/anchored_source.h"
#include "internal/check.h"
#include "internal/stringprintf.h"
#include "lookahead_cost.h"

namespace gf {

namespace {

using detail::Bound;
using detail::CostOf;
using detail::Flatten;
using detail::kResidualEpsilon;
using detail::LookaheadCostFunction;
using detail::Tally;
using detail::Unflatten;

constexpr int kMaxKnots = 1000;
constexpr double kMaxDeviationScale = 4.0;  // LookaheadOptions::deviation_phi_reference's clamp

// A standard normal deviate by Box–Muller from two uniforms (the second
// deviate of each pair is kept for the next call).
class Gaussian {
 public:
  explicit Gaussian(SeededRandom& random) : random_(random) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - random_.Uniform();  // (0, 1]
    const double u2 = random_.Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    spare_ = radius * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return radius * std::cos(2.0 * kPi * u2);
  }

 private:
  SeededRandom& random_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

const char* LookaheadSolverName(LookaheadSolver solver) {
  switch (solver) {
    case LookaheadSolver::kCeres:
      return "ceres";
    case LookaheadSolver::kSampling:
      return "sampling";
  }
  return "unknown";
}

const char* InputPredictionName(InputPrediction prediction) {
  switch (prediction) {
    case InputPrediction::kConstant:
      return "constant";
    case InputPrediction::kConstantTurn:
      return "constant-turn";
  }
  return "unknown";
}

Velocity PredictConstantTurn(const Velocity& input, double turn_rate_dps, double ahead_s) {
  const double a = turn_rate_dps * ahead_s * kPi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  return {c * input.vx_mps - s * input.vy_mps, s * input.vx_mps + c * input.vy_mps, input.omega_dps};
}

double ClampTurnRateDps(double turn_rate_dps, double horizon_s) {
  const double limit = kMaxPredictedTurnDeg / horizon_s;
  return std::clamp(turn_rate_dps, -limit, limit);
}

double TranslationTurnRateDps(const Velocity& before, const Velocity& now, double dt_s) {
  constexpr double kSlowMps = 1e-3;  // below this a direction means nothing
  if (!(dt_s > 0.0) || std::hypot(before.vx_mps, before.vy_mps) < kSlowMps ||
      std::hypot(now.vx_mps, now.vy_mps) < kSlowMps) {
    return 0.0;
  }
  const double from = std::atan2(before.vy_mps, before.vx_mps) * 180.0 / kPi;
  const double to = std::atan2(now.vy_mps, now.vx_mps) * 180.0 / kPi;
  return AngleDifferenceDegrees(to, from) / dt_s;
}

PredictionError MeasurePrediction(const Trajectory& walk, InputPrediction prediction, double horizon_s,
                                  double dt_plan_s) {
  PredictionError e;
  const std::vector<TrajectoryRow>& rows = walk.rows;
  if (rows.size() < 2 || !(dt_plan_s > 0.0) || !(horizon_s > 0.0)) return e;
  const int knots = std::max(1, static_cast<int>(std::lround(horizon_s / dt_plan_s)));
  std::size_t at = 0;  // the row at or before the time asked, advanced monotonically per row
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double rate =
        prediction == InputPrediction::kConstantTurn && i > 0
            ? ClampTurnRateDps(TranslationTurnRateDps(rows[i - 1].input, rows[i].input, rows[i].t_s - rows[i - 1].t_s),
                               horizon_s)
            : 0.0;
    at = i;
    for (int k = 1; k < knots; ++k) {
      const double t = rows[i].t_s + k * dt_plan_s;
      if (t > rows.back().t_s) break;
      while (at + 1 < rows.size() && rows[at + 1].t_s <= t) ++at;
      const TrajectoryRow& a = rows[at];
      const TrajectoryRow& b = rows[std::min(at + 1, rows.size() - 1)];
      const double f = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0.0;
      const Velocity truth{a.input.vx_mps + f * (b.input.vx_mps - a.input.vx_mps),
                           a.input.vy_mps + f * (b.input.vy_mps - a.input.vy_mps),
                           a.input.omega_dps + f * (b.input.omega_dps - a.input.omega_dps)};
      const Velocity predicted = PredictConstantTurn(rows[i].input, rate, k * dt_plan_s);
      e.translation_mps += std::hypot(predicted.vx_mps - truth.vx_mps, predicted.vy_mps - truth.vy_mps);
      e.rotation_dps += std::fabs(predicted.omega_dps - truth.omega_dps);
      ++e.pairs;
    }
  }
  if (e.pairs > 0) {
    e.translation_mps /= static_cast<double>(e.pairs);
    e.rotation_dps /= static_cast<double>(e.pairs);
  }
  return e;
}

void LookaheadOptions::Validate(const std::string& context) const {
  if (!std::isfinite(horizon_s) || horizon_s <= 0.0) throw InputError(context + ": the horizon must be a number > 0 s");
  if (!std::isfinite(dt_plan_s) || dt_plan_s <= 0.0) throw InputError(context + ": dt_plan must be a number > 0 s");
  if (dt_plan_s > horizon_s * (1.0 + 1e-9)) throw InputError(context + ": dt_plan must not exceed the horizon");
  if (horizon_s / dt_plan_s > kMaxKnots + 0.5) {
    throw InputError(context + ": the horizon holds more than " + std::to_string(kMaxKnots) + " knots");
  }
  const double weights[] = {lambda_dev,     lambda_u, lambda_smooth, lambda_reversal, deviation_phi_reference,
                            lambda_wall, wall_margin_m, lambda_tube};
  for (double w : weights) {
    if (!std::isfinite(w) || w < 0.0) throw InputError(context + ": the weights must be finite numbers >= 0");
  }
  const double bounds[] = {max_correction_mps, max_correction_dps};
  for (double b : bounds) {
    if (!std::isfinite(b) || b <= 0.0) throw InputError(context + ": the correction bounds must be finite numbers > 0");
  }
  if (!std::isfinite(degrees_per_metre) || degrees_per_metre <= 0.0) {
    throw InputError(context + ": degrees_per_metre must be a finite number > 0");
  }
  if (!std::isfinite(anchor_radius_m) || anchor_radius_m <= 0.0 || anchor_radius_m >= kMaxAnchorRadiusM) {
    throw InputError(context + ": the anchor radius must be a number in (0, " + std::to_string(kMaxAnchorRadiusM) +
                     ") m");
  }
  if (!std::isfinite(exact_interval_s) || exact_interval_s < 0.0) {
    throw InputError(context + ": the exact interval must be a finite number >= 0 s");
  }
  if (deviation_price != DeviationPrice::kSquared && deviation_price != DeviationPrice::kLinear) {
    throw InputError(context + ": unknown deviation price");
  }
  if (!std::isfinite(deviation_reference_m) || deviation_reference_m <= 0.0 ||
      deviation_reference_m > kMaxDeviationReferenceM) {
    throw InputError(context +
                     StringPrintf(": the deviation reference must be a number in (0, %g] m", kMaxDeviationReferenceM));
  }
  if (input_prediction != InputPrediction::kConstant && input_prediction != InputPrediction::kConstantTurn) {
    throw InputError(context + ": unknown input prediction");
  }
  if (max_iterations < 1 || samples < 1 || sampling_iterations < 1) {
    throw InputError(context + ": iterations and samples must be >= 1");
  }
  if (!std::isfinite(elite_fraction) || elite_fraction <= 0.0 || elite_fraction > 1.0) {
    throw InputError(context + ": the elite fraction must be in (0, 1]");
  }
  if (!std::isfinite(sigma_fraction) || sigma_fraction <= 0.0) {
    throw InputError(context + ": the sigma fraction must be a finite number > 0");
  }
}

int LookaheadOptions::Knots() const { return std::max(1, static_cast<int>(std::lround(horizon_s / dt_plan_s))); }

namespace {
void RequireSizes(const LookaheadProblem& problem, const std::vector<Velocity>& corrections) {
  if (!problem.position_deviation_weight.empty() && problem.position_deviation_weight.size() != problem.input.size()) {
    throw InputError("lookahead: " + std::to_string(problem.position_deviation_weight.size()) +
                     " deviation weights for " + std::to_string(problem.input.size()) + " knots");
  }
  for (double w : problem.position_deviation_weight) {
    if (!std::isfinite(w) || w < 0.0) throw InputError("lookahead: the deviation weights must be finite and >= 0");
  }
  if (!problem.deviation_limit_m.empty() && problem.deviation_limit_m.size() != problem.input.size()) {
    throw InputError("lookahead: " + std::to_string(problem.deviation_limit_m.size()) + " deviation limits for " +
                     std::to_string(problem.input.size()) + " knots");
  }
  if (corrections.size() != problem.input.size()) {
    throw InputError("lookahead: " + std::to_string(corrections.size()) + " corrections for " +
                     std::to_string(problem.input.size()) + " knots");
  }
  if (!problem.own_input.empty() && problem.own_input.size() != problem.input.size()) {
    throw InputError("lookahead: " + std::to_string(problem.own_input.size()) + " own-path inputs for " +
                     std::to_string(problem.input.size()) + " knots");
  }
}
}  // namespace

double LookaheadCost(const FieldSource& field, const LookaheadOptions& options, const LookaheadProblem& problem,
                     const std::vector<Velocity>& corrections) {
  RequireSizes(problem, corrections);
  const std::vector<double> x = Flatten(corrections);
  std::vector<Pose> states;
  Tally tally;
  const std::vector<double> own_phi = detail::OwnPathPhi(field, options, problem, tally);
  return CostOf(field, options, problem, x.data(), own_phi, states, tally);
}

std::vector<Velocity> LookaheadCostGradient(const FieldSource& field, const LookaheadOptions& options,
                                            const LookaheadProblem& problem, const std::vector<Velocity>& corrections) {
  RequireSizes(problem, corrections);
  const std::vector<double> x = Flatten(corrections);
  LookaheadCostFunction function(field, options, problem);
  const int rows = function.num_residuals();
  const int cols = static_cast<int>(x.size());
  std::vector<double> residuals(static_cast<std::size_t>(rows));
  std::vector<double> jacobian(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  const double* parameters[] = {x.data()};
  double* jacobians[] = {jacobian.data()};
  function.Evaluate(parameters, residuals.data(), jacobians);
  std::vector<double> gradient(x.size(), 0.0);  // ∂(½Σr²)/∂x = Jᵀr; ½Σr² = J + constant
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      gradient[static_cast<std::size_t>(c)] +=
          jacobian[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)] *
          residuals[static_cast<std::size_t>(r)];
    }
  }
  return Unflatten(gradient.data(), static_cast<int>(corrections.size()));
}

LookaheadPlanner::LookaheadPlanner(const FieldSource& field, const LookaheadOptions& options, InputPredictor predictor)
    : field_(field), options_(options), predictor_(std::move(predictor)), random_(options.seed) {
  options_.Validate("lookahead");
}

LookaheadPlanner::LookaheadPlanner(const FieldSource& field, const FieldSource* exact, const ClearanceMap* walls,
                                   const LookaheadOptions& options)
    : LookaheadPlanner(field, options) {
  exact_ = exact;
  walls_ = walls;
}

std::string LookaheadPlanner::Name() const { return std::string("planned-") + LookaheadSolverName(options_.solver); }

void LookaheadPlanner::Reset() {
  random_ = SeededRandom(options_.seed);
  plan_.clear();
  plan_t_s_ = 0.0;
  applied_ = {};
  diagnostics_ = {};
  anchored_.reset();
  anchored_t_s_ = 0.0;
  has_history_ = false;
  has_own_history_ = false;
  history_t_s_ = 0.0;
  last_input_ = last_own_input_ = {};
  turn_rate_dps_ = own_turn_rate_dps_ = 0.0;
}

Velocity LookaheadPlanner::Predict(const PlannerState& state, const Velocity& input, double ahead_s, bool own) const {
  if (predictor_) return predictor_(state, input, ahead_s);
  if (options_.input_prediction == InputPrediction::kConstant) return input;
  return PredictConstantTurn(input, own ? own_turn_rate_dps_ : turn_rate_dps_, ahead_s);
}

std::vector<Velocity> LookaheadPlanner::WarmStart(double t_s) const {
  const int n = options_.Knots();
  std::vector<Velocity> warm(static_cast<std::size_t>(n));
  if (plan_.size() != warm.size()) return warm;  // nothing to start from: zero
  const double shift = std::max(0.0, (t_s - plan_t_s_) / options_.dt_plan_s);
  for (int k = 0; k < n; ++k) {
    const double at = std::min(static_cast<double>(n - 1), k + shift);
    const int lo = static_cast<int>(std::floor(at));
    const int hi = std::min(n - 1, lo + 1);
    const double f = at - lo;
    const Velocity& a = plan_[static_cast<std::size_t>(lo)];
    const Velocity& b = plan_[static_cast<std::size_t>(hi)];
    warm[static_cast<std::size_t>(k)] = {a.vx_mps + f * (b.vx_mps - a.vx_mps), a.vy_mps + f * (b.vy_mps - a.vy_mps),
                                         a.omega_dps + f * (b.omega_dps - a.omega_dps)};
  }
  return warm;
}

void LookaheadPlanner::SolveCeres(const FieldSource& field, const LookaheadProblem& problem, std::vector<Velocity>& plan,
                                  Tally& tally) {
  const int n = static_cast<int>(plan.size());
  std::vector<double> x = Flatten(plan);
  LookaheadCostFunction function(field, options_, problem);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres_problem.AddResidualBlock(&function, nullptr, x.data());
  detail::BoundCorrections(ceres_problem, x.data(), n, options_);
  // The normal equations, not QR: only 3·N parameters, and Levenberg–
  // Marquardt's damping keeps the system positive definite (the λ_u·|u|²
  // residuals too, when λ_u > 0), so squaring its condition number is
  // harmless here. The step is 8–10 % faster (paired runs,
  // docs/performance.md), and compare's mean Φ moves by less than 0.1 %
  // (docs/planning.md).
  const ceres::Solver::Options solver_options = detail::CorrectionSolverOptions(
      options_.max_iterations, options_.check_gradients, ceres::DENSE_NORMAL_CHOLESKY);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  tally.Add(function.Spent().cost, function.Spent().confidence);
  const double offset = 0.5 * n * kResidualEpsilon * kResidualEpsilon;
  for (std::size_t i = 0; i < summary.iterations.size(); ++i) {
    // A rejected step's cost is the trial point's, not the iterate's.
    const ceres::IterationSummary& it = summary.iterations[i];
    if (i == 0 || it.step_is_successful) diagnostics_.cost_history.push_back(it.cost - offset);
  }
  diagnostics_.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  diagnostics_.solver_message = summary.BriefReport();
  if (summary.termination_type == ceres::FAILURE) {
    diagnostics_.solver_failed = true;
    return;  // keep the warm start
  }
  plan = Unflatten(x.data(), n);
}

void LookaheadPlanner::SolveSampling(const FieldSource& field, const LookaheadProblem& problem,
                                     std::vector<Velocity>& plan, Tally& tally) {
  const int n = static_cast<int>(plan.size());
  const int dims = 3 * n;
  std::vector<double> mean = Flatten(plan);
  std::vector<double> sigma(static_cast<std::size_t>(dims));
  for (int i = 0; i < dims; ++i) sigma[static_cast<std::size_t>(i)] = options_.sigma_fraction * Bound(options_, i % 3);
  std::vector<Pose> states;
  const std::vector<double> own_phi = detail::OwnPathPhi(field, options_, problem, tally);
  std::vector<double> best = mean;
  double best_cost = CostOf(field, options_, problem, best.data(), own_phi, states, tally);
  diagnostics_.cost_history.push_back(best_cost);

  const auto samples = static_cast<std::size_t>(options_.samples);
  const std::size_t elite =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(options_.elite_fraction * options_.samples)), 1,
                              samples);
  std::vector<std::vector<double>> drawn(samples, std::vector<double>(static_cast<std::size_t>(dims)));
  std::vector<double> drawn_cost(samples);
  std::vector<std::size_t> order(samples);
  Gaussian gaussian(random_);
  for (int iteration = 0; iteration < options_.sampling_iterations; ++iteration) {
    for (std::size_t s = 0; s < samples; ++s) {
      std::vector<double>& u = drawn[s];
      for (int i = 0; i < dims; ++i) {
        const auto ii = static_cast<std::size_t>(i);
        const double b = Bound(options_, i % 3);
        u[ii] = std::clamp(mean[ii] + sigma[ii] * gaussian.Next(), -b, b);
      }
      drawn_cost[s] = CostOf(field, options_, problem, u.data(), own_phi, states, tally);
      if (drawn_cost[s] < best_cost) {
        best_cost = drawn_cost[s];
        best = u;
      }
    }
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return drawn_cost[a] < drawn_cost[b]; });
    for (int i = 0; i < dims; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      double m = 0.0;
      for (std::size_t e = 0; e < elite; ++e) m += drawn[order[e]][ii];
      m /= static_cast<double>(elite);
      double var = 0.0;
      for (std::size_t e = 0; e < elite; ++e) var += (drawn[order[e]][ii] - m) * (drawn[order[e]][ii] - m);
      var /= static_cast<double>(elite);
      mean[ii] = m;
      // A floor keeps the search alive when the elite collapse.
      sigma[ii] = std::max(std::sqrt(var), 0.02 * options_.sigma_fraction * Bound(options_, i % 3));
    }
    // The elite mean is often better than any one sample: try it too.
    const double mean_cost = CostOf(field, options_, problem, mean.data(), own_phi, states, tally);
    if (mean_cost < best_cost) {
      best_cost = mean_cost;
      best = mean;
    }
    diagnostics_.cost_history.push_back(best_cost);
  }
  diagnostics_.iterations = options_.sampling_iterations;
  plan = Unflatten(best.data(), n);
}

PlannerOutput LookaheadPlanner::Step(const PlannerState& state, const Velocity& input) {
  const auto start = std::chrono::steady_clock::now();
  const double given[] = {state.pose.x_m, state.pose.y_m, state.pose.theta_deg, state.t_s,
                          input.vx_mps,   input.vy_mps,   input.omega_dps};
  for (double v : given) {
    if (!std::isfinite(v)) throw InputError("lookahead: the pose, time and input must be finite");
  }
  const int n = options_.Knots();
  // The constant-turn model's rates, from the last Step's inputs.
  const bool has_own = options_.anchor_to_own_path && state.own_path.has_value();
  if (has_history_) {
    const double since = state.t_s - history_t_s_;
    if (since > 0.0) {
      turn_rate_dps_ = ClampTurnRateDps(TranslationTurnRateDps(last_input_, input, since), options_.horizon_s);
      own_turn_rate_dps_ =
          has_own && has_own_history_
              ? ClampTurnRateDps(TranslationTurnRateDps(last_own_input_, state.own_path->input, since),
                                 options_.horizon_s)
              : 0.0;
    }
  }
  LookaheadProblem problem;
  problem.start = state.pose;
  problem.previous_correction = applied_;
  problem.walls = walls_;
  problem.input.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    problem.input[static_cast<std::size_t>(k)] =
        Predict(state, input, k * options_.dt_plan_s, false);
  }
  if (has_own) {
    const OwnPath& own = *state.own_path;
    const double own_given[] = {own.pose.x_m, own.pose.y_m, own.pose.theta_deg,
                                own.input.vx_mps, own.input.vy_mps, own.input.omega_dps};
    for (double v : own_given) {
      if (!std::isfinite(v)) throw InputError("lookahead: the own path's pose and input must be finite");
    }
    problem.start_deviation = {state.pose.x_m - own.pose.x_m, state.pose.y_m - own.pose.y_m,
                               AngleDifferenceDegrees(state.pose.theta_deg, own.pose.theta_deg)};
    problem.own_input.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      problem.own_input[static_cast<std::size_t>(k)] =
          Predict(state, own.input, k * options_.dt_plan_s, true);
    }
  }
  std::vector<Velocity> plan = WarmStart(state.t_s);
  for (Velocity& u : plan) {  // the shifted plan already lies in the box; keep it so
    u.vx_mps = std::clamp(u.vx_mps, -options_.max_correction_mps, options_.max_correction_mps);
    u.vy_mps = std::clamp(u.vy_mps, -options_.max_correction_mps, options_.max_correction_mps);
    u.omega_dps = std::clamp(u.omega_dps, -options_.max_correction_dps, options_.max_correction_dps);
  }

  if (options_.deviation_price == DeviationPrice::kLinear) {
    // Reweighted least squares (LookaheadOptions::deviation_price): weights
    // from the warm start's deviations.
    problem.position_deviation_weight =
        detail::LinearPriceWeights(options_, detail::PositionDeviations(options_, problem, Flatten(plan).data()));
  }

  diagnostics_ = {};
  PlannerOutput out;
  Tally tally;
  // The field the plan is made on: the fast source, or it anchored to the
  // exact one at this pose (refreshed every exact_interval_s).
  const FieldSource* plan_field = &field_;
  if (exact_ != nullptr) {
    // The slack keeps t = k·dt, accumulated in floating point, on its step.
    if (!anchored_ || state.t_s - anchored_t_s_ >= options_.exact_interval_s - 1e-9 || state.t_s < anchored_t_s_) {
      const FieldGradient exact_here = exact_->Gradient(state.pose);
      tally.Add(exact_here.cost, exact_here.confidence);
      anchored_ = std::make_shared<AnchoredSource>(field_, state.pose, exact_here, options_.anchor_radius_m);
      anchored_t_s_ = state.t_s;
    }
    plan_field = anchored_.get();
  }
  const FieldValue here = plan_field->Value(state.pose);
  out.phi = here.phi;
  tally.Add(here.cost, here.confidence);
  if (options_.deviation_phi_reference > 0.0) {
    double own_phi = here.phi;
    if (state.own_path) {
      const FieldValue own = plan_field->Value(state.own_path->pose);
      tally.Add(own.cost, own.confidence);
      own_phi = own.phi;
    }
    const double ratio = own_phi > 0.0 ? options_.deviation_phi_reference / own_phi : kMaxDeviationScale;
    problem.deviation_weight_scale = std::clamp(ratio, 1.0 / kMaxDeviationScale, kMaxDeviationScale);
  }
  if (options_.solver == LookaheadSolver::kCeres) {
    SolveCeres(*plan_field, problem, plan, tally);
  } else {
    SolveSampling(*plan_field, problem, plan, tally);
  }
  out.cost = tally.cost;
  out.confidence = tally.confidence;
  GF_CHECK_EQ(plan.size(), static_cast<std::size_t>(n));

  // The first correction, capped as greedy guidance caps its own; capped
  // also when it lies on the solvers' per-component bound.
  const CappedCorrection capped =
      CapCorrection(plan.front(), options_.max_correction_mps, options_.max_correction_dps);
  const Velocity correction = capped.correction;
  const double tight = 1.0 - 1e-9;
  out.capped = capped.reached || std::fabs(plan.front().vx_mps) >= options_.max_correction_mps * tight ||
               std::fabs(plan.front().vy_mps) >= options_.max_correction_mps * tight;
  out.correction = correction;
  out.output = {input.vx_mps + correction.vx_mps, input.vy_mps + correction.vy_mps,
                input.omega_dps + correction.omega_dps};

  applied_ = correction;
  has_history_ = true;
  history_t_s_ = state.t_s;
  last_input_ = input;
  has_own_history_ = has_own;
  if (has_own) last_own_input_ = state.own_path->input;
  plan_ = plan;
  plan_t_s_ = state.t_s;
  diagnostics_.problem = std::move(problem);
  diagnostics_.plan = std::move(plan);
  diagnostics_.solve_ms = MillisecondsSince(start);
  return out;
}

}  // namespace gf
