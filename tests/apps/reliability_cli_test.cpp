// Issue 13's failures, each as the user met it: through the shell, under
// `timeout` so that a hang fails the test (exit 124) instead of stopping the
// suite. Every case ends in exit 1, one printable line on stderr, nothing on
// stdout and no file left behind.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "test_util.h"

namespace gf {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLimit = "timeout 120";

// Everything under `dir`, as relative names, sorted.
std::vector<std::string> Tree(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    names.push_back(fs::relative(entry.path(), dir).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// No control character but the final line break.
bool Printable(const std::string& text) {
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) return false;
  }
  return true;
}

#define EXPECT_REFUSED(result, needle)                      \
  do {                                                      \
    const Result& refused_ = (result);                      \
    EXPECT_EQ(refused_.code, 1) << refused_.err;            \
    EXPECT_CLEAN_FAILURE(refused_);                         \
    EXPECT_TRUE(Printable(refused_.err)) << refused_.err;   \
    EXPECT_CONTAINS(refused_.err, needle);                  \
  } while (0)

// The reference scene, made once; each test copies it and changes the copy.
class Reliability : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* root_env = std::getenv("GF_TEST_TMP");
    const fs::path root = root_env ? fs::path(root_env) : fs::temp_directory_path() / "guidefield_tests";
    scene_dir_ = (root / ("reliability_scene_" + std::to_string(::getpid()))).string();
    fs::remove_all(scene_dir_);
    fs::create_directories(scene_dir_);
    scene_result_ = RunCli(scene_dir_, "scene bathhouse --out " + Quote(scene_dir_ + "/bathhouse"));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(scene_dir_, ec);
  }
  void SetUp() override {
    ASSERT_EQ(scene_result_.code, 0) << scene_result_.err;
    dir_ = test::ScratchDir();
  }

  // A copy of the scene in this test's folder; `mesh`, if given, replaces
  // its mesh (a file name in the copy's folder, written by the caller).
  std::string CopyScene(const std::string& name, const std::string& mesh_name = "",
                        const std::string& mesh_text = "") {
    const std::string copy = dir_ + "/" + name;
    fs::copy(scene_dir_ + "/bathhouse", copy, fs::copy_options::recursive);
    if (!mesh_name.empty()) {
      test::WriteFile(copy, mesh_name, mesh_text);
      std::string scene = test::ReadFile(copy + "/scene.json");
      scene.replace(scene.find("mesh.ply"), 8, mesh_name);
      test::WriteFile(copy, "scene.json", scene);
    }
    return copy + "/scene.json";
  }

  static std::string scene_dir_;
  static Result scene_result_;
  std::string dir_;
};
std::string Reliability::scene_dir_;
Result Reliability::scene_result_;

TEST_F(Reliability, AnOffFaceWithATrailingValueIsRefusedNotAHang) {
  const std::string scene =
      CopyScene("s", "m.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2 4000000000\n");
  EXPECT_REFUSED(RunCli(dir_, "eval --scene " + Quote(scene) + " --pose 3,3,0", kLimit), "m.off:7");
}

