#include "guidefield/sources/cache.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <thread>
#include <utility>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunknown-pragmas"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/util/matrix.h>
#include <flann/util/params.h>
#include <flann/util/result_set.h>
#pragma GCC diagnostic pop

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "guidefield/sources/finite_difference.h"
#include "guidefield/store/fingerprint.h"
#include "internal/binary_io.h"
#include "internal/check.h"

// Design.
//
// FLANN's randomised KDTreeIndex adds points incrementally, but its "exact"
// search (checks = FLANN_CHECKS_UNLIMITED) is not exact: it adds the squared
// distance to every splitting plane on the way down, also when the same
// coordinate is split twice, overestimates the distance to a cell and prunes
// true neighbours (measured: 2 of 2,000 single-nearest and 55 of 2,000
// 8-nearest queries wrong over 20,000 poses). KDTreeSingleIndex tracks the
// distance per coordinate and is exact, but addPoints rebuilds it.
//
// So the samples are indexed the logarithmic way (Bentley & Saxe): the newest
// samples (fewer than kBufferSize) sit in a buffer that is scanned linearly;
// the others are split into runs of consecutive samples, each with its own
// static KDTreeSingleIndex, every run at least twice as long as the next newer
// one (so there are at most log2(n / kBufferSize) + 1 of them). When the
// buffer is full it becomes a run, merged with the newer runs that would break
// that rule. A sample is rebuilt into O(log n) trees over its life, so an
// insert costs amortised O(log² n); a query searches the buffer and every run
// with one shared k-best list (later trees are pruned by what earlier ones
// found), O(log² n).
//
// Distances are computed in double, in the same embedding and with the same
// arithmetic (((d0² + d1²) + d2²) + d3²) as flann::L2<double>, so the order
// FLANN sees is the order EmbeddedDistance gives; ties go to the older sample.
//
// Concurrency: one std::shared_mutex; searches share it, inserts take it
// alone. A miss computes the base value with no lock held. So that two
// threads missing the same pose do not both pay for it, a miss first records
// its pose as "in flight"; a thread missing within the tolerance of a pose in
// flight waits (condition variable) for that value instead. Each pose is
// therefore evaluated once however many threads ask for it.
//
// Each run owns the contiguous copy of its embedded points that its FLANN tree
// points into; the copy lives and dies with the tree and is never moved.

namespace gf {
namespace {

// R = 180 / (π · kPoseMetricDegreesPerMetre): one degree of turning ≈ 1/kPoseMetricDegreesPerMetre m.
constexpr double kRadiusM = 180.0 / (kPi * kPoseMetricDegreesPerMetre);

using Embedded = std::array<double, 4>;
using Tree = flann::KDTreeSingleIndex<flann::L2<double>>;

constexpr std::size_t kBufferSize = 64;  // newest samples scanned linearly
constexpr int kLeafSize = 8;             // points per kd-tree leaf

Pose Wrapped(const Pose& pose) { return Pose{pose.x_m, pose.y_m, WrapDegrees(pose.theta_deg)}; }

bool IsFinite(const Pose& pose) {
  return std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.theta_deg);
}

Embedded Embed(const Pose& pose) {
  const double theta = WrapDegrees(pose.theta_deg) * (kPi / 180.0);
  return {pose.x_m, pose.y_m, kRadiusM * std::cos(theta), kRadiusM * std::sin(theta)};
}

// Squared distance, evaluated exactly as flann::L2<double> does.
double Distance2(const Embedded& a, const Embedded& b) {
  const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2], d3 = a[3] - b[3];
  return d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
}

// The k best (squared distance, sample index) pairs, shared by the buffer
// scan and every tree: FLANN reports indices local to a run, `offset` makes
// them global.
class KBest final : public flann::ResultSet<double> {
 public:
  struct Entry {
    double d2;
    std::size_t index;
    bool operator<(const Entry& other) const {
      return d2 < other.d2 || (d2 == other.d2 && index < other.index);
    }
  };

  explicit KBest(std::size_t k) : k_(k) { heap_.reserve(k); }
  void SetOffset(std::size_t offset) { offset_ = offset; }

  bool full() const override { return heap_.size() == k_; }
  void addPoint(double dist, size_t index) override { Add(dist, offset_ + index); }
  // FLANN only offers points strictly closer than this; one step above the
  // worst lets an equally distant older sample in, to break the tie. Never
  // a subnormal: a thread that has traced with Embree runs with
  // denormals-are-zero, where nextafter(0) compares equal to 0 and the tie
  // at distance 0 (the same pose stored twice) would be lost.
  double worstDist() const override {
    return full() ? std::max(std::nextafter(heap_.front().d2, std::numeric_limits<double>::max()),
                             std::numeric_limits<double>::min())
                  : std::numeric_limits<double>::max();
  }

