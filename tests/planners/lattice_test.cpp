// The lattice search (planners/lattice.h) against every path of a small
// lattice enumerated by hand: its minimum, its reversal rule, its plan and
// its lower bounds.
#include "guidefield/planners/lattice.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/raycast/raycaster.h"
#include "guidefield/scenes/bathhouse.h"
#include "test_fields.h"

namespace gf {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The guided view's Φ (best texture) varies with position and heading; the
// unguided view's (nearest texture) is the best one's plus a ripple in x, so
// that some states are worse than the own path's view and some better.
class RippleJudge final : public ViewJudge {
 public:
  static double Best(const Pose& p) {
    const double turn = AngleDifferenceDegrees(p.theta_deg, 40.0);
    return 0.05 + 0.02 * std::sin(9.0 * p.x_m + 1.0) * std::cos(7.0 * p.y_m) + 1e-5 * turn * turn;
  }
  static double Nearest(const Pose& p) { return Best(p) + 0.003 * std::sin(40.0 * p.x_m) + 0.001; }
  ViewScore JudgeView(const Pose& pose, TextureSelection selection) const override {
    const double best = Best(pose);
    return selection == TextureSelection::kBest ? ViewScore{best, 0, best} : ViewScore{Nearest(pose), 1, best};
  }
};

// From (1, 1) heading 30°, 0.5 m/s along x and 0.2 m/s along y, turning at
// 10 °/s, for 0.3 s: 3 knots of 0.1 s; the lattice is one step (0.02 m,
// 1.5°) each way, so it has 27^3 move sequences to enumerate.
test::ConstantInput ThreeKnots() { return test::ConstantInput({1.0, 1.0, 30.0}, {0.5, 0.2, 10.0}, 0.3); }

LatticeOptions OneStepLattice() {
  LatticeOptions o;
  o.dt_knot_s = 0.1;
  o.max_correction_mps = 0.2;
  o.max_correction_dps = 15.0;
  o.max_deviation_m = 0.02;
  o.max_heading_deviation_deg = 1.5;
  return o;
}

struct Enumerated {
  double mean_phi = 0.0, mean_deviation_m = 0.0;
  bool reverses = false;  // some knot's guided view is worse than the own path's
};

// Every path of the lattice, by brute force: three moves of −1, 0, +1 per
// index, staying within one step; Φ and the own path's view evaluated here,
// from the input integrated by hand.
std::vector<Enumerated> EveryPath() {
  const Pose start{1.0, 1.0, 30.0};
  const double dt = 0.1, h = 0.02, h_deg = 1.5;
  std::vector<Enumerated> paths;
  for (int code = 0; code < 27 * 27 * 27; ++code) {
    std::array<int, 3> e{0, 0, 0};
    Enumerated path;
    bool inside = true;
    int c = code;
    for (int k = 1; k <= 3 && inside; ++k, c /= 27) {
      const int m = c % 27;
      e = {e[0] + m / 9 - 1, e[1] + m / 3 % 3 - 1, e[2] + m % 3 - 1};
      if (std::abs(e[0]) > 1 || std::abs(e[1]) > 1 || std::abs(e[2]) > 1) inside = false;
      const Pose own{start.x_m + 0.5 * dt * k, start.y_m + 0.2 * dt * k, start.theta_deg + 10.0 * dt * k};
      const Pose at{own.x_m + h * e[0], own.y_m + h * e[1], own.theta_deg + h_deg * e[2]};
      const double phi = RippleJudge::Best(at);
      path.mean_phi += phi / 3.0;
      path.mean_deviation_m += h * std::hypot(e[0], e[1]) / 3.0;
      path.reverses = path.reverses || phi > RippleJudge::Nearest(own);
    }
    if (inside) paths.push_back(path);
  }
  return paths;
}

double LeastPrice(const std::vector<Enumerated>& paths, double price, bool skip_reversing) {
  double least = kInf;
  for (const Enumerated& p : paths) {
    if (skip_reversing && p.reverses) continue;
    least = std::min(least, p.mean_phi + price * p.mean_deviation_m);
  }
  return least;
}

TEST(Lattice, SolveFindsTheLeastPriceOfEveryPathEnumerated) {
  const RippleJudge judge;
  const test::ConstantInput scenario = ThreeKnots();
  const LatticeSearch search(judge, scenario, nullptr, OneStepLattice());
  ASSERT_EQ(search.Knots(), 3);
  EXPECT_EQ(search.EvaluatedStates(), 3u * 27u);  // every index within one step from knot 1 on
  const std::vector<Enumerated> paths = EveryPath();
  ASSERT_EQ(paths.size(), 4913u);  // 17^3: per axis 17 walks of 3 steps within one step of 0
  for (double price : {0.0, 0.3, 1.0, 3.0, 100.0}) {
    SCOPED_TRACE(price);
    const LatticeWalk walk = search.Solve(price);
    ASSERT_TRUE(walk.feasible);
    EXPECT_NEAR(walk.mean_phi + price * walk.mean_deviation_m, LeastPrice(paths, price, false), 1e-12);
  }
  // The premise: free of a price the best path moves, and is better than
  // the path that never moves (Φ along the own path, by hand); at a high
  // price it does not move.
  double still = 0.0;
  for (int k = 1; k <= 3; ++k) still += RippleJudge::Best({1.0 + 0.05 * k, 1.0 + 0.02 * k, 30.0 + k}) / 3.0;
  EXPECT_GT(search.Solve(0.0).mean_deviation_m, 0.0);
  EXPECT_LT(search.Solve(0.0).mean_phi, still - 1e-4);
  EXPECT_EQ(search.Solve(100.0).mean_deviation_m, 0.0);
}

TEST(Lattice, ThePlanIsThePathScoredWithCorrectionsOnTheBounds) {
  const RippleJudge judge;
  const test::ConstantInput scenario = ThreeKnots();
  const LatticeSearch search(judge, scenario, nullptr, OneStepLattice());
  const LatticeWalk walk = search.Solve(0.0);
  const OfflinePlan& plan = walk.plan;
  ASSERT_EQ(plan.corrections.size(), 3u);
  ASSERT_EQ(plan.poses.size(), 4u);
  ASSERT_EQ(plan.input_poses.size(), 4u);
  double mean_phi = 0.0, mean_deviation = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const Velocity& u = plan.corrections[k];
    for (double c : {u.vx_mps, u.vy_mps}) EXPECT_TRUE(c == 0.0 || std::fabs(c) == 0.2) << c;
    EXPECT_TRUE(u.omega_dps == 0.0 || std::fabs(u.omega_dps) == 15.0) << u.omega_dps;
    // The own path integrated by hand, and the plan's pose scored by the judge.
    const double t = 0.1 * static_cast<double>(k + 1);
    EXPECT_NEAR(plan.input_poses[k + 1].x_m, 1.0 + 0.5 * t, 1e-12);
    EXPECT_NEAR(plan.input_poses[k + 1].y_m, 1.0 + 0.2 * t, 1e-12);
    const Pose& p = plan.poses[k + 1];
    mean_phi += RippleJudge::Best(p) / 3.0;
    mean_deviation += std::hypot(p.x_m - plan.input_poses[k + 1].x_m, p.y_m - plan.input_poses[k + 1].y_m) / 3.0;
  }
  EXPECT_NEAR(mean_phi, walk.mean_phi, 1e-9);
  EXPECT_NEAR(mean_deviation, walk.mean_deviation_m, 1e-12);
  EXPECT_GT(walk.mean_deviation_m, 0.0);
}

