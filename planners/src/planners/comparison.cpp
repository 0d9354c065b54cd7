#include "guidefield/planners/comparison.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "guidefield/raycast/walkable.h"
#include "guidefield/planners/scenario.h"
#include "internal/progress_reporter.h"

namespace gf {
namespace {

// The comparison of the unguided walk with itself: deviation 0, no reversal.
WalkComparison Baseline(const Trajectory& unguided) { return CompareWalks(unguided, unguided); }

// The walk's mean true error, if the caller measures it.
std::optional<double> TrueError(const ComparisonOptions& options, const Trajectory& walk) {
  return options.true_error ? options.true_error(walk) : std::nullopt;
}

std::unique_ptr<Planner> Make(const GuidanceMethod& method, const Scenario& scenario,
                              const std::vector<Trajectory>& earlier) {
  return method.make_after ? method.make_after(scenario, earlier) : method.make(scenario);
}

// MeasurePrediction of both predictors on `walk`, pooled into `into`.
void AddPrediction(const ComparisonOptions& options, const Trajectory& walk,
                   std::map<std::string, PredictionError>& into) {
  for (InputPrediction p : {InputPrediction::kConstant, InputPrediction::kConstantTurn}) {
    const PredictionError e = MeasurePrediction(walk, p, options.prediction_horizon_s, options.prediction_dt_s);
    PredictionError& total = into[InputPredictionName(p)];
    const double n = static_cast<double>(total.pairs + e.pairs);
    if (n == 0.0) continue;
    total.translation_mps = (total.translation_mps * total.pairs + e.translation_mps * e.pairs) / n;
    total.rotation_dps = (total.rotation_dps * total.pairs + e.rotation_dps * e.pairs) / n;
    total.pairs += e.pairs;
  }
}

WalkComparison MeanOf(const std::vector<WalkComparison>& runs, const std::vector<double>& pooled_step_ms) {
  WalkComparison m;
  const double n = static_cast<double>(runs.size());
  for (const WalkComparison& c : runs) {
    m.mean_phi += c.mean_phi / n;
    m.max_phi += c.max_phi / n;
    m.mean_phi_unguided += c.mean_phi_unguided / n;
    m.reversal_fraction += c.reversal_fraction / n;
    m.mean_deviation_m += c.mean_deviation_m / n;
    m.final_deviation_m += c.final_deviation_m / n;
    m.final_heading_difference_deg += c.final_heading_difference_deg / n;
    m.mean_correction += c.mean_correction / n;
    m.max_step_correction_m = std::max(m.max_step_correction_m, c.max_step_correction_m);
    m.max_step_correction_deg = std::max(m.max_step_correction_deg, c.max_step_correction_deg);
    m.chatter_per_s += c.chatter_per_s / n;
    m.blocked_fraction += c.blocked_fraction / n;
    m.capped_fraction += c.capped_fraction / n;
  }
  // The true error's mean only if every walk has one.
  bool all_true = !runs.empty(), all_true_unguided = !runs.empty();
  double sum_true = 0.0, sum_true_unguided = 0.0;
  for (const WalkComparison& c : runs) {
    all_true = all_true && c.mean_true_error.has_value();
    all_true_unguided = all_true_unguided && c.mean_true_error_unguided.has_value();
    sum_true += c.mean_true_error.value_or(0.0) / n;
    sum_true_unguided += c.mean_true_error_unguided.value_or(0.0) / n;
  }
  if (all_true) m.mean_true_error = sum_true;
  if (all_true_unguided) m.mean_true_error_unguided = sum_true_unguided;
  std::vector<double> steps = pooled_step_ms;
  std::sort(steps.begin(), steps.end());
  if (!steps.empty()) {
    m.step_ms_median = steps[steps.size() / 2];
    m.step_ms_p99 = steps[std::min(steps.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * steps.size())) - 1)];
  }
  return m;
}

}  // namespace

SimulationOptions GuidedSimulationOptions(const ComparisonOptions& options) {
  SimulationOptions guided;
  guided.dt_s = options.dt_s;
  guided.texture = TextureSelection::kBest;
  return guided;
}