  void Add(double d2, std::size_t index) {
    const Entry entry{d2, index};
    if (!full()) {
      heap_.push_back(entry);
      std::push_heap(heap_.begin(), heap_.end());
    } else if (entry < heap_.front()) {
      std::pop_heap(heap_.begin(), heap_.end());
      heap_.back() = entry;
      std::push_heap(heap_.begin(), heap_.end());
    }
  }

  std::vector<Entry> Sorted() && {
    std::sort_heap(heap_.begin(), heap_.end());
    return std::move(heap_);
  }

 private:
  std::size_t k_;
  std::size_t offset_ = 0;
  std::vector<Entry> heap_;  // max-heap: the worst entry at the front
};

// ---- files ----------------------------------------------------------------------

constexpr char kMagic[8] = {'G', 'F', 'C', 'A', 'C', 'H', 'E', '\0'};
constexpr std::uint32_t kVersion = 1;
// A cache that stores gradients (cached-analytic) has its own magic: its
// records carry ∇Φ too, and a value-only reader must not take it for one.
constexpr char kGradientMagic[8] = {'G', 'F', 'C', 'A', 'C', 'H', 'G', '\0'};

}  // namespace

// ---- CacheOptions -------------------------------------------------------------

void CacheOptions::Validate(const std::string& context) const {
  if (!std::isfinite(tolerance_m) || tolerance_m < 0.0) {
    throw InputError(context + ": cache tolerance_m must be a finite number >= 0 (metres), got " +
                     std::to_string(tolerance_m));
  }
}

// ---- embedding ----------------------------------------------------------------

void EmbedPose(const Pose& pose, float out[4]) {
  const Embedded e = Embed(pose);
  for (int i = 0; i < 4; ++i) out[i] = static_cast<float>(e[i]);
}

double EmbeddedDistance(const Pose& a, const Pose& b) { return std::sqrt(Distance2(Embed(a), Embed(b))); }

// ---- the index ----------------------------------------------------------------

struct CachedField::Index {
  // A run of consecutive samples [begin, begin + count) with its own tree.
  struct Run {
    std::size_t begin = 0;
    std::size_t count = 0;
    std::unique_ptr<double[]> points;  // count × 4, row i = sample begin + i; the tree points into it
    std::unique_ptr<Tree> tree;
  };

  mutable std::shared_mutex mutex;
  std::vector<CachedSample> samples;  // insertion order
  std::vector<Run> runs;              // oldest first, contiguous, each ≥ 2 × the next
  std::vector<Embedded> buffer;       // embeddings of the newest samples (not in any run)

  // Poses whose value a thread is computing right now (outside the lock).
  struct InFlight {
    std::uint64_t ticket;
    Embedded embedded;
    std::thread::id thread;
  };
  std::vector<InFlight> in_flight;
  std::uint64_t next_ticket = 0;
  std::condition_variable_any computed;  // notified whenever a computation ends

  // Caller holds the lock (shared or exclusive).
  std::vector<KBest::Entry> Search(const Embedded& query, std::size_t k) const {
    k = std::min(k, samples.size());
    if (k == 0) return {};
    KBest best(k);
    // The newest samples first: a walking visitor's queries are usually
    // closest to them, which prunes the trees the most.
    const std::size_t buffer_begin = samples.size() - buffer.size();
    for (std::size_t i = buffer.size(); i-- > 0;) best.Add(Distance2(query, buffer[i]), buffer_begin + i);
    flann::SearchParams params;
    params.eps = 0.0f;  // exact
    for (std::size_t r = runs.size(); r-- > 0;) {
      best.SetOffset(runs[r].begin);
      runs[r].tree->findNeighbors(best, query.data(), params);
    }
    return std::move(best).Sorted();
  }

  // Caller holds the lock exclusively. `pose` is wrapped and finite, `phi`
  // (and `gradient`, if given) finite.
  void Append(const Pose& pose, const Embedded& embedded, double phi, const PoseGradient* gradient = nullptr) {
    samples.push_back(gradient ? CachedSample{pose, phi, *gradient} : CachedSample{pose, phi});
    try {
      buffer.push_back(embedded);
    } catch (...) {
      samples.pop_back();
      throw;
    }
  }

