// guidefield — Φ over the floor at one heading, or its minimum over headings:
// the paper's Fig. 4 (cross sections) and Fig. 5.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/field/field.h"
#include "guidefield/raycast/walkable.h"

namespace gf {

struct SliceOptions {
  // Grid spacing, metres; 0 (the default): SliceStepFor the scene's bounds,
  // the paper's ~15 cm where the site is small enough.
  double step_m = 0.0;
  std::optional<double> theta_deg;    // heading in degrees; unset: minimum over `directions`
  int directions = 36;                // headings for the minimum, every 360/directions degrees
  ProgressCallback progress;  // how far the work got (core/progress.h); empty: silent
  WalkableOptions walkable;

  // Throws InputError naming `context` for a negative or non-finite step, a
  // grid over 1,000,000 points, or fewer than 1 direction.
  void Validate(const std::string& context, const Bounds& bounds) const;
};

// The grid spacing a floor map of `bounds` gets by default: the paper's
// 0.15 m, or coarser (in steps of 5 cm) so that the grid has at most
// `max_points` points (10,000 by default: a 100 × 100 map, seconds per
// heading; the reference room's 5.5 m square has 1,369 at 0.15 m).
double SliceStepFor(const Bounds& bounds, std::size_t max_points = 10000);

// Grid point (i, j) is at (x0_m + i·step_m, y0_m + j·step_m), j = 0 the
// lowest y; arrays are indexed [j * columns + i].
struct FieldSlice {
  double x0_m = 0.0, y0_m = 0.0, step_m = 0.0;
  int columns = 0, rows = 0;
  std::vector<double> phi;               // Φ (the minimum over headings if asked), NaN at obstacles
  std::vector<double> best_theta_deg;    // heading of the minimum (or the fixed heading)
  std::vector<double> outside_fraction;  // at that heading
  std::vector<std::uint8_t> obstacle;    // 1 where the point is not walkable
};

// Evaluates every walkable grid point of the scene's bounds on TBB threads;
// the result does not depend on the thread count.
FieldSlice ComputeSlice(const FieldEvaluator& field, const SliceOptions& options);

// The slice as CSV: a header x_m,y_m,phi,best_theta_deg,outside_fraction,obstacle
// and one row per grid point (j outer, i inner), 9 significant digits;
// obstacle points have the three value columns empty and obstacle = 1.
std::string SliceCsv(const FieldSlice& slice);

}  // namespace gf
