// guidefield — surrogate L: a robust local quadratic fit of Φ (Sect. 3.4's
// ∇Φ for Eq. 4, from the cached samples around the query).
//
// Around the query p the samples are expressed in local coordinates
//   u = (Δx, Δy, Δθ / kPoseMetricDegreesPerMetre)   (metres; Δθ the signed smallest
//                                          angle difference, so θ = 0/360 is
//                                          no seam),
// divided by their largest |u| (the "scaled design"), and the full quadratic
//   q(u) = a + g·u + ½ uᵀ H u             (10 parameters)
// is fitted. An ordinary least-squares solve (normal equations, Eigen) gives
// the start, a few reweighted least-squares steps refine it cheaply, and
// Ceres minimises Σ ρ(rᵢ²) with the robust loss ρ from there, one residual
// block per sample, so that a visibility jump (samples displaced by a step)
// is down-weighted instead of tilting g. ∇Φ(p) = g, per metre for x, y and
// per degree for θ.
//
// Gradient samples (gradient-enhanced least squares, as in gradient-enhanced
// kriging / Hermite fitting: each sample constrains the model's value and
// its derivatives). A sample with a gradient g contributes, besides its
// value residual q(s) − φ, the three residuals ∂q/∂s_d − scale · ĝ_d, where
// ĝ = (g_x, g_y, g_θ · kPoseMetricDegreesPerMetre) is the gradient per metre
// of u (per degree × degrees per metre) and scale the neighbourhood's extent
// (metres), so each is scale · (∂q/∂u_d − ĝ_d): the change of Φ across the
// neighbourhood that the gradient mismatch implies, in units of Φ like the
// value residual. The four residuals of a sample form one block under the
// robust loss (ρ of their squared norm): a sample beyond a visibility jump is
// wrong in value and gradient alike, and is down-weighted as a whole.
//
// Robustness has a limit worth knowing: the quadratic has 10 terms, and a
// jump that covers a large share of the neighbourhood (samples beyond it are
// at its edge, where they steer the quadratic most) can be absorbed by the
// fit instead of rejected. Such a fit is reported kLow (the share of
// down-weighted samples exceeds kOutlierShareLimit); a jump that only a few
// samples see is rejected and the answer stays kHigh.
#include "guidefield/sources/local_surrogate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "internal/ceres.h"
#include "internal/check.h"

namespace gf {
namespace {

constexpr int kTerms = 10;  // 1, u (3), ½u_i² (3), u_i u_j (3)
using Row = Eigen::Matrix<double, 1, kTerms>;
using Params = Eigen::Matrix<double, kTerms, 1>;
using Normal = Eigen::Matrix<double, kTerms, kTerms>;

// Smallest / largest singular value of the scaled design below which the fit
// is ill-conditioned (compared as eigenvalues of AᵀA, i.e. squared).
constexpr double kConditionLimit = 1e-6;
// Share of down-weighted samples above which the neighbourhood holds a jump.
constexpr double kOutlierShareLimit = 0.25;
constexpr double kOutlierWeight = 0.5;
// Reweighting steps before the Ceres solve (see FitAt).
constexpr int kReweightingSteps = 8;

// The quadratic's basis at scaled local coordinates s.
Row Basis(const double s[3]) {
  Row row;
  row << 1.0, s[0], s[1], s[2], 0.5 * s[0] * s[0], 0.5 * s[1] * s[1], 0.5 * s[2] * s[2], s[0] * s[1], s[0] * s[2],
      s[1] * s[2];
  return row;
}

// The derivatives of the basis along s_0, s_1, s_2 (rows of ∂q/∂s).
void BasisDerivatives(const double s[3], Row d[3]) {
  d[0] << 0.0, 1.0, 0.0, 0.0, s[0], 0.0, 0.0, s[1], s[2], 0.0;
  d[1] << 0.0, 0.0, 1.0, 0.0, 0.0, s[1], 0.0, s[0], 0.0, s[2];
  d[2] << 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, s[2], 0.0, s[0], s[1];
}

// One sample's residuals: q(s) − φ, and with a gradient also the three
// derivative residuals (see the top of the file). The model is linear in its
// parameters, so the Jacobian is the rows themselves.
class SampleResidual final : public ceres::CostFunction {
 public:
  SampleResidual() { mutable_parameter_block_sizes()->assign(1, kTerms); }
  void Set(const double* rows, const double* targets, int count) {
    rows_ = rows;
    targets_ = targets;
    set_num_residuals(count);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* beta = parameters[0];
    const int count = num_residuals();
    for (int r = 0; r < count; ++r) {
      const double* row = rows_ + r * kTerms;
      double sum = -targets_[r];
      for (int i = 0; i < kTerms; ++i) sum += row[i] * beta[i];
      residuals[r] = sum;
    }
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      std::copy(rows_, rows_ + count * kTerms, jacobians[0]);  // row-major, as Ceres expects
    }
    return true;
  }

