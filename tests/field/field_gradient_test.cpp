// The exact gradient of Φ_c (FieldEvaluator::EvaluateWithGradient) against
// answers known without it: identities of the continuum field, and a scene
// whose Φ_c is computed here in closed form by clipping projected triangles.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "field/view_gradient.h"
#include "guidefield/core/error.h"
#include "guidefield/field/field.h"
#include "guidefield/field/quality.h"
#include "guidefield/raycast/raycaster.h"
#include "scene_fixtures.h"

namespace gf {
namespace {

using test::AddBox;
using test::AddQuad;
using test::Omni;

constexpr double kPi = 3.14159265358979323846;

FieldOptions Options(const Scene& scene, int width, int height, int threads = 1) {
  FieldOptions options = FieldOptions::FromScene(scene);
  options.view.width = width;
  options.view.height = height;
  options.threads = threads;
  return options;
}

// ---- identities ---------------------------------------------------------------

TEST(FieldGradient, NothingVisibleGivesExactlyZero) {
  // φ ≡ C_invisible: the camera stands outside the closed room, behind its
  // inward-facing walls, so it sees no face. Then φ̃ = 0 everywhere and every
  // term vanishes, in a closed room and looking out of an open one.
  const Scene closed = test::MakeBoxRoom(3, {Omni(-5.0, 2.0, 1.6)}, test::SmallViewSettings(64, 48, 70.0));
  const FieldEvaluator field(closed, Options(closed, 64, 48));
  ASSERT_EQ(field.Visibility().VisiblePairCount(), 0u);
  for (const Pose& pose : {Pose{1.0, 1.0, 30.0}, Pose{2.0, 1.5, 200.0}}) {
    const FieldSample s = field.EvaluateWithGradient(pose);
    EXPECT_DOUBLE_EQ(s.phi, 0.25);
    EXPECT_EQ(s.gradient.d_dx, 0.0);
    EXPECT_EQ(s.gradient.d_dy, 0.0);
    EXPECT_EQ(s.gradient.d_dtheta, 0.0);
  }
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  AddQuad(v, t, {3, -2, 0}, {3, 2, 0}, {3, 2, 3}, {3, -2, 3});  // faces +x: its back to the eye at x = 0
  const Scene open(Mesh::FromTriangles(v, t, "wall"), {Omni(-1.0, 0.0, 1.5)}, test::SmallViewSettings(64, 48, 70.0),
                   "open");
  const FieldEvaluator open_field(open, Options(open, 64, 48));
  const FieldSample s = open_field.EvaluateWithGradient({0.0, 0.3, 10.0});
  EXPECT_GT(s.outside_fraction, 0.0);
  EXPECT_LT(s.outside_fraction, 1.0);
  EXPECT_EQ(s.gradient.d_dx, 0.0);
  EXPECT_EQ(s.gradient.d_dy, 0.0);
  EXPECT_EQ(s.gradient.d_dtheta, 0.0);
}

// The geometric terms alone (area, frustum border, silhouettes), per pixel
// unit, for a per-face φ̃ given by the test: the evaluator's own pieces.
struct ViewCast {
  ViewFrame frame;
  std::vector<std::uint32_t> ids;
  std::vector<float> depths;
};

ViewCast Cast(const Scene& scene, const Pose& pose, int width, int height) {
  const Raycaster raycaster(scene.GetMesh());
  ViewCast cast;
  cast.frame = MakeViewFrame(pose, scene.Settings().eye_height_m, Options(scene, width, height).view);
  cast.ids.resize(static_cast<std::size_t>(width) * height);
  cast.depths.resize(cast.ids.size());
  raycaster.CastView(cast.frame, cast.ids.data(), cast.depths.data());
  return cast;
}

std::array<double, 3> GeometricTerms(const Scene& scene, const ViewCast& cast, const std::vector<float>& phi_tilde) {
  const Mesh& mesh = scene.GetMesh();
  std::vector<float> normals, centres;
  for (const glm::dvec3& n : mesh.FaceNormals()) normals.insert(normals.end(), {float(n.x), float(n.y), float(n.z)});
  for (const glm::dvec3& c : mesh.FaceCentres()) centres.insert(centres.end(), {float(c.x), float(c.y), float(c.z)});
  // The faces seen, with their pixel counts (checked against a plain count)
  // and the area term's sums.
  std::vector<std::uint32_t> counts_by_face(mesh.FaceCount(), 0), faces, counts;
  std::vector<std::uint64_t> seen((mesh.FaceCount() + 63) / 64, 0);
  std::vector<detail::FacePixelSums> sums(mesh.FaceCount());
  const std::size_t misses = detail::CountFacePixels(cast.frame, cast.ids.data(), cast.depths.data(),
                                                     counts_by_face.data(), seen.data(), sums.data());
  std::size_t plain_misses = 0;
  std::vector<std::uint32_t> plain(mesh.FaceCount(), 0);
  for (std::uint32_t id : cast.ids) {
    if (id == kNoHit) {
      ++plain_misses;
    } else {
      ++plain[id];
    }
  }
  EXPECT_EQ(misses, plain_misses);
  EXPECT_EQ(counts_by_face, plain);
  for (std::uint32_t k = 0; k < mesh.FaceCount(); ++k) {
    EXPECT_EQ((seen[k >> 6] >> (k & 63)) & 1u, counts_by_face[k] ? 1u : 0u);
    if (counts_by_face[k]) {
      faces.push_back(k);
      counts.push_back(counts_by_face[k]);
    }
  }
  std::vector<detail::FaceTerms> terms(mesh.FaceCount());
  for (std::size_t k = 0; k < terms.size(); ++k) terms[k].phi_tilde = phi_tilde[k];
  detail::PrepareFaceTerms(normals.data(), centres.data(), cast.frame.eye, faces.data(), faces.size(), terms.data());
  detail::ViewGradientInput input;
  input.frame = &cast.frame;
  input.face_ids = cast.ids.data();
  input.depths = cast.depths.data();
  input.face_normals = normals.data();
  input.textures = 1;
  input.terms[0] = terms.data();
  double out[3 * detail::kMaxGradientTextures] = {};
  detail::AddAreaTerm(cast.frame, faces.data(), counts.data(), faces.size(), sums.data(), 1, input.terms, out);
  detail::AccumulateBoundaryTerms(input, 0, cast.frame.height, out);
  const double pixels = static_cast<double>(cast.ids.size());
  return {out[0] / pixels, out[1] / pixels, out[2] / pixels};
}

// For a constant φ̃ = 1 on every face inside a closed room every pixel sees
// a face wherever the eye is, so the integral is constant and its
// derivative is 0.
TEST(FieldGradient, ConstantQualityInAClosedRoomHasZeroGradient) {
  // The room is 4 m; the scale of one term is ~3/distance ≈ 1 per metre, so
  // 0.02 per metre is 2 % of it. The pillar (2.6–3.0 m) is in view.
  const Scene room = test::MakeBoxRoom(4, {Omni(2.0, 2.0, 1.6)}, test::SmallViewSettings(64, 48, 70.0));
  const std::vector<float> ones(room.GetMesh().FaceCount(), 1.0f);
  for (const Pose& pose : {Pose{1.0, 1.0, 45.0}, Pose{1.2, 2.2, 10.0}, Pose{3.5, 1.0, 110.0}}) {
    const ViewCast cast = Cast(room, pose, 320, 240);
    for (std::uint32_t id : cast.ids) ASSERT_NE(id, kNoHit);
    const std::array<double, 3> g = GeometricTerms(room, cast, ones);
    EXPECT_NEAR(g[0], 0.0, 0.02) << "x";
    EXPECT_NEAR(g[1], 0.0, 0.02) << "y";
    // Yaw: the area term Σ 3a and the border flux cancel by the divergence
    // theorem, here exactly up to float rounding of terms of size ~W (1e−6),
    // since both sides are symmetric sums.
    EXPECT_NEAR(g[2], 0.0, 1e-6) << "theta";
  }
}

TEST(FieldGradient, SilhouetteTermIsNeededForTheIdentity) {
  // φ̃ = 1 on the walls only (0 on the pillar): the walls' visible area now
  // changes as the pillar's silhouette sweeps over them, and only the
  // silhouette term carries that change. A real signal, twice the
  // identity's tolerance, which the pillar's own terms cancel.
  const Scene room = test::MakeBoxRoom(4, {Omni(2.0, 2.0, 1.6)}, test::SmallViewSettings(64, 48, 70.0));
  const ViewCast cast = Cast(room, {1.0, 1.0, 45.0}, 320, 240);  // the pillar in the middle of the view
  const std::size_t room_faces = 6 * 4 * 4 * 2;
  std::size_t pillar_pixels = 0;
  for (std::uint32_t id : cast.ids) pillar_pixels += id >= room_faces ? 1 : 0;
  ASSERT_GT(pillar_pixels, 1000u);
  std::vector<float> room_only(room.GetMesh().FaceCount(), 1.0f);
  for (std::size_t k = room_faces; k < room_only.size(); ++k) room_only[k] = 0.0f;
  const std::array<double, 3> walls = GeometricTerms(room, cast, room_only);
  const std::array<double, 3> all = GeometricTerms(room, cast, std::vector<float>(room_only.size(), 1.0f));
  EXPECT_GT(std::hypot(walls[0], walls[1]), 0.04);
  EXPECT_LT(std::hypot(all[0], all[1]), 0.02);
}

// ---- a scene with Φ_c in closed form --------------------------------------------

using Polygon = std::vector<glm::dvec2>;

// Sutherland–Hodgman: `subject` clipped to the half-plane left of edge a→b.
Polygon ClipToHalfPlane(const Polygon& subject, glm::dvec2 a, glm::dvec2 b) {
  Polygon out;
  auto inside = [&](glm::dvec2 p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) >= 0.0; };
  for (std::size_t i = 0; i < subject.size(); ++i) {
    const glm::dvec2 p = subject[i], q = subject[(i + 1) % subject.size()];
    const bool pin = inside(p), qin = inside(q);
    if (pin) out.push_back(p);
    if (pin != qin) {
      const double dp = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
      const double dq = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
      out.push_back(p + (q - p) * (dp / (dp - dq)));
    }
  }
  return out;
}

double SignedArea(const Polygon& p) {
  double area = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const glm::dvec2 a = p[i], b = p[(i + 1) % p.size()];
    area += a.x * b.y - a.y * b.x;
  }
  return 0.5 * area;
}