TEST(Lattice, NoReversalSkipsEveryPathThroughAWorseView) {
  const RippleJudge judge;
  const test::ConstantInput scenario = ThreeKnots();
  LatticeOptions options = OneStepLattice();
  options.forbid_reversal = true;
  const LatticeSearch search(judge, scenario, nullptr, options);
  const std::vector<Enumerated> paths = EveryPath();
  for (double price : {0.5, 1.0, 3.0}) {
    SCOPED_TRACE(price);
    const LatticeWalk walk = search.Solve(price);
    ASSERT_TRUE(walk.feasible);
    EXPECT_NEAR(walk.mean_phi + price * walk.mean_deviation_m, LeastPrice(paths, price, true), 1e-12);
    // The premise: the rule changes the answer.
    EXPECT_GT(LeastPrice(paths, price, true), LeastPrice(paths, price, false) + 1e-6);
  }
}

// A view the own path's beats everywhere: no path is left.
class EverythingWorseJudge final : public ViewJudge {
 public:
  ViewScore JudgeView(const Pose&, TextureSelection selection) const override {
    return selection == TextureSelection::kBest ? ViewScore{0.2, 0, 0.2} : ViewScore{0.1, 1, 0.2};
  }
};

TEST(Lattice, NoPathLeftIsReportedInfeasible) {
  const EverythingWorseJudge judge;
  const test::ConstantInput scenario = ThreeKnots();
  LatticeOptions options = OneStepLattice();
  options.forbid_reversal = true;
  const LatticeSearch search(judge, scenario, nullptr, options);
  const LatticeWalk walk = search.Solve(0.0);
  EXPECT_FALSE(walk.feasible);
  EXPECT_TRUE(walk.plan.corrections.empty());
  EXPECT_THROW(LatticeLowerBoundPhi({walk}, 0.1), InputError);
  EXPECT_EQ(LatticeLowerBoundDeviation({walk}, 0.05), 0.0);
}

