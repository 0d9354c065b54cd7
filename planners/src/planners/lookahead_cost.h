// guidefield — internal: the look-ahead planner's cost J, its rollout and
// its Ceres cost function (lookahead.h documents J, its terms and units),
// shared by the receding-horizon planner (lookahead.cpp) and the offline
// optimiser (offline.cpp) so that both minimise exactly the same J.
// Not installed; include only from planners/src.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "guidefield/planners/clearance.h"
#include "guidefield/planners/lookahead.h"
#include "internal/ceres.h"

namespace gf {
namespace detail {

// What the field calls of one solve cost, and the least trust they earned.
struct LookaheadTally {
  FieldCost cost;
  Confidence confidence = Confidence::kExact;
  void Add(const FieldCost& c, Confidence k) {
    cost += c;
    confidence = std::max(confidence, k);  // the enum is ordered from most to least trusted
  }
};

using Tally = LookaheadTally;

// Keeps the Φ residual √(2·dt·Φ + ε²) differentiable where Φ = 0; adds
// N·ε²/2 to Ceres' cost, which is subtracted again when J is reported.
inline constexpr double kResidualEpsilon = 1e-6;

// Per-component weight w_c of |·|² over (x, y, θ): θ counted in metres
// through LookaheadOptions::degrees_per_metre.
inline double Scale(const LookaheadOptions& o, int c) { return c == 2 ? 1.0 / o.degrees_per_metre : 1.0; }

inline double Component(const Velocity& v, int c) { return c == 0 ? v.vx_mps : (c == 1 ? v.vy_mps : v.omega_dps); }

inline double Bound(const LookaheadOptions& o, int c) { return c == 2 ? o.max_correction_dps : o.max_correction_mps; }

// Bounds every correction component of the 3·n parameters at x by ±Bound.
inline void BoundCorrections(ceres::Problem& problem, double* x, int n, const LookaheadOptions& o) {
  for (int i = 0; i < 3 * n; ++i) {
    problem.SetParameterLowerBound(x, i, -Bound(o, i % 3));
    problem.SetParameterUpperBound(x, i, Bound(o, i % 3));
  }
}

// The solver both Ceres users share: Levenberg–Marquardt on a small dense
// problem, one thread, silent. Each names its dense linear solver: the
// look-ahead the normal equations, the offline bound QR (their reasons are
// at the calls).
inline ceres::Solver::Options CorrectionSolverOptions(int max_iterations, bool check_gradients,
                                                      ceres::LinearSolverType linear_solver) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = linear_solver;
  options.max_num_iterations = max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.check_gradients = check_gradients;
  return options;
}

inline std::vector<double> Flatten(const std::vector<Velocity>& v) {
  std::vector<double> x(3 * v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    x[3 * k] = v[k].vx_mps;
    x[3 * k + 1] = v[k].vy_mps;
    x[3 * k + 2] = v[k].omega_dps;
  }
  return x;
}

inline std::vector<Velocity> Unflatten(const double* x, int knots) {
  std::vector<Velocity> v(static_cast<std::size_t>(knots));
  for (int k = 0; k < knots; ++k) v[static_cast<std::size_t>(k)] = {x[3 * k], x[3 * k + 1], x[3 * k + 2]};
  return v;
}

// s_0 − s_0^input per component (m, m, °).
inline void StartDeviation(const LookaheadProblem& problem, double deviation[3]) {
  deviation[0] = problem.start_deviation.dx_m;
  deviation[1] = problem.start_deviation.dy_m;
  deviation[2] = problem.start_deviation.dtheta_deg;
}

// How fast the guided rollout's input and the own path's input part at knot k
// (component c): input_k − own_input_k, zero when own_input is empty.
inline double InputDrift(const LookaheadProblem& problem, int k, int c) {
  if (problem.own_input.empty()) return 0.0;
  return Component(problem.input[static_cast<std::size_t>(k)], c) -
         Component(problem.own_input[static_cast<std::size_t>(k)], c);
}

// States s_1 … s_N from `start` under `inputs` plus corrections `x` (3N;
// null for none): s_{k+1} = s_k + (v_k + u_k)·dt, θ wrapped.
inline void Integrate(const Pose& start, const std::vector<Velocity>& inputs, double dt, const double* x,
                      std::vector<Pose>& states) {
  const int knots = static_cast<int>(inputs.size());
  states.resize(static_cast<std::size_t>(knots));
  Pose s = start;
  s.theta_deg = WrapDegrees(s.theta_deg);
  for (int k = 0; k < knots; ++k) {
    const Velocity& v = inputs[static_cast<std::size_t>(k)];
    const double u[3] = {x != nullptr ? x[3 * k] : 0.0, x != nullptr ? x[3 * k + 1] : 0.0,
                         x != nullptr ? x[3 * k + 2] : 0.0};
    s.x_m += (v.vx_mps + u[0]) * dt;
    s.y_m += (v.vy_mps + u[1]) * dt;
    s.theta_deg = WrapDegrees(s.theta_deg + (v.omega_dps + u[2]) * dt);
    states[static_cast<std::size_t>(k)] = s;
  }
}

// States s_1 … s_N of the rollout of `problem` under corrections `x` (3N).
inline void Rollout(const LookaheadProblem& problem, double dt, const double* x, std::vector<Pose>& states) {
  Integrate(problem.start, problem.input, dt, x, states);
}

// The factor on λ_dev for component c (0 x, 1 y, 2 θ) of knot k's deviation.
inline double PositionWeight(const LookaheadProblem& problem, int k, int c) {
  if (c == 2 || problem.position_deviation_weight.empty()) return 1.0;
  return problem.position_deviation_weight[static_cast<std::size_t>(k)];
}

// The quadratic terms of J (deviation, correction, smoothness) for `x`.
inline double QuadraticTerms(const LookaheadOptions& o, const LookaheadProblem& problem, const double* x) {
  const int knots = static_cast<int>(problem.input.size());
  const double dt = o.dt_plan_s;
  const double lambda_dev = o.lambda_dev * problem.deviation_weight_scale;
  double deviation[3];
  StartDeviation(problem, deviation);
  double j = 0.0;
  for (int k = 0; k < knots; ++k) {
    for (int c = 0; c < 3; ++c) {
      const double u = x[3 * k + c];
      const double previous = k == 0 ? Component(problem.previous_correction, c) : x[3 * (k - 1) + c];
      deviation[c] += (InputDrift(problem, k, c) + u) * dt;  // s_{k+1} − s_{k+1}^input
      const double w2 = Scale(o, c) * Scale(o, c);
      j += w2 * (lambda_dev * PositionWeight(problem, k, c) * deviation[c] * deviation[c] + o.lambda_u * u * u +
                 o.lambda_smooth * (u - previous) * (u - previous));
    }
  }
  return j;
}

// s_k − s_k^input in position (metres), k = 1 … N, under corrections x.
inline std::vector<std::array<double, 2>> PositionDeviations(const LookaheadOptions& o, const LookaheadProblem& problem,
                                                            const double* x) {
  const int knots = static_cast<int>(problem.input.size());
  std::vector<std::array<double, 2>> d(static_cast<std::size_t>(knots));
  double deviation[3];
  StartDeviation(problem, deviation);
  for (int k = 0; k < knots; ++k) {
    for (int c = 0; c < 2; ++c) {
      deviation[c] += (InputDrift(problem, k, c) + x[3 * k + c]) * o.dt_plan_s;
      d[static_cast<std::size_t>(k)][static_cast<std::size_t>(c)] = deviation[c];
    }
  }
  return d;
}

// DeviationPrice::kLinear's per-knot weights on λ_dev (LookaheadProblem::
// position_deviation_weight) at position deviations d⁰ (PositionDeviations):
// d_ref / (2·max(|d⁰_k|, kLinearPriceFloorM)), the tangent majorizer
// |d| ≤ d²/(2|d⁰|) + |d⁰|/2 of λ_dev·d_ref·|d|, so that at d⁰ the slope is λ_dev·d_ref.
inline std::vector<double> LinearPriceWeights(const LookaheadOptions& o,
                                              const std::vector<std::array<double, 2>>& deviations) {
  std::vector<double> w(deviations.size());
  for (std::size_t k = 0; k < deviations.size(); ++k) {
    w[k] = o.deviation_reference_m / (2.0 * std::max(std::hypot(deviations[k][0], deviations[k][1]), kLinearPriceFloorM));
  }
  return w;
}

// Whether the problem pays the deviation tube.
inline bool HasTube(const LookaheadOptions& o, const LookaheadProblem& problem) {
  return !problem.deviation_limit_m.empty() && o.lambda_tube > 0.0;
}

// The tube term of J: Σ_k λ_tube·max(0, |d_k| − limit_k)².
inline double TubeTerm(const LookaheadOptions& o, const LookaheadProblem& problem, const double* x) {
  if (!HasTube(o, problem)) return 0.0;
  double j = 0.0;
  const auto d = PositionDeviations(o, problem, x);
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double over = std::max(0.0, std::hypot(d[k][0], d[k][1]) - problem.deviation_limit_m[k]);
    j += o.lambda_tube * over * over;
  }
  return j;
}

