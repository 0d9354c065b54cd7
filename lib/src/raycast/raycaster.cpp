#include "guidefield/raycast/raycaster.h"

#include <cmath>
#include <limits>
#include <string>

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include "guidefield/core/error.h"
#include "internal/check.h"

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

}  // namespace

struct Raycaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

Raycaster::Raycaster(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) {
    throw RuntimeFailure("Embree: cannot create a device (error " +
                         std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(impl_->device, OnEmbreeError, nullptr);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);

  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  const auto& vertices = mesh.Vertices();
  const auto& triangles = mesh.Triangles();
  // Embree reads vertices with 16-byte loads: pad the buffer by one float.
  auto* vertex_buffer = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size() + 1));
  auto* index_buffer = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size()));
  ThrowIfEmbreeFailed("Embree: allocating the mesh buffers");
  GF_CHECK(vertex_buffer != nullptr && index_buffer != nullptr);
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    vertex_buffer[3 * v + 0] = vertices[v].x;
    vertex_buffer[3 * v + 1] = vertices[v].y;
    vertex_buffer[3 * v + 2] = vertices[v].z;
  }
  vertex_buffer[3 * vertices.size() + 0] = 0.0f;
  vertex_buffer[3 * vertices.size() + 1] = 0.0f;
  vertex_buffer[3 * vertices.size() + 2] = 0.0f;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    index_buffer[3 * f + 0] = triangles[f].x;
    index_buffer[3 * f + 1] = triangles[f].y;
    index_buffer[3 * f + 2] = triangles[f].z;
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(impl_->scene, geometry, 0);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(impl_->scene);
  ThrowIfEmbreeFailed("Embree: building the BVH");
}

Raycaster::~Raycaster() = default;

void Raycaster::CastTileRows(const ViewFrame& frame, int first_tile_row, int end_tile_row,
                             std::uint32_t* face_ids, float* depths) const {
  SetTracingFloatMode();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  // rtcIntersect16 needs the packet and its valid mask 64-byte aligned.
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  const int width = frame.width, height = frame.height;
  const float ox = static_cast<float>(frame.eye.x);
  const float oy = static_cast<float>(frame.eye.y);
  const float oz = static_cast<float>(frame.eye.z);
  for (int tile_row = first_tile_row; tile_row < end_tile_row; ++tile_row) {
    const int j0 = tile_row * kTileSize;
    for (int i0 = 0; i0 < width; i0 += kTileSize) {
      for (int lane = 0; lane < 16; ++lane) {
        const int i = i0 + lane % kTileSize, j = j0 + lane / kTileSize;
        const bool inside = i < width && j < height;
        valid[lane] = inside ? -1 : 0;
        const glm::dvec3 d = frame.PixelDirection(inside ? i : 0, inside ? j : 0);
        packet.ray.org_x[lane] = ox;
        packet.ray.org_y[lane] = oy;
        packet.ray.org_z[lane] = oz;
        packet.ray.dir_x[lane] = static_cast<float>(d.x);
        packet.ray.dir_y[lane] = static_cast<float>(d.y);
        packet.ray.dir_z[lane] = static_cast<float>(d.z);
        packet.ray.tnear[lane] = 0.0f;
        packet.ray.tfar[lane] = std::numeric_limits<float>::infinity();
        packet.ray.time[lane] = 0.0f;
        packet.ray.mask[lane] = kRayMask;
        packet.ray.id[lane] = static_cast<unsigned>(lane);
        packet.ray.flags[lane] = 0;
        packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.primID[lane] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, impl_->scene, &context, &packet);
      for (int lane = 0; lane < 16; ++lane) {
        if (!valid[lane]) continue;
        const int i = i0 + lane % kTileSize, j = j0 + lane / kTileSize;
        const std::size_t pixel = static_cast<std::size_t>(j) * width + i;
        const bool hit = packet.hit.geomID[lane] != RTC_INVALID_GEOMETRY_ID;
        face_ids[pixel] = hit ? packet.hit.primID[lane] : kNoHit;
        if (depths) depths[pixel] = hit ? packet.ray.tfar[lane] : std::numeric_limits<float>::infinity();
      }
    }
  }
}

RayHit Raycaster::Intersect(const glm::dvec3& origin, const glm::dvec3& direction, double max_distance) const {
  SetTracingFloatMode();
  const double length = std::sqrt(direction.x * direction.x + direction.y * direction.y +
                                  direction.z * direction.z);
  RayHit result;
  if (!(length > 0.0)) return result;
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
  rtcIntersect1(impl_->scene, &context, &rayhit);
  if (rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    result.face = rayhit.hit.primID;
    result.distance = rayhit.ray.tfar;
  }
  return result;
}

bool Raycaster::Occluded(const glm::dvec3& origin, const glm::dvec3& unit_direction, double max_distance) const {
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
  rtcOccluded1(impl_->scene, &context, &ray);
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
  for (int lane = 0; lane < 16; ++lane) {
    valid[lane] = valid_in[lane] ? -1 : 0;
    packet.org_x[lane] = static_cast<float>(origins[lane].x);
    packet.org_y[lane] = static_cast<float>(origins[lane].y);
    packet.org_z[lane] = static_cast<float>(origins[lane].z);
    packet.dir_x[lane] = static_cast<float>(unit_directions[lane].x);
    packet.dir_y[lane] = static_cast<float>(unit_directions[lane].y);
    packet.dir_z[lane] = static_cast<float>(unit_directions[lane].z);
    packet.tnear[lane] = 0.0f;
    packet.tfar[lane] = valid_in[lane] ? static_cast<float>(max_distances[lane]) : 0.0f;
    packet.time[lane] = 0.0f;
    packet.mask[lane] = kRayMask;
    packet.id[lane] = static_cast<unsigned>(lane);
    packet.flags[lane] = 0;
  }
  rtcOccluded16(valid, impl_->scene, &context, &packet);
  for (int lane = 0; lane < 16; ++lane) {
    occluded[lane] = (valid_in[lane] && packet.tfar[lane] < 0.0f) ? 1 : 0;
  }
}

}  // namespace gf