TEST_F(Reliability, NoWalkableStartIsSaidSoAndNothingIsWritten) {
  // A floor 1 m up everywhere: no eye position has its ground within 0.3 m.
  const std::string scene = CopyScene(
      "raised", "m.off", "OFF\n4 2 0\n-10 -10 1\n10 -10 1\n10 10 1\n-10 10 1\n3 0 1 2\n3 0 2 3\n");
  for (const std::string command : {"batch --walks 2", "batch --walks 2 --gradient global", "compare --walks 2"}) {
    SCOPED_TRACE(command);
    const std::string out = dir_ + "/out";
    EXPECT_REFUSED(RunCli(dir_, command + " --scene " + Quote(scene) + " --out " + Quote(out), kLimit),
                   "no walkable pose within the scene's bounds");
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(Reliability, ValuesQuotedFromInputAreEscapedAndCut) {
  const std::string scene = CopyScene("s");
  const std::string out = dir_ + "/out";
  auto simulate = [&](const std::string& csv_text) {
    const std::string csv = test::WriteFile(dir_, "walk.csv", csv_text);
    return RunCli(dir_, "simulate --scene " + Quote(scene) + " --scenario " + Quote(csv) + " --start 3,3,0 --out " +
                            Quote(out), kLimit);
  };
  const Result escape = simulate("t,vx,vy,omega\n0,10\x1b[31m,0,0\n");
  EXPECT_REFUSED(escape, "\"10\\x1b[31m\" is not a number");
  const Result bytes = simulate("t,vx,vy,omega\n0,1\xff\xc0\x80,0,0\n");  // not UTF-8
  EXPECT_REFUSED(bytes, "\"1\\xff\\xc0\\x80\" is not a number");
  const Result utf8 = simulate("t,vx,vy,omega\n0,1\xc3\xa4,0,0\n");  // ä is kept
  EXPECT_REFUSED(utf8, "\"1\xc3\xa4\" is not a number");
  const Result long_value = simulate("t,vx,vy,omega\n0," + std::string(100000, '7') + "x,0,0\n");
  EXPECT_REFUSED(long_value, "...");
  EXPECT_LT(long_value.err.size(), 2100u);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Reliability, WalksTooLongToSimulateAreRefusedBeforeAnyWork) {
  const std::string scene = CopyScene("s");
  const std::string out = dir_ + "/out";
  const std::string start = " --scene " + Quote(scene) + " --start 3,3,0 --out " + Quote(out);
  // 4e9 s overflowed the step count to 0 rows; 1e6 s ran 9e7 steps.
  for (const char* end_s : {"4e9", "1e6"}) {
    const std::string csv = test::WriteFile(dir_, "walk.csv", std::string("t,vx,vy,omega\n0,0.1,0,0\n") + end_s +
                                                                  ",0.1,0,0\n");
    EXPECT_REFUSED(RunCli(dir_, "simulate --scenario " + Quote(csv) + start, kLimit),
                   "more than the limit of 1000000");
  }
  EXPECT_REFUSED(RunCli(dir_, "simulate --scenario scene1 --dt 1e-9" + start, kLimit),
                 "4e+09 steps, more than the limit of 1000000");
  EXPECT_REFUSED(RunCli(dir_, "batch --walks 1 --dt 1e-9 --scene " + Quote(scene) + " --out " + Quote(out), kLimit),
                 "more than the limit of 1000000");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Reliability, PipesAndDevicesAreNotRead) {
  const std::string scene = CopyScene("s");
  const std::string fifo = dir_ + "/walk.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string out = " --scene " + Quote(scene) + " --start 3,3,0 --out " + Quote(dir_ + "/out");
  EXPECT_REFUSED(RunCli(dir_, "simulate --scenario " + Quote(fifo) + out, kLimit), "not a regular file");
  fs::create_symlink("/dev/zero", dir_ + "/zero.csv");
  EXPECT_REFUSED(RunCli(dir_, "simulate --scenario " + Quote(dir_ + "/zero.csv") + out, kLimit),
                 "not a regular file");
  // A cameras file that is a pipe.
  fs::remove(dir_ + "/s/cameras.json");
  ASSERT_EQ(::mkfifo((dir_ + "/s/cameras.json").c_str(), 0600), 0);
  EXPECT_REFUSED(RunCli(dir_, "eval --scene " + Quote(scene) + " --pose 3,3,0", kLimit), "not a regular file");
}

TEST_F(Reliability, AFailedChartIsAnErrorThatLeavesNothing) {
  const std::string scene = CopyScene("s");
  // A gnuplot that fails, first on the PATH.
  const std::string bin = dir_ + "/bin";
  fs::create_directories(bin);
  test::WriteFile(bin, "gnuplot", "#!/bin/sh\necho 'line 3: undefined variable: oops' >&2\nexit 1\n");
  fs::permissions(bin + "/gnuplot", fs::perms::owner_all);
  const std::string path = "PATH=" + Quote(bin) + ":\"$PATH\" " + kLimit;
  // The walk is made before the chart fails, so stderr also holds the
  // progress and the gain chosen: the failure is its last line.
  auto last_line = [](const std::string& err) {
    const std::size_t end = err.find_last_not_of('\n');
    const std::size_t begin = err.rfind('\n', end);
    return err.substr(begin == std::string::npos ? 0 : begin + 1);
  };
  const std::string fresh = dir_ + "/fresh";
  const Result simulated =
      RunCli(dir_, "simulate --scene " + Quote(scene) + " --scenario scene1 --out " + Quote(fresh), path);
  EXPECT_EQ(simulated.code, 1);
  EXPECT_EQ(last_line(simulated.err),
            "guidefield: " + fresh + "/phi_t.gp: gnuplot failed: line 3: undefined variable: oops\n");
  EXPECT_FALSE(fs::exists(fresh));
  // Into a folder that already holds a file: that file alone remains.
  const std::string used = dir_ + "/used";
  fs::create_directories(used);
  test::WriteFile(used, "notes.txt", "mine\n");
  const Result batch = RunCli(dir_, "batch --walks 2 --scene " + Quote(scene) + " --out " + Quote(used), path);
  EXPECT_EQ(batch.code, 1);
  EXPECT_EQ(last_line(batch.err), "guidefield: " + used + "/batch.gp: gnuplot failed: line 3: undefined variable: oops\n");
  EXPECT_EQ(Tree(used), std::vector<std::string>{"notes.txt"});
  EXPECT_EQ(test::ReadFile(used + "/notes.txt"), "mine\n");
  // Without the failing gnuplot the same command writes its files there.
  const Result fine = RunCli(dir_, "batch --walks 2 --scene " + Quote(scene) + " --out " + Quote(used), kLimit);
  EXPECT_EQ(fine.code, 0) << fine.err;
  EXPECT_TRUE(fs::is_regular_file(used + "/batch.csv"));
  EXPECT_TRUE(fs::is_regular_file(used + "/notes.txt"));
  for (const std::string& name : Tree(used)) EXPECT_EQ(name.find(".partial-"), std::string::npos) << name;
}

TEST_F(Reliability, AKeptCacheThatIsAFolderFailsCleanlyALinkLoopIsReplaced) {
  const std::string scene = CopyScene("s");
  const std::string cache = dir_ + "/cache";
  const std::string eval = "eval --scene " + Quote(scene) + " --pose 3,3,0 --gradient cached-fd --cache " + Quote(cache);
  const Result first = RunCli(dir_, eval, kLimit);
  ASSERT_EQ(first.code, 0) << first.err;
  std::vector<std::string> kept;  // the cache file (beside it: the lock file writers share)
  for (const std::string& name : Tree(cache)) {
    if (fs::path(name).extension() == ".bin") kept.push_back(name);
  }
  ASSERT_EQ(kept.size(), 1u);
  const std::string file = cache + "/" + kept[0];
  fs::remove(file);
  fs::create_directory(file);
  const Result folder = RunCli(dir_, eval, kLimit);
  EXPECT_EQ(folder.code, 1) << folder.err;  // 3 was "unexpected failure"
  EXPECT_CONTAINS(folder.err, kept[0]);
  fs::remove(file);
  fs::create_symlink(kept[0], file);  // a link to itself
  // Not trusted, not fatal: the cache is rebuilt and the link replaced by it.
  const Result loop = RunCli(dir_, eval, kLimit);
  EXPECT_EQ(loop.code, 0) << loop.err;
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(file)));
}

