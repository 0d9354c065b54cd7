// guidefield — pictures of rendered views for people: the per-pixel error
// between a rendered view and the truth as a heatmap with a colour bar, and
// a photograph resampled to a view's size.
#pragma once

#include <string>

#include "guidefield/render/photo.h"
#include "guidefield/render/texture_renderer.h"
#include "guidefield/viz/image.h"

namespace gf {

// |rendered − truth| averaged over R, G, B (linear), on the pixels both
// cover; the others grey. Colour range [0, vmax] (vmax ≤ 0: from the data).
RgbImage ErrorHeatmap(const RenderedView& rendered, const RenderedView& truth, const std::string& title,
                      double vmax = 0.0);

// The photo as a view of width × height (the photo's own camera, smaller):
// each output pixel the mean, in linear RGB, of the photo pixels whose
// centres fall in its footprint (at least the nearest one). Every pixel is
// kTextured.
RenderedView ResamplePhoto(const Photo& photo, int width, int height);

}  // namespace gf
