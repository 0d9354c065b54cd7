// guidefield — the offline problem searched globally: dynamic programming
// on a lattice of offsets from the visitor's own path (Bellman, "Dynamic
// Programming", Princeton University Press, 1957).
//
// The offline bound (offline.h) is a local solve: started from a few walks,
// it finds the best of the basins they lie in. This search looks at every
// path of a lattice instead, so that "no planner does better than this" can
// be measured rather than argued. The problem is the offline bound's
// (OptimizeOfflineBound: no end condition): the input sampled at
// N = max(1, round(DurationS() / dt_knot)) knots along the input's
// own rollout (MakeOfflineProblem), corrections bounded per component to
// ±max_correction_mps and ±max_correction_dps, so the pose at knot k is
//   s_k = s_k^input + e_k,   e_k = dt·Σ_{j<k} u_j.
// e_k is restricted to the lattice h·(i, j) in position and h_θ·l in heading,
// h = max_correction_mps·dt and h_θ = max_correction_dps·dt, |i|, |j| ≤
// P = min(max_deviation_m / h, N) and |l| ≤ H = min(max_heading_deviation_deg
// / h_θ, N) (an index moves by at most 1 per knot), and each
// knot moves each index by −1, 0 or +1 (27 moves): exactly the corrections
// 0 and ±bound per component, so every lattice path is a plan the offline
// bound could make. A diagonal move asks for √2 × max_correction_mps as a
// vector, more than the visitor's cap; played back (OfflinePlanner, offline.h)
// it is held to the cap, so the walk then lags the path. At a price μ (Φ per
// metre) the search returns the path minimising
//   V(μ) = (1/N) Σ_{k=1..N} [ Φ(s_k) + μ·|e_k|_xy ]
// over every lattice path (the mean of Φ plus μ times the mean deviation),
// where Φ(s) is the judge's view of the best texture (the guided view,
// TextureSelection::kBest). A state is forbidden where the body cannot
// stand (given a motion model: out of bounds or nearer a surface than
// body_radius_m + skin_m) and, with forbid_reversal, where its Φ is above
// the unguided view's at the same knot (the nearest camera's texture at
// s_k^input): a reversal at a knot.
//
// Why a front of prices: V(μ) − μ·D is below the mean Φ of every lattice
// path whose mean deviation is ≤ D (weak duality), so the largest of these
// over the prices swept bounds from below the mean Φ any lattice path
// reaches within a deviation budget D; likewise (V(μ) − P) / μ bounds from
// below the mean deviation of any lattice path whose mean Φ is ≤ P
// (LatticeLowerBoundPhi, LatticeLowerBoundDeviation). These are bounds on
// the lattice problem, at the knots: the continuum's paths lie between the
// lattice's points and Φ between the knots, so they are a measurement at
// that resolution, not a proof for the continuum; played back (OfflinePlanner
// in gf::Simulate) each path is a walk judged at every step like any other.
//
// Cost: Φ is evaluated once per reachable, standing state (at knot k the
// indices are at most k), in parallel; each price is then a pass of 27
// moves over the N·(2P + 1)²·(2H + 1) states the tables hold, without any
// further evaluation.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/field/view_judge.h"
#include "guidefield/planners/motion.h"
#include "guidefield/planners/offline.h"
#include "guidefield/planners/scenario.h"
#include "guidefield/planners/simulation.h"

namespace gf {

// The most states a lattice may hold, N·(2P + 1)²·(2H + 1) (its tables are
// that large, and each reachable state is one view judged: 4e6 views of
// 160 × 120 take about an hour on two cores).
inline constexpr double kMaxLatticeStates = 4e6;

struct LatticeOptions {
  double dt_knot_s = 0.1;  // time between the lattice's layers, seconds
  // The correction's bounds per component (m/s, °/s); with dt_knot_s they
  // set the spacing of the lattice.
  double max_correction_mps = kPerceptualCapMps;
  double max_correction_dps = kPerceptualCapDps;
  double max_deviation_m = 0.2;             // the lattice's half-width per position axis, metres
  double max_heading_deviation_deg = 30.0;  // its half-width in heading, degrees
  bool forbid_reversal = false;             // no knot's view worse than the unguided one's
  ProgressCallback progress;                // the states' evaluation (core/progress.h); empty: silent
  // Throws InputError naming `context` for a knot spacing, bound or
  // half-width that is not finite and > 0 (a half-width below one spacing
  // leaves that axis fixed at 0).
  void Validate(const std::string& context) const;
};

// One lattice path: the minimiser of V(price).
struct LatticeWalk {
  double price = 0.0;             // μ, Φ per metre of mean deviation
  double mean_phi = 0.0;          // (1/N) Σ_{k=1..N} Φ(s_k): the lattice's own measure, at the knots
  double mean_deviation_m = 0.0;  // (1/N) Σ_{k=1..N} |e_k|_xy
  bool feasible = true;           // false if every path meets a forbidden state (then no plan)
  OfflinePlan plan;               // the path as a plan (corrections, poses, input poses), for OfflinePlanner
};

class LatticeSearch {
 public:
  // Evaluates Φ on every reachable state of `scenario`'s lattice with
  // `judge` (thread-safe; it must outlive the constructor only). `motion`
  // (may be null: nothing is forbidden for standing) gives the walls and
  // bounds. Throws InputError for invalid options, what MakeOfflineProblem
  // rejects, or a lattice of more than kMaxLatticeStates states.
  LatticeSearch(const ViewJudge& judge, const Scenario& scenario, const MotionModel* motion,
                const LatticeOptions& options);

