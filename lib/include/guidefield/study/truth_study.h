// guidefield — does a lower Φ mean a better picture? Φ_c against the true
// image error of the view rendered with texture c (Waechter et al., "Virtual
// Rephotography", TOG 2017: judge a reconstruction by images, not by its
// own metric).
//
// For each view (a pose on the truth scene, or a held-out photograph) and
// each texture c: Φ_c by Eq. 1 and by Eq. 2 (Eq. 3 over the view's own
// pixels, from the same cast as the image), and the error E_c of the view
// rendered with c's photo (render/texture_renderer.h) against the true view
// (render/truth_view.h, or the held-out photo): the mean absolute error in
// linear RGB and 1 − NCC over 8 × 8 patches, on the pixels both cover
// (render/image_error.h), with the coverage. Then, per metric and error:
// Spearman ρ pooled and within each view, the sparsification curve and its
// area (study/rank_statistics.h), how often argmin Φ_c beats the nearest
// camera, and E of argmin against the per-view best texture.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "guidefield/core/pose.h"
#include "guidefield/core/progress.h"
#include "guidefield/field/field.h"
#include "guidefield/render/image_error.h"
#include "guidefield/render/texture_renderer.h"
#include "guidefield/render/truth_view.h"
#include "guidefield/scene/scene.h"
#include "guidefield/study/rank_statistics.h"

namespace gf {

struct TruthOptions {
  int width = 320, height = 240;  // every view's image size, pixels (the scene's field of view)
  int supersample = 3;            // rays per true-view pixel along each axis
  int patch_size = 8;             // NCC patch, pixels
  // A (view, texture) row enters the statistics only if the texture covers
  // at least this share of the view (E is measured on covered pixels only;
  // a texture that shows 5 % of the view is not a good texture for it
  // however well that 5 % matches).
  double min_coverage = 0.5;
  int sparsification_steps = 20;
  PhotoSize photo_size = PhotoSize::kExact;  // how photos may differ from their cameras' size
  ProgressCallback progress;  // one item per view

  // Throws InputError naming `context` for a value out of range.
  void Validate(const std::string& context) const;
};

// One view and one texture.
struct TruthRow {
  int view = 0;                 // index of the view (pose, trajectory row or held-out photo)
  std::string label;            // the held-out photo's name, or empty
  Pose pose;                    // the pose (for a general camera: its x, y and heading)
  double t_s = -1.0;            // trajectory time, seconds (if `timed`)
  bool timed = false;           // the view is a trajectory's row
  int texture = 0;              // camera index
  double phi_eq1 = 0.0;         // Φ_c by Eq. 1 (radians)
  double phi_eq2 = 0.0;         // Φ_c by Eq. 2 (radians²)
  ImageError error;             // E_c against the truth
  double coverage = 0.0;        // share of the true view's covered pixels that c textures, [0, 1]
  bool argmin_eq1 = false, argmin_eq2 = false;  // c = argmin Φ_c (over the textures judged)
  bool nearest = false;         // c is the camera nearest the view
  bool used = false;            // coverage ≥ min_coverage: counted in the statistics
};

// The statistics of one metric against one error measure.
struct TruthStatistics {
  std::optional<double> spearman_pooled;          // over all used rows
  std::optional<double> spearman_within_view;     // mean over views with ≥ 3 used rows and a defined ρ
  std::size_t views_with_spearman = 0;
  SparsificationCurve sparsification;             // Φ_c as the predictor of E_c, pooled
  double argmin_beats_nearest = 0.0;  // share of views: E(argmin Φ_c) < E(nearest camera)
  double argmin_ties_nearest = 0.0;   // share of views: the same texture (or equal E)
  double mean_error_argmin = 0.0;     // mean over views of E(argmin Φ_c)
  double mean_error_nearest = 0.0;    // ... of E(nearest camera)
  double mean_error_best = 0.0;       // ... of min_c E_c (the oracle texture)
  std::size_t views = 0;              // views counted (argmin, nearest and best all used)
};

struct TruthSummary {
  std::size_t views = 0, rows = 0, used_rows = 0;
  double mean_coverage = 0.0;  // over all rows
  // [metric][error]: metric 0 = Eq. 1, 1 = Eq. 2; error 0 = MAE, 1 = 1 − NCC.
  TruthStatistics statistics[2][2];
};

// Judges views of a reconstruction against a truth.
class TruthJudge {
 public:
  // `scene` is the reconstruction (its cameras texture the views, their
  // `photos` given in camera order); `truth` the true scene, or null when
  // every view brings its own true image (rephotography). All are kept by
  // reference and must outlive the judge.
  TruthJudge(const Scene& scene, std::vector<Photo> photos, const TruthScene* truth, const TruthOptions& options);
  ~TruthJudge();

