// guidefield scene --truth, render, truth and rephoto run as a user would.
// The end-to-end check: photographs rendered from the truth scene at known
// poses, written as a COLMAP model, give the same rows and statistics
// through rephoto (COLMAP files → cameras → leave-one-out) as through
// truth on the same poses (the scene's own path), two routes through
// different inputs to one answer.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "scene_fixtures.h"
#include <glm/matrix.hpp>

#include "guidefield/scene/camera.h"
#include "guidefield/scene/mesh.h"
#include "guidefield/scene/view.h"
#include "test_util.h"

namespace gf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class ValidationCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* root_env = std::getenv("GF_TEST_TMP");
    const fs::path root = root_env ? fs::path(root_env) : fs::temp_directory_path() / "guidefield_tests";
    dir_ = (root / ("validation_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    scene_result_ = RunCli(dir_, "scene bathhouse --truth --photo-width 256 --photo-height 128 --supersample 1 --out " +
                                     Quote(dir_ + "/bathhouse"));
    scene_path_ = dir_ + "/bathhouse/scene.json";
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  void SetUp() override { ASSERT_EQ(scene_result_.code, 0) << scene_result_.err; }

  static std::string dir_, scene_path_;
  static Result scene_result_;
};
std::string ValidationCli::dir_;
std::string ValidationCli::scene_path_;
Result ValidationCli::scene_result_;

json ReadJson(const std::string& path) { return json::parse(test::ReadFile(path)); }

TEST_F(ValidationCli, SceneWithTruthWroteTheTruthAndOnePhotoPerCamera) {
  const json scene = ReadJson(scene_path_);
  EXPECT_EQ(scene.at("photos"), "photos");
  EXPECT_EQ(scene.at("truth"), "truth.json");
  const json truth = ReadJson(dir_ + "/bathhouse/truth.json");
  EXPECT_EQ(truth.at("texture"), "bathhouse");
  EXPECT_TRUE(fs::is_regular_file(dir_ + "/bathhouse/truth_mesh.ply"));
  const json cameras = ReadJson(dir_ + "/bathhouse/cameras.json");
  ASSERT_EQ(cameras.at("cameras").size(), 44u);  // the bathhouse's 44 cameras (bathhouse.h)
  for (const json& camera : cameras.at("cameras")) {
    EXPECT_TRUE(fs::is_regular_file(dir_ + "/bathhouse/photos/" + camera.at("photo").get<std::string>()));
  }
}

TEST_F(ValidationCli, RenderWritesTheViewTheTruthAndTheError) {
  const std::string out = dir_ + "/render/view.png";
  const Result r = RunCli(dir_, "render --scene " + Quote(scene_path_) +
                                    " --pose 3,3,200 --width 64 --height 48 --texture nearest --with-truth --out " +
                                    Quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"view.png", "view_truth.png", "view_error.png"}) {
    EXPECT_TRUE(fs::is_regular_file(dir_ + "/render/" + name)) << name;
  }
  EXPECT_CONTAINS(r.out, "coverage");

  EXPECT_CLEAN_FAILURE(RunCli(dir_, "render --scene " + Quote(scene_path_) + " --pose 3,3,0 --texture 44 --out " +
                                        Quote(dir_ + "/render/bad.png")));
  // A scene whose photo folder is empty: the missing photo is named, nothing written.
  json scene = ReadJson(scene_path_);
  scene["mesh"] = dir_ + "/bathhouse/mesh.ply";
  scene["cameras"] = dir_ + "/bathhouse/cameras.json";
  scene["photos"] = dir_ + "/no_photos";
  scene["truth"] = dir_ + "/bathhouse/truth.json";
  const std::string broken = test::WriteFile(dir_, "broken.json", scene.dump());
  const Result missing = RunCli(dir_, "render --scene " + Quote(broken) + " --pose 3,3,0 --out " +
                                          Quote(dir_ + "/render/missing.png"));
  EXPECT_CLEAN_FAILURE(missing);
  EXPECT_CONTAINS(missing.err, dir_ + "/no_photos/img_000.png");
  EXPECT_FALSE(fs::exists(dir_ + "/render/missing.png"));
}

