// guidefield — cameras from a COLMAP text model (cameras.txt, images.txt).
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

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "internal/binary_io.h"
#include "internal/files.h"
#include "internal/json_util.h"
#include "internal/number.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

using json_util::OneLine;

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
  int id;  // MODEL_ID in the binary format
  const char* name;
  int param_count;
  const char* param_names;
  bool single_focal;  // params start "f cx cy" rather than "fx fy cx cy"
  DistortionModel distortion;
};

constexpr ColmapModel kColmapModels[] = {
    {0, "SIMPLE_PINHOLE", 3, "f cx cy", true, DistortionModel::kNone},
    {1, "PINHOLE", 4, "fx fy cx cy", false, DistortionModel::kNone},
    {2, "SIMPLE_RADIAL", 4, "f cx cy k", true, DistortionModel::kSimpleRadial},
    {3, "RADIAL", 5, "f cx cy k1 k2", true, DistortionModel::kRadial},
    {4, "OPENCV", 8, "fx fy cx cy k1 k2 p1 p2", false, DistortionModel::kOpenCv},
};
constexpr const char* kSupportedModels = "SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV";
// COLMAP's other models by MODEL_ID, for messages.
constexpr const char* kOtherModels[] = {"OPENCV_FISHEYE", "FULL_OPENCV", "FOV", "SIMPLE_RADIAL_FISHEYE",
                                        "RADIAL_FISHEYE", "THIN_PRISM_FISHEYE"};

// A camera's intrinsics from its model's parameters (in the model's order);
// `where` names the file and line or record.
PinholeIntrinsics IntrinsicsFromParams(const ColmapModel& model, int width, int height,
                                       const std::vector<double>& params, const std::string& where) {
  PinholeIntrinsics k;
  k.width = width;
  k.height = height;
  const std::size_t first_distortion = model.single_focal ? 3 : 4;
  if (model.single_focal) {
    k.fx = k.fy = params[0];
    k.cx = params[1];
    k.cy = params[2];
  } else {
    k.fx = params[0];
    k.fy = params[1];
    k.cx = params[2];
    k.cy = params[3];
  }
  k.distortion.model = model.distortion;
  double* const coefficients[4] = {&k.distortion.k1, &k.distortion.k2, &k.distortion.p1, &k.distortion.p2};
  for (std::size_t i = first_distortion; i < params.size(); ++i) *coefficients[i - first_distortion] = params[i];
  if (!(k.fx > 0.0) || !(k.fy > 0.0)) throw InputError(where + ": focal length must be > 0");
  return k;
}

// An image's camera: C = −Rᵀ t, R from the world-to-camera quaternion.
Camera ImageCamera(double qw, double qx, double qy, double qz, const glm::dvec3& t, const PinholeIntrinsics& k,
                   const std::string& name, const std::string& where);

