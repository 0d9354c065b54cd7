#include "guidefield/sources/global_surrogate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <thread>

#include "guidefield/core/error.h"
#include "internal/binary_io.h"
#include "internal/ceres.h"
#include "internal/check.h"

namespace gf {
namespace {

// ---------------------------------------------------------------------------
// Knot layout.
//
// x (and likewise y): u = (x − xmin) / spacing_m is the position in knot
// units; knot interval k covers u ∈ [k, k + 1) and is shaped by control
// points k .. k + 3 (control point i peaks at u = i − 1). The box needs
// m = ceil(span / spacing) intervals, so nx = m + 3 control points; the
// first interval starts at the box edge.
//
// θ: w = θ / spacing_deg ∈ [0, ntheta), periodic; interval k is shaped by
// control points k − 1 .. k + 2 (mod ntheta), so control point t peaks at
// θ = t · spacing_deg.

constexpr int kMaxIntervals = 100000;     // per axis: guards against absurd spans
constexpr std::size_t kMaxControl = 50'000'000;

// Knot intervals covering `span` at `spacing` (≥ 1). The small slack keeps
// an exact multiple (4 m / 0.4 m) from gaining an interval to rounding.
int IntervalsFor(double span, double spacing) {
  const double n = std::ceil(span / spacing - 1e-9);
  return std::max(1, static_cast<int>(n));
}

// 360 / spacing_deg if it is an integer (within rounding), else 0.
int ThetaCount(double spacing_deg) {
  if (!(spacing_deg > 0.0) || !std::isfinite(spacing_deg)) return 0;
  const double n = 360.0 / spacing_deg;
  const double rounded = std::round(n);
  if (rounded < 1.0 || rounded > 1e6 || std::fabs(n - rounded) > 1e-9 * rounded) return 0;
  return static_cast<int>(rounded);
}

struct Layout {
  int nx = 0, ny = 0, nt = 0;
  std::size_t Count() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nt);
  }
};

Layout LayoutFor(const Bounds& bounds, const SplineGrid& grid) {
  Layout layout;
  layout.nx = IntervalsFor(bounds.xmax - bounds.xmin, grid.spacing_m) + 3;
  layout.ny = IntervalsFor(bounds.ymax - bounds.ymin, grid.spacing_m) + 3;
  layout.nt = ThetaCount(grid.spacing_deg);
  return layout;
}

