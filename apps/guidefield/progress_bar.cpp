// guidefield — a thread-safe progress bar on stderr.
#include "progress_bar.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include <unistd.h>

namespace gf {

namespace {

constexpr int kBarWidth = 30;
constexpr auto kRedrawInterval = std::chrono::milliseconds(100);

double Fraction(std::size_t done, std::size_t total) {
  if (total == 0) return 1.0;
  return static_cast<double>(std::min(done, total)) / static_cast<double>(total);
}

// Progress in thousandths: Advance only tries to draw when this changes, so
// that a hot loop calling Advance once per item does not contend for the
// mutex on every call.
long Permille(std::size_t done, std::size_t total) {
  return static_cast<long>(std::floor(Fraction(done, total) * 1000.0));
}

}  // namespace

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      is_terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)) {}

ProgressBar::~ProgressBar() {
  try {
    Finish();
  } catch (...) {
    // A destructor must not throw; the bar is cosmetic.
  }
}

void ProgressBar::Advance(std::size_t count) {
  if (!enabled_ || count == 0) return;
  const std::size_t before = done_.fetch_add(count, std::memory_order_relaxed);
  const std::size_t after = before + count;
  if (Permille(before, total_) == Permille(after, total_)) return;
  // Never wait for another thread's drawing: whoever draws next shows the
  // latest count, and Finish() draws the final state.
  std::unique_lock<std::mutex> lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  Draw(done_.load(std::memory_order_relaxed), false);
}

void ProgressBar::Finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(draw_mutex_);
  if (finished_) return;
  Draw(done_.load(std::memory_order_relaxed), true);
  finished_ = true;
}

// Called with draw_mutex_ held.
void ProgressBar::Draw(std::size_t done, bool final_draw) {
  if (finished_) return;
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - start_).count();
  const double fraction = Fraction(done, total_);
  const int percent = static_cast<int>(std::floor(fraction * 100.0));

  if (!is_terminal_) {
    // One line per decile reached, catching up on any that went by while
    // another thread held the lock.
    const int decile = static_cast<int>(std::floor(fraction * 10.0));
    // (With nothing to do there are no deciles to pass, only the end.)
    const int first = total_ == 0 ? 10 : std::max(last_decile_ + 1, 1);
    for (int d = first; d <= decile; ++d) {
      if (d == 10) {
        std::fprintf(stderr, "%s: 100%% (%.1f s)\n", label_.c_str(), seconds);
      } else {
        std::fprintf(stderr, "%s: %d%%\n", label_.c_str(), 10 * d);
      }
    }
    last_decile_ = std::max(last_decile_, decile);
    if (final_draw && last_decile_ < 10) {
      // Finished early (an error, or fewer items than announced).
      std::fprintf(stderr, "%s: %d%% (%.1f s)\n", label_.c_str(), percent, seconds);
    }
    std::fflush(stderr);
    return;
  }

  if (!final_draw && now - last_draw_ < kRedrawInterval) return;
  last_draw_ = now;
  const int filled = std::clamp(static_cast<int>(std::floor(fraction * kBarWidth)), 0, kBarWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kBarWidth - filled), '.');
  // Trailing spaces wipe what a longer previous line left behind.
  std::fprintf(stderr, "\r%s [%s] %3d%% %.1f s  ", label_.c_str(), bar.c_str(), percent, seconds);
  if (final_draw) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace gf

namespace gf {

ProgressCallback TerminalProgress() {
  // The libraries serialise the reports of one piece of work, not those of
  // two running at once, hence the lock around the table of bars.
  struct Entry {
    std::unique_ptr<ProgressBar> bar;
    std::size_t done = 0;
  };
  struct Bars {
    std::mutex mutex;
    std::map<std::string, Entry> by_label;
  };
  auto bars = std::make_shared<Bars>();
  return [bars](const ProgressUpdate& update) {
    std::lock_guard<std::mutex> lock(bars->mutex);
    Entry& entry = bars->by_label[update.label];
    if (!entry.bar || update.done == 0) {
      entry.bar = std::make_unique<ProgressBar>(update.label, update.total);
      entry.done = 0;
    }
    if (update.done > entry.done) entry.bar->Advance(update.done - entry.done);
    entry.done = std::max(entry.done, update.done);
    if (update.last) {  // complete, or cut short at `done` (the bar shows where)
      entry.bar->Finish();
      bars->by_label.erase(update.label);
    }
  };
}

}  // namespace gf
