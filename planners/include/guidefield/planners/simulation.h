// guidefield — a virtual user walking a scenario under a planner, step by
// step, and what the walk looked like (the paper's Sect. 4.2–4.3).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "guidefield/field/view_judge.h"
#include "guidefield/planners/motion.h"
#include "guidefield/planners/planner.h"
#include "guidefield/planners/scenario.h"

namespace gf {

struct SimulationOptions {
  double dt_s = 1.0 / 90.0;  // fixed step, seconds (explicit Euler)
  TextureSelection texture = TextureSelection::kBest;
  // Throws InputError naming `context` unless 0 < dt_s ≤ 1.
  void Validate(const std::string& context) const;
  // The steps of a walk lasting `duration_s` seconds: round(duration / dt).
  // Throws InputError naming `context` if the duration is not finite and
  // ≥ 0, or the walk would take more than kMaxSimulationSteps steps (its rows
  // are kept in memory: a walk of 4e9 s at 90 Hz is not run, but refused).
  int StepCount(double duration_s, const std::string& context) const;
};

// The longest walk simulated, in steps: 10^6 steps is 3 h 5 min at 90 Hz
// (about 150 MB of trajectory rows, twice: guided and unguided).
inline constexpr double kMaxSimulationSteps = 1e6;

// One step: the pose at t and what was applied during [t, t + dt).
struct TrajectoryRow {
  double t_s = 0.0;
  Pose pose;
  Velocity input, output;
  double phi = 0.0;    // Φ_c of the selected texture at the pose (the view's distortion)
  int texture = -1;    // the selected texture
  double phi_min = 0.0;  // Φ = min over textures, for reference
  bool blocked = false;  // geometry or bounds stopped or deflected the motion
  bool capped = false;   // the planner's correction was capped
  Confidence confidence = Confidence::kHigh;
  double step_us = 0.0;  // wall time of the planner's step
};

struct Trajectory {
  std::string scenario, planner;
  double dt_s = 0.0;
  std::vector<TrajectoryRow> rows;  // rows[0] at t = 0 with the start pose
};

// Runs `scenario` for its duration: rows at t = 0, dt, ..., duration.
// `judge` reports Φ and the texture of each pose's view (it is not the
// planner's source, which may be a surrogate; usually a FieldEvaluator).
Trajectory Simulate(const Scenario& scenario, Planner& planner, const MotionModel& motion, const ViewJudge& judge,
                    const SimulationOptions& options);

// How a guided walk compares with the unguided walk of the same scenario.
struct WalkComparison {
  double mean_phi = 0.0, max_phi = 0.0;  // over the guided rows
  double mean_phi_unguided = 0.0;
  double reversal_fraction = 0.0;    // share of rows where guided Φ > unguided Φ
  double mean_deviation_m = 0.0;     // distance from the unguided pose at the same t
  double final_deviation_m = 0.0;
  double final_heading_difference_deg = 0.0;
  double mean_correction = 0.0;      // mean |v_out − v_in| (m/s, with θ scaled by kPoseMetricDegreesPerMetre)
  double max_step_correction_m = 0.0;    // largest translation added by guidance in one step
  double max_step_correction_deg = 0.0;  // largest rotation added in one step
  double chatter_per_s = 0.0;        // sign flips of the correction's components per second
  double step_ms_median = 0.0, step_ms_p99 = 0.0;
  double blocked_fraction = 0.0;
  double capped_fraction = 0.0;
  // Mean true image error along the guided and the unguided walk, where it
  // was measured (a scene with a truth: ComparisonOptions::true_error).
  std::optional<double> mean_true_error, mean_true_error_unguided;
};
WalkComparison CompareWalks(const Trajectory& guided, const Trajectory& unguided);

// trajectory.csv: t,x,y,theta,vin_x,vin_y,vin_theta,vout_x,vout_y,vout_theta,phi,texture,
// phi_min,blocked,capped,confidence,step_us
void WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory);

}  // namespace gf
