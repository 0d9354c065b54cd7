// guidefield — cameras: projection test, JSON camera files, COLMAP import.
#include "guidefield/scene/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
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
#include "internal/files.h"
#include "internal/json_util.h"
#include "internal/number.h"

namespace gf {

bool Camera::ProjectsInside(const glm::dvec3& world_point) const {
  if (model == CameraModel::kOmnidirectional) return true;
  // glm is column-major, so this is the ordinary matrix-vector product R·d.
  const glm::dvec3 x_cam = world_to_camera * (world_point - position);
  if (!(x_cam.z > 0.0)) return false;  // behind (or in the plane of) the camera, or NaN
  const double u = intrinsics.fx * x_cam.x / x_cam.z + intrinsics.cx;
  const double v = intrinsics.fy * x_cam.y / x_cam.z + intrinsics.cy;
  // Written so that a NaN coordinate is outside.
  return u >= 0.0 && u < static_cast<double>(intrinsics.width) && v >= 0.0 &&
         v < static_cast<double>(intrinsics.height);
}

namespace {

using json_util::json;
using json_util::OneLine;

// Cameras are named in messages as ParseCamera names them.
constexpr json_util::ListNaming kCameraList{"cameras", "camera"};

constexpr double kOrthonormalTolerance = 1e-6;
constexpr const char* kOmnidirectionalName = "omnidirectional";
constexpr const char* kPinholeName = "pinhole";

// Reads a whole file, or throws InputError "<path>: missing file" and the like.
std::string ReadWholeFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(path + ": missing file");
  if (!fs::is_regular_file(status)) throw InputError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path + ": error while reading file");
  return buffer.str();
}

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

std::string FormatNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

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

PinholeIntrinsics ParseIntrinsics(const json& value, const std::string& where) {
  if (!value.is_object()) {
    throw InputError(where + ": intrinsics must be an object {fx, fy, cx, cy, width, height}");
  }
  json_util::RequireOnlyKeys(value, {"fx", "fy", "cx", "cy", "width", "height"}, where + ": intrinsics");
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
  json_util::RequireOnlyKeys(value, {"name", "position", "model", "rotation", "intrinsics"}, where);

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

// ---------------------------------------------------------------------------
// COLMAP text reading.

struct TextLine {
  int number = 0;  // 1-based
  std::string text;
};

std::vector<TextLine> SplitLines(const std::string& text) {
  std::vector<TextLine> lines;
  std::size_t start = 0;
  int number = 1;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back({number, std::move(line)});
    ++number;
    start = end + 1;
  }
  return lines;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  std::string field;
  while (in >> field) fields.push_back(field);
  return fields;
}

bool IsBlankOrComment(const std::string& line) {
  const std::size_t first = line.find_first_not_of(" \t\v\f");
  return first == std::string::npos || line[first] == '#';
}

// Fields follow the one number grammar of text inputs (internal/number.h).
bool FiniteField(const std::string& text, double* out) { return ParseDouble(text, out) == NumberStatus::kOk; }

// An IMAGE_ID or CAMERA_ID: a non-negative integer.
bool IdField(const std::string& text, std::uint64_t* out) {
  std::int64_t value = 0;
  if (ParseInteger(text, 0, std::numeric_limits<std::int64_t>::max(), &value) != NumberStatus::kOk) return false;
  *out = static_cast<std::uint64_t>(value);
  return true;
}

std::string Quoted(const std::string& text) { return "'" + text + "'"; }

struct ColmapIntrinsics {
  PinholeIntrinsics pinhole;
  int line = 0;
};

struct ColmapModel {
  const char* name;
  int param_count;
  const char* param_names;
  bool single_focal;  // params start "f cx cy" rather than "fx fy cx cy"
};

constexpr ColmapModel kColmapModels[] = {
    {"SIMPLE_PINHOLE", 3, "f cx cy", true},
    {"PINHOLE", 4, "fx fy cx cy", false},
    {"SIMPLE_RADIAL", 4, "f cx cy k", true},
    {"RADIAL", 5, "f cx cy k1 k2", true},
    {"OPENCV", 8, "fx fy cx cy k1 k2 p1 p2", false},
};

