#include "guidefield/store/fingerprint.h"

#include <cinttypes>
#include <cstring>
#include <type_traits>

#include "internal/hash.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

// Fed the raw (native, little-endian) bytes of each value, in order.
class FingerprintHash {
 public:
  template <typename T>
  void Add(T value) {
    static_assert(std::is_arithmetic_v<T>, "hash numbers only (no padding bytes)");
    if constexpr (std::is_floating_point_v<T>) value += T(0);  // −0 and +0 give the same Φ: one hash
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    hash_ = Fnv1a64(bytes, sizeof bytes, hash_);
  }
  std::uint64_t Value() const { return hash_; }

 private:
  std::uint64_t hash_ = kFnv1aOffsetBasis;
};

}  // namespace

std::uint64_t FieldFingerprint(const Scene& scene, const FieldOptions& options) {
  FingerprintHash h;
  // Each list is preceded by its length, so that bytes cannot shift from one
  // list to the next and collide.
  const Mesh& mesh = scene.GetMesh();
  h.Add(static_cast<std::uint64_t>(mesh.Vertices().size()));
  for (const glm::vec3& v : mesh.Vertices()) {
    h.Add(static_cast<float>(v.x));
    h.Add(static_cast<float>(v.y));
    h.Add(static_cast<float>(v.z));
  }
  h.Add(static_cast<std::uint64_t>(mesh.Triangles().size()));
  for (const glm::uvec3& t : mesh.Triangles()) {
    h.Add(static_cast<std::uint32_t>(t.x));
    h.Add(static_cast<std::uint32_t>(t.y));
    h.Add(static_cast<std::uint32_t>(t.z));
  }

  // Cameras: what the quality metrics use (not their names).
  h.Add(static_cast<std::uint64_t>(scene.Cameras().size()));
  for (const Camera& camera : scene.Cameras()) {
    h.Add(static_cast<std::uint32_t>(camera.model));
    h.Add(camera.position.x);
    h.Add(camera.position.y);
    h.Add(camera.position.z);
    if (camera.model == CameraModel::kPinhole) {
      for (int column = 0; column < 3; ++column) {
        for (int row = 0; row < 3; ++row) h.Add(camera.world_to_camera[column][row]);
      }
      const PinholeIntrinsics& k = camera.intrinsics;
      h.Add(k.fx);
      h.Add(k.fy);
      h.Add(k.cx);
      h.Add(k.cy);
      h.Add(static_cast<std::int32_t>(k.width));
      h.Add(static_cast<std::int32_t>(k.height));
      // Distortion changes which faces project inside the photo. Added only
      // when present, so fingerprints of undistorted scenes are unchanged.
      if (k.distortion.model != DistortionModel::kNone) {
        h.Add(static_cast<std::uint32_t>(k.distortion.model));
        h.Add(k.distortion.k1);
        h.Add(k.distortion.k2);
        h.Add(k.distortion.p1);
        h.Add(k.distortion.p2);
        if (k.distortion.k3 != 0.0) h.Add(k.distortion.k3);
      }
    }
  }

  h.Add(scene.Settings().eye_height_m);

  // The field options that change Φ (not threads: results are the same for
  // any thread count).
  h.Add(static_cast<std::int32_t>(options.view.width));
  h.Add(static_cast<std::int32_t>(options.view.height));
  h.Add(options.view.fov_deg);
  h.Add(static_cast<std::uint32_t>(options.view.fov_axis));
  h.Add(static_cast<std::uint32_t>(options.metric));
  h.Add(options.c_invisible);
  return h.Value();
}

std::uint64_t BoundedModelFingerprint(std::uint64_t field_fingerprint, const Bounds& bounds) {
  FingerprintHash h;
  h.Add(field_fingerprint);
  h.Add(bounds.xmin);
  h.Add(bounds.ymin);
  h.Add(bounds.xmax);
  h.Add(bounds.ymax);
  return h.Value();
}

std::string FingerprintHex(std::uint64_t fingerprint) {
  return StringPrintf("%016" PRIx64, fingerprint);
}

}  // namespace gf
