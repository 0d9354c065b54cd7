#include "guidefield/scene/camera.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "test_util.h"

namespace gf {
namespace {

namespace fs = std::filesystem;

// Runs `f`, expects a gf::InputError, and returns its message (checked to be
// one line starting with `path`).
template <typename F>
std::string InputErrorMessage(const std::string& path, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path, 0), 0u) << "message does not start with " << path << ": "
                                          << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    return message;
  }
  ADD_FAILURE() << "expected gf::InputError";
  return "";
}


// glm is column-major: m[col][row]. This builds a matrix from its rows.
glm::dmat3 FromRows(double r00, double r01, double r02, double r10, double r11, double r12,
                    double r20, double r21, double r22) {
  glm::dmat3 m(1.0);
  m[0][0] = r00; m[1][0] = r01; m[2][0] = r02;
  m[0][1] = r10; m[1][1] = r11; m[2][1] = r12;
  m[0][2] = r20; m[1][2] = r21; m[2][2] = r22;
  return m;
}

Camera IdentityPinhole() {
  Camera camera;
  camera.name = "identity";
  camera.model = CameraModel::kPinhole;
  camera.position = glm::dvec3(0.0);
  camera.world_to_camera = glm::dmat3(1.0);
  camera.intrinsics.fx = 100.0;
  camera.intrinsics.fy = 100.0;
  camera.intrinsics.cx = 50.0;
  camera.intrinsics.cy = 40.0;
  camera.intrinsics.width = 100;
  camera.intrinsics.height = 80;
  return camera;
}

void ExpectSameCamera(const Camera& a, const Camera& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.model, b.model);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.position[i], b.position[i]) << "position " << i;
  if (a.model == CameraModel::kPinhole) {
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) {
        EXPECT_EQ(a.world_to_camera[c][r], b.world_to_camera[c][r]) << "col " << c << " row " << r;
      }
    }
    EXPECT_EQ(a.intrinsics.fx, b.intrinsics.fx);
    EXPECT_EQ(a.intrinsics.fy, b.intrinsics.fy);
    EXPECT_EQ(a.intrinsics.cx, b.intrinsics.cx);
    EXPECT_EQ(a.intrinsics.cy, b.intrinsics.cy);
    EXPECT_EQ(a.intrinsics.width, b.intrinsics.width);
    EXPECT_EQ(a.intrinsics.height, b.intrinsics.height);
  }
}

// ---------------------------------------------------------------------------
// ProjectsInside

TEST(CameraProjectsInside, OmnidirectionalSeesEverything) {
  Camera camera;
  camera.position = glm::dvec3(1.0, 2.0, 3.0);
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(0.0, 0.0, -100.0)));
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(1.0, 2.0, 3.0)));
}

TEST(CameraProjectsInside, IdentityPinhole) {
  const Camera camera = IdentityPinhole();
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(0.0, 0.0, 1.0)));     // u=50, v=40
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(0.0, 0.0, -1.0)));   // behind
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(0.0, 0.0, 0.0)));    // at the centre, z = 0
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(0.6, 0.0, 1.0)));    // u = 110
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(-0.49, 0.0, 1.0)));   // u = 1
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(-0.5, 0.0, 1.0)));    // u = 0: inclusive
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(0.5, 0.0, 1.0)));    // u = 100 = width: exclusive
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(0.0, 0.41, 1.0)));   // v = 81
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(0.0, 0.39, 1.0)));    // v = 79
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(0.0, 0.4, 1.0)));    // v = 80 = height
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(0.0, -0.41, 1.0)));  // v = -1
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(0.6, 0.0, 2.0)));     // u = 80 (farther away)
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(std::nan(""), 0.0, 1.0)));
}

TEST(CameraProjectsInside, RotatedNinetyDegreesAboutZ) {
  // R = Rz(90°), rows (0 −1 0), (1 0 0), (0 0 1): x_cam = (−dy, dx, dz).
  Camera camera = IdentityPinhole();
  camera.position = glm::dvec3(1.0, 2.0, 3.0);
  camera.world_to_camera = FromRows(0, -1, 0, 1, 0, 0, 0, 0, 1);
  // d = (0.2, −0.3, 1) → x_cam = (0.3, 0.2, 1) → u = 80, v = 60: inside.
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(1.2, 1.7, 4.0)));
  // d = (0.45, 0, 1) → x_cam = (0, 0.45, 1) → u = 50, v = 85: below the image
  // (it would be inside, u = 95, with the transposed rotation or none).
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(1.45, 2.0, 4.0)));
  // d = (0, −0.55, 1) → x_cam = (0.55, 0, 1) → u = 105: right of the image.
  EXPECT_FALSE(camera.ProjectsInside(glm::dvec3(1.0, 1.45, 4.0)));
  // d = (0, 0.45, 1) → x_cam = (−0.45, 0, 1) → u = 5, v = 40: inside.
  EXPECT_TRUE(camera.ProjectsInside(glm::dvec3(1.0, 2.45, 4.0)));
}

// ---------------------------------------------------------------------------
// JSON

const char* kTwoCamerasJson = R"({
  "cameras": [
    {"name": "ladybug", "position": [1.5, -2.25, 1.75]},
    {"name": "photo_7", "position": [0.1, 0.2, 1.6], "model": "pinhole",
     "rotation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
     "intrinsics": {"fx": 100, "fy": 120.5, "cx": 50, "cy": 40, "width": 100, "height": 80}}
  ]
})";

