#include "guidefield/field/field.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "internal/check.h"
#include "view_gradient.h"

namespace gf {

FieldOptions FieldOptions::FromScene(const Scene& scene) {
  FieldOptions options;
  options.view = scene.Settings().view;
  options.metric = scene.Settings().metric;
  options.c_invisible = scene.Settings().c_invisible;
  return options;
}

void FieldOptions::Validate(const std::string& context) const {
  view.Validate(context);
  if (!std::isfinite(c_invisible) || c_invisible < 0.0) {
    throw InputError(context + ": c_invisible must be a finite number >= 0");
  }
  if (threads < 0) throw InputError(context + ": threads must be >= 0");
}

// Scratch of one caller: the face each pixel sees, a pixel count per face and
// a bit per face (all zero between calls), the distinct faces in index order.
struct FieldEvaluator::Workspace::Buffers {
  std::vector<std::uint32_t> face_ids;
  std::vector<std::uint32_t> pixels_per_face;
  std::vector<std::uint64_t> seen_bits;
  std::vector<std::uint32_t> faces_seen;
  std::vector<std::uint32_t> weights;
  std::vector<double> chunk_sums;
  std::vector<double> sums;
  // For gradients: each pixel's hit depth, the per-face terms for each
  // texture slot (face-indexed, written only for the faces seen), per-chunk sums.
  std::vector<float> depths;
  std::vector<detail::FaceTerms> face_terms[detail::kMaxGradientTextures];
  std::vector<detail::FacePixelSums> face_pixel_sums;  // zero between calls
  std::vector<double> gradient_chunk_sums;
  std::vector<double> face_chunk_sums;
};

namespace {
// Faces per unit of parallel work in the quality kernel (~20 µs each).
constexpr std::size_t kFacesPerChunk = 512;
// Pixel rows per unit of parallel work in the gradient's pixel pass. Fixed,
// so that the sums (added chunk by chunk in order) do not depend on threads.
constexpr std::size_t kGradientRowsPerChunk = 8;
}  // namespace

FieldEvaluator::Workspace::Workspace() : buffers_(std::make_unique<Buffers>()) {}
FieldEvaluator::Workspace::~Workspace() = default;
FieldEvaluator::Workspace::Workspace(Workspace&&) noexcept = default;
FieldEvaluator::Workspace& FieldEvaluator::Workspace::operator=(Workspace&&) noexcept = default;

struct FieldEvaluator::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

FieldEvaluator::FieldEvaluator(const Scene& scene, const FieldOptions& options)
    : FieldEvaluator(scene, options, nullptr, nullptr) {}

FieldEvaluator::FieldEvaluator(const Scene& scene, const FieldOptions& options,
                               std::shared_ptr<const Raycaster> raycaster,
                               std::shared_ptr<const VisibilityTable> visibility)
    : scene_(scene), options_(options) {
  options_.Validate(scene.Source());
  raycaster_ = raycaster ? std::move(raycaster) : std::make_shared<const Raycaster>(scene.GetMesh());
  visibility_ = visibility ? std::move(visibility) : std::make_shared<const VisibilityTable>(scene, *raycaster_);
  table_ = std::make_unique<QualityTable>(scene, *visibility_, options_.metric, options_.c_invisible);
  // One arena for the evaluator's lifetime: making one per call costs more
  // than a 160 × 120 cast on two threads.
  if (options_.threads > 1) arena_ = std::make_shared<Arena>(options_.threads);
  for (const Camera& camera : scene.Cameras()) camera_positions_.push_back(camera.position);
}

FieldEvaluator::~FieldEvaluator() = default;

std::unique_ptr<FieldEvaluator> FieldEvaluator::WithOptions(const FieldOptions& options) const {
  return std::unique_ptr<FieldEvaluator>(new FieldEvaluator(scene_, options, raycaster_, visibility_));
}

int FieldEvaluator::NearestCamera(const glm::dvec3& eye) const {
  int best = 0;
  double best_distance = INFINITY;
  for (std::size_t c = 0; c < camera_positions_.size(); ++c) {
    const glm::dvec3 d = camera_positions_[c] - eye;
    const double distance = glm::dot(d, d);
    if (distance < best_distance) {
      best_distance = distance;
      best = static_cast<int>(c);
    }
  }
  return best;
}

template <typename Body>
void FieldEvaluator::ForEach(int count, const Body& body) const {
  if (options_.threads == 1 || count < 2) {
    body(0, count);
    return;
  }
  auto run = [&] {
    // Each index writes only its own output, so results do not depend on
    // the schedule. isolate() keeps this thread from picking up an unrelated
    // outer task (which could reuse its workspace) while it waits.
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, count, 1),
                        [&](const tbb::blocked_range<int>& range) { body(range.begin(), range.end()); });
    });
  };
  if (arena_) {
    arena_->arena.execute(run);
  } else {
    run();
  }
}

