// guidefield — camera files in JSON: reading and writing.
#include "guidefield/scene/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "guidefield/core/error.h"
#include "internal/json_util.h"
#include "internal/number.h"
#include "internal/files.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

using json_util::json;
using json_util::OneLine;

// Cameras are named in messages as ParseCamera names them.
constexpr json_util::ListNaming kCameraList{"cameras", "camera"};

constexpr double kOrthonormalTolerance = 1e-6;
constexpr const char* kOmnidirectionalName = "omnidirectional";
constexpr const char* kPinholeName = "pinhole";


// ---------------------------------------------------------------------------
// Validation shared by loading and writing.

// max-abs of RᵀR − I.
double OrthonormalityError(const glm::dmat3& r) {
  const glm::dmat3 gram = glm::transpose(r) * r;
  double worst = 0.0;
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) {
      const double expected = (row == col) ? 1.0 : 0.0;
      worst = std::max(worst, std::abs(gram[col][row] - expected));
    }
  }
  return worst;
}

std::string FormatNumber(double value) { return StringPrintf("%.3g", value); }

// Checks the rotation; `where` is the message prefix naming file and camera.
void ValidateRotation(const glm::dmat3& r, const std::string& where) {
  const double error = OrthonormalityError(r);
  if (!(error <= kOrthonormalTolerance)) {
    throw InputError(where + ": rotation is not orthonormal (max |R^T R - I| = " +
                     FormatNumber(error) + ", tolerance 1e-06)");
  }
  const double det = glm::determinant(r);
  if (!(det > 0.0)) {
    throw InputError(where + ": rotation has determinant " + FormatNumber(det) +
                     " (a reflection), expected +1");
  }
}

void ValidateIntrinsics(const PinholeIntrinsics& k, const std::string& where) {
  const std::pair<const char*, double> numbers[] = {
      {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}};
  for (const auto& [key, value] : numbers) {
    if (!std::isfinite(value)) {
      throw InputError(where + ": intrinsics." + key + " is not a finite number");
    }
  }
  if (!(k.fx > 0.0)) throw InputError(where + ": intrinsics.fx must be > 0, got " + FormatNumber(k.fx));
  if (!(k.fy > 0.0)) throw InputError(where + ": intrinsics.fy must be > 0, got " + FormatNumber(k.fy));
  if (k.width <= 0) {
    throw InputError(where + ": intrinsics.width must be a positive integer, got " +
                     std::to_string(k.width));
  }
  if (k.height <= 0) {
    throw InputError(where + ": intrinsics.height must be a positive integer, got " +
                     std::to_string(k.height));
  }
}

std::string CameraWhere(const std::string& path, std::size_t index, const std::string& name) {
  return path + ": camera " + std::to_string(index) + " (" + name + ")";
}

// ---------------------------------------------------------------------------
// JSON reading.

glm::dvec3 ParseVec3(const json& value, const std::string& label, const std::string& where) {
  if (!value.is_array() || value.size() != 3) {
    throw InputError(where + ": " + label + " must be an array of 3 numbers");
  }
  glm::dvec3 result(0.0);
  for (int i = 0; i < 3; ++i) {
    result[i] =
        json_util::FiniteValue(value[static_cast<std::size_t>(i)], label + "[" + std::to_string(i) + "]", where);
  }
  return result;
}

// JSON holds rows; glm stores columns: m[col][row] = rows[row][col].
glm::dmat3 ParseRotation(const json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) {
    throw InputError(where + ": rotation must be an array of 3 rows of 3 numbers");
  }
  glm::dmat3 r(1.0);
  for (std::size_t row = 0; row < 3; ++row) {
    const json& row_value = value[row];
    if (!row_value.is_array() || row_value.size() != 3) {
      throw InputError(where + ": rotation[" + std::to_string(row) +
                       "] must be an array of 3 numbers");
    }
    for (std::size_t col = 0; col < 3; ++col) {
      r[static_cast<glm::length_t>(col)][static_cast<glm::length_t>(row)] = json_util::FiniteValue(
          row_value[col], "rotation[" + std::to_string(row) + "][" + std::to_string(col) + "]",
          where);
    }
  }
  ValidateRotation(r, where);
  return r;
}

// The distortion models by their JSON names.
struct DistortionName {
  DistortionModel model;
  const char* name;
};
constexpr DistortionName kDistortionNames[] = {{DistortionModel::kSimpleRadial, "simple_radial"},
                                               {DistortionModel::kRadial, "radial"},
                                               {DistortionModel::kOpenCv, "opencv"}};

