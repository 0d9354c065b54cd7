#include "internal/progress_reporter.h"

#include <algorithm>

namespace gf {

ProgressReporter::ProgressReporter(const ProgressCallback& callback, std::string label, std::size_t total)
    : callback_(callback), label_(std::move(label)), total_(total) {
  if (callback_) callback_(ProgressUpdate{label_, 0, total_});
}

ProgressReporter::~ProgressReporter() {
  if (!callback_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  callback_(ProgressUpdate{label_, done_, total_, /*last=*/true});
}

void ProgressReporter::Advance(std::size_t count) {
  if (!callback_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  // The last item is reported by Finish, so that done = total comes once.
  done_ = std::min(done_ + count, total_);
  if (done_ < total_) callback_(ProgressUpdate{label_, done_, total_});
}

void ProgressReporter::Finish() {
  if (!callback_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  callback_(ProgressUpdate{label_, total_, total_, /*last=*/true});
}

}  // namespace gf
