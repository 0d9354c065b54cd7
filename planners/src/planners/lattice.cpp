#include "guidefield/planners/lattice.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "guidefield/planners/experiment.h"
#include "internal/check.h"
#include "internal/progress_reporter.h"
#include "lookahead_cost.h"

namespace gf {
namespace {

constexpr double kForbidden = std::numeric_limits<double>::infinity();

// The lattice's steps per axis: how many spacings fit in the half-width
// (the small slack keeps an exact multiple, such as 0.2 m at 0.02 m, whole),
// and no more than the knots: an index moves by at most 1 per knot, so
// steps beyond them are never reached (and a huge half-width is no int).
int Steps(double half_width, double spacing, int knots) {
  return static_cast<int>(std::min(std::floor(half_width / spacing + 1e-9), static_cast<double>(knots)));
}

// A lattice state by its indices.
struct Offset {
  int i = 0, j = 0, l = 0;
};

// Move m (0 … 26) changes each index by −1, 0 or +1: (m / 9, m / 3 % 3, m % 3) − 1.
Offset MoveOf(int m) { return {m / 9 - 1, m / 3 % 3 - 1, m % 3 - 1}; }

}  // namespace

void LatticeOptions::Validate(const std::string& context) const {
  const double positive[] = {dt_knot_s, max_correction_mps, max_correction_dps, max_deviation_m,
                             max_heading_deviation_deg};
  for (double v : positive) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw InputError(context + ": the knot spacing, correction bounds and half-widths must be finite numbers > 0");
    }
  }
}

LatticeSearch::LatticeSearch(const ViewJudge& judge, const Scenario& scenario, const MotionModel* motion,
                             const LatticeOptions& options)
    : scenario_name_(scenario.Name()), options_(options) {
  options_.Validate("lattice");
  OfflineOptions offline;
  offline.dt_knot_s = options_.dt_knot_s;
  offline.max_correction_mps = options_.max_correction_mps;
  offline.max_correction_dps = options_.max_correction_dps;
  problem_ = MakeOfflineProblem(scenario, offline);
  knots_ = static_cast<int>(problem_.input.size());
  const double dt = options_.dt_knot_s;
  detail::Rollout(problem_, dt, nullptr, input_poses_);
  Pose start = problem_.start;
  start.theta_deg = WrapDegrees(start.theta_deg);
  input_poses_.insert(input_poses_.begin(), start);

  spacing_m_ = options_.max_correction_mps * dt;
  spacing_deg_ = options_.max_correction_dps * dt;
  position_steps_ = Steps(options_.max_deviation_m, spacing_m_, knots_);
  heading_steps_ = Steps(options_.max_heading_deviation_deg, spacing_deg_, knots_);
  const int nxy = 2 * position_steps_ + 1, nl = 2 * heading_steps_ + 1;
  // The tables hold every state of every knot's box: they are what memory
  // and each price's pass cost, so they are what is limited.
  const double held = static_cast<double>(knots_) * nxy * nxy * nl;
  if (held > kMaxLatticeStates) {
    throw InputError("lattice: scenario " + scenario_name_ + ": " + std::to_string(static_cast<long long>(held)) +
                     " states, more than " + std::to_string(static_cast<long long>(kMaxLatticeStates)) +
                     "; use a coarser knot spacing or narrower half-widths");
  }
  const std::size_t per_knot = static_cast<std::size_t>(nxy) * nxy * nl;

  // The states reachable at each knot: every index at most k.
  std::vector<std::pair<int, Offset>> states;
  double reachable = 0.0;
  for (int k = 1; k <= knots_; ++k) {
    const double a = 2.0 * std::min(k, position_steps_) + 1.0, b = 2.0 * std::min(k, heading_steps_) + 1.0;
    reachable += a * a * b;
  }
  states.reserve(static_cast<std::size_t>(reachable));
  for (int k = 1; k <= knots_; ++k) {
    const int p = std::min(k, position_steps_), h = std::min(k, heading_steps_);
    for (int i = -p; i <= p; ++i) {
      for (int j = -p; j <= p; ++j) {
        for (int l = -h; l <= h; ++l) states.push_back({k, {i, j, l}});
      }
    }
  }

  // Where the body may stand, once per knot and position (not per heading).
  std::vector<std::vector<std::uint8_t>> stands(static_cast<std::size_t>(knots_),
                                                std::vector<std::uint8_t>(static_cast<std::size_t>(nxy) * nxy, 1));
  if (motion != nullptr) {
    const double need_m = motion->Options().body_radius_m + motion->Options().skin_m;
    tbb::parallel_for(0, knots_ * nxy * nxy, [&](int n) {
      const int k = n / (nxy * nxy) + 1, i = (n / nxy) % nxy - position_steps_, j = n % nxy - position_steps_;
      if (std::max(std::abs(i), std::abs(j)) > k) return;
      const Pose& own = input_poses_[static_cast<std::size_t>(k)];
      const double x = own.x_m + i * spacing_m_, y = own.y_m + j * spacing_m_;
      const bool ok = motion->IsWalkable(x, y) && motion->SignedClearance(x, y) >= need_m;
      stands[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>((i + position_steps_) * nxy + j + position_steps_)] =
          ok ? 1 : 0;
    });
  }

  unguided_phi_.resize(static_cast<std::size_t>(knots_) + 1);
  tbb::parallel_for(0, knots_ + 1, [&](int k) {
    unguided_phi_[static_cast<std::size_t>(k)] =
        judge.JudgeView(input_poses_[static_cast<std::size_t>(k)], TextureSelection::kNearest).phi;
  });

  phi_.assign(static_cast<std::size_t>(knots_), std::vector<double>(per_knot, kForbidden));
  ProgressReporter progress(options_.progress, "lattice states", states.size());
  std::vector<std::uint8_t> evaluated(states.size(), 0);
  tbb::parallel_for(std::size_t{0}, states.size(), [&](std::size_t n) {
    const auto& [k, o] = states[n];
    const std::size_t column = static_cast<std::size_t>((o.i + position_steps_) * nxy + o.j + position_steps_);
    if (stands[static_cast<std::size_t>(k - 1)][column] != 0) {
      const Pose& own = input_poses_[static_cast<std::size_t>(k)];
      const Pose pose{own.x_m + o.i * spacing_m_, own.y_m + o.j * spacing_m_,
                      WrapDegrees(own.theta_deg + o.l * spacing_deg_)};
      const double phi = judge.JudgeView(pose, TextureSelection::kBest).phi;
      const bool reverses = options_.forbid_reversal && phi > unguided_phi_[static_cast<std::size_t>(k)];
      if (!reverses) phi_[static_cast<std::size_t>(k - 1)][Index(o.i, o.j, o.l)] = phi;
      evaluated[n] = 1;
    }
    progress.Advance();
  });
  progress.Finish();
  for (std::uint8_t e : evaluated) evaluated_ += e;
}

