// The view-dependent texture renderer against known answers: a photographed
// surface re-rendered from the photo's own camera reproduces the photo (to
// interpolation error: the re-projected pixel centre lands on the photo's
// pixel centre, where bilinear interpolation returns the pixel), for a
// pinhole with and without lens distortion and for an equirectangular
// panorama; and a face hidden from the texture's camera (checked by a slab
// test written here, not by the ray caster) is never textured from it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/raycast/raycaster.h"
#include "guidefield/render/photo.h"
#include "guidefield/render/texture_renderer.h"
#include "guidefield/scene/scene.h"
#include "guidefield/scene/view.h"
#include "scene_fixtures.h"

namespace gf {
namespace {

// A pinhole at `position` looking along +x (camera x = world −y, y = −z).
Camera LookingAlongX(glm::dvec3 position, int width, int height, double focal) {
  Camera camera;
  camera.name = "photo";
  camera.model = CameraModel::kPinhole;
  camera.position = position;
  const glm::dvec3 rows[3] = {{0, -1, 0}, {0, 0, -1}, {1, 0, 0}};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) camera.world_to_camera[c][r] = rows[r][c];
  }
  camera.intrinsics = {focal, focal, width / 2.0, height / 2.0, width, height, {}};
  return camera;
}

// A photo with detail in every pixel: neighbouring pixels differ.
RgbImage PatternPhoto(int width, int height) {
  RgbImage image(width, height);
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      image.Set(i, j, Rgb{static_cast<std::uint8_t>((i * 37 + j * 11) % 256), static_cast<std::uint8_t>((j * 53) % 256),
                          static_cast<std::uint8_t>((i * j * 7 + 40) % 256)});
    }
  }
  return image;
}

// A wall at x = 5 facing −x, 20 m × 20 m around the x axis.
Mesh FarWall() {
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  test::AddQuad(v, t, {5, 10, -10}, {5, -10, -10}, {5, -10, 10}, {5, 10, 10});
  return Mesh::FromTriangles(std::move(v), std::move(t), "wall");
}

void ExpectReproducesPhoto(const Scene& scene, const RgbImage& image, double tolerance) {
  const Raycaster raycaster(scene.GetMesh());
  const TextureRenderer renderer(scene, raycaster, {Photo(image)});
  const CameraRays rays = MakeCameraRays(scene.Cameras()[0], image.Width(), image.Height());
  const RenderedView view = renderer.Render(rays, 0);
  ASSERT_EQ(view.width, image.Width());
  double worst = 0.0;
  for (int j = 0; j < image.Height(); ++j) {
    for (int i = 0; i < image.Width(); ++i) {
      const std::size_t p = static_cast<std::size_t>(j) * image.Width() + i;
      ASSERT_EQ(view.state[p], PixelState::kTextured) << i << ", " << j;
      const Rgb expected = image.Get(i, j);
      worst = std::max({worst, std::abs(static_cast<double>(view.rgb[3 * p] - SrgbToLinear(expected.r))),
                        std::abs(static_cast<double>(view.rgb[3 * p + 1] - SrgbToLinear(expected.g))),
                        std::abs(static_cast<double>(view.rgb[3 * p + 2] - SrgbToLinear(expected.b)))});
    }
  }
  EXPECT_LT(worst, tolerance);
  EXPECT_DOUBLE_EQ(view.Coverage(), 1.0);
}

TEST(TextureRenderer, PinholePhotoReRenderedFromItsOwnCameraIsThePhoto) {
  const Scene scene(FarWall(), {LookingAlongX({0, 0, 0}, 64, 48, 50.0)}, test::SmallViewSettings(8, 6, 60), "wall");
  // A neighbouring pixel differs by up to ~0.5 in linear RGB; the pixel
  // centres re-project to within ~1e−5 px, so 1e−3 is interpolation error.
  ExpectReproducesPhoto(scene, PatternPhoto(64, 48), 1e-3);
}

TEST(TextureRenderer, DistortedPinholePhotoToo) {
  for (DistortionModel model : {DistortionModel::kSimpleRadial, DistortionModel::kOpenCv}) {
    Camera camera = LookingAlongX({0, 0, 0}, 64, 48, 50.0);
    camera.intrinsics.distortion = {model, 0.08, model == DistortionModel::kOpenCv ? -0.02 : 0.0,
                                    model == DistortionModel::kOpenCv ? 0.003 : 0.0, 0.0, 0.0};
    const Scene scene(FarWall(), {camera}, test::SmallViewSettings(8, 6, 60), "wall");
    ExpectReproducesPhoto(scene, PatternPhoto(64, 48), 1e-3);
  }
}

TEST(TextureRenderer, EquirectangularPanoramaToo) {
  // Inside a closed room every direction hits a wall that faces the camera.
  const Scene scene = test::MakeBoxRoom(2, {test::Omni(1.7, 2.1, 1.9)}, test::SmallViewSettings(8, 6, 60), false);
  ExpectReproducesPhoto(scene, PatternPhoto(96, 48), 1e-3);
}

