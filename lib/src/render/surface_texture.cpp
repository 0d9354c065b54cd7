// guidefield — procedural surface materials (see surface_texture.h).
//
// Building blocks, all pure functions of their arguments:
//   Hash       SplitMix64's finaliser chained over (salt, i, j): a lattice
//              point's pseudo-random 64 bits, the same on every platform
//              (unsigned 64-bit arithmetic is exact everywhere). Not FNV-1a
//              (internal/hash.h), whose low-entropy inputs (small integers)
//              come out visibly correlated in a pattern.
//   ValueNoise bilinear interpolation, with the quintic fade 6t⁵ − 15t⁴ + 10t³
//              (C², so no creases at lattice lines), of the lattice values.
//   Fbm        octaves of ValueNoise, each half the wavelength of the last,
//              each with its own salt and a lattice offset, so the octaves'
//              lattice lines do not line up.
//   Wave       a periodic C¹ polynomial standing in for (1 + cos 2πp) / 2:
//              no libm, so no last-ulp differences between libms.
// Colours are linear RGB; luminance weights are Rec. 709's.

#include "guidefield/render/surface_texture.h"

#include "guidefield/core/units.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include "guidefield/core/error.h"
#include "internal/check.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

// Lattice indices are int64 from floor(coordinate / cell); with cells down to
// 1.5 mm, the coordinate limit ±kMaxCoordinateM (core/units.h, 1e6 m) keeps
// them far inside the int64 range.

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ull;

// One salt per use of the hash, so that patterns do not repeat each other
// (Fbm uses salt + octave, so those keep 0x10 apart).
constexpr std::uint64_t kSaltPlaster = 0x100;
constexpr std::uint64_t kSaltPlasterTint = 0x180;
constexpr std::uint64_t kSaltTileColour = 0x200;
constexpr std::uint64_t kSaltTileSpeckle = 0x210;
constexpr std::uint64_t kSaltTileGlaze = 0x220;
constexpr std::uint64_t kSaltGrout = 0x230;
constexpr std::uint64_t kSaltPlank = 0x300;
constexpr std::uint64_t kSaltGrainWarp = 0x310;
constexpr std::uint64_t kSaltFibre = 0x380;
constexpr std::uint64_t kSaltJoint = 0x390;

// SplitMix64's output function (Steele, Lea & Flood 2014): a bijection of
// 64-bit words with good avalanche.
constexpr std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Pseudo-random bits of lattice point (i, j) in the stream `salt`.
std::uint64_t Hash(std::int64_t i, std::int64_t j, std::uint64_t salt) {
  std::uint64_t h = Mix(salt + kGolden);
  h = Mix(h ^ static_cast<std::uint64_t>(i));
  return Mix((h + kGolden) ^ static_cast<std::uint64_t>(j));
}

// Uniform in [0, 1) from the top 53 bits.
double Unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// A second independent uniform from the same hash (Mix is a bijection, so the
// two are as independent as two hashes).
double Unit2(std::uint64_t bits) { return Unit(Mix(bits ^ kGolden)); }

std::int64_t Floor(double x) { return static_cast<std::int64_t>(std::floor(x)); }

double Fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

double Lerp(double a, double b, double t) { return a + (b - a) * t; }

// Value noise in [0, 1) at (x, y) in lattice units (one lattice cell = 1).
double ValueNoise(double x, double y, std::uint64_t salt) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  const double sx = Fade(x - fx), sy = Fade(y - fy);
  const double a = Unit(Hash(i, j, salt)), b = Unit(Hash(i + 1, j, salt));
  const double c = Unit(Hash(i, j + 1, salt)), d = Unit(Hash(i + 1, j + 1, salt));
  return Lerp(Lerp(a, b, sx), Lerp(c, d, sx), sy);
}

// Zero-mean value noise in (−1, 1).
double SignedNoise(double x, double y, std::uint64_t salt) {
  return 2.0 * ValueNoise(x, y, salt) - 1.0;
}

