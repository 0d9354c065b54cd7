// Small analytic fields shared by the planner tests.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/planners/lookahead.h"
#include "guidefield/planners/scenario.h"
#include "guidefield/sources/direct_field.h"

namespace gf::test {

// A scripted input: `input` held for `duration_s` from `start`.
class ConstantInput final : public Scenario {
 public:
  ConstantInput(Pose start, Velocity input, double duration_s)
      : start_(start), input_(input), duration_s_(duration_s) {}
  std::string Name() const override { return "constant-input"; }
  Pose Start() const override { return start_; }
  double DurationS() const override { return duration_s_; }
  Velocity Input(double, const Pose&) const override { return input_; }

 private:
  Pose start_;
  Velocity input_;
  double duration_s_;
};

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

// Checks LookaheadCostGradient against central differences of LookaheadCost
// (step h in m/s, and h·100 in °/s for the rotation), within tolerance × (1 + |numeric|).
inline void ExpectCostGradientMatchesDifferences(const FieldSource& field, const LookaheadOptions& o,
                                                 const LookaheadProblem& problem, const std::vector<Velocity>& u,
                                                 double h, double tolerance) {
  const std::vector<Velocity> g = LookaheadCostGradient(field, o, problem, u);
  for (std::size_t k = 0; k < u.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      const double step = c == 2 ? 100.0 * h : h;
      auto component = [c](Velocity& v) -> double& { return c == 0 ? v.vx_mps : (c == 1 ? v.vy_mps : v.omega_dps); };
      std::vector<Velocity> up = u, down = u;
      component(up[k]) += step;
      component(down[k]) -= step;
      const double numeric =
          (LookaheadCost(field, o, problem, up) - LookaheadCost(field, o, problem, down)) / (2 * step);
      Velocity gk = g[k];
      EXPECT_NEAR(component(gk), numeric, tolerance * (1.0 + std::fabs(numeric))) << "knot " << k << " component " << c;
    }
  }
}

}  // namespace gf::test