  // The lattice path minimising V(price); throws InputError for a price
  // that is not finite and ≥ 0. Deterministic: ties keep the first move in
  // a fixed order.
  LatticeWalk Solve(double price_phi_per_m) const;

  const LatticeOptions& Options() const { return options_; }
  int Knots() const { return knots_; }
  std::size_t EvaluatedStates() const { return evaluated_; }
  int PositionSteps() const { return position_steps_; }  // |i|, |j| ≤ this
  int HeadingSteps() const { return heading_steps_; }    // |l| ≤ this
  double PositionSpacingM() const { return spacing_m_; }
  double HeadingSpacingDeg() const { return spacing_deg_; }
  // Φ of the unguided view at knot k = 0 … N (nearest texture at s_k^input).
  const std::vector<double>& UnguidedPhi() const { return unguided_phi_; }

 private:
  std::size_t Index(int i, int j, int l) const;
  std::string scenario_name_;
  LatticeOptions options_;
  LookaheadProblem problem_;
  std::vector<Pose> input_poses_;  // N + 1
  int knots_ = 0;
  int position_steps_ = 0, heading_steps_ = 0;
  double spacing_m_ = 0.0, spacing_deg_ = 0.0;
  std::size_t evaluated_ = 0;
  std::vector<double> unguided_phi_;
  // phi_[k − 1][Index(i, j, l)]: Φ at knot k, +inf where forbidden or not reachable.
  std::vector<std::vector<double>> phi_;
};

// The largest V(μ) − μ·D over `front` (walks from Solve, feasible ones
// counted): below the mean Φ of every lattice path with mean deviation ≤ D.
// Throws InputError for no feasible walk or D not finite and ≥ 0.
double LatticeLowerBoundPhi(const std::vector<LatticeWalk>& front, double deviation_m);
// The largest (V(μ) − P) / μ over the feasible walks of `front` with μ > 0,
// and 0 if none is larger: below the mean deviation of every lattice path
// with mean Φ ≤ P. Throws InputError for P not finite.
double LatticeLowerBoundDeviation(const std::vector<LatticeWalk>& front, double mean_phi);

// A price of the sweep: the lattice's path, and that path played back as a
// walk (OfflinePlanner with kOfflineBoundTrackingGainPerS, as compare plays
// the offline bound, through gf::SimulateGuided: every step judged, against
// LatticeSweep::unguided).
struct LatticePoint {
  LatticeWalk lattice;
  bool played = false;  // false for an infeasible lattice path (nothing to play)
  WalkComparison walk;  // against LatticeSweep::unguided
  Trajectory guided;    // the played-back walk
};

struct LatticeSweep {
  Trajectory unguided;               // the walk without guidance every point is compared with
  std::vector<LatticePoint> points;  // in the order of the prices
};

// Solve at every price of `prices` and play each path back through `motion`
// with `judge` at steps of dt_s; `values` answers the planner's Φ (as the
// offline bound's exact source) and the unguided walk's, which is simulated
// once. Prices are solved in turn and played back in parallel; the result is
// the same for any thread count.
// Throws InputError for no prices, a price Solve rejects, or dt_s not in
// (0, 1].
LatticeSweep SweepLattice(const LatticeSearch& search, const std::vector<double>& prices, const Scenario& scenario,
                          const FieldSource& values, const MotionModel& motion, const ViewJudge& judge, double dt_s);

}  // namespace gf