 private:
  const double* rows_ = nullptr;
  const double* targets_ = nullptr;
};

// Per-thread scratch, so that warm queries do not rebuild the cost functions.
// Equations are stored per sample in consecutive rows: sample i owns rows
// first[i] .. first[i] + count[i] − 1 (count 1, or 4 with a gradient).
struct Scratch {
  std::vector<std::array<double, kTerms>> rows;
  std::vector<double> targets;
  std::vector<std::size_t> first;
  std::vector<int> count;
  std::vector<std::array<double, 3>> local;
  std::vector<std::unique_ptr<SampleResidual>> costs;
  void Resize(std::size_t samples, std::size_t equations) {
    rows.resize(equations);
    targets.resize(equations);
    first.resize(samples);
    count.resize(samples);
    local.resize(samples);
    while (costs.size() < samples) costs.push_back(std::make_unique<SampleResidual>());
  }
};

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// Local coordinates of `pose` around `centre`, metres (θ through kPoseMetricDegreesPerMetre).
void Local(const Pose& centre, const Pose& pose, double u[3]) {
  u[0] = pose.x_m - centre.x_m;
  u[1] = pose.y_m - centre.y_m;
  u[2] = AngleDifferenceDegrees(pose.theta_deg, centre.theta_deg) / kPoseMetricDegreesPerMetre;
}

Pose FromLocal(const Pose& centre, double u0, double u1, double u2) {
  return Pose{centre.x_m + u0, centre.y_m + u1, WrapDegrees(centre.theta_deg + u2 * kPoseMetricDegreesPerMetre)};
}

// The loss as Ceres applies it: ρ(r²); its derivative ρ'(r²) is the
// sample's weight in the robust fit (1 for plain least squares).
std::unique_ptr<ceres::LossFunction> MakeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kNone: return nullptr;
    case RobustLoss::kHuber: return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy: return std::make_unique<ceres::CauchyLoss>(scale);
  }
  return nullptr;
}

// `squared` is the squared norm of a sample's residual block.
double Weight(const ceres::LossFunction& loss, double squared) {
  double rho[3];
  loss.Evaluate(squared, rho);
  return rho[1];
}

bool AllFinite(const Params& p) { return p.allFinite(); }

struct Fit {
  double phi = 0.0;
  PoseGradient gradient;
  FieldCost cost;
  Confidence confidence = Confidence::kHigh;
  double error_estimate = 0.0;
  std::size_t samples = 0;
  std::size_t equations = 0;
};

bool UsableGradient(const CachedSample& s) {
  return s.has_gradient && std::isfinite(s.gradient.d_dx) && std::isfinite(s.gradient.d_dy) &&
         std::isfinite(s.gradient.d_dtheta);
}

// Keeps the usable samples (finite φ, within the radius) and returns how many.
std::size_t KeepUsable(const LocalSurrogateOptions& options, const Pose& p, std::vector<CachedSample>& samples) {
  const auto outside = [&](const CachedSample& s) {
    return !std::isfinite(s.phi) || !(EmbeddedDistance(s.pose, p) <= options.radius_m);
  };
  samples.erase(std::remove_if(samples.begin(), samples.end(), outside), samples.end());
  return samples.size();
}

