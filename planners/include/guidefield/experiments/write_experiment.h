// guidefield — the files and pictures of the paper's experiment and of
// batches of walks (planners/experiment.h runs them).
#pragma once

#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/field/field.h"
#include "guidefield/planners/experiment.h"

namespace gf {

// Writes into `directory`: trajectory.csv (the guided walk, or the unguided
// one if `guided_is_primary` is false), trajectory_guided.csv,
// trajectory_unguided.csv, phi_t.csv with phi_t.svg/png (Fig. 6b/7b),
// paths.png over a Φ slice at the start heading with the cameras (Fig.
// 6a/7a), views_guided_tN.png and views_unguided_tN.png at t = 0, 1, 2, ...
// s (Fig. 6c/7c), and comparison.json.
void WriteExperiment(const std::string& directory, const ExperimentResult& result, const FieldEvaluator& evaluator,
                     bool guided_is_primary, const ProgressCallback& progress);

// batch.csv (one row per walk) and batch.gp with batch.svg/png: the
// distributions of the mean-Φ reduction and of the mean deviation.
void WriteBatch(const std::string& directory, const std::vector<BatchWalk>& walks);

}  // namespace gf