// Does the segment from a to b pass through the box [lo, hi]? (Slab test.)
bool SegmentHitsBox(glm::dvec3 a, glm::dvec3 b, glm::dvec3 lo, glm::dvec3 hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k];
    if (std::abs(d) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double near = (lo[k] - a[k]) / d, far = (hi[k] - a[k]) / d;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  return true;
}

TEST(TextureRenderer, AFaceTheTextureCameraDoesNotSeeIsNeverTexturedFromIt) {
  // The texture camera at the origin looks at the far wall past a box; the
  // view, 1.5 m to the side, sees the wall behind the box and the box's +y side.
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  test::AddQuad(v, t, {5, 10, -10}, {5, -10, -10}, {5, -10, 10}, {5, 10, 10});
  const glm::dvec3 lo{2.5, -0.6, -0.6}, hi{3.0, 0.6, 0.6};
  test::AddBox(v, t, glm::vec3(lo), glm::vec3(hi));
  const Camera texture_camera = LookingAlongX({0, 0, 0}, 64, 48, 30.0);
  const Scene scene(Mesh::FromTriangles(std::move(v), std::move(t), "wall and box"), {texture_camera},
                    test::SmallViewSettings(8, 6, 60), "wall and box");
  const Raycaster raycaster(scene.GetMesh());
  const TextureRenderer renderer(scene, raycaster, {Photo(PatternPhoto(64, 48))});
  const Camera view_camera = LookingAlongX({0.5, 1.5, 0.2}, 80, 60, 40.0);
  const CameraRays rays = MakeCameraRays(view_camera, 80, 60);
  std::vector<std::uint32_t> faces(80 * 60);
  std::vector<float> distances(80 * 60);
  raycaster.CastRays(rays, 0, Raycaster::TileRows(60), faces.data(), distances.data());
  RenderedView view;
  renderer.Texture(rays, faces.data(), distances.data(), 0, &view);

  int hidden_wall = 0, seen_wall = 0, box_side = 0;
  const glm::dvec3 margin(0.01);
  for (std::size_t p = 0; p < faces.size(); ++p) {
    ASSERT_NE(faces[p], kNoHit);
    const glm::dvec3 d(rays.directions[3 * p], rays.directions[3 * p + 1], rays.directions[3 * p + 2]);
    const glm::dvec3 point = rays.eye + static_cast<double>(distances[p]) * d;
    if (std::abs(point.x - 5.0) < 1e-3) {  // on the wall
      glm::dvec2 pixel;
      if (!texture_camera.Project(point, 64, 48, &pixel)) continue;
      if (SegmentHitsBox(texture_camera.position, point, lo + margin, hi - margin)) {
        EXPECT_EQ(view.state[p], PixelState::kUnseen) << "hidden wall point textured at pixel " << p;
        ++hidden_wall;
      } else if (!SegmentHitsBox(texture_camera.position, point, lo - margin, hi + margin)) {
        EXPECT_EQ(view.state[p], PixelState::kTextured) << "visible wall point not textured at pixel " << p;
        ++seen_wall;
      }
    } else if (std::abs(point.y - hi.y) < 1e-3) {  // the box's +y side faces away from the texture camera
      EXPECT_EQ(view.state[p], PixelState::kUnseen);
      ++box_side;
    }
  }
  // The view must contain all three cases, or the test proves nothing.
  EXPECT_GT(hidden_wall, 50);
  EXPECT_GT(seen_wall, 50);
  EXPECT_GT(box_side, 20);
}

TEST(TextureRenderer, PhotoOfTheWrongSizeIsRefusedNamingBoth) {
  const Scene scene(FarWall(), {LookingAlongX({0, 0, 0}, 64, 48, 50.0)}, test::SmallViewSettings(8, 6, 60), "wall.json");
  const Raycaster raycaster(scene.GetMesh());
  try {
    TextureRenderer renderer(scene, raycaster, {Photo(PatternPhoto(60, 48))});
    FAIL() << "accepted a 60 x 48 photo for a 64 x 48 camera";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("60 x 48"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("64 x 48"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wall.json"), std::string::npos) << e.what();
  }
}

TEST(Photo, SrgbRoundTripAndBilinearMidpoint) {
  for (int b = 0; b < 256; ++b) EXPECT_EQ(LinearToSrgb(SrgbToLinear(static_cast<std::uint8_t>(b))), b);
  EXPECT_NEAR(SrgbToLinear(255), 1.0f, 0.0f);
  EXPECT_NEAR(SrgbToLinear(188), std::pow((188 / 255.0 + 0.055) / 1.055, 2.4), 1e-7);  // the IEC formula
  RgbImage image(2, 1);
  image.Set(0, 0, Rgb{0, 0, 0});
  image.Set(1, 0, Rgb{255, 255, 255});
  const Photo photo(image);
  EXPECT_NEAR(photo.Sample(1.0, 0.5, false).x, 0.5f, 1e-6);   // half-way between the centres, in linear light
  EXPECT_NEAR(photo.Sample(0.25, 0.5, false).x, 0.0f, 1e-6);  // clamped at the edge
  EXPECT_NEAR(photo.Sample(0.0, 0.5, true).x, 0.5f, 1e-6);    // wraps: between column 1 and column 0
}

}  // namespace
}  // namespace gf