// The usable samples among the k nearest.
std::size_t Gather(const CachedField& cache, const LocalSurrogateOptions& options, const Pose& p, std::size_t k,
                   std::vector<CachedSample>& samples) {
  samples = cache.Nearest(p, k);
  return KeepUsable(options, p, samples);
}

// Whether the gathered samples determine the fit well enough that no stencil
// is needed: `neighbours` of them, or `neighbours_with_gradients` that carry
// gradients (four equations each).
bool Enough(const LocalSurrogateOptions& options, const std::vector<CachedSample>& samples) {
  if (samples.size() >= options.neighbours) return true;
  const auto with = static_cast<std::size_t>(std::count_if(samples.begin(), samples.end(), UsableGradient));
  return with >= options.neighbours_with_gradients;
}

// The stencil evaluated where the neighbourhood is thin: the centre, the 6
// axis points at ±radius/2 and the 8 cube corners at distance radius/2.
constexpr std::size_t kStencilSize = 15;
// Where the cache keeps gradients, the centre and the 6 axis points suffice:
// 7 × 4 equations for the quadratic's 10 terms, and not coplanar.
constexpr std::size_t kGradientStencilSize = 7;
std::array<Pose, kStencilSize> Stencil(const Pose& p, double radius_m) {
  const double h = 0.5 * radius_m;
  const double c = h / std::sqrt(3.0);
  std::array<Pose, kStencilSize> poses;
  std::size_t i = 0;
  poses[i++] = p;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      double u[3] = {0.0, 0.0, 0.0};
      u[axis] = sign * h;
      poses[i++] = FromLocal(p, u[0], u[1], u[2]);
    }
  }
  for (int corner = 0; corner < 8; ++corner) {
    poses[i++] = FromLocal(p, (corner & 1) ? c : -c, (corner & 2) ? c : -c, (corner & 4) ? c : -c);
  }
  return poses;
}

// The cache's embedding (cache.h), in double precision.
std::array<double, 4> Embedded(const Pose& pose) {
  constexpr double kRadius = 180.0 / (kPi * kPoseMetricDegreesPerMetre);
  const double t = pose.theta_deg * (kPi / 180.0);
  return {pose.x_m, pose.y_m, kRadius * std::cos(t), kRadius * std::sin(t)};
}

// Whether every stencil pose has a gathered sample well within the cache's
// tolerance, so that evaluating the stencil would only produce hits. The
// gathered set holds every stored sample within the radius (it was thin), so
// the test is exact when the tolerance is at most half the radius; otherwise
// it answers false and the stencil is simply evaluated.
bool StencilStored(const Pose* stencil, std::size_t stencil_size, const std::vector<CachedSample>& samples,
                   double tolerance_m, double radius_m) {
  if (samples.empty() || 2.0 * tolerance_m > radius_m) return false;
  const double limit = 0.9 * tolerance_m;  // a margin for the cache's float embedding
  thread_local std::vector<std::array<double, 4>> embedded;
  embedded.clear();
  for (const CachedSample& s : samples) embedded.push_back(Embedded(s.pose));
  for (std::size_t n = 0; n < stencil_size; ++n) {
    const std::array<double, 4> e = Embedded(stencil[n]);
    bool found = false;
    for (const auto& f : embedded) {
      const double d2 = (e[0] - f[0]) * (e[0] - f[0]) + (e[1] - f[1]) * (e[1] - f[1]) + (e[2] - f[2]) * (e[2] - f[2]) +
                        (e[3] - f[3]) * (e[3] - f[3]);
      if (d2 <= limit * limit) {
        found = true;
        break;
      }
    }
    if (!found) return false;
  }
  return true;
}

