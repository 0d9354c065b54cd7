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
#include "guidefield/field/field_source.h"
#include "guidefield/raycast/walkable.h"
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

// Least squares of a polynomial of degree `degree` through (t, v), solved
// by Gauss–Jordan on the normal equations in scaled t (|t| ≤ 1). Returns the
// coefficient of t and its standard error from the residuals.
double PolynomialSlope(const std::vector<double>& t, const std::vector<double>& v, int degree, double* noise) {
  const int m = degree + 1;
  const std::size_t n = t.size();
  double scale = 0.0;
  for (double x : t) scale = std::max(scale, std::fabs(x));
  if (!(scale > 0.0)) scale = 1.0;
  // [normal matrix | right-hand side | identity], reduced to [I | coefficients | inverse].
  double a[3][3 + 1 + 3] = {};
  for (std::size_t k = 0; k < n; ++k) {
    const double u = t[k] / scale;
    double pu[5] = {1.0, u, u * u, u * u * u, u * u * u * u};
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) a[i][j] += pu[i + j];
      a[i][m] += pu[i] * v[k];
    }
  }
  for (int i = 0; i < m; ++i) a[i][m + 1 + i] = 1.0;
  const int columns = m + 1 + m;
  for (int i = 0; i < m; ++i) {
    const double pivot = a[i][i];
    for (int j = 0; j < columns; ++j) a[i][j] /= pivot;
    for (int r = 0; r < m; ++r) {
      if (r == i) continue;
      const double f = a[r][i];
      for (int j = 0; j < columns; ++j) a[r][j] -= f * a[i][j];
    }
  }
  double rss = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double u = t[k] / scale;
    double fit = 0.0, power = 1.0;
    for (int i = 0; i < m; ++i, power *= u) fit += a[i][m] * power;
    rss += (v[k] - fit) * (v[k] - fit);
  }
  const double sigma2 = n > static_cast<std::size_t>(m) ? rss / static_cast<double>(n - m) : 0.0;
  if (noise) *noise = std::sqrt(sigma2 * std::max(0.0, a[1][m + 1 + 1])) / scale;
  return a[1][m] / scale;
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

double FitOneSidedSlope(const std::vector<double>& offsets, const std::vector<double>& values, double value0,
                        OneSidedFit fit, double* noise) {
  const int degree = fit == OneSidedFit::kQuadratic ? 2 : 1;
  // One more sample than coefficients, so the residuals say something.
  if (offsets.size() != values.size() || offsets.size() < static_cast<std::size_t>(degree + 1)) {
    throw InputError("one-sided fit: needs at least " + std::to_string(degree + 1) + " samples besides the pose");
  }
  std::vector<double> t{0.0}, v{value0};
  t.insert(t.end(), offsets.begin(), offsets.end());
  v.insert(v.end(), values.begin(), values.end());
  return PolynomialSlope(t, v, degree, noise);
}

bool SlopesDisagree(double forward, double noise_forward, double backward, double noise_backward) {
  const double combined = std::hypot(noise_forward, noise_backward);
  return std::fabs(forward - backward) > 3.0 * combined + 0.05 * std::fmax(std::fabs(forward), std::fabs(backward));
}

PoseGradient ReferenceGradientFor(const ReferencePose& r, const PoseGradient& g) {
  PoseGradient ref = r.gradient;
  for (int axis = 0; axis < 3; ++axis) {
    if (!r.kink[axis]) continue;
    const double forward = GradientComponent(r.gradient_forward, axis);
    const double backward = GradientComponent(r.gradient_backward, axis);
    const double mine = GradientComponent(g, axis);
    GradientComponent(ref, axis) = std::fabs(mine - forward) <= std::fabs(mine - backward) ? forward : backward;
  }
  return ref;
}

double RelativeGradientError(const PoseGradient& g, const PoseGradient& reference) {
  const PoseGradient d{g.d_dx - reference.d_dx, g.d_dy - reference.d_dy, g.d_dtheta - reference.d_dtheta};
  const double norm_ref = PoseMetricNorm(reference);
  return norm_ref > 0.0 ? PoseMetricNorm(d) / norm_ref : PoseMetricNorm(g);
}

double ReferenceError(const ReferencePose& r, const PoseGradient& g) {
  return RelativeGradientError(g, ReferenceGradientFor(r, g));
}

double ReferenceUncertainty(const ReferencePose& r) {
  PoseGradient ref = r.gradient;
  for (int axis = 0; axis < 3; ++axis) {
    if (!r.kink[axis]) continue;
    const double forward = GradientComponent(r.gradient_forward, axis);
    const double backward = GradientComponent(r.gradient_backward, axis);
    GradientComponent(ref, axis) = std::fabs(forward) <= std::fabs(backward) ? forward : backward;
  }
  const double norm_ref = PoseMetricNorm(ref), norm_u = PoseMetricNorm(r.uncertainty);
  if (norm_u == 0.0) return 0.0;
  return norm_ref > 0.0 ? norm_u / norm_ref : INFINITY;
}