TEST_F(ValidationCli, TruthSummaryHasEveryStatisticForBothMetrics) {
  const std::string out = dir_ + "/truth";
  const Result r = RunCli(dir_, "truth --scene " + Quote(scene_path_) +
                                    " --poses 3 --seed 5 --width 48 --height 36 --supersample 1 --out " + Quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const json summary = ReadJson(out + "/summary.json");
  EXPECT_EQ(summary.at("poses"), 3);
  EXPECT_EQ(summary.at("rows"), 3 * 44);
  for (const char* metric : {"eq1", "eq2"}) {
    for (const char* error : {"mae", "ncc"}) {
      const json& s = summary.at(metric).at(error);
      for (const char* key : {"spearman_pooled", "spearman_within_pose", "ause", "sparsification",
                              "argmin_beats_nearest", "mean_error_argmin", "mean_error_nearest", "mean_error_best"}) {
        EXPECT_TRUE(s.contains(key)) << metric << "." << error << "." << key;
      }
      // The oracle texture is the best there is: argmin can only match it.
      EXPECT_LE(s.at("mean_error_best").get<double>(), s.at("mean_error_argmin").get<double>() + 1e-12);
    }
  }
  // One header and one row per pose and texture.
  std::ifstream csv(out + "/truth.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1 + 3 * 44);
}

// Rows of a truth.csv by (view, texture): Φ_c (Eq. 2), MAE, coverage.
std::map<std::pair<int, int>, std::vector<double>> ReadRows(const std::string& path) {
  std::map<std::pair<int, int>, std::vector<double>> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header: view,label,t,x,y,theta,texture,phi_eq1,phi_eq2,mae,ncc_error,coverage,...
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string field; std::getline(s, field, ',');) f.push_back(field);
    rows[{std::stoi(f[0]), std::stoi(f[6])}] = {std::stod(f[8]), std::stod(f[9]), std::stod(f[11])};
  }
  return rows;
}

