// guidefield — internal: the look-ahead planner's cost J, its rollout and
// its Ceres cost function (lookahead.h documents J, its terms and units),
// shared by the receding-horizon planner (lookahead.cpp) and the offline
// optimiser (offline.cpp) so that both minimise exactly the same J.
// Not installed; include only from planners/src.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <ceres/ceres.h>
#pragma GCC diagnostic pop

#include "guidefield/lookahead.h"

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

// Per-component weights of |·|² over (x, y, θ): θ counted in metres.
inline constexpr double kScale[3] = {1.0, 1.0, 1.0 / kDegreesPerMetre};

inline double Component(const Velocity& v, int c) { return c == 0 ? v.vx_mps : (c == 1 ? v.vy_mps : v.omega_dps); }

inline double Bound(const LookaheadOptions& o, int c) { return c == 2 ? o.max_correction_dps : o.max_correction_mps; }

// Bounds every correction component of the 3·n parameters at x by ±Bound.
inline void BoundCorrections(ceres::Problem& problem, double* x, int n, const LookaheadOptions& o) {
  for (int i = 0; i < 3 * n; ++i) {
    problem.SetParameterLowerBound(x, i, -Bound(o, i % 3));
    problem.SetParameterUpperBound(x, i, Bound(o, i % 3));
  }
}

// The solver both planners use: Levenberg–Marquardt on a small dense problem,
// one thread, silent.
inline ceres::Solver::Options CorrectionSolverOptions(int max_iterations, bool check_gradients) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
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

// States s_1 … s_N of the rollout of `problem` under corrections `x` (3N).
inline void Rollout(const LookaheadProblem& problem, double dt, const double* x, std::vector<Pose>& states) {
  const int knots = static_cast<int>(problem.input.size());
  states.resize(static_cast<std::size_t>(knots));
  Pose s = problem.start;
  s.theta_deg = WrapDegrees(s.theta_deg);
  for (int k = 0; k < knots; ++k) {
    const Velocity& v = problem.input[static_cast<std::size_t>(k)];
    s.x_m += (v.vx_mps + x[3 * k]) * dt;
    s.y_m += (v.vy_mps + x[3 * k + 1]) * dt;
    s.theta_deg = WrapDegrees(s.theta_deg + (v.omega_dps + x[3 * k + 2]) * dt);
    states[static_cast<std::size_t>(k)] = s;
  }
}

// The quadratic terms of J (deviation, correction, smoothness) for `x`.
inline double QuadraticTerms(const LookaheadOptions& o, const LookaheadProblem& problem, const double* x) {
  const int knots = static_cast<int>(problem.input.size());
  const double dt = o.dt_plan_s;
  double deviation[3] = {0.0, 0.0, 0.0};
  double j = 0.0;
  for (int k = 0; k < knots; ++k) {
    for (int c = 0; c < 3; ++c) {
      const double u = x[3 * k + c];
      const double previous = k == 0 ? Component(problem.previous_correction, c) : x[3 * (k - 1) + c];
      deviation[c] += u * dt;  // s_{k+1} − s_{k+1}^input
      const double w2 = kScale[c] * kScale[c];
      j += w2 * (o.lambda_dev * deviation[c] * deviation[c] + o.lambda_u * u * u +
                 o.lambda_smooth * (u - previous) * (u - previous));
    }
  }
  return j;
}

inline double CostOf(const FieldSource& field, const LookaheadOptions& o, const LookaheadProblem& problem,
                     const double* x, std::vector<Pose>& states, Tally& tally) {
  Rollout(problem, o.dt_plan_s, x, states);
  double j = QuadraticTerms(o, problem, x);
  for (const Pose& s : states) {
    const FieldValue v = field.Value(s);
    tally.Add(v.cost, v.confidence);
    j += v.phi * o.dt_plan_s;
  }
  return j;
}

// All of J as one least-squares cost over one parameter block of 3N
// corrections, with analytic Jacobians. Residuals, in order:
//   N   Φ terms          √(2·dt·max(Φ(s_k), 0) + ε²),            k = 1..N
//   3N  deviation        √(2λ_dev)·w_c·dt·Σ_{j<k} u_{j,c}
//   3N  correction       √(2λ_u)·w_c·u_{k,c}
//   3N  smoothness       √(2λ_smooth)·w_c·(u_{k,c} − u_{k−1,c})
// so that ½Σr² = J + N·ε²/2 (Ceres' cost is ½Σr²).
class LookaheadCostFunction final : public ceres::CostFunction {
 public:
  LookaheadCostFunction(const FieldSource& field, const LookaheadOptions& options, const LookaheadProblem& problem)
      : field_(field), options_(options), problem_(problem), knots_(static_cast<int>(problem.input.size())) {
    set_num_residuals(10 * knots_);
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
      if (jac != nullptr && g.phi > 0.0) {
        // ∂r/∂u_{j,c} = dt·∂Φ/∂s_c·dt / r for every j ≤ k (state index k + 1).
        const double grad[3] = {g.gradient.d_dx, g.gradient.d_dy, g.gradient.d_dtheta};
        for (int j = 0; j <= k; ++j) {
          for (int c = 0; c < 3; ++c) jac[k * cols + 3 * j + c] = dt * dt * grad[c] / r;
        }
      }
    }
    const double a_dev = std::sqrt(2.0 * options_.lambda_dev);
    const double a_u = std::sqrt(2.0 * options_.lambda_u);
    const double a_smooth = std::sqrt(2.0 * options_.lambda_smooth);
    double deviation[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < n; ++k) {
      for (int c = 0; c < 3; ++c) {
        const double u = x[3 * k + c];
        const double previous = k == 0 ? Component(problem_.previous_correction, c) : x[3 * (k - 1) + c];
        deviation[c] += u * dt;
        const int row_dev = n + 3 * k + c;
        const int row_u = 4 * n + 3 * k + c;
        const int row_smooth = 7 * n + 3 * k + c;
        residuals[row_dev] = a_dev * kScale[c] * deviation[c];
        residuals[row_u] = a_u * kScale[c] * u;
        residuals[row_smooth] = a_smooth * kScale[c] * (u - previous);
        if (jac != nullptr) {
          for (int j = 0; j <= k; ++j) jac[row_dev * cols + 3 * j + c] = a_dev * kScale[c] * dt;
          jac[row_u * cols + 3 * k + c] = a_u * kScale[c];
          jac[row_smooth * cols + 3 * k + c] = a_smooth * kScale[c];
          if (k > 0) jac[row_smooth * cols + 3 * (k - 1) + c] = -a_smooth * kScale[c];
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
  mutable std::vector<Pose> states_;
  mutable Tally tally_;  // Ceres evaluates on this thread only (num_threads = 1)
};

}  // namespace detail
}  // namespace gf