std::map<std::uint64_t, ColmapIntrinsics> ReadColmapCameras(const std::string& path) {
  const std::string text = ReadTextFile(path);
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
      throw InputError(where + ": unsupported camera model " + Quoted(fields[1]) + " (supported: " +
                       kSupportedModels + ")");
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
    const PinholeIntrinsics k = IntrinsicsFromParams(*model, size[0], size[1], params, where);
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

Camera ImageCamera(double qw, double qx, double qy, double qz, const glm::dvec3& t, const PinholeIntrinsics& k,
                   const std::string& name, const std::string& where) {
  const double norm = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  if (!(norm > 0.0) || !std::isfinite(norm)) throw InputError(where + ": quaternion (QW QX QY QZ) has zero length");
  Camera camera;
  camera.name = name;
  camera.photo = name;
  camera.model = CameraModel::kPinhole;
  camera.world_to_camera = QuaternionToMatrix(qw / norm, qx / norm, qy / norm, qz / norm);
  camera.position = -(glm::transpose(camera.world_to_camera) * t);
  if (!PointWithinCoordinateLimit(camera.position)) {
    throw InputError(where + ": the camera's centre (from TX TY TZ) is beyond 1e6 (the coordinate limit)");
  }
  camera.intrinsics = k;
  return camera;
}

// ---------------------------------------------------------------------------
// COLMAP binary reading (src/colmap/base/reconstruction.cc, ReadCamerasBinary
// and ReadImagesBinary): little-endian; cameras.bin is u64 count, then per
// camera u32 CAMERA_ID, i32 MODEL_ID, u64 WIDTH, u64 HEIGHT, f64 PARAMS[];
// images.bin is u64 count, then per image u32 IMAGE_ID, f64 QW QX QY QZ,
// f64 TX TY TZ, u32 CAMERA_ID, NAME (NUL-terminated), u64 POINTS2D count and
// that many (f64 X, f64 Y, i64 POINT3D_ID).

std::map<std::uint64_t, ColmapIntrinsics> ReadColmapCamerasBinary(const std::string& path) {
  binary::ByteCursor in(ReadTextFile(path), path);
  const std::uint64_t count = in.Get<std::uint64_t>("the camera count");
  if (count > in.Remaining() / 24) throw InputError(path + ": corrupt (" + std::to_string(count) + " cameras in " +
                                                    std::to_string(in.Remaining()) + " bytes)");
  std::map<std::uint64_t, ColmapIntrinsics> cameras;
  for (std::uint64_t n = 0; n < count; ++n) {
    const std::string where = path + ": camera record " + std::to_string(n + 1);
    const std::uint32_t id = in.Get<std::uint32_t>("a CAMERA_ID");
    const std::int32_t model_id = in.Get<std::int32_t>("a MODEL_ID");
    const std::uint64_t width = in.Get<std::uint64_t>("a WIDTH");
    const std::uint64_t height = in.Get<std::uint64_t>("a HEIGHT");
    const ColmapModel* model = nullptr;
    for (const ColmapModel& candidate : kColmapModels) {
      if (candidate.id == model_id) model = &candidate;
    }
    if (model == nullptr) {
      const bool known = model_id >= 5 && model_id < 5 + static_cast<int>(std::size(kOtherModels));
      throw InputError(where + " (CAMERA_ID " + std::to_string(id) + "): unsupported camera model " +
                       (known ? std::string(kOtherModels[model_id - 5]) : "MODEL_ID " + std::to_string(model_id)) +
                       " (supported: " + kSupportedModels + ")");
    }
    if (width < 1 || height < 1 || width > 1000000 || height > 1000000) {
      throw InputError(where + ": image size " + std::to_string(width) + " x " + std::to_string(height) +
                       " is not in [1, 1000000]");
    }
    std::vector<double> params(static_cast<std::size_t>(model->param_count));
    for (double& p : params) {
      p = in.Get<double>("a camera parameter");
      if (!std::isfinite(p)) throw InputError(where + ": a parameter of " + model->name + " is not finite");
    }
    const PinholeIntrinsics k =
        IntrinsicsFromParams(*model, static_cast<int>(width), static_cast<int>(height), params, where);
    if (!cameras.emplace(id, ColmapIntrinsics{k, static_cast<int>(n + 1)}).second) {
      throw InputError(where + ": duplicate CAMERA_ID " + std::to_string(id));
    }
  }
  if (in.Remaining() != 0) throw InputError(path + ": corrupt (" + std::to_string(in.Remaining()) + " bytes after the last camera)");
  return cameras;
}

std::vector<Camera> LoadColmapBinaryImages(const std::string& path,
                                           const std::map<std::uint64_t, ColmapIntrinsics>& intrinsics,
                                           const std::string& cameras_path) {
  binary::ByteCursor in(ReadTextFile(path), path);
  const std::uint64_t count = in.Get<std::uint64_t>("the image count");
  if (count > in.Remaining() / 73) throw InputError(path + ": corrupt (" + std::to_string(count) + " images in " +
                                                    std::to_string(in.Remaining()) + " bytes)");
  std::vector<std::pair<std::uint64_t, Camera>> images;
  std::map<std::uint64_t, std::uint64_t> record_of_id;
  for (std::uint64_t n = 0; n < count; ++n) {
    const std::string where = path + ": image record " + std::to_string(n + 1);
    const std::uint32_t image_id = in.Get<std::uint32_t>("an IMAGE_ID");
    double numbers[7];
    for (double& v : numbers) {
      v = in.Get<double>("a pose");
      if (!std::isfinite(v)) throw InputError(where + " (IMAGE_ID " + std::to_string(image_id) + "): a pose value is not finite");
    }
    const std::uint32_t camera_id = in.Get<std::uint32_t>("a CAMERA_ID");
    const std::string name = in.GetCString("an image NAME");
    const std::uint64_t points = in.Get<std::uint64_t>("a POINTS2D count");
    if (points > in.Remaining() / 24) throw InputError(where + ": corrupt (POINTS2D count " + std::to_string(points) + ")");
    in.Skip(points * 24, "the POINTS2D");
    const auto found = intrinsics.find(camera_id);
    if (found == intrinsics.end()) {
      throw InputError(where + ": unknown CAMERA_ID " + std::to_string(camera_id) + " (not in " + cameras_path + ")");
    }
    if (!record_of_id.emplace(image_id, n + 1).second) {
      throw InputError(where + ": duplicate IMAGE_ID " + std::to_string(image_id));
    }
    images.emplace_back(image_id, ImageCamera(numbers[0], numbers[1], numbers[2], numbers[3],
                                              glm::dvec3(numbers[4], numbers[5], numbers[6]), found->second.pinhole,
                                              OneLine(name), where));
  }
  if (images.empty()) throw InputError(path + ": no images");
  std::sort(images.begin(), images.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Camera> result;
  for (auto& image : images) result.push_back(std::move(image.second));
  return result;
}

// The quaternion (w, x, y, z) of a rotation matrix (Shepperd's method, the
// branch on the largest diagonal term for accuracy), w ≥ 0.
void MatrixToQuaternion(const glm::dmat3& m, double q[4]) {
  const auto r = [&](int row, int col) { return m[col][row]; };
  const double trace = r(0, 0) + r(1, 1) + r(2, 2);
  double w, x, y, z;
  if (trace > 0.0) {
    const double s = 2.0 * std::sqrt(1.0 + trace);
    w = 0.25 * s;
    x = (r(2, 1) - r(1, 2)) / s;
    y = (r(0, 2) - r(2, 0)) / s;
    z = (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) > r(1, 1) && r(0, 0) > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2));
    w = (r(2, 1) - r(1, 2)) / s;
    x = 0.25 * s;
    y = (r(0, 1) + r(1, 0)) / s;
    z = (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) > r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(1, 1) - r(0, 0) - r(2, 2));
    w = (r(0, 2) - r(2, 0)) / s;
    x = (r(0, 1) + r(1, 0)) / s;
    y = 0.25 * s;
    z = (r(1, 2) + r(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r(2, 2) - r(0, 0) - r(1, 1));
    w = (r(1, 0) - r(0, 1)) / s;
    x = (r(0, 2) + r(2, 0)) / s;
    y = (r(1, 2) + r(2, 1)) / s;
    z = 0.25 * s;
  }
  const double sign = w < 0.0 ? -1.0 : 1.0;
  q[0] = sign * w, q[1] = sign * x, q[2] = sign * y, q[3] = sign * z;
}

