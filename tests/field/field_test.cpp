#include "guidefield/field/field.h"

#include <cmath>
#include <optional>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "test_util.h"
#include <tbb/parallel_for.h>

#include "scene_fixtures.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;
using test::AddBox;
using test::AddQuad;
using test::Omni;

using test::RayTriangle;

// Brute force over every face: the nearest one hit, or −1.
int NearestFace(const Mesh& mesh, const glm::dvec3& o, const glm::dvec3& d, double* distance = nullptr) {
  int best = -1;
  double best_t = INFINITY;
  for (std::size_t k = 0; k < mesh.FaceCount(); ++k) {
    const glm::uvec3 tri = mesh.Triangles()[k];
    const auto t = RayTriangle(o, d, glm::dvec3(mesh.Vertices()[tri.x]), glm::dvec3(mesh.Vertices()[tri.y]),
                               glm::dvec3(mesh.Vertices()[tri.z]));
    if (t && *t < best_t) {
      best_t = *t;
      best = static_cast<int>(k);
    }
  }
  if (distance) *distance = best_t;
  return best;
}

// A scene holding one big triangle in the plane x = 2 facing −x, centroid
// (2, 0, 1.5), and the given cameras; the viewer at (0, 0) looks along +x.
Scene OneWall(std::vector<Camera> cameras, int width, int height, double fov_deg,
              bool with_occluder = false) {
  std::vector<glm::vec3> v = {{2, -30, -30}, {2, 30, -30}, {2, 0, 64.5}};
  std::vector<glm::uvec3> t = {{0, 2, 1}};  // (c − a) × (b − a) points along −x
  if (with_occluder) AddBox(v, t, {0.9f, 0.45f, 1.4f}, {1.1f, 0.65f, 1.6f});
  return Scene(Mesh::FromTriangles(v, t, "one wall"), std::move(cameras),
               test::SmallViewSettings(width, height, fov_deg), "one wall");
}

TEST(FieldByHand, OneWallOneCameraEq1AndEq2) {
  Scene scene = OneWall({Omni(0.0, 2.0, 1.5)}, 4, 3, 10.0);
  ASSERT_NEAR(scene.GetMesh().FaceNormals()[0].x, -1.0, 1e-12);
  ASSERT_NEAR(scene.GetMesh().FaceCentres()[0].z, 1.5, 1e-6);
  FieldOptions options = FieldOptions::FromScene(scene);
  FieldEvaluator proposed(scene, options);
  // Every pixel sees the one face, so Φ is that face's φ (Eq. 3 is a mean).
  const FieldSample s = proposed.Evaluate({0.0, 0.0, 0.0});
  EXPECT_NEAR(s.phi, kPi * kPi / 16, 2e-6);  // (π/4)·(π/4), by hand above
  EXPECT_EQ(s.outside_fraction, 0.0);
  options.metric = Metric::kUlr;
  EXPECT_NEAR(proposed.WithOptions(options)->Evaluate({0.0, 0.0, 0.0}).phi, kPi / 4, 2e-6);
}

