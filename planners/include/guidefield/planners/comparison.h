// guidefield — every guidance method on the same walks: no
// guidance, greedy Eq. 4–5, look-ahead (Ceres, sampling) and, where given,
// the offline optimum, on Scene 1, Scene 2 and a seeded batch of walks.
// Its files and charts are written by guidefield::experiments
// (experiments/write_comparison.h).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/planners/lookahead.h"
#include "guidefield/planners/planner.h"
#include "guidefield/planners/simulation.h"

namespace gf {

// A method: a name and a way to make a fresh planner for a scenario (the
// offline method plans the whole scenario when it is made).
struct GuidanceMethod {
  std::string name;
  std::function<std::unique_ptr<Planner>(const Scenario& scenario)> make;
  // Instead of `make`, when set: made after the methods listed before it
  // have walked the same scenario, given the walks so far — the unguided
  // walk first, then each earlier method's guided walk in list order — e.g.
  // an offline bound warm-started from the best of them.
  std::function<std::unique_ptr<Planner>(const Scenario& scenario, const std::vector<Trajectory>& earlier)> make_after =
      nullptr;
};

struct ComparisonOptions {
  int walks = 20;            // the batch's random walks
  // Also the paper's Scene 1 and Scene 2 (their starts are the reference
  // scene's poses; on another scene they are left out and the table has the
  // batch only).
  bool paper_scenes = true;
  std::uint64_t seed = 1;
  double dt_s = 1.0 / 90.0;
  ProgressCallback progress;  // how far the work got (core/progress.h); empty: silent
  // The mean true image error of a walk's views (on a scene with a truth:
  // guidefield::study's TruthJudge), or nullopt; empty: not measured. Called
  // from the batch's threads: must be thread-safe.
  std::function<std::optional<double>(const Trajectory&)> true_error;
  // The horizon and knot spacing at which the input predictors are measured
  // on the unguided walks (ComparisonResult::prediction).
  double prediction_horizon_s = 1.0;
  double prediction_dt_s = 0.1;
};

// Per scenario ("scene1", "scene2", "batch"), per method: how its walk
// compares with the unguided walk (for the batch, means over the walks;
// step times pooled).
using ComparisonTable = std::map<std::string, std::map<std::string, WalkComparison>>;

struct ComparisonResult {
  ComparisonTable table;
  // The walks of Scene 1 and Scene 2, per method (kUnguidedMethod = unguided).
  std::map<std::string, std::map<std::string, Trajectory>> walks;
  // Per batch walk, per method: its mean Φ.
  std::map<std::string, std::vector<double>> batch_mean_phi;
  // Per scenario, per input prediction ("constant", "constant-turn"): how
  // well it foresaw the unguided walks' input (MeasurePrediction; for the
  // batch, pooled over the walks' (row, knot) pairs).
  std::map<std::string, std::map<std::string, PredictionError>> prediction;
};

// How RunComparison simulates every guided walk: at options.dt_s, the view
// of the best texture (TextureSelection::kBest); the unguided walk is the
// same at the nearest camera's (kNearest).
SimulationOptions GuidedSimulationOptions(const ComparisonOptions& options);

ComparisonResult RunComparison(const std::vector<GuidanceMethod>& methods, const FieldSource& values,
                               const MotionModel& motion, const ViewJudge& judge,
                               const ComparisonOptions& options);


}  // namespace gf
