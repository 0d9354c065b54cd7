// guidefield — aligning a reconstruction into a scene (see import.h).
#include "guidefield/scene/import.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include "guidefield/core/error.h"
#include "internal/check.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

// The rotation taking unit vector `from` to +z (Rodrigues; a half turn about
// x when `from` is −z).
glm::dmat3 RotationToZ(const glm::dvec3& from) {
  const glm::dvec3 z(0.0, 0.0, 1.0);
  const glm::dvec3 axis = glm::cross(from, z);
  const double s = glm::length(axis), c = glm::dot(from, z);
  if (s < 1e-12) return c > 0.0 ? glm::dmat3(1.0) : glm::dmat3(1, 0, 0, 0, -1, 0, 0, 0, -1);
  const glm::dvec3 k = axis / s;
  const glm::dmat3 K(0.0, k.z, -k.y, -k.z, 0.0, k.x, k.y, -k.x, 0.0);  // columns of [k]×
  return glm::dmat3(1.0) + s * K + (1.0 - c) * (K * K);
}

// Area-weighted median of `values`.
double WeightedMedian(std::vector<std::pair<double, double>> value_weight) {
  GF_CHECK(!value_weight.empty());
  std::sort(value_weight.begin(), value_weight.end());
  double total = 0.0;
  for (const auto& [v, w] : value_weight) total += w;
  double running = 0.0;
  for (const auto& [v, w] : value_weight) {
    running += w;
    if (running >= 0.5 * total) return v;
  }
  return value_weight.back().first;
}

}  // namespace

void ImportOptions::Validate(const std::string& context) const {
  if (up) {
    const double length = glm::length(*up);
    if (!(length > 1e-12) || !std::isfinite(length)) throw InputError(context + ": the up vector must be finite and non-zero");
  }
  const auto check = [&](const char* name, double value) {
    if (!(std::isfinite(value) && value >= 0.0)) throw InputError(context + ": " + name + " must be a finite number >= 0");
  };
  check("scale", scale);
  check("camera height", camera_height_m);
  check("eye height", eye_height_m);
  check("bounds margin", bounds_margin_m);
  if (scale > 0.0 && camera_height_m > 0.0) {
    throw InputError(context + ": give the scale or the camera height, not both");
  }
  if (bounds) {
    const Bounds& b = *bounds;
    if (!(std::isfinite(b.xmin) && std::isfinite(b.ymin) && std::isfinite(b.xmax) && std::isfinite(b.ymax)) ||
        !(b.xmin < b.xmax && b.ymin < b.ymax)) {
      throw InputError(context + ": bounds must be four finite numbers with xmin < xmax and ymin < ymax");
    }
  }
}

