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
#pragma once

#include <cstdint>

#include "guidefield/scene/scene.h"

namespace gf {

struct BathhouseOptions {
  std::uint64_t seed = 1;           // same seed, same scene, bit for bit
  double target_edge_m = 0.0775;    // tessellation edge; gives about 60,000 faces
  double vertex_noise_m = 0.004;    // std. dev. of the per-vertex noise, metres
  double wall_warp_m = 0.03;        // amplitude of the low-frequency wall warp, metres
};

// Builds the scene in memory. Its Source() is "bathhouse".
Scene MakeBathhouse(const BathhouseOptions& options = {});

}  // namespace gf
