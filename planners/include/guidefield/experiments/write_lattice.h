// guidefield — the files and chart of a lattice search's front of prices
// (planners/lattice.h runs it).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "guidefield/planners/lattice.h"

namespace gf {

// What a front is asked about: the lower bounds at a deviation budget and
// at a mean Φ (LatticeLowerBoundPhi, LatticeLowerBoundDeviation).
struct LatticeQuestions {
  std::optional<double> at_deviation_m;
  std::optional<double> at_mean_phi;
};

// Writes into `directory`: front.csv (one row per price: price_phi_per_m,
// lattice_mean_phi, lattice_mean_deviation_m, walk_mean_phi,
// walk_mean_deviation_m, walk_reversal_fraction, feasible), front.gp with
// front.svg/png (mean Φ against mean deviation, the lattice's and the
// played-back walks'; not drawn if no price found a path), phi_t.csv with
// phi_t.svg/png (Φ of the view over time: the unguided walk and each
// played-back walk, one column per price), walk_N.csv (the played-back walk
// of the N-th price, 0-based, with trajectory.csv's columns), and summary.json:
// the lattice (knots, spacings,
// steps, evaluated_states, forbid_reversal), unguided_mean_phi (its knots
// 1 … N), the front (each path's furthest offset per position axis and in
// heading too: at the half-widths they bind), and for each question asked lower_bound_mean_phi
// (with at_deviation_m and best_walk_within: the least played-back mean Φ
// among the walks within that deviation, if any) or lower_bound_deviation_m
// (with at_mean_phi); either is "infeasible": true where no price found a path.
void WriteLatticeFront(const std::string& directory, const LatticeSearch& search, const LatticeSweep& sweep,
                       const LatticeQuestions& questions);

}  // namespace gf
