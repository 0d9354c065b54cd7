// guidefield — receding-horizon look-ahead guidance.
//
// Greedy guidance (guidance.h) follows only the current gradient; the paper
// (Sect. 4.3) traces its loss of advantage at t = 3 s in Scene 1 to this.
// This planner looks ahead instead. At every Step it predicts the user's
// input over a horizon H, sampled at N = round(H / dt_plan) knots, and
// chooses corrections u_0 … u_{N−1} (3-vectors: m/s, m/s, °/s) minimising
//
//   J(u) = Σ_{k=1..N} [ Φ(s_k)·dt + λ_dev·|s_k − s_k^input|²
//                       + λ_reversal·max(0, Φ(s_k) − Φ(s_k^input))²
//                       + λ_wall·max(0, p(s_k) − p(s_k^input))²          (walls given)
//                       + λ_tube·max(0, |s_k − s_k^input|_xy − limit_k)² ] (limits given)
//        + Σ_{k=0..N−1} [ λ_u·|u_k|² + λ_smooth·|u_k − u_{k−1}|² ]
//
// with dt = dt_plan, s_0 the current pose, s_{k+1} = s_k + (v_k + u_k)·dt
// (θ wrapped), v_k the predicted input at t + k·dt, and u_{−1} the
// correction applied at the previous Step (zero after Reset), so that the
// smoothness term also holds across re-plans.
//
// s_k^input is where the visitor's own input alone leads: by default
// (anchor_to_own_path) the own path kept since the walk began
// (PlannerState::own_path: the unguided walk through the same walls, rolled
// ahead under its own predicted input), so that the deviation the visitor
// has already been led is still paid for and the planner steers back toward
// their own path where guidance gains little. Without an own path (or with
// the anchor off) s_k^input is the rollout of the input alone from s_0, so
// s_k − s_k^input = dt·Σ_{j<k} u_j.
//
// Units. |·|² over (x, y, θ) counts θ in metres through degrees_per_metre:
// |(a, b, c)|² = a² + b² + (c / degrees_per_metre)², so with the default
// 200 °/m, 1 m of deviation weighs as much as 200° and 1 m/s of correction as
// much as 200 °/s (heading is cheaper than in the cache's metric, 100 °/m,
// because the deviation a visitor feels is mostly where they stand; dearer
// than the 300 °/m of the first defaults, because turning the view cheaply
// lowered Φ but not the true views' error; see docs/planning.md). The Φ term is per second (Φ·dt); the other terms are
// per knot.
//
// Only u_0 is applied; the next Step re-plans, warm-started from the last
// plan shifted by the time elapsed between the two Steps (in knots, linearly
// interpolated; the last knot is held). The correction is bounded per
// component to ±max_correction_mps / ±max_correction_dps inside the solvers,
// and the applied u_0 is then capped exactly like greedy guidance's cap (the
// translation scaled down as a vector to max_correction_mps, the rotation
// clamped to max_correction_dps), so the user is guided, not driven.
//
// Two solvers:
//   kCeres     Levenberg–Marquardt (ceres::Problem) on one hand-written cost
//              function with analytic Jacobians through the rollout from
//              FieldSource::Gradient; the bounds by SetParameterLower/
//              UpperBound. Φ enters as the residual √(2·dt·max(Φ, 0) + ε²),
//              so Φ is taken to be ≥ 0 (a distortion): a negative Φ counts as
//              0 with zero slope. Needs a source with a useful gradient.
//   kSampling  Cross-entropy over the corrections using only
//              FieldSource::Value, so it copes with Φ's jumps. Gaussian
//              samples (Box–Muller on gf::SeededRandom, deterministic for
//              the seed) around the current mean, clipped to the bounds; the
//              elite samples give the next mean and spread. Elitist: it
//              returns the best sequence evaluated (the warm start included),
//              so its J never exceeds the warm start's.
//
// Step's output: output = input + correction (the capped u_0); phi is Φ at
// the pose (FieldSource::Value); cost sums every field call of the solve;
// confidence is the least trusted answer among them (so a rollout that
// leaves a surrogate's data says kOutsideData); capped is set when u_0 met a
// bound or the cap; gradient is left zero (the decision is the plan, not one
// gradient). Step throws InputError for a non-finite pose, time or input.
//
// Walls and bounds: the motion model enforces them on the visitor (and on
// the own path, kept by the caller). Given a ClearanceMap, the rollout pays a
// barrier for reaching into them (lambda_wall below); without one it
// ignores them.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "guidefield/core/random.h"
#include "guidefield/planners/planner.h"
#include "guidefield/planners/simulation.h"

