#include "guidefield/scene/scene.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "scene_fixtures.h"
#include "test_util.h"

namespace gf {
namespace {

using test::InputErrorMessage;


// Two triangles whose vertices span x ∈ [−1, 3], y ∈ [−2, 5] (z ∈ [0, 2]).
const char* const kMeshObj =
    "v -1 -2 0\nv 3 -2 0\nv -1 5 2\n"
    "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
    "f 1 2 3\nf 4 5 6\n";
const char* const kCamerasJson =
    R"({"cameras": [{"name": "a", "position": [0.5, 0.25, 1.5]},
                   {"name": "b", "position": [2, 3, 1.25], "model": "omnidirectional"}]})";

// A folder with m.obj and cams.json; returns the folder.
std::string SceneFolder() {
  const std::string dir = test::ScratchDir();
  test::WriteFile(dir, "m.obj", kMeshObj);
  test::WriteFile(dir, "cams.json", kCamerasJson);
  return dir;
}

// scene.json = {"mesh": "m.obj", "cameras": "cams.json" + extra}.
std::string WriteScene(const std::string& dir, const std::string& extra, const std::string& name = "scene.json") {
  return test::WriteFile(dir, name, R"({"mesh": "m.obj", "cameras": "cams.json")" + extra + "}");
}

TEST(SceneLoad, GivesTheSettingsWritten) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(
      dir,
      R"(, "eye_height": 1.7, "bounds": [0, -1, 2, 3.5],
          "view": {"width": 64, "height": 48, "fov_deg": 50, "fov_axis": "vertical"},
          "c_invisible": 0.5, "metric": "ulr")");
  const Scene scene = Scene::Load(path);
  const SceneSettings& s = scene.Settings();
  EXPECT_EQ(s.eye_height_m, 1.7);
  EXPECT_EQ(s.bounds.xmin, 0.0);
  EXPECT_EQ(s.bounds.ymin, -1.0);
  EXPECT_EQ(s.bounds.xmax, 2.0);
  EXPECT_EQ(s.bounds.ymax, 3.5);
  EXPECT_EQ(s.view.width, 64);
  EXPECT_EQ(s.view.height, 48);
  EXPECT_EQ(s.view.fov_deg, 50.0);
  EXPECT_EQ(s.view.fov_axis, FovAxis::kVertical);
  EXPECT_EQ(s.c_invisible, 0.5);
  EXPECT_EQ(s.metric, Metric::kUlr);
  EXPECT_EQ(scene.Source(), path);
  EXPECT_EQ(scene.GetMesh().FaceCount(), 2u);
  ASSERT_EQ(scene.Cameras().size(), 2u);
  EXPECT_EQ(scene.Cameras()[0].name, "a");
  EXPECT_EQ(scene.Cameras()[0].position, glm::dvec3(0.5, 0.25, 1.5));
  EXPECT_EQ(scene.Cameras()[1].name, "b");
  EXPECT_EQ(scene.Cameras()[1].position, glm::dvec3(2.0, 3.0, 1.25));
  EXPECT_EQ(scene.Cameras()[1].model, CameraModel::kOmnidirectional);
}

TEST(SceneLoad, NumbersBeyondTheCoordinateLimitAreRefusedNamingTheKey) {
  // Finite numbers that every finiteness check accepts, but that would make
  // Embree's rays invalid (issue 13): refused at 1e6 m (core/units.h).
  const std::string dir = SceneFolder();
  EXPECT_CONTAINS(test::InputErrorMessage(dir, [&] { Scene::Load(WriteScene(dir, R"(, "eye_height": -1.9e18)", "e.json")); }),
                  "eye_height is not finite or beyond 1e6 m");
  EXPECT_CONTAINS(
      test::InputErrorMessage(dir, [&] { Scene::Load(WriteScene(dir, R"(, "bounds": [0, 0, 1e19, 1])", "b.json")); }),
      "bounds are not finite or beyond 1e6 m");
  test::WriteFile(dir, "far_cams.json", R"({"cameras": [{"name": "far", "position": [1.9e18, 0, 1.5]}]})");
  EXPECT_CONTAINS(test::InputErrorMessage(dir, [&] {
                    Scene::Load(test::WriteFile(dir, "c.json", R"({"mesh": "m.obj", "cameras": "far_cams.json"})"));
                  }),
                  "camera 0 has a non-finite position or one beyond 1e6 m");
  // The limit itself is accepted.
  EXPECT_NO_THROW(Scene::Load(WriteScene(dir, R"(, "eye_height": 1e6)", "limit.json")));
}