template <typename Body>
void FieldEvaluator::SumInChunks(std::size_t items, std::size_t chunk_size, std::size_t stride,
                                 std::vector<double>& scratch, double* total, const Body& body) const {
  const std::size_t chunks = (items + chunk_size - 1) / chunk_size;
  scratch.assign(chunks * stride, 0.0);
  ForEach(static_cast<int>(chunks), [&](int begin, int end) {
    for (int chunk = begin; chunk < end; ++chunk) {
      const std::size_t first = static_cast<std::size_t>(chunk) * chunk_size;
      body(first, std::min(chunk_size, items - first), scratch.data() + static_cast<std::size_t>(chunk) * stride);
    }
  });
  for (std::size_t chunk = 0; chunk < chunks; ++chunk) {
    for (std::size_t k = 0; k < stride; ++k) total[k] += scratch[chunk * stride + k];
  }
}

void FieldEvaluator::CastView(const ViewFrame& frame, std::uint32_t* face_ids, float* depths) const {
  ForEach(Raycaster::TileRows(frame.height),
          [&](int begin, int end) { raycaster_->CastTileRows(frame, begin, end, face_ids, depths); });
}

void FieldEvaluator::Evaluate(const Pose& pose, Workspace& workspace, FieldSample* sample) const {
  EvaluateImpl(pose, nullptr, workspace, sample);
}

void FieldEvaluator::EvaluateWithGradient(const Pose& pose, const GradientRequest& request, Workspace& workspace,
                                          FieldSample* sample) const {
  if (request.texture < -1 || request.texture >= static_cast<int>(table_->CameraCount())) {
    throw InputError("gradient texture " + std::to_string(request.texture) + " is not a camera index (0–" +
                     std::to_string(table_->CameraCount() - 1) + ")");
  }
  EvaluateImpl(pose, &request, workspace, sample);
}

FieldSample FieldEvaluator::EvaluateWithGradient(const Pose& pose, const GradientRequest& request) const {
  static tbb::enumerable_thread_specific<Workspace> workspaces;
  FieldSample sample;
  EvaluateWithGradient(pose, request, workspaces.local(), &sample);
  return sample;
}

void FieldEvaluator::ScoreCountedFaces(const glm::dvec3& eye, std::size_t pixels, std::size_t outside,
                                       Workspace& workspace, FieldSample* sample) const {
  auto& b = *workspace.buffers_;
  const std::size_t cameras = table_->CameraCount();
  b.sums.assign(table_->PaddedCameraCount(), 0.0);
  b.faces_seen.clear();
  b.weights.clear();
  for (std::size_t word = 0; word < b.seen_bits.size(); ++word) {
    std::uint64_t bits = b.seen_bits[word];
    b.seen_bits[word] = 0;
    while (bits) {
      const std::uint32_t face = static_cast<std::uint32_t>(word * 64 + __builtin_ctzll(bits));
      bits &= bits - 1;
      b.faces_seen.push_back(face);
      b.weights.push_back(b.pixels_per_face[face]);
      b.pixels_per_face[face] = 0;  // leave the counts zero for the next call
    }
  }
  // Fixed-size chunks of faces, each summed on its own and then added in
  // chunk order: the same sums, bit for bit, on any number of threads.
  SumInChunks(b.faces_seen.size(), kFacesPerChunk, table_->PaddedCameraCount(), b.chunk_sums, b.sums.data(),
              [&](std::size_t first, std::size_t count, double* sums) {
                table_->AccumulateViewQuality(eye, b.faces_seen.data() + first, b.weights.data() + first,
                                              count, sums);
              });

  // Eq. 3: the plain mean over all W·H pixels; a pixel that sees nothing
  // counts C_invisible.
  sample->per_texture.resize(cameras);
  const double inverse_pixels = 1.0 / static_cast<double>(pixels);
  const double outside_sum = static_cast<double>(outside) * options_.c_invisible;
  int best = 0;
  for (std::size_t c = 0; c < cameras; ++c) {
    const double phi_c = (b.sums[c] + outside_sum) * inverse_pixels;
    sample->per_texture[c] = phi_c;
    if (phi_c < sample->per_texture[best]) best = static_cast<int>(c);
  }
  sample->runner_up_phi = cameras > 1 ? INFINITY : sample->per_texture[best];
  for (std::size_t c = 0; c < cameras; ++c) {
    if (static_cast<int>(c) != best) sample->runner_up_phi = std::min(sample->runner_up_phi, sample->per_texture[c]);
  }
  sample->phi = sample->per_texture[best];
  sample->texture = best;
  sample->nearest_texture = NearestCamera(eye);
  sample->phi_nearest = sample->per_texture[sample->nearest_texture];
  sample->outside_fraction = static_cast<double>(outside) * inverse_pixels;
}

