#include "commands.h"
#include "command_support.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "cli_util.h"
#include "guidefield/core/error.h"
#include "guidefield/experiments/write_comparison.h"
#include "guidefield/experiments/write_experiment.h"
#include "guidefield/experiments/write_lattice.h"
#include "guidefield/field/field.h"
#include "guidefield/field/slice.h"
#include "guidefield/planners/clearance.h"
#include "guidefield/planners/comparison.h"
#include "guidefield/planners/experiment.h"
#include "guidefield/planners/guidance.h"
#include "guidefield/planners/lattice.h"
#include "guidefield/planners/lookahead.h"
#include "guidefield/planners/motion.h"
#include "guidefield/planners/offline.h"
#include "guidefield/planners/owning_planner.h"
#include "guidefield/planners/scenario.h"
#include "guidefield/raycast/walkable.h"
#include "guidefield/scenes/bathhouse.h"
#include "guidefield/scenes/truth.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/store/field_store.h"
#include "guidefield/store/fingerprint.h"
#include "guidefield/study/gradient_study.h"
#include "guidefield/study/reference.h"
#include "guidefield/viz/chart.h"
#include "guidefield/viz/report.h"
#include "internal/files.h"
#include "internal/statistics.h"
#include "internal/stringprintf.h"
#include "progress_bar.h"

namespace gf::cli {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

FieldOptions MakeFieldOptions(const Scene& scene, const FieldOverrides& overrides) {
  FieldOptions options = FieldOptions::FromScene(scene);
  if (!overrides.metric.empty()) options.metric = ParseMetric(overrides.metric, "--metric");
  if (overrides.width < 0 || overrides.height < 0) throw InputError("--width/--height: must be positive");
  if (overrides.width > 0) options.view.width = overrides.width;
  if (overrides.height > 0) options.view.height = overrides.height;
  options.view.Validate("--width/--height");
  options.threads = overrides.threads;
  return options;
}

// The scene's field options, evaluated on one thread per pose (commands
// that evaluate many poses parallelise over poses instead).
FieldOptions OneThreadPerPose(const Scene& scene) {
  FieldOptions options = FieldOptions::FromScene(scene);
  options.threads = 1;
  return options;
}

nlohmann::json SampleJson(const Scene& scene, const FieldEvaluator& field, const Pose& pose,
                          const FieldSample& sample) {
  nlohmann::json out;
  out["pose"] = {pose.x_m, pose.y_m, pose.theta_deg};
  out["metric"] = MetricName(field.Options().metric);
  out["width"] = field.Options().view.width;
  out["height"] = field.Options().view.height;
  out["phi"] = sample.phi;
  out["texture"] = sample.texture;
  out["texture_name"] = scene.Cameras()[sample.texture].name;
  out["nearest_texture"] = sample.nearest_texture;
  out["nearest_texture_name"] = scene.Cameras()[sample.nearest_texture].name;
  out["phi_nearest"] = sample.phi_nearest;
  out["per_texture"] = sample.per_texture;
  out["outside_fraction"] = sample.outside_fraction;
  out["walkable"] = IsWalkable(scene, field.GetRaycaster(), pose.x_m, pose.y_m);
  return out;
}

// The gradient method named by a --gradient value.
GradientMethod GradientArg(const std::string& value) {
  return ForFlag("--gradient", [&] { return ParseGradientMethod(value); });
}

// The store of kept models for a scene file: --cache DIR, or the default
// folder beside the scene; progress bars while models are built.
FieldStore OpenStore(const FieldEvaluator& field, const std::string& scene_path, const std::string& cache_dir) {
  return FieldStore(field, FieldStore::DirectoryFor(scene_path, cache_dir), TerminalProgress());
}

// Makes a planner per walk, each over its own private gradient source (a
// fresh cache for cache-based methods), so that walks run in parallel are
// deterministic for any thread count.
std::function<std::unique_ptr<Planner>()> PrivatePlanners(FieldStore& store, GradientMethod method,
                                                          PlannerBuilder build) {
  return [&store, method, build = std::move(build)]() -> std::unique_ptr<Planner> {
    return std::make_unique<OwningPlanner>(store.MakePrivateGradientSource(method), build);
  };
}

// A scene file and its field, evaluated on one thread per pose (commands
// that evaluate many poses parallelise over poses instead).
struct SceneField {
  explicit SceneField(const std::string& path) : scene(LoadScene(path)), field(scene, OneThreadPerPose(scene)) {}
  const Scene scene;
  const FieldEvaluator field;  // refers to `scene`, declared before it
};

}  // namespace

std::vector<std::string> GradientMethodChoices() {
  std::vector<std::string> names;
  for (GradientMethod method : AllGradientMethods()) names.push_back(GradientMethodName(method));
  return names;
}

int RunScene(const SceneArgs& args) {
  if (args.kind != "bathhouse") throw InputError("scene: unknown scene '" + args.kind + "' (known: bathhouse)");
  BathhouseOptions options;
  options.seed = args.seed;
  if (args.truth) {
    TruthSceneOptions truth;
    truth.photo_width = args.photo_width;
    truth.photo_height = args.photo_height;
    truth.supersample = args.supersample;
    ForFlag("--photo-width/--photo-height/--supersample", [&] { truth.Validate("scene"); });
    truth.progress = TerminalProgress();
    StagedFolder out(args.out_dir);
    const Scene scene = WriteBathhouseWithTruth(out.Dir(), options, truth);
    out.Commit();
    std::cout << "wrote " << args.out_dir << "/scene.json: " << scene.GetMesh().FaceCount()
              << " faces (the reconstruction), " << scene.Cameras().size() << " cameras with " << args.photo_width
              << " x " << args.photo_height << " photos in photos/, the truth in truth.json (seed " << args.seed
              << ")\n";
    return 0;
  }
  const Scene scene = MakeBathhouse(options);
  StagedFolder out(args.out_dir);
  scene.Write(out.Dir(), out.Final());
  out.Commit();
  std::cout << "wrote " << args.out_dir << "/scene.json: " << scene.GetMesh().FaceCount() << " faces, "
            << scene.Cameras().size() << " cameras (seed " << args.seed << ")\n";
  return 0;
}

