#include "guidefield/planners/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "guidefield/core/error.h"
#include "internal/files.h"
#include "internal/stringprintf.h"

namespace gf {

void SimulationOptions::Validate(const std::string& context) const {
  if (!(std::isfinite(dt_s) && dt_s > 0.0 && dt_s <= 1.0)) {
    throw InputError(context + ": dt must be in (0, 1] seconds");
  }
}

int SimulationOptions::StepCount(double duration_s, const std::string& context) const {
  Validate(context);
  if (!(std::isfinite(duration_s) && duration_s >= 0.0)) {
    throw InputError(context + ": the walk's duration must be finite and >= 0 s");
  }
  const double steps = std::round(duration_s / dt_s);
  if (steps > kMaxSimulationSteps) {
    throw InputError(context + StringPrintf(": a walk of %.6g s at dt %.4g s is %.3g steps, more than the limit of %.0f",
                                            duration_s, dt_s, steps, kMaxSimulationSteps));
  }
  return static_cast<int>(steps);
}

Trajectory Simulate(const Scenario& scenario, Planner& planner, const MotionModel& motion, const ViewJudge& judge,
                    const SimulationOptions& options) {
  const int steps = options.StepCount(scenario.DurationS(), "simulate: scenario " + scenario.Name());
  Trajectory trajectory;
  trajectory.scenario = scenario.Name();
  trajectory.planner = planner.Name();
  trajectory.dt_s = options.dt_s;
  planner.Reset();
  Pose pose = scenario.Start();
  pose.theta_deg = WrapDegrees(pose.theta_deg);
  Pose own_pose = pose;  // the unguided walk, kept beside the guided one (planner.h)
  for (int k = 0; k <= steps; ++k) {
    TrajectoryRow row;
    row.t_s = k * options.dt_s;
    row.pose = pose;
    row.input = scenario.Input(row.t_s, pose);
    const Velocity own_input = scenario.Input(row.t_s, own_pose);
    const auto start = std::chrono::steady_clock::now();
    const PlannerOutput out = planner.Step({pose, row.t_s, OwnPath{own_pose, own_input}}, row.input);
    row.step_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    row.output = out.output;
    row.capped = out.capped;
    row.confidence = out.confidence;
    const ViewScore view = judge.JudgeView(pose, options.texture);
    row.texture = view.texture;
    row.phi = view.phi;
    row.phi_min = view.phi_min;
    if (k < steps) {
      const MotionResult moved = motion.Step(pose, row.output, options.dt_s);
      row.blocked = moved.blocked;
      pose = moved.pose;
      own_pose = motion.Step(own_pose, own_input, options.dt_s).pose;
    }
    trajectory.rows.push_back(row);
  }
  return trajectory;
}

namespace {
double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t index =
      std::min(values.size() - 1, static_cast<std::size_t>(std::max(0.0, std::ceil(p * values.size()) - 1)));
  return values[index];
}
int Sign(double v, double tolerance) { return v > tolerance ? 1 : (v < -tolerance ? -1 : 0); }
}  // namespace

WalkComparison CompareWalks(const Trajectory& guided, const Trajectory& unguided) {
  WalkComparison c;
  const std::size_t n = std::min(guided.rows.size(), unguided.rows.size());
  if (n == 0) return c;
  std::vector<double> step_ms;
  int previous_sign[3] = {0, 0, 0};
  int flips = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const TrajectoryRow& g = guided.rows[k];
    const TrajectoryRow& u = unguided.rows[k];
    c.mean_phi += g.phi / n;
    c.max_phi = std::max(c.max_phi, g.phi);
    c.mean_phi_unguided += u.phi / n;
    if (g.phi > u.phi) c.reversal_fraction += 1.0 / n;
    const double deviation = std::hypot(g.pose.x_m - u.pose.x_m, g.pose.y_m - u.pose.y_m);
    c.mean_deviation_m += deviation / n;
    if (k + 1 == n) {
      c.final_deviation_m = deviation;
      c.final_heading_difference_deg = std::fabs(AngleDifferenceDegrees(g.pose.theta_deg, u.pose.theta_deg));
    }
    const double cx = g.output.vx_mps - g.input.vx_mps, cy = g.output.vy_mps - g.input.vy_mps;
    const double ct = g.output.omega_dps - g.input.omega_dps;
    c.mean_correction += std::sqrt(cx * cx + cy * cy + (ct / kPoseMetricDegreesPerMetre) * (ct / kPoseMetricDegreesPerMetre)) / n;
    c.max_step_correction_m = std::max(c.max_step_correction_m, std::hypot(cx, cy) * guided.dt_s);
    c.max_step_correction_deg = std::max(c.max_step_correction_deg, std::fabs(ct) * guided.dt_s);
    const double components[3] = {cx, cy, ct};
    for (int a = 0; a < 3; ++a) {
      const int s = Sign(components[a], 1e-12);
      if (s != 0 && previous_sign[a] != 0 && s != previous_sign[a]) ++flips;
      if (s != 0) previous_sign[a] = s;
    }
    step_ms.push_back(g.step_us * 1e-3);
    if (g.blocked) c.blocked_fraction += 1.0 / n;
    if (g.capped) c.capped_fraction += 1.0 / n;
  }
  const double duration = guided.rows[n - 1].t_s - guided.rows[0].t_s;
  c.chatter_per_s = duration > 0.0 ? flips / duration : 0.0;
  c.step_ms_median = Percentile(step_ms, 0.5);
  c.step_ms_p99 = Percentile(step_ms, 0.99);
  return c;
}

void WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "t,x,y,theta,vin_x,vin_y,vin_theta,vout_x,vout_y,vout_theta,phi,texture,phi_min,blocked,capped,"
         "confidence,step_us\n";
  for (const TrajectoryRow& r : trajectory.rows) {
    csv << r.t_s << ',' << r.pose.x_m << ',' << r.pose.y_m << ',' << r.pose.theta_deg << ',' << r.input.vx_mps
        << ',' << r.input.vy_mps << ',' << r.input.omega_dps << ',' << r.output.vx_mps << ',' << r.output.vy_mps
        << ',' << r.output.omega_dps << ',' << r.phi << ',' << r.texture << ',' << r.phi_min << ','
        << (r.blocked ? 1 : 0) << ',' << (r.capped ? 1 : 0) << ',' << ConfidenceName(r.confidence) << ','
        << r.step_us << '\n';
  }
  WriteFileAtomically(path, csv.str());
}

}  // namespace gf
