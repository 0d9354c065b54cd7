// The guidefield tool run as a user would: through the shell, with stdout and
// stderr captured in files.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "test_util.h"

namespace gf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

bool HasPngSignature(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char bytes[8] = {};
  in.read(bytes, 8);
  return in.gcount() == 8 && std::string(bytes, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}



TEST(CliHelp, TopLevelHelp) {
  const std::string dir = test::ScratchDir();
  const Result r = RunCli(dir, "--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_CONTAINS(r.out, "Usage: guidefield");
  for (const char* command : {"scene", "eval", "view", "slice", "demo", "render", "truth", "rephoto"}) {
    EXPECT_CONTAINS(r.out, command);
  }
}

TEST(CliHelp, EverySubcommandHasHelp) {
  const std::string dir = test::ScratchDir();
  const std::pair<const char*, const char*> commands[] = {
      {"scene", "--out"}, {"eval", "--pose"}, {"view", "--texture"}, {"slice", "--min-theta"}, {"demo", "--out"},
      {"render", "--with-truth"}, {"truth", "--leave-one-out"}, {"rephoto", "--rescaled-photos"},
      {"lattice", "--no-reversal"}};
  for (const auto& [command, option] : commands) {
    SCOPED_TRACE(command);
    const Result r = RunCli(dir, std::string(command) + " --help");
    EXPECT_EQ(r.code, 0);
    EXPECT_CONTAINS(r.out, std::string("Usage: guidefield ") + command);
    EXPECT_CONTAINS(r.out, option);
  }
}

TEST(CliHelp, NoSubcommandFails) {
  const std::string dir = test::ScratchDir();
  EXPECT_CLEAN_FAILURE(RunCli(dir, ""));
  EXPECT_CLEAN_FAILURE(RunCli(dir, "frobnicate"));
  EXPECT_CLEAN_FAILURE(RunCli(dir, "eval --pose 1,2,3"));  // --scene is required
}

TEST(CliScene, UnknownKindFails) {
  const std::string dir = test::ScratchDir();
  const Result r = RunCli(dir, "scene castle --out " + Quote(dir + "/castle"));
  EXPECT_CLEAN_FAILURE(r);
  EXPECT_CONTAINS(r.err, "castle");
  EXPECT_FALSE(fs::exists(dir + "/castle/scene.json"));
}

// The reference scene, made once per test process.
class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* root_env = std::getenv("GF_TEST_TMP");
    const fs::path root = root_env ? fs::path(root_env) : fs::temp_directory_path() / "guidefield_tests";
    scene_dir_ = (root / ("cli_scene_" + std::to_string(::getpid()))).string();
    fs::remove_all(scene_dir_);
    fs::create_directories(scene_dir_);
    scene_result_ = RunCli(scene_dir_, "scene bathhouse --out " + Quote(scene_dir_ + "/bathhouse"));
    scene_path_ = scene_dir_ + "/bathhouse/scene.json";
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(scene_dir_, ec);
  }
  void SetUp() override {
    ASSERT_EQ(scene_result_.code, 0) << scene_result_.err;
    ASSERT_TRUE(fs::is_regular_file(scene_path_));
  }

  static json Eval(const std::string& dir, const std::string& extra) {
    const Result r = RunCli(dir, "eval --scene " + Quote(scene_path_) + " --json " + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(IsOneLine(r.out)) << r.out;
    try {
      return json::parse(r.out);
    } catch (const json::exception&) {
      ADD_FAILURE() << "not JSON: " << r.out;
      return json::object();
    }
  }

  static std::string scene_dir_;
  static std::string scene_path_;
  static Result scene_result_;
};
std::string Cli::scene_dir_;
std::string Cli::scene_path_;
Result Cli::scene_result_;

TEST_F(Cli, SceneCommandWroteTheThreeFiles) {
  for (const char* name : {"scene.json", "mesh.ply", "cameras.json"}) {
    EXPECT_TRUE(fs::is_regular_file(scene_dir_ + "/bathhouse/" + name)) << name;
  }
  EXPECT_TRUE(IsOneLine(scene_result_.out)) << scene_result_.out;
  EXPECT_CONTAINS(scene_result_.out, "44 cameras");
  const json scene = json::parse(test::ReadFile(scene_path_));
  EXPECT_EQ(scene.at("bounds"), json({0.25, 0.25, 5.75, 5.75}));
  EXPECT_EQ(json::parse(test::ReadFile(scene_dir_ + "/bathhouse/cameras.json")).at("cameras").size(), 44u);
}

TEST_F(Cli, PosesBeyondTheCoordinateLimitAreRefusedNotCast) {
  // 1.9e18 is finite but beyond what Embree casts from (Debian's build
  // aborts, exit 134): one line, exit 1.
  const std::string dir = test::ScratchDir();
  for (const char* pose : {"1.9e18,3,0", "3,-2e6,0", "3,3,1e19"}) {
    const Result r = RunCli(dir, "eval --scene " + Quote(scene_path_) + " --pose " + pose);
    EXPECT_CLEAN_FAILURE(r);
    EXPECT_EQ(r.code, 1) << pose;
    EXPECT_NE(r.err.find("coordinate limit"), std::string::npos) << r.err;
  }
}

TEST_F(Cli, EvalJsonIsConsistent) {
  const std::string dir = test::ScratchDir();
  const json j = Eval(dir, "--pose 3,3,0");
  for (const char* key : {"phi", "texture", "nearest_texture", "phi_nearest", "per_texture", "outside_fraction"}) {
    ASSERT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
  }
  const std::vector<double> per_texture = j.at("per_texture").get<std::vector<double>>();
  ASSERT_EQ(per_texture.size(), 44u);
  std::size_t argmin = 0;
  for (std::size_t c = 1; c < per_texture.size(); ++c) argmin = per_texture[c] < per_texture[argmin] ? c : argmin;
  EXPECT_EQ(j.at("phi").get<double>(), per_texture[argmin]);
  EXPECT_EQ(j.at("texture").get<int>(), static_cast<int>(argmin));
  const int nearest = j.at("nearest_texture").get<int>();
  ASSERT_GE(nearest, 0);
  ASSERT_LT(nearest, 44);
  EXPECT_EQ(j.at("phi_nearest").get<double>(), per_texture[nearest]);
  // The nearest camera to the eye (3, 3, eye_height), from cameras.json.
  const json scene = json::parse(test::ReadFile(scene_path_));
  const double eye_z = scene.value("eye_height", 1.5);
  const json cameras = json::parse(test::ReadFile(scene_dir_ + "/bathhouse/cameras.json")).at("cameras");
  int expected_nearest = -1;
  double best = INFINITY;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    const std::vector<double> p = cameras[c].at("position").get<std::vector<double>>();
    const double d = std::hypot(p[0] - 3.0, p[1] - 3.0, p[2] - eye_z);
    if (d < best) {
      best = d;
      expected_nearest = static_cast<int>(c);
    }
  }
  EXPECT_EQ(nearest, expected_nearest);
  // Φ_c ≥ 0, and the outside fraction is a whole number of the 160 × 120 pixels.
  for (double p : per_texture) EXPECT_GE(p, 0.0);
  const double outside = j.at("outside_fraction").get<double>();
  EXPECT_GE(outside, 0.0);
  EXPECT_LE(outside, 1.0);
  EXPECT_NEAR(outside * 160 * 120, std::round(outside * 160 * 120), 1e-6);
  EXPECT_EQ(j.at("width"), 160);
  EXPECT_EQ(j.at("height"), 120);
  EXPECT_EQ(j.at("metric"), "proposed");
}

