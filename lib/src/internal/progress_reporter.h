// Internal: counts the items of one piece of long work and reports them
// through the caller's ProgressCallback (core/progress.h).
#pragma once

#include <cstddef>
#include <mutex>
#include <string>

#include "guidefield/core/progress.h"

namespace gf {

// Thread-safe: Advance may be called from many threads; the callback is
// called under a lock, so reports are serialised and `done` only grows.
// Reports done = 0 on construction, and the last report (`last` set) with
// done = total on Finish or, if Finish was not called (the work was cut
// short), with the count reached, on destruction. Does nothing for an empty
// callback.
class ProgressReporter {
 public:
  ProgressReporter(const ProgressCallback& callback, std::string label, std::size_t total);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;
  void Advance(std::size_t count = 1);
  void Finish();

 private:
  ProgressCallback callback_;  // a copy: the caller's may be a temporary
  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace gf