// Counter-clockwise convex polygon `subject` ∩ convex counter-clockwise `clip`.
Polygon Intersect(Polygon subject, const Polygon& clip) {
  for (std::size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
    subject = ClipToHalfPlane(subject, clip[i], clip[(i + 1) % clip.size()]);
  }
  return subject;
}

Polygon CounterClockwise(Polygon p) {
  if (SignedArea(p) < 0.0) std::reverse(p.begin(), p.end());
  return p;
}

// Φ_c of the continuum (Eq. 3 with the pixel sum replaced by the image
// integral) for a scene of a back wall and an occluder quad wholly in front
// of it and wholly inside its image, all vertices in front of the eye:
//   Φ_c = C + (1/A) Σ_k φ̃_k · visible image area of face k.
double ContinuumPhi(const Scene& scene, const FieldEvaluator& field, int camera, std::size_t occluder_first,
                    const Pose& pose) {
  const ViewFrame frame = MakeViewFrame(pose, scene.Settings().eye_height_m, field.Options().view);
  const Mesh& mesh = scene.GetMesh();
  auto project = [&](glm::dvec3 x) {
    const glm::dvec3 d = x - frame.eye;
    const double depth = glm::dot(frame.forward, d);
    EXPECT_GT(depth, 0.0);
    return glm::dvec2(glm::dot(frame.right, d) / depth, glm::dot(frame.up, d) / depth);
  };
  auto image_of = [&](std::size_t face) {
    const glm::uvec3 tri = mesh.Triangles()[face];
    return CounterClockwise({project(glm::dvec3(mesh.Vertices()[tri.x])), project(glm::dvec3(mesh.Vertices()[tri.y])),
                             project(glm::dvec3(mesh.Vertices()[tri.z]))});
  };
  const double tx = frame.half_extent_x, ty = frame.half_extent_y;
  const Polygon image_rect = {{-tx, -ty}, {tx, -ty}, {tx, ty}, {-tx, ty}};
  // The occluder's image: the convex hull of its quad (two triangles).
  Polygon occluder;
  for (std::size_t k = occluder_first; k < occluder_first + 2; ++k) {
    for (const glm::dvec2& p : image_of(k)) occluder.push_back(p);
  }
  // Hull of 6 points (the quad's 4, twice): gift wrapping.
  Polygon hull;
  {
    std::size_t start = 0;
    for (std::size_t i = 1; i < occluder.size(); ++i) {
      if (occluder[i].x < occluder[start].x) start = i;
    }
    std::size_t current = start;
    do {
      hull.push_back(occluder[current]);
      std::size_t next = (current + 1) % occluder.size();
      for (std::size_t i = 0; i < occluder.size(); ++i) {
        const glm::dvec2 a = occluder[current], b = occluder[next], c = occluder[i];
        const double cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        const bool farther = cross == 0.0 && glm::length(c - a) > glm::length(b - a);
        if (cross < 0.0 || farther) next = i;
      }
      current = next;
    } while (current != start && hull.size() <= occluder.size());
    hull = CounterClockwise(hull);
  }
  const double c_invisible = field.Options().c_invisible;
  double sum = 0.0;
  for (std::size_t k = 0; k < mesh.FaceCount(); ++k) {
    const double phi = FaceQuality(field.Options().metric, mesh.FaceCentres()[k], mesh.FaceNormals()[k],
                                   scene.Cameras()[camera].position, frame.eye,
                                   field.Visibility().Visible(k, camera), c_invisible);
    const Polygon in_view = Intersect(image_of(k), image_rect);
    double area = in_view.size() >= 3 ? std::fabs(SignedArea(in_view)) : 0.0;
    if (k < occluder_first && in_view.size() >= 3) {
      const Polygon hidden = Intersect(in_view, hull);
      if (hidden.size() >= 3) area -= std::fabs(SignedArea(hidden));
    }
    sum += (phi - c_invisible) * area;
  }
  return c_invisible + sum / (4.0 * tx * ty);
}