// The contract of issue 10: `--gradient analytic|cached-analytic` print
// `gradient` and `gradient_cost` like the other methods; --width, --height
// and --metric apply. The analytic gradient is checked against central
// differences (direct-fd, an independent method) at the same resolution.
TEST_F(Cli, EvalAnalyticGradient) {
  const std::string dir = test::ScratchDir();
  const std::string at = "--pose 3,3,0 --width 320 --height 240 --cache " + Quote(dir + "/cache") + " ";
  const json analytic = Eval(dir, at + "--gradient analytic");
  ASSERT_TRUE(analytic.contains("gradient") && analytic.contains("gradient_cost")) << analytic.dump();
  EXPECT_EQ(analytic.at("gradient_method"), "analytic");
  EXPECT_EQ(analytic.at("gradient_cost").at("evaluations"), 1);
  EXPECT_EQ(analytic.at("width"), 320);
  const std::vector<double> g = analytic.at("gradient").get<std::vector<double>>();
  const std::vector<double> fd = Eval(dir, at + "--gradient direct-fd").at("gradient").get<std::vector<double>>();
  ASSERT_EQ(g.size(), 3u);
  const double norm = std::hypot(fd[0], fd[1], 100.0 * fd[2]);
  ASSERT_GT(norm, 0.01);
  EXPECT_LT(std::hypot(g[0] - fd[0], g[1] - fd[1], 100.0 * (g[2] - fd[2])) / norm, 0.15);
  // The cached method: a miss costs one evaluation, the second run (the
  // cache saved in --cache) is a hit that returns the same gradient.
  const json miss = Eval(dir, at + "--gradient cached-analytic");
  EXPECT_EQ(miss.at("gradient_method"), "cached-analytic");
  EXPECT_EQ(miss.at("gradient_cost").at("evaluations"), 1);
  const json hit = Eval(dir, at + "--gradient cached-analytic");
  EXPECT_EQ(hit.at("gradient_cost").at("evaluations"), 0);
  EXPECT_EQ(hit.at("gradient_cost").at("cache_hits"), 1);
  EXPECT_EQ(hit.at("gradient"), miss.at("gradient"));
  EXPECT_EQ(miss.at("gradient"), analytic.at("gradient"));
  // Eq. 1 instead of Eq. 2: another field, another gradient.
  const json ulr = Eval(dir, at + "--gradient analytic --metric ulr");
  EXPECT_NE(ulr.at("gradient"), analytic.at("gradient"));
}

TEST_F(Cli, EvalMetricUlrChangesPhi) {
  const std::string dir = test::ScratchDir();
  const json proposed = Eval(dir, "--pose 3,3,0 --width 40 --height 30");
  const json ulr = Eval(dir, "--pose 3,3,0 --width 40 --height 30 --metric ulr");
  EXPECT_EQ(ulr.at("metric"), "ulr");
  EXPECT_NE(ulr.at("phi").get<double>(), proposed.at("phi").get<double>());
  // The view (and so the outside fraction) does not depend on the metric.
  EXPECT_EQ(ulr.at("outside_fraction"), proposed.at("outside_fraction"));
  const Result bad = RunCli(dir, "eval --scene " + Quote(scene_path_) + " --pose 3,3,0 --metric foo");
  EXPECT_CLEAN_FAILURE(bad);
}

TEST_F(Cli, EvalWidthAndHeight) {
  const std::string dir = test::ScratchDir();
  const json j = Eval(dir, "--pose 2,4,90 --width 40 --height 30");
  EXPECT_EQ(j.at("width"), 40);
  EXPECT_EQ(j.at("height"), 30);
  ASSERT_EQ(j.at("per_texture").size(), 44u);
  const double outside = j.at("outside_fraction").get<double>();
  EXPECT_NEAR(outside * 1200, std::round(outside * 1200), 1e-6);
  EXPECT_CLEAN_FAILURE(RunCli(dir, "eval --scene " + Quote(scene_path_) + " --pose 2,4,90 --width 0"));
  EXPECT_CLEAN_FAILURE(RunCli(dir, "eval --scene " + Quote(scene_path_) + " --pose 2,4,90 --height 16385"));
}