ComparisonResult RunComparison(const std::vector<GuidanceMethod>& methods, const FieldSource& values,
                               const MotionModel& motion, const ViewJudge& judge,
                               const ComparisonOptions& options) {
  if (options.walks < 1) throw InputError("comparison: walks must be at least 1 (got " + std::to_string(options.walks) + ")");
  ComparisonResult result;
  const SimulationOptions guided_options = GuidedSimulationOptions(options);
  SimulationOptions unguided_options = guided_options;
  unguided_options.texture = TextureSelection::kNearest;
  // The paper's two scenes, one method at a time (timings undisturbed).
  std::vector<std::pair<std::string, std::shared_ptr<Scenario>>> paper;
  if (options.paper_scenes) paper = {{"scene1", MakeScene1Scenario()}, {"scene2", MakeScene2Scenario()}};
  for (const auto& [name, scenario] : paper) {
    NoGuidance none(values);
    const Trajectory unguided = Simulate(*scenario, none, motion, judge, unguided_options);
    result.walks[name][kUnguidedMethod] = unguided;
    AddPrediction(options, unguided, result.prediction[name]);
    const std::optional<double> unguided_error = TrueError(options, unguided);
    result.table[name][kUnguidedMethod] = Baseline(unguided);
    result.table[name][kUnguidedMethod].mean_true_error = unguided_error;
    result.table[name][kUnguidedMethod].mean_true_error_unguided = unguided_error;
    std::vector<Trajectory> earlier = {unguided};
    for (const GuidanceMethod& method : methods) {
      const auto planner = Make(method, *scenario, earlier);
      const Trajectory guided = Simulate(*scenario, *planner, motion, judge, guided_options);
      earlier.push_back(guided);
      result.walks[name][method.name] = guided;
      result.table[name][method.name] = CompareWalks(guided, unguided);
      result.table[name][method.name].mean_true_error = TrueError(options, guided);
      result.table[name][method.name].mean_true_error_unguided = unguided_error;
    }
  }
  // The batch: walk n from RandomWalkablePoses(seed)[n] with inputs seeded seed + n.
  const std::vector<Pose> starts = RandomWalkablePosesOrFail(motion.GetScene(), motion.GetRaycaster(),
                                                             static_cast<std::size_t>(options.walks), options.seed,
                                                             "comparison walks");
  const std::size_t n_methods = methods.size() + 1;
  std::vector<std::vector<WalkComparison>> per_walk(starts.size(), std::vector<WalkComparison>(n_methods));
  std::vector<std::vector<std::vector<double>>> step_ms(starts.size(), std::vector<std::vector<double>>(n_methods));
  std::vector<Trajectory> unguided_walks(starts.size());
  ProgressReporter progress(options.progress, "comparison walks", starts.size());
  tbb::parallel_for(std::size_t(0), starts.size(), [&](std::size_t w) {
    const auto scenario = MakeRandomWalk(starts[w], options.seed + w);
    NoGuidance none(values);
    const Trajectory unguided = Simulate(*scenario, none, motion, judge, unguided_options);
    unguided_walks[w] = unguided;
    per_walk[w][0] = Baseline(unguided);
    const std::optional<double> unguided_error = TrueError(options, unguided);
    per_walk[w][0].mean_true_error = per_walk[w][0].mean_true_error_unguided = unguided_error;
    for (const TrajectoryRow& r : unguided.rows) step_ms[w][0].push_back(r.step_us * 1e-3);
    std::vector<Trajectory> earlier = {unguided};
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const auto planner = Make(methods[m], *scenario, earlier);
      const Trajectory guided = Simulate(*scenario, *planner, motion, judge, guided_options);
      earlier.push_back(guided);
      per_walk[w][m + 1] = CompareWalks(guided, unguided);
      per_walk[w][m + 1].mean_true_error = TrueError(options, guided);
      per_walk[w][m + 1].mean_true_error_unguided = unguided_error;
      for (const TrajectoryRow& r : guided.rows) step_ms[w][m + 1].push_back(r.step_us * 1e-3);
    }
    progress.Advance();
  });
  progress.Finish();
  for (const Trajectory& unguided : unguided_walks) AddPrediction(options, unguided, result.prediction["batch"]);
  for (std::size_t m = 0; m < n_methods; ++m) {
    const std::string name = m == 0 ? kUnguidedMethod : methods[m - 1].name;
    std::vector<WalkComparison> runs;
    std::vector<double> pooled;
    for (std::size_t w = 0; w < starts.size(); ++w) {
      runs.push_back(per_walk[w][m]);
      pooled.insert(pooled.end(), step_ms[w][m].begin(), step_ms[w][m].end());
      result.batch_mean_phi[name].push_back(per_walk[w][m].mean_phi);
    }
    result.table["batch"][name] = MeanOf(runs, pooled);
  }
  return result;
}

}  // namespace gf