TEST(FieldByHand, OccluderMakesTheFaceInvisibleAndTheMinimumPicksTheOtherTexture) {
  // Camera 0 at (0.4, 0.8) looks at the wall centre (2, 0) through a box
  // around (1, 0.55); camera 1 at (0, −1) sees it, at atan(1/2) from the view
  // axis and atan(1/2) from the normal: φ = atan(1/2)² by hand. The 10° view
  // at θ = 0 does not see the box (about 29° off its axis).
  Scene scene = OneWall({Omni(0.4, 0.8, 1.5), Omni(0.0, -1.0, 1.5)}, 4, 3, 10.0, /*with_occluder=*/true);
  FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  EXPECT_FALSE(field.Visibility().Visible(0, 0));
  EXPECT_TRUE(field.Visibility().Visible(0, 1));
  const FieldSample s = field.Evaluate({0.0, 0.0, 0.0});
  ASSERT_EQ(s.per_texture.size(), 2u);
  EXPECT_EQ(s.per_texture[0], 0.25);  // C_invisible on every pixel
  EXPECT_NEAR(s.per_texture[1], std::atan(0.5) * std::atan(0.5), 2e-6);
  EXPECT_EQ(s.texture, 1);
  EXPECT_EQ(s.phi, s.per_texture[1]);
  // Camera 0 is nearer the eye (0.89 m against 1 m): the unguided choice.
  EXPECT_EQ(s.nearest_texture, 0);
  EXPECT_EQ(s.phi_nearest, 0.25);
  // As a ViewJudge (what simulations see): the guided view is texture 1,
  // the unguided view the nearest camera's, C_invisible everywhere.
  const ViewJudge& judge = field;
  const ViewScore best = judge.JudgeView({0.0, 0.0, 0.0}, TextureSelection::kBest);
  EXPECT_EQ(best.texture, 1);
  EXPECT_NEAR(best.phi, std::atan(0.5) * std::atan(0.5), 2e-6);
  EXPECT_EQ(best.phi_min, best.phi);
  const ViewScore nearest = judge.JudgeView({0.0, 0.0, 0.0}, TextureSelection::kNearest);
  EXPECT_EQ(nearest.texture, 0);
  EXPECT_EQ(nearest.phi, 0.25);
  EXPECT_EQ(nearest.phi_min, best.phi);
  // Per pixel: with camera 0's texture every pixel sees the wall the box
  // hides from it (flagged 2, "not seen"); with camera 1's, none is flagged.
  std::vector<std::uint8_t> flags;
  const std::vector<double> hidden = field.PixelQuality({0.0, 0.0, 0.0}, 0, &flags);
  for (std::size_t p = 0; p < flags.size(); ++p) {
    EXPECT_EQ(flags[p], 2) << p;
    EXPECT_EQ(hidden[p], 0.25);
  }
  field.PixelQuality({0.0, 0.0, 0.0}, 1, &flags);
  for (std::uint8_t f : flags) EXPECT_EQ(f, 0);
}

TEST(FieldByHand, ThetaIsPeriodic) {
  Scene scene = test::MakeBoxRoom(4, {Omni(1.0, 1.0, 1.5), Omni(3.0, 1.2, 1.5)}, test::SmallViewSettings(16, 12, 70));
  FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  for (double theta : {0.0, 30.5, 179.0, 359.0}) {
    const double phi = field.Evaluate({1.5, 1.5, theta}).phi;
    EXPECT_EQ(field.Evaluate({1.5, 1.5, theta + 360.0}).phi, phi);
    EXPECT_EQ(field.Evaluate({1.5, 1.5, theta - 720.0}).phi, phi);
  }
}

TEST(FieldByHand, OutsideFractionOfAnOpenScene) {
  // Only a floor: with an even number of rows, the top half looks above the
  // horizon and sees nothing; the bottom half sees the floor.
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  AddQuad(v, t, {-500, -500, 0}, {500, -500, 0}, {500, 500, 0}, {-500, 500, 0});
  Scene scene(Mesh::FromTriangles(v, t), {Omni(0, 0, 1.5)}, test::SmallViewSettings(8, 6, 60), "floor");
  FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  const FieldSample s = field.Evaluate({0.0, 0.0, 45.0});
  EXPECT_EQ(s.outside_fraction, 0.5);
  // The outside half counts C_invisible in the mean (Eq. 3 over all pixels).
  std::vector<std::uint8_t> outside;
  const std::vector<double> pixels = field.PixelQuality({0.0, 0.0, 45.0}, 0, &outside);
  double mean = 0.0;
  for (double p : pixels) mean += p / pixels.size();
  EXPECT_NEAR(s.phi, mean, 1e-6);  // the kernel and Quality() round differently in float
  for (int j = 0; j < 6; ++j) EXPECT_EQ(outside[j * 8], j < 3 ? 1 : 0);
}