TEST(SceneLoad, DefaultsForMissingKeys) {
  const std::string dir = SceneFolder();
  const Scene scene = Scene::Load(WriteScene(dir, ""));
  const SceneSettings& s = scene.Settings();
  EXPECT_EQ(s.eye_height_m, 1.5);
  EXPECT_EQ(s.c_invisible, 0.25);
  EXPECT_EQ(s.metric, Metric::kProposed);
  EXPECT_EQ(s.view.width, 160);
  EXPECT_EQ(s.view.height, 120);
  EXPECT_EQ(s.view.fov_deg, 70.0);
  EXPECT_EQ(s.view.fov_axis, FovAxis::kHorizontal);
  // The x–y extent of the mesh's vertices (kMeshObj, by hand).
  EXPECT_EQ(s.bounds.xmin, -1.0);
  EXPECT_EQ(s.bounds.ymin, -2.0);
  EXPECT_EQ(s.bounds.xmax, 3.0);
  EXPECT_EQ(s.bounds.ymax, 5.0);
}

TEST(SceneLoad, PartialViewKeepsTheOtherViewDefaults) {
  const std::string dir = SceneFolder();
  const Scene scene = Scene::Load(WriteScene(dir, R"(, "view": {"width": 40})"));
  EXPECT_EQ(scene.Settings().view.width, 40);
  EXPECT_EQ(scene.Settings().view.height, 120);
  EXPECT_EQ(scene.Settings().view.fov_deg, 70.0);
  EXPECT_EQ(scene.Settings().view.fov_axis, FovAxis::kHorizontal);
}

TEST(SceneLoad, PathsAreRelativeToTheSceneFile) {
  const std::string dir = SceneFolder();
  std::filesystem::create_directories(dir + "/sub");
  // From sub/, the mesh and cameras are one folder up.
  const std::string path =
      test::WriteFile(dir + "/sub", "scene.json", R"({"mesh": "../m.obj", "cameras": "../cams.json"})");
  EXPECT_EQ(Scene::Load(path).GetMesh().FaceCount(), 2u);
}

TEST(SceneWrite, PhotosAndTruthAreRelativeToWhereTheSceneWillBeRead) {
  // A command writes into a staging folder and moves the files; the paths
  // must hold from the final folder. Here: photos in dir/photos, written in
  // dir/out/.stage, read from dir/out.
  const std::string dir = test::ScratchDir();
  SceneSettings settings = test::SmallViewSettings(8, 6, 70);
  settings.photo_directory = dir + "/photos";
  settings.truth_path = dir + "/truth.json";
  const Scene scene = test::MakeBoxRoom(2, {test::Omni(1.0, 1.0, 1.5)}, settings).WithSettings(settings);
  scene.Write(dir + "/out/.stage", dir + "/out");
  const std::string text = test::ReadFile(dir + "/out/.stage/scene.json");
  EXPECT_CONTAINS(text, "\"photos\": \"../photos\"");
  EXPECT_CONTAINS(text, "\"truth\": \"../truth.json\"");
  // Without the second folder: relative to the one written.
  scene.Write(dir + "/out/.stage");
  EXPECT_CONTAINS(test::ReadFile(dir + "/out/.stage/scene.json"), "\"photos\": \"../../photos\"");
}

TEST(SceneLoad, Fov179IsTheLargestAccepted) {
  const std::string dir = SceneFolder();
  EXPECT_EQ(Scene::Load(WriteScene(dir, R"(, "view": {"fov_deg": 179})")).Settings().view.fov_deg, 179.0);
}

TEST(SceneLoadErrors, MissingSceneFile) {
  const std::string path = test::ScratchDir() + "/none.json";
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Scene::Load(path); }), "not found");
}