TEST_F(Reliability, AViewTooLargeForMemoryIsRefused) {
  const std::string scene = CopyScene("s");
  EXPECT_REFUSED(RunCli(dir_, "eval --scene " + Quote(scene) + " --pose 3,3,0 --width 16384 --height 16384", kLimit),
                 "more than the limit of 16777216 (4096 x 4096)");
}

TEST_F(Reliability, ProcessesSharingACacheFolderLoseNoSample) {
  const std::string scene = CopyScene("s");
  const std::vector<std::string> poses = {"1.5,1.5,0", "4.5,1.5,90", "1.5,4.5,180", "4.5,4.5,270"};
  auto eval = [&](const std::string& pose, const std::string& cache) {
    return Quote(GF_CLI_PATH) + " eval --scene " + Quote(scene) + " --gradient cached-fd --pose " + pose +
           " --cache " + Quote(cache) + " > /dev/null 2>&1";
  };
  // A cache file: a 20-byte header, the tolerance and the count (8 bytes
  // each), 32 bytes a sample, an 8-byte checksum.
  auto samples_in = [](const std::string& cache) {
    std::uintmax_t bytes = 0;
    for (const auto& entry : fs::directory_iterator(cache)) {
      if (entry.path().extension() == ".bin") bytes += entry.file_size() - 44;
    }
    return bytes / 32;
  };
  // Each pose alone, in a folder of its own: how many samples it saves.
  std::uintmax_t expected = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string cache = dir_ + "/alone" + std::to_string(i);
    ASSERT_EQ(std::system(eval(poses[i], cache).c_str()), 0);
    expected += samples_in(cache);
  }
  ASSERT_GT(expected, 0u);
  // All four at once, sharing one folder, three times over.
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE(round);
    const std::string shared = dir_ + "/shared" + std::to_string(round);
    std::string command = "(";
    for (const std::string& pose : poses) command += eval(pose, shared) + " & ";
    command += "wait)";
    ASSERT_EQ(std::system(command.c_str()), 0);
    EXPECT_EQ(samples_in(shared), expected);
    for (const std::string& name : Tree(shared)) EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
  }
}

