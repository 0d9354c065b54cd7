#include "guidefield/sources/global_surrogate.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <thread>

#include "guidefield/core/error.h"
#include "internal/statistics.h"
#include "internal/binary_io.h"
#include "internal/ceres.h"
#include "internal/check.h"
#include "internal/stringprintf.h"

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
// Levels.
//
// Level ℓ has knot spacing coarse / 2^ℓ over the same box, so its knots
// contain those of level ℓ − 1 and knot cell (I, J, K) of level ℓ − 1 splits
// into cells (2I..2I+1, 2J..2J+1, 2K..2K+1) of level ℓ. A level stores only
// its active control values (sorted keys (t·ny + j)·nx + i and values);
// an inactive one is 0. For evaluation each row of control points (fixed
// t, j) keeps the span [begin, end) of i from its first to its last active
// value, zero-filled between, in one pool: a query reads 16 rows of 4
// values per level, as a dense grid would, with one range test per row.

struct Span {
  std::int32_t begin = 0, end = 0;  // i range; empty if begin == end
  std::size_t offset = 0;           // pool index of i = begin
};

struct Level {
  Geometry geometry;
  std::vector<std::uint32_t> keys;  // increasing
  std::vector<double> values;
  std::vector<Span> spans;          // [t · ny + j]
  std::vector<double> pool;

  void Build() {
    const Layout& layout = geometry.layout;
    spans.assign(static_cast<std::size_t>(layout.ny) * static_cast<std::size_t>(layout.nt), Span{});
    pool.clear();
    const std::size_t nx = static_cast<std::size_t>(layout.nx);
    std::size_t k = 0;
    while (k < keys.size()) {
      const std::size_t row = keys[k] / nx;
      std::size_t last = k;
      while (last + 1 < keys.size() && keys[last + 1] / nx == row) ++last;
      Span& span = spans[row];
      span.begin = static_cast<std::int32_t>(keys[k] % nx);
      span.end = static_cast<std::int32_t>(keys[last] % nx) + 1;
      span.offset = pool.size();
      pool.resize(pool.size() + static_cast<std::size_t>(span.end - span.begin), 0.0);
      for (std::size_t m = k; m <= last; ++m) {
        pool[span.offset + keys[m] % nx - static_cast<std::size_t>(span.begin)] = values[m];
      }
      k = last + 1;
    }
  }

  // The 4 control values of row (t, j) at i0 .. i0 + 3 (0 where inactive).
  inline void Row(int t, int j, int i0, double out[4]) const {
    const Span& span = spans[static_cast<std::size_t>(t) * static_cast<std::size_t>(geometry.layout.ny) +
                             static_cast<std::size_t>(j)];
    if (i0 >= span.begin && i0 + 4 <= span.end) {
      const double* p = pool.data() + span.offset + static_cast<std::size_t>(i0 - span.begin);
      out[0] = p[0];
      out[1] = p[1];
      out[2] = p[2];
      out[3] = p[3];
      return;
    }
    for (int a = 0; a < 4; ++a) {
      const int i = i0 + a;
      out[a] = (i >= span.begin && i < span.end)
                   ? pool[span.offset + static_cast<std::size_t>(i - span.begin)]
                   : 0.0;
    }
  }

  // Adds this level's value and gradient (per metre, per degree) at a located pose.
  inline void Accumulate(const Stencil& s, bool gradient, double out[4]) const {
    double value = 0.0, gx = 0.0, gy = 0.0, gt = 0.0;
    for (int c = 0; c < 4; ++c) {
      double v_t = 0.0, x_t = 0.0, y_t = 0.0;
      for (int b = 0; b < 4; ++b) {
        double row[4];
        Row(s.t[c], s.j0 + b, s.i0, row);
        const double a = s.bx[0] * row[0] + s.bx[1] * row[1] + s.bx[2] * row[2] + s.bx[3] * row[3];
        v_t += s.by[b] * a;
        if (gradient) {
          x_t += s.by[b] * (s.dx[0] * row[0] + s.dx[1] * row[1] + s.dx[2] * row[2] + s.dx[3] * row[3]);
          y_t += s.dy[b] * a;
        }
      }
      value += s.bt[c] * v_t;
      if (gradient) {
        gx += s.bt[c] * x_t;
        gy += s.bt[c] * y_t;
        gt += s.dt[c] * v_t;
      }
    }
    out[0] += value;
    if (gradient) {
      out[1] += gx / geometry.grid.spacing_m;
      out[2] += gy / geometry.grid.spacing_m;
      out[3] += gt / geometry.grid.spacing_deg;
    }
  }
};

// The grid of level ℓ.
SplineGrid LevelGridFor(const SplineGrid& coarse, std::size_t level) {
  const double factor = std::ldexp(1.0, -static_cast<int>(level));
  return SplineGrid{coarse.spacing_m * factor, coarse.spacing_deg * factor};
}

// Bytes a level takes in the file: u32 nx ny nt, u64 count, then a u32 key
// and an f64 value per active control value.
std::size_t LevelBytes(std::size_t count) { return 3 * 4 + 8 + count * (4 + 8); }

}  // namespace

struct GlobalSurrogate::Model {
  std::vector<Level> levels;
};