// The own path's states s_1^input … s_N^input: from s_0 − start_deviation
// under own_input (or input when own_input is empty), no corrections.
inline void OwnRollout(const LookaheadProblem& problem, double dt, std::vector<Pose>& states) {
  const Pose own_start{problem.start.x_m - problem.start_deviation.dx_m,
                       problem.start.y_m - problem.start_deviation.dy_m,
                       problem.start.theta_deg - problem.start_deviation.dtheta_deg};
  Integrate(own_start, problem.own_input.empty() ? problem.input : problem.own_input, dt, nullptr, states);
}

// Φ(s_k^input) for the reversal term; empty when lambda_reversal is 0 (the
// own path is then never evaluated).
inline std::vector<double> OwnPathPhi(const FieldSource& field, const LookaheadOptions& o,
                                      const LookaheadProblem& problem, Tally& tally) {
  std::vector<double> phi;
  if (o.lambda_reversal <= 0.0) return phi;
  std::vector<Pose> own;
  OwnRollout(problem, o.dt_plan_s, own);
  for (const Pose& s : own) {
    const FieldValue v = field.Value(s);
    tally.Add(v.cost, v.confidence);
    phi.push_back(v.phi);
  }
  return phi;
}

// Whether the problem pays the wall barrier.
inline bool HasWalls(const LookaheadOptions& o, const LookaheadProblem& problem) {
  return problem.walls != nullptr && o.lambda_wall > 0.0;
}

