// guidefield — procedural surface materials (plaster, tiles, wood) with detail
// at several scales, for ground-truth scenes.
//
// A renderer's output is compared with the truth in pixels, so the truth's
// surfaces must show geometric distortion: a warped wall bends straight grout
// lines, a wrongly chosen texture shifts plank joints, a blurred one loses
// the speckle. Each material therefore has structure from about a metre down
// to a few millimetres. Plaster is the exception on purpose: it is plain and
// low in contrast, the "texture-poor" surface on which reconstruction and
// texture mapping go wrong without the error being easy to see.
//
// Scales (metres, in the surface's plane coordinates u, v):
//   plaster  warm off-white; value noise of 7 octaves, lattice 1 m down to
//            1/64 m (≈ 1.6 cm); luminance within ±10 % of the mean, about
//            ±2 % one standard deviation;
//   tiles    0.15 m square tiles, grid lines at u, v = k · 0.15 (k any
//            integer); 1 cm grout lines (dark grey) centred on them, so a
//            point within 5 mm of a grid line is grout; a blue-white
//            ceramic colour per tile (from a hash of the tile's index) with
//            a fine speckle on a 2.5 mm lattice;
//   wood     planks 0.12 m wide across u (joints at u = k · 0.12), running
//            along v; a tone, a grain spacing (4 … 9 mm) and a hue per plank
//            (from a hash of its index); grain stripes across the plank,
//            bent by a noise of v (0.25 m and finer), and fibre streaks
//            (1.5 mm across, 4 cm along); dark joints 4 mm wide centred on
//            u = k · 0.12.
//
// Everything is a pure function of its arguments: integer hashes of lattice
// coordinates (SplitMix64's finaliser) and polynomial interpolation and
// waves, in double, rounded to float at the end. There is no generator
// state and no mutable static data, so the functions are thread-safe and
// their results do not depend on the order of calls; they use only IEEE
// arithmetic and floor (no libm transcendental), so they agree across
// platforms (up to the last bit only where a compiler contracts a·b + c into
// one fused operation, which the float rounding almost always hides).
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

namespace gf {

enum class SurfaceMaterial : std::uint8_t { kPlaster, kTiles, kWood };

// Linear-RGB albedo of `material`, each channel in [0, 1], at plane
// coordinates (u_m, v_m), metres, on the surface. The pattern is fixed to the
// plane (u = 0, v = 0 is a tile corner and a plank joint), so two surfaces
// given the same (u, v) look the same there. Throws InputError if u_m or v_m
// is not finite or beyond ±1e6 m (lattice indices would overflow), or if
// `material` is not one of the enumerators.
glm::vec3 MaterialAlbedo(SurfaceMaterial material, double u_m, double v_m);

// "plaster", "tiles" or "wood". Throws InputError for a value that is not one
// of the enumerators.
const char* MaterialName(SurfaceMaterial material);

}  // namespace gf