// Central difference through the cache: the last resort, always kLow.
Fit CentralFallback(const CachedField& cache, const Pose& p, Fit fit) {
  const FieldGradient fd = cache.Gradient(p);
  fit.cost += fd.cost;
  fit.phi = std::isfinite(fd.phi) ? fd.phi : 0.0;
  fit.gradient = fd.gradient;
  if (!std::isfinite(fit.gradient.d_dx)) fit.gradient.d_dx = 0.0;
  if (!std::isfinite(fit.gradient.d_dy)) fit.gradient.d_dy = 0.0;
  if (!std::isfinite(fit.gradient.d_dtheta)) fit.gradient.d_dtheta = 0.0;
  fit.confidence = Confidence::kLow;
  fit.error_estimate = 0.0;
  return fit;
}

// Solves (AᵀWA) β = AᵀWφ through the eigen-decomposition of the normal
// matrix (a pseudo-inverse, so that a degenerate neighbourhood still gives a
// finite, minimum-norm answer). Returns λ_min/λ_max of AᵀWA.
double SolveNormal(const Normal& normal, const Params& rhs, Params& beta, Normal* inverse) {
  const Eigen::SelfAdjointEigenSolver<Normal> eigen(normal);
  if (eigen.info() != Eigen::Success) {
    beta.setConstant(NAN);
    return 0.0;
  }
  const auto& values = eigen.eigenvalues();
  const double largest = std::max(values.maxCoeff(), 0.0);
  Params inv_values;
  for (int i = 0; i < kTerms; ++i) {
    inv_values[i] = values[i] > 1e-13 * largest && values[i] > 0.0 ? 1.0 / values[i] : 0.0;
  }
  const auto& v = eigen.eigenvectors();
  beta = v * inv_values.asDiagonal() * (v.transpose() * rhs);
  if (inverse != nullptr) *inverse = v * inv_values.asDiagonal() * v.transpose();
  return largest > 0.0 ? std::max(values.minCoeff(), 0.0) / largest : 0.0;
}

