// guidefield — Φ cached in a FLANN kd-tree over (x, y, θ).
//
// Every pose whose value is computed is kept. A query within the tolerance
// of a stored pose reuses its value. θ is periodic: poses are embedded in
// 4-D as (x, y, R cos θ, R sin θ) with R = 180 / (π · kPoseMetricDegreesPerMetre)
// metres, so that 359° and 1° are neighbours and, for small differences, one
// degree of turning counts as 1/kPoseMetricDegreesPerMetre metres of walking.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "guidefield/field/field_source.h"

namespace gf {

struct CacheOptions {
  // A stored value is reused when the query is within this distance in the
  // embedding (metres; 0.005 m ≙ 0.5° of turning).
  double tolerance_m = 0.005;
  // Store ∇Φ with every sample: a miss asks the base for its Gradient (the
  // analytic gradient, one evaluation) and keeps value and gradient; a hit
  // returns both. The method "cached-analytic". Without it the cache keeps
  // values and its gradient is a central difference over them ("cached-fd").
  bool store_gradients = false;
  // Throws InputError naming `context` for a negative or non-finite tolerance.
  void Validate(const std::string& context) const;
};

struct CachedSample {
  CachedSample() = default;
  CachedSample(const Pose& pose_in, double phi_in) : pose(pose_in), phi(phi_in) {}
  CachedSample(const Pose& pose_in, double phi_in, const PoseGradient& gradient_in)
      : pose(pose_in), phi(phi_in), gradient(gradient_in), has_gradient(true) {}

  Pose pose;                  // θ wrapped into [0, 360)
  double phi = 0.0;
  // ∇Φ at the pose (per metre, per metre, per degree), when the source that
  // made the sample computed one (the analytic gradient); surrogates then fit
  // values and gradients together.
  PoseGradient gradient;
  bool has_gradient = false;
};

class CachedField final : public FieldSource {
 public:
  // `base` computes the values that are not cached yet (usually a
  // DirectField); it must outlive the cache. `fingerprint` identifies the
  // scene and settings (FieldFingerprint) for Save/Load.
  CachedField(const FieldSource& base, std::uint64_t fingerprint, const CacheOptions& options = {});
  ~CachedField() override;

  std::string Name() const override { return options_.store_gradients ? "cached-analytic" : "cached"; }
  // A hit costs no evaluation (cost.cache_hits = 1); a miss evaluates `base`
  // (its Gradient when store_gradients) and stores the result. Thread-safe:
  // queries share a lock, inserts take it alone.
  FieldValue Value(const Pose& pose) const override;
  // With store_gradients: the stored gradient of the sample within the
  // tolerance, else base.Gradient (stored). Without: the central difference
  // through Value (kDefaultStepM, kDefaultStepDeg), the method "cached-fd".
  FieldGradient Gradient(const Pose& pose) const override;

  // Stores a value computed elsewhere (e.g. a precomputed grid).
  void Insert(const Pose& pose, double phi) const;
  // The k stored samples nearest to `pose` in the embedding, nearest first
  // (fewer if the cache holds fewer).
  std::vector<CachedSample> Nearest(const Pose& pose, std::size_t k) const;
  // Every stored sample, in insertion order.
  std::vector<CachedSample> Samples() const;
  std::size_t Size() const;
  std::uint64_t Fingerprint() const { return fingerprint_; }
  const CacheOptions& Options() const { return options_; }

  // Versioned binary file (another magic when store_gradients: value-only
  // and gradient caches never load into each other). Save writes to a
  // temporary name and renames.
  // Load adds the file's samples (a pose already stored is not added
  // again, so loading a file this cache saved adds nothing); it throws InputError naming the file if it
  // is not a guidefield cache, is of another version, is truncated or
  // corrupt (checksum), or was made for another fingerprint.
  void Save(const std::string& path) const;
  void Load(const std::string& path);

 private:
  struct Index;
  struct Answer {
    FieldValue value;
    FieldGradient gradient;
    bool has_gradient = false;
  };
  // The value (and gradient, when stored or asked for) at `pose`, from the
  // tree or computed and stored.
  Answer Resolve(const Pose& pose, bool want_gradient) const;
  const FieldSource& base_;
  std::uint64_t fingerprint_;
  CacheOptions options_;
  std::unique_ptr<Index> index_;
};

// The 4-D embedding of a pose used by the cache (x, y, R cos θ, R sin θ).
void EmbedPose(const Pose& pose, float out[4]);
// The distance between two poses in that embedding, metres.
double EmbeddedDistance(const Pose& a, const Pose& b);

}  // namespace gf
