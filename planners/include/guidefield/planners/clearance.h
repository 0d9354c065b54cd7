// guidefield — where a planner's rollout may go: the visitor's free space
// as a smooth map, for the look-ahead planner's wall barrier (lookahead.h).
//
// The motion model (motion.h) stops the body's centre body_radius_m + skin_m
// from any surface met by its horizontal rays at eye height, and clamps it
// to the scene's bounds. A ClearanceMap samples, on a square grid over the
// bounds, how far the centre is from either limit,
//
//   free(x, y) = min( MotionModel::SignedClearance(x, y) − r − skin,
//                     distance to the nearest edge of the bounds )
//
// (metres; ≤ 0 where the motion model would stop or clamp the visitor,
// below −r − skin inside a solid) and
// interpolates it bilinearly, so that free and its slope are defined at
// every (x, y) a rollout reaches (outside the grid, the edge's values with
// the bounds' slope). The interpolant of a distance sampled every h metres
// is within about h of it (tested against the motion model's own measure
// and against where its Step stops).
#pragma once

#include <cstddef>
#include <vector>

#include "guidefield/planners/motion.h"

namespace gf {

class ClearanceMap {
 public:
  // Samples `motion` every `spacing_m` (finite, > 0) over the scene's
  // bounds, in parallel (TBB); the result does not depend on the thread
  // count. Throws InputError for a bad spacing or a grid over 4·10⁶ cells.
  explicit ClearanceMap(const MotionModel& motion, double spacing_m = 0.05);
  // free(x, y) in metres, and its slope (per metre) when the pointers are
  // not null. Any finite (x, y).
  double Free(double x_m, double y_m, double* d_dx = nullptr, double* d_dy = nullptr) const;
  double SpacingM() const { return spacing_m_; }
  std::size_t Columns() const { return columns_; }
  std::size_t Rows() const { return rows_; }

 private:
  Bounds bounds_;
  double spacing_m_ = 0.0;
  std::size_t columns_ = 0, rows_ = 0;
  std::vector<double> free_m_;  // rows_ × columns_, row-major from (xmin, ymin)
};

}  // namespace gf
