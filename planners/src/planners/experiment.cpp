#include "guidefield/planners/experiment.h"

#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "guidefield/raycast/walkable.h"
#include "internal/progress_reporter.h"

namespace gf {

namespace {
// The guided and the unguided walk differ only in the texture shown.
SimulationOptions WalkOptions(double dt_s, TextureSelection texture) {
  SimulationOptions options;
  options.dt_s = dt_s;
  options.texture = texture;
  return options;
}
}  // namespace

Trajectory SimulateGuided(const Scenario& scenario, Planner& planner, const MotionModel& motion,
                          const ViewJudge& judge, double dt_s) {
  return Simulate(scenario, planner, motion, judge, WalkOptions(dt_s, TextureSelection::kBest));
}

Trajectory SimulateUnguided(const Scenario& scenario, const FieldSource& field_for_unguided,
                            const MotionModel& motion, const ViewJudge& judge, double dt_s) {
  NoGuidance none(field_for_unguided);
  return Simulate(scenario, none, motion, judge, WalkOptions(dt_s, TextureSelection::kNearest));
}

ExperimentResult RunExperiment(const Scenario& scenario, Planner& planner, const FieldSource& field_for_unguided,
                               const MotionModel& motion, const ViewJudge& judge, double dt_s) {
  ExperimentResult result;
  result.guided = SimulateGuided(scenario, planner, motion, judge, dt_s);
  result.unguided = SimulateUnguided(scenario, field_for_unguided, motion, judge, dt_s);
  result.comparison = CompareWalks(result.guided, result.unguided);
  return result;
}

void BatchOptions::Validate(const std::string& context) const {
  if (walks < 1 || walks > 100000) throw InputError(context + ": walks must be in [1, 100000]");
  if (!(std::isfinite(duration_s) && duration_s > 0.0 && duration_s <= 3600.0)) {
    throw InputError(context + ": duration must be in (0, 3600] seconds");
  }
  SimulationOptions sim;
  sim.dt_s = dt_s;
  sim.StepCount(duration_s, context);
}

std::vector<BatchWalk> RunBatch(const std::function<std::unique_ptr<Planner>()>& make_planner,
                                const FieldSource& values, const MotionModel& motion, const ViewJudge& judge,
                                const BatchOptions& options) {
  options.Validate("batch");
  const std::vector<Pose> starts = RandomWalkablePosesOrFail(motion.GetScene(), motion.GetRaycaster(),
                                                             static_cast<std::size_t>(options.walks), options.seed,
                                                             "random walks");
  std::vector<BatchWalk> walks(starts.size());
  ProgressReporter progress(options.progress, "random walks", starts.size());
  tbb::parallel_for(std::size_t(0), starts.size(), [&](std::size_t n) {
    const auto scenario = MakeRandomWalk(starts[n], options.seed + n, options.duration_s);
    const auto planner = make_planner();
    const ExperimentResult result = RunExperiment(*scenario, *planner, values, motion, judge, options.dt_s);
    walks[n].start = starts[n];
    walks[n].comparison = result.comparison;
    walks[n].mean_phi_reduction = result.comparison.mean_phi_unguided - result.comparison.mean_phi;
    progress.Advance();
  });
  progress.Finish();
  return walks;
}

}  // namespace gf
