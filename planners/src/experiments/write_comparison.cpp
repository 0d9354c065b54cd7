#include "guidefield/experiments/write_comparison.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "guidefield/core/error.h"
#include "guidefield/field/slice.h"
#include "guidefield/planners/scenario.h"
#include "guidefield/viz/report.h"
#include "internal/files.h"

namespace gf {
void WriteComparison(const std::string& directory, const ComparisonResult& result, const FieldEvaluator& evaluator,
                     const ProgressCallback& progress) {
  MakeDirectories(directory);
  nlohmann::ordered_json summary;
  for (const std::string scenario : {"scene1", "scene2", "batch"}) {
    if (!result.table.count(scenario)) continue;  // the paper's scenes only on the reference scene
    for (const auto& [method, c] : result.table.at(scenario)) {
      summary[scenario][method] = {{"mean_phi", c.mean_phi},
                                   {"max_phi", c.max_phi},
                                   {"reversal_fraction", c.reversal_fraction},
                                   {"mean_deviation_m", c.mean_deviation_m},
                                   {"final_deviation_m", c.final_deviation_m},
                                   {"mean_correction", c.mean_correction},
                                   {"chatter_per_s", c.chatter_per_s},
                                   {"step_ms_median", c.step_ms_median},
                                   {"step_ms_p99", c.step_ms_p99}};
      // In pixels, on a scene with a truth (guidefield truth, docs/validation.md).
      if (c.mean_true_error) summary[scenario][method]["mean_true_error"] = *c.mean_true_error;
      if (c.mean_true_error_unguided) {
        summary[scenario][method]["mean_true_error_unguided"] = *c.mean_true_error_unguided;
      }
    }
  }
  WriteFileAtomically(directory + "/summary.json", summary.dump(2) + "\n");
  // How well each input predictor foresaw the unguided walks (lookahead.h).
  nlohmann::ordered_json prediction;
  for (const auto& [scenario, predictors] : result.prediction) {
    for (const auto& [name, e] : predictors) {
      prediction[scenario][name] = {{"translation_error_mps", e.translation_mps},
                                    {"rotation_error_dps", e.rotation_dps},
                                    {"pairs", e.pairs}};
    }
  }
  if (!prediction.empty()) WriteFileAtomically(directory + "/input_prediction.json", prediction.dump(2) + "\n");
  const Rgb palette[] = {{255, 255, 255}, {230, 40, 40}, {255, 160, 0}, {60, 200, 255}, {255, 80, 220}, {120, 255, 120}};
  for (const auto& [scene, walks] : result.walks) {
    std::vector<std::string> names;
    for (const auto& [name, t] : walks) names.push_back(name);
    std::ostringstream csv;
    csv.precision(9);
    csv << "t";
    for (const std::string& name : names) csv << ',' << name;
    csv << '\n';
    const std::size_t rows = walks.at(kUnguidedMethod).rows.size();
    for (std::size_t k = 0; k < rows; ++k) {
      csv << walks.at(kUnguidedMethod).rows[k].t_s;
      for (const std::string& name : names) csv << ',' << walks.at(name).rows[std::min(k, walks.at(name).rows.size() - 1)].phi;
      csv << '\n';
    }
    WriteFileAtomically(directory + "/phi_t_" + scene + ".csv", csv.str());
    for (const auto& [name, walk] : walks) WriteTrajectoryCsv(directory + "/walk_" + scene + "_" + name + ".csv", walk);
    std::vector<ChartSeries> series;
    for (std::size_t i = 0; i < names.size(); ++i) series.push_back({static_cast<int>(i) + 2, names[i]});
    WriteLineChart(directory, "phi_t_" + scene, "phi_t_" + scene + ".csv", "Phi of the view over time: " + scene,
                   "t (s)", "Phi of the rendered view", series);
    SliceOptions slice_options;
    slice_options.theta_deg = walks.at(kUnguidedMethod).rows.front().pose.theta_deg;
    slice_options.progress = progress;
    const FieldSlice slice = ComputeSlice(evaluator, slice_options);
    std::vector<PathOverlay> paths;
    const char* const colour_names[] = {"white", "red", "orange", "blue", "pink", "green"};
    std::string legend = scene + ":";
    for (std::size_t i = 0; i < names.size(); ++i) {
      legend += " " + names[i] + " " + colour_names[i % 6] + (i + 1 < names.size() ? "," : "");
      PathOverlay overlay;
      for (const TrajectoryRow& r : walks.at(names[i]).rows) overlay.poses.push_back(r.pose);
      overlay.colour = palette[i % 6];
      paths.push_back(overlay);
    }
    WriteSliceWithPathsPng(directory + "/paths_" + scene + ".png", slice, evaluator.GetScene(), legend, paths);
  }
  std::ostringstream csv;
  csv.precision(9);
  csv << "walk";
  for (const auto& [name, v] : result.batch_mean_phi) csv << ',' << name;
  csv << '\n';
  const std::size_t walks = result.batch_mean_phi.begin()->second.size();
  for (std::size_t w = 0; w < walks; ++w) {
    csv << w;
    for (const auto& [name, v] : result.batch_mean_phi) csv << ',' << v[w];
    csv << '\n';
  }
  WriteFileAtomically(directory + "/batch_mean_phi.csv", csv.str());
  std::vector<ChartSeries> series;
  int column = 2;
  for (const auto& [name, v] : result.batch_mean_phi) series.push_back({column++, name});
  WriteLineChart(directory, "batch_mean_phi", "batch_mean_phi.csv", "Mean Phi of each random walk, per method", "walk",
                 "mean Phi over the walk", series);
}

}  // namespace gf