inline void Basis(double t, double w[4], double d[4]) {
  const double s = 1.0 - t;
  const double t2 = t * t, t3 = t2 * t;
  w[0] = s * s * s / 6.0;
  w[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
  w[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
  w[3] = t3 / 6.0;
  d[0] = -0.5 * s * s;
  d[1] = t * (1.5 * t - 2.0);
  d[2] = -1.5 * t2 + t + 0.5;
  d[3] = 0.5 * t2;
}

// Position along a clamped axis: interval and local parameter. `clamped` is
// set if the coordinate lay outside [0, umax] knot units (or was NaN).
inline void LocateClamped(double u, double umax, int intervals, int* k, double* t, bool* clamped) {
  if (u >= 0.0 && u <= umax) {
    *clamped = false;
  } else {
    *clamped = true;
    u = (u > umax) ? umax : 0.0;  // NaN and −∞ go to the low edge
  }
  int kk = static_cast<int>(u);  // u ≥ 0: truncation is floor
  if (kk > intervals - 1) kk = intervals - 1;
  *k = kk;
  *t = u - kk;
}

// The 4 periodic θ control indices and the local parameter for w ∈ [0, nt].
inline void LocatePeriodic(double w, int nt, int idx[4], double* t) {
  int k = static_cast<int>(w);
  if (k >= nt) k -= nt;  // w rounded up to nt
  if (k < 0) k = 0;
  *t = w - std::floor(w);
  idx[0] = (k == 0) ? nt - 1 : k - 1;
  idx[1] = k;
  idx[2] = (k + 1 == nt) ? 0 : k + 1;
  idx[3] = (k + 2 >= nt) ? k + 2 - nt : k + 2;
}

// Basis weights of one pose, in knot units of a given grid.
struct Stencil {
  int i0 = 0, j0 = 0;        // first x / y control index
  int t[4] = {0, 0, 0, 0};   // θ control indices
  double bx[4], dx[4], by[4], dy[4], bt[4], dt[4];
  bool clamped_x = false, clamped_y = false, bad_theta = false;
};

struct Geometry {
  Bounds bounds;
  SplineGrid grid;
  Layout layout;

  void Locate(const Pose& pose, Stencil* s) const {
    const double inv_m = 1.0 / grid.spacing_m;
    double tx = 0.0, ty = 0.0, tt = 0.0;
    LocateClamped((pose.x_m - bounds.xmin) * inv_m, (bounds.xmax - bounds.xmin) * inv_m, layout.nx - 3,
                  &s->i0, &tx, &s->clamped_x);
    LocateClamped((pose.y_m - bounds.ymin) * inv_m, (bounds.ymax - bounds.ymin) * inv_m, layout.ny - 3,
                  &s->j0, &ty, &s->clamped_y);
    double theta = pose.theta_deg;
    s->bad_theta = !std::isfinite(theta);
    theta = s->bad_theta ? 0.0 : WrapDegrees(theta);
    LocatePeriodic(theta / grid.spacing_deg, layout.nt, s->t, &tt);
    Basis(tx, s->bx, s->dx);
    Basis(ty, s->by, s->dy);
    Basis(tt, s->bt, s->dt);
  }
};

// ---------------------------------------------------------------------------
// Fitting.

// The samples of one knot cell, one residual each: Σ_k w_k c_k − φ over the
// 64 control values that shape the cell. Grouping the samples that share a
// support into one residual block keeps the normal equations' block
// products per cell rather than per sample.
class CellCost final : public ceres::CostFunction {
 public:
  CellCost(std::vector<double> weights, std::vector<double> phi)
      : weights_(std::move(weights)), phi_(std::move(phi)) {
    GF_CHECK_EQ(weights_.size(), 64 * phi_.size());
    set_num_residuals(static_cast<int>(phi_.size()));
    mutable_parameter_block_sizes()->assign(64, 1);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    double c[64];
    for (int k = 0; k < 64; ++k) c[k] = parameters[k][0];
    const std::size_t rows = phi_.size();
    for (std::size_t r = 0; r < rows; ++r) {
      const double* w = &weights_[64 * r];
      double sum = -phi_[r];
      for (int k = 0; k < 64; ++k) sum += w[k] * c[k];
      residuals[r] = sum;
    }
    if (jacobians) {
      for (int k = 0; k < 64; ++k) {
        if (!jacobians[k]) continue;
        for (std::size_t r = 0; r < rows; ++r) jacobians[k][r] = weights_[64 * r + static_cast<std::size_t>(k)];
      }
    }
    return true;
  }

 private:
  std::vector<double> weights_;  // [residual][64]
  std::vector<double> phi_;
};

// sqrt(smoothness) · (c_a − 2 c_b + c_c).
class SecondDifferenceCost final : public ceres::SizedCostFunction<1, 1, 1, 1> {
 public:
  explicit SecondDifferenceCost(double weight) : weight_(weight) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    residuals[0] = weight_ * (parameters[0][0] - 2.0 * parameters[1][0] + parameters[2][0]);
    if (jacobians) {
      if (jacobians[0]) jacobians[0][0] = weight_;
      if (jacobians[1]) jacobians[1][0] = -2.0 * weight_;
      if (jacobians[2]) jacobians[2][0] = weight_;
    }
    return true;
  }

 private:
  double weight_;
};

inline std::size_t ControlIndex(const Layout& layout, int i, int j, int t) {
  return (static_cast<std::size_t>(t) * static_cast<std::size_t>(layout.ny) + static_cast<std::size_t>(j)) *
             static_cast<std::size_t>(layout.nx) +
         static_cast<std::size_t>(i);
}

// The 64 weights and control indices of a pose, ordered [t][j][i].
void DesignRow(const Geometry& geometry, const Pose& pose, double weights[64], std::size_t indices[64]) {
  Stencil s;
  geometry.Locate(pose, &s);
  int k = 0;
  for (int c = 0; c < 4; ++c) {
    for (int b = 0; b < 4; ++b) {
      const double wtb = s.bt[c] * s.by[b];
      for (int a = 0; a < 4; ++a, ++k) {
        weights[k] = wtb * s.bx[a];
        indices[k] = ControlIndex(geometry.layout, s.i0 + a, s.j0 + b, s.t[c]);
      }
    }
  }
}

double EvaluateValue(const Geometry& geometry, const std::vector<double>& control, const Pose& pose) {
  double weights[64];
  std::size_t indices[64];
  DesignRow(geometry, pose, weights, indices);
  double sum = 0.0;
  for (int k = 0; k < 64; ++k) sum += weights[k] * control[indices[k]];
  return sum;
}

// Linear solvers. The system is linear, so one Levenberg–Marquardt step with
// an (effectively) unbounded trust region is the Gauss–Newton solution.
//  * Sparse normal Cholesky for up to kDirectMaxControl control values: exact,
//    but the factor of a 3-D tensor spline fills in heavily (tens of seconds
//    for 17,000 values on two cores), so
//  * above that, CGNR with a Jacobi preconditioner and Ceres's relative
//    tolerance eta = kCgTolerance: typically 100–1000 iterations, a few
//    seconds, the same cost as the factorization to ~1e-10. If it has not
//    converged within kMaxCgIterations (an ill-conditioned system: tiny
//    smoothness with little data), the factorization finishes the job.
constexpr std::size_t kDirectMaxControl = 2000;
constexpr int kMaxCgIterations = 2000;
constexpr double kCgTolerance = 1e-10;

bool SparseCholeskyAvailable(ceres::SparseLinearAlgebraLibraryType* library) {
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    *library = ceres::SUITE_SPARSE;
    return true;
  }
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    *library = ceres::EIGEN_SPARSE;
    return true;
  }
  return false;
}