  // Caller holds the lock. The sample nearest `query` if it lies within
  // `tolerance` (and its squared distance), else nullptr.
  const CachedSample* Lookup(const Embedded& query, double tolerance, double* d2) const {
    const auto nearest = Search(query, 1);
    if (nearest.empty() || !(std::sqrt(nearest[0].d2) <= tolerance)) return nullptr;
    *d2 = nearest[0].d2;
    return &samples[nearest[0].index];
  }

  // Caller holds the lock. True (and the answer in *hit) if a sample lies
  // within `tolerance` of `query`.
  bool Lookup(const Embedded& query, double tolerance, FieldValue* hit) const {
    double d2 = 0.0;
    const CachedSample* sample = Lookup(query, tolerance, &d2);
    if (!sample) return false;
    *hit = FieldValue{};
    hit->phi = sample->phi;
    hit->cost.cache_hits = 1;
    hit->confidence = d2 == 0.0 ? Confidence::kExact : Confidence::kHigh;
    return true;
  }

  // Caller holds the lock. True if another thread is computing a pose within
  // `tolerance` of `query` (the calling thread's own computations do not
  // count, so a base that asks this cache again cannot deadlock).
  bool OtherThreadComputing(const Embedded& query, double tolerance) const {
    const std::thread::id self = std::this_thread::get_id();
    for (const InFlight& f : in_flight) {
      if (f.thread != self && std::sqrt(Distance2(query, f.embedded)) <= tolerance) return true;
    }
    return false;
  }

  // Ends computation `ticket`: stores *phi (if given, with *gradient if
  // given) and wakes the waiters.
  void Finish(std::uint64_t ticket, const Pose& pose, const Embedded& embedded, const double* phi,
              const PoseGradient* gradient = nullptr) {
    struct Notify {
      std::condition_variable_any& cv;
      ~Notify() { cv.notify_all(); }
    } notify{computed};  // after the lock below is released, also on an exception
    std::unique_lock<std::shared_mutex> lock(mutex);
    const auto it = std::find_if(in_flight.begin(), in_flight.end(),
                                 [&](const InFlight& f) { return f.ticket == ticket; });
    GF_CHECK(it != in_flight.end());
    in_flight.erase(it);
    if (phi) {
      Append(pose, embedded, *phi, gradient);
      MaybeFlush();
    }
  }

  // Caller holds the lock exclusively. Turns a full buffer into a run.
  void MaybeFlush() {
    if (buffer.size() < kBufferSize) return;
    std::size_t count = buffer.size();
    std::size_t first = runs.size();
    while (first > 0 && runs[first - 1].count < 2 * count) {
      count += runs[first - 1].count;
      --first;
    }
    Run run;
    run.begin = samples.size() - count;
    run.count = count;
    run.points = std::make_unique<double[]>(count * 4);
    double* out = run.points.get();
    for (std::size_t r = first; r < runs.size(); ++r) {
      out = std::copy(runs[r].points.get(), runs[r].points.get() + runs[r].count * 4, out);
    }
    for (const Embedded& e : buffer) out = std::copy(e.begin(), e.end(), out);
    GF_CHECK_EQ(out, run.points.get() + count * 4);
    // reorder = false: the tree reads `points` in place (no second copy).
    run.tree = std::make_unique<Tree>(flann::KDTreeSingleIndexParams(kLeafSize, false));
    run.tree->buildIndex(flann::Matrix<double>(run.points.get(), count, 4));
    runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(first), runs.end());
    runs.push_back(std::move(run));
    buffer.clear();
  }
};

// ---- CachedField --------------------------------------------------------------

CachedField::CachedField(const FieldSource& base, std::uint64_t fingerprint, const CacheOptions& options)
    : base_(base), fingerprint_(fingerprint), options_(options), index_(std::make_unique<Index>()) {
  options_.Validate("cache options");
}

CachedField::~CachedField() = default;

FieldValue CachedField::Value(const Pose& pose) const { return Resolve(pose, false).value; }