// Adds one pixel's φ for every camera to phi[c]: face k (−1: nothing hit)
// seen from `eye`, visibility by brute-force occlusion.
void AddPixelPhi(const Scene& scene, const glm::dvec3& eye, int k, std::vector<double>* phi) {
  const Mesh& mesh = scene.GetMesh();
  const SceneSettings& st = scene.Settings();
  for (std::size_t c = 0; c < phi->size(); ++c) {
    if (k < 0) {
      (*phi)[c] += st.c_invisible;
      continue;
    }
    const glm::dvec3 pc = scene.Cameras()[c].position, ck = mesh.FaceCentres()[k];
    bool visible = glm::dot(mesh.FaceNormals()[k], pc - ck) > 0.0;
    if (visible) {
      double distance = 0.0;
      NearestFace(mesh, pc, glm::normalize(ck - pc), &distance);
      visible = distance >= glm::length(ck - pc) * (1.0 - 1e-4);
    }
    (*phi)[c] += FaceQuality(st.metric, ck, mesh.FaceNormals()[k], pc, eye, visible, st.c_invisible);
  }
}

// Φ_c for every camera by brute force: every pixel's nearest face by
// Möller–Trumbore in double, visibility by brute-force occlusion, φ from the
// double reference. Independent of Embree, the table and the kernel.
std::vector<double> BruteForcePhi(const Scene& scene, const Pose& pose, std::vector<int>* pixel_faces) {
  const Mesh& mesh = scene.GetMesh();
  const SceneSettings& st = scene.Settings();
  const ViewFrame frame = MakeViewFrame(pose, st.eye_height_m, st.view);
  std::vector<double> phi(scene.Cameras().size(), 0.0);
  for (int j = 0; j < st.view.height; ++j) {
    for (int i = 0; i < st.view.width; ++i) {
      const int k = NearestFace(mesh, frame.eye, frame.PixelDirection(i, j));
      pixel_faces->push_back(k);
      AddPixelPhi(scene, frame.eye, k, &phi);
    }
  }
  for (double& p : phi) p /= st.view.width * st.view.height;
  return phi;
}

TEST(FieldBruteForce, MatchesAnIndependentReferenceInABoxRoomWithAPillar) {
  Scene scene = test::MakeBoxRoom(
      5, {Omni(1.0, 1.0, 1.5), Omni(3.4, 1.0, 1.5), Omni(1.0, 3.4, 1.2), Omni(3.4, 3.4, 2.0), Omni(2.0, 2.2, 1.5)},
      test::SmallViewSettings(24, 18, 70));
  FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  for (const Pose pose : {Pose{1.5, 1.5, 45.0}, Pose{2.0, 1.0, 80.0}, Pose{3.5, 2.0, 190.0}, Pose{1.0, 3.0, 300.0}}) {
    std::vector<int> reference_faces;
    const std::vector<double> reference = BruteForcePhi(scene, pose, &reference_faces);
    const FieldSample s = field.Evaluate(pose);
    // Rays through an edge may pick either neighbour in float vs double; the
    // room's neighbouring faces differ little, so allow a pixel's worth.
    for (std::size_t c = 0; c < reference.size(); ++c) {
      EXPECT_NEAR(s.per_texture[c], reference[c], 1.0 / (24 * 18)) << "camera " << c;
    }
    std::size_t best = 0;
    for (std::size_t c = 1; c < reference.size(); ++c) best = reference[c] < reference[best] ? c : best;
    EXPECT_NEAR(s.phi, reference[best], 1.0 / (24 * 18));
  }
}