// Numbers in arguments follow the grammar of every text input (docs/scenes.md),
// not the command-line parser's own, which reads hexadecimal and "inf".
TEST_F(Cli, NumericOptionsFollowTheNumberGrammar) {
  const std::string dir = test::ScratchDir();
  const json j = Eval(dir, "--pose 2,4,90 --width +40 --height 30");  // a leading + is decimal
  EXPECT_EQ(j.at("width"), 40);
  const std::string eval = "eval --scene " + Quote(scene_path_) + " --pose 2,4,90 ";
  const struct {
    std::string arguments, flag, complaint;
  } bad[] = {{"--width 0x28", "--width", "not a decimal integer"},
             {"--threads 0x2", "--threads", "not a decimal integer"}};
  for (const auto& b : bad) {
    const Result r = RunCli(dir, eval + b.arguments);
    EXPECT_CLEAN_FAILURE(r);
    EXPECT_CONTAINS(r.err, b.flag);
    EXPECT_CONTAINS(r.err, b.complaint);
  }
  const std::string simulate = "simulate --scene " + Quote(scene_path_) + " --scenario scene1 --out " +
                               Quote(dir + "/sim") + " ";
  for (const std::string dt : {"inf", "nan", "1e999"}) {
    const Result r = RunCli(dir, simulate + "--dt " + dt);
    EXPECT_CLEAN_FAILURE(r);
    EXPECT_CONTAINS(r.err, "--dt: '" + dt + "' is not a finite number");
  }
  const Result hex = RunCli(dir, simulate + "--dt 0x1p-7");
  EXPECT_CLEAN_FAILURE(hex);
  EXPECT_CONTAINS(hex.err, "not a decimal number");
  const Result negative_seed = RunCli(dir, "batch --scene " + Quote(scene_path_) + " --seed -1 --out " + Quote(dir + "/b"));
  EXPECT_CLEAN_FAILURE(negative_seed);
  EXPECT_CONTAINS(negative_seed.err, "--seed");
  // An unsigned option takes its whole range, 2^64 - 1 included.
  const Result largest_seed = RunCli(dir, "scene bathhouse --seed 18446744073709551615 --out " + Quote(dir + "/s"));
  EXPECT_EQ(largest_seed.code, 0) << largest_seed.err;
  EXPECT_CONTAINS(largest_seed.out, "seed 18446744073709551615");
  EXPECT_FALSE(fs::exists(dir + "/sim"));
  EXPECT_FALSE(fs::exists(dir + "/b"));
}

TEST_F(Cli, EvalThreadsDoNotChangeTheResult) {
  const std::string dir = test::ScratchDir();
  const json one = Eval(dir, "--pose 1.5,4.5,200 --width 40 --height 30 --threads 1");
  const json two = Eval(dir, "--pose 1.5,4.5,200 --width 40 --height 30 --threads 2");
  EXPECT_EQ(one.at("per_texture"), two.at("per_texture"));
  EXPECT_EQ(one.at("phi"), two.at("phi"));
}

TEST_F(Cli, EvalPlainTextAgreesWithJson) {
  const std::string dir = test::ScratchDir();
  const json j = Eval(dir, "--pose 3,3,45 --width 40 --height 30");
  const Result r = RunCli(dir, "eval --scene " + Quote(scene_path_) + " --pose 3,3,45 --width 40 --height 30");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  ASSERT_EQ(lines[1].rfind("phi", 0), 0u) << lines[1];
  const double phi = std::stod(lines[1].substr(3));
  EXPECT_NEAR(phi, j.at("phi").get<double>(), 5e-7);  // printed with %.6f
  EXPECT_CONTAINS(lines[1], "(texture " + std::to_string(j.at("texture").get<int>()) + ",");
}

TEST_F(Cli, BadPosesFailWithOneLine) {
  const std::string dir = test::ScratchDir();
  for (const char* pose :
       {"1,2", "1,2,3,4", "a,b,c", "nan,0,0", "1e999,0,0", "1,,2", "1,2,3,", "", "1;2;3", "0x1,0,0", "1,inf,0"}) {
    SCOPED_TRACE(pose);
    const Result r = RunCli(dir, "eval --scene " + Quote(scene_path_) + " --json --pose=" + Quote(pose));
    EXPECT_CLEAN_FAILURE(r);
    EXPECT_CONTAINS(r.err, "--pose");
  }
}

TEST_F(Cli, SceneWithAnUnknownKeyFails) {
  const std::string dir = test::ScratchDir();
  json scene = json::parse(test::ReadFile(scene_path_));
  scene["mesh"] = scene_dir_ + "/bathhouse/mesh.ply";
  scene["cameras"] = scene_dir_ + "/bathhouse/cameras.json";
  scene["colour"] = "red";
  const std::string path = test::WriteFile(dir, "typo_scene.json", scene.dump());
  const Result r = RunCli(dir, "eval --scene " + Quote(path) + " --pose 3,3,0");
  EXPECT_CLEAN_FAILURE(r);
  EXPECT_CONTAINS(r.err, "typo_scene.json");
  EXPECT_CONTAINS(r.err, "colour");
}

TEST_F(Cli, SceneWithAnOverflowingNumberIsAnInputError) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(
      dir, "big_scene.json",
      "{\"mesh\": " + json(scene_dir_ + "/bathhouse/mesh.ply").dump() + ", \"cameras\": " +
          json(scene_dir_ + "/bathhouse/cameras.json").dump() + ", \"eye_height\": 1e999}");
  const Result r = RunCli(dir, "eval --scene " + Quote(path) + " --pose 3,3,0");
  EXPECT_CLEAN_FAILURE(r);
  EXPECT_EQ(r.code, 1);  // an input error, not an unexpected failure (3)
  EXPECT_CONTAINS(r.err, "big_scene.json");
}

TEST_F(Cli, MissingSceneFileFails) {
  const std::string dir = test::ScratchDir();
  const Result r = RunCli(dir, "eval --scene " + Quote(dir + "/nowhere.json") + " --pose 3,3,0");
  EXPECT_CLEAN_FAILURE(r);
  EXPECT_CONTAINS(r.err, "nowhere.json");
}

