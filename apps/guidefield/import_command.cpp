// guidefield import: a reconstruction (COLMAP text or binary, or a Metashape
// cameras.xml, and its mesh)
// made into a scene folder in metres, z up, the floor at z = 0.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli_util.h"
#include "command_support.h"
#include "commands.h"
#include "guidefield/core/error.h"
#include "guidefield/scene/import.h"

namespace gf::cli {
namespace {

// "+z", "-y", "x" or "X,Y,Z".
glm::dvec3 ParseUp(const std::string& text) {
  const std::string axes = "xyz";
  std::string t = text;
  double sign = 1.0;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    sign = t[0] == '-' ? -1.0 : 1.0;
    t = t.substr(1);
  }
  if (t.size() == 1 && axes.find(t[0]) != std::string::npos) {
    glm::dvec3 up(0.0);
    up[static_cast<int>(axes.find(t[0]))] = sign;
    return up;
  }
  const Pose p = ForFlag("--up", [&] { return ParsePose(text, "--up"); });  // three numbers
  return {p.x_m, p.y_m, p.theta_deg};
}

}  // namespace

int RunImport(const ImportArgs& args) {
  if (args.colmap_dir.empty() == args.metashape_path.empty()) {
    throw InputError("import: give one of --colmap DIR (a COLMAP text or binary model) and --metashape FILE (cameras.xml)");
  }
  ImportOptions options;
  if (!args.up.empty()) options.up = ParseUp(args.up);
  options.scale = args.scale;
  options.camera_height_m = args.camera_height_m;
  options.eye_height_m = args.eye_height_m;
  if (!args.bounds.empty()) {
    const std::optional<std::vector<double>> b = ParseNumbers(args.bounds, 4);
    if (!b) throw InputError("--bounds: '" + args.bounds + "' is not XMIN,YMIN,XMAX,YMAX (four finite numbers, metres)");
    options.bounds = Bounds{(*b)[0], (*b)[1], (*b)[2], (*b)[3]};
  }
  ForFlag("--up/--scale/--camera-height/--eye-height/--bounds", [&] { options.Validate("import"); });
  RequireWritable(args.out_dir + "/scene.json", "--out");

  // Metashape's cameras come in the chunk's world frame (georeferenced when
  // the chunk is), the frame its model exports are in.
  const std::string source = args.colmap_dir.empty() ? args.metashape_path : args.colmap_dir;
  std::vector<Camera> cameras =
      args.colmap_dir.empty() ? LoadMetashapeXml(args.metashape_path) : LoadColmapModel(args.colmap_dir);
  Mesh mesh = Mesh::Load(args.mesh_path);
  SceneSettings settings;
  if (!args.images_dir.empty()) settings.photo_directory = std::filesystem::absolute(args.images_dir).string();
  ImportReport report;
  const Scene scene =
      ImportReconstruction(std::move(mesh), std::move(cameras), options, settings, source, &report);
  StagedFolder out(args.out_dir);
  scene.Write(out.Dir(), out.Final());
  out.Commit();
  std::printf("up axis     (%.4f, %.4f, %.4f) in the model: %s\n", report.up.x, report.up.y, report.up.z,
              report.up_reason.c_str());
  std::printf("floor       at %.4g model units along it: %s\n", report.floor_height, report.floor_reason.c_str());
  std::printf("heading     turned %.2f deg about the up axis: %s\n", report.heading_deg, report.heading_reason.c_str());
  std::printf("scale       %.6g m per unit: %s\n", report.scale, report.scale_reason.c_str());
  std::printf("cameras     %zu, %.3f m above the floor on average\n", scene.Cameras().size(), report.camera_height_m);
  std::printf("eye height  %.3f m: %s\n", report.eye_height_m, report.eye_reason.c_str());
  std::printf("bounds      [%.2f, %.2f] x [%.2f, %.2f] m: %s\n", report.bounds.xmin, report.bounds.xmax,
              report.bounds.ymin, report.bounds.ymax, report.bounds_reason.c_str());
  std::printf("wrote %s/scene.json (%zu faces; the choices above are in its \"import\")\n", args.out_dir.c_str(),
              scene.GetMesh().FaceCount());
  return 0;
}

}  // namespace gf::cli
