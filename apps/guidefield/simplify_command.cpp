// guidefield simplify: the scene's mesh no finer than its view resolves from
// the walkable area (scene/simplify.h), written as a new scene folder, and Φ
// compared with the original at seeded walkable poses.
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "command_support.h"
#include "commands.h"
#include "guidefield/core/error.h"
#include "guidefield/field/field.h"
#include "guidefield/raycast/walkable.h"
#include "guidefield/scene/simplify.h"
#include "guidefield/study/field_change.h"

namespace gf::cli {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int RunSimplify(const SimplifyArgs& args) {
  SimplifyOptions options;
  options.footprint_fraction = args.pixels;
  options.max_normal_deviation_deg = args.normal_deviation_deg;
  options.max_edge_pixels = args.max_edge_pixels;
  ForFlag("--pixels/--normal-deg/--max-edge", [&] { options.Validate("simplify"); });
  RequireWritable(args.out_dir + "/scene.json", "--out");
  const auto threads = LimitThreads(args.threads);
  const Scene original = LoadScene(args.scene_path);

  auto start = std::chrono::steady_clock::now();
  SimplifyReport report;
  Mesh mesh = SimplifyForField(original, options, &report);
  const double simplify_seconds = SecondsSince(start);
  std::printf("faces       %zu -> %zu (%.1f %%) in %.1f s\n", report.faces_before, report.faces_after,
              100.0 * static_cast<double>(report.faces_after) / static_cast<double>(report.faces_before),
              simplify_seconds);
  std::printf("error bound %.2f pixel footprints (central pixel %.3g mrad): %.3g m at the nearest vertex, "
              "%.3g m at the median one; normals turn at most %.1f deg\n",
              options.footprint_fraction, 1e3 * report.pixel_angle_rad, report.nearest_error_bound_m,
              report.median_error_bound_m, options.max_normal_deviation_deg);

  SceneSettings settings = original.Settings();
  nlohmann::ordered_json record = nlohmann::ordered_json::parse(SimplificationJson(options, report));
  record["source_mesh_faces"] = report.faces_before;
  Scene simplified(std::move(mesh), original.Cameras(), settings, args.out_dir + "/scene.json");

  if (args.check_poses > 0) {  // the evaluators end with this block, before the scene is moved on
    FieldOptions field_options = FieldOptions::FromScene(original);
    field_options.threads = 1;
    start = std::chrono::steady_clock::now();
    const FieldEvaluator before(original, field_options);
    const double build_before = SecondsSince(start);
    start = std::chrono::steady_clock::now();
    const FieldEvaluator after(simplified, field_options);
    const double build_after = SecondsSince(start);
    const std::vector<Pose> poses = RandomWalkablePoses(original, before.GetRaycaster(),
                                                        static_cast<std::size_t>(args.check_poses), args.seed);
    if (poses.empty()) throw InputError(args.scene_path + ": no walkable pose to compare Phi at");
    const FieldChange change = MeasureFieldChange(before, after, poses);
    std::printf("Phi         |change| at %zu seeded poses (seed %llu): max %.2e, mean %.2e, p95 %.2e; "
                "nearest texture's max %.2e; argmin texture changed at %zu\n",
                change.poses, static_cast<unsigned long long>(args.seed), change.max_abs_phi_change,
                change.mean_abs_phi_change, change.p95_abs_phi_change, change.max_abs_phi_nearest_change,
                change.texture_changes);
    std::printf("one Phi     %.0f us -> %.0f us (median, one thread, %dx%d)\n", 1e6 * change.median_seconds_original,
                1e6 * change.median_seconds_changed, field_options.view.width, field_options.view.height);
    std::printf("tables      %.1f MB -> %.1f MB (visibility and quality); built in %.1f s -> %.1f s\n",
                1e-6 * static_cast<double>(before.Visibility().MemoryBytes() + before.Table().MemoryBytes()),
                1e-6 * static_cast<double>(after.Visibility().MemoryBytes() + after.Table().MemoryBytes()),
                build_before, build_after);
    record["check"] = {{"poses", change.poses},
                       {"seed", args.seed},
                       {"max_abs_phi_change", change.max_abs_phi_change},
                       {"mean_abs_phi_change", change.mean_abs_phi_change},
                       {"p95_abs_phi_change", change.p95_abs_phi_change},
                       {"max_abs_phi_nearest_change", change.max_abs_phi_nearest_change},
                       {"texture_changes", change.texture_changes}};
  }
  settings.simplification_json = record.dump();
  StagedFolder out(args.out_dir);
  std::move(simplified).WithSettings(settings).Write(out.Dir(), out.Final());
  out.Commit();
  std::printf("wrote %s/scene.json (its \"simplification\" records the bound and the check)\n", args.out_dir.c_str());
  return 0;
}

}  // namespace gf::cli