TEST(CameraJson, LoadsHandWrittenFile) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "cameras.json", kTwoCamerasJson);
  const std::vector<Camera> cameras = LoadCamerasJson(path);
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0].name, "ladybug");
  EXPECT_EQ(cameras[0].model, CameraModel::kOmnidirectional);
  EXPECT_EQ(cameras[0].position, glm::dvec3(1.5, -2.25, 1.75));

  const Camera& p = cameras[1];
  EXPECT_EQ(p.name, "photo_7");
  EXPECT_EQ(p.model, CameraModel::kPinhole);
  EXPECT_EQ(p.position, glm::dvec3(0.1, 0.2, 1.6));
  // Rows in the file: row 1 is (1 0 0), so R[row 1][col 0] = 1, stored m[0][1].
  EXPECT_EQ(p.world_to_camera[0][1], 1.0);
  EXPECT_EQ(p.world_to_camera[1][0], -1.0);
  EXPECT_EQ(p.world_to_camera[2][2], 1.0);
  EXPECT_EQ(p.world_to_camera[0][0], 0.0);
  EXPECT_EQ(p.intrinsics.fx, 100.0);
  EXPECT_EQ(p.intrinsics.fy, 120.5);
  EXPECT_EQ(p.intrinsics.cx, 50.0);
  EXPECT_EQ(p.intrinsics.cy, 40.0);
  EXPECT_EQ(p.intrinsics.width, 100);
  EXPECT_EQ(p.intrinsics.height, 80);
  // x_cam = (−dy, dx, dz); d = (0.3, −0.2, 1) → (0.2, 0.3, 1) → u = 70, v = 76.15.
  EXPECT_TRUE(p.ProjectsInside(glm::dvec3(0.4, 0.0, 2.6)));
  // d = (0.35, 0, 1) → (0, 0.35, 1) → v = 120.5·0.35 + 40 = 82.2: outside.
  EXPECT_FALSE(p.ProjectsInside(glm::dvec3(0.45, 0.2, 2.6)));
}

TEST(CameraJson, RoundTripsExactly) {
  const std::string dir = test::ScratchDir();
  const std::string first = test::WriteFile(dir, "first.json", kTwoCamerasJson);
  const std::vector<Camera> loaded = LoadCamerasJson(first);
  const std::string second = dir + "/second.json";
  WriteCamerasJson(second, loaded);
  EXPECT_FALSE(fs::exists(second + ".tmp"));
  const std::vector<Camera> reloaded = LoadCamerasJson(second);
  ASSERT_EQ(reloaded.size(), loaded.size());
  for (std::size_t i = 0; i < loaded.size(); ++i) ExpectSameCamera(loaded[i], reloaded[i]);
}

TEST(CameraJson, RoundTripsAwkwardDoublesBitForBit) {
  Camera omni;
  omni.name = "omni \"quoted\" ünïcode";
  omni.position = glm::dvec3(1.0 / 3.0, -1e-300, 6.02214076e23);
  Camera pinhole = IdentityPinhole();
  pinhole.name = "rotated";
  pinhole.position = glm::dvec3(0.1 + 0.2, std::nextafter(1.0, 2.0), -7.0 / 9.0);
  const double a = 0.3, b = 1.1;  // rotation about z by a, then about x by b
  const glm::dmat3 rz = FromRows(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1);
  const glm::dmat3 rx = FromRows(1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b));
  pinhole.world_to_camera = rx * rz;
  pinhole.intrinsics.fx = 1234.5678901234567;
  pinhole.intrinsics.fy = 1e-3 / 3.0;
  pinhole.intrinsics.cx = -0.1;
  pinhole.intrinsics.cy = 2.0 / 3.0;
  pinhole.intrinsics.width = 4000;
  pinhole.intrinsics.height = 3000;
  const std::vector<Camera> cameras = {omni, pinhole};

  const std::string dir = test::ScratchDir();
  const std::string path = dir + "/cameras.json";
  WriteCamerasJson(path, cameras);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const std::vector<Camera> loaded = LoadCamerasJson(path);
  ASSERT_EQ(loaded.size(), 2u);
  ExpectSameCamera(cameras[0], loaded[0]);
  ExpectSameCamera(cameras[1], loaded[1]);

  // Writing what was loaded gives the same text; overwriting works.
  const std::string text = test::ReadFile(path);
  WriteCamerasJson(path, loaded);
  EXPECT_EQ(test::ReadFile(path), text);
  EXPECT_NE(text.find("\n  "), std::string::npos) << "expected pretty-printed JSON";
}

TEST(CameraJson, DefaultsNameAndModel) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(
      dir, "cameras.json", R"({"cameras": [{"position": [0, 0, 0]}, {"position": [1, 2, 3]}]})");
  const std::vector<Camera> cameras = LoadCamerasJson(path);
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0].name, "camera_0");
  EXPECT_EQ(cameras[1].name, "camera_1");
  EXPECT_EQ(cameras[0].model, CameraModel::kOmnidirectional);
  EXPECT_EQ(cameras[1].position, glm::dvec3(1.0, 2.0, 3.0));
}

TEST(CameraJson, MissingFile) {
  const std::string path = test::ScratchDir() + "/nope.json";
  const std::string message = InputErrorMessage(path, [&] { LoadCamerasJson(path); });
  EXPECT_CONTAINS(message, "missing file");
}

TEST(CameraJson, MalformedJson) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "cameras.json", "{\"cameras\": [\n  {\"position\": [1, 2,]}\n]}");
  const std::string message = InputErrorMessage(path, [&] { LoadCamerasJson(path); });
  EXPECT_CONTAINS(message, "malformed JSON");
  EXPECT_CONTAINS(message, "line 2");  // nlohmann's message says where
}

TEST(CameraJson, NanLiteralIsMalformed) {
  const std::string dir = test::ScratchDir();
  const std::string path =
      test::WriteFile(dir, "cameras.json", R"({"cameras": [{"position": [NaN, 0, 0]}]})");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { LoadCamerasJson(path); }), "malformed JSON");
}