TEST(SceneLoadErrors, MalformedJson) {
  const std::string dir = SceneFolder();
  const std::string path = test::WriteFile(dir, "scene.json", R"({"mesh": "m.obj", "cameras": )");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Scene::Load(path); }), "malformed JSON");
}

TEST(SceneLoadErrors, NotAnObject) {
  const std::string dir = SceneFolder();
  const std::string path = test::WriteFile(dir, "scene.json", R"(["m.obj", "cams.json"])");
  InputErrorMessage(path, [&] { Scene::Load(path); });
}

TEST(SceneLoadErrors, UnknownTopLevelKey) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "eye_heigth": 1.6)");
  const std::string message = InputErrorMessage(path, [&] { Scene::Load(path); });
  EXPECT_CONTAINS(message, "unknown key");
  EXPECT_CONTAINS(message, "eye_heigth");
}

TEST(SceneLoadErrors, UnknownKeyInsideView) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "view": {"width": 40, "fps": 30})");
  const std::string message = InputErrorMessage(path, [&] { Scene::Load(path); });
  EXPECT_CONTAINS(message, "view");
  EXPECT_CONTAINS(message, "fps");
}

TEST(SceneLoadErrors, MissingMesh) {
  const std::string dir = SceneFolder();
  const std::string path = test::WriteFile(dir, "scene.json", R"({"cameras": "cams.json"})");
  const std::string message = InputErrorMessage(path, [&] { Scene::Load(path); });
  EXPECT_CONTAINS(message, "missing");
  EXPECT_CONTAINS(message, "mesh");
}

TEST(SceneLoadErrors, MissingCameras) {
  const std::string dir = SceneFolder();
  const std::string path = test::WriteFile(dir, "scene.json", R"({"mesh": "m.obj"})");
  const std::string message = InputErrorMessage(path, [&] { Scene::Load(path); });
  EXPECT_CONTAINS(message, "missing");
  EXPECT_CONTAINS(message, "cameras");
}

TEST(SceneLoadErrors, MeshFileMissingNamesTheMeshFile) {
  const std::string dir = SceneFolder();
  const std::string path = test::WriteFile(dir, "scene.json", R"({"mesh": "gone.ply", "cameras": "cams.json"})");
  EXPECT_CONTAINS(InputErrorMessage(dir + "/gone.ply", [&] { Scene::Load(path); }), "not found");
}

TEST(SceneLoadErrors, CamerasFileMissingNamesTheCamerasFile) {
  const std::string dir = SceneFolder();
  const std::string path = test::WriteFile(dir, "scene.json", R"({"mesh": "m.obj", "cameras": "gone.json"})");
  InputErrorMessage(dir + "/gone.json", [&] { Scene::Load(path); });
}

TEST(SceneLoadErrors, NonFiniteNumberIsAnInputErrorNamingTheFile) {
  const std::string dir = SceneFolder();
  for (const std::string extra : {R"(, "eye_height": 1e999)", R"(, "c_invisible": -1e999)",
                                  R"(, "view": {"fov_deg": 1e999})", R"(, "bounds": [0, 0, 1e999, 1])"}) {
    SCOPED_TRACE(extra);
    const std::string path = WriteScene(dir, extra);
    InputErrorMessage(path, [&] { Scene::Load(path); });
  }
}

TEST(SceneLoadErrors, NonFiniteNumberIsNotSilentlyAccepted) {
  // Weaker than the test above, and not skipped: whatever the exception's
  // class, 1e999 must not load.
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "eye_height": 1e999)");
  EXPECT_ANY_THROW(Scene::Load(path));
}

TEST(SceneLoadErrors, WrongTypes) {
  const std::string dir = SceneFolder();
  for (const std::string extra :
       {R"(, "eye_height": "high")", R"(, "view": {"width": 40.5})", R"(, "view": {"fov_deg": "wide"})",
        R"(, "view": 7)", R"(, "metric": 2)", R"(, "bounds": [0, 0, "1", 1])", R"(, "bounds": {"xmin": 0})"}) {
    SCOPED_TRACE(extra);
    const std::string path = WriteScene(dir, extra);
    InputErrorMessage(path, [&] { Scene::Load(path); });
  }
  const std::string path = test::WriteFile(dir, "scene.json", R"({"mesh": 3, "cameras": "cams.json"})");
  InputErrorMessage(path, [&] { Scene::Load(path); });
}

