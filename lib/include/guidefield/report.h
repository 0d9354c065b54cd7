// guidefield — the pictures the tools write, in one place so that no app
// draws by itself.
#pragma once

#include <string>
#include <vector>

#include "guidefield/field.h"
#include "guidefield/slice.h"

namespace gf {

// The paper's Fig. 3(c): per-pixel φ of a view (FieldEvaluator::PixelQuality)
// as a heatmap with a colour bar; pixels that see nothing are grey.
void WriteViewPng(const std::string& path, const std::vector<double>& pixel_quality,
                  const std::vector<std::uint8_t>& outside, int width, int height, const std::string& title,
                  Metric metric);

// The paper's Fig. 4/5: Φ over the floor, +y up, obstacles grey, cameras as
// white dots (those within the bounds).
void WriteSlicePng(const std::string& path, const FieldSlice& slice, const Scene& scene, const std::string& title);

}  // namespace gf