LensDistortion ParseDistortion(const json& value, const std::string& where) {
  const std::string here = where + ": intrinsics.distortion";
  if (!value.is_object()) throw InputError(here + " must be an object {model, k1, k2, p1, p2}");
  json_util::RequireOnlyKeys(value, {"model", "k1", "k2", "k3", "p1", "p2"}, here);
  const std::string name = json_util::StringOr(value, "model", "", here);
  LensDistortion lens;
  bool known = false;
  for (const DistortionName& entry : kDistortionNames) {
    if (name == entry.name) lens.model = entry.model, known = true;
  }
  if (!known) {
    throw InputError(here + ": model must be \"simple_radial\", \"radial\" or \"opencv\", got \"" + OneLine(name) +
                     "\"");
  }
  lens.k1 = json_util::FiniteNumberOr(value, "k1", 0.0, here);
  lens.k2 = json_util::FiniteNumberOr(value, "k2", 0.0, here);
  lens.k3 = json_util::FiniteNumberOr(value, "k3", 0.0, here);
  lens.p1 = json_util::FiniteNumberOr(value, "p1", 0.0, here);
  lens.p2 = json_util::FiniteNumberOr(value, "p2", 0.0, here);
  const bool uses_k2 = lens.model != DistortionModel::kSimpleRadial;
  const bool uses_p = lens.model == DistortionModel::kOpenCv;
  if ((!uses_k2 && lens.k2 != 0.0) || (!uses_p && (lens.k3 != 0.0 || lens.p1 != 0.0 || lens.p2 != 0.0))) {
    throw InputError(here + ": " + name + " has no " + (uses_k2 ? "k3, p1, p2" : "k2, k3, p1, p2") +
                     " (use \"opencv\" for tangential distortion)");
  }
  return lens;
}

PinholeIntrinsics ParseIntrinsics(const json& value, const std::string& where) {
  if (!value.is_object()) {
    throw InputError(where + ": intrinsics must be an object {fx, fy, cx, cy, width, height}");
  }
  json_util::RequireOnlyKeys(value, {"fx", "fy", "cx", "cy", "width", "height", "distortion"}, where + ": intrinsics");
  for (const char* key : {"fx", "fy", "cx", "cy", "width", "height"}) {
    if (!value.contains(key)) throw InputError(where + ": intrinsics." + key + " is missing");
  }
  PinholeIntrinsics k;
  k.fx = json_util::FiniteValue(value.at("fx"), "intrinsics.fx", where);
  k.fy = json_util::FiniteValue(value.at("fy"), "intrinsics.fy", where);
  k.cx = json_util::FiniteValue(value.at("cx"), "intrinsics.cx", where);
  k.cy = json_util::FiniteValue(value.at("cy"), "intrinsics.cy", where);
  constexpr int kMaxSize = std::numeric_limits<int>::max();
  k.width = json_util::IntegerValue(value.at("width"), "intrinsics.width", 1, kMaxSize, where);
  k.height = json_util::IntegerValue(value.at("height"), "intrinsics.height", 1, kMaxSize, where);
  if (value.contains("distortion")) k.distortion = ParseDistortion(value.at("distortion"), where);
  ValidateIntrinsics(k, where);
  return k;
}

Camera ParseCamera(const json& value, std::size_t index, const std::string& path) {
  const std::string bare_where = path + ": camera " + std::to_string(index);
  if (!value.is_object()) {
    throw InputError(bare_where + ": expected a JSON object (got " + value.type_name() + ")");
  }
  Camera camera;
  camera.name = json_util::StringOr(value, "name", "camera_" + std::to_string(index), bare_where);
  const std::string where = CameraWhere(path, index, OneLine(camera.name));
  json_util::RequireOnlyKeys(value, {"name", "position", "model", "rotation", "intrinsics", "photo"}, where);
  camera.photo = json_util::StringOr(value, "photo", "", where);

  if (!value.contains("position")) throw InputError(where + ": position is missing");
  camera.position = ParseVec3(value.at("position"), "position", where);

  std::string model = kOmnidirectionalName;
  if (value.contains("model")) {
    const json& model_value = value.at("model");
    if (!model_value.is_string()) {
      throw InputError(where + ": model must be the string \"omnidirectional\" or \"pinhole\"");
    }
    model = model_value.get<std::string>();
  }
  if (model == kOmnidirectionalName) {
    camera.model = CameraModel::kOmnidirectional;
    for (const char* key : {"rotation", "intrinsics"}) {
      if (value.contains(key)) {
        throw InputError(where + ": " + key +
                         " is only meaningful for a pinhole camera (model is omnidirectional)");
      }
    }
  } else if (model == kPinholeName) {
    camera.model = CameraModel::kPinhole;
    if (!value.contains("rotation")) {
      throw InputError(where + ": a pinhole camera needs rotation (3x3 rows, world to camera)");
    }
    if (!value.contains("intrinsics")) {
      throw InputError(where + ": a pinhole camera needs intrinsics {fx, fy, cx, cy, width, height}");
    }
    camera.world_to_camera = ParseRotation(value.at("rotation"), where);
    camera.intrinsics = ParseIntrinsics(value.at("intrinsics"), where);
  } else {
    throw InputError(where + ": unknown model \"" + OneLine(model) +
                     "\" (expected \"omnidirectional\" or \"pinhole\")");
  }
  return camera;
}

}  // namespace