namespace gf {

class ClearanceMap;  // clearance.h

namespace detail {
struct LookaheadTally;  // what a solve's field calls cost (lookahead.cpp)
}  // namespace detail

enum class LookaheadSolver { kCeres, kSampling };
const char* LookaheadSolverName(LookaheadSolver solver);  // "ceres", "sampling"

// How the planner predicts the visitor's input over the horizon (when no
// InputPredictor is given).
//   kConstant      the input now, held.
//   kConstantTurn  the speed now, its direction turning at the rate it
//                  turned between the last two Steps (clamped to
//                  ±kMaxPredictedTurnDeg over the horizon), and the rotation rate
//                  now, held (a constant-turn-rate-and-speed model: exact
//                  for a visitor walking a circle, and the same as kConstant
//                  for one walking straight). The first Step after Reset has
//                  no history and holds the input.
enum class InputPrediction { kConstant, kConstantTurn };

// How the planner prices deviation from the own path (LookaheadOptions::
// deviation_price).
enum class DeviationPrice { kSquared, kLinear };
// Below this deviation the linear price turns quadratic (its reweighting
// would divide by |d| → 0), metres.
inline constexpr double kLinearPriceFloorM = 0.01;
// The largest d_ref (LookaheadOptions::deviation_reference_m), metres: far
// beyond any walk, and small enough that d_ref / kLinearPriceFloorM stays finite.
inline constexpr double kMaxDeviationReferenceM = 1000.0;

// The anchored correction's radius must stay below half a turn in the pose
// metric (180° / kPoseMetricDegreesPerMetre = 1.8 m), or the heading's wrap
// would fall inside it.
inline constexpr double kMaxAnchorRadiusM = 180.0 / kPoseMetricDegreesPerMetre;
const char* InputPredictionName(InputPrediction prediction);  // "constant", "constant-turn"
// The constant-turn model turns the input by at most this much over the
// horizon (a rate estimated from one step of a scripted or noisy input can
// be thousands of °/s); ClampTurnRateDps clamps a rate to ±that / horizon_s.
inline constexpr double kMaxPredictedTurnDeg = 90.0;
double ClampTurnRateDps(double turn_rate_dps, double horizon_s);
// The input predicted `ahead_s` seconds from now by the constant-turn model:
// (vx, vy) of `input` rotated by turn_rate_dps·ahead_s, ω held.
Velocity PredictConstantTurn(const Velocity& input, double turn_rate_dps, double ahead_s);
// The rate (°/s) at which the direction of the translation turned from
// `before` to `now`, `dt_s` apart: 0 when either is slower than 1 mm/s or
// dt_s is not > 0; the wrapped angle difference otherwise.
double TranslationTurnRateDps(const Velocity& before, const Velocity& now, double dt_s);

// The defaults were chosen by the sweep in docs/planning.md on the reference
// scene (Φ ≈ 0.03–0.2, |∇Φ| ≈ 0.3 per metre): they are a starting point for
// another scene, not a law.
struct LookaheadOptions {
  LookaheadSolver solver = LookaheadSolver::kCeres;
  double horizon_s = 1.0;  // H
  double dt_plan_s = 0.1;  // knot spacing; N = round(H / dt_plan) knots
  double lambda_dev = 0.033;    // per m² of deviation from the visitor's own path
  double lambda_u = 0.005;      // per (m/s)² of correction
  double lambda_smooth = 0.05;  // per (m/s)² of change of correction between knots
  // Per knot, per unit Φ²: how much J charges for a predicted view worse than
  // the own path's at the same knot, λ_reversal·max(0, Φ(s_k) − Φ(s_k^input))².
  // Guidance exists to lower Φ; this term keeps it from trading a worse view
  // now for a better one later. 0 turns it off (no own-path evaluations).
  double lambda_reversal = 10.0;
  double degrees_per_metre = 200.0;  // how |·|² counts heading (see Units above)
  // Bounds on the correction: by default the perceptual limits greedy
  // guidance is capped at (planner.h). Before issue 12 they were 0.5 m/s
  // and 30 °/s; docs/planning.md's first tables were measured so.
  double max_correction_mps = kPerceptualCapMps;  // bound on the translation of the correction
  double max_correction_dps = kPerceptualCapDps;  // bound on its rotation
  // Measure the deviation from the visitor's own path since the walk began
  // (PlannerState::own_path, when the caller keeps it) rather than from
  // where the input alone would lead from the current pose: the planner then
  // steers back toward the visitor's own path where guidance gains little.
  bool anchor_to_own_path = true;
  // Deviation costs more where there is little to gain: when > 0, each Step
  // scales λ_dev by Φ_ref / Φ(own pose), clamped to [1/4, 4], with Φ(own pose)
  // the source's Φ where the visitor's own input alone would be now (the
  // current pose without an own path). So a visitor whose own view is poor
  // (Φ above Φ_ref) may be led further than one whose view is already good,
  // as greedy guidance's gain g(Φ) = α·|Φ| (Eq. 5) grows with Φ. 0: fixed λ_dev.
  double deviation_phi_reference = 0.0;
  // How the position deviation d_k is priced per knot. kSquared:
  // λ_dev·|d_k|². kLinear: λ_dev·d_ref·|d_k| (d_ref = deviation_reference_m),
  // the price whose Lagrangian matches a budget on mean deviation (the
  // figure compare reports): it lets deviation gather where Φ gains most
  // per metre and pulls it back to 0 elsewhere, where a square spreads it.
  // Solved as reweighted least squares: each Step weighs knot k's position
  // deviation by d_ref / (2·max(|d_k|, kLinearPriceFloorM)), |d_k| that of
  // the warm start (the last plan, shifted): the tangent majorizer of
  // λ_dev·d_ref·|d|, so the price's slope is λ_dev·d_ref at the plan the
  // solves converge to over the Steps. The heading keeps its square.
  DeviationPrice deviation_price = DeviationPrice::kSquared;
  double deviation_reference_m = 0.1;  // d_ref, metres, in (0, kMaxDeviationReferenceM]
  // The input over the horizon (InputPrediction above); a predictor given to
  // the constructor overrides it.
  InputPrediction input_prediction = InputPrediction::kConstantTurn;
  // With an exact source (the second constructor): the pose-metric radius
  // of the anchored correction (AnchoredSource), metres, and how often the
  // exact source is asked (0: every Step; otherwise at most once per this
  // many seconds, the last anchor kept in between).
  double anchor_radius_m = 0.3;  // < kMaxAnchorRadiusM
  double exact_interval_s = 0.0;
  // The wall barrier (when the planner is given a ClearanceMap): per knot,
  // λ_wall·max(0, p(s_k) − p(s_k^input))², with p(s) = max(0, margin −
  // free(s)) how far s reaches into the margin before the motion model would
  // stop or clamp the visitor (clearance.h). Charged only beyond what the own
  // path's rollout reaches, so a visitor walking into a wall by themselves
  // costs the plan nothing: the planner is kept from planning through walls
  // and out of bounds, not made to fight the visitor's own input.
  double lambda_wall = 10.0;  // per m² of penetration
  double wall_margin_m = 0.05;
  // The deviation tube (when the problem has deviation_limit_m): per knot,
  // λ_tube·max(0, |(x, y)_k − (x, y)_k^input| − limit_k)², metres. The
  // offline bound (offline.h) limits its deviation so instead of pricing it.
  double lambda_tube = 1000.0;  // per m² beyond the limit
  // Ceres: at most this many Levenberg–Marquardt iterations per Step.
  int max_iterations = 10;
  // Ceres: compare the analytic Jacobians with numeric ones at every
  // evaluation (slow; for tests). A mismatch fails the solve, which
  // LookaheadDiagnostics::solver_failed reports.
  bool check_gradients = false;
  // Sampling (cross-entropy): samples × iterations per Step, the elite
  // fraction kept, the initial spread as a fraction of the bounds, and the
  // seed of the planner's generator (re-seeded by Reset).
  int samples = 64;
  int sampling_iterations = 3;
  double elite_fraction = 0.125;
  double sigma_fraction = 0.5;
  std::uint64_t seed = 1;
  // Throws InputError naming `context` for a horizon or dt_plan that is not
  // finite and > 0, dt_plan > horizon, more than 1000 knots, a weight (or
  // deviation_phi_reference) that is not finite and ≥ 0, a bound or
  // degrees_per_metre that is not finite and > 0, or solver
  // settings out of range (iterations and samples ≥ 1, elite fraction in
  // (0, 1], sigma fraction finite and > 0).
  void Validate(const std::string& context) const;
  int Knots() const;  // N; valid after Validate
};

// A difference of two poses: metres, metres, degrees.
struct PoseOffset {
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dtheta_deg = 0.0;
};

// One look-ahead problem: where the rollout starts, the predicted input at
// each knot, and u_{−1} for the smoothness term.
struct LookaheadProblem {
  Pose start;
  std::vector<Velocity> input;  // N knots
  Velocity previous_correction;
  // s_0 − s_0^input, how far the visitor already is from their own path
  // (metres, metres, degrees wrapped to [−180, 180)); zero anchors the
  // deviation term at the start pose.
  PoseOffset start_deviation;
  // The own path's predicted input at each knot (N knots), or empty for the
  // same as `input`. s_k − s_k^input = start_deviation
  //   + dt·Σ_{j<k} (input_j − own_input_j + u_j).
  std::vector<Velocity> own_input;
  // λ_dev of this problem = LookaheadOptions::lambda_dev × this (> 0).
  double deviation_weight_scale = 1.0;
  // Per knot k = 1 … N, a further factor (≥ 0) on λ_dev for the position
  // components of the deviation (DeviationPrice::kLinear's weights); empty
  // for 1 at every knot.
  std::vector<double> position_deviation_weight;
  // Where the rollout may go (the wall barrier), or null for anywhere. Not
  // owned; must outlive the problem's use.
  const ClearanceMap* walls = nullptr;
  // Per knot k = 1 … N, how far (metres, position only) s_k may lie from
  // s_k^input before the tube term charges; empty for no tube.
  std::vector<double> deviation_limit_m;
};

// J of `corrections` (N knots) for `problem`, with Φ from FieldSource::Value.
// Throws InputError if the sizes differ.
double LookaheadCost(const FieldSource& field, const LookaheadOptions& options, const LookaheadProblem& problem,
                     const std::vector<Velocity>& corrections);

// ∂J/∂u of `corrections` for `problem`: per knot, (∂J/∂u_x, ∂J/∂u_y, ∂J/∂u_ω)
// in J per m/s, m/s, °/s, from the analytic Jacobians the Ceres solver uses
// (with Φ's gradient from FieldSource::Gradient), so that tests and users
// can hold them against differences of LookaheadCost. Throws InputError if
// the sizes differ.
std::vector<Velocity> LookaheadCostGradient(const FieldSource& field, const LookaheadOptions& options,
                                            const LookaheadProblem& problem, const std::vector<Velocity>& corrections);

// How well `prediction` foresees the input of `walk` (its rows' input, as
// a planner stepping along it would see it): at every row, the input
// predicted at k·dt_plan_s ahead (k = 1 … N − 1 knots within horizon_s,
// and within the walk) against the walk's input then (linearly
// interpolated between rows), as the mean translation error |Δ(vx, vy)| in
// m/s over all (row, knot) pairs, and the mean rotation error |Δω| in °/s.
// The constant-turn model takes its rate from the row before, as
// LookaheadPlanner does. Zero pairs (a walk shorter than one knot): zeros.
struct PredictionError {
  double translation_mps = 0.0;
  double rotation_dps = 0.0;
  std::size_t pairs = 0;
};
PredictionError MeasurePrediction(const Trajectory& walk, InputPrediction prediction, double horizon_s,
                                  double dt_plan_s);

// What the last solve did.
struct LookaheadDiagnostics {
  LookaheadProblem problem;       // the problem solved
  std::vector<Velocity> plan;     // the corrections chosen (before the final cap)
  std::vector<double> cost_history;  // J at the warm start, then after each accepted iteration
  int iterations = 0;
  bool solver_failed = false;  // Ceres reported a failure (the warm start is then kept)
  std::string solver_message;  // Ceres' one-line report; empty for sampling
  double solve_ms = 0.0;
};

class LookaheadPlanner final : public Planner {
 public:
  // The predicted input at `ahead_s` seconds after `now`, given the input now.
  using InputPredictor = std::function<Velocity(const PlannerState& now, const Velocity& input_now, double ahead_s)>;
  // `field` must outlive the planner. No predictor: options.input_prediction.
  LookaheadPlanner(const FieldSource& field, const LookaheadOptions& options = {}, InputPredictor predictor = nullptr);
  // Plans on `field` made exact to first order at the visitor's pose each
  // Step by `exact`, when not null (AnchoredSource over one exact Gradient,
  // e.g. AnalyticField's): the fast source gives the shape over the horizon,
  // the exact one the value and slope where the visitor stands, so the
  // plan's first correction — the one applied — follows the field it is
  // judged on. With `walls` (not null) the rollouts pay the wall barrier
  // (lambda_wall). All must outlive the planner.
  LookaheadPlanner(const FieldSource& field, const FieldSource* exact, const ClearanceMap* walls,
                   const LookaheadOptions& options = {});
  std::string Name() const override;  // "planned-ceres" or "planned-sampling"
  PlannerOutput Step(const PlannerState& state, const Velocity& input) override;
  void Reset() override;
  const LookaheadOptions& Options() const { return options_; }
  const LookaheadDiagnostics& Diagnostics() const { return diagnostics_; }