TEST(SceneLoadErrors, WidthZero) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "view": {"width": 0})");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Scene::Load(path); }), "width");
}

TEST(SceneLoadErrors, NegativeHeight) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "view": {"height": -120})");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Scene::Load(path); }), "height");
}

TEST(SceneLoadErrors, FovZeroAnd180) {
  const std::string dir = SceneFolder();
  for (const std::string fov : {"0", "180", "-70"}) {
    SCOPED_TRACE(fov);
    const std::string path = WriteScene(dir, R"(, "view": {"fov_deg": )" + fov + "}");
    EXPECT_CONTAINS(InputErrorMessage(path, [&] { Scene::Load(path); }), "fov");
  }
}

TEST(SceneLoadErrors, FovAxisDiagonal) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "view": {"fov_axis": "diagonal"})");
  const std::string message = InputErrorMessage(path, [&] { Scene::Load(path); });
  EXPECT_CONTAINS(message, "fov_axis");
  EXPECT_CONTAINS(message, "diagonal");
}

TEST(SceneLoadErrors, MetricFoo) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "metric": "foo")");
  const std::string message = InputErrorMessage(path, [&] { Scene::Load(path); });
  EXPECT_CONTAINS(message, "metric");
  EXPECT_CONTAINS(message, "foo");
}

TEST(SceneLoadErrors, BoundsWithThreeEntries) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "bounds": [0, 0, 1])");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Scene::Load(path); }), "bounds");
}

TEST(SceneLoadErrors, BoundsWithMinNotBelowMax) {
  const std::string dir = SceneFolder();
  for (const std::string bounds : {"[2, 0, 2, 3]", "[3, 0, 2, 3]", "[0, 3, 2, 3]", "[0, 4, 2, 3]"}) {
    SCOPED_TRACE(bounds);
    const std::string path = WriteScene(dir, R"(, "bounds": )" + bounds);
    EXPECT_CONTAINS(InputErrorMessage(path, [&] { Scene::Load(path); }), "bounds");
  }
}

TEST(SceneLoadErrors, NegativeCInvisible) {
  const std::string dir = SceneFolder();
  const std::string path = WriteScene(dir, R"(, "c_invisible": -0.1)");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Scene::Load(path); }), "c_invisible");
}

TEST(SceneLoadErrors, CamerasFileWithAnEmptyList) {
  const std::string dir = SceneFolder();
  const std::string cameras = test::WriteFile(dir, "none.json", R"({"cameras": []})");
  const std::string path = test::WriteFile(dir, "scene.json", R"({"mesh": "m.obj", "cameras": "none.json"})");
  EXPECT_CONTAINS(InputErrorMessage(cameras, [&] { Scene::Load(path); }), "empty");
}

TEST(SceneLoadErrors, MeshWithOnlyDegenerateFacesNamesTheMeshFile) {
  const std::string dir = SceneFolder();
  const std::string mesh = test::WriteFile(dir, "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  const std::string path = test::WriteFile(dir, "scene.json", R"({"mesh": "flat.obj", "cameras": "cams.json"})");
  EXPECT_CONTAINS(InputErrorMessage(mesh, [&] { Scene::Load(path); }), "no faces");
}

TEST(SceneConstructor, RejectsWhatLoadWouldReject) {
  const auto mesh = [] { return Mesh::FromTriangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}); };
  SceneSettings good;
  good.bounds = {0, 0, 1, 1};
  EXPECT_NO_THROW(Scene(mesh(), {test::Omni(0, 0, 1)}, good, "here"));
  InputErrorMessage("here", [&] { Scene(mesh(), {}, good, "here"); });
  InputErrorMessage("here", [&] { Scene(mesh(), {test::Omni(0, NAN, 1)}, good, "here"); });
  SceneSettings bad = good;
  bad.eye_height_m = INFINITY;
  InputErrorMessage("here", [&] { Scene(mesh(), {test::Omni(0, 0, 1)}, bad, "here"); });
  bad = good;
  bad.bounds = {0, 0, 0, 1};
  InputErrorMessage("here", [&] { Scene(mesh(), {test::Omni(0, 0, 1)}, bad, "here"); });
  bad = good;
  bad.bounds.xmax = NAN;
  InputErrorMessage("here", [&] { Scene(mesh(), {test::Omni(0, 0, 1)}, bad, "here"); });
  bad = good;
  bad.c_invisible = -0.01;
  InputErrorMessage("here", [&] { Scene(mesh(), {test::Omni(0, 0, 1)}, bad, "here"); });
  bad = good;
  bad.view.width = 0;
  InputErrorMessage("here", [&] { Scene(mesh(), {test::Omni(0, 0, 1)}, bad, "here"); });
}

