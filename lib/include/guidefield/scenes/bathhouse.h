// guidefield — a procedural stand-in for the paper's bathhouse ("Kikusuiyu",
// Sect. 4.1), so that everything runs with no download.
//
// A closed room of about 6 m × 6 m × 3 m (floor, ceiling and walls overlap at
// the corners, so no ray from inside escapes) with occluding furniture
// (pillars, a bath block, lockers, benches), a model of reconstruction error
// (vertex noise, low-frequency warping of plain walls, and one badly
// reconstructed blob where glass would be), about 60,000 faces (the paper's
// model has 59,987), and 44 omnidirectional cameras at eye height along five
// straight paths at about 0.30 m spacing. The paper's start poses (3.7, 4.2)
// and (2.9, 0.5) lie in the walkable region near the paths.
//
// That scene is the reconstruction. Its ground truth, for comparing a
// renderer's output with the truth in pixels, is MakeBathhouseTrueMesh (the
// same room and furniture, flat, with no blob: the truth there is clear
// glass, which a renderer treats as absent, so the wall behind it shows)
// coloured by BathhouseAlbedo (tiles, plaster and wood; docs/scenes.md).
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "guidefield/scene/mesh.h"
#include "guidefield/scene/scene.h"

namespace gf {

struct BathhouseOptions {
  std::uint64_t seed = 1;           // same seed, same scene, bit for bit
  double target_edge_m = 0.0775;    // tessellation edge; gives about 60,000 faces
  double vertex_noise_m = 0.004;    // std. dev. of the per-vertex noise, metres
  double wall_warp_m = 0.03;        // amplitude of the low-frequency wall warp, metres
  // The badly reconstructed blob where glass would be. It is built last, so
  // without it every other vertex and face is the same, bit for bit.
  bool glass_blob = true;
};

// Walls are tiled from the floor up to this height, metres (a bathhouse
// wainscot: eight rows of 0.15 m tiles), and plastered above.
inline constexpr double kBathhouseWainscotHeightM = 1.2;

// Builds the scene in memory. Its Source() is "bathhouse". Throws InputError
// if an option is outside its range (target_edge_m in [0.01, 1.5] m,
// vertex_noise_m in [0, 0.05] m, wall_warp_m in [0, 0.1] m, or NaN).
Scene MakeBathhouse(const BathhouseOptions& options = {});

// The ground truth's geometry: the room and furniture of MakeBathhouse, with
// no vertex noise, no wall warp and no blob, tessellated at
// options.target_edge_m (the surfaces are flat, so any tessellation renders
// the same). The result does not depend on options.seed, vertex_noise_m,
// wall_warp_m or glass_blob, and has the same vertices and faces, in the same
// order, as MakeBathhouse with vertex_noise_m = 0, wall_warp_m = 0 and
// glass_blob = false. The mesh's source is "bathhouse_true". Throws
// InputError on options MakeBathhouse would reject.
Mesh MakeBathhouseTrueMesh(const BathhouseOptions& options = {});

// The ground truth's surface colour (linear RGB, each channel in [0, 1]) at
// point_m (metres) on a surface whose front faces unit_normal: a function of
// the point and normal only, so a truth file needs no per-face data.
//   floor: tiles; bath block: tiles; walls: tiles up to
//   kBathhouseWainscotHeightM, plaster above; ceiling: wood; lockers, bench
//   and pillars: wood.
// A point is on a piece of furniture if it lies within a few centimetres of
// one of its faces (inside that face's extent, widened by as much) and the
// normal's dominant axis and sign are that face's; otherwise the normal alone
// says which room surface it is on (up: floor, down: ceiling, sideways:
// wall). So points of the noisy, warped reconstruction get their true
// surface's material too. The texture's plane coordinates (u, v) are the two
// world coordinates orthogonal to the normal's dominant axis (x: u = y,
// v = z; y: u = x, v = z; z: u = x, v = y). Throws InputError if point_m is
// not finite (or beyond ±1e6 m) or unit_normal is not finite or is zero (its
// length is otherwise not checked: only the dominant axis and its sign
// matter).
glm::vec3 BathhouseAlbedo(const glm::dvec3& point_m, const glm::dvec3& unit_normal);

}  // namespace gf