// p(s) = max(0, margin − free(s)) and, when it is > 0, its slope ∂p/∂(x, y).
inline double Penetration(const LookaheadOptions& o, const ClearanceMap& walls, const Pose& s, double slope[2]) {
  double gx = 0.0, gy = 0.0;
  const double p = o.wall_margin_m - walls.Free(s.x_m, s.y_m, &gx, &gy);
  slope[0] = -gx;
  slope[1] = -gy;
  return std::max(0.0, p);
}

// p(s_k^input) along the own path's rollout; empty without walls.
inline std::vector<double> OwnPathPenetration(const LookaheadOptions& o, const LookaheadProblem& problem) {
  std::vector<double> p;
  if (!HasWalls(o, problem)) return p;
  std::vector<Pose> own;
  OwnRollout(problem, o.dt_plan_s, own);
  double slope[2];
  for (const Pose& s : own) p.push_back(Penetration(o, *problem.walls, s, slope));
  return p;
}

// J of x; own_phi from OwnPathPhi.
inline double CostOf(const FieldSource& field, const LookaheadOptions& o, const LookaheadProblem& problem,
                     const double* x, const std::vector<double>& own_phi, std::vector<Pose>& states, Tally& tally) {
  Rollout(problem, o.dt_plan_s, x, states);
  double j = QuadraticTerms(o, problem, x) + TubeTerm(o, problem, x);
  for (std::size_t k = 0; k < states.size(); ++k) {
    const FieldValue v = field.Value(states[k]);
    tally.Add(v.cost, v.confidence);
    j += std::max(v.phi, 0.0) * o.dt_plan_s;  // Φ ≥ 0, as the Ceres residual takes it
    if (!own_phi.empty()) {
      const double worse = std::max(0.0, v.phi - own_phi[k]);
      j += o.lambda_reversal * worse * worse;
    }
  }
  if (HasWalls(o, problem)) {
    const std::vector<double> own = OwnPathPenetration(o, problem);
    double slope[2];
    for (std::size_t k = 0; k < states.size(); ++k) {
      const double deeper = std::max(0.0, Penetration(o, *problem.walls, states[k], slope) - own[k]);
      j += o.lambda_wall * deeper * deeper;
    }
  }
  return j;
}