TEST(CameraJson, UnknownKeys) {
  const std::string dir = test::ScratchDir();
  const std::string top = test::WriteFile(
      dir, "top.json", R"({"cameras": [{"position": [0, 0, 0]}], "camras": []})");
  EXPECT_CONTAINS(InputErrorMessage(top, [&] { LoadCamerasJson(top); }), "unknown key \"camras\"");

  const std::string per_camera = test::WriteFile(
      dir, "camera.json",
      R"({"cameras": [{"position": [0, 0, 0]}, {"name": "b", "position": [0, 0, 0], "fov": 90}]})");
  const std::string message = InputErrorMessage(per_camera, [&] { LoadCamerasJson(per_camera); });
  EXPECT_CONTAINS(message, "camera 1 (b)");
  EXPECT_CONTAINS(message, "unknown key \"fov\"");

  const std::string intrinsics = test::WriteFile(dir, "intrinsics.json", R"({"cameras": [
    {"name": "p", "position": [0, 0, 0], "model": "pinhole",
     "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0, "width": 2, "height": 2, "k1": 0.1}}]})");
  const std::string message2 = InputErrorMessage(intrinsics, [&] { LoadCamerasJson(intrinsics); });
  EXPECT_CONTAINS(message2, "camera 0 (p)");
  EXPECT_CONTAINS(message2, "unknown key \"k1\"");
}

TEST(CameraJson, HugeNumberIsNotFinite) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(
      dir, "cameras.json",
      R"({"cameras": [{"position": [0, 0, 0]}, {"position": [0, 0, 0]}, {"position": [0, 0, 0]},
                      {"name": "img_003", "position": [0, 1e999, 0]}]})");
  const std::string message = InputErrorMessage(path, [&] { LoadCamerasJson(path); });
  // nlohmann rejects the overflow while parsing; the message still says where.
  EXPECT_EQ(message, path +
                         ": camera 3 (img_003): position[1] is not a finite number (1e999 is out "
                         "of the range of a double)");

  const std::string nested = test::WriteFile(
      dir, "nested.json",
      R"({"cameras": [{"position": [0, 0, 0]}, {"position": [0, 0, 0], "model": "pinhole",
          "rotation": [[1, 0, 0], [0, 1, -1e400], [0, 0, 1]]}]})");
  EXPECT_CONTAINS(InputErrorMessage(nested, [&] { LoadCamerasJson(nested); }),
                  ": camera 1: rotation[1][2] is not a finite number");

  const std::string fx = test::WriteFile(dir, "fx.json", R"({"cameras": [
    {"name": "p", "position": [0, 0, 0], "model": "pinhole",
     "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 1, "fy": 1, "cx": -1e999, "cy": 0, "width": 2, "height": 2}}]})");
  EXPECT_CONTAINS(InputErrorMessage(fx, [&] { LoadCamerasJson(fx); }),
                  "intrinsics.cx is not a finite number");
}

TEST(CameraJson, RotationMustBeAProperRotation) {
  const std::string dir = test::ScratchDir();
  auto file = [&](const std::string& name, const std::string& rotation) {
    return test::WriteFile(dir, name,
                           R"({"cameras": [{"name": "p", "position": [0, 0, 0], "model": "pinhole",
                               "rotation": )" + rotation + R"(,
                               "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0, "width": 2, "height": 2}}]})");
  };
  const std::string scaled = file("scaled.json", "[[1.001, 0, 0], [0, 1, 0], [0, 0, 1]]");
  std::string message = InputErrorMessage(scaled, [&] { LoadCamerasJson(scaled); });
  EXPECT_CONTAINS(message, "camera 0 (p)");
  EXPECT_CONTAINS(message, "not orthonormal");

  const std::string sheared = file("sheared.json", "[[1, 0.01, 0], [0, 1, 0], [0, 0, 1]]");
  EXPECT_CONTAINS(InputErrorMessage(sheared, [&] { LoadCamerasJson(sheared); }), "not orthonormal");

  const std::string reflection = file("reflection.json", "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]");
  EXPECT_CONTAINS(InputErrorMessage(reflection, [&] { LoadCamerasJson(reflection); }),
                  "determinant");

  // Within 1e-6 is accepted: (1 + 4e-7)² − 1 ≈ 8e-7.
  const std::string nearly = file("nearly.json", "[[1.0000004, 0, 0], [0, 1, 0], [0, 0, 1]]");
  EXPECT_NO_THROW(LoadCamerasJson(nearly));

  const std::string short_row = file("short.json", "[[1, 0, 0], [0, 1], [0, 0, 1]]");
  EXPECT_CONTAINS(InputErrorMessage(short_row, [&] { LoadCamerasJson(short_row); }), "rotation[1]");
}

