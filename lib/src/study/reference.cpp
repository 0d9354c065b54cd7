#include "guidefield/study/reference.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "guidefield/core/random.h"
#include "guidefield/core/units.h"
#include "guidefield/raycast/walkable.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/sources/finite_difference.h"
#include "guidefield/sources/sampling.h"
#include "guidefield/store/fingerprint.h"
#include "internal/files.h"
#include "internal/json_util.h"
#include "internal/progress_reporter.h"

namespace gf {
namespace {

using Random = SeededRandom;

constexpr int kMaxTries = 20000;

// Distance to the nearest geometry along eight horizontal rays, and the
// heading (degrees) of that ray.
double HorizontalClearance(const FieldEvaluator& field, const Pose& pose, double* heading_deg = nullptr) {
  const glm::dvec3 eye(pose.x_m, pose.y_m, field.GetScene().Settings().eye_height_m);
  double nearest = INFINITY;
  for (int k = 0; k < 16; ++k) {
    const double angle = k * 22.5;
    const double rad = angle * kPi / 180.0;
    const RayHit hit = field.GetRaycaster().Intersect(eye, {std::cos(rad), std::sin(rad), 0.0});
    if (hit.face != kNoHit && hit.distance < nearest) {
      nearest = hit.distance;
      if (heading_deg) *heading_deg = angle;
    }
  }
  return nearest;
}

double NearestCameraDistance2d(const Scene& scene, double x, double y) {
  double nearest = INFINITY;
  for (const Camera& c : scene.Cameras()) nearest = std::min(nearest, std::hypot(c.position.x - x, c.position.y - y));
  return nearest;
}

Pose RandomWalkablePose(const FieldEvaluator& field, Random& random) {
  const Scene& scene = field.GetScene();
  const Bounds& b = scene.Settings().bounds;
  for (int attempt = 0; attempt < kMaxTries; ++attempt) {
    const Pose pose{random.Uniform(b.xmin, b.xmax), random.Uniform(b.ymin, b.ymax), random.Uniform(0.0, 360.0)};
    if (IsWalkable(scene, field.GetRaycaster(), pose.x_m, pose.y_m)) return pose;
  }
  throw InputError(scene.Source() + ": found no walkable pose within the bounds");
}

// Depth of the central row's rays at columns either side of the centre: an
// occluder's silhouette shows as a jump of more than 0.5 m.
bool SilhouetteAtCentre(const FieldEvaluator& field, const Pose& pose) {
  const SceneSettings& st = field.GetScene().Settings();
  ViewSettings narrow = st.view;
  const ViewFrame frame = MakeViewFrame(pose, st.eye_height_m, narrow);
  const int j = frame.height / 2, i = frame.width / 2;
  const RayHit left = field.GetRaycaster().Intersect(frame.eye, frame.PixelDirection(i - 2, j));
  const RayHit right = field.GetRaycaster().Intersect(frame.eye, frame.PixelDirection(i + 2, j));
  if (left.face == kNoHit || right.face == kNoHit) return false;
  return std::fabs(left.distance - right.distance) > 0.5;
}

}  // namespace

const char* PoseKindName(PoseKind kind) {
  switch (kind) {
    case PoseKind::kOpen: return "open";
    case PoseKind::kWall: return "wall";
    case PoseKind::kSilhouette: return "silhouette";
    case PoseKind::kCamera: return "camera";
    case PoseKind::kTextureSwitch: return "texture_switch";
    case PoseKind::kOutside: return "outside";
  }
  return "unknown";
}

bool IsHard(PoseKind kind) { return kind != PoseKind::kOpen; }

std::vector<std::pair<Pose, PoseKind>> ChooseReferencePoses(const FieldEvaluator& field,
                                                            const ReferenceOptions& options) {
  const Scene& scene = field.GetScene();
  Random random(options.seed);
  std::vector<std::pair<Pose, PoseKind>> poses;
  // Open floor.
  for (int n = 0, tries = 0; n < options.open_poses && tries < kMaxTries; ++tries) {
    const Pose pose = RandomWalkablePose(field, random);
    if (HorizontalClearance(field, pose) < 0.5 || NearestCameraDistance2d(scene, pose.x_m, pose.y_m) < 0.2) continue;
    poses.emplace_back(pose, PoseKind::kOpen);
    ++n;
  }
  // Next to a wall: alternately facing it and running along it.
  for (int n = 0, tries = 0; n < options.per_hard_kind && tries < kMaxTries; ++tries) {
    Pose pose = RandomWalkablePose(field, random);
    double wall_heading = 0.0;
    const double clearance = HorizontalClearance(field, pose, &wall_heading);
    if (clearance < 0.2 || clearance > 0.3) continue;
    pose.theta_deg = WrapDegrees(wall_heading + (n % 2 ? 90.0 : 0.0));
    poses.emplace_back(pose, PoseKind::kWall);
    ++n;
  }
  // An occluder's silhouette at the centre of the view.
  for (int n = 0, tries = 0; n < options.per_hard_kind && tries < kMaxTries; ++tries) {
    const Pose pose = RandomWalkablePose(field, random);
    if (!SilhouetteAtCentre(field, pose)) continue;
    poses.emplace_back(pose, PoseKind::kSilhouette);
    ++n;
  }
  // On camera centres (every k-th camera, so the set spreads over the scene).
  const auto& cameras = scene.Cameras();
  const std::size_t stride = std::max<std::size_t>(1, cameras.size() / std::max(1, options.per_hard_kind));
  for (std::size_t c = 0, n = 0; c < cameras.size() && n < static_cast<std::size_t>(options.per_hard_kind);
       c += stride) {
    const glm::dvec3 p = cameras[c].position;
    if (!IsWalkable(scene, field.GetRaycaster(), p.x, p.y)) continue;
    poses.emplace_back(Pose{p.x, p.y, random.Uniform(0.0, 360.0)}, PoseKind::kCamera);
    ++n;
  }
  // Where the chosen texture switches: bisect between two poses 0.3 m apart
  // whose argmin differs, to 1 mm.
  for (int n = 0, tries = 0; n < options.per_hard_kind && tries < 200; ++tries) {
    const Pose a = RandomWalkablePose(field, random);
    const double heading = random.Uniform(0.0, 2.0 * kPi);
    Pose b{a.x_m + 0.3 * std::cos(heading), a.y_m + 0.3 * std::sin(heading), a.theta_deg};
    if (!IsWalkable(scene, field.GetRaycaster(), b.x_m, b.y_m)) continue;
    const int texture_a = field.Evaluate(a).texture;
    if (field.Evaluate(b).texture == texture_a) continue;
    Pose lo = a, hi = b;
    while (std::hypot(hi.x_m - lo.x_m, hi.y_m - lo.y_m) > 1e-3) {
      const Pose mid{0.5 * (lo.x_m + hi.x_m), 0.5 * (lo.y_m + hi.y_m), a.theta_deg};
      (field.Evaluate(mid).texture == texture_a ? lo : hi) = mid;
    }
    poses.emplace_back(lo, PoseKind::kTextureSwitch);
    ++n;
  }
  // Where the view starts to see outside the model. In a closed scene no
  // walkable pose does; then the poses stand 0.1 m beyond the model's
  // bounding box, turning from facing the model to facing away, at the
  // heading where the first pixels miss it (the paper's excluded border
  // points, Sect. 4.1).
  const glm::dvec3 lo_box = scene.GetMesh().BoundsMin(), hi_box = scene.GetMesh().BoundsMax();
  const glm::dvec3 centre = 0.5 * (lo_box + hi_box);
  const Pose sides[4] = {{hi_box.x + 0.1, centre.y, 180.0},
                         {centre.x, hi_box.y + 0.1, 270.0},
                         {lo_box.x - 0.1, centre.y, 0.0},
                         {centre.x, lo_box.y - 0.1, 90.0}};
  for (int n = 0; n < std::min(options.per_hard_kind, 4); ++n) {
    const Pose facing = sides[n];
    if (field.Evaluate(facing).outside_fraction > 0.0) continue;
    // Turn left from facing the model (0 outside) to facing away (all outside).
    double inside_deg = 0.0, outside_deg = 180.0;
    auto at = [&](double turn) { return Pose{facing.x_m, facing.y_m, WrapDegrees(facing.theta_deg + turn)}; };
    if (!(field.Evaluate(at(outside_deg)).outside_fraction > 0.0)) continue;
    while (outside_deg - inside_deg > 0.05) {
      const double mid = 0.5 * (inside_deg + outside_deg);
      (field.Evaluate(at(mid)).outside_fraction > 0.0 ? outside_deg : inside_deg) = mid;
    }
    poses.emplace_back(at(outside_deg), PoseKind::kOutside);
  }
  return poses;
}

ReferenceSet ComputeReference(const FieldEvaluator& field, const ReferenceOptions& options) {
  FieldOptions fine = field.Options();
  fine.view.width = options.width;
  fine.view.height = options.height;
  fine.threads = 1;  // parallel over poses instead
  const auto reference_field = field.WithOptions(fine);
  const auto chosen = ChooseReferencePoses(*reference_field, options);
  ReferenceSet set;
  set.fingerprint = FieldFingerprint(field.GetScene(), fine);
  set.width = options.width;
  set.height = options.height;
  set.poses.resize(chosen.size());
  const DirectField direct(*reference_field);
  FdOptions fd;
  fd.scheme = FdScheme::kRidders;
  fd.step_m = options.ridders_step_m;
  fd.step_deg = options.ridders_step_deg;
  fd.ridders_levels = options.ridders_levels;
  const FiniteDifference ridders(direct, fd);
  ProgressReporter progress(options.progress, "reference gradients", chosen.size());
  tbb::parallel_for(std::size_t(0), chosen.size(), [&](std::size_t n) {
    ReferencePose& r = set.poses[n];
    r.pose = chosen[n].first;
    r.pose.theta_deg = WrapDegrees(r.pose.theta_deg);
    r.kind = chosen[n].second;
    const FieldSample sample = reference_field->Evaluate(r.pose);
    r.phi = sample.phi;
    r.outside_fraction = sample.outside_fraction;
    r.texture = sample.texture;
    const FieldGradient g = ridders.Gradient(r.pose);
    r.gradient = g.gradient;
    r.error_estimate = g.error_estimate;
    progress.Advance();
  });
  progress.Finish();
  return set;
}

void SaveReferenceJson(const ReferenceSet& reference, const std::string& path) {
  nlohmann::ordered_json root;
  root["command"] = reference.command;
  root["fingerprint"] = FingerprintHex(reference.fingerprint);
  root["width"] = reference.width;
  root["height"] = reference.height;
  root["units"] = "x_m, y_m metres; theta_deg degrees; gradient [per m, per m, per degree]";
  nlohmann::ordered_json poses = nlohmann::ordered_json::array();
  for (const ReferencePose& r : reference.poses) {
    nlohmann::ordered_json p;
    p["x_m"] = r.pose.x_m;
    p["y_m"] = r.pose.y_m;
    p["theta_deg"] = r.pose.theta_deg;
    p["kind"] = PoseKindName(r.kind);
    p["phi"] = r.phi;
    p["gradient"] = {r.gradient.d_dx, r.gradient.d_dy, r.gradient.d_dtheta};
    p["error_estimate"] = r.error_estimate;
    p["outside_fraction"] = r.outside_fraction;
    p["texture"] = r.texture;
    poses.push_back(p);
  }
  root["poses"] = poses;
  WriteFileAtomically(path, root.dump(1) + "\n");
}

ReferenceSet LoadReferenceJson(const std::string& path) {
  const auto root = json_util::ParseFile(path);
  json_util::RequireOnlyKeys(root, {"command", "fingerprint", "width", "height", "units", "poses"}, path);
  ReferenceSet set;
  set.command = json_util::StringOr(root, "command", "", path);
  const std::string hex = json_util::StringOr(root, "fingerprint", "", path);
  // Exactly 16 digits: strtoull also took a sign, blanks and "0x".
  const auto [end, error] = std::from_chars(hex.data(), hex.data() + hex.size(), set.fingerprint, 16);
  if (hex.size() != 16 || error != std::errc() || end != hex.data() + hex.size()) {
    throw InputError(path + ": fingerprint must be 16 hexadecimal digits");
  }
  set.width = json_util::IntegerOr(root, "width", 0, path);
  set.height = json_util::IntegerOr(root, "height", 0, path);
  if (!root.contains("poses") || !root["poses"].is_array()) throw InputError(path + ": missing 'poses' array");
  for (std::size_t n = 0; n < root["poses"].size(); ++n) {
    const auto& p = root["poses"][n];
    const std::string where = path + ": poses[" + std::to_string(n) + "]";
    json_util::RequireOnlyKeys(
        p, {"x_m", "y_m", "theta_deg", "kind", "phi", "gradient", "error_estimate", "outside_fraction", "texture"},
        where);
    ReferencePose r;
    r.pose = {json_util::FiniteNumber(p, "x_m", where), json_util::FiniteNumber(p, "y_m", where),
              json_util::FiniteNumber(p, "theta_deg", where)};
    const std::string kind = json_util::StringOr(p, "kind", "", where);
    bool known = false;
    for (PoseKind k : {PoseKind::kOpen, PoseKind::kWall, PoseKind::kSilhouette, PoseKind::kCamera,
                       PoseKind::kTextureSwitch, PoseKind::kOutside}) {
      if (kind == PoseKindName(k)) {
        r.kind = k;
        known = true;
      }
    }
    if (!known) throw InputError(where + ": unknown kind '" + kind + "'");
    r.phi = json_util::FiniteNumber(p, "phi", where);
    if (!p.contains("gradient")) throw InputError(where + ": gradient is missing");
    const auto& g = p.at("gradient");
    if (!g.is_array() || g.size() != 3) throw InputError(where + ": gradient must be [dx, dy, dtheta]");
    double gradient[3];
    for (int i = 0; i < 3; ++i) {
      gradient[i] = json_util::FiniteValue(g[i], "gradient[" + std::to_string(i) + "]", where);
    }
    r.gradient = {gradient[0], gradient[1], gradient[2]};
    r.error_estimate = json_util::FiniteNumberOr(p, "error_estimate", 0.0, where);
    r.outside_fraction = json_util::FiniteNumberOr(p, "outside_fraction", 0.0, where);
    r.texture = json_util::IntegerOr(p, "texture", -1, where);
    set.poses.push_back(r);
  }
  return set;
}

}  // namespace gf
