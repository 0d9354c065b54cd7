// guidefield — truth files and the bathhouse with a truth.
#include "guidefield/scenes/truth.h"

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "guidefield/core/error.h"
#include "guidefield/raycast/raycaster.h"
#include "internal/files.h"
#include "internal/json_util.h"
#include "internal/progress_reporter.h"

namespace gf {
namespace fs = std::filesystem;
using json_util::json;

AlbedoFunction AlbedoByName(const std::string& name, const std::string& context) {
  if (name == "bathhouse") return BathhouseAlbedo;
  throw InputError(context + ": unknown texture '" + json_util::OneLine(name) + "' (known: bathhouse)");
}

TruthScene LoadTruth(const std::string& path) {
  const json root = json_util::ParseFile(path);
  if (!root.is_object()) throw InputError(path + ": expected a JSON object {\"mesh\": ..., \"texture\": ...}");
  json_util::RequireOnlyKeys(root, {"mesh", "texture"}, path);
  if (!root.contains("mesh") || !root.at("mesh").is_string()) {
    throw InputError(path + ": 'mesh' must be the path of the true mesh");
  }
  const std::string texture = json_util::StringOr(root, "texture", "", path);
  if (texture.empty()) throw InputError(path + ": 'texture' is missing (known: bathhouse)");
  AlbedoFunction albedo = AlbedoByName(texture, path);
  const fs::path mesh = root.at("mesh").get<std::string>();
  const fs::path mesh_path = mesh.is_absolute() ? mesh : fs::path(path).parent_path() / mesh;
  return TruthScene{Mesh::Load(mesh_path.lexically_normal().string()), std::move(albedo), texture, path};
}

void TruthSceneOptions::Validate(const std::string& context) const {
  const auto check = [&](const char* name, int value, int lo, int hi) {
    if (value < lo || value > hi) {
      throw InputError(context + ": " + name + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got " + std::to_string(value));
    }
  };
  check("photo width", photo_width, 8, 16384);
  check("photo height", photo_height, 8, 16384);
  check("supersample", supersample, 1, 8);
  // The photos are rendered with supersample² rays a pixel: those are the image's.
  RequireImageSize(static_cast<long long>(photo_width) * supersample, static_cast<long long>(photo_height) * supersample,
                   context + ": photo width and height times supersample");
}

Scene WriteBathhouseWithTruth(const std::string& directory, const BathhouseOptions& bathhouse,
                              const TruthSceneOptions& options) {
  options.Validate("bathhouse truth");
  const Scene reconstruction = MakeBathhouse(bathhouse);
  const Mesh true_mesh = MakeBathhouseTrueMesh(bathhouse);
  const Raycaster true_raycaster(true_mesh);

  MakeDirectories(directory + "/photos");
  std::vector<Camera> cameras = reconstruction.Cameras();
  ProgressReporter progress(options.progress, "photos", cameras.size());
  for (Camera& camera : cameras) {
    camera.photo = camera.name + ".png";
    const RenderedView photo = RenderTrueView(true_raycaster, true_mesh, BathhouseAlbedo, camera, options.photo_width,
                                              options.photo_height, options.supersample);
    photo.ToImage().WritePng(directory + "/photos/" + camera.photo);
    progress.Advance();
  }
  progress.Finish();
  true_mesh.WritePly(directory + "/truth_mesh.ply");
  WriteFileAtomically(directory + "/truth.json",
                      json{{"mesh", "truth_mesh.ply"}, {"texture", "bathhouse"}}.dump(2) + "\n");

  SceneSettings settings = reconstruction.Settings();
  settings.photo_directory = directory + "/photos";
  settings.truth_path = directory + "/truth.json";
  Mesh mesh = reconstruction.GetMesh();
  Scene scene(std::move(mesh), std::move(cameras), settings, "bathhouse");
  scene.Write(directory);  // scene.json last
  return scene;
}

}  // namespace gf