TEST(CameraJson, EmptyListAndOtherStructuralErrors) {
  const std::string dir = test::ScratchDir();
  const std::string empty = test::WriteFile(dir, "empty.json", R"({"cameras": []})");
  EXPECT_CONTAINS(InputErrorMessage(empty, [&] { LoadCamerasJson(empty); }), "empty");

  const std::string no_list = test::WriteFile(dir, "nolist.json", "{}");
  EXPECT_CONTAINS(InputErrorMessage(no_list, [&] { LoadCamerasJson(no_list); }), "cameras");

  const std::string array = test::WriteFile(dir, "array.json", "[]");
  InputErrorMessage(array, [&] { LoadCamerasJson(array); });

  const std::string no_position = test::WriteFile(dir, "nopos.json", R"({"cameras": [{"name": "a"}]})");
  EXPECT_CONTAINS(InputErrorMessage(no_position, [&] { LoadCamerasJson(no_position); }),
                  "camera 0 (a): position is missing");

  const std::string bad_model = test::WriteFile(
      dir, "model.json", R"({"cameras": [{"position": [0, 0, 0], "model": "fisheye"}]})");
  EXPECT_CONTAINS(InputErrorMessage(bad_model, [&] { LoadCamerasJson(bad_model); }), "fisheye");

  const std::string no_rotation = test::WriteFile(dir, "norot.json", R"({"cameras": [
    {"position": [0, 0, 0], "model": "pinhole",
     "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0, "width": 2, "height": 2}}]})");
  EXPECT_CONTAINS(InputErrorMessage(no_rotation, [&] { LoadCamerasJson(no_rotation); }), "rotation");

  const std::string bad_focal = test::WriteFile(dir, "focal.json", R"({"cameras": [
    {"position": [0, 0, 0], "model": "pinhole", "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 0, "fy": 1, "cx": 0, "cy": 0, "width": 2, "height": 2}}]})");
  EXPECT_CONTAINS(InputErrorMessage(bad_focal, [&] { LoadCamerasJson(bad_focal); }), "fx");

  const std::string bad_width = test::WriteFile(dir, "width.json", R"({"cameras": [
    {"position": [0, 0, 0], "model": "pinhole", "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0, "width": 2.5, "height": 2}}]})");
  EXPECT_CONTAINS(InputErrorMessage(bad_width, [&] { LoadCamerasJson(bad_width); }), "width");

  const std::string zero_height = test::WriteFile(dir, "height.json", R"({"cameras": [
    {"position": [0, 0, 0], "model": "pinhole", "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0, "width": 2, "height": 0}}]})");
  EXPECT_CONTAINS(InputErrorMessage(zero_height, [&] { LoadCamerasJson(zero_height); }), "height");

  const std::string missing_cy = test::WriteFile(dir, "cy.json", R"({"cameras": [
    {"position": [0, 0, 0], "model": "pinhole", "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "width": 2, "height": 2}}]})");
  EXPECT_CONTAINS(InputErrorMessage(missing_cy, [&] { LoadCamerasJson(missing_cy); }),
                  "intrinsics.cy is missing");
}

TEST(CameraJson, WriteFailureLeavesNothingBehind) {
  const std::string dir = test::ScratchDir();
  const std::string in_missing_dir = dir + "/no/such/folder/cameras.json";
  EXPECT_THROW(WriteCamerasJson(in_missing_dir, {IdentityPinhole()}), RuntimeFailure);
  EXPECT_FALSE(fs::exists(in_missing_dir));
  EXPECT_FALSE(fs::exists(in_missing_dir + ".tmp"));

  // The target is a non-empty folder: the temporary file is written, the
  // rename fails, and the temporary file is removed again.
  const std::string folder = dir + "/folder";
  fs::create_directories(folder + "/child");
  EXPECT_THROW(WriteCamerasJson(folder, {IdentityPinhole()}), RuntimeFailure);
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_FALSE(fs::exists(folder + ".tmp"));
}

TEST(CameraJson, WriteRejectsWhatLoadWouldReject) {
  const std::string path = test::ScratchDir() + "/cameras.json";
  Camera bad = IdentityPinhole();
  bad.position.y = std::nan("");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { WriteCamerasJson(path, {bad}); }),
                  "position[1] is not a finite number");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { WriteCamerasJson(path, {}); }), "empty");
  Camera latin1;
  latin1.name = "caf\xe9";  // not UTF-8
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { WriteCamerasJson(path, {latin1}); }), "UTF-8");
  EXPECT_FALSE(fs::exists(path));
}

// ---------------------------------------------------------------------------
// COLMAP

const char* kColmapCameraHeader =
    "# Camera list with one line of data per camera:\n"
    "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
    "# Number of cameras: 1\n";

const char* kColmapImageHeader =
    "# Image list with two lines of data per image:\n"
    "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
    "#   POINTS2D[] as (X, Y, POINT3D_ID)\n";

TEST(Colmap, QuaternionAboutYAndCentre) {
  const std::string dir = test::ScratchDir();
  test::WriteFile(dir, "cameras.txt",
                  std::string(kColmapCameraHeader) + "1 PINHOLE 640 480 500 510 320 240\n");
  // qw = cos 45°, qy = sin 45°: 90° about y.
  test::WriteFile(dir, "images.txt",
                  std::string(kColmapImageHeader) +
                      "1 0.70710678118654752 0 0.70710678118654752 0 1 2 3 1 view.jpg\n"
                      "\n");
  const std::vector<Camera> cameras = LoadColmapText(dir);
  ASSERT_EQ(cameras.size(), 1u);
  const Camera& c = cameras[0];
  EXPECT_EQ(c.name, "view.jpg");
  EXPECT_EQ(c.model, CameraModel::kPinhole);
  // By hand: R = Ry(90°), rows (0 0 1), (0 1 0), (−1 0 0).
  const double expected_rows[3][3] = {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      EXPECT_NEAR(c.world_to_camera[col][row], expected_rows[row][col], 1e-12)
          << "row " << row << " col " << col;
    }
  }
  // Rᵀ rows (0 0 −1), (0 1 0), (1 0 0); Rᵀ t = (−3, 2, 1); C = −Rᵀ t = (3, −2, −1).
  EXPECT_NEAR(c.position.x, 3.0, 1e-12);
  EXPECT_NEAR(c.position.y, -2.0, 1e-12);
  EXPECT_NEAR(c.position.z, -1.0, 1e-12);
  EXPECT_EQ(c.intrinsics.fx, 500.0);
  EXPECT_EQ(c.intrinsics.fy, 510.0);
  EXPECT_EQ(c.intrinsics.cx, 320.0);
  EXPECT_EQ(c.intrinsics.cy, 240.0);
  EXPECT_EQ(c.intrinsics.width, 640);
  EXPECT_EQ(c.intrinsics.height, 480);
  // The optical axis in the world is Rᵀ (0 0 1) = (−1, 0, 0): C + that is in view,
  // C minus it is behind.
  EXPECT_TRUE(c.ProjectsInside(glm::dvec3(2.0, -2.0, -1.0)));
  EXPECT_FALSE(c.ProjectsInside(glm::dvec3(4.0, -2.0, -1.0)));
}

