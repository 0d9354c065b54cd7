#include "guidefield/scene/scene.h"

#include <cmath>
#include <filesystem>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "internal/check.h"
#include "internal/files.h"
#include "internal/json_util.h"

namespace gf {
namespace fs = std::filesystem;
using json_util::json;

Metric ParseMetric(const std::string& name, const std::string& context) {
  if (name == "proposed") return Metric::kProposed;
  if (name == "ulr") return Metric::kUlr;
  throw InputError(context + ": metric must be 'proposed' (Eq. 2) or 'ulr' (Eq. 1), got '" + name + "'");
}

const char* MetricName(Metric metric) { return metric == Metric::kProposed ? "proposed" : "ulr"; }

Scene::Scene(Mesh mesh, std::vector<Camera> cameras, SceneSettings settings, std::string source)
    : mesh_(std::move(mesh)), cameras_(std::move(cameras)), settings_(settings), source_(std::move(source)) {
  if (mesh_.FaceCount() == 0) throw InputError(source_ + ": the mesh has no faces");
  if (cameras_.empty()) throw InputError(source_ + ": no cameras");
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    const glm::dvec3& p = cameras_[c].position;
    if (!PointWithinCoordinateLimit(p)) {
      throw InputError(source_ + ": camera " + std::to_string(c) +
                       " has a non-finite position or one beyond 1e6 m (the coordinate limit)");
    }
  }
  if (!WithinCoordinateLimit(settings_.eye_height_m)) {
    throw InputError(source_ + ": eye_height is not finite or beyond 1e6 m (the coordinate limit)");
  }
  const Bounds& b = settings_.bounds;
  if (!(WithinCoordinateLimit(b.xmin) && WithinCoordinateLimit(b.ymin) && WithinCoordinateLimit(b.xmax) &&
        WithinCoordinateLimit(b.ymax))) {
    throw InputError(source_ + ": bounds are not finite or beyond 1e6 m (the coordinate limit)");
  }
  if (!(b.xmin < b.xmax && b.ymin < b.ymax)) {
    throw InputError(source_ + ": bounds must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax");
  }
  if (!std::isfinite(settings_.c_invisible) || settings_.c_invisible < 0.0) {
    throw InputError(source_ + ": c_invisible must be a finite number >= 0");
  }
  settings_.view.Validate(source_);
}

Scene Scene::Load(const std::string& path) {
  const json root = json_util::ParseFile(path);
  json_util::RequireOnlyKeys(root, {"mesh", "cameras", "eye_height", "bounds", "view", "c_invisible", "metric", "photos", "truth", "import", "simplification"},
                             path);
  const fs::path base = fs::path(path).parent_path();
  auto resolve = [&](const char* key) {
    if (!root.contains(key)) throw InputError(path + ": missing '" + std::string(key) + "'");
    if (!root.at(key).is_string()) throw InputError(path + ": '" + std::string(key) + "' must be a path string");
    const fs::path p = root.at(key).get<std::string>();
    return (p.is_absolute() ? p : base / p).lexically_normal().string();
  };
  const std::string mesh_path = resolve("mesh");
  const std::string cameras_path = resolve("cameras");
  const auto resolve_optional = [&](const char* key) { return root.contains(key) ? resolve(key) : std::string(); };

  SceneSettings settings;
  settings.eye_height_m = json_util::FiniteNumberOr(root, "eye_height", settings.eye_height_m, path);
  settings.c_invisible = json_util::FiniteNumberOr(root, "c_invisible", settings.c_invisible, path);
  settings.metric = ParseMetric(json_util::StringOr(root, "metric", "proposed", path), path);
  settings.photo_directory = resolve_optional("photos");
  settings.truth_path = resolve_optional("truth");
  if (root.contains("import")) {
    if (!root.at("import").is_object()) throw InputError(path + ": 'import' must be an object (how the scene was imported)");
    settings.import_json = root.at("import").dump();
  }
  if (root.contains("simplification")) {
    if (!root.at("simplification").is_object()) {
      throw InputError(path + ": 'simplification' must be an object (how the mesh was simplified)");
    }
    settings.simplification_json = root.at("simplification").dump();
  }
  if (root.contains("view")) {
    const json& view = root.at("view");
    const std::string where = path + ": view";
    json_util::RequireOnlyKeys(view, {"width", "height", "fov_deg", "fov_axis"}, where);
    settings.view.width = json_util::IntegerOr(view, "width", settings.view.width, where);
    settings.view.height = json_util::IntegerOr(view, "height", settings.view.height, where);
    settings.view.fov_deg = json_util::FiniteNumberOr(view, "fov_deg", settings.view.fov_deg, where);
    const std::string axis = json_util::StringOr(view, "fov_axis", "horizontal", where);
    if (axis == "horizontal") {
      settings.view.fov_axis = FovAxis::kHorizontal;
    } else if (axis == "vertical") {
      settings.view.fov_axis = FovAxis::kVertical;
    } else {
      throw InputError(where + ": fov_axis must be 'horizontal' or 'vertical', got '" + axis + "'");
    }
  }
  settings.view.Validate(path);
  bool have_bounds = false;
  if (root.contains("bounds")) {
    const json& b = root.at("bounds");
    if (!b.is_array() || b.size() != 4) throw InputError(path + ": bounds must be [xmin, ymin, xmax, ymax]");
    double v[4];
    for (int i = 0; i < 4; ++i) v[i] = json_util::FiniteValue(b[i], "bounds[" + std::to_string(i) + "]", path);
    settings.bounds = {v[0], v[1], v[2], v[3]};
    have_bounds = true;
  }

  Mesh mesh = Mesh::Load(mesh_path);
  std::error_code ec;
  const std::string cameras_file = fs::path(cameras_path).filename().string();
  const bool colmap_file = cameras_file == "cameras.txt" || cameras_file == "images.txt" ||
                           cameras_file == "cameras.bin" || cameras_file == "images.bin";
  std::vector<Camera> cameras = fs::is_directory(cameras_path, ec) || colmap_file ? LoadColmapModel(cameras_path)
                                                                                  : LoadCamerasJson(cameras_path);
  if (!have_bounds) {
    settings.bounds = {mesh.BoundsMin().x, mesh.BoundsMin().y, mesh.BoundsMax().x, mesh.BoundsMax().y};
  }
  return Scene(std::move(mesh), std::move(cameras), settings, path);
}

