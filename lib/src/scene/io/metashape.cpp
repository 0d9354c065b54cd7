// guidefield — cameras from an Agisoft Metashape cameras.xml (the paper's own
// pipeline). Metashape's frame cameras look along +z with y down, as
// OpenCV's; a camera's <transform> is camera → chunk (4 × 4, row-major); the
// chunk's <transform> (rotation R, translation t, scale s) takes chunk
// coordinates to the world: x_world = s·R·x_chunk + t. The calibration's
// cx, cy are offsets from the image centre, its distortion Brown's:
//   x' = x(1 + K1 r² + K2 r⁴ + K3 r⁶) + P1(r² + 2x²) + 2 P2 x y
//   y' = y(1 + K1 r² + K2 r⁴ + K3 r⁶) + P2(r² + 2y²) + 2 P1 x y
// which is OpenCV's with p1 = P2 and p2 = P1 (Metashape's manual, Appendix C).
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "guidefield/scene/camera.h"
#include "internal/files.h"
#include "internal/json_util.h"
#include "internal/number.h"
#include "scene/io/xml.h"

namespace gf {
namespace {

using detail::XmlElement;

std::string At(const std::string& path, const XmlElement& e) { return path + ":" + std::to_string(e.line); }

std::vector<double> Numbers(const std::string& text, std::size_t count, const std::string& where, const char* what) {
  std::istringstream in(text);
  std::vector<double> values;
  std::string word;
  while (in >> word) {
    double v = 0.0;
    if (ParseDouble(word, &v) != NumberStatus::kOk) {
      throw InputError(where + ": " + what + " holds '" + json_util::OneLine(word) + "', not a finite number");
    }
    values.push_back(v);
  }
  if (values.size() != count) {
    throw InputError(where + ": " + what + " must hold " + std::to_string(count) + " numbers, got " +
                     std::to_string(values.size()));
  }
  return values;
}

double ChildNumber(const XmlElement& parent, const char* name, double fallback, const std::string& path) {
  const XmlElement* child = parent.Child(name);
  return child ? Numbers(child->text, 1, At(path, *child), name)[0] : fallback;
}

int IntegerAttribute(const XmlElement& e, const char* key, const std::string& path) {
  const std::string* value = e.Attribute(key);
  std::int64_t v = 0;
  if (!value || ParseInteger(*value, 0, 1000000000, &v) != NumberStatus::kOk) {
    throw InputError(At(path, e) + ": <" + e.name + "> needs an integer " + key);
  }
  return static_cast<int>(v);
}

// Rows of a 3 × 3 as glm (column-major).
glm::dmat3 FromRows(const double* r) {
  glm::dmat3 m(1.0);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) m[col][row] = r[3 * row + col];
  }
  return m;
}

void CheckRotation(const glm::dmat3& r, const std::string& where, const char* what) {
  const glm::dmat3 gram = glm::transpose(r) * r;
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 3; ++k) worst = std::fmax(worst, std::fabs(gram[c][k] - (c == k ? 1.0 : 0.0)));
  }
  if (!(worst < 1e-5) || !(glm::determinant(r) > 0.0)) {
    throw InputError(where + ": " + what + " is not a rotation (max |RᵀR − I| " + std::to_string(worst) + ")");
  }
}

struct Sensor {
  CameraModel model = CameraModel::kPinhole;
  PinholeIntrinsics intrinsics;
};

Sensor ReadSensor(const XmlElement& e, const std::string& path) {
  const std::string where = At(path, e);
  const std::string* type = e.Attribute("type");
  Sensor sensor;
  const std::string kind = type ? *type : "frame";
  if (kind == "spherical") {
    sensor.model = CameraModel::kOmnidirectional;
    return sensor;
  }
  if (kind != "frame") {
    throw InputError(where + ": sensor type '" + json_util::OneLine(kind) + "' is not supported (supported: frame, spherical)");
  }
  // The adjusted calibration if there is one, else the first.
  const XmlElement* calibration = nullptr;
  for (const XmlElement* c : e.Children("calibration")) {
    const std::string* cls = c->Attribute("class");
    if (!calibration || (cls && *cls == "adjusted")) calibration = c;
  }
  const XmlElement* resolution = calibration && calibration->Child("resolution") ? calibration->Child("resolution")
                                                                                 : e.Child("resolution");
  if (!resolution) throw InputError(where + ": frame sensor without a <resolution width height>");
  PinholeIntrinsics& k = sensor.intrinsics;
  k.width = IntegerAttribute(*resolution, "width", path);
  k.height = IntegerAttribute(*resolution, "height", path);
  if (k.width < 1 || k.height < 1) throw InputError(At(path, *resolution) + ": the resolution must be positive");
  if (!calibration) throw InputError(where + ": frame sensor without a <calibration> (not calibrated: align the photos first)");
  const double f = ChildNumber(*calibration, "f", 0.0, path);
  k.fx = ChildNumber(*calibration, "fx", f, path);
  k.fy = ChildNumber(*calibration, "fy", f, path);
  if (!(k.fx > 0.0 && k.fy > 0.0)) throw InputError(At(path, *calibration) + ": the focal length (f) must be > 0");
  k.cx = 0.5 * k.width + ChildNumber(*calibration, "cx", 0.0, path);
  k.cy = 0.5 * k.height + ChildNumber(*calibration, "cy", 0.0, path);
  for (const char* unsupported : {"k4", "p3", "p4", "b1", "b2"}) {
    if (ChildNumber(*calibration, unsupported, 0.0, path) != 0.0) {
      throw InputError(At(path, *calibration) + ": calibration term " + unsupported +
                       " is not supported (supported: f or fx, fy, cx, cy, k1, k2, k3, p1, p2)");
    }
  }
  LensDistortion& d = k.distortion;
  d.k1 = ChildNumber(*calibration, "k1", 0.0, path);
  d.k2 = ChildNumber(*calibration, "k2", 0.0, path);
  d.k3 = ChildNumber(*calibration, "k3", 0.0, path);
  d.p1 = ChildNumber(*calibration, "p2", 0.0, path);  // Metashape's P2 is OpenCV's p1
  d.p2 = ChildNumber(*calibration, "p1", 0.0, path);
  const bool any = d.k1 != 0.0 || d.k2 != 0.0 || d.k3 != 0.0 || d.p1 != 0.0 || d.p2 != 0.0;
  d.model = any ? DistortionModel::kOpenCv : DistortionModel::kNone;
  return sensor;
}

}  // namespace