TEST(Colmap, ModelsSortingEmptyPointsLinesAndMissingLastLine) {
  const std::string dir = test::ScratchDir();
  test::WriteFile(dir, "cameras.txt",
                  "# comment\n"
                  "\n"
                  "7 SIMPLE_PINHOLE 100 80 90 50 40\n"
                  "8 SIMPLE_RADIAL 200 100 150 100 50 0.01\r\n"  // CRLF tolerated
                  "  # indented comment\n"
                  "9 RADIAL 300 200 250 150 100 0.01 -0.002\n"
                  "10 OPENCV 400 300 410 420 200 150 0.1 0.2 0.001 0.002\n");
  // Image 5 has an empty POINTS2D line: if it were skipped as blank, image 3's
  // line would be taken for image 5's points. The last image has no points
  // line at all. Quaternion (2 0 0 0) normalises to the identity.
  test::WriteFile(dir, "images.txt",
                  std::string(kColmapImageHeader) +
                      "5 2 0 0 0 1 0 0 7 e.png\n"
                      "\n"
                      "3 1 0 0 0 0 1 0 8 c.png\n"
                      "10.5 20.5 -1 30.5 40.5 17\n"
                      "1 1 0 0 0 0 0 1 9 a.png\n"
                      "\n"
                      "4 1 0 0 0 0 0 0 10 d.png");
  const std::vector<Camera> cameras = LoadColmapText(dir);
  ASSERT_EQ(cameras.size(), 4u);
  EXPECT_EQ(cameras[0].name, "a.png");
  EXPECT_EQ(cameras[1].name, "c.png");
  EXPECT_EQ(cameras[2].name, "d.png");
  EXPECT_EQ(cameras[3].name, "e.png");

  // a.png: RADIAL f cx cy k1 k2, identity R, t = (0 0 1) → C = (0 0 −1).
  EXPECT_EQ(cameras[0].intrinsics.fx, 250.0);
  EXPECT_EQ(cameras[0].intrinsics.fy, 250.0);
  EXPECT_EQ(cameras[0].intrinsics.cx, 150.0);
  EXPECT_EQ(cameras[0].intrinsics.cy, 100.0);
  EXPECT_EQ(cameras[0].intrinsics.width, 300);
  EXPECT_EQ(cameras[0].intrinsics.height, 200);
  EXPECT_EQ(cameras[0].position, glm::dvec3(0.0, 0.0, -1.0));
  // c.png: SIMPLE_RADIAL f cx cy k.
  EXPECT_EQ(cameras[1].intrinsics.fx, 150.0);
  EXPECT_EQ(cameras[1].intrinsics.fy, 150.0);
  EXPECT_EQ(cameras[1].intrinsics.cx, 100.0);
  EXPECT_EQ(cameras[1].intrinsics.cy, 50.0);
  EXPECT_EQ(cameras[1].intrinsics.width, 200);
  EXPECT_EQ(cameras[1].position, glm::dvec3(0.0, -1.0, 0.0));
  // d.png: OPENCV fx fy cx cy k1 k2 p1 p2.
  EXPECT_EQ(cameras[2].intrinsics.fx, 410.0);
  EXPECT_EQ(cameras[2].intrinsics.fy, 420.0);
  EXPECT_EQ(cameras[2].intrinsics.cx, 200.0);
  EXPECT_EQ(cameras[2].intrinsics.cy, 150.0);
  EXPECT_EQ(cameras[2].intrinsics.width, 400);
  EXPECT_EQ(cameras[2].intrinsics.height, 300);
  // e.png: SIMPLE_PINHOLE f cx cy; quaternion (2 0 0 0) → identity; C = −t.
  EXPECT_EQ(cameras[3].intrinsics.fx, 90.0);
  EXPECT_EQ(cameras[3].intrinsics.fy, 90.0);
  EXPECT_EQ(cameras[3].intrinsics.cx, 50.0);
  EXPECT_EQ(cameras[3].intrinsics.cy, 40.0);
  EXPECT_EQ(cameras[3].position, glm::dvec3(-1.0, 0.0, 0.0));
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) {
      EXPECT_EQ(cameras[3].world_to_camera[col][row], col == row ? 1.0 : 0.0);
    }
  }
}

// Writes a COLMAP model and returns the InputError message of loading it.
std::string ColmapError(const std::string& dir, const std::string& cameras_txt,
                        const std::string& images_txt, const std::string& expected_file) {
  test::WriteFile(dir, "cameras.txt", cameras_txt);
  test::WriteFile(dir, "images.txt", images_txt);
  return InputErrorMessage(dir + "/" + expected_file, [&] { LoadColmapText(dir); });
}

TEST(Colmap, ACentreEmbreeCouldNotCastFromIsRefusedNamingTheLine) {
  const std::string dir = test::ScratchDir();
  for (const char* t : {"1.9e18 0 0", "0 0 -1e19", "0 2e6 0"}) {
    SCOPED_TRACE(t);
    const std::string message = ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n",
                                            std::string(kColmapImageHeader) + "1 1 0 0 0 " + t + " 1 a.png\n\n",
                                            "images.txt");
    EXPECT_EQ(message, dir + "/images.txt:4: the camera's centre (from TX TY TZ) is beyond 1e6 (the coordinate limit)");
  }
}

TEST(Colmap, MissingFiles) {
  const std::string dir = test::ScratchDir();
  EXPECT_EQ(InputErrorMessage(dir + "/cameras.txt", [&] { LoadColmapText(dir); }),
            dir + "/cameras.txt: missing file");
  test::WriteFile(dir, "cameras.txt", "1 PINHOLE 10 10 5 5 5 5\n");
  EXPECT_EQ(InputErrorMessage(dir + "/images.txt", [&] { LoadColmapText(dir); }),
            dir + "/images.txt: missing file");
}

