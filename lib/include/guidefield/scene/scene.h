// guidefield — a reconstructed site: its mesh, its cameras and the settings of
// the visitor's view. Validated once, at load; immutable afterwards.
//
// Scene file (JSON; paths relative to the file):
//   {"mesh": "mesh.ply", "cameras": "cameras.json", "eye_height": 1.5,
//    "bounds": [xmin, ymin, xmax, ymax],
//    "view": {"width": 160, "height": 120, "fov_deg": 70, "fov_axis": "horizontal"},
//    "c_invisible": 0.25, "metric": "proposed",
//    "photos": "photos", "truth": "truth.json"}
// Defaults: eye_height 1.5 m; bounds the x–y extent of the mesh; view as
// shown (the paper's 4:3 at 70°); c_invisible 0.25 (Sect. 4.1); metric
// "proposed" (Eq. 2; "ulr" is Eq. 1). "mesh" and "cameras" are required;
// "cameras" names a cameras JSON file or a directory holding a COLMAP text
// model (cameras.txt, images.txt). "photos" (optional) is the folder holding
// the cameras' photographs (each camera names its file); "truth" (optional) a
// truth file (render/truth_scene.h) of a scene whose true geometry and
// appearance are known. Unknown keys are errors: a typo must not silently
// change the field.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "guidefield/scene/camera.h"
#include "guidefield/scene/mesh.h"
#include "guidefield/scene/view.h"

namespace gf {

enum class Metric {
  kProposed,  // Eq. 2: acos(v̂_c·v̂_v) · acos(−n·v̂_c)
  kUlr,       // Eq. 1: acos(v̂_c·v̂_v) (Buehler et al.'s angular error)
};

// "proposed" / "ulr". ParseMetric throws InputError naming `context`.
Metric ParseMetric(const std::string& name, const std::string& context);
const char* MetricName(Metric metric);

// The walkable box on the floor, metres.
struct Bounds {
  double xmin = 0.0, ymin = 0.0, xmax = 0.0, ymax = 0.0;
  bool Contains(double x_m, double y_m) const {
    return x_m >= xmin && x_m <= xmax && y_m >= ymin && y_m <= ymax;
  }
};

struct SceneSettings {
  double eye_height_m = 1.5;  // metres above z = 0
  Bounds bounds;              // metres
  ViewSettings view;
  double c_invisible = 0.25;  // quality of a face no camera textures (Sect. 3.3), radians²
  Metric metric = Metric::kProposed;
  // Where the photographs are, and the truth file: paths as the program
  // opens them (a loaded scene resolves them against the scene file's
  // folder); empty if the scene has none. They do not change Φ.
  std::string photo_directory;
  std::string truth_path;
  // How the scene was imported (scene/import.h): a JSON object, kept as
  // scene.json's "import"; empty if it was not. It does not change Φ.
  std::string import_json;
  // How the mesh was simplified for the field (scene/simplify.h): a JSON
  // object, kept as scene.json's "simplification"; empty if it was not.
  std::string simplification_json;
};

class Scene {
 public:
  // Takes ownership; throws InputError naming `source` if there are no faces,
  // no cameras, a non-finite camera centre, or invalid settings.
  Scene(Mesh mesh, std::vector<Camera> cameras, SceneSettings settings,
        std::string source = "scene");

  // The same mesh and cameras, moved, with other settings (validated as by
  // the constructor). This scene is left empty.
  Scene WithSettings(SceneSettings settings) &&;

  // Loads and validates a scene file (format above). Every problem is an
  // InputError whose message starts with the offending file's path.
  static Scene Load(const std::string& path);

  // Writes `directory`/mesh.ply, cameras.json and scene.json (format above;
  // "photos" and "truth" relative to `read_from` when they are set: the
  // folder scene.json will be read from, if it is written elsewhere first
  // and moved there; empty means `directory`).
  void Write(const std::string& directory, const std::string& read_from = "") const;

  // The photograph of camera `camera`: photo_directory / its photo name.
  // Throws InputError naming the scene if the scene has no photo folder or
  // the camera no photo name.
  std::string PhotoPath(std::size_t camera) const;

  const Mesh& GetMesh() const { return mesh_; }
  const std::vector<Camera>& Cameras() const { return cameras_; }
  const SceneSettings& Settings() const { return settings_; }
  // Where the scene came from (its file, or a name given by the caller).
  const std::string& Source() const { return source_; }

 private:
  Mesh mesh_;
  std::vector<Camera> cameras_;
  SceneSettings settings_;
  std::string source_;
};

}  // namespace gf