// One COLMAP camera line's model and parameters for a pinhole camera.
std::string ColmapCameraParameters(const PinholeIntrinsics& k) {
  const LensDistortion& d = k.distortion;
  const bool single = k.fx == k.fy;
  if (d.model == DistortionModel::kNone) {
    return StringPrintf("PINHOLE %d %d %.17g %.17g %.17g %.17g", k.width, k.height, k.fx, k.fy, k.cx, k.cy);
  }
  if (d.model == DistortionModel::kSimpleRadial && single) {
    return StringPrintf("SIMPLE_RADIAL %d %d %.17g %.17g %.17g %.17g", k.width, k.height, k.fx, k.cx, k.cy, d.k1);
  }
  if (d.model == DistortionModel::kRadial && single) {
    return StringPrintf("RADIAL %d %d %.17g %.17g %.17g %.17g %.17g", k.width, k.height, k.fx, k.cx, k.cy, d.k1,
                        d.k2);
  }
  // OPENCV holds every model here (k2, p1, p2 zero where unused)
  return StringPrintf("OPENCV %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g", k.width, k.height, k.fx, k.fy,
                      k.cx, k.cy, d.k1, d.k2, d.p1, d.p2);
}

}  // namespace

void WriteColmapText(const std::string& directory, const std::vector<Camera>& cameras) {
  if (cameras.empty()) throw InputError(directory + ": no cameras to write");
  std::string cameras_text = "# Camera list with one line of data per camera:\n"
                             "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n";
  std::string images_text = "# Image list with two lines of data per image:\n"
                            "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
                            "#   POINTS2D[] as (X, Y, POINT3D_ID)\n";
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Camera& camera = cameras[i];
    if (camera.model != CameraModel::kPinhole) {
      throw InputError(directory + ": camera " + std::to_string(i) + " (" + camera.name +
                       ") is omnidirectional; a COLMAP model holds pinhole cameras only");
    }
    if (camera.intrinsics.distortion.k3 != 0.0) {
      throw InputError(directory + ": camera " + std::to_string(i) + " (" + camera.name +
                       ") has k3, which COLMAP's OPENCV model does not");
    }
    const std::string name = camera.photo.empty() ? camera.name : camera.photo;
    if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos) {
      throw InputError(directory + ": camera " + std::to_string(i) +
                       ": a COLMAP image NAME must be non-empty with no white space");
    }
    const std::size_t id = i + 1;
    cameras_text += std::to_string(id) + " " + ColmapCameraParameters(camera.intrinsics) + "\n";
    double q[4];
    MatrixToQuaternion(camera.world_to_camera, q);
    const glm::dvec3 t = -(camera.world_to_camera * camera.position);  // t = −R C
    images_text += StringPrintf("%zu %.17g %.17g %.17g %.17g %.17g %.17g %.17g %zu ", id, q[0], q[1], q[2], q[3], t.x,
                                t.y, t.z, id) +
                   name + "\n\n";
  }
  MakeDirectories(directory);
  const std::filesystem::path dir(directory);
  WriteFileAtomically((dir / "cameras.txt").string(), cameras_text);
  WriteFileAtomically((dir / "images.txt").string(), images_text);
  WriteFileAtomically((dir / "points3D.txt").string(), "# 3D point list (empty)\n");
}