TEST(Colmap, BadImageFieldCountNamesTheLine) {
  const std::string dir = test::ScratchDir();
  const std::string message =
      ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n",
                  std::string(kColmapImageHeader) +  // three comment lines
                      "1 1 0 0 0 0 0 0 1 a.png\n"
                      "\n"
                      "2 1 0 0 0 0 0\n",
                  "images.txt");
  EXPECT_EQ(message, dir +
                         "/images.txt:6: expected 10 fields (IMAGE_ID QW QX QY QZ TX TY TZ "
                         "CAMERA_ID NAME), got 7");
}

TEST(Colmap, UnknownCameraIdNamesTheLine) {
  const std::string dir = test::ScratchDir();
  const std::string message = ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n",
                                          "1 1 0 0 0 0 0 0 1 a.png\n"
                                          "\n"
                                          "2 1 0 0 0 0 0 0 4 b.png\n"
                                          "\n",
                                          "images.txt");
  EXPECT_CONTAINS(message, "images.txt:3: ");
  EXPECT_CONTAINS(message, "unknown CAMERA_ID 4");
}

TEST(Colmap, UnsupportedModelNamesTheLine) {
  const std::string dir = test::ScratchDir();
  const std::string message = ColmapError(dir,
                                          std::string(kColmapCameraHeader) +
                                              "1 PINHOLE 10 10 5 5 5 5\n"
                                              "2 FULL_OPENCV 10 10 5 5 5 5 0 0 0 0 0 0 0 0\n",
                                          "1 1 0 0 0 0 0 0 1 a.png\n\n", "cameras.txt");
  EXPECT_CONTAINS(message, "cameras.txt:5: ");
  EXPECT_CONTAINS(message, "FULL_OPENCV");
}

TEST(Colmap, NumbersFollowTheTextGrammar) {
  // docs/scenes.md, "Numbers in text files and arguments": a leading '+' is
  // a sign (from_chars alone refused it); hexadecimal and inf are errors.
  const std::string dir = test::ScratchDir();
  test::WriteFile(dir, "cameras.txt", "+1 PINHOLE +10 10 +5.0 5 5 5\n");
  test::WriteFile(dir, "images.txt", "1 +1 0 0 0 +0.5 0 0 +1 a.png\n\n");
  const std::vector<Camera> cameras = LoadColmapText(dir);
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_EQ(cameras[0].intrinsics.width, 10);
  EXPECT_EQ(cameras[0].intrinsics.fx, 5.0);
  // R = I, t = (0.5, 0, 0): C = −Rᵀt = (−0.5, 0, 0).
  EXPECT_EQ(cameras[0].position, glm::dvec3(-0.5, 0.0, 0.0));
  const std::string image = "1 1 0 0 0 0 0 0 1 a.png\n\n";
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 0x10 5 5 5\n", image, "cameras.txt"),
                  "cameras.txt:1: parameter 1 of PINHOLE is not a finite number: '0x10'");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n", "1 1 0 0 0 inf 0 0 1 a.png\n\n", "images.txt"),
                  "images.txt:1: TX is not a finite number: 'inf'");
  EXPECT_CONTAINS(ColmapError(dir, "0x1 PINHOLE 10 10 5 5 5 5\n", image, "cameras.txt"),
                  "cameras.txt:1: CAMERA_ID must be a non-negative integer, got '0x1'");
}

TEST(Colmap, OtherErrorsNameTheLine) {
  const std::string dir = test::ScratchDir();
  const std::string image = "1 1 0 0 0 0 0 0 1 a.png\n\n";
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 5\n", image, "cameras.txt"),
                  "cameras.txt:1: PINHOLE expects 4 parameters");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10\n", image, "cameras.txt"), "cameras.txt:1: ");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n1 PINHOLE 10 10 5 5 5 5\n", image,
                              "cameras.txt"),
                  "cameras.txt:2: duplicate CAMERA_ID 1");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 0 10 5 5 5 5\n", image, "cameras.txt"),
                  "cameras.txt:1: WIDTH");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 nan 5\n", image, "cameras.txt"),
                  "cameras.txt:1: ");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n",
                              "1 1 0 0 0 0 0 0 1 a.png\n\n1 1 0 0 0 0 0 0 1 b.png\n\n",
                              "images.txt"),
                  "images.txt:3: duplicate IMAGE_ID 1");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n", "1 0 0 0 0 0 0 0 1 a.png\n\n",
                              "images.txt"),
                  "images.txt:1: quaternion");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n", "1 1 0 0 0 1e999 0 0 1 a.png\n\n",
                              "images.txt"),
                  "images.txt:1: TX is not a finite number");
  // Image 1 lost its POINTS2D line: image 2's line is read as points.
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n",
                              "1 1 0 0 0 0 0 0 1 a.png\n2 1 0 0 0 0 0 0 1 b.png\n\n",
                              "images.txt"),
                  "images.txt:2: POINTS2D");
  EXPECT_CONTAINS(ColmapError(dir, "1 PINHOLE 10 10 5 5 5 5\n", "# nothing\n", "images.txt"),
                  "no images");
}