int RunEval(const EvalArgs& args) {
  const Pose pose = ParsePose(args.pose, "--pose");
  const auto threads = LimitThreads(args.field.threads);
  const Scene scene = LoadScene(args.scene_path);
  const FieldEvaluator field(scene, MakeFieldOptions(scene, args.field));
  const FieldSample sample = field.Evaluate(pose);
  nlohmann::json out = SampleJson(scene, field, pose, sample);
  if (!args.gradient.empty()) {
    FieldStore store = OpenStore(field, args.scene_path, args.cache_dir);
    const auto source = store.MakeGradientSource(GradientArg(args.gradient));
    const auto start = Clock::now();
    const FieldGradient g = source->Gradient(pose);
    const double seconds = SecondsSince(start);
    store.Save();
    out["gradient"] = {g.gradient.d_dx, g.gradient.d_dy, g.gradient.d_dtheta};
    out["gradient_units"] = "per metre, per metre, per degree";
    out["gradient_method"] = args.gradient;
    out["gradient_cost"] = {{"evaluations", g.cost.evaluations},
                            {"cache_hits", g.cost.cache_hits},
                            {"seconds", seconds}};
    out["gradient_confidence"] = ConfidenceName(g.confidence);
    out["gradient_error_estimate"] = g.error_estimate;
  }
  if (args.json) {
    std::cout << out.dump() << "\n";
    return 0;
  }
  std::printf("pose (%.3f m, %.3f m, %.1f deg), %s metric, %dx%d\n", pose.x_m, pose.y_m, pose.theta_deg,
              MetricName(field.Options().metric), field.Options().view.width, field.Options().view.height);
  std::printf("phi            %.6f  (texture %d, %s)\n", sample.phi, sample.texture,
              scene.Cameras()[sample.texture].name.c_str());
  std::printf("nearest camera %.6f  (texture %d, %s)\n", sample.phi_nearest, sample.nearest_texture,
              scene.Cameras()[sample.nearest_texture].name.c_str());
  std::printf("outside        %.4f of the pixels\n", sample.outside_fraction);
  if (out.contains("gradient")) {
    std::printf("gradient       (%.6g /m, %.6g /m, %.6g /deg) by %s, %s confidence, %zu evaluations, %zu cache hits\n",
                out["gradient"][0].get<double>(), out["gradient"][1].get<double>(), out["gradient"][2].get<double>(),
                args.gradient.c_str(), out["gradient_confidence"].get<std::string>().c_str(),
                out["gradient_cost"]["evaluations"].get<std::size_t>(),
                out["gradient_cost"]["cache_hits"].get<std::size_t>());
  }
  return 0;
}

int RunReference(const ReferenceArgs& args) {
  RequireWritable(args.out_path, "--out");  // before the cast of every pose
  const auto threads = LimitThreads(args.threads);
  const SceneField loaded(args.scene_path);
  ReferenceOptions reference_options;
  reference_options.progress = TerminalProgress();
  reference_options.seed = args.seed;
  reference_options.width = args.width;
  reference_options.height = args.height;
  ReferenceSet reference = ComputeReference(loaded.field, reference_options);
  reference.command = "guidefield reference --scene " + args.scene_path + " --seed " + std::to_string(args.seed) +
                      " --width " + std::to_string(args.width) + " --height " + std::to_string(args.height) +
                      " --out " + args.out_path;
  MakeParentDirectory(args.out_path);
  SaveReferenceJson(reference, args.out_path);
  std::cout << "wrote " << args.out_path << ": " << reference.poses.size() << " poses at " << reference.width << "x"
            << reference.height << "\n";
  return 0;
}

int RunGradients(const GradientsArgs& args) {
  RequireWritable(args.out_dir + "/gradients.csv", "--out");  // before any model is built
  const auto threads = LimitThreads(args.threads);
  const SceneField loaded(args.scene_path);
  const Scene& scene = loaded.scene;
  const FieldEvaluator& field = loaded.field;
  StagedFolder out(args.out_dir);
  ReferenceSet reference;
  ReferenceOptions reference_options;
  reference_options.progress = TerminalProgress();
  // A given reference is checked at its own resolution (older files are at
  // 640 × 480); a computed one is at the default.
  auto fingerprint_at = [&](int width, int height) {
    FieldOptions fine = field.Options();
    fine.view.width = width;
    fine.view.height = height;
    return FieldFingerprint(scene, fine);
  };
  if (!args.reference_path.empty()) {
    reference = LoadReferenceJson(args.reference_path);
    const std::uint64_t expected = fingerprint_at(reference.width, reference.height);
    if (reference.fingerprint != expected) {
      throw InputError(args.reference_path + ": reference made for another scene or settings (fingerprint " +
                       FingerprintHex(reference.fingerprint) + ", expected " + FingerprintHex(expected) + " at " +
                       std::to_string(reference.width) + "x" + std::to_string(reference.height) + ")");
    }
  } else {
    if (args.quick) {
      reference_options.open_poses = 6;
      reference_options.per_hard_kind = 1;
    }
    reference = ComputeReference(field, reference_options);
    reference.command = "guidefield reference --scene " + args.scene_path + " --width " +
                        std::to_string(reference_options.width) + " --height " +
                        std::to_string(reference_options.height);
    SaveReferenceJson(reference, out.Dir() + "/reference.json");
  }
  StudyOptions study;
  study.progress = TerminalProgress();
  study.quick = args.quick;
  std::vector<StudyMeasurement> detail;
  std::vector<std::string> skipped;
  const std::vector<StudyRow> rows = RunGradientStudy(field, reference, study, &detail, &skipped);
  for (const std::string& what : skipped) std::fprintf(stderr, "guidefield: skipped %s\n", what.c_str());
  WriteStudy(out.Dir(), rows, detail);
  out.Commit();
  std::printf("%-11s %-44s %10s %10s %8s %9s %9s %6s\n", "method", "parameters", "cold_us", "warm_us", "evals",
              "grad_err", "hard_err", "pareto");
  for (const StudyRow& r : rows) {
    std::printf("%-11s %-44s %10.1f %10.2f %8.1f %9.3f %9.3f %6s\n", r.method.c_str(), r.parameters.c_str(),
                r.cold_us, r.warm_us, r.evaluations, r.gradient_rel_error, r.hard_gradient_rel_error,
                r.pareto ? "*" : "");
  }
  std::cout << "wrote " << args.out_dir << "/gradients.csv, gradients_detail.csv, gradients.gp"
            << (GnuplotAvailable() ? ", gradients.svg, gradients.png" : " (no gnuplot: no pictures)") << "\n";
  return 0;
}