std::vector<Camera> LoadColmapText(const std::string& directory) {
  const std::string cameras_path = (std::filesystem::path(directory) / "cameras.txt").string();
  const std::string images_path = (std::filesystem::path(directory) / "images.txt").string();
  const std::map<std::uint64_t, ColmapIntrinsics> intrinsics = ReadColmapCameras(cameras_path);
  const std::string text = ReadTextFile(images_path);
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

    Camera camera = ImageCamera(numbers[0], numbers[1], numbers[2], numbers[3],
                                glm::dvec3(numbers[4], numbers[5], numbers[6]), found->second.pinhole, fields[9],
                                where);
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

std::vector<Camera> LoadColmapBinary(const std::string& directory) {
  const std::string cameras_path = (std::filesystem::path(directory) / "cameras.bin").string();
  const std::string images_path = (std::filesystem::path(directory) / "images.bin").string();
  return LoadColmapBinaryImages(images_path, ReadColmapCamerasBinary(cameras_path), cameras_path);
}

std::vector<Camera> LoadColmapModel(const std::string& directory) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir(directory);
  if (!fs::is_directory(dir, ec)) {
    const std::string file = dir.filename().string();
    if (file == "cameras.txt" || file == "images.txt" || file == "cameras.bin" || file == "images.bin") {
      throw InputError(directory + ": this is one file of a COLMAP model; give the folder that holds it");
    }
    throw InputError(directory + ": not a folder holding a COLMAP model");
  }
  const bool text = fs::exists(dir / "cameras.txt", ec) || fs::exists(dir / "images.txt", ec);
  const bool binary = fs::exists(dir / "cameras.bin", ec) || fs::exists(dir / "images.bin", ec);
  if (text) return LoadColmapText(directory);
  if (binary) return LoadColmapBinary(directory);
  throw InputError(directory + ": no COLMAP model here (expected cameras.txt and images.txt, or cameras.bin and "
                   "images.bin)");
}

}  // namespace gf