std::size_t LatticeSearch::Index(int i, int j, int l) const {
  const int nxy = 2 * position_steps_ + 1, nl = 2 * heading_steps_ + 1;
  return (static_cast<std::size_t>(i + position_steps_) * nxy + static_cast<std::size_t>(j + position_steps_)) * nl +
         static_cast<std::size_t>(l + heading_steps_);
}

LatticeWalk LatticeSearch::Solve(double price_phi_per_m) const {
  if (!std::isfinite(price_phi_per_m) || price_phi_per_m < 0.0) {
    throw InputError("lattice: the price must be a finite number >= 0 (phi per metre)");
  }
  const int p = position_steps_, h = heading_steps_;
  const std::size_t per_knot = phi_.empty() ? 0 : phi_.front().size();
  // cost[s]: the least Σ [Φ + μ·|e|] of a path from the start to s at knot k;
  // move[k − 1][s]: the move (0 … 26) that reached it.
  std::vector<double> before(per_knot, kForbidden), after(per_knot, kForbidden);
  before[Index(0, 0, 0)] = 0.0;
  std::vector<std::vector<std::uint8_t>> move(static_cast<std::size_t>(knots_), std::vector<std::uint8_t>(per_knot, 0));
  for (int k = 1; k <= knots_; ++k) {
    const std::vector<double>& phi = phi_[static_cast<std::size_t>(k - 1)];
    std::vector<std::uint8_t>& came = move[static_cast<std::size_t>(k - 1)];
    std::fill(after.begin(), after.end(), kForbidden);
    for (int i = -p; i <= p; ++i) {
      for (int j = -p; j <= p; ++j) {
        const double price = price_phi_per_m * spacing_m_ * std::hypot(i, j);
        for (int l = -h; l <= h; ++l) {
          const std::size_t s = Index(i, j, l);
          if (phi[s] == kForbidden) continue;
          double best = kForbidden;
          std::uint8_t best_move = 0;
          for (int m = 0; m < 27; ++m) {
            // The state before, one move back: (i, j, l) − MoveOf(m).
            const Offset d = MoveOf(m);
            const int pi = i - d.i, pj = j - d.j, pl = l - d.l;
            if (std::abs(pi) > p || std::abs(pj) > p || std::abs(pl) > h) continue;
            const double c = before[Index(pi, pj, pl)];
            if (c < best) {
              best = c;
              best_move = static_cast<std::uint8_t>(m);
            }
          }
          if (best == kForbidden) continue;
          after[s] = best + phi[s] + price;
          came[s] = best_move;
        }
      }
    }
    before.swap(after);
  }

  LatticeWalk walk;
  walk.price = price_phi_per_m;
  const auto end = std::min_element(before.begin(), before.end());
  if (end == before.end() || *end == kForbidden) {
    walk.feasible = false;
    return walk;
  }
  // Back from the best end state to the start.
  std::vector<Offset> path(static_cast<std::size_t>(knots_) + 1);
  std::size_t s = static_cast<std::size_t>(end - before.begin());
  const int nxy = 2 * p + 1, nl = 2 * h + 1;
  for (int k = knots_; k >= 1; --k) {
    Offset o{static_cast<int>(s / nl) / nxy - p, static_cast<int>(s / nl) % nxy - p, static_cast<int>(s % nl) - h};
    path[static_cast<std::size_t>(k)] = o;
    const int m = move[static_cast<std::size_t>(k - 1)][s];
    const Offset d = MoveOf(m);
    s = Index(o.i - d.i, o.j - d.j, o.l - d.l);
  }
  GF_CHECK(s == Index(0, 0, 0));

  OfflinePlan& plan = walk.plan;
  plan.scenario = scenario_name_;
  plan.options.dt_knot_s = options_.dt_knot_s;
  plan.options.max_correction_mps = options_.max_correction_mps;
  plan.options.max_correction_dps = options_.max_correction_dps;
  plan.dt_s = options_.dt_knot_s;
  plan.problem = problem_;
  plan.input_poses = input_poses_;
  const double dt = options_.dt_knot_s;
  std::vector<double> x;
  for (int k = 0; k < knots_; ++k) {
    plan.knot_times.push_back(k * dt);
    const Offset& a = path[static_cast<std::size_t>(k)];
    const Offset& b = path[static_cast<std::size_t>(k) + 1];
    // Each move is 0 or ±1 spacing: the correction is 0 or ±bound exactly.
    const Velocity u{(b.i - a.i) * options_.max_correction_mps, (b.j - a.j) * options_.max_correction_mps,
                     (b.l - a.l) * options_.max_correction_dps};
    plan.corrections.push_back(u);
    x.insert(x.end(), {u.vx_mps, u.vy_mps, u.omega_dps});
    const double phi = phi_[static_cast<std::size_t>(k)][Index(b.i, b.j, b.l)];
    walk.mean_phi += phi / knots_;
    walk.mean_deviation_m += spacing_m_ * std::hypot(b.i, b.j) / knots_;
  }
  detail::Rollout(problem_, dt, x.data(), plan.poses);
  plan.poses.insert(plan.poses.begin(), input_poses_.front());
  return walk;
}