TEST_F(Cli, ViewWritesAPng) {
  const std::string dir = test::ScratchDir();
  const std::string out = dir + "/sub/v.png";  // the folder is made
  const Result r =
      RunCli(dir, "view --scene " + Quote(scene_path_) + " --pose 3,3,0 --width 16 --height 12 --out " + Quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(HasPngSignature(out));
  EXPECT_CONTAINS(r.out, out);
  EXPECT_FALSE(fs::exists(out + ".tmp"));
  for (const char* texture : {"nearest", "43"}) {
    SCOPED_TRACE(texture);
    const std::string other = dir + "/t" + texture + ".png";
    const Result t = RunCli(dir, "view --scene " + Quote(scene_path_) +
                                     " --pose 3,3,0 --width 16 --height 12 --texture " + texture + " --out " +
                                     Quote(other));
    EXPECT_EQ(t.code, 0) << t.err;
    EXPECT_TRUE(HasPngSignature(other));
  }
}

TEST_F(Cli, ViewRefusesOtherFormatsAndBadTextures) {
  const std::string dir = test::ScratchDir();
  const std::string base = "view --scene " + Quote(scene_path_) + " --pose 3,3,0 --width 16 --height 12 ";
  const Result jpg = RunCli(dir, base + "--out " + Quote(dir + "/v.jpg"));
  EXPECT_CLEAN_FAILURE(jpg);
  EXPECT_CONTAINS(jpg.err, "v.jpg");
  EXPECT_FALSE(fs::exists(dir + "/v.jpg"));
  for (const char* texture : {"44", "2x", "0x1"}) {
    SCOPED_TRACE(texture);
    const Result t = RunCli(dir, base + "--texture=" + Quote(texture) + " --out " + Quote(dir + "/t.png"));
    EXPECT_CLEAN_FAILURE(t);
    EXPECT_FALSE(fs::exists(dir + "/t.png"));
  }
}

// The CSV's data rows, checked to have six fields each.
std::vector<std::vector<std::string>> CsvRows(const std::string& path) {
  const std::vector<std::string> lines = Lines(test::ReadFile(path));
  std::vector<std::vector<std::string>> rows;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    rows.push_back(SplitCsv(lines[n]));
    EXPECT_EQ(rows.back().size(), 6u) << "line " << n + 1 << ": " << lines[n];
    rows.back().resize(6);
  }
  return rows;
}

TEST_F(Cli, SliceWritesPngAndCsv) {
  const std::string dir = test::ScratchDir();
  const std::string out = dir + "/s.png";
  const Result r = RunCli(dir, "slice --scene " + Quote(scene_path_) +
                                   " --theta 0 --step 0.5 --width 16 --height 12 --out " + Quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(HasPngSignature(out));
  const std::string csv = test::ReadFile(dir + "/s.csv");
  EXPECT_EQ(csv.rfind("x_m,y_m,phi,best_theta_deg,outside_fraction,obstacle\n", 0), 0u);
  // Bounds [0.25, 0.25, 5.75, 5.75] at 0.5 m: 5.5 / 0.5 = 11 steps, 12 points
  // per axis, 144 rows after the header.
  const std::vector<std::string> lines = Lines(csv);
  EXPECT_EQ(lines.size(), 12u * 12u + 1u);
  const std::vector<std::vector<std::string>> rows = CsvRows(dir + "/s.csv");
  ASSERT_EQ(rows.size(), 144u);
  int first_free = -1;
  for (int n = 0; n < 144; ++n) {
    const auto& row = rows[n];
    SCOPED_TRACE(testing::Message() << "row " << n);
    // x varies fastest: point (i, j) = (n % 12, n / 12).
    EXPECT_NEAR(std::stod(row[0]), 0.25 + 0.5 * (n % 12), 1e-9);
    EXPECT_NEAR(std::stod(row[1]), 0.25 + 0.5 * (n / 12), 1e-9);
    ASSERT_TRUE(row[5] == "0" || row[5] == "1") << row[5];
    if (row[5] == "1") {
      EXPECT_EQ(row[2], "");
      continue;
    }
    if (first_free < 0) first_free = n;
    const double phi = std::stod(row[2]);
    EXPECT_TRUE(std::isfinite(phi));
    EXPECT_GE(phi, 0.0);
    EXPECT_EQ(std::stod(row[3]), 0.0);
    const double outside = std::stod(row[4]);
    EXPECT_GE(outside, 0.0);
    EXPECT_LE(outside, 1.0);
  }
  ASSERT_GE(first_free, 0) << "no walkable point at all";
  // The slice's Φ is the field at that pose (printed to 9 significant digits).
  const double x = 0.25 + 0.5 * (first_free % 12), y = 0.25 + 0.5 * (first_free / 12);
  std::ostringstream pose;
  pose << x << "," << y << ",0";
  const json j = Eval(dir, "--pose " + pose.str() + " --width 16 --height 12");
  const double phi_eval = j.at("phi").get<double>();
  EXPECT_NEAR(std::stod(rows[first_free][2]), phi_eval, 1e-8 * std::max(1.0, phi_eval));
  EXPECT_EQ(j.at("walkable"), true);
}

TEST_F(Cli, SliceMinThetaIsNoMoreThanTheFixedHeading) {
  const std::string dir = test::ScratchDir();
  const std::string base = "slice --scene " + Quote(scene_path_) + " --step 1 --width 16 --height 12 ";
  ASSERT_EQ(RunCli(dir, base + "--theta 0 --out " + Quote(dir + "/zero.png")).code, 0);
  ASSERT_EQ(RunCli(dir, base + "--min-theta --out " + Quote(dir + "/min.png")).code, 0);
  const auto zero = CsvRows(dir + "/zero.csv");
  const auto min = CsvRows(dir + "/min.csv");
  // 5.5 / 1 = 5 whole steps: 6 × 6 points.
  ASSERT_EQ(zero.size(), 36u);
  ASSERT_EQ(min.size(), 36u);
  for (std::size_t n = 0; n < 36; ++n) {
    SCOPED_TRACE(testing::Message() << "row " << n);
    EXPECT_EQ(zero[n][5], min[n][5]);  // walkability does not depend on the heading
    if (min[n][5] != "0") continue;
    // θ = 0 is one of the 36 headings, so the minimum is at most its value.
    EXPECT_LE(std::stod(min[n][2]), std::stod(zero[n][2]));
    const double theta = std::stod(min[n][3]);
    EXPECT_GE(theta, 0.0);
    EXPECT_LT(theta, 360.0);
    EXPECT_NEAR(theta / 10.0, std::round(theta / 10.0), 1e-9);  // every 10°
  }
}

TEST_F(Cli, SliceNeedsExactlyOneOfThetaAndMinTheta) {
  const std::string dir = test::ScratchDir();
  const std::string base = "slice --scene " + Quote(scene_path_) + " --step 1 --width 16 --height 12 --out " +
                           Quote(dir + "/s.png");
  EXPECT_CLEAN_FAILURE(RunCli(dir, base + " --theta 0 --min-theta"));
  EXPECT_CLEAN_FAILURE(RunCli(dir, base));
  EXPECT_CLEAN_FAILURE(RunCli(dir, base + " --theta 0 --step 0"));
  EXPECT_CLEAN_FAILURE(RunCli(dir, base + " --theta 0 --step -1"));
  EXPECT_FALSE(fs::exists(dir + "/s.png"));
  EXPECT_FALSE(fs::exists(dir + "/s.csv"));
  const Result jpg = RunCli(dir, "slice --scene " + Quote(scene_path_) + " --theta 0 --out " + Quote(dir + "/s.jpg"));
  EXPECT_CLEAN_FAILURE(jpg);
  EXPECT_FALSE(fs::exists(dir + "/s.jpg"));
  EXPECT_FALSE(fs::exists(dir + "/s.csv"));
}

TEST_F(Cli, SliceToAnUnwritablePlaceFailsAndLeavesNothing) {
  const std::string dir = test::ScratchDir();
  const Result r = RunCli(dir, "slice --scene " + Quote(scene_path_) +
                                " --theta 0 --step 1 --width 8 --height 6 --out /proc/guidefield_x.png");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.out, "");
  const std::vector<std::string> lines = Lines(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("guidefield: ", 0), 0u) << r.err;
  for (const char* path :
       {"/proc/guidefield_x.png", "/proc/guidefield_x.csv", "/proc/guidefield_x.png.tmp",
        "/proc/guidefield_x.csv.tmp"}) {
    EXPECT_FALSE(fs::exists(path)) << path;
  }
}

