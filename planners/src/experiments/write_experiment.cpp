#include "guidefield/experiments/write_experiment.h"

#include <cmath>
#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

#include "guidefield/core/error.h"
#include "guidefield/field/slice.h"
#include "guidefield/viz/chart.h"
#include "guidefield/viz/report.h"
#include "internal/files.h"
#include "internal/stringprintf.h"

namespace gf {

namespace {
std::vector<Pose> PathOf(const Trajectory& t) {
  std::vector<Pose> poses;
  for (const TrajectoryRow& r : t.rows) poses.push_back(r.pose);
  return poses;
}
}  // namespace

void WriteExperiment(const std::string& directory, const ExperimentResult& result, const FieldEvaluator& evaluator,
                     bool guided_is_primary, const ProgressCallback& progress) {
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
  const std::string paths_title = StringPrintf("%s: guided (red) and unguided (white) paths over Phi at %.0f deg",
                                               result.guided.scenario.c_str(), *slice_options.theta_deg);
  WriteSliceWithPathsPng(directory + "/paths.png", slice, evaluator.GetScene(), paths_title,
                         {{PathOf(result.unguided), {255, 255, 255}}, {PathOf(result.guided), {230, 40, 40}}});
  // Views every second (Fig. 6c / 7c), on one colour scale; on a walk longer
  // than a minute, at most kMaxViewPictures of them, evenly spaced.
  const double c_invisible = evaluator.Options().c_invisible;
  constexpr int kMaxViewPictures = 60;
  for (const auto& [trajectory, label] : {std::pair<const Trajectory*, std::string>{&result.guided, "guided"},
                                          std::pair<const Trajectory*, std::string>{&result.unguided, "unguided"}}) {
    const double dt = trajectory->dt_s;
    const double last_s = trajectory->rows.empty() ? 0.0 : (trajectory->rows.size() - 1) * dt;
    const int stride = std::max(1, static_cast<int>(std::ceil((std::floor(last_s) + 1.0) / kMaxViewPictures)));
    for (int second = 0;; second += stride) {
      const std::size_t k = static_cast<std::size_t>(std::lround(second / dt));
      if (k >= trajectory->rows.size()) break;
      const TrajectoryRow& row = trajectory->rows[k];
      std::vector<std::uint8_t> outside;
      const std::vector<double> quality = evaluator.PixelQuality(row.pose, row.texture, &outside);
      const std::string title =
          StringPrintf("%s t=%d s, texture %d: Phi_c = %.4f", label.c_str(), second, row.texture, row.phi);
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

void WriteBatch(const std::string& directory, const std::vector<BatchWalk>& walks) {
  MakeDirectories(directory);
  std::ostringstream csv;
  csv.precision(9);
  csv << "walk,start_x,start_y,start_theta,mean_phi_unguided,mean_phi_guided,mean_phi_reduction,reversal_fraction,"
         "mean_deviation_m,final_deviation_m,chatter_per_s,step_ms_median\n";
  for (std::size_t n = 0; n < walks.size(); ++n) {
    const BatchWalk& w = walks[n];
    const WalkComparison& c = w.comparison;
    csv << n << ',' << w.start.x_m << ',' << w.start.y_m << ',' << w.start.theta_deg << ',' << c.mean_phi_unguided
        << ',' << c.mean_phi << ',' << w.mean_phi_reduction << ',' << c.reversal_fraction << ','
        << c.mean_deviation_m << ',' << c.final_deviation_m << ',' << c.chatter_per_s << ',' << c.step_ms_median
        << '\n';
  }
  WriteFileAtomically(directory + "/batch.csv", csv.str());
  // Counts of walks: whole-number ticks, about eight of them at most.
  const std::size_t tick = std::max<std::size_t>(1, (walks.size() + 7) / 8);
  const std::string gp =
      "# Re-plot with: gnuplot batch.gp (reads batch.csv)\n"
      "set datafile separator ','\nset grid\nset style fill solid 0.6 border -1\n"
      "set ytics " + std::to_string(tick) + "\nset yrange [0:*]\nset format y '%.0f'\n"
      "bin(x, w) = w * floor(x / w + 0.5)\n"
      "stats 'batch.csv' using 7 nooutput name 'R'\nstats 'batch.csv' using 9 nooutput name 'D'\n"
      "rw = (R_max - R_min) / 20.0 + 1e-12\ndw = (D_max - D_min) / 20.0 + 1e-12\n"
      "set terminal svg size 1000,450 dynamic noenhanced font 'Helvetica,13'\nset output 'batch.svg'\n"
      "set multiplot layout 1,2 title 'Random walks: with against without guidance'\n"
      "set xlabel 'mean Phi reduction (unguided - guided)'\nset ylabel 'walks'\n"
      "plot 'batch.csv' using (bin($7, rw)):(1.0) smooth frequency with boxes notitle\n"
      "set xlabel 'mean deviation from the unguided path (m)'\n"
      "plot 'batch.csv' using (bin($9, dw)):(1.0) smooth frequency with boxes notitle\n"
      "unset multiplot\n"
      "set terminal pngcairo size 1000,450 noenhanced font 'Helvetica,12'\nset output 'batch.png'\n"
      "set multiplot layout 1,2 title 'Random walks: with against without guidance'\n"
      "set xlabel 'mean Phi reduction (unguided - guided)'\n"
      "plot 'batch.csv' using (bin($7, rw)):(1.0) smooth frequency with boxes notitle\n"
      "set xlabel 'mean deviation from the unguided path (m)'\n"
      "plot 'batch.csv' using (bin($9, dw)):(1.0) smooth frequency with boxes notitle\n"
      "unset multiplot\n";
  RunGnuplot(directory, "batch", gp);
}

}  // namespace gf
