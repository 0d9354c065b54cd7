// guidefield — the files and charts of a comparison of guidance methods
// (planners/comparison.h runs it).
#pragma once

#include <string>

#include "guidefield/core/progress.h"
#include "guidefield/field/field.h"
#include "guidefield/planners/comparison.h"

namespace gf {

// summary.json with, for each scenario and method, the keys mean_phi,
// max_phi, reversal_fraction, mean_deviation_m, final_deviation_m,
// mean_correction, chatter_per_s, step_ms_median, step_ms_p99; phi_t_<scene>.csv
// and charts; walk_<scene>_<method>.csv, each walk's rows (the columns of
// WriteTrajectoryCsv; method "none" is the unguided walk); paths_<scene>.png
// over Φ; batch_mean_phi.csv and its chart.
void WriteComparison(const std::string& directory, const ComparisonResult& result, const FieldEvaluator& evaluator,
                     const ProgressCallback& progress);

}  // namespace gf