namespace {

// Σ over levels of value and gradient; `flags` from level 0 (every level
// spans the same box, so they agree).
struct Evaluation {
  double v[4] = {0.0, 0.0, 0.0, 0.0};  // value, ∂x, ∂y, ∂θ
  bool clamped_x = false, clamped_y = false, bad_theta = false;
};

inline Evaluation EvaluateLevels(const std::vector<Level>& levels, std::size_t count, const Pose& pose,
                                 bool gradient) {
  Evaluation e;
  for (std::size_t l = 0; l < count; ++l) {
    Stencil s;
    levels[l].geometry.Locate(pose, &s);
    if (l == 0) {
      e.clamped_x = s.clamped_x;
      e.clamped_y = s.clamped_y;
      e.bad_theta = s.bad_theta;
    }
    levels[l].Accumulate(s, gradient, e.v);
  }
  return e;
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

// Samples whose |∇Φ| is under this share of the held-out RMS |∇Φ| are left
// out of the median relative gradient error: in a flat stretch ∇Φ is 0 to
// rounding and |Δ∇Φ| / |∇Φ| would be noise over noise.
constexpr double kNegligibleGradient = 1e-3;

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

// ---------------------------------------------------------------------------
// Fitting.

// A linear residual block: rows × blocks coefficients (row-major) against
// targets, one scalar parameter block per column. Used for the samples of one
// knot cell (value and gradient rows over the cell's active control values;
// grouping the samples that share a support keeps the normal equations'
// block products per cell rather than per sample) and for the smoothness
// terms next to inactive control values.
class LinearCost final : public ceres::CostFunction {
 public:
  LinearCost(int blocks, std::vector<double> coefficients, std::vector<double> targets)
      : blocks_(blocks), coefficients_(std::move(coefficients)), targets_(std::move(targets)) {
    GF_CHECK_EQ(coefficients_.size(), static_cast<std::size_t>(blocks_) * targets_.size());
    set_num_residuals(static_cast<int>(targets_.size()));
    mutable_parameter_block_sizes()->assign(static_cast<std::size_t>(blocks_), 1);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::size_t rows = targets_.size(), blocks = static_cast<std::size_t>(blocks_);
    for (std::size_t r = 0; r < rows; ++r) {
      const double* w = &coefficients_[blocks * r];
      double sum = -targets_[r];
      for (std::size_t k = 0; k < blocks; ++k) sum += w[k] * parameters[k][0];
      residuals[r] = sum;
    }
    if (jacobians) {
      for (std::size_t k = 0; k < blocks; ++k) {
        if (!jacobians[k]) continue;
        for (std::size_t r = 0; r < rows; ++r) jacobians[k][r] = coefficients_[blocks * r + k];
      }
    }
    return true;
  }

 private:
  int blocks_;
  std::vector<double> coefficients_;
  std::vector<double> targets_;
};

// sqrt(smoothness) · (c_a − 2 c_b + c_c), all three active.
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

inline std::uint32_t ControlKey(const Layout& layout, int i, int j, int t) {
  return static_cast<std::uint32_t>(
      (static_cast<std::size_t>(t) * static_cast<std::size_t>(layout.ny) + static_cast<std::size_t>(j)) *
          static_cast<std::size_t>(layout.nx) +
      static_cast<std::size_t>(i));
}

// What a level is fitted to: a sample's value and gradient minus those of
// the levels before it.
struct Target {
  Pose pose;
  double phi = 0.0;
  double gradient[3] = {0.0, 0.0, 0.0};  // per metre, per metre, per degree
  bool has_gradient = false;
};

// Position of `key` in the sorted `keys`, or −1.
inline std::ptrdiff_t Find(const std::vector<std::uint32_t>& keys, std::uint32_t key) {
  const auto it = std::lower_bound(keys.begin(), keys.end(), key);
  return (it != keys.end() && *it == key) ? it - keys.begin() : -1;
}

// Least-squares values of the active control points `keys` of a level for
// `targets` (value rows, and gradient rows weighted by gradient_weight), with
// the second-difference penalty; inactive control values are 0.
std::vector<double> FitLevel(const Geometry& geometry, const std::vector<std::uint32_t>& keys,
                             const std::vector<Target>& targets, double smoothness, double gradient_weight,
                             double start) {
  const Layout& layout = geometry.layout;
  std::vector<double> control(keys.size(), start);
  if (keys.empty()) return control;

  // Each target's cell and basis, grouped by cell.
  struct Located {
    std::uint64_t cell;
    std::size_t target;
  };
  std::vector<Located> located;
  located.reserve(targets.size());
  std::vector<Stencil> stencils(targets.size());
  for (std::size_t n = 0; n < targets.size(); ++n) {
    geometry.Locate(targets[n].pose, &stencils[n]);
    const Stencil& s = stencils[n];
    const std::uint64_t cell = (static_cast<std::uint64_t>(s.t[1]) * static_cast<std::uint64_t>(layout.ny) +
                                static_cast<std::uint64_t>(s.j0)) *
                                   static_cast<std::uint64_t>(layout.nx) +
                               static_cast<std::uint64_t>(s.i0);
    located.push_back({cell, n});
  }
  std::sort(located.begin(), located.end(), [](const Located& a, const Located& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.target < b.target;
  });

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (double& c : control) problem.AddParameterBlock(&c, 1);
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;

  const double wx = gradient_weight / geometry.grid.spacing_m;
  const double wt = gradient_weight * kPoseMetricDegreesPerMetre / geometry.grid.spacing_deg;
  std::size_t begin = 0;
  while (begin < located.size()) {
    std::size_t end = begin + 1;
    while (end < located.size() && located[end].cell == located[begin].cell) ++end;
    // The cell's active control values among its 64 ([t][j][i] order).
    const Stencil& first = stencils[located[begin].target];
    int columns[64];
    std::vector<double*> blocks;
    for (int c = 0, k = 0; c < 4; ++c) {
      for (int b = 0; b < 4; ++b) {
        for (int a = 0; a < 4; ++a, ++k) {
          const std::ptrdiff_t at = Find(keys, ControlKey(layout, first.i0 + a, first.j0 + b, first.t[c]));
          columns[k] = at < 0 ? -1 : static_cast<int>(blocks.size());
          if (at >= 0) blocks.push_back(&control[static_cast<std::size_t>(at)]);
        }
      }
    }
    if (!blocks.empty()) {
      const std::size_t width = blocks.size();
      std::vector<double> coefficients, rhs;
      for (std::size_t n = begin; n < end; ++n) {
        const Target& target = targets[located[n].target];
        const Stencil& s = stencils[located[n].target];
        const int rows = (target.has_gradient && gradient_weight > 0.0) ? 4 : 1;
        const std::size_t at = coefficients.size();
        coefficients.resize(at + static_cast<std::size_t>(rows) * width, 0.0);
        double* row = &coefficients[at];
        for (int c = 0, k = 0; c < 4; ++c) {
          for (int b = 0; b < 4; ++b) {
            for (int a = 0; a < 4; ++a, ++k) {
              if (columns[k] < 0) continue;
              const std::size_t col = static_cast<std::size_t>(columns[k]);
              row[col] = s.bt[c] * s.by[b] * s.bx[a];
              if (rows == 4) {
                row[width + col] = wx * s.bt[c] * s.by[b] * s.dx[a];
                row[2 * width + col] = wx * s.bt[c] * s.dy[b] * s.bx[a];
                row[3 * width + col] = wt * s.dt[c] * s.by[b] * s.bx[a];
              }
            }
          }
        }
        rhs.push_back(target.phi);
        if (rows == 4) {
          rhs.push_back(gradient_weight * target.gradient[0]);
          rhs.push_back(gradient_weight * target.gradient[1]);
          rhs.push_back(gradient_weight * kPoseMetricDegreesPerMetre * target.gradient[2]);
        }
      }
      costs.push_back(std::make_unique<LinearCost>(static_cast<int>(width), std::move(coefficients), std::move(rhs)));
      problem.AddResidualBlock(costs.back().get(), nullptr, blocks);
    }
    begin = end;
  }
  located.clear();
  located.shrink_to_fit();
  stencils.clear();
  stencils.shrink_to_fit();

  // Second differences along x and y (clamped: only interior centres) and θ
  // (periodic), centred on each active control value; a neighbour that is
  // inactive is the constant 0.
  const double weight = std::sqrt(smoothness);
  SecondDifferenceCost smooth(weight);
  const auto difference = [&](std::size_t centre, int ia, int ja, int ta, int ib, int jb, int tb) {
    const std::ptrdiff_t a = Find(keys, ControlKey(layout, ia, ja, ta));
    const std::ptrdiff_t b = Find(keys, ControlKey(layout, ib, jb, tb));
    if (a >= 0 && b >= 0) {
      problem.AddResidualBlock(&smooth, nullptr, &control[static_cast<std::size_t>(a)], &control[centre],
                               &control[static_cast<std::size_t>(b)]);
      return;
    }
    std::vector<double*> blocks{&control[centre]};
    std::vector<double> coefficients{-2.0 * weight};
    for (std::ptrdiff_t side : {a, b}) {
      if (side < 0) continue;
      blocks.push_back(&control[static_cast<std::size_t>(side)]);
      coefficients.push_back(weight);
    }
    costs.push_back(std::make_unique<LinearCost>(static_cast<int>(blocks.size()), std::move(coefficients),
                                                 std::vector<double>{0.0}));
    problem.AddResidualBlock(costs.back().get(), nullptr, blocks);
  };
  const std::size_t nx = static_cast<std::size_t>(layout.nx), ny = static_cast<std::size_t>(layout.ny);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const int i = static_cast<int>(keys[k] % nx);
    const int j = static_cast<int>((keys[k] / nx) % ny);
    const int t = static_cast<int>(keys[k] / (nx * ny));
    if (i > 0 && i + 1 < layout.nx) difference(k, i - 1, j, t, i + 1, j, t);
    if (j > 0 && j + 1 < layout.ny) difference(k, i, j - 1, t, i, j + 1, t);
    const int tm = (t == 0) ? layout.nt - 1 : t - 1;
    const int tp = (t + 1 == layout.nt) ? 0 : t + 1;
    difference(k, i, j, tm, i, j, tp);
  }

  ceres::SparseLinearAlgebraLibraryType library;
  const bool can_factor = SparseCholeskyAvailable(&library);
  const bool direct = can_factor && keys.size() <= kDirectMaxControl;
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

// The norm over (x, y, θ) with θ per degree scaled by the pose metric.
inline double MetricNorm(double gx, double gy, double gt) {
  const double t = gt * kPoseMetricDegreesPerMetre;
  return std::sqrt(gx * gx + gy * gy + t * t);
}


// Errors of the model through `count` levels on samples[order[first..last)].
struct Errors {
  double rms = 0.0;
  double gradient_median = std::numeric_limits<double>::quiet_NaN();
};

// The relative gradient error counts samples whose |∇Φ| exceeds
// `gradient_floor` (where ∇Φ vanishes a relative error means nothing).
Errors Measure(const std::vector<Level>& levels, std::size_t count, const std::vector<CachedSample>& samples,
               const std::vector<std::size_t>& order, std::size_t first, std::size_t last, double gradient_floor) {
  Errors errors;
  if (last <= first) return errors;
  double sum = 0.0;
  std::vector<double> relative;
  for (std::size_t n = first; n < last; ++n) {
    const CachedSample& sample = samples[order[n]];
    const Evaluation e = EvaluateLevels(levels, count, sample.pose, sample.has_gradient);
    sum += (e.v[0] - sample.phi) * (e.v[0] - sample.phi);
    if (sample.has_gradient) {
      const double norm = MetricNorm(sample.gradient.d_dx, sample.gradient.d_dy, sample.gradient.d_dtheta);
      if (norm > gradient_floor) {
        relative.push_back(MetricNorm(e.v[1] - sample.gradient.d_dx, e.v[2] - sample.gradient.d_dy,
                                      e.v[3] - sample.gradient.d_dtheta) /
                           norm);
      }
    }
  }
  errors.rms = std::sqrt(sum / static_cast<double>(last - first));
  errors.gradient_median = stats::Median(std::move(relative), std::numeric_limits<double>::quiet_NaN());
  return errors;
}

// What level `count` is fitted to on samples[order[first..last)]: the
// samples minus the levels before it.
std::vector<Target> Targets(const std::vector<Level>& levels, std::size_t count,
                            const std::vector<CachedSample>& samples, const std::vector<std::size_t>& order,
                            std::size_t first, std::size_t last) {
  std::vector<Target> targets;
  targets.reserve(last - first);
  for (std::size_t n = first; n < last; ++n) {
    const CachedSample& sample = samples[order[n]];
    const Evaluation e = EvaluateLevels(levels, count, sample.pose, sample.has_gradient);
    Target target;
    target.pose = sample.pose;
    target.phi = sample.phi - e.v[0];
    target.has_gradient = sample.has_gradient;
    if (sample.has_gradient) {
      target.gradient[0] = sample.gradient.d_dx - e.v[1];
      target.gradient[1] = sample.gradient.d_dy - e.v[2];
      target.gradient[2] = sample.gradient.d_dtheta - e.v[3];
    }
    targets.push_back(target);
  }
  return targets;
}

// The knot cells of level `count − 1` (the last fitted) whose held-out
// samples (samples[order[first..last)]) are over tolerance, as cell keys
// (K · cy + J) · cx + I with cx, cy the level's interval counts.
std::vector<std::uint64_t> CellsOverTolerance(const std::vector<Level>& levels, std::size_t count,
                                              const std::vector<CachedSample>& samples,
                                              const std::vector<std::size_t>& order, std::size_t first,
                                              std::size_t last, double tolerance, double gradient_threshold) {
  const Geometry& geometry = levels[count - 1].geometry;
  const std::uint64_t cx = static_cast<std::uint64_t>(geometry.layout.nx - 3);
  const std::uint64_t cy = static_cast<std::uint64_t>(geometry.layout.ny - 3);
  struct Sums {
    double value = 0.0, gradient = 0.0;
    std::size_t values = 0, gradients = 0;
  };
  std::vector<std::pair<std::uint64_t, std::array<double, 2>>> entries;
  for (std::size_t n = first; n < last; ++n) {
    const CachedSample& sample = samples[order[n]];
    const Evaluation e = EvaluateLevels(levels, count, sample.pose, sample.has_gradient);
    Stencil s;
    geometry.Locate(sample.pose, &s);
    const std::uint64_t cell = (static_cast<std::uint64_t>(s.t[1]) * cy + static_cast<std::uint64_t>(s.j0)) * cx +
                               static_cast<std::uint64_t>(s.i0);
    const double ev = e.v[0] - sample.phi;
    const double eg = sample.has_gradient ? MetricNorm(e.v[1] - sample.gradient.d_dx, e.v[2] - sample.gradient.d_dy,
                                                       e.v[3] - sample.gradient.d_dtheta)
                                          : -1.0;  // none
    entries.push_back({cell, {ev * ev, eg}});
  }
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::uint64_t> over;
  std::size_t begin = 0;
  while (begin < entries.size()) {
    std::size_t end = begin;
    Sums sums;
    while (end < entries.size() && entries[end].first == entries[begin].first) {
      sums.value += entries[end].second[0];
      ++sums.values;
      if (entries[end].second[1] >= 0.0) {
        sums.gradient += entries[end].second[1] * entries[end].second[1];
        ++sums.gradients;
      }
      ++end;
    }
    const bool value_over = std::sqrt(sums.value / static_cast<double>(sums.values)) > tolerance;
    const bool gradient_over =
        sums.gradients > 0 && std::sqrt(sums.gradient / static_cast<double>(sums.gradients)) > gradient_threshold;
    if (value_over || gradient_over) over.push_back(entries[begin].first);
    begin = end;
  }
  return over;
}

// The control points of level `geometry` that shape the children of the
// given cells of the level before (cell keys as CellsOverTolerance gives),
// sorted; `child_cells` counts those children.
std::vector<std::uint32_t> ActivateChildren(const Geometry& parent, const Geometry& geometry,
                                            const std::vector<std::uint64_t>& cells, std::size_t* child_cells) {
  const std::uint64_t pcx = static_cast<std::uint64_t>(parent.layout.nx - 3);
  const std::uint64_t pcy = static_cast<std::uint64_t>(parent.layout.ny - 3);
  const Layout& layout = geometry.layout;
  const int cx = layout.nx - 3, cy = layout.ny - 3, nt = layout.nt;
  std::vector<std::uint64_t> children;
  std::vector<std::uint32_t> keys;
  for (std::uint64_t cell : cells) {
    const int pi = static_cast<int>(cell % pcx);
    const int pj = static_cast<int>((cell / pcx) % pcy);
    const int pk = static_cast<int>(cell / (pcx * pcy));
    for (int dk = 0; dk < 2; ++dk) {
      for (int dj = 0; dj < 2; ++dj) {
        for (int di = 0; di < 2; ++di) {
          const int i0 = 2 * pi + di, j0 = 2 * pj + dj, k = 2 * pk + dk;
          if (i0 >= cx || j0 >= cy || k >= nt) continue;  // the box ends inside the parent cell
          children.push_back((static_cast<std::uint64_t>(k) * static_cast<std::uint64_t>(cy) +
                              static_cast<std::uint64_t>(j0)) *
                                 static_cast<std::uint64_t>(cx) +
                             static_cast<std::uint64_t>(i0));
          for (int c = -1; c <= 2; ++c) {
            const int t = (k + c + nt) % nt;
            for (int b = 0; b < 4; ++b) {
              for (int a = 0; a < 4; ++a) keys.push_back(ControlKey(layout, i0 + a, j0 + b, t));
            }
          }
        }
      }
    }
  }
  std::sort(children.begin(), children.end());
  *child_cells = static_cast<std::size_t>(std::unique(children.begin(), children.end()) - children.begin());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

std::string GridName(const SplineGrid& grid) {
  return StringPrintf("%g m / %g deg", grid.spacing_m, grid.spacing_deg);
}

void CheckBounds(const Bounds& b, const std::string& context) {
  if (!std::isfinite(b.xmin) || !std::isfinite(b.xmax) || !std::isfinite(b.ymin) || !std::isfinite(b.ymax) ||
      !(b.xmax > b.xmin) || !(b.ymax > b.ymin)) {
    throw InputError(context + StringPrintf(": bounds [%g, %g, %g, %g] must be finite with xmax > xmin and ymax > ymin",
                                            b.xmin, b.ymin, b.xmax, b.ymax));
  }
}

// ---------------------------------------------------------------------------
// File format: a binary container (internal/binary_io.h) with magic
// "GFSPLINE" and version 2 around: f64 xmin ymin xmax ymax, f64 coarse
// spacing_m spacing_deg, u32 levels, then per level ℓ (spacing coarse / 2^ℓ):
// u32 nx ny ntheta, u64 count, u32 keys[count] (increasing, each
// (t·ny + j)·nx + i < nx·ny·ntheta), f64 values[count]. Version 1 (one dense
// level) is refused: the store refits.

constexpr char kMagic[8] = {'G', 'F', 'S', 'P', 'L', 'I', 'N', 'E'};
constexpr std::uint32_t kVersion = 2;
constexpr int kMaxLevels = 8;
constexpr std::size_t kHeaderBytes = 8 + 4 + 8 + 6 * 8 + 4 + 8;  // container + payload header + checksum

}  // namespace

void CubicBSplineBasis(double t, double weights[4], double derivatives[4]) { Basis(t, weights, derivatives); }

void GlobalSurrogateOptions::Validate(const std::string& context) const {
  if (!std::isfinite(smoothness) || !(smoothness > 0.0)) {
    throw InputError(context + ": smoothness must be finite and > 0, got " + std::to_string(smoothness));
  }
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    throw InputError(context + ": tolerance must be finite and >= 0, got " + std::to_string(tolerance));
  }
  if (std::isnan(gradient_tolerance) || gradient_tolerance < 0.0) {
    throw InputError(context + ": gradient_tolerance must be >= 0 (infinity: gradients never refine), got " +
                     std::to_string(gradient_tolerance));
  }
  if (!std::isfinite(gradient_weight) || gradient_weight < 0.0) {
    throw InputError(context + ": gradient_weight must be finite and >= 0 metres, got " +
                     std::to_string(gradient_weight));
  }
  if (!std::isfinite(holdout_fraction) || !(holdout_fraction > 0.0) || !(holdout_fraction < 1.0)) {
    throw InputError(context + ": holdout_fraction must lie in (0, 1), got " + std::to_string(holdout_fraction));
  }
  if (max_levels < 1 || max_levels > kMaxLevels) {
    throw InputError(context + ": max_levels must lie in [1, " + std::to_string(kMaxLevels) + "], got " +
                     std::to_string(max_levels));
  }
  const std::string where = context + ": coarse: ";
  if (!std::isfinite(coarse.spacing_m) || !(coarse.spacing_m > 0.0)) {
    throw InputError(where + "spacing_m must be finite and > 0, got " + std::to_string(coarse.spacing_m));
  }
  if (!std::isfinite(coarse.spacing_deg) || !(coarse.spacing_deg > 0.0)) {
    throw InputError(where + "spacing_deg must be finite and > 0, got " + std::to_string(coarse.spacing_deg));
  }
  const int nt = ThetaCount(coarse.spacing_deg);
  if (nt == 0) {
    throw InputError(where + "360 / spacing_deg = 360 / " + std::to_string(coarse.spacing_deg) + " is not an integer");
  }
  if (nt < 4) {
    throw InputError(where + "spacing_deg " + std::to_string(coarse.spacing_deg) +
                     " is too coarse: 360 / spacing_deg must be at least 4");
  }
}

GlobalSurrogate GlobalSurrogate::Fit(const std::vector<CachedSample>& samples, const Bounds& bounds,
                                     const GlobalSurrogateOptions& options, std::uint64_t fingerprint,
                                     GlobalFitReport* report) {
  const auto start = std::chrono::steady_clock::now();
  const std::string context = "global surrogate";
  options.Validate(context + " options");
  CheckBounds(bounds, context);

  // Every level's layout; the finest must stay within the size guards.
  const std::size_t max_levels = static_cast<std::size_t>(options.max_levels);
  std::vector<Geometry> geometries;
  for (std::size_t l = 0; l < max_levels; ++l) {
    const SplineGrid grid = LevelGridFor(options.coarse, l);
    const double span = std::max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin);
    if (span / grid.spacing_m > kMaxIntervals) {
      throw InputError(context + ": knot spacing " + GridName(grid) + " of level " + std::to_string(l) +
                       " is far too fine for the box");
    }
    geometries.push_back(Geometry{bounds, grid, LayoutFor(bounds, grid)});
    if (geometries.back().layout.Count() > kMaxControl) {
      throw InputError(context + ": knot spacing " + GridName(grid) + " of level " + std::to_string(l) +
                       " needs too many control points");
    }
  }

