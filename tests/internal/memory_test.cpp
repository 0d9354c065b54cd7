// Memory is estimated before it is spent (internal/memory.h).
#include "internal/memory.h"

#include <string>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/field/field.h"
#include "scene_fixtures.h"
#include "test_util.h"

namespace gf {
namespace {

// Restores the machine's limit however the test ends.
struct TestLimit {
  explicit TestLimit(std::uint64_t bytes) { SetMemoryLimitForTesting(bytes); }
  ~TestLimit() { SetMemoryLimitForTesting(0); }
};

TEST(RequireMemory, RefusesMoreThanIsAvailableNamingWhatAndHowMuch) {
  const TestLimit limit(8'100'000'000);
  EXPECT_NO_THROW(RequireMemory(8'100'000'000, "a table"));
  EXPECT_EQ(test::InputErrorMessage("a table", [] { RequireMemory(12'500'000'000, "a table"); }),
            "a table needs 12.5 GB, more than the 8.1 GB of memory available");
}

TEST(RequireMemory, TheMachinesLimitIsSomethingAndNotEverything) {
  const std::uint64_t available = AvailableMemoryBytes();
  EXPECT_GT(available, 0u);
  EXPECT_THROW(RequireMemory(available + 1, "x"), InputError);
}

TEST(RequireMemory, AFieldWhoseTablesDoNotFitIsRefusedBeforeTheyAreMade) {
  // 2 cameras in a room of 6 · 2 · 4² = 192 faces: the visibility table
  // holds one uint32 per (face, camera) seen plus one offset per face.
  const Scene scene = test::MakeBoxRoom(4, {test::Omni(1.0, 1.0, 1.5), test::Omni(3.0, 1.2, 1.5)},
                                        test::SmallViewSettings(8, 6, 70));
  {
    const TestLimit limit(64);
    const std::string message =
        test::InputErrorMessage("the visibility table", [&] { FieldEvaluator field(scene, FieldOptions::FromScene(scene)); });
    EXPECT_NE(message.find("more than the 0.0 GB of memory available"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(FieldEvaluator(scene, FieldOptions::FromScene(scene)));
}

}  // namespace
}  // namespace gf