CachedField::Answer CachedField::Resolve(const Pose& pose, bool want_gradient) const {
  Answer answer;
  // A pose that is not finite cannot be placed in the tree: the base decides
  // what it means, and nothing is stored.
  if (!IsFinite(pose)) {
    if (want_gradient) {
      answer.gradient = base_.Gradient(pose);
      answer.has_gradient = true;
    } else {
      answer.value = base_.Value(pose);
    }
    return answer;
  }
  const Pose wrapped = Wrapped(pose);
  const Embedded query = Embed(wrapped);
  Index& index = *index_;
  // A hit: the stored value (and gradient, if this cache stores them).
  auto from_sample = [&](const CachedSample& sample, double d2) {
    answer.value = FieldValue{};
    answer.value.phi = sample.phi;
    answer.value.cost.cache_hits = 1;
    answer.value.confidence = d2 == 0.0 ? Confidence::kExact : Confidence::kHigh;
    if (sample.has_gradient) {
      answer.gradient = FieldGradient{};
      answer.gradient.phi = sample.phi;
      answer.gradient.gradient = sample.gradient;
      answer.gradient.cost.cache_hits = 1;
      answer.gradient.confidence = Confidence::kHigh;
      answer.has_gradient = true;
    }
  };
  double d2 = 0.0;
  {
    std::shared_lock<std::shared_mutex> lock(index.mutex);
    if (const CachedSample* sample = index.Lookup(query, options_.tolerance_m, &d2)) {
      from_sample(*sample, d2);
      return answer;
    }
  }
  std::uint64_t ticket = 0;
  {
    std::unique_lock<std::shared_mutex> lock(index.mutex);
    // Stored meanwhile, or being computed by another thread for a pose within
    // the tolerance: wait for that instead of computing it twice.
    for (;;) {
      if (const CachedSample* sample = index.Lookup(query, options_.tolerance_m, &d2)) {
        from_sample(*sample, d2);
        return answer;
      }
      if (!index.OtherThreadComputing(query, options_.tolerance_m)) break;
      index.computed.wait(lock);
    }
    ticket = index.next_ticket++;
    index.in_flight.push_back(Index::InFlight{ticket, query, std::this_thread::get_id()});
  }
  // The expensive part, outside any lock. A cache that stores gradients
  // computes them on every miss, so that later gradient queries hit.
  try {
    if (options_.store_gradients) {
      answer.gradient = base_.Gradient(wrapped);
      answer.has_gradient = true;
      answer.value = FieldValue{};
      answer.value.phi = answer.gradient.phi;
      answer.value.cost = answer.gradient.cost;
      answer.value.confidence = Confidence::kExact;
    } else {
      answer.value = base_.Value(wrapped);
    }
  } catch (...) {
    index.Finish(ticket, wrapped, query, nullptr);
    throw;
  }
  // A non-finite value is returned as the base gave it, but never stored.
  const PoseGradient& g = answer.gradient.gradient;
  const bool finite_gradient = std::isfinite(g.d_dx) && std::isfinite(g.d_dy) && std::isfinite(g.d_dtheta);
  const bool store = std::isfinite(answer.value.phi) && (!answer.has_gradient || finite_gradient);
  index.Finish(ticket, wrapped, query, store ? &answer.value.phi : nullptr,
               store && answer.has_gradient ? &g : nullptr);
  return answer;
}

FieldGradient CachedField::Gradient(const Pose& pose) const {
  if (options_.store_gradients) {
    const Answer answer = Resolve(pose, true);
    if (answer.has_gradient) return answer.gradient;
    // A sample stored without a gradient (Insert, or a value-only file):
    // ask the base, and do not store it (the pose is taken).
    return base_.Gradient(pose);
  }
  FdOptions options;
  options.scheme = FdScheme::kCentral;
  return FiniteDifference(*this, options).Gradient(pose);
}

void CachedField::Insert(const Pose& pose, double phi) const {
  GF_CHECK(IsFinite(pose));
  GF_CHECK(std::isfinite(phi));
  const Pose wrapped = Wrapped(pose);
  const Embedded embedded = Embed(wrapped);
  std::unique_lock<std::shared_mutex> lock(index_->mutex);
  index_->Append(wrapped, embedded, phi);
  index_->MaybeFlush();
}

std::vector<CachedSample> CachedField::Nearest(const Pose& pose, std::size_t k) const {
  if (k == 0 || !IsFinite(pose)) return {};
  const Embedded query = Embed(pose);
  std::shared_lock<std::shared_mutex> lock(index_->mutex);
  const auto nearest = index_->Search(query, k);
  std::vector<CachedSample> result;
  result.reserve(nearest.size());
  for (const auto& entry : nearest) result.push_back(index_->samples[entry.index]);
  return result;
}

std::vector<CachedSample> CachedField::Samples() const {
  std::shared_lock<std::shared_mutex> lock(index_->mutex);
  return index_->samples;
}

std::size_t CachedField::Size() const {
  std::shared_lock<std::shared_mutex> lock(index_->mutex);
  return index_->samples.size();
}