// Distortion and photo names: what COLMAP's files say, read back exactly;
// the writer's output read by the reader gives the same cameras.
TEST(Colmap, DistortionAndPhotoNamesAreRead) {
  const std::string dir = test::ScratchDir();
  test::WriteFile(dir, "cameras.txt",
                  "1 SIMPLE_RADIAL 200 100 150 100 50 0.01\n"
                  "2 RADIAL 300 200 250 150 100 0.01 -0.002\n"
                  "3 OPENCV 400 300 410 420 200 150 0.1 0.2 0.001 0.002\n");
  test::WriteFile(dir, "images.txt",
                  "1 1 0 0 0 0 0 0 1 a.png\n\n2 1 0 0 0 0 0 0 2 b.png\n\n3 1 0 0 0 0 0 0 3 sub/c.jpg\n\n");
  const std::vector<Camera> cameras = LoadColmapText(dir);
  ASSERT_EQ(cameras.size(), 3u);
  EXPECT_EQ(cameras[0].photo, "a.png");
  EXPECT_EQ(cameras[2].photo, "sub/c.jpg");
  EXPECT_EQ(cameras[0].intrinsics.distortion.model, DistortionModel::kSimpleRadial);
  EXPECT_EQ(cameras[0].intrinsics.distortion.k1, 0.01);
  EXPECT_EQ(cameras[1].intrinsics.distortion.model, DistortionModel::kRadial);
  EXPECT_EQ(cameras[1].intrinsics.distortion.k2, -0.002);
  const LensDistortion& opencv = cameras[2].intrinsics.distortion;
  EXPECT_EQ(opencv.model, DistortionModel::kOpenCv);
  EXPECT_EQ(opencv.k1, 0.1);
  EXPECT_EQ(opencv.k2, 0.2);
  EXPECT_EQ(opencv.p1, 0.001);
  EXPECT_EQ(opencv.p2, 0.002);
}

TEST(Colmap, WrittenModelReadsBackAsTheSameCameras) {
  std::vector<Camera> cameras;
  for (int k = 0; k < 4; ++k) {
    Camera camera;
    camera.name = "cam" + std::to_string(k);
    camera.photo = "view_" + std::to_string(k) + ".png";
    camera.model = CameraModel::kPinhole;
    camera.position = {0.3 * k, -1.0 + k, 1.5};
    // A rotation about z by 40k degrees, then about x by 10 degrees.
    const double a = 0.698 * k, b = 0.1745;
    const glm::dmat3 rz(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
    const glm::dmat3 rx(1, 0, 0, 0, std::cos(b), std::sin(b), 0, -std::sin(b), std::cos(b));
    camera.world_to_camera = rx * rz;
    camera.intrinsics = {500.0, k == 3 ? 510.0 : 500.0, 320.0, 240.0, 640, 480, {}};
    camera.intrinsics.distortion.model = static_cast<DistortionModel>(k);  // none, simple radial, radial, opencv
    camera.intrinsics.distortion.k1 = k > 0 ? 0.01 * k : 0.0;
    camera.intrinsics.distortion.k2 = k > 1 ? -0.003 : 0.0;
    camera.intrinsics.distortion.p1 = k > 2 ? 0.0004 : 0.0;
    cameras.push_back(camera);
  }
  const std::string dir = test::ScratchDir() + "/model";
  WriteColmapText(dir, cameras);
  const std::vector<Camera> read = LoadColmapText(dir);
  ASSERT_EQ(read.size(), cameras.size());
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    EXPECT_EQ(read[k].photo, cameras[k].photo);
    for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(read[k].position[axis], cameras[k].position[axis], 1e-12);
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(read[k].world_to_camera[c][r], cameras[k].world_to_camera[c][r], 1e-12);
    }
    EXPECT_EQ(read[k].intrinsics.fy, cameras[k].intrinsics.fy);
    EXPECT_EQ(read[k].intrinsics.distortion.model, cameras[k].intrinsics.distortion.model);
    EXPECT_EQ(read[k].intrinsics.distortion.k1, cameras[k].intrinsics.distortion.k1);
    EXPECT_EQ(read[k].intrinsics.distortion.k2, cameras[k].intrinsics.distortion.k2);
    EXPECT_EQ(read[k].intrinsics.distortion.p1, cameras[k].intrinsics.distortion.p1);
  }
  Camera omni;
  omni.name = "pano";
  const std::string message = test::InputErrorMessage(dir, [&] { WriteColmapText(dir + "/omni", {omni}); });
  EXPECT_NE(message.find("omnidirectional"), std::string::npos) << message;
}

TEST(CameraJson, DistortionAndPhotoRoundTrip) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "cameras.json", R"({"cameras": [
    {"name": "a", "position": [1, 2, 3], "photo": "a.png"},
    {"name": "b", "position": [0, 0, 1], "model": "pinhole", "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 100, "fy": 100, "cx": 50, "cy": 40, "width": 100, "height": 80,
                    "distortion": {"model": "opencv", "k1": 0.1, "k2": -0.01, "p1": 0.001, "p2": 0.002}}}]})");
  const std::vector<Camera> cameras = LoadCamerasJson(path);
  EXPECT_EQ(cameras[0].photo, "a.png");
  EXPECT_EQ(cameras[1].intrinsics.distortion.model, DistortionModel::kOpenCv);
  EXPECT_EQ(cameras[1].intrinsics.distortion.p2, 0.002);
  WriteCamerasJson(dir + "/again.json", cameras);
  const std::vector<Camera> again = LoadCamerasJson(dir + "/again.json");
  EXPECT_EQ(again[0].photo, "a.png");
  EXPECT_EQ(again[1].intrinsics.distortion.k2, -0.01);
  EXPECT_EQ(again[1].intrinsics.distortion.p1, 0.001);

  const std::string bad = test::WriteFile(dir, "bad.json", R"({"cameras": [
    {"position": [0, 0, 1], "model": "pinhole", "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 100, "fy": 100, "cx": 50, "cy": 40, "width": 100, "height": 80,
                    "distortion": {"model": "fisheye", "k1": 0.1}}}]})");
  const std::string message = test::InputErrorMessage(bad, [&] { LoadCamerasJson(bad); });
  EXPECT_NE(message.find("fisheye"), std::string::npos) << message;
  const std::string extra = test::WriteFile(dir, "extra.json", R"({"cameras": [
    {"position": [0, 0, 1], "model": "pinhole", "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "intrinsics": {"fx": 100, "fy": 100, "cx": 50, "cy": 40, "width": 100, "height": 80,
                    "distortion": {"model": "simple_radial", "k1": 0.1, "p1": 0.01}}}]})");
  const std::string extra_message = test::InputErrorMessage(extra, [&] { LoadCamerasJson(extra); });
  EXPECT_NE(extra_message.find("opencv"), std::string::npos) << extra_message;
}


