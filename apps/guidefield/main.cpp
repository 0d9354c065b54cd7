// guidefield — the command-line tool. Declares the arguments of each
// subcommand and hands them to commands.cpp; every failure is one line on
// stderr and a non-zero exit.
#include <exception>
#include <cstdint>
#include <iostream>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "guidefield/core/error.h"
#include "guidefield/store/field_store.h"
#include "internal/files.h"
#include "internal/number.h"

namespace {

// Numbers in arguments follow the one grammar of every text input
// (docs/scenes.md, internal/number.h) rather than CLI11's, which takes
// "0x10" and "inf": every numeric option of every subcommand is checked on
// its text before CLI11 converts it.
void RequireNumberGrammar(CLI::App* command) {
  for (CLI::Option* option : command->get_options()) {
    // The type name starts with the value's kind; validators may add their
    // own description after it ("INT:INT in [0 - 1024]").
    const std::string type = option->get_type_name();
    const auto starts = [&type](const char* kind) { return type.rfind(kind, 0) == 0; };
    const bool is_unsigned = starts("UINT");
    const bool is_integer = starts("INT") || is_unsigned;
    if (!is_integer && !starts("FLOAT")) continue;
    option->check(CLI::Validator(
        [is_integer, is_unsigned](std::string& text) -> std::string {
          std::int64_t integer = 0;
          std::uint64_t natural = 0;
          double number = 0.0;
          const gf::NumberStatus status = is_unsigned  ? gf::ParseUnsigned(text, &natural)
                                          : is_integer ? gf::ParseInteger(text, &integer)
                                                       : gf::ParseDouble(text, &number);
          if (status == gf::NumberStatus::kOk) return {};
          if (status == gf::NumberStatus::kNotFinite) return "'" + text + "' is not a finite number";
          if (status == gf::NumberStatus::kOutOfRange) {
            return "'" + text + "' is out of range" + std::string(is_unsigned ? " (0 or more)" : "");
          }
          return "'" + text + "' is not " + (is_integer ? "a decimal integer" : "a decimal number");
        },
        "", "number grammar"));
  }
  for (CLI::App* sub : command->get_subcommands({})) RequireNumberGrammar(sub);
}

void AddFieldOverrides(CLI::App* command, gf::cli::FieldOverrides* overrides) {
  command->add_option("--metric", overrides->metric, "proposed (Eq. 2) or ulr (Eq. 1); default: the scene's")
      ->check(CLI::IsMember({"proposed", "ulr"}));
  command->add_option("--width", overrides->width, "view width in pixels; default: the scene's")
      ->check(CLI::Range(1, 16384));
  command->add_option("--height", overrides->height, "view height in pixels; default: the scene's")
      ->check(CLI::Range(1, 16384));
  command->add_option("--threads", overrides->threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
}

// The Eq. 5 constants shared by simulate and batch; the optional ones are
// copied into `args` after parsing (ApplyGuidanceOverrides).
struct GuidanceFlags {
  double alpha = 0.0, cap_mps = 0.0, cap_dps = 0.0;
  CLI::Option *alpha_option = nullptr, *cap_mps_option = nullptr, *cap_dps_option = nullptr;
};

template <typename Args>
void AddGuidanceOptions(CLI::App* command, Args* args, GuidanceFlags* flags) {
  command->add_option("--gradient", args->gradient, "gradient method")
      ->capture_default_str()
      ->check(CLI::IsMember(gf::cli::GradientMethodChoices()));
  command->add_option("--dt", args->dt_s, "time step in seconds (default 1/90)");
  command->add_option("--guidance-config", args->guidance_config,
                      "JSON with alpha, gain_x, gain_y, gain_theta, max_correction_mps, max_correction_dps");
  command->add_option("--preset", args->preset,
                      "default (alpha scaled to the field, correction capped at 0.2 m/s and 15 deg/s) or paper "
                      "(alpha 4.8e3, G = diag(1, 1, 25), no cap)")
      ->capture_default_str();
  flags->alpha_option = command->add_option("--alpha", flags->alpha, "g(Phi) = alpha*|Phi| (default: scaled to the field)");
  flags->cap_mps_option = command->add_option("--cap-mps", flags->cap_mps, "cap on the correction's translation, m/s");
  flags->cap_dps_option = command->add_option("--cap-dps", flags->cap_dps, "cap on the correction's rotation, deg/s");
  command->add_option("--cache", args->cache_dir, "folder for the kept models (default: beside the scene)");
  command->add_option("--out", args->out_dir, "output folder")->required();
  command->add_option("--threads", args->threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
}

template <typename Args>
void ApplyGuidanceOverrides(const GuidanceFlags& flags, Args* args) {
  if (*flags.alpha_option) args->alpha = flags.alpha;
  if (*flags.cap_mps_option) args->cap_mps = flags.cap_mps;
  if (*flags.cap_dps_option) args->cap_dps = flags.cap_dps;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"guidefield: rendering-quality guidance fields for reconstructed scenes (Eq. 1-3 of the paper)",
               "guidefield"};
  app.require_subcommand(1);

  gf::cli::SceneArgs scene_args;
  CLI::App* scene = app.add_subcommand("scene", "write a built-in reference scene");
  scene->add_option("kind", scene_args.kind, "which scene (bathhouse)")->required();
  scene->add_option("--out", scene_args.out_dir, "folder for mesh.ply, cameras.json, scene.json")->required();
  scene->add_option("--seed", scene_args.seed, "seed of the reconstruction-error model");
  scene->add_flag("--truth", scene_args.truth,
                  "also write the true scene (truth.json, truth_mesh.ply) and each camera's photo of it (photos/)");
  scene->add_option("--photo-width", scene_args.photo_width, "equirectangular photo width, pixels")->capture_default_str();
  scene->add_option("--photo-height", scene_args.photo_height, "equirectangular photo height, pixels")->capture_default_str();
  scene->add_option("--supersample", scene_args.supersample, "rays per photo pixel along each axis")->capture_default_str();

  gf::cli::ImportArgs import_args;
  CLI::App* import = app.add_subcommand(
      "import", "a COLMAP or Metashape reconstruction and its mesh as a scene: metres, z up, floor at z = 0");
  import->add_option("--colmap", import_args.colmap_dir, "COLMAP model folder (cameras, images; .txt or .bin)");
  import->add_option("--metashape", import_args.metashape_path, "Metashape cameras.xml (frame and spherical sensors)");
  import->add_option("--mesh", import_args.mesh_path, "the reconstruction's mesh, in the model's frame")->required();
  import->add_option("--images", import_args.images_dir, "folder of the photos (the scene's \"photos\")");
  import->add_option("--up", import_args.up, "the model's up axis: +x, -y, ... or X,Y,Z (default: from the cameras)");
  import->add_option("--scale", import_args.scale, "metres per model unit");
  import->add_option("--camera-height", import_args.camera_height_m, "the photos were taken this many metres above the floor (sets the scale)");
  import->add_option("--eye-height", import_args.eye_height_m, "the visitor's eye height, metres (default: the cameras')");
  import->add_option("--bounds", import_args.bounds, "the walkable box XMIN,YMIN,XMAX,YMAX in the scene's frame, metres (default: where the photos were taken, clipped to the mesh)");
  import->add_option("--out", import_args.out_dir, "folder for scene.json, mesh.ply, cameras.json")->required();

  gf::cli::SimplifyArgs simplify_args;
  CLI::App* simplify = app.add_subcommand(
      "simplify", "the mesh no finer than the view resolves from the walkable area, and how much Phi changed");
  simplify->add_option("--scene", simplify_args.scene_path, "scene.json")->required();
  simplify->add_option("--pixels", simplify_args.pixels, "largest geometric error, in pixel footprints at the nearest eye position")->capture_default_str();
  simplify->add_option("--normal-deg", simplify_args.normal_deviation_deg, "largest turn of a face normal, degrees")->capture_default_str();
  simplify->add_option("--max-edge", simplify_args.max_edge_pixels, "longest edge, in pixel footprints at its midpoint (0: unbounded)")->capture_default_str();
  simplify->add_option("--check-poses", simplify_args.check_poses, "seeded walkable poses at which Phi is compared (0: none)")->check(CLI::Range(0, 100000))->capture_default_str();
  simplify->add_option("--seed", simplify_args.seed, "seed of the compared poses")->capture_default_str();
  simplify->add_option("--threads", simplify_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
  simplify->add_option("--out", simplify_args.out_dir, "folder for the simplified scene.json, mesh.ply, cameras.json")->required();

  gf::cli::RenderArgs render_args;
  CLI::App* render = app.add_subcommand(
      "render", "what the visitor sees: the view textured from one photograph (view-dependent texture mapping)");
  render->add_option("--scene", render_args.scene_path, "scene.json (with \"photos\")")->required();
  render->add_option("--pose", render_args.pose, "X,Y,THETA in metres, metres, degrees (the visitor's view)");
  render->add_option("--camera", render_args.camera_path, "a cameras JSON file: its first camera is the view (any position, rotation, intrinsics)");
  render->add_option("--texture", render_args.texture, "best (argmin Phi_c), nearest, or a camera index")->capture_default_str();
  render->add_option("--width", render_args.width, "image width in pixels (default: the scene's view, or the camera's)");
  render->add_option("--height", render_args.height, "image height in pixels");
  render->add_option("--out", render_args.out_path, "PNG to write (unseen pixels magenta)")->required();
  render->add_flag("--with-truth", render_args.with_truth, "also the true view (_truth.png) and the error heatmap (_error.png)");
  render->add_flag("--rescaled-photos", render_args.rescaled_photos,
                   "the photos were resized after reconstruction: accept any size of the cameras' aspect ratio (within 1 %)");
  render->add_option("--threads", render_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  gf::cli::TruthArgs truth_args;
  CLI::App* truth = app.add_subcommand("truth", "Phi_c against the true image error of each texture's view, on a scene with a truth");
  truth->add_option("--scene", truth_args.scene_path, "scene.json (with \"photos\")")->required();
  truth->add_option("--truth", truth_args.truth_path, "truth.json (default: the scene's \"truth\")");
  truth->add_option("--poses", truth_args.poses, "random walkable poses")->capture_default_str();
  truth->add_option("--seed", truth_args.seed, "seed of the random poses")->capture_default_str();
  truth->add_option("--trajectory", truth_args.trajectory_path, "a trajectory.csv (t,x,y,theta columns) instead of random poses");
  truth->add_option("--stride", truth_args.stride, "judge every N-th trajectory row (default: at most 200 views)");
  truth->add_flag("--leave-one-out", truth_args.leave_one_out,
                  "judge a pose on a camera's centre (within 1 cm) without that camera's texture, as rephoto does");
  truth->add_option("--width", truth_args.width, "image width in pixels")->capture_default_str();
  truth->add_option("--height", truth_args.height, "image height in pixels")->capture_default_str();
  truth->add_option("--supersample", truth_args.supersample, "rays per true-view pixel along each axis")->capture_default_str();
  truth->add_option("--min-coverage", truth_args.min_coverage, "share of the view a texture must cover to be judged")->capture_default_str();
  truth->add_option("--out", truth_args.out_dir, "output folder (truth.csv, summary.json, charts)")->required();
  truth->add_option("--threads", truth_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  gf::cli::RephotoArgs rephoto_args;
  CLI::App* rephoto = app.add_subcommand("rephoto", "leave-one-out rephotography on a COLMAP reconstruction: Phi_c against each held-out photo");
  rephoto->add_option("--colmap", rephoto_args.colmap_dir, "COLMAP text model folder (cameras.txt, images.txt)")->required();
  rephoto->add_option("--images", rephoto_args.images_dir, "folder of the photos (images.txt NAMEs are relative to it)")->required();
  rephoto->add_option("--mesh", rephoto_args.mesh_path, "the reconstruction's mesh (PLY, OBJ, OFF, STL)")->required();
  rephoto->add_option("--scale", rephoto_args.scale, "metres per model unit")->capture_default_str();
  rephoto->add_option("--max-width", rephoto_args.max_width, "held-out views at most this many pixels wide")->capture_default_str();
  rephoto->add_option("--min-coverage", rephoto_args.min_coverage, "share of the covered pixels a texture must cover to be judged")->capture_default_str();
  rephoto->add_flag("--rescaled-photos", rephoto_args.rescaled_photos,
                    "the photos were resized after reconstruction: accept any size of the cameras' aspect ratio (within 1 %)");
  rephoto->add_option("--out", rephoto_args.out_dir, "output folder (truth.csv, summary.json, charts)")->required();
  rephoto->add_option("--threads", rephoto_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  gf::cli::EvalArgs eval_args;
  CLI::App* eval = app.add_subcommand("eval", "evaluate the field Phi at one pose");
  eval->add_option("--scene", eval_args.scene_path, "scene.json")->required();
  eval->add_option("--pose", eval_args.pose, "X,Y,THETA in metres, metres, degrees")->required();
  eval->add_flag("--json", eval_args.json, "print one JSON object");
  AddFieldOverrides(eval, &eval_args.field);
  eval->add_option("--gradient", eval_args.gradient,
                   "also the gradient [d/dx per m, d/dy per m, d/dtheta per deg] by this method")
      ->check(CLI::IsMember(gf::cli::GradientMethodChoices()));
  eval->add_option("--cache", eval_args.cache_dir,
                   "folder for the kept cache, grid and surrogate (default: " + std::string(gf::FieldStore::kDefaultFolderName) +
                       " beside the scene)");

  gf::cli::ViewArgs view_args;
  CLI::App* view = app.add_subcommand("view", "per-pixel quality of one view as a heatmap (Fig. 3c)");
  view->add_option("--scene", view_args.scene_path, "scene.json")->required();
  view->add_option("--pose", view_args.pose, "X,Y,THETA in metres, metres, degrees")->required();
  view->add_option("--out", view_args.out_path, "PNG to write")->required();
  view->add_option("--texture", view_args.texture, "best (argmin), nearest, or a camera index");
  AddFieldOverrides(view, &view_args.field);

  gf::cli::SliceArgs slice_args;
  double theta = 0.0;
  CLI::App* slice = app.add_subcommand("slice", "Phi over the walkable floor at one heading (Fig. 4/5), PNG + CSV");
  slice->add_option("--scene", slice_args.scene_path, "scene.json")->required();
  CLI::Option* theta_option = slice->add_option("--theta", theta, "heading in degrees");
  CLI::Option* min_option = slice->add_flag("--min-theta", slice_args.min_theta, "minimum over 36 headings");
  theta_option->excludes(min_option);
  slice->add_option("--step", slice_args.step_m,
                    "grid spacing in metres (default: 0.15, coarser on sites too large for 10,000 points)")
      ->check(CLI::PositiveNumber);
  slice->add_option("--out", slice_args.out_path, "PNG to write (the CSV goes beside it)")->required();
  AddFieldOverrides(slice, &slice_args.field);

  gf::cli::ReferenceArgs reference_args;
  CLI::App* reference = app.add_subcommand("reference", "the accuracy reference: Phi, Ridders and one-sided gradients at 1280x960");
  reference->add_option("--scene", reference_args.scene_path, "scene.json")->required();
  reference->add_option("--out", reference_args.out_path, "JSON file to write")->required();
  reference->add_option("--seed", reference_args.seed, "seed of the pose set");
  reference->add_option("--width", reference_args.width, "reference resolution, pixels across")->check(CLI::Range(16, 8192));
  reference->add_option("--height", reference_args.height, "reference resolution, pixels down")->check(CLI::Range(16, 8192));
  reference->add_option("--threads", reference_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  gf::cli::GradientsArgs gradients_args;
  CLI::App* gradients = app.add_subcommand("gradients", "speed against accuracy of every gradient method (CSV + chart)");
  gradients->add_option("--scene", gradients_args.scene_path, "scene.json")->required();
  gradients->add_option("--out", gradients_args.out_dir, "output folder")->required();
  gradients->add_option("--reference", gradients_args.reference_path, "reference JSON (default: compute one)");
  gradients->add_flag("--quick", gradients_args.quick, "a small parameter range (a smoke run)");
  gradients->add_option("--threads", gradients_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  gf::cli::SimulateArgs simulate_args;
  CLI::App* simulate = app.add_subcommand("simulate", "a virtual user walked with and without Eq. 4-5 guidance");
  simulate->add_option("--scene", simulate_args.scene_path, "scene.json")->required();
  simulate->add_option("--scenario", simulate_args.scenario, "scene1, scene2, or a CSV with columns t,vx,vy,omega");
  simulate->add_option("--start", simulate_args.start, "start pose X,Y,THETA of a CSV scenario");
  simulate->add_option("--guidance", simulate_args.guidance, "off or greedy (which walk trajectory.csv holds)")
      ->check(CLI::IsMember({"off", "greedy"}));
  GuidanceFlags simulate_flags;
  AddGuidanceOptions(simulate, &simulate_args, &simulate_flags);

  gf::cli::BatchArgs batch_args;
  CLI::App* batch = app.add_subcommand("batch", "seeded random walks with and without guidance: distributions");
  batch->add_option("--scene", batch_args.scene_path, "scene.json")->required();
  batch->add_option("--walks", batch_args.walks, "number of walks")->check(CLI::Range(1, 100000));
  batch->add_option("--seed", batch_args.seed, "seed of the walks");
  GuidanceFlags batch_flags;
  AddGuidanceOptions(batch, &batch_args, &batch_flags);

  gf::cli::CompareArgs compare_args;
  CLI::App* compare = app.add_subcommand("compare", "none, greedy and look-ahead guidance on Scene 1, Scene 2 and random walks");
  compare->add_option("--scene", compare_args.scene_path, "scene.json")->required();
  compare->add_option("--walks", compare_args.walks, "random walks in the batch")->check(CLI::Range(1, 100000));
  compare->add_option("--seed", compare_args.seed, "seed of the walks");
  compare->add_option("--gradient", compare_args.gradient, "fast field source the planners roll out on")
      ->capture_default_str()
      ->check(CLI::IsMember(gf::cli::GradientMethodChoices()));
  std::vector<std::string> exact_choices = gf::cli::GradientMethodChoices();
  exact_choices.push_back("none");
  compare->add_option("--plan-exact", compare_args.plan_exact,
                      "exact source the planners anchor to at the visitor's pose each step (none: --gradient alone)")
      ->capture_default_str()
      ->check(CLI::IsMember(exact_choices));
  compare->add_option("--greedy-gradient", compare_args.greedy_gradient, "field source of greedy guidance")
      ->capture_default_str()
      ->check(CLI::IsMember(gf::cli::GradientMethodChoices()));
  compare->add_option("--bound-tube", compare_args.bound_tube,
                      "deviation the offline bound may use: all (the furthest online method), greedy, planned-ceres, "
                      "planned-sampling, or none (no tube: deviation priced at --lambda-dev)")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "greedy", "planned-ceres", "planned-sampling", "none"}));
  compare->add_option("--bound-starts", compare_args.bound_starts,
                      "where the offline bound's solve starts: every (from zero and each walk, keeping the walk "
                      "of least mean phi played back, or with --bound-tube none the least cost) or best (the "
                      "best-scored of them only: one solve instead of one per walk)")
      ->capture_default_str()
      ->check(CLI::IsMember({"best", "every"}));
  compare->add_option("--methods", compare_args.methods,
                      "the guided methods to run, comma-separated: greedy, planned-ceres, planned-sampling, offline "
                      "(the unguided walk always runs)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember({"greedy", "planned-ceres", "planned-sampling", "offline"}));
  compare->add_option("--predict", compare_args.predict, "the planners' input prediction: constant or constant-turn")
      ->capture_default_str()
      ->check(CLI::IsMember({"constant", "constant-turn"}));
  double compare_alpha = 0.0;
  CLI::Option* compare_alpha_option =
      compare->add_option("--alpha", compare_alpha, "greedy guidance's alpha (default: scaled to the field)");
  compare->add_option("--preset", compare_args.preset, "greedy guidance's constants: default or paper")->capture_default_str();
  gf::LookaheadOptions& planning = compare_args.planning;
  compare->add_option("--horizon", planning.horizon_s, "look-ahead horizon, seconds");
  compare->add_option("--lambda-dev", planning.lambda_dev, "weight of the deviation from the visitor's own path (per m^2)");
  compare->add_option("--lambda-u", planning.lambda_u, "weight of the correction (per (m/s)^2)");
  compare->add_option("--lambda-smooth", planning.lambda_smooth, "weight of the change of correction");
  compare->add_option("--lambda-reversal", planning.lambda_reversal,
                      "weight of a predicted view worse than the own path's (per Phi^2)");
  compare->add_option("--phi-reference", planning.deviation_phi_reference,
                      "scale the deviation weight by this over the own view's Phi (0 = fixed weight)");
  compare->add_option("--deviation-price", compare_args.deviation_price,
                      "how the planners and the offline optimum price deviation: squared (lambda_dev*d^2) or linear (lambda_dev*d_ref*|d|)")
      ->capture_default_str()
      ->check(CLI::IsMember({"squared", "linear"}));
  compare->add_option("--deviation-reference", planning.deviation_reference_m,
                      "d_ref of the linear deviation price, m");
  compare->add_option("--plan-cap-mps", planning.max_correction_mps, "bound on the planners' correction, m/s");
  compare->add_option("--plan-cap-dps", planning.max_correction_dps, "bound on the planners' rotation correction, deg/s");
  compare->add_option("--degrees-per-metre", planning.degrees_per_metre,
                      "how the planners' cost counts heading against position (deg per m)");
  compare->add_option("--anchor-radius", planning.anchor_radius_m,
                      "pose-metric radius of the exact correction around the visitor, m");
  compare->add_option("--exact-interval", planning.exact_interval_s,
                      "ask the exact source at most once per this many seconds, the anchor kept between (0 = every step)");
  compare->add_option("--lambda-wall", planning.lambda_wall, "weight of a rollout reaching into walls or out of bounds (per m^2)");
  compare->add_flag("!--no-anchor", planning.anchor_to_own_path,
                    "measure deviation from where the input leads from the current pose, not from the own path");
  compare->add_option("--cache", compare_args.cache_dir, "folder for the kept models (default: beside the scene)");
  compare->add_option("--out", compare_args.out_dir, "output folder")->required();
  compare->add_option("--threads", compare_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  gf::cli::OptimizeArgs optimize_args;
  CLI::App* optimize = app.add_subcommand("optimize", "the whole walk optimised offline, knowing the future input");
  optimize->add_option("--scene", optimize_args.scene_path, "scene.json")->required();
  optimize->add_option("--scenario", optimize_args.scenario, "scene1, scene2, or a CSV with columns t,vx,vy,omega");
  optimize->add_option("--start", optimize_args.start, "start pose X,Y,THETA of a CSV scenario");
  optimize->add_option("--gradient", optimize_args.gradient, "field source")->capture_default_str()->check(CLI::IsMember(gf::cli::GradientMethodChoices()));
  optimize->add_option("--end-tolerance", optimize_args.end_tolerance_m, "how near the input's own end the walk must end, m");
  optimize->add_option("--cache", optimize_args.cache_dir, "folder for the kept models (default: beside the scene)");
  optimize->add_option("--out", optimize_args.out_dir, "output folder")->required();
  optimize->add_option("--threads", optimize_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  gf::cli::LatticeArgs lattice_args;
  CLI::App* lattice = app.add_subcommand(
      "lattice", "the whole walk searched globally on a lattice of offsets, knowing the future input, over prices of deviation");
  lattice->add_option("--scene", lattice_args.scene_path, "scene.json")->required();
  lattice->add_option("--scenario", lattice_args.scenario, "scene1, scene2, or a CSV with columns t,vx,vy,omega")
      ->capture_default_str();
  lattice->add_option("--start", lattice_args.start, "start pose X,Y,THETA of a CSV scenario");
  lattice->add_option("--knot", lattice_args.knot_s, "time between the lattice's layers, s")->capture_default_str();
  lattice->add_option("--max-deviation", lattice_args.max_deviation_m, "the lattice's half-width per position axis, m")
      ->capture_default_str();
  lattice->add_option("--max-heading", lattice_args.max_heading_deg, "the lattice's half-width in heading, deg")
      ->capture_default_str();
  lattice->add_option("--cap-mps", lattice_args.cap_mps, "bound on each position component of the correction, m/s (default 0.2)");
  lattice->add_option("--cap-dps", lattice_args.cap_dps, "bound on the rotation correction, deg/s (default 15)");
  lattice->add_option("--prices", lattice_args.prices, "prices of mean deviation, phi per metre, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  lattice->add_flag("--no-reversal", lattice_args.no_reversal,
                    "forbid every state whose view is worse than the unguided view at the same knot");
  lattice->add_option("--at-deviation", lattice_args.at_deviation_m,
                      "also bound the mean phi reachable within this mean deviation, m");
  lattice->add_option("--at-phi", lattice_args.at_phi, "also bound the mean deviation needed to reach this mean phi");
  lattice->add_option("--out", lattice_args.out_dir, "output folder")->required();
  lattice->add_option("--threads", lattice_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  gf::cli::DemoArgs demo_args;
  CLI::App* demo = app.add_subcommand("demo", "make the reference scene and write pictures and a summary");
  demo->add_option("--out", demo_args.out_dir, "output folder");
  demo->add_option("--seed", demo_args.seed, "seed of the reference scene");
  demo->add_option("--threads", demo_args.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));

  RequireNumberGrammar(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "guidefield: " << gf::PrintableText(e.what()) << " (see --help)\n";
    return 2;
  }

  try {
    if (*scene) return gf::cli::RunScene(scene_args);
    if (*import) return gf::cli::RunImport(import_args);
    if (*simplify) return gf::cli::RunSimplify(simplify_args);
    if (*render) return gf::cli::RunRender(render_args);
    if (*truth) return gf::cli::RunTruth(truth_args);
    if (*rephoto) return gf::cli::RunRephoto(rephoto_args);
    if (*eval) return gf::cli::RunEval(eval_args);
    if (*view) return gf::cli::RunView(view_args);
    if (*slice) {
      if (*theta_option) slice_args.theta_deg = theta;
      return gf::cli::RunSlice(slice_args);
    }
    if (*demo) return gf::cli::RunDemo(demo_args);
    if (*reference) return gf::cli::RunReference(reference_args);
    if (*compare) {
      if (*compare_alpha_option) compare_args.alpha = compare_alpha;
      return gf::cli::RunCompare(compare_args);
    }
    if (*optimize) return gf::cli::RunOptimize(optimize_args);
    if (*lattice) return gf::cli::RunLattice(lattice_args);
    if (*batch) {
      ApplyGuidanceOverrides(batch_flags, &batch_args);
      return gf::cli::RunBatch(batch_args);
    }
    if (*simulate) {
      ApplyGuidanceOverrides(simulate_flags, &simulate_args);
      return gf::cli::RunSimulate(simulate_args);
    }
    if (*gradients) return gf::cli::RunGradients(gradients_args);
  } catch (const gf::Error& e) {
    // Files are made in staging folders (gf::StagedFolder): name the ones asked for.
    std::cerr << "guidefield: " << gf::PrintableText(gf::WithFinalPaths(e.what())) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "guidefield: unexpected failure: " << gf::PrintableText(gf::WithFinalPaths(e.what())) << "\n";
    return 3;
  }
  return 0;
}
