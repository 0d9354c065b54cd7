#include "guidefield/raycast/raycaster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include "guidefield/core/error.h"

namespace gf {
namespace {

// Embree reports errors through a callback; turn the first one of a call into
// an exception thrown by the caller (the callback itself must not throw
// through Embree's C frames).
thread_local std::string t_embree_error;

void OnEmbreeError(void* /*user*/, RTCError code, const char* message) {
  t_embree_error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                   (message ? message : "(no message)");
}

void ThrowIfEmbreeFailed(const char* what) {
  if (!t_embree_error.empty()) {
    const std::string message = std::string(what) + ": " + t_embree_error;
    t_embree_error.clear();
    throw RuntimeFailure(message);
  }
}

// Embree asks for these on every thread that traces (faster, and the
// traversal assumes denormals are flushed).
void SetTracingFloatMode() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

// Debian builds Embree with ray masks enabled: a ray must carry a mask that
// shares a bit with the geometry's (default 0xFFFFFFFF).
constexpr unsigned kRayMask = 0xFFFFFFFFu;

// An intersect context for a view's primary rays: neighbouring lanes travel
// together (Embree's coherent mode).
RTCIntersectContext CoherentContext() {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  return context;
}

// The fields of a packet's rays that stay the same for every tile of a view
// (Embree writes only tfar and the hit): one origin, no near clip.
void SetPacketOrigin(RTCRayHit16& packet, const glm::dvec3& eye) {
  const float ox = static_cast<float>(eye.x);
  const float oy = static_cast<float>(eye.y);
  const float oz = static_cast<float>(eye.z);
  for (int lane = 0; lane < 16; ++lane) {
    packet.ray.org_x[lane] = ox;
    packet.ray.org_y[lane] = oy;
    packet.ray.org_z[lane] = oz;
    packet.ray.tnear[lane] = 0.0f;
    packet.ray.time[lane] = 0.0f;
    packet.ray.mask[lane] = kRayMask;
    packet.ray.id[lane] = static_cast<unsigned>(lane);
    packet.ray.flags[lane] = 0;
  }
}

}  // namespace

struct Raycaster::Impl {
  RTCDevice device = nullptr;
  RTCScene occlusion_scene = nullptr;  // robust: Intersect, Occluded, Occluded16
  RTCScene view_scene = nullptr;       // CastTileRows; may be occlusion_scene
  ~Impl() {
    if (view_scene && view_scene != occlusion_scene) rtcReleaseScene(view_scene);
    if (occlusion_scene) rtcReleaseScene(occlusion_scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

// The last guard before Embree (see the header): far inside Embree's own
// limit, far beyond any geometry guidefield accepts.
constexpr double kRayGuard = 1e15;
bool Castable(double v) { return v >= -kRayGuard && v <= kRayGuard; }
bool Castable(const glm::dvec3& v) { return Castable(v.x) && Castable(v.y) && Castable(v.z); }
bool CastableFrame(const ViewFrame& frame) {
  return Castable(frame.eye) && Castable(frame.forward) && Castable(frame.right) && Castable(frame.up) &&
         Castable(frame.half_extent_x) && Castable(frame.half_extent_y);
}

// One committed scene of one triangle geometry over the shared buffers.
RTCScene NewTriangleScene(RTCDevice device, RTCBuffer vertices, std::size_t vertex_count, RTCBuffer indices,
                          std::size_t triangle_count, RTCSceneFlags flags) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(scene, flags);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcSetGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices, 0, 3 * sizeof(float),
                       vertex_count);
  rtcSetGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, indices, 0, 3 * sizeof(unsigned),
                       triangle_count);
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, 0);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  return scene;
}

}  // namespace

