// Projection into each camera model against hand computation (COLMAP's
// formulas written out by hand for one point), the equirectangular axes, and
// the round trip Project ∘ PixelRay.

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "guidefield/scene/camera.h"
#include "guidefield/scene/view.h"

namespace gf {
namespace {

// A camera at (1, 2, 3) looking along +x: camera x = world −y, camera y
// (down) = world −z, camera z = world +x. The point (3, 1.8, 3.1) is then at
// x_cam = (0.2, −0.1, 2): normalised (0.1, −0.05), r² = 0.0125.
Camera TestPinhole(DistortionModel model) {
  Camera camera;
  camera.model = CameraModel::kPinhole;
  camera.position = {1.0, 2.0, 3.0};
  const glm::dvec3 rows[3] = {{0, -1, 0}, {0, 0, -1}, {1, 0, 0}};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) camera.world_to_camera[c][r] = rows[r][c];
  }
  camera.intrinsics = {100.0, 120.0, 50.0, 40.0, 100, 80, {}};
  camera.intrinsics.distortion.model = model;
  camera.intrinsics.distortion.k1 = model == DistortionModel::kNone ? 0.0 : 0.1;
  camera.intrinsics.distortion.k2 = model == DistortionModel::kRadial || model == DistortionModel::kOpenCv ? 0.05 : 0.0;
  if (model == DistortionModel::kOpenCv) {
    camera.intrinsics.distortion.p1 = 0.01;
    camera.intrinsics.distortion.p2 = -0.02;
  }
  return camera;
}

const glm::dvec3 kPoint{3.0, 1.8, 3.1};

TEST(CameraProjection, PinholeByHand) {
  glm::dvec2 pixel;
  ASSERT_TRUE(TestPinhole(DistortionModel::kNone).Project(kPoint, 100, 80, &pixel));
  EXPECT_NEAR(pixel.x, 100.0 * 0.1 + 50.0, 1e-12);    // 60
  EXPECT_NEAR(pixel.y, 120.0 * -0.05 + 40.0, 1e-12);  // 34
}

TEST(CameraProjection, SimpleRadialByHand) {
  // radial = k r² = 0.1 · 0.0125 = 0.00125.
  glm::dvec2 pixel;
  ASSERT_TRUE(TestPinhole(DistortionModel::kSimpleRadial).Project(kPoint, 100, 80, &pixel));
  EXPECT_NEAR(pixel.x, 100.0 * 0.1 * 1.00125 + 50.0, 1e-12);
  EXPECT_NEAR(pixel.y, 120.0 * -0.05 * 1.00125 + 40.0, 1e-12);
}

TEST(CameraProjection, RadialByHand) {
  // radial = 0.1 · 0.0125 + 0.05 · 0.0125² = 0.0012578125.
  glm::dvec2 pixel;
  ASSERT_TRUE(TestPinhole(DistortionModel::kRadial).Project(kPoint, 100, 80, &pixel));
  EXPECT_NEAR(pixel.x, 60.012578125, 1e-10);
  EXPECT_NEAR(pixel.y, 120.0 * -0.05 * 1.0012578125 + 40.0, 1e-10);
}

TEST(CameraProjection, OpenCvByHand) {
  // x_d = 0.1 + 0.1·0.0012578125 + 2·0.01·(0.1·−0.05) − 0.02·(0.0125 + 2·0.01)
  //     = 0.09937578125
  // y_d = −0.05 − 0.05·0.0012578125 + 2·(−0.02)·(−0.005) + 0.01·(0.0125 + 2·0.0025)
  //     = −0.049687890625
  glm::dvec2 pixel;
  ASSERT_TRUE(TestPinhole(DistortionModel::kOpenCv).Project(kPoint, 100, 80, &pixel));
  EXPECT_NEAR(pixel.x, 100.0 * 0.09937578125 + 50.0, 1e-10);
  EXPECT_NEAR(pixel.y, 120.0 * -0.049687890625 + 40.0, 1e-10);
}

TEST(CameraProjection, ScaledImageScalesPixels) {
  // Half the size: every pixel coordinate (from the image corner) halves.
  glm::dvec2 full, half;
  const Camera camera = TestPinhole(DistortionModel::kSimpleRadial);
  ASSERT_TRUE(camera.Project(kPoint, 100, 80, &full));
  ASSERT_TRUE(camera.Project(kPoint, 50, 40, &half));
  EXPECT_NEAR(half.x, full.x / 2, 1e-12);
  EXPECT_NEAR(half.y, full.y / 2, 1e-12);
}

TEST(CameraProjection, BehindOutsideAndFoldedAreNotInTheImage) {
  glm::dvec2 pixel{-7.0, -7.0};
  const Camera camera = TestPinhole(DistortionModel::kNone);
  EXPECT_FALSE(camera.Project({-1.0, 2.0, 3.0}, 100, 80, &pixel));  // behind
  EXPECT_FALSE(camera.Project({3.0, 0.0, 3.0}, 100, 80, &pixel));   // u = 100·1 + 50: right of the image
  EXPECT_EQ(pixel.x, -7.0);                                          // untouched
  // k1 = −0.5: r(1 − 0.5 r²) turns back at r² = 1/1.5; a point at r = 1.5
  // maps to r_d = 1.5·(1 − 1.125) < 0, "inside" by the polynomial, but folded.
  Camera folded = camera;
  folded.intrinsics.distortion = {DistortionModel::kSimpleRadial, -0.5, 0.0, 0.0, 0.0, 0.0};
  folded.intrinsics.cx = 50.0;
  EXPECT_TRUE(folded.intrinsics.distortion.Monotonic(0.5));
  EXPECT_FALSE(folded.intrinsics.distortion.Monotonic(1.0));
  EXPECT_FALSE(folded.Project({3.0, 2.0 - 3.0, 3.0}, 100, 80, &pixel));  // x_cam = (3, 0, 2), r = 1.5
}