TEST_F(ValidationCli, RephotoOnARenderedColmapModelAgreesWithTruthOnTheSamePoses) {
  const int w = 64, h = 48;
  const std::vector<Pose> poses = {{1.6, 1.6, 45}, {3.0, 1.3, 100}, {4.4, 1.6, 135},
                                   {4.4, 4.4, 225}, {3.0, 4.5, 260}, {1.6, 4.4, 315}};
  // The photos: true views at the poses (render --with-truth writes them).
  const std::string images = dir_ + "/colmap_images";
  std::vector<Camera> cameras;
  std::ostringstream trajectory;
  trajectory << "t,x,y,theta\n";
  ViewSettings view;
  view.width = w;
  view.height = h;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Pose& p = poses[k];
    std::ostringstream pose;
    pose << p.x_m << ',' << p.y_m << ',' << p.theta_deg;
    const Result r = RunCli(dir_, "render --scene " + Quote(scene_path_) + " --pose " + pose.str() + " --width " +
                                      std::to_string(w) + " --height " + std::to_string(h) + " --with-truth --out " +
                                      Quote(images + "/v" + std::to_string(k) + ".png"));
    ASSERT_EQ(r.code, 0) << r.err;
    Camera camera = PoseCamera(p, 1.5, view);  // the scene's eye height
    camera.photo = "v" + std::to_string(k) + "_truth.png";
    cameras.push_back(camera);
    trajectory << k << ',' << pose.str() << '\n';
  }
  const std::string colmap = dir_ + "/colmap";
  WriteColmapText(colmap, cameras);
  const std::string trajectory_path = test::WriteFile(dir_, "poses.csv", trajectory.str());
  // The same photos as a scene with the truth, for `truth`.
  const json scene = {{"mesh", dir_ + "/bathhouse/mesh.ply"}, {"cameras", colmap}, {"photos", images},
                      {"truth", dir_ + "/bathhouse/truth.json"}, {"view", {{"width", w}, {"height", h}}}};
  const std::string pinhole_scene = test::WriteFile(dir_, "pinhole_scene.json", scene.dump());

  const Result truth = RunCli(dir_, "truth --scene " + Quote(pinhole_scene) + " --trajectory " +
                                        Quote(trajectory_path) + " --leave-one-out --width 64 --height 48 --out " +
                                        Quote(dir_ + "/t"));
  ASSERT_EQ(truth.code, 0) << truth.err;
  const Result rephoto = RunCli(dir_, "rephoto --colmap " + Quote(colmap) + " --images " + Quote(images) +
                                          " --mesh " + Quote(dir_ + "/bathhouse/mesh.ply") + " --max-width 64 --out " +
                                          Quote(dir_ + "/r"));
  ASSERT_EQ(rephoto.code, 0) << rephoto.err;

  const auto truth_rows = ReadRows(dir_ + "/t/truth.csv");
  const auto rephoto_rows = ReadRows(dir_ + "/r/truth.csv");
  ASSERT_EQ(truth_rows.size(), poses.size() * (poses.size() - 1));  // every pose, every other camera
  ASSERT_EQ(rephoto_rows.size(), truth_rows.size());
  for (const auto& [key, t] : truth_rows) {
    ASSERT_TRUE(rephoto_rows.count(key)) << key.first << ", " << key.second;
    const std::vector<double>& r = rephoto_rows.at(key);
    EXPECT_NEAR(r[0], t[0], 2e-3) << "phi, view " << key.first << " texture " << key.second;
    // The held-out photo is the true view rounded to 8 bits (sRGB): ~1e−3 in linear RGB.
    EXPECT_NEAR(r[1], t[1], 2e-3) << "error, view " << key.first << " texture " << key.second;
    EXPECT_NEAR(r[2], t[2], 0.02) << "coverage, view " << key.first << " texture " << key.second;
  }
  const json ts = ReadJson(dir_ + "/t/summary.json"), rs = ReadJson(dir_ + "/r/summary.json");
  for (const char* metric : {"eq1", "eq2"}) {
    const json &a = ts.at(metric).at("mae"), &b = rs.at(metric).at("mae");
    EXPECT_NEAR(a.at("spearman_pooled").get<double>(), b.at("spearman_pooled").get<double>(), 0.05) << metric;
    EXPECT_NEAR(a.at("mean_error_argmin").get<double>(), b.at("mean_error_argmin").get<double>(), 2e-3) << metric;
    EXPECT_NEAR(a.at("mean_error_best").get<double>(), b.at("mean_error_best").get<double>(), 2e-3) << metric;
    EXPECT_NEAR(a.at("argmin_beats_nearest").get<double>(), b.at("argmin_beats_nearest").get<double>(), 1e-9);
  }

  // Bad input, each one line naming the file, and no summary written.
  const std::string bad_images = dir_ + "/bad_images";
  fs::create_directories(bad_images);
  for (std::size_t k = 1; k < poses.size(); ++k) {
    fs::copy_file(images + "/" + cameras[k].photo, bad_images + "/" + cameras[k].photo);
  }
  const Result missing = RunCli(dir_, "rephoto --colmap " + Quote(colmap) + " --images " + Quote(bad_images) +
                                          " --mesh " + Quote(dir_ + "/bathhouse/mesh.ply") + " --out " +
                                          Quote(dir_ + "/r_missing"));
  EXPECT_CLEAN_FAILURE(missing);
  EXPECT_CONTAINS(missing.err, bad_images + "/v0_truth.png");
  EXPECT_FALSE(fs::exists(dir_ + "/r_missing/summary.json"));
  // A photo of another size than cameras.txt says.
  fs::copy_file(images + "/v0_truth.png", bad_images + "/v0_truth.png");
  std::string text = test::ReadFile(colmap + "/cameras.txt");
  const std::size_t at = text.find("PINHOLE 64 48");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "PINHOLE 80 60");
  const std::string resized = dir_ + "/colmap_resized";
  fs::create_directories(resized);
  test::WriteFile(resized, "cameras.txt", text);
  fs::copy_file(colmap + "/images.txt", resized + "/images.txt");
  const Result size = RunCli(dir_, "rephoto --colmap " + Quote(resized) + " --images " + Quote(bad_images) +
                                       " --mesh " + Quote(dir_ + "/bathhouse/mesh.ply") + " --out " +
                                       Quote(dir_ + "/r_size"));
  EXPECT_CLEAN_FAILURE(size);
  EXPECT_CONTAINS(size.err, "v0_truth.png: image is 64 x 48 pixels but camera 0");
  EXPECT_CONTAINS(size.err, "80 x 60");
  EXPECT_FALSE(fs::exists(dir_ + "/r_size/summary.json"));
  // A camera model it cannot project.
  text.replace(at, 13, "FISHEYE 64 48");
  const std::string fisheye = dir_ + "/colmap_fisheye";
  fs::create_directories(fisheye);
  test::WriteFile(fisheye, "cameras.txt", text);
  fs::copy_file(colmap + "/images.txt", fisheye + "/images.txt");
  const Result model = RunCli(dir_, "rephoto --colmap " + Quote(fisheye) + " --images " + Quote(images) + " --mesh " +
                                        Quote(dir_ + "/bathhouse/mesh.ply") + " --out " + Quote(dir_ + "/r_model"));
  EXPECT_CLEAN_FAILURE(model);
  EXPECT_CONTAINS(model.err, fisheye + "/cameras.txt:3: unsupported camera model 'FISHEYE'");
}

}  // namespace
}  // namespace gf