std::vector<Camera> LoadCamerasJson(const std::string& path) {
  const std::string text = ReadTextFile(path);
  const json root = json_util::Parse(text, path, &kCameraList);
  if (!root.is_object()) {
    throw InputError(path + ": expected a JSON object {\"cameras\": [...]} at top level (got " +
                     root.type_name() + ")");
  }
  json_util::RequireOnlyKeys(root, {"cameras"}, path);
  if (!root.contains("cameras")) throw InputError(path + ": cameras is missing");
  const json& list = root.at("cameras");
  if (!list.is_array()) {
    throw InputError(path + ": cameras must be an array (got " + list.type_name() + ")");
  }
  if (list.empty()) throw InputError(path + ": cameras is empty (need at least one camera)");
  std::vector<Camera> cameras;
  cameras.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) cameras.push_back(ParseCamera(list[i], i, path));
  return cameras;
}

void WriteCamerasJson(const std::string& path, const std::vector<Camera>& cameras) {
  // Refuse to write what LoadCamerasJson would reject.
  if (cameras.empty()) throw InputError(path + ": no cameras to write (the list is empty)");
  using ordered_json = nlohmann::ordered_json;
  ordered_json list = ordered_json::array();
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Camera& camera = cameras[i];
    const std::string where = CameraWhere(path, i, OneLine(camera.name));
    ordered_json entry = ordered_json::object();
    entry["name"] = camera.name;
    for (int axis = 0; axis < 3; ++axis) {
      if (!std::isfinite(camera.position[axis])) {
        throw InputError(where + ": position[" + std::to_string(axis) + "] is not a finite number");
      }
    }
    entry["position"] = {camera.position.x, camera.position.y, camera.position.z};
    if (camera.model == CameraModel::kOmnidirectional) {
      entry["model"] = kOmnidirectionalName;
    } else {
      entry["model"] = kPinholeName;
      const glm::dmat3& r = camera.world_to_camera;
      ordered_json rows = ordered_json::array();
      for (int row = 0; row < 3; ++row) {
        ordered_json row_values = ordered_json::array();
        for (int col = 0; col < 3; ++col) {
          if (!std::isfinite(r[col][row])) {
            throw InputError(where + ": rotation[" + std::to_string(row) + "][" +
                             std::to_string(col) + "] is not a finite number");
          }
          row_values.push_back(r[col][row]);
        }
        rows.push_back(std::move(row_values));
      }
      ValidateRotation(r, where);
      ValidateIntrinsics(camera.intrinsics, where);
      entry["rotation"] = std::move(rows);
      const PinholeIntrinsics& k = camera.intrinsics;
      entry["intrinsics"] = {{"fx", k.fx},       {"fy", k.fy},         {"cx", k.cx},
                             {"cy", k.cy},       {"width", k.width},   {"height", k.height}};
      if (k.distortion.model != DistortionModel::kNone) {
        ordered_json lens = ordered_json::object();
        for (const DistortionName& entry_name : kDistortionNames) {
          if (entry_name.model == k.distortion.model) lens["model"] = entry_name.name;
        }
        lens["k1"] = k.distortion.k1;
        if (k.distortion.model != DistortionModel::kSimpleRadial) lens["k2"] = k.distortion.k2;
        if (k.distortion.model == DistortionModel::kOpenCv) {
          if (k.distortion.k3 != 0.0) lens["k3"] = k.distortion.k3;
          lens["p1"] = k.distortion.p1;
          lens["p2"] = k.distortion.p2;
        }
        entry["intrinsics"]["distortion"] = std::move(lens);
      }
    }
    if (!camera.photo.empty()) entry["photo"] = camera.photo;
    list.push_back(std::move(entry));
  }
  ordered_json root = ordered_json::object();
  root["cameras"] = std::move(list);
  std::string text;
  try {
    text = root.dump(2) + "\n";
  } catch (const nlohmann::json::type_error& e) {  // 316: a name is not valid UTF-8
    throw InputError(path + ": cannot write a camera name as JSON: " + OneLine(e.what()));
  }

  WriteFileAtomically(path, text);
}

}  // namespace gf