TEST_F(Cli, SliceToAnUnwritablePlaceFailsWithOneLine) {
  const std::string dir = test::ScratchDir();
  const Result r = RunCli(dir, "slice --scene " + Quote(scene_path_) +
                                " --theta 0 --step 1 --width 8 --height 6 --out /proc/guidefield_x.png");
  EXPECT_CLEAN_FAILURE(r);
}

TEST_F(Cli, FailedCsvWriteLeavesNoTemporaryFile) {
  // A folder named s.csv is in the way: the CSV cannot be renamed into place.
  const std::string dir = test::ScratchDir();
  fs::create_directories(dir + "/s.csv");
  const Result r = RunCli(dir, "slice --scene " + Quote(scene_path_) +
                                   " --theta 0 --step 2 --width 8 --height 6 --out " + Quote(dir + "/s.png"));
  EXPECT_NE(r.code, 0);
  ASSERT_FALSE(Lines(r.err).empty());
  EXPECT_EQ(Lines(r.err).back().rfind("guidefield: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/s.csv.tmp"));
  EXPECT_FALSE(fs::exists(dir + "/s.png"));
}

TEST_F(Cli, FailedPngWriteLeavesNoCsv) {
  const std::string dir = test::ScratchDir();
  fs::create_directories(dir + "/s.png");
  const Result r = RunCli(dir, "slice --scene " + Quote(scene_path_) +
                                   " --theta 0 --step 2 --width 8 --height 6 --out " + Quote(dir + "/s.png"));
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(dir + "/s.csv"));
  EXPECT_FALSE(fs::exists(dir + "/s.png.tmp"));
}

// simulate (issue 4): a short scripted walk, with the paper's columns.
TEST_F(Cli, SimulateWritesTheTrajectoryAndThePictures) {
  const std::string dir = test::ScratchDir();
  const std::string csv = test::WriteFile(dir, "walk.csv", "t,vx,vy,omega\n0,0.5,0,0\n0.2,0,0,-20\n0.3,0,0,0\n");
  const Result r = RunCli(dir, "simulate --scene " + Quote(scene_path_) + " --scenario " + Quote(csv) +
                                   " --start 3,3,0 --gradient direct-fd --alpha 20 --out " + Quote(dir + "/sim"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> rows = Lines(test::ReadFile(dir + "/sim/trajectory.csv"));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].rfind("t,x,y,theta,vin_x,vin_y,vin_theta,vout_x,vout_y,vout_theta,phi,texture", 0), 0u);
  // One row per step of 1/90 s over 0.3 s, the first at t = 0 with the start pose.
  EXPECT_EQ(rows.size(), 1u + 28u);
  EXPECT_EQ(rows[1].rfind("0,3,3,0,0.5,0,0,", 0), 0u) << rows[1];
  for (const char* file : {"/sim/paths.png", "/sim/phi_t.csv", "/sim/views_guided_t0.png", "/sim/comparison.json",
                           "/sim/trajectory_unguided.csv"}) {
    EXPECT_TRUE(fs::exists(dir + file)) << file;
  }
  const json comparison = json::parse(test::ReadFile(dir + "/sim/comparison.json"));
  for (const char* key : {"mean_phi_guided", "mean_phi_unguided", "mean_deviation_m", "final_deviation_m",
                          "final_heading_difference_deg", "chatter_per_s", "max_step_correction_m", "step_ms_median"}) {
    EXPECT_TRUE(comparison.contains(key)) << key;
  }
}