// A general view (pitched, off-centre principal point, lens distortion, not
// at eye height): Eq. 3 over its rays, against the same brute force run on
// the rays MakeCameraRays gives (the rays themselves are tested in
// projection_test.cpp).
TEST(FieldBruteForce, GeneralCameraViewMatchesTheReference) {
  Scene scene = test::MakeBoxRoom(5, {Omni(1.0, 1.0, 1.5), Omni(3.4, 1.0, 1.5), Omni(2.0, 2.2, 1.5)},
                                  test::SmallViewSettings(24, 18, 70));
  FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  Camera camera;
  camera.model = CameraModel::kPinhole;
  camera.position = {1.2, 1.4, 0.9};
  // Looking along +x, pitched 25° up: rows right, down, forward.
  const double pitch = 25.0 * 3.14159265358979 / 180.0;
  const glm::dvec3 forward(std::cos(pitch), 0.0, std::sin(pitch));
  const glm::dvec3 right(0.0, -1.0, 0.0);
  const glm::dvec3 down = glm::cross(forward, right);
  const glm::dvec3 rows[3] = {right, down, forward};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) camera.world_to_camera[c][r] = rows[r][c];
  }
  camera.intrinsics = {18.0, 20.0, 13.0, 8.0, 24, 18, {}};
  camera.intrinsics.distortion = {DistortionModel::kSimpleRadial, 0.05, 0.0, 0.0, 0.0, 0.0};
  const CameraRays rays = MakeCameraRays(camera, 24, 18);
  const FieldSample s = field.EvaluateRays(rays);
  const Mesh& mesh = scene.GetMesh();
  const SceneSettings& st = scene.Settings();
  std::vector<double> reference(scene.Cameras().size(), 0.0);
  for (std::size_t p = 0; p < 24 * 18; ++p) {
    const glm::dvec3 d(rays.directions[3 * p], rays.directions[3 * p + 1], rays.directions[3 * p + 2]);
    AddPixelPhi(scene, rays.eye, NearestFace(mesh, rays.eye, d), &reference);
  }
  for (std::size_t c = 0; c < reference.size(); ++c) {
    EXPECT_NEAR(s.per_texture[c], reference[c] / (24 * 18), 1.0 / (24 * 18)) << "camera " << c;
  }
  EXPECT_EQ(s.nearest_texture, 0);  // (1.0, 1.0, 1.5) is nearest (1.2, 1.4, 0.9)

  // And the visitor's own view as a general camera is the ordinary Φ.
  const Pose pose{1.5, 1.5, 45.0};
  const FieldSample ordinary = field.Evaluate(pose);
  const FieldSample general =
      field.EvaluateRays(MakeCameraRays(PoseCamera(pose, st.eye_height_m, st.view), st.view.width, st.view.height));
  for (std::size_t c = 0; c < reference.size(); ++c) {
    EXPECT_NEAR(general.per_texture[c], ordinary.per_texture[c], 1.0 / (24 * 18));
  }
}

TEST(FieldThreads, BitForBitTheSameOnOneAndTwoThreads) {
  Scene scene = test::MakeBoxRoom(12, {Omni(1.0, 1.0, 1.5), Omni(3.4, 1.0, 1.5), Omni(1.0, 3.4, 1.2)},
                                  test::SmallViewSettings(64, 48, 70));
  FieldOptions one = FieldOptions::FromScene(scene);
  one.threads = 1;
  FieldOptions two = one;
  two.threads = 2;
  FieldEvaluator field_one(scene, one);
  auto field_two = field_one.WithOptions(two);
  std::vector<Pose> poses;
  for (int n = 0; n < 40; ++n) poses.push_back({0.5 + 0.07 * n, 0.6 + 0.05 * n, 9.0 * n});
  // Also many poses at once from TBB's pool, with nested parallel casting.
  std::vector<FieldSample> parallel(poses.size());
  tbb::parallel_for(std::size_t(0), poses.size(), [&](std::size_t n) { parallel[n] = field_two->Evaluate(poses[n]); });
  for (std::size_t n = 0; n < poses.size(); ++n) {
    const FieldSample a = field_one.Evaluate(poses[n]);
    const FieldSample b = field_two->Evaluate(poses[n]);
    EXPECT_EQ(a.per_texture, b.per_texture);
    EXPECT_EQ(a.per_texture, parallel[n].per_texture);
    EXPECT_EQ(a.outside_fraction, b.outside_fraction);
  }
}

TEST(FieldResult, NeverNaNAndWithinTheMetricRange) {
  Scene scene = test::MakeBoxRoom(6, {Omni(1.0, 1.0, 1.5), Omni(2.0, 2.0, 1.5)}, test::SmallViewSettings(32, 24, 90));
  FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  // Including the poses exactly on a camera (the cusp of Eq. 1–2).
  for (const Pose pose : {Pose{1.0, 1.0, 0.0}, Pose{2.0, 2.0, 123.0}, Pose{0.0, 0.0, 45.0}}) {
    const FieldSample s = field.Evaluate(pose);
    for (double p : s.per_texture) {
      EXPECT_TRUE(std::isfinite(p));
      EXPECT_GE(p, 0.0);
      EXPECT_LE(p, kPi * kPi / 2 + 1e-6);  // acos ≤ π, acos(−n·v̂_c) < π/2 when visible
    }
  }
}

}  // namespace
}  // namespace gf