// The robust quadratic fit around p to the n usable samples (KeepUsable
// applied), without the central-difference fallback: `ok` is false where the
// fit produced no finite answer. fit.cost is left as it is.
Fit FitSamples(const std::vector<CachedSample>& samples, const LocalSurrogateOptions& options, const Pose& p,
               Fit fit, bool* ok) {
  *ok = false;
  const std::size_t n = samples.size();
  if (n == 0) return fit;

  // The scaled design: local coordinates divided by their largest norm.
  Scratch& scratch = ThreadScratch();
  std::size_t equations = 0;
  for (const CachedSample& s : samples) equations += UsableGradient(s) ? 4 : 1;
  scratch.Resize(n, equations);
  double extent = 0.0;
  auto& local = scratch.local;
  for (std::size_t i = 0; i < n; ++i) {
    Local(p, samples[i].pose, local[i].data());
    extent = std::max(extent, std::sqrt(local[i][0] * local[i][0] + local[i][1] * local[i][1] +
                                        local[i][2] * local[i][2]));
  }
  const double scale = extent > 0.0 ? extent : 1.0;
  Normal normal = Normal::Zero();
  Params rhs = Params::Zero();
  std::size_t e = 0;
  const auto add = [&](const Row& row, double target) {
    Eigen::Map<Row>(scratch.rows[e].data()) = row;
    scratch.targets[e] = target;
    normal.noalias() += row.transpose() * row;
    rhs.noalias() += row.transpose() * target;
    ++e;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double s[3] = {local[i][0] / scale, local[i][1] / scale, local[i][2] / scale};
    scratch.first[i] = e;
    add(Basis(s), samples[i].phi);
    if (UsableGradient(samples[i])) {
      // ∂q/∂s_d against scale · ĝ_d, ĝ per metre of u (θ: per degree × °/m).
      const PoseGradient& g = samples[i].gradient;
      const double per_metre[3] = {g.d_dx, g.d_dy, g.d_dtheta * kPoseMetricDegreesPerMetre};
      Row d[3];
      BasisDerivatives(s, d);
      for (int k = 0; k < 3; ++k) add(d[k], scale * per_metre[k]);
    }
    scratch.count[i] = static_cast<int>(e - scratch.first[i]);
  }
  GF_CHECK_EQ(e, equations);
  // A sample's squared residual norm under parameters b.
  const auto squared = [&](std::size_t i, const Params& b) {
    double sum = 0.0;
    for (int r = 0; r < scratch.count[i]; ++r) {
      const std::size_t row = scratch.first[i] + static_cast<std::size_t>(r);
      const double residual = Eigen::Map<const Row>(scratch.rows[row].data()).dot(b) - scratch.targets[row];
      sum += residual * residual;
    }
    return sum;
  };
  // Σ over a sample's rows of w · rowᵀrow and w · target · rowᵀ.
  const auto accumulate = [&](std::size_t i, double w, Normal& m, Params& v) {
    for (int r = 0; r < scratch.count[i]; ++r) {
      const std::size_t row = scratch.first[i] + static_cast<std::size_t>(r);
      const Eigen::Map<const Row> a(scratch.rows[row].data());
      m.noalias() += w * (a.transpose() * a);
      v.noalias() += (w * scratch.targets[row]) * a.transpose();
    }
  };

  // Ordinary least squares: the start, and the fallback.
  Params ols;
  Normal ols_inverse;
  const double condition = SolveNormal(normal, rhs, ols, &ols_inverse);
  const bool ill_conditioned = !(condition >= kConditionLimit * kConditionLimit);

  // The robust fit.
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss, options.loss_scale);
  Params beta = ols;
  // Where every OLS residual block lies in Huber's quadratic zone, OLS already
  // is the Huber minimum (the loss is convex and equals |r|² there): Ceres
  // would stop at its start, so it is not called.
  bool huber_settled = false;
  if (options.loss == RobustLoss::kHuber && AllFinite(ols)) {
    double largest = 0.0;
    for (std::size_t i = 0; i < n; ++i) largest = std::max(largest, squared(i, ols));
    huber_settled = largest <= options.loss_scale * options.loss_scale;
  }
  if (loss != nullptr && !ill_conditioned && !huber_settled && AllFinite(ols)) {
    // Iteratively reweighted least squares from the OLS start walks down the
    // same robust objective cheaply (a 10 × 10 solve per step), so that Ceres,
    // which has the last word, starts at (or next to) its minimum and needs
    // 1–2 iterations instead of ~8 on a jump.
    for (int step = 0; step < kReweightingSteps; ++step) {
      Normal weighted = Normal::Zero();
      Params weighted_rhs = Params::Zero();
      for (std::size_t i = 0; i < n; ++i) accumulate(i, Weight(*loss, squared(i, beta)), weighted, weighted_rhs);
      const Params next = weighted.ldlt().solve(weighted_rhs);
      if (!next.allFinite()) break;
      const double change = (next - beta).norm();
      beta = next;
      if (change <= 1e-12 * (1.0 + beta.norm())) break;
    }
    if (!AllFinite(beta)) beta = ols;
    const Params start = beta;
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.enable_fast_removal = false;
    problem_options.disable_all_safety_checks = true;  // one parameter block, built here
    ceres::Problem problem(problem_options);
    double* parameters = beta.data();
    for (std::size_t i = 0; i < n; ++i) {
      scratch.costs[i]->Set(scratch.rows[scratch.first[i]].data(), &scratch.targets[scratch.first[i]],
                            scratch.count[i]);
      problem.AddResidualBlock(scratch.costs[i].get(), loss.get(), parameters);
    }
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_QR;
    solver_options.max_num_iterations = 10;  // from the reweighted start: 1–2
    solver_options.num_threads = 1;
    solver_options.minimizer_progress_to_stdout = false;
    solver_options.logging_type = ceres::SILENT;
    solver_options.function_tolerance = 1e-8;
    solver_options.parameter_tolerance = 1e-8;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE || !AllFinite(beta)) beta = AllFinite(start) ? start : ols;
  }
  if (!AllFinite(beta)) return fit;

  // Residuals, robust weights, and the outlier share (per sample).
  const ceres::HuberLoss diagnostic(options.loss_scale);  // for kNone: what Huber would weigh
  const ceres::LossFunction& weigh = loss != nullptr ? *loss : static_cast<const ceres::LossFunction&>(diagnostic);
  std::size_t outliers = 0;
  double weighted_ss = 0.0, weight_sum = 0.0;
  Normal weighted_normal = Normal::Zero();
  Params unused = Params::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double r2 = squared(i, beta);
    const double w_diag = Weight(weigh, r2);
    if (w_diag < kOutlierWeight) ++outliers;
    const double w = loss != nullptr ? w_diag : 1.0;
    weighted_ss += w * r2;
    weight_sum += w * scratch.count[i];  // each equation is one degree of freedom
    accumulate(i, w, weighted_normal, unused);
  }

  fit.phi = beta[0];
  const double gu[3] = {beta[1] / scale, beta[2] / scale, beta[3] / scale};  // per metre of u
  fit.gradient.d_dx = gu[0];
  fit.gradient.d_dy = gu[1];
  fit.gradient.d_dtheta = gu[2] / kPoseMetricDegreesPerMetre;
  if (!(std::isfinite(fit.phi) && std::isfinite(gu[0]) && std::isfinite(gu[1]) && std::isfinite(gu[2]))) {
    return fit;
  }
  fit.confidence = ill_conditioned || static_cast<double>(outliers) > kOutlierShareLimit * static_cast<double>(n)
                       ? Confidence::kLow
                       : Confidence::kHigh;

  // Standard error of g: σ² (AᵀWA)⁻¹ with σ² = Σ w r² / (Σ w − 10).
  const double dof = weight_sum - kTerms;
  fit.error_estimate = 0.0;
  if (!ill_conditioned && dof > 0.5) {
    Normal inverse = ols_inverse;  // plain least squares: W = I
    if (loss != nullptr) inverse = weighted_normal.ldlt().solve(Normal::Identity());
    const double sigma2 = weighted_ss / dof;
    double e2 = 0.0;
    for (int i = 1; i <= 3; ++i) e2 += sigma2 * std::max(inverse(i, i), 0.0) / (scale * scale);
    fit.error_estimate = std::isfinite(e2) ? std::sqrt(e2) : 0.0;
  }
  fit.samples = n;
  fit.equations = equations;
  *ok = true;
  return fit;
}