TEST(FieldGradient, MatchesTheClosedFormOfAWallAndAnOccluder) {
  // A back wall (x = 3, facing the eye, 16 triangles) seen with its edges in
  // view (background above it and at the sides), and a floating panel in
  // front of it whose silhouette moves across the wall as the eye moves. φ
  // varies from face to face (Eq. 2 with one camera), so all four terms —
  // quality, area, frustum border, silhouette — are exercised.
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      const float y0 = -2.0f + i, y1 = y0 + 1.0f, z0 = 0.0f + 1.5f * j, z1 = z0 + 1.5f;
      AddQuad(v, t, {3, y1, z0}, {3, y0, z0}, {3, y0, z1}, {3, y1, z1});  // normal −x
    }
  }
  const std::size_t occluder_first = t.size();
  AddQuad(v, t, {1.5f, 0.3f, 1.2f}, {1.5f, -0.3f, 1.2f}, {1.5f, -0.3f, 1.9f}, {1.5f, 0.3f, 1.9f});
  SceneSettings settings = test::SmallViewSettings(640, 480, 70.0);
  settings.eye_height_m = 1.6;
  const Scene scene(Mesh::FromTriangles(v, t, "wall and panel"), {Omni(-0.5, 1.2, 2.4)}, settings, "closed form");
  const FieldEvaluator field(scene, Options(scene, 640, 480, 2));
  ASSERT_NEAR(scene.GetMesh().FaceNormals()[0].x, -1.0, 1e-9);
  // Poses where no face edge lies within a pixel of the image border: there
  // Φ_c has a kink and the border term takes the edge pixel's face (the
  // θ = 12° twin of the third pose puts the wall's y = −1 edge 0.8 mm
  // inside the right border, and matches only from 2560 pixels on).
  for (const Pose& pose : {Pose{0.0, 0.1, 3.0}, Pose{0.2, -0.3, -8.0}, Pose{-0.3, 0.4, 14.0}}) {
    const FieldSample s = field.EvaluateWithGradient(pose);
    ASSERT_EQ(s.texture, 0);
    // The pixel mean and the continuum agree to the pixel scale.
    EXPECT_NEAR(s.phi, ContinuumPhi(scene, field, 0, occluder_first, pose), 2e-3);
    // Central differences of the closed form (it is smooth here).
    const double h = 1e-4, h_deg = 1e-2;
    auto phi_at = [&](double dx, double dy, double dt) {
      return ContinuumPhi(scene, field, 0, occluder_first, {pose.x_m + dx, pose.y_m + dy, pose.theta_deg + dt});
    };
    const double gx = (phi_at(h, 0, 0) - phi_at(-h, 0, 0)) / (2 * h);
    const double gy = (phi_at(0, h, 0) - phi_at(0, -h, 0)) / (2 * h);
    const double gt = (phi_at(0, 0, h_deg) - phi_at(0, 0, -h_deg)) / (2 * h_deg);
    const double scale = std::hypot(gx, gy, 100.0 * gt);
    ASSERT_GT(scale, 1e-3);
    EXPECT_NEAR(s.gradient.d_dx, gx, 0.02 * scale) << pose.x_m << "," << pose.y_m;
    EXPECT_NEAR(s.gradient.d_dy, gy, 0.02 * scale) << pose.x_m << "," << pose.y_m;
    EXPECT_NEAR(s.gradient.d_dtheta, gt, 0.02 * scale / 100.0) << pose.x_m << "," << pose.y_m;
  }
}

