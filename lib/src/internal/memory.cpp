#include "internal/memory.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <string>

#include "guidefield/core/error.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

std::atomic<std::uint64_t> test_limit{0};

// The first number in the file at `path` after `key` ("" for the start), or 0.
std::uint64_t ReadNumber(const char* path, const std::string& key) {
  std::ifstream in(path);
  std::string word;
  if (key.empty()) {
    std::uint64_t value = 0;
    return (in >> value) ? value : 0;  // "max" reads as nothing: no limit
  }
  while (in >> word) {
    if (word == key) {
      std::uint64_t value = 0;
      return (in >> value) ? value : 0;
    }
  }
  return 0;
}

std::string Gigabytes(std::uint64_t bytes) {
  return StringPrintf("%.1f GB", static_cast<double>(bytes) / 1e9);
}

}  // namespace

std::uint64_t AvailableMemoryBytes() {
  std::uint64_t available = ReadNumber("/proc/meminfo", "MemAvailable:") * 1024;  // kB
  if (available == 0) {
    available = static_cast<std::uint64_t>(::sysconf(_SC_PHYS_PAGES)) * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
  }
  const std::uint64_t cgroup_max = ReadNumber("/sys/fs/cgroup/memory.max", "");
  if (cgroup_max > 0) {
    // memory.current counts the page cache too, which the kernel reclaims
    // before it fails an allocation: its inactive part is not in use.
    const std::uint64_t current = ReadNumber("/sys/fs/cgroup/memory.current", "");
    const std::uint64_t reclaimable = ReadNumber("/sys/fs/cgroup/memory.stat", "inactive_file");
    const std::uint64_t used = current > reclaimable ? current - reclaimable : 0;
    available = std::min(available, cgroup_max > used ? cgroup_max - used : 0);
  }
  return available;
}

void RequireMemory(std::uint64_t bytes, const std::string& what) {
  const std::uint64_t limit = test_limit.load() ? test_limit.load() : AvailableMemoryBytes();
  if (bytes > limit) {
    throw InputError(what + " needs " + Gigabytes(bytes) + ", more than the " + Gigabytes(limit) +
                     " of memory available");
  }
}

void SetMemoryLimitForTesting(std::uint64_t bytes) { test_limit.store(bytes); }

}  // namespace gf