int RunView(const ViewArgs& args) {
  const Pose pose = ParsePose(args.pose, "--pose");
  RequireExtension(args.out_path, ".png", "--out");
  RequireWritable(args.out_path, "--out");
  const auto threads = LimitThreads(args.field.threads);
  const Scene scene = LoadScene(args.scene_path);
  const FieldEvaluator field(scene, MakeFieldOptions(scene, args.field));
  const FieldSample sample = field.Evaluate(pose);
  const int texture = ChooseTexture(args.texture, sample, scene.Cameras().size());
  std::vector<std::uint8_t> outside;
  const std::vector<double> quality = field.PixelQuality(pose, texture, &outside);
  const std::string title = StringPrintf("view at (%.2f, %.2f, %.0f deg), texture %d (%s): Phi_c = %.4f", pose.x_m,
                                         pose.y_m, pose.theta_deg, texture, scene.Cameras()[texture].name.c_str(),
                                         sample.per_texture[texture]);
  MakeParentDirectory(args.out_path);
  WriteViewPng(args.out_path, quality, outside, field.Options().view.width, field.Options().view.height, title,
               field.Options().metric);
  std::cout << "wrote " << args.out_path << "\n";
  return 0;
}

int RunSlice(const SliceArgs& args) {
  if (args.min_theta == args.theta_deg.has_value()) {
    throw InputError("slice: give exactly one of --theta T and --min-theta");
  }
  RequireExtension(args.out_path, ".png", "--out");
  const std::string csv_path = std::filesystem::path(args.out_path).replace_extension(".csv").string();
  RequireWritable(args.out_path, "--out");
  RequireWritable(csv_path, "--out");
  const auto threads = LimitThreads(args.field.threads);
  const Scene scene = LoadScene(args.scene_path);
  FieldOverrides overrides = args.field;
  overrides.threads = 1;  // parallel over grid points instead
  const FieldEvaluator field(scene, MakeFieldOptions(scene, overrides));
  SliceOptions options;
  options.progress = TerminalProgress();
  options.step_m = args.step_m;
  options.theta_deg = args.theta_deg;
  options.Validate("--step/--theta", scene.Settings().bounds);
  const FieldSlice slice = ComputeSlice(field, options);
  const std::string title =
      args.theta_deg ? "Phi at theta = " + std::to_string(static_cast<int>(std::lround(*args.theta_deg))) + " deg"
                     : std::string("min over 36 headings of Phi");
  // Both files or neither.
  StagedFolder out(ParentFolder(args.out_path));
  WriteSlicePng(StagedPath(out, args.out_path), slice, scene, title);
  WriteFileAtomically(StagedPath(out, csv_path), SliceCsv(slice));
  out.Commit();
  std::cout << "wrote " << args.out_path << " and " << csv_path << " (" << slice.columns << "x" << slice.rows
            << " points)\n";
  return 0;
}

namespace {
std::unique_ptr<Scenario> MakeScenario(const std::string& name, const std::string& start) {
  if (name == "scene1") return MakeScene1Scenario();
  if (name == "scene2") return MakeScene2Scenario();
  if (std::filesystem::path(name).extension() != ".csv") {
    throw InputError("--scenario: '" + name + "' is not scene1, scene2 or a .csv file");
  }
  if (start.empty()) throw InputError("--start: a CSV scenario needs a start pose X,Y,THETA");
  return LoadScriptedScenario(name, ParsePose(start, "--start"));
}

// The paper's scenes start where the paper's bathhouse lets them; another
// scene must say where its walk starts.
void RequireWalkableStart(const Scene& scene, const Raycaster& raycaster, const Scenario& scenario,
                          const std::string& scenario_arg, const std::string& scene_path) {
  const Pose start = scenario.Start();
  if (IsWalkable(scene, raycaster, start.x_m, start.y_m)) return;
  const std::string where = StringPrintf("(%.2f m, %.2f m)", start.x_m, start.y_m);
  if (scenario_arg == "scene1" || scenario_arg == "scene2") {
    throw InputError("--scenario " + scenario_arg + ": its start " + where +
                     " is the paper's, for the reference scene, and is not walkable in " + scene_path +
                     "; walk a CSV scenario from a --start X,Y,THETA of this scene instead");
  }
  throw InputError("--start: " + std::string(where) + " is not walkable in " + scene_path +
                   " (outside the bounds, on an object or inside one)");
}

template <typename Args>
GuidanceOptions MakeGuidanceOptions(const Args& args) {
  if (args.preset != "default" && args.preset != "paper") {
    throw InputError("--preset: '" + args.preset + "' is not default or paper");
  }
  GuidanceOptions options = args.preset == "paper" ? GuidanceOptions::Paper() : GuidanceOptions{};
  if (!args.guidance_config.empty()) options = GuidanceOptions::LoadJson(args.guidance_config);
  if (args.alpha) options.alpha = *args.alpha;
  if (args.cap_mps) options.max_correction_mps = *args.cap_mps;
  if (args.cap_dps) options.max_correction_dps = *args.cap_dps;
  options.Validate("guidance options");
  return options;
}

// The default preset scales α to the field (docs/guidance.md, "Stable by
// default") unless α was given: the median correction over 64 seeded
// walkable poses is 0.1 m/s before the caps.
constexpr double kTypicalCorrectionMps = 0.1;
// The field-scaled α at 64 seeded walkable poses (options->alpha kept if the
// scene has none, or the field is flat at all of them: false then).
bool SetFieldScaledAlpha(const Scene& scene, const Raycaster& raycaster, const FieldSource& source,
                         GuidanceOptions* options) {
  const std::vector<Pose> poses = RandomWalkablePoses(scene, raycaster, 64, 7);
  if (poses.empty()) return false;
  std::size_t sloped = 0;
  options->alpha = FieldScaledAlpha(source, poses, *options, kTypicalCorrectionMps, &sloped);
  return sloped > 0;
}
template <typename Args>
void ScaleAlphaToField(const Args& args, const Scene& scene, const Raycaster& raycaster, const FieldSource& source,
                       GuidanceOptions* options) {
  if (args.preset != "default" || args.alpha || !args.guidance_config.empty()) return;
  if (!SetFieldScaledAlpha(scene, raycaster, source, options)) {
    std::fprintf(stderr,
                 "guidefield: alpha %.4g, not scaled: no slope of the field at 64 seeded walkable poses (or none walkable) "
                 "(capped at %.2f m/s and %.0f deg/s)\n",
                 options->alpha, options->max_correction_mps, options->max_correction_dps);
    return;
  }
  std::fprintf(stderr,
               "guidefield: alpha %.4g, scaled to this field (median correction %.2f m/s over 64 poses, capped at "
               "%.2f m/s and %.0f deg/s); --preset paper for the paper's constants\n",
               options->alpha, kTypicalCorrectionMps, options->max_correction_mps, options->max_correction_dps);
}
}  // namespace