std::map<std::uint64_t, ColmapIntrinsics> ReadColmapCameras(const std::string& path) {
  const std::string text = ReadWholeFile(path);
  std::map<std::uint64_t, ColmapIntrinsics> cameras;
  for (const TextLine& line : SplitLines(text)) {
    if (IsBlankOrComment(line.text)) continue;
    const std::string where = path + ":" + std::to_string(line.number);
    const std::vector<std::string> fields = Fields(line.text);
    if (fields.size() < 4) {
      throw InputError(where + ": expected at least 4 fields (CAMERA_ID MODEL WIDTH HEIGHT PARAMS...), got " +
                       std::to_string(fields.size()));
    }
    std::uint64_t id = 0;
    if (!IdField(fields[0], &id)) {
      throw InputError(where + ": CAMERA_ID must be a non-negative integer, got " +
                       Quoted(fields[0]));
    }
    const ColmapModel* model = nullptr;
    for (const ColmapModel& candidate : kColmapModels) {
      if (fields[1] == candidate.name) model = &candidate;
    }
    if (model == nullptr) {
      throw InputError(where + ": unsupported camera model " + Quoted(fields[1]) +
                       " (supported: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV)");
    }
    int size[2] = {0, 0};
    const char* size_names[2] = {"WIDTH", "HEIGHT"};
    for (int i = 0; i < 2; ++i) {
      std::int64_t value = 0;
      if (ParseInteger(fields[static_cast<std::size_t>(2 + i)], 1, std::numeric_limits<int>::max(), &value) !=
          NumberStatus::kOk) {
        throw InputError(where + ": " + size_names[i] + " must be a positive integer, got " +
                         Quoted(fields[static_cast<std::size_t>(2 + i)]));
      }
      size[i] = static_cast<int>(value);
    }
    const std::size_t param_count = fields.size() - 4;
    if (param_count != static_cast<std::size_t>(model->param_count)) {
      throw InputError(where + ": " + model->name + " expects " +
                       std::to_string(model->param_count) + " parameters (" + model->param_names +
                       "), got " + std::to_string(param_count));
    }
    std::vector<double> params(param_count);
    for (std::size_t i = 0; i < param_count; ++i) {
      if (!FiniteField(fields[4 + i], &params[i])) {
        throw InputError(where + ": parameter " + std::to_string(i + 1) + " of " + model->name +
                         " is not a finite number: " + Quoted(fields[4 + i]));
      }
    }
    PinholeIntrinsics k;
    k.width = size[0];
    k.height = size[1];
    if (model->single_focal) {
      k.fx = k.fy = params[0];
      k.cx = params[1];
      k.cy = params[2];
    } else {
      k.fx = params[0];
      k.fy = params[1];
      k.cx = params[2];
      k.cy = params[3];
    }
    if (!(k.fx > 0.0) || !(k.fy > 0.0)) {
      throw InputError(where + ": focal length must be > 0");
    }
    const auto [it, inserted] = cameras.emplace(id, ColmapIntrinsics{k, line.number});
    if (!inserted) {
      throw InputError(where + ": duplicate CAMERA_ID " + std::to_string(id) +
                       " (first defined on line " + std::to_string(it->second.line) + ")");
    }
  }
  return cameras;
}

// Rotation matrix of a unit quaternion (w, x, y, z), Hamilton convention as in
// COLMAP / Eigen. Returned column-major (m[col][row]).
glm::dmat3 QuaternionToMatrix(double w, double x, double y, double z) {
  const double rows[3][3] = {
      {1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)},
      {2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)},
      {2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)},
  };
  glm::dmat3 m(1.0);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) m[col][row] = rows[row][col];
  }
  return m;
}

}  // namespace

std::vector<Camera> LoadCamerasJson(const std::string& path) {
  const std::string text = ReadWholeFile(path);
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
    }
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