  // All textures of one view seen by `camera`, except `excluded_texture`
  // (−1: none; a held-out photo's own camera). `true_view` is the truth to
  // compare with, at its own size; if null it is rendered from the truth
  // scene at options.width × height. With `truth_where_mesh`, only the true
  // view's pixels where the reconstruction is hit count (a photograph also
  // shows what was never modelled). Rows in texture order, view index 0 and
  // no label.
  std::vector<TruthRow> JudgeView(const Camera& camera, const RenderedView* true_view, int excluded_texture,
                                  bool truth_where_mesh = false) const;

  // E (MAE in linear RGB, and 1 − NCC) of the visitor's view at `pose`,
  // rendered with `texture`, against the truth, at the size given; nullopt
  // if the texture covers less than min_coverage of it. For judging walks in
  // pixels.
  std::optional<ImageError> WalkError(const Pose& pose, int texture, int width, int height, int supersample) const;

  const Scene& GetScene() const { return scene_; }
  const TruthOptions& Options() const { return options_; }
  const TextureRenderer& Renderer() const { return *renderer_; }
  const Raycaster& GetRaycaster() const { return eq1_->GetRaycaster(); }  // of the reconstruction
  // The rendered and true views of one texture (for pictures).
  RenderedView RenderTexture(const Camera& camera, int texture, int width, int height) const;
  RenderedView RenderTruth(const Camera& camera, int width, int height, int supersample) const;

 private:
  const Scene& scene_;
  const TruthScene* truth_;
  TruthOptions options_;
  std::unique_ptr<FieldEvaluator> eq1_, eq2_;
  std::unique_ptr<Raycaster> truth_raycaster_;
  std::unique_ptr<TextureRenderer> renderer_;
};

// The truth study on the visitor's views at `poses` (times t_s if given, one
// per pose, else −1): rows for every pose and texture. With
// `leave_one_out`, a view whose eye is within 1 cm of a camera centre is
// judged without that camera's texture (as rephotography holds out each
// photo). Views in parallel; the rows do not depend on the thread count.
std::vector<TruthRow> RunTruthStudy(const TruthJudge& judge, const std::vector<Pose>& poses,
                                    const std::vector<double>& times_s = {}, bool leave_one_out = false);

// Poses and times read from a trajectory CSV (guidefield simulate's
// trajectory.csv, or any CSV whose header names t, x, y and theta columns;
// metres, degrees, seconds). Throws InputError naming the file and line for
// a missing column, a malformed or non-finite number, or no rows.
struct TimedPoses {
  std::vector<Pose> poses;
  std::vector<double> times_s;
};
TimedPoses ReadTrajectoryPoses(const std::string& path);

// The statistics of the rows (TruthOptions::min_coverage decides `used`;
// the rows' `used` flags are set here).
TruthSummary SummarizeTruth(std::vector<TruthRow>& rows, const TruthOptions& options);

// Writes `directory`/truth.csv (one row per view and texture), summary.json
// (the summary, for "eq1" and "eq2", each with "mae" and "ncc"; `extra`
// keys are added at the top level as they are given, JSON text), and the
// charts: phi_vs_error_eq1/eq2 (scatter), sparsification (curves of both
// metrics, MAE), and, when the rows have times, error_t (E and Φ of argmin
// and nearest over t). Throws RuntimeFailure if a file cannot be written.
void WriteTruthStudy(const std::string& directory, const std::vector<TruthRow>& rows, const TruthSummary& summary,
                     const TruthOptions& options, const std::string& extra_json = "{}");

}  // namespace gf
