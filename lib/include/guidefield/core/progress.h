// guidefield — how long work tells its caller how far it got.
//
// The libraries print nothing. Work that takes seconds or more (slices,
// grids, samples for a surrogate, reference gradients, studies, batches of
// walks) takes a ProgressCallback in its options and calls it as it goes;
// the command-line tool draws a bar from it, an application can show it in
// its own way or leave it empty (silent).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace gf {

// One report: `done` of `total` items of the work named `label` are finished.
// A piece of work reports done = 0 first and then `done` in increasing order;
// its last report has `last` set: done = total when the work completed, less
// when it was cut short (an exception left it).
struct ProgressUpdate {
  const std::string& label;
  std::size_t done;
  std::size_t total;
  bool last = false;
};

// Called from whichever thread finished an item, but never by two threads at
// once for the same piece of work. Two pieces of work may report at the same
// time (e.g. a study building two caches in parallel): tell them apart by
// label. An empty callback means "report nothing".
using ProgressCallback = std::function<void(const ProgressUpdate&)>;

}  // namespace gf
