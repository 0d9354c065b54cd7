#include "guidefield/store/fingerprint.h"

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_fixtures.h"

namespace gf {
namespace {

using test::Omni;

Camera Pinhole(double x, double y, double z) {
  Camera camera;
  camera.name = "pinhole";
  camera.position = {x, y, z};
  camera.model = CameraModel::kPinhole;
  camera.world_to_camera = glm::dmat3(1.0);
  camera.intrinsics = PinholeIntrinsics{100.0, 100.0, 50.0, 40.0, 100, 80, {}};
  return camera;
}

// What a scene is built from, so that a test can change one thing and rebuild.
struct Parts {
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  std::vector<Camera> cameras;
  SceneSettings settings;
  std::string source = "parts";

  Parts() {
    const Scene room = test::MakeBoxRoom(2, {Omni(1.0, 1.0, 1.5), Pinhole(3.0, 1.0, 1.5)},
                                         test::SmallViewSettings(8, 6, 60.0));
    vertices = room.GetMesh().Vertices();
    triangles = room.GetMesh().Triangles();
    cameras = room.Cameras();
    settings = room.Settings();
  }
  Scene Build() const { return Scene(Mesh::FromTriangles(vertices, triangles, source), cameras, settings, source); }
};

std::uint64_t Fingerprint(const Parts& parts, const FieldOptions& options) {
  return FieldFingerprint(parts.Build(), options);
}

FieldOptions Options(const Parts& parts) { return FieldOptions::FromScene(parts.Build()); }

TEST(Fingerprint, SameInputsSameFingerprint) {
  const Parts parts;
  const FieldOptions options = Options(parts);
  const std::uint64_t a = Fingerprint(parts, options);
  EXPECT_EQ(Fingerprint(Parts(), Options(Parts())), a);  // built again from scratch
  EXPECT_EQ(FieldFingerprint(parts.Build(), options), a);
}

TEST(Fingerprint, MeshChanges) {
  const Parts parts;
  const FieldOptions options = Options(parts);
  const std::uint64_t base = Fingerprint(parts, options);

  Parts moved;
  moved.vertices[5].x += 1e-6f;
  ASSERT_NE(moved.vertices[5].x, parts.vertices[5].x);
  EXPECT_NE(Fingerprint(moved, options), base);

  Parts lifted;
  lifted.vertices.back().z += 1e-6f;
  ASSERT_NE(lifted.vertices.back().z, parts.vertices.back().z);
  EXPECT_NE(Fingerprint(lifted, options), base);

  Parts flipped;  // the same triangle, other winding
  std::swap(flipped.triangles[3].y, flipped.triangles[3].z);
  EXPECT_NE(Fingerprint(flipped, options), base);

  Parts fewer;
  fewer.triangles.pop_back();
  EXPECT_NE(Fingerprint(fewer, options), base);
}

TEST(Fingerprint, CameraChanges) {
  const Parts parts;
  const FieldOptions options = Options(parts);
  const std::uint64_t base = Fingerprint(parts, options);

  Parts moved;
  moved.cameras[0].position.x += 0.01;
  EXPECT_NE(Fingerprint(moved, options), base);

  Parts moved_pinhole;
  moved_pinhole.cameras[1].position.z += 1e-9;
  EXPECT_NE(Fingerprint(moved_pinhole, options), base);

  Parts focal;
  focal.cameras[1].intrinsics.fx = 101.0;
  EXPECT_NE(Fingerprint(focal, options), base);

  Parts image;
  image.cameras[1].intrinsics.width = 101;
  EXPECT_NE(Fingerprint(image, options), base);

  Parts turned;  // a quarter turn about z
  turned.cameras[1].world_to_camera = glm::dmat3(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
  EXPECT_NE(Fingerprint(turned, options), base);

  Parts model;
  model.cameras[1].model = CameraModel::kOmnidirectional;
  EXPECT_NE(Fingerprint(model, options), base);

  Parts more;
  more.cameras.push_back(Omni(2.0, 2.0, 1.5));
  EXPECT_NE(Fingerprint(more, options), base);

  Parts swapped;  // the order of cameras is the order of textures
  std::swap(swapped.cameras[0], swapped.cameras[1]);
  EXPECT_NE(Fingerprint(swapped, options), base);
}

TEST(Fingerprint, SettingsAndOptionsThatChangePhi) {
  const Parts parts;
  const FieldOptions options = Options(parts);
  const std::uint64_t base = Fingerprint(parts, options);

  Parts eye;
  eye.settings.eye_height_m = 1.6;
  EXPECT_NE(Fingerprint(eye, options), base);

  FieldOptions o = options;
  o.view.width += 1;
  EXPECT_NE(Fingerprint(parts, o), base);
  o = options;
  o.view.height += 1;
  EXPECT_NE(Fingerprint(parts, o), base);
  o = options;
  o.view.fov_deg += 1e-9;
  EXPECT_NE(Fingerprint(parts, o), base);
  o = options;
  o.view.fov_axis = FovAxis::kVertical;
  EXPECT_NE(Fingerprint(parts, o), base);
  o = options;
  o.metric = Metric::kUlr;
  EXPECT_NE(Fingerprint(parts, o), base);
  o = options;
  o.c_invisible = 0.3;
  EXPECT_NE(Fingerprint(parts, o), base);
}

TEST(Fingerprint, ThingsThatDoNotChangePhi) {
  const Parts parts;
  const FieldOptions options = Options(parts);
  const std::uint64_t base = Fingerprint(parts, options);

  for (int threads : {0, 2, 8}) {
    FieldOptions o = options;
    o.threads = threads;
    EXPECT_EQ(Fingerprint(parts, o), base) << threads;
  }
  Parts renamed;
  renamed.source = "somewhere/else/scene.json";
  EXPECT_EQ(Fingerprint(renamed, options), base);

  Parts names;
  names.cameras[0].name = "another name";
  EXPECT_EQ(Fingerprint(names, options), base);

  Parts bounds;  // the walkable box limits the planner, not Φ
  bounds.settings.bounds = {0.5, 0.5, 3.5, 3.5};
  EXPECT_EQ(Fingerprint(bounds, options), base);

  // An omnidirectional camera's unused pinhole fields.
  Parts unused;
  unused.cameras[0].intrinsics.fx = 123.0;
  EXPECT_EQ(Fingerprint(unused, options), base);

  // −0 and +0 are the same position.
  Parts zero, minus_zero;
  zero.cameras[0].position.y = 0.0;
  minus_zero.cameras[0].position.y = -0.0;
  EXPECT_EQ(Fingerprint(zero, options), Fingerprint(minus_zero, options));
}

TEST(Fingerprint, Hex) {
  EXPECT_EQ(FingerprintHex(0x1), "0000000000000001");
  EXPECT_EQ(FingerprintHex(0), "0000000000000000");
  EXPECT_EQ(FingerprintHex(0x0123456789abcdefull), "0123456789abcdef");
  EXPECT_EQ(FingerprintHex(0xFEDCBA9876543210ull), "fedcba9876543210");
  EXPECT_EQ(FingerprintHex(~std::uint64_t{0}), "ffffffffffffffff");
}

}  // namespace
}  // namespace gf