// ---- properties -------------------------------------------------------------------

TEST(FieldGradient, BitIdenticalForAnyThreadCountAndEqualToEvaluate) {
  const Scene room = test::MakeBoxRoom(4, {Omni(1.0, 1.0, 1.6), Omni(3.0, 2.0, 1.6)},
                                       test::SmallViewSettings(64, 48, 70.0));
  const FieldEvaluator one(room, Options(room, 123, 77, 1));
  const auto two = one.WithOptions(Options(room, 123, 77, 2));
  const auto four = one.WithOptions(Options(room, 123, 77, 4));
  for (const Pose& pose : {Pose{1.0, 1.0, 45.0}, Pose{2.5, 1.3, 300.0}}) {
    GradientRequest request;
    request.nearest = true;
    request.texture = 1;
    const FieldSample a = one.EvaluateWithGradient(pose, request);
    for (const FieldEvaluator* other : {two.get(), four.get()}) {
      const FieldSample b = other->EvaluateWithGradient(pose, request);
      EXPECT_EQ(a.gradient.d_dx, b.gradient.d_dx);
      EXPECT_EQ(a.gradient.d_dy, b.gradient.d_dy);
      EXPECT_EQ(a.gradient.d_dtheta, b.gradient.d_dtheta);
      EXPECT_EQ(a.gradient_texture.d_dx, b.gradient_texture.d_dx);
      EXPECT_EQ(a.gradient_nearest.d_dy, b.gradient_nearest.d_dy);
    }
    // The value is Evaluate's, bit for bit; the asked-for textures' gradients
    // are the argmin's when they are the same texture.
    EXPECT_EQ(a.phi, one.Evaluate(pose).phi);
    if (a.texture == 1) {
      EXPECT_EQ(a.gradient.d_dx, a.gradient_texture.d_dx);
    }
    if (a.texture == a.nearest_texture) {
      EXPECT_EQ(a.gradient.d_dy, a.gradient_nearest.d_dy);
    }
  }
  EXPECT_THROW(one.EvaluateWithGradient({1.0, 1.0, 0.0}, GradientRequest{false, 2}), InputError);
}