ceres::Solver::Options SolverOptions(bool direct, int iterations) {
  ceres::Solver::Options options;
  ceres::SparseLinearAlgebraLibraryType library = ceres::SUITE_SPARSE;
  if (direct && SparseCholeskyAvailable(&library)) {
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = library;
  } else {
    options.linear_solver_type = ceres::CGNR;
    options.preconditioner_type = ceres::JACOBI;
    options.min_linear_solver_iterations = 0;
    options.max_linear_solver_iterations = kMaxCgIterations;
    options.eta = kCgTolerance;
  }
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.initial_trust_region_radius = 1e16;
  options.max_trust_region_radius = 1e16;
  options.max_num_iterations = iterations;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  const unsigned hardware = std::thread::hardware_concurrency();
  options.num_threads = static_cast<int>(std::clamp(hardware, 1u, 16u));
  return options;
}

// Least-squares control values on `geometry` for samples[order[first..last)].
std::vector<double> FitControl(const Geometry& geometry, const std::vector<CachedSample>& samples,
                               const std::vector<std::size_t>& order, std::size_t first, std::size_t last,
                               double smoothness) {
  const Layout& layout = geometry.layout;
  double mean = 0.0;
  for (std::size_t n = first; n < last; ++n) mean += samples[order[n]].phi;
  if (last > first) mean /= static_cast<double>(last - first);
  std::vector<double> control(layout.Count(), mean);

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  for (double& c : control) problem.AddParameterBlock(&c, 1);

  // One residual per sample, grouped by knot cell (identified by its first
  // control index) in a fixed order.
  struct Row {
    std::size_t cell;
    std::size_t sample;
    double weights[64];
    std::size_t indices[64];
  };
  std::vector<Row> rows(last - first);
  for (std::size_t n = first; n < last; ++n) {
    Row& row = rows[n - first];
    row.sample = order[n];
    DesignRow(geometry, samples[row.sample].pose, row.weights, row.indices);
    row.cell = row.indices[0];
  }
  std::vector<std::size_t> by_cell(rows.size());
  for (std::size_t n = 0; n < by_cell.size(); ++n) by_cell[n] = n;
  std::sort(by_cell.begin(), by_cell.end(), [&rows](std::size_t a, std::size_t b) {
    return rows[a].cell != rows[b].cell ? rows[a].cell < rows[b].cell : rows[a].sample < rows[b].sample;
  });
  std::vector<std::unique_ptr<CellCost>> cell_costs;
  std::vector<double*> blocks(64);
  for (std::size_t begin = 0; begin < by_cell.size();) {
    std::size_t end = begin + 1;
    while (end < by_cell.size() && rows[by_cell[end]].cell == rows[by_cell[begin]].cell) ++end;
    std::vector<double> weights, phi;
    weights.reserve(64 * (end - begin));
    phi.reserve(end - begin);
    for (std::size_t n = begin; n < end; ++n) {
      const Row& row = rows[by_cell[n]];
      weights.insert(weights.end(), row.weights, row.weights + 64);
      phi.push_back(samples[row.sample].phi);
    }
    const Row& first_row = rows[by_cell[begin]];
    for (int k = 0; k < 64; ++k) blocks[static_cast<std::size_t>(k)] = &control[first_row.indices[k]];
    cell_costs.push_back(std::make_unique<CellCost>(std::move(weights), std::move(phi)));
    problem.AddResidualBlock(cell_costs.back().get(), nullptr, blocks);
    begin = end;
  }
  rows.clear();
  rows.shrink_to_fit();

  // Second differences of the control values along x and y (clamped) and θ
  // (periodic). The cost function is shared: the problem does not own it.
  SecondDifferenceCost smooth(std::sqrt(smoothness));
  for (int t = 0; t < layout.nt; ++t) {
    const int tm = (t == 0) ? layout.nt - 1 : t - 1;
    const int tp = (t + 1 == layout.nt) ? 0 : t + 1;
    for (int j = 0; j < layout.ny; ++j) {
      for (int i = 0; i < layout.nx; ++i) {
        double* centre = &control[ControlIndex(layout, i, j, t)];
        if (i > 0 && i + 1 < layout.nx) {
          problem.AddResidualBlock(&smooth, nullptr, &control[ControlIndex(layout, i - 1, j, t)], centre,
                                   &control[ControlIndex(layout, i + 1, j, t)]);
        }
        if (j > 0 && j + 1 < layout.ny) {
          problem.AddResidualBlock(&smooth, nullptr, &control[ControlIndex(layout, i, j - 1, t)], centre,
                                   &control[ControlIndex(layout, i, j + 1, t)]);
        }
        problem.AddResidualBlock(&smooth, nullptr, &control[ControlIndex(layout, i, j, tm)], centre,
                                 &control[ControlIndex(layout, i, j, tp)]);
      }
    }
  }

  ceres::SparseLinearAlgebraLibraryType library;
  const bool can_factor = SparseCholeskyAvailable(&library);
  const bool direct = can_factor && layout.Count() <= kDirectMaxControl;
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(direct, 1), &problem, &summary);
  const auto stalled = [&summary] {
    if (summary.iterations.size() < 2) return false;  // the start was already the optimum
    const ceres::IterationSummary& step = summary.iterations.back();
    return !step.step_is_successful || step.linear_solver_iterations >= kMaxCgIterations;
  };
  if (summary.IsSolutionUsable() && stalled()) {
    // Conjugate gradients did not converge, or the step was rejected (a
    // numerically singular system): continue from here with the
    // factorization, letting Levenberg–Marquardt regularize if it must.
    ceres::Solve(SolverOptions(can_factor, 10), &problem, &summary);
  }
  if (!summary.IsSolutionUsable()) {
    throw RuntimeFailure("global surrogate: Ceres could not fit the spline: " + summary.message);
  }
  for (double c : control) {
    if (!std::isfinite(c)) throw RuntimeFailure("global surrogate: the fitted spline has non-finite values");
  }
  return control;
}

