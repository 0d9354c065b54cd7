// TruthSceneOptions::Validate refuses, up front, a photo the renderer would
// refuse later: its rays are (width · supersample) × (height · supersample).
#include "guidefield/scenes/truth.h"

#include <string>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/scene/view.h"
#include "test_util.h"

namespace gf {
namespace {

TruthSceneOptions Photos(int width, int height, int supersample) {
  TruthSceneOptions options;
  options.photo_width = width;
  options.photo_height = height;
  options.supersample = supersample;
  return options;
}

TEST(TruthSceneOptions, SupersampledPhotosWithinTheImageLimitOnly) {
  EXPECT_NO_THROW(Photos(2048, 1024, 2).Validate("scene"));  // the default: 4096 x 2048 = 8,388,608 rays
  EXPECT_NO_THROW(Photos(4096, 2048, 1).Validate("scene"));  // 8,388,608
  // 8192 x 4096 = 33,554,432 rays, twice kMaxImagePixels (4096²).
  EXPECT_NE(test::InputErrorMessage("scene: photo width and height times supersample",
                                    [] { Photos(4096, 2048, 2).Validate("scene"); })
                .find("more than the limit of 16777216"),
            std::string::npos);
}

}  // namespace
}  // namespace gf