TEST_F(Cli, SimulateWithoutGuidanceFollowsTheInput) {
  const std::string dir = test::ScratchDir();
  const std::string csv = test::WriteFile(dir, "walk.csv", "t,vx,vy,omega\n0,0.3,0.1,5\n0.1,0.3,0.1,5\n");
  const Result r = RunCli(dir, "simulate --scene " + Quote(scene_path_) + " --scenario " + Quote(csv) +
                                   " --start 3,3,0 --guidance off --gradient direct-fd --out " + Quote(dir + "/sim"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> rows = Lines(test::ReadFile(dir + "/sim/trajectory.csv"));
  ASSERT_GT(rows.size(), 2u);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    std::vector<double> v;
    std::stringstream line(rows[k]);
    std::string field;
    while (std::getline(line, field, ',') && v.size() < 10) v.push_back(std::atof(field.c_str()));
    EXPECT_EQ(v[4], v[7]);  // vout = vin without guidance
    EXPECT_EQ(v[5], v[8]);
    EXPECT_EQ(v[6], v[9]);
  }
}

TEST_F(Cli, SimulateRefusesABadScenarioWithItsLineNumber) {
  const std::string dir = test::ScratchDir();
  const std::string csv = test::WriteFile(dir, "bad.csv", "t,vx,vy\n0,1,2\n");
  const Result r = RunCli(dir, "simulate --scene " + Quote(scene_path_) + " --scenario " + Quote(csv) +
                                   " --start 3,3,0 --out " + Quote(dir + "/sim"));
  EXPECT_CLEAN_FAILURE(r);
  EXPECT_CONTAINS(r.err, "bad.csv:1");
  EXPECT_CONTAINS(r.err, "omega");
  EXPECT_FALSE(fs::exists(dir + "/sim/trajectory.csv"));
}

// optimize and compare (issue 5): the contract's files and keys.
TEST_F(Cli, OptimizeWritesATrajectoryWithTheSimulateColumns) {
  const std::string dir = test::ScratchDir();
  const std::string csv = test::WriteFile(dir, "walk.csv", "t,vx,vy,omega\n0,0.5,0,0\n0.5,0,0,0\n");
  const Result r = RunCli(dir, "optimize --scene " + Quote(scene_path_) + " --scenario " + Quote(csv) +
                                   " --start 3,3,0 --gradient direct-fd --out " + Quote(dir + "/opt"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> rows = Lines(test::ReadFile(dir + "/opt/trajectory.csv"));
  ASSERT_EQ(rows.size(), 1u + 46u);  // 0.5 s at 1/90 s, both ends included
  EXPECT_EQ(rows[0].rfind("t,x,y,theta,vin_x,vin_y,vin_theta,vout_x,vout_y,vout_theta,phi,texture", 0), 0u);
  EXPECT_TRUE(fs::exists(dir + "/opt/paths.png"));
}

TEST_F(Cli, CompareWritesEveryScenarioAndMethod) {
  const std::string dir = test::ScratchDir();
  // Anchored to G itself (--plan-exact global): every path of the default
  // (anchored planners, the offline bound after the others) at the price of
  // the surrogate; on `analytic` the bound's 1/30 s knots took 289 s under ASan.
  const Result r = RunCli(dir, "compare --scene " + Quote(scene_path_) + " --walks 1 --plan-exact global --out " +
                                   Quote(dir + "/cmp"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/cmp/input_prediction.json"));
  const json summary = json::parse(test::ReadFile(dir + "/cmp/summary.json"));
  for (const char* scenario : {"scene1", "scene2", "batch"}) {
    for (const char* method : {"none", "greedy", "planned-ceres", "planned-sampling", "offline"}) {
      ASSERT_TRUE(summary.contains(scenario) && summary[scenario].contains(method)) << scenario << " " << method;
      for (const char* key : {"mean_phi", "max_phi", "reversal_fraction", "mean_deviation_m", "final_deviation_m",
                              "mean_correction", "chatter_per_s", "step_ms_median", "step_ms_p99"}) {
        EXPECT_TRUE(summary[scenario][method].contains(key)) << scenario << " " << method << " " << key;
      }
      // The unguided walk compared with itself: no deviation, no reversal.
      if (std::string(method) == "none") {
        EXPECT_EQ(summary[scenario][method]["mean_deviation_m"].get<double>(), 0.0);
        EXPECT_EQ(summary[scenario][method]["reversal_fraction"].get<double>(), 0.0);
      }
    }
  }
  EXPECT_TRUE(fs::exists(dir + "/cmp/phi_t_scene1.csv"));
  EXPECT_TRUE(fs::exists(dir + "/cmp/paths_scene2.png"));
  // Each scripted walk's rows: the summary's mean Φ and mean deviation
  // recomputed from them (the mean over rows of phi, and of the distance to
  // the unguided walk's (x, y) in the same row).
  const auto column = [](const std::string& path, const std::string& name) {
    const std::vector<std::string> rows = Lines(test::ReadFile(path));
    std::vector<double> values;
    if (rows.empty()) return values;
    std::vector<std::string> header;
    std::stringstream head(rows[0]);
    for (std::string cell; std::getline(head, cell, ',');) header.push_back(cell);
    const auto at = std::find(header.begin(), header.end(), name) - header.begin();
    EXPECT_LT(static_cast<std::size_t>(at), header.size()) << path << " has no column " << name;
    if (static_cast<std::size_t>(at) == header.size()) return values;
    for (std::size_t row = 1; row < rows.size(); ++row) {
      std::stringstream line(rows[row]);
      std::string cell;
      for (std::ptrdiff_t c = 0; c <= at; ++c) std::getline(line, cell, ',');
      values.push_back(std::stod(cell));
    }
    return values;
  };
  for (const char* scenario : {"scene1", "scene2"}) {
    const std::string none = dir + "/cmp/walk_" + std::string(scenario) + "_none.csv";
    const std::vector<double> ux = column(none, "x"), uy = column(none, "y");
    ASSERT_EQ(ux.size(), 361u) << scenario;  // 4 s at 1/90 s, both ends included
    for (const char* method : {"greedy", "planned-ceres"}) {
      SCOPED_TRACE(std::string(scenario) + " " + method);
      const std::string walk = dir + "/cmp/walk_" + std::string(scenario) + "_" + method + ".csv";
      const std::vector<double> phi = column(walk, "phi"), x = column(walk, "x"), y = column(walk, "y");
      ASSERT_EQ(phi.size(), ux.size());
      double mean_phi = 0.0, mean_deviation = 0.0;
      for (std::size_t k = 0; k < phi.size(); ++k) {
        mean_phi += phi[k] / phi.size();
        mean_deviation += std::hypot(x[k] - ux[k], y[k] - uy[k]) / phi.size();
      }
      EXPECT_NEAR(mean_phi, summary[scenario][method]["mean_phi"].get<double>(), 1e-7);
      EXPECT_NEAR(mean_deviation, summary[scenario][method]["mean_deviation_m"].get<double>(), 1e-7);
      EXPECT_GT(mean_deviation, 0.0);  // guided: not the unguided walk's rows again
    }
  }

  // --methods runs only the methods named, and each walk depends on its own
  // method alone: greedy's is the same walk without the others beside it.
  const Result only = RunCli(dir, "compare --scene " + Quote(scene_path_) + " --walks 1 --methods greedy --out " +
                                      Quote(dir + "/greedy"));
  ASSERT_EQ(only.code, 0) << only.err;
  const json greedy = json::parse(test::ReadFile(dir + "/greedy/summary.json"));
  for (const char* scenario : {"scene1", "scene2", "batch"}) {
    SCOPED_TRACE(scenario);
    std::vector<std::string> names;
    for (const auto& [name, row] : greedy[scenario].items()) names.push_back(name);
    EXPECT_EQ(names, (std::vector<std::string>{"greedy", "none"}));
    for (const char* key : {"mean_phi", "mean_deviation_m", "reversal_fraction"}) {
      EXPECT_EQ(greedy[scenario]["greedy"][key].get<double>(), summary[scenario]["greedy"][key].get<double>()) << key;
    }
  }
}

TEST_F(Cli, CompareRefusesBadPlannerSettingsBeforeWork) {
  const std::string dir = test::ScratchDir();
  // A non-finite value is refused by the number grammar, naming its flag;
  // finite values out of range by the planner settings' check.
  const struct {
    const char* flags;
    const char* names;
  } cases[] = {{"--horizon 0", "--horizon/--lambda-*"},
               {"--lambda-reversal -1", "--horizon/--lambda-*"},
               {"--phi-reference nan", "--phi-reference: 'nan' is not a finite number"},
               {"--plan-cap-mps 0", "--horizon/--lambda-*"},
               {"--exact-interval -0.1", "the exact interval must be a finite number >= 0 s"},
               {"--deviation-reference 0", "the deviation reference must be a number in (0, 1000] m"},
               {"--deviation-reference 1e300", "the deviation reference must be a number in (0, 1000] m"},
               {"--deviation-price cubic", "--deviation-price"},
               {"--plan-exact none --bound-tube greedy", "--bound-tube greedy: the bound plans on the exact source"},
               {"--methods greedy,astar", "--methods"},
               {"--methods offline", "--methods offline: the offline bound needs an online method's walk"},
               {"--methods greedy --bound-tube greedy", "--bound-tube greedy: the offline bound is not among --methods"},
               {"--methods greedy,offline --bound-tube planned-ceres",
                "--bound-tube planned-ceres: planned-ceres is not among --methods"},
               {"--bound-starts some", "--bound-starts"},
               {"--methods greedy --bound-starts best",
                "--bound-starts best: the offline bound is not among --methods"},
               {"--plan-exact none --bound-starts best", "--bound-starts best: the bound plans on the exact source"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.flags);
    const Result r = RunCli(dir, "compare --scene " + Quote(scene_path_) + " " + c.flags + " --out " + Quote(dir + "/cmp"));
    EXPECT_CLEAN_FAILURE(r);
    EXPECT_CONTAINS(r.err, c.names);
    EXPECT_FALSE(fs::exists(dir + "/cmp/summary.json"));
  }
}

TEST_F(Cli, LatticeWritesItsFrontAndRefusesBadArgumentsBeforeWork) {
  const std::string dir = test::ScratchDir();
  // 0.4 s along +x from (3, 3): 2 knots of 0.2 s, one step (0.04 m, 3°)
  // each way: 2 × 27 states.
  const std::string csv = test::WriteFile(dir, "walk.csv", "t,vx,vy,omega\n0,0.5,0,0\n0.4,0,0,0\n");
  const std::string base = "lattice --scene " + Quote(scene_path_) + " --scenario " + Quote(csv) + " --start 3,3,0";
  const std::string small = " --max-deviation 0.04 --max-heading 3";
  const Result r = RunCli(dir, base + " --knot 0.2" + small + " --prices 0,0.5,100 --at-deviation 0.01 --at-phi 0.5 --out " + Quote(dir + "/lat"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> rows = Lines(test::ReadFile(dir + "/lat/front.csv"));
  ASSERT_EQ(rows.size(), 1u + 3u);
  EXPECT_EQ(rows[0].rfind("price_phi_per_m,lattice_mean_phi,lattice_mean_deviation_m,walk_mean_phi", 0), 0u);
  const json summary = json::parse(test::ReadFile(dir + "/lat/summary.json"));
  EXPECT_EQ(summary["lattice"]["knots"], 2);
  EXPECT_EQ(summary["lattice"]["evaluated_states"], 54);
  ASSERT_EQ(summary["front"].size(), 3u);
  // At a price of 100 Φ per metre no step is worth it: the walk stays on its own path.
  EXPECT_EQ(summary["front"][2]["lattice_mean_deviation_m"], 0.0);
  // Φ(t): 0.4 s at 1/90 s, both ends included; the unguided walk and one column per price.
  const std::vector<std::string> phi_t = Lines(test::ReadFile(dir + "/lat/phi_t.csv"));
  ASSERT_EQ(phi_t.size(), 1u + 37u);
  EXPECT_EQ(phi_t[0], "t,unguided,price_0,price_0.5,price_100");
  for (int n = 0; n < 3; ++n) {
    const std::vector<std::string> walk = Lines(test::ReadFile(dir + "/lat/walk_" + std::to_string(n) + ".csv"));
    ASSERT_EQ(walk.size(), 1u + 37u) << n;
    EXPECT_EQ(walk[0].rfind("t,x,y,theta,", 0), 0u);
  }
  EXPECT_TRUE(summary["deviation_budget"].contains("lower_bound_mean_phi"));
  EXPECT_TRUE(summary["phi_target"].contains("lower_bound_deviation_m"));
  const struct {
    const char* flags;
    const char* names;
  } cases[] = {{"--knot 0 --max-deviation 0.04", "--knot/--max-deviation"},
               {"--knot 0.2 --max-heading -1", "--knot/--max-deviation"},
               {"--knot 0.2 --max-deviation 0.04 --prices 0,-1", "--prices"},
               {"--knot 0.2 --max-deviation 0.04 --prices 0,inf", "'inf' is not a finite number"},
               {"--knot 0.2 --max-deviation 0.04 --at-deviation -0.1", "--at-deviation"},
               {"--knot 0.2 --max-deviation 0.04 --cap-mps 0", "--knot/--max-deviation/--max-heading/--cap-*"},
               {"--knot 0.0001", "more than 600 knots"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.flags);
    const Result bad = RunCli(dir, base + " " + c.flags + " --out " + Quote(dir + "/bad"));
    EXPECT_CLEAN_FAILURE(bad);
    EXPECT_CONTAINS(bad.err, c.names);
    EXPECT_FALSE(fs::exists(dir + "/bad/summary.json"));
  }
  // An --out that cannot be written is refused before the search: inside a file.
  const Result unwritable = RunCli(dir, base + " --knot 0.2" + small + " --out " + Quote(csv + "/lat"));
  EXPECT_CLEAN_FAILURE(unwritable);
  EXPECT_CONTAINS(unwritable.err, "--out");
  EXPECT_EQ(unwritable.err.find("lattice states"), std::string::npos);
}

TEST_F(Cli, LongCommandsRefuseAnUnwritableOutBeforeBuildingAnyModel) {
  // --out inside a file cannot be written. Each command says so before it
  // builds a model: the kept-model folder it was given is never made.
  const std::string dir = test::ScratchDir();
  const std::string csv = test::WriteFile(dir, "walk.csv", "t,vx,vy,omega\n0,0.5,0,0\n0.3,0,0,0\n");
  const std::string scene = " --scene " + Quote(scene_path_);
  const std::string walk = " --scenario " + Quote(csv) + " --start 3,3,0";
  for (const std::string& command :
       {"compare" + scene + " --walks 1", "optimize" + scene + walk + " --gradient global",
        "simulate" + scene + walk + " --gradient global", "batch" + scene + " --walks 1 --gradient global"}) {
    SCOPED_TRACE(command);
    const std::string cache = dir + "/cache_" + command.substr(0, command.find(' '));
    const Result r = RunCli(dir, command + " --cache " + Quote(cache) + " --out " + Quote(csv + "/out"));
    EXPECT_CLEAN_FAILURE(r);
    EXPECT_CONTAINS(r.err, "--out: cannot write");
    EXPECT_FALSE(fs::exists(cache));
  }
  // gradients and reference keep no models. gradients already failed before
  // its cast (making its folder first); both now say it as the others do.
  const Result gradients = RunCli(dir, "gradients" + scene + " --quick --out " + Quote(csv + "/out"));
  EXPECT_CLEAN_FAILURE(gradients);
  EXPECT_CONTAINS(gradients.err, "--out: cannot write");
  const Result reference = RunCli(dir, "reference" + scene + " --out " + Quote(csv + "/reference.json"));
  EXPECT_CLEAN_FAILURE(reference);
  EXPECT_CONTAINS(reference.err, "--out: cannot write");
  EXPECT_EQ(reference.err.find("%"), std::string::npos) << "no pose was cast: " << reference.err;
}

TEST_F(Cli, CommandsThatReadInputsCheckTheirOutFirst) {
  // Inputs that do not exist and an --out that cannot be written: the
  // message names --out, so the check came before any file was read (had a
  // loader run first, it would name its missing file).
  const std::string dir = test::ScratchDir();
  const std::string file = test::WriteFile(dir, "file.txt", "x\n");
  const std::string missing = Quote(dir + "/missing");
  for (const std::string& command :
       {"import --colmap " + missing + " --mesh " + Quote(dir + "/missing.ply"), "simplify --scene " + missing + ".json",
        "truth --scene " + missing + ".json",
        "rephoto --colmap " + missing + " --images " + missing + " --mesh " + Quote(dir + "/missing.ply")}) {
    SCOPED_TRACE(command);
    const Result r = RunCli(dir, command + " --out " + Quote(file + "/out"));
    EXPECT_CLEAN_FAILURE(r);
    EXPECT_CONTAINS(r.err, "--out: cannot write");
    EXPECT_EQ(r.err.find("missing"), std::string::npos) << r.err;
  }
}

TEST_F(Cli, OptimizeRefusesAGoalInsideAWall) {
  // From (3, 3) at 2 m/s along +x for 2 s: the input alone would end at x = 7,
  // beyond the wall x = 6.
  const std::string dir = test::ScratchDir();
  const std::string csv = test::WriteFile(dir, "into_wall.csv", "t,vx,vy,omega\n0,2,0,0\n2,0,0,0\n");
  const Result r = RunCli(dir, "optimize --scene " + Quote(scene_path_) + " --scenario " + Quote(csv) +
                                   " --start 3,3,0 --gradient direct-fd --out " + Quote(dir + "/opt"));
  EXPECT_CLEAN_FAILURE(r);
  EXPECT_CONTAINS(r.err, "infeasible");
  EXPECT_FALSE(fs::exists(dir + "/opt/trajectory.csv"));
}

}  // namespace
}  // namespace gf