Scene ImportReconstruction(Mesh mesh, std::vector<Camera> cameras, const ImportOptions& options,
                           SceneSettings settings, const std::string& source, ImportReport* report) {
  GF_CHECK(report != nullptr);
  options.Validate(source);
  if (cameras.empty()) throw InputError(source + ": no cameras");
  ImportReport& r = *report;

  // Up: given, or the mean of the pinhole cameras' up vectors. A camera's y
  // axis points down in its image, so its up in the world is −(row 1 of R).
  if (options.up) {
    r.up = glm::normalize(*options.up);
    r.up_reason = "given";
  } else {
    glm::dvec3 sum(0.0);
    int pinholes = 0;
    for (const Camera& c : cameras) {
      if (c.model != CameraModel::kPinhole) continue;
      const glm::dmat3& R = c.world_to_camera;
      sum -= glm::dvec3(R[0][1], R[1][1], R[2][1]);
      ++pinholes;
    }
    if (pinholes == 0) {
      r.up = {0.0, 0.0, 1.0};
      r.up_reason = "+z (omnidirectional cameras carry no orientation)";
    } else {
      const double agreement = glm::length(sum) / pinholes;  // 1: all cameras upright alike
      if (agreement < 0.5) {
        throw InputError(source + ": cannot tell the up axis from the cameras (their up vectors agree only " +
                         StringPrintf("%.2f", agreement) + " of 1; give it)");
      }
      r.up = sum / glm::length(sum);
      r.up_reason = "the mean of " + std::to_string(pinholes) + " cameras' up vectors (agreement " +
                    StringPrintf("%.2f", agreement) + " of 1)";
    }
  }
  const auto height = [&](const glm::dvec3& p) { return glm::dot(p, r.up); };

  // The floor: the area-weighted median height of the faces below the
  // cameras that face up; if there are none, the lowest 1 % of the mesh.
  double camera_height_units = 0.0;
  for (const Camera& c : cameras) camera_height_units += height(c.position) / static_cast<double>(cameras.size());
  std::vector<std::pair<double, double>> floor_faces, all_faces;
  for (std::size_t f = 0; f < mesh.FaceCount(); ++f) {
    const double h = height(mesh.FaceCentres()[f]);
    all_faces.emplace_back(h, mesh.FaceAreas()[f]);
    if (h < camera_height_units && glm::dot(mesh.FaceNormals()[f], r.up) > 0.9) {
      floor_faces.emplace_back(h, mesh.FaceAreas()[f]);
    }
  }
  if (!floor_faces.empty()) {
    r.floor_height = WeightedMedian(floor_faces);
    r.floor_reason = "the area-weighted median height of " + std::to_string(floor_faces.size()) +
                     " upward faces below the cameras";
  } else {
    std::sort(all_faces.begin(), all_faces.end());
    r.floor_height = all_faces[all_faces.size() / 100].first;
    r.floor_reason = "no upward faces below the cameras: the lowest 1 % of the mesh";
  }

  // Scale.
  const double above_floor_units = camera_height_units - r.floor_height;
  if (options.scale > 0.0) {
    r.scale = options.scale;
    r.scale_reason = "given";
  } else if (options.camera_height_m > 0.0) {
    if (!(above_floor_units > 0.0)) {
      throw InputError(source + ": the cameras are not above the floor found (" + r.floor_reason +
                       "), so their height cannot set the scale; give the scale or the up axis");
    }
    r.scale = options.camera_height_m / above_floor_units;
    r.scale_reason = StringPrintf("the cameras are %.3f m above the floor (given), %.4g units in the model",
                                  options.camera_height_m, above_floor_units);
  } else {
    r.scale = 1.0;
    r.scale_reason = "none given: the model is taken to be in metres";
  }
  r.camera_height_m = above_floor_units * r.scale;

  // Frame: up → +z, then a turn about z that lines the walls up with x and y
  // (the area-weighted circular mean of the wall normals' headings modulo
  // 90°: rooms are mostly at right angles), origin on the floor below the
  // cameras' centroid.
  r.rotation = RotationToZ(r.up);
  // Omnidirectional cameras are world-aligned here (their panoramas are read
  // in the world's axes), so their frame must not turn.
  bool omnidirectional = false;
  for (const Camera& c : cameras) omnidirectional = omnidirectional || c.model == CameraModel::kOmnidirectional;
  if (omnidirectional && glm::length(r.up - glm::dvec3(0.0, 0.0, 1.0)) > 1e-9) {
    throw InputError(source + ": the model's up axis is not +z, but its omnidirectional cameras are read in the "
                     "model's own axes and cannot be turned; give +z as the up axis if it is");
  }
  double sin4 = 0.0, cos4 = 0.0;
  for (std::size_t f = 0; f < mesh.FaceCount(); ++f) {
    const glm::dvec3 n = r.rotation * mesh.FaceNormals()[f];
    if (std::abs(n.z) > 0.3) continue;  // not a wall
    const double heading = std::atan2(n.y, n.x);
    sin4 += mesh.FaceAreas()[f] * std::sin(4.0 * heading);
    cos4 += mesh.FaceAreas()[f] * std::cos(4.0 * heading);
  }
  r.heading_deg = 0.0;
  r.heading_reason = "no walls found: the model's own heading";
  if (omnidirectional) {
    r.heading_reason = "omnidirectional cameras keep the model's heading";
  } else if (std::hypot(sin4, cos4) > 1e-12) {
    const double turn = -std::atan2(sin4, cos4) / 4.0;  // radians
    const glm::dmat3 about_z(std::cos(turn), std::sin(turn), 0, -std::sin(turn), std::cos(turn), 0, 0, 0, 1);
    r.rotation = about_z * r.rotation;
    r.heading_deg = turn * 180.0 / 3.14159265358979323846;
    r.heading_reason = "turned to line the walls up with x and y";
  }
  glm::dvec3 centroid(0.0);
  for (const Camera& c : cameras) centroid += c.position / static_cast<double>(cameras.size());
  r.origin = centroid - (height(centroid) - r.floor_height) * r.up;
  const auto to_scene = [&](const glm::dvec3& p) { return r.scale * (r.rotation * (p - r.origin)); };

  std::vector<glm::vec3> vertices;
  vertices.reserve(mesh.VertexCount());
  for (const glm::vec3& v : mesh.Vertices()) vertices.emplace_back(to_scene(glm::dvec3(v)));
  std::vector<glm::uvec3> triangles = mesh.Triangles();
  Mesh aligned = Mesh::FromTriangles(std::move(vertices), std::move(triangles), source);
  const glm::dmat3 rotation_transpose = glm::transpose(r.rotation);
  for (Camera& c : cameras) {
    c.position = to_scene(c.position);
    // x_cam = W (x_model − p) = (1/s) W Rᵀ (x_scene − p_scene): the rotation W Rᵀ.
    if (c.model == CameraModel::kPinhole) c.world_to_camera = c.world_to_camera * rotation_transpose;
  }

  // Eye height and the walkable box.
  if (options.eye_height_m > 0.0) {
    r.eye_height_m = options.eye_height_m;
    r.eye_reason = "given";
  } else if (r.camera_height_m >= 0.3) {
    r.eye_height_m = r.camera_height_m;
    r.eye_reason = "the cameras' mean height";
  } else {
    r.eye_height_m = 1.5;
    r.eye_reason = "the cameras are lower than 0.3 m: 1.5 m";
  }
  Bounds b{INFINITY, INFINITY, -INFINITY, -INFINITY};
  if (options.bounds) {
    b = *options.bounds;
    r.bounds_reason = "given";
  } else {
    for (const Camera& c : cameras) {
      b.xmin = std::min(b.xmin, c.position.x), b.xmax = std::max(b.xmax, c.position.x);
      b.ymin = std::min(b.ymin, c.position.y), b.ymax = std::max(b.ymax, c.position.y);
    }
    const double m = std::max(options.bounds_margin_m, 1e-3);
    b = {std::max(b.xmin - m, aligned.BoundsMin().x), std::max(b.ymin - m, aligned.BoundsMin().y),
         std::min(b.xmax + m, aligned.BoundsMax().x), std::min(b.ymax + m, aligned.BoundsMax().y)};
    if (!(b.xmin < b.xmax && b.ymin < b.ymax)) {
      throw InputError(source + ": the cameras are outside the mesh's extent on the floor; nothing is walkable "
                                "(give the walkable box)");
    }
    r.bounds_reason = StringPrintf("where the photos were taken, widened by %.2f m, clipped to the mesh", m);
  }
  r.bounds = b;

  settings.eye_height_m = r.eye_height_m;
  settings.bounds = b;
  settings.import_json = ImportReportJson(r);
  return Scene(std::move(aligned), std::move(cameras), settings, source);
}

std::string ImportReportJson(const ImportReport& r) {
  nlohmann::ordered_json j;
  j["up_in_model"] = {r.up.x, r.up.y, r.up.z};
  j["up_reason"] = r.up_reason;
  j["metres_per_unit"] = r.scale;
  j["scale_reason"] = r.scale_reason;
  j["floor_height_in_model"] = r.floor_height;
  j["floor_reason"] = r.floor_reason;
  j["turn_about_up_deg"] = r.heading_deg;
  j["turn_reason"] = r.heading_reason;
  j["camera_height_m"] = r.camera_height_m;
  j["eye_height_m"] = r.eye_height_m;
  j["eye_height_reason"] = r.eye_reason;
  j["bounds_reason"] = r.bounds_reason;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int row = 0; row < 3; ++row) rows.push_back({r.rotation[0][row], r.rotation[1][row], r.rotation[2][row]});
  j["transform"] = {{"formula", "x_scene = metres_per_unit * rotation * (x_model - origin)"},
                    {"rotation", rows},
                    {"origin", {r.origin.x, r.origin.y, r.origin.z}}};
  return j.dump();
}

}  // namespace gf