  // The samples inside the box (a hair of slack for rounding at the edge).
  const double slack = 1e-9 * std::max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin);
  std::vector<std::size_t> order;
  order.reserve(samples.size());
  std::size_t equations = 0, with_gradient = 0;
  for (std::size_t n = 0; n < samples.size(); ++n) {
    const CachedSample& s = samples[n];
    if (!std::isfinite(s.pose.x_m) || !std::isfinite(s.pose.y_m) || !std::isfinite(s.pose.theta_deg) ||
        !std::isfinite(s.phi) ||
        (s.has_gradient && !(std::isfinite(s.gradient.d_dx) && std::isfinite(s.gradient.d_dy) &&
                             std::isfinite(s.gradient.d_dtheta)))) {
      throw InputError(context + ": sample " + std::to_string(n) + " is not finite");
    }
    if (s.pose.x_m >= bounds.xmin - slack && s.pose.x_m <= bounds.xmax + slack &&
        s.pose.y_m >= bounds.ymin - slack && s.pose.y_m <= bounds.ymax + slack) {
      order.push_back(n);
      const bool gradient = s.has_gradient && options.gradient_weight > 0.0;
      equations += gradient ? 4 : 1;
      with_gradient += s.has_gradient ? 1 : 0;
    }
  }
  const std::size_t fewest = geometries[0].layout.Count();
  if (equations < fewest || order.size() < 2) {
    throw InputError(context + ": " + std::to_string(order.size()) + " samples inside the box (of " +
                     std::to_string(samples.size()) + ") give " + std::to_string(equations) +
                     " equations, fewer than the " + std::to_string(fewest) +
                     " control points of the coarse knot spacing " + GridName(options.coarse));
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

  // The gradient threshold of the refinement (see GlobalSurrogateOptions).
  double gradient_sum = 0.0;
  std::size_t gradient_count = 0;
  for (std::size_t n = 0; n < holdout; ++n) {
    const CachedSample& s = samples[order[n]];
    if (!s.has_gradient) continue;
    const double norm = MetricNorm(s.gradient.d_dx, s.gradient.d_dy, s.gradient.d_dtheta);
    gradient_sum += norm * norm;
    ++gradient_count;
  }
  const double gradient_rms = gradient_count > 0 ? std::sqrt(gradient_sum / static_cast<double>(gradient_count)) : 0.0;
  const double gradient_threshold =
      std::max(options.gradient_tolerance * gradient_rms, options.tolerance / options.coarse.spacing_m);
  const double gradient_floor = kNegligibleGradient * gradient_rms;

  double mean = 0.0;
  for (std::size_t n = holdout; n < all; ++n) mean += samples[order[n]].phi;
  mean /= static_cast<double>(all - holdout);

  // Levels on the training split, each refining the cells of the one before
  // whose held-out error is over tolerance, until none is or max_levels.
  GlobalFitReport local_report;
  local_report.samples = all;
  local_report.samples_with_gradient = with_gradient;
  std::vector<Level> levels;
  std::vector<std::vector<std::uint32_t>> active;
  for (std::size_t l = 0; l < max_levels; ++l) {
    GlobalFitReport::Level entry;
    entry.grid = geometries[l].grid;
    std::vector<std::uint32_t> keys;
    if (l == 0) {
      keys.resize(geometries[0].layout.Count());
      for (std::size_t k = 0; k < keys.size(); ++k) keys[k] = static_cast<std::uint32_t>(k);
      entry.active_cells = static_cast<std::size_t>(geometries[0].layout.nx - 3) *
                           static_cast<std::size_t>(geometries[0].layout.ny - 3) *
                           static_cast<std::size_t>(geometries[0].layout.nt);
    } else {
      const std::vector<std::uint64_t> over = CellsOverTolerance(levels, l, samples, order, 0, holdout,
                                                                 options.tolerance, gradient_threshold);
      if (over.empty()) break;
      entry.refined_cells = over.size();
      keys = ActivateChildren(geometries[l - 1], geometries[l], over, &entry.active_cells);
    }
    Level level;
    level.geometry = geometries[l];
    level.values = FitLevel(geometries[l], keys, Targets(levels, l, samples, order, holdout, all),
                            options.smoothness, options.gradient_weight, l == 0 ? mean : 0.0);
    level.keys = keys;
    level.Build();
    levels.push_back(std::move(level));
    active.push_back(std::move(keys));
    const Errors train = Measure(levels, levels.size(), samples, order, holdout, all, gradient_floor);
    const Errors held = Measure(levels, levels.size(), samples, order, 0, holdout, gradient_floor);
    entry.control_values = active.back().size();
    entry.bytes = LevelBytes(entry.control_values);
    entry.train_rms = train.rms;
    entry.holdout_rms = held.rms;
    entry.holdout_gradient_error = held.gradient_median;
    local_report.levels.push_back(entry);
  }

  // The returned model: the same levels and active control points, refitted
  // level by level to all samples.
  auto model = std::make_shared<Model>();
  for (std::size_t l = 0; l < active.size(); ++l) {
    Level level;
    level.geometry = geometries[l];
    level.values = FitLevel(geometries[l], active[l], Targets(model->levels, l, samples, order, 0, all),
                            options.smoothness, options.gradient_weight, l == 0 ? mean : 0.0);
    level.keys = std::move(active[l]);
    level.Build();
    model->levels.push_back(std::move(level));
  }

  GlobalSurrogate surrogate;
  surrogate.bounds_ = bounds;
  surrogate.fingerprint_ = fingerprint;
  surrogate.model_ = std::move(model);

  local_report.control_values = surrogate.ControlValues();
  local_report.bytes = kHeaderBytes;
  for (const GlobalFitReport::Level& entry : local_report.levels) local_report.bytes += entry.bytes;
  local_report.holdout_rms = local_report.levels.back().holdout_rms;
  local_report.holdout_gradient_error = local_report.levels.back().holdout_gradient_error;
  local_report.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = std::move(local_report);
  return surrogate;
}

