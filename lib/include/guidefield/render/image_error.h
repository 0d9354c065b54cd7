// guidefield — the error of a rendered view against the true view.
//
// Why. The field Φ predicts how badly a view rendered from the textured
// model will differ from what a camera at that pose would see; to test that
// prediction the difference is measured directly, after Waechter et al.,
// "Virtual Rephotography: Novel View Prediction Error for 3D Reconstruction"
// (ACM TOG 2017): a pixel-wise mean absolute error, and 1 − NCC over small
// patches, which ignores local gain and offset (exposure, white balance)
// and so measures structure rather than photometry. Only pixels both
// renders cover are compared; `coverage` says how many those were.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace gf {

struct ImageError {
  // Mean over valid pixels of the mean over R, G, B of |a − b|, in the
  // images' (linear RGB) units; 0 if no pixel is valid.
  double mean_absolute_error = 0.0;
  // Mean over complete patches of 1 − NCC, in [0, 2] (0: the patches agree
  // up to gain and offset; 1: uncorrelated; 2: inverted). nullopt if no
  // patch is complete.
  std::optional<double> ncc_error;
  double coverage = 0.0;      // valid pixels / (width · height), in [0, 1]
  std::size_t pixels = 0;     // valid pixels
  std::size_t patches = 0;    // complete patches used for ncc_error
};

// Compares `rendered_rgb` with `true_rgb`, both width × height, row-major,
// RGB interleaved floats in linear RGB (pixel (i, j), i the column, at
// [3 (j · width + i)]). valid[j · width + i] != 0 marks the pixels both
// renders cover; only those are compared.
//
// NCC is taken over the non-overlapping patch_size × patch_size blocks
// aligned at (0, 0) that lie wholly inside the image (a partial block at the
// right or bottom border is never used) and whose every pixel is valid, on
// luminance Y = 0.2126 R + 0.7152 G + 0.0722 B: NCC = cov(Y_a, Y_b) /
// (σ_a σ_b), population statistics over the patch. A flat patch (σ < 1e−6,
// in the images' units) has no defined NCC; then: both flat → NCC = 1 if
// their means agree within 1e−6, else 0; one flat and the other not →
// NCC = 0 (no structure in common). All sums are in double.
//
// Throws InputError if width ≤ 0, height ≤ 0, patch_size < 2, a pointer is
// null, or a valid pixel has a value that is not finite.
ImageError CompareImages(const float* rendered_rgb, const float* true_rgb, const std::uint8_t* valid, int width,
                         int height, int patch_size = 8);

}  // namespace gf
