#include "guidefield/sources/grid.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "internal/binary_io.h"
#include "internal/check.h"
#include "internal/progress_reporter.h"

namespace gf {
namespace {
constexpr char kGridMagic[8] = {'G', 'F', 'G', 'R', 'I', 'D', '\0', '\0'};
constexpr std::uint32_t kGridVersion = 1;

// Position of `value` on a grid axis: the cell's lower node and the
// fraction within it, clamped to the axis. Returns false if it was clamped.
bool Locate(double value, double origin, double spacing, int nodes, int* lower, double* fraction) {
  const double u = (value - origin) / spacing;
  const double clamped = std::clamp(u, 0.0, static_cast<double>(nodes - 1));
  *lower = std::min(static_cast<int>(std::floor(clamped)), nodes - 2);
  *fraction = clamped - *lower;
  return clamped == u;
}
}  // namespace

void GridOptions::Validate(const std::string& context) const {
  if (columns < 2 || rows < 2 || columns > 4096 || rows > 4096) {
    throw InputError(context + ": grid columns and rows must be in [2, 4096]");
  }
  if (headings < 2 || headings > 3600) throw InputError(context + ": grid headings must be in [2, 3600]");
  if (!(std::isfinite(spacing_m) && spacing_m > 0.0)) throw InputError(context + ": grid spacing must be positive");
}

SampledGrid::SampledGrid(const FieldSource& values, const Bounds& bounds, const GridOptions& options,
                         std::uint64_t fingerprint)
    : options_(options), fingerprint_(fingerprint) {
  options_.Validate("grid");
  x0_ = 0.5 * (bounds.xmin + bounds.xmax) - 0.5 * (options_.columns - 1) * options_.spacing_m;
  y0_ = 0.5 * (bounds.ymin + bounds.ymax) - 0.5 * (options_.rows - 1) * options_.spacing_m;
  const std::size_t nodes = static_cast<std::size_t>(options_.columns) * options_.rows * options_.headings;
  values_.assign(nodes, 0.0);
  ProgressReporter progress(options_.progress, "sampled grid", nodes);
  tbb::parallel_for(std::size_t(0), nodes, [&](std::size_t n) {
    const int i = static_cast<int>(n % options_.columns);
    const int j = static_cast<int>((n / options_.columns) % options_.rows);
    const int h = static_cast<int>(n / (static_cast<std::size_t>(options_.columns) * options_.rows));
    values_[n] = values.Value({NodeX(i), NodeY(j), HeadingDeg(h)}).phi;
    progress.Advance();
  });
  progress.Finish();
}

double SampledGrid::Node(int i, int j, int h) const {
  GF_CHECK(i >= 0 && i < options_.columns && j >= 0 && j < options_.rows && h >= 0 && h < options_.headings);
  return values_[(static_cast<std::size_t>(h) * options_.rows + j) * options_.columns + i];
}

FieldGradient SampledGrid::Gradient(const Pose& pose) const {
  int i, j;
  double fx, fy;
  const bool inside_x = Locate(pose.x_m, x0_, options_.spacing_m, options_.columns, &i, &fx);
  const bool inside_y = Locate(pose.y_m, y0_, options_.spacing_m, options_.rows, &j, &fy);
  const double heading_step = 360.0 / options_.headings;
  const double t = WrapDegrees(pose.theta_deg) / heading_step;
  const int h0 = static_cast<int>(std::floor(t)) % options_.headings;
  const int h1 = (h0 + 1) % options_.headings;  // θ is periodic
  const double ft = t - std::floor(t);
  // The eight corners c[dh][dj][di].
  double c[2][2][2];
  for (int dh = 0; dh < 2; ++dh) {
    for (int dj = 0; dj < 2; ++dj) {
      for (int di = 0; di < 2; ++di) c[dh][dj][di] = Node(i + di, j + dj, dh ? h1 : h0);
    }
  }
  auto lerp = [](double a, double b, double f) { return a + (b - a) * f; };
  double along_x[2][2];  // interpolated along x at each (dh, dj)
  for (int dh = 0; dh < 2; ++dh) {
    for (int dj = 0; dj < 2; ++dj) along_x[dh][dj] = lerp(c[dh][dj][0], c[dh][dj][1], fx);
  }
  const double at_h0 = lerp(along_x[0][0], along_x[0][1], fy), at_h1 = lerp(along_x[1][0], along_x[1][1], fy);
  FieldGradient result;
  result.phi = lerp(at_h0, at_h1, ft);
  // Exact derivatives of the trilinear interpolant.
  double d_dx = 0.0, d_dy = 0.0;
  for (int dh = 0; dh < 2; ++dh) {
    const double wh = dh ? ft : 1.0 - ft;
    d_dx += wh * lerp(c[dh][0][1] - c[dh][0][0], c[dh][1][1] - c[dh][1][0], fy);
    d_dy += wh * (along_x[dh][1] - along_x[dh][0]);
  }
  result.gradient.d_dx = inside_x ? d_dx / options_.spacing_m : 0.0;
  result.gradient.d_dy = inside_y ? d_dy / options_.spacing_m : 0.0;
  result.gradient.d_dtheta = (at_h1 - at_h0) / heading_step;
  result.confidence = inside_x && inside_y ? Confidence::kHigh : Confidence::kOutsideData;
  return result;
}

FieldValue SampledGrid::Value(const Pose& pose) const {
  const FieldGradient g = Gradient(pose);
  FieldValue value;
  value.phi = g.phi;
  value.confidence = g.confidence;
  return value;
}

void SampledGrid::Save(const std::string& path) const {
  binary::Writer writer(kGridMagic, kGridVersion, fingerprint_);
  writer.Put<std::int32_t>(options_.columns);
  writer.Put<std::int32_t>(options_.rows);
  writer.Put<std::int32_t>(options_.headings);
  writer.Put(options_.spacing_m);
  writer.Put(x0_);
  writer.Put(y0_);
  writer.PutDoubles(values_);
  writer.Commit(path);
}

SampledGrid SampledGrid::Load(const std::string& path, std::uint64_t fingerprint, const GridOptions& options) {
  options.Validate("grid");
  binary::Reader reader(path, kGridMagic, kGridVersion, fingerprint, "grid");
  SampledGrid grid;
  grid.options_ = options;
  grid.fingerprint_ = fingerprint;
  const auto columns = reader.Get<std::int32_t>(), rows = reader.Get<std::int32_t>(),
             headings = reader.Get<std::int32_t>();
  const double spacing = reader.Get<double>();
  if (columns != options.columns || rows != options.rows || headings != options.headings ||
      spacing != options.spacing_m) {
    throw InputError(path + ": grid made with other options (" + std::to_string(columns) + "x" +
                     std::to_string(rows) + "x" + std::to_string(headings) + ")");
  }
  grid.x0_ = reader.Get<double>();
  grid.y0_ = reader.Get<double>();
  if (!WithinCoordinateLimit(grid.x0_) || !WithinCoordinateLimit(grid.y0_)) {
    throw InputError(path + ": grid origin not finite or beyond 1e6 m (corrupt)");
  }
  grid.values_ = reader.GetFiniteDoubles(static_cast<std::size_t>(columns) * rows * headings);
  reader.ExpectEnd();
  return grid;
}

}  // namespace gf
