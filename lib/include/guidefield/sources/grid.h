// guidefield — the paper's sampled field (Sect. 4.1): Φ precomputed at
// 40 × 40 positions 0.15 m apart and 36 headings 10° apart, interpolated
// trilinearly with periodic θ. The baseline the on-demand field improves on.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/field/field_source.h"
#include "guidefield/scene/scene.h"

namespace gf {

struct GridOptions {
  int columns = 40;        // positions along x
  int rows = 40;           // positions along y
  int headings = 36;       // directions, 360/headings degrees apart
  double spacing_m = 0.15;
  ProgressCallback progress;  // how far the work got (core/progress.h); empty: silent
  void Validate(const std::string& context) const;
};

class SampledGrid final : public FieldSource {
 public:
  // Precomputes every node from `values` on TBB threads. The grid is centred
  // on `bounds`: node (i, j) is at (cx + (i − (columns−1)/2)·spacing, ...).
  SampledGrid(const FieldSource& values, const Bounds& bounds, const GridOptions& options,
              std::uint64_t fingerprint);
  // Reads a grid saved by Save; InputError naming the file if it is not one,
  // is corrupt, or was made for another fingerprint or other options.
  static SampledGrid Load(const std::string& path, std::uint64_t fingerprint, const GridOptions& options);
  void Save(const std::string& path) const;

  std::string Name() const override { return "grid"; }
  // Trilinear interpolation (no evaluations). Outside the grid's x–y extent
  // the pose is clamped to it and confidence is kOutsideData.
  FieldValue Value(const Pose& pose) const override;
  // The exact gradient of the trilinear interpolant (piecewise constant
  // along each axis, so it jumps at cell faces).
  FieldGradient Gradient(const Pose& pose) const override;

  double Node(int i, int j, int h) const;  // Φ at node (i, j, heading h)
  double NodeX(int i) const { return x0_ + i * options_.spacing_m; }
  double NodeY(int j) const { return y0_ + j * options_.spacing_m; }
  double HeadingDeg(int h) const { return 360.0 * h / options_.headings; }
  const GridOptions& Options() const { return options_; }

 private:
  SampledGrid() = default;
  GridOptions options_;
  std::uint64_t fingerprint_ = 0;
  double x0_ = 0.0, y0_ = 0.0;
  std::vector<double> values_;  // [h][j][i]
};

}  // namespace gf