void FieldEvaluator::EvaluateCast(const glm::dvec3& eye, const std::uint32_t* face_ids, std::size_t pixels,
                                  Workspace& workspace, FieldSample* sample) const {
  GF_CHECK(sample != nullptr);
  GF_CHECK(pixels > 0);
  auto& b = *workspace.buffers_;
  if (b.pixels_per_face.size() != table_->FaceCount()) {
    b.pixels_per_face.assign(table_->FaceCount(), 0);
    b.seen_bits.assign((table_->FaceCount() + 63) / 64, 0);
  }
  std::size_t outside = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    const std::uint32_t face = face_ids[p];
    if (face == kNoHit) {
      ++outside;
      continue;
    }
    GF_CHECK_LT(face, table_->FaceCount());
    ++b.pixels_per_face[face];
    b.seen_bits[face / 64] |= std::uint64_t{1} << (face % 64);
  }
  ScoreCountedFaces(eye, pixels, outside, workspace, sample);
  sample->has_gradient = false;
}

FieldSample FieldEvaluator::EvaluateRays(const CameraRays& rays) const {
  const std::size_t pixels = static_cast<std::size_t>(rays.width) * rays.height;
  std::vector<std::uint32_t> face_ids(pixels, kNoHit);
  ForEach(Raycaster::TileRows(rays.height),
          [&](int begin, int end) { raycaster_->CastRays(rays, begin, end, face_ids.data()); });
  Workspace workspace;
  FieldSample sample;
  EvaluateCast(rays.eye, face_ids.data(), pixels, workspace, &sample);
  return sample;
}

void FieldEvaluator::EvaluateImpl(const Pose& pose, const GradientRequest* request, Workspace& workspace,
                                  FieldSample* sample) const {
  GF_CHECK(sample != nullptr);
  auto& b = *workspace.buffers_;
  const ViewSettings& view = options_.view;
  const std::size_t pixels = static_cast<std::size_t>(view.width) * view.height;
  if (b.face_ids.size() != pixels) b.face_ids.assign(pixels, kNoHit);
  if (b.pixels_per_face.size() != table_->FaceCount()) {
    b.pixels_per_face.assign(table_->FaceCount(), 0);
    b.seen_bits.assign((table_->FaceCount() + 63) / 64, 0);
  }

  const ViewFrame frame = MakeViewFrame(pose, scene_.Settings().eye_height_m, view);
  if (request && b.depths.size() != pixels) b.depths.assign(pixels, 0.0f);
  CastView(frame, b.face_ids.data(), request ? b.depths.data() : nullptr);

  // Pixels that see the same face share its φ: count them once per face.
  // The distinct faces are then listed in index order (a bitmap scan), which
  // is deterministic whatever the casting threads did, and walks the quality
  // table forwards, as the memory prefetcher likes (measured: 1.3x faster
  // kernel than pixel order).
  // With a gradient, the area term's per-face sums in the same pass.
  if (request && b.face_pixel_sums.size() != table_->FaceCount()) b.face_pixel_sums.assign(table_->FaceCount(), {});
  const std::size_t outside =
      detail::CountFacePixels(frame, b.face_ids.data(), request ? b.depths.data() : nullptr, b.pixels_per_face.data(),
                              b.seen_bits.data(), request ? b.face_pixel_sums.data() : nullptr);
  ScoreCountedFaces(frame.eye, pixels, outside, workspace, sample);
  sample->has_gradient = request != nullptr;
  if (request) AddGradients(frame, *request, workspace, sample);
}