std::vector<Camera> LoadMetashapeXml(const std::string& path) {
  const std::unique_ptr<XmlElement> root = detail::ParseXml(ReadTextFile(path), path);
  if (root->name != "document") {
    throw InputError(path + ": not a Metashape cameras.xml (the root is <" + json_util::OneLine(root->name) + ">, not <document>)");
  }
  const std::vector<const XmlElement*> chunks = root->Children("chunk");
  if (chunks.size() != 1) {
    throw InputError(path + ": expected one <chunk>, found " + std::to_string(chunks.size()) +
                     " (export one chunk at a time)");
  }
  const XmlElement& chunk = *chunks.front();

  // Chunk → world.
  glm::dmat3 chunk_rotation(1.0);
  glm::dvec3 chunk_translation(0.0);
  double chunk_scale = 1.0;
  if (const XmlElement* t = chunk.Child("transform")) {
    if (const XmlElement* r = t->Child("rotation")) {
      const std::vector<double> v = Numbers(r->text, 9, At(path, *r), "the chunk's rotation");
      chunk_rotation = FromRows(v.data());
      CheckRotation(chunk_rotation, At(path, *r), "the chunk's rotation");
    }
    if (const XmlElement* tr = t->Child("translation")) {
      const std::vector<double> v = Numbers(tr->text, 3, At(path, *tr), "the chunk's translation");
      chunk_translation = {v[0], v[1], v[2]};
    }
    if (const XmlElement* s = t->Child("scale")) {
      chunk_scale = Numbers(s->text, 1, At(path, *s), "the chunk's scale")[0];
      if (!(chunk_scale > 0.0)) throw InputError(At(path, *s) + ": the chunk's scale must be > 0");
    }
  }

  std::map<int, Sensor> sensors;
  if (const XmlElement* list = chunk.Child("sensors")) {
    for (const XmlElement* e : list->Children("sensor")) sensors[IntegerAttribute(*e, "id", path)] = ReadSensor(*e, path);
  }
  std::vector<Camera> cameras;
  const XmlElement* list = chunk.Child("cameras");
  if (!list) throw InputError(path + ": the chunk has no <cameras>");
  // Cameras sit directly in <cameras> or in its <group> folders, in file order.
  std::vector<const XmlElement*> entries;
  for (const auto& child : list->children) {
    if (child->name == "camera") entries.push_back(child.get());
    if (child->name == "group") {
      for (const XmlElement* e : child->Children("camera")) entries.push_back(e);
    }
  }
  for (const XmlElement* e : entries) {
    const XmlElement* transform = e->Child("transform");
    if (!transform) continue;  // not aligned: Metashape leaves it without a pose
    const std::string where = At(path, *e);
    const auto sensor = sensors.find(IntegerAttribute(*e, "sensor_id", path));
    if (sensor == sensors.end()) throw InputError(where + ": camera's sensor_id is not a <sensor> of the chunk");
    const std::vector<double> m = Numbers(transform->text, 16, At(path, *transform), "a camera's transform");
    const double rows[9] = {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]};
    const glm::dmat3 camera_to_chunk = FromRows(rows);
    CheckRotation(camera_to_chunk, At(path, *transform), "a camera's rotation");
    Camera camera;
    const std::string* label = e->Attribute("label");
    camera.name = label ? json_util::OneLine(*label) : "camera_" + std::to_string(cameras.size());
    camera.photo = camera.name;
    camera.position = chunk_scale * (chunk_rotation * glm::dvec3(m[3], m[7], m[11])) + chunk_translation;
    // Each number is finite, but the chunk's scale times a centre may not be.
    if (!PointWithinCoordinateLimit(camera.position)) {
      throw InputError(At(path, *transform) + ": the camera's centre in the chunk's frame is not finite or beyond 1e6 m "
                       "(the coordinate limit)");
    }
    camera.model = sensor->second.model;
    if (camera.model == CameraModel::kPinhole) {
      camera.world_to_camera = glm::transpose(chunk_rotation * camera_to_chunk);
      camera.intrinsics = sensor->second.intrinsics;
    } else {
      // Omnidirectional cameras here are world-aligned: a turned panorama
      // would be sampled in the wrong directions.
      const glm::dmat3 world = chunk_rotation * camera_to_chunk;
      double off = 0.0;
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) off = std::fmax(off, std::fabs(world[c][k] - (c == k ? 1.0 : 0.0)));
      }
      if (off > 1e-6) {
        throw InputError(where + ": spherical camera '" + camera.name +
                         "' is turned in the world; only world-aligned panoramas are supported");
      }
    }
    cameras.push_back(camera);
  }
  if (cameras.empty()) throw InputError(path + ": no aligned camera (none has a <transform>)");
  return cameras;
}

}  // namespace gf
