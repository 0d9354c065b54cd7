// Microbenchmarks of one guidance step, side by side in one run: greedy
// Eq. 4–5 against the look-ahead planner (Ceres and sampling solvers, the
// default H = 1 s, 10 knots), on the global surrogate of the reference
// bathhouse scene and, as `compare` runs them, anchored each step to the
// exact gradient with the wall barrier (…Anchored; …AnchoredLinear with
// the linear deviation price at λ_dev 0.12; …AnchoredEvery3 asking the exact
// source every third step), one thread. Besides
// the mean, each reports the median and p99 of its steps (counters
// median_us, p99_us), the figures the 90 Hz budget is stated in. Each iteration is one step of a walk at
// 0.83 m/s along the heading, warm-started from the step before, with the
// visitor 5 cm off their own path (so the deviation and reversal terms are
// live); the walk restarts from the next random pose every 90 steps (1 s).
//
//   build/bin/guidefield_planner_bench
//
// The surrogate is fitted once, outside the timed loop (about 10 s).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "bench_fixtures.h"
#include "guidefield/planners/clearance.h"
#include "guidefield/planners/guidance.h"
#include "guidefield/planners/lookahead.h"
#include "guidefield/scenes/bathhouse.h"
#include "guidefield/sources/analytic_field.h"
#include "guidefield/sources/sampling.h"
#include "guidefield/store/fingerprint.h"

