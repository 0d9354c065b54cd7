// Small analytic fields shared by the planner tests.
#pragma once

#include "guidefield/sources/direct_field.h"

namespace gf::test {

// Φ = 0.05 everywhere, zero gradient.
inline FormulaField ConstantField() {
  return FormulaField("constant", [](const Pose&) { return 0.05; }, [](const Pose&) { return PoseGradient{}; });
}

// Φ = (x − 2)² + (y − 1)²: minimum 0 at (2, 1), any heading.
inline FormulaField BowlField() {
  return FormulaField(
      "bowl", [](const Pose& p) { return (p.x_m - 2.0) * (p.x_m - 2.0) + (p.y_m - 1.0) * (p.y_m - 1.0); },
      [](const Pose& p) { return PoseGradient{2.0 * (p.x_m - 2.0), 2.0 * (p.y_m - 1.0), 0.0}; });
}

}  // namespace gf::test