FieldGradient GlobalSurrogate::Gradient(const Pose& pose) const {
  const std::vector<Level>& levels = model_->levels;
  const Evaluation e = EvaluateLevels(levels, levels.size(), pose, true);
  FieldGradient out;
  out.phi = e.v[0];
  out.gradient.d_dx = e.clamped_x ? 0.0 : e.v[1];
  out.gradient.d_dy = e.clamped_y ? 0.0 : e.v[2];
  out.gradient.d_dtheta = e.bad_theta ? 0.0 : e.v[3];
  out.confidence = (e.clamped_x || e.clamped_y || e.bad_theta) ? Confidence::kOutsideData : Confidence::kHigh;
  out.error_estimate = 0.0;
  return out;
}

FieldValue GlobalSurrogate::Value(const Pose& pose) const {
  const std::vector<Level>& levels = model_->levels;
  const Evaluation e = EvaluateLevels(levels, levels.size(), pose, false);
  FieldValue out;
  out.phi = e.v[0];
  out.cost = FieldCost{};
  out.confidence = (e.clamped_x || e.clamped_y || e.bad_theta) ? Confidence::kOutsideData : Confidence::kHigh;
  return out;
}

std::size_t GlobalSurrogate::LevelCount() const { return model_->levels.size(); }

SplineGrid GlobalSurrogate::LevelGrid(std::size_t level) const {
  GF_CHECK_LT(level, model_->levels.size());
  return model_->levels[level].geometry.grid;
}