Fit FitAt(const CachedField& cache, const LocalSurrogateOptions& options, const Pose& query) {
  Fit fit;
  if (!(std::isfinite(query.x_m) && std::isfinite(query.y_m) && std::isfinite(query.theta_deg))) {
    fit.confidence = Confidence::kLow;  // no neighbourhood: a zero gradient, never NaN
    return fit;
  }
  const Pose p{query.x_m, query.y_m, WrapDegrees(query.theta_deg)};

  // Gather `neighbours` samples (one k-nearest search, as without
  // gradients); if the nearest neighbours_with_gradients of them all carry
  // gradients, those alone are fitted (fewer residual blocks, the same
  // determination). If the neighbourhood is thin, evaluate the stencil (it is
  // stored by the cache, so the next query nearby finds it) and gather again.
  std::vector<CachedSample> samples;
  const auto gather = [&] {
    std::size_t count = Gather(cache, options, p, options.neighbours, samples);
    const std::size_t few = options.neighbours_with_gradients;
    if (few < count &&
        std::all_of(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(few), UsableGradient)) {
      samples.resize(few);  // nearest first
      count = few;
    }
    return count;
  };
  std::size_t n = gather();
  const bool enough = Enough(options, samples);
  if (!enough) {
    const std::array<Pose, kStencilSize> stencil = Stencil(p, options.radius_m);
    const std::size_t used = cache.Options().store_gradients ? kGradientStencilSize : kStencilSize;
    if (StencilStored(stencil.data(), used, samples, cache.Options().tolerance_m, options.radius_m)) {
      // Every stencil pose would be a cache hit on a sample already gathered:
      // nothing would be stored, and gathering again would find the same set.
      fit.cost.cache_hits += used;
    } else {
      for (std::size_t s = 0; s < used; ++s) fit.cost += cache.Value(stencil[s]).cost;
      n = gather();
    }
  } else {
    fit.cost.cache_hits += n;  // the fit reuses n stored values and evaluates none
  }
  if (n == 0) return CentralFallback(cache, p, fit);
  bool ok = false;
  fit = FitSamples(samples, options, p, fit, &ok);
  if (!ok) return CentralFallback(cache, p, fit);
  return fit;
}

}  // namespace

