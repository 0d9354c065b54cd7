#include "guidefield/experiments/write_lattice.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "guidefield/viz/report.h"
#include "internal/files.h"
#include "internal/stringprintf.h"

namespace gf {

void WriteLatticeFront(const std::string& directory, const LatticeSearch& search, const LatticeSweep& sweep,
                       const LatticeQuestions& questions) {
  const std::vector<LatticePoint>& points = sweep.points;
  MakeDirectories(directory);
  std::ostringstream csv;
  csv.precision(9);
  csv << "price_phi_per_m,lattice_mean_phi,lattice_mean_deviation_m,walk_mean_phi,walk_mean_deviation_m,"
         "walk_reversal_fraction,feasible\n";
  nlohmann::ordered_json front = nlohmann::ordered_json::array();
  std::vector<LatticeWalk> walks;
  for (const LatticePoint& p : points) {
    const LatticeWalk& w = p.lattice;
    walks.push_back(w);
    nlohmann::ordered_json row = {{"price_phi_per_m", w.price}, {"feasible", w.feasible}};
    if (w.feasible) {
      row["lattice_mean_phi"] = w.mean_phi;
      row["lattice_mean_deviation_m"] = w.mean_deviation_m;
      // How far the path went: at the lattice's half-widths, they bind.
      double furthest_m = 0.0, furthest_deg = 0.0;
      for (std::size_t k = 0; k < w.plan.poses.size(); ++k) {
        const Pose& a = w.plan.poses[k];
        const Pose& b = w.plan.input_poses[k];
        furthest_m = std::max({furthest_m, std::fabs(a.x_m - b.x_m), std::fabs(a.y_m - b.y_m)});
        furthest_deg = std::max(furthest_deg, std::fabs(AngleDifferenceDegrees(a.theta_deg, b.theta_deg)));
      }
      row["lattice_furthest_axis_m"] = furthest_m;
      row["lattice_furthest_heading_deg"] = furthest_deg;
    }
    if (p.played) {
      row["walk_mean_phi"] = p.walk.mean_phi;
      row["walk_mean_deviation_m"] = p.walk.mean_deviation_m;
      row["walk_reversal_fraction"] = p.walk.reversal_fraction;
      csv << w.price << ',' << w.mean_phi << ',' << w.mean_deviation_m << ',' << p.walk.mean_phi << ','
          << p.walk.mean_deviation_m << ',' << p.walk.reversal_fraction << ",1\n";
    } else {
      csv << w.price << ",,,,,,0\n";
    }
    front.push_back(row);
  }
  WriteFileAtomically(directory + "/front.csv", csv.str());
  const bool any_played = std::any_of(points.begin(), points.end(), [](const LatticePoint& p) { return p.played; });
  // gnuplot has nothing to draw when no price found a path.
  if (any_played) {
    WriteLineChart(directory, "front", "front.csv", "Mean Phi against mean deviation, one point per price",
                   "mean deviation (m)", "mean Phi", {{2, "lattice (at the knots)", 3}, {4, "played back (every step)", 5}});
  }

  // Φ(t) of every played-back walk beside the unguided one's, and each walk's
  // rows, so that where a walk is worse than the unguided view can be seen.
  if (any_played) {
    std::ostringstream phi_t;
    phi_t.precision(9);
    phi_t << "t,unguided";
    for (std::size_t n = 0; n < points.size(); ++n) {
      if (points[n].played) phi_t << ",price_" << points[n].lattice.price;
    }
    phi_t << '\n';
    const std::vector<TrajectoryRow>& own = sweep.unguided.rows;
    for (std::size_t k = 0; k < own.size(); ++k) {
      phi_t << own[k].t_s << ',' << own[k].phi;
      for (const LatticePoint& p : points) {
        if (p.played) phi_t << ',' << p.guided.rows[std::min(k, p.guided.rows.size() - 1)].phi;
      }
      phi_t << '\n';
    }
    WriteFileAtomically(directory + "/phi_t.csv", phi_t.str());
    std::vector<ChartSeries> series = {{2, "unguided"}};
    int column = 3;
    for (const LatticePoint& p : points) {
      if (!p.played) continue;
      series.push_back({column++, StringPrintf("price %g", p.lattice.price)});
    }
    WriteLineChart(directory, "phi_t", "phi_t.csv", "Phi of the view over time, one walk per price", "t (s)",
                   "Phi of the rendered view", series);
    for (std::size_t n = 0; n < points.size(); ++n) {
      if (points[n].played) WriteTrajectoryCsv(directory + "/walk_" + std::to_string(n) + ".csv", points[n].guided);
    }
  }

  nlohmann::ordered_json summary;
  summary["lattice"] = {{"knots", search.Knots()},
                        {"position_spacing_m", search.PositionSpacingM()},
                        {"heading_spacing_deg", search.HeadingSpacingDeg()},
                        {"position_steps", search.PositionSteps()},
                        {"heading_steps", search.HeadingSteps()},
                        {"evaluated_states", search.EvaluatedStates()},
                        {"forbid_reversal", search.Options().forbid_reversal}};
  double unguided = 0.0;
  const std::vector<double>& own = search.UnguidedPhi();
  for (std::size_t k = 1; k < own.size(); ++k) unguided += own[k] / static_cast<double>(own.size() - 1);
  summary["unguided_mean_phi"] = unguided;
  summary["front"] = front;
  const bool any_feasible = std::any_of(walks.begin(), walks.end(), [](const LatticeWalk& w) { return w.feasible; });
  // A question asked of a lattice with no path is answered as such.
  if (questions.at_deviation_m && !any_feasible) {
    summary["deviation_budget"] = {{"at_deviation_m", *questions.at_deviation_m}, {"infeasible", true}};
  }
  if (questions.at_mean_phi && !any_feasible) {
    summary["phi_target"] = {{"at_mean_phi", *questions.at_mean_phi}, {"infeasible", true}};
  }
  if (questions.at_deviation_m && any_feasible) {
    const double d = *questions.at_deviation_m;
    nlohmann::ordered_json answer = {{"at_deviation_m", d}, {"lower_bound_mean_phi", LatticeLowerBoundPhi(walks, d)}};
    const LatticePoint* best = nullptr;
    for (const LatticePoint& p : points) {
      if (p.played && p.walk.mean_deviation_m <= d && (best == nullptr || p.walk.mean_phi < best->walk.mean_phi)) best = &p;
    }
    if (best != nullptr) {
      answer["best_walk_within"] = {{"price_phi_per_m", best->lattice.price},
                                    {"walk_mean_phi", best->walk.mean_phi},
                                    {"walk_mean_deviation_m", best->walk.mean_deviation_m},
                                    {"walk_reversal_fraction", best->walk.reversal_fraction}};
    }
    summary["deviation_budget"] = answer;
  }
  if (questions.at_mean_phi && any_feasible) {
    summary["phi_target"] = {{"at_mean_phi", *questions.at_mean_phi},
                             {"lower_bound_deviation_m", LatticeLowerBoundDeviation(walks, *questions.at_mean_phi)}};
  }
  WriteFileAtomically(directory + "/summary.json", summary.dump(2) + "\n");
}

}  // namespace gf