TEST(FieldGradient, FiniteOnACameraCentreAndAgainstAWall) {
  // On the camera centre (eye height = camera height) every v̂_v equals v̂_c:
  // the cone point of Eq. 1–2; and 1 mm from a wall, where rays graze it.
  const Scene room = test::MakeBoxRoom(4, {Omni(1.0, 1.0, 1.6)}, test::SmallViewSettings(64, 48, 70.0));
  for (Metric metric : {Metric::kProposed, Metric::kUlr}) {
    FieldOptions options = Options(room, 160, 120);
    options.metric = metric;
    const FieldEvaluator field(room, options);
    for (const Pose& pose : {Pose{1.0, 1.0, 10.0}, Pose{0.001, 2.0, 90.0}, Pose{0.001, 2.0, 180.0}}) {
      const FieldSample s = field.EvaluateWithGradient(pose);
      EXPECT_TRUE(std::isfinite(s.gradient.d_dx) && std::isfinite(s.gradient.d_dy) &&
                  std::isfinite(s.gradient.d_dtheta))
          << pose.x_m << "," << pose.y_m << "," << pose.theta_deg;
    }
  }
  // In an empty room the camera sees every face, so on its centre φ = 0 on
  // every face (each seen along the camera's own ray): φ̃ = −C_invisible is
  // constant, the quality term is 0 by the subgradient convention, and the
  // rest is the closed-room identity above (0 within 2 % of its scale).
  // (The eye is at the scene's eye height, 1.5 m: the camera too.)
  const Scene empty = test::MakeBoxRoom(4, {Omni(1.0, 1.0, 1.5)}, test::SmallViewSettings(64, 48, 70.0), false);
  for (Metric metric : {Metric::kProposed, Metric::kUlr}) {
    FieldOptions options = Options(empty, 320, 240);
    options.metric = metric;
    const FieldEvaluator field(empty, options);
    const FieldSample on = field.EvaluateWithGradient({1.0, 1.0, 10.0});
    EXPECT_NEAR(on.phi, 0.0, 1e-5);
    EXPECT_NEAR(on.gradient.d_dx, 0.0, 0.02 * 0.25);
    EXPECT_NEAR(on.gradient.d_dy, 0.0, 0.02 * 0.25);
    EXPECT_NEAR(on.gradient.d_dtheta, 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace gf