// Octaves of SignedNoise at (u, v) metres: the first with a lattice of
// `wavelength_m`, each next one half that and `gain` times the amplitude;
// normalised by the sum of amplitudes, so the result is in (−1, 1).
double Fbm(double u_m, double v_m, double wavelength_m, int octaves, double gain,
           std::uint64_t salt) {
  double sum = 0.0, norm = 0.0, amplitude = 1.0, frequency = 1.0 / wavelength_m;
  for (int k = 0; k < octaves; ++k) {
    // An offset of a fraction of a cell, different per octave.
    const double offset = 0.37 * k;
    sum += amplitude * SignedNoise(u_m * frequency + offset, v_m * frequency - offset,
                                   salt + static_cast<std::uint64_t>(k));
    norm += amplitude;
    amplitude *= gain;
    frequency *= 2.0;
  }
  return sum / norm;
}

// Periodic in p with period 1, 1 at integers, 0 at half-integers, C¹: the
// smoothstep of a triangle wave, within 0.02 of (1 + cos 2πp) / 2.
double Wave(double p) {
  const double t = std::abs(2.0 * (p - std::floor(p)) - 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Distance, along one axis, from x to the nearest line x = k·pitch, in [0, pitch/2].
double DistanceToGridLine(double x, double pitch) {
  const double r = x - std::floor(x / pitch) * pitch;  // in [0, pitch], up to rounding
  return std::max(0.0, std::min(r, pitch - r));
}

// ---- plaster ----------------------------------------------------------------

// Warm off-white (sRGB about 236, 228, 212).
const glm::dvec3 kPlasterColour{0.84, 0.77, 0.66};

glm::dvec3 Plaster(double u, double v) {
  // 7 octaves, lattice 1 m … 1/64 m; the sum has a standard deviation of
  // about 0.2, so luminance varies by about ±2 % (1σ) and at most ±10 %.
  const double shade = 1.0 + 0.10 * Fbm(u, v, 1.0, 7, 0.65, kSaltPlaster);
  // Broad patches a little warmer or cooler (±1.5 % red against blue).
  const double tint = 0.015 * SignedNoise(u / 0.7 + 0.5, v / 0.7 + 0.5, kSaltPlasterTint);
  return kPlasterColour * shade + glm::dvec3{tint, 0.0, -tint};
}

// ---- tiles ------------------------------------------------------------------

constexpr double kTilePitchM = 0.15;       // tile plus grout, centre to centre
constexpr double kGroutHalfWidthM = 0.005;  // 1 cm grout lines
constexpr double kTileBevelM = 0.003;       // darker rim of the glaze next to the grout
const glm::dvec3 kGroutColour{0.08, 0.08, 0.077};  // dark grey
const glm::dvec3 kTileWhite{0.80, 0.84, 0.86};     // white ceramic, a little cool
const glm::dvec3 kTileBlue{0.30, 0.50, 0.78};      // the blue of a bathhouse tile

glm::dvec3 Tiles(double u, double v) {
  const double du = DistanceToGridLine(u, kTilePitchM);
  const double dv = DistanceToGridLine(v, kTilePitchM);
  const double edge = std::min(du, dv);
  if (edge <= kGroutHalfWidthM) {
    // Grout, with a faint 4 mm mottle (±6 %).
    return kGroutColour * (1.0 + 0.06 * SignedNoise(u / 0.004, v / 0.004, kSaltGrout));
  }
  const std::uint64_t h = Hash(Floor(u / kTilePitchM), Floor(v / kTilePitchM), kSaltTileColour);
  // Mostly whitish tiles, some clearly blue (t² leans towards white), each a
  // little brighter or darker (0.93 … 1.03).
  const double blue = Unit(h) * Unit(h);
  const double brightness = 0.93 + 0.10 * Unit2(h);
  // A soft glaze variation within the tile (5 cm, ±3 %) and a fine speckle
  // (2.5 mm lattice, ±5 %).
  const double glaze = 1.0 + 0.03 * SignedNoise(u / 0.05, v / 0.05, kSaltTileGlaze);
  const double speckle = 1.0 + 0.05 * SignedNoise(u / 0.0025, v / 0.0025, kSaltTileSpeckle);
  // The glaze rounds off into the grout: up to 10 % darker over its last 3 mm.
  const double bevel = 0.90 + 0.10 * std::min(1.0, (edge - kGroutHalfWidthM) / kTileBevelM);
  return (kTileWhite + (kTileBlue - kTileWhite) * blue) * (brightness * glaze * speckle * bevel);
}

// ---- wood -------------------------------------------------------------------

constexpr double kPlankWidthM = 0.12;       // joint to joint, across u
constexpr double kJointHalfWidthM = 0.002;  // 4 mm joints
const glm::dvec3 kWoodColour{0.50, 0.30, 0.15};      // light cedar (sRGB about 188, 149, 108)
const glm::dvec3 kJointColour{0.035, 0.022, 0.012};  // the dark gap between planks

glm::dvec3 Wood(double u, double v) {
  const double across = DistanceToGridLine(u, kPlankWidthM);
  if (across <= kJointHalfWidthM) {
    return kJointColour * (1.0 + 0.1 * SignedNoise(u / 0.002, v / 0.01, kSaltJoint));
  }
  const std::int64_t plank = Floor(u / kPlankWidthM);
  const std::uint64_t h = Hash(plank, 0, kSaltPlank);
  // Per plank: a tone (0.78 … 1.12), a grain spacing (4 … 9 mm) and phase.
  const double tone = 0.78 + 0.34 * Unit(h);
  const double spacing_m = 0.004 + 0.005 * Unit2(h);
  const double phase = Unit(Mix(h + 2 * kGolden));
  const double x = u - static_cast<double>(plank) * kPlankWidthM;  // metres across the plank
  // Grain lines run along v, bent across by up to ±6 mm with a noise of v
  // (0.25 m and three finer octaves; slowly varying across the plank too).
  // Each plank reads the noise 0.77 m from its neighbour, so their grain
  // differs.
  const double bend_m =
      0.006 * Fbm(static_cast<double>(plank) * 0.77 + x, v, 0.25, 4, 0.5, kSaltGrainWarp);
  const double w = Wave((x + bend_m) / spacing_m + phase);
  // Thin dark latewood lines (w⁴ is narrow), 25 % darker at their centre.
  const double grain = 1.0 - 0.25 * w * w * w * w;
  // Fibre streaks: 1.5 mm across, 4 cm along the plank, ±6 %.
  const double fibre = 1.0 + 0.06 * SignedNoise(u / 0.0015, v / 0.04, kSaltFibre);
  // A plank's hue: a little redder or yellower (±4 % red against blue).
  const double hue = 0.04 * (2.0 * Unit(Mix(h + 3 * kGolden)) - 1.0);
  const glm::dvec3 base = kWoodColour * glm::dvec3{1.0 + hue, 1.0, 1.0 - hue};
  return base * (tone * grain * fibre);
}

void CheckCoordinates(double u_m, double v_m) {
  // Written so that NaN fails too.
  if (!(std::abs(u_m) <= kMaxCoordinateM && std::abs(v_m) <= kMaxCoordinateM)) {
    throw InputError(StringPrintf("surface texture: plane coordinates (%g, %g) m must be finite and within ±%g m", u_m,
                                  v_m, kMaxCoordinateM));
  }
}

[[noreturn]] void UnknownMaterial(SurfaceMaterial material) {
  throw InputError(StringPrintf("surface texture: unknown material %d", static_cast<int>(material)));
}

}  // namespace

glm::vec3 MaterialAlbedo(SurfaceMaterial material, double u_m, double v_m) {
  CheckCoordinates(u_m, v_m);
  glm::dvec3 colour;
  switch (material) {
    case SurfaceMaterial::kPlaster:
      colour = Plaster(u_m, v_m);
      break;
    case SurfaceMaterial::kTiles:
      colour = Tiles(u_m, v_m);
      break;
    case SurfaceMaterial::kWood:
      colour = Wood(u_m, v_m);
      break;
    default:
      UnknownMaterial(material);
  }
  GF_CHECK(std::isfinite(colour.x) && std::isfinite(colour.y) && std::isfinite(colour.z));
  // The constants above keep every channel inside [0, 1]; the clamp makes the
  // contract hold by construction.
  return glm::vec3(glm::clamp(colour, glm::dvec3(0.0), glm::dvec3(1.0)));
}

const char* MaterialName(SurfaceMaterial material) {
  switch (material) {
    case SurfaceMaterial::kPlaster:
      return "plaster";
    case SurfaceMaterial::kTiles:
      return "tiles";
    case SurfaceMaterial::kWood:
      return "wood";
  }
  UnknownMaterial(material);
}

}  // namespace gf
