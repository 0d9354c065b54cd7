// guidefield — the paper's experiment (Sect. 4.2): one scenario walked with
// and without guidance and compared; and batches of seeded random walks.
// Their files and pictures (the paper's Fig. 6 and 7) are written by
// guidefield::experiments (experiments/write_experiment.h).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/planners/guidance.h"
#include "guidefield/planners/simulation.h"

namespace gf {

struct ExperimentResult {
  Trajectory guided;
  Trajectory unguided;
  WalkComparison comparison;
};

// Walks `scenario` twice: under `planner` with the best texture
// (SimulateGuided), and with no guidance and the nearest camera's texture
// (SimulateUnguided).
ExperimentResult RunExperiment(const Scenario& scenario, Planner& planner, const FieldSource& field_for_unguided,
                               const MotionModel& motion, const ViewJudge& judge, double dt_s);

// The two halves of RunExperiment, for callers that compare many guided walks
// with one unguided walk of the same scenario (it depends on no planner).
Trajectory SimulateGuided(const Scenario& scenario, Planner& planner, const MotionModel& motion,
                          const ViewJudge& judge, double dt_s);
Trajectory SimulateUnguided(const Scenario& scenario, const FieldSource& field_for_unguided,
                            const MotionModel& motion, const ViewJudge& judge, double dt_s);


// N seeded random walks, each with and without guidance (batch statistics).
struct BatchOptions {
  int walks = 100;
  std::uint64_t seed = 1;
  double duration_s = 4.0;
  double dt_s = 1.0 / 90.0;
  ProgressCallback progress;  // how far the work got (core/progress.h); empty: silent
  void Validate(const std::string& context) const;
};

struct BatchWalk {
  Pose start;
  WalkComparison comparison;
  double mean_phi_reduction = 0.0;  // unguided mean Φ − guided mean Φ (positive: guidance helped)
};

// Walk n starts at the n-th of RandomWalkablePoses(seed) and follows
// MakeRandomWalk(start, seed + n). `make_planner` makes one planner per walk
// (walks run in parallel); the unguided walks use `values`.
std::vector<BatchWalk> RunBatch(const std::function<std::unique_ptr<Planner>()>& make_planner,
                                const FieldSource& values, const MotionModel& motion, const ViewJudge& judge,
                                const BatchOptions& options);


}  // namespace gf
