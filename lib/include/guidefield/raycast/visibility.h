// guidefield — which camera sees which face (Sect. 3.3: only the faces a
// camera sees can be textured from its photograph).
//
// Face k is visible from camera c when it faces the camera,
// n·(p_c − c_k) > 0, an occlusion ray from p_c toward the face centre c_k
// with tfar = |c_k − p_c|·(1 − 1e−4) hits nothing, and, for a pinhole
// camera, c_k projects inside its image. Computed once per scene.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "guidefield/raycast/raycaster.h"
#include "guidefield/scene/scene.h"

namespace gf {

class VisibilityTable {
 public:
  // Casts faces × cameras occlusion rays, in packets, on TBB threads. The
  // result does not depend on the thread count.
  VisibilityTable(const Scene& scene, const Raycaster& raycaster);

  bool Visible(std::size_t face, std::size_t camera) const {
    return visible_[face * camera_count_ + camera] != 0;
  }
  std::size_t FaceCount() const { return face_count_; }
  std::size_t CameraCount() const { return camera_count_; }
  // Number of (face, camera) pairs that are visible.
  std::size_t VisiblePairCount() const;

 private:
  std::size_t face_count_, camera_count_;
  std::vector<std::uint8_t> visible_;  // [face][camera]
};

}  // namespace gf