int RunSimulate(const SimulateArgs& args) {
  if (args.guidance != "off" && args.guidance != "greedy") {
    throw InputError("--guidance: '" + args.guidance + "' is not off or greedy");
  }
  const std::unique_ptr<Scenario> scenario = MakeScenario(args.scenario, args.start);
  GuidanceOptions guidance_options = MakeGuidanceOptions(args);
  SimulationOptions sim;
  sim.dt_s = args.dt_s;
  sim.StepCount(scenario->DurationS(), "--scenario " + args.scenario + " at --dt");  // before any model is built
  RequireWritable(args.out_dir + "/trajectory.csv", "--out");
  const auto threads = LimitThreads(args.threads);
  const SceneField loaded(args.scene_path);
  const Scene& scene = loaded.scene;
  RequireWalkableStart(scene, loaded.field.GetRaycaster(), *scenario, args.scenario, args.scene_path);
  const FieldEvaluator& field = loaded.field;
  FieldStore store = OpenStore(field, args.scene_path, args.cache_dir);
  // A private cache: the walk must not depend on what earlier runs cached.
  const auto source = store.MakePrivateGradientSource(GradientArg(args.gradient));
  const MotionModel motion(scene, field.GetRaycaster());
  ScaleAlphaToField(args, scene, field.GetRaycaster(), *source, &guidance_options);
  GreedyGuidance greedy(*source, guidance_options);
  const ExperimentResult result = RunExperiment(*scenario, greedy, store.Direct(), motion, field, sim.dt_s);
  store.Save();
  StagedFolder out(args.out_dir);
  WriteExperiment(out.Dir(), result, field, args.guidance == "greedy", TerminalProgress());
  out.Commit();
  const WalkComparison& c = result.comparison;
  if (args.guidance == "off") {
    // The walk as the visitor makes it, with the nearest camera's texture.
    std::printf("%s without guidance, dt %.4g s, %zu steps: mean phi %.4f (nearest camera's texture)\n",
                scenario->Name().c_str(), sim.dt_s, result.unguided.rows.size(), c.mean_phi_unguided);
    std::cout << "wrote " << args.out_dir << "/trajectory.csv, phi_t.*, paths.png, views_*.png, comparison.json\n";
    return 0;
  }
  std::printf("%s, greedy guidance by %s, dt %.4g s, %zu steps\n", scenario->Name().c_str(), args.gradient.c_str(),
              sim.dt_s, result.guided.rows.size());
  std::printf("mean phi: %.4f with guidance, %.4f without; reversal fraction %.2f\n", c.mean_phi,
              c.mean_phi_unguided, c.reversal_fraction);
  std::printf("deviation from the unguided path: mean %.3f m, final %.3f m, final heading %.1f deg\n",
              c.mean_deviation_m, c.final_deviation_m, c.final_heading_difference_deg);
  std::printf("largest step correction %.4f m / %.3f deg, chatter %.1f flips/s, step %.3f ms median, %.3f ms p99\n",
              c.max_step_correction_m, c.max_step_correction_deg, c.chatter_per_s, c.step_ms_median, c.step_ms_p99);
  std::cout << "wrote " << args.out_dir << "/trajectory.csv, phi_t.*, paths.png, views_*.png, comparison.json\n";
  return 0;
}

int RunBatch(const BatchArgs& args) {
  GuidanceOptions guidance_options = MakeGuidanceOptions(args);
  BatchOptions batch;
  batch.progress = TerminalProgress();
  batch.walks = args.walks;
  batch.seed = args.seed;
  batch.dt_s = args.dt_s;
  batch.Validate("--walks/--dt");
  RequireWritable(args.out_dir + "/batch.csv", "--out");  // before any model is built
  const auto threads = LimitThreads(args.threads);
  const SceneField loaded(args.scene_path);
  const Scene& scene = loaded.scene;
  const FieldEvaluator& field = loaded.field;
  // The starts RunBatch will draw, before any model is built for them.
  RandomWalkablePosesOrFail(scene, field.GetRaycaster(), static_cast<std::size_t>(batch.walks), batch.seed,
                            args.scene_path.c_str());
  FieldStore store = OpenStore(field, args.scene_path, args.cache_dir);
  const GradientMethod method = GradientArg(args.gradient);
  store.MakeGradientSource(method);  // builds or loads a shared model (grid, global) once, up front
  const MotionModel motion(scene, field.GetRaycaster());
  ScaleAlphaToField(args, scene, field.GetRaycaster(), *store.MakePrivateGradientSource(method), &guidance_options);
  const std::vector<BatchWalk> walks = gf::RunBatch(
      PrivatePlanners(store, method,
                      [&](const FieldSource& source) { return std::make_unique<GreedyGuidance>(source, guidance_options); }),
      store.Direct(), motion, field, batch);
  StagedFolder out(args.out_dir);
  WriteBatch(out.Dir(), walks);
  out.Commit();
  std::vector<double> reductions, deviations;
  int helped = 0;
  for (const BatchWalk& w : walks) {
    reductions.push_back(w.mean_phi_reduction);
    deviations.push_back(w.comparison.mean_deviation_m);
    helped += w.mean_phi_reduction > 0.0 ? 1 : 0;
  }
  std::printf("%zu walks (seed %llu), guidance by %s: mean-phi reduction median %.4f (guidance helped in %d), "
              "mean deviation median %.3f m\n",
              walks.size(), static_cast<unsigned long long>(args.seed), args.gradient.c_str(),
              stats::Median(reductions, 0.0), helped, stats::Median(deviations, 0.0));
  std::cout << "wrote " << args.out_dir << "/batch.csv, batch.gp" << (GnuplotAvailable() ? ", batch.svg, batch.png" : "")
            << "\n";
  return 0;
}