// The last line of `text` (which ends in a line break), with its break.
std::string LastLine(const std::string& text) {
  const std::size_t end = text.find_last_not_of('\n');
  if (end == std::string::npos) return text;
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1);
}

TEST_F(Reliability, AFullDiskIsOneClearErrorAndLeavesNothing) {
  const std::string scene = CopyScene("s");
  // No file may grow beyond 64 blocks of 512 bytes; with SIGXFSZ ignored a
  // longer write fails with EFBIG, as one on a full disk fails with ENOSPC.
  const std::string full = std::string("trap '' XFSZ; ulimit -f 64; ") + kLimit;
  const std::string out = dir_ + "/out";
  const Result simulated = RunCli(dir_, "simulate --scene " + Quote(scene) + " --scenario scene1 --out " + Quote(out), full);
  EXPECT_EQ(simulated.code, 1) << simulated.err;
  EXPECT_CONTAINS(LastLine(simulated.err), "cannot write (writing: File too large)");
  EXPECT_CONTAINS(LastLine(simulated.err), out + "/");
  EXPECT_FALSE(fs::exists(out));
  std::vector<std::string> left = Tree(dir_);
  for (const std::string& name : left) EXPECT_EQ(name.find("partial"), std::string::npos) << name;
  const std::string png = dir_ + "/slice/phi.png";
  const Result sliced =
      RunCli(dir_, "slice --scene " + Quote(scene) + " --theta 90 --step 0.25 --out " + Quote(png), full);
  EXPECT_EQ(sliced.code, 1) << sliced.err;
  EXPECT_CONTAINS(LastLine(sliced.err), "File too large");
  EXPECT_FALSE(fs::exists(png));
  EXPECT_FALSE(fs::exists(dir_ + "/slice/phi.csv"));
}

