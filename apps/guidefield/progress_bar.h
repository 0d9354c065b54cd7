// guidefield — a progress bar for long work, drawn on stderr.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace gf {

// Thread-safe: Advance may be called from many threads. On a terminal the bar
// redraws in place at most ~10 times a second; otherwise (a log file, CI) it
// prints a line at every 10 %. Prints nothing if `enabled` is false.
class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, bool enabled = true);
  ~ProgressBar();  // finishes the line if Finish() was not called
  void Advance(std::size_t count = 1);
  void Finish();

 private:
  void Draw(std::size_t done, bool final_draw);
  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool is_terminal_;
  std::atomic<std::size_t> done_{0};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  int last_decile_ = -1;
  bool finished_ = false;
};

}  // namespace gf

#include "guidefield/core/progress.h"

namespace gf {

// A ProgressCallback (core/progress.h) that draws one ProgressBar on stderr
// for each piece of work the libraries report, told apart by label.
ProgressCallback TerminalProgress();

}  // namespace gf
