#include "guidefield/field/slice.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "internal/progress_reporter.h"

namespace gf {

double SliceStepFor(const Bounds& bounds, std::size_t max_points) {
  const double width = bounds.xmax - bounds.xmin, depth = bounds.ymax - bounds.ymin;
  const auto points = [&](double step) {
    return (std::floor(width / step + 1e-9) + 1.0) * (std::floor(depth / step + 1e-9) + 1.0);
  };
  double step = 0.15;
  while (points(step) > static_cast<double>(std::max<std::size_t>(max_points, 1)) && step < 1e7) {
    step = std::max(step + 0.05, std::ceil(std::sqrt(width * depth / static_cast<double>(max_points)) / 0.05) * 0.05);
  }
  return step;
}

void SliceOptions::Validate(const std::string& context, const Bounds& bounds) const {
  if (!std::isfinite(step_m) || step_m < 0.0) throw InputError(context + ": step must be a positive number of metres");
  const double step = step_m > 0.0 ? step_m : SliceStepFor(bounds);
  const double columns = std::floor((bounds.xmax - bounds.xmin) / step + 1e-9) + 1.0;
  const double rows = std::floor((bounds.ymax - bounds.ymin) / step + 1e-9) + 1.0;
  if (columns * rows > 1e6) throw InputError(context + ": step is too small (more than 1,000,000 grid points)");
  if (theta_deg && !std::isfinite(*theta_deg)) throw InputError(context + ": theta must be a finite number of degrees");
  if (directions < 1 || directions > 3600) throw InputError(context + ": directions must be in [1, 3600]");
}

FieldSlice ComputeSlice(const FieldEvaluator& field, const SliceOptions& options) {
  const Scene& scene = field.GetScene();
  const Bounds& bounds = scene.Settings().bounds;
  options.Validate("slice", bounds);
  FieldSlice slice;
  slice.x0_m = bounds.xmin;
  slice.y0_m = bounds.ymin;
  slice.step_m = options.step_m > 0.0 ? options.step_m : SliceStepFor(bounds);
  slice.columns = static_cast<int>(std::floor((bounds.xmax - bounds.xmin) / slice.step_m + 1e-9)) + 1;
  slice.rows = static_cast<int>(std::floor((bounds.ymax - bounds.ymin) / slice.step_m + 1e-9)) + 1;
  const std::size_t points = static_cast<std::size_t>(slice.columns) * slice.rows;
  slice.phi.assign(points, std::numeric_limits<double>::quiet_NaN());
  slice.best_theta_deg.assign(points, 0.0);
  slice.outside_fraction.assign(points, 0.0);
  slice.obstacle.assign(points, 0);
  const int headings = options.theta_deg ? 1 : options.directions;
  ProgressReporter progress(options.progress, options.theta_deg ? "slice" : "slice (min over headings)", points);
  tbb::parallel_for(std::size_t(0), points, [&](std::size_t n) {
    const double x = slice.x0_m + static_cast<double>(n % slice.columns) * slice.step_m;
    const double y = slice.y0_m + static_cast<double>(n / slice.columns) * slice.step_m;
    if (!IsWalkable(scene, field.GetRaycaster(), x, y, options.walkable)) {
      slice.obstacle[n] = 1;
      progress.Advance();
      return;
    }
    double best = std::numeric_limits<double>::infinity();
    for (int h = 0; h < headings; ++h) {
      const double theta = options.theta_deg ? *options.theta_deg : 360.0 * h / headings;
      const FieldSample sample = field.Evaluate({x, y, theta});
      if (sample.phi < best) {  // strict: the lowest heading wins ties
        best = sample.phi;
        slice.phi[n] = sample.phi;
        slice.best_theta_deg[n] = WrapDegrees(theta);
        slice.outside_fraction[n] = sample.outside_fraction;
      }
    }
    progress.Advance();
  });
  progress.Finish();
  return slice;
}

std::string SliceCsv(const FieldSlice& slice) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "x_m,y_m,phi,best_theta_deg,outside_fraction,obstacle\n";
  for (int j = 0; j < slice.rows; ++j) {
    for (int i = 0; i < slice.columns; ++i) {
      const std::size_t n = static_cast<std::size_t>(j) * slice.columns + i;
      csv << slice.x0_m + i * slice.step_m << ',' << slice.y0_m + j * slice.step_m << ',';
      if (slice.obstacle[n]) {
        csv << ",,,1\n";
      } else {
        csv << slice.phi[n] << ',' << slice.best_theta_deg[n] << ',' << slice.outside_fraction[n] << ",0\n";
      }
    }
  }
  return csv.str();
}

}  // namespace gf