Raycaster::Raycaster(const Mesh& mesh, const RaycasterOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) {
    throw RuntimeFailure("Embree: cannot create a device (error " +
                         std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(impl_->device, OnEmbreeError, nullptr);

  // One copy of the mesh in Embree buffers, shared by both scenes' geometries
  // (each holds a reference; the BVHs are per scene).
  const auto& vertices = mesh.Vertices();
  const auto& triangles = mesh.Triangles();
  // Embree reads vertices with 16-byte loads: pad the buffer by one float.
  RTCBuffer vertex_buffer = rtcNewBuffer(impl_->device, 3 * sizeof(float) * vertices.size() + sizeof(float));
  RTCBuffer index_buffer = rtcNewBuffer(impl_->device, 3 * sizeof(unsigned) * std::max<std::size_t>(triangles.size(), 1));
  if (!vertex_buffer || !index_buffer) {
    if (vertex_buffer) rtcReleaseBuffer(vertex_buffer);
    if (index_buffer) rtcReleaseBuffer(index_buffer);
    ThrowIfEmbreeFailed("Embree: allocating the mesh buffers");
    throw RuntimeFailure("Embree: allocating the mesh buffers failed");
  }
  auto* v = static_cast<float*>(rtcGetBufferData(vertex_buffer));
  auto* f = static_cast<unsigned*>(rtcGetBufferData(index_buffer));
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    v[3 * k + 0] = vertices[k].x;
    v[3 * k + 1] = vertices[k].y;
    v[3 * k + 2] = vertices[k].z;
  }
  v[3 * vertices.size()] = 0.0f;
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    f[3 * k + 0] = triangles[k].x;
    f[3 * k + 1] = triangles[k].y;
    f[3 * k + 2] = triangles[k].z;
  }
  impl_->occlusion_scene = NewTriangleScene(impl_->device, vertex_buffer, vertices.size(), index_buffer,
                                            triangles.size(), RTC_SCENE_FLAG_ROBUST);
  impl_->view_scene = options.robust_view_cast
                          ? impl_->occlusion_scene
                          : NewTriangleScene(impl_->device, vertex_buffer, vertices.size(), index_buffer,
                                             triangles.size(), RTC_SCENE_FLAG_NONE);
  rtcReleaseBuffer(vertex_buffer);
  rtcReleaseBuffer(index_buffer);
  ThrowIfEmbreeFailed("Embree: building the BVH");
}

Raycaster::~Raycaster() = default;

void Raycaster::CastTileRows(const ViewFrame& frame, int first_tile_row, int end_tile_row,
                             std::uint32_t* face_ids, float* depths) const {
  static_assert(kTileSize == 4, "the packet is 4 × 4 rays");
  static_assert(kNoHit == RTC_INVALID_GEOMETRY_ID, "a lane Embree does not hit keeps primID = kNoHit");
  const int width = frame.width, height = frame.height;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (!CastableFrame(frame)) {
    const std::size_t first = static_cast<std::size_t>(std::min(first_tile_row * kTileSize, height)) * width;
    const std::size_t end = static_cast<std::size_t>(std::min(end_tile_row * kTileSize, height)) * width;
    std::fill(face_ids + first, face_ids + end, kNoHit);
    if (depths) std::fill(depths + first, depths + end, kInf);
    return;
  }
  SetTracingFloatMode();
  RTCIntersectContext context = CoherentContext();
  // rtcIntersect16 needs the packet and its valid mask 64-byte aligned.
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  // Embree writes only ray.tfar and the hit fields, and only for lanes that
  // hit something: the rest of the ray is set once for all tiles.
  SetPacketOrigin(packet, frame.eye);
  // The pixel direction forward + a_i·right + b_j·up of ViewFrame::PixelDirection,
  // evaluated in the same order in double (so the same floats as calling it
  // per pixel): the column terms forward + a_i·right once per call, the row
  // terms b_j·up once per tile row; a lane adds the two and rounds to float.
  thread_local std::vector<double> t_columns;  // x, y, z of column i at 3i
  t_columns.resize(3 * static_cast<std::size_t>(width + kTileSize));
  double* const columns = t_columns.data();
  for (int i = 0; i < width + kTileSize; ++i) {
    const int ic = std::min(i, width - 1);  // lanes past the edge repeat the last column (not cast)
    const double a = ((ic + 0.5) / width * 2.0 - 1.0) * frame.half_extent_x;
    const glm::dvec3 column = frame.forward + a * frame.right;
    columns[3 * i + 0] = column.x;
    columns[3 * i + 1] = column.y;
    columns[3 * i + 2] = column.z;
  }
  alignas(64) static constexpr int kAllValid[16] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                                    -1, -1, -1, -1, -1, -1, -1, -1};
  for (int tile_row = first_tile_row; tile_row < end_tile_row; ++tile_row) {
    const int j0 = tile_row * kTileSize;
    const int rows = std::min(kTileSize, height - j0);
    double row_x[kTileSize], row_y[kTileSize], row_z[kTileSize];
    for (int r = 0; r < kTileSize; ++r) {
      const int j = std::min(j0 + r, height - 1);
      const double b = (1.0 - (j + 0.5) / height * 2.0) * frame.half_extent_y;
      const glm::dvec3 row = b * frame.up;
      row_x[r] = row.x, row_y[r] = row.y, row_z[r] = row.z;
    }
    for (int i0 = 0; i0 < width; i0 += kTileSize) {
      const int tile_columns = std::min(kTileSize, width - i0);
      const double* const column = columns + 3 * i0;
      for (int r = 0; r < kTileSize; ++r) {
        for (int c = 0; c < kTileSize; ++c) {
          const int lane = r * kTileSize + c;
          packet.ray.dir_x[lane] = static_cast<float>(column[3 * c + 0] + row_x[r]);
          packet.ray.dir_y[lane] = static_cast<float>(column[3 * c + 1] + row_y[r]);
          packet.ray.dir_z[lane] = static_cast<float>(column[3 * c + 2] + row_z[r]);
          packet.ray.tfar[lane] = kInf;
          packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
          packet.hit.primID[lane] = RTC_INVALID_GEOMETRY_ID;
        }
      }
      const bool full = rows == kTileSize && tile_columns == kTileSize;
      if (!full) {
        for (int lane = 0; lane < 16; ++lane) {
          valid[lane] = (lane / kTileSize < rows && lane % kTileSize < tile_columns) ? -1 : 0;
        }
      }
      rtcIntersect16(full ? kAllValid : valid, impl_->view_scene, &context, &packet);
      // A miss leaves primID = kNoHit and tfar = +inf: copy the rows as they are.
      std::uint32_t* const ids_out = face_ids + static_cast<std::size_t>(j0) * width + i0;
      if (full) {
        for (int r = 0; r < kTileSize; ++r) {
          std::memcpy(ids_out + r * width, &packet.hit.primID[r * kTileSize], kTileSize * sizeof(std::uint32_t));
        }
      } else {
        for (int r = 0; r < rows; ++r) {
          std::memcpy(ids_out + r * width, &packet.hit.primID[r * kTileSize], tile_columns * sizeof(std::uint32_t));
        }
      }
      if (depths) {
        float* const depths_out = depths + static_cast<std::size_t>(j0) * width + i0;
        for (int r = 0; r < rows; ++r) {
          std::memcpy(depths_out + r * width, &packet.ray.tfar[r * kTileSize], tile_columns * sizeof(float));
        }
      }
    }
  }
}

