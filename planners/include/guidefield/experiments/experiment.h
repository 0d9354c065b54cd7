// guidefield — the paper's experiment (Sect. 4.2): one scenario walked with
// and without guidance, compared, and drawn as the paper's Fig. 6 and 7.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/field/field.h"
#include "guidefield/planners/guidance.h"
#include "guidefield/planners/simulation.h"

namespace gf {

struct ExperimentResult {
  Trajectory guided;
  Trajectory unguided;
  WalkComparison comparison;
};

// Walks `scenario` twice: under `planner` with the best texture, and with no
// guidance and the nearest camera's texture.
ExperimentResult RunExperiment(const Scenario& scenario, Planner& planner, const FieldSource& field_for_unguided,
                               const MotionModel& motion, const ViewJudge& judge, double dt_s);

// Writes into `directory`: trajectory.csv (the guided walk, or the unguided
// one if `guided_is_primary` is false), trajectory_guided.csv,
// trajectory_unguided.csv, phi_t.csv with phi_t.svg/png (Fig. 6b/7b),
// paths.png over a Φ slice at the start heading with the cameras (Fig.
// 6a/7a), views_guided_tN.png and views_unguided_tN.png at t = 0, 1, 2, ...
// s (Fig. 6c/7c), and comparison.json.
void WriteExperiment(const std::string& directory, const ExperimentResult& result, const FieldEvaluator& evaluator,
                     bool guided_is_primary, const ProgressCallback& progress);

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

// batch.csv (one row per walk) and batch.gp with batch.svg/png: the
// distributions of the mean-Φ reduction and of the mean deviation.
void WriteBatch(const std::string& directory, const std::vector<BatchWalk>& walks);

}  // namespace gf
