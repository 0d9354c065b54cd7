// guidefield — the commands that judge Φ by images: render, truth, rephoto
// (and scene --truth, in commands.cpp). Each parses, checks its inputs
// before long work, and calls the render and study libraries.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "command_support.h"
#include "commands.h"
#include "guidefield/core/error.h"
#include "guidefield/raycast/walkable.h"
#include "guidefield/render/texture_renderer.h"
#include "guidefield/render/truth_view.h"
#include "guidefield/render/view_pictures.h"
#include "guidefield/scenes/truth.h"
#include "guidefield/study/rank_statistics.h"
#include "guidefield/study/truth_study.h"
#include "internal/files.h"
#include "internal/stringprintf.h"
#include "progress_bar.h"

namespace gf::cli {
namespace {

// --rescaled-photos: the photos were resized after reconstruction.
PhotoSize PhotoSizeFor(bool rescaled) { return rescaled ? PhotoSize::kRescaled : PhotoSize::kExact; }

// The scene's photos; a size that disagrees with the cameras' is refused
// unless `rescaled`, and the refusal says so.
std::vector<Photo> LoadPhotos(const Scene& scene, bool rescaled) {
  try {
    return LoadScenePhotos(scene, PhotoSizeFor(rescaled));
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (!rescaled && message.find(" pixels but camera ") != std::string::npos) {
      throw InputError(message + " (if the photos were resized after reconstruction, give --rescaled-photos)");
    }
    throw;
  }
}

namespace fs = std::filesystem;

// "name.png" → "name_suffix.png".
std::string WithSuffix(const std::string& path, const std::string& suffix) {
  fs::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

// The truth file of a scene: the flag, else the scene's own "truth".
std::string TruthPathOf(const Scene& scene, const std::string& flag_value) {
  if (!flag_value.empty()) return flag_value;
  if (scene.Settings().truth_path.empty()) {
    throw InputError(scene.Source() + ": the scene names no truth file; give --truth (made by: guidefield scene bathhouse --truth)");
  }
  return scene.Settings().truth_path;
}

void PrintStatistics(const TruthSummary& summary) {
  const char* metric_names[2] = {"Eq. 1 (ulr)     ", "Eq. 2 (proposed)"};
  std::printf("%zu views, %zu rows (%zu with coverage >= threshold), mean coverage %.3f\n", summary.views,
              summary.rows, summary.used_rows, summary.mean_coverage);
  std::printf("                  rho pooled  rho per view  AUSE    argmin<nearest  E argmin  E nearest  E best\n");
  for (int m = 0; m < 2; ++m) {
    const TruthStatistics& s = summary.statistics[m][0];
    std::printf("%s  %10.3f  %12.3f  %6.3f  %14.2f  %8.4f  %9.4f  %6.4f\n", metric_names[m],
                s.spearman_pooled.value_or(0.0), s.spearman_within_view.value_or(0.0), s.sparsification.ause,
                s.argmin_beats_nearest, s.mean_error_argmin, s.mean_error_nearest, s.mean_error_best);
  }
  std::printf("(E = mean absolute error in linear RGB; NCC statistics in summary.json)\n");
}

// The views worth looking at: the two whose textures Φ ranks worst against
// the true error (lowest Spearman ρ of Eq. 2 within the view, MAE) and the
// one it ranks best. View indices, worst first.
std::vector<int> ViewsToShow(const std::vector<TruthRow>& rows) {
  std::vector<std::pair<double, int>> rho;  // (ρ, view)
  for (std::size_t first = 0; first < rows.size();) {
    std::size_t end = first;
    std::vector<double> phi, error;
    while (end < rows.size() && rows[end].view == rows[first].view) {
      if (rows[end].used) {
        phi.push_back(rows[end].phi_eq2);
        error.push_back(rows[end].error.mean_absolute_error);
      }
      ++end;
    }
    if (phi.size() >= 3) {
      if (const std::optional<double> r = SpearmanRho(phi, error)) rho.emplace_back(*r, rows[first].view);
    }
    first = end;
  }
  std::sort(rho.begin(), rho.end());
  std::vector<int> views;
  for (std::size_t k = 0; k < rho.size() && k < 2; ++k) views.push_back(rho[k].second);
  if (rho.size() > 2) views.push_back(rho.back().second);
  return views;
}

// views/NAME_{truth,argmin,nearest,error_argmin,error_nearest}.png for one view.
void WriteViewPictures(const std::string& directory, const std::string& name, const TruthJudge& judge,
                       const Camera& camera, const RenderedView& truth, const std::vector<TruthRow>& rows, int view) {
  const TruthRow *argmin = nullptr, *nearest = nullptr;
  for (const TruthRow& row : rows) {
    if (row.view != view) continue;
    if (row.argmin_eq2) argmin = &row;
    if (row.nearest) nearest = &row;
  }
  if (!argmin || !nearest) return;
  MakeDirectories(directory);
  truth.ToImage().WritePng(directory + "/" + name + "_truth.png");
  for (const auto& [suffix, row] : {std::pair<const char*, const TruthRow*>{"argmin", argmin}, {"nearest", nearest}}) {
    const RenderedView rendered = judge.RenderTexture(camera, row->texture, truth.width, truth.height);
    rendered.ToImage().WritePng(directory + "/" + name + "_" + suffix + ".png");
    const std::string title = StringPrintf("%s texture %d: Phi_c %.3f, MAE %.4f", suffix, row->texture, row->phi_eq2,
                                           row->error.mean_absolute_error);
    ErrorHeatmap(rendered, truth, title, 0.3).WritePng(directory + "/" + name + "_error_" + suffix + ".png");
  }
}

}  // namespace

int RunRender(const RenderArgs& args) {
  RequireExtension(args.out_path, ".png", "--out");
  if (args.pose.empty() == args.camera_path.empty()) throw InputError("render: give exactly one of --pose and --camera");
  const std::optional<Pose> pose = args.pose.empty() ? std::nullopt : std::optional<Pose>(ParsePose(args.pose, "--pose"));
  RequireWritable(args.out_path, "--out");
  const auto threads = LimitThreads(args.threads);
  const Scene scene = LoadScene(args.scene_path);
  ViewSettings view = scene.Settings().view;
  if (args.width < 0 || args.height < 0) throw InputError("--width/--height: must be positive");
  Camera camera;
  if (pose) {
    if (args.width > 0) view.width = args.width;
    if (args.height > 0) view.height = args.height;
    view.Validate("--width/--height");
    camera = PoseCamera(*pose, scene.Settings().eye_height_m, view);
  } else {
    camera = ForFlag("--camera", [&] { return LoadCamerasJson(args.camera_path).front(); });
    if (camera.model == CameraModel::kPinhole) {
      view.width = args.width > 0 ? args.width : camera.intrinsics.width;
      view.height = args.height > 0 ? args.height : (args.width > 0 ? static_cast<int>(std::lround(
                                                                          args.width * static_cast<double>(camera.intrinsics.height) / camera.intrinsics.width))
                                                                    : camera.intrinsics.height);
    } else {
      view.width = args.width > 0 ? args.width : 1024;
      view.height = args.height > 0 ? args.height : view.width / 2;
    }
    view.Validate("--width/--height");
  }
  const std::optional<TruthScene> truth =
      args.with_truth ? std::optional<TruthScene>(LoadTruth(TruthPathOf(scene, ""))) : std::nullopt;
  std::vector<Photo> photos = LoadPhotos(scene, args.rescaled_photos);

  FieldOptions options = FieldOptions::FromScene(scene);
  options.view = view;
  const FieldEvaluator field(scene, options);
  const CameraRays rays = MakeCameraRays(camera, view.width, view.height, pose ? "--pose" : "--camera");
  const FieldSample sample = field.EvaluateRays(rays);
  const int texture = ChooseTexture(args.texture, sample, scene.Cameras().size());
  const TextureRenderer renderer(scene, field.GetRaycaster(), std::move(photos), PhotoSizeFor(args.rescaled_photos));
  const RenderedView rendered = renderer.Render(rays, texture);
  // The view, and with --with-truth its true view and error: all or none.
  StagedFolder out(ParentFolder(args.out_path));
  rendered.ToImage().WritePng(StagedPath(out, args.out_path));
  std::optional<ImageError> error;
  if (truth) {
    const Raycaster truth_raycaster(truth->mesh);
    const RenderedView true_view = RenderTrueView(truth_raycaster, truth->mesh, truth->albedo, camera, view.width,
                                                  view.height, 3);
    true_view.ToImage().WritePng(StagedPath(out, WithSuffix(args.out_path, "_truth")));
    const ImageError e = CompareViews(rendered, true_view);
    const std::string title = StringPrintf("texture %d: mean |error| %.4f, 1 - NCC %.3f, coverage %.2f", texture,
                                           e.mean_absolute_error, e.ncc_error.value_or(0.0), e.coverage);
    ErrorHeatmap(rendered, true_view, title, 0.3).WritePng(StagedPath(out, WithSuffix(args.out_path, "_error")));
    error = e;
  }
  out.Commit();
  std::printf("wrote %s: %dx%d, texture %d (%s), Phi_c = %.4f (%s), argmin %d, nearest %d, coverage %.3f\n",
              args.out_path.c_str(), view.width, view.height, texture, scene.Cameras()[texture].name.c_str(),
              sample.per_texture[texture], MetricName(options.metric), sample.texture, sample.nearest_texture,
              rendered.Coverage());
  if (error) {
    std::printf("true view %s, error %s: MAE %.4f (linear RGB), 1 - NCC %.4f\n",
                WithSuffix(args.out_path, "_truth").c_str(), WithSuffix(args.out_path, "_error").c_str(),
                error->mean_absolute_error, error->ncc_error.value_or(0.0));
  }
  return 0;
}

int RunTruth(const TruthArgs& args) {
  if (args.out_dir.empty()) throw InputError("--out: give an output folder");
  if (!args.trajectory_path.empty() && args.poses != 200) {
    throw InputError("truth: give either --poses N (with --seed) or --trajectory FILE, not both");
  }
  if (args.poses < 1 || args.poses > 100000) throw InputError("--poses: must be in [1, 100000]");
  if (args.stride < 0) throw InputError("--stride: must be >= 0");
  TruthOptions options;
  options.width = args.width;
  options.height = args.height;
  options.supersample = args.supersample;
  options.min_coverage = args.min_coverage;
  ForFlag("--width/--height/--supersample/--min-coverage", [&] { options.Validate("truth"); });
  RequireWritable(args.out_dir + "/summary.json", "--out");
  const auto threads = LimitThreads(args.threads);
  const Scene scene = LoadScene(args.scene_path);
  const TruthScene truth = LoadTruth(TruthPathOf(scene, args.truth_path));
  std::vector<Photo> photos = LoadScenePhotos(scene);

  std::vector<Pose> poses;
  std::vector<double> times;
  if (!args.trajectory_path.empty()) {
    const TimedPoses read = ReadTrajectoryPoses(args.trajectory_path);
    const std::size_t stride =
        args.stride > 0 ? static_cast<std::size_t>(args.stride) : std::max<std::size_t>(1, (read.poses.size() + 199) / 200);
    for (std::size_t k = 0; k < read.poses.size(); k += stride) {
      poses.push_back(read.poses[k]);
      times.push_back(read.times_s[k]);
    }
  }
  options.progress = TerminalProgress();
  const TruthJudge judge(scene, std::move(photos), &truth, options);
  if (args.trajectory_path.empty()) {
    poses = RandomWalkablePoses(scene, judge.GetRaycaster(), static_cast<std::size_t>(args.poses), args.seed);
    if (poses.empty()) throw InputError(args.scene_path + ": no walkable pose found in the bounds");
  }
  std::vector<TruthRow> rows = RunTruthStudy(judge, poses, times, args.leave_one_out);
  const TruthSummary summary = SummarizeTruth(rows, options);
  nlohmann::json extra;
  extra["scene"] = args.scene_path;
  extra["seed"] = args.seed;
  if (!args.trajectory_path.empty()) extra["trajectory"] = args.trajectory_path;
  StagedFolder out(args.out_dir);
  WriteTruthStudy(out.Dir(), rows, summary, options, extra.dump());
  ViewSettings view = scene.Settings().view;
  view.width = options.width;
  view.height = options.height;
  for (int v : ViewsToShow(rows)) {
    const Camera camera = PoseCamera(poses[static_cast<std::size_t>(v)], scene.Settings().eye_height_m, view);
    const RenderedView true_view = judge.RenderTruth(camera, options.width, options.height, options.supersample);
    WriteViewPictures(out.Dir() + "/views", "view" + std::to_string(v), judge, camera, true_view, rows, v);
  }
  out.Commit();
  PrintStatistics(summary);
  std::printf("wrote %s/truth.csv, summary.json, charts, and views/ (the worst- and best-ranked views)\n",
              args.out_dir.c_str());
  return 0;
}

int RunRephoto(const RephotoArgs& args) {
  if (args.out_dir.empty()) throw InputError("--out: give an output folder");
  if (!(std::isfinite(args.scale) && args.scale > 0.0)) throw InputError("--scale: must be a finite number > 0");
  if (args.max_width < 8 || args.max_width > 4096) throw InputError("--max-width: must be in [8, 4096]");
  RequireWritable(args.out_dir + "/summary.json", "--out");
  const auto threads = LimitThreads(args.threads);
  // The reconstruction as a scene: its mesh, the COLMAP cameras, the photos.
  std::vector<Camera> cameras = LoadColmapText(args.colmap_dir);
  Mesh mesh = Mesh::Load(args.mesh_path);
  if (args.scale != 1.0) {
    std::vector<glm::vec3> vertices = mesh.Vertices();
    for (glm::vec3& v : vertices) v *= static_cast<float>(args.scale);
    std::vector<glm::uvec3> triangles = mesh.Triangles();
    mesh = Mesh::FromTriangles(std::move(vertices), std::move(triangles), args.mesh_path);
    for (Camera& c : cameras) c.position *= args.scale;
  }
  SceneSettings settings;
  settings.bounds = {mesh.BoundsMin().x, mesh.BoundsMin().y, mesh.BoundsMax().x, mesh.BoundsMax().y};
  if (!(settings.bounds.xmin < settings.bounds.xmax && settings.bounds.ymin < settings.bounds.ymax)) {
    settings.bounds = {settings.bounds.xmin - 1, settings.bounds.ymin - 1, settings.bounds.xmax + 1,
                       settings.bounds.ymax + 1};
  }
  settings.photo_directory = args.images_dir;
  const Scene scene(std::move(mesh), std::move(cameras), settings, args.colmap_dir);
  std::vector<Photo> photos = LoadPhotos(scene, args.rescaled_photos);

  TruthOptions options;
  options.min_coverage = args.min_coverage;
  options.photo_size = PhotoSizeFor(args.rescaled_photos);
  ForFlag("--min-coverage", [&] { options.Validate("rephoto"); });
  const TruthJudge judge(scene, std::move(photos), nullptr, options);
  const std::size_t count = scene.Cameras().size();
  if (count < 2) throw InputError(args.colmap_dir + ": leave-one-out needs at least 2 images");
  std::vector<std::vector<TruthRow>> per_view(count);
  ProgressBar bar("held-out photos", count);
  for (std::size_t k = 0; k < count; ++k) {
    const Camera& camera = scene.Cameras()[k];
    const Photo& photo = judge.Renderer().Photos()[k];
    const int width = std::min(args.max_width, photo.Width());
    const int height = std::max(1, static_cast<int>(std::lround(static_cast<double>(photo.Height()) * width / photo.Width())));
    const RenderedView truth = ResamplePhoto(photo, width, height);
    per_view[k] = judge.JudgeView(camera, &truth, static_cast<int>(k), /*truth_where_mesh=*/true);
    for (TruthRow& row : per_view[k]) {
      row.view = static_cast<int>(k);
      row.label = camera.photo;
    }
    bar.Advance();
  }
  bar.Finish();
  std::vector<TruthRow> rows;
  for (auto& v : per_view) rows.insert(rows.end(), v.begin(), v.end());
  const TruthSummary summary = SummarizeTruth(rows, options);
  nlohmann::json extra;
  extra["colmap"] = args.colmap_dir;
  extra["images"] = args.images_dir;
  extra["mesh"] = args.mesh_path;
  extra["scale"] = args.scale;
  extra["held_out_photos"] = count;
  StagedFolder out(args.out_dir);
  WriteTruthStudy(out.Dir(), rows, summary, options, extra.dump());
  for (int v : ViewsToShow(rows)) {
    const std::size_t k = static_cast<std::size_t>(v);
    const Photo& photo = judge.Renderer().Photos()[k];
    const int width = std::min(args.max_width, photo.Width());
    const int height = std::max(1, static_cast<int>(std::lround(static_cast<double>(photo.Height()) * width / photo.Width())));
    WriteViewPictures(out.Dir() + "/views", "view" + std::to_string(v), judge, scene.Cameras()[k],
                      ResamplePhoto(photo, width, height), rows, v);
  }
  out.Commit();
  PrintStatistics(summary);
  std::printf("wrote %s/truth.csv, summary.json, charts, and views/ (the worst- and best-ranked views)\n",
              args.out_dir.c_str());
  return 0;
}

}  // namespace gf::cli
