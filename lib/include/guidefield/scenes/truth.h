// guidefield — truth files and the reference scene with a known truth.
//
// A truth file says what the site really is, so that a rendered view can be
// judged against what a perfect camera would see there (guidefield truth):
//   {"mesh": "truth_mesh.ply", "texture": "bathhouse"}
// "mesh" is the true geometry (a path relative to the file); "texture" names
// the true surface colour, a procedural function of the surface point and
// normal (only "bathhouse": scenes/bathhouse.h, BathhouseAlbedo). Unknown
// keys are errors.
//
// The bathhouse with a truth (guidefield scene bathhouse --truth) is:
//  - the reconstruction the system sees: MakeBathhouse, unchanged (vertex
//    noise, the low-frequency wall warp, the glass blob);
//  - the truth: MakeBathhouseTrueMesh (flat, no blob: glass is seen through)
//    with BathhouseAlbedo (tiles, plaster, wood);
//  - the photographs: each of the 44 omnidirectional cameras' equirectangular
//    view of the truth, rendered by RenderTrueView.
#pragma once

#include <string>

#include "guidefield/core/progress.h"
#include "guidefield/render/truth_view.h"
#include "guidefield/scenes/bathhouse.h"

namespace gf {

// The procedural surface colour called `name` ("bathhouse"). Throws
// InputError naming `context` for an unknown name.
AlbedoFunction AlbedoByName(const std::string& name, const std::string& context);

// Reads a truth file (format above). Every problem is an InputError naming
// the file (or, for the mesh, the mesh file).
TruthScene LoadTruth(const std::string& path);

struct TruthSceneOptions {
  int photo_width = 2048;   // equirectangular photo size, pixels (2:1)
  int photo_height = 1024;
  int supersample = 2;      // rays per photo pixel along each axis (RenderTrueView)
  ProgressCallback progress;  // one item per photo

  // Throws InputError naming `context` for sizes outside [8, 16384] or a
  // supersample outside [1, 8].
  void Validate(const std::string& context) const;
};

// Writes the bathhouse with a truth into `directory`: mesh.ply,
// cameras.json (each camera naming its photo), photos/img_NNN.png,
// truth_mesh.ply, truth.json, and last scene.json (with "photos" and
// "truth"), so that a scene.json exists only once everything it names does.
// Returns the reconstruction. Deterministic for the seed.
Scene WriteBathhouseWithTruth(const std::string& directory, const BathhouseOptions& bathhouse,
                              const TruthSceneOptions& options);

}  // namespace gf
