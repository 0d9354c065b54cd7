#include "guidefield/planners/motion.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include <glm/vec3.hpp>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "guidefield/raycast/walkable.h"
#include "internal/stringprintf.h"

namespace gf {

namespace {

constexpr int kMaxSlides = 2;
// Displacements shorter than this are not worth a ray (metres).
constexpr double kTinyM = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

void RequireNonNegativeFinite(double value, const std::string& context, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InputError(context + ": " + name + " must be finite and >= 0, got " + StringPrintf("%g", value));
  }
}

struct Vec2 {
  double x = 0.0, y = 0.0;
};
Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double Length(Vec2 a) { return std::hypot(a.x, a.y); }

// The first obstacle met when the body moves along the unit direction u.
struct Contact {
  double allowed_m = kInf;  // how far the centre may travel (≥ 0), +inf if nothing is hit
  Vec2 normal;              // horizontal unit normal of the face met, facing against u
};

}  // namespace

void MotionOptions::Validate(const std::string& context) const {
  RequireNonNegativeFinite(body_radius_m, context, "body_radius_m");
  RequireNonNegativeFinite(skin_m, context, "skin_m");
}

MotionModel::MotionModel(const Scene& scene, const Raycaster& raycaster, const MotionOptions& options)
    : scene_(scene), raycaster_(raycaster), options_(options) {
  options_.Validate("motion options");
}

namespace {

// Casts the centre ray and the two side rays (offset ±r perpendicular to u)
// from the body centre c at eye height z. Per ray, with hit distance t:
//  * the centre ray allows t − r − skin (the body's front reaches the point);
//  * a side ray allows the travel after which the centre is r + skin from the
//    plane of the face met (exact for a flat wall met at any angle), but never
//    less than t − r − skin and never more than t − skin (where the body's
//    edge reaches the hit point itself).
// The smallest allowance wins; its face gives the slide plane.
Contact FirstContact(const Raycaster& raycaster, const Mesh& mesh, Vec2 c, Vec2 u, double z, double r,
                     double skin) {
  const Vec2 perp{-u.y, u.x};
  const std::array<double, 3> offsets{0.0, r, -r};
  const int ray_count = r > 0.0 ? 3 : 1;
  const auto& normals = mesh.FaceNormals();
  Contact best;
  for (int i = 0; i < ray_count; ++i) {
    const Vec2 origin = c + perp * offsets[i];
    const RayHit hit = raycaster.Intersect(glm::dvec3(origin.x, origin.y, z), glm::dvec3(u.x, u.y, 0.0));
    if (hit.face == kNoHit || !std::isfinite(hit.distance)) continue;
    const double t = hit.distance;

    // Horizontal part of the face normal, turned to face the mover. A face
    // with no horizontal part (or an index the mesh does not know) stops the
    // body head-on.
    Vec2 n{-u.x, -u.y};
    if (hit.face < normals.size()) {
      const glm::dvec3& face_normal = normals[hit.face];
      const Vec2 horizontal{face_normal.x, face_normal.y};
      const double length = Length(horizontal);
      if (length > 1e-9) n = horizontal * (1.0 / length);
      if (Dot(n, u) > 0.0) n = n * -1.0;
    }

    double allowed = t - r - skin;
    if (i > 0) {
      const double cos_incidence = -Dot(u, n);
      double plane = -kInf;
      if (cos_incidence > 1e-9) {
        const Vec2 hit_point = origin + u * t;
        plane = (Dot(c - hit_point, n) - r - skin) / cos_incidence;
      }
      allowed = std::min(std::max(allowed, plane), t - skin);
    }
    if (allowed < best.allowed_m) {
      best.allowed_m = allowed;
      best.normal = n;
    }
  }
  best.allowed_m = std::max(0.0, best.allowed_m);
  return best;
}

// Horizontal directions of the clearance check, evenly spaced.
constexpr int kRadialPackets = 4;
constexpr int kRadialRays = 16 * kRadialPackets;
const std::array<glm::dvec3, kRadialRays>& RadialDirections() {
  static const std::array<glm::dvec3, kRadialRays> directions = [] {
    std::array<glm::dvec3, kRadialRays> table;
    for (int i = 0; i < kRadialRays; ++i) {
      const double a = 2.0 * kPi * i / kRadialRays;
      table[static_cast<std::size_t>(i)] = glm::dvec3(std::cos(a), std::sin(a), 0.0);
    }
    return table;
  }();
  return directions;
}

// True if no surface lies closer than `distance` to c (at height z) along
// any of the radial directions.
bool ClearWithin(const Raycaster& raycaster, Vec2 c, double z, double distance) {
  const auto& directions = RadialDirections();
  glm::dvec3 origins[16];
  double max_distances[16];
  int valid[16];
  for (int lane = 0; lane < 16; ++lane) {
    origins[lane] = glm::dvec3(c.x, c.y, z);
    max_distances[lane] = distance;
    valid[lane] = 1;
  }
  for (int packet = 0; packet < kRadialPackets; ++packet) {
    std::uint8_t occluded[16];
    raycaster.Occluded16(origins, &directions[static_cast<std::size_t>(16 * packet)], max_distances, valid,
                         occluded);
    for (int lane = 0; lane < 16; ++lane) {
      if (occluded[lane]) return false;
    }
  }
  return true;
}

// The nearest surface along the radial directions (+inf if none).
double MeasuredClearance(const Raycaster& raycaster, Vec2 c, double z) {
  double nearest = kInf;
  for (const glm::dvec3& direction : RadialDirections()) {
    const RayHit hit = raycaster.Intersect(glm::dvec3(c.x, c.y, z), direction);
    if (hit.face != kNoHit) nearest = std::min(nearest, hit.distance);
  }
  return nearest;
}

}  // namespace