// A COLMAP binary model written here byte by byte from COLMAP's layout
// (ReadCamerasBinary / ReadImagesBinary), against the same model as text.
class ColmapBinaryWriter {
 public:
  template <typename T>
  void Put(T value) {
    const char* bytes = reinterpret_cast<const char*>(&value);
    data_.append(bytes, sizeof(T));
  }
  void PutString(const std::string& text) { data_.append(text.c_str(), text.size() + 1); }
  const std::string& Data() const { return data_; }

 private:
  std::string data_;
};

TEST(Colmap, BinaryModelReadsAsTheSameCamerasAsText) {
  const std::string dir = test::ScratchDir();
  const std::string text_dir = dir + "/text", binary_dir = dir + "/binary";
  fs::create_directories(text_dir);
  fs::create_directories(binary_dir);
  test::WriteFile(text_dir, "cameras.txt", "3 SIMPLE_RADIAL 200 100 150 100 50 0.01\n7 OPENCV 400 300 410 420 200 150 0.1 0.2 0.001 0.002\n");
  test::WriteFile(text_dir, "images.txt",
                  "9 0.9 0.1 -0.3 0.2 1 2 3 7 b.png\n0 0 0\n"
                  "4 1 0 0 0 -1 0.5 2 3 a.png\n\n");
  ColmapBinaryWriter cameras;
  cameras.Put<std::uint64_t>(2);
  cameras.Put<std::uint32_t>(3);
  cameras.Put<std::int32_t>(2);  // SIMPLE_RADIAL
  cameras.Put<std::uint64_t>(200);
  cameras.Put<std::uint64_t>(100);
  for (double p : {150.0, 100.0, 50.0, 0.01}) cameras.Put(p);
  cameras.Put<std::uint32_t>(7);
  cameras.Put<std::int32_t>(4);  // OPENCV
  cameras.Put<std::uint64_t>(400);
  cameras.Put<std::uint64_t>(300);
  for (double p : {410.0, 420.0, 200.0, 150.0, 0.1, 0.2, 0.001, 0.002}) cameras.Put(p);
  test::WriteFile(binary_dir, "cameras.bin", cameras.Data());
  ColmapBinaryWriter images;
  images.Put<std::uint64_t>(2);
  images.Put<std::uint32_t>(9);
  for (double v : {0.9, 0.1, -0.3, 0.2, 1.0, 2.0, 3.0}) images.Put(v);
  images.Put<std::uint32_t>(7);
  images.PutString("b.png");
  images.Put<std::uint64_t>(1);
  images.Put(0.0), images.Put(0.0), images.Put<std::int64_t>(0);
  images.Put<std::uint32_t>(4);
  for (double v : {1.0, 0.0, 0.0, 0.0, -1.0, 0.5, 2.0}) images.Put(v);
  images.Put<std::uint32_t>(3);
  images.PutString("a.png");
  images.Put<std::uint64_t>(0);
  test::WriteFile(binary_dir, "images.bin", images.Data());

  const std::vector<Camera> text = LoadColmapModel(text_dir);
  const std::vector<Camera> binary = LoadColmapModel(binary_dir);
  ASSERT_EQ(binary.size(), 2u);
  ASSERT_EQ(text.size(), 2u);
  EXPECT_EQ(binary[0].photo, "a.png");  // IMAGE_ID order: 4 before 9
  EXPECT_EQ(binary[1].photo, "b.png");
  // Identity rotation, t = (−1, 0.5, 2): C = −t.
  EXPECT_EQ(binary[0].position, glm::dvec3(1.0, -0.5, -2.0));
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(binary[k].position, text[k].position);
    EXPECT_EQ(binary[k].world_to_camera, text[k].world_to_camera);
    EXPECT_EQ(binary[k].intrinsics.fx, text[k].intrinsics.fx);
    EXPECT_EQ(binary[k].intrinsics.cy, text[k].intrinsics.cy);
    EXPECT_EQ(binary[k].intrinsics.distortion.model, text[k].intrinsics.distortion.model);
    EXPECT_EQ(binary[k].intrinsics.distortion.p2, text[k].intrinsics.distortion.p2);
  }

  // Truncated, an unsupported model, a file given for the folder.
  test::WriteFile(binary_dir, "images.bin", images.Data().substr(0, images.Data().size() - 5));
  EXPECT_NE(test::InputErrorMessage(binary_dir + "/images.bin", [&] { LoadColmapModel(binary_dir); }).find("truncated"),
            std::string::npos);
  std::string fisheye = cameras.Data();
  fisheye[8 + 4] = 5;  // the first camera's MODEL_ID: OPENCV_FISHEYE
  test::WriteFile(binary_dir, "cameras.bin", fisheye);
  const std::string model = test::InputErrorMessage(binary_dir + "/cameras.bin", [&] { LoadColmapModel(binary_dir); });
  EXPECT_NE(model.find("unsupported camera model OPENCV_FISHEYE (supported: SIMPLE_PINHOLE"), std::string::npos) << model;
  const std::string file = test::InputErrorMessage(text_dir + "/images.txt", [&] { LoadColmapModel(text_dir + "/images.txt"); });
  EXPECT_NE(file.find("give the folder"), std::string::npos) << file;
  EXPECT_NE(test::InputErrorMessage(dir, [&] { LoadColmapModel(dir); }).find("no COLMAP model here"), std::string::npos);
}

}  // namespace
}  // namespace gf