void Raycaster::CastRays(const CameraRays& rays, int first_tile_row, int end_tile_row, std::uint32_t* face_ids,
                         float* distances) const {
  SetTracingFloatMode();
  RTCIntersectContext context = CoherentContext();
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const int width = rays.width, height = rays.height;
  const bool eye_castable = Castable(rays.eye);
  SetPacketOrigin(packet, eye_castable ? rays.eye : glm::dvec3(0.0));
  for (int tile_row = first_tile_row; tile_row < end_tile_row; ++tile_row) {
    const int j0 = tile_row * kTileSize;
    for (int i0 = 0; i0 < width; i0 += kTileSize) {
      bool any = false;
      for (int lane = 0; lane < 16; ++lane) {
        const int i = i0 + lane % kTileSize, j = j0 + lane / kTileSize;
        const bool inside = i < width && j < height;
        const float* d = inside ? &rays.directions[3 * (static_cast<std::size_t>(j) * width + i)] : nullptr;
        const bool has_ray = eye_castable && inside && (d[0] != 0.0f || d[1] != 0.0f || d[2] != 0.0f) &&
                             Castable(glm::dvec3(d[0], d[1], d[2]));
        valid[lane] = has_ray ? -1 : 0;
        any = any || has_ray;
        packet.ray.dir_x[lane] = has_ray ? d[0] : 1.0f;
        packet.ray.dir_y[lane] = has_ray ? d[1] : 0.0f;
        packet.ray.dir_z[lane] = has_ray ? d[2] : 0.0f;
        packet.ray.tfar[lane] = kInf;
        packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.primID[lane] = RTC_INVALID_GEOMETRY_ID;
      }
      if (any) rtcIntersect16(valid, impl_->view_scene, &context, &packet);
      for (int lane = 0; lane < 16; ++lane) {
        const int i = i0 + lane % kTileSize, j = j0 + lane / kTileSize;
        if (i >= width || j >= height) continue;
        const std::size_t p = static_cast<std::size_t>(j) * width + i;
        const bool hit = valid[lane] && packet.hit.geomID[lane] != RTC_INVALID_GEOMETRY_ID;
        face_ids[p] = hit ? packet.hit.primID[lane] : kNoHit;
        if (distances) distances[p] = hit ? packet.ray.tfar[lane] : kInf;
      }
    }
  }
}

