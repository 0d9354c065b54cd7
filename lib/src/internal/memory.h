// Internal: memory is estimated before it is spent. A table or an image that
// would not fit is refused with one line rather than ending in std::bad_alloc
// or the kernel's OOM killer.
#pragma once

#include <cstdint>
#include <string>

namespace gf {

// The bytes this process may still allocate: the smaller of the system's
// MemAvailable (/proc/meminfo) and what the cgroup's memory.max leaves
// (beyond memory.current less its inactive page cache); the physical memory
// if neither can be read.
std::uint64_t AvailableMemoryBytes();

// Throws InputError "<what> needs 12.5 GB, more than the 8.1 GB of memory
// available" if `bytes` exceed AvailableMemoryBytes() (or the limit set for
// a test).
void RequireMemory(std::uint64_t bytes, const std::string& what);

// For tests: RequireMemory compares with `bytes` instead (0: the machine's).
void SetMemoryLimitForTesting(std::uint64_t bytes);

}  // namespace gf