double Rms(const Geometry& geometry, const std::vector<double>& control, const std::vector<CachedSample>& samples,
           const std::vector<std::size_t>& order, std::size_t first, std::size_t last) {
  if (last <= first) return 0.0;
  double sum = 0.0;
  for (std::size_t n = first; n < last; ++n) {
    const CachedSample& sample = samples[order[n]];
    const double e = EvaluateValue(geometry, control, sample.pose) - sample.phi;
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(last - first));
}

std::string GridName(const SplineGrid& grid) {
  std::ostringstream out;
  out << grid.spacing_m << " m / " << grid.spacing_deg << " deg";
  return out.str();
}

void CheckBounds(const Bounds& b, const std::string& context) {
  if (!std::isfinite(b.xmin) || !std::isfinite(b.xmax) || !std::isfinite(b.ymin) || !std::isfinite(b.ymax) ||
      !(b.xmax > b.xmin) || !(b.ymax > b.ymin)) {
    std::ostringstream out;
    out << context << ": bounds [" << b.xmin << ", " << b.ymin << ", " << b.xmax << ", " << b.ymax
        << "] must be finite with xmax > xmin and ymax > ymin";
    throw InputError(out.str());
  }
}

// ---------------------------------------------------------------------------
// File format: a binary container (internal/binary_io.h) with magic
// "GFSPLINE" and version 1 around: f64 xmin ymin xmax ymax, f64 spacing_m
// spacing_deg, u32 nx ny ntheta, f64 control[ntheta][ny][nx].

