#include "guidefield/store/field_store.h"

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "guidefield/store/fingerprint.h"
#include "scene_fixtures.h"
#include "test_util.h"

namespace gf {
namespace {

namespace fs = std::filesystem;

TEST(FieldStoreFolder, BesideTheSceneUnlessOneIsGiven) {
  EXPECT_EQ(FieldStore::DefaultDirectory("data/room/scene.json"), "data/room/guidefield-cache");
  EXPECT_EQ(FieldStore::DefaultDirectory("scene.json"), "./guidefield-cache");
  EXPECT_EQ(FieldStore::DirectoryFor("data/room/scene.json", ""), "data/room/guidefield-cache");
  EXPECT_EQ(FieldStore::DirectoryFor("data/room/scene.json", "/tmp/elsewhere"), "/tmp/elsewhere");
  EXPECT_EQ(std::string(FieldStore::kDefaultFolderName), "guidefield-cache");
}

// test::MakeBoxRoom: the room [0, 4]³, two cameras, an 8 × 6 view (48 rays a
// pose), so that a model is quick to build.
class FieldStoreTest : public ::testing::Test {
 protected:
  FieldStoreTest()
      : scene_(test::MakeBoxRoom(4, {test::Omni(1.0, 1.0, 1.5), test::Omni(3.0, 1.2, 1.5)},
                                 test::SmallViewSettings(8, 6, 70))),
        field_(scene_, OneThread()) {}
  FieldOptions OneThread() const {
    FieldOptions options = FieldOptions::FromScene(scene_);
    options.threads = 1;
    return options;
  }
  Scene scene_;
  FieldEvaluator field_;
};

TEST_F(FieldStoreTest, TheAnalyticCacheIsKeptBetweenRuns) {
  const std::string dir = test::ScratchDir() + "/store";
  const Pose pose{1.7, 2.1, 30.0};
  // The exact gradient from the evaluator itself, the reference here.
  const FieldSample exact = field_.EvaluateWithGradient(pose);
  {
    FieldStore store(field_, dir);
    const auto source = store.MakeGradientSource(GradientMethod::kCachedAnalytic);
    EXPECT_EQ(source->Name(), "cached-analytic");
    const FieldGradient cold = source->Gradient(pose);
    EXPECT_EQ(cold.cost.evaluations, 1u);
    EXPECT_EQ(cold.gradient.d_dx, exact.gradient.d_dx);
    EXPECT_EQ(cold.gradient.d_dtheta, exact.gradient.d_dtheta);
    EXPECT_EQ(store.MakeGradientSource(GradientMethod::kAnalytic)->Gradient(pose).gradient.d_dy, exact.gradient.d_dy);
    store.Save();
    EXPECT_TRUE(fs::is_regular_file(store.AnalyticCachePath()));
    EXPECT_FALSE(fs::exists(store.CachePath()));  // the value cache was never used
  }
  FieldStore again(field_, dir);
  const FieldGradient warm = again.MakeGradientSource(GradientMethod::kCachedAnalytic)->Gradient(pose);
  EXPECT_EQ(warm.cost.evaluations, 0u);
  EXPECT_EQ(warm.cost.cache_hits, 1u);
  EXPECT_EQ(warm.gradient.d_dy, exact.gradient.d_dy);
}

TEST_F(FieldStoreTest, SharedSourcesShareTheCachePrivateOnesDoNot) {
  FieldStore store(field_, test::ScratchDir() + "/store");
  const Pose pose{1.7, 2.1, 30.0};
  // The shared cache: the second source finds what the first one evaluated.
  const auto first = store.MakeGradientSource(GradientMethod::kCachedFd);
  const FieldGradient cold = first->Gradient(pose);
  EXPECT_GT(cold.cost.evaluations, 0u);
  const auto second = store.MakeGradientSource(GradientMethod::kCachedFd);
  const FieldGradient warm = second->Gradient(pose);
  EXPECT_EQ(warm.cost.evaluations, 0u);
  EXPECT_GT(warm.cost.cache_hits, 0u);
  EXPECT_EQ(warm.gradient.d_dx, cold.gradient.d_dx);
  // A private cache starts empty whatever the store's holds, and gives the same answer.
  const auto own = store.MakePrivateGradientSource(GradientMethod::kCachedFd);
  const FieldGradient fresh = own->Gradient(pose);
  EXPECT_EQ(fresh.cost.evaluations, cold.cost.evaluations);
  EXPECT_EQ(fresh.cost.cache_hits, 0u);
  EXPECT_EQ(fresh.gradient.d_dx, cold.gradient.d_dx);
  EXPECT_EQ(fresh.gradient.d_dy, cold.gradient.d_dy);
  EXPECT_EQ(fresh.gradient.d_dtheta, cold.gradient.d_dtheta);
}

TEST_F(FieldStoreTest, ManyWalksAskingAColdStoreAtOnceBuildTheModelOnce) {
  // Parallel walks each ask for a source over the paper's grid before it
  // exists (TBB tasks, as RunBatch makes them). The grid must be built once,
  // by one of them, and every walk must get the same field.
  std::atomic<int> builds{0};
  const ProgressCallback count_builds = [&builds](const ProgressUpdate& update) {
    if (update.label == "sampled grid" && update.done == 0) ++builds;
  };
  FieldStore store(field_, test::ScratchDir() + "/store", count_builds);
  const Pose pose{1.3, 2.6, 100.0};
  // More workers than this machine's cores, so that several walks really do
  // ask at once. (That the lock holder never steals another walk while it
  // builds is ensured by isolating the build, TBB's remedy for a lock held
  // across a parallel loop; this test does not force that interleaving.)
  std::vector<double> values(32, -1.0);
  tbb::task_arena arena(8);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, values.size(), [&](std::size_t n) {
      const auto source = store.MakePrivateGradientSource(GradientMethod::kGrid);
      values[n] = source->Value(pose).phi;
    });
  });
  EXPECT_EQ(builds.load(), 1);
  for (double value : values) EXPECT_EQ(value, values[0]);
  EXPECT_TRUE(fs::exists(store.GridPath()));
  // A second store over the same folder loads it instead of building it.
  FieldStore again(field_, fs::path(store.GridPath()).parent_path().string(), count_builds);
  EXPECT_EQ(again.MakeGradientSource(GradientMethod::kGrid)->Value(pose).phi, values[0]);
  EXPECT_EQ(builds.load(), 1);
}