ReferenceSet ComputeReference(const FieldEvaluator& field, const ReferenceOptions& options) {
  if (options.one_sided_samples < 3 || options.one_sided_samples > 100 || !(options.one_sided_step_m > 0.0) ||
      !(options.one_sided_step_deg > 0.0)) {
    throw InputError("reference: one-sided fits need 3 to 100 samples and positive steps");
  }
  FieldOptions fine = field.Options();
  fine.view.width = options.width;
  fine.view.height = options.height;
  // The search for poses is serial, so its evaluations use `field`'s
  // threads; the derivatives run in parallel over poses instead (the
  // results are the same for any number of threads, field.h).
  const auto chooser = field.WithOptions(fine);
  const auto chosen = ChooseReferencePoses(*chooser, options);
  fine.threads = 1;
  const auto reference_field = field.WithOptions(fine);
  ReferenceSet set;
  set.fingerprint = FieldFingerprint(field.GetScene(), fine);
  set.width = options.width;
  set.height = options.height;
  set.poses.resize(chosen.size());
  const double ridders_steps[3] = {options.ridders_step_m, options.ridders_step_m, options.ridders_step_deg};
  const double one_sided_steps[3] = {options.one_sided_step_m, options.one_sided_step_m, options.one_sided_step_deg};
  const double axis_scale[3] = {1.0, 1.0, kPoseMetricDegreesPerMetre};
  ProgressReporter progress(options.progress, "reference gradients", chosen.size());
  tbb::parallel_for(std::size_t(0), chosen.size(), [&](std::size_t n) {
    ReferencePose& r = set.poses[n];
    r.pose = chosen[n].first;
    r.pose.theta_deg = WrapDegrees(r.pose.theta_deg);
    r.kind = chosen[n].second;
    FieldEvaluator::Workspace workspace;
    FieldSample sample;
    reference_field->Evaluate(r.pose, workspace, &sample);
    r.phi = sample.phi;
    r.outside_fraction = sample.outside_fraction;
    r.texture = sample.texture;
    const std::size_t c = static_cast<std::size_t>(sample.texture);
    const double phi0 = sample.per_texture[c];
    // Φ_c* of the pose's own texture, wherever the argmin goes.
    auto phi_c = [&](const Pose& p) {
      reference_field->Evaluate(p, workspace, &sample);
      return sample.per_texture[c];
    };
    double error_norm2 = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      double ridders_error = 0.0;
      const double central = RiddersDerivative(
          [&](double h) {
            return (phi_c(ShiftedPose(r.pose, axis, h)) - phi_c(ShiftedPose(r.pose, axis, -h))) / (2.0 * h);
          },
          ridders_steps[axis], options.ridders_levels, &ridders_error);
      GradientComponent(r.gradient, axis) = central;
      error_norm2 += (ridders_error * axis_scale[axis]) * (ridders_error * axis_scale[axis]);
      double slope[2], noise[2];
      for (int side = 0; side < 2; ++side) {
        std::vector<double> offsets, values;
        for (int k = 1; k <= options.one_sided_samples; ++k) {
          const double offset = (side == 0 ? 1.0 : -1.0) * one_sided_steps[axis] * k / options.one_sided_samples;
          offsets.push_back(offset);
          values.push_back(phi_c(ShiftedPose(r.pose, axis, offset)));
        }
        slope[side] = FitOneSidedSlope(offsets, values, phi0, options.one_sided_fit, &noise[side]);
      }
      GradientComponent(r.gradient_forward, axis) = slope[0];
      GradientComponent(r.gradient_backward, axis) = slope[1];
      GradientComponent(r.noise_forward, axis) = noise[0];
      GradientComponent(r.noise_backward, axis) = noise[1];
      r.kink[axis] = SlopesDisagree(slope[0], noise[0], slope[1], noise[1]);
      GradientComponent(r.uncertainty, axis) =
          r.kink[axis] ? std::fmax(noise[0], noise[1])
                       : std::max({ridders_error, std::fabs(central - 0.5 * (slope[0] + slope[1])),
                                    0.5 * std::hypot(noise[0], noise[1])});
    }
    r.error_estimate = std::sqrt(error_norm2);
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
  root["units"] = "x_m, y_m metres; theta_deg degrees; gradient [per m, per m, per degree] of Phi_c for c = texture";
  auto triple = [](const PoseGradient& g) { return nlohmann::ordered_json{g.d_dx, g.d_dy, g.d_dtheta}; };
  nlohmann::ordered_json poses = nlohmann::ordered_json::array();
  for (const ReferencePose& r : reference.poses) {
    nlohmann::ordered_json p;
    p["x_m"] = r.pose.x_m;
    p["y_m"] = r.pose.y_m;
    p["theta_deg"] = r.pose.theta_deg;
    p["kind"] = PoseKindName(r.kind);
    p["phi"] = r.phi;
    p["gradient"] = triple(r.gradient);
    p["error_estimate"] = r.error_estimate;
    p["gradient_forward"] = triple(r.gradient_forward);
    p["gradient_backward"] = triple(r.gradient_backward);
    p["noise_forward"] = triple(r.noise_forward);
    p["noise_backward"] = triple(r.noise_backward);
    p["kink"] = {r.kink[0], r.kink[1], r.kink[2]};
    p["uncertainty"] = triple(r.uncertainty);
    p["outside_fraction"] = r.outside_fraction;
    p["texture"] = r.texture;
    poses.push_back(p);
  }
  root["poses"] = poses;
  WriteFileAtomically(path, root.dump(1) + "\n");
}

namespace {

// [x, y, θ] under `key` of `object`, three finite numbers.
PoseGradient ReadTriple(const nlohmann::json& object, const char* key, const std::string& where) {
  const auto& g = object.at(key);
  if (!g.is_array() || g.size() != 3) throw InputError(where + ": " + key + " must be [dx, dy, dtheta]");
  double v[3];
  for (int i = 0; i < 3; ++i) v[i] = json_util::FiniteValue(g[i], std::string(key) + "[" + std::to_string(i) + "]", where);
  return {v[0], v[1], v[2]};
}

}  // namespace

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
  if (root["poses"].empty()) throw InputError(path + ": 'poses' is empty (a reference needs at least one pose)");
  for (std::size_t n = 0; n < root["poses"].size(); ++n) {
    const auto& p = root["poses"][n];
    const std::string where = path + ": poses[" + std::to_string(n) + "]";
    json_util::RequireOnlyKeys(p,
                               {"x_m", "y_m", "theta_deg", "kind", "phi", "gradient", "error_estimate",
                                "gradient_forward", "gradient_backward", "noise_forward", "noise_backward", "kink",
                                "uncertainty", "outside_fraction", "texture"},
                               where);
    ReferencePose r;
    r.pose = {json_util::FiniteNumber(p, "x_m", where), json_util::FiniteNumber(p, "y_m", where),
              json_util::FiniteNumber(p, "theta_deg", where)};
    if (!(WithinCoordinateLimit(r.pose.x_m) && WithinCoordinateLimit(r.pose.y_m) &&
          WithinCoordinateLimit(r.pose.theta_deg))) {
      throw InputError(where + ": x_m, y_m or theta_deg beyond 1e6 (the coordinate limit)");
    }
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
    r.gradient = ReadTriple(p, "gradient", where);
    r.error_estimate = json_util::FiniteNumberOr(p, "error_estimate", 0.0, where);
    r.gradient_forward = p.contains("gradient_forward") ? ReadTriple(p, "gradient_forward", where) : r.gradient;
    r.gradient_backward = p.contains("gradient_backward") ? ReadTriple(p, "gradient_backward", where) : r.gradient;
    r.noise_forward = p.contains("noise_forward") ? ReadTriple(p, "noise_forward", where) : PoseGradient{};
    r.noise_backward = p.contains("noise_backward") ? ReadTriple(p, "noise_backward", where) : PoseGradient{};
    if (p.contains("kink")) {
      const auto& k = p.at("kink");
      if (!k.is_array() || k.size() != 3 || !k[0].is_boolean() || !k[1].is_boolean() || !k[2].is_boolean()) {
        throw InputError(where + ": kink must be [bool, bool, bool]");
      }
      for (int i = 0; i < 3; ++i) r.kink[i] = k[i].get<bool>();
    }
    if (p.contains("uncertainty")) {
      r.uncertainty = ReadTriple(p, "uncertainty", where);
    } else {
      // Ridders' norm spread evenly: the pose-metric norm of this is error_estimate.
      const double each = r.error_estimate / std::sqrt(3.0);
      r.uncertainty = {each, each, each / kPoseMetricDegreesPerMetre};
    }
    r.outside_fraction = json_util::FiniteNumberOr(p, "outside_fraction", 0.0, where);
    r.texture = json_util::IntegerOr(p, "texture", -1, where);
    set.poses.push_back(r);
  }
  return set;
}

}  // namespace gf