TEST(CameraProjection, ALensThatFoldsAndUnfoldsIsNotOneToOneBeyondTheFold) {
  // k1 = −0.4, k2 = 0.05: f(s) = 1 − 1.2 s + 0.25 s² has roots s ≈ 1.07 and
  // 3.73; the lens folds back between them and turns forward again after,
  // so f(5) = 1.25 > 0 but r² = 5 is past a fold.
  const LensDistortion lens{DistortionModel::kRadial, -0.4, 0.05, 0.0, 0.0, 0.0};
  EXPECT_TRUE(lens.Monotonic(1.0));
  EXPECT_FALSE(lens.Monotonic(2.0));  // between the roots
  EXPECT_FALSE(lens.Monotonic(5.0));  // beyond both: still folded on the way
  EXPECT_GT(1.0 - 1.2 * 5.0 + 0.25 * 25.0, 0.0);  // f(5) itself is positive
}

TEST(CameraProjection, PixelRayInvertsProjection) {
  for (DistortionModel model : {DistortionModel::kNone, DistortionModel::kSimpleRadial, DistortionModel::kRadial,
                                DistortionModel::kOpenCv}) {
    const Camera camera = TestPinhole(model);
    for (const glm::dvec3& point : {kPoint, glm::dvec3(4.0, 0.9, 2.2), glm::dvec3(2.0, 2.4, 3.3)}) {
      glm::dvec2 pixel;
      ASSERT_TRUE(camera.Project(point, 100, 80, &pixel));
      glm::dvec3 ray;
      ASSERT_TRUE(camera.PixelRay(pixel.x, pixel.y, 100, 80, &ray));
      const glm::dvec3 expected = glm::normalize(point - camera.position);
      EXPECT_NEAR(glm::length(ray - expected), 0.0, 1e-9) << static_cast<int>(model);
    }
  }
}

TEST(CameraProjection, EquirectangularAxes) {
  const int w = 360, h = 180;  // one pixel per degree
  const auto pixel = [&](glm::dvec3 d) { return EquirectangularPixel(glm::normalize(d), w, h); };
  EXPECT_NEAR(pixel({1, 0, 0}).x, 180.0, 1e-9);  // +x: the centre column
  EXPECT_NEAR(pixel({1, 0, 0}).y, 90.0, 1e-9);   // the horizon: the middle row
  EXPECT_NEAR(pixel({0, 1, 0}).x, 90.0, 1e-9);   // +y (90° left of +x): a quarter from the left
  EXPECT_NEAR(pixel({0, -1, 0}).x, 270.0, 1e-9); // −y: to the right
  EXPECT_NEAR(pixel({-1, 0, 0}).x, 0.0, 1e-9);   // −x: the seam, column 0 (never W)
  EXPECT_NEAR(pixel({1, 0, 1}).y, 45.0, 1e-9);   // 45° up
  EXPECT_NEAR(pixel({0, 0, -1}).y, 180.0, 1e-9); // straight down: the bottom edge

  Camera omni;
  omni.position = {1.0, 1.0, 1.0};
  glm::dvec2 p;
  ASSERT_TRUE(omni.Project({1.0, 3.0, 1.0}, w, h, &p));  // +y of the camera
  EXPECT_NEAR(p.x, 90.0, 1e-9);
  glm::dvec3 ray;
  ASSERT_TRUE(omni.PixelRay(p.x, p.y, w, h, &ray));
  EXPECT_NEAR(glm::length(ray - glm::dvec3(0, 1, 0)), 0.0, 1e-12);
}

TEST(CameraProjection, PoseCameraRaysAreTheViewFramesRays) {
  ViewSettings view;
  view.width = 32;
  view.height = 24;
  view.fov_deg = 70.0;
  const Pose pose{1.5, 2.5, 30.0};
  const ViewFrame frame = MakeViewFrame(pose, 1.6, view);
  const Camera camera = PoseCamera(pose, 1.6, view);
  const CameraRays rays = MakeCameraRays(camera, view.width, view.height);
  EXPECT_EQ(rays.eye, frame.eye);
  for (int j = 0; j < view.height; ++j) {
    for (int i = 0; i < view.width; ++i) {
      const glm::dvec3 expected = glm::normalize(frame.PixelDirection(i, j));
      const float* d = &rays.directions[3 * (static_cast<std::size_t>(j) * view.width + i)];
      EXPECT_NEAR(glm::length(glm::dvec3(d[0], d[1], d[2]) - expected), 0.0, 1e-6);
    }
  }
}

}  // namespace
}  // namespace gf