TEST_F(Reliability, AKilledCommandLeavesNoTornFileAndTheNextRunSucceeds) {
  const std::string scene = CopyScene("s");
  const std::string png = dir_ + "/slice/phi.png", csv = dir_ + "/slice/phi.csv";
  const std::string slice = Quote(GF_CLI_PATH) + " slice --scene " + Quote(scene) + " --theta 90 --step 0.1 --out " +
                            Quote(png) + " > /dev/null 2>&1";
  // Killed at 0.5, 1 and 2 s: in the middle of the slice or of its writes.
  for (const char* after_s : {"0.5", "1", "2"}) {
    SCOPED_TRACE(after_s);
    const std::string command = "(" + slice + " & pid=$!; sleep " + after_s + "; kill -9 $pid; wait $pid) 2>/dev/null";
    std::system(command.c_str());
    // Both files whole or neither: a PNG has its signature and end, a CSV
    // its header.
    EXPECT_EQ(fs::exists(png), fs::exists(csv));
    if (fs::exists(png)) {
      const std::string bytes = test::ReadFile(png);
      EXPECT_EQ(bytes.substr(0, 4), "\x89PNG");
      EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
    }
  }
  const Result again = RunCli(dir_, "slice --scene " + Quote(scene) + " --theta 90 --step 0.5 --out " + Quote(png), kLimit);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(fs::is_regular_file(png));
  EXPECT_TRUE(fs::is_regular_file(csv));
  // What the killed runs were making is gone too.
  EXPECT_EQ(Tree(dir_ + "/slice"), (std::vector<std::string>{"phi.csv", "phi.png"}));
  for (const std::string& name : Tree(dir_)) EXPECT_EQ(name.find("partial"), std::string::npos) << name;
}

TEST_F(Reliability, AKilledBatchOrModelBuildIsRedoneWholeByTheNextRun) {
  const std::string scene = CopyScene("s");
  const std::string out = dir_ + "/batch";
  const std::string cache = dir_ + "/cache";
  const std::string batch = Quote(GF_CLI_PATH) + " batch --walks 4 --scene " + Quote(scene) + " --out " + Quote(out) +
                            " > /dev/null 2>&1";
  // The sampled grid is built over the whole floor and kept in the cache
  // folder (at a 16 x 12 view, so that the test takes seconds).
  const std::string grid = Quote(GF_CLI_PATH) + " eval --gradient grid --width 16 --height 12 --pose 3,3,0 --scene " + Quote(scene) +
                           " --cache " + Quote(cache) + " > /dev/null 2>&1";
  for (const std::string& run : {batch, grid}) {
    for (const char* after_s : {"0.5", "1.5"}) {
      SCOPED_TRACE(run + " killed after " + after_s + " s");
      const std::string command = "(" + run + " & pid=$!; sleep " + std::string(after_s) +
                                  "; kill -9 $pid; wait $pid) 2>/dev/null";
      std::system(command.c_str());
      // Nothing or the whole output: batch.csv is written before the chart.
      if (fs::exists(out)) {
        EXPECT_TRUE(fs::is_regular_file(out + "/batch.csv"));
      }
    }
  }
  // The next runs succeed, and leave no staging folder or temporary file.
  EXPECT_EQ(std::system(batch.c_str()), 0);
  EXPECT_TRUE(fs::is_regular_file(out + "/batch.csv"));
  const Result again = RunCli(dir_, "eval --gradient grid --width 16 --height 12 --pose 3,3,0 --scene " + Quote(scene) + " --cache " +
                                        Quote(cache), kLimit);
  EXPECT_EQ(again.code, 0) << again.err;
  for (const std::string& name : Tree(dir_)) {
    EXPECT_EQ(name.find("partial"), std::string::npos) << name;
    EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
  }
  // A kept grid that a killed build left is whole, or it was rebuilt: the
  // same value either way (a fresh folder computes it from scratch).
  const Result fresh = RunCli(dir_, "eval --gradient grid --width 16 --height 12 --pose 3,3,0 --scene " + Quote(scene) + " --cache " +
                                        Quote(dir_ + "/fresh"), kLimit);
  EXPECT_EQ(fresh.code, 0) << fresh.err;
  EXPECT_EQ(again.out, fresh.out);
}

}  // namespace
}  // namespace gf