constexpr char kMagic[8] = {'G', 'F', 'S', 'P', 'L', 'I', 'N', 'E'};
constexpr std::uint32_t kVersion = 1;

}  // namespace

void CubicBSplineBasis(double t, double weights[4], double derivatives[4]) { Basis(t, weights, derivatives); }

void GlobalSurrogateOptions::Validate(const std::string& context) const {
  if (!std::isfinite(smoothness) || !(smoothness > 0.0)) {
    throw InputError(context + ": smoothness must be finite and > 0, got " + std::to_string(smoothness));
  }
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    throw InputError(context + ": tolerance must be finite and >= 0, got " + std::to_string(tolerance));
  }
  if (!std::isfinite(holdout_fraction) || !(holdout_fraction > 0.0) || !(holdout_fraction < 1.0)) {
    throw InputError(context + ": holdout_fraction must lie in (0, 1), got " + std::to_string(holdout_fraction));
  }
  if (candidates.empty()) throw InputError(context + ": candidates: at least one knot spacing is needed");
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const SplineGrid& grid = candidates[k];
    const std::string where = context + ": candidates[" + std::to_string(k) + "]: ";
    if (!std::isfinite(grid.spacing_m) || !(grid.spacing_m > 0.0)) {
      throw InputError(where + "spacing_m must be finite and > 0, got " + std::to_string(grid.spacing_m));
    }
    if (!std::isfinite(grid.spacing_deg) || !(grid.spacing_deg > 0.0)) {
      throw InputError(where + "spacing_deg must be finite and > 0, got " + std::to_string(grid.spacing_deg));
    }
    const int nt = ThetaCount(grid.spacing_deg);
    if (nt == 0) {
      throw InputError(where + "360 / spacing_deg = 360 / " + std::to_string(grid.spacing_deg) +
                       " is not an integer");
    }
    if (nt < 4) {
      throw InputError(where + "spacing_deg " + std::to_string(grid.spacing_deg) +
                       " is too coarse: 360 / spacing_deg must be at least 4");
    }
  }
}