bool MotionModel::IsWalkable(double x_m, double y_m) const { return gf::IsWalkable(scene_, raycaster_, x_m, y_m); }

double MotionModel::SignedClearance(double x_m, double y_m) const {
  const glm::dvec3 eye(x_m, y_m, scene_.Settings().eye_height_m);
  const auto& normals = scene_.GetMesh().FaceNormals();
  double nearest = kInf;
  int back_faces = 0;
  for (const glm::dvec3& direction : RadialDirections()) {
    const RayHit hit = raycaster_.Intersect(eye, direction);
    if (hit.face == kNoHit) continue;
    nearest = std::min(nearest, hit.distance);
    back_faces += glm::dot(normals[hit.face], direction) > 0.0 ? 1 : 0;
  }
  return 2 * back_faces > kRadialRays ? -nearest : nearest;
}

MotionResult MotionModel::Step(const Pose& from, const Velocity& velocity, double dt_s) const {
  if (!std::isfinite(from.x_m) || !std::isfinite(from.y_m) || !std::isfinite(from.theta_deg)) {
    throw InputError(StringPrintf("motion step: the pose must be finite, got (%g, %g, %g)", from.x_m, from.y_m,
                                  from.theta_deg));
  }
  if (!std::isfinite(velocity.vx_mps) || !std::isfinite(velocity.vy_mps) || !std::isfinite(velocity.omega_dps)) {
    throw InputError(StringPrintf("motion step: the velocity must be finite, got (%g, %g, %g)", velocity.vx_mps,
                                  velocity.vy_mps, velocity.omega_dps));
  }
  RequireNonNegativeFinite(dt_s, "motion step", "dt");

  MotionResult result;
  result.pose = from;
  const double turned = velocity.omega_dps * dt_s;
  if (!std::isfinite(turned)) throw InputError("motion step: omega · dt overflows");
  result.pose.theta_deg = WrapDegrees(from.theta_deg + turned);

  Vec2 segment{velocity.vx_mps * dt_s, velocity.vy_mps * dt_s};
  const double total = Length(segment);
  if (!std::isfinite(total)) throw InputError("motion step: velocity · dt overflows");
  if (!(total > 0.0)) return result;  // no translation: the position is left exactly as it was

  const double r = options_.body_radius_m;
  const double skin = options_.skin_m;
  const double z = scene_.Settings().eye_height_m;
  const Bounds& bounds = scene_.Settings().bounds;
  auto clamp_to_bounds = [&bounds](Vec2 p) {
    return Vec2{std::clamp(p.x, bounds.xmin, bounds.xmax), std::clamp(p.y, bounds.ymin, bounds.ymax)};
  };

  // The path as a polyline: the start, then the end of each segment moved.
  std::array<Vec2, kMaxSlides + 2> path;
  int points = 0;
  Vec2 centre{from.x_m, from.y_m};
  path[points++] = centre;
  for (int pass = 0; pass <= kMaxSlides; ++pass) {
    const double length = Length(segment);
    if (length <= kTinyM) break;
    const Vec2 u = segment * (1.0 / length);
    const Contact contact = FirstContact(raycaster_, scene_.GetMesh(), centre, u, z, r, skin);
    const double moved = std::min(length, contact.allowed_m);
    centre = centre + u * moved;
    path[points++] = centre;
    if (contact.allowed_m >= length) break;  // the whole segment is free
    result.blocked = true;
    // Slide: what is left of the segment, without its part along the normal.
    const Vec2 rest = u * (length - moved);
    segment = rest - contact.normal * Dot(rest, contact.normal);
  }

  // Safety net: the three rays of a sweep can pass on either side of a
  // convex corner. If the body ends closer than its radius to a surface (by
  // kRadialRays horizontal rays; closer than it started, if it started too
  // close), it is moved back along its path to the last position that is
  // clear (bisection).
  if (r > 0.0 && !ClearWithin(raycaster_, centre, z, r)) {
    const Vec2 start = path[0];
    bool measure = false;
    double required = r;
    if (!ClearWithin(raycaster_, start, z, r)) {
      measure = true;
      required = MeasuredClearance(raycaster_, start, z) - 1e-5;
    }
    auto clear = [&](Vec2 p) {
      return measure ? MeasuredClearance(raycaster_, p, z) >= required : ClearWithin(raycaster_, p, z, r);
    };
    if (points >= 2 && !clear(centre)) {
      std::array<double, kMaxSlides + 2> along{};  // path length up to each point
      for (int i = 1; i < points; ++i) along[i] = along[i - 1] + Length(path[i] - path[i - 1]);
      auto at = [&](double s) {
        int i = 1;
        while (i < points - 1 && along[i] < s) ++i;
        const double piece = along[i] - along[i - 1];
        const double f = piece > 0.0 ? std::clamp((s - along[i - 1]) / piece, 0.0, 1.0) : 1.0;
        return std::pair<int, Vec2>(i, path[i - 1] + (path[i] - path[i - 1]) * f);
      };
      double lo = 0.0, hi = along[points - 1];
      for (int iteration = 0; iteration < 40 && hi - lo > 1e-7; ++iteration) {
        const double mid = 0.5 * (lo + hi);
        if (clear(at(mid).second)) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      const auto [piece, point] = at(lo);
      points = piece + 1;
      path[piece] = point;
      centre = point;
      result.blocked = true;
    }
  }

  const Vec2 end = clamp_to_bounds(centre);
  if (end.x != centre.x || end.y != centre.y) result.blocked = true;
  // Length of the path with every point clamped to the bounds (the clamp is a
  // projection onto a box, so this is the length of a path within them).
  double travelled = 0.0;
  Vec2 previous = path[0];
  for (int i = 1; i < points; ++i) {
    const Vec2 current = clamp_to_bounds(path[i]);
    travelled += Length(current - previous);
    previous = current;
  }
  result.pose.x_m = end.x;
  result.pose.y_m = end.y;
  result.travelled_m = travelled;
  return result;
}

}  // namespace gf