int RunCompare(const CompareArgs& args) {
  // Bad settings fail before any model is built.
  args.planning.Validate("--horizon/--lambda-*/--phi-reference/--deviation-reference/--plan-cap-*/--exact-interval");
  if (args.plan_exact == "none" && args.bound_tube != "all") {
    throw InputError("--bound-tube " + args.bound_tube + ": the bound plans on the exact source: not with --plan-exact none");
  }
  const auto runs = [&args](const std::string& name) {
    return std::find(args.methods.begin(), args.methods.end(), name) != args.methods.end();
  };
  const bool runs_planners = runs("planned-ceres") || runs("planned-sampling");
  if (runs("offline") && args.plan_exact != "none" && !runs("greedy") && !runs_planners) {
    throw InputError("--methods offline: the offline bound needs an online method's walk (greedy, planned-ceres or "
                     "planned-sampling)");
  }
  if (args.plan_exact == "none" && args.bound_starts != "every") {
    throw InputError("--bound-starts " + args.bound_starts +
                     ": the bound plans on the exact source: not with --plan-exact none");
  }
  if (args.bound_starts != "every" && !runs("offline")) {
    throw InputError("--bound-starts " + args.bound_starts + ": the offline bound is not among --methods");
  }
  if (args.bound_tube != "all" && !runs("offline")) {
    throw InputError("--bound-tube " + args.bound_tube + ": the offline bound is not among --methods");
  }
  if (args.bound_tube != "all" && args.bound_tube != "none" && !runs(args.bound_tube)) {
    throw InputError("--bound-tube " + args.bound_tube + ": " + args.bound_tube + " is not among --methods");
  }
  GuidanceOptions greedy_options = MakeGuidanceOptions(args);
  RequireWritable(args.out_dir + "/summary.json", "--out");  // before any model is built
  const auto threads = LimitThreads(args.threads);
  const SceneField loaded(args.scene_path);
  const Scene& scene = loaded.scene;
  const FieldEvaluator& field = loaded.field;
  // The batch's starts (RunComparison draws them so), before any model is built.
  RandomWalkablePosesOrFail(scene, field.GetRaycaster(), static_cast<std::size_t>(std::max(0, args.walks)), args.seed,
                            args.scene_path.c_str());
  FieldStore store = OpenStore(field, args.scene_path, args.cache_dir);
  const GradientMethod method = GradientArg(args.gradient);
  const GradientMethod greedy_method = GradientArg(args.greedy_gradient);
  const bool anchored = args.plan_exact != "none";
  const GradientMethod exact_method = anchored ? GradientArg(args.plan_exact) : method;
  // Build or load each shared model once, and only those the methods run use.
  if (runs_planners || (runs("offline") && !anchored)) store.MakeGradientSource(method);
  if (runs("greedy")) store.MakeGradientSource(greedy_method);
  const MotionModel motion(scene, field.GetRaycaster());
  if (runs("greedy")) {
    ScaleAlphaToField(args, scene, field.GetRaycaster(), *store.MakePrivateGradientSource(greedy_method),
                      &greedy_options);
  }
  auto per_walk = [&](GradientMethod source, PlannerBuilder build) {
    return [make = PrivatePlanners(store, source, std::move(build))](const Scenario&) { return make(); };
  };
  std::vector<GuidanceMethod> methods;
  methods.push_back({"greedy", per_walk(greedy_method, [&](const FieldSource& s) {
                       return std::make_unique<GreedyGuidance>(s, greedy_options);
                     })});
  LookaheadOptions planning = args.planning;
  planning.input_prediction =
      args.predict == "constant" ? InputPrediction::kConstant : InputPrediction::kConstantTurn;
  planning.deviation_price = args.deviation_price == "linear" ? DeviationPrice::kLinear : DeviationPrice::kSquared;
  // The rollouts' free space, sampled once and shared (read-only) by every walk.
  const auto walls = runs_planners || (runs("offline") && anchored) ? std::make_shared<const ClearanceMap>(motion)
                                                                     : std::shared_ptr<const ClearanceMap>();
  for (LookaheadSolver solver : {LookaheadSolver::kCeres, LookaheadSolver::kSampling}) {
    LookaheadOptions lookahead = planning;
    lookahead.solver = solver;
    const std::string name = solver == LookaheadSolver::kCeres ? "planned-ceres" : "planned-sampling";
    if (!anchored) {
      methods.push_back({name, per_walk(method, [lookahead, walls](const FieldSource& s) {
                           return std::make_unique<LookaheadPlanner>(s, nullptr, walls.get(), lookahead);
                         })});
      continue;
    }
    methods.push_back({name, [&store, method, exact = exact_method, lookahead, walls](const Scenario&) -> std::unique_ptr<Planner> {
                         return std::make_unique<OwningPlanner>(
                             store.MakePrivateGradientSource(method), store.MakePrivateGradientSource(exact),
                             [lookahead, &walls](const FieldSource& s, const FieldSource& e) {
                               return std::make_unique<LookaheadPlanner>(s, &e, walls.get(), lookahead);
                             });
                       }});
  }
  // Only the methods asked for, in this order (the bound's tube indexes them).
  methods.erase(std::remove_if(methods.begin(), methods.end(), [&](const GuidanceMethod& m) { return !runs(m.name); }),
                methods.end());
  ComparisonOptions comparison;
  comparison.progress = TerminalProgress();
  comparison.walks = args.walks;
  comparison.seed = args.seed;
  comparison.prediction_horizon_s = planning.horizon_s;
  comparison.prediction_dt_s = planning.dt_plan_s;
  OfflineOptions offline = OfflineOptions{}.WithCostOf(planning);
  offline.Validate("offline options");
  if (runs("offline") && !anchored) {
    // The offline optimum knows the whole input: it plans when it is made.
    methods.push_back({"offline", [&store, method, offline](const Scenario& scenario) -> std::unique_ptr<Planner> {
                         return std::make_unique<OwningPlanner>(
                             store.MakePrivateGradientSource(method), [&](const FieldSource& s) {
                               return std::make_unique<OfflinePlanner>(s, OptimizeOffline(s, scenario, offline));
                             });
                       }});
  } else if (runs("offline")) {
    // The bound (offline.h): the exact field, the whole input known, within
    // the online methods' deviation, played back in closed loop.
    GuidanceMethod bound{"offline", nullptr, nullptr};
    // The walks whose deviation it may use: the unguided one, then every
    // online method's, or the one --bound-tube names. "none": no tube, its
    // deviation priced instead, warm-started from every walk.
    const BoundDeviation deviation = args.bound_tube == "none" ? BoundDeviation::kPriced : BoundDeviation::kTube;
    const bool every_walk = args.bound_tube == "all" || deviation == BoundDeviation::kPriced;
    std::vector<std::size_t> tube_walks = {0};
    for (std::size_t m = 0; m < methods.size(); ++m) {
      if (every_walk || methods[m].name == args.bound_tube) tube_walks.push_back(m + 1);
    }
    const BoundStarts starts = args.bound_starts == "every" ? BoundStarts::kEvery : BoundStarts::kBest;
    // Every start's plan is judged by its walk, played back as the comparison plays it.
    const BoundPlayback playback{&motion, &field, GuidedSimulationOptions(comparison)};
    bound.make_after = [&store, exact = exact_method, offline, walls, tube_walks, deviation, starts, playback](
                           const Scenario& scenario, const std::vector<Trajectory>& earlier) {
      std::vector<Trajectory> used;
      for (std::size_t i : tube_walks) used.push_back(earlier.at(i));
      return std::unique_ptr<Planner>(std::make_unique<OwningPlanner>(
          store.MakePrivateGradientSource(exact), [&](const FieldSource& s) {
            return std::make_unique<OfflinePlanner>(
                s, OptimizeOfflineBound(s, scenario, used, offline, walls.get(), deviation, starts, &playback),
                kOfflineBoundTrackingGainPerS);
          }));
    };
    methods.push_back(std::move(bound));
  }
  // The paper's Scene 1 and Scene 2 start where the reference scene lets them.
  comparison.paper_scenes = IsWalkable(scene, field.GetRaycaster(), kScene1Start.x_m, kScene1Start.y_m) &&
                            IsWalkable(scene, field.GetRaycaster(), kScene2Start.x_m, kScene2Start.y_m);
  if (!comparison.paper_scenes) {
    std::cerr << "guidefield: note: the paper's Scene 1 and Scene 2 start outside " << args.scene_path
              << "'s walkable area: comparing on the random walks only\n";
  }
  // On a scene with a truth, every walk is also judged in pixels.
  const std::unique_ptr<SceneTruth> truth = LoadSceneTruth(scene);
  if (truth) {
    comparison.true_error = [judge = truth->judge.get()](const Trajectory& walk) -> std::optional<double> {
      const std::optional<WalkTrueError> e = MeanWalkTrueError(*judge, walk);
      if (!e) return std::nullopt;
      return e->mae;
    };
  }
  const ComparisonResult result = RunComparison(methods, store.Direct(), motion, field, comparison);
  StagedFolder out(args.out_dir);
  WriteComparison(out.Dir(), result, field, TerminalProgress());
  out.Commit();
  std::printf("%-8s %-17s %9s %8s %9s %10s %9s %9s\n", "scenario", "method", "mean_phi", "reversal", "mean_dev",
              "correction", "step_med", "step_p99");
  for (const auto& [scenario, methods_table] : result.table) {
    for (const auto& [method_name, c] : methods_table) {
      std::printf("%-8s %-17s %9.4f %8.2f %9.3f %10.3f %9.3f %9.3f\n", scenario.c_str(), method_name.c_str(), c.mean_phi,
                  c.reversal_fraction, c.mean_deviation_m, c.mean_correction, c.step_ms_median, c.step_ms_p99);
    }
  }
  std::cout << "wrote " << args.out_dir
            << "/summary.json, input_prediction.json, phi_t_*.{csv,png,svg}, walk_*.csv, paths_*.png, batch_mean_phi.*\n";
  return 0;
}