void FieldEvaluator::AddGradients(const ViewFrame& frame, const GradientRequest& request, Workspace& workspace,
                                  FieldSample* sample) const {
  auto& b = *workspace.buffers_;
  // The textures asked for, one slot each (the argmin always first), and
  // where each slot's gradient goes.
  int textures[detail::kMaxGradientTextures] = {sample->texture, -1, -1};
  PoseGradient* outputs[detail::kMaxGradientTextures] = {&sample->gradient, nullptr, nullptr};
  int slots = 1;
  sample->gradient_nearest = PoseGradient{};
  sample->gradient_texture = PoseGradient{};
  if (request.nearest) {
    textures[slots] = sample->nearest_texture;
    outputs[slots++] = &sample->gradient_nearest;
  }
  if (request.texture >= 0) {
    textures[slots] = request.texture;
    outputs[slots++] = &sample->gradient_texture;
  }

  detail::ViewGradientInput input;
  input.frame = &frame;
  input.face_ids = b.face_ids.data();
  input.depths = b.depths.data();
  input.face_normals = table_->FaceNormalsFloat();
  input.textures = slots;
  for (int s = 0; s < slots; ++s) {
    if (b.face_terms[s].size() != table_->FaceCount()) b.face_terms[s].resize(table_->FaceCount());
    input.terms[s] = b.face_terms[s].data();
  }
  // Per face, in fixed chunks of the faces seen: the quality term
  // n_k ∂φ_c,k/∂p, the per-face terms the pixel pass reads, and the area
  // term. Then the frustum and silhouette terms, per border pixel and
  // neighbouring pair, in fixed row chunks.
  constexpr std::size_t kStride = 3 * detail::kMaxGradientTextures;
  double geometric[kStride] = {};
  SumInChunks(b.faces_seen.size(), kFacesPerChunk, kStride, b.face_chunk_sums, geometric,
              [&](std::size_t first, std::size_t count, double* sums) {
                const std::uint32_t* faces = b.faces_seen.data() + first;
                const std::uint32_t* pixel_counts = b.weights.data() + first;
                for (int s = 0; s < slots; ++s) {
                  detail::FaceTerms* terms = b.face_terms[s].data();
                  // φ̃ goes straight into the face terms (stride: one FaceTerms).
                  table_->QualityAndEyeGradient(frame.eye, static_cast<std::size_t>(textures[s]), faces,
                                                pixel_counts, count, &terms[0].phi_tilde,
                                                sizeof(detail::FaceTerms) / sizeof(float), sums + 3 * s);
                  detail::PrepareFaceTerms(table_->FaceNormalsFloat(), table_->FaceCentresFloat(), frame.eye, faces,
                                           count, terms);
                }
                detail::AddAreaTerm(frame, faces, pixel_counts, count, b.face_pixel_sums.data(), slots, input.terms,
                                    sums);
                for (std::size_t n = 0; n < count; ++n) b.face_pixel_sums[faces[n]] = {};  // zero for the next call
              });
  SumInChunks(static_cast<std::size_t>(frame.height), kGradientRowsPerChunk, kStride, b.gradient_chunk_sums,
              geometric, [&](std::size_t first, std::size_t count, double* sums) {
                detail::AccumulateBoundaryTerms(input, static_cast<int>(first), static_cast<int>(first + count), sums);
              });

  const double inverse_pixels = 1.0 / (static_cast<double>(frame.width) * frame.height);
  const double per_degree = kPi / 180.0;  // ∂/∂θ per radian → per degree
  for (int s = 0; s < slots; ++s) {
    PoseGradient& g = *outputs[s];
    g.d_dx = geometric[3 * s + 0] * inverse_pixels;
    g.d_dy = geometric[3 * s + 1] * inverse_pixels;
    g.d_dtheta = geometric[3 * s + 2] * inverse_pixels * per_degree;
  }
}

FieldSample FieldEvaluator::Evaluate(const Pose& pose) const {
  // One workspace per thread; Evaluate's nested parallelism is isolated, so
  // a thread never re-enters while its workspace is in use.
  static tbb::enumerable_thread_specific<Workspace> workspaces;
  FieldSample sample;
  Evaluate(pose, workspaces.local(), &sample);
  return sample;
}

ViewScore FieldEvaluator::JudgeView(const Pose& pose, TextureSelection selection) const {
  const FieldSample sample = Evaluate(pose);
  ViewScore score;
  score.texture = selection == TextureSelection::kBest ? sample.texture : sample.nearest_texture;
  score.phi = sample.per_texture[static_cast<std::size_t>(score.texture)];
  score.phi_min = sample.phi;
  return score;
}

std::vector<double> FieldEvaluator::PixelQuality(const Pose& pose, int camera,
                                                 std::vector<std::uint8_t>* outside) const {
  GF_CHECK(camera >= 0 && static_cast<std::size_t>(camera) < table_->CameraCount());
  const ViewSettings& view = options_.view;
  const std::size_t pixels = static_cast<std::size_t>(view.width) * view.height;
  std::vector<std::uint32_t> face_ids(pixels, kNoHit);
  const ViewFrame frame = MakeViewFrame(pose, scene_.Settings().eye_height_m, view);
  CastView(frame, face_ids.data());
  std::vector<double> quality(pixels, options_.c_invisible);
  if (outside) outside->assign(pixels, 0);
  for (std::size_t p = 0; p < pixels; ++p) {
    if (face_ids[p] == kNoHit) {
      if (outside) (*outside)[p] = 1;
      continue;
    }
    quality[p] = table_->Quality(face_ids[p], static_cast<std::size_t>(camera), frame.eye);
    if (outside && !visibility_->Visible(face_ids[p], static_cast<std::size_t>(camera))) (*outside)[p] = 2;
  }
  return quality;
}

}  // namespace gf