LocalQuadraticFit FitLocalQuadratic(const std::vector<CachedSample>& samples, const Pose& at,
                                    const LocalSurrogateOptions& options) {
  options.Validate("local quadratic fit");
  LocalQuadraticFit out;
  if (!(std::isfinite(at.x_m) && std::isfinite(at.y_m) && std::isfinite(at.theta_deg))) return out;
  const Pose p{at.x_m, at.y_m, WrapDegrees(at.theta_deg)};
  std::vector<CachedSample> usable = samples;
  KeepUsable(options, p, usable);
  bool ok = false;
  const Fit fit = FitSamples(usable, options, p, Fit{}, &ok);
  if (!ok) return out;
  out.phi = fit.phi;
  out.gradient = fit.gradient;
  out.confidence = fit.confidence;
  out.error_estimate = fit.error_estimate;
  out.samples = fit.samples;
  out.equations = fit.equations;
  return out;
}

void LocalSurrogateOptions::Validate(const std::string& context) const {
  if (neighbours < static_cast<std::size_t>(kTerms)) {
    throw InputError(context + ": neighbours must be at least 10 (the quadratic has 10 terms)");
  }
  if (neighbours > 100000) throw InputError(context + ": neighbours must be at most 100000");
  if (neighbours_with_gradients < 4) {
    // 3 samples give 12 equations for 10 terms, but 3 points always lie in a
    // plane and the curvature across it stays undetermined.
    throw InputError(context + ": neighbours_with_gradients must be at least 4 (3 poses are coplanar)");
  }
  if (neighbours_with_gradients > 100000) {
    throw InputError(context + ": neighbours_with_gradients must be at most 100000");
  }
  if (!(std::isfinite(radius_m) && radius_m > 0.0)) {
    throw InputError(context + ": radius_m must be a positive number of metres");
  }
  if (loss != RobustLoss::kNone && loss != RobustLoss::kHuber && loss != RobustLoss::kCauchy) {
    throw InputError(context + ": loss must be none, huber or cauchy");
  }
  if (!(std::isfinite(loss_scale) && loss_scale > 0.0)) {
    throw InputError(context + ": loss_scale must be a positive value of Φ");
  }
}

LocalSurrogate::LocalSurrogate(const CachedField& cache, const LocalSurrogateOptions& options)
    : cache_(cache), options_(options) {
  options_.Validate("local surrogate");
}

FieldValue LocalSurrogate::Value(const Pose& pose) const {
  const Fit fit = FitAt(cache_, options_, pose);
  FieldValue value;
  value.phi = fit.phi;
  value.cost = fit.cost;
  value.confidence = fit.confidence;
  return value;
}

FieldGradient LocalSurrogate::Gradient(const Pose& pose) const {
  const Fit fit = FitAt(cache_, options_, pose);
  FieldGradient gradient;
  gradient.phi = fit.phi;
  gradient.gradient = fit.gradient;
  gradient.cost = fit.cost;
  gradient.confidence = fit.confidence;
  gradient.error_estimate = fit.error_estimate;
  return gradient;
}

}  // namespace gf
