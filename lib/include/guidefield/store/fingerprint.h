// guidefield — a fingerprint of everything a field's values depend on, so
// that files kept on disk (caches, grids, surrogates) are never used for
// another scene or other settings.
#pragma once

#include <cstdint>
#include <string>

#include "guidefield/field/field.h"

namespace gf {

// 64-bit FNV-1a over the mesh (vertices, triangles), the cameras (centres,
// models, pinhole parameters), the eye height and the field options that
// change Φ (view size, field of view and its axis, metric, C_invisible).
// Thread counts do not enter: they do not change Φ.
std::uint64_t FieldFingerprint(const Scene& scene, const FieldOptions& options);

// The key of a model fitted over the scene's bounds (the sampled grid, the
// global surrogate): `field_fingerprint` with the bounds added. Point caches
// keep FieldFingerprint, since a sample of Φ does not depend on the bounds;
// a grid or a surrogate made for other bounds covers another area.
std::uint64_t BoundedModelFingerprint(std::uint64_t field_fingerprint, const Bounds& bounds);

// The fingerprint as 16 hexadecimal digits (for file names).
std::string FingerprintHex(std::uint64_t fingerprint);

}  // namespace gf
