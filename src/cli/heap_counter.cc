#include "cli/heap_counter.h"

#include <errno.h>
#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define WALKOPT_NO_HEAP_COUNTER 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define WALKOPT_NO_HEAP_COUNTER 1
#endif
#endif

#ifndef WALKOPT_NO_HEAP_COUNTER

// glibc's own allocator entry points (exported by libc.so.6).
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* pointer);
}

namespace {

// Constant-initialized: allocations before main() are counted too.
std::atomic<int64_t> g_in_use{0};
std::atomic<int64_t> g_peak{0};

void RaisePeak(int64_t now) {
  int64_t peak = g_peak.load(std::memory_order_relaxed);
  while (now > peak &&
         !g_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
}

void* Counted(void* pointer) {
  if (pointer != nullptr) {
    const int64_t size = static_cast<int64_t>(malloc_usable_size(pointer));
    RaisePeak(g_in_use.fetch_add(size, std::memory_order_relaxed) + size);
  }
  return pointer;
}

void Uncount(void* pointer) {
  if (pointer != nullptr) {
    g_in_use.fetch_sub(static_cast<int64_t>(malloc_usable_size(pointer)),
                       std::memory_order_relaxed);
  }
}

bool IsPowerOfTwo(size_t value) {
  return value != 0 && (value & (value - 1)) == 0;
}

size_t PageSize() { return static_cast<size_t>(sysconf(_SC_PAGESIZE)); }

}  // namespace

extern "C" {

void* malloc(size_t size) { return Counted(__libc_malloc(size)); }

void* calloc(size_t count, size_t size) {
  return Counted(__libc_calloc(count, size));
}

void free(void* pointer) {
  Uncount(pointer);
  __libc_free(pointer);
}

void* realloc(void* pointer, size_t size) {
  const int64_t before =
      pointer == nullptr ? 0
                         : static_cast<int64_t>(malloc_usable_size(pointer));
  void* result = __libc_realloc(pointer, size);
  // glibc's realloc(p, 0) frees p; a failed realloc leaves p alone.
  if (result != nullptr || (size == 0 && pointer != nullptr)) {
    g_in_use.fetch_sub(before, std::memory_order_relaxed);
  }
  return Counted(result);
}

void* reallocarray(void* pointer, size_t count, size_t size) {
  size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(pointer, bytes);
}

void* memalign(size_t alignment, size_t size) {
  return Counted(__libc_memalign(alignment, size));
}

void* aligned_alloc(size_t alignment, size_t size) {
  return Counted(__libc_memalign(alignment, size));
}

int posix_memalign(void** result, size_t alignment, size_t size) {
  if (!IsPowerOfTwo(alignment) || alignment % sizeof(void*) != 0) {
    return EINVAL;
  }
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *result = Counted(pointer);
  return 0;
}

void* valloc(size_t size) { return Counted(__libc_memalign(PageSize(), size)); }

void* pvalloc(size_t size) {
  const size_t page = PageSize();
  return Counted(__libc_memalign(page, (size + page - 1) / page * page));
}

}  // extern "C"

namespace walkopt {
namespace cli {

bool HeapCounterAvailable() { return true; }
int64_t HeapBytesInUse() { return g_in_use.load(std::memory_order_relaxed); }
int64_t HeapPeakBytes() { return g_peak.load(std::memory_order_relaxed); }
void ResetHeapPeak() {
  g_peak.store(g_in_use.load(std::memory_order_relaxed),
               std::memory_order_relaxed);
}

}  // namespace cli
}  // namespace walkopt

#else  // WALKOPT_NO_HEAP_COUNTER

namespace walkopt {
namespace cli {

bool HeapCounterAvailable() { return false; }
int64_t HeapBytesInUse() { return 0; }
int64_t HeapPeakBytes() { return 0; }
void ResetHeapPeak() {}

}  // namespace cli
}  // namespace walkopt

#endif  // WALKOPT_NO_HEAP_COUNTER