GlobalSurrogate GlobalSurrogate::Fit(const std::vector<CachedSample>& samples, const Bounds& bounds,
                                     const GlobalSurrogateOptions& options, std::uint64_t fingerprint,
                                     GlobalFitReport* report) {
  const auto start = std::chrono::steady_clock::now();
  const std::string context = "global surrogate";
  options.Validate(context + " options");
  CheckBounds(bounds, context);

  // Control points of every candidate; the coarsest needs at least as many samples.
  std::vector<Layout> layouts;
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  std::size_t coarsest = 0;
  for (std::size_t k = 0; k < options.candidates.size(); ++k) {
    const SplineGrid& grid = options.candidates[k];
    const double span = std::max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin);
    if (span / grid.spacing_m > kMaxIntervals) {
      throw InputError(context + ": knot spacing " + GridName(grid) + " is far too fine for the box");
    }
    layouts.push_back(LayoutFor(bounds, grid));
    if (layouts.back().Count() > kMaxControl) {
      throw InputError(context + ": knot spacing " + GridName(grid) + " needs too many control points");
    }
    if (layouts.back().Count() < fewest) {
      fewest = layouts.back().Count();
      coarsest = k;
    }
  }

  // The samples inside the box (a hair of slack for rounding at the edge).
  const double slack = 1e-9 * std::max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin);
  std::vector<std::size_t> order;
  order.reserve(samples.size());
  for (std::size_t n = 0; n < samples.size(); ++n) {
    const CachedSample& s = samples[n];
    if (!std::isfinite(s.pose.x_m) || !std::isfinite(s.pose.y_m) || !std::isfinite(s.pose.theta_deg) ||
        !std::isfinite(s.phi)) {
      throw InputError(context + ": sample " + std::to_string(n) + " is not finite");
    }
    if (s.pose.x_m >= bounds.xmin - slack && s.pose.x_m <= bounds.xmax + slack &&
        s.pose.y_m >= bounds.ymin - slack && s.pose.y_m <= bounds.ymax + slack) {
      order.push_back(n);
    }
  }
  if (order.size() < fewest) {
    throw InputError(context + ": " + std::to_string(order.size()) + " samples inside the box (of " +
                     std::to_string(samples.size()) + "), fewer than the " + std::to_string(fewest) +
                     " control points of the coarsest knot spacing " + GridName(options.candidates[coarsest]));
  }

  // Seeded Fisher–Yates on raw generator output: the same split everywhere.
  std::mt19937_64 rng(options.seed);
  for (std::size_t n = order.size() - 1; n > 0; --n) {
    const std::size_t m = static_cast<std::size_t>(rng() % (static_cast<std::uint64_t>(n) + 1));
    std::swap(order[n], order[m]);
  }
  std::size_t holdout = static_cast<std::size_t>(std::floor(options.holdout_fraction * static_cast<double>(order.size())));
  holdout = std::clamp<std::size_t>(holdout, 1, order.size() - 1);
  const std::size_t all = order.size();

  GlobalFitReport local_report;
  local_report.samples = all;
  std::size_t chosen = options.candidates.size();
  for (std::size_t k = 0; k < options.candidates.size(); ++k) {
    Geometry geometry{bounds, options.candidates[k], layouts[k]};
    const std::vector<double> control = FitControl(geometry, samples, order, holdout, all, options.smoothness);
    GlobalFitReport::Candidate candidate;
    candidate.grid = options.candidates[k];
    candidate.control_points = layouts[k].Count();
    candidate.train_rms = Rms(geometry, control, samples, order, holdout, all);
    candidate.holdout_rms = Rms(geometry, control, samples, order, 0, holdout);
    local_report.candidates.push_back(candidate);
    if (candidate.holdout_rms <= options.tolerance) {
      chosen = k;
      break;
    }
  }
  if (chosen == options.candidates.size()) {
    chosen = 0;
    for (std::size_t k = 1; k < local_report.candidates.size(); ++k) {
      if (local_report.candidates[k].holdout_rms < local_report.candidates[chosen].holdout_rms) chosen = k;
    }
  }

  GlobalSurrogate surrogate;
  surrogate.grid_ = options.candidates[chosen];
  surrogate.bounds_ = bounds;
  surrogate.fingerprint_ = fingerprint;
  surrogate.nx_ = layouts[chosen].nx;
  surrogate.ny_ = layouts[chosen].ny;
  surrogate.ntheta_ = layouts[chosen].nt;
  const Geometry geometry{bounds, surrogate.grid_, layouts[chosen]};
  surrogate.control_ = FitControl(geometry, samples, order, 0, all, options.smoothness);

  local_report.chosen = surrogate.grid_;
  local_report.fit_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = std::move(local_report);
  return surrogate;
}

FieldGradient GlobalSurrogate::Gradient(const Pose& pose) const {
  const Geometry geometry{bounds_, grid_, Layout{nx_, ny_, ntheta_}};
  Stencil s;
  geometry.Locate(pose, &s);
  // Contract over x, then y, then θ, keeping the derivative terms.
  double value = 0.0, gx = 0.0, gy = 0.0, gt = 0.0;
  const std::size_t nx = static_cast<std::size_t>(nx_);
  for (int c = 0; c < 4; ++c) {
    double v_t = 0.0, x_t = 0.0, y_t = 0.0;
    const double* row = control_.data() + ControlIndex(Layout{nx_, ny_, ntheta_}, s.i0, s.j0, s.t[c]);
    for (int b = 0; b < 4; ++b, row += nx) {
      const double a = s.bx[0] * row[0] + s.bx[1] * row[1] + s.bx[2] * row[2] + s.bx[3] * row[3];
      const double ad = s.dx[0] * row[0] + s.dx[1] * row[1] + s.dx[2] * row[2] + s.dx[3] * row[3];
      v_t += s.by[b] * a;
      x_t += s.by[b] * ad;
      y_t += s.dy[b] * a;
    }
    value += s.bt[c] * v_t;
    gx += s.bt[c] * x_t;
    gy += s.bt[c] * y_t;
    gt += s.dt[c] * v_t;
  }
  FieldGradient out;
  out.phi = value;
  out.gradient.d_dx = s.clamped_x ? 0.0 : gx / grid_.spacing_m;
  out.gradient.d_dy = s.clamped_y ? 0.0 : gy / grid_.spacing_m;
  out.gradient.d_dtheta = s.bad_theta ? 0.0 : gt / grid_.spacing_deg;
  out.confidence = (s.clamped_x || s.clamped_y || s.bad_theta) ? Confidence::kOutsideData : Confidence::kHigh;
  out.error_estimate = 0.0;
  return out;
}