std::size_t GlobalSurrogate::ControlValues(std::size_t level) const {
  GF_CHECK_LT(level, model_->levels.size());
  return model_->levels[level].keys.size();
}

std::size_t GlobalSurrogate::ControlValues() const {
  std::size_t count = 0;
  for (const Level& level : model_->levels) count += level.keys.size();
  return count;
}

std::vector<Pose> GlobalSurrogate::ActiveControlPoses(std::size_t level) const {
  GF_CHECK_LT(level, model_->levels.size());
  const Level& l = model_->levels[level];
  const std::size_t nx = static_cast<std::size_t>(l.geometry.layout.nx);
  const std::size_t ny = static_cast<std::size_t>(l.geometry.layout.ny);
  std::vector<Pose> poses;
  poses.reserve(l.keys.size());
  for (std::uint32_t key : l.keys) {
    // Control point i peaks at u = i − 1 (x), t at θ = t · spacing_deg.
    const double i = static_cast<double>(key % nx), j = static_cast<double>((key / nx) % ny);
    const double t = static_cast<double>(key / (nx * ny));
    poses.push_back(Pose{bounds_.xmin + (i - 1.0) * l.geometry.grid.spacing_m,
                         bounds_.ymin + (j - 1.0) * l.geometry.grid.spacing_m, t * l.geometry.grid.spacing_deg});
  }
  return poses;
}