TEST_F(FieldStoreTest, ModelsOverTheBoundsAreKeyedByThemPointCachesAreNot) {
  const std::string dir = test::ScratchDir() + "/store";
  SceneSettings wider = scene_.Settings();
  wider.bounds.xmax += 0.5;
  const Scene other = test::MakeBoxRoom(4, {test::Omni(1.0, 1.0, 1.5), test::Omni(3.0, 1.2, 1.5)}, wider)
                          .WithSettings(wider);
  ASSERT_EQ(other.Settings().bounds.xmax, scene_.Settings().bounds.xmax + 0.5);
  const FieldEvaluator other_field(other, OneThread());
  FieldStore store(field_, dir), other_store(other_field, dir);
  // Φ at a pose does not depend on the bounds; the grid and the surrogate
  // cover them, so enlarged bounds must build new ones.
  EXPECT_EQ(store.Fingerprint(), other_store.Fingerprint());
  EXPECT_EQ(store.CachePath(), other_store.CachePath());
  EXPECT_NE(store.GridPath(), other_store.GridPath());
  EXPECT_NE(store.GlobalPath(), other_store.GlobalPath());
  for (double Bounds::*side : {&Bounds::xmin, &Bounds::ymin, &Bounds::xmax, &Bounds::ymax}) {
    Bounds moved = scene_.Settings().bounds;
    moved.*side += 0.25;
    EXPECT_NE(BoundedModelFingerprint(store.Fingerprint(), moved), store.ModelFingerprint());
  }
  EXPECT_EQ(BoundedModelFingerprint(store.Fingerprint(), scene_.Settings().bounds), store.ModelFingerprint());
}

TEST_F(FieldStoreTest, AKeptGridTornAtAnyLengthOrDamagedIsRebuiltNotTrusted) {
  std::atomic<int> builds{0};
  const ProgressCallback count_builds = [&builds](const ProgressUpdate& update) {
    if (update.label == "sampled grid" && update.done == 0) ++builds;
  };
  const std::string dir = test::ScratchDir() + "/store";
  const Pose pose{1.3, 2.6, 100.0};
  double value = 0.0;
  {
    FieldStore store(field_, dir, count_builds);
    value = store.MakeGradientSource(GradientMethod::kGrid)->Value(pose).phi;
  }
  FieldStore probe(field_, dir);
  const std::string path = probe.GridPath();
  const std::string whole = test::ReadFile(path);
  ASSERT_EQ(builds.load(), 1);
  // A crash can leave any prefix (a kill -9 during a write that did not go
  // through a temporary file); a disk, any flipped byte. Lengths: empty,
  // inside the magic, the header, the payload, the checksum.
  const std::size_t lengths[] = {0, 3, 8, 15, 20, 40, whole.size() / 2, whole.size() - 8, whole.size() - 1};
  int expected_builds = 1;
  for (std::size_t length : lengths) {
    SCOPED_TRACE(length);
    test::WriteFile(dir, fs::path(path).filename().string(), whole.substr(0, length));
    FieldStore store(field_, dir, count_builds);
    EXPECT_EQ(store.MakeGradientSource(GradientMethod::kGrid)->Value(pose).phi, value);
    EXPECT_EQ(builds.load(), ++expected_builds);
    EXPECT_EQ(test::ReadFile(path), whole);  // replaced by the rebuilt grid
  }
  std::string flipped = whole;
  flipped[whole.size() / 3] ^= 0x10;
  test::WriteFile(dir, fs::path(path).filename().string(), flipped);
  FieldStore store(field_, dir, count_builds);
  EXPECT_EQ(store.MakeGradientSource(GradientMethod::kGrid)->Value(pose).phi, value);
  EXPECT_EQ(builds.load(), expected_builds + 1);
  // And a whole file is reused, not rebuilt.
  FieldStore reuse(field_, dir, count_builds);
  EXPECT_EQ(reuse.MakeGradientSource(GradientMethod::kGrid)->Value(pose).phi, value);
  EXPECT_EQ(builds.load(), expected_builds + 1);
}

}  // namespace
}  // namespace gf