TEST(Lattice, LowerBoundsHoldForEveryPathAndAreTightOnTheFront) {
  const RippleJudge judge;
  const test::ConstantInput scenario = ThreeKnots();
  const LatticeSearch search(judge, scenario, nullptr, OneStepLattice());
  std::vector<LatticeWalk> front;
  for (double price : {0.0, 0.1, 0.3, 1.0, 3.0}) front.push_back(search.Solve(price));
  const std::vector<Enumerated> paths = EveryPath();
  for (double budget : {0.0, 0.005, 0.01, 0.015, 0.02, 0.03}) {
    SCOPED_TRACE(budget);
    double least = kInf;
    for (const Enumerated& p : paths) {
      if (p.mean_deviation_m <= budget + 1e-15) least = std::min(least, p.mean_phi);
    }
    EXPECT_LE(LatticeLowerBoundPhi(front, budget), least + 1e-12);
  }
  for (double target : {0.04, 0.045, 0.05, 0.06}) {
    SCOPED_TRACE(target);
    double least = kInf;
    for (const Enumerated& p : paths) {
      if (p.mean_phi <= target) least = std::min(least, p.mean_deviation_m);
    }
    ASSERT_LT(least, kInf);  // some path reaches the target
    EXPECT_LE(LatticeLowerBoundDeviation(front, target), least + 1e-12);
  }
  // At a front walk's own deviation the bound is that walk's Φ, which some
  // path reaches: the bound is tight there (weak duality with equality).
  for (const LatticeWalk& w : front) {
    if (w.price == 0.0) continue;
    EXPECT_NEAR(LatticeLowerBoundPhi(front, w.mean_deviation_m), w.mean_phi, 1e-12);
  }
}

// Beside the bathhouse's east bound (x ≤ 5.75): walking north along
// x = 5.74 from y = 4 (open floor, 0.27 m from the east wall), the offsets
// 0.02 m east leave the bounds, and the search neither evaluates them nor
// walks there, though Φ (falling to the east) would pay for it.
class EastIsBetterJudge final : public ViewJudge {
 public:
  ViewScore JudgeView(const Pose& pose, TextureSelection) const override {
    const double phi = 1.0 - 0.1 * pose.x_m;
    return ViewScore{phi, 0, phi};
  }
};