// ---- files --------------------------------------------------------------------
//
// A binary container (internal/binary_io.h) with magic "GFCACHE\0" and
// version 1 around: f64 tolerance_m, u64 count, count × (f64 x, f64 y,
// f64 theta_deg, f64 phi). A gradient cache (magic "GFCACHG\0", version 1)
// adds to each record f64 ∂/∂x, f64 ∂/∂y, f64 ∂/∂θ (per metre, per metre, per
// degree) and u8 has_gradient (0 or 1; the three are 0 when it is 0).

void CachedField::Save(const std::string& path) const {
  const bool gradients = options_.store_gradients;
  binary::Writer writer(gradients ? kGradientMagic : kMagic, kVersion, fingerprint_);
  {
    std::shared_lock<std::shared_mutex> lock(index_->mutex);
    const auto& samples = index_->samples;
    writer.Put(options_.tolerance_m);
    writer.Put<std::uint64_t>(samples.size());
    for (const CachedSample& s : samples) {
      writer.Put(s.pose.x_m);
      writer.Put(s.pose.y_m);
      writer.Put(s.pose.theta_deg);
      writer.Put(s.phi);
      if (gradients) {
        writer.Put(s.has_gradient ? s.gradient.d_dx : 0.0);
        writer.Put(s.has_gradient ? s.gradient.d_dy : 0.0);
        writer.Put(s.has_gradient ? s.gradient.d_dtheta : 0.0);
        writer.Put<std::uint8_t>(s.has_gradient ? 1 : 0);
      }
    }
  }
  writer.Commit(path);
}

void CachedField::Load(const std::string& path) {
  const bool gradients = options_.store_gradients;
  binary::Reader reader(path, gradients ? kGradientMagic : kMagic, kVersion, fingerprint_,
                        gradients ? "gradient cache" : "cache");
  // The file's tolerance is a record of how it was made; it does not limit
  // the samples' use (each is an exact value at its pose).
  const double file_tolerance = reader.Get<double>();
  if (!std::isfinite(file_tolerance) || file_tolerance < 0.0) {
    throw InputError(path + ": non-finite or negative tolerance_m (corrupt)");
  }
  const std::size_t kRecordBytes = gradients ? 7 * sizeof(double) + 1 : 4 * sizeof(double);
  const auto count = reader.Get<std::uint64_t>();
  // Checked before anything is allocated.
  if (count > reader.Remaining() / kRecordBytes) {
    throw InputError(path + ": corrupt cache (" + std::to_string(count) + " samples announced, room for " +
                     std::to_string(reader.Remaining() / kRecordBytes) + ")");
  }

  std::vector<CachedSample> loaded;
  loaded.reserve(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < count; ++i) {
    const double x = reader.Get<double>(), y = reader.Get<double>(), theta = reader.Get<double>(),
                 phi = reader.Get<double>();
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta) || !std::isfinite(phi)) {
      throw InputError(path + ": sample " + std::to_string(i) + " holds a non-finite value (corrupt)");
    }
    loaded.push_back(CachedSample{Pose{x, y, WrapDegrees(theta)}, phi});
    if (!gradients) continue;
    const double gx = reader.Get<double>(), gy = reader.Get<double>(), gt = reader.Get<double>();
    const auto flag = reader.Get<std::uint8_t>();
    if (!std::isfinite(gx) || !std::isfinite(gy) || !std::isfinite(gt) || flag > 1) {
      throw InputError(path + ": sample " + std::to_string(i) + " holds a non-finite gradient (corrupt)");
    }
    if (flag == 1) loaded.back() = CachedSample{loaded.back().pose, phi, PoseGradient{gx, gy, gt}};
  }
  reader.ExpectEnd();

  // All or nothing: the file was checked completely before this. A pose
  // already stored (loaded before, or the file was written by a process that
  // loaded the same samples) is not added twice: the same pose has the same Φ.
  std::unique_lock<std::shared_mutex> lock(index_->mutex);
  auto key = [](const Pose& p) { return std::array<double, 3>{p.x_m, p.y_m, p.theta_deg}; };
  std::set<std::array<double, 3>> stored;
  for (const CachedSample& s : index_->samples) stored.insert(key(s.pose));
  index_->samples.reserve(index_->samples.size() + loaded.size());
  for (const CachedSample& s : loaded) {
    if (!stored.insert(key(s.pose)).second) continue;
    index_->Append(s.pose, Embed(s.pose), s.phi, s.has_gradient ? &s.gradient : nullptr);
  }
  index_->MaybeFlush();
}

}  // namespace gf
