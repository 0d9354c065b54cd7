// guidefield — the one interface every guidance planner implements (in the
// manner of OMPL's planners): given the visitor's state and own input, the
// velocity to apply. Greedy Eq. 4–5 guidance (guidance.h) is one; the
// look-ahead planner and the offline optimiser (issue 5) build on it.
#pragma once

#include <string>

#include "guidefield/field_source.h"
#include "guidefield/motion.h"

namespace gf {

struct PlannerState {
  Pose pose;
  double t_s = 0.0;
};

struct PlannerOutput {
  Velocity output;      // v_output: what the visitor is moved with
  Velocity correction;  // v_output − v_input: the guidance's share
  double phi = 0.0;     // Φ at the state's pose, as the source sees it
  PoseGradient gradient;
  Confidence confidence = Confidence::kHigh;
  FieldCost cost;
  bool capped = false;  // the correction was limited by the cap
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string Name() const = 0;
  // One control step. Implementations may keep state between steps (warm
  // starts); Reset forgets it.
  virtual PlannerOutput Step(const PlannerState& state, const Velocity& input) = 0;
  virtual void Reset() {}
};

// No guidance: the output is the input (the paper's "without guidance").
class NoGuidance final : public Planner {
 public:
  explicit NoGuidance(const FieldSource& field) : field_(field) {}
  std::string Name() const override { return "none"; }
  PlannerOutput Step(const PlannerState& state, const Velocity& input) override;

 private:
  const FieldSource& field_;
};

}  // namespace gf