double LatticeLowerBoundPhi(const std::vector<LatticeWalk>& front, double deviation_m) {
  if (!std::isfinite(deviation_m) || deviation_m < 0.0) {
    throw InputError("lattice: the deviation budget must be a finite number >= 0 m");
  }
  double bound = -kForbidden;
  for (const LatticeWalk& w : front) {
    if (!w.feasible) continue;
    bound = std::max(bound, w.mean_phi + w.price * (w.mean_deviation_m - deviation_m));
  }
  if (bound == -kForbidden) throw InputError("lattice: no feasible lattice path to bound with");
  return bound;
}

double LatticeLowerBoundDeviation(const std::vector<LatticeWalk>& front, double mean_phi) {
  if (!std::isfinite(mean_phi)) throw InputError("lattice: the mean phi must be a finite number");
  double bound = 0.0;
  for (const LatticeWalk& w : front) {
    if (!w.feasible || w.price <= 0.0) continue;
    bound = std::max(bound, (w.mean_phi + w.price * w.mean_deviation_m - mean_phi) / w.price);
  }
  return bound;
}

LatticeSweep SweepLattice(const LatticeSearch& search, const std::vector<double>& prices, const Scenario& scenario,
                          const FieldSource& values, const MotionModel& motion, const ViewJudge& judge, double dt_s) {
  if (prices.empty()) throw InputError("lattice: no prices to sweep");
  SimulationOptions{dt_s}.Validate("lattice: the playback's step");
  LatticeSweep sweep;
  sweep.points.resize(prices.size());
  for (std::size_t n = 0; n < prices.size(); ++n) sweep.points[n].lattice = search.Solve(prices[n]);  // validates each
  const bool any_feasible = std::any_of(sweep.points.begin(), sweep.points.end(),
                                        [](const LatticePoint& p) { return p.lattice.feasible; });
  if (!any_feasible) return sweep;  // nothing to play, nothing to compare with
  sweep.unguided = SimulateUnguided(scenario, values, motion, judge, dt_s);
  tbb::parallel_for(std::size_t{0}, prices.size(), [&](std::size_t n) {
    LatticePoint& point = sweep.points[n];
    if (!point.lattice.feasible) return;
    OfflinePlanner planner(values, point.lattice.plan, kOfflineBoundTrackingGainPerS);
    point.guided = SimulateGuided(scenario, planner, motion, judge, dt_s);
    point.walk = CompareWalks(point.guided, sweep.unguided);
    point.played = true;
  });
  return sweep;
}

}  // namespace gf