// All of J as one least-squares cost over one parameter block of 3N
// corrections, with analytic Jacobians. Residuals, in order:
//   N   Φ terms          √(2·dt·max(Φ(s_k), 0) + ε²),            k = 1..N
//   3N  deviation        √(2λ_dev·scale)·w_c·(d_{0,c} + dt·Σ_{j<k} (drift_{j,c} + u_{j,c}))
//                        (d_0 the start deviation, drift = input − own input)
//   3N  correction       √(2λ_u)·w_c·u_{k,c}
//   3N  smoothness       √(2λ_smooth)·w_c·(u_{k,c} − u_{k−1,c})
//   N   reversal         √(2λ_reversal)·max(0, Φ(s_k) − Φ(s_k^input))
//                        (only when λ_reversal > 0)
//   N   walls            √(2λ_wall)·max(0, p(s_k) − p(s_k^input))
//                        (only with a ClearanceMap and λ_wall > 0)
//   N   tube             √(2λ_tube)·max(0, |d_k| − limit_k), d_k the
//                        position deviation (only with deviation limits)
// so that ½Σr² = J + N·ε²/2 (Ceres' cost is ½Σr²).
class LookaheadCostFunction final : public ceres::CostFunction {
 public:
  LookaheadCostFunction(const FieldSource& field, const LookaheadOptions& options, const LookaheadProblem& problem)
      : field_(field), options_(options), problem_(problem), knots_(static_cast<int>(problem.input.size())) {
    own_phi_ = OwnPathPhi(field_, options_, problem_, tally_);
    own_penetration_ = OwnPathPenetration(options_, problem_);
    wall_row_ = (own_phi_.empty() ? 10 : 11) * knots_;
    tube_row_ = wall_row_ + (own_penetration_.empty() ? 0 : knots_);
    has_tube_ = HasTube(options_, problem_);
    set_num_residuals(tube_row_ + (has_tube_ ? knots_ : 0));
    mutable_parameter_block_sizes()->push_back(3 * knots_);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const int n = knots_;
    const int cols = 3 * n;
    const double dt = options_.dt_plan_s;
    Rollout(problem_, dt, x, states_);
    double* jac = jacobians != nullptr ? jacobians[0] : nullptr;
    if (jac != nullptr) std::fill(jac, jac + static_cast<std::ptrdiff_t>(num_residuals()) * cols, 0.0);

    // Φ terms: ∂s_k/∂u_j = dt·I for j < k.
    for (int k = 0; k < n; ++k) {
      const FieldGradient g = field_.Gradient(states_[static_cast<std::size_t>(k)]);
      tally_.Add(g.cost, g.confidence);
      const double phi = std::max(g.phi, 0.0);
      const double r = std::sqrt(2.0 * dt * phi + kResidualEpsilon * kResidualEpsilon);
      residuals[k] = r;
      const double grad[3] = {g.gradient.d_dx, g.gradient.d_dy, g.gradient.d_dtheta};
      if (jac != nullptr && g.phi > 0.0) {
        // ∂r/∂u_{j,c} = dt·∂Φ/∂s_c·dt / r for every j ≤ k (state index k + 1).
        for (int j = 0; j <= k; ++j) {
          for (int c = 0; c < 3; ++c) jac[k * cols + 3 * j + c] = dt * dt * grad[c] / r;
        }
      }
      if (!own_phi_.empty()) {
        const double a_rev = std::sqrt(2.0 * options_.lambda_reversal);
        const double worse = g.phi - own_phi_[static_cast<std::size_t>(k)];
        const int row = 10 * n + k;
        residuals[row] = worse > 0.0 ? a_rev * worse : 0.0;
        if (jac != nullptr && worse > 0.0) {
          for (int j = 0; j <= k; ++j) {
            for (int c = 0; c < 3; ++c) jac[row * cols + 3 * j + c] = a_rev * dt * grad[c];
          }
        }
      }
    }
    if (!own_penetration_.empty()) {
      const double a_wall = std::sqrt(2.0 * options_.lambda_wall);
      for (int k = 0; k < n; ++k) {
        double slope[2];
        const double p = Penetration(options_, *problem_.walls, states_[static_cast<std::size_t>(k)], slope);
        const double deeper = p - own_penetration_[static_cast<std::size_t>(k)];
        const int row = wall_row_ + k;
        residuals[row] = deeper > 0.0 ? a_wall * deeper : 0.0;
        if (jac != nullptr && deeper > 0.0 && p > 0.0) {
          for (int j = 0; j <= k; ++j) {
            for (int c = 0; c < 2; ++c) jac[row * cols + 3 * j + c] = a_wall * dt * slope[c];
          }
        }
      }
    }
    if (has_tube_) {
      const double a_tube = std::sqrt(2.0 * options_.lambda_tube);
      const auto d = PositionDeviations(options_, problem_, x);
      for (int k = 0; k < n; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const double norm = std::hypot(d[kk][0], d[kk][1]);
        const double over = norm - problem_.deviation_limit_m[kk];
        const int row = tube_row_ + k;
        residuals[row] = over > 0.0 ? a_tube * over : 0.0;
        if (jac != nullptr && over > 0.0 && norm > 0.0) {
          for (int j = 0; j <= k; ++j) {
            for (int c = 0; c < 2; ++c) jac[row * cols + 3 * j + c] = a_tube * dt * d[kk][static_cast<std::size_t>(c)] / norm;
          }
        }
      }
    }
    const double a_dev = std::sqrt(2.0 * options_.lambda_dev * problem_.deviation_weight_scale);
    const double a_u = std::sqrt(2.0 * options_.lambda_u);
    const double a_smooth = std::sqrt(2.0 * options_.lambda_smooth);
    double deviation[3];
    StartDeviation(problem_, deviation);
    for (int k = 0; k < n; ++k) {
      for (int c = 0; c < 3; ++c) {
        const double u = x[3 * k + c];
        const double previous = k == 0 ? Component(problem_.previous_correction, c) : x[3 * (k - 1) + c];
        deviation[c] += (InputDrift(problem_, k, c) + u) * dt;
        const int row_dev = n + 3 * k + c;
        const int row_u = 4 * n + 3 * k + c;
        const int row_smooth = 7 * n + 3 * k + c;
        const double a_dev_k = a_dev * std::sqrt(PositionWeight(problem_, k, c));
        residuals[row_dev] = a_dev_k * Scale(options_, c) * deviation[c];
        residuals[row_u] = a_u * Scale(options_, c) * u;
        residuals[row_smooth] = a_smooth * Scale(options_, c) * (u - previous);
        if (jac != nullptr) {
          for (int j = 0; j <= k; ++j) jac[row_dev * cols + 3 * j + c] = a_dev_k * Scale(options_, c) * dt;
          jac[row_u * cols + 3 * k + c] = a_u * Scale(options_, c);
          jac[row_smooth * cols + 3 * k + c] = a_smooth * Scale(options_, c);
          if (k > 0) jac[row_smooth * cols + 3 * (k - 1) + c] = -a_smooth * Scale(options_, c);
        }
      }
    }
    return true;
  }

  const Tally& Spent() const { return tally_; }

 private:
  const FieldSource& field_;
  const LookaheadOptions& options_;
  const LookaheadProblem& problem_;
  int knots_;
  std::vector<double> own_phi_;  // Φ(s_k^input), empty when λ_reversal = 0
  std::vector<double> own_penetration_;  // p(s_k^input), empty without walls
  int wall_row_ = 0;
  int tube_row_ = 0;
  bool has_tube_ = false;
  mutable std::vector<Pose> states_;
  mutable Tally tally_;  // Ceres evaluates on this thread only (num_threads = 1)
};

}  // namespace detail
}  // namespace gf
