// guidefield — the one interface every guidance planner implements (in the
// manner of OMPL's planners): given the visitor's state and own input, the
// velocity to apply. Greedy Eq. 4–5 guidance (guidance.h) is one; the
// look-ahead planner (lookahead.h) and the offline optimiser (offline.h) too.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "guidefield/core/velocity.h"
#include "guidefield/field/field_source.h"

namespace gf {

// The perceptual limits on a guidance correction, every planner's default
// cap: 0.2 m/s of translation and 15 °/s of rotation (GuidanceOptions says
// where they come from). The paper's preset has none.
inline constexpr double kPerceptualCapMps = 0.2;
inline constexpr double kPerceptualCapDps = 15.0;

// The visitor's cap on a correction, as every planner applies it to what it
// outputs: the translation scaled down as a vector to max_mps (keeping its
// direction), the rotation clamped to ±max_dps. A limit of 0 is no limit
// (the paper's preset). `reached` is set when the translation or the
// rotation lies on its limit afterwards (within 1e-9 of it).
struct CappedCorrection {
  Velocity correction;
  bool reached = false;
};
CappedCorrection CapCorrection(const Velocity& correction, double max_mps, double max_dps);

// Where the visitor's own input alone would have taken them: the same input
// device mapped to motion without any guidance, from the same start, through
// the same walls. An application knows its own input mapping, so it can keep
// this "own path" beside the guided one; the simulator does (Simulate).
struct OwnPath {
  Pose pose;       // where the own input alone would be now
  Velocity input;  // the own input there (differs from the guided input when
                   // the input turns with the heading, as a joystick's does)
};

struct PlannerState {
  PlannerState() = default;
  PlannerState(const Pose& pose_now, double t_now_s, std::optional<OwnPath> own = std::nullopt)
      : pose(pose_now), t_s(t_now_s), own_path(std::move(own)) {}
  Pose pose;
  double t_s = 0.0;
  // Absent when the caller does not keep it; planners that anchor to the
  // visitor's own path (lookahead.h) then anchor to the current pose.
  std::optional<OwnPath> own_path;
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

// The name of walks without guidance (NoGuidance's; comparisons file the
// unguided walks under it).
inline constexpr const char* kUnguidedMethod = "none";

// No guidance: the output is the input (the paper's "without guidance").
class NoGuidance final : public Planner {
 public:
  explicit NoGuidance(const FieldSource& field) : field_(field) {}
  std::string Name() const override { return kUnguidedMethod; }
  PlannerOutput Step(const PlannerState& state, const Velocity& input) override;

 private:
  const FieldSource& field_;
};

}  // namespace gf
