// guidefield — the truth a rendered view is judged against: the true scene's
// geometry and its surface colour, seen by a perfect camera.
#pragma once

#include <functional>
#include <string>

#include <glm/vec3.hpp>

#include "guidefield/raycast/raycaster.h"
#include "guidefield/render/texture_renderer.h"
#include "guidefield/scene/camera.h"
#include "guidefield/scene/mesh.h"

namespace gf {

// Linear-RGB surface colour (each channel in [0, 1]) at a point of the true
// surface with its unit front normal. Must be thread-safe.
using AlbedoFunction = std::function<glm::vec3(const glm::dvec3& point_m, const glm::dvec3& unit_normal)>;

// The true scene: geometry and appearance, as a truth file describes them.
struct TruthScene {
  Mesh mesh;
  AlbedoFunction albedo;
  std::string texture;  // the appearance's name, as the truth file gives it
  std::string source;   // the truth file, for messages
};

// What a perfect camera at `camera` sees: every pixel the mean albedo of
// supersample × supersample rays spread evenly over it (a box filter: fine
// texture averages as on a sensor instead of aliasing). A pixel is kTextured
// if all its rays hit the mesh, else kBackground. Unlit: view-dependent
// texture mapping assumes diffuse surfaces, so the truth is their albedo.
// Deterministic, TBB threads over rows. Throws InputError for a size outside
// [1, 16384] or supersample outside [1, 8].
RenderedView RenderTrueView(const Raycaster& raycaster, const Mesh& mesh, const AlbedoFunction& albedo,
                            const Camera& camera, int width, int height, int supersample);

}  // namespace gf