int RunOptimize(const OptimizeArgs& args) {
  const std::unique_ptr<Scenario> scenario = MakeScenario(args.scenario, args.start);
  RequireWritable(args.out_dir + "/trajectory.csv", "--out");  // before any model is built
  const auto threads = LimitThreads(args.threads);
  const SceneField loaded(args.scene_path);
  const Scene& scene = loaded.scene;
  RequireWalkableStart(scene, loaded.field.GetRaycaster(), *scenario, args.scenario, args.scene_path);
  const FieldEvaluator& field = loaded.field;
  FieldStore store = OpenStore(field, args.scene_path, args.cache_dir);
  const auto source = store.MakePrivateGradientSource(GradientArg(args.gradient));
  OfflineOptions offline;
  offline.end_tolerance_m = args.end_tolerance_m;
  offline.Validate("--end-tolerance");
  const auto start = Clock::now();
  const MotionModel motion(scene, field.GetRaycaster());
  ForFlag("--scenario", [&] { RequireReachableGoal(*scenario, motion, offline); });
  OfflinePlan plan_made = OptimizeOffline(*source, *scenario, offline);
  const double optimise_s = SecondsSince(start);
  OfflinePlanner planner(*source, std::move(plan_made));
  const ExperimentResult result = RunExperiment(*scenario, planner, store.Direct(), motion, field, 1.0 / 90.0);
  StagedFolder out(args.out_dir);
  WriteExperiment(out.Dir(), result, field, true, TerminalProgress());
  out.Commit();
  const OfflinePlan& plan = planner.Plan();
  std::printf("%s optimised offline by %s in %.2f s: J %.5f -> %.5f, end %.3f m / %.2f deg from the input's end\n",
              scenario->Name().c_str(), args.gradient.c_str(), optimise_s, plan.cost_before, plan.cost_after,
              plan.end_error_m, plan.end_error_deg);
  std::printf("mean phi: %.4f optimised, %.4f without guidance; mean deviation %.3f m\n", result.comparison.mean_phi,
              result.comparison.mean_phi_unguided, result.comparison.mean_deviation_m);
  std::cout << "wrote " << args.out_dir << "/trajectory.csv, phi_t.*, paths.png, views_*.png, comparison.json\n";
  return 0;
}

int RunLattice(const LatticeArgs& args) {
  const std::unique_ptr<Scenario> scenario = MakeScenario(args.scenario, args.start);
  LatticeOptions options;
  options.dt_knot_s = args.knot_s;
  options.max_deviation_m = args.max_deviation_m;
  options.max_heading_deviation_deg = args.max_heading_deg;
  if (args.cap_mps) options.max_correction_mps = *args.cap_mps;
  if (args.cap_dps) options.max_correction_dps = *args.cap_dps;
  options.forbid_reversal = args.no_reversal;
  options.Validate("--knot/--max-deviation/--max-heading/--cap-*");
  for (double price : args.prices) {
    if (price < 0.0) throw InputError("--prices: every price must be a number >= 0 (phi per metre)");
  }
  if (args.at_deviation_m && *args.at_deviation_m < 0.0) throw InputError("--at-deviation: must be >= 0 m");
  RequireWritable(args.out_dir + "/summary.json", "--out");  // before minutes of views
  const auto threads = LimitThreads(args.threads);
  const SceneField loaded(args.scene_path);
  const Scene& scene = loaded.scene;
  RequireWalkableStart(scene, loaded.field.GetRaycaster(), *scenario, args.scenario, args.scene_path);
  const MotionModel motion(scene, loaded.field.GetRaycaster());
  OfflineOptions knots;
  knots.dt_knot_s = args.knot_s;
  ForFlag("--scenario", [&] { RequireReachableGoal(*scenario, motion, knots); });
  options.progress = TerminalProgress();
  const auto start = Clock::now();
  const LatticeSearch search = ForFlag("--scenario", [&] { return LatticeSearch(loaded.field, *scenario, &motion, options); });
  const double search_s = SecondsSince(start);
  const DirectField values(loaded.field);
  const LatticeSweep sweep = SweepLattice(search, args.prices, *scenario, values, motion, loaded.field, 1.0 / 90.0);
  StagedFolder out(args.out_dir);
  WriteLatticeFront(out.Dir(), search, sweep, {args.at_deviation_m, args.at_phi});
  out.Commit();
  std::printf("%s: %d knots, %zu states evaluated in %.1f s (spacing %.4f m, %.3f deg)%s\n", scenario->Name().c_str(),
              search.Knots(), search.EvaluatedStates(), search_s, search.PositionSpacingM(), search.HeadingSpacingDeg(),
              args.no_reversal ? ", reversal forbidden" : "");
  std::printf("%10s %12s %12s %12s %12s %10s\n", "price", "lattice_phi", "lattice_dev", "walk_phi", "walk_dev",
              "reversal");
  for (const LatticePoint& p : sweep.points) {
    if (!p.played) {
      std::printf("%10.4f   infeasible\n", p.lattice.price);
      continue;
    }
    std::printf("%10.4f %12.5f %12.4f %12.5f %12.4f %10.4f\n", p.lattice.price, p.lattice.mean_phi,
                p.lattice.mean_deviation_m, p.walk.mean_phi, p.walk.mean_deviation_m, p.walk.reversal_fraction);
  }
  std::cout << "wrote " << args.out_dir << "/front.csv, front.{gp,svg,png}, phi_t.{csv,gp,svg,png}, walk_*.csv, summary.json\n";
  return 0;
}