void Raycaster::CastRaysInParallel(const CameraRays& rays, std::uint32_t* face_ids, float* distances) const {
  tbb::parallel_for(tbb::blocked_range<int>(0, TileRows(rays.height)), [&](const tbb::blocked_range<int>& r) {
    CastRays(rays, r.begin(), r.end(), face_ids, distances);
  });
}

RayHit Raycaster::Intersect(const glm::dvec3& origin, const glm::dvec3& direction, double max_distance) const {
  SetTracingFloatMode();
  const double length = std::sqrt(direction.x * direction.x + direction.y * direction.y +
                                  direction.z * direction.z);
  RayHit result;
  if (!(length > 0.0) || !Castable(origin) || !Castable(direction) || !(max_distance >= 0.0)) return result;
  const glm::dvec3 unit = direction / length;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  rayhit.ray.org_x = static_cast<float>(origin.x);
  rayhit.ray.org_y = static_cast<float>(origin.y);
  rayhit.ray.org_z = static_cast<float>(origin.z);
  rayhit.ray.dir_x = static_cast<float>(unit.x);
  rayhit.ray.dir_y = static_cast<float>(unit.y);
  rayhit.ray.dir_z = static_cast<float>(unit.z);
  rayhit.ray.tnear = 0.0f;
  rayhit.ray.tfar = static_cast<float>(std::min(max_distance, 1e30));
  rayhit.ray.time = 0.0f;
  rayhit.ray.mask = kRayMask;
  rayhit.ray.id = 0;
  rayhit.ray.flags = 0;
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->occlusion_scene, &context, &rayhit);
  if (rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    result.face = rayhit.hit.primID;
    result.distance = rayhit.ray.tfar;
  }
  return result;
}

bool Raycaster::Occluded(const glm::dvec3& origin, const glm::dvec3& unit_direction, double max_distance) const {
  if (!Castable(origin) || !Castable(unit_direction) || !(max_distance >= 0.0)) return false;
  SetTracingFloatMode();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = static_cast<float>(origin.x);
  ray.org_y = static_cast<float>(origin.y);
  ray.org_z = static_cast<float>(origin.z);
  ray.dir_x = static_cast<float>(unit_direction.x);
  ray.dir_y = static_cast<float>(unit_direction.y);
  ray.dir_z = static_cast<float>(unit_direction.z);
  ray.tnear = 0.0f;
  ray.tfar = static_cast<float>(max_distance);
  ray.time = 0.0f;
  ray.mask = kRayMask;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(impl_->occlusion_scene, &context, &ray);
  // Embree marks an occluded ray by setting tfar to −inf.
  return ray.tfar < 0.0f;
}

void Raycaster::Occluded16(const glm::dvec3 origins[16], const glm::dvec3 unit_directions[16],
                           const double max_distances[16], const int valid_in[16],
                           std::uint8_t occluded[16]) const {
  SetTracingFloatMode();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) RTCRay16 packet;
  alignas(64) int valid[16];
  int castable[16];
  for (int lane = 0; lane < 16; ++lane) {
    castable[lane] = valid_in[lane] && Castable(origins[lane]) && Castable(unit_directions[lane]) &&
                     max_distances[lane] >= 0.0;
    valid[lane] = castable[lane] ? -1 : 0;
    // Lanes not cast carry a harmless ray all the same.
    const glm::dvec3 origin = castable[lane] ? origins[lane] : glm::dvec3(0.0);
    const glm::dvec3 direction = castable[lane] ? unit_directions[lane] : glm::dvec3(1.0, 0.0, 0.0);
    packet.org_x[lane] = static_cast<float>(origin.x);
    packet.org_y[lane] = static_cast<float>(origin.y);
    packet.org_z[lane] = static_cast<float>(origin.z);
    packet.dir_x[lane] = static_cast<float>(direction.x);
    packet.dir_y[lane] = static_cast<float>(direction.y);
    packet.dir_z[lane] = static_cast<float>(direction.z);
    packet.tnear[lane] = 0.0f;
    packet.tfar[lane] = castable[lane] ? static_cast<float>(max_distances[lane]) : 0.0f;
    packet.time[lane] = 0.0f;
    packet.mask[lane] = kRayMask;
    packet.id[lane] = static_cast<unsigned>(lane);
    packet.flags[lane] = 0;
  }
  rtcOccluded16(valid, impl_->occlusion_scene, &context, &packet);
  for (int lane = 0; lane < 16; ++lane) {
    occluded[lane] = (castable[lane] && packet.tfar[lane] < 0.0f) ? 1 : 0;
  }
}

}  // namespace gf
