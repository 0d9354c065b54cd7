// guidefield — which camera sees which face (Sect. 3.3: only the faces a
// camera sees can be textured from its photograph).
//
// Face k is visible from camera c when it faces the camera,
// n·(p_c − c_k) > 0, an occlusion ray from p_c toward the face centre c_k
// with tfar = |c_k − p_c|·(1 − 1e−4) hits nothing, and, for a pinhole
// camera, c_k projects inside its image. Computed once per scene.
//
// Only the visible pairs are stored (for each face, the sorted list of the
// cameras that see it): a large reconstruction's cameras each see a small
// part of it, and faces × cameras bytes would not fit (5 M faces and 500
// photographs: 2.5 GB).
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

  // Whether `camera` sees `face` (a binary search in the face's list).
  bool Visible(std::size_t face, std::size_t camera) const;
  // The cameras that see `face`, in increasing order: VisibleCameraCount(face)
  // entries from VisibleCameras(face).
  const std::uint32_t* VisibleCameras(std::size_t face) const { return cameras_.data() + face_begin_[face]; }
  std::size_t VisibleCameraCount(std::size_t face) const { return face_begin_[face + 1] - face_begin_[face]; }
  std::size_t FaceCount() const { return face_count_; }
  std::size_t CameraCount() const { return camera_count_; }
  // Number of (face, camera) pairs that are visible.
  std::size_t VisiblePairCount() const { return cameras_.size(); }
  // Bytes held by the table.
  std::size_t MemoryBytes() const;

 private:
  std::size_t face_count_, camera_count_;
  std::vector<std::uint64_t> face_begin_;  // face k's cameras are cameras_[face_begin_[k], face_begin_[k + 1])
  std::vector<std::uint32_t> cameras_;
};

}  // namespace gf