FieldValue GlobalSurrogate::Value(const Pose& pose) const {
  const Geometry geometry{bounds_, grid_, Layout{nx_, ny_, ntheta_}};
  Stencil s;
  geometry.Locate(pose, &s);
  double value = 0.0;
  const std::size_t nx = static_cast<std::size_t>(nx_);
  for (int c = 0; c < 4; ++c) {
    double v_t = 0.0;
    const double* row = control_.data() + ControlIndex(Layout{nx_, ny_, ntheta_}, s.i0, s.j0, s.t[c]);
    for (int b = 0; b < 4; ++b, row += nx) {
      v_t += s.by[b] * (s.bx[0] * row[0] + s.bx[1] * row[1] + s.bx[2] * row[2] + s.bx[3] * row[3]);
    }
    value += s.bt[c] * v_t;
  }
  FieldValue out;
  out.phi = value;
  out.cost = FieldCost{};
  out.confidence = (s.clamped_x || s.clamped_y || s.bad_theta) ? Confidence::kOutsideData : Confidence::kHigh;
  return out;
}

void GlobalSurrogate::Save(const std::string& path) const {
  binary::Writer writer(kMagic, kVersion, fingerprint_);
  writer.Put(bounds_.xmin);
  writer.Put(bounds_.ymin);
  writer.Put(bounds_.xmax);
  writer.Put(bounds_.ymax);
  writer.Put(grid_.spacing_m);
  writer.Put(grid_.spacing_deg);
  writer.Put(static_cast<std::uint32_t>(nx_));
  writer.Put(static_cast<std::uint32_t>(ny_));
  writer.Put(static_cast<std::uint32_t>(ntheta_));
  writer.PutDoubles(control_);
  writer.Commit(path);
}

GlobalSurrogate GlobalSurrogate::Load(const std::string& path, std::uint64_t fingerprint) {
  binary::Reader reader(path, kMagic, kVersion, fingerprint, "spline file");
  Bounds bounds;
  bounds.xmin = reader.Get<double>();
  bounds.ymin = reader.Get<double>();
  bounds.xmax = reader.Get<double>();
  bounds.ymax = reader.Get<double>();
  SplineGrid grid;
  grid.spacing_m = reader.Get<double>();
  grid.spacing_deg = reader.Get<double>();
  const auto nx = reader.Get<std::uint32_t>(), ny = reader.Get<std::uint32_t>(), nt = reader.Get<std::uint32_t>();
  if (!std::isfinite(bounds.xmin) || !std::isfinite(bounds.ymin) || !std::isfinite(bounds.xmax) ||
      !std::isfinite(bounds.ymax) || !std::isfinite(grid.spacing_m) || !std::isfinite(grid.spacing_deg)) {
    throw InputError(path + ": non-finite bounds or spacing in the spline file");
  }
  if (!(bounds.xmax > bounds.xmin) || !(bounds.ymax > bounds.ymin) || !(grid.spacing_m > 0.0) ||
      std::max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin) / grid.spacing_m > kMaxIntervals) {
    throw InputError(path + ": invalid bounds or spacing in the spline file");
  }
  const Layout layout = LayoutFor(bounds, grid);
  if (layout.nt < 4 || static_cast<std::uint32_t>(layout.nx) != nx || static_cast<std::uint32_t>(layout.ny) != ny ||
      static_cast<std::uint32_t>(layout.nt) != nt) {
    throw InputError(path + ": the spline file's grid size does not match its bounds and spacing");
  }

  GlobalSurrogate surrogate;
  surrogate.grid_ = grid;
  surrogate.bounds_ = bounds;
  surrogate.fingerprint_ = fingerprint;
  surrogate.nx_ = layout.nx;
  surrogate.ny_ = layout.ny;
  surrogate.ntheta_ = layout.nt;
  surrogate.control_ = reader.GetFiniteDoubles(layout.Count());
  reader.ExpectEnd();
  return surrogate;
}

}  // namespace gf
