// guidefield — Embree ray casting over one mesh.
//
// One Embree device and two committed scenes per mesh over the same vertex
// and index buffers (one copy of the mesh; a BVH each, build quality high):
//  - the occlusion scene, with RTC_SCENE_FLAG_ROBUST so that rays through
//    shared edges do not slip through, answers Intersect, Occluded and
//    Occluded16 (walkability, the face × camera visibility table, studies);
//  - the view scene, without it (unless RaycasterOptions::robust_view_cast),
//    answers CastTileRows / CastView. On the reference scene the flag made
//    the view cast 8–19 % slower, and without it 66 of 138 million
//    primary rays (0.5 per million, about one pixel in a hundred 160 × 120
//    views) passed a shared edge to a farther face or to nothing; a leaked
//    pixel moves Φ by one pixel's share, so the view cast takes the speed.
//    The second BVH costs about 4 MiB and 100–200 ms of build on that scene
//    (docs/performance.md, "The cast itself").
// Queries on a committed scene are thread-safe; every query method here is
// const and may be called from many threads at once. Embree errors become
// gf::RuntimeFailure through rtcSetDeviceErrorFunction.
//
// No query ever hands Embree an invalid ray: Debian's Embree aborts the
// process on one (an origin or direction not finite or beyond ~1.8e18, a NaN
// distance). Inputs are refused long before, at kMaxCoordinateM
// (core/units.h); as a last guard, a ray with a coordinate not finite or
// beyond 1e15 m, or a distance that is NaN or negative, is not cast: it hits
// nothing (kNoHit, +inf) and occludes nothing.
#pragma once

#include <cstdint>
#include <memory>

#include <glm/vec3.hpp>

#include "guidefield/scene/mesh.h"
#include "guidefield/scene/view.h"

namespace gf {

// Face index written for a ray that hits nothing.
inline constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;

struct RayHit {
  std::uint32_t face = kNoHit;  // kNoHit if nothing was hit
  double distance = 0.0;        // along the normalised direction, metres
};

struct RaycasterOptions {
  // Robust traversal for the view cast too. When set, the view cast uses the
  // occlusion scene and no second BVH is built (about a third of the build
  // time and half the BVH memory, 8–19 % slower view casts).
  bool robust_view_cast = false;
};

class Raycaster {
 public:
  // Builds the BVHs. Throws RuntimeFailure if Embree cannot.
  explicit Raycaster(const Mesh& mesh, const RaycasterOptions& options = {});
  ~Raycaster();
  Raycaster(const Raycaster&) = delete;
  Raycaster& operator=(const Raycaster&) = delete;

  // Casts the primary ray of every pixel in tile rows [first_tile_row,
  // end_tile_row) of `frame` (a tile is 4 × 4 pixels, one rtcIntersect16
  // packet with the coherent flag) and writes the first face hit, or kNoHit,
  // to face_ids[j * width + i]. If `depths` is given, also writes the hit's
  // ray parameter along the pixel's unnormalised direction
  // (frame.PixelDirection, whose forward component is 1), which is the hit's
  // depth f·(X − eye) in metres; +inf for a miss. Sets flush-to-zero /
  // denormals-are-zero on the calling thread, as Embree asks.
  void CastTileRows(const ViewFrame& frame, int first_tile_row, int end_tile_row,
                    std::uint32_t* face_ids, float* depths = nullptr) const;
  // All tile rows of the frame, on the calling thread.
  void CastView(const ViewFrame& frame, std::uint32_t* face_ids, float* depths = nullptr) const {
    CastTileRows(frame, 0, TileRows(frame.height), face_ids, depths);
  }
  // Casts the rays of a general view (MakeCameraRays) in tile rows
  // [first_tile_row, end_tile_row), 4 × 4 pixels per packet like
  // CastTileRows; writes the first face hit or kNoHit to face_ids[j·width + i]
  // and, if `distances` is given, the hit distance in metres along the unit
  // direction (+inf for a miss). Pixels without a ray are not cast (kNoHit).
  void CastRays(const CameraRays& rays, int first_tile_row, int end_tile_row, std::uint32_t* face_ids,
                float* distances = nullptr) const;
  // All tile rows of `rays`, on TBB's threads (the result does not depend on
  // how many).
  void CastRaysInParallel(const CameraRays& rays, std::uint32_t* face_ids, float* distances = nullptr) const;
  static constexpr int kTileSize = 4;
  static int TileRows(int height) { return (height + kTileSize - 1) / kTileSize; }

  // First hit along origin + t·direction for t in (0, max_distance]; the
  // direction need not be normalised (distance is reported in metres).
  RayHit Intersect(const glm::dvec3& origin, const glm::dvec3& direction,
                   double max_distance = 1e30) const;

  // True if anything is hit along origin + t·unit_direction, t ∈ (0, max_distance).
  bool Occluded(const glm::dvec3& origin, const glm::dvec3& unit_direction, double max_distance) const;

  // Sixteen occlusion rays as one packet (lanes with valid[i] == 0 are
  // skipped); writes occluded[i] = 1 or 0. Arrays are indexed by lane.
  void Occluded16(const glm::dvec3 origins[16], const glm::dvec3 unit_directions[16],
                  const double max_distances[16], const int valid[16], std::uint8_t occluded[16]) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gf