std::string Scene::PhotoPath(std::size_t camera) const {
  GF_CHECK_LT(camera, cameras_.size());
  if (settings_.photo_directory.empty()) throw InputError(source_ + ": the scene names no photo folder ('photos')");
  const Camera& c = cameras_[camera];
  if (c.photo.empty()) {
    throw InputError(source_ + ": camera " + std::to_string(camera) + " (" + c.name + ") names no photo");
  }
  return (fs::path(settings_.photo_directory) / c.photo).lexically_normal().string();
}

Scene Scene::WithSettings(SceneSettings settings) && {
  return Scene(std::move(mesh_), std::move(cameras_), std::move(settings), std::move(source_));
}

void Scene::Write(const std::string& directory, const std::string& read_from) const {
  MakeDirectories(directory);
  mesh_.WritePly(directory + "/mesh.ply");
  WriteCamerasJson(directory + "/cameras.json", cameras_);
  json root;
  root["mesh"] = "mesh.ply";
  root["cameras"] = "cameras.json";
  root["eye_height"] = settings_.eye_height_m;
  root["bounds"] = {settings_.bounds.xmin, settings_.bounds.ymin, settings_.bounds.xmax, settings_.bounds.ymax};
  root["view"] = {{"width", settings_.view.width},
                  {"height", settings_.view.height},
                  {"fov_deg", settings_.view.fov_deg},
                  {"fov_axis", settings_.view.fov_axis == FovAxis::kHorizontal ? "horizontal" : "vertical"}};
  root["c_invisible"] = settings_.c_invisible;
  root["metric"] = MetricName(settings_.metric);
  const auto relative = [&](const std::string& p) {
    std::error_code ec;
    const fs::path r = fs::relative(fs::absolute(p, ec), fs::absolute(read_from.empty() ? directory : read_from, ec), ec);
    return ec || r.empty() ? fs::absolute(p).lexically_normal().string() : r.string();
  };
  if (!settings_.photo_directory.empty()) root["photos"] = relative(settings_.photo_directory);
  if (!settings_.truth_path.empty()) root["truth"] = relative(settings_.truth_path);
  if (!settings_.import_json.empty()) root["import"] = json::parse(settings_.import_json);
  if (!settings_.simplification_json.empty()) root["simplification"] = json::parse(settings_.simplification_json);
  WriteFileAtomically(directory + "/scene.json", root.dump(2) + "\n");
}

}  // namespace gf
