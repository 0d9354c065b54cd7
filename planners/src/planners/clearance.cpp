#include "guidefield/planners/clearance.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"

namespace gf {

namespace {
constexpr double kMaxCells = 4e6;

// Signed distance from (x, y) to the edge of the bounds: > 0 inside.
double InsideBounds(const Bounds& b, double x, double y) {
  return std::min(std::min(x - b.xmin, b.xmax - x), std::min(y - b.ymin, b.ymax - y));
}
}  // namespace

ClearanceMap::ClearanceMap(const MotionModel& motion, double spacing_m)
    : bounds_(motion.GetScene().Settings().bounds), spacing_m_(spacing_m) {
  if (!std::isfinite(spacing_m) || spacing_m <= 0.0) {
    throw InputError("clearance map: the spacing must be a finite number > 0 m");
  }
  const double columns = std::floor((bounds_.xmax - bounds_.xmin) / spacing_m) + 2.0;
  const double rows = std::floor((bounds_.ymax - bounds_.ymin) / spacing_m) + 2.0;
  if (!(columns * rows <= kMaxCells)) {
    throw InputError("clearance map: " + std::to_string(columns) + " x " + std::to_string(rows) +
                     " cells at " + std::to_string(spacing_m) + " m, more than 4e6");
  }
  columns_ = static_cast<std::size_t>(columns);
  rows_ = static_cast<std::size_t>(rows);
  free_m_.assign(columns_ * rows_, 0.0);
  const double reach = motion.Options().body_radius_m + motion.Options().skin_m;
  tbb::parallel_for(std::size_t(0), rows_, [&](std::size_t j) {
    for (std::size_t i = 0; i < columns_; ++i) {
      const double x = bounds_.xmin + static_cast<double>(i) * spacing_m_;
      const double y = bounds_.ymin + static_cast<double>(j) * spacing_m_;
      // +inf clearance (nothing met) leaves the bounds as the only limit.
      free_m_[j * columns_ + i] = std::min(motion.SignedClearance(x, y) - reach, InsideBounds(bounds_, x, y));
    }
  });
}

double ClearanceMap::Free(double x_m, double y_m, double* d_dx, double* d_dy) const {
  const double u = (x_m - bounds_.xmin) / spacing_m_;
  const double v = (y_m - bounds_.ymin) / spacing_m_;
  const double umax = static_cast<double>(columns_ - 1), vmax = static_cast<double>(rows_ - 1);
  const double uc = std::clamp(u, 0.0, umax), vc = std::clamp(v, 0.0, vmax);
  const auto i = std::min(static_cast<std::size_t>(uc), columns_ - 2);
  const auto j = std::min(static_cast<std::size_t>(vc), rows_ - 2);
  const double fu = uc - static_cast<double>(i), fv = vc - static_cast<double>(j);
  const double f00 = free_m_[j * columns_ + i], f10 = free_m_[j * columns_ + i + 1];
  const double f01 = free_m_[(j + 1) * columns_ + i], f11 = free_m_[(j + 1) * columns_ + i + 1];
  double value = (1 - fu) * (1 - fv) * f00 + fu * (1 - fv) * f10 + (1 - fu) * fv * f01 + fu * fv * f11;
  double gx = ((1 - fv) * (f10 - f00) + fv * (f11 - f01)) / spacing_m_;
  double gy = ((1 - fu) * (f01 - f00) + fu * (f11 - f10)) / spacing_m_;
  // Beyond the grid: the edge's value less the distance further out, the
  // slope pointing back in (as the bounds' own distance does).
  if (u != uc) {
    value -= std::fabs(u - uc) * spacing_m_;
    gx = u < uc ? 1.0 : -1.0;
  }
  if (v != vc) {
    value -= std::fabs(v - vc) * spacing_m_;
    gy = v < vc ? 1.0 : -1.0;
  }
  if (d_dx != nullptr) *d_dx = gx;
  if (d_dy != nullptr) *d_dy = gy;
  return value;
}

}  // namespace gf
