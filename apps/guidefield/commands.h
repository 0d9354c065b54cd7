// The guidefield subcommands: each takes its parsed arguments and calls the
// library. main.cpp only declares the arguments.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "guidefield/planners/lookahead.h"
#include "guidefield/store/gradient_method.h"

namespace gf::cli {

// Settings a command may override from the scene file.
struct FieldOverrides {
  std::string metric;  // "" = the scene's
  int width = 0;       // 0 = the scene's
  int height = 0;
  int threads = 0;     // 0 = all cores
};

// The names --gradient accepts (store/gradient_method.h), for CLI11's check.
std::vector<std::string> GradientMethodChoices();

struct SceneArgs {
  std::string kind = "bathhouse";
  std::string out_dir;
  std::uint64_t seed = 1;
  bool truth = false;        // also the true scene and the photographs
  int photo_width = 2048;    // equirectangular photos, pixels
  int photo_height = 1024;
  int supersample = 2;
};
int RunScene(const SceneArgs& args);

struct EvalArgs {
  std::string scene_path;
  std::string pose;
  FieldOverrides field;
  bool json = false;
  std::string gradient;   // "" = none; else one of GradientMethodNames()
  std::string cache_dir;  // "" = guidefield-cache beside the scene file
};
int RunEval(const EvalArgs& args);

struct ViewArgs {
  std::string scene_path;
  std::string pose;
  std::string out_path;
  std::string texture = "best";  // "best", "nearest" or a 0-based index
  FieldOverrides field;
};
int RunView(const ViewArgs& args);

struct SliceArgs {
  std::string scene_path;
  std::optional<double> theta_deg;
  bool min_theta = false;
  double step_m = 0.0;  // 0: chosen from the bounds (SliceStepFor)
  std::string out_path;
  FieldOverrides field;
};
int RunSlice(const SliceArgs& args);

struct ReferenceArgs {
  std::string scene_path;
  std::string out_path;
  std::uint64_t seed = 1;
  int width = 1280, height = 960;  // the reference resolution
  int threads = 0;
};
int RunReference(const ReferenceArgs& args);

struct GradientsArgs {
  std::string scene_path;
  std::string out_dir;
  std::string reference_path;  // "" = compute one into out_dir/reference.json
  bool quick = false;
  int threads = 0;
};
int RunGradients(const GradientsArgs& args);

struct SimulateArgs {
  std::string scene_path;
  std::string scenario = "scene1";  // scene1, scene2, or a CSV file
  std::string start;                // X,Y,THETA for a CSV scenario
  std::string guidance = "greedy";  // off or greedy
  std::string gradient = GradientMethodName(GradientMethod::kAnalytic);
  double dt_s = 1.0 / 90.0;
  std::string guidance_config;      // JSON with the Eq. 5 constants
  std::string preset = "default";   // default (field-scaled α, capped) or paper
  std::optional<double> alpha, cap_mps, cap_dps;
  std::string cache_dir;
  std::string out_dir;
  int threads = 0;
};
int RunSimulate(const SimulateArgs& args);

struct BatchArgs {
  std::string scene_path;
  int walks = 100;
  std::uint64_t seed = 1;
  std::string gradient = GradientMethodName(GradientMethod::kAnalytic);
  double dt_s = 1.0 / 90.0;
  std::string guidance_config;
  std::string preset = "default";   // default (field-scaled α, capped) or paper
  std::optional<double> alpha, cap_mps, cap_dps;
  std::string cache_dir;
  std::string out_dir;
  int threads = 0;
};
int RunBatch(const BatchArgs& args);

struct CompareArgs {
  std::string scene_path;
  int walks = 20;
  std::uint64_t seed = 1;
  std::string gradient = GradientMethodName(GradientMethod::kGlobal);
  // Greedy guidance's constants, as for simulate and batch.
  std::string preset = "default";
  std::string guidance_config;
  std::optional<double> alpha, cap_mps, cap_dps;
  // The planners' horizon, weights and bounds (the solver is set per method);
  // the offline optimum shares the weights and bounds.
  gf::LookaheadOptions planning;
  // The exact source the planners anchor to each step ("none": plan on
  // --gradient alone), and greedy guidance's source.
  std::string plan_exact = GradientMethodName(GradientMethod::kAnalytic);
  std::string greedy_gradient = GradientMethodName(GradientMethod::kAnalytic);
  std::string predict = "constant-turn";
  std::string deviation_price = "squared";
  // Whose deviation the offline bound may use: "all" (the furthest of the
  // online methods at each time) or one method's name (e.g. "greedy").
  std::string bound_tube = "all";
  // Where the bound's solve starts: "every" (from zero and each walk,
  // keeping the walk of least mean Φ played back; priced, the least J) or
  // "best" (the best-scored of them only: one solve).
  std::string bound_starts = "every";
  // The guided methods run (each once; the unguided walk always runs):
  // "offline" is the bound, which needs an online method's walk, or with
  // --plan-exact none the first version's optimum, which needs none.
  std::vector<std::string> methods = {"greedy", "planned-ceres", "planned-sampling", "offline"};
  std::string cache_dir;
  std::string out_dir;
  int threads = 0;
};
int RunCompare(const CompareArgs& args);

struct OptimizeArgs {
  std::string scene_path;
  std::string scenario = "scene1";
  std::string start;
  std::string gradient = GradientMethodName(GradientMethod::kGlobal);
  double end_tolerance_m = 0.1;
  std::string cache_dir;
  std::string out_dir;
  int threads = 0;
};
int RunOptimize(const OptimizeArgs& args);

// guidefield lattice: the offline problem searched globally on a lattice
// (planners/lattice.h), swept over prices of deviation.
struct LatticeArgs {
  std::string scene_path;
  std::string scenario = "scene1";
  std::string start;
  double knot_s = 0.1;
  double max_deviation_m = 0.2;
  double max_heading_deg = 30.0;
  std::optional<double> cap_mps, cap_dps;  // unset: the perceptual caps
  std::vector<double> prices = {0.0, 0.02, 0.04, 0.06, 0.08, 0.1, 0.12, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 1.0};
  bool no_reversal = false;
  std::optional<double> at_deviation_m, at_phi;
  std::string out_dir;
  int threads = 0;
};
int RunLattice(const LatticeArgs& args);

struct DemoArgs {
  std::string out_dir = "out";
  std::uint64_t seed = 1;
  int threads = 0;
};
int RunDemo(const DemoArgs& args);

// guidefield render: one view of a scene, textured from one photograph.
struct RenderArgs {
  std::string scene_path;
  std::string pose;          // X,Y,THETA, or empty with camera_path
  std::string camera_path;   // a cameras JSON: its first camera is the view
  std::string texture = "best";
  int width = 0, height = 0; // 0: the scene's view (or the camera's image)
  std::string out_path;
  bool with_truth = false;   // also the true view and the error heatmap
  bool rescaled_photos = false;  // photos resized after reconstruction (same aspect ratio)
  int threads = 0;
};
int RunRender(const RenderArgs& args);

// guidefield truth: Φ_c against the true image error on a scene with a truth.
struct TruthArgs {
  std::string scene_path, truth_path;  // truth: default the scene's "truth"
  int poses = 200;
  std::uint64_t seed = 1;
  std::string trajectory_path;         // a trajectory.csv instead of random poses
  int stride = 0;                      // trajectory rows between judged views (0: ≤ 200 views)
  bool leave_one_out = false;          // a pose on a camera is judged without that camera
  int width = 320, height = 240, supersample = 3;
  double min_coverage = 0.5;
  std::string out_dir;
  int threads = 0;
};
int RunTruth(const TruthArgs& args);

// guidefield rephoto: leave-one-out rephotography on a COLMAP reconstruction.
struct RephotoArgs {
  std::string colmap_dir, images_dir, mesh_path;
  double scale = 1.0;
  int max_width = 640;       // held-out views at most this wide (photos downsampled)
  double min_coverage = 0.5;
  bool rescaled_photos = false;  // photos resized after reconstruction (same aspect ratio)
  std::string out_dir;
  int threads = 0;
};
int RunRephoto(const RephotoArgs& args);

// guidefield import: a COLMAP reconstruction aligned into a scene folder.
struct ImportArgs {
  std::string colmap_dir, metashape_path, mesh_path, images_dir;
  std::string up;                // "+z", "-y", or "X,Y,Z"; empty: from the cameras
  double scale = 0.0;            // metres per unit; 0: from the camera height, else 1
  double camera_height_m = 0.0;  // the photos were taken this high above the floor
  double eye_height_m = 0.0;     // 0: the cameras' height
  std::string bounds;            // "XMIN,YMIN,XMAX,YMAX" in the scene's frame; empty: from the cameras
  std::string out_dir;
};
int RunImport(const ImportArgs& args);

// guidefield simplify: the scene's mesh no finer than its view resolves from
// the walkable area, and how much Φ changed.
struct SimplifyArgs {
  std::string scene_path;
  double pixels = 0.5;             // error bound, in pixel footprints
  double normal_deviation_deg = 10.0;
  double max_edge_pixels = 16.0;   // 0: unbounded
  int check_poses = 32;            // seeded walkable poses compared (0: none)
  std::uint64_t seed = 1;
  std::string out_dir;
  int threads = 0;
};
int RunSimplify(const SimplifyArgs& args);

}  // namespace gf::cli