TEST(Lattice, WallsAndBoundsForbidTheStatesWhereTheBodyCannotStand) {
  const Scene scene = MakeBathhouse();
  const Raycaster raycaster(scene.GetMesh());
  const MotionModel motion(scene, raycaster);
  const EastIsBetterJudge judge;
  const test::ConstantInput scenario({5.74, 4.0, 90.0}, {0.0, 0.5, 0.0}, 0.3);
  const LatticeSearch search(judge, scenario, &motion, OneStepLattice());
  const LatticeSearch free_search(judge, scenario, nullptr, OneStepLattice());
  ASSERT_EQ(free_search.EvaluatedStates(), 81u);
  // Of each knot's 27 states the 9 at x = 5.76 are out of bounds; the
  // others (x = 5.72, 5.74) clear every surface.
  EXPECT_EQ(search.EvaluatedStates(), 54u);
  const LatticeWalk walk = search.Solve(0.0);
  ASSERT_TRUE(walk.feasible);
  const double need_m = motion.Options().body_radius_m + motion.Options().skin_m;
  for (std::size_t k = 1; k < walk.plan.poses.size(); ++k) {
    const Pose& p = walk.plan.poses[k];
    EXPECT_LE(p.x_m, 5.75 + 1e-9);
    EXPECT_TRUE(motion.IsWalkable(p.x_m, p.y_m));
    EXPECT_GE(motion.SignedClearance(p.x_m, p.y_m), need_m);
  }
  // Without walls the same price takes the body east, out of bounds.
  EXPECT_GT(free_search.Solve(0.0).plan.poses.back().x_m, 5.75);

  // Standing still 0.2 m west of the object near (5.4, 3): within the bounds,
  // the states nearer it than the body's radius (and skin) are forbidden too.
  const test::ConstantInput still({5.18, 3.0, 0.0}, {0.0, 0.0, 0.0}, 0.3);
  std::size_t standing = 0, too_close = 0;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      const double x = 5.18 + 0.02 * i, y = 3.0 + 0.02 * j;
      const bool stands = motion.IsWalkable(x, y) && motion.SignedClearance(x, y) >= need_m;
      standing += stands ? 1 : 0;
      too_close += !stands && motion.IsWalkable(x, y) ? 1 : 0;
    }
  }
  ASSERT_GT(too_close, 0u);  // the premise: some in-bounds state is too close
  EXPECT_EQ(LatticeSearch(judge, still, &motion, OneStepLattice()).EvaluatedStates(), 3u * 3u * standing);
}

TEST(Lattice, RefusesBadOptionsAndTooManyStates) {
  const RippleJudge judge;
  const test::ConstantInput scenario = ThreeKnots();
  LatticeOptions bad = OneStepLattice();
  bad.dt_knot_s = 0.0;
  EXPECT_THROW(LatticeSearch(judge, scenario, nullptr, bad), InputError);
  bad = OneStepLattice();
  bad.max_deviation_m = std::nan("");
  EXPECT_THROW(LatticeSearch(judge, scenario, nullptr, bad), InputError);
  // 4 s at 0.1 s with 100 m and 180° of lattice each way: the steps are
  // held to the 40 knots, and 40 × 81² × 81 = 21,257,640 states are still
  // above kMaxLatticeStates (without the hold, 5000 steps would not fit an int's box).
  LatticeOptions huge = OneStepLattice();
  huge.max_deviation_m = 100.0;
  huge.max_heading_deviation_deg = 180.0;
  const test::ConstantInput long_walk({1.0, 1.0, 0.0}, {0.5, 0.0, 0.0}, 4.0);
  EXPECT_THROW(LatticeSearch(judge, long_walk, nullptr, huge), InputError);
  const LatticeSearch search(judge, scenario, nullptr, OneStepLattice());
  EXPECT_THROW(search.Solve(-1.0), InputError);
  EXPECT_THROW(search.Solve(std::nan("")), InputError);
}

}  // namespace
}  // namespace gf
