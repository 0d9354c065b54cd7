// guidefield — the guidance field Φ(x, y, θ) evaluated on demand (Eq. 3).
//
// For a pose, every pixel's primary ray is cast (Embree packets); the face it
// hits first is scored with Eq. 1 or Eq. 2 for every camera's texture c, and
//   Φ_c(pose) = (1/m) Σ_{p ∈ D} φ_k^p                                  (Eq. 3)
// is the plain mean over all m = W·H pixels D (a pixel that hits nothing
// counts C_invisible and is counted in the outside fraction). The paper then
// takes the smallest value over textures, Φ = min_c Φ_c (Sect. 4.1), and its
// argmin is the texture the guided view uses; the nearest camera's texture is
// the unguided view's (Sect. 4.1, "Texture Mapping").
//
// Pixels that see the same face share its φ, so the work per view is one
// cast per pixel plus one kernel call per distinct face (QualityTable).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "guidefield/core/pose.h"
#include "guidefield/field/quality.h"
#include "guidefield/field/view_judge.h"
#include "guidefield/raycast/raycaster.h"
#include "guidefield/raycast/visibility.h"
#include "guidefield/scene/scene.h"

namespace gf {

// What the field says about one pose.
struct FieldSample {
  double phi = 0.0;                 // Φ = min_c Φ_c, radians² for Eq. 2, radians for Eq. 1
  int texture = -1;                 // argmin_c Φ_c (0-based camera index; lowest on ties)
  int nearest_texture = -1;         // camera nearest the eye (3-D distance; lowest on ties)
  double phi_nearest = 0.0;         // Φ_c of the nearest camera
  std::vector<double> per_texture;  // Φ_c in camera order
  double outside_fraction = 0.0;    // share of pixels whose ray hits nothing, [0, 1]
  double runner_up_phi = 0.0;       // the second smallest Φ_c (= phi with one camera)

  // Filled by EvaluateWithGradient only (has_gradient), per metre, per
  // metre, per degree, always finite; see GradientRequest.
  bool has_gradient = false;
  PoseGradient gradient;            // ∇Φ_c of `texture` (the argmin): ∇Φ at the pose
  PoseGradient gradient_nearest;    // ∇Φ_c of `nearest_texture`, if requested
  PoseGradient gradient_texture;    // ∇Φ_c of GradientRequest::texture, if requested
};

// Which gradients EvaluateWithGradient computes besides the argmin's. Each
// costs one texture's derivative work (a pass over the faces seen and over
// the border and silhouette pixels); the depths and per-face pixel sums are
// shared.
struct GradientRequest {
  bool nearest = false;  // also ∇Φ_c of the nearest camera's texture
  int texture = -1;      // also ∇Φ_c of this camera's texture (−1: none)
};

struct FieldOptions {
  ViewSettings view;                  // resolution and field of view of the visitor's camera
  Metric metric = Metric::kProposed;  // Eq. 2 or Eq. 1
  double c_invisible = 0.25;          // C_invisible (Sect. 3.3)
  // Threads used inside one evaluation (casting tile rows in parallel): 0 =
  // TBB's default. Results are bit-for-bit the same for any value.
  int threads = 1;

  // The scene file's settings.
  static FieldOptions FromScene(const Scene& scene);
  // Throws InputError naming `context` if a value is out of range.
  void Validate(const std::string& context) const;
};

class FieldEvaluator final : public ViewJudge {
 public:
  // Per-caller scratch, so that Evaluate allocates nothing after the first
  // call. One workspace must not be used by two threads at once.
  class Workspace {
   public:
    Workspace();
    ~Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;

   private:
    friend class FieldEvaluator;
    struct Buffers;
    std::unique_ptr<Buffers> buffers_;
  };

  // Builds the BVH, the visibility table and the quality table. `scene` must
  // outlive the evaluator.
  FieldEvaluator(const Scene& scene, const FieldOptions& options);
  ~FieldEvaluator();

  // Another evaluator of the same scene with other options (resolution,
  // metric, C_invisible), sharing this one's BVH and visibility table.
  std::unique_ptr<FieldEvaluator> WithOptions(const FieldOptions& options) const;

  // Thread-safe: any number of threads may evaluate at once (each with its own
  // workspace, or through the overload that keeps one per thread).
  void Evaluate(const Pose& pose, Workspace& workspace, FieldSample* sample) const;
  FieldSample Evaluate(const Pose& pose) const;

