// HeapPeak (heap_peak.hpp) on the sanitizer allocator's malloc and free hooks: every
// allocation adds its size to a running count, every free takes the chunk's size off, and
// the highest count since restart() is the peak.
#include "tests/fuzz/heap_peak.hpp"

#include <sanitizer/allocator_interface.h>

#include <algorithm>
#include <atomic>
#include <cstddef>

namespace propice::fuzz {

namespace {

std::atomic<long long> current{0};
std::atomic<long long> peak{0};

void onMalloc(const volatile void*, std::size_t size) {
  const long long now = current += static_cast<long long>(size);
  long long seen = peak.load();
  while (now > seen && !peak.compare_exchange_weak(seen, now)) {
  }
}

void onFree(const volatile void* p) {
  // The hook runs before the chunk is released, so its size can still be asked for.
  if (p) current -= static_cast<long long>(__sanitizer_get_allocated_size(const_cast<void*>(p)));
}

// The hooks go in once, before the first input (libFuzzer allows several hook pairs).
const bool installed = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree) != 0;

}  // namespace

void HeapPeak::restart() {
  (void)installed;
  peak = current.load();
  base_ = current.load();
}

double HeapPeak::peakBytes() const {
  return static_cast<double>(std::max(0LL, peak.load() - base_));
}

}  // namespace propice::fuzz