void GlobalSurrogate::Save(const std::string& path) const {
  binary::Writer writer(kMagic, kVersion, fingerprint_);
  writer.Put(bounds_.xmin);
  writer.Put(bounds_.ymin);
  writer.Put(bounds_.xmax);
  writer.Put(bounds_.ymax);
  const SplineGrid& coarse = model_->levels.front().geometry.grid;
  writer.Put(coarse.spacing_m);
  writer.Put(coarse.spacing_deg);
  writer.Put(static_cast<std::uint32_t>(model_->levels.size()));
  for (const Level& level : model_->levels) {
    writer.Put(static_cast<std::uint32_t>(level.geometry.layout.nx));
    writer.Put(static_cast<std::uint32_t>(level.geometry.layout.ny));
    writer.Put(static_cast<std::uint32_t>(level.geometry.layout.nt));
    writer.Put(static_cast<std::uint64_t>(level.keys.size()));
    for (std::uint32_t key : level.keys) writer.Put(key);
    writer.PutDoubles(level.values);
  }
  writer.Commit(path);
}

GlobalSurrogate GlobalSurrogate::Load(const std::string& path, std::uint64_t fingerprint) {
  binary::Reader reader(path, kMagic, kVersion, fingerprint, "spline file");
  Bounds bounds;
  bounds.xmin = reader.Get<double>();
  bounds.ymin = reader.Get<double>();
  bounds.xmax = reader.Get<double>();
  bounds.ymax = reader.Get<double>();
  SplineGrid coarse;
  coarse.spacing_m = reader.Get<double>();
  coarse.spacing_deg = reader.Get<double>();
  const auto count = reader.Get<std::uint32_t>();
  if (!std::isfinite(bounds.xmin) || !std::isfinite(bounds.ymin) || !std::isfinite(bounds.xmax) ||
      !std::isfinite(bounds.ymax) || !std::isfinite(coarse.spacing_m) || !std::isfinite(coarse.spacing_deg)) {
    throw InputError(path + ": non-finite bounds or spacing in the spline file");
  }
  if (count < 1 || count > static_cast<std::uint32_t>(kMaxLevels)) {
    throw InputError(path + ": invalid level count " + std::to_string(count) + " in the spline file");
  }
  auto model = std::make_shared<Model>();
  for (std::uint32_t l = 0; l < count; ++l) {
    const SplineGrid grid = LevelGridFor(coarse, l);
    if (!(bounds.xmax > bounds.xmin) || !(bounds.ymax > bounds.ymin) || !(grid.spacing_m > 0.0) ||
        std::max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin) / grid.spacing_m > kMaxIntervals) {
      throw InputError(path + ": invalid bounds or spacing in the spline file");
    }
    const Layout layout = LayoutFor(bounds, grid);
    const auto nx = reader.Get<std::uint32_t>(), ny = reader.Get<std::uint32_t>(),
               nt = reader.Get<std::uint32_t>();
    if (layout.nt < 4 || static_cast<std::uint32_t>(layout.nx) != nx ||
        static_cast<std::uint32_t>(layout.ny) != ny || static_cast<std::uint32_t>(layout.nt) != nt ||
        layout.Count() > kMaxControl) {
      throw InputError(path + ": the spline file's grid size of level " + std::to_string(l) +
                       " does not match its bounds and spacing");
    }
    const auto values = reader.Get<std::uint64_t>();
    // Checked before anything is allocated.
    if (values > layout.Count() || values > reader.Remaining() / 12) {
      throw InputError(path + ": corrupt spline file (" + std::to_string(values) + " control values announced)");
    }
    Level level;
    level.geometry = Geometry{bounds, grid, layout};
    level.keys.resize(static_cast<std::size_t>(values));
    for (std::size_t k = 0; k < level.keys.size(); ++k) {
      level.keys[k] = reader.Get<std::uint32_t>();
      if (level.keys[k] >= layout.Count() || (k > 0 && level.keys[k] <= level.keys[k - 1])) {
        throw InputError(path + ": corrupt spline file (control keys of level " + std::to_string(l) +
                         " out of range or order)");
      }
    }
    level.values = reader.GetFiniteDoubles(level.keys.size());
    level.Build();
    model->levels.push_back(std::move(level));
  }
  reader.ExpectEnd();

  GlobalSurrogate surrogate;
  surrogate.bounds_ = bounds;
  surrogate.fingerprint_ = fingerprint;
  surrogate.model_ = std::move(model);
  return surrogate;
}

double GlobalCoarseSpacingFor(const Bounds& bounds, std::size_t samples, double spacing_deg) {
  const double headings = 360.0 / spacing_deg;
  const double width = bounds.xmax - bounds.xmin, depth = bounds.ymax - bounds.ymin;
  // A cubic B-spline level has (extent / spacing + 3) knots a side (and
  // `headings` in θ): grow the spacing until they are at most `samples`.
  double spacing = 0.6;
  const auto controls = [&](double s) {
    return (std::ceil(width / s - 1e-9) + 3.0) * (std::ceil(depth / s - 1e-9) + 3.0) * headings;
  };
  while (controls(spacing) > static_cast<double>(std::max<std::size_t>(samples, 1)) && spacing < 1e6) spacing += 0.1;
  return spacing;
}

}  // namespace gf
