// Makes Debian's uninstrumented TBB visible to ThreadSanitizer, for the TSan
// build of scripts/sanitize.sh only. TBB's scheduler synchronises inside
// libtbb.so, which TSan does not see, so without help every parallel_for
// "races": the caller's writes before it with the tasks' reads, the tasks'
// writes with the caller's reads after it, and each task object with the next
// one that reuses its memory. Two parts, both loaded by sanitize.sh:
//
// 1. An ITT collector (INTEL_LIBITTNOTIFY64=<this library>,
//    INTEL_ITTNOTIFY_GROUPS=sync). libtbb reports its own hand-offs through
//    the ITT sync API (a task spawned: releasing; a task taken, a wait over:
//    acquired), and our code compiled with TBB_USE_PROFILING_TOOLS=2 (the
//    GF_SANITIZE=thread build) reports the ones inlined from TBB's headers;
//    each becomes a TSan release or acquire on the same address.
// 2. Replacements, through LD_PRELOAD, of TBB's small-object pool
//    (tbb::detail::r1::allocate/deallocate) by malloc/free, which TSan
//    intercepts: a task object's memory then returns to the allocator that
//    TSan watches instead of passing, unseen, from one thread's pool to another.
//
// Neither part changes what our code does; both only let TSan see
// synchronisation that is there. The TSan runtime's entry points are weak:
// the library is harmless in the programs without TSan that LD_PRELOAD also
// reaches (the shell, ctest).
#include <cstddef>
#include <cstdlib>

extern "C" {
void __tsan_acquire(void* addr) __attribute__((weak));
void __tsan_release(void* addr) __attribute__((weak));

// The ITT collector: version 1 of the interface (libtbb looks each function up by name).
int __itt_api_version(void) { return 1; }
void __itt_sync_prepare(void*) {}
void __itt_sync_cancel(void*) {}
void __itt_sync_acquired(void* addr) {
  if (__tsan_acquire) __tsan_acquire(addr);
}
void __itt_sync_releasing(void* addr) {
  if (__tsan_release) __tsan_release(addr);
}
}

namespace tbb::detail {
namespace d1 {
class small_object_pool;
struct execution_data;
}  // namespace d1
namespace r1 {
namespace {
char g_pool;  // the one "pool" handed out: deallocate ignores it
d1::small_object_pool* Pool() { return reinterpret_cast<d1::small_object_pool*>(&g_pool); }
}  // namespace

void* allocate(d1::small_object_pool*& pool, std::size_t bytes) {
  pool = Pool();
  return std::malloc(bytes);
}
void* allocate(d1::small_object_pool*& pool, std::size_t bytes, const d1::execution_data&) {
  pool = Pool();
  return std::malloc(bytes);
}
void deallocate(d1::small_object_pool&, void* ptr, std::size_t) { std::free(ptr); }
void deallocate(d1::small_object_pool&, void* ptr, std::size_t, const d1::execution_data&) { std::free(ptr); }
}  // namespace r1
}  // namespace tbb::detail