 private:
  std::vector<Velocity> WarmStart(double t_s) const;
  void SolveCeres(const FieldSource& field, const LookaheadProblem& problem, std::vector<Velocity>& plan,
                  detail::LookaheadTally& tally);
  void SolveSampling(const FieldSource& field, const LookaheadProblem& problem, std::vector<Velocity>& plan,
                     detail::LookaheadTally& tally);
  // The predicted input `ahead_s` from now, for the guided (own = false) or
  // the own path's input.
  Velocity Predict(const PlannerState& state, const Velocity& input, double ahead_s, bool own) const;

  const FieldSource& field_;
  const FieldSource* exact_ = nullptr;
  const ClearanceMap* walls_ = nullptr;
  std::shared_ptr<const FieldSource> anchored_;  // the last anchored source (exact_ set)
  double anchored_t_s_ = 0.0;
  LookaheadOptions options_;
  InputPredictor predictor_;
  SeededRandom random_;
  std::vector<Velocity> plan_;  // last plan; empty after Reset
  double plan_t_s_ = 0.0;
  Velocity applied_;  // the correction applied at the last Step
  // The constant-turn predictor's history: the last Step's inputs and time.
  bool has_history_ = false;
  bool has_own_history_ = false;  // the last Step had an own path
  double history_t_s_ = 0.0;
  Velocity last_input_, last_own_input_;
  double turn_rate_dps_ = 0.0, own_turn_rate_dps_ = 0.0;
  LookaheadDiagnostics diagnostics_;
};

}  // namespace gf