TEST(SceneWrite, WriteThenLoadRoundTrip) {
  SceneSettings settings;
  settings.eye_height_m = 1.625;
  settings.view.width = 32;
  settings.view.height = 24;
  settings.view.fov_deg = 62.5;
  settings.view.fov_axis = FovAxis::kVertical;
  settings.c_invisible = 0.3;
  settings.metric = Metric::kUlr;
  Camera pinhole;
  pinhole.name = "pin";
  pinhole.model = CameraModel::kPinhole;
  pinhole.position = {1.1, 2.2, 1.3};
  // glm takes columns: rows [0 −1 0; 1 0 0; 0 0 1], a proper rotation (90° about z).
  pinhole.world_to_camera = glm::dmat3(0, 1, 0, -1, 0, 0, 0, 0, 1);
  pinhole.intrinsics = {300.0, 310.0, 160.0, 120.5, 320, 240, {}};
  const Scene original =
      test::MakeBoxRoom(2, {test::Omni(1.0, 1.5, 1.5), pinhole, test::Omni(0.1 + 0.2, 3.3, 1.7)}, settings);
  const std::string dir = test::ScratchDir() + "/written";
  original.Write(dir);
  for (const char* name : {"scene.json", "mesh.ply", "cameras.json"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/" + name)) << name;
  }
  const Scene loaded = Scene::Load(dir + "/scene.json");

  const SceneSettings& a = original.Settings();
  const SceneSettings& b = loaded.Settings();
  EXPECT_EQ(b.eye_height_m, a.eye_height_m);
  EXPECT_EQ(b.bounds.xmin, a.bounds.xmin);
  EXPECT_EQ(b.bounds.ymin, a.bounds.ymin);
  EXPECT_EQ(b.bounds.xmax, a.bounds.xmax);
  EXPECT_EQ(b.bounds.ymax, a.bounds.ymax);
  EXPECT_EQ(b.view.width, a.view.width);
  EXPECT_EQ(b.view.height, a.view.height);
  EXPECT_EQ(b.view.fov_deg, a.view.fov_deg);
  EXPECT_EQ(b.view.fov_axis, a.view.fov_axis);
  EXPECT_EQ(b.c_invisible, a.c_invisible);
  EXPECT_EQ(b.metric, a.metric);
  // The fixture's bounds, so the round trip did not just fall back to the mesh's extent.
  EXPECT_EQ(b.bounds.xmin, 0.2);
  EXPECT_EQ(b.bounds.ymax, 3.8);

  EXPECT_EQ(loaded.GetMesh().Vertices(), original.GetMesh().Vertices());
  EXPECT_EQ(loaded.GetMesh().FaceCount(), original.GetMesh().FaceCount());
  for (std::size_t k = 0; k < original.GetMesh().FaceCount(); ++k) {
    const glm::uvec3 t = original.GetMesh().Triangles()[k], u = loaded.GetMesh().Triangles()[k];
    EXPECT_TRUE(u == t || u == glm::uvec3(t.y, t.z, t.x) || u == glm::uvec3(t.z, t.x, t.y)) << "face " << k;
  }
  ASSERT_EQ(loaded.Cameras().size(), 3u);
  for (std::size_t c = 0; c < 3; ++c) {
    const Camera& p = original.Cameras()[c];
    const Camera& r = loaded.Cameras()[c];
    EXPECT_EQ(r.name, p.name) << c;
    EXPECT_EQ(r.position, p.position) << c;
    EXPECT_EQ(r.model, p.model) << c;
  }
  const Camera& q = loaded.Cameras()[1];
  EXPECT_EQ(q.world_to_camera, pinhole.world_to_camera);
  EXPECT_EQ(q.intrinsics.fx, 300.0);
  EXPECT_EQ(q.intrinsics.fy, 310.0);
  EXPECT_EQ(q.intrinsics.cx, 160.0);
  EXPECT_EQ(q.intrinsics.cy, 120.5);
  EXPECT_EQ(q.intrinsics.width, 320);
  EXPECT_EQ(q.intrinsics.height, 240);
}

TEST(SceneLoad, ColmapFolderAsCameras) {
  const std::string dir = SceneFolder();
  const std::string colmap = dir + "/sparse";
  std::filesystem::create_directories(colmap);
  test::WriteFile(colmap, "cameras.txt",
                  "# Camera list with one line of data per camera:\n"
                  "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
                  "1 PINHOLE 640 480 500 510 320 240\n"
                  "2 SIMPLE_PINHOLE 100 80 90 50 40\n");
  // Image 2 first in the file; images come back in IMAGE_ID order.
  // Image 1: identity rotation, t = (1, 2, 3): C = −t = (−1, −2, −3).
  // Image 2: q = (cos 45°, 0, 0, sin 45°), R = 90° about z, rows
  //   [0 −1 0; 1 0 0; 0 0 1]; t = (1, 0, 0): C = −Rᵀt = −(0, −1, 0) = (0, 1, 0).
  test::WriteFile(colmap, "images.txt",
                  "# Image list with two lines of data per image:\n"
                  "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
                  "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
                  "2 0.70710678118654752 0 0 0.70710678118654752 1 0 0 2 second.jpg\n"
                  "\n"
                  "1 1 0 0 0 1 2 3 1 first.jpg\n"
                  "10.5 20.5 -1\n");
  const std::string path = test::WriteFile(dir, "scene.json", R"({"mesh": "m.obj", "cameras": "sparse"})");
  const Scene scene = Scene::Load(path);
  ASSERT_EQ(scene.Cameras().size(), 2u);
  const Camera& first = scene.Cameras()[0];
  const Camera& second = scene.Cameras()[1];
  EXPECT_EQ(first.name, "first.jpg");
  EXPECT_EQ(first.model, CameraModel::kPinhole);
  EXPECT_NEAR(glm::length(first.position - glm::dvec3(-1, -2, -3)), 0.0, 1e-12);
  EXPECT_EQ(first.intrinsics.fx, 500.0);
  EXPECT_EQ(first.intrinsics.fy, 510.0);
  EXPECT_EQ(first.intrinsics.width, 640);
  EXPECT_EQ(second.name, "second.jpg");
  EXPECT_NEAR(glm::length(second.position - glm::dvec3(0, 1, 0)), 0.0, 1e-12);
  EXPECT_EQ(second.intrinsics.fx, 90.0);
  EXPECT_EQ(second.intrinsics.fy, 90.0);
  EXPECT_EQ(second.intrinsics.height, 80);
}

TEST(SceneMetric, ParseAndName) {
  EXPECT_EQ(ParseMetric("proposed", "ctx"), Metric::kProposed);
  EXPECT_EQ(ParseMetric("ulr", "ctx"), Metric::kUlr);
  EXPECT_STREQ(MetricName(Metric::kProposed), "proposed");
  EXPECT_STREQ(MetricName(Metric::kUlr), "ulr");
  EXPECT_CONTAINS(InputErrorMessage("ctx", [] { ParseMetric("ULR", "ctx"); }), "ULR");
  InputErrorMessage("ctx", [] { ParseMetric("", "ctx"); });
}

TEST(SceneBounds, ContainsIsInclusive) {
  const Bounds b{0.0, 1.0, 2.0, 3.0};
  EXPECT_TRUE(b.Contains(0.0, 1.0));
  EXPECT_TRUE(b.Contains(2.0, 3.0));
  EXPECT_TRUE(b.Contains(1.0, 2.0));
  EXPECT_FALSE(b.Contains(-0.001, 2.0));
  EXPECT_FALSE(b.Contains(1.0, 3.001));
  EXPECT_FALSE(b.Contains(NAN, 2.0));
}

}  // namespace
}  // namespace gf