int RunDemo(const DemoArgs& args) {
  const auto threads = LimitThreads(args.threads);
  const auto start = Clock::now();
  MakeDirectories(args.out_dir);
  const std::string scene_dir = args.out_dir + "/bathhouse";
  const std::string scene_path = scene_dir + "/scene.json";
  double make_seconds = 0.0;
  if (!std::filesystem::exists(scene_path)) {
    const auto t = Clock::now();
    BathhouseOptions options;
    options.seed = args.seed;
    TruthSceneOptions truth_options;  // the truth too, so that guidance is judged in pixels
    truth_options.progress = TerminalProgress();
    WriteBathhouseWithTruth(scene_dir, options, truth_options);
    make_seconds = SecondsSince(t);
    std::cerr << "made the reference scene (with its truth and photos) in " << scene_dir << "\n";
  }
  auto t = Clock::now();
  const Scene scene = LoadScene(scene_path);
  const double load_seconds = SecondsSince(t);
  t = Clock::now();
  FieldOptions options = OneThreadPerPose(scene);
  const FieldEvaluator field(scene, options);
  const double build_seconds = SecondsSince(t);

  // The paper's two start poses (Sect. 4.2).
  struct NamedPose {
    const char* name;
    Pose pose;
  };
  const NamedPose starts[] = {{"scene1_start", kScene1Start}, {"scene2_start", kScene2Start}};
  nlohmann::json summary;
  summary["scene"] = {{"path", scene_path},
                      {"faces", scene.GetMesh().FaceCount()},
                      {"vertices", scene.GetMesh().VertexCount()},
                      {"cameras", scene.Cameras().size()},
                      {"visible_pairs", field.Visibility().VisiblePairCount()},
                      {"view", {options.view.width, options.view.height}}};
  for (const NamedPose& named : starts) {
    const FieldSample sample = field.Evaluate(named.pose);
    summary["poses"][named.name] = SampleJson(scene, field, named.pose, sample);
    summary["poses"][named.name].erase("per_texture");
    for (const auto& [suffix, texture] : {std::pair<std::string, int>{"best", sample.texture},
                                          std::pair<std::string, int>{"nearest", sample.nearest_texture}}) {
      std::vector<std::uint8_t> outside;
      const std::vector<double> quality = field.PixelQuality(named.pose, texture, &outside);
      const std::string title = StringPrintf("%s, %s texture %d: Phi_c = %.4f", named.name, suffix.c_str(), texture,
                                             sample.per_texture[texture]);
      WriteViewPng(args.out_dir + "/view_" + named.name + "_" + suffix + ".png", quality, outside,
                   options.view.width, options.view.height, title, options.metric);
    }
  }
  // Time one evaluation, averaged over a small batch of poses.
  t = Clock::now();
  const int timing_evaluations = 50;
  for (int n = 0; n < timing_evaluations; ++n) field.Evaluate({2.0 + 0.03 * n, 2.5, 7.0 * n});
  const double eval_ms = 1e3 * SecondsSince(t) / timing_evaluations;

  SliceOptions slice_options;
  slice_options.progress = TerminalProgress();
  slice_options.theta_deg = kScene1Start.theta_deg;
  t = Clock::now();
  const FieldSlice slice225 = ComputeSlice(field, slice_options);
  const double slice_seconds = SecondsSince(t);
  WriteFileAtomically(args.out_dir + "/slice_theta225.csv", SliceCsv(slice225));
  WriteSlicePng(args.out_dir + "/slice_theta225.png", slice225, scene, "Phi at theta = 225 deg (Scene 1 heading)");
  slice_options.theta_deg = kScene2Start.theta_deg;
  const FieldSlice slice90 = ComputeSlice(field, slice_options);
  WriteFileAtomically(args.out_dir + "/slice_theta90.csv", SliceCsv(slice90));
  WriteSlicePng(args.out_dir + "/slice_theta90.png", slice90, scene, "Phi at theta = 90 deg (Scene 2 heading)");
  slice_options.theta_deg.reset();
  t = Clock::now();
  const FieldSlice slice_min = ComputeSlice(field, slice_options);
  const double min_slice_seconds = SecondsSince(t);
  WriteFileAtomically(args.out_dir + "/slice_min_theta.csv", SliceCsv(slice_min));
  WriteSlicePng(args.out_dir + "/slice_min_theta.png", slice_min, scene, "min over 36 headings of Phi");

  // The paper's experiment (Sect. 4.2): Scene 1 and Scene 2 with and without
  // greedy guidance, with the paper's α and with α scaled to this scene.
  // Each with the exact gradient (the default source) and, to compare,
  // with surrogate L (the source before it).
  struct DemoRun {
    std::string name;
    std::unique_ptr<Scenario> scenario;
    double alpha;
    double paper_without, paper_with;
    GradientMethod gradient;
  };
  std::vector<DemoRun> runs;
  // The tools' default (α scaled to the field, capped; alpha 0 marks it),
  // then the paper's constants uncapped, at its α and at α = 20.
  runs.push_back({"scene1_default", MakeScene1Scenario(), 0.0, 0.015, 0.012, GradientMethod::kAnalytic});
  runs.push_back({"scene2_default", MakeScene2Scenario(), 0.0, 0.021, 0.0078, GradientMethod::kAnalytic});
  for (GradientMethod gradient : {GradientMethod::kAnalytic, GradientMethod::kLocal}) {
    const std::string suffix = gradient == GradientMethod::kAnalytic ? "" : std::string("_") + GradientMethodName(gradient);
    runs.push_back({"scene1" + suffix, MakeScene1Scenario(), 4.8e3, 0.015, 0.012, gradient});
    runs.push_back({"scene1_alpha20" + suffix, MakeScene1Scenario(), 20.0, 0.015, 0.012, gradient});
    runs.push_back({"scene2" + suffix, MakeScene2Scenario(), 4.8e3, 0.021, 0.0078, gradient});
    runs.push_back({"scene2_alpha20" + suffix, MakeScene2Scenario(), 20.0, 0.021, 0.0078, gradient});
  }
  FieldStore store(field, FieldStore::DefaultDirectory(scene_path));
  const MotionModel motion(scene, field.GetRaycaster());
  const std::unique_ptr<SceneTruth> truth = LoadSceneTruth(scene);  // null for a scene made before truths
  std::ostringstream table;
  table.precision(4);
  table << "| run | gradient | alpha | mean Phi without | mean Phi with | paper (without -> with) | true error without | "
           "true error with | 1 - NCC without | 1 - NCC with | mean deviation m | final deviation m | final heading diff deg | chatter flips/s | "
           "largest step correction m | step ms (median) |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  t = Clock::now();
  for (const DemoRun& run : runs) {
    const auto source = store.MakePrivateGradientSource(run.gradient);
    GuidanceOptions guidance = GuidanceOptions::Paper();
    guidance.alpha = run.alpha;
    if (run.alpha == 0.0) {
      guidance = GuidanceOptions{};
      SetFieldScaledAlpha(scene, field.GetRaycaster(), *source, &guidance);
    }
    GreedyGuidance greedy(*source, guidance);
    const ExperimentResult result = RunExperiment(*run.scenario, greedy, store.Direct(), motion, field, 1.0 / 90.0);
    WriteExperiment(args.out_dir + "/" + run.name, result, field, true, {});
    const WalkComparison& c = result.comparison;
    // In pixels: the mean true error of the views shown (scene with a truth).
    double error_unguided = -1.0, error_guided = -1.0;  // MAE; −1: not measured
    double ncc_unguided = -1.0, ncc_guided = -1.0;      // 1 − NCC
    if (truth) {
      if (const std::optional<WalkTrueError> e = MeanWalkTrueError(*truth->judge, result.unguided)) {
        error_unguided = e->mae, ncc_unguided = e->ncc;
      }
      if (const std::optional<WalkTrueError> e = MeanWalkTrueError(*truth->judge, result.guided)) {
        error_guided = e->mae, ncc_guided = e->ncc;
      }
    }
    // A measured error to 4 significant digits, "-" where there is none (< 0).
    const auto cell = [](double e) { return e >= 0.0 ? StringPrintf("%.4g", e) : std::string("-"); };
    table << "| " << run.name << " | " << GradientMethodName(run.gradient) << " | " << guidance.alpha << " | " << c.mean_phi_unguided << " | " << c.mean_phi << " | "
          << run.paper_without << " -> " << run.paper_with << " | " << cell(error_unguided) << " | "
          << cell(error_guided) << " | " << cell(ncc_unguided) << " | " << cell(ncc_guided) << " | "
          << c.mean_deviation_m << " | "
          << c.final_deviation_m << " | " << c.final_heading_difference_deg << " | " << c.chatter_per_s << " | "
          << c.max_step_correction_m << " | " << c.step_ms_median << " |\n";
    summary["guidance"][run.name] = {{"gradient", GradientMethodName(run.gradient)},
                                     {"alpha", guidance.alpha},
                                     {"capped", guidance.max_correction_mps > 0.0},
                                     {"mean_phi_unguided", c.mean_phi_unguided},
                                     {"mean_phi_guided", c.mean_phi},
                                     {"paper_mean_phi_unguided", run.paper_without},
                                     {"paper_mean_phi_guided", run.paper_with},
                                     {"mean_deviation_m", c.mean_deviation_m},
                                     {"final_deviation_m", c.final_deviation_m},
                                     {"final_heading_difference_deg", c.final_heading_difference_deg},
                                     {"chatter_per_s", c.chatter_per_s},
                                     {"max_step_correction_m", c.max_step_correction_m},
                                     {"step_ms_median", c.step_ms_median}};
    if (error_guided >= 0.0) {
      summary["guidance"][run.name]["mean_true_error"] = error_guided;
      summary["guidance"][run.name]["mean_true_error_ncc"] = ncc_guided;
    }
    if (error_unguided >= 0.0) {
      summary["guidance"][run.name]["mean_true_error_unguided"] = error_unguided;
      summary["guidance"][run.name]["mean_true_error_ncc_unguided"] = ncc_unguided;
    }
  }
  const double guidance_seconds = SecondsSince(t);
  WriteFileAtomically(args.out_dir + "/guidance_table.md", table.str());

  summary["timings_s"] = {{"make_scene", make_seconds},
                          {"guidance_experiments", guidance_seconds},
                          {"load_scene", load_seconds},
                          {"build_bvh_visibility_quality", build_seconds},
                          {"field_eval_ms", eval_ms},
                          {"slice_one_heading", slice_seconds},
                          {"slice_min_36_headings", min_slice_seconds},
                          {"total", SecondsSince(start)}};
  WriteFileAtomically(args.out_dir + "/summary.json", summary.dump(2) + "\n");
  std::ostringstream text;
  text.precision(4);
  text << "guidefield demo — reference bathhouse scene\n"
       << "  faces " << scene.GetMesh().FaceCount() << ", cameras " << scene.Cameras().size() << ", view "
       << options.view.width << "x" << options.view.height << ", metric " << MetricName(options.metric) << "\n"
       << "  load " << load_seconds << " s, BVH + visibility + table " << build_seconds << " s, one Phi "
       << eval_ms << " ms (1 thread), slice " << slice225.columns << "x" << slice225.rows << " in "
       << slice_seconds << " s, min over 36 headings in " << min_slice_seconds << " s\n";
  for (const NamedPose& named : starts) {
    const auto& p = summary["poses"][named.name];
    text << "  " << named.name << " (" << named.pose.x_m << ", " << named.pose.y_m << ", " << named.pose.theta_deg
         << " deg): Phi = " << p["phi"].get<double>() << " (texture " << p["texture"].get<int>()
         << "), nearest texture " << p["nearest_texture"].get<int>() << ": " << p["phi_nearest"].get<double>()
         << ", outside " << p["outside_fraction"].get<double>() << "\n";
  }
  text << "\nGuidance (Eq. 4-5; gradient exact, and by surrogate L to compare), mean Phi over 4 s:\n" << table.str();
  text << "  total " << SecondsSince(start) << " s; pictures and summary.json in " << args.out_dir << "/\n";
  WriteFileAtomically(args.out_dir + "/summary.txt", text.str());
  std::cout << text.str();
  return 0;
}

}  // namespace gf::cli