std::vector<Camera> LoadColmapText(const std::string& directory) {
  const std::string cameras_path = (std::filesystem::path(directory) / "cameras.txt").string();
  const std::string images_path = (std::filesystem::path(directory) / "images.txt").string();
  const std::map<std::uint64_t, ColmapIntrinsics> intrinsics = ReadColmapCameras(cameras_path);
  const std::string text = ReadWholeFile(images_path);
  const std::vector<TextLine> lines = SplitLines(text);

  struct Image {
    std::uint64_t id;
    Camera camera;
  };
  std::vector<Image> images;
  std::map<std::uint64_t, int> first_line_of_id;
  std::size_t i = 0;
  while (i < lines.size()) {
    const TextLine& line = lines[i++];
    if (IsBlankOrComment(line.text)) continue;
    const std::string where = images_path + ":" + std::to_string(line.number);
    const std::vector<std::string> fields = Fields(line.text);
    if (fields.size() != 10) {
      throw InputError(where +
                       ": expected 10 fields (IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME), got " +
                       std::to_string(fields.size()));
    }
    std::uint64_t image_id = 0;
    if (!IdField(fields[0], &image_id)) {
      throw InputError(where + ": IMAGE_ID must be a non-negative integer, got " + Quoted(fields[0]));
    }
    static const char* const kNumberNames[7] = {"QW", "QX", "QY", "QZ", "TX", "TY", "TZ"};
    double numbers[7];
    for (int k = 0; k < 7; ++k) {
      const std::string& field = fields[static_cast<std::size_t>(1 + k)];
      if (!FiniteField(field, &numbers[k])) {
        throw InputError(where + ": " + kNumberNames[k] + " is not a finite number: " +
                         Quoted(field));
      }
    }
    std::uint64_t camera_id = 0;
    if (!IdField(fields[8], &camera_id)) {
      throw InputError(where + ": CAMERA_ID must be a non-negative integer, got " +
                       Quoted(fields[8]));
    }
    const auto found = intrinsics.find(camera_id);
    if (found == intrinsics.end()) {
      throw InputError(where + ": unknown CAMERA_ID " + std::to_string(camera_id) +
                       " (not in " + cameras_path + ")");
    }
    const auto [previous, inserted] = first_line_of_id.emplace(image_id, line.number);
    if (!inserted) {
      throw InputError(where + ": duplicate IMAGE_ID " + std::to_string(image_id) +
                       " (first used on line " + std::to_string(previous->second) + ")");
    }

    double qw = numbers[0], qx = numbers[1], qy = numbers[2], qz = numbers[3];
    const double norm = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      throw InputError(where + ": quaternion (QW QX QY QZ) has zero length");
    }
    qw /= norm;
    qx /= norm;
    qy /= norm;
    qz /= norm;

    Camera camera;
    camera.name = fields[9];
    camera.model = CameraModel::kPinhole;
    camera.world_to_camera = QuaternionToMatrix(qw, qx, qy, qz);
    const glm::dvec3 t(numbers[4], numbers[5], numbers[6]);
    camera.position = -(glm::transpose(camera.world_to_camera) * t);
    camera.intrinsics = found->second.pinhole;
    images.push_back({image_id, std::move(camera)});

    // The POINTS2D line follows unconditionally: it may be empty (an image
    // with no observations), so it is data, not a blank line to skip. A
    // missing last points line at the end of the file is tolerated.
    if (i < lines.size()) {
      const TextLine& points = lines[i++];
      const std::size_t count = Fields(points.text).size();
      if (count % 3 != 0) {
        throw InputError(images_path + ":" + std::to_string(points.number) +
                         ": POINTS2D line of IMAGE_ID " + std::to_string(image_id) +
                         " must hold (X Y POINT3D_ID) triples, got " + std::to_string(count) +
                         " fields");
      }
    }
  }
  if (images.empty()) throw InputError(images_path + ": no images");
  std::sort(images.begin(), images.end(),
            [](const Image& a, const Image& b) { return a.id < b.id; });
  std::vector<Camera> result;
  result.reserve(images.size());
  for (Image& image : images) result.push_back(std::move(image.camera));
  return result;
}

}  // namespace gf