namespace gf {
namespace {

// A reconstruction as COLMAP leaves it: the bathhouse's mesh and eight pinhole
// cameras moved into a frame with +y down, 5 units per metre and an offset.
// `guidefield import --camera-height 1.5` must bring it back to a scene the
// other commands take as it is.
TEST_F(ValidationCli, SimplifyWritesACoarserSceneThatRecordsTheBoundAndTheCheck) {
  const std::string out = dir_ + "/simplified";
  const Result r = RunCli(dir_, "simplify --scene " + Quote(scene_path_) + " --check-poses 4 --seed 3 --out " + Quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const json scene = ReadJson(out + "/scene.json");
  ASSERT_TRUE(scene.contains("simplification"));
  const json& record = scene.at("simplification");
  const std::size_t before = Mesh::Load(dir_ + "/bathhouse/mesh.ply").FaceCount();
  const std::size_t after = Mesh::Load(out + "/mesh.ply").FaceCount();
  EXPECT_EQ(record.at("faces_before").get<std::size_t>(), before);
  EXPECT_EQ(record.at("faces_after").get<std::size_t>(), after);
  EXPECT_LT(after, before);
  EXPECT_EQ(record.at("check").at("poses").get<int>(), 4);
  EXPECT_GE(record.at("check").at("max_abs_phi_change").get<double>(),
            record.at("check").at("mean_abs_phi_change").get<double>());
  // The simplified scene is a scene every command takes.
  const Result eval = RunCli(dir_, "eval --scene " + Quote(out + "/scene.json") + " --pose 3,3,0");
  EXPECT_EQ(eval.code, 0) << eval.err;
  // A bound out of range: one line, nothing written.
  const std::string refused = dir_ + "/not_simplified";
  const Result bad = RunCli(dir_, "simplify --scene " + Quote(scene_path_) + " --pixels 0 --out " + Quote(refused));
  EXPECT_CLEAN_FAILURE(bad);
  EXPECT_NE(bad.err.find("--pixels"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(refused + "/scene.json"));
}

TEST_F(ValidationCli, ImportedColmapModelWorksWithSliceAndSimulate) {
  const glm::dmat3 to_model(1, 0, 0, 0, 0, 1, 0, -1, 0);  // columns: x→x, y→z, z→−y
  const auto model_point = [&](const glm::dvec3& p) { return 5.0 * (to_model * p) + glm::dvec3(2.0, 9.0, -4.0); };
  std::vector<Camera> cameras = test::PinholeBathhouseCameras(1.5, 64, 48);
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    Camera& camera = cameras[k];
    camera.position = model_point(camera.position);
    camera.world_to_camera = camera.world_to_camera * glm::transpose(to_model);
    camera.photo = "p" + std::to_string(k) + ".png";
  }
  const std::string model = dir_ + "/import_model";
  WriteColmapText(model, cameras);
  // The mesh in the model's frame, as PLY.
  const Mesh mesh = Mesh::Load(dir_ + "/bathhouse/mesh.ply");
  std::vector<glm::vec3> vertices;
  for (const glm::vec3& v : mesh.Vertices()) vertices.emplace_back(model_point(glm::dvec3(v)));
  std::vector<glm::uvec3> triangles = mesh.Triangles();
  Mesh::FromTriangles(std::move(vertices), std::move(triangles)).WritePly(model + "/mesh.ply");

  const std::string out = dir_ + "/imported";
  const Result import = RunCli(dir_, "import --colmap " + Quote(model) + " --mesh " + Quote(model + "/mesh.ply") +
                                         " --camera-height 1.5 --out " + Quote(out));
  ASSERT_EQ(import.code, 0) << import.err;
  EXPECT_CONTAINS(import.out, "up axis     (0.0000, -1.0000, 0.0000)");
  const json scene = ReadJson(out + "/scene.json");
  EXPECT_NEAR(scene.at("import").at("metres_per_unit").get<double>(), 0.2, 0.001);
  EXPECT_NEAR(scene.at("eye_height").get<double>(), 1.5, 1e-6);

  const Result slice = RunCli(dir_, "slice --scene " + Quote(out + "/scene.json") + " --theta 0 --out " +
                                        Quote(out + "/slice.png"));
  EXPECT_EQ(slice.code, 0) << slice.err;
  // The paper's Scene 1 starts outside this scene's frame: refused, with the way out.
  const Result scene1 = RunCli(dir_, "simulate --scene " + Quote(out + "/scene.json") + " --scenario scene1 --out " +
                                         Quote(out + "/s1"));
  EXPECT_CLEAN_FAILURE(scene1);
  EXPECT_CONTAINS(scene1.err, "--start");
  const std::string walk = test::WriteFile(dir_, "walk.csv", "t,vx,vy,omega\n0,0.4,0,0\n1,0.4,0.1,5\n2,0,0.4,0\n");
  const Result simulate = RunCli(dir_, "simulate --scene " + Quote(out + "/scene.json") + " --scenario " +
                                           Quote(walk) + " --start 0,0,0 --out " + Quote(out + "/walk"));
  ASSERT_EQ(simulate.code, 0) << simulate.err;
  EXPECT_TRUE(fs::is_regular_file(out + "/walk/trajectory.csv"));
  EXPECT_CONTAINS(simulate.err, "scaled to this field");  // the default preset says what alpha it chose
}

}  // namespace
}  // namespace gf
