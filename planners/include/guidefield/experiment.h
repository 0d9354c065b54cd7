// guidefield — the paper's experiment (Sect. 4.2): one scenario walked with
// and without guidance, compared, and drawn as the paper's Fig. 6 and 7.
#pragma once

#include <string>
#include <vector>

#include "guidefield/field.h"
#include "guidefield/guidance.h"
#include "guidefield/simulation.h"

namespace gf {

struct ExperimentResult {
  Trajectory guided;
  Trajectory unguided;
  WalkComparison comparison;
};

// Walks `scenario` twice: under `planner` with the best texture, and with no
// guidance and the nearest camera's texture.
ExperimentResult RunExperiment(const Scenario& scenario, Planner& planner, const FieldSource& field_for_unguided,
                               const MotionModel& motion, const FieldEvaluator& evaluator, double dt_s);

// Writes into `directory`: trajectory.csv (the guided walk, or the unguided
// one if `guided_is_primary` is false), trajectory_guided.csv,
// trajectory_unguided.csv, phi_t.csv with phi_t.svg/png (Fig. 6b/7b),
// paths.png over a Φ slice at the start heading with the cameras (Fig.
// 6a/7a), views_guided_tN.png and views_unguided_tN.png at t = 0, 1, 2, ...
// s (Fig. 6c/7c), and comparison.json.
void WriteExperiment(const std::string& directory, const ExperimentResult& result, const FieldEvaluator& evaluator,
                     bool guided_is_primary, bool progress);

}  // namespace gf
