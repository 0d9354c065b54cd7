// guidefield — a reconstruction in its own frame made into a scene:
// photogrammetry gives an arbitrary up axis, scale and origin (COLMAP's frame
// is the first camera's), and guidance needs metres, z up, the floor at
// z = 0 and a walkable box. ImportReconstruction finds each from the data,
// or takes it from the caller, and says what it chose and why.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "guidefield/scene/scene.h"

namespace gf {

struct ImportOptions {
  // The model's up direction in its own coordinates (need not be unit);
  // nullopt: the mean of the pinhole cameras' up vectors (−y of each camera).
  std::optional<glm::dvec3> up;
  // Metres per model unit. 0: from camera_height_m if given, else 1 (the
  // model is taken to be in metres).
  double scale = 0.0;
  // The photos were taken this many metres above the floor (mean over the
  // cameras): sets the scale. 0: not given. At most one of scale and
  // camera_height_m.
  double camera_height_m = 0.0;
  // The visitor's eye above the floor, metres. 0: the cameras' mean height
  // if it is at least 0.3 m, else 1.5 m.
  double eye_height_m = 0.0;
  // The walkable box is where the photos were taken, widened by this on each
  // side and clipped to the mesh's extent, metres.
  double bounds_margin_m = 0.5;
  // The walkable box in the scene's frame (metres, after alignment), used as
  // given; nullopt: from the cameras as above.
  std::optional<Bounds> bounds;

  // Throws InputError naming `context` for a negative or non-finite value,
  // a zero up vector, both scale and camera_height_m, or given bounds that
  // are not finite with min < max.
  void Validate(const std::string& context) const;
};

// What the import chose, and why (printed by the tool, kept in scene.json).
struct ImportReport {
  glm::dvec3 up{0.0, 0.0, 1.0};     // the model's up, unit, model coordinates
  std::string up_reason;
  double scale = 1.0;               // metres per model unit
  std::string scale_reason;
  double floor_height = 0.0;        // the floor's height along `up`, model units
  std::string floor_reason;
  double heading_deg = 0.0;         // the turn about the up axis, degrees
  std::string heading_reason;
  double camera_height_m = 0.0;     // the cameras' mean height above the floor, metres
  double eye_height_m = 1.5;
  std::string eye_reason;
  std::string bounds_reason;
  Bounds bounds;                    // metres, scene frame
  // x_scene = scale · rotation · (x_model − origin): up → +z, the walls
  // along x and y, the floor → z = 0, origin on the floor below the cameras'
  // centroid.
  glm::dmat3 rotation{1.0};
  glm::dvec3 origin{0.0};           // model coordinates
};

// Transforms the mesh and cameras into the scene frame (above) and returns
// the scene, with `settings` (view, metric, C_invisible, photos) kept and
// eye height and bounds set. Throws InputError naming `source` if the up
// axis cannot be told from the cameras (no pinhole camera, or they point
// every way: give `up`), or the cameras are not above the floor when the
// scale comes from their height.
Scene ImportReconstruction(Mesh mesh, std::vector<Camera> cameras, const ImportOptions& options,
                           SceneSettings settings, const std::string& source, ImportReport* report);

// The report as one JSON object (as scene.json's "import" keeps it).
std::string ImportReportJson(const ImportReport& report);

}  // namespace gf
