#include "guidefield/experiment.h"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "guidefield/files.h"
#include "guidefield/report.h"
#include "guidefield/slice.h"

namespace gf {

ExperimentResult RunExperiment(const Scenario& scenario, Planner& planner, const FieldSource& field_for_unguided,
                               const MotionModel& motion, const FieldEvaluator& evaluator, double dt_s) {
  ExperimentResult result;
  SimulationOptions guided;
  guided.dt_s = dt_s;
  guided.texture = TextureSelection::kBest;
  result.guided = Simulate(scenario, planner, motion, evaluator, guided);
  NoGuidance none(field_for_unguided);
  SimulationOptions unguided = guided;
  unguided.texture = TextureSelection::kNearest;
  result.unguided = Simulate(scenario, none, motion, evaluator, unguided);
  result.comparison = CompareWalks(result.guided, result.unguided);
  return result;
}

namespace {
std::vector<Pose> PathOf(const Trajectory& t) {
  std::vector<Pose> poses;
  for (const TrajectoryRow& r : t.rows) poses.push_back(r.pose);
  return poses;
}
}  // namespace

void WriteExperiment(const std::string& directory, const ExperimentResult& result, const FieldEvaluator& evaluator,
                     bool guided_is_primary, bool progress) {
  MakeDirectories(directory);
  WriteTrajectoryCsv(directory + "/trajectory.csv", guided_is_primary ? result.guided : result.unguided);
  WriteTrajectoryCsv(directory + "/trajectory_guided.csv", result.guided);
  WriteTrajectoryCsv(directory + "/trajectory_unguided.csv", result.unguided);
  // Φ(t) of both walks (Fig. 6b / 7b).
  std::ostringstream csv;
  csv.precision(9);
  csv << "t,phi_guided,phi_unguided\n";
  const std::size_t n = std::min(result.guided.rows.size(), result.unguided.rows.size());
  for (std::size_t k = 0; k < n; ++k) {
    csv << result.guided.rows[k].t_s << ',' << result.guided.rows[k].phi << ',' << result.unguided.rows[k].phi << '\n';
  }
  WriteFileAtomically(directory + "/phi_t.csv", csv.str());
  WriteLineChart(directory, "phi_t", "phi_t.csv", "Phi of the view over time: " + result.guided.scenario, "t (s)",
                 "Phi of the rendered view", {{2, "with guidance (best texture)"}, {3, "without (nearest texture)"}});
  // The paths over Φ at the start heading (Fig. 6a / 7a).
  SliceOptions slice_options;
  slice_options.theta_deg = result.guided.rows.front().pose.theta_deg;
  slice_options.progress = progress;
  const FieldSlice slice = ComputeSlice(evaluator, slice_options);
  char title[160];
  std::snprintf(title, sizeof title, "%s: guided (red) and unguided (white) paths over Phi at %.0f deg",
                result.guided.scenario.c_str(), *slice_options.theta_deg);
  WriteSliceWithPathsPng(directory + "/paths.png", slice, evaluator.GetScene(), title,
                         {{PathOf(result.unguided), {255, 255, 255}}, {PathOf(result.guided), {230, 40, 40}}});
  // Views every second (Fig. 6c / 7c), on one colour scale.
  const double c_invisible = evaluator.Options().c_invisible;
  for (const auto& [trajectory, label] : {std::pair<const Trajectory*, std::string>{&result.guided, "guided"},
                                          std::pair<const Trajectory*, std::string>{&result.unguided, "unguided"}}) {
    const double dt = trajectory->dt_s;
    for (int second = 0;; ++second) {
      const std::size_t k = static_cast<std::size_t>(std::lround(second / dt));
      if (k >= trajectory->rows.size()) break;
      const TrajectoryRow& row = trajectory->rows[k];
      std::vector<std::uint8_t> outside;
      const std::vector<double> quality = evaluator.PixelQuality(row.pose, row.texture, &outside);
      std::snprintf(title, sizeof title, "%s t=%d s, texture %d: Phi_c = %.4f", label.c_str(), second, row.texture,
                    row.phi);
      WriteViewPng(directory + "/views_" + label + "_t" + std::to_string(second) + ".png", quality, outside,
                   evaluator.Options().view.width, evaluator.Options().view.height, title, evaluator.Options().metric,
                   0.0, c_invisible);
    }
  }
  const WalkComparison& c = result.comparison;
  nlohmann::ordered_json j;
  j["scenario"] = result.guided.scenario;
  j["planner"] = result.guided.planner;
  j["dt_s"] = result.guided.dt_s;
  j["mean_phi_guided"] = c.mean_phi;
  j["mean_phi_unguided"] = c.mean_phi_unguided;
  j["max_phi_guided"] = c.max_phi;
  j["reversal_fraction"] = c.reversal_fraction;
  j["mean_deviation_m"] = c.mean_deviation_m;
  j["final_deviation_m"] = c.final_deviation_m;
  j["final_heading_difference_deg"] = c.final_heading_difference_deg;
  j["mean_correction"] = c.mean_correction;
  j["max_step_correction_m"] = c.max_step_correction_m;
  j["max_step_correction_deg"] = c.max_step_correction_deg;
  j["chatter_per_s"] = c.chatter_per_s;
  j["step_ms_median"] = c.step_ms_median;
  j["step_ms_p99"] = c.step_ms_p99;
  j["blocked_fraction"] = c.blocked_fraction;
  j["capped_fraction"] = c.capped_fraction;
  WriteFileAtomically(directory + "/comparison.json", j.dump(2) + "\n");
}

}  // namespace gf