namespace {

constexpr double kDtS = 1.0 / 90.0;
constexpr double kPi = 3.14159265358979323846;

struct Fixture {
  gf::Scene scene = gf::MakeBathhouse();
  std::unique_ptr<gf::FieldEvaluator> field;
  std::unique_ptr<gf::GlobalSurrogate> global;
  std::vector<gf::Pose> starts;
  std::unique_ptr<gf::AnalyticField> analytic;
  std::unique_ptr<gf::MotionModel> motion;
  std::unique_ptr<gf::ClearanceMap> walls;
  Fixture() {
    field = gf::bench::OneThreadField(scene);
    const gf::DirectField direct(*field);
    global = gf::bench::FitGlobal(scene, *field, direct, gf::FieldFingerprint(scene, field->Options()));
    starts = gf::RandomWalkablePoses(scene, field->GetRaycaster(), 64, 3);
    analytic = std::make_unique<gf::AnalyticField>(*field);
    motion = std::make_unique<gf::MotionModel>(scene, field->GetRaycaster());
    walls = std::make_unique<gf::ClearanceMap>(*motion);
  }
};

Fixture& Get() {
  static Fixture fixture;
  return fixture;
}

// Steps `planner` along straight walks from the fixture's starts.
void StepAlongWalks(benchmark::State& state, gf::Planner& planner) {
  Fixture& f = Get();
  std::size_t walk = 0;
  int step = 0;
  gf::Pose pose = f.starts[0];
  std::vector<double> step_us;
  for (auto _ : state) {
    if (step == 90) {
      step = 0;
      walk = (walk + 1) % f.starts.size();
      pose = f.starts[walk];
      planner.Reset();
    }
    const double heading = pose.theta_deg * kPi / 180.0;
    const gf::Velocity input{0.83 * std::cos(heading), 0.83 * std::sin(heading), 0.0};
    gf::OwnPath own{{pose.x_m - 0.05, pose.y_m, pose.theta_deg}, input};
    const auto start = std::chrono::steady_clock::now();
    const gf::PlannerOutput out = planner.Step({pose, step * kDtS, own}, input);
    step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    benchmark::DoNotOptimize(out);
    pose.x_m += out.output.vx_mps * kDtS;
    pose.y_m += out.output.vy_mps * kDtS;
    pose.theta_deg = gf::WrapDegrees(pose.theta_deg + out.output.omega_dps * kDtS);
    ++step;
  }
  std::sort(step_us.begin(), step_us.end());
  if (!step_us.empty()) {
    state.counters["median_us"] = step_us[step_us.size() / 2];
    state.counters["p99_us"] = step_us[std::min(step_us.size() - 1, step_us.size() * 99 / 100)];
  }
}

void BM_Step_Greedy(benchmark::State& state) {
  gf::GuidanceOptions options;
  options.alpha = 20.0;
  gf::GreedyGuidance greedy(*Get().global, options);
  StepAlongWalks(state, greedy);
}

// The same greedy step on the exact gradient: one 160 × 120 cast with its
// gradient per step (the default source of `simulate` and `batch`).
void BM_Step_GreedyAnalytic(benchmark::State& state) {
  gf::GuidanceOptions options;
  options.alpha = 20.0;
  const gf::AnalyticField analytic(*Get().field);
  gf::GreedyGuidance greedy(analytic, options);
  StepAlongWalks(state, greedy);
}

void BM_Step_PlannedCeres(benchmark::State& state) {
  gf::LookaheadPlanner planner(*Get().global, {});
  StepAlongWalks(state, planner);
}

void BM_Step_PlannedSampling(benchmark::State& state) {
  gf::LookaheadOptions options;
  options.solver = gf::LookaheadSolver::kSampling;
  gf::LookaheadPlanner planner(*Get().global, options);
  StepAlongWalks(state, planner);
}

// As compare runs them: the global surrogate anchored each step to the
// exact gradient (one 160 × 120 analytic cast), rollouts paying the walls.
void StepAnchored(benchmark::State& state, const gf::LookaheadOptions& options) {
  gf::LookaheadPlanner planner(*Get().global, Get().analytic.get(), Get().walls.get(), options);
  StepAlongWalks(state, planner);
}

void BM_Step_PlannedCeresAnchored(benchmark::State& state) { StepAnchored(state, {}); }

void BM_Step_PlannedSamplingAnchored(benchmark::State& state) {
  gf::LookaheadOptions options;
  options.solver = gf::LookaheadSolver::kSampling;
  StepAnchored(state, options);
}

// The same at 300 °/m, the default before issue 14's fifth session, side by
// side with the default now (200 °/m): heading three halves as cheap.
gf::LookaheadOptions OldHeadingPrice(gf::LookaheadSolver solver) {
  gf::LookaheadOptions options;
  options.solver = solver;
  options.degrees_per_metre = 300.0;
  return options;
}

void BM_Step_PlannedCeresAnchored300(benchmark::State& state) { StepAnchored(state, OldHeadingPrice(gf::LookaheadSolver::kCeres)); }

void BM_Step_PlannedSamplingAnchored300(benchmark::State& state) { StepAnchored(state, OldHeadingPrice(gf::LookaheadSolver::kSampling)); }

// The exact source asked every third step (exact_interval_s = 3/90 s,
// compare --exact-interval 0.0333): the anchor kept between, so two steps in
// three make no analytic cast.
gf::LookaheadOptions ExactEveryThirdStep(gf::LookaheadSolver solver) {
  gf::LookaheadOptions options;
  options.solver = solver;
  options.exact_interval_s = 3.0 * kDtS;
  return options;
}

void BM_Step_PlannedCeresAnchoredEvery3(benchmark::State& state) { StepAnchored(state, ExactEveryThirdStep(gf::LookaheadSolver::kCeres)); }

void BM_Step_PlannedSamplingAnchoredEvery3(benchmark::State& state) { StepAnchored(state, ExactEveryThirdStep(gf::LookaheadSolver::kSampling)); }

// The linear deviation price (compare --deviation-price linear --lambda-dev
// 0.12): the same step plus one pass over the knots for the weights.
gf::LookaheadOptions LinearPrice(gf::LookaheadSolver solver) {
  gf::LookaheadOptions options;
  options.solver = solver;
  options.deviation_price = gf::DeviationPrice::kLinear;
  options.lambda_dev = 0.12;
  return options;
}

void BM_Step_PlannedCeresAnchoredLinear(benchmark::State& state) { StepAnchored(state, LinearPrice(gf::LookaheadSolver::kCeres)); }

void BM_Step_PlannedSamplingAnchoredLinear(benchmark::State& state) { StepAnchored(state, LinearPrice(gf::LookaheadSolver::kSampling)); }

}  // namespace

BENCHMARK(BM_Step_Greedy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_GreedyAnalytic)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedCeres)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedSampling)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedCeresAnchored)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedSamplingAnchored)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedCeresAnchored300)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedSamplingAnchored300)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedCeresAnchoredEvery3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedSamplingAnchoredEvery3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedCeresAnchoredLinear)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step_PlannedSamplingAnchoredLinear)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