  // Φ and the exact gradient of its continuum limit from the same cast
  // (docs/method.md, "The gradient of Φ"): the quality, area, frustum-border
  // and silhouette terms, accumulated per face and per border or silhouette
  // pixel. Φ = min_c Φ_c
  // has a kink where the argmin switches; the gradient is that of the
  // argmin at the pose (runner_up_phi says how close a switch is). Finite
  // everywhere: on a camera centre the cone point of Eq. 1–2 contributes 0.
  // Bit-identical for any thread count. Throws InputError if
  // request.texture is not −1 or a camera index.
  void EvaluateWithGradient(const Pose& pose, const GradientRequest& request, Workspace& workspace,
                            FieldSample* sample) const;
  FieldSample EvaluateWithGradient(const Pose& pose, const GradientRequest& request = {}) const;
  // Φ_c of every texture for a general view (any camera: a held-out
  // photograph's position, rotation, intrinsics and lens), Eq. 3 over its
  // pixels with the viewpoint at rays.eye. The nearest camera is the one
  // nearest rays.eye. No gradient (has_gradient false).
  FieldSample EvaluateRays(const CameraRays& rays) const;
  // The same from a cast the caller made (face_ids[p] for each of `pixels`
  // pixels, kNoHit where nothing is hit; faces of this scene's mesh), so
  // that one cast can serve several evaluators and a renderer.
  void EvaluateCast(const glm::dvec3& eye, const std::uint32_t* face_ids, std::size_t pixels, Workspace& workspace,
                    FieldSample* sample) const;

  // ViewJudge: Φ_c of the argmin (kBest) or the nearest camera's (kNearest)
  // texture at `pose`, from Evaluate.
  ViewScore JudgeView(const Pose& pose, TextureSelection selection) const override;

  // Per-pixel φ of the view at `pose` with texture `camera` (row-major, row 0
  // at the top). Pixels that hit nothing, and pixels whose face the camera
  // does not see, get C_invisible; if `outside` is given it says which: 1 for
  // nothing hit, 2 for not seen, 0 otherwise. The paper's Fig. 3(c).
  std::vector<double> PixelQuality(const Pose& pose, int camera,
                                   std::vector<std::uint8_t>* outside = nullptr) const;

  const Scene& GetScene() const { return scene_; }
  const FieldOptions& Options() const { return options_; }
  const Raycaster& GetRaycaster() const { return *raycaster_; }
  const VisibilityTable& Visibility() const { return *visibility_; }
  const QualityTable& Table() const { return *table_; }
  int NearestCamera(const glm::dvec3& eye) const;

 private:
  void CastView(const ViewFrame& frame, std::uint32_t* face_ids, float* depths = nullptr) const;
  // Evaluate and, if `request` is given, EvaluateWithGradient.
  void EvaluateImpl(const Pose& pose, const GradientRequest* request, Workspace& workspace,
                    FieldSample* sample) const;
  // From per-face pixel counts in the workspace (zeroed again here) and the
  // count of pixels that hit nothing: per_texture, argmin, nearest, runner-up.
  void ScoreCountedFaces(const glm::dvec3& eye, std::size_t pixels, std::size_t outside, Workspace& workspace,
                         FieldSample* sample) const;
  void AddGradients(const ViewFrame& frame, const GradientRequest& request, Workspace& workspace,
                    FieldSample* sample) const;
  // Runs body(begin, end) over [0, count), on options_.threads threads.
  template <typename Body>
  void ForEach(int count, const Body& body) const;
  // Runs body(first, count, sums) over fixed chunks of `chunk_size` items of
  // [0, items) on ForEach's threads, each chunk into its own `stride` sums
  // (zeroed in `scratch`), then adds the chunks in order to total[0, stride):
  // the same result, bit for bit, on any number of threads.
  template <typename Body>
  void SumInChunks(std::size_t items, std::size_t chunk_size, std::size_t stride, std::vector<double>& scratch,
                   double* total, const Body& body) const;

  FieldEvaluator(const Scene& scene, const FieldOptions& options,
                 std::shared_ptr<const Raycaster> raycaster,
                 std::shared_ptr<const VisibilityTable> visibility);

  const Scene& scene_;
  FieldOptions options_;
  std::shared_ptr<const Raycaster> raycaster_;
  std::shared_ptr<const VisibilityTable> visibility_;
  std::unique_ptr<QualityTable> table_;
  std::vector<glm::dvec3> camera_positions_;
  struct Arena;                  // a TBB task arena, only when options_.threads > 1
  std::shared_ptr<Arena> arena_;
};

}  // namespace gf
